"""Balance at every ground contact (Table 1 rows 3-5 of Zaman et al. 2021; Ayoub 1998 Eqs. 4-5).

Per contact (2D: both feet together, planar; 3D: each foot): no pulling on the floor (``Fz ≥ F_min``), no
slipping (``|Fx| ≤ μ Fz``; 3D: the friction pyramid ``|Fx|, |Fy| ≤ μ/√2 Fz``), the centre of pressure inside
the foot (heel to toe tip; 3D also medial to lateral edge), and in 3D a bounded free moment
(``|Mz| ≤ 0.03 m × Fz``, judgement). All multiplied through by Fz (no division), forces over body weight.
Entries are ``<side>_<row>`` in 3D (``r_heel``, ``l_toe``, ...), ``<row>`` in 2D. In 3D the centre of pressure
and the toe load are measured along the foot's own axes (``Contact.axes``, the sole frame): a foot may turn and
tilt within its ±2 mm band, and its rectangle and MTP axis turn with it (as OpenSim sees the export in the foot's
frame).

Toes (issue 11 item 1): the floor's load ahead of the ball of the foot is carried by the toes, so its moment
about the MTP axis is within the toes' flexor strength (``Contact.toe_strength_Nm``; Goldmann & Brüggemann 2012,
see :func:`liftpin.strength.mtp_flexor_strength`): ``Fz·(x_cop − x_mtp) ≤ τ_mtp,max``, with ``x`` along the floor
square to the MTP axis (:func:`toe_moment_terms`; 2D: with the moment ``My`` about the sole point the row is
``τ_mtp,max + My + (x_mtp − x_sole)·Fz ≥ 0``), linear in the wrench. Since ``τ_mtp,max > 0`` it is the same as
``Fz·max(0, x_cop − x_mtp) ≤ τ_mtp,max`` (a centre of pressure behind the ball needs no toe torque). Block
``toe_strength``, one entry per contact (``feet`` in 2D, ``r``/``l`` in 3D), in N·m over body weight [m]; held
``TOE_MARGIN`` inside the strength at the nodes and checked against the strength itself between them.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import casadi as ca

from liftpin.problem.blocks import INF, Block

if TYPE_CHECKING:
    from liftpin.problem.flavour import Contact

FREE_MOMENT_ARM_M = 0.03
CHECK_TOL = 1e-6  # forces / body weight; COP rows: (margin [m]) x (Fz / body weight), about 1 µm
# toe rows [N·m / body weight]: held TOE_MARGIN (8e-4 N·m for Subject #8) inside the toes' strength at the nodes,
# so that between them the toes need no more than their strength (check tolerance TOE_CHECK_TOL beyond it, 8e-7
# N·m): the Done-when of issue 11 asks for no excess at any sample, and the spline dips up to 5e-5 N·m between
# the nodes of the 2D reference
TOE_MARGIN = 1e-6
TOE_CHECK_TOL = 1e-9


def toe_moment_terms(c: Contact, fz: ca.SX, mx: ca.SX, my: ca.SX) -> tuple[ca.SX, ca.SX]:
    """The two terms of the floor's toe moment ``Fz·(x_cop − x_mtp) = ahead − ball`` for contact ``c`` [N·m, or
    N·m over body weight with a wrench over body weight]: ``ahead = Fz·(cop − p)·u`` and ``ball =
    Fz·(mtp − p)·u``, with ``u = e_mtp × ẑ`` the floor direction square to the MTP axis ``e_mtp`` (the sole
    frame's y axis; world x for the planar contact), so that ``ahead − ball`` is the moment of the vertical load
    about that axis, positive when the centre of pressure is ahead of it.

    From the wrench about the sole point ``p`` (world axes, COP on the sole point's plane):
    ``Fz·(cop − p)_xy = (−My, Mx)``, and the ball of the foot is ``p + mtp_dx·e_x`` (sole frame x axis), so
    ``ahead = u·(−My, Mx)`` and ``ball = mtp_dx·Fz·(e_x·u)`` with ``u = (R11, −R01)`` and
    ``e_x·u = R00·R11 − R10·R01``. This is the definition ``benchmarks/independent_checks.py`` checks, with the
    COP and the MTP frame placed by numeric Pinocchio; it is exact for a foot turned or tilted within its band.
    """
    if c.axes is None:
        return -my, c.mtp_dx * fz
    r = c.axes
    return r[1, 1] * (-my) - r[0, 1] * mx, c.mtp_dx * fz * (r[0, 0] * r[1, 1] - r[1, 0] * r[0, 1])


def blocks(m, nq) -> list[Block]:
    bw = m.body_weight_N  # a subject parameter in the expressions; the bounds use the number
    feet = m.task.feet
    normal, friction, cop, free, toes = [], [], [], [], []
    names: dict[str, list[str]] = {"normal": [], "friction": [], "cop": [], "free": [], "toes": []}
    for c in nq.contacts:
        fx, fy, fz, mx, my, mz = (c.wrench[i] / bw for i in range(6))
        pre = f"{c.label}_" if c.label else ""
        normal.append(fz)
        names["normal"].append(c.label or "feet")
        # moments about the sole point: Fz·(cop - p) = (-My, Mx) in world axes, on the sole point's plane; in the
        # foot's own axes (3D) Fz·d = Rᵀ(-My, Mx, 0)
        if c.axes is None:
            fz_dx, fz_dy = -my, mx
        else:
            fz_dx = c.axes[0, 0] * (-my) + c.axes[1, 0] * mx
            fz_dy = c.axes[0, 1] * (-my) + c.axes[1, 1] * mx
        cop += [fz_dx - c.heel_dx * fz, c.toe_dx * fz - fz_dx]
        names["cop"] += [f"{pre}heel", f"{pre}toe"]
        # toe-flexor torque left over: τ_mtp,max - Fz·(x_cop - x_mtp), over body weight [m]
        ahead, ball = toe_moment_terms(c, fz, mx, my)
        toes.append(c.toe_strength_Nm / bw - ahead + ball)
        names["toes"].append(c.label or "feet")
        if c.planar:
            friction += [fx - feet.friction * fz, -fx - feet.friction * fz]
            names["friction"] += [f"{pre}forward", f"{pre}backward"]
        else:
            mu = feet.friction / math.sqrt(2)
            friction += [fx - mu * fz, -fx - mu * fz, fy - mu * fz, -fy - mu * fz]
            names["friction"] += [f"{pre}+x", f"{pre}-x", f"{pre}+y", f"{pre}-y"]
            cop += [fz_dy + c.half_width_m * fz, c.half_width_m * fz - fz_dy]
            names["cop"] += [f"{pre}right_edge", f"{pre}left_edge"]
            # vertical moment about the sole point
            free += [FREE_MOMENT_ARM_M * fz - mz, FREE_MOMENT_ARM_M * fz + mz]
            names["free"] += [f"{pre}+z", f"{pre}-z"]
    out = [
        Block("normal_force", ca.vertcat(*normal), feet.min_normal_force_N / m.subject.weight_N, INF,
              names["normal"], CHECK_TOL),
        Block("friction", ca.vertcat(*friction), -INF, 0.0, names["friction"], CHECK_TOL),
        Block("cop_in_foot", ca.vertcat(*cop), 0.0, INF, names["cop"], CHECK_TOL),
        Block("toe_strength", ca.vertcat(*toes), 0.0, INF, names["toes"], TOE_CHECK_TOL, margin=TOE_MARGIN),
    ]
    if free:
        out.append(Block("free_moment", ca.vertcat(*free), 0.0, INF, names["free"], CHECK_TOL))
    return out
