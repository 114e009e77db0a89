"""Map a liftpin prediction onto a published OpenSim musculoskeletal model (``--target``), scaled to the subject.

Each target is a data file in ``liftpin/data/targets/<name>.toml``. Per liftpin model (``sagittal10``,
``full40``) it says which target coordinate comes from which liftpin coordinate(s), with a sign (``scale``) and an
``offset_deg``: ``target = scale * sum(sources) + offset``. A ``spread`` rule puts one liftpin angle over several
spine levels that the target couples to one independent coordinate (Pose2Sim's L5/S1 ... T12/L1): the independent
coordinate gets the angle divided by the sum of the coupler slopes, read from the model. It also names the bodies
that receive each foot's and each hand's load, the joint whose reaction is the L5/S1 load, and how every target body
is scaled to the subject (:func:`scale_factors`).

The pelvis translations are not mapped one to one: the target's pelvis origin is placed so that the midpoint of its hip
joint centres (read from the scaled target) coincides with liftpin's. A 2D prediction is split symmetrically: both sides
get the same angles, each foot half the ground reaction (at the centre of pressure moved under its hip), each hand half
the box force (at the grip point, moved sideways into the plane of its shoulder) and half its couple (``box_torque``).
Dependent coordinates (couplers) are written with the values the model's coupler functions give. Target coordinates
outside their range are reported; target coordinates without a mapping are held at 0 (the model's neutral posture, not
its default value: Pose2Sim's arms default to a T-pose) and are listed in ``unmapped``; liftpin coordinates that no
target coordinate uses are listed in ``dropped``. Nothing is dropped silently.
"""

from __future__ import annotations

import math
import tomllib
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from liftpin.exceptions import LiftpinError, UnknownNameError
from liftpin.export.external_loads import Load, write_external_loads
from liftpin.export.mot import write_mot

PELVIS_ROTATIONS = ("pelvis_tilt", "pelvis_list", "pelvis_rotation")
PELVIS_TRANSLATIONS = ("pelvis_tx", "pelvis_ty", "pelvis_tz")


def targets() -> list[str]:
    folder = resources.files("liftpin") / "data" / "targets"
    return sorted(p.name.removesuffix(".toml") for p in folder.iterdir() if p.name.endswith(".toml"))


@dataclass
class Target:
    """One target mapping (see the module docstring and the data files for the fields)."""

    name: str
    models: list[str]
    sources: list[str]
    coordinates: dict[str, dict[str, dict]]  # liftpin model -> target coordinate -> rule
    feet: dict[str, str]  # side -> body
    hands: dict[str, str] | str  # side -> body (or one body for both hands)
    pelvis_body: str
    hip_child_bodies: list[str]
    shoulder_child_bodies: list[str]
    actuators: dict[str, float]
    scale: dict[str, dict]  # body -> {"liftpin": length name, "between": [point, point]}
    l5s1_joint: str | None = None
    l5s1_child: str | None = None
    l5s1_frame: str | None = None
    spread_levels: tuple[str, ...] = ()
    cmc_rigid_tendons: bool = False  # [cmc] rigid_tendons: CMC on a copy with tendon compliance ignored

    def rules(self, model_name: str) -> dict[str, dict]:
        if model_name not in self.sources:
            raise LiftpinError(f"target {self.name} maps predictions of {self.sources}, not of {model_name}")
        rules = self.coordinates.get(model_name)
        if rules is None:  # the original single-table layout (one source model)
            rules = self.coordinates
        return rules


def load_target(name: str) -> Target:
    if name not in targets():
        raise UnknownNameError("export target", name, targets() + ["liftpin"])
    data = tomllib.loads((resources.files("liftpin") / "data" / "targets" / f"{name}.toml").read_text())
    t = data["target"]
    feet = t["feet"] if isinstance(t["feet"], dict) else dict(zip(("r", "l"), t["feet"], strict=True))
    return Target(t["name"], t.get("models", [t["name"]]), t["sources"], data["coordinates"], feet, t["hands"],
                  t["pelvis_body"], t["hip_child_bodies"], t.get("shoulder_child_bodies", []),
                  data.get("actuators", {}), data.get("scale", {}), t.get("l5s1_joint"), t.get("l5s1_child"),
                  t.get("l5s1_frame"), tuple(t.get("spread_levels", ())),
                  bool(data.get("cmc", {}).get("rigid_tendons", False)))


# ------------------------------------------------------------------------------------------------------------
# Scaling


def liftpin_lengths(subject) -> dict[str, float]:
    """The subject's lengths [m] that target bodies are scaled to, from liftpin's segment table."""
    from liftpin.anthropometry import segment_table

    table = segment_table(subject)
    lm = table.landmarks
    out = {f"segment:{k}": s.length_m for k, s in table.segments.items()}
    out["hip_width"] = 2.0 * lm.hip_half_width_m  # [m] between the hip joint centres
    out["lumbar_to_shoulder"] = math.hypot(lm.shoulder_z - lm.lumbar_z, lm.shoulder_half_width_m)  # [m]
    out["rear_foot"] = lm.mtp_x - lm.heel_x  # [m] heel to the ball of the foot
    out["total_mass_kg"] = table.total_mass_kg()
    return out


def scale_pairs(target: Target) -> list[list[str]]:
    """The point pairs (joint names, or ``body:<name>`` for a body origin) whose distances the scaling needs."""
    return sorted({tuple(rule["between"]) for rule in target.scale.values()})


def scale_factors(target: Target, subject, distances: dict[str, float]) -> dict[str, float]:
    """Uniform scale factor per target body: liftpin's length over the generic target's distance.

    ``distances``: ``"a|b"`` -> distance [m] between the two points in the generic target's default pose."""
    lengths = liftpin_lengths(subject)
    out = {}
    for body, rule in target.scale.items():
        if rule["liftpin"] not in lengths:
            raise UnknownNameError(f"liftpin length of scale rule {body}", rule["liftpin"], lengths)
        d = distances["|".join(rule["between"])]
        if not d > 1e-3:
            raise LiftpinError(f"target {target.name}: scale rule {body}: the points {rule['between']} are "
                               f"{d:.4g} m apart in the generic model (need > 1 mm)")
        out[body] = lengths[rule["liftpin"]] / d
    return out


def scale_setup(path: Path, generic: str, scaled: str, mass_kg: float, factors: dict[str, float],
                height_mm: float) -> Path:
    """An OpenSim ScaleTool setup with manual scale factors per body and the subject's total mass: the masses
    keep the generic mass distribution (``preserve_mass_distribution``) and add up to ``mass_kg``. No markers."""
    scales = "".join(f'<Scale name="{b}"><scales> {f:.6f} {f:.6f} {f:.6f}</scales><segment>{b}</segment>'
                     "<apply>true</apply></Scale>" for b, f in factors.items())
    path.write_text(f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
<ScaleTool name="{Path(scaled).stem}">
<mass>{mass_kg:.6g}</mass>
<height>{height_mm:.6g}</height>
<GenericModelMaker><model_file>{generic}</model_file></GenericModelMaker>
<ModelScaler>
<apply>true</apply>
<scaling_order> manualScale</scaling_order>
<ScaleSet><objects>{scales}</objects></ScaleSet>
<preserve_mass_distribution>true</preserve_mass_distribution>
<output_model_file>{scaled}</output_model_file>
</ModelScaler>
<MarkerPlacer><apply>false</apply></MarkerPlacer>
</ScaleTool>
</OpenSimDocument>
""")
    return path


def disable_contacts(osim: Path) -> int:
    """Switch off the model's foot-floor contact forces (the predicted ground reaction replaces them); returns how
    many were switched off. The file is rewritten in place."""
    tree = ET.parse(osim)
    n = 0
    for el in tree.getroot().iter():
        if el.tag in ("SmoothSphereHalfSpaceForce", "HuntCrossleyForce", "ElasticFoundationForce"):
            flag = el.find("appliesForce")
            if flag is None:
                flag = ET.SubElement(el, "appliesForce")
            flag.text = "false"
            n += 1
    if n:
        tree.write(osim, encoding="UTF-8", xml_declaration=True)
    return n


# ------------------------------------------------------------------------------------------------------------
# Mapping


def _joint_offsets(root: ET.Element, parent_body: str, child_bodies: list[str]) -> np.ndarray:
    """Joint centres [m] of the joints from ``parent_body`` to each of ``child_bodies``, in the parent's frame
    (rows in the order of ``child_bodies``)."""
    found: dict[str, list[float]] = {}
    for joint in root.iter():
        child = joint.find("socket_child_frame")
        if child is None:
            continue
        frames = {f.get("name"): f for f in joint.iter("PhysicalOffsetFrame")}
        child_frame = frames.get(child.text)
        parent_frame = frames.get(joint.findtext("socket_parent_frame"))
        if child_frame is None or parent_frame is None:
            continue
        child_body = child_frame.findtext("socket_parent", "").split("/")[-1]
        parent_body_name = parent_frame.findtext("socket_parent", "").split("/")[-1]
        if child_body in child_bodies and parent_body_name == parent_body:
            found[child_body] = [float(v) for v in parent_frame.findtext("translation").split()]
    missing = [b for b in child_bodies if b not in found]
    if missing:
        raise LiftpinError(f"target model: no joint from {parent_body} to {missing}")
    return np.array([found[b] for b in child_bodies])


def _rotation_zxy(tilt: np.ndarray, list_: np.ndarray, rot: np.ndarray) -> np.ndarray:
    """OpenSim pelvis orientation [rows x 3 x 3] from pelvis_tilt (Z), pelvis_list (X), pelvis_rotation (Y),
    body-fixed in that order (as in the ground_pelvis CustomJoint of gait2392, Rajagopal and Pose2Sim)."""
    def rz(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])

    def rx(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])

    def ry(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])

    return np.array([rz(a) @ rx(b) @ ry(c) for a, b, c in zip(tilt, list_, rot, strict=True)])


def map_coordinates(target: Target, model_name: str, coordinate_names: list[str], q: np.ndarray,
                    info: dict) -> tuple[dict[str, np.ndarray], dict[str, float]]:
    """Target coordinate values [rad or m] of the mapped (independent) coordinates, and the spread divisor used
    for each spread coordinate. ``info``: what :func:`liftpin.opensim_tools` ``model_info`` read from the
    target (coordinate names, couplers)."""
    col = {c: i for i, c in enumerate(coordinate_names)}
    out: dict[str, np.ndarray] = {}
    divisors: dict[str, float] = {}
    for name, rule in target.rules(model_name).items():
        if name not in info["coordinates"]:
            raise UnknownNameError(f"coordinate of target {target.name}", name, info["coordinates"])
        sources = rule["source"] if isinstance(rule["source"], list) else [rule["source"]]
        for s in sources:
            if s not in col:
                raise UnknownNameError(f"liftpin coordinate of {model_name} (target {target.name}, {name})", s,
                                       coordinate_names)
        values = sum(q[:, col[s]] for s in sources) * rule.get("scale", 1.0) + math.radians(
            rule.get("offset_deg", 0.0))
        if "spread" in rule:  # one angle over the coupled spine levels: divide by 1 + the sum of coupler slopes
            levels = [f"{lv}_{rule['spread']}" for lv in target.spread_levels]
            slopes = [info["couplers"][d]["slope"] for d in levels
                      if d in info["couplers"] and info["couplers"][d]["independent"] == name]
            if len(slopes) != len(target.spread_levels) or any(s is None for s in slopes):
                raise LiftpinError(f"target {target.name}: {name} spreads over {list(target.spread_levels)} but the "
                                   f"model couples {len(slopes)} of them linearly to it")
            divisors[name] = 1.0 + float(sum(slopes))
            values = values / divisors[name]
        out[name] = values
    return out, divisors


def map_to_target(target_name: str, target_model: Path, model_name: str, coordinate_names: list[str],
                  time: np.ndarray, q: np.ndarray, p_midhip: np.ndarray, loads: dict[str, np.ndarray],
                  out: Path, study: str, info: dict, dependent: dict[str, list[float]] | None = None
                  ) -> dict[str, object]:
    """Write ``<study>_<target>_coordinates.mot``, ``..._grf.mot``, ``..._external_loads.xml`` and
    ``..._actuators.xml`` for ``target_model`` (the scaled target); return the paths, the unmapped/dropped
    coordinate lists and the coordinates outside their range.

    ``q`` [rows x coords] in liftpin units (rad, m); ``p_midhip`` [rows x 3] the midpoint of liftpin's hip joint
    centres in OpenSim axes [m]; ``loads`` [rows x 3] (OpenSim axes, on the body): 2D ``grf`` [N], ``cop`` [m]
    (both feet together), ``box_force`` [N], ``box_point`` [m] (the grip), ``box_torque`` [N·m] (the couple);
    3D ``ground_force_<s>_v`` [N], ``ground_force_<s>_p`` [m], ``ground_torque_<s>_`` [N·m],
    ``box_force_<s>_v`` [N], ``box_force_<s>_p`` [m] (that hand's grip), ``box_torque_<s>_`` [N·m] for ``s`` in
    r, l. ``info``: the target's coordinates, ranges, couplers and actuators (``opensim_tools`` ``model_info``);
    ``dependent``: values [rad] of the dependent coordinates computed by the model's couplers from the mapped ones
    (``opensim_tools`` ``couplers``).
    """
    target = load_target(target_name)
    values, divisors = map_coordinates(target, model_name, coordinate_names, q, info)
    root = ET.parse(target_model).getroot()
    # pelvis translations: the target's mid-hip point on liftpin's
    hips = _joint_offsets(root, target.pelvis_body, target.hip_child_bodies)
    hip_mid = hips.mean(axis=0)
    n = len(time)
    rot = _rotation_zxy(*(values.get(c, np.zeros(n)) for c in PELVIS_ROTATIONS))
    origin = p_midhip - np.einsum("nij,j->ni", rot, hip_mid)
    for k, axis in enumerate(PELVIS_TRANSLATIONS):
        if axis in info["coordinates"]:
            values[axis] = origin[:, k]
    written = dict(values)
    unmapped = [c for c in info["independent"] if c not in written]
    for c in unmapped:  # held at 0, not at the model's default value (Pose2Sim's arms default to -82° adduction)
        written[c] = np.zeros(n)
    for dep, vals in (dependent or {}).items():
        written[dep] = np.asarray(vals)
    rotational = set(info["rotational"])
    cols = list(written)
    data = np.column_stack([np.degrees(written[c]) if c in rotational else written[c] for c in cols])
    out_of_range = {}
    for c in values:  # the independent coordinates (the dependent ones have no meaningful range)
        lo, hi = info["ranges"][c]
        v = values[c]
        if v.min() < lo - 1e-9 or v.max() > hi + 1e-9:
            conv = math.degrees if c in rotational else float
            out_of_range[c] = {"min": conv(float(v.min())), "max": conv(float(v.max())),
                               "range": [conv(lo), conv(hi)], "unit": "deg" if c in rotational else "m"}
    rules = target.rules(model_name)
    used = {s for rule in rules.values() for s in (rule["source"] if isinstance(rule["source"], list)
                                                   else [rule["source"]])}
    used |= {"pelvis_tx", "pelvis_ty", "pelvis_tz"}  # they place the hip centres
    dropped = [c for c in coordinate_names if c not in used]
    prefix = f"{study}_{target.name}"
    paths: dict[str, object] = {
        "coordinates": write_mot(out / f"{prefix}_coordinates.mot", cols, time, data, True,
                                 f"{prefix}_coordinates"),
    }
    labels, columns, ext = _loads(target, root, loads)
    paths["grf"] = write_mot(out / f"{prefix}_grf.mot", labels, time, np.column_stack(columns), False,
                             f"{prefix}_grf")
    paths["external_loads"] = write_external_loads(out / f"{prefix}_external_loads.xml", f"{prefix}_loads", ext,
                                                   Path(paths["grf"]).name)
    paths["actuators"] = write_actuators(out / f"{prefix}_actuators.xml", f"{prefix}_actuators",
                                         actuator_strengths(target, info))
    return {"paths": paths, "unmapped": unmapped, "dropped": dropped, "out_of_range": out_of_range,
            "spread_divisors": divisors}


def _loads(target: Target, root: ET.Element, loads: dict[str, np.ndarray]):
    labels: list[str] = []
    columns: list[np.ndarray] = []
    ext: list[Load] = []

    def add(prefix: str, values: np.ndarray) -> None:
        for j, axis in enumerate("xyz"):
            labels.append(f"{prefix}{axis}")
            columns.append(values[:, j])

    hands = target.hands if isinstance(target.hands, dict) else {"": target.hands}
    if "grf" in loads:  # 2D: half of each load per side, moved under that side's hip / shoulder
        hips = _joint_offsets(root, target.pelvis_body, target.hip_child_bodies)
        half = 0.5 * loads["grf"]
        for k, (side, foot) in enumerate(target.feet.items()):
            point = loads["cop"].copy()
            point[:, 2] = (1 if k == 0 else -1) * abs(hips[k, 2])  # under that hip (OpenSim Z points right)
            add(f"ground_force_{side}_v", half)
            add(f"ground_force_{side}_p", point)
            add(f"ground_torque_{side}_", np.zeros_like(half))
            ext.append(Load(f"ground_reaction_{side}", foot, f"ground_force_{side}_v", f"ground_force_{side}_p",
                            f"ground_torque_{side}_"))
        if len(hands) == 1:
            add("box_force_v", loads["box_force"])
            add("box_force_p", loads["box_point"])
            add("box_torque_", loads["box_torque"])
            ext.append(Load("box_on_hands", next(iter(hands.values())), "box_force_v", "box_force_p",
                            "box_torque_"))
        else:  # half of the force and of its couple on each hand
            shoulders = np.abs(_joint_offsets(root, "torso", target.shoulder_child_bodies)[:, 2])
            for k, (side, hand) in enumerate(hands.items()):
                point = loads["box_point"].copy()
                point[:, 2] = (1 if k == 0 else -1) * shoulders[k]  # in the plane of that arm
                add(f"box_force_{side}_v", 0.5 * loads["box_force"])
                add(f"box_force_{side}_p", point)
                add(f"box_torque_{side}_", 0.5 * loads["box_torque"])
                ext.append(Load(f"box_on_hand_{side}", hand, f"box_force_{side}_v", f"box_force_{side}_p",
                                f"box_torque_{side}_"))
    else:  # 3D: each foot's and each hand's own load
        for side, foot in target.feet.items():
            add(f"ground_force_{side}_v", loads[f"ground_force_{side}_v"])
            add(f"ground_force_{side}_p", loads[f"ground_force_{side}_p"])
            add(f"ground_torque_{side}_", loads[f"ground_torque_{side}_"])
            ext.append(Load(f"ground_reaction_{side}", foot, f"ground_force_{side}_v", f"ground_force_{side}_p",
                            f"ground_torque_{side}_"))
        for side, hand in hands.items():
            add(f"box_force_{side}_v", loads[f"box_force_{side}_v"])
            add(f"box_force_{side}_p", loads[f"box_force_{side}_p"])
            add(f"box_torque_{side}_", loads[f"box_torque_{side}_"])
            ext.append(Load(f"box_on_hand_{side}", hand, f"box_force_{side}_v", f"box_force_{side}_p",
                            f"box_torque_{side}_"))
    return labels, columns, ext


def actuator_strengths(target: Target, info: dict) -> dict[str, float]:
    """Optimal force [N or N·m] of the residual or reserve actuator of every independent target coordinate:
    ``residual`` on the pelvis, ``muscle_spanned`` where a muscle has a moment arm, ``unmuscled`` elsewhere."""
    a = target.actuators
    if "residual" not in a:  # the original per-coordinate table
        return dict(a)
    out = {}
    for c in info["independent"]:
        if c in PELVIS_ROTATIONS or c in PELVIS_TRANSLATIONS:
            out[c] = a["residual"]
        elif c in info["muscle_spanned"]:
            out[c] = a["muscle_spanned"]
        else:
            out[c] = a["unmuscled"]
    return out


def write_actuators(path: Path, name: str, strengths: dict[str, float]) -> Path:
    acts = "".join(
        f'<CoordinateActuator name="{c}_reserve"><coordinate>{c}</coordinate><optimal_force>{f:.6g}'
        "</optimal_force><min_control>-inf</min_control><max_control>inf</max_control></CoordinateActuator>"
        for c, f in strengths.items())
    path.write_text('<?xml version="1.0" encoding="UTF-8" ?>\n<OpenSimDocument Version="40600">'
                    f'<ForceSet name="{name}"><objects>{acts}</objects></ForceSet></OpenSimDocument>\n')
    return path
