"""Published strength data, with the source next to every number.

Research note: ``shared/notes/anthropometry_strength.md`` (§2, §7); tags there say how each number was verified.

Anderson, Madigan & Nussbaum (2007), J Biomech 40(14):3105-3113, Table 3 (via RBDL ``Millard2016TorqueMuscle.cc``,
VERIFIED-CODE): C1 is peak isometric torque normalised by body weight x height; C2 [1/rad], C3 [rad] the cosine
angle term; C4, C5 [rad/s] the velocities where torque falls to 75 % and 50 %; C6 the eccentric multiplier.
Angle conventions (inferred in the note): hip 0 = neutral, flexion +; knee 0 = full extension, flexion +; ankle
0 = neutral, dorsiflexion +. These are liftpin's conventions too.

Spine, shoulder and elbow flexion/extension (``SHAPED``): the normalised angle and velocity shapes of Millard et
al. (2019) scaled to cited population values (divided by the shape at the angle where each value was measured),
with the population's spread for the z-score. Other exertions (``ISOMETRIC``): an angle-independent isometric
peak with a Hill velocity curve.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class AndersonRow:
    """One row of Anderson et al. (2007) Table 3: mean C1..C6 and the SD of C1."""

    c1: float
    c2: float
    c3: float
    c4: float
    c5: float
    c6: float
    sd_c1: float


# (joint exertion, sex, age group) -> row. Age groups: "young" 18-25, "middle" 55-65, "older" > 65 years.
ANDERSON_2007: dict[tuple[str, str, str], AndersonRow] = {
    ("hip_extension", "male", "young"): AndersonRow(0.161, 0.958, 0.932, 1.578, 3.190, 0.242, 0.049),
    ("hip_extension", "female", "young"): AndersonRow(0.181, 0.697, 1.242, 1.567, 3.164, 0.164, 0.047),
    ("hip_extension", "male", "middle"): AndersonRow(0.171, 0.922, 1.176, 1.601, 3.236, 0.320, 0.043),
    ("hip_extension", "female", "middle"): AndersonRow(0.140, 0.830, 1.241, 1.444, 2.919, 0.317, 0.032),
    ("hip_extension", "male", "older"): AndersonRow(0.144, 0.896, 1.125, 1.561, 3.152, 0.477, 0.039),
    ("hip_extension", "female", "older"): AndersonRow(0.138, 0.707, 1.542, 1.613, 3.256, 0.360, 0.003),
    ("hip_flexion", "male", "young"): AndersonRow(0.113, 0.738, -0.214, 2.095, 4.267, 0.218, 0.025),
    ("hip_flexion", "female", "young"): AndersonRow(0.127, 0.650, -0.350, 2.136, 4.349, 0.156, 0.033),
    ("hip_flexion", "male", "middle"): AndersonRow(0.107, 0.712, -0.192, 2.038, 4.145, 0.206, 0.020),
    ("hip_flexion", "female", "middle"): AndersonRow(0.091, 0.812, -0.196, 2.145, 4.366, 0.186, 0.016),
    ("hip_flexion", "male", "older"): AndersonRow(0.101, 0.762, -0.269, 1.875, 3.819, 0.296, 0.025),
    ("hip_flexion", "female", "older"): AndersonRow(0.081, 0.625, -0.422, 2.084, 4.245, 0.196, 0.008),
    ("knee_extension", "male", "young"): AndersonRow(0.163, 1.258, 1.133, 1.517, 3.952, 0.095, 0.040),
    ("knee_extension", "female", "young"): AndersonRow(0.159, 1.187, 1.274, 1.393, 3.623, 0.173, 0.028),
    ("knee_extension", "male", "middle"): AndersonRow(0.156, 1.225, 1.173, 1.518, 3.954, 0.266, 0.031),
    ("knee_extension", "female", "middle"): AndersonRow(0.128, 1.286, 1.141, 1.332, 3.469, 0.233, 0.016),
    ("knee_extension", "male", "older"): AndersonRow(0.137, 1.310, 1.067, 1.141, 3.152, 0.386, 0.017),
    ("knee_extension", "female", "older"): AndersonRow(0.124, 1.347, 1.140, 1.066, 2.855, 0.464, 0.018),
    ("knee_flexion", "male", "young"): AndersonRow(0.087, 0.869, 0.522, 2.008, 5.233, 0.304, 0.015),
    ("knee_flexion", "female", "young"): AndersonRow(0.080, 0.873, 0.635, 1.698, 4.412, 0.175, 0.015),
    ("knee_flexion", "male", "middle"): AndersonRow(0.081, 0.986, 0.523, 1.830, 4.777, 0.230, 0.017),
    ("knee_flexion", "female", "middle"): AndersonRow(0.060, 0.967, 0.402, 1.693, 4.410, 0.349, 0.015),
    ("knee_flexion", "male", "older"): AndersonRow(0.069, 0.838, 0.437, 1.718, 4.476, 0.414, 0.022),
    ("knee_flexion", "female", "older"): AndersonRow(0.060, 0.897, 0.445, 1.121, 2.922, 0.389, 0.005),
    ("ankle_plantarflexion", "male", "young"): AndersonRow(0.095, 1.391, 0.408, 0.987, 3.558, 0.295, 0.022),
    ("ankle_plantarflexion", "female", "young"): AndersonRow(0.104, 1.399, 0.424, 0.862, 3.109, 0.189, 0.034),
    ("ankle_plantarflexion", "male", "middle"): AndersonRow(0.114, 1.444, 0.551, 0.593, 2.128, 0.350, 0.029),
    ("ankle_plantarflexion", "female", "middle"): AndersonRow(0.093, 1.504, 0.381, 0.860, 3.126, 0.349, 0.026),
    ("ankle_plantarflexion", "male", "older"): AndersonRow(0.106, 1.465, 0.498, 0.490, 1.767, 0.571, 0.035),
    ("ankle_plantarflexion", "female", "older"): AndersonRow(0.125, 1.299, 0.580, 0.587, 1.819, 0.348, 0.006),
    ("ankle_dorsiflexion", "male", "young"): AndersonRow(0.033, 1.510, -0.187, 0.699, 1.940, 0.828, 0.005),
    ("ankle_dorsiflexion", "female", "young"): AndersonRow(0.027, 1.079, -0.302, 0.864, 2.399, 0.771, 0.006),
    ("ankle_dorsiflexion", "male", "middle"): AndersonRow(0.028, 1.293, -0.284, 0.634, 1.759, 0.999, 0.005),
    ("ankle_dorsiflexion", "female", "middle"): AndersonRow(0.024, 1.308, -0.254, 0.596, 1.654, 1.006, 0.002),
    ("ankle_dorsiflexion", "male", "older"): AndersonRow(0.029, 1.419, -0.174, 0.561, 1.558, 1.198, 0.002),
    ("ankle_dorsiflexion", "female", "older"): AndersonRow(0.022, 1.096, -0.369, 0.458, 1.242, 1.401, 0.003),
}


@dataclass(frozen=True)
class IsometricRow:
    """Peak isometric torque mean and SD [N·m] and the Hill ω0 [rad/s] for one exertion and sex."""

    mean: float
    sd: float
    omega0: float
    source: str


# Exertions with no angle-velocity surface in hand: a constant-in-angle peak with a Hill velocity curve. Spine,
# shoulder and elbow flexion/extension are no longer here: they have angle shapes (SHAPED below).
ISOMETRIC: dict[tuple[str, str], IsometricRow] = {
    # Goldmann & Brueggemann (2012), J Anat 221(2):187-194, toe flexor MVIC about the MPJ of 20 men, "moments
    # ranged between 6.3 +- 2.6 Nm and 14.2 +- 5.8 Nm"; highest at 0-10 deg ankle dorsiflexion and 25-45 deg MPJ
    # dorsiflexion, lowest at 35 deg ankle plantarflexion and 0 deg MPJ dorsiflexion (abstract, VERIFIED-PAGE,
    # https://pmc.ncbi.nlm.nih.gov/articles/PMC3406365). A foot flat on the floor has the MPJ at 0 deg, where the
    # abstract gives only the lowest value (6.3, at 35 deg ankle plantarflexion): that value is used for the MTP
    # flexors (conservative; the value at 0 deg MPJ with a neutral ankle is not in the abstract). No extension data
    # found: the same value stands in for the toe extensors. No female data: the male values are used. omega0:
    # Anderson's ankle dorsiflexion value (stand-in).
    ("mtp_flexion", "male"): IsometricRow(6.3, 2.6, 17.3, "Goldmann & Brueggemann 2012, MPJ 0 deg (lowest)"),
    ("mtp_flexion", "female"): IsometricRow(6.3, 2.6, 17.3, "Goldmann & Brueggemann 2012, MPJ 0 deg (male data)"),
    ("mtp_extension", "male"): IsometricRow(6.3, 2.6, 17.3, "Goldmann & Brueggemann 2012 flexors (stand-in)"),
    ("mtp_extension", "female"): IsometricRow(6.3, 2.6, 17.3, "Goldmann & Brueggemann 2012 flexors (stand-in)"),
}
# The two ends of the toe-flexor range of Goldmann & Brueggemann (2012), mean and SD [N·m] of one foot:
# "flat" = MPJ at 0 deg (the foot flat on the floor), "dorsiflexed" = MPJ 25-45 deg dorsiflexed (heel raised).
MTP_FLEXOR_GOLDMANN_2012: dict[str, tuple[float, float]] = {"flat": (6.3, 2.6), "dorsiflexed": (14.2, 5.8)}


# Thelen (2003) generic Hill curvature A_f = 0.25 (research note §7.5c, VERIFIED-CODE, secondary).
HILL_CURVATURE = 0.25


@dataclass(frozen=True)
class ShapedRow:
    """A published normalised strength shape scaled to a cited population value (issue 11, item 3).

    Attributes:
        population_Nm: Population isometric torque [N·m] (mean or median, see ``source``).
        measured_at_rad: Joint angle [rad] (liftpin's convention) at which it was measured, or None when the
            angle is not known: the value is then read as the peak of the shape (the smallest peak it allows).
        cv: Coefficient of variation (SD / mean) of the population, for the z-score: T(z) = T·(1 + z·cv).
        gaussian: (θ0 [rad], σ [rad]) of the normalised angle shape exp(-(θ-θ0)²/(2σ²)), or None (no angle
            effect in the source shape).
        omega_max: Maximum concentric velocity [rad/s] of the Hill curve (1 - ω/ω_max)/(1 + ω/(k ω_max)).
        curvature: Hill curvature k.
        eccentric_plateau: Torque multiplier the eccentric branch rises to.
        source, spread_source, velocity_source: Citations of the value, of the spread and of the velocity shape.
    """

    population_Nm: float  # noqa: N815 (unit suffix)
    measured_at_rad: float | None
    cv: float
    gaussian: tuple[float, float] | None
    omega_max: float
    curvature: float
    eccentric_plateau: float
    source: str
    spread_source: str
    velocity_source: str


# Millard, Emonds, Harant & Mombaur (2019) J Biomech 89:11-20, "Gymnast whole body" torque-muscle generators
# (rbdl/rbdl addons/muscle/Millard2016TorqueMuscle.cc, table GymnastWholeBody; VERIFIED-CODE in
# shared/notes/strength_shapes.md §1 and anthropometry_strength.md §2.2): one elite male gymnast (Jackson 2010),
# elbow from Kentel et al. (2011), lumbar active curve from Raschke & Chaffin (1996). Columns used: angle at the
# peak θ0 [rad], Gaussian width σ [rad], ω_max [rad/s], tvEcc, tvHalf (torque at ω_max/2). Angles: shoulder 0 =
# arm at the side, + flexion; elbow 0 = straight, + flexion (inferred, as liftpin); lumbar 0 = upright, + flexion.
# The shape is a single subject's: only its normalised form is used, never its magnitude.
MILLARD_2019: dict[str, tuple[float, float, float, float, float]] = {
    # name: (θ0, σ, ω_max, tvEcc, tvHalf)
    "shoulder_flexion": (0.890118, 1.2898, 19.0764, 1.23011, 0.249656),
    "shoulder_extension": (2.14675, 1.83085, 16.249, 1.1, 0.250134),
    "elbow_flexion": (0.33, 3.62155, 18.1, 1.37223, 0.189909),
    "elbow_extension": (1.64319, 1.30795, 18.45, 1.31709, 0.189676),
    "spine_extension": (1.5506, 1.14543, 7.98695, 1.1, 0.150907),
    "spine_flexion": (0.0, 6.28319, 19.2310, 1.1, 0.150907),  # σ = 2π: no angle effect (Beimborn & Morrissey)
}


def hill_curvature_from_half_speed(tv_half: float) -> float:
    """k of the Hill curve (1 - x)/(1 + x/k) that passes through ``tv_half`` at x = ω/ω_max = 1/2 (DERIVED:
    k = tvHalf / (1 - 2 tvHalf)); Millard's curve has the same ω_max and the same value there."""
    return tv_half / (1.0 - 2.0 * tv_half)


def _millard(name: str, value: float, at_deg: float | None, cv: float, source: str, spread: str,
             elbow_omega0: float | None = None) -> ShapedRow:
    theta0, sigma, w_max, tv_ecc, tv_half = MILLARD_2019[name]
    gaussian = None if sigma > 6.0 else (theta0, sigma)
    if elbow_omega0 is None:
        w0, k = w_max, hill_curvature_from_half_speed(tv_half)
        vsrc = f"Millard 2019 gymnast: omega_max {w_max} rad/s, k = {k:.3f} from tvHalf {tv_half} (DERIVED)"
    else:
        w0, k = elbow_omega0, HILL_CURVATURE
        vsrc = (f"Hill fit (k = {HILL_CURVATURE}, Thelen 2003) to Frey-Law 2012's 60-300 deg/s means: "
                f"omega0 {elbow_omega0} rad/s (DERIVED in the research note §7.3)")
    at = None if at_deg is None else math.radians(at_deg)
    return ShapedRow(value, at, cv, gaussian, w0, k, tv_ecc, source, spread, vsrc)


# Population values, each with the angle where it was measured (liftpin's joint angle; in 3D lumbar and thoracic
# flexion are both evaluated at their summed angle and velocity, ``Spatial.strength_angle_of``, as are their
# bending and rotation) and its spread.
# - Lumbar: Pan et al. (2025) Eur J Med Res 30:471, isometric from neutral (0 deg), seated, pelvis fixed,
#   medians of 61 men (73.4 kg) and 61 women, 20-35 y: extension 118.1 / 88.1, flexion 87.3 / 56.9 N·m
#   (VERIFIED-CODE, secondary: auto-rpg joint-torques.ts; research note §7.4). The pelvis strap isolates the
#   lumbar extensors, the joint liftpin's spine stands for. Spread: Stockdale (2011) trunk "maximum peak torque"
#   SD/mean (VERIFIED-PAGE abstract): extension 52/328.5 = 0.16 (M), 58/197.5 = 0.29 (F); flexion
#   40.3/182 = 0.22 (M), 32/111.8 = 0.29 (F) (DERIVED).
#   Cross-check (DERIVED, not used): Pan's 118.1 at upright over the shape's 0.400 there gives a peak of 295 N·m
#   at 89 deg of flexion; Stockdale's maximum (angle not stated) is 328.5 N·m.
# - Shoulder flexion: "Dynamic shoulder flexion strength: for use in occupational risk analysis and clinical
#   assessment", Clin Biomech 1994 (26 men, 25 women; abstract VERIFIED-PAGE, https://discovery.researcher.life/
#   article/dynamic-shoulder-flexion-strength-for-use-in-occupational-risk-analysis-and-clinical-assessment/
#   b47a5faff0d03305b1b2502dd9eae97c): men static 68.6 N·m at 45 deg (also 89.9 at 0 deg, which the gymnast
#   shape does not reproduce: it gives 54 N·m at 0 deg from the 45 deg value, see the README); women "about
#   half": no number, so the Danneskiold-Samsoe et al. (2009) women/men ratio 30.0/63.0 (VERIFIED-CODE,
#   secondary) scales the male value (DERIVED). Spread: Aronis et al. (2025) shoulder flexion 77.2 +- 13.8 N·m,
#   CV 0.18 (VERIFIED-CODE, secondary; research note §7.4).
# - Shoulder extension: Danneskiold-Samsoe et al. (2009) 20-29 y means 91.9 / 43.5 N·m (VERIFIED-CODE,
#   secondary); the test angle is not in the note, so the value is read as the shape's peak (the smallest peak
#   consistent with it). Spread: Harbo et al. (2012) shoulder CV 0.20 (secondary; no extension SD found).
# - Elbow: Frey-Law et al. (2012) J Appl Biomech 28:726, isometric means at 65 deg of flexion, 30 men / 24 women:
#   flexion 63.0 / 32.0, extension 52.8 / 29.2 N·m (VERIFIED-CODE, secondary: auto-rpg force-velocity.ts; the
#   repo reads the first value of each row as the men's). Spread: Harbo et al. (2012) CV 0.27 (flexion), 0.21
#   (extension) (secondary). Velocity: Hill fits to Frey-Law's own isokinetic means (population data) instead
#   of the gymnast's curve.
_DS2009_FEMALE_TO_MALE_SHOULDER_FLEXION = 30.0 / 63.0
SHAPED: dict[tuple[str, str], ShapedRow] = {
    ("spine_extension", "male"): _millard("spine_extension", 118.1, 0.0, 52.0 / 328.5,
                                          "Pan 2025 median at 0 deg", "Stockdale 2011 CV (men)"),
    ("spine_extension", "female"): _millard("spine_extension", 88.1, 0.0, 58.0 / 197.5,
                                            "Pan 2025 median at 0 deg", "Stockdale 2011 CV (women)"),
    ("spine_flexion", "male"): _millard("spine_flexion", 87.3, 0.0, 40.3 / 182.0,
                                        "Pan 2025 median at 0 deg", "Stockdale 2011 CV (men)"),
    ("spine_flexion", "female"): _millard("spine_flexion", 56.9, 0.0, 32.0 / 111.8,
                                          "Pan 2025 median at 0 deg", "Stockdale 2011 CV (women)"),
    ("shoulder_flexion", "male"): _millard("shoulder_flexion", 68.6, 45.0, 13.8 / 77.2,
                                           "Clin Biomech 1994 static mean at 45 deg", "Aronis 2025 CV"),
    ("shoulder_flexion", "female"): _millard("shoulder_flexion", 68.6 * _DS2009_FEMALE_TO_MALE_SHOULDER_FLEXION,
                                             45.0, 13.8 / 77.2,
                                             "Clin Biomech 1994 men at 45 deg x DS2009 women/men", "Aronis 2025 CV"),
    ("shoulder_extension", "male"): _millard("shoulder_extension", 91.9, None, 0.20,
                                             "DS2009 mean (angle unknown: read as the peak)", "Harbo 2012 CV"),
    ("shoulder_extension", "female"): _millard("shoulder_extension", 43.5, None, 0.20,
                                               "DS2009 mean (angle unknown: read as the peak)", "Harbo 2012 CV"),
    ("elbow_flexion", "male"): _millard("elbow_flexion", 63.0, 65.0, 0.27, "Frey-Law 2012 mean at 65 deg",
                                        "Harbo 2012 CV", elbow_omega0=20.2),
    ("elbow_flexion", "female"): _millard("elbow_flexion", 32.0, 65.0, 0.27, "Frey-Law 2012 mean at 65 deg",
                                          "Harbo 2012 CV", elbow_omega0=22.0),
    ("elbow_extension", "male"): _millard("elbow_extension", 52.8, 65.0, 0.21, "Frey-Law 2012 mean at 65 deg",
                                          "Harbo 2012 CV", elbow_omega0=25.1),
    ("elbow_extension", "female"): _millard("elbow_extension", 29.2, 65.0, 0.21, "Frey-Law 2012 mean at 65 deg",
                                            "Harbo 2012 CV", elbow_omega0=26.7),
}


def shape_value(row: ShapedRow, theta_rad: float) -> float:
    """The normalised angle shape of ``row`` at ``theta_rad`` [rad] (1 at its peak)."""
    if row.gaussian is None:
        return 1.0
    theta0, sigma = row.gaussian
    return math.exp(-((theta_rad - theta0) ** 2) / (2.0 * sigma**2))


def shaped_peak_Nm(row: ShapedRow) -> float:  # noqa: N802 (unit suffix)
    """Peak of the shape [N·m] at z = 0: the population value divided by the shape at its measurement angle."""
    if row.measured_at_rad is None:
        return row.population_Nm
    return row.population_Nm / shape_value(row, row.measured_at_rad)


# Thelen (2003): eccentric slope = 2 x concentric slope at rest (research note §7.5c, VERIFIED-CODE, secondary).
ECCENTRIC_SLOPE_RATIO = 2.0
# Eccentric plateau: RBDL's Anderson-based curves use 1.1 + 0.2 C6 (Millard, VERIFIED-CODE); for the other
# exertions the middle of the 1.1-1.3 range of voluntary eccentric ceilings in the note (judgement).
GENERIC_ECCENTRIC_PLATEAU = 1.2
# Smoothing (judgement, for differentiability): the angle factor never drops below 10 % of the peak, and the
# concentric factor is floored softly at 0.
ANGLE_FLOOR = 0.10

# ---------------------------------------------------------------------------------------------------------------
# The 3D model's other DOFs (isometric means, angle-independent, Hill velocity curve). Sources, research note §7.4:
# - Danneskiold-Samsoe et al. (2009), 20-29 y, means only (VERIFIED-CODE, secondary: auto-rpg joint-torques.ts):
#   hip abduction 185 / 114, adduction 217 / 124, internal rotation 72.7 / 40.6, external rotation 49.7 / 36.6;
#   shoulder abduction 60.2 / 30.9, adduction 89.6 / 42.0, internal rotation 59.4 / 26.3, external rotation
#   35.9 / 19.4 N·m (men / women).
# - Trunk lateral bending: Pan et al. (2025), Eur J Med Res 30:471, medians (secondary): right 63.2 / 46.2,
#   left 71.3 / 49.5 N·m. Trunk rotation: Stockdale (2011) mean (SD): right 71.6 (20) / 43 (14), left 71 (24) /
#   43 (17) N·m.
# - Wrist and forearm: the RBDL "gymnast" set (one elite male subject; Millard, VERIFIED-CODE): flexion 39.2,
#   extension 15.6, ulnar deviation 31.4, radial deviation 23.8, pronation 13.0, supination 13.5 N·m, with its
#   maximum velocities as omega0. No female data: the male values are used for both.
# Where no SD was published, SD = 0.277 x mean, the global coefficient of variation of the Arm Force Field
# (La Delfa & Potvin; VERIFIED-CODE). omega0: the RBDL gymnast maximum velocity of the closest exertion (shoulder
# 18 rad/s, wrist 18-36 rad/s); for hip ab/adduction and rotation and for the trunk, the Anderson hip-extension
# value (6.5 rad/s) and the RBDL lumbar values (8.0 / 19.2 rad/s) as stand-ins.
# Subtalar inversion/eversion: no data found; the subtalar DOF has no strength limit (reported by the model).
AFF_CV = 0.277


def _iso(mean: float, omega0: float, source: str, sd: float | None = None) -> IsometricRow:
    return IsometricRow(mean, AFF_CV * mean if sd is None else sd, omega0, source)


ISOMETRIC_3D: dict[tuple[str, str], IsometricRow] = {
    ("hip_abduction", "male"): _iso(185.0, 6.52, "DS2009; CV AFF"),
    ("hip_abduction", "female"): _iso(114.0, 6.52, "DS2009; CV AFF"),
    ("hip_adduction", "male"): _iso(217.0, 6.52, "DS2009; CV AFF"),
    ("hip_adduction", "female"): _iso(124.0, 6.52, "DS2009; CV AFF"),
    ("hip_internal_rotation", "male"): _iso(72.7, 6.52, "DS2009; CV AFF"),
    ("hip_internal_rotation", "female"): _iso(40.6, 6.52, "DS2009; CV AFF"),
    ("hip_external_rotation", "male"): _iso(49.7, 6.52, "DS2009; CV AFF"),
    ("hip_external_rotation", "female"): _iso(36.6, 6.52, "DS2009; CV AFF"),
    ("shoulder_abduction", "male"): _iso(60.2, 18.0, "DS2009; SD Harbo 2012 (CV 0.20)", 0.20 * 60.2),
    ("shoulder_abduction", "female"): _iso(30.9, 18.0, "DS2009; SD Harbo 2012 (CV 0.20)", 0.20 * 30.9),
    ("shoulder_adduction", "male"): _iso(89.6, 18.05, "DS2009; SD Harbo 2012 (CV 0.21)", 0.21 * 89.6),
    ("shoulder_adduction", "female"): _iso(42.0, 18.05, "DS2009; SD Harbo 2012 (CV 0.21)", 0.21 * 42.0),
    ("shoulder_internal_rotation", "male"): _iso(59.4, 19.47, "DS2009; CV AFF"),
    ("shoulder_internal_rotation", "female"): _iso(26.3, 19.47, "DS2009; CV AFF"),
    ("shoulder_external_rotation", "male"): _iso(35.9, 18.0, "DS2009; CV AFF"),
    ("shoulder_external_rotation", "female"): _iso(19.4, 18.0, "DS2009; CV AFF"),
    ("trunk_bending_left", "male"): _iso(71.3, 19.2310, "Pan 2025 median; CV AFF"),
    ("trunk_bending_left", "female"): _iso(49.5, 19.2310, "Pan 2025 median; CV AFF"),
    ("trunk_bending_right", "male"): _iso(63.2, 19.2310, "Pan 2025 median; CV AFF"),
    ("trunk_bending_right", "female"): _iso(46.2, 19.2310, "Pan 2025 median; CV AFF"),
    ("trunk_rotation_left", "male"): _iso(71.0, 7.98695, "Stockdale 2011", 24.0),
    ("trunk_rotation_left", "female"): _iso(43.0, 7.98695, "Stockdale 2011", 17.0),
    ("trunk_rotation_right", "male"): _iso(71.6, 7.98695, "Stockdale 2011", 20.0),
    ("trunk_rotation_right", "female"): _iso(43.0, 7.98695, "Stockdale 2011", 14.0),
    ("wrist_flexion", "male"): _iso(39.2252, 36.3901, "RBDL gymnast; CV AFF"),
    ("wrist_extension", "male"): _iso(15.5653, 36.5472, "RBDL gymnast; CV AFF"),
    ("wrist_ulnar_deviation", "male"): _iso(31.4217, 18.02, "RBDL gymnast; CV AFF"),
    ("wrist_radial_deviation", "male"): _iso(23.8345, 21.77, "RBDL gymnast; CV AFF"),
    ("forearm_pronation", "male"): _iso(12.976, 27.88, "RBDL gymnast; CV AFF"),
    ("forearm_supination", "male"): _iso(13.5361, 35.45, "RBDL gymnast; CV AFF"),
}
for _name in ("wrist_flexion", "wrist_extension", "wrist_ulnar_deviation", "wrist_radial_deviation",
              "forearm_pronation", "forearm_supination"):
    _row = ISOMETRIC_3D[(_name, "male")]
    ISOMETRIC_3D[(_name, "female")] = IsometricRow(_row.mean, _row.sd, _row.omega0, _row.source + " (male data)")
ISOMETRIC.update(ISOMETRIC_3D)
