"""What a lift problem needs from a body flavour, and the node quantities every flavour shares.

A *flavour* turns one node input ``z`` into named SX quantities (:class:`NodeQuantities`) at one instant:

``z = [q_ind (n), q'_ind (n), q''_ind (n), u (n_channels), hand loads [N] (n_loads), T [s], c_effort]``

with ``'`` the derivative with respect to normalised time ``s = t/T`` and ``u`` the values of the flavour's extra
spline channels (the spatial flavour's foot-load distribution; none in the sagittal flavour). Two flavours exist:

- :class:`~liftpin.problem.sagittal.Sagittal` (``sagittal5``, ``sagittal10``): the feet are eliminated and the
  ground reaction is solved from the motion;
- :class:`~liftpin.problem.spatial.Spatial` (``full40``): one contact wrench per foot; their sum is solved from
  the motion, their distribution is a spline.

Common to both and written once here: strength limits and the effort integrand, the box (extent, load), the body
points the box must clear, the head, the trunk inclination. Constraint blocks live in
:mod:`liftpin.problem.constraints`; each flavour lists the ones it has.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from liftpin.dynamics.kinematics import ForwardPass, frame_placement
from liftpin.exceptions import LiftpinError
from liftpin.model import LoadedModel
from liftpin.problem.parameters import SubjectParameters
from liftpin.strength import joint_strength
from liftpin.strength.model import JointStrength
from liftpin.subject import GRAVITY_M_S2, Subject
from liftpin.task import LiftTask

TOE_RADIUS_M = 0.02  # clearance radius of the toe tip [m] (judgement: shoe toe-cap half height)


@dataclass
class Contact:
    """One ground contact at one instant (``feet`` in 2D: both feet together; ``r``/``l`` in 3D).

    ``wrench``: force [N] and moment [N·m] about ``p_sole`` (world axes) that the floor exerts on the foot.
    ``heel_dx``/``toe_dx``/``mtp_dx`` [m]: heel, toe tip and the ball of the foot under the MTP joint along the
    foot's x axis from the sole point (standing foot); ``half_width_m``: half the foot width (0 for the planar
    contact, which has no lateral extent). ``toe_strength_Nm`` [N·m]: the MTP flexor torque the toes of this
    contact can resist (:func:`liftpin.strength.mtp_flexor_strength`, both feet in 2D), which bounds the load the
    floor puts ahead of the MTP axis: ``Fz·(x_cop − x_mtp) ≤ toe_strength_Nm``. ``axes`` (3D): the foot's rotation
    (world from sole frame); the offsets are then along the foot's own axes and the rows measure the COP in them
    (None: world axes, the planar contact whose foot does not move).
    """

    label: str
    wrench: ca.SX
    p_sole: ca.SX
    heel_dx: float | ca.SX
    toe_dx: float | ca.SX
    half_width_m: float | ca.SX
    planar: bool
    mtp_dx: float | ca.SX
    toe_strength_Nm: float | ca.SX  # noqa: N815 (unit suffix)
    axes: ca.SX | None = None


@dataclass
class NodeQuantities:
    """Named SX quantities of one node (see the module docstring). Positions [m] in the world frame (x forward,
    y left, z up, origin on the floor under the ankles), velocities [m/s], accelerations [m/s²]."""

    z: ca.SX
    q: ca.SX  # [nq] full configuration
    v: ca.SX  # [nv]
    a: ca.SX  # [nv]
    channels: ca.SX  # [n_channels] extra spline channel values
    loads: ca.SX  # [n_loads] hand loads [N]
    duration: ca.SX  # T [s]
    c_effort: ca.SX
    tau: ca.SX  # [nv] joint torques with every external load applied [N·m or N]
    tau_upper: dict[str, ca.SX]  # strength limits by joint [N·m]
    tau_lower: dict[str, ca.SX]
    effort: ca.SX  # effort integrand (Eq. 9's Σ(τ/(τᵁ-τᴸ))² or Ayoub's Σ(τ/S)²)
    grips: dict[str, ca.SX]  # grip point [3] by hand label ("" in 2D; "r", "l" in 3D)
    box: dict[str, ca.SX]  # box extent: x_back, x_front, z_bottom, z_top; centre [3]; a_centre [3]
    hand_forces: dict[str, ca.SX]  # force [3] of the box on each hand, applied at its grip point [N]
    hand_moments: dict[str, ca.SX]  # couple [3] of the box on each hand, world axes [N·m] (Flavour.hand_moments)
    contacts: list[Contact]
    body_points: list[tuple[str, ca.SX, float]]  # (name, position [3], clearance radius [m])
    trunk_inclination: ca.SX  # thorax long axis from the vertical, forward + [rad]
    extra: dict[str, ca.SX] = field(default_factory=dict)  # flavour-specific report quantities
    # (name, end a [3], end b [3] or None for a sphere, radius [m]): the body segments the box must clear
    body_capsules: list[tuple[str, ca.SX, ca.SX | None, float]] = field(default_factory=list)

    @property
    def weight(self) -> ca.SX:
        """Total box weight [N]."""
        return ca.sum1(self.loads)


class Flavour:
    """Base of the body flavours. Subclasses set the attributes below in ``__init__`` and define
    :meth:`quantities`, :meth:`q_full` and :meth:`box_centre_of` (see the module docstring)."""

    name: str  # model name
    kind: str  # "sagittal" | "spatial"
    independent: list[str]  # spline joints, in order
    n_channels: int  # extra spline channels in z
    channel_names: list[str]
    hand_labels: list[str]  # "" (2D) or "r", "l"
    constraint_names: tuple[str, ...]  # the node constraint modules this flavour has (see constraints/)
    refused_options: dict[str, str]  # task option -> why this flavour cannot honour it
    descriptions: dict[str, str] = {}  # models behind reported quantities, in words (written to result.json)
    # joint -> the joints whose angles [rad] and velocities [rad/s] add up to the angle its strength data were
    # measured at (see :meth:`strength_and_effort`); a joint not named here is measured at its own angle
    strength_angle_of: dict[str, tuple[str, ...]] = {}

    def __init__(self, task: LiftTask, subject: Subject, loaded: LoadedModel, shared: bool = True) -> None:
        self.task, self.subject, self.loaded = task, subject, loaded
        # the subject's numbers as symbols (see liftpin.problem.parameters); shared=False bakes them in
        self.params = SubjectParameters(enabled=shared)
        self.name = loaded.name
        model = loaded.model
        self.joint_names = list(model.names[1:])
        self.stand_numeric = self.foot_geometry()
        self.v_index = {n: model.joints[model.getJointId(n)].idx_v for n in self.joint_names}
        self.q_index = {n: model.joints[model.getJointId(n)].idx_q for n in self.joint_names}

    @property
    def n(self) -> int:
        return len(self.independent)

    @property
    def n_loads(self) -> int:
        return len(self.hand_labels)

    @property
    def nz(self) -> int:
        """Length of the node input: the node variables, then the subject parameters."""
        return self.nz_variables + len(self.params)

    @property
    def nz_variables(self) -> int:
        """Length of the node variables (without the subject parameters)."""
        return 3 * self.n + self.n_channels + self.n_loads + 2

    def node_input(self, z: ca.SX) -> ca.SX:
        """The node function's input ``[z; theta]`` for node-variable symbols ``z``: the subject parameters follow
        (build every quantity first, so that every parameter is registered)."""
        return ca.vertcat(z, self.params.sx)

    @property
    def body_weight_N(self) -> float | ca.SX:  # noqa: N802
        """The subject's body weight [N] (a parameter)."""
        return self.params.scalar("body_weight_N", self.subject.weight_N)

    def standing(self, frame: str) -> ca.SX:
        """Standing position [m] of a foot frame (:meth:`foot_geometry`), as parameters."""
        return self.params.vector(f"standing.{frame}", self.stand_numeric[frame])

    def split(self, z: ca.SX) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX, ca.SX, ca.SX, ca.SX]:
        """``z`` -> (q_ind, q'_ind, q''_ind, channels, loads, T, c_effort)."""
        n, c, w = self.n, self.n_channels, self.n_loads
        return (z[0:n], z[n:2 * n], z[2 * n:3 * n], z[3 * n:3 * n + c], z[3 * n + c:3 * n + c + w],
                z[3 * n + c + w], z[3 * n + c + w + 1])

    # --- common quantities -------------------------------------------------------------------------------------
    def strength_models(self, factor_of) -> dict[str, JointStrength]:
        """Strength model of every joint that has strength data; ``factor_of(joint)`` scales it (2 for a 2D
        joint that stands for both sides)."""
        constant = self.task.objective.strength == "constant"
        return {name: self.strength_parameters(name, joint_strength(kind, self.subject, factor_of(name), constant))
                for name, kind in self.strength_kinds().items()}

    def strength_parameters(self, name: str, js: JointStrength) -> JointStrength:
        """``js`` with both peak torques as subject parameters (the curve shapes follow from sex and age)."""
        pos, neg = js.positive, js.negative
        return dataclasses.replace(
            js, positive=dataclasses.replace(pos, peak_Nm=self.params.scalar(f"strength.{name}.{pos.name}",
                                                                             pos.peak_Nm)),
            negative=dataclasses.replace(neg, peak_Nm=self.params.scalar(f"strength.{name}.{neg.name}",
                                                                         neg.peak_Nm)))

    def strength_kinds(self) -> dict[str, str]:  # pragma: no cover - defined by the flavours
        raise NotImplementedError

    def strength_and_effort(self, q: ca.SX, v: ca.SX, tau: ca.SX) -> tuple[dict, dict, ca.SX]:
        """Upper and lower strength limits by joint, and the effort integrand of the task's ``effort`` kind:
        ``range`` Σ(τ/(τᵁ - τᴸ))² (Eq. 9) or ``strength`` Σ(τ/S)², S the strength in the direction of τ
        (Ayoub 1998, Eq. 1, with a smooth choice of direction over ±1 N·m).

        Each joint's strength is evaluated at the angle and velocity of :attr:`strength_angle_of` (its own by
        default): the sum over the joints that together make the angle its data were measured at."""
        upper, lower, effort = {}, {}, ca.SX(0)
        for dof, js in self.strength.items():
            k = self.v_index[dof]
            first, *more = (self.v_index[d] for d in self.strength_angle_of.get(dof, (dof,)))
            up, lo = js.limits(sum((q[i] for i in more), q[first]), sum((v[i] for i in more), v[first]))
            upper[dof], lower[dof] = up, lo
            if self.task.objective.effort == "range":
                effort += (tau[k] / (up - lo)) ** 2
            else:
                sel = 0.5 * (1 + ca.tanh(tau[k] / 1.0))
                effort += (tau[k] / (sel * up - (1 - sel) * lo)) ** 2
        return upper, lower, effort

    def position(self, fp: ForwardPass, frame: str) -> ca.SX:
        """Position [m] of a frame in the world."""
        return frame_placement(self.dyn.tree, fp, self.dyn.tree.frame_id(frame))[1]

    def head_centre(self, fp: ForwardPass) -> ca.SX:
        """Centre of the head [m]: the head visual's centre (60 % of de Leva's head-neck length above C7)."""
        tree = self.dyn.tree
        r, p = frame_placement(tree, fp, tree.frame_id("head"))
        head = next(b for b in self.loaded.skeleton.bodies if b.name == "head")
        return p + r @ ca.vertcat(0.0, 0.0, self.params.scalar("head_centre_z", head.visuals[0].origin[2]))

    def trunk_inclination(self, fp: ForwardPass) -> ca.SX:
        """Angle [rad] of the thorax long axis from the vertical, forward positive."""
        tree = self.dyn.tree
        r, _ = frame_placement(tree, fp, tree.frame_id("thorax"))
        return ca.atan2(r[0, 2], r[2, 2])

    def knee_radius(self, thigh_body: str) -> float | ca.SX:
        """Clearance radius of the knee [m]: ``collision.knee_m`` when given (0 means 0), else half the subject's
        knee width (the thigh capsule radius of the generated skeleton)."""
        if self.task.collision.knee_m is not None:
            return float(self.task.collision.knee_m)
        thigh = next(b for b in self.loaded.skeleton.bodies if b.name == thigh_body)
        return self.params.scalar(f"knee_radius.{thigh_body}", thigh.visuals[0].size[0])

    def leg_points(self, fp: ForwardPass, suffix: str, thigh_body: str) -> list[tuple[str, ca.SX, float]]:
        """Toe, shank, knee and two thigh points of one leg (``suffix`` "" or "_r"/"_l")."""
        c = self.task.collision
        ankle, knee, hip, toe = (self.position(fp, f"{j}{suffix}") for j in
                                 ("ankle_dorsiflexion", "knee_flexion", "hip_flexion", "toe"))
        return [
            (f"toe{suffix}", toe, TOE_RADIUS_M),
            (f"shank{suffix}", 0.5 * (ankle + knee), c.shank_m),
            (f"knee{suffix}", knee, self.knee_radius(thigh_body)),
            (f"thigh_low{suffix}", knee + (hip - knee) / 3, c.thigh_m),
            (f"thigh_high{suffix}", knee + 2 * (hip - knee) / 3, c.thigh_m),
        ]

    def leg_capsules(self, fp: ForwardPass, suffix: str, thigh_body: str) -> list[tuple[str, ca.SX, ca.SX | None,
                                                                                     float]]:
        """Capsules of one leg (``suffix`` "" or "_r"/"_l"): the toe tip (a sphere of :data:`TOE_RADIUS_M`), the
        shank from the ankle to the knee joint centre (``collision.shank_m``), the knee (a sphere of
        :meth:`knee_radius`) and the thigh from the knee to the hip joint centre (``collision.thigh_m``)."""
        c = self.task.collision
        ankle, knee, hip, toe = (self.position(fp, f"{j}{suffix}") for j in
                                 ("ankle_dorsiflexion", "knee_flexion", "hip_flexion", "toe"))
        return [
            (f"toe{suffix}", toe, None, TOE_RADIUS_M),
            (f"shank{suffix}", ankle, knee, c.shank_m),
            (f"knee{suffix}", knee, None, self.knee_radius(thigh_body)),
            (f"thigh{suffix}", knee, hip, c.thigh_m),
        ]

    def trunk_capsules(self, fp: ForwardPass, hip: ca.SX) -> list[tuple[str, ca.SX, ca.SX | None, float]]:
        """The trunk from the hip joint centre(s) ``hip`` [3] to the neck (the head joint at C7),
        ``collision.trunk_m``, and the head (a sphere of ``collision.head_m`` about :meth:`head_centre`)."""
        c = self.task.collision
        return [("trunk", hip, self.position(fp, "head"), c.trunk_m),
                ("head", self.head_centre(fp), None, c.head_m)]

    def trunk_points(self, fp: ForwardPass, hip: ca.SX | None, shoulder: ca.SX) -> list[tuple[str, ca.SX, float]]:
        """Hip (2D), L5/S1, chest and head points with their radii."""
        c = self.task.collision
        l5s1 = self.position(fp, "l5s1")
        points = [] if hip is None else [("hip", hip, c.trunk_m)]
        return points + [("l5s1", l5s1, c.trunk_m), ("chest", 0.5 * (l5s1 + shoulder), c.trunk_m),
                         ("head", self.head_centre(fp), c.head_m)]

    def box_of(self, centre: ca.SX, a_centre: ca.SX) -> dict[str, ca.SX]:
        """Box extent [m] (faces along x and z) from its centre, and the centre's acceleration [m/s²]."""
        b = self.task.box
        return {"x_back": centre[0] - b.depth_m / 2, "x_front": centre[0] + b.depth_m / 2,
                "z_bottom": centre[2] - b.height_m / 2, "z_top": centre[2] + b.height_m / 2,
                "centre": centre, "a_centre": a_centre}

    def hand_force(self, load: ca.SX, a_centre: ca.SX) -> ca.SX:
        """Force [N, world axes] of a hand's share ``load`` [N] of the box on that hand, ``(load/g)(g - a_centre)``
        with ``g`` = (0, 0, −9.81) m/s² and ``a_centre`` [m/s²] the box centre's acceleration; it acts at that
        hand's grip, with the couple of :meth:`hand_moments`."""
        return load / GRAVITY_M_S2 * (ca.DM([0.0, 0.0, -GRAVITY_M_S2]) - a_centre)

    @staticmethod
    def hand_moments(centre: ca.SX, grips: dict[str, ca.SX], forces: dict[str, ca.SX]) -> dict[str, ca.SX]:
        """The couple [N·m, world axes] the box adds to each hand besides its force at the grip.

        Each hand's force ``f_h`` [N] acts at its grip ``g_h`` [m]. The box (level, not rotating) is in moment
        balance about its centre ``c`` when the hands together add ``Σ_h (c - g_h) × f_h``; each hand adds an
        equal share of it, the smallest couples that hold the box. With one hand (2D) that is the moment of its
        force moved to the box centre; with two hands carrying equal vertical loads, the centre right above the grips'
        mid-point, it is zero: the hands of a box held by its side faces do not carry each half of it cantilevered."""
        terms = [ca.cross(centre - grips[h], forces[h]) for h in grips]
        total = sum(terms[1:], terms[0])
        share = total if len(terms) == 1 else total / len(terms)
        return {h: share for h in grips}

    def check_options(self) -> None:
        """Refuse, by name, every task option this flavour cannot honour (see ``refused_options``)."""
        task = self.task
        for option, why in self.refused_options.items():
            section, key = option.split(".")
            value = getattr(getattr(task, section), key)
            if value is not False and value not in (None, {}, (), ""):  # False: a switch left off
                raise LiftpinError(f"{option} = {value!r} is not supported by the {self.name} model: {why}")

    # --- defined by the flavours ---------------------------------------------------------------------------------
    def quantities(self, z: ca.SX, static: bool = False) -> NodeQuantities:  # pragma: no cover
        raise NotImplementedError

    def q_full(self, q_ind: ca.SX) -> ca.SX:  # pragma: no cover
        """Full configuration [nq] of independent joint values (feet on the floor)."""
        raise NotImplementedError

    def box_centre_of(self, q: ca.SX) -> ca.SX:  # pragma: no cover
        """Box centre [3] of configuration ``q`` (held by the hands)."""
        raise NotImplementedError

    def foot_geometry(self) -> dict[str, np.ndarray]:
        """Standing positions [m] of the foot frames (neutral configuration)."""
        import pinocchio as pin

        model = self.loaded.model
        data = model.createData()
        pin.framesForwardKinematics(model, data, pin.neutral(model))
        names = [f.name for f in model.frames]
        return {f: data.oMf[model.getFrameId(f)].translation.copy() for f in names
                if f.split("_")[0] in ("heel", "mtp", "sole", "toe", "toes")}

    def mtp_x_standing(self, suffix: str = "") -> float:
        """x [m] of the ball of the foot under the MTP joint (standing foot, world frame; ``suffix`` "" or
        "_r"/"_l"): the ``mtp`` frame where the skeleton has one, else the ``toes`` body frame, which sits on the
        MTP joint centre straight above the ball (``sagittal5``, whose toes are welded to the foot)."""
        stand = self.stand_numeric
        for name in (f"mtp{suffix}", f"toes{suffix}"):
            if name in stand:
                return float(stand[name][0])
        raise LiftpinError(f"model {self.name} has neither an 'mtp{suffix}' frame nor a 'toes{suffix}' body")


# Erector spinae moment arm of the single-equivalent-muscle L5/S1 model [m]: 0.05 m as in Chaffin's static
# sagittal model and the NIOSH (1981) Work Practices Guide (RECALLED, not verified here); the research note's
# architecture estimate is 0.071 m (RBDL lumbar model).
ERECTOR_SPINAE_MOMENT_ARM_M = 0.05


def l5s1_loads(force: ca.SX, moment: ca.SX) -> dict[str, ca.SX]:
    """L5/S1 loads of the wrench ``(force, moment)`` [N, N·m] on the trunk above it, in the trunk's frame (x
    forward, y left, z along the trunk): moment about y (flexion +) [N·m], joint compression and shear along and
    across the trunk axis [N], lateral shear (3D), and the compression with the single equivalent extensor muscle
    (moment arm :data:`ERECTOR_SPINAE_MOMENT_ARM_M`)."""
    flexion = moment[1]
    extensor = ca.fmax(-flexion, 0) / ERECTOR_SPINAE_MOMENT_ARM_M
    return {"l5s1_moment": flexion, "l5s1_joint_compression": force[2], "l5s1_shear": force[0],
            "l5s1_lateral_shear": force[1], "l5s1_compression": force[2] + extensor}

