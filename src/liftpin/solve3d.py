"""Solving a 3D lift: warm start from the 2D prediction of the same task, then the runs of :mod:`liftpin.solve`.

The 2D solution gives the sagittal angles (the same on both sides; the 2D spine angle goes to the lumbar joint)
and the pelvis trajectory; the shoulders are abducted so the hands can reach the box width; each foot starts with
half of the static load. The three runs (A: min effort, B: max weight, C: Eq. 9) are as in 2D.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from liftpin.exceptions import LiftpinError
from liftpin.model import load_model
from liftpin.problem.lift_problem3d import WEIGHT_SCALE_N, WRENCH_SCALE, LiftProblem3D
from liftpin.problem.splines import basis
from liftpin.solution import Solution, violations
from liftpin.solve import predict, solve_sequence
from liftpin.subject import Subject, load_subject
from liftpin.task import LiftTask

INITIAL_ABDUCTION_RAD = 0.25


def initial_guess_3d(prob: LiftProblem3D, task: LiftTask, subject: Subject, progress: bool) -> np.ndarray:
    task2 = dataclasses.replace(task, study=dataclasses.replace(task.study, model="sagittal10"),
                                solver=dataclasses.replace(task.solver, progress=False, refine=False))
    sol2 = predict(task2, subject, progress=False)  # a warm start only: no between-node refinement
    if not sol2.success:
        raise LiftpinError("the 2D prediction used as the 3D initial guess did not converge:\n" + sol2.summary())
    if progress:
        print(f"  [2D warm start] W = {sol2.weight_N:.1f} N, T = {sol2.lift_time_s:.3f} s", flush=True)
    tr = sol2.trajectories
    # least-squares fit of 3D control points to the 2D trajectories (101 samples)
    s = tr["time"] / tr["time"][-1]
    b = basis(prob.n_ctrl, s).values
    x0 = np.zeros(prob.nx)
    names2 = sol2.joint_names
    for j, name in enumerate(prob.m3.independent):
        kind = name.removesuffix("_r").removesuffix("_l")
        source = {"lumbar_flexion": "spine_flexion"}.get(name, kind)
        if source in names2:
            target = tr["q"][:, names2.index(source)]
        elif kind == "shoulder_abduction":
            target = np.full(len(s), INITIAL_ABDUCTION_RAD)
        else:
            target = np.zeros(len(s))
        ctrl = np.linalg.lstsq(b, target, rcond=None)[0]
        ctrl[:3], ctrl[-3:] = target[0], target[-1]  # keep the static start and end
        for i in range(prob.n_ctrl):
            x0[prob.p_index(i, j)] = ctrl[i]
    x0[prob.i_wr] = x0[prob.i_wl] = sol2.weight_N / 2 / WEIGHT_SCALE_N
    x0[prob.i_t] = sol2.lift_time_s
    load = (subject.weight_N + sol2.weight_N) / 2 / WRENCH_SCALE
    for k in range(prob.n_nodes):
        for side in range(2):
            x0[prob.i_wrench + 12 * k + 6 * side + 2] = load
    lbx, ubx = prob.bounds()
    return np.clip(x0, lbx, ubx)


def predict_3d(task: LiftTask, subject: Subject | None = None, progress: bool | None = None) -> dict:
    """Solve the 3D ``task``; returns the runs, the final decision vector and a verification summary."""
    subject = subject or load_subject(task.study.subject)
    progress = task.solver.progress if progress is None else progress
    t0 = time.perf_counter()
    prob = LiftProblem3D(task, subject, load_model(task.study.model, subject))
    built, _ = prob.build()
    build_s = time.perf_counter() - t0
    lbx, ubx = prob.bounds()
    x0 = initial_guess_3d(prob, task, subject, progress)
    runs, _, built = solve_sequence(built, x0, lbx, ubx, task,
                                    lambda x: WEIGHT_SCALE_N * (x[prob.i_wr] + x[prob.i_wl]), progress)
    names = built.names
    final = runs[-1]
    g = np.array(built.functions["g"](final.x, [1.0, 0.0])).ravel()
    viol = violations(g, built.lbg, built.ubg, names)
    return {"problem": prob, "built": built, "names": names, "runs": runs, "x": final.x, "build_s": build_s,
            "violated": viol, "success": all(r.converged for r in runs) and not viol,
            "weight_right_N": WEIGHT_SCALE_N * final.x[prob.i_wr], "weight_left_N": WEIGHT_SCALE_N * final.x[prob.i_wl],
            "lift_time_s": final.x[prob.i_t]}


__all__ = ["predict_3d", "Solution"]
