"""``solver.initial_lift_times_s`` and ``solver.initial_weights_N``: a lift is solved from several initial guesses
and the best clean start is kept (the 1998 case has several local optima); for ``max_weight``
every start's Eq. 9 is normalised by the best runs A and B of all starts, so that the objectives compare. The
options are refused by name where they do not apply."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from liftpin.exceptions import LiftpinError
from liftpin.problem.splines import trapezoid_weights
from liftpin.solve import predict, start_points
from liftpin.task import load_task, task_from_dict
from tests.tasks import small_2d_lift
from tests.test_validation import PIPELINE

AYOUB = "pipelines/ayoub1998_sagittal5_16kg.toml"


def test_min_effort_keeps_the_best_clean_start_and_lists_every_start() -> None:
    sol = predict(load_task(AYOUB), progress=False)
    assert sol.success, sol.summary()
    assert [s["initial_lift_time_s"] for s in sol.starts] == [1.0, 1.5, 2.0]
    kept = [s for s in sol.starts if s["kept"]]
    assert len(kept) == 1 and kept[0]["clean"]
    clean = [s["objective"] for s in sol.starts if s["clean"]]
    assert kept[0]["objective"] == min(clean) == pytest.approx(sol.objective, rel=0, abs=0)
    assert kept[0]["lift_time_s"] == sol.lift_time_s
    # the runs of the kept start come last and count; the others stay in the log, superseded
    assert not sol.runs[-1].superseded and sol.runs[-1].label.startswith("min effort from T0 = ")
    kept_label = f"min effort from T0 = {kept[0]['initial_lift_time_s']:g} s"
    assert all(r.superseded for r in sol.runs if not r.label.startswith(kept_label))
    # within the kept start only a failed run is superseded (a refinement re-solve repeated cold, see Refiner)
    assert all(not r.converged for r in sol.runs if r.label.startswith(kept_label) and r.superseded)
    # the starts do reach different optima here (IPOPT converges to 1e-8), so the choice matters (not a vacuous
    # test); how far apart depends on the solver's path (20 % before the working set of issue 37, 0.03 % now)
    assert np.ptp([s["objective"] for s in sol.starts]) > 1e-4


def test_one_start_is_one_sequence() -> None:
    data = small_2d_lift("one_start")
    data["objective"] = {"kind": "min_effort"}
    data["motion"] = {"box_weight_N": 50.0, "lift_time_bounds_s": [0.5, 3.0]}
    data["solver"] = dict(data.get("solver", {}), initial_lift_times_s=[1.2])
    sol = predict(task_from_dict(data), progress=False)
    assert sol.starts == [] and not any(r.superseded for r in sol.runs)
    assert all(not r.label.startswith("min effort from") for r in sol.runs)


def test_max_weight_starts_share_one_normalisation_and_keep_the_lowest_objective() -> None:
    data = small_2d_lift("max_weight_starts")
    data["solver"] = dict(data["solver"], initial_lift_times_s=[1.0, 2.0])
    sol = predict(task_from_dict(data), progress=False)
    assert sol.success, sol.summary()
    norm, starts = sol.normalization, sol.starts
    assert [(s["initial_weight_N"], s["initial_lift_time_s"]) for s in starts] == [(50.0, 1.0), (50.0, 2.0)]
    tags = [f"W0 = {s['initial_weight_N']:g} N, T0 = {s['initial_lift_time_s']:g} s" for s in starts]
    # the normalisation is the best A (least effort) and the best B (heaviest box) over the starts
    assert norm["effort_A"] == min(s["effort_A"] for s in starts)
    assert norm["weight_B_N"] == max(s["weight_B_N"] for s in starts)
    assert norm["A_from"] == tags[int(np.argmin([s["effort_A"] for s in starts]))]
    assert norm["B_from"] == tags[int(np.argmax([s["weight_B_N"] for s in starts]))]
    assert norm["c_effort"] == pytest.approx(0.15 / (norm["effort_B"] - norm["effort_A"]), rel=1e-12)
    assert norm["c_weight"] == pytest.approx(
        0.85 / np.log((norm["weight_B_N"] + 10.0) / (norm["weight_A_N"] + 10.0)), rel=1e-12)
    # under that one normalisation each start's J = c_e·E − c_w·log(W + 10); the kept one is the lowest clean J
    kept = [s for s in starts if s["kept"]]
    assert len(kept) == 1 and kept[0]["clean"]
    assert kept[0]["objective"] == min(s["objective"] for s in starts if s["clean"]) == sol.objective
    assert kept[0]["weight_N"] == pytest.approx(sol.weight_N, rel=1e-12)
    effort = sol.lift_time_s * float(trapezoid_weights(sol.node_s) @ sol.node_trajectories["effort"].ravel())
    assert sol.objective == pytest.approx(
        norm["c_effort"] * effort - norm["c_weight"] * np.log(sol.weight_N + 10.0), abs=1e-9)
    # every start ran A, B and C; the runs of the other start stay in the log, superseded, before the kept ones
    kept_tag = tags[starts.index(kept[0])]
    for tag in tags:
        for run in ("A: min effort", "B: max weight", "C: Eq. 9"):
            assert any(r.label.startswith(f"{run} from {tag}") for r in sol.runs), (run, tag)
    assert all(r.superseded for r in sol.runs if kept_tag not in r.label)
    assert kept_tag in sol.runs[-1].label and sol.runs[-1].label.startswith("C: Eq. 9")
    assert not sol.runs[-1].superseded


def test_a_failed_run_a_of_the_kept_start_does_not_seal_the_solution(monkeypatch, capsys) -> None:
    """The kept start's own run A is not used when Eq. 9 is normalised by another start's A: its failure is
    superseded, not a seal. Forced here by reporting start 2's A and start 1's C as failed (same points)."""
    import liftpin.solve as solve

    real = solve._run
    fail = ("A: min effort from W0 = 50 N, T0 = 2 s", "C: Eq. 9 from W0 = 50 N, T0 = 1 s")

    def run(label, *args, **kwargs):
        out = real(label, *args, **kwargs)
        if label.startswith(fail):
            out.status = "Maximum_Iterations_Exceeded"
        return out

    monkeypatch.setattr(solve, "_run", run)
    data = small_2d_lift("max_weight_failed_a")
    data["solver"] = dict(data["solver"], initial_lift_times_s=[1.0, 2.0])
    sol = predict(task_from_dict(data), progress=True)
    kept = [s for s in sol.starts if s["kept"]]
    assert len(kept) == 1 and kept[0]["initial_lift_time_s"] == 2.0
    assert sol.normalization["A_from"] == "W0 = 50 N, T0 = 1 s"
    failed_a = [r for r in sol.runs if r.label.startswith(fail[0])]
    assert failed_a and all(r.superseded and not r.converged for r in failed_a)
    assert sol.success, sol.reason()
    out = capsys.readouterr().out
    assert "run A from the kept start (W0 = 50 N, T0 = 2 s) ended Maximum_Iterations_Exceeded" in out


@pytest.mark.parametrize(("edit", "field", "why"), [
    (lambda d: d["motion"].update(lift_time_s=1.2), "solver.initial_lift_times_s", "lift_time_s"),
    (lambda d: (d["objective"].update(kind="min_effort"),
                d["motion"].update(box_weight_N=100.0, lift_time_s=1.2),
                d["motion"].pop("weight_bounds_N", None)), "solver.initial_lift_times_s", "lift_time_s"),
    (lambda d: (d["objective"].update(kind="min_effort"), d["motion"].update(box_weight_N=100.0),
                d["motion"].pop("weight_bounds_N", None)), "solver.initial_weights_N", "min_effort"),
])
def test_starts_are_refused_where_they_do_not_apply(edit, field, why) -> None:
    data = copy.deepcopy(PIPELINE)
    data["study"]["subject"] = "subject8"
    data.setdefault("objective", {}).setdefault("kind", "max_weight")
    data.setdefault("motion", {})
    edit(data)
    key = field.removeprefix("solver.")
    data["solver"] = dict(data.get("solver", {}), **{key: [1.0, 2.0]})
    with pytest.raises(LiftpinError) as err:
        task_from_dict(data)
    text = str(err.value)
    assert field in text and "[1.0, 2.0]" in text and why in text


def test_default_starts_by_objective() -> None:
    data = small_2d_lift("defaults")
    assert start_points(task_from_dict(data)) == [(50.0, 1.5)]
    data["solver"] = dict(data["solver"], initial_weights_N=[150.0, 2000.0, 150.0])
    assert start_points(task_from_dict(data)) == [(150.0, 1.5), (1500.0, 1.5)]  # clipped, no repeats
    data["objective"] = {"kind": "min_effort"}
    data["motion"] = {"box_weight_N": 80.0, "lift_time_bounds_s": [0.5, 1.8]}
    data["solver"].pop("initial_weights_N")
    assert start_points(task_from_dict(data)) == [(80.0, 1.0), (80.0, 1.5), (80.0, 1.8)]


def test_initial_lift_times_are_typed() -> None:
    data = small_2d_lift("typed")
    for key in ("initial_lift_times_s", "initial_weights_N"):
        for bad in ([], [-1.0], ["1"], 1.5, [float("nan")]):
            data["solver"] = {key: bad}
            with pytest.raises(LiftpinError, match=key):
                task_from_dict(data)
