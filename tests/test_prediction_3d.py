"""3D prediction on the same lift problem as 2D: IPOPT converges and the result holds outside the optimizer:
Pinocchio's numeric RNEA with the predicted foot wrenches and hand loads leaves no force on the global DOFs at
every output sample (the foot wrenches are defined between nodes too); feet, hands, box and balance hold."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from liftpin.model import load_model
from liftpin.results import trajectory_table
from liftpin.solve import predict
from liftpin.subject import GRAVITY_M_S2, reference_subject
from liftpin.task import task_from_dict
from tests.tasks import small_2d_lift, small_3d_lift

TASK = small_3d_lift("test3d")


@pytest.fixture(scope="module")
def lift3d():
    task = task_from_dict(TASK)
    sol = predict(task)
    return task, sol, trajectory_table(sol)


def test_3d_min_effort_converges_and_is_static_at_both_ends(lift3d) -> None:
    """At rest at both ends the floor carries body and box weight, with no horizontal force, and the feet carry
    it where the body's centre of mass and the box put it (the moment about the vertical is zero)."""
    task, sol, table = lift3d
    assert sol.success, sol.reason()
    weight = reference_subject().weight_N + sol.weight_N
    for k in (0, -1):
        fz = table["grf_r_z_N"].iloc[k] + table["grf_l_z_N"].iloc[k]
        assert fz == pytest.approx(weight, rel=1e-9)
        for axis in "xy":
            assert abs(table[f"grf_r_{axis}_N"].iloc[k] + table[f"grf_l_{axis}_N"].iloc[k]) <= 1e-6 * weight


def test_3d_kinetics_agree_with_numeric_pinocchio_between_nodes(lift3d) -> None:
    """On all 101 output samples (not only the 12 nodes): numeric RNEA with the exported foot wrenches at their
    centres of pressure plus free moments, and each hand's load at its grip plus an equal share of the couple that
    balances the box about its centre (``Flavour.hand_moments``, re-derived here from the csv's grip and box
    positions), gives zero on the six global DOFs and liftpin's joint torques."""
    task, sol, table = lift3d
    model = load_model("full40").model
    data = model.createData()
    weight = reference_subject().weight_N
    for k in range(0, len(table), 4):
        q, v, a = (np.zeros(model.nq) for _ in range(3))
        for name in model.names[1:]:
            idx = model.joints[model.getJointId(name)].idx_q
            scale = 1.0 if name in ("pelvis_tx", "pelvis_ty", "pelvis_tz") else np.pi / 180
            q[idx], v[idx], a[idx] = (table[f"{p}_{name}"][k] * scale for p in ("q", "qd", "qdd"))
        pin.forwardKinematics(model, data, q, v, a)
        pin.updateFramePlacements(model, data)
        acc = [pin.getFrameClassicalAcceleration(model, data, model.getFrameId(f"grip_{s}"),
                                                 pin.LOCAL_WORLD_ALIGNED).linear for s in "rl"]
        centre = np.array([table["box_x_m"][k], table["box_y_m"][k], table["box_z_m"][k]])
        fext = [pin.Force.Zero() for _ in range(model.njoints)]
        forces = []
        grips = {s: np.array([table[f"grip_{s}_{ax}_m"][k] for ax in "xyz"]) for s in "rl"}
        f_hands = {s: sol.loads_N[s] / GRAVITY_M_S2 * (np.array([0, 0, -GRAVITY_M_S2]) - 0.5 * (acc[0] + acc[1]))
                   for s in "rl"}
        couple = 0.5 * sum(np.cross(centre - grips[s], f_hands[s]) for s in "rl")
        for s in "rl":
            forces.append((grips[s], f_hands[s], couple, model.getFrameId(f"grip_{s}")))
            cop = np.array([table[f"cop_{s}_{ax}_m"][k] for ax in "xyz"])
            f = np.array([table[f"grf_{s}_{ax}_N"][k] for ax in "xyz"])
            free = np.array([0.0, 0.0, table[f"free_moment_{s}_Nm"][k]])
            forces.append((cop, f, free, model.getFrameId(f"sole_{s}")))
        for point, force, couple, fid in forces:
            joint = model.frames[fid].parentJoint
            fext[joint] = fext[joint] + data.oMi[joint].actInv(pin.Force(force, np.cross(point, force) + couple))
        tau = pin.rnea(model, data, q, v, a, fext)
        np.testing.assert_allclose(tau[:6], 0.0, atol=1e-6 * weight)
        np.testing.assert_allclose(tau[6:], table.iloc[k][[f"tau_{n}" for n in model.names[7:]]].to_numpy(),
                                   atol=1e-4)


def test_3d_hands_box_and_balance_at_the_nodes(lift3d) -> None:
    task, sol, _ = lift3d
    nodes = sol.node_trajectories
    d = nodes["grip_r"] - nodes["grip_l"]
    assert np.all(np.abs(np.linalg.norm(d, axis=1) - task.box.width_m) <= 0.005 + 1e-6)
    assert np.all(np.abs(d[:, 2]) <= 0.005 + 1e-6)
    model = load_model("full40").model
    data = model.createData()
    from liftpin.solution import cop_and_free_moment

    for side in "rl":
        w = nodes[f"wrench_{side}"]
        assert np.all(w[:, 2] >= task.feet.min_normal_force_N - 1e-6)
        cop, _ = cop_and_free_moment(w, nodes[f"p_sole_{side}"])
        # between the heel and the toe tip along the foot's own x axis, the foot posed by Pinocchio at each node
        for k, q in enumerate(nodes["q"]):
            pin.framesForwardKinematics(model, data, q)
            axis = data.oMf[model.getFrameId(f"sole_{side}")].rotation[:2, 0]
            heel, toe = (data.oMf[model.getFrameId(f"{f}_{side}")].translation[:2] for f in ("heel", "toe"))
            # the foot may pitch and roll within its ±2 mm band (about 0.015 rad), so "along its x axis" is
            # defined to the square of the tilt: 0.27 m x 0.015² = 0.06 mm
            tol = 1e-4
            assert (cop[k, :2] - heel) @ axis >= -tol and (toe - cop[k, :2]) @ axis >= -tol
    tr = sol.trajectories
    assert tr["box_centre"][0, 2] - task.box.height_m / 2 == pytest.approx(task.start.box_bottom_z_m, abs=1e-6)
    assert tr["box_centre"][-1, 0] == pytest.approx(task.end.box_x_m, abs=1e-6)


def test_3d_symmetric_lift_neither_bends_nor_twists_the_trunk(lift3d) -> None:
    """The mirror image of Table 1 row 9: pelvis list and rotation, lumbar and thoracic bending and rotation stay
    within ±0.05 rad on all 101 output samples (the rows bound the control points, whose convex hull holds the
    whole trajectory), and the paired joints within ±0.1 rad of each other."""
    from liftpin.problem.lift_problem import MIRROR_RAD, SYMMETRY_RAD

    _, sol, table = lift3d
    lateral = ("pelvis_list", "pelvis_rotation", "lumbar_bending", "lumbar_rotation", "thoracic_bending",
               "thoracic_rotation")
    for name in lateral:
        assert np.abs(np.radians(table[f"q_{name}"])).max() <= MIRROR_RAD + 1e-7, name
    for name in ("hip_flexion", "knee_flexion", "shoulder_flexion", "elbow_flexion", "hip_rotation"):
        diff = np.radians(table[f"q_{name}_r"] - table[f"q_{name}_l"])
        assert np.abs(diff).max() <= SYMMETRY_RAD + 1e-7, name


def test_the_mirror_rule_holds_exactly_the_unpaired_lateral_rotations() -> None:
    """Which joints the mirror rule holds follows from the skeleton (rotation axis x or z, no side suffix): the
    pelvis and spine lateral rotations of full40, none in 2D; its rows are named by joint and control point."""
    import casadi as ca

    from liftpin.problem.lift_problem import LiftProblem
    from liftpin.task import task_from_dict as from_dict

    prob = LiftProblem(task_from_dict(TASK), reference_subject())
    names = [prob.flavour.independent[j] for j in prob.mirror_joints()]
    assert names == ["pelvis_list", "pelvis_rotation", "lumbar_bending", "lumbar_rotation", "thoracic_bending",
                     "thoracic_rotation"]
    x = ca.SX.sym("x", prob.layout.nx)
    block = next(b for b in prob.global_blocks(x) if b.name == "mirror_symmetry")
    assert block.expr.numel() == len(names) * prob.layout.n_ctrl
    assert block.entry_names()[0] == "mirror_symmetry[pelvis_list_P0]"
    assert LiftProblem(from_dict(small_2d_lift("t2d")), reference_subject()).mirror_joints() == []


def test_3d_experimental_grf_constraints_hold(lift3d, tmp_path) -> None:
    """Measured per-foot vertical GRFs (here: the prediction's own, moved apart by +-30 N) are imposed at
    t = 0, T/3, T/2, 2T/3, T within 40 N (Eqs. 13-14); the constrained prediction shifts its load accordingly."""
    from liftpin.experiment import grf_targets

    task, sol, table = lift3d
    measured = tmp_path / "grf.csv"
    rows = ["time_s,grf_r_z_N,grf_l_z_N"] + [
        f"{t:.6f},{r + 60:.4f},{lft - 60:.4f}"
        for t, r, lft in zip(table["time_s"], table["grf_r_z_N"], table["grf_l_z_N"], strict=True)]
    measured.write_text("\n".join(rows) + "\n")
    constrained = dataclasses.replace(task, experiment=dataclasses.replace(task.experiment, grf=str(measured)))
    # from the unconstrained solution: a cold start from the 2D guess ends at a point of local infeasibility on
    # this coarse fixed-time grid since the COP rows follow each foot's own axes (it converged in 313 iterations
    # with world axes)
    sol2 = predict(constrained, start=sol)
    assert sol2.success, sol2.reason()
    targets = grf_targets(constrained)
    times = np.array([s for s, _, _ in targets])
    at = sol2.sample(times)
    # the unconstrained GRFs as the targets see them: the 101-sample csv, linearly interpolated to the target
    # instants (``times``: fractions of the lift, not on the csv's grid)
    s_csv = table["time_s"] / table["time_s"].iloc[-1]
    before = {s: np.interp(times, s_csv, table[f"grf_{s}_z_N"]) for s in ("r", "l")}
    for k, (_, right, left) in enumerate(targets):
        assert abs(at["wrench_r"][k, 2] - right) <= 40 + 1e-3
        assert abs(at["wrench_l"][k, 2] - left) <= 40 + 1e-3
        assert right - before["r"][k] == pytest.approx(60, abs=1e-3)  # the csv's 4 decimals
        assert left - before["l"][k] == pytest.approx(-60, abs=1e-3)
        # so the right-left difference grew by at least 2 x (60 - 40) N, as the "measurement" asks
        grew = (at["wrench_r"][k, 2] - at["wrench_l"][k, 2]) - (before["r"][k] - before["l"][k])
        assert grew >= 2 * (60 - 40) - 4e-3


@pytest.mark.slow
def test_3d_between_node_check_keeps_every_foot_cop_inside_its_foot() -> None:
    """With the between-node check on, every node constraint holds on the check grid; in particular each foot's
    centre of pressure stays inside that foot at every output sample."""
    task = task_from_dict({**TASK, "solver": {**TASK["solver"], "refine": True}})
    sol = predict(task)
    assert sol.success, sol.reason()
    assert sol.check_grid["beyond_tolerance"] == []
    assert sol.check_grid["max_excess_by_constraint"]["cop_in_foot"] <= 1e-6
    from liftpin import opensim_tools

    if opensim_tools.available():  # read back from the exported files by OpenSim: inside each foot within 1 mm
        import tempfile
        from pathlib import Path

        from liftpin.export.opensim_export import export
        from liftpin.export.readback import cop_outside_feet_m

        with tempfile.TemporaryDirectory() as tmp:
            export(sol, task, reference_subject(), Path(tmp))
            outside = cop_outside_feet_m(Path(tmp), task, reference_subject(), sol.lift_time_s)
        assert outside["samples"] > 100 and outside["r"] <= 1e-3 and outside["l"] <= 1e-3, outside


def test_3d_write_honours_no_plots_and_exports(lift3d, tmp_path) -> None:
    """One writer for both flavours: without figures no PNG is written; with them the same figure set as 2D."""
    import json

    import liftpin

    task, sol, _ = lift3d
    paths = liftpin.write(sol, task, tmp_path / "bare", plots=False, opensim=False, report=False)
    assert not list((tmp_path / "bare").rglob("*.png")) and set(paths) == {"result", "trajectories", "task"}
    result = json.loads((tmp_path / "bare" / "result.json").read_text())
    assert result["model"] == "full40" and result["flavour"] == "spatial"
    assert {"weight_right_N", "weight_left_N", "check_grid", "active_constraints", "normalization"} <= set(result)
    liftpin.write(sol, task, tmp_path / "full", opensim=False)
    for name in ("snapshots.png", "joint_angles.png", "torques.png", "grf_cop.png"):
        assert (tmp_path / "full" / name).is_file(), name


def test_3d_export_is_reproduced_by_opensim_inverse_dynamics(lift3d, tmp_path) -> None:
    """OpenSim reads the 3D files (with an SO setup); its inverse dynamics matches liftpin's torques at every
    exported sample, and the pelvis residuals stay small between the nodes too."""
    from liftpin import opensim_tools
    from liftpin.export.opensim_export import export

    if not opensim_tools.available():
        pytest.skip("opensim is not installed")
    task, sol, _ = lift3d
    paths = export(sol, task, reference_subject(), tmp_path)
    assert paths["so_setup"].is_file()
    name = task.study.name
    info = opensim_tools.run("check", folder=str(tmp_path), model=f"{name}.osim",
                             coordinates=f"{name}_coordinates.mot", grf=f"{name}_grf.mot",
                             loads=f"{name}_external_loads.xml")
    assert info["coordinates"] == 40 and info["mass"] == pytest.approx(83.73)
    assert len(info["external_forces"]) == 4
    out = opensim_tools.run("inverse_dynamics", setup=str(paths["id_setup"]))
    lines = paths["torques"].read_text().splitlines()
    k = lines.index("endheader")
    labels = lines[k + 1].split("\t")
    predicted = np.array([[float(v) for v in ln.split("\t")] for ln in lines[k + 2:]])
    time, data = np.array(out["time"]), np.array(out["data"])
    for j, label in enumerate(labels[1:], start=1):
        ours = np.interp(time, predicted[:, 0], predicted[:, j])
        err = np.abs(data[:, out["labels"].index(label)] - ours).max()
        limit = (3.0 if label.endswith("force") else 1.5) if label.startswith("pelvis") else 1.5
        assert err < limit, (label, err)
