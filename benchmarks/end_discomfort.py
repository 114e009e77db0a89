"""The table-end references with the end posture's joint-limit discomfort in the objective
(``objective.w_end_discomfort``; issue 11, Done-when "end upright").

The reference pipelines ``subject8_2d`` and ``subject8_3d`` (box set down on a 1 m table) with Eq. 9 of Zaman et
al. 2021 alone (``w_end_discomfort = 0``) end with joints on a range limit at t = T, the objective's choice by
liftpin's static test; the pipelines themselves add the term with w = 0.15 (Eq. 9's own w1). This script solves each
pipeline with Eq. 9 alone, then the same task with ``w · D(q(T))`` added to Eq. 9 for each weight ``w`` (Eq. 9's
normalised units): ``D`` is the sum over the joints of the joint-limit penalty terms of the discomfort function of
Yang et al. (2004) (:mod:`liftpin.problem.discomfort`), 1 per joint at a limit. It is a term of the objective, not a
constraint: nothing holds the end off the limits. The weight has no published value for lifting, so several are
shown, by default a decade either side of Eq. 9's own effort weight (w1 = 0.15): a weight is a user's setting, not
a calibration.

In 2D, Eq. 9 and the middle weight are also solved from six initial guesses (``solver.initial_weights_N`` ×
``solver.initial_lift_times_s``, the stand_up study's, one Eq. 9 normalisation for all, the lowest clean objective
kept), with the range of the six starts' weights: how much the end family depends on the start.

Each row: the weight, its change against Eq. 9 alone and against the experiment (233.73 N), the lift time, the
lift's effort integral (``∫ Σ(τ/(τᵁ−τᴸ))² dt`` [s]), ``D`` at t = T and the joints that carry it, the end angles of
the sagittal joints, the joints at a range bound at t = T (within 0.5°, with liftpin's static test), whether the
result is trusted, and the time. No parameter is fitted to the experiment.

Run: ``python benchmarks/end_discomfort.py [--3d] [--weights 0.015 0.15 1.5] [--no-readme]`` (2D about 30 s a
solve here, the six-start rows about 2.5 min each; ``--3d`` adds the 3D pipeline and its first three weights,
10-20 min a solve). Prints a markdown table and rewrites the README between ``<!-- end_discomfort:start -->`` and
``<!-- end_discomfort:end -->`` (refuses when the markers are missing).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence

from end_off_limits import end_cells, lead_cells
from liftpin.task import load_task
from readme_blocks import machine, read_block, tree_commit, write_block
from stand_up import REPO, SIX_STARTS, attempt, variant

SPATIAL_WEIGHTS = 3  # the 3D rows: Eq. 9 alone and the first three weights (a 3D solve takes 10-20 min here)


def run(name: str, weights: Sequence[float], six_starts: Sequence[float] = ()) -> list[str]:
    """The rows of pipeline ``name``: Eq. 9 alone (weight 0), one solve per weight (the pipeline's own weight
    labelled), then one solve from the six starts of the stand_up study (:data:`stand_up.SIX_STARTS`) per weight of
    ``six_starts``, with the spread of the six starts' weights."""
    rows: list[str] = []
    reference_W = None
    piped = load_task(REPO / "pipelines" / f"{name}.toml").objective.w_end_discomfort
    for w, solver in [(0.0, {}), *((w, {}) for w in weights), *((w, SIX_STARTS) for w in six_starts)]:
        if solver:
            label = ("Eq. 9" if w == 0 else f"w = {w:g}") + ", six starts (kept; all six: W range)"
        else:
            label = ("Eq. 9 alone (w = 0)" if w == 0 else f"+ end discomfort, w = {w:g}") + (
                " (the pipeline)" if w == piped else "")
        t0 = time.perf_counter()
        sol, trusted, error = attempt(variant(name, {}, solver, {"w_end_discomfort": float(w)}))
        if sol is None:
            rows.append(f"| `{name}` | {label} | - | - | - | - | - | - | - | - | NO: {error} | "
                        f"{time.perf_counter() - t0:.0f} s |")
            print(rows[-1], flush=True)
            continue
        parts = ", ".join(f"{n} {v:.3g}" for n, v in sorted(sol.end_discomfort["joints"].items(),
                                                           key=lambda kv: -kv[1]))
        disc = f"{sol.end_discomfort['discomfort']:.3g}" + (f" ({parts})" if parts else "")
        if solver:
            ws = [st["weight_N"] for st in sol.starts if st.get("weight_N") is not None]
            label += f": {min(ws):.2f}-{max(ws):.2f} N" if ws else ": no start reached run C"
        first = w == 0 and not solver
        rows.append(f"| `{name}` | {label} | {lead_cells(sol, None if first else reference_W)} | {disc} | "
                    f"{end_cells(name, sol, trusted, t0)} |")
        if first:
            reference_W = sol.weight_N
        print(rows[-1], flush=True)
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--3d", dest="spatial", action="store_true",
                        help=f"also subject8_3d with the first {SPATIAL_WEIGHTS} weights (10-20 min a solve)")
    parser.add_argument("--weights", type=float, nargs="+", default=[0.015, 0.15, 1.5],
                        help="objective.w_end_discomfort values (default 0.015 0.15 1.5)")
    parser.add_argument("--no-readme", action="store_true", help="print only; leave README.md alone")
    args = parser.parse_args()
    if any(not (0.0 < w <= 10.0) for w in args.weights):
        parser.error("--weights must lie in (0, 10]")
    if not args.no_readme:
        read_block("end_discomfort")  # the markers exist, or nothing is computed
    commit = tree_commit()
    rows = ["| case | variant | W [N] | vs Eq. 9 alone | vs experiment | T [s] | ∫effort [s] | D at t = T | "
            "end angles [°] | at a range bound at t = T | trusted | time |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    rows += run("subject8_2d", args.weights, [0.0, args.weights[len(args.weights) // 2]])
    if args.spatial:
        rows += run("subject8_3d", args.weights[:SPATIAL_WEIGHTS])
    body = (f"Generated by `python benchmarks/end_discomfort.py{' --3d' if args.spatial else ''}` at commit {commit} "
            f"({machine()}; each pipeline with Eq. 9 alone, then the same task with `objective.w_end_discomfort` = w; "
            "D: the joint-limit discomfort of the posture at t = T, 1 per joint at a limit, with the joints above "
            "1e-6; "
            "\"room\": how far inside its limit a static posture still holds the box, `liftpin.static_ends`):\n\n"
            + "\n".join(rows))
    print(body)
    if not args.no_readme:
        write_block("end_discomfort", body)
    return 0


if __name__ == "__main__":
    sys.exit(main())
