"""Tasks people do (issue 11 item 6): a lift that ends held in the hands with no table (``table.kind =
"none"``), and a box that may touch the body at the start (``collision.start_contact``). Also the new keys of
issue 11 (``collision.body``): documented, and a bad value is a named error with exit code 2."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from liftpin.cli import main
from liftpin.exceptions import LiftpinError
from liftpin.problem.flavour import TOE_RADIUS_M
from liftpin.problem.lift_problem import LiftProblem
from liftpin.solve import predict, predict_posture
from liftpin.subject import reference_subject
from liftpin.task import Collision, Table, task_from_dict
from tests.tasks import small_2d_lift
from tests.test_validation import PIPELINE, assert_rejected, run_check

HELD = small_2d_lift("held_small", end={"box_x_m": 0.40, "box_bottom_z_m": 0.70},  # held at knuckle height,
                     table={"kind": "none"})  # in front of the thighs


@pytest.mark.parametrize(("cls", "key"), [(Table, "kind"), (Collision, "body"), (Collision, "start_contact")])
def test_new_keys_are_documented(cls, key) -> None:
    assert f"``{key}" in cls.__doc__


@pytest.mark.parametrize(("edit", "fragments"), [
    (lambda d: d["table"].update(kind="shelf"), ("kind", "shelf")),
    (lambda d: d["table"].update(kind="none"), ("edge_x_m", "kind = 'none'")),
    (lambda d: d["table"].pop("height_m"), ("height_m", "required for kind = 'table'")),
    (lambda d: d.setdefault("collision", {}).update(body="spheres"), ("body", "spheres")),
    (lambda d: d.setdefault("collision", {}).update(start_contact="yes"), ("start_contact",)),
])
def test_bad_new_keys_exit_2(edit, fragments, tmp_path, capsys) -> None:
    data = copy.deepcopy(PIPELINE)
    data["study"]["subject"] = "subject8"
    edit(data)
    code, _, err = run_check(tmp_path, capsys, data)
    assert_rejected(code, err, *fragments)


def test_a_table_that_is_none_accepts_an_end_in_the_air(tmp_path, capsys) -> None:
    data = copy.deepcopy(PIPELINE)
    data["table"] = {"kind": "none"}
    data["end"] = {"box_x_m": 0.40, "box_bottom_z_m": 0.70}
    code, out, err = run_check(tmp_path, capsys, data)
    assert code == 0 and out.strip() == "ok", err
    # ... which a table refuses: the box must end resting on it
    data["table"] = {"edge_x_m": 0.625, "height_m": 1.0}
    code, _, err = run_check(tmp_path, capsys, data)
    assert_rejected(code, err, "end.box_bottom_z_m")


def test_lift_without_table_ends_held_at_rest_at_its_end_location() -> None:
    task = task_from_dict(HELD)
    prob = LiftProblem(task, reference_subject())
    assert "box_clears_table" not in {b.name for b in prob.blocks}
    sol = predict(task)
    assert sol.success, sol.summary()
    tr = sol.trajectories
    assert tr["box_centre"][-1, 0] == pytest.approx(0.40, abs=1e-6)
    assert tr["box_centre"][-1, 2] - 0.075 == pytest.approx(0.70, abs=1e-6)
    assert np.abs(tr["v"][-1]).max() < 1e-9 and np.abs(tr["a"][-1]).max() < 1e-9
    assert 50.0 < sol.weight_N < 1500.0


def _touching_toes(start_contact: bool):
    """The box starts on the floor with its back face on the toe tips' clearance sphere (touching the toes)."""
    data = copy.deepcopy(HELD)
    prob0 = LiftProblem(task_from_dict(data), reference_subject())
    toe_x = prob0.flavour.params.number(prob0.flavour.toe_x)  # the toe tip [m] (a subject parameter)
    data["start"] = {"box_x_m": toe_x + TOE_RADIUS_M + 0.35 / 2 + 1e-4, "box_bottom_z_m": 0.0254}
    data["collision"] = {"start_contact": start_contact}
    return task_from_dict(data)


def test_box_touching_the_toes_needs_start_contact() -> None:
    """Touching the toes at the start violates the 1 cm tolerance δ; with start_contact it is allowed there,
    and a box inside the toes still is not."""
    task = _touching_toes(False)
    with pytest.raises(LiftpinError, match="no feasible static posture"):
        predict_posture(LiftProblem(task, reference_subject()), 0.0, 100.0)
    prob = LiftProblem(_touching_toes(True), reference_subject())
    q0 = predict_posture(prob, 0.0, 100.0)
    lb, _ = prob.bounds_at(np.array([0.0, 0.5]))
    rows = [i for i, n in enumerate(prob.node_names) if n.startswith("box_clears_body")]
    assert np.allclose(lb[rows, 0], -prob.task.collision.tolerance_m) and np.allclose(lb[rows, 1], 0.0)
    assert q0.shape == (prob.flavour.n,)


def test_lift_from_against_the_toes_is_predicted() -> None:
    task = _touching_toes(True)
    sol = predict(task)
    assert sol.success, sol.summary()
    assert sol.trajectories["box_centre"][0, 0] == pytest.approx(task.start.box_x_m, abs=1e-6)


def test_start_contact_exit_code_through_the_cli(tmp_path, capsys) -> None:
    data = copy.deepcopy(PIPELINE)
    data["study"]["subject"] = "subject8"
    data["collision"] = {"start_contact": True, "body": "points"}
    code, out, err = run_check(tmp_path, capsys, data)
    assert code == 0 and out.strip() == "ok", err
    assert main(["predict", str(tmp_path / "p.toml"), "--out", str(tmp_path / "o"), "--check"]) == 0


def test_a_person_who_cannot_hold_the_start_guess_still_gets_a_prediction() -> None:
    """A weak, heavy person (ANSUR II-like: 1.647 m, 82.9 kg, z = -1.5) cannot hold the 50 N initial-guess box at
    the floor start (spine extension at 106 % of its strength): the initial guess then holds the lowest allowed
    weight, and the maximum weight is predicted, below 50 N (on a coarse node-only grid: the fallback is the
    initial guess's, whatever the grid)."""
    import dataclasses
    from pathlib import Path

    from liftpin.subject import Subject
    from liftpin.task import load_task

    task = load_task(Path(__file__).resolve().parents[1] / "pipelines" / "subject8_2d.toml")
    task = dataclasses.replace(task, solver=dataclasses.replace(task.solver, n_control_points=8, n_nodes=16,
                                                                refine=False, progress=False))
    person = Subject(name="weak_heavy", stature_m=1.647, mass_kg=82.9, sex="female", strength_z=-1.504)
    with pytest.raises(LiftpinError, match="spine extension"):
        predict_posture(LiftProblem(task, person), 0.0, 50.0)
    sol = predict(task, person, progress=False)
    assert sol.success, sol.summary()
    assert 0.0 < sol.weight_N < 50.0
