"""Subject-specific segment parameters (lengths, masses, centres of mass, inertias) and joint landmarks.

Everything here is derived from a :class:`~liftpin.subject.Subject` with published tables, each number cited where
it is used. The frame convention is the standing neutral posture of the skeletons: x anterior, y left, z up
(URDF/Pinocchio convention), origin on the floor midway between the ankle joint centres, arms hanging with the palms
facing the thighs.

Each :class:`Segment` is expressed in its own frame: origin at its proximal joint centre, axes parallel to the
world axes in the neutral posture. Inertias are about the segment CoM: ``I = m (r L)^2`` with the de Leva radius
``r`` of the matching anatomical axis (x: ``r_sag``, y: ``r_trans``, z: ``r_long`` for upright segments; the foot's
long axis is x).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from liftpin.anthropometry import deleva
from liftpin.subject import Subject

Vec3 = tuple[float, float, float]
Inertia6 = tuple[float, float, float, float, float, float]  # (ixx, iyy, izz, ixy, ixz, iyz) [kg·m²]

# Drillis & Contini (1966) via Winter (2009) Fig. 4.1: fractions of stature H (research note §1.3, 2 code sources).
ANKLE_HEIGHT_PER_H = 0.039  # malleolus height
FOOT_BREADTH_PER_H = 0.055
CHEST_CENTRE_TO_SHOULDER_PER_H = 0.129  # centre of chest -> acromion (half of the 0.259 H shoulder width)

# OpenSim gait2392 generic foot (opensim-models Gait2392_Simbody, research note §4.2, DERIVED there):
ANKLE_FROM_HEEL_PER_FOOT = 0.246  # ankle JC lies 0.246 foot lengths anterior of the heel
MTP_FROM_HEEL_PER_FOOT = 0.71  # MTP joint lies 0.71 foot lengths anterior of the heel
MTP_BELOW_ANKLE_PER_H = 0.0244  # 43.95 mm below the ankle JC in the 1.80 m generic model
# Toes' share of the foot mass: toes_r 0.2166 kg of talus 0.1 + calcn 1.25 + toes 0.2166 kg in
# shared/external/opensim-models/gait10dof18musc.osim (the gait2392 lineage of Delp et al. 1990).
TOES_MASS_FRACTION = 0.2166 / (0.1 + 1.25 + 0.2166)

# Davis, Ounpuu, Tyburski & Gage (1991), Hum Mov Sci 10:575-587, the Plug-in-Gait hip joint centre regression:
# lateral offset of the HJC from the pelvis midline = d_ASIS/2 - C sin(theta), C = 0.115 leg_length - 0.0153 m,
# theta = 0.5 rad.
DAVIS_THETA_RAD = 0.5
DAVIS_C_SLOPE = 0.115
DAVIS_C_OFFSET_M = 0.0153

# Defaults used only when a width is not measured. No population table for them was available to us
# (shared/notes): they are the Subject #8 (Zaman et al. 2021, Table 2) measurements divided by his 1.82 m stature,
# so they scale a measured person's proportions to a new stature. Give the measurement to override them.
DEFAULT_WIDTH_PER_H = {
    "leg_length_m": 0.8128 / 1.82,
    "knee_width_m": 0.11 / 1.82,
    "ankle_width_m": 0.068 / 1.82,
    "elbow_width_m": 0.09 / 1.82,
    "wrist_width_m": 0.059 / 1.82,
    "hand_thickness_m": 0.033 / 1.82,
    "shoulder_offset_m": 0.053 / 1.82,
    "inter_asis_m": 0.245 / 1.82,
}


@dataclass(frozen=True)
class Segment:
    """Inertial parameters of one body segment (one side for paired segments).

    Attributes:
        name: Segment name (``thigh``, ``upper_trunk``, ...).
        source: Table row the numbers come from.
        length_m: Segment length [m].
        mass_kg: Segment mass [kg].
        com_m: Centre of mass in the segment frame [m] (origin at the proximal joint, world-parallel axes).
        inertia_kgm2: Inertia about the CoM in segment axes, (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) [kg·m²].
    """

    name: str
    source: str
    length_m: float
    mass_kg: float
    com_m: Vec3
    inertia_kgm2: Inertia6


@dataclass(frozen=True)
class Landmarks:
    """Joint centres and foot points in the neutral standing posture (world frame, metres).

    Heights are above the floor; ``*_half_width_m`` is the lateral distance from the mid-sagittal plane; foot
    points are anterior distances from the ankle joint centre.
    """

    ankle_z: float
    knee_z: float
    hip_z: float
    lumbar_z: float  # L5/S1 model joint: top of de Leva's lower trunk (omphalion level)
    thoracic_z: float  # T12/L1 model joint: top of the middle trunk (xiphoid level)
    shoulder_z: float
    suprasternale_z: float
    cervicale_z: float
    vertex_z: float
    hip_half_width_m: float
    shoulder_half_width_m: float
    foot_length_m: float
    foot_width_m: float
    heel_x: float
    mtp_x: float
    toe_x: float
    mtp_z: float
    grip_offset_m: float  # palmar offset of the grip point from the hand's long axis
    knee_width_m: float
    ankle_width_m: float
    elbow_width_m: float
    wrist_width_m: float


@dataclass(frozen=True)
class SegmentTable:
    """All segments and landmarks of one subject."""

    subject: Subject
    segments: dict[str, Segment]
    landmarks: Landmarks

    def total_mass_kg(self) -> float:
        """Whole-body mass [kg]: the unpaired segments once, the paired ones twice."""
        return sum(s.mass_kg * (1 if k in UNPAIRED else 2) for k, s in self.segments.items())

    def to_dict(self) -> dict[str, object]:
        """JSON-ready dictionary of the table (used for ``subject.json``)."""
        return {
            "subject": self.subject.to_dict(),
            "frame": "x anterior, y left, z up; origin on the floor between the ankles; standing neutral posture",
            "segments": {k: {**asdict(s), "paired": k not in UNPAIRED} for k, s in self.segments.items()},
            "landmarks": asdict(self.landmarks),
            "total_mass_kg": self.total_mass_kg(),
        }


UNPAIRED = ("head_neck", "upper_trunk", "middle_trunk", "lower_trunk")


def _width(subject: Subject, key: str) -> float:
    value = getattr(subject, key)
    return float(value) if value is not None else DEFAULT_WIDTH_PER_H[key] * subject.stature_m


def _radii_inertia(mass: float, length: float, r: deleva.DeLevaRow, long_axis: str = "z") -> Inertia6:
    """Principal moments [kg·m²] from de Leva radii [% of length]."""
    i_sag = mass * (r.r_sag_pct / 100 * length) ** 2
    i_trans = mass * (r.r_trans_pct / 100 * length) ** 2
    i_long = mass * (r.r_long_pct / 100 * length) ** 2
    if long_axis == "z":  # upright segment: AP axis x, ML axis y, long axis z
        return (i_sag, i_trans, i_long, 0.0, 0.0, 0.0)
    # foot: long axis x (heel to toe), ML axis y, the remaining (vertical) axis takes the sagittal radius
    return (i_long, i_trans, i_sag, 0.0, 0.0, 0.0)


def segment_table(subject: Subject) -> SegmentTable:
    """Derive every segment and landmark of ``subject`` from de Leva (1996) and the cited proportions."""
    sex, height, body_mass = subject.sex, subject.stature_m, subject.mass_kg
    mass_sum_pct = sum(
        deleva.row(k, sex).mass_pct * (1 if k in UNPAIRED else 2)
        for k in ("head_neck", "upper_trunk", "middle_trunk", "lower_trunk")
        + ("upper_arm", "forearm", "hand", "thigh", "shank", "foot")
    )
    # de Leva's masses add up to 100.00 % (male) and 99.99 % (female); normalise so the model mass is exact.
    mass_scale = body_mass / mass_sum_pct

    def length(key: str) -> float:
        return deleva.length_m(key, sex, height)

    def seg(key: str, com_from_origin_m: Vec3, long_axis: str = "z") -> Segment:
        r = deleva.row(key, sex)
        m = r.mass_pct * mass_scale
        L = length(key)
        return Segment(
            key, f"de Leva 1996 Table 4, {key} ({r.endpoints})", L, m, com_from_origin_m,
            _radii_inertia(m, L, r, long_axis),
        )

    def com_pct(key: str) -> float:
        return deleva.row(key, sex).com_pct / 100

    l_head, l_upt, l_mpt, l_lpt = (length(k) for k in ("head_neck", "upper_trunk", "middle_trunk", "lower_trunk"))
    l_ua, l_fa, l_hand, l_thigh, l_shank, l_foot = (
        length(k) for k in ("upper_arm", "forearm", "hand", "thigh", "shank", "foot")
    )
    segments = {
        # Trunk pieces: origin at the lower end; de Leva measures their CoM from the upper (cranial) end.
        "head_neck": seg("head_neck", (0.0, 0.0, (1 - com_pct("head_neck")) * l_head)),
        "upper_trunk": seg("upper_trunk", (0.0, 0.0, (1 - com_pct("upper_trunk")) * l_upt)),
        "middle_trunk": seg("middle_trunk", (0.0, 0.0, (1 - com_pct("middle_trunk")) * l_mpt)),
        "lower_trunk": seg("lower_trunk", (0.0, 0.0, (1 - com_pct("lower_trunk")) * l_lpt)),
        # Limbs: origin at the proximal joint, hanging down.
        "upper_arm": seg("upper_arm", (0.0, 0.0, -com_pct("upper_arm") * l_ua)),
        "forearm": seg("forearm", (0.0, 0.0, -com_pct("forearm") * l_fa)),
        "hand": seg("hand", (0.0, 0.0, -com_pct("hand") * l_hand)),
        "thigh": seg("thigh", (0.0, 0.0, -com_pct("thigh") * l_thigh)),
        "shank": seg("shank", (0.0, 0.0, -com_pct("shank") * l_shank)),
    }
    ankle_z = ANKLE_HEIGHT_PER_H * height
    heel_x = -ANKLE_FROM_HEEL_PER_FOOT * l_foot
    # Foot CoM: de Leva gives it along the heel-toe line; its height is taken as half the malleolus height
    # (judgement: the heel-toe line lies on the floor, the foot's mass above it).
    foot_com = (heel_x + com_pct("foot") * l_foot, 0.0, -0.5 * ankle_z)
    # The model's foot is two bodies (rear foot and toes, joined at the MTP joint) that keep de Leva's whole foot.
    segments.update(_split_foot(seg("foot", foot_com, long_axis="x"), heel_x, l_foot, ankle_z, height))

    knee_z = ankle_z + l_shank
    hip_z = knee_z + l_thigh
    lumbar_z = hip_z + l_lpt
    thoracic_z = lumbar_z + l_mpt
    leg_length = _width(subject, "leg_length_m")
    inter_asis = _width(subject, "inter_asis_m")
    davis_c = DAVIS_C_SLOPE * leg_length - DAVIS_C_OFFSET_M

    landmarks = Landmarks(
        ankle_z=ankle_z,
        knee_z=knee_z,
        hip_z=hip_z,
        lumbar_z=lumbar_z,
        thoracic_z=thoracic_z,
        shoulder_z=hip_z + length("trunk_mids"),
        suprasternale_z=thoracic_z + l_upt,
        cervicale_z=hip_z + length("trunk_cerv"),
        vertex_z=hip_z + length("trunk_cerv") + l_head,
        hip_half_width_m=inter_asis / 2 - davis_c * math.sin(DAVIS_THETA_RAD),
        shoulder_half_width_m=CHEST_CENTRE_TO_SHOULDER_PER_H * height - _width(subject, "shoulder_offset_m"),
        foot_length_m=l_foot,
        foot_width_m=FOOT_BREADTH_PER_H * height,
        heel_x=heel_x,
        mtp_x=heel_x + MTP_FROM_HEEL_PER_FOOT * l_foot,
        toe_x=heel_x + l_foot,
        mtp_z=ankle_z - MTP_BELOW_ANKLE_PER_H * height,
        grip_offset_m=_width(subject, "hand_thickness_m") / 2,
        knee_width_m=_width(subject, "knee_width_m"),
        ankle_width_m=_width(subject, "ankle_width_m"),
        elbow_width_m=_width(subject, "elbow_width_m"),
        wrist_width_m=_width(subject, "wrist_width_m"),
    )
    return SegmentTable(subject, segments, landmarks)


def _tensor(i6: Inertia6) -> np.ndarray:
    ixx, iyy, izz, ixy, ixz, iyz = i6
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


def _six(t: np.ndarray) -> Inertia6:
    return (float(t[0, 0]), float(t[1, 1]), float(t[2, 2]), float(t[0, 1]), float(t[0, 2]), float(t[1, 2]))


def _shift(mass: float, d: np.ndarray) -> np.ndarray:
    """Parallel-axis term m (|d|² E - d dᵀ) [kg·m²] for a CoM offset ``d`` [m]."""
    d = [float(v) for v in d]  # |d|² in Python floats: a BLAS dot's rounding follows the CPU's kernel
    return mass * ((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) * np.eye(3) - np.outer(d, d))


def _split_foot(foot: Segment, heel_x: float, l_foot: float, ankle_z: float, height: float) -> dict[str, Segment]:
    """Split de Leva's foot into a rear foot (heel to MTP) and toes that together keep its mass, CoM and inertia.

    The toes take ``TOES_MASS_FRACTION`` of the mass, with their CoM halfway between the MTP joint and the toe tip
    and the inertia of a uniform slab (toe length x foot breadth x twice the MTP height); the rear foot takes the
    rest, its inertia chosen so that the two bodies together have exactly the whole-foot inertia tensor about the
    whole-foot CoM (with the foot-frame origin at the ankle joint centre).
    """
    m_toes = TOES_MASS_FRACTION * foot.mass_kg
    m_rear = foot.mass_kg - m_toes
    mtp_x = heel_x + MTP_FROM_HEEL_PER_FOOT * l_foot
    l_toes = (1 - MTP_FROM_HEEL_PER_FOOT) * l_foot
    mtp_z_rel = -MTP_BELOW_ANKLE_PER_H * height  # MTP joint relative to the ankle JC [m]
    thick = 2 * (ankle_z + mtp_z_rel)  # [m]
    width = FOOT_BREADTH_PER_H * height  # [m]
    c_foot = np.array(foot.com_m)
    c_toes = np.array([mtp_x + l_toes / 2, 0.0, mtp_z_rel])
    c_rear = (foot.mass_kg * c_foot - m_toes * c_toes) / m_rear
    i_toes = np.diag([
        m_toes * (width**2 + thick**2) / 12,
        m_toes * (l_toes**2 + thick**2) / 12,
        m_toes * (l_toes**2 + width**2) / 12,
    ])
    i_rear = _tensor(foot.inertia_kgm2) - i_toes - _shift(m_toes, c_toes - c_foot) - _shift(m_rear, c_rear - c_foot)
    if np.linalg.eigvalsh(i_rear).min() <= 0:  # cannot happen for de Leva's radii; guard against edits
        raise ValueError("rear-foot inertia is not positive definite")
    toes_com_in_toes = (l_toes / 2, 0.0, 0.0)  # the toes frame has its origin at the MTP joint
    return {
        "rear_foot": Segment("rear_foot", foot.source + ", heel-to-MTP part", MTP_FROM_HEEL_PER_FOOT * l_foot,
                             m_rear, tuple(float(c) for c in c_rear), _six(i_rear)),  # type: ignore[arg-type]
        "toes": Segment("toes", foot.source + ", MTP-to-toe-tip part", l_toes, m_toes, toes_com_in_toes,
                        _six(i_toes)),
    }
