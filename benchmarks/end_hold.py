"""The end posture of the 15 kg held lift against the holding time costed after it (``motion.hold_end_s``).

Run: ``python benchmarks/end_hold.py [--no-readme] [--holds 0 1 2 5]`` (about 30 s a prediction here). It solves
``pipelines/lift15kg_held_2d.toml`` with a free end (``motion.end_posture = "free"``) and each holding time [s],
then the pipeline itself, whose end is the posture of least static effort (``end_posture = "least_static_effort"``,
the limit of an ever longer hold), and prints, per run, the objective, the lift time, the end joint angles [deg]
(pelvis tilt, spine, hip, knee, ankle flexion; trunk inclination = pelvis tilt + spine flexion, the thorax's
forward lean from the vertical) and the joints within 0.5° of a range limit at t = T, with liftpin's test of
whether the task forces them there (``liftpin.static_ends``). It rewrites README.md between ``<!-- hold:start -->``
and ``<!-- hold:end -->`` (refuses when the markers are missing). Holding time 0 with a free end is Ayoub (1998)
Eq. 1: the effort of the lift alone.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

from readme_blocks import machine, read_block, tree_commit, write_block

REPO = Path(__file__).resolve().parents[1]
PIPELINE = REPO / "pipelines" / "lift15kg_held_2d.toml"
JOINTS = ("pelvis_tilt", "spine_flexion", "hip_flexion", "knee_flexion", "ankle_dorsiflexion")


def run(hold: float) -> dict:
    """One prediction of the pipeline with ``motion.hold_end_s = hold`` and a free end (``hold`` = inf: with
    ``motion.end_posture = "least_static_effort"``, the limit of a long hold): its end angles and summary."""
    from liftpin.solve import predict
    from liftpin.task import load_task

    task = load_task(str(PIPELINE))
    motion = (dataclasses.replace(task.motion, hold_end_s=0.0, end_posture="least_static_effort")
              if not np.isfinite(hold) else
              dataclasses.replace(task.motion, hold_end_s=float(hold), end_posture="free"))
    task = dataclasses.replace(task, motion=motion)
    start = time.perf_counter()
    sol = predict(task, progress=False)
    elapsed = time.perf_counter() - start
    end = sol.sample(np.array([1.0]))["q"][0]
    names = sol.joint_names
    angles = {n: float(np.degrees(end[names.index(n)])) for n in JOINTS}
    verdict = {True: "forced", False: "choice", None: "untested"}
    bound = [f"{e['joint']} {e['angle_deg']:.0f}° ({verdict[e['forced']]}, {e['room_deg']:.0f}°"
             f"{'+' if e.get('room_is_lower_bound') else ''} of room)"
             if e.get("room_deg") is not None else f"{e['joint']} {e['angle_deg']:.0f}°"
             for e in sol.range_bounds.get("end", [])]
    return {"hold": hold, "trusted": sol.success, "objective": sol.objective, "T": sol.lift_time_s,
            "angles": angles, "bound": bound, "seconds": elapsed,
            "reason": "" if sol.success else sol.reason()}


def table(rows: list[dict]) -> str:
    lines = ["| holding time after the lift [s] | objective | lift time [s] | pelvis tilt [°] | spine [°] | hip [°] | "
             "knee [°] | ankle [°] | trunk inclination [°] | at a range bound at t = T | trusted | time |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        a = r["angles"]
        hold = ("∞: `end_posture = \"least_static_effort\"` (the pipeline)" if not np.isfinite(r["hold"])
                else f"{r['hold']:g}")
        lines.append(f"| {hold} | {r['objective']:.4f} | {r['T']:.3f} | {a['pelvis_tilt']:.1f} | "
                     f"{a['spine_flexion']:.1f} | {a['hip_flexion']:.1f} | {a['knee_flexion']:.1f} | "
                     f"{a['ankle_dorsiflexion']:.1f} | {a['pelvis_tilt'] + a['spine_flexion']:.1f} | "
                     f"{', '.join(r['bound']) or 'none'} | {'yes' if r['trusted'] else 'NO: ' + r['reason']} | "
                     f"{r['seconds']:.0f} s |")
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-readme", action="store_true", help="print only; leave README.md alone")
    parser.add_argument("--holds", type=float, nargs="+", default=[0.0, 1.0, 2.0, 5.0],
                        help="holding times [s] (default 0 1 2 5)")
    args = parser.parse_args()
    if not args.no_readme:
        read_block("hold")  # the markers exist, or nothing is computed
    commit = tree_commit()
    rows = [run(h) for h in args.holds] + [run(float("inf"))]
    body = (f"Measured by `python benchmarks/end_hold.py` on {machine()} at tree {commit} "
            f"(`pipelines/lift15kg_held_2d.toml` with a free end and `motion.hold_end_s` changed, then the pipeline "
            f"itself; \"room\": how far inside its limit the joint could be held with the box still held, "
            f"`liftpin.static_ends`):\n\n{table(rows)}")
    print(body)
    if not args.no_readme:
        write_block("hold", body)
    return 0


if __name__ == "__main__":
    sys.exit(main())
