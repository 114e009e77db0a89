"""liftpin against OpenSim Moco on the same 2D lift (``pipelines/moco_comparison_sagittal10_16kg.toml``).

Both solve: the 10-DOF model of the reference subject (Moco on the .osim that liftpin exports), a 16 kg box,
lift time 1.5 s, constant torque bounds (each joint's peak isometric strength, doubled for the paired joints),
the effort objective ∫ Σ (τ/(τᵁ − τᴸ))² dt, 31 time points (liftpin: 31 evaluation nodes, 10 control points;
Moco: 15 Hermite-Simpson intervals), the same start and end postures with zero velocity, the feet fixed (liftpin:
eliminated exactly; Moco: a WeldConstraint), MTP held at 0. Differences that remain are printed at the end.
Moco runs in a subprocess (OpenSim and the casadi wheel cannot share a process).

Run: ``python benchmarks/moco_baseline.py [--intervals N]`` (needs ``pip install -e .[opensim]``); by default Moco
uses (nodes - 1)/2 Hermite-Simpson intervals, the same number of time points as liftpin.
"""

from __future__ import annotations

import platform
import re
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

from liftpin import opensim_tools
from liftpin.export.frames import vec
from liftpin.export.opensim_export import export_2d
from liftpin.model import load_model
from liftpin.problem.lift_problem import LiftProblem2D
from liftpin.solve import predict
from liftpin.subject import GRAVITY_M_S2, load_subject
from liftpin.task import load_task

REPO = Path(__file__).resolve().parents[1]
OUT = REPO / "benchmarks" / "out" / "moco"


def _ipopt_sizes(log: str) -> tuple[int | None, int | None]:
    nvar = re.findall(r"Total number of variables\.*:\s*(\d+)", log)
    neq = re.findall(r"Total number of equality constraints\.*:\s*(\d+)", log)
    nin = re.findall(r"Total number of inequality constraints\.*:\s*(\d+)", log)
    if not nvar:
        return None, None
    return int(nvar[-1]), int(neq[-1]) + (int(nin[-1]) if nin else 0)


def main() -> None:
    if not opensim_tools.available():
        raise SystemExit("needs OpenSim: pip install -e '.[opensim]'")
    task = load_task(REPO / "pipelines" / "moco_comparison_sagittal10_16kg.toml")
    subject = load_subject(task.study.subject)
    print(f"machine: {platform.machine()}, 2 cores assumed; python {platform.python_version()}")
    t0 = time.perf_counter()
    sol = predict(task, subject, progress=False)
    t_liftpin = time.perf_counter() - t0
    if not sol.success:
        raise SystemExit("liftpin did not converge:\n" + sol.summary())
    loaded = load_model("sagittal10", subject)
    prob = LiftProblem2D(task, subject, loaded)
    built, _ = prob.build()
    out = OUT / f"intervals_{_intervals(task.solver.n_nodes)}"
    out.mkdir(parents=True, exist_ok=True)
    paths = export_2d(task, subject, sol.final.x, out)
    model = loaded.model
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    foot_joint = model.getJointId("ankle_dorsiflexion")
    grip = model.frames[model.getFrameId("grip")]
    strength = prob.model2d.strength
    bounds = {d: (-js.factor * js.negative.peak_Nm, js.factor * js.positive.peak_Nm) for d, js in strength.items()}
    weights = {d: 1.0 / (hi - lo) ** 2 for d, (lo, hi) in bounds.items()}
    tr = sol.trajectories
    names = sol.joint_names
    initial = {n: float(tr["q"][0, names.index(n)]) for n in names}
    final = {n: float(tr["q"][-1, names.index(n)]) for n in names}
    if "--weld" in sys.argv:  # the floating model with a WeldConstraint (did not finish in 50 min, see README)
        where = {"model": str(paths["model"]), "foot": "foot",
                 "foot_location": vec(data.oMi[foot_joint].translation).tolist()}
    else:  # the same mechanism rooted at the foot: no kinematic constraint
        where = {"model": str(paths["feet_rooted_model"])}
    intervals = _intervals(task.solver.n_nodes)
    moco = opensim_tools.run(
        "moco_lift", _log=True, **where, forearm="forearm", grip=vec(grip.placement.translation).tolist(),
        box_mass=task.motion.box_weight_N / GRAVITY_M_S2, duration=task.motion.lift_time_s, intervals=intervals,
        bounds=bounds, weights=weights, initial=initial, final=final, fixed={"mtp_extension": 0.0},
        tolerance=task.solver.tol, max_iterations=3000)
    mv, mc = _ipopt_sizes(moco["log"])
    print()
    print(f"{'':<10}{'variables':>10}{'constraints':>13}{'iterations':>12}{'wall s':>9}{'objective':>12}  status")
    print(f"{'liftpin':<10}{built.nx:>10}{built.ng:>13}{sol.iterations:>12}{t_liftpin:>9.2f}{sol.objective:>12.5f}  "
          f"{sol.final.status} (build {sol.build_s:.2f} s + initial guess + solve {sol.solve_s:.2f} s)")
    print(f"Moco mesh: {_intervals(task.solver.n_nodes)} Hermite-Simpson intervals")
    print(f"{'Moco':<10}{mv or '?':>10}{mc or '?':>13}{moco['iterations']:>12}{moco['solve_s']:>9.2f}"
          f"{moco['objective']:>12.5f}  {moco['status']}")
    print(f"time ratio Moco / liftpin: {moco['solve_s'] / t_liftpin:.1f}x; objective difference "
          f"{(moco['objective'] - sol.objective) / sol.objective * 100:+.2f} % (Moco relative to liftpin)")
    figure = out / "moco_vs_liftpin.png"
    _plot(sol, moco, figure)
    print(f"figure: {figure}")
    print("Remaining differences: liftpin finds the end postures from the box locations, Moco is given them; "
          "liftpin bounds the spline control points by the joint ranges (the trajectory stays inside), Moco the "
          "states at its grid points; liftpin's motion is a cubic B-spline with 10 control points, Moco's a "
          "Hermite-Simpson collocation; liftpin's effort is a trapezoidal sum over its nodes, Moco's a quadrature "
          "over its grid. Constraints that Moco does not have are switched off in the pipeline's [constraints].")


def _intervals(n_nodes: int) -> int:
    if "--intervals" in sys.argv:
        return int(sys.argv[sys.argv.index("--intervals") + 1])
    return (n_nodes - 1) // 2


def _plot(sol, moco: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tr = sol.trajectories
    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5), sharex=True)
    joints = ["spine_flexion", "shoulder_flexion", "elbow_flexion", "hip_flexion", "knee_flexion",
              "ankle_dorsiflexion"]
    for ax, joint in zip(axes.ravel(), joints, strict=True):
        ax.plot(tr["time"], np.degrees(tr["q"][:, sol.joint_names.index(joint)]), label="liftpin")
        ax.plot(moco["time"], np.degrees(moco["coordinates"][joint]), "--", label="Moco")
        ax.set_title(joint)
        ax.grid(alpha=0.3)
    axes[0, 0].legend()
    fig.supxlabel("time [s]")
    fig.supylabel("angle [deg]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
