"""A lifting task (box, start and end locations, table, feet, motion bounds, objective, solver options), read
from a pipeline TOML file. Units: metres, newtons, seconds; x forward from the ankle joint centres, z up from the
floor. Each section is a frozen, strictly typed dataclass (:mod:`liftpin.config`): every key has a declared type
and range in its annotation, an unknown key is an error, and cross-field checks run on construction (also on
``dataclasses.replace``). Files named by a pipeline (``study.subject``, ``[experiment]`` data) are resolved
against the pipeline's folder when it is read, and must exist.

Geometry conventions: ``box_x_m`` is the horizontal position of the box centre; the hands hold the box at the
middle of its two side faces, ``grip_above_bottom_m`` above its bottom (fingers under the box), so that in 2D the
grip point lies under the box centre.
"""

import json
import math
from dataclasses import field
from pathlib import Path
from typing import Annotated, Literal

from pydantic import BeforeValidator

from liftpin.config import (
    Names,
    check_order,
    config_dataclass,
    from_table,
    integer,
    is_file,
    number,
    numbers,
    pair,
    parse_toml,
    read_text,
    read_toml,
)
from liftpin.exceptions import InputFileError, InvalidFieldError, UnknownNameError, shorten, shorten_path
from liftpin.outputs import safe_file_name
from liftpin.skeletons import SKELETONS

OBJECTIVES = ("max_weight", "min_effort")
EFFORTS = ("range", "strength")
STRENGTHS = ("dynamic", "constant")
END_ON_TABLE_TOL_M = 1e-3  # [m] the end box's bottom within 1 mm of the table top (it rests on the table)
STAND_UP_TIME_BOUNDS_S = (0.5, 3.0)  # [s] the default range of a free standing-up time (motion.stand_up)


@config_dataclass()
class Box:
    """Box size [m]: ``depth_m`` front-to-back (sagittal), ``width_m`` between the hands, ``height_m``."""

    depth_m: number(0.0, 2.0, open_lo=True) = 0.35
    width_m: number(0.0, 2.0, open_lo=True) = 0.65
    height_m: number(0.0, 2.0, open_lo=True) = 0.15
    grip_above_bottom_m: number(0.0, 2.0) = 0.02

    def __post_init__(self) -> None:
        if self.grip_above_bottom_m > self.height_m:
            raise InvalidFieldError("grip_above_bottom_m", self.grip_above_bottom_m,
                                    f"a finite number in [0.0, height_m = {self.height_m}] m (a grip on the box)")


@config_dataclass()
class Location:
    """A box position: centre ``box_x_m`` forward of the ankles, bottom ``box_bottom_z_m`` above the floor."""

    box_x_m: number(-1.0, 1.5)
    box_bottom_z_m: number(0.0, 2.2)


@config_dataclass()
class Table:
    """Where the lift ends. ``kind = "table"`` (default): on a table or shelf with front edge ``edge_x_m`` and top
    height ``height_m`` (both required); the box ends resting on it and clears its edge on the way. ``kind =
    "none"``: no table (a floor-to-knuckle lift of the NIOSH and Liberty Mutual tables): the box ends held in the
    hands, at rest, at ``[end]`` (centre x, bottom z); ``edge_x_m`` and ``height_m`` must then be absent."""

    kind: Literal["table", "none"] = "table"
    edge_x_m: number(-1.0, 1.5) | None = None
    height_m: number(0.0, 2.2, open_lo=True) | None = None

    def __post_init__(self) -> None:
        for key in ("edge_x_m", "height_m"):
            value = getattr(self, key)
            if self.kind == "table" and value is None:
                raise InvalidFieldError(key, None, "a value (required for kind = 'table'; use kind = 'none' for a "
                                        "lift that ends held in the hands)")
            if self.kind == "none" and value is not None:
                raise InvalidFieldError(key, value, "no value with kind = 'none' (there is no table)")


@config_dataclass()
class Feet:
    """Foot contact: Coulomb ``friction`` coefficient; ``min_normal_force_N`` per foot (no pulling on the floor);
    ``stance_width_m`` between the ankle joint centres (3D)."""

    friction: number(0.0, 2.0, open_lo=True) = 0.5  # shoe-floor static COF 0.5: the slip threshold (ANSI A1264.2)
    min_normal_force_N: number(0.0, 1000.0) = 10.0  # noqa: N815
    stance_width_m: number(0.05, 1.0) | None = None


@config_dataclass()
class Motion:
    """Lift time and box weight: fixed values or bounds of the design variables.

    ``lift_time_s`` fixes the lift time (inside ``lift_time_bounds_s``); ``box_weight_N`` is the fixed weight of
    a ``min_effort`` task (a ``max_weight`` task finds the weight within ``weight_bounds_N``).
    ``start_posture_rad`` / ``end_posture_rad`` optionally fix joint angles [rad] of the start and end postures
    (joint name = angle; 2D independent joints, within their ranges); unnamed joints stay free, as the postures
    otherwise are (only the box location is imposed).

    ``hold_end_s`` [s] (a lift that ends held in the hands, ``table.kind = "none"``): after the lift the box is
    held at rest in the end posture for this long, and the static effort of that posture over it is added to the
    effort of the lift (``∫₀ᵀ effort dt + hold_end_s · effort(T)``, in both objectives). 0 (default): the effort of
    the lift alone, as in Ayoub (1998) Eq. 1 and Eq. 9 of Zaman et al. (2021), where the end posture costs
    nothing beyond t = T.

    ``end_posture`` (a lift that ends held in the hands, ``table.kind = "none"``, ``min_effort``): ``"free"``
    (default) leaves the end posture to the objective; ``"least_static_effort"`` makes it the posture of least
    static effort that holds the box at its end place within every node constraint (with the angles of
    ``end_posture_rad``, if any): the limit of an ever longer ``hold_end_s``, where the holding outweighs the lift,
    and the posture the body would hold the box in. It is found before the lift (``liftpin.static_ends``) and
    fixes the end.

    ``stand_up`` (a lift that ends on a table, ``table.kind = "table"``): after the set-down at t = T the hands
    release the box and the body stands up, in ``stand_up_time_s`` [s] (fixed) or a free time within
    ``stand_up_time_bounds_s`` [s], to upright standing: the legs, pelvis and trunk at the model's neutral
    posture (every rotation 0), arms free. That return is a second phase with its own spline and node grid
    (:mod:`liftpin.problem.stand_up`): it holds strength, foot contact and balance, carries no load, and its
    effort is added to the lift's (``∫₀ᵀ effort dt + ∫ effort dt`` over the return, in both objectives), so the
    set-down posture pays for the standing up it leaves. ``False`` (default): Eq. 9 of Zaman et al. (2021) and
    Ayoub (1998) Eq. 1, where nothing after t = T is costed.

    ``end_range_margin_deg`` [deg] keeps every revolute spline joint of the flavour (the independent joints, the
    pelvis rotations included; not the pelvis translations, nor an eliminated joint such as the sagittal10 pelvis
    tilt) at least this far inside its range at t = T: a task demand ("no joint at the end of its range at the
    set-down"), which the joints it holds report as forced by the task. 0 (default): the ranges themselves. It
    must be less than half the narrowest of those ranges (44.1° in sagittal10, 10° in full40, whose thoracic
    bending spans 20°); an angle of ``end_posture_rad`` must respect it, and the least-static-effort end
    (``end_posture``) is sought within it. ``end_range_margin_joints`` (joint names; default empty: all of them)
    holds only the joints named (e.g. ``["spine_flexion"]``: the spine off its limit at the set-down, every other
    joint free to its range); each must be a joint the margin can hold, the narrowest-range rule applies to the
    joints named, and it needs ``end_range_margin_deg`` > 0."""

    lift_time_s: number(0.1, 10.0) | None = None
    lift_time_bounds_s: pair(0.1, 10.0) = (0.5, 3.0)
    box_weight_N: number(0.0, 5000.0) | None = None  # noqa: N815
    weight_bounds_N: pair(0.0, 5000.0) = (0.0, 1500.0)  # noqa: N815
    start_posture_rad: dict[str, number(-2 * math.pi, 2 * math.pi)] = field(default_factory=dict)
    end_posture_rad: dict[str, number(-2 * math.pi, 2 * math.pi)] = field(default_factory=dict)
    hold_end_s: number(0.0, 600.0) = 0.0
    end_posture: Literal["free", "least_static_effort"] = "free"
    stand_up: bool = False
    end_range_margin_deg: number(0.0, 45.0) = 0.0
    end_range_margin_joints: Names = ()
    stand_up_time_s: number(0.1, 10.0) | None = None
    stand_up_time_bounds_s: pair(0.1, 10.0) = STAND_UP_TIME_BOUNDS_S

    def __post_init__(self) -> None:
        check_order("lift_time_bounds_s", self.lift_time_bounds_s, "s")
        check_order("stand_up_time_bounds_s", self.stand_up_time_bounds_s, "s")
        if not self.stand_up:
            for key, default in (("stand_up_time_s", None), ("stand_up_time_bounds_s", STAND_UP_TIME_BOUNDS_S)):
                if getattr(self, key) != default:
                    raise InvalidFieldError(key, getattr(self, key), "no value without stand_up = true (there is "
                                            "no standing up to time)")
        lo, hi = self.stand_up_time_bounds_s
        if self.stand_up_time_s is not None and not lo <= self.stand_up_time_s <= hi:
            raise InvalidFieldError("stand_up_time_s", self.stand_up_time_s,
                                    f"a number in stand_up_time_bounds_s = [{lo}, {hi}] s")
        if self.end_range_margin_joints and self.end_range_margin_deg <= 0:
            raise InvalidFieldError("end_range_margin_joints", list(self.end_range_margin_joints),
                                    "no value without end_range_margin_deg > 0 (there is no end margin to hold "
                                    "them by)")
        if len(set(self.end_range_margin_joints)) != len(self.end_range_margin_joints):
            raise InvalidFieldError("end_range_margin_joints", list(self.end_range_margin_joints),
                                    "joint names without repeats")
        check_order("weight_bounds_N", self.weight_bounds_N, "N")
        lo, hi = self.lift_time_bounds_s
        if self.lift_time_s is not None and not lo <= self.lift_time_s <= hi:
            raise InvalidFieldError("lift_time_s", self.lift_time_s, f"a number in lift_time_bounds_s = [{lo}, {hi}] s")


@config_dataclass()
class Objective:
    """Eq. 9 of Zaman et al. (2021) (``max_weight``) or the fixed-weight minimum effort of Ayoub (1998) (Eq. 1).

    ``effort``: ``range`` sums (τ/(τᵁ - τᴸ))² (Eq. 9); ``strength`` sums (τ/S)², S the strength in the direction of
    τ (Ayoub's Eq. 1, with a smooth choice of direction). ``strength``: ``dynamic`` (angle- and velocity-dependent
    limits) or ``constant`` (each exertion's peak isometric torque, for comparisons with tools that only take
    constant bounds). For ``max_weight`` the weights ``w_effort`` and ``w_weight`` must not both be 0.

    ``w_end_discomfort`` (default 0: the papers' objectives, unchanged) adds ``w · D(q(T))``, the joint-limit
    discomfort of the posture at t = T (the set-down, or the end of a held lift): the penalty terms of the joint
    discomfort function of Yang et al. (2004), 1 per joint at a range limit, 0.21 at 5 % of its range inside it,
    0.0018 at 10 %, below 1e-6 beyond 15 % (:mod:`liftpin.problem.discomfort`, where the sources are), summed over
    every revolute independent joint but the virtual pelvis rotations. Its unit is that of the objective: for
    ``max_weight``, Eq. 9's normalised units (each of its two terms spans ``w_effort`` or ``w_weight`` between the
    normalisation runs; the runs A and B leave the term out, so the normalisation is the papers'); for
    ``min_effort``, seconds of the effort integral. The weight is a modelling choice with no published value for
    lifting: a user's setting, not a calibration. It needs a free end posture (not ``motion.end_posture =
    "least_static_effort"``, which fixes the end, nor a ``motion.end_posture_rad`` that fixes every joint it
    prices).
    """

    kind: Literal["max_weight", "min_effort"] = "max_weight"
    w_effort: number(0.0, 1.0) = 0.15
    w_weight: number(0.0, 1.0) = 0.85
    effort: Literal["range", "strength"] = "range"
    strength: Literal["dynamic", "constant"] = "dynamic"
    w_end_discomfort: number(0.0, 10.0) = 0.0

    def __post_init__(self) -> None:
        if self.kind == "max_weight" and self.w_effort == 0 and self.w_weight == 0:
            raise InvalidFieldError("w_weight", self.w_weight, "> 0 when w_effort = 0 (Eq. 9 needs a non-zero "
                                    "weight; w_weight > 0 to find the maximum weight)")


@config_dataclass()
class Collision:
    """Radii [m] of the body segments the box must clear, and the clearance tolerance (Ayoub's δ).

    ``body``: ``"capsules"`` (default) checks the box, as a box, against the body segments as capsules (shanks,
    thighs, the trunk from the hip joint centres to the neck; toe tips, knees and head as spheres), by a smooth
    signed distance that is never above the exact one, so no part of a segment can enter the box between checked
    points; ``"points"`` checks only discrete body points (toe, shank middle, knee, two thigh points, hip, L5/S1,
    chest, head), as before issue 11.

    No published body-depth table was available: the knee radius is half the measured knee width; the thigh,
    shank and trunk radii are judgement values (half of typical adult male depths) and are reported in the
    result so that users can change them.

    ``start_contact = true`` lets the box touch the body at the start of the lift (s = 0: the shins or toes of a
    box lifted from against the legs): there the tolerance δ is dropped, so the box may touch a capsule but not
    enter it; from the first instant after the start the clearance rows hold as usual.
    """

    body: Literal["capsules", "points"] = "capsules"
    start_contact: bool = False
    knee_m: number(0.0, 0.3) | None = None
    shank_m: number(0.0, 0.5) = 0.05
    thigh_m: number(0.0, 0.5) = 0.08
    trunk_m: number(0.0, 0.5) = 0.12
    head_m: number(0.0, 0.5) = 0.10
    tolerance_m: number(0.0, 0.5) = 0.01
    smoothing_m: number(0.0, 0.5) = 0.01


@config_dataclass()
class Posture:
    """Whole-body posture bounds of the task. ``trunk_inclination_range_deg``: angle of the thorax long axis
    from the vertical (forward +); the 110 deg default lets the shoulders drop a little below the hips (a stoop
    lift to the floor) but keeps the trunk from turning upside down, a failure mode of
    unconstrained predictions (research note performance.md). A task assumption, not a published limit."""

    trunk_inclination_range_deg: pair(-90.0, 180.0) = (-30.0, 110.0)

    def __post_init__(self) -> None:
        lo, hi = self.trunk_inclination_range_deg
        if lo > 0.0:
            raise InvalidFieldError("trunk_inclination_range_deg[0]", lo, "a finite number in [-90.0, 0.0] deg")
        if hi < 0.0:
            raise InvalidFieldError("trunk_inclination_range_deg[1]", hi, "a finite number in [0.0, 180.0] deg")


DEFAULT_INITIAL_LIFT_TIMES_S = {"min_effort": (1.0, 1.5, 2.0), "max_weight": (1.5,)}  # [s] by objective kind
DEFAULT_INITIAL_WEIGHT_N = 50.0  # max_weight's start (or the lowest allowed weight when no posture holds it)


@config_dataclass()
class Solver:
    """Transcription and IPOPT options. The node derivatives are evaluated by instruction tapes and the KKT
    systems solved by liftpin's own linear solver (:mod:`liftpin.kernels`); nothing is compiled per task.

    Between-node check (both flavours; the lift and, with ``motion.stand_up``, the standing-up phase, each on its
    own grid): after each IPOPT run every node constraint is evaluated on a check grid of
    ``check_per_interval`` samples per node interval (plus the 101-sample output grid). Where a row of a block
    exceeds its bound by more than its tolerance (each constraint block carries its own; ``check_tolerances``
    overrides them by block name; the names are checked by the problem) (rows are normalised:
    torque/strength, force/body weight, metres, radians), the time of that local peak is added as a
    constraint-only node holding that block's rows (each block on its own grid) and the run is repeated from
    its solution, at most ``max_refinements`` times (per run of the sequence; the reference predictions end clean
    in at most 9 rounds, and a re-solve that had to restart cold can need more: the 2D reference with
    ``motion.stand_up`` takes 12); a row still beyond its tolerance at the end is a reported violation. Blocks
    left out of the table are measured on
    the grid and reported (``result.json`` ``check_grid``), not enforced between nodes. ``refine = false``
    enforces the constraints at the nodes only (as collocation tools do): the check grid is then reported, not
    held to its tolerances.

    ``share_structure`` (default) makes the subject's numbers (segment lengths, masses, inertias, strength peaks,
    foot size) parameters of the node functions, so every subject of one model, sex and age group reuses one set
    of derivative tapes (:mod:`liftpin.problem.parameters`, :mod:`liftpin.kernels.tape`); ``false`` bakes them
    in (new tapes per subject, the behaviour before; kept to measure the difference).

    Starts (a free lift time, or ``max_weight``): the task is solved from the initial guess at each combination
    of ``initial_weights_N`` [N] (``max_weight`` only; clipped to ``weight_bounds_N``; default: 50 N, or the
    lowest allowed weight when no static posture holds 50 N) and ``initial_lift_times_s`` [s] (clipped to
    ``lift_time_bounds_s``; default 1.0, 1.5 and 2.0 s for ``min_effort``, 1.5 s for ``max_weight``), each start
    with its own between-node refinement, and the lowest objective that is clean on the check grid is kept; the
    other starts stay in the run log, marked superseded, and ``result.json`` lists every start
    (``solver.starts``). The 1998 case has local optima 20 % apart in effort from starts 1.0, 1.5 and 2.0 s.
    ``max_weight`` from several starts (:func:`liftpin.solve.solve_sequence`): runs A and B from every start,
    Eq. 9 normalised by the best of them (the lowest effort of the A runs, the heaviest weight of the B runs),
    then run C from every start's B under that one normalisation, so that the starts' objectives compare. In 3D
    the initial guess is the 2D prediction of the same task, which uses the starts; the 3D problem itself is
    solved once from it. ``initial_lift_times_s`` is refused with a fixed ``motion.lift_time_s``,
    ``initial_weights_N`` with ``min_effort`` (nothing to start from elsewhere).
"""

    n_control_points: integer(6, 60) = 10
    n_nodes: integer(5, 400) = 21
    max_iter: integer(1, 100000) = 1500
    tol: number(1e-12, 1e-2) = 1e-6
    print_level: integer(0, 12) = 0
    progress: bool = True
    check_per_interval: integer(1, 200) = 16
    refine: bool = True
    max_refinements: integer(0, 50) = 20
    check_tolerances: dict[str, number(1e-10, 0.1)] = field(default_factory=dict)  # overrides of each block's own
    share_structure: bool = True  # subject's numbers as parameters: one set of tapes per model structure
    initial_lift_times_s: numbers(0.1, 10.0) | None = None  # starts [s]; None: the objective's default
    initial_weights_N: numbers(0.0, 5000.0) | None = None  # noqa: N815 (max_weight starts [N]; None: 50 N)

    # keys of earlier versions, refused with what became of them
    __retired__ = {
        "compile": "no such key any more (delete the line): the node derivatives are evaluated by instruction "
                   "tapes and nothing is compiled per task",
        "threads": "no such key any more (delete the line): the node derivatives are evaluated by instruction "
                   "tapes, several nodes at once",
    }

    def __post_init__(self) -> None:
        if self.n_nodes < self.n_control_points:
            raise InvalidFieldError("n_nodes", self.n_nodes, f">= n_control_points ({self.n_control_points}): the "
                                    "evaluation grid must be denser than the spline (performance note 5)")


@config_dataclass()
class Experiment:
    """Optional measured data: joint angles (OpenSim .mot or CSV with a time column, degrees) used as posture
    constraints at t = 0, T/4, T/2, 3T/4, T within ``tolerance_rad`` (Xiang et al. 2019 protocol); and, for the 3D
    model, per-foot vertical ground reactions (``grf``: a .mot/CSV with ``grf_r_z_N``/``grf_l_z_N`` or OpenSim's
    ``ground_force_r_vy``/``ground_force_l_vy`` columns) imposed at t = 0, T/3, T/2, 2T/3, T within
    ``grf_tolerance_N`` (Zaman et al. 2021, Eqs. 13-14). File names are relative to the pipeline file; a named file
    must exist when the pipeline is read."""

    coordinates: str | None = None
    tolerance_rad: number(0.0, 1.0) = 0.15
    grf: str | None = None
    grf_tolerance_N: number(0.0, 1000.0) = 40.0  # noqa: N815


@config_dataclass()
class Constraints:
    """Switch named constraints off (e.g. to pose the same problem as another tool). Names are the constraint
    block names that results and failure reports use (``cop_in_foot``, ``box_clears_body``, ...); the problem
    checks them (an unknown name is an error listing the valid ones)."""

    disabled: Names = ()


NIOSH_DURATIONS = ("short", "moderate", "long")
NIOSH_COUPLINGS = ("good", "fair", "poor")


@config_dataclass()
class Niosh:
    """Work-pattern options of the revised NIOSH lifting equation, for the comparison in ``report.html``
    (Waters, Putz-Anderson & Garg 1994, Applications Manual, DHHS (NIOSH) 94-110).

    ``frequency_per_min``: average lifts per minute over 15 min (section 1.3.5.1); below 0.2 the manual sets
    0.2 (section 1.3.5.3), the default here (an occasional maximum lift). ``duration``: ``short`` (at most 1 h of
    lifting followed by as long a recovery), ``moderate`` (1-2 h), ``long`` (2-8 h) (section 1.3.5.2).
    ``coupling``: hand-to-container coupling of Table 6; the default ``poor`` follows the manual's rule "if there
    is any doubt ... the more stressful classification should be selected" (section 1.3.6.1), and a box without
    handles wider than 40 cm is a less-than-optimal container (Table 6, note 5). ``significant_control``: the box
    is placed with care at the destination, so the RWL is computed at both ends and the lower one counts
    (section 2.1.1)."""

    frequency_per_min: number(0.0, 20.0) = 0.2
    duration: Literal["short", "moderate", "long"] = "short"
    coupling: Literal["good", "fair", "poor"] = "poor"
    significant_control: bool = True


@config_dataclass()
class ReferenceValue:
    """One published or measured result to show next to the prediction: ``label``, the box weight [N] and
    optionally the lift time [s]."""

    label: str
    weight_N: number(0.0, 5000.0)  # noqa: N815
    lift_time_s: number(0.0, 10.0, open_lo=True) | None = None

    def __post_init__(self) -> None:
        if not self.label.strip():
            raise InvalidFieldError("label", self.label, "a non-empty string")


def _reference_values(value: object) -> object:
    """A TOML array of tables -> a tuple of :class:`ReferenceValue` (each checked, errors name the entry)."""
    if not isinstance(value, list | tuple):
        raise InvalidFieldError("values", value, "a list of {label, weight_N, lift_time_s} tables")
    entries = []
    for k, entry in enumerate(value):
        if isinstance(entry, ReferenceValue):
            entries.append(entry)
        elif isinstance(entry, dict):
            entries.append(from_table(ReferenceValue, entry, f"reference.values[{k}]"))
        else:
            raise InvalidFieldError(f"values[{k}]", entry, "a table {label, weight_N, lift_time_s}")
    return tuple(entries)


@config_dataclass()
class Reference:
    """Optional paper or experiment values shown in ``report.html`` (they change nothing in the prediction):
    ``source`` (the citation) and ``values``, a list of tables with ``label``, ``weight_N`` and optionally
    ``lift_time_s``."""

    source: str = ""
    values: Annotated[tuple[ReferenceValue, ...], BeforeValidator(_reference_values)] = ()


@config_dataclass()
class Study:
    """What the run is called (``name``: a safe file name, it prefixes the exported files), the model and the
    subject (a bundled name such as ``subject8``, or a ``.toml`` file, relative to the pipeline file)."""

    name: str
    model: str
    subject: str = "subject8"

    def __post_init__(self) -> None:
        safe_file_name(self.name, "name")
        if self.model not in SKELETONS:
            raise UnknownNameError("study.model", self.model, SKELETONS)
        if not self.subject:
            raise InvalidFieldError("subject", self.subject, "a bundled subject name or a .toml file")


@config_dataclass()
class LiftTask:
    """A whole pipeline: what to lift, from where to where, with which model and objective."""

    study: Study
    start: Location
    end: Location
    table: Table
    box: Box = field(default_factory=Box)
    feet: Feet = field(default_factory=Feet)
    motion: Motion = field(default_factory=Motion)
    objective: Objective = field(default_factory=Objective)
    collision: Collision = field(default_factory=Collision)
    posture: Posture = field(default_factory=Posture)
    constraints: Constraints = field(default_factory=Constraints)
    solver: Solver = field(default_factory=Solver)
    experiment: Experiment = field(default_factory=Experiment)
    niosh: Niosh = field(default_factory=Niosh)
    reference: Reference = field(default_factory=Reference)
    source: str | None = None

    def __post_init__(self) -> None:
        source, motion, end, table = self.source, self.motion, self.end, self.table
        if self.objective.kind == "min_effort" and motion.box_weight_N is None:
            raise InvalidFieldError("motion.box_weight_N", None, "a weight [N] for objective.kind = 'min_effort'",
                                    source)
        if self.objective.kind == "max_weight" and motion.box_weight_N is not None:
            raise InvalidFieldError("motion.box_weight_N", motion.box_weight_N,
                                    "no value with objective.kind = 'max_weight' (the weight is the unknown; bound "
                                    "it with motion.weight_bounds_N, or use kind = 'min_effort' for a fixed weight)",
                                    source)
        if self.solver.initial_lift_times_s is not None and motion.lift_time_s is not None:
            raise InvalidFieldError("solver.initial_lift_times_s", list(self.solver.initial_lift_times_s),
                                    "no value with a fixed motion.lift_time_s (the lift time is not a variable, "
                                    "so there is no other lift time to start from)", source)
        if self.solver.initial_weights_N is not None and self.objective.kind != "max_weight":
            raise InvalidFieldError("solver.initial_weights_N", list(self.solver.initial_weights_N),
                                    "no value with objective.kind = 'min_effort' (the box weight is fixed by "
                                    "motion.box_weight_N; the starts are for objective.kind = 'max_weight')",
                                    source)
        if motion.hold_end_s > 0 and table.kind != "none":
            raise InvalidFieldError("motion.hold_end_s", motion.hold_end_s,
                                    "0 with a table (the box ends resting on it, nothing is held); a holding time "
                                    "needs table.kind = 'none'", source)
        if motion.stand_up and table.kind != "table":
            raise InvalidFieldError("motion.stand_up", True,
                                    "false without a table (the box ends held in the hands, nothing is released; "
                                    "cost the holding with motion.hold_end_s)", source)
        if motion.end_posture == "least_static_effort":
            why = None
            if table.kind != "none":
                why = "table.kind = 'none' (with a table the box ends resting on it, nothing is held)"
            elif self.objective.kind != "min_effort":
                why = ("objective.kind = 'min_effort' (the posture that holds the box depends on its weight, which "
                       "a max_weight task finds)")
            elif motion.hold_end_s > 0:
                why = ("motion.hold_end_s = 0 (it fixes the end posture, and holding a fixed posture costs the same "
                       "whatever the lift)")
            if why:
                raise InvalidFieldError("motion.end_posture", motion.end_posture,
                                        f"'free'; 'least_static_effort' needs {why}", source)
            if self.objective.w_end_discomfort > 0:
                raise InvalidFieldError("objective.w_end_discomfort", self.objective.w_end_discomfort,
                                        "0 with motion.end_posture = 'least_static_effort' (that end posture is "
                                        "fixed before the lift, so its discomfort cannot change)", source)
        if table.kind == "table":  # the box ends resting on the table
            if table.height_m > end.box_bottom_z_m + 1e-9:
                raise InvalidFieldError("end.box_bottom_z_m", end.box_bottom_z_m,
                                        f">= table.height_m ({table.height_m} m): the box ends on the table", source)
            if end.box_x_m < table.edge_x_m:
                raise InvalidFieldError("end.box_x_m", end.box_x_m,
                                        f">= table.edge_x_m ({table.edge_x_m} m): the box centre must rest on "
                                        "the table", source)
            if end.box_bottom_z_m > table.height_m + END_ON_TABLE_TOL_M:
                raise InvalidFieldError("end.box_bottom_z_m", end.box_bottom_z_m,
                                        f"table.height_m = {table.height_m} m (within 1 mm): the box ends resting on "
                                        "the table, not floating above it", source)


SECTIONS = {
    "study": Study, "start": Location, "end": Location, "table": Table, "box": Box, "feet": Feet,
    "motion": Motion, "objective": Objective, "collision": Collision, "posture": Posture, "solver": Solver,
    "experiment": Experiment, "constraints": Constraints, "niosh": Niosh, "reference": Reference,
}


def _base_folder(source: str | None) -> Path:
    return Path(source).parent if source else Path.cwd()


def _missing(path: Path) -> str:
    try:
        state = "is not a file" if path.exists() else "does not exist"
    except (OSError, ValueError):
        state = "cannot be read"
    return f"{shorten_path(path)} {state}"


def _resolve_subject(value: object, source: str | None) -> object:
    """A bundled subject name as it is; a ``.toml`` path made absolute against the pipeline's folder."""
    from liftpin.subject import bundled_subjects

    if not isinstance(value, str) or not value or "\x00" in value:
        return value  # the type check of Study reports it
    if not value.endswith(".toml") and "/" not in value and "\\" not in value:
        if value not in bundled_subjects():
            raise UnknownNameError("bundled subject (study.subject; a file name must end in .toml)", value,
                                   bundled_subjects(), source)
        return value
    path = Path(value)
    path = path if path.is_absolute() else _base_folder(source) / path
    if not is_file(path):
        raise InvalidFieldError("study.subject", value, f"an existing subject .toml file ({_missing(path)}), "
                                "relative to the pipeline file, or a bundled name", source)
    return str(path.resolve())


def _resolve_data_file(key: str, value: object, source: str | None) -> object:
    if not isinstance(value, str) or "\x00" in value:
        return value
    path = Path(value)
    path = path if path.is_absolute() else _base_folder(source) / path
    if not is_file(path):
        raise InvalidFieldError(f"experiment.{key}", value, f"an existing data file ({_missing(path)}), relative to "
                                "the pipeline file", source)
    from liftpin.experiment import read_table

    read_table(path)  # a bad table is an error now, before any work
    return str(path.resolve())


def task_from_dict(data: object, source: str | None = None, record: bool = False) -> LiftTask:
    """Build a :class:`LiftTask` from the tables of a pipeline file.

    Relative file names (``study.subject``, ``experiment.coordinates``, ``experiment.grf``) are resolved against
    the folder of ``source`` (the current folder without it) and stored absolute; the files must exist.
    ``record``: the tables are a prediction folder's ``task.json`` written by this or an earlier version, whose
    retired keys (a section's ``__retired__``, e.g. ``solver.compile``) are left out, as they change nothing now;
    in a pipeline file they are refused, naming what became of them.
    """
    if not isinstance(data, dict):
        raise InvalidFieldError("pipeline", data, "a table of sections ([study], [start], ...)", source)
    if record:
        data = {key: ({k: v for k, v in table.items() if k not in getattr(SECTIONS.get(key), "__retired__", {})}
                      if isinstance(table, dict) else table) for key, table in data.items()}
    for key in data:
        if key not in SECTIONS:
            raise UnknownNameError("pipeline section", key, SECTIONS, source)
    for required in ("study", "start", "end", "table"):
        if required not in data:
            raise InvalidFieldError(f"[{required}]", None, "a section (required)", source)
    data = dict(data)
    if isinstance(data["study"], dict) and "subject" in data["study"]:
        data["study"] = {**data["study"], "subject": _resolve_subject(data["study"]["subject"], source)}
    if isinstance(data.get("experiment"), dict):
        data["experiment"] = {key: _resolve_data_file(key, value, source) if key in ("coordinates", "grf") else value
                              for key, value in data["experiment"].items()}
    parts = {key: from_table(cls, data.get(key), key, source) for key, cls in SECTIONS.items() if key in data}
    return LiftTask(**parts, source=source)


def task_from_json(path: str | Path) -> LiftTask:
    """Read back the ``task.json`` that ``liftpin predict`` writes (the resolved task)."""
    path = Path(path)
    text = read_text(path, "task file")
    try:
        data = json.loads(text)
    except (ValueError, RecursionError) as err:  # JSONDecodeError, a 5000-digit integer, nesting too deep
        reason = shorten(str(err) or "nested too deeply", 80)
        raise InputFileError(f"{shorten_path(path)} is not valid JSON: {reason}") from None
    if not isinstance(data, dict):
        raise InvalidFieldError("task", data, "a JSON object of sections", str(path))
    data = dict(data)
    source = data.pop("source", None)
    if not isinstance(source, str | None):
        raise InvalidFieldError("source", source, "a string (the pipeline file) or null", str(path))
    for key, value in data.items():  # JSON has no tuples and writes absent values as null
        if isinstance(value, dict):
            data[key] = {k: v for k, v in value.items() if v is not None}
    return task_from_dict(data, source, record=True)


def load_task(path: str | Path) -> LiftTask:
    """Read a pipeline TOML file (UTF-8, at most 1 MB)."""
    path = Path(path)
    return task_from_dict(read_toml(path, "pipeline file"), str(path))


def parse_task(text: str, source: str) -> LiftTask:
    """A task from TOML text (``source`` names it in messages and is the folder relative paths start from)."""
    return task_from_dict(parse_toml(text, source), source)
