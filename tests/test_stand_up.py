"""``motion.stand_up``: after the set-down the body stands up to upright in a second phase on its own grid, whose
effort is added to the lift's; refused where nothing is set down; in 2D and in 3D."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from liftpin.exceptions import LiftpinError
from liftpin.problem.lift_problem import LiftProblem
from liftpin.problem.splines import trapezoid_weights
from liftpin.problem.stand_up import BOX_BLOCKS, N_CTRL, N_NODES
from liftpin.solve import predict
from liftpin.subject import GRAVITY_M_S2, load_subject, reference_subject
from liftpin.task import task_from_dict
from tests.tasks import small_2d_lift, small_3d_lift

REPO = Path(__file__).resolve().parents[1]


def test_stand_up_is_refused_without_a_table() -> None:
    data = small_2d_lift("up", end={"box_x_m": 0.35, "box_bottom_z_m": 1.03}, table={"kind": "none"})
    data["motion"] = dict(data["motion"], stand_up=True)
    with pytest.raises(LiftpinError) as err:
        task_from_dict(data)
    assert "motion.stand_up" in str(err.value) and "motion.hold_end_s" in str(err.value)


@pytest.mark.parametrize(("motion", "field"), [({"stand_up_time_s": 1.0}, "stand_up_time_s"),
                                               ({"stand_up_time_bounds_s": [0.5, 2.0]}, "stand_up_time_bounds_s"),
                                               ({"stand_up": True, "stand_up_time_s": 4.0}, "stand_up_time_s"),
                                               ({"stand_up": True, "stand_up_time_bounds_s": [2.0, 1.0]},
                                                "stand_up_time_bounds_s")])
def test_stand_up_times_are_checked(motion: dict, field: str) -> None:
    """A standing-up time without a standing-up phase is refused by name, as is one outside its bounds."""
    data = small_2d_lift("up")
    data["motion"] = dict(data["motion"], **motion)
    with pytest.raises(LiftpinError) as err:
        task_from_dict(data)
    assert field in str(err.value)


@pytest.mark.slow  # about 1 min: the coarse 3D lift with its standing up
def test_3d_stands_up_to_upright_at_rest_on_both_feet() -> None:
    """The same phase in 3D (the coarse test lift): IPOPT converges (it stalled at the velocity factor's kink at
    rest before it was smoothed), the phase ends upright (legs, pelvis rotations and trunk at 0) at rest, and the
    two feet carry body weight between them with no horizontal force."""
    data = small_3d_lift("up3d")
    data["motion"] = dict(data["motion"], stand_up=True)
    subject = reference_subject()
    task = task_from_dict(data)
    sol = predict(task, subject, progress=False)
    assert sol.success, sol.reason()
    prob = LiftProblem(task, subject)
    up = prob.stand_up.sample(sol.x, np.array([1.0]))
    np.testing.assert_allclose(up["v"], 0.0, atol=1e-9)
    q_end = dict(zip(prob.flavour.independent, prob.layout.return_points(sol.x)[-1], strict=False))
    for j in prob.stand_up.upright:
        assert q_end[prob.flavour.independent[j]] == 0.0
    assert {"lumbar_flexion", "thoracic_flexion", "knee_flexion_r", "hip_flexion_l"} <= {
        prob.flavour.independent[j] for j in prob.stand_up.upright}
    force = sum(up[k][0][:3] for k in up if k.startswith("wrench_"))
    weight = subject.mass_kg * GRAVITY_M_S2
    assert force[2] == pytest.approx(weight, rel=1e-9)
    assert np.abs(force[:2]).max() < 1e-6 * weight


def test_stand_up_layout_and_upright_end() -> None:
    """``R`` and ``T_up`` follow the lift time; the last control point holds every rotation of the legs and
    trunk at 0, not the arms (sagittal5 and sagittal10)."""
    for model, upright in (("sagittal10", {"hip_flexion", "knee_flexion", "ankle_dorsiflexion", "spine_flexion"}),
                           ("sagittal5", {"hip_flexion", "knee_flexion", "ankle_dorsiflexion"})):
        data = small_2d_lift("up", study={"name": "up", "model": model})
        data["motion"] = dict(data["motion"], stand_up=True, stand_up_time_s=1.2)
        prob = LiftProblem(task_from_dict(data), reference_subject())
        plain = LiftProblem(task_from_dict(small_2d_lift("plain", study={"name": "p", "model": model})),
                            reference_subject())
        lay = prob.layout
        assert lay.nx == plain.layout.nx + N_CTRL * lay.n_splines + 1
        assert {prob.flavour.independent[j] for j in prob.stand_up.upright} == upright
        lbx, ubx = prob.bounds()
        for j in range(lay.n):
            k = lay.r_index(N_CTRL - 1, j)
            assert (lbx[k] == ubx[k] == 0.0) == (j in prob.stand_up.upright)
        assert lbx[lay.tr_index] == ubx[lay.tr_index] == 1.2
        assert "stand_up0:strength_upper[hip_flexion]" in prob.build()[1]


@pytest.fixture(scope="module")
def reference_with_stand_up():
    """The 2D reference lift on the coarse grid of ``small_2d_lift`` (checked and refined between its nodes) with a
    standing-up phase of free duration. On the reference grid of pipelines/subject8_2d.toml this took 40-45 s here
    (the README's stand_up block solves that one; its run C needed 12 refinement rounds, hence the default
    ``solver.max_refinements`` of 20, tested below)."""
    data = small_2d_lift("reference_with_stand_up")
    data["motion"] = dict(data["motion"], stand_up=True)
    task = task_from_dict(data)
    subject = load_subject(task.study.subject)
    sol = predict(task, subject)
    return task, subject, sol


def test_reference_with_stand_up_is_clean_on_its_check_grid(reference_with_stand_up) -> None:
    """The phase is held between its nodes: every held row within its block's tolerance on its check grid
    (check_per_interval samples per node interval and the 101 samples of stand_up.csv)."""
    task, subject, sol = reference_with_stand_up
    assert sol.success, sol.reason()
    check = sol.stand_up["check"]
    grid = LiftProblem(task, subject).stand_up.check_times()
    assert len(grid) >= task.solver.check_per_interval * 15 + 1 and np.isin(np.linspace(0, 1, 101), grid).all()
    assert check["points"] == len(grid) and check["beyond_tolerance"] == []
    assert max(check["max_excess_by_constraint"].values()) <= 1e-6


def test_stand_up_joins_the_set_down_and_ends_upright_at_rest(reference_with_stand_up) -> None:
    """σ = 0: the set-down posture, at rest; σ = 1: upright (legs and trunk at 0), at rest, carried by the feet
    alone: the vertical ground reaction equals body weight and the horizontal one vanishes."""
    task, subject, sol = reference_with_stand_up
    prob = LiftProblem(task, subject)
    up = prob.stand_up.sample(sol.x, np.array([0.0, 1.0]))
    lift_end = sol.sample(np.array([1.0]))
    np.testing.assert_allclose(up["q"][0], lift_end["q"][0], atol=1e-9)
    np.testing.assert_allclose(up["v"], 0.0, atol=1e-9)
    np.testing.assert_allclose(up["a"], 0.0, atol=1e-9)
    q_end = dict(zip(prob.flavour.independent, prob.layout.return_points(sol.x)[-1], strict=False))
    for name in ("hip_flexion", "knee_flexion", "ankle_dorsiflexion", "spine_flexion"):
        assert q_end[name] == 0.0
    np.testing.assert_allclose(up["hand_force_hands"], 0.0, atol=1e-12)
    wrench = up["wrench_feet"][1]  # force [N] and moment [N·m] of the floor on the feet, world axes
    weight = subject.mass_kg * GRAVITY_M_S2
    assert wrench[2] == pytest.approx(weight, rel=1e-9)
    assert abs(wrench[0]) < 1e-6 * weight
    assert sol.stand_up["time_s"] == pytest.approx(float(sol.x[prob.layout.tr_index]))
    assert task.motion.stand_up_time_bounds_s[0] <= sol.stand_up["time_s"] <= task.motion.stand_up_time_bounds_s[1]


def test_objective_adds_the_stand_up_effort(reference_with_stand_up) -> None:
    """J = c_effort·(∫₀ᵀ effort dt + ∫ effort dt over the standing up) - c_weight·log(W + 10), each integral the
    trapezoid rule over its own nodes."""
    _, _, sol = reference_with_stand_up
    lift = sol.sample(sol.node_s)
    lift_effort = sol.lift_time_s * float(trapezoid_weights(sol.node_s) @ lift["effort"].ravel())
    up_effort = sol.stand_up["effort_integral"]
    assert up_effort > 0
    norm = sol.normalization
    expected = norm["c_effort"] * (lift_effort + up_effort) - norm["c_weight"] * np.log(sol.weight_N + 10.0)
    assert sol.objective == pytest.approx(expected, rel=1e-9, abs=1e-12)


def test_stand_up_csv_is_written_beside_the_lift(reference_with_stand_up, tmp_path) -> None:
    """``stand_up.csv``: the lift's columns without the box's, from T to T + T_up, starting where trajectories.csv
    ends; ``result.json`` carries the phase's summary."""
    import json

    import pandas as pd

    from liftpin.results import write_results

    task, _, sol = reference_with_stand_up
    paths = write_results(sol, task, tmp_path)
    lift, up = pd.read_csv(paths["trajectories"]), pd.read_csv(paths["stand_up"])
    assert len(up) == 101 and not [c for c in up.columns if c.startswith("box_")]
    assert set(up.columns) == {c for c in lift.columns if not c.startswith("box_")}
    assert up["time_s"].iloc[0] == pytest.approx(lift["time_s"].iloc[-1], rel=1e-7)  # 8 digits in the files
    assert up["time_s"].iloc[-1] == pytest.approx(sol.lift_time_s + sol.stand_up["time_s"], rel=1e-7)
    for col in ("q_hip_flexion", "q_spine_flexion", "q_elbow_flexion"):
        assert up[col].iloc[0] == pytest.approx(lift[col].iloc[-1], abs=1e-5)
    # both at rest: releasing the box takes its weight off the feet, and nothing else changes
    assert lift["grf_z_N"].iloc[-1] - up["grf_z_N"].iloc[0] == pytest.approx(sol.weight_N, rel=1e-6)
    assert json.loads(paths["result"].read_text())["stand_up"]["time_s"] == pytest.approx(sol.stand_up["time_s"])


def test_independent_check_of_the_standing_up(reference_with_stand_up, tmp_path) -> None:
    """``benchmarks/independent_checks.py`` on ``stand_up.csv`` (numeric Pinocchio on the committed URDF, no load
    in the hands): the re-derived ground reaction matches the csv, the COP stays inside the foot and the toes carry
    no more than their strength."""
    import importlib.util
    import sys

    from liftpin.results import write_results

    task, _, sol = reference_with_stand_up
    write_results(sol, task, tmp_path / "subject8_2d")
    sys.path.insert(0, str(REPO / "benchmarks"))
    spec = importlib.util.spec_from_file_location("independent_checks", REPO / "benchmarks" / "independent_checks.py")
    ic = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("independent_checks", ic)
    spec.loader.exec_module(ic)
    rows = {r.check: r for r in ic.check_case(tmp_path / "subject8_2d", "stand_up.csv")}
    assert all(r.case == "subject8_2d (standing up)" for r in rows.values())
    assert not [c for c in rows if c.startswith("box")]
    ground = rows["re-derived ground reaction against the csv"].worst
    assert float(ground.split()[1]) < 5e-3
    assert float(rows["centre of pressure inside the foot"].worst.split()[0]) >= 0.0
    toe = next(r for c, r in rows.items() if c.startswith("toe torque"))
    assert float(toe.worst.split()[0]) <= float(toe.limit.split()[1]) + 1e-3


def test_stand_up_phase_is_refined_between_its_nodes() -> None:
    """The between-node check of the standing-up phase asks for constraint-only nodes where a held row exceeds its
    tolerance (each holding only the blocks exceeded there, never a box block), and they join the NLP with
    objective weight 0; at a point that violates rows between the nodes (a point inside the variable bounds, not a
    solution)."""
    data = small_2d_lift("up")
    data["motion"] = dict(data["motion"], stand_up=True, stand_up_time_s=1.2)
    prob = LiftProblem(task_from_dict(data), reference_subject())
    up = prob.stand_up
    lbx, ubx = prob.bounds()
    x = np.where(np.isfinite(lbx), lbx, -1.0) + (np.where(np.isfinite(ubx), ubx, 1.0)
                                               - np.where(np.isfinite(lbx), lbx, -1.0)) * 0.37
    weights0 = up.weights.copy()
    new = up.refinement_times(x)
    assert new and all(0.0 <= t <= 1.0 for t in new)
    assert not set().union(*new.values()) & set(BOX_BLOCKS)
    rows = {b: prob.block_rows(b) for b in set().union(*new.values())}
    for t, blocks in new.items():  # each block named at a time is beyond its tolerance there
        margin = up.margin(x, np.array([t]))[:, 0]
        assert any((margin[rows[b]] > up.row_check_tol[rows[b]]).any() for b in blocks)
    between = {t: b for t, b in new.items() if np.min(np.abs(up.objective_s - t)) > 1e-9}
    assert between  # the objective nodes hold every block: only times between them become nodes
    prob.add_refinements(prob.pending_refinements(x))
    assert set(between) <= set(up.extra) and len(up.s) == N_NODES + len(up.extra)
    np.testing.assert_array_equal(up.weights[np.isin(up.s, up.objective_s)], weights0)
    assert not up.weights[~np.isin(up.s, up.objective_s)].any()
    _, names = prob.build()
    t, blocks = next(iter(between.items()))
    held = {n.split(":", 1)[1].split("[")[0] for n in names if n.startswith(f"stand_up_s={t:.5f}:")}
    assert held == set(up.extra[min(up.extra, key=lambda v: abs(v - t))]) >= set(blocks)
    assert not set(up.refinement_times(x)) & set(between)  # a time held already is not asked for again


@pytest.mark.parametrize("lift", [small_2d_lift, small_3d_lift])
def test_initial_guess_fills_the_standing_up_phase(lift) -> None:
    """In both flavours the first run starts the phase at the set-down posture of the lift's guess, at rest, and
    ramps the legs and trunk to upright (in 3D the phase was left at zeros and the lower time bound before)."""
    from liftpin.solve import initial_guess

    data = lift("guess")
    data["motion"] = dict(data["motion"], stand_up=True, stand_up_time_s=1.2)
    prob = LiftProblem(task_from_dict(data), reference_subject())
    lay = prob.layout
    x0 = initial_guess(prob, 150.0, 1.5, progress=False)
    ret, last = lay.return_points(x0), lay.control_points(x0)[-1]
    for i in range(3):  # the first three points at the set-down posture: the phase starts there, at rest
        np.testing.assert_allclose(ret[i, : lay.n], last[: lay.n], atol=1e-12)
    assert np.abs(last[prob.stand_up.upright]).max() > 0.1  # a set-down posture that is not upright
    np.testing.assert_allclose(ret[-1, prob.stand_up.upright], 0.0, atol=1e-12)
    assert x0[lay.tr_index] == 1.2


def test_default_refinement_rounds_cover_the_reference_with_stand_up() -> None:
    """The 2D reference with a free standing-up time needed 12 refinement rounds (README stand_up block, 1038845):
    with the old default of 10 it was sealed 2.5e-6 beyond a hip strength row; the default is 20."""
    data = small_2d_lift("rounds")
    assert task_from_dict(data).solver.max_refinements == 20
