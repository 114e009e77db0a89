"""The answer does not depend on the machine's thread count: the 1998 prediction with OMP_NUM_THREADS=1 and with
the environment's default give the same lift time, objective and decision vector (liftpin holds IPOPT's
BLAS/OpenMP libraries to one thread itself)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]


def _predict(tmp: Path, name: str, env: dict[str, str]) -> dict:
    src = (REPO / "pipelines" / "ayoub1998_sagittal5_16kg.toml").read_text().replace("compile = true",
                                                                                       "compile = false")
    pipeline = tmp / f"{name}.toml"
    pipeline.write_text(src)
    out = tmp / name
    subprocess.run([sys.executable, "-m", "liftpin.cli", "predict", str(pipeline), "--out", str(out), "--quiet",
                    "--no-plots", "--no-export", "--no-report"], check=True, env=env, capture_output=True)
    return json.loads((out / "result.json").read_text())


def test_one_thread_and_default_threads_give_the_same_answer(tmp_path) -> None:
    base = {k: v for k, v in os.environ.items() if k not in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")}
    one = _predict(tmp_path, "one", {**base, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"})
    default = _predict(tmp_path, "default", {**base, "OMP_NUM_THREADS": str(max(2, os.cpu_count() or 2))})
    assert one["solver"]["success"] and default["solver"]["success"]
    for key in ("weight_N", "lift_time_s", "objective"):
        assert abs(one[key] - default[key]) <= 1e-9 * abs(one[key]), key
    np.testing.assert_allclose(one["decision_vector"], default["decision_vector"], rtol=1e-9, atol=1e-12)


PREDICT_AFTER_A_BUILD = """
import json, sys
from liftpin.problem.lift_problem import LiftProblem
from liftpin.solve import predict
from liftpin.subject import load_subject
from liftpin.task import load_task
task = load_task(sys.argv[1])
subject = load_subject(task.study.subject)
if sys.argv[2] == "build first":  # IPOPT, MUMPS and their OpenBLAS load here, outside liftpin's solve
    LiftProblem(task, subject).build()
sol = predict(task, subject, progress=False)
print(json.dumps({"lift_time_s": sol.lift_time_s, "objective": sol.objective, "x": list(sol.x)}))
"""


def test_a_build_before_the_first_solve_changes_nothing(tmp_path) -> None:
    """An NLP built before the first prediction loads casadi's OpenBLAS before liftpin holds it to one thread (the
    wheel ships it as three separate files; MUMPS uses the ``.so.0`` one). The answer is the same as a fresh
    process's, with the environment's default thread count."""
    src = (REPO / "pipelines" / "ayoub1998_sagittal5_16kg.toml").read_text().replace("compile = true",
                                                                                       "compile = false")
    pipeline = tmp_path / "case.toml"
    pipeline.write_text(src)
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")}
    env["OMP_NUM_THREADS"] = str(max(2, os.cpu_count() or 2))
    out = {}
    for mode in ("fresh", "build first"):
        run = subprocess.run([sys.executable, "-c", PREDICT_AFTER_A_BUILD, str(pipeline), mode], check=True,
                             env=env, capture_output=True, text=True, cwd=REPO)
        out[mode] = json.loads(run.stdout.strip().splitlines()[-1])
    fresh, built = out["fresh"], out["build first"]
    assert abs(fresh["lift_time_s"] - built["lift_time_s"]) <= 1e-9 * fresh["lift_time_s"]
    assert abs(fresh["objective"] - built["objective"]) <= 1e-9 * abs(fresh["objective"])
    np.testing.assert_allclose(built["x"], fresh["x"], rtol=1e-9, atol=1e-12)
