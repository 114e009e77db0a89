"""What ending inside the joint ranges costs the table-end references (issue 11, Done-when "end upright").

The reference pipelines ``subject8_2d`` and ``subject8_3d`` (box set down on a 1 m table) with Eq. 9 of Zaman et al.
2021 alone (``objective.w_end_discomfort = 0``, :data:`stand_up.EQ9_ALONE`; the pipelines themselves add the end
discomfort, end_discomfort.py) end with joints on a range limit at t = T, the objective's choice by liftpin's static
test (``liftpin.static_ends``: a static posture holds the box there with the joint well inside its limit). This script
measures what the dynamic optimum loses when the task keeps the end off every limit: it solves the pipeline with
Eq. 9 alone, then the same task with ``motion.end_range_margin_deg`` (every rotational spline joint at least that
far inside its range at t = T), and with the first margin once for each group of :data:`GROUPS` alone
(``motion.end_range_margin_joints``: which of the limits the pipeline ends on does the maximum weight need?).
Each row: the weight, its change against Eq. 9 alone and against the experiment (233.73 N), the lift
time, the lift's effort integral (``∫ Σ(τ/(τᵁ−τᴸ))² dt`` [s], the objective's integrand), the end angles of the
sagittal joints, the joints at a range bound or on the margin at t = T, whether the result is trusted, and the
time. Eq. 9's objective value is not compared: every solve normalises it by its own single-objective optima. No
parameter is fitted to the experiment.

Run: ``python benchmarks/end_off_limits.py [--3d] [--margins 5 10] [--no-readme]`` (2D about 30 s a solve here;
``--3d`` adds the 3D pipeline, its first margin and its groups, about 15 min a solve). Prints a markdown table and
rewrites the README between ``<!-- end_limits:start -->`` and ``<!-- end_limits:end -->`` (refuses when the markers
are missing).
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from readme_blocks import machine, read_block, tree_commit, write_block
from sensitivity import EXPERIMENT_N
from stand_up import EQ9_ALONE, attempt, bounds_text, lift_effort, variant

# sagittal end angles shown [deg]: 2D joint names; in 3D the right side and the two trunk joints
ANGLES = {"subject8_2d": ("spine_flexion", "hip_flexion", "knee_flexion", "ankle_dorsiflexion"),
          "subject8_3d": ("lumbar_flexion", "thoracic_flexion", "hip_flexion_r", "knee_flexion_r",
                          "ankle_dorsiflexion_r")}

# the joints held alone (with the first margin), each group one row: the limits each pipeline ends on, a joint
# and its mirror image together in 3D (the task's left-right symmetry), lumbar and thoracic flexion together (the
# trunk's flexion, the 2D spine)
GROUPS = {"subject8_2d": (("spine_flexion",), ("knee_flexion",)),
          "subject8_3d": (("lumbar_flexion", "thoracic_flexion"), ("forearm_pronation_l", "forearm_pronation_r"))}


def lead_cells(sol, reference_W: float | None) -> str:  # noqa: N803
    """The row cells "W | vs Eq. 9 alone | vs experiment | T | ∫effort" of a solution (``reference_W``: the
    weight of Eq. 9 alone [N]; None for that row itself)."""
    change = "-" if reference_W is None else f"{100.0 * (sol.weight_N / reference_W - 1.0):+.1f} %"
    return (f"{sol.weight_N:.2f} | {change} | {100.0 * (sol.weight_N / EXPERIMENT_N - 1.0):+.1f} % | "
            f"{sol.lift_time_s:.3f} | {lift_effort(sol):.4f}")


def end_cells(name: str, sol, trusted: bool, t0: float) -> str:
    """The row cells "end angles | at a range bound at t = T | trusted | time" of a solution of pipeline ``name``
    (``t0``: the solve's start, ``time.perf_counter``)."""
    end = sol.sample(np.array([1.0]))["q"][0]
    angles = ", ".join(f"{n} {np.degrees(end[sol.joint_names.index(n)]):.1f}" for n in ANGLES[name])
    return (f"{angles} | {bounds_text(sol.range_bounds['end'])} | {'yes' if trusted else 'NO: ' + sol.reason()} | "
            f"{time.perf_counter() - t0:.0f} s")


def run(name: str, margins: list[float]) -> list[str]:
    """The rows of pipeline ``name``: Eq. 9 alone (margin 0), one solve per margin [deg] (every joint held), then
    one per group of :data:`GROUPS` with the first margin (only that group held)."""
    rows: list[str] = []
    reference_W = None
    cases = [(0.0, ()), *((m, ()) for m in margins), *((margins[0], g) for g in GROUPS[name])]
    for margin, group in cases:
        held = ", ".join(group) + " only" if group else "every range"
        label = "Eq. 9 alone" if margin == 0 else f"end {margin:g}° inside {held}"
        t0 = time.perf_counter()
        motion = {"end_range_margin_deg": float(margin), "end_range_margin_joints": list(group)}
        sol, trusted, error = attempt(variant(name, motion, {}, EQ9_ALONE))
        if sol is None:
            rows.append(f"| `{name}` | {label} | - | - | - | - | - | - | - | NO: {error} | "
                        f"{time.perf_counter() - t0:.0f} s |")
            print(rows[-1], flush=True)
            continue
        rows.append(f"| `{name}` | {label} | {lead_cells(sol, None if margin == 0 else reference_W)} | "
                    f"{end_cells(name, sol, trusted, t0)} |")
        if margin == 0:
            reference_W = sol.weight_N
        print(rows[-1], flush=True)
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--3d", dest="spatial", action="store_true",
                        help="also subject8_3d with the first margin and its groups (about 15 min a solve)")
    parser.add_argument("--margins", type=float, nargs="+", default=[5.0, 10.0],
                        help="motion.end_range_margin_deg values [deg] (default 5 10)")
    parser.add_argument("--no-readme", action="store_true", help="print only; leave README.md alone")
    args = parser.parse_args()
    if any(not (0.0 < m <= 45.0) for m in args.margins):
        parser.error("--margins must lie in (0, 45] degrees")
    if not args.no_readme:
        read_block("end_limits")  # the markers exist, or nothing is computed
    commit = tree_commit()
    rows = ["| case | variant | W [N] | vs Eq. 9 alone | vs experiment | T [s] | ∫effort [s] | end angles [°] | "
            "at a range bound (or on the margin) at t = T | trusted | time |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    rows += run("subject8_2d", args.margins)
    if args.spatial:
        rows += run("subject8_3d", args.margins[:1])
    body = (f"Generated by `python benchmarks/end_off_limits.py{' --3d' if args.spatial else ''}` at commit {commit} "
            f"({machine()}; each pipeline with Eq. 9 alone, then the same task with `motion.end_range_margin_deg`, "
            "on every joint and on the named ones alone, `motion.end_range_margin_joints`; \"room\": "
            "how far inside its limit a static posture still holds the box, `liftpin.static_ends`):\n\n"
            + "\n".join(rows))
    print(body)
    if not args.no_readme:
        write_block("end_limits", body)
    return 0


if __name__ == "__main__":
    sys.exit(main())
