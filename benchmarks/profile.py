"""Speed of the verified reference predictions against issue 13's targets, and where the time goes.

For each pipeline (default: the 2D reference, the 1998 case and the 3D reference) one prediction, checked between
the nodes as ``liftpin predict`` does, with the compile cache warm (a build before the timed run compiles what
the pipeline asks to compile; the 3D node derivatives run interpreted, since gcc runs out of memory compiling
them here). Printed per IPOPT run: iterations, problem size, wall time in each NLP function (CasADi's own
measurement: objective, constraints, gradient, Jacobian, Lagrangian Hessian, progress callback) and the rest,
which is IPOPT itself (mostly the linear solves of its KKT system); then the Python time outside the runs (build,
initial guess, between-node checks). Then a summary against the targets (2D ≤ 2 s, 1998 ≤ 0.5 s, 3D ≤ 10 s, each
build + solve) and the Moco ratio of ``benchmarks/moco_baseline.py`` (read from its last ``runs.json``; run that
script first, ``make bench`` does).

Run: ``python benchmarks/profile.py [PIPELINE ...] [--readme]``; ``--readme`` rewrites the README block
``speed`` with the summary.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import platform
import time
from pathlib import Path

from liftpin.model import load_model
from liftpin.problem.lift_problem import LiftProblem
from liftpin.solve import predict
from liftpin.subject import load_subject
from liftpin.task import load_task
from machine import CpuShare, rnea_us
from readme_blocks import machine, tree_commit, write_block

REPO = Path(__file__).resolve().parents[1]
DEFAULT = ["pipelines/subject8_2d.toml", "pipelines/ayoub1998_sagittal5_16kg.toml", "pipelines/subject8_3d.toml"]
TARGETS_S = {"subject8_2d": 2.0, "ayoub1998_sagittal5_16kg": 0.5, "subject8_3d": 10.0}  # issue 13
MOCO_GOAL = 50.0  # issue 13: liftpin >= 50x faster than Moco at the same mesh density
MOCO_RUNS = REPO / "benchmarks" / "out" / "moco" / "runs.json"
FUNCTIONS = ("nlp_f", "nlp_g", "nlp_grad_f", "nlp_jac_g", "nlp_hess_l", "callback_fun")


def profile(path: Path) -> dict:
    task = load_task(path)
    task = dataclasses.replace(task, solver=dataclasses.replace(task.solver, progress=False))
    subject = load_subject(task.study.subject)
    # warm the tape cache (liftpin.kernels): the timed run below finds the node derivatives' tapes on disk
    LiftProblem(task, subject, load_model(task.study.model, subject)).build()
    t0 = time.perf_counter()
    sol = predict(task, subject, progress=False)
    total = time.perf_counter() - t0
    print(f"\n{task.study.name} ({task.study.model}): W = {sol.weight_N:.2f} N, T = {sol.lift_time_s:.3f} s, "
          f"{'trusted' if sol.success else 'NOT trusted'}; total {total:.2f} s")
    width = max(len(r.label) for r in sol.runs)
    head = (f"  {'run':<{width}} {'vars':>5} {'cons':>6} {'nodes':>5} {'iter':>5} {'solve s':>8} "
            + "".join(f"{name.removeprefix('nlp_').replace('callback_fun', 'progress'):>9}" for name in FUNCTIONS)
            + f"{'ipopt':>9}{'ms/it':>8}")
    print(head)
    runs_s = functions_s = 0.0
    for r in sol.runs:
        spent = sum(r.timings.get(name, 0.0) for name in FUNCTIONS)
        runs_s += r.solve_s
        functions_s += spent
        print(f"  {r.label:<{width}} {r.size.get('variables', 0):>5} {r.size.get('constraints', 0):>6} "
              f"{r.size.get('nodes', 0):>5} {r.iterations:>5} {r.solve_s:>8.2f} "
              + "".join(f"{r.timings.get(name, 0.0):>9.2f}" for name in FUNCTIONS)
              + f"{r.solve_s - spent:>9.2f}{1e3 * r.solve_s / max(r.iterations, 1):>8.1f}")
    outside = total - runs_s
    print(f"  outside the IPOPT runs (build {sol.build_s:.2f} s, initial guess, between-node checks, sampling): "
          f"{outside:.2f} s")
    by_block = sol.check_grid.get("constraint_only_nodes_by_block", {})
    if by_block:
        print("  constraint-only nodes by block: " + ", ".join(f"{b} {n}" for b, n in sorted(by_block.items())))
    hess = sum(r.timings.get("nlp_hess_l", 0.0) for r in sol.runs)
    return {"name": task.study.name, "model": task.study.model, "total_s": total, "runs": len(sol.runs),
            "iterations": sum(r.iterations for r in sol.runs), "ipopt_s": runs_s - functions_s,
            "functions_s": functions_s, "hessian_s": hess, "outside_s": outside, "weight_N": sol.weight_N,
            "lift_time_s": sol.lift_time_s, "trusted": sol.success,
            "nodes": sol.sizes.get("nodes"), "constraints": sol.sizes.get("constraints")}


def moco_ratio() -> str:
    """The ratio of Moco's wall time to liftpin's at the same mesh density, from ``moco_baseline.py``'s last
    ``runs.json`` (a line saying so when absent)."""
    if not MOCO_RUNS.is_file():
        return f"Moco ratio: not measured (no {MOCO_RUNS.relative_to(REPO)}: run benchmarks/moco_baseline.py)"
    runs = json.loads(MOCO_RUNS.read_text())
    lift = [r for r in runs if r["tool"] == "liftpin"]
    moco = [r for r in runs if r["tool"] == "Moco"]
    if not lift or not moco:
        return "Moco ratio: the last moco_baseline.py run has no liftpin or no Moco result"
    same, m = lift[0], moco[0]
    ratio = m["wall_s"] / same["wall_s"]
    stamp = time.strftime("%Y-%m-%d", time.gmtime(MOCO_RUNS.stat().st_mtime))
    return (f"Moco ratio at the same mesh density (liftpin {same['mesh']}, {same['wall_s']:.2f} s; Moco "
            f"{m['mesh']}, {m['wall_s']:.1f} s): **{ratio:.1f}x** (goal >= {MOCO_GOAL:g}x: "
            f"{'met' if ratio >= MOCO_GOAL else 'not met'}); common effort {same['common']:.4f} against "
            f"{m['common']:.4f} (`benchmarks/moco_baseline.py`, {stamp})")


def summary(rows: list[dict], commit: str, speed: str) -> str:
    """The README's speed block; ``speed``: the machine's speed during the runs, in words."""
    lines = [f"Measured by `python benchmarks/profile.py` (`make bench`) at commit {commit} on {machine()} "
             f"({platform.machine()}, Python {platform.python_version()}), one process, "
             f"compile cache warm. Machine speed during the runs: {speed}.", "",
             "| case | target | build + solve | vs target | IPOPT runs | iterations | nodes / constraints (last run) "
             "| IPOPT's own work | NLP functions (Hessian) | outside the runs | W [N] | T [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        target = TARGETS_S.get(r["name"])
        verdict = "" if target is None else ("met" if r["total_s"] <= target else f"{r['total_s'] / target:.0f}x over")
        lines.append(
            f"| `{r['name']}` | {'' if target is None else f'≤ {target:g} s'} | {r['total_s']:.1f} s | {verdict} | "
            f"{r['runs']} | {r['iterations']} | {r['nodes']} / {r['constraints']} | {r['ipopt_s']:.1f} s | "
            f"{r['functions_s']:.1f} s ({r['hessian_s']:.1f} s) | {r['outside_s']:.1f} s | {r['weight_N']:.1f} | "
            f"{r['lift_time_s']:.3f} |")
    lines += ["", moco_ratio()]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pipelines", nargs="*", default=DEFAULT)
    parser.add_argument("--readme", action="store_true", help="rewrite the README block 'speed'")
    args = parser.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, python {platform.python_version()}; columns: "
          "wall seconds per NLP function, 'ipopt' = the rest of the run (IPOPT's own work)")
    commit = tree_commit()  # of the tree measured (taken before the runs)
    rnea = rnea_us()
    share = CpuShare().start()
    rows = [profile(REPO / arg) for arg in args.pipelines]
    speed = (f"Pinocchio's compiled `rnea` on `full40` {rnea:.2f} µs a call (no liftpin code in it: it compares "
             f"machines and days), {share.stop().words()}")
    table = summary(rows, commit, speed)
    print("\n" + table)
    if args.readme:
        write_block("speed", table)


if __name__ == "__main__":
    main()
