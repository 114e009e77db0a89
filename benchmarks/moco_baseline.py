"""liftpin against OpenSim Moco on the same 2D lift (``pipelines/moco_comparison_sagittal10_16kg.toml``).

Both solve: the 10-DOF model of the reference subject (Moco on the .osim that liftpin exports), a 16 kg box,
lift time 1.5 s, constant torque bounds (each joint's peak isometric strength, doubled for the paired joints),
the effort objective ∫ Σ (τ/(τᵁ − τᴸ))² dt, the same start and end postures with zero velocity (those liftpin
chooses on its base grid when only the box locations are imposed, then fixed for every run), the feet fixed
(liftpin: eliminated exactly; Moco: the exported model rooted at the foot, ``<name>_feet_rooted.osim``, so no
kinematic constraint), MTP held at 0, node-only constraints (``[solver] refine = false``, as Moco bounds its
controls at its grid points).

Each tool is run at several resolutions: liftpin with 10, 20 and 40 spline control points (31, 61, 121 nodes),
Moco with Hermite-Simpson meshes (default 15 intervals = 31 points, the same number of time points as liftpin's
base grid; more with ``--intervals 15 30 60``). Each solution is then re-evaluated on a common metric: the
torques its motion needs (liftpin's inverse dynamics on a 1 ms grid; Moco's states interpolated by cubic Hermite
splines, as its transcription assumes) integrated into the same effort. The script prints sizes, iterations,
wall time, each tool's own objective and the re-evaluated effort, then, for every Moco run, the fastest liftpin
run whose re-evaluated effort is at least as good, and the time ratio. liftpin's wall time (build, initial guess,
solve, dense re-evaluation) is the median of three runs; Moco's is its ``solve()`` once. Moco runs in a
subprocess (OpenSim and the casadi wheel cannot share a process).

Run: ``python benchmarks/moco_baseline.py [--intervals N ...] [--weld]`` (needs ``pip install -e .[opensim]``);
``--weld`` uses the floating model with a WeldConstraint on the foot instead (did not finish in 50 min).
"""

from __future__ import annotations

import dataclasses
import platform
import re
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
from scipy.interpolate import CubicHermiteSpline, CubicSpline

from liftpin import opensim_tools
from liftpin.export.frames import vec
from liftpin.export.opensim_export import export
from liftpin.model import load_model
from liftpin.problem.lift_problem import LiftProblem
from liftpin.problem.splines import basis
from liftpin.solve import predict
from liftpin.subject import GRAVITY_M_S2, load_subject
from liftpin.task import load_task
from readme_blocks import machine, write_block

REPO = Path(__file__).resolve().parents[1]
OUT = REPO / "benchmarks" / "out" / "moco"
GRIDS = ((10, 31), (20, 61), (40, 121))  # liftpin (control points, nodes)
COMMON_GRID_S = 0.001  # [s] time step of the common re-evaluation
REPEATS = 3  # liftpin runs per grid (median wall time; Moco, at tens of seconds per run, is timed once)


def _ipopt_sizes(log: str) -> tuple[int | None, int | None]:
    nvar = re.findall(r"Total number of variables\.*:\s*(\d+)", log)
    neq = re.findall(r"Total number of equality constraints\.*:\s*(\d+)", log)
    nin = re.findall(r"Total number of inequality constraints\.*:\s*(\d+)", log)
    if not nvar:
        return None, None
    return int(nvar[-1]), int(neq[-1]) + (int(nin[-1]) if nin else 0)


def inverse_dynamics(prob: LiftProblem, duration: float, q: np.ndarray, v: np.ndarray,
                     a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """liftpin's torques [time x independent joint] (N·m) and effort Σ (τ/(τᵁ − τᴸ))² [time] of a motion of the
    independent joints (arrays [time x joint], rad, rad/s, rad/s²), box included."""
    m = len(q)
    weight = prob.task.motion.box_weight_N
    z = np.hstack([q, v * duration, a * duration**2, np.full((m, 1), weight), np.full((m, 1), duration),
                   np.ones((m, 1)), np.tile(prob.flavour.params.values, (m, 1))])  # the subject's numbers last
    fn = prob.report_function()
    out = fn.map(m)(z.T)
    tau = np.array(out[fn.name_out().index("tau")]).T
    rows = [prob.flavour.v_index[c] for c in prob.flavour.independent]
    return tau[:, rows], np.array(out[fn.name_out().index("effort")]).ravel()


def effort_of_motion(prob: LiftProblem, duration: float, t: np.ndarray, q: np.ndarray, v: np.ndarray,
                     a: np.ndarray) -> float:
    """∫ Σ (τ/(τᵁ − τᴸ))² dt of a motion (see :func:`inverse_dynamics`), trapezoid over ``t``."""
    effort = inverse_dynamics(prob, duration, q, v, a)[1]
    return float(np.sum(0.5 * (effort[1:] + effort[:-1]) * np.diff(t)))


def _common_times(duration: float) -> np.ndarray:
    return np.linspace(0.0, duration, int(round(duration / COMMON_GRID_S)) + 1)


def _spline_motion(sol, n_ctrl: int, n: int, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, dq/dt, d²q/dt² [time x joint] of a liftpin solution's B-splines at times ``t`` [s]."""
    duration = sol.lift_time_s
    ctrl = sol.x[: n_ctrl * n].reshape(n, n_ctrl).T
    b = basis(n_ctrl, t / duration)
    return b.values @ ctrl, b.d1 @ ctrl / duration, b.d2 @ ctrl / duration**2


def _hermite_motion(tm: np.ndarray, qm: np.ndarray, um: np.ndarray, am: np.ndarray,
                    t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A motion known at the points ``tm`` (values, speeds, accelerations [point x joint]) at times ``t``: cubic
    Hermite splines of the values with their speeds and of the speeds with their accelerations."""
    cols = range(qm.shape[1])
    q = np.column_stack([CubicHermiteSpline(tm, qm[:, j], um[:, j])(t) for j in cols])
    speeds = [CubicHermiteSpline(tm, um[:, j], am[:, j]) for j in cols]
    return q, np.column_stack([f(t) for f in speeds]), np.column_stack([f.derivative()(t) for f in speeds])


def liftpin_run(task, subject, prob: LiftProblem, n_ctrl: int, n_nodes: int) -> dict:
    grid = dataclasses.replace(task, solver=dataclasses.replace(task.solver, n_control_points=n_ctrl,
                                                                n_nodes=n_nodes))
    walls = []
    for _ in range(REPEATS):  # wall time: the median of REPEATS identical runs
        t0 = time.perf_counter()
        sol = predict(grid, subject, progress=False)
        walls.append(time.perf_counter() - t0)
    wall = float(np.median(walls))
    if not sol.success:
        raise SystemExit(f"liftpin ({n_ctrl} control points) did not converge:\n" + sol.summary())
    duration = sol.lift_time_s
    t = _common_times(duration)
    q, v, a = _spline_motion(sol, n_ctrl, prob.flavour.n, t)
    built, _ = LiftProblem(grid, subject, prob.loaded).build()
    return {"tool": "liftpin", "mesh": f"{n_ctrl} ctrl pts / {n_nodes} nodes", "nx": built.nx, "ng": built.ng,
            "iterations": sol.iterations, "wall_s": wall, "objective": sol.objective, "status": sol.final.status,
            "common": effort_of_motion(prob, duration, t, q, v, a), "time": sol.trajectories["time"],
            "q": {n: sol.trajectories["q"][:, j] for j, n in enumerate(sol.joint_names)}, "solution": sol}


def moco_run(task, prob: LiftProblem, paths: dict, sol, intervals: int, weld: bool) -> dict:
    model = prob.loaded.model
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    grip = model.frames[model.getFrameId("grip")]
    strength = prob.flavour.strength
    bounds = {d: (-js.factor * js.negative.peak_Nm, js.factor * js.positive.peak_Nm) for d, js in strength.items()}
    weights = {d: 1.0 / (hi - lo) ** 2 for d, (lo, hi) in bounds.items()}
    tr, names = sol.trajectories, sol.joint_names
    initial = {n: float(tr["q"][0, names.index(n)]) for n in names}
    final = {n: float(tr["q"][-1, names.index(n)]) for n in names}
    if weld:  # the floating model with a WeldConstraint
        where = {"model": str(paths["model"]), "foot": "foot",
                 "foot_location": vec(data.oMi[model.getJointId("ankle_dorsiflexion")].translation).tolist()}
    else:  # the same mechanism rooted at the foot: no kinematic constraint
        where = {"model": str(paths["feet_rooted_model"])}
    moco = opensim_tools.run(
        "moco_lift", _log=True, _script=str(Path(__file__).with_name("moco_child.py")),
        **where, forearm="forearm", grip=vec(grip.placement.translation).tolist(),
        box_mass=task.motion.box_weight_N / GRAVITY_M_S2, duration=task.motion.lift_time_s, intervals=intervals,
        bounds=bounds, weights=weights, initial=initial, final=final, fixed={"mtp_extension": 0.0},
        tolerance=task.solver.tol, max_iterations=3000)
    nx, ng = _ipopt_sizes(moco["log"])
    t_m = np.array(moco["time"])
    duration = float(t_m[-1])
    cols = prob.flavour.independent
    qm, um, am = (np.column_stack([moco[key][c] for c in cols]) for key in ("coordinates", "speeds",
                                                                           "accelerations"))
    # model check: liftpin's inverse dynamics of Moco's states and (forward-dynamics) accelerations at Moco's
    # grid points against Moco's controls
    tau, effort_pts = inverse_dynamics(prob, duration, qm, um, am)
    controls = np.column_stack([moco["controls"][c] for c in cols])
    # common metric: Moco's states as cubic Hermite splines (values with speeds, speeds with accelerations)
    t = _common_times(duration)
    q, v, a = _hermite_motion(t_m, qm, um, am, t)
    # how far Moco's speeds are from the time derivative of its values (a cubic spline through the values)
    dq = np.column_stack([CubicSpline(t_m, qm[:, j]).derivative()(t_m) for j in range(len(cols))])
    return {"tool": "Moco", "mesh": f"{intervals} HS intervals", "nx": nx, "ng": ng,
            "iterations": moco["iterations"], "wall_s": moco["solve_s"], "objective": moco["objective"],
            "status": moco["status"], "common": effort_of_motion(prob, duration, t, q, v, a), "time": t_m,
            "q": {c: np.array(vals) for c, vals in moco["coordinates"].items()},
            "control_vs_id_Nm": float(np.abs(tau - controls).max()),
            "effort_at_points": float(np.sum(0.5 * (effort_pts[1:] + effort_pts[:-1]) * np.diff(t_m))),
            "speed_vs_dq_rad_s": float(np.abs(dq - um).max()), "raw": moco}


def _rebuilt_effort(prob: LiftProblem, sol, n_points: int) -> float:
    """The common effort of a liftpin solution known only at ``n_points`` times (values, speeds, accelerations),
    rebuilt with the cubic Hermite splines used for Moco's solutions: checks the reconstruction itself."""
    duration = sol.lift_time_s
    tm = np.linspace(0.0, duration, n_points)
    qm, um, am = _spline_motion(sol, prob.layout.n_ctrl, prob.flavour.n, tm)
    t = _common_times(duration)
    return effort_of_motion(prob, duration, t, *_hermite_motion(tm, qm, um, am, t))


def main() -> None:
    if not opensim_tools.available():
        raise SystemExit("needs OpenSim: pip install -e '.[opensim]'")
    intervals = [15]
    if "--intervals" in sys.argv:
        k = sys.argv.index("--intervals") + 1
        intervals = []
        while k < len(sys.argv) and sys.argv[k].isdigit():
            intervals.append(int(sys.argv[k]))
            k += 1
    task = load_task(REPO / "pipelines" / "moco_comparison_sagittal10_16kg.toml")
    subject = load_subject(task.study.subject)
    print(f"machine: {platform.machine()}, {platform.processor() or 'cpu'}, python {platform.python_version()}; "
          "each solver single-threaded, run one after the other")
    # the start and end postures: liftpin's own choice on the base grid (only the box location is imposed), then
    # fixed for every run of both tools, so that all solve the same problem
    first = predict(task, subject, progress=False)
    if not first.success:
        raise SystemExit("liftpin did not converge:\n" + first.summary())
    cols = list(first.joint_names)
    # model, inverse dynamics, effort; the subject's numbers baked in (Moco gets the strength bounds as numbers)
    prob = LiftProblem(task, subject, load_model("sagittal10", subject), shared=False)
    independent = prob.flavour.independent
    # clipped to the joint ranges: IPOPT relaxes its bounds by 1e-8 (bound_relax_factor), so an angle at its range
    # bound may lie outside it by that much, which a fixed posture may not
    joints = prob.joint_specs
    ends = {f"{label}_posture_rad": {c: float(np.clip(first.trajectories["q"][k, cols.index(c)], joints[c].lower,
                                                      joints[c].upper)) for c in independent}
            for label, k in (("start", 0), ("end", -1))}
    task = dataclasses.replace(task, motion=dataclasses.replace(task.motion, **ends))
    runs = [liftpin_run(task, subject, prob, n_ctrl, n_nodes) for n_ctrl, n_nodes in GRIDS]
    base = runs[0]["solution"]
    print(f"reconstruction check: liftpin's base motion sampled at 31 points and rebuilt like Moco's gives a common "
          f"effort of {_rebuilt_effort(prob, base, 31):.5f} (exact {runs[0]['common']:.5f})")
    OUT.mkdir(parents=True, exist_ok=True)
    paths = export(base, task, subject, OUT / "export")
    for n in intervals:
        runs.append(moco_run(task, prob, paths, base, n, "--weld" in sys.argv))
    print()
    print(f"{'tool':<8}{'mesh':<26}{'variables':>10}{'constraints':>12}{'iterations':>11}{'wall s':>9}"
          f"{'objective':>11}{'common':>9}  status")
    for r in runs:
        print(f"{r['tool']:<8}{r['mesh']:<26}{r['nx'] or '?':>10}{r['ng'] or '?':>12}{r['iterations']:>11}"
              f"{r['wall_s']:>9.2f}{r['objective']:>11.5f}{r['common']:>9.5f}  {r['status']}")
    print("(objective: each tool's own; common: the effort the motion needs, by liftpin's inverse dynamics on a "
          f"{COMMON_GRID_S * 1000:g} ms grid)")
    for r in (r for r in runs if r["tool"] == "Moco"):
        print(f"Moco {r['mesh']}: liftpin ID of Moco's states and accelerations at its grid points reproduces its "
              f"controls within {r['control_vs_id_Nm']:.3g} N·m (effort at its points {r['effort_at_points']:.5f}); "
              f"its speeds differ from the derivative of a spline through its values by up to "
              f"{r['speed_vs_dq_rad_s']:.3g} rad/s")
    import json

    (OUT / "runs.json").write_text(json.dumps(
        [{k: v for k, v in r.items() if k not in ("solution", "q", "time")} for r in runs], default=float))
    print()
    for r, same, best in ratios(runs):
        print(f"Moco {r['mesh']}: {r['wall_s'] / same['wall_s']:.1f}x the time of liftpin {same['mesh']} "
              f"(common effort {r['common']:.5f} vs {same['common']:.5f})")
        if best is not None:
            print(f"  fastest liftpin run at an equal or better common effort: {best['mesh']}, "
                  f"{r['wall_s'] / best['wall_s']:.1f}x faster")
        else:
            print("  no liftpin run reaches its common effort")
    if "--no-readme" not in sys.argv:
        write_block("moco", readme_table(runs))
    figure = REPO / "benchmarks" / "results" / "moco_vs_liftpin.png"  # the README shows it
    _plot(runs, figure)
    print(f"figure: {figure}")
    print("Remaining differences: liftpin bounds the spline control points by the joint ranges (the trajectory "
          "stays inside), Moco the states at its grid points; liftpin's motion is a cubic B-spline, Moco's a "
          "Hermite-Simpson collocation; each tool's own objective is a quadrature on its own grid (liftpin: "
          "trapezoid over its nodes). The liftpin constraints Moco's problem lacks are switched off in the "
          "pipeline's [constraints].")


def ratios(runs: list[dict]) -> list[tuple[dict, dict, dict | None]]:
    """For each Moco run: itself, liftpin's base run (the same mesh density for 15 intervals) and the fastest
    liftpin run at an equal or better common effort (None when no liftpin run reaches it)."""
    lift = [r for r in runs if r["tool"] == "liftpin"]
    out = []
    for r in (r for r in runs if r["tool"] == "Moco"):
        better = [x for x in lift if x["common"] <= r["common"]]
        out.append((r, lift[0], min(better, key=lambda x: x["wall_s"]) if better else None))
    return out


def readme_table(runs: list[dict]) -> str:
    """The README's Moco block: every run on the common metric, then the time ratios."""
    lines = [f"Measured by `python benchmarks/moco_baseline.py` (`make bench`) on {machine()} ({platform.machine()}, "
             f"Python {platform.python_version()}), one solver at a time, single-threaded (liftpin: median of 3 "
             "runs, wall time including build and initial guess; Moco: its `solve()`):", "",
             "| tool | mesh | variables / constraints | iterations | wall time | own objective | common effort |",
             "|---|---|---|---|---|---|---|"]
    for r in runs:
        lines.append(f"| {r['tool']} | {r['mesh']} | {r['nx'] or '?'} / {r['ng'] or '?'} | {r['iterations']} | "
                     f"{r['wall_s']:.2f} s | {r['objective']:.4f} | {r['common']:.4f} |")
    lines.append("")
    for r, same, best in ratios(runs):
        lines.append(f"- Moco {r['mesh']}: **{r['wall_s'] / same['wall_s']:.1f}x** the time of liftpin "
                     f"{same['mesh']} (the same mesh density for 15 intervals); "
                     + (f"the fastest liftpin run at an equal or better common effort ({best['mesh']}) is "
                        f"{r['wall_s'] / best['wall_s']:.1f}x faster." if best else
                        "no liftpin run reaches its common effort."))
    return "\n".join(lines)


def _plot(runs: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5), sharex=True)
    joints = ["spine_flexion", "shoulder_flexion", "elbow_flexion", "hip_flexion", "knee_flexion",
              "ankle_dorsiflexion"]
    for ax, joint in zip(axes.ravel(), joints, strict=True):
        for r in runs:
            style = "-" if r["tool"] == "liftpin" else "--"
            ax.plot(r["time"], np.degrees(r["q"][joint]), style, label=f"{r['tool']} {r['mesh']}")
        ax.set_title(joint)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    fig.supxlabel("time [s]")
    fig.supylabel("angle [deg]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
