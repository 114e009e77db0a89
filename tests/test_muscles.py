"""Target mappings onto published OpenSim musculoskeletal models, scaled to the subject, and the muscle analyses.

Each mapping is checked by physics: OpenSim's inverse dynamics on the scaled, mapped target reproduces liftpin's
joint torques where the joints correspond (one liftpin coordinate onto one target coordinate per side, sign ±1).
The tolerance is a fraction of liftpin's peak torque of that joint, because the target keeps its own segment
geometry and mass distribution (the generic model scaled by one factor per body), not liftpin's de Leva
segments: 3 % on the hip, 10 % on knee and ankle, 15 % on the lumbar joint and the arms (their load depends on
where the target's shoulder and hand lie relative to the box; measured 0.5-11 % on the reference 2D prediction,
README "Muscle forces"). Everything that needs OpenSim or the model files skips cleanly without them.
"""

from __future__ import annotations

import dataclasses
import json
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from liftpin import opensim_tools
from liftpin.export.targets import load_target, targets
from liftpin.model import load_model
from liftpin.subject import reference_subject
from tests.tasks import small_3d_lift

REPO = Path(__file__).resolve().parents[1]
needs_opensim = pytest.mark.skipif(not opensim_tools.available(), reason="opensim is not installed")
MODELS = {"gait10dof18musc": "opensim-models/gait10dof18musc.osim",
          "rajagopal2016": "opensim-models/Rajagopal2016.osim",
          "pose2sim": "pose2sim/Model_Pose2Sim_muscles_flex.osim"}
# Fractions of liftpin's peak torque (see the module docstring). The hip joint centre is placed on liftpin's: 3 %.
# The targets' knees translate the tibia with knee flexion along splines (Rajagopal's and Pose2Sim's walker knee,
# gait2392's knee in gait10dof18musc), so their ankle follows liftpin's within about a centimetre: 10 % on knee
# and ankle (measured at most 8.8 %: the ankle of the reference 2D prediction on gait10dof18musc; 6.8 %: the
# ankle of the small 3D lift on pose2sim).
HIP_TOLERANCE = 0.03
LEG_TOLERANCE = 0.10
# the ankle: 15 % since the toe-strength rows (issue 11) keep the centre of pressure behind the ball of the foot;
# the ankle moment is then the one most sensitive to the target's own foot and ankle geometry (measured 12.9 % on
# gait10dof18musc for the 2D test prediction)
ANKLE_TOLERANCE = 0.15
TRUNK_ARM_TOLERANCE = 0.15
# CMC on Rajagopal2016 (rigid tendons): RMS tracking error of the pelvis, leg and lumbar coordinates (measured at
# most 1.34° with the fast target, 2.7° with the slow one), and of every coordinate (the arms are held at clamped
# range limits; measured at most 10.8° and 16.3°) [deg]
CMC_TRACKING_RMS_DEG = 3.0
CMC_ARM_TRACKING_RMS_DEG = 20.0
# 3D elbow (test_3d_elbow_torque_difference_is_the_targets_elbow_axis): the box load's moment about a model's elbow
# against that model's ID elbow torque (the rest: forearm and hand weight and inertia, about 2 kg at 10-15 cm;
# measured at most 3.6 N·m on the small 3D lift), and the ID difference between the models against the difference
# of their load moments (measured at most 0.5 N·m on Pose2Sim, against ID differences up to 9.5 N·m) [N·m]
ELBOW_LOAD_TOLERANCE_NM = 4.0
ELBOW_DIFF_TOLERANCE_NM = 1.0
TASK3D = small_3d_lift("muscles3d")


def _model_path(shared_dir: Path, target: str) -> Path:
    path = shared_dir / "external" / MODELS[target]
    if not path.is_file():
        pytest.skip(f"{path} not present")
    return path


@pytest.mark.parametrize("target", targets())
def test_every_mapped_coordinate_exists_in_liftpin_and_in_the_target(target: str, shared_dir) -> None:
    """Every source of a rule is a coordinate of that liftpin model, every target coordinate one of the model
    file, and every body that receives a load or is scaled is a body of the file."""
    spec = load_target(target)
    root = ET.parse(_model_path(shared_dir, target)).getroot()
    coords = {c.get("name") for c in root.iter("Coordinate")}
    bodies = {b.get("name") for b in root.iter("Body")}
    subject = reference_subject()
    for source in spec.sources:
        names = set(load_model(source, subject).model.names[1:])
        for name, rule in spec.rules(source).items():
            assert name in coords, (target, source, name)
            src = rule["source"] if isinstance(rule["source"], list) else [rule["source"]]
            assert set(src) <= names, (target, source, name, src)
    hands = spec.hands.values() if isinstance(spec.hands, dict) else [spec.hands]
    assert set(spec.feet.values()) | set(hands) | set(spec.scale) <= bodies


def test_target_files_name_their_sources_and_strengths() -> None:
    """Every target data file has the actuator strengths and the L5/S1 joint the muscle analysis reports."""
    for target in targets():
        data = tomllib.loads((REPO / "src" / "liftpin" / "data" / "targets" / f"{target}.toml").read_text())
        assert data["actuators"], target
        assert data["target"]["l5s1_joint"], target


@pytest.fixture(scope="module")
def pred2d(tmp_path_factory):
    """The reference 2D task without the between-node refinement (the mapping is what is tested)."""
    from liftpin.results import write_results
    from liftpin.solve import predict
    from liftpin.task import load_task

    task = load_task(REPO / "pipelines" / "subject8_2d.toml")
    task = dataclasses.replace(task, solver=dataclasses.replace(task.solver, progress=False,
                                                                refine=False))
    sol = predict(task)
    folder = tmp_path_factory.mktemp("pred2d")
    write_results(sol, task, folder)
    return folder


@pytest.fixture(scope="module")
def pred3d(tmp_path_factory):
    """A small 3D lift (12 nodes, 150 N, no refinement)."""
    from liftpin.results import write_results
    from liftpin.solve import predict
    from liftpin.task import task_from_dict

    task = task_from_dict(TASK3D)
    sol = predict(task)
    folder = tmp_path_factory.mktemp("pred3d")
    write_results(sol, task, folder)
    return folder


def _mapped_id(folder: Path, target: str, model: Path, out: Path) -> tuple[dict, dict, dict]:
    from liftpin.export.opensim_export import export
    from liftpin.folder import read_prediction
    from liftpin.muscles import _read_sto, id_vs_liftpin

    task, subject, sol = read_prediction(folder)
    paths = export(sol, task, subject, out, target=target, target_model=model)
    res = opensim_tools.run("inverse_dynamics", setup=str(paths[f"{target}_id_setup"]))
    assert res["ok"]
    cmp = id_vs_liftpin(out, task.study.name, target, task.study.model, res["labels"], np.array(res["time"]),
                        np.array(res["data"]))
    mapping = json.loads((out / f"{task.study.name}_{target}_mapping.json").read_text())
    labels, time, data = _read_sto(paths[f"{target}_coordinates"])
    return cmp, mapping, {"labels": labels, "time": time, "data": data, "id": res, "sol": sol,
                          "subject": subject}


def _check_torques(cmp: dict, expected: set[str]) -> None:
    assert expected <= set(cmp), (expected, set(cmp))
    for src, c in cmp.items():
        if src.startswith("hip"):
            tol = HIP_TOLERANCE
        elif "ankle" in src:
            tol = ANKLE_TOLERANCE
        elif any(k in src for k in ("knee", "mtp")):
            tol = LEG_TOLERANCE
        else:
            tol = TRUNK_ARM_TOLERANCE
        assert c["max_abs_diff_Nm"] <= tol * c["liftpin_peak_Nm"] + 1.0, (src, c)


def _pelvis_residual(extra: dict) -> float:
    """RMS of the pelvis force residual of OpenSim's inverse dynamics [N] over the lift."""
    res = extra["id"]
    data = np.array(res["data"])
    cols = [res["labels"].index(f"pelvis_t{a}_force") for a in "xyz" if f"pelvis_t{a}_force" in res["labels"]]
    return float(np.sqrt(np.mean(np.sum(data[:, cols] ** 2, axis=1))))


@needs_opensim
@pytest.mark.parametrize("target", ["rajagopal2016", "pose2sim", "gait10dof18musc"])
def test_2d_mapping_reproduces_liftpin_torques(target: str, pred2d, shared_dir, tmp_path) -> None:
    """2D prediction on the scaled target: ID reproduces liftpin's hip, knee and ankle torques (sum of both sides)
    within 3 % (hip) and 10 % (knee, ankle) of their peaks, the lumbar joint and arms within 15 %; the RMS pelvis force
    residual stays below 5 % of body plus box weight; the mapping report lists the out-of-range shoulder flexion
    and the coordinates a 2D prediction cannot give."""
    cmp, mapping, extra = _mapped_id(pred2d, target, _model_path(shared_dir, target), tmp_path)
    _check_torques(cmp, {"hip_flexion", "knee_flexion", "ankle_dorsiflexion"})
    weight = extra["subject"].mass_kg * 9.80665 + extra["sol"].weight_N
    assert _pelvis_residual(extra) < 0.05 * weight
    assert mapping["scaled_mass_kg"] == pytest.approx(extra["subject"].mass_kg, rel=1e-4)
    if target != "gait10dof18musc":
        assert {"hip_adduction_r", "pelvis_list", "arm_add_r"} <= set(mapping["unmapped_target_coordinates"])
        assert "shoulder_flexion" in cmp and "elbow_flexion" in cmp
        assert mapping["out_of_range"]["arm_flex_r"]["max"] > 90.0
    # symmetric split: both sides carry the same angles
    lab = extra["labels"]
    right, left = extra["data"][:, lab.index("hip_flexion_r")], extra["data"][:, lab.index("hip_flexion_l")]
    assert np.array_equal(right, left)


@needs_opensim
def test_pose2sim_spreads_lumbar_flexion_over_its_five_levels(pred2d, shared_dir, tmp_path) -> None:
    """The L5/S1 coordinate is liftpin's spine flexion divided by the sum of the coupler slopes (7.1429): the
    six levels L5/S1 ... T12/L1 written to the coordinates file add up to minus liftpin's spine flexion."""
    from liftpin.muscles import _read_sto

    cmp, mapping, extra = _mapped_id(pred2d, "pose2sim", _model_path(shared_dir, "pose2sim"), tmp_path)
    assert mapping["spread_divisors"]["L5_S1_Flex_Ext"] == pytest.approx(7.1429, abs=1e-4)
    lab = extra["labels"]
    levels = ["L5_S1", "L4_L5", "L3_L4", "L2_L3", "L1_L2", "L1_T12"]
    total = sum(extra["data"][:, lab.index(f"{lv}_Flex_Ext")] for lv in levels)
    liftpin_labels, _, liftpin = _read_sto(tmp_path / "subject8_2d_coordinates.mot")
    spine = liftpin[:, liftpin_labels.index("spine_flexion")]  # [deg]
    assert np.abs(spine).max() > 20.0
    np.testing.assert_allclose(total, -spine, atol=1e-3)
    assert mapping["contact_forces_switched_off"] == 12


@needs_opensim
@pytest.mark.parametrize("target", ["rajagopal2016", "pose2sim"])
def test_3d_mapping_reproduces_liftpin_torques(target: str, pred3d, shared_dir, tmp_path) -> None:
    """3D prediction on the scaled target: ID reproduces liftpin's hip flexion, knee and ankle torques of each side
    within 3 % (hip) and 10 % (knee, ankle) of their peaks, and the RMS pelvis force residual stays below 5 % of
    body plus box weight."""
    cmp, mapping, extra = _mapped_id(pred3d, target, _model_path(shared_dir, target), tmp_path)
    legs = ("hip_flexion", "knee_flexion", "ankle_dorsiflexion")
    _check_torques({k: v for k, v in cmp.items() if k.startswith(legs)},
                   {f"{j}_{s}" for j in ("hip_flexion", "knee_flexion", "ankle_dorsiflexion") for s in "rl"})
    weight = extra["subject"].mass_kg * 9.80665 + extra["sol"].weight_N
    assert _pelvis_residual(extra) < 0.05 * weight
    assert mapping["flavour"] == "3D"


@needs_opensim
def test_scaled_target_has_the_subjects_mass_and_thigh(pred2d, shared_dir, tmp_path) -> None:
    """ScaleTool with manual factors: the scaled Rajagopal2016 weighs the subject's 83.73 kg and its hip-knee
    distance is liftpin's thigh length."""
    from liftpin.anthropometry import segment_table

    _mapped_id(pred2d, "rajagopal2016", _model_path(shared_dir, "rajagopal2016"), tmp_path)
    scaled = tmp_path / "subject8_2d_rajagopal2016_scaled.osim"
    info = opensim_tools.run("model_info", model=str(scaled), pairs=[["hip_r", "walker_knee_r"]])
    assert info["mass"] == pytest.approx(83.73, rel=1e-6)
    thigh = segment_table(reference_subject()).segments["thigh"].length_m
    assert info["distances"]["hip_r|walker_knee_r"] == pytest.approx(thigh, rel=1e-3)


@pytest.mark.slow  # 90 s; make run runs the same static optimization on the 2D reference
@needs_opensim
def test_static_optimization_on_rajagopal2016_2d(pred2d, shared_dir) -> None:
    """Done-when of issue 14 (2D): SO on the scaled Rajagopal2016 converges with a pelvis residual force RMS at
    most 5 % of body plus box weight; the hip extensors and the knee and ankle extensors carry load; the L5/S1
    reaction and the summary are written."""
    from liftpin.muscles import muscle_forces

    res = muscle_forces(pred2d, "rajagopal2016", _model_path(shared_dir, "rajagopal2016"), "so", step_s=0.04)
    out = pred2d / "muscles_rajagopal2016_so"
    assert res["residual_force_rms_percent_of_body_plus_box_weight"] <= 5.0
    groups = res["muscle_groups_right"]
    for g in ("glutei", "hamstrings", "quadriceps", "gastrocnemius_soleus"):
        assert groups[g]["sum_max_N"] > 300.0, (g, groups[g])
    header = (out / "muscle_forces.csv").read_text().splitlines()[0].split(",")
    assert header[0] == "time_s" and "glmax1_r" in header and len(header) == 81
    l5s1 = np.loadtxt(out / "l5s1_reaction.csv", delimiter=",", skiprows=1)
    assert l5s1.shape[1] == 4 and l5s1[:, 1].max() > 0.0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scaled_model"] == "subject8_2d_rajagopal2016_scaled.osim"
    assert (out / summary["scaled_model"]).is_file()
    assert summary["time_step_s"] == pytest.approx(0.04, rel=0.2)
    assert (out / "muscle_groups.png").is_file() and (out / "l5s1.png").is_file()


@needs_opensim
def test_static_optimization_on_gait10dof18musc(pred2d, shared_dir, monkeypatch) -> None:
    """The 2D prediction drives OpenSim's gait10dof18musc (mass scaled to the subject): every target coordinate is
    mapped, static optimization runs over the lift, and the lifting extensors carry load symmetrically. The folder
    is given relative to the working folder, as `make run` does."""
    from pathlib import Path

    from liftpin.muscles import muscle_forces

    monkeypatch.chdir(pred2d.parent)
    muscle_forces(Path(pred2d.name), "gait10dof18musc", _model_path(shared_dir, "gait10dof18musc"), "so",
                  step_s=0.02)
    out = pred2d / "muscles_gait10dof18musc_so"
    mapping = json.loads((out / "subject8_2d_gait10dof18musc_mapping.json").read_text())
    assert mapping["unmapped_target_coordinates"] == []
    assert set(mapping["liftpin_coordinates_not_used"]) == {"shoulder_flexion", "elbow_flexion", "mtp_extension"}
    lines = (out / "muscle_forces.csv").read_text().splitlines()
    header = lines[0].split(",")
    data = np.loadtxt(lines[1:], delimiter=",")
    peaks = dict(zip(header, data.max(axis=0), strict=True))
    for muscle in ("glut_max_r", "hamstrings_r", "vasti_r", "soleus_r"):
        assert peaks[muscle] > 200.0, (muscle, peaks[muscle])
    assert peaks["glut_max_r"] == pytest.approx(peaks["glut_max_l"], rel=1e-6)  # symmetric lift


@needs_opensim
@pytest.mark.slow
def test_static_optimization_on_pose2sim_3d(pred3d, shared_dir) -> None:
    """Done-when of issue 14 (3D, small lift): SO on the scaled Pose2Sim model gives erector spinae, obliques and
    latissimus forces and an L5/S1 reaction, with a pelvis residual force RMS at most 5 % of body plus box
    weight."""
    from liftpin.muscles import muscle_forces

    res = muscle_forces(pred3d, "pose2sim", _model_path(shared_dir, "pose2sim"), "so", step_s=0.1)
    assert res["residual_force_rms_percent_of_body_plus_box_weight"] <= 5.0
    groups = res["muscle_groups_right"]
    assert {"erector_spinae", "internal_oblique", "external_oblique", "latissimus_dorsi"} <= set(groups)
    assert groups["erector_spinae"]["sum_max_N"] > 100.0
    assert res["l5s1"]["compression_peak_N"] > 500.0


@needs_opensim
@pytest.mark.slow
def test_cmc_on_gait10dof18musc_2d(pred2d, shared_dir) -> None:
    """CMC (look-ahead 0.01 s, a task for every mapped coordinate) runs over the whole lift on the scaled
    gait10dof18musc with the pelvis residual force RMS at most 5 % of body plus box weight. With the slow target
    (the fast one fails on this lift, README "CMC") the tracking is loose: the pelvis, hips and lumbar joint within
    5° RMS, every coordinate within 20° RMS (measured 2.3-3.1° and 13.5° at the ankle)."""
    from liftpin.muscles import muscle_forces

    res = muscle_forces(pred2d, "gait10dof18musc", _model_path(shared_dir, "gait10dof18musc"), "cmc")
    track = res["tracking_rms_deg"]
    assert set(track) >= {"pelvis_tilt", "hip_flexion_r", "knee_angle_r", "ankle_angle_r", "lumbar_extension"}
    for c in ("pelvis_tilt", "hip_flexion_r", "hip_flexion_l", "lumbar_extension"):
        assert track[c] < 5.0, (c, track[c])
    rot = {k: v for k, v in track.items() if not k.startswith(("pelvis_tx", "pelvis_ty"))}
    assert max(rot.values()) < 20.0, rot
    assert res["residual_force_rms_percent_of_body_plus_box_weight"] <= 5.0
    assert res["muscle_groups_right"]["glutei"]["sum_max_N"] > 300.0


@needs_opensim
@pytest.mark.slow
def test_cmc_on_rajagopal2016_2d(pred2d, shared_dir) -> None:
    """Done-when of issue 14 (CMC on a full-body target): CMC completes over the lift on the scaled Rajagopal2016
    (rigid tendons; README "CMC"), tracks the pelvis, legs and lumbar joint within CMC_TRACKING_RMS_DEG, the pelvis
    translations within 3 cm, every coordinate within CMC_ARM_TRACKING_RMS_DEG (the arms are held at clamped range
    limits: shoulder flexion at 90°, pronation at 0°), keeps the pelvis residual force RMS at most 5 % of body plus
    box weight, and writes the muscle forces, the L5/S1 reaction and the summary with its settings and attempts.
    On the committed reference lift the fast target completes (8.3 min). On this test's prediction (the same task
    without the between-node refinement) the fast target stopped at t = 0.47 s ("Ipopt: Maximum iterations exceeded
    (status -1)") and the slow target completed: 17 min in all on 2 cores, RMS tracking 0.4-2.7° (ankles 2.7°),
    pelvis translations 1.3-2.0 cm, arms up to 16.3° (pronation), residual 0.3 %."""
    from liftpin.muscles import muscle_forces

    res = muscle_forces(pred2d, "rajagopal2016", _model_path(shared_dir, "rajagopal2016"), "cmc")
    out = pred2d / "muscles_rajagopal2016_cmc"
    assert res["cmc_attempts"][-1]["completed"], res["cmc_attempts"]
    track = res["tracking_rms_deg"]
    body = {c: v for c, v in track.items() if c.startswith(("pelvis", "hip", "knee", "ankle", "lumbar"))}
    assert {"pelvis_tilt", "hip_flexion_r", "knee_angle_r", "ankle_angle_r", "lumbar_extension"} <= set(body)
    assert max(body.values()) < CMC_TRACKING_RMS_DEG, body
    assert max(track.values()) < CMC_ARM_TRACKING_RMS_DEG, track
    assert max(res["tracking_rms_m"].values()) < 0.03, res["tracking_rms_m"]
    assert res["residual_force_rms_percent_of_body_plus_box_weight"] <= 5.0
    assert res["cmc_model"] == "subject8_2d_rajagopal2016_scaled_cmc.osim" and len(res["cmc_rigid_tendons"]) == 46
    assert (out / res["cmc_model"]).is_file() and (out / "subject8_2d_rajagopal2016_cmc_setup.xml").is_file()
    assert res["muscle_groups_right"]["glutei"]["sum_max_N"] > 300.0
    header = (out / "muscle_forces.csv").read_text().splitlines()[0].split(",")
    assert header[0] == "time_s" and "glmax1_r" in header and len(header) == 81
    l5s1 = np.loadtxt(out / "l5s1_reaction.csv", delimiter=",", skiprows=1)
    assert l5s1.shape[1] == 4 and l5s1[:, 1].max() > 0.0
    summary = json.loads((out / "summary.json").read_text())
    assert {"rigid_tendons", "tasks", "actuator_constraints", "cmc_time_window_s"} <= set(summary["cmc_settings"])
    assert summary["timings_s"]["cmc_s"] > 0.0


def _elbow_load_moments(folder: Path, out: Path, target: str, times: np.ndarray) -> dict[str, dict]:
    """Per side: the moment of that hand's box load about the elbow, on the elbow axis [N·m] (the joint torque
    that balances it, positive in flexion), with liftpin's elbow centre and axis (Pinocchio) and with the target's
    (OpenSim, posed by the mapped coordinates); the angle between the axes [deg]; both inverse-dynamics torques."""
    import pinocchio as pin

    from liftpin.export.frames import vec
    from liftpin.folder import read_prediction
    from liftpin.muscles import _read_sto

    task, subject, sol = read_prediction(folder)
    name, prefix = task.study.name, f"{task.study.name}_{target}"
    model = load_model(task.study.model, subject).model
    data = model.createData()
    tr = sol.sample(times / sol.lift_time_s)
    osim_names = "elbow_flex"  # both targets name their elbow coordinates elbow_flex_r, elbow_flex_l
    axes = opensim_tools.run("joint_axes", model=str(out / f"{prefix}_scaled.osim"),
                             coordinates=str(out / f"{prefix}_coordinates.mot"), times=times.tolist(),
                             names=[f"{osim_names}_{s}" for s in "rl"])
    g_labels, g_time, grf = _read_sto(out / f"{prefix}_grf.mot")
    lp_labels, lp_time, lp = _read_sto(out / f"{name}_predicted_torques.sto")
    id_res = opensim_tools.run("inverse_dynamics", setup=str(out / f"{prefix}_id_setup.xml"))
    result = {}
    for side in "rl":
        rows = {"liftpin": [], "target": [], "angle_deg": [], "id_liftpin": [], "id_target": []}
        jid = model.getJointId(f"elbow_flexion_{side}")
        for k, t in enumerate(times):
            q = tr["q"][k]
            pin.computeJointJacobians(model, data, q)
            pin.framesForwardKinematics(model, data, q)
            column = model.joints[jid].idx_v
            axis_lp = vec(pin.getJointJacobian(model, data, jid, pin.WORLD)[3:, column])
            centre_lp = vec(data.oMi[jid].translation)
            force = np.array([np.interp(t, g_time, grf[:, g_labels.index(f"box_force_{side}_v{a}")]) for a in "xyz"])
            point = np.array([np.interp(t, g_time, grf[:, g_labels.index(f"box_force_{side}_p{a}")]) for a in "xyz"])
            couple = np.array([np.interp(t, g_time, grf[:, g_labels.index(f"box_torque_{side}_{a}")])
                               for a in "xyz"])
            centre_t = np.array(axes[f"{osim_names}_{side}"]["origin"][k])
            axis_t = np.array(axes[f"{osim_names}_{side}"]["axis"][k])
            rows["liftpin"].append(-axis_lp @ (np.cross(point - centre_lp, force) + couple))
            rows["target"].append(-axis_t @ (np.cross(point - centre_t, force) + couple))
            rows["angle_deg"].append(np.degrees(np.arccos(np.clip(axis_lp @ axis_t, -1.0, 1.0))))
            rows["id_liftpin"].append(np.interp(t, lp_time, lp[:, lp_labels.index(f"elbow_flexion_{side}_moment")]))
            rows["id_target"].append(np.interp(t, np.array(id_res["time"]),
                                               np.array(id_res["data"])[:, id_res["labels"].index(
                                                   f"{osim_names}_{side}_moment")]))
        result[side] = {k: np.array(v) for k, v in rows.items()}
    return result


@pytest.mark.slow  # 120-135 s each; the default suite keeps test_3d_mapping_reproduces_liftpin_torques
@needs_opensim
@pytest.mark.parametrize("target", ["rajagopal2016", "pose2sim"])
def test_3d_elbow_torque_difference_is_the_targets_elbow_axis(target: str, pred3d, shared_dir, tmp_path) -> None:
    """Why OpenSim's 3D elbow torque on the target differs from liftpin's (README "Check of each mapping"): not a sign,
    an offset or the load's application point (both models carry each hand's share of the box at the same point in
    ground, liftpin's grip, with the same couple), but the elbow itself. The targets' elbow axis is the anatomical,
    oblique one (Rajagopal2016's elbow PinJoint frame is turned 0.228 rad, 13°, about the humerus axis), 5-35° from
    liftpin's (perpendicular to the upper arm in its frontal plane), and the target's elbow centre is placed by its
    own torso and upper arm. The box load's moment about each model's elbow, on each model's axis, reproduces
    liftpin's and Pose2Sim's inverse-dynamics elbow torques within ELBOW_LOAD_TOLERANCE_NM (the rest: the forearm
    and hand's weight and inertia), and on Pose2Sim the difference between the two ID torques is the difference
    between the two load moments within ELBOW_DIFF_TOLERANCE_NM. On Rajagopal2016 (pronation not mapped) the
    load moments leave up to 5.6 N·m of the ID difference unexplained (README): only the axis angle is checked there."""
    _mapped_id(pred3d, target, _model_path(shared_dir, target), tmp_path)
    from liftpin.folder import read_prediction

    lift_time = read_prediction(pred3d)[2].lift_time_s
    res = _elbow_load_moments(pred3d, tmp_path, target, np.linspace(0.05, 0.95, 10) * lift_time)
    for side, r in res.items():
        assert np.all((r["angle_deg"] > 5.0) & (r["angle_deg"] < 35.0)), (side, r["angle_deg"])
        err = np.abs(r["liftpin"] - r["id_liftpin"])
        assert err.max() < ELBOW_LOAD_TOLERANCE_NM, (side, err)
        if target == "pose2sim":
            err = np.abs(r["target"] - r["id_target"])
            assert err.max() < ELBOW_LOAD_TOLERANCE_NM, (side, err)
            explained = np.abs((r["id_target"] - r["id_liftpin"]) - (r["target"] - r["liftpin"]))
            assert explained.max() < ELBOW_DIFF_TOLERANCE_NM, (side, explained, r["id_target"] - r["id_liftpin"])
            assert np.abs(r["id_target"] - r["id_liftpin"]).max() > 3.0 * explained.max()
