"""The table-end references with the end posture's joint-limit discomfort in the objective
(``objective.w_end_discomfort``; issue 11, Done-when "end upright").

The reference pipelines ``subject8_2d`` and ``subject8_3d`` (Eq. 9 of Zaman et al. 2021, box set down on a 1 m
table) end with joints on a range limit at t = T, the objective's choice by liftpin's static test. This script
solves each pipeline, then the same task with ``w · D(q(T))`` added to Eq. 9 for each weight ``w`` (Eq. 9's
normalised units): ``D`` is the sum over the joints of the joint-limit penalty terms of the discomfort function of
Yang et al. (2004) (:mod:`liftpin.problem.discomfort`), 1 per joint at a limit. It is a term of the objective, not a
constraint: nothing holds the end off the limits. The weight has no published value for lifting, so several are
shown: a weight is a user's setting, not a calibration.

Each row: the weight, its change against the pipeline and against the experiment (233.73 N), the lift time, the
lift's effort integral (``∫ Σ(τ/(τᵁ−τᴸ))² dt`` [s]), ``D`` at t = T and the joints that carry it, the end angles of
the sagittal joints, the joints at a range bound at t = T (within 0.5°, with liftpin's static test), whether the
result is trusted, and the time. No parameter is fitted to the experiment.

Run: ``python benchmarks/end_discomfort.py [--3d] [--weights 0.01 0.1 1] [--no-readme]`` (2D about 30 s a solve
here; ``--3d`` adds the 3D pipeline and its first two weights, 10-20 min a solve). Prints a markdown table and
rewrites the README between ``<!-- end_discomfort:start -->`` and ``<!-- end_discomfort:end -->`` (refuses when the
markers are missing).
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from end_off_limits import ANGLES
from readme_blocks import machine, read_block, tree_commit, write_block
from sensitivity import EXPERIMENT_N
from stand_up import attempt, bounds_text, lift_effort, variant

SPATIAL_WEIGHTS = 2  # the 3D rows: the pipeline and the first two weights (a 3D solve takes 10-20 min here)


def run(name: str, weights: list[float]) -> list[str]:
    """The rows of pipeline ``name``: the pipeline (weight 0), then one solve per weight."""
    rows: list[str] = []
    reference_W = None
    for w in [0.0, *weights]:
        label = "the pipeline (Eq. 9)" if w == 0 else f"+ end discomfort, w = {w:g}"
        t0 = time.perf_counter()
        sol, trusted, error = attempt(variant(name, {}, {}, {"w_end_discomfort": float(w)}))
        if sol is None:
            rows.append(f"| `{name}` | {label} | - | - | - | - | - | - | - | - | NO: {error} | "
                        f"{time.perf_counter() - t0:.0f} s |")
            print(rows[-1], flush=True)
            continue
        if w == 0:
            reference_W = sol.weight_N
        change = "-" if w == 0 or reference_W is None else f"{100.0 * (sol.weight_N / reference_W - 1.0):+.1f} %"
        end = sol.sample(np.array([1.0]))["q"][0]
        angles = ", ".join(f"{n} {np.degrees(end[sol.joint_names.index(n)]):.1f}" for n in ANGLES[name])
        parts = ", ".join(f"{n} {v:.3g}" for n, v in sorted(sol.end_discomfort["joints"].items(),
                                                           key=lambda kv: -kv[1]))
        disc = f"{sol.end_discomfort['discomfort']:.3g}" + (f" ({parts})" if parts else "")
        rows.append(f"| `{name}` | {label} | {sol.weight_N:.2f} | {change} | "
                    f"{100.0 * (sol.weight_N / EXPERIMENT_N - 1.0):+.1f} % | {sol.lift_time_s:.3f} | "
                    f"{lift_effort(sol):.4f} | {disc} | {angles} | {bounds_text(sol.range_bounds['end'])} | "
                    f"{'yes' if trusted else 'NO: ' + sol.reason()} | {time.perf_counter() - t0:.0f} s |")
        print(rows[-1], flush=True)
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--3d", dest="spatial", action="store_true",
                        help=f"also subject8_3d with the first {SPATIAL_WEIGHTS} weights (10-20 min a solve)")
    parser.add_argument("--weights", type=float, nargs="+", default=[0.01, 0.1, 1.0],
                        help="objective.w_end_discomfort values (default 0.01 0.1 1)")
    parser.add_argument("--no-readme", action="store_true", help="print only; leave README.md alone")
    args = parser.parse_args()
    if any(not (0.0 < w <= 10.0) for w in args.weights):
        parser.error("--weights must lie in (0, 10]")
    if not args.no_readme:
        read_block("end_discomfort")  # the markers exist, or nothing is computed
    commit = tree_commit()
    rows = ["| case | variant | W [N] | vs the pipeline | vs experiment | T [s] | ∫effort [s] | D at t = T | "
            "end angles [°] | at a range bound at t = T | trusted | time |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    rows += run("subject8_2d", args.weights)
    if args.spatial:
        rows += run("subject8_3d", args.weights[:SPATIAL_WEIGHTS])
    body = (f"Generated by `python benchmarks/end_discomfort.py{' --3d' if args.spatial else ''}` at commit {commit} "
            f"({machine()}; each pipeline, then the same task with `objective.w_end_discomfort` = w; D: the "
            "joint-limit discomfort of the posture at t = T, 1 per joint at a limit, with the joints above 1e-6; "
            "\"room\": how far inside its limit a static posture still holds the box, `liftpin.static_ends`):\n\n"
            + "\n".join(rows))
    print(body)
    if not args.no_readme:
        write_block("end_discomfort", body)
    return 0


if __name__ == "__main__":
    sys.exit(main())
