"""Checks of the committed reference results done outside liftpin's problem code (issue 11, problem side).

For each of ``export/subject8_2d`` and ``export/subject8_3d`` (skipped with a line when absent) the 101 rows of
``trajectories.csv`` are replayed with numeric Pinocchio on the committed URDF (``models/urdf/sagittal10.urdf``,
``models/urdf/full40.urdf``), and the limits are typed here from their sources, not read from liftpin:

1. **Toe torque**: the floor's toe torque ``Fz·max(0, x_cop − x_mtp)`` per contact against the MTP flexor
   strength of Goldmann & Brüggemann (2012), J Anat 221:187, 6.3 ± 2.6 N·m per foot at mean + z·SD (z: the
   subject's strength z-score, ``models/urdf/subject.json``); both feet together in 2D. In 2D the ground wrench
   is re-derived by numeric RNEA (the sole wrench that zeroes the three floating-base generalized forces, with
   the box load ``(W/g)(g − a_grip)`` at the box centre), as ``tests/test_toes.py`` does. In 3D the two feet
   share the load, so the split cannot be re-derived; the per-foot GRF/COP columns of ``trajectories.csv`` are
   used with each foot's Pinocchio ``mtp_r``/``mtp_l`` frame, the distance ahead of it on the floor square to
   the MTP axis (its ``sole`` frame's y axis: the foot may turn within its ±2 mm band), so that Fz times that
   distance is the moment of the vertical load about the toe joint's axis, and their sum is checked against the
   motion (the six floating-base generalized forces of RNEA with those wrenches and the box load must vanish).
2. **Box against body capsules**: the exact signed distance between the box rectangle (sagittal x–z) and each
   capsule axis (toe tip, shank ankle→knee, knee, thigh knee→hip, trunk hip→head frame, head), minus its radius
   (``collision`` of ``task.json``; knee: the thigh cylinder of the URDF when ``knee_m`` is null; head: the head
   sphere's centre of the URDF; toe tip: 2 cm). In 3D the sagittal projection of both legs and the trunk (from
   the mid-hip).
3. **Box corner against the table**: ``max(z_bottom − table_height, edge_x − x_front)`` at every sample but the
   last (the box rests on the table at the end).
4. **Centre of pressure inside the foot**: the COP between the heel and the toe tip (Pinocchio ``heel``/``toe``
   frames; in 3D along each foot's own axes and also within half the foot width of the sole point, from the
   URDF's foot box).

Frames: world x anterior, y left, z up, origin on the floor between the ankles; lengths [m], forces [N], moments
[N·m], times [s]. Joint angles in ``trajectories.csv`` are in degrees (translations in m).

Run: ``python benchmarks/independent_checks.py [--no-readme]``. Prints a markdown table and rewrites README.md
between ``<!-- checks:start -->`` and ``<!-- checks:end -->`` (refuses when the markers are missing).
"""

from __future__ import annotations

import argparse
import json
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pinocchio as pin

from readme_blocks import markers, write_block

REPO = Path(__file__).resolve().parents[1]
START, END = markers("checks")
CASES = ("subject8_2d", "subject8_3d")
GRAVITY_M_S2 = 9.81  # [m/s²], Pinocchio's default gravity
# Goldmann & Brueggemann (2012) J Anat 221:187: isometric toe-flexor (MTP) strength at MPJ 0°, per foot [N·m]
MTP_MEAN_NM, MTP_SD_NM = 6.3, 2.6
TOE_RADIUS_M = 0.02  # [m] clearance radius of the toe tip (liftpin's judgement value: a shoe toe-cap half height)
N_DIRECTIONS = 20000  # directions of the brute-force reference distance (support_distance)
LINEAR = {"pelvis_tx", "pelvis_ty", "pelvis_tz"}  # translations [m]; every other coordinate is an angle [deg]

Box = dict[str, float]  # x_back, x_front, z_bottom, z_top [m]


@dataclass
class Row:
    """One line of the table: ``worst`` and ``limit`` already formatted with their units."""

    case: str
    check: str
    worst: str
    limit: str
    where: str
    method: str
    commit: str | None = None


# --- geometry --------------------------------------------------------------------------------------------------
def box_of(cx: float, cz: float, depth_m: float, height_m: float) -> Box:
    """Sagittal rectangle [m] of the box from its centre (x, z) [m] and its depth and height [m]."""
    return {"x_back": cx - depth_m / 2, "x_front": cx + depth_m / 2,
            "z_bottom": cz - height_m / 2, "z_top": cz + height_m / 2}


def _corners(box: Box) -> np.ndarray:
    return np.array([[x, z] for x in (box["x_back"], box["x_front"]) for z in (box["z_bottom"], box["z_top"])])


def _point_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = 0.0 if not ab.any() else float(np.clip((p - a) @ ab / (ab @ ab), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


def _point_box(p: np.ndarray, box: Box) -> float:
    dx = max(box["x_back"] - p[0], 0.0, p[0] - box["x_front"])
    dz = max(box["z_bottom"] - p[1], 0.0, p[1] - box["z_top"])
    return float(np.hypot(dx, dz))


def segment_hits_box(a: np.ndarray, b: np.ndarray, box: Box) -> bool:
    """Whether the segment a–b (x, z) [m] meets the closed rectangle (Liang–Barsky clipping, exact)."""
    d = b - a
    t0, t1 = 0.0, 1.0
    for p, q in ((-d[0], a[0] - box["x_back"]), (d[0], box["x_front"] - a[0]),
                 (-d[1], a[1] - box["z_bottom"]), (d[1], box["z_top"] - a[1])):
        if p == 0.0:
            if q < 0.0:
                return False
            continue
        t = q / p
        if p < 0.0:
            t0 = max(t0, t)
        else:
            t1 = min(t1, t)
        if t0 > t1:
            return False
    return True


def support_distance(a: np.ndarray, b: np.ndarray, box: Box, n_dir: int = N_DIRECTIONS) -> float:
    """Signed distance [m] between the segment a–b (x, z) and the rectangle by brute force over ``n_dir`` unit
    directions n: ``max_n (min over the box of n·p − max over the segment of n·p)`` (the distance when apart,
    minus the penetration depth when they overlap). A lower bound, off by up to about the segment length × π/n_dir
    when the closest direction is the segment's normal; the reference of the tests."""
    th = np.linspace(0.0, 2 * np.pi, n_dir, endpoint=False)
    n = np.stack([np.cos(th), np.sin(th)], axis=1)
    return float(np.max((n @ _corners(box).T).min(axis=1) - (n @ np.array([a, b]).T).max(axis=1)))


def exact_distance(a: np.ndarray, b: np.ndarray, box: Box) -> float:
    """Signed distance [m] between the segment a–b (x, z) [m] (a point when a = b) and the box rectangle.

    Apart: the smallest of the end points' distances to the rectangle and the corners' distances to the segment
    (two disjoint convex polygons are closest at a vertex of one). Overlapping: minus the penetration depth, the
    largest separation over the edge normals of both (the box axes and the segment's normal; separating axis
    theorem), which are the only candidates for the minimum translation. Both exact."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if segment_hits_box(a, b, box):
        normals = [np.array([1.0, 0.0]), np.array([-1.0, 0.0]), np.array([0.0, 1.0]), np.array([0.0, -1.0])]
        if (b - a).any():
            t = (b - a) / np.linalg.norm(b - a)
            normals += [np.array([-t[1], t[0]]), np.array([t[1], -t[0]])]
        n = np.array(normals)
        return min(float(np.max((n @ _corners(box).T).min(axis=1) - (n @ np.array([a, b]).T).max(axis=1))), 0.0)
    return min([_point_box(a, box), _point_box(b, box)] + [_point_segment(c, a, b) for c in _corners(box)])


# --- toes ------------------------------------------------------------------------------------------------------
def mtp_limit_Nm(strength_z: float, feet: int) -> float:  # noqa: N802
    """MTP flexor strength [N·m] of ``feet`` feet at mean + z·SD (Goldmann & Brüggemann 2012)."""
    return feet * (MTP_MEAN_NM + strength_z * MTP_SD_NM)


def toe_torque_Nm(fz_N: float, x_cop_m: float, x_mtp_m: float) -> float:  # noqa: N802, N803
    """Toe torque [N·m] the floor needs, ``Fz·max(0, x_cop − x_mtp)``: the moment about the ball of the foot
    (world x [m]) of the normal force Fz [N] at the centre of pressure ahead of it."""
    return fz_N * max(0.0, x_cop_m - x_mtp_m)


def ahead_of_mtp_m(cop_xy: np.ndarray, mtp_xy: np.ndarray, mtp_axis: np.ndarray) -> float:
    """Signed offset [m] of the centre of pressure ahead of the MTP axis, ``(cop − mtp)·(e_mtp × ẑ)``: the
    floor direction square to the toe joint's axis ``e_mtp`` (a unit vector in world axes: the sole frame's y
    axis), so that ``Fz × offset`` is the moment of the floor's vertical load about that axis. ``cop_xy``,
    ``mtp_xy``: floor positions [m] (world x, y)."""
    u = np.array([mtp_axis[1], -mtp_axis[0]])  # (e_mtp × ẑ)_xy
    return float((np.asarray(cop_xy) - np.asarray(mtp_xy)) @ u)


# --- Pinocchio -------------------------------------------------------------------------------------------------
def csv_states(model: pin.Model, table: pd.DataFrame) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """``(q, v, a)`` of every row in Pinocchio's joint order (m or rad; angles are degrees in the csv)."""
    names = list(model.names[1:])
    if model.nq != len(names) or model.nv != len(names):
        raise SystemExit(f"{model.name}: expected one coordinate per joint (nq {model.nq}, nv {model.nv})")

    def col(prefix: str) -> np.ndarray:
        m = table[[f"{prefix}_{n}" for n in names]].to_numpy(float)
        return np.where([n in LINEAR for n in names], m, np.radians(m))

    q, v, a = col("q"), col("qd"), col("qdd")
    return [(q[k], v[k], a[k]) for k in range(len(table))]


def _root(model: pin.Model, names: tuple[str, ...]) -> list[int]:
    return [model.joints[model.getJointId(n)].idx_v for n in names]


def _rnea_with(model: pin.Model, data: pin.Data, q, v, a, loads: list[tuple[int, np.ndarray, np.ndarray,
                                                                            np.ndarray]]) -> np.ndarray:
    """RNEA generalized forces with external loads ``(joint id, force, point, moment)`` in world axes [N, m,
    N·m] (placements from the last forward kinematics of ``data``)."""
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    for joint, f, p, m in loads:
        fext[joint] = fext[joint] + data.oMi[joint].actInv(pin.Force(f, np.cross(p, f) + m))
    return pin.rnea(model, data, q, v, a, fext)


def ground_wrench_2d(model: pin.Model, q, v, a, weight_N: float,  # noqa: N803
                     box_centre: np.ndarray) -> tuple[float, float, float]:
    """``(Fx [N], Fz [N], x_cop [m])`` of the floor on ``sagittal10`` at one state: the sole wrench that zeroes
    the generalized forces of pelvis_tx, pelvis_tz and pelvis_tilt, with the box load ``(W/g)(g − a_grip)`` at
    ``box_centre`` [3] (a_grip: the grip frame's classical acceleration, world axes)."""
    data = model.createData()
    grip, sole = model.getFrameId("grip"), model.getFrameId("sole")
    pin.forwardKinematics(model, data, q, v, a)
    pin.updateFramePlacements(model, data)
    a_grip = pin.getFrameClassicalAcceleration(model, data, grip, pin.LOCAL_WORLD_ALIGNED).linear
    f_box = weight_N / GRAVITY_M_S2 * (np.array([0.0, 0.0, -GRAVITY_M_S2]) - a_grip)
    j_grip, j_sole = model.frames[grip].parentJoint, model.frames[sole].parentJoint
    zero = np.zeros(3)
    tau_box = _rnea_with(model, data, q, v, a, [(j_grip, f_box, box_centre, zero)])
    tau_free = pin.rnea(model, data, q, v, a)
    root = _root(model, ("pelvis_tx", "pelvis_tz", "pelvis_tilt"))
    units = ((np.array([1.0, 0, 0]), zero), (np.array([0, 0, 1.0]), zero), (zero, np.array([0, 1.0, 0])))
    jac = np.array([(_rnea_with(model, data, q, v, a, [(j_sole, f, zero, m)]) - tau_free)[root]
                    for f, m in units]).T
    fx, fz, my = np.linalg.solve(jac, -tau_box[root])  # about the world origin, on the floor
    return float(fx), float(fz), float(-my / fz)


def _urdf_geometry(path: Path) -> dict[str, ET.Element]:
    """The first visual geometry element of every link of the URDF."""
    out = {}
    for link in ET.parse(path).getroot().iter("link"):
        geom = link.find("visual/geometry")
        if geom is not None:
            out[link.get("name")] = link.find("visual")
    return out


def _visual_z(visual: ET.Element) -> float:
    return float(visual.find("origin").get("xyz").split()[2])


def _radius(visual: ET.Element) -> float:
    shape = visual.find("geometry")[0]
    return float(shape.get("radius"))


# --- one case --------------------------------------------------------------------------------------------------
def _commit_of(*docs: dict) -> str | None:
    for doc in docs:
        for key in ("commit", "git_commit", "liftpin_commit", "git"):
            if isinstance(doc.get(key), str):
                return doc[key]
        for sub in ("provenance", "version", "liftpin"):
            if isinstance(doc.get(sub), dict):
                found = _commit_of(doc[sub])
                if found:
                    return found
    return None


def _t(table: pd.DataFrame, k: int) -> str:
    return f"t = {table['time_s'][k]:.3f} s"


def check_case(folder: Path, csv: str = "trajectories.csv") -> list[Row]:
    """All checks of one result folder: of its lift (``trajectories.csv``), or of its standing up after the
    set-down (``stand_up.csv``, ``motion.stand_up``: no load in the hands, the box on the table, so only the
    toe, ground-reaction and COP checks)."""
    task = json.loads((folder / "task.json").read_text(encoding="utf-8"))
    result = json.loads((folder / "result.json").read_text(encoding="utf-8"))
    table = pd.read_csv(folder / csv)
    lift = csv == "trajectories.csv"
    model_name = task["study"]["model"]
    urdf = REPO / "models" / "urdf" / f"{model_name}.urdf"
    subject_file = REPO / "models" / "urdf" / "subject.json"
    case, commit = folder.name if lift else f"{folder.name} (standing up)", _commit_of(result, task)
    if not urdf.exists() or not subject_file.exists():
        return [Row(case, "all", "skipped", "", f"{urdf.name} or subject.json missing in models/urdf", "")]
    subject = json.loads(subject_file.read_text(encoding="utf-8"))
    if subject["subject"]["name"] != task["study"]["subject"]:
        raise SystemExit(f"{subject_file}: subject {subject['subject']['name']}, the task's is "
                         f"{task['study']['subject']}")
    z = float(subject["subject"]["strength_z"])
    weight_N = float(result["weight_N"]) if lift else 0.0  # noqa: N806  the box left in the hands
    body_weight_N = float(subject["subject"]["mass_kg"]) * GRAVITY_M_S2  # noqa: N806
    tols = result.get("check_grid", {}).get("tolerances", {})
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    visuals = _urdf_geometry(urdf)
    states = csv_states(model, table)
    spatial = model_name != "sagittal10"
    sides = ("_r", "_l") if spatial else ("",)
    col = task["collision"]
    bx = task["box"]
    n = len(table)

    # --- per-sample kinematics, ground reaction, toe torque and COP margins
    toe_need = {s: np.zeros(n) for s in sides}
    ahead = {s: np.zeros(n, bool) for s in sides}
    cop_margin = {s: np.zeros(n) for s in sides}
    cop_edge: dict[str, list[str]] = {s: [] for s in sides}
    grf_dev = np.zeros((n, 2))  # 2D: |ΔFz| [N], |Δx_cop| [m]; 3D: root force [N], root moment [N·m]
    az_dev = np.zeros(n)
    clearance = np.full(n, np.inf)
    clear_name: list[str] = []
    corner = np.full(n, np.inf)
    knee_r = {s: float(col["knee_m"]) if col["knee_m"] is not None else _radius(visuals[f"thigh{s}"])
              for s in sides}
    head_z = _visual_z(visuals["head"])
    half_width = {s: float(visuals[f"foot{s}"].find("geometry/box").get("size").split()[1]) / 2 for s in sides}
    for k, (q, v, a) in enumerate(states):
        pin.forwardKinematics(model, data, q, v, a)
        pin.updateFramePlacements(model, data)

        def frame(name: str) -> np.ndarray:
            return data.oMf[model.getFrameId(name)].translation.copy()

        def joint(name: str) -> np.ndarray:
            return data.oMi[model.getJointId(name)].translation.copy()

        centre = (np.array([table["box_x_m"][k], table["box_y_m"][k] if spatial else 0.0, table["box_z_m"][k]])
                  if lift else np.zeros(3))
        if spatial:
            grips = [model.getFrameId(f"grip{s}") for s in sides]
            a_centre = np.mean([pin.getFrameClassicalAcceleration(model, data, g, pin.LOCAL_WORLD_ALIGNED).linear
                                for g in grips], axis=0)
            az_dev[k] = abs(a_centre[2] - table["box_az_m_s2"][k]) if lift else 0.0
            f_box = weight_N / GRAVITY_M_S2 * (np.array([0.0, 0.0, -GRAVITY_M_S2]) - a_centre)
            loads = [(model.frames[grips[0]].parentJoint, f_box, centre, np.zeros(3))]
            for s in sides:
                f = np.array([table[f"grf{s}_{c}_N"][k] for c in "xyz"])
                p = np.array([table[f"cop{s}_{c}_m"][k] for c in "xyz"])
                m = np.array([0.0, 0.0, table[f"free_moment{s}_Nm"][k]])
                loads.append((model.frames[model.getFrameId(f"sole{s}")].parentJoint, f, p, m))
            tau = _rnea_with(model, data, q, v, a, loads)
            root = _root(model, ("pelvis_tx", "pelvis_ty", "pelvis_tz", "pelvis_tilt", "pelvis_list",
                                 "pelvis_rotation"))
            grf_dev[k] = np.abs(tau[root[:3]]).max(), np.abs(tau[root[3:]]).max()
            ground = {s: (table[f"grf{s}_z_N"][k], table[f"cop{s}_x_m"][k], table[f"cop{s}_y_m"][k]) for s in sides}
        else:
            _, fz, x_cop = ground_wrench_2d(model, q, v, a, weight_N, centre)
            pin.forwardKinematics(model, data, q, v, a)  # ground_wrench_2d used its own data
            pin.updateFramePlacements(model, data)
            grf_dev[k] = abs(fz - table["grf_z_N"][k]), abs(x_cop - table["cop_x_m"][k])
            ground = {"": (fz, x_cop, 0.0)}
        for s in sides:
            fz, x_cop, y_cop = ground[s]
            # distances along the foot's own axes (3D: the sole frame's x and y, the foot may turn or tilt within
            # its ±2 mm band; 2D: world x)
            axes = data.oMf[model.getFrameId(f"sole{s}")].rotation if spatial else np.eye(3)
            cop = np.array([x_cop, y_cop, 0.0])

            def along(point: np.ndarray, axis: int, cop: np.ndarray = cop, axes: np.ndarray = axes) -> float:
                d = cop - point
                return float(d[:2] @ axes[:2, axis])  # the COP's offset from ``point`` on the floor, foot axes

            # the moment of Fz about the MTP axis (the sole frame's y axis): offset square to it on the floor
            x_rel_mtp = ahead_of_mtp_m(cop[:2], frame(f"mtp{s}")[:2], axes[:, 1])
            toe_need[s][k] = toe_torque_Nm(fz, x_rel_mtp, 0.0)
            ahead[s][k] = x_rel_mtp > 0
            margins = {"heel": along(frame(f"heel{s}"), 0), "toe tip": -along(frame(f"toe{s}"), 0)}
            if spatial:
                out = along(frame(f"sole{s}"), 1) * (1.0 if s == "_l" else -1.0)  # [m] towards the outside
                margins["lateral edge" if out > 0 else "medial edge"] = half_width[s] - abs(out)
            edge = min(margins, key=margins.get)
            cop_margin[s][k] = margins[edge]
            cop_edge[s].append(edge)

        if not lift:  # no box in the hands
            continue
        # capsules: (name, a, b, radius), projected on x–z
        caps = []
        for s in sides:
            ankle, knee, hip = joint(f"ankle_dorsiflexion{s}"), joint(f"knee_flexion{s}"), joint(f"hip_flexion{s}")
            toe = frame(f"toe{s}")
            caps += [(f"toe{s}", toe, toe, TOE_RADIUS_M), (f"shank{s}", ankle, knee, col["shank_m"]),
                     (f"knee{s}", knee, knee, knee_r[s]), (f"thigh{s}", knee, hip, col["thigh_m"])]
        hip = np.mean([joint(f"hip_flexion{s}") for s in sides], axis=0)
        head = data.oMf[model.getFrameId("head")]
        head_centre = head.act(np.array([0.0, 0.0, head_z]))
        caps += [("trunk", hip, head.translation.copy(), col["trunk_m"]), ("head", head_centre, head_centre,
                                                                            col["head_m"])]
        box = box_of(table["box_x_m"][k], table["box_z_m"][k], bx["depth_m"], bx["height_m"])
        worst = min(((exact_distance(p[[0, 2]], r[[0, 2]], box) - rad, name) for name, p, r, rad in caps))
        clearance[k] = worst[0]
        clear_name.append(worst[1])
        if k < n - 1:  # it rests on the table at the end
            corner[k] = max(box["z_bottom"] - task["table"]["height_m"], task["table"]["edge_x_m"] - box["x_front"])

    # --- rows
    rows = []
    feet = 1 if spatial else 2
    limit = mtp_limit_Nm(z, feet)
    margin_toe = 1e-6 * body_weight_N  # [N·m] liftpin's node margin of the toe row, 1e-6 × BW × 1 m
    worst_side = max(sides, key=lambda s: toe_need[s].max())
    k = int(np.argmax(toe_need[worst_side]))
    per_foot = ", ".join(f"{s[1:]} {toe_need[s].max():.4f}" for s in sides) if spatial else ""
    n_ahead = ", ".join(f"{int(ahead[s].sum())}" + (f" ({s[1:]})" if s else "") for s in sides)
    excess = toe_need[worst_side].max() - limit
    rows.append(Row(
        case, "toe torque Fz·max(0, x_cop − x_mtp)" + (" per foot" if spatial else ", both feet"),
        f"{toe_need[worst_side].max():.4f} N·m ({excess:+.1e} N·m vs the limit" + (f"; {per_foot}" if spatial else "")
        + ")",
        f"≤ {limit:.4f} N·m (6.3 + {z:g}·2.6{', ×2' if not spatial else ''}; liftpin's node margin "
        f"{margin_toe:.1e} N·m)",
        f"{_t(table, k)}{' (' + worst_side[1:] + ')' if spatial else ''}; COP ahead of the mtp on {n_ahead} of "
        f"{n} samples",
        "ground wrench by numeric RNEA (floating base residual zero), "
        + ("box load at the box centre" if lift else "no load") if not spatial
        else "per-foot GRF/COP columns of trajectories.csv, Pinocchio mtp_r/mtp_l frames", commit))
    if spatial:
        kf, km = int(np.argmax(grf_dev[:, 0])), int(np.argmax(grf_dev[:, 1]))
        rows.append(Row(case, "csv foot wrenches against the motion", f"{grf_dev[kf, 0]:.1e} N, "
                        f"{grf_dev[km, 1]:.1e} N·m", "0 (floating base unactuated)",
                        f"{_t(table, kf)} (force), {_t(table, km)} (moment)"
                        + (f"; box az vs grips {az_dev.max():.1e} m/s²" if lift else ""),
                        "RNEA root generalized forces with both csv foot wrenches"
                        + (" and the box load (W/g)(g − a_grips) at the box centre (the resultant of both hands' "
                           "forces at their grips and their couples)" if lift else ", no load"),
                        commit))
    else:
        kf = int(np.argmax(grf_dev[:, 0]))
        rows.append(Row(case, "re-derived ground reaction against the csv", f"ΔFz {grf_dev[:, 0].max():.1e} N, "
                        f"Δx_cop {grf_dev[:, 1].max():.1e} m", "0 (the csv has 8 significant digits)", _t(table, kf),
                        "numeric RNEA against grf_z_N, cop_x_m", commit))
    if lift:
        rows += _box_rows(case, table, task, tols, clearance, clear_name, corner, spatial, commit)
    worst_side = min(sides, key=lambda s: cop_margin[s].min())
    k = int(np.argmin(cop_margin[worst_side]))
    rows.append(Row(case, "centre of pressure inside the foot", f"{cop_margin[worst_side][k] * 1e3:.3f} mm",
                    "≥ 0", f"{cop_edge[worst_side][k]}{' (' + worst_side[1:] + ')' if spatial else ''}, {_t(table, k)}",
                    ("RNEA COP" if not spatial else "csv COP") + " between Pinocchio heel and toe frames"
                    + (", along each foot's own axes (Pinocchio sole frame); lateral: distance to the sole point "
                       "≤ half the foot width" if spatial else ""), commit))
    return rows


def _box_rows(case: str, table: pd.DataFrame, task: dict, tols: dict, clearance: np.ndarray, clear_name: list[str],
              corner: np.ndarray, spatial: bool, commit: str | None) -> list[Row]:
    """The box's rows of a lift: its worst clearance of the body capsules and of the table edge."""
    col = task["collision"]
    rows = []
    k = int(np.argmin(clearance))
    tol_body = tols.get("box_clears_body")
    rows.append(Row(case, "box into a body capsule (worst clearance)", f"{clearance[k] * 1e3:.2f} mm",
                    f"≥ δ = {col['tolerance_m'] * 1e3:g} mm at the nodes"
                    + (f", ≥ {(col['tolerance_m'] - tol_body) * 1e3:g} mm between them (check tolerance "
                       f"{tol_body * 1e3:g} mm)" if tol_body is not None else ""),
                    f"{clear_name[k]}, {_t(table, k)}",
                    "exact segment–rectangle distance − radius, Pinocchio kinematics"
                    + (", sagittal projection" if spatial else ""), commit))
    k = int(np.argmin(corner))
    tol_table = tols.get("box_clears_table")
    rows.append(Row(case, "box corner into the table", f"{corner[k] * 1e3:.3f} mm",
                    "≥ 0" + (f" (liftpin: 1 mm at the nodes, check tolerance {tol_table * 1e3:g} mm)"
                             if tol_table is not None else ""),
                    f"{_t(table, k)} (all samples but the last)",
                    "max(z_bottom − table height, edge x − x_front)", commit))
    return rows


def markdown(rows: list[Row]) -> str:
    """The rows as a markdown table (with a commit column only when some result folder records its commit)."""
    with_commit = any(r.commit for r in rows)
    head = ["case", "check", "worst", "limit", "where / when", "method"] + (["commit"] if with_commit else [])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [f"`{r.case}`", r.check, r.worst, r.limit, r.where, r.method] + ([r.commit or ""] if with_commit
                                                                                  else [])
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(lines)


def rewrite_readme(table: str, readme: Path = REPO / "README.md") -> None:
    """Replace the block between the markers of ``readme``; refuse when they are missing."""
    stamp = ("Generated by `python benchmarks/independent_checks.py` from the committed `export/subject8_2d` and "
             "`export/subject8_3d` (which `make run` regenerates), outside liftpin's problem code:")
    write_block("checks", f"{stamp}\n\n{table}", readme)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-readme", action="store_true", help="print only; leave README.md alone")
    parser.add_argument("--folder", type=Path, action="append", default=None,
                        help="check this output folder of `liftpin predict` instead (repeatable; implies --no-readme)")
    args = parser.parse_args()
    start = time.perf_counter()
    rows: list[Row] = []
    folders = args.folder or [REPO / "export" / case for case in CASES]
    for folder in folders:
        case = folder.name
        if not all((folder / f).exists() for f in ("trajectories.csv", "result.json", "task.json")):
            print(f"{case}: skipped, export/{case} or one of its trajectories.csv, result.json, task.json is absent")
            continue
        rows += check_case(folder)
        if (folder / "stand_up.csv").exists():  # motion.stand_up: the standing up after the set-down
            rows += check_case(folder, "stand_up.csv")
    if not rows:
        raise SystemExit("no result folder to check")
    table = markdown(rows)
    print(table)
    print(f"\n({time.perf_counter() - start:.1f} s)")
    if not args.no_readme and args.folder is None:
        rewrite_readme(table)


if __name__ == "__main__":
    main()
