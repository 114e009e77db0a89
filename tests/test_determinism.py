"""The answer does not depend on the machine's thread count, nor on what the process built before its first
prediction: the 1998 prediction with OMP_NUM_THREADS=1, with the environment's default, and with that default after
an early build give the same lift time, objective and decision vector (liftpin holds IPOPT's BLAS/OpenMP libraries
to one thread itself). Nor on the BLAS kernel that NumPy's OpenBLAS picks for the CPU: liftpin's own products
(the spline samples of the between-node check, the 3D guess's spline fit) give the same bits under an FMA kernel
and a baseline one (the whole 2D prediction under every kernel is benchmarks/blas_kernels.py's)."""

from __future__ import annotations

import json
import os
import platform
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]

PREDICT = """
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
print(json.dumps({"success": sol.success, "weight_N": sol.weight_N, "lift_time_s": sol.lift_time_s,
                  "objective": sol.objective, "x": list(sol.x)}))
"""


def _predict(pipeline: Path, mode: str, threads: str) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")}
    env["OMP_NUM_THREADS"] = threads
    if threads == "1":
        env["OPENBLAS_NUM_THREADS"] = "1"
    run = subprocess.run([sys.executable, "-c", PREDICT, str(pipeline), mode], check=True, env=env,
                         capture_output=True, text=True, cwd=REPO)
    return json.loads(run.stdout.strip().splitlines()[-1])


def test_thread_count_and_an_early_build_change_nothing(tmp_path) -> None:
    """Three fresh processes solve the same lift: with one BLAS/OpenMP thread, with the environment's default
    count (at least 2), and with that default after an NLP was built before the first prediction. The build loads
    casadi's OpenBLAS before liftpin holds it to one thread (the wheel ships it as three separate files; MUMPS uses
    the ``.so.0`` one). All three give the same weight, lift time, objective and decision vector."""
    # one start of the refined 1998 lift (its three starts took 47 s for the three processes): without liftpin's
    # thread hold, one and two threads give decision vectors 8e-9 apart on it (measured), beyond the 1e-9 below
    src = (REPO / "pipelines" / "ayoub1998_sagittal5_16kg.toml").read_text().replace(
        "[solver]", "[solver]\ninitial_lift_times_s = [1.5]")
    assert "initial_lift_times_s = [1.5]" in src
    pipeline = tmp_path / "case.toml"
    pipeline.write_text(src)
    many = str(max(2, os.cpu_count() or 2))
    one = _predict(pipeline, "fresh", "1")
    runs = {"default threads": _predict(pipeline, "fresh", many),
            "default threads, built first": _predict(pipeline, "build first", many)}
    assert one["success"]
    for label, other in runs.items():
        assert other["success"], label
        for key in ("weight_N", "lift_time_s", "objective"):
            assert abs(one[key] - other[key]) <= 1e-9 * abs(one[key]), (label, key)
        np.testing.assert_allclose(other["x"], one["x"], rtol=1e-9, atol=1e-12, err_msg=label)


KERNEL_PROBE = """
import hashlib, sys
import numpy as np
from liftpin.problem.lift_problem import LiftProblem
from liftpin.problem.splines import basis, least_squares
from liftpin.subject import reference_subject
from liftpin.task import task_from_dict
from tests.tasks import small_2d_lift
prob = LiftProblem(task_from_dict(small_2d_lift("kernels")), reference_subject())
lbx, ubx = prob.bounds()
lo, hi = np.where(np.isfinite(lbx), lbx, -1.0), np.where(np.isfinite(ubx), ubx, 1.0)
digest = hashlib.sha256()
for f in np.linspace(0.05, 0.95, 7):  # points spread over the bounds: every sample of the check grid
    x = lo + (hi - lo) * np.roll(np.linspace(0.05, 0.95, len(lo)), int(100 * f))
    digest.update(prob.node_inputs(x, prob.check_times()).tobytes())
b = basis(12, np.linspace(0.0, 1.0, 101)).values
digest.update(least_squares(b, np.sin(np.linspace(0.0, 3.0, 101))).tobytes())
print(digest.hexdigest())
"""


@pytest.mark.skipif(platform.machine() != "x86_64", reason="OpenBLAS kernel names of x86-64")
def test_liftpins_products_give_the_same_bits_under_an_fma_and_a_baseline_blas_kernel() -> None:
    """Fresh processes with NumPy's OpenBLAS on its FMA kernel (``Haswell``) and on one every x86-64 CPU runs
    (``Prescott``): the node inputs of the between-node check at many points and the least-squares spline fit
    are bit for bit the same. With NumPy's ``@`` and ``lstsq`` they were not, and the 2D reference moved
    between 221.48 and 228.23 N with the kernel (README, "Reproducibility across machines")."""
    digests = {}
    for kernel in ("Haswell", "Prescott"):
        env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_CORETYPE"}
        env["OPENBLAS_CORETYPE"] = kernel
        run = subprocess.run([sys.executable, "-c", KERNEL_PROBE], env=env, capture_output=True, text=True, cwd=REPO)
        if run.returncode == -signal.SIGILL:  # this CPU lacks the kernel's instructions
            pytest.skip(f"this CPU cannot run the {kernel} kernel")
        assert run.returncode == 0, run.stderr
        digests[kernel] = run.stdout.strip().splitlines()[-1]
    assert digests["Haswell"] == digests["Prescott"]
