"""``liftpin calibrate``: the strength z-score at which the predicted maximum weight equals a measured one
(Xiang, Zaman, Rakshit & Yang 2019). The root find is tested on monotone stand-in functions with known roots;
the whole command on a coarse 2D problem whose answer is known because the target was predicted first."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from liftpin.calibrate import Evaluation, find_root
from liftpin.cli import main
from liftpin.exceptions import LiftpinError
from liftpin.subject import load_subject, reference_subject
from tests.toml_text import dumps


def _stand_in(fn):
    calls = []

    def weight_of(z: float) -> Evaluation:
        calls.append(z)
        return Evaluation(z, fn(z))

    return weight_of, calls


@pytest.mark.parametrize(("fn", "target"), [
    (lambda z: 200.0 + 40.0 * z, 233.73),  # linear: regula falsi is exact in one step
    (lambda z: 200.0 + 40.0 * z + 5.0 * z**3, 233.73),  # convex on one side, concave on the other
    (lambda z: 150.0 * math.exp(0.4 * z), 233.73),  # the shape of a strength scaling
    (lambda z: 250.0 + 60.0 * math.tanh(3.0 * z), 251.0),  # steep near the root, flat at the bracket ends
])
def test_root_find_reaches_the_measured_weight_of_monotone_functions(fn, target) -> None:
    weight_of, calls = _stand_in(fn)
    root = find_root(weight_of, target, (-2.0, 2.0), tolerance_N=0.01)
    assert root.converged, root.reason
    assert abs(fn(root.z) - target) <= 0.01
    assert calls[:2] == [-2.0, 2.0]  # the bracket ends first
    assert len(calls) <= 12
    assert all(-2.0 <= z <= 2.0 for z in calls)


def test_root_find_refuses_a_target_outside_the_bracket() -> None:
    weight_of, _ = _stand_in(lambda z: 200.0 + 40.0 * z)
    with pytest.raises(LiftpinError, match=r"500.00 N is outside .*\(W\(z = -2\) = 120.00 N and W\(z = 2\) = 280.00 N"):
        find_root(weight_of, 500.0, (-2.0, 2.0))


@pytest.mark.parametrize(("bracket", "target", "words"), [
    ((1.0, 3.0), 500.0, "cannot lift the measured weight even with the strongest"),  # z = 3: liftpin's upper end
    ((-3.0, 1.0), 10.0, "lifts more than the measured weight even with the weakest"),
])
def test_root_find_says_when_no_z_in_range_can_reach_the_target(bracket, target, words) -> None:
    weight_of, _ = _stand_in(lambda z: 200.0 + 40.0 * z)
    with pytest.raises(LiftpinError, match=rf"outside .*no z-score within liftpin's range -3 \.\. 3 reaches it: the "
                                           rf"model {words} strength it allows") as err:
        find_root(weight_of, target, bracket)
    assert "widen" not in str(err.value)


def test_root_find_refuses_a_weight_that_falls_with_strength() -> None:
    weight_of, _ = _stand_in(lambda z: 200.0 - 40.0 * z)
    with pytest.raises(LiftpinError, match="does not rise with the strength z-score"):
        find_root(weight_of, 200.0, (-2.0, 2.0))


def test_root_find_stops_at_max_evaluations_and_keeps_the_closest() -> None:
    weight_of, calls = _stand_in(lambda z: 250.0 + 60.0 * math.tanh(8.0 * z))
    root = find_root(weight_of, 251.0, (-2.0, 2.0), tolerance_N=1e-9, z_tolerance=0.0, max_evaluations=5)
    assert not root.converged and len(calls) == 5
    assert abs(root.weight_N - 251.0) == min(abs(e.weight_N - 251.0) for e in root.evaluations)


@pytest.mark.parametrize("argv", [
    ["--measured-weight-N", "-3"], ["--measured-weight-N", "nan"], ["--measured-weight-N", "heavy"],
    ["--measured-weight-N", "230", "--z-bracket", "-5", "1"], ["--measured-weight-N", "230", "--max-evaluations", "2"],
])
def test_bad_calibrate_options_exit_2(argv, tmp_path, capsys) -> None:
    pipeline = Path(__file__).resolve().parents[1] / "pipelines" / "subject8_2d.toml"
    with pytest.raises(SystemExit) as exc:
        main(["calibrate", str(pipeline), "--out", str(tmp_path / "out"), *argv])
    assert exc.value.code == 2
    assert "error" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_calibrate_refuses_a_min_effort_pipeline(tmp_path, capsys) -> None:
    pipeline = Path(__file__).resolve().parents[1] / "pipelines" / "ayoub1998_sagittal5_16kg.toml"
    code = main(["calibrate", str(pipeline), "--out", str(tmp_path / "out"), "--measured-weight-N", "160"])
    assert code == 2
    assert "objective.kind" in capsys.readouterr().err


COARSE = {
    "study": {"name": "calibrate_coarse", "model": "sagittal10", "subject": "me.toml"},
    "objective": {"kind": "max_weight", "w_effort": 0.15, "w_weight": 0.85},
    "motion": {"lift_time_bounds_s": [0.5, 3.0], "weight_bounds_N": [0.0, 1500.0]},
    "start": {"box_x_m": 0.43, "box_bottom_z_m": 0.0254},
    "end": {"box_x_m": 0.64, "box_bottom_z_m": 1.0},
    "table": {"edge_x_m": 0.625, "height_m": 1.0},
    "solver": {"n_control_points": 8, "n_nodes": 16, "refine": False, "progress": False},
}


def test_calibrate_recovers_the_z_score_of_a_predicted_weight(tmp_path, capsys) -> None:
    """Predict W at z = 0.4, then calibrate a subject with z = 1.05 to that W: a fresh prediction at the calibrated
    z gives that W (within the 0.5 N tolerance), the z is near 0.4, the files say they are calibrated, and the
    subject file loads back. W(z) is not strictly monotone on this coarse grid: local optima make a plateau
    (measured: W = 195.24 N at z = 0.333, 195.17 N at z = 0.4, 196.60 N at z = 0.45), so 0.5 N pins z only to
    that plateau, not to 0.01. The bracket [0, 1] holds the root and keeps the search to a few predictions (from
    [-1, 2] it took about 60 s here, from [0, 1] 25 s)."""
    from liftpin.solve import predict
    from liftpin.task import load_task

    subject = reference_subject().to_dict()
    (tmp_path / "me.toml").write_text(dumps({k: v for k, v in subject.items() if v is not None}))
    (tmp_path / "p.toml").write_text(dumps(COARSE))
    task = load_task(tmp_path / "p.toml")
    import dataclasses

    target = predict(task, dataclasses.replace(reference_subject(), strength_z=0.4)).weight_N
    code = main(["calibrate", str(tmp_path / "p.toml"), "--out", str(tmp_path / "cal"), "--quiet",
                 "--measured-weight-N", f"{target:.6f}", "--source", "test: predicted at z = 0.4",
                 "--z-bracket", "0", "1"])
    assert code == 0, capsys.readouterr().err
    report = json.loads((tmp_path / "cal" / "calibration.json").read_text())
    assert report["kind"] == "calibration" and report["converged"]
    assert abs(report["weight_N"] - target) <= 0.5
    assert report["z_unfitted"] == pytest.approx(1.05)
    again = predict(task, dataclasses.replace(reference_subject(), strength_z=report["z"])).weight_N
    assert abs(again - target) <= 0.5 + 1e-6
    assert report["z"] == pytest.approx(0.4, abs=0.15)
    assert [e["z"] for e in report["evaluations"][:2]] == [0.0, 1.0]
    assert report["iterations"] == len(report["evaluations"]) - 2
    toml_path = tmp_path / "cal" / "subject8_calibrated.toml"
    text = toml_path.read_text()
    assert text.startswith("# CALIBRATED subject") and f"{target:.6f}"[:6] in text
    assert "test: predicted at z = 0.4" in text
    back = load_subject(toml_path)
    assert back.name == "subject8_calibrated"
    assert back.strength_z == pytest.approx(report["z"], abs=1e-4)
    assert back.stature_m == reference_subject().stature_m
    assert "calibrated strength_z" in (tmp_path / "cal" / "calibration.txt").read_text()
