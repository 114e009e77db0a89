"""2D predictions checked outside the optimizer: Pinocchio's numeric algorithms re-derive the torques and the
whole-body equilibrium from the predicted motion; feet, balance, strength and boundary conditions hold."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from liftpin.model import load_model
from liftpin.problem.box_load import centre_above_grip
from liftpin.solve import predict
from liftpin.subject import GRAVITY_M_S2, Subject, reference_subject
from liftpin.task import load_task, task_from_dict

REPO = Path(__file__).resolve().parents[1]
LAYOUT = {
    "start": {"box_x_m": 0.43, "box_bottom_z_m": 0.0254},
    "end": {"box_x_m": 0.64, "box_bottom_z_m": 1.0},
    "table": {"edge_x_m": 0.625, "height_m": 1.0},
}


def _task(model: str, **sections):
    data = {"study": {"name": f"test_{model}", "model": model}, **LAYOUT, **sections}
    data.setdefault("solver", {})["progress"] = False
    return task_from_dict(data)


@pytest.fixture(scope="module")
def min_effort_10():
    # one start (liftpin's three starts are tests/test_starts.py's): 20 s -> 9 s here
    task = _task("sagittal10", objective={"kind": "min_effort"}, motion={"box_weight_N": 150.0},
                 solver={"initial_lift_times_s": [2.0]})
    return task, predict(task)


@pytest.fixture(scope="module")
def ayoub_5():
    task = load_task(REPO / "pipelines" / "ayoub1998_sagittal5_16kg.toml")
    task = dataclasses.replace(task, solver=dataclasses.replace(task.solver, progress=False))
    return task, predict(task)


def _numeric_checks(task, sol, subject: Subject) -> None:
    model = load_model(sol.model, subject).model
    data = model.createData()
    tr = sol.trajectories
    mass_box = sol.weight_N / GRAVITY_M_S2
    grip = model.getFrameId("grip")
    total_mass = sum(y.mass for y in model.inertias)
    for k in range(0, len(tr["time"]), 5):
        q, v, a = tr["q"][k], tr["v"][k], tr["a"][k]
        pin.forwardKinematics(model, data, q, v, a)
        pin.updateFramePlacements(model, data)
        a_grip = pin.getFrameClassicalAcceleration(model, data, grip, pin.LOCAL_WORLD_ALIGNED).linear
        f_box = mass_box * (np.array([0, 0, -GRAVITY_M_S2]) - a_grip)
        p_box = data.oMf[grip].translation + [0, 0, centre_above_grip(task.box)]
        grf = np.array([tr["wrench_feet"][k, 0], 0.0, tr["wrench_feet"][k, 2]])
        cop = np.array([-tr["wrench_feet"][k, 4] / tr["wrench_feet"][k, 2], 0.0, 0.0])
        # 1. whole-body Newton: m a_com = GRF + box force + weight (pin.centerOfMass acceleration, fixed feet
        #    have zero acceleration so the universe mass only adds weight)
        pin.centerOfMass(model, data, q, v, a)
        moving = sum(y.mass for y in model.inertias[1:])
        lhs = moving * data.acom[0]
        rhs = grf + f_box + np.array([0, 0, -total_mass * GRAVITY_M_S2])
        np.testing.assert_allclose(lhs, rhs, atol=1e-6 * subject.weight_N)
        # 2. torques: numeric RNEA with the same box load and the ground reaction at the COP
        fext = [pin.Force.Zero() for _ in range(model.njoints)]
        for point, force in ((p_box, f_box), (cop, grf)):
            joint = model.frames[grip].parentJoint if point is p_box else None
            if joint is None:
                if sol.model == "sagittal5":
                    continue  # the ground acts on the welded feet, not on a moving joint
                joint = model.frames[model.getFrameId("sole")].parentJoint
            at_origin = pin.Force(force, np.cross(point, force))
            fext[joint] = fext[joint] + data.oMi[joint].actInv(at_origin)
        tau = pin.rnea(model, data, q, v, a, fext)
        np.testing.assert_allclose(tau, tr["tau"][k], atol=1e-6 * max(1.0, np.abs(tau).max()))
        # 3. feet on the floor, exactly
        for name in ("heel", "toe"):
            assert abs(data.oMf[model.getFrameId(name)].translation[2]) < 1e-9
    # 4. velocities are the time derivative of the angles: central differences on the 101-sample grid, whose
    #    truncation error dt^2/6 |d3q/dt3| is about 1 % of the peak velocity for these lifts
    dt = tr["time"][1] - tr["time"][0]
    fd = (tr["q"][2:] - tr["q"][:-2]) / (2 * dt)
    np.testing.assert_allclose(fd, tr["v"][1:-1], atol=1.5e-2 * max(1.0, np.abs(tr["v"]).max()))


def _boundary_checks(task, sol) -> None:
    tr, nodes = sol.trajectories, sol.node_trajectories
    for k in (0, -1):
        assert np.abs(tr["v"][k]).max() < 1e-9 and np.abs(tr["a"][k]).max() < 1e-9
    for k, loc in ((0, task.start), (-1, task.end)):
        assert tr["box_centre"][k, 0] == pytest.approx(loc.box_x_m, abs=1e-6)
        assert tr["box_centre"][k, 2] - task.box.height_m / 2 == pytest.approx(loc.box_bottom_z_m, abs=1e-6)
    # strength holds at every evaluation node (within IPOPT's tolerance) and, by the between-node refinement,
    # on the 101-sample output grid too: no torque above its limit by more than 1e-6 relative
    for grid in (nodes, tr):
        for j, dof in enumerate(sol.strength_dofs):
            tau = grid["tau"][:, sol.joint_names.index(dof)]
            assert np.all(tau <= grid["tau_upper"][:, j] * (1 + 1e-6)), dof
            assert np.all(tau >= grid["tau_lower"][:, j] * (1 + 1e-6)), dof
    # ... and on the finer check grid (16 samples per node interval), every constraint within its tolerance
    check = sol.check_grid
    assert check["points"] >= 16 * (task.solver.n_nodes - 1) + 1
    assert check["beyond_tolerance"] == []
    for block in ("strength_upper", "strength_lower"):
        assert check["max_excess_by_constraint"][block] <= 1e-6
    assert np.all(nodes["wrench_feet"][:, 2] > 0) and np.all(tr["wrench_feet"][:, 2] > 0)


def test_min_effort_10dof_is_physical(min_effort_10) -> None:
    task, sol = min_effort_10
    assert sol.success, sol.summary()
    assert sol.weight_N == pytest.approx(150.0)
    _numeric_checks(task, sol, reference_subject())
    _boundary_checks(task, sol)


def test_ayoub_5link_min_effort_is_physical_and_reports_1998_outputs(ayoub_5, tmp_path) -> None:
    task, sol = ayoub_5
    assert sol.success, sol.summary()
    _numeric_checks(task, sol, reference_subject())
    _boundary_checks(task, sol)
    from liftpin.results import ergonomic_outputs

    erg = ergonomic_outputs(sol)
    tr = sol.trajectories
    # the reported load velocity is the time derivative of the box position (central differences on the output
    # grid; truncation error about 1 % of the peak)
    dt = tr["time"][1] - tr["time"][0]
    vz = (tr["box_centre"][2:, 2] - tr["box_centre"][:-2, 2]) / (2 * dt)
    np.testing.assert_allclose(vz, tr["box_velocity"][1:-1, 2], atol=0.02 * np.abs(vz).max())
    assert erg["peak_load_vertical_velocity_m_s"] == pytest.approx(tr["box_velocity"][:, 2].max())
    # at rest (start and end) the dynamic L5/S1 compression is the static one
    for k in (0, -1):
        assert tr["l5s1_compression"][k, 0] == pytest.approx(tr["l5s1_static_compression"][k, 0], rel=1e-9)
    # dynamic compression includes the static part plus inertia: both exceed the upper-body weight
    assert erg["peak_l5s1_dynamic_compression_N"] > 0.5 * reference_subject().weight_N
    assert erg["peak_l5s1_static_compression_N"] > 0.5 * reference_subject().weight_N


def test_static_start_and_end_are_symmetric_in_time(min_effort_10) -> None:
    """At both ends the body is at rest: the ground reaction equals body weight plus box weight."""
    _, sol = min_effort_10
    tr = sol.trajectories
    expected = reference_subject().weight_N + sol.weight_N
    for k in (0, -1):
        assert tr["wrench_feet"][k, 2] == pytest.approx(expected, rel=1e-9)
        assert tr["wrench_feet"][k, 0] == pytest.approx(0.0, abs=1e-6)


def test_weaker_subject_lifts_less() -> None:
    """Maximum-weight prediction: W is inside the plausible range and falls with the strength percentile."""
    task = _task("sagittal10", solver={"refine": False})  # the strength scaling is tested, nodes suffice
    strong = predict(task, reference_subject())
    weak = predict(task, Subject(**{**reference_subject().to_dict(), "strength_z": -1.0}))
    assert strong.success and weak.success
    assert 100 < strong.weight_N < 500 and 0.5 <= strong.lift_time_s <= 3.0 + 1e-6
    assert weak.weight_N < strong.weight_N


def test_unreachable_box_is_reported_with_the_constraints() -> None:
    from liftpin.exceptions import LiftpinError

    task = task_from_dict({
        "study": {"name": "far", "model": "sagittal10"},
        "start": {"box_x_m": 1.4, "box_bottom_z_m": 0.0254},
        "end": {"box_x_m": 1.45, "box_bottom_z_m": 1.0},
        "table": {"edge_x_m": 1.43, "height_m": 1.0},
        "solver": {"progress": False},
    })
    with pytest.raises(LiftpinError, match="no feasible static posture holds the box at x = 1.4 m"):
        predict(task)


def test_experimental_postures_constrain_and_are_compared(min_effort_10, tmp_path) -> None:
    """Angles measured in a .mot file (here: written from another prediction, shifted by 0.1 rad) are imposed at
    t = 0, T/4, T/2, 3T/4, T within 0.15 rad and compared by RMS error."""
    task, sol = min_effort_10
    tr = sol.trajectories
    joints = [j for j in sol.strength_dofs if j != "mtp_extension"]
    rows = ["measured", "version=1", f"nRows={len(tr['time'])}", f"nColumns={len(joints) + 1}", "inDegrees=yes",
            "endheader", "\t".join(["time"] + [f"{j}_r" for j in joints])]
    for k, t in enumerate(tr["time"]):
        rows.append("\t".join([f"{t:.6f}"] + [f"{np.degrees(tr['q'][k, sol.joint_names.index(j)] + 0.1):.6f}"
                                               for j in joints]))
    (tmp_path / "measured.mot").write_text("\n".join(rows) + "\n")
    constrained = dataclasses.replace(
        task, experiment=dataclasses.replace(task.experiment, coordinates=str(tmp_path / "measured.mot")),
        motion=dataclasses.replace(task.motion, box_weight_N=180.0))  # one start, as the fixture's
    sol2 = predict(constrained)
    assert sol2.success, sol2.summary()
    from liftpin.experiment import posture_targets, rms_errors_deg

    targets = posture_targets(constrained, joints)
    tr2 = sol2.trajectories
    for s, values in targets:
        k = int(round(s * (len(tr2["time"]) - 1)))
        for j, joint in enumerate(joints):
            assert abs(tr2["q"][k, sol2.joint_names.index(joint)] - values[j]) <= 0.15 + 1e-6
    rms = rms_errors_deg(sol2, constrained)
    assert set(rms) == set(joints) and all(0 <= v < 60 for v in rms.values())
