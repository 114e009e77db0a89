"""One compiled problem per model structure (issue 16 item 3): the subject's numbers are parameters of the node
function (liftpin.problem.parameters), so people of one model, sex and age group share one compiled library, and
the problem that library builds for a person is the problem built with that person's numbers baked in."""

from __future__ import annotations

import dataclasses
import hashlib
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from liftpin.problem.lift_problem import N_PARAMS, LiftProblem
from liftpin.solve import predict
from liftpin.subject import reference_subject
from liftpin.task import load_task

PIPELINES = Path(__file__).resolve().parents[1] / "pipelines"


def _people():
    ref = reference_subject()
    return [ref,
            dataclasses.replace(ref, name="small", stature_m=1.66, mass_kg=63.0, strength_z=-0.8),
            dataclasses.replace(ref, name="large", stature_m=1.95, mass_kg=101.0, strength_z=1.4, knee_width_m=None)]


def _task_1998():
    return load_task(PIPELINES / "ayoub1998_sagittal5_16kg.toml")


def _digest(prob: LiftProblem) -> str:
    return hashlib.sha256(prob.node_function.serialize().encode()).hexdigest()


@pytest.mark.parametrize("pipeline", ["ayoub1998_sagittal5_16kg", "subject8_2d", "subject8_3d"])
def test_node_function_is_the_same_for_every_subject_of_a_model(pipeline: str) -> None:
    task = load_task(PIPELINES / f"{pipeline}.toml")
    probs = [LiftProblem(task, person) for person in _people()]
    assert len({_digest(p) for p in probs}) == 1
    values = [p.flavour.params.values for p in probs]
    assert len({len(v) for v in values}) == 1 and len(values[0]) > 50
    assert not np.allclose(values[0], values[1]) and not np.allclose(values[1], values[2])
    # baked-in numbers give a different node function per person (what the parameters avoid)
    baked = [LiftProblem(task, person, shared=False) for person in _people()[:2]]
    assert _digest(baked[0]) != _digest(baked[1])


@pytest.mark.parametrize("pipeline", ["ayoub1998_sagittal5_16kg", "subject8_3d"])
def test_parametric_node_values_equal_baked_in_ones(pipeline: str, rng) -> None:
    task = load_task(PIPELINES / f"{pipeline}.toml")
    person = _people()[2]
    shared, baked = LiftProblem(task, person), LiftProblem(task, person, shared=False)
    lbx, ubx = shared.bounds()
    lo, hi = np.where(np.isfinite(lbx), lbx, -1.0), np.where(np.isfinite(ubx), ubx, 1.0)
    x = lo + (hi - lo) * rng.uniform(0.3, 0.7, len(lo))
    x[shared.layout.t_index] = 1.4
    s = np.linspace(0.0, 1.0, 5)
    a, b = shared.node_values(x, s), baked.node_values(x, s)
    np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-10 * np.nanmax(np.abs(b)))
    ra, rb = shared.sample(x, s), baked.sample(x, s)
    for key in rb:
        np.testing.assert_allclose(ra[key], rb[key], rtol=1e-9, atol=1e-9 * max(1.0, np.nanmax(np.abs(rb[key]))))


def test_one_set_of_tapes_builds_each_persons_problem(tmp_path, monkeypatch, rng) -> None:
    """The tapes of one person's node derivatives serve the others (the cache holds one set, written by the first
    build), and the NLP they build for a person (function values and exact derivatives) equals the NLP built with
    that person's numbers baked in."""
    monkeypatch.setenv("LIFTPIN_CACHE", str(tmp_path / "cache"))
    task = _task_1998()
    people = _people()
    LiftProblem(task, people[0]).build()
    first = sorted(p.name for p in (tmp_path / "cache" / "tapes").glob("*.npz"))
    for person in people[1:]:
        LiftProblem(task, person).build()
    assert first and sorted(p.name for p in (tmp_path / "cache" / "tapes").glob("*.npz")) == first
    person = people[2]
    shared = LiftProblem(task, person)
    nlp_shared = shared.build(tied=False)[0]
    nlp_baked = LiftProblem(task, person, shared=False).build(tied=False)[0]
    lbx, ubx = shared.bounds()
    lo, hi = np.where(np.isfinite(lbx), lbx, -1.0), np.where(np.isfinite(ubx), ubx, 1.0)
    for _ in range(2):
        x = lo + (hi - lo) * rng.uniform(0.3, 0.7, len(lo))
        p, lam_f, lam_g = rng.uniform(0.2, 2.0, N_PARAMS), 1.3, rng.normal(size=nlp_shared.ng)
        for name, args in (("grad_f", (x, p)), ("jac_g", (x, p)), ("hess_lag", (x, p, lam_f, lam_g))):
            got, ref = (f.functions[name](*args) for f in (nlp_shared, nlp_baked))
            got, ref = ([np.array(ca.densify(v)) for v in (out if isinstance(out, tuple) else (out,))]
                        for out in (got, ref))
            for g_, r_ in zip(got, ref, strict=True):
                np.testing.assert_allclose(g_, r_, rtol=1e-9, atol=1e-9 * max(1.0, float(np.abs(r_).max())))
    np.testing.assert_array_equal(nlp_shared.lbg, nlp_baked.lbg)
    np.testing.assert_array_equal(nlp_shared.ubg, nlp_baked.ubg)


@pytest.mark.slow  # 55 s; the default suite keeps test_one_library_builds_each_persons_problem
def test_a_person_solved_with_anothers_library_equals_a_separate_build(tmp_path, monkeypatch) -> None:
    """Two people solved in a row with one set of tapes give, for the second, exactly what a fresh build of the
    second alone gives: nothing of the first person stays in the shared tapes."""
    task = _task_1998()
    first, second = _people()[0], _people()[2]
    monkeypatch.setenv("LIFTPIN_CACHE", str(tmp_path / "one"))
    predict(task, first, progress=False)
    in_a_row = predict(task, second, progress=False)
    monkeypatch.setenv("LIFTPIN_CACHE", str(tmp_path / "two"))
    alone = predict(task, second, progress=False)
    assert in_a_row.success and alone.success
    assert in_a_row.lift_time_s == alone.lift_time_s
    assert in_a_row.final.objective == alone.final.objective
    np.testing.assert_array_equal(in_a_row.x, alone.x)
    assert sorted(p.name for p in (tmp_path / "one" / "tapes").glob("*.npz")) == sorted(
        p.name for p in (tmp_path / "two" / "tapes").glob("*.npz"))
