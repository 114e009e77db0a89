"""Dynamic joint strength: torque limits τᵁ(q, q̇) and τᴸ(q, q̇) per DOF, as smooth CasADi expressions.

Each DOF has two exertions: the one in its positive direction (e.g. hip flexion) bounds τ from above, the other
(hip extension) from below: ``τᴸ = -T_ext(q, q̇) ≤ τ ≤ T_flex(q, q̇) = τᵁ``. An exertion's capacity is

    T(θ, ω) = T_peak(z) · A(θ) · V(ω)

with ω the *concentric* velocity of that exertion (positive when the muscles shorten) and:

- Anderson et al. (2007) exertions (hip, knee, ankle): ``T_peak = (C1 + z·SD(C1))·m·g·H``;
  ``A = cos(C2 (θ - C3))`` floored smoothly at :data:`~liftpin.strength.data.ANGLE_FLOOR`; concentric
  ``V = [2C4C5 + ω(C5 - 3C4)] / [2C4C5 + ω(2C5 - 4C4)]`` floored smoothly at 0; eccentric ``V`` rises to the plateau
  ``1.1 + 0.2·C6`` (RBDL).
- Spine, shoulder and elbow flexion/extension (:data:`~liftpin.strength.data.SHAPED`): the normalised shapes of
  Millard et al. (2019), ``A = exp(-(θ - θ0)²/(2σ²))`` (1 at the peak θ0), scaled so that ``T_peak·A(θm)`` is the
  cited population value measured at the angle θm: ``T_peak = T_pop / A(θm)``; z-score ``T_peak·(1 + z·CV)``
  with the population's CV; Hill velocity curve ``V = (1 - ω/ω0)/(1 + ω/(k ω0))`` through Millard's ω_max and
  value at ω_max/2 (elbow: fitted to Frey-Law 2012's isokinetic means), eccentric plateau Millard's tvEcc.
- Other exertions: ``T_peak = mean + z·SD`` of a published isometric peak, ``A = 1`` (no surface available; the
  limit is then optimistic away from the test angle), and a Hill curve ``V = (1 - ω/ω0)/(1 + ω/(k ω0))``,
  ``k = 0.25`` (Thelen 2003), with an eccentric plateau of 1.2.

Concentric and eccentric branches are joined by a logistic blend over ±0.02 rad/s, and the eccentric branch's
``exp(rate·min(ω, 0))`` takes a softplus min over :data:`ECCENTRIC_MIN_RAD_S`, shifted to be 0 at ω = 0, so that
every limit is C∞ and equals the isometric value at rest (the exact min left a kink in dV/dω at ω = 0, where
the joints at rest sit, and IPOPT stalled on it in 3D); the eccentric slope at ω = 0 is twice the concentric one
(Thelen 2003). Passive joint torques are not added (Anderson's
passive exponentials diverge outside the tested range; the research note §2.1 shows 5 kN·m at 90° hip flexion).
Paired 2D joints multiply both limits by 2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

from liftpin.strength.data import (
    ANDERSON_2007,
    ANGLE_FLOOR,
    ECCENTRIC_SLOPE_RATIO,
    GENERIC_ECCENTRIC_PLATEAU,
    HILL_CURVATURE,
    ISOMETRIC,
    MTP_FLEXOR_GOLDMANN_2012,
    SHAPED,
    shaped_peak_Nm,
)
from liftpin.subject import GRAVITY_M_S2, Subject

BLEND_RAD_S = 0.02  # [rad/s] width of the concentric/eccentric blend
SOFT_FLOOR = 0.01  # width of the soft floor of the velocity factor (dimensionless)
ECCENTRIC_MIN_RAD_S = 0.002  # [rad/s] width of the smooth min(ω, 0) of the eccentric branch (a tenth of the blend)


def _soft_min0(x: ca.SX, width: float) -> ca.SX:
    """Smooth min(x, 0), exactly 0 at x = 0: -width·softplus(-x/width) + width·ln 2 (x + width·ln 2 for x ≪ 0,
    width·ln 2 for x ≫ 0; C∞)."""
    return -_soft_max(-x, 0.0, width) + width * math.log(2.0)


def _soft_max(x: ca.SX, floor: float, width: float) -> ca.SX:
    """Smooth max(x, floor): floor + width·softplus((x - floor)/width)."""
    y = (x - floor) / width
    return floor + width * ca.if_else(y > 30, y, ca.log1p(ca.exp(ca.fmin(y, 30))))


@dataclass(frozen=True)
class Exertion:
    """One direction of one joint's strength.

    Attributes:
        name: e.g. ``hip_extension``.
        peak_Nm: Peak capacity at the subject's strength z-score [N·m] (before the 2D pairing factor).
        concentric_sign: +1 if the exertion shortens its muscles when the DOF angle increases, else -1.
        angle: (C2 [1/rad], C3 [rad]) of Anderson's cosine, or None for an angle-independent limit.
        anderson: (C4, C5 [rad/s], C6) for Anderson's velocity curve, or None for the Hill curve with ``omega0``.
        omega0: Hill maximum shortening velocity [rad/s] (used when ``anderson`` is None).
        source: Citation of the numbers.
        gaussian: (θ0 [rad], σ [rad]) of a normalised Gaussian angle shape (used when ``angle`` is None), or
            None for an angle-independent limit.
        curvature: Hill curvature k (used when ``anderson`` is None).
        eccentric_plateau: Eccentric plateau of the Hill curve (used when ``anderson`` is None).
    """

    name: str
    peak_Nm: float  # noqa: N815 (unit suffix)
    concentric_sign: float
    angle: tuple[float, float] | None
    anderson: tuple[float, float, float] | None
    omega0: float
    source: str
    gaussian: tuple[float, float] | None = None
    curvature: float = HILL_CURVATURE
    eccentric_plateau: float = GENERIC_ECCENTRIC_PLATEAU

    def velocity_factor(self, omega: ca.SX) -> ca.SX:
        """V(ω) for concentric velocity ω [rad/s] (negative = eccentric)."""
        if self.anderson is not None:
            c4, c5, c6 = self.anderson
            concentric = (2 * c4 * c5 + omega * (c5 - 3 * c4)) / (2 * c4 * c5 + omega * (2 * c5 - 4 * c4))
            slope0 = (c4 - c5) / (2 * c4 * c5)  # dV/dω at 0 of the concentric branch [s/rad]
            plateau = 1.1 + 0.2 * c6
        else:
            w0, k = self.omega0, self.curvature
            concentric = (1 - omega / w0) / (1 + omega / (k * w0))
            slope0 = -(1 + 1 / k) / w0
            plateau = self.eccentric_plateau
        concentric = _soft_max(concentric, 0.0, SOFT_FLOOR)
        rate = ECCENTRIC_SLOPE_RATIO * abs(slope0) / (plateau - 1)
        eccentric = plateau - (plateau - 1) * ca.exp(rate * _soft_min0(omega, ECCENTRIC_MIN_RAD_S))
        blend = 0.5 * (1 + ca.tanh(omega / BLEND_RAD_S))
        return blend * concentric + (1 - blend) * eccentric

    def angle_factor(self, q: ca.SX) -> ca.SX:
        """A(θ) for the DOF angle θ [rad]."""
        if self.angle is None:
            if self.gaussian is None:
                return ca.SX(1.0)
            theta0, sigma = self.gaussian
            return ca.exp(-((q - theta0) ** 2) / (2 * sigma**2))
        c2, c3 = self.angle
        return _soft_max(ca.cos(c2 * (q - c3)), ANGLE_FLOOR, 0.02)

    def capacity(self, q: ca.SX, qd: ca.SX) -> ca.SX:
        """T(θ, ω) [N·m] at DOF angle ``q`` [rad] and DOF velocity ``qd`` [rad/s]."""
        return self.peak_Nm * self.angle_factor(q) * self.velocity_factor(self.concentric_sign * qd)


@dataclass(frozen=True)
class JointStrength:
    """Both exertions of one DOF and the pairing factor (2 when one 2D DOF stands for both sides)."""

    dof: str
    positive: Exertion
    negative: Exertion
    factor: float = 1.0
    constant: bool = False

    def limits(self, q: ca.SX, qd: ca.SX) -> tuple[ca.SX, ca.SX]:
        """(τᵁ, τᴸ) [N·m]: ``τᴸ ≤ τ ≤ τᵁ`` at angle ``q`` [rad], velocity ``qd`` [rad/s]; with ``constant``, the
        peak isometric torques whatever the angle and velocity."""
        if self.constant:
            return ca.SX(self.factor * self.positive.peak_Nm), ca.SX(-self.factor * self.negative.peak_Nm)
        upper = self.factor * self.positive.capacity(q, qd)
        lower = -self.factor * self.negative.capacity(q, qd)
        return upper, lower


@dataclass(frozen=True)
class SeriesStrength:
    """Two joints in series carrying the same moment (the 5-link model's trunk-thigh joint spans the hip and the
    lumbar spine): the limit in each direction is the smooth minimum of the two limits."""

    dof: str
    first: JointStrength
    second: JointStrength
    smoothing_Nm: float = 5.0  # noqa: N815

    def limits(self, q: ca.SX, qd: ca.SX) -> tuple[ca.SX, ca.SX]:
        u1, l1 = self.first.limits(q, qd)
        u2, l2 = self.second.limits(q, qd)
        s = self.smoothing_Nm
        upper = -s * ca.log(ca.exp(-u1 / s) + ca.exp(-u2 / s))  # smooth min, below both
        lower = s * ca.log(ca.exp(l1 / s) + ca.exp(l2 / s))  # smooth max of the negative limits, above both
        return upper, lower


def age_group(subject: Subject) -> str:
    """Anderson et al. (2007) age group: young (18-25), middle (55-65), older (> 65); ages between are mapped to
    the nearer group (under 40 young, 40-65 middle); unknown age is young."""
    age = subject.age_years
    if age is None or age < 40:
        return "young"
    return "middle" if age <= 65 else "older"


def anderson_exertion(name: str, subject: Subject, concentric_sign: float) -> Exertion:
    row = ANDERSON_2007[(name, subject.sex, age_group(subject))]
    c1 = max(row.c1 + subject.strength_z * row.sd_c1, 0.05 * row.c1)
    peak = c1 * subject.mass_kg * GRAVITY_M_S2 * subject.stature_m
    return Exertion(name, peak, concentric_sign, (row.c2, row.c3), (row.c4, row.c5, row.c6), math.nan,
                    f"Anderson et al. 2007 Table 3 ({subject.sex}, {age_group(subject)})")


def isometric_exertion(name: str, subject: Subject, concentric_sign: float) -> Exertion:
    row = ISOMETRIC[(name, subject.sex)]
    peak = max(row.mean + subject.strength_z * row.sd, 0.05 * row.mean)
    return Exertion(name, peak, concentric_sign, None, None, row.omega0, row.source)


def shaped_exertion(name: str, subject: Subject, concentric_sign: float) -> Exertion:
    """A :data:`~liftpin.strength.data.SHAPED` exertion: Millard's normalised shape scaled to the population
    value at its measurement angle, times ``1 + z·CV`` (floored at 5 % of the mean)."""
    row = SHAPED[(name, subject.sex)]
    peak = shaped_peak_Nm(row) * max(1.0 + subject.strength_z * row.cv, 0.05)
    source = f"{row.source}; shape Millard 2019; spread {row.spread_source}; velocity {row.velocity_source}"
    return Exertion(name, peak, concentric_sign, None, None, row.omega_max, source, row.gaussian, row.curvature,
                    row.eccentric_plateau)


def mtp_flexor_strength(subject: Subject, factor: float = 1.0, toes_dorsiflexed: bool = False) -> float:
    """Isometric MTP (toe) flexor strength [N·m] of one foot times ``factor`` (2 for the paired 2D foot), at the
    subject's z-score: ``(mean + z·SD)`` of Goldmann & Brueggemann (2012), 20 men.

    ``toes_dorsiflexed=False`` (a foot flat on the floor, MPJ at 0°) gives the study's lowest value, 6.3 ± 2.6
    N·m; ``True`` (MPJ 25-45° dorsiflexed, heel raised) its highest, 14.2 ± 5.8 N·m. This is the torque the toes
    can resist when the ground pushes on them ahead of the MTP axis: a ground force Fz at x_cop > x_mtp needs
    Fz·(x_cop − x_mtp) ≤ this value.
    """
    mean, sd = MTP_FLEXOR_GOLDMANN_2012["dorsiflexed" if toes_dorsiflexed else "flat"]
    return factor * max(mean + subject.strength_z * sd, 0.05 * mean)


# DOF kind -> (positive exertion, negative exertion, model). The positive exertion's muscles shorten when the
# angle increases (concentric_sign +1), the negative one's when it decreases.
DOF_EXERTIONS: dict[str, tuple[str, str, str]] = {
    "spine_flexion": ("spine_flexion", "spine_extension", "shaped"),
    "lumbar_flexion": ("spine_flexion", "spine_extension", "shaped"),
    "shoulder_flexion": ("shoulder_flexion", "shoulder_extension", "shaped"),
    "elbow_flexion": ("elbow_flexion", "elbow_extension", "shaped"),
    "hip_flexion": ("hip_flexion", "hip_extension", "anderson"),
    "knee_flexion": ("knee_flexion", "knee_extension", "anderson"),
    "ankle_dorsiflexion": ("ankle_dorsiflexion", "ankle_plantarflexion", "anderson"),
    "mtp_extension": ("mtp_extension", "mtp_flexion", "isometric"),
    # 3D model: positive directions as defined in liftpin.skeletons.parts.AXES
    "thoracic_flexion": ("spine_flexion", "spine_extension", "shaped"),
    "lumbar_bending": ("trunk_bending_left", "trunk_bending_right", "isometric"),
    "thoracic_bending": ("trunk_bending_left", "trunk_bending_right", "isometric"),
    "lumbar_rotation": ("trunk_rotation_left", "trunk_rotation_right", "isometric"),
    "thoracic_rotation": ("trunk_rotation_left", "trunk_rotation_right", "isometric"),
    "shoulder_abduction": ("shoulder_abduction", "shoulder_adduction", "isometric"),
    "shoulder_rotation": ("shoulder_internal_rotation", "shoulder_external_rotation", "isometric"),
    "forearm_pronation": ("forearm_pronation", "forearm_supination", "isometric"),
    "wrist_flexion": ("wrist_flexion", "wrist_extension", "isometric"),
    "wrist_deviation": ("wrist_ulnar_deviation", "wrist_radial_deviation", "isometric"),
    "hip_adduction": ("hip_adduction", "hip_abduction", "isometric"),
    "hip_rotation": ("hip_internal_rotation", "hip_external_rotation", "isometric"),
}
NO_STRENGTH_DATA = ("subtalar_inversion",)  # no published inversion/eversion strength found


def joint_strength(dof_kind: str, subject: Subject, factor: float = 1.0, constant: bool = False) -> JointStrength:
    """The :class:`JointStrength` of a DOF kind (``hip_flexion``, ...) for ``subject``."""
    from liftpin.exceptions import UnknownNameError

    if dof_kind not in DOF_EXERTIONS:
        raise UnknownNameError("DOF with a strength model", dof_kind, DOF_EXERTIONS)
    pos, neg, kind = DOF_EXERTIONS[dof_kind]
    make = {"anderson": anderson_exertion, "shaped": shaped_exertion, "isometric": isometric_exertion}[kind]
    return JointStrength(dof_kind, make(pos, subject, +1.0), make(neg, subject, -1.0), factor, constant)
