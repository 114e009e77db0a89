"""Errors that say why (issue 11 item 9): an infeasible start or end posture names the binding constraints with
their amounts, and "out of reach" only when the joints cannot bring the box to its place."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest

from liftpin.exceptions import LiftpinError
from liftpin.problem.lift_problem import LiftProblem
from liftpin.solve import predict_posture
from liftpin.subject import load_subject
from liftpin.task import load_task

REPO = Path(__file__).resolve().parents[1]
AYOUB = REPO / "pipelines" / "ayoub1998_sagittal5_16kg.toml"
W_25KG_N = 245.2


def _ayoub(weight_N: float, start=None, end=None) -> LiftProblem:  # noqa: N803
    task = load_task(AYOUB)
    task = dataclasses.replace(task, motion=dataclasses.replace(task.motion, box_weight_N=weight_N))
    if start is not None:
        task = dataclasses.replace(task, start=dataclasses.replace(task.start, box_x_m=start[0],
                                                                   box_bottom_z_m=start[1]))
    if end is not None:  # the table moves with the end place (its edge just behind the box centre)
        task = dataclasses.replace(task, end=dataclasses.replace(task.end, box_x_m=end[0], box_bottom_z_m=end[1]),
                                   table=dataclasses.replace(task.table, edge_x_m=end[0] - 0.01, height_m=end[1]))
    return LiftProblem(task, load_subject(task.study.subject))


def _failure(prob: LiftProblem, s: float) -> str:
    with pytest.raises(LiftpinError) as err:
        predict_posture(prob, s, prob.task.motion.box_weight_N)
    return str(err.value)


def test_25kg_ayoub_start_names_the_binding_strength_not_reach() -> None:
    """The 1998 floor start works at 16 kg; at 25 kg the box is as reachable, and the message says what binds:
    the strength of a joint (needed and available torque, the ratio above 100 %)."""
    prob = _ayoub(W_25KG_N)
    predict_posture(_ayoub(156.96), 0.0, 156.96)  # reachable and feasible at 16 kg
    text = _failure(prob, 0.0)
    assert "out of reach" not in text
    assert "at the start of the lift" in text and "the box is within reach" in text
    found = re.search(r"(strength|balance): (.*?)(;|$)", text)
    assert found, text
    if found[1] == "strength":
        ratio = re.search(r"(\w+ \w+) needs (\d+) N·m, can give (\d+) N·m \((\d+) %\)", found[2])
        assert ratio and int(ratio[2]) > int(ratio[3]) and int(ratio[4]) > 100, text
    else:
        assert re.search(r"centre of pressure \d+\.\d (cm|mm)", found[2]), text


def test_unreachable_end_says_out_of_reach_with_the_distance() -> None:
    """A shelf 1.5 m ahead and 1.6 m up is beyond the joints' reach: "out of reach" with the distance left."""
    text = _failure(_ayoub(156.96, end=(1.5, 1.6)), 1.0)
    assert "at the end of the lift: out of reach" in text
    miss = re.search(r"no closer than (\d+\.\d+) m to its place \((\d+\.\d+) m short of it", text)
    assert miss and float(miss[1]) > 0.05, text
    assert "strength" not in text


def test_far_box_within_the_joints_reach_is_a_balance_problem() -> None:
    """1.5 m ahead at shelf height, the joints do bring the hands to the box by leaning the whole body forward: the
    message says how far the centre of pressure would be ahead of the toes, not "out of reach"."""
    text = _failure(_ayoub(156.96, end=(1.5, 0.8)), 1.0)
    assert "out of reach" not in text
    cop = re.search(r"balance: centre of pressure (\d+\.\d) cm ahead of the toe tips", text)
    assert cop and float(cop[1]) > 20.0, text


def test_box_into_the_toes_is_a_clearance_problem() -> None:
    """A floor box whose back face is behind the toe tips: "clearance: box ... into the toes"."""
    text = _failure(_ayoub(156.96, start=(0.2, 0.0)), 0.0)
    assert re.search(r"clearance: box \d+\.\d (cm|mm) into the toes", text), text
    assert "out of reach" not in text


def test_cli_prints_one_line_without_traceback(tmp_path, capsys) -> None:
    from liftpin.cli import main

    text = AYOUB.read_text(encoding="utf-8")
    text = re.sub(r"box_weight_N = [0-9.]+", f"box_weight_N = {W_25KG_N}", text)
    pipeline = tmp_path / "ayoub_25kg.toml"
    pipeline.write_text(text, encoding="utf-8")
    code = main(["predict", str(pipeline), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("liftpin: error: no feasible static posture"), err
    assert "Traceback" not in err and "needs" in err


def test_a_3d_task_whose_2d_guess_cannot_pose_says_so() -> None:
    """A full40 task's initial guess is the sagittal10 prediction of the same task, so an unreachable end is found
    there first: the message keeps its reason (out of reach, with the distance) and says that the 2D initial
    guess found it, so that a user of the 3D task is not told of a model they did not ask for without context."""
    from liftpin.solve import initial_guess
    from liftpin.task import task_from_dict
    from tests.tasks import small_3d_lift

    data = small_3d_lift("far")
    data["end"] = {"box_x_m": 1.5, "box_bottom_z_m": 1.6}
    data["table"] = {"edge_x_m": 1.49, "height_m": 1.6}
    task = task_from_dict(data)
    prob = LiftProblem(task, load_subject(task.study.subject))
    with pytest.raises(LiftpinError) as err:
        initial_guess(prob, 150.0, 1.5, progress=False)
    text = str(err.value)
    assert text.startswith("no feasible static posture holds the box") and "at the end of the lift: out of reach" \
        in text, text
    assert text.endswith("(found by the 3D initial guess: the sagittal10 prediction of the same task)"), text
