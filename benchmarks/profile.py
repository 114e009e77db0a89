"""Speed of the verified reference predictions against issue 37's targets, and where the time goes.

For each pipeline (default: the 2D reference, the 1998 case and the 3D reference) one prediction, checked between
the nodes as ``liftpin predict`` does, with the cache warm (a build before the timed run leaves the node
derivatives' instruction tapes and the native kernels on disk, see ``liftpin.kernels``). Printed per IPOPT run:
iterations, problem size (variables, rows given to IPOPT, nodes), wall time in each NLP function (objective,
constraints, gradient, Jacobian, Lagrangian Hessian, progress callback) and the rest, which is IPOPT itself (its
linear algebra: the KKT factorisations of ``liftpin/kernels/kkt.c``); then the Python time outside the runs
(build, initial guess, between-node checks). Then a summary against the targets (2D ≤ 1.5 s, 1998 ≤ 0.5 s,
3D ≤ 20 s, each build + solve), the trust line (W and T against the predictions before issue 37, kept in
``benchmarks/results/reference_issue37.json``, and the new solution's objective under that run's normalisation
of Eq. 9: a different local optimum passes when its objective is no worse) and the Moco ratio of
``benchmarks/moco_baseline.py`` (read from its last ``runs.json``; run that script first, ``make bench`` does).

Run: ``python benchmarks/profile.py [PIPELINE ...] [--readme]``; ``--readme`` rewrites the block
``speed`` of README.md and of docs/performance.md with the summary.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import platform
import time
from pathlib import Path

import numpy as np

from liftpin.model import load_model
from liftpin.problem.lift_problem import LiftProblem
from liftpin.solve import predict
from liftpin.subject import load_subject
from liftpin.task import load_task
from machine import CpuShare, rnea_us
from readme_blocks import machine, tree_commit, write_block

REPO = Path(__file__).resolve().parents[1]
DEFAULT = ["pipelines/subject8_2d.toml", "pipelines/ayoub1998_sagittal5_16kg.toml", "pipelines/subject8_3d.toml"]
TARGETS_S = {"subject8_2d": 1.5, "ayoub1998_sagittal5_16kg": 0.5, "subject8_3d": 20.0}  # issue 37
MOCO_GOAL = 50.0  # issue 37: liftpin >= 50x faster than Moco at the same mesh density
REFERENCE = REPO / "benchmarks" / "results" / "reference_issue37.json"  # the predictions before issue 37
DOCS_PAGE = REPO / "docs" / "performance.md"  # its speed block, beside the record of the levers tried
TRUST_PERCENT = 2.0  # issue 37: W and T within 2 % of the reference, or an objective no worse
MOCO_RUNS = REPO / "benchmarks" / "out" / "moco" / "runs.json"
FUNCTIONS = ("nlp_f", "nlp_g", "nlp_grad_f", "nlp_jac_g", "nlp_hess_l", "callback_fun")


def profile(path: Path) -> dict:
    task = load_task(path)
    task = dataclasses.replace(task, solver=dataclasses.replace(task.solver, progress=False))
    subject = load_subject(task.study.subject)
    # warm the tape cache (liftpin.kernels): the timed run below finds the node derivatives' tapes on disk
    prob = LiftProblem(task, subject, load_model(task.study.model, subject))
    built, _ = prob.build()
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
    trust = against_reference(task.study.name, built, sol.runs[-1].x, sol.weight_N, sol.lift_time_s,
                              task.objective.w_end_discomfort)
    if trust:
        print(f"  against the prediction before issue 37: {trust['words']}")
    return {"trust": trust, "name": task.study.name, "model": task.study.model, "total_s": total, "runs": len(sol.runs),
            "iterations": sum(r.iterations for r in sol.runs), "ipopt_s": runs_s - functions_s,
            "functions_s": functions_s, "hessian_s": hess, "outside_s": outside, "weight_N": sol.weight_N,
            "lift_time_s": sol.lift_time_s, "trusted": sol.success,
            "nodes": sol.sizes.get("nodes"), "constraints": sol.sizes.get("constraints")}


def against_reference(name: str, built, x: np.ndarray, weight_N: float, lift_time_s: float,  # noqa: N803
                      w_end_discomfort: float) -> dict | None:
    """The new prediction against the one before issue 37 (``REFERENCE``; None for another pipeline): W and T
    [%], and both solutions' objectives evaluated by today's NLP (lower is better) under the reference's
    objective weights: its normalisation of Eq. 9 for ``max_weight``; for ``min_effort`` the effort plus
    ``w_end_discomfort`` times the end discomfort, which need no normalisation. ``ok``: W and T within
    ``TRUST_PERCENT``, or an objective no worse (to 1e-6 relative)."""
    if not REFERENCE.is_file():
        return None
    ref = json.loads(REFERENCE.read_text()).get(name)
    if ref is None:
        return None
    n = ref["normalization"]
    p = ([n["c_effort"], n["c_weight"], n.get("c_discomfort", 0.0)] if ref["objective_kind"] == "max_weight"
         else [1.0, 0.0, w_end_discomfort])
    old = built.f(np.asarray(ref["decision_vector"]), p)
    new = built.f(x, p)
    d_w = 100 * (weight_N / ref["weight_N"] - 1)
    d_t = 100 * (lift_time_s / ref["lift_time_s"] - 1)
    near = abs(d_w) <= TRUST_PERCENT and abs(d_t) <= TRUST_PERCENT
    return {"ok": bool(near or new <= old + 1e-6 * abs(old)), "dW": d_w, "dT": d_t, "objective_ref": old,
            "objective_new": new, "words": _trust_words(d_w, d_t, old, new)}


def _trust_words(d_w: float, d_t: float, old: float, new: float) -> str:
    return (f"W {d_w:+.1f} %, T {d_t:+.1f} %; objective under its objective weights {new:.6f} against {old:.6f} "
            f"({'no worse' if new <= old + 1e-6 * abs(old) else 'worse'})")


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
             f"tape cache warm. Machine speed during the runs: {speed}.", "",
             "| case | target | build + solve | vs target | IPOPT runs | iterations | nodes / constraints (last run) "
             "| IPOPT's own work | NLP functions (Hessian) | outside the runs | W [N] | T [s] "
             "| against before issue 37 |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        target = TARGETS_S.get(r["name"])
        verdict = "" if target is None else ("met" if r["total_s"] <= target else f"{r['total_s'] / target:.0f}x over")
        lines.append(
            f"| `{r['name']}` | {'' if target is None else f'≤ {target:g} s'} | {r['total_s']:.1f} s | {verdict} | "
            f"{r['runs']} | {r['iterations']} | {r['nodes']} / {r['constraints']} | {r['ipopt_s']:.1f} s | "
            f"{r['functions_s']:.1f} s ({r['hessian_s']:.1f} s) | {r['outside_s']:.1f} s | {r['weight_N']:.1f} | "
            f"{r['lift_time_s']:.3f} | {_trust_cell(r['trust'])} |")
    lines += ["", "Against before issue 37: W and T of the prediction before the speed work "
              "(`benchmarks/results/reference_issue37.json`), and both objectives under that prediction's "
              "normalisation of Eq. 9 (lower is better; issue 37 asks W and T within 2 % or an objective no worse).",
              "", moco_ratio()]
    return "\n".join(lines)


def _trust_cell(trust: dict | None) -> str:
    if trust is None:
        return ""
    cell = (f"W {trust['dW']:+.1f} %, T {trust['dT']:+.1f} %; objective {trust['objective_new']:.4f} vs "
            f"{trust['objective_ref']:.4f}")
    return cell + (" (ok)" if trust["ok"] else " (**not met**)")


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
        write_block("speed", table, DOCS_PAGE)


if __name__ == "__main__":
    main()
