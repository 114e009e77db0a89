"""The reference 2D predictions with the standing up after the set-down costed (``motion.stand_up``), beside the
pipelines as they are (Eq. 9 of Zaman et al. 2021 / Eq. 1 of Ayoub 1998: nothing after t = T is costed).

Variants of ``pipelines/subject8_2d.toml`` and ``pipelines/ayoub1998_sagittal5_16kg.toml``: the pipeline; with
``stand_up = true`` and a free standing-up time (within 0.5-3 s); for ``subject8_2d`` also with the time fixed at
1 s and at 2 s. Columns: the weight and lift time, the standing-up time, the effort integrals of the lift and of
the standing up (``∫ Σ(τ/(τᵁ−τᴸ))² dt`` [s], the objective's integrand), and the joints at a range bound at t = T
with liftpin's test of each (``liftpin.static_ends``: forced by the task, or the objective's choice, with the
room inside the limit). The 3D flavour refuses ``stand_up`` (see ``problem/spatial.py``). No parameter is fitted
to the experiment. Then the 2D reference from six initial guesses, with and without the standing up, each
optimum's objective under one normalisation, so that the local optima of a variant compare.

Run: ``python benchmarks/stand_up.py [--no-readme]`` (a few minutes). Prints a markdown table and rewrites the
README between ``<!-- stand_up:start -->`` and ``<!-- stand_up:end -->``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from liftpin.exceptions import LiftpinError
from liftpin.problem.splines import trapezoid_weights
from liftpin.results import task_dict
from liftpin.solve import predict
from liftpin.subject import load_subject
from liftpin.task import LiftTask, load_task, task_from_dict
from readme_blocks import tree_commit, write_block
from sensitivity import EXPERIMENT_N

REPO = Path(__file__).resolve().parents[1]
VARIANTS: dict[str, list[tuple[str, dict]]] = {
    "subject8_2d": [("the pipeline (Eq. 9)", {}), ("+ standing up, free time", {"stand_up": True}),
                    ("+ standing up in 1 s", {"stand_up": True, "stand_up_time_s": 1.0}),
                    ("+ standing up in 2 s", {"stand_up": True, "stand_up_time_s": 2.0})],
    "ayoub1998_sagittal5_16kg": [("the pipeline (Eq. 1)", {}), ("+ standing up, free time", {"stand_up": True})],
}


def _variant(name: str, motion: dict) -> LiftTask:
    data = task_dict(load_task(REPO / "pipelines" / f"{name}.toml"))
    data.pop("source", None)
    data["motion"].update(motion)
    data["solver"]["progress"] = False
    return task_from_dict(data)


def _bounds(entries: list[dict]) -> str:
    if not entries:
        return "none"
    out = []
    for e in entries:
        verdict = "not tested" if e["forced"] is None else ("forced" if e["forced"] else "choice")
        room = "" if e.get("room_deg") is None else (f", {e['room_deg']:.0f}°{'+' if e['room_is_lower_bound'] else ''}"
                                                    " of room")
        out.append(f"{e['joint']} {e['angle_deg']:.1f}° ({verdict}{room})")
    return ", ".join(out)


def run() -> str:
    rows = ["| case | variant | W [N] | vs experiment | T [s] | standing up [s] | ∫effort: lift / standing up [s] | "
            "at a range bound at t = T | trusted | time |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, variants in VARIANTS.items():
        for label, motion in variants:
            t0 = time.perf_counter()
            try:
                sol = predict(_variant(name, motion))
            except LiftpinError as err:  # a variant that cannot be posed or solved is a row, not a crash
                text = " ".join(str(err).split()).replace("|", "\\|")
                rows.append(f"| `{name}` | {label} | - | - | - | - | - | - | NO: {text} | "
                            f"{time.perf_counter() - t0:.0f} s |")
                print(rows[-1], flush=True)
                continue
            trusted = sol.success
            if not trusted:
                sol.unseal()
            lift = sol.lift_time_s * float(trapezoid_weights(sol.node_s) @ sol.node_trajectories["effort"].ravel())
            up = sol.stand_up
            vs = f"{100.0 * (sol.weight_N / EXPERIMENT_N - 1.0):+.1f} %" if name == "subject8_2d" else "-"
            rows.append(f"| `{name}` | {label} | {sol.weight_N:.2f} | {vs} | {sol.lift_time_s:.3f} | "
                        f"{'-' if up is None else format(up['time_s'], '.3f')} | {lift:.4f} / "
                        f"{'-' if up is None else format(up['effort_integral'], '.4f')} | "
                        f"{_bounds(sol.range_bounds['end'])} | {'yes' if trusted else 'NO: ' + sol.reason()} | "
                        f"{time.perf_counter() - t0:.0f} s |")
            print(rows[-1], flush=True)
    return "\n".join(rows)


STARTS = [(w0, t0) for w0 in (50.0, 150.0) for t0 in (1.0, 1.5, 2.0)]  # initial-guess weight [N], lift time [s]


def starts() -> str:
    """``subject8_2d`` from the initial guesses of :data:`STARTS` (``liftpin.solve.initial_guess``, passed as
    ``start``), as the pipeline and with a free standing-up time: each optimum's weight, times, effort (lift +
    standing up) and objective under one normalisation, that of the pipeline's own start (50 N, 1.5 s) of the same
    variant, so that the optima of a variant compare (each run normalises Eq. 9 by its own runs A and B)."""
    import math

    from liftpin.problem.lift_problem import LOG_OFFSET_N, LiftProblem
    from liftpin.solve import initial_guess

    rows = ["| variant | start: W₀ [N], T₀ [s] | W [N] | T [s] | standing up [s] | effort [s] | J (common "
            "normalisation) | spine at T [°] | at a range bound at t = T | trusted |", "|---|---|---|---|---|---|---|"
            "---|---|---|"]
    for label, motion in (("the pipeline (Eq. 9)", {}), ("+ standing up, free time", {"stand_up": True})):
        task = _variant("subject8_2d", motion)
        prob = LiftProblem(task, load_subject(task.study.subject))
        lbx, ubx = prob.bounds()
        found = []
        for w0, t0 in STARTS:
            try:
                x0 = np.clip(initial_guess(prob, w0, t0, False), lbx, ubx)
                sol = predict(task, start=x0)
            except LiftpinError as err:
                found.append((w0, t0, None, " ".join(str(err).split())[:120]))
                continue
            trusted = sol.success
            if not trusted:
                sol.unseal()
            effort = sol.lift_time_s * float(trapezoid_weights(sol.node_s) @ sol.node_trajectories["effort"].ravel())
            effort += sol.stand_up["effort_integral"] if sol.stand_up else 0.0
            found.append((w0, t0, sol, (trusted, effort)))
            print(label, w0, t0, f"{sol.weight_N:.2f}", flush=True)
        ref = next(s for w0, t0, s, _ in found if (w0, t0) == (50.0, 1.5) and s is not None)
        c_e, c_w = ref.normalization["c_effort"], ref.normalization["c_weight"]
        for w0, t0, sol, info in found:
            if sol is None:
                rows.append(f"| {label} | {w0:.0f}, {t0:.1f} | - | - | - | - | - | - | - | NO: {info} |")
                continue
            trusted, effort = info
            j = c_e * effort - c_w * math.log(sol.weight_N + LOG_OFFSET_N)
            spine = math.degrees(float(sol.column("spine_flexion")[-1]))
            up = "-" if sol.stand_up is None else f"{sol.stand_up['time_s']:.3f}"
            rows.append(f"| {label} | {w0:.0f}, {t0:.1f} | {sol.weight_N:.2f} | {sol.lift_time_s:.3f} | {up} | "
                        f"{effort:.4f} | {j:.5f} | {spine:.1f} | {_bounds(sol.range_bounds['end'])} | "
                        f"{'yes' if trusted else 'NO: ' + sol.reason()} |")
    return "\n".join(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-readme", action="store_true", help="print only; leave README.md alone")
    args = parser.parse_args()
    commit = tree_commit()  # of the tree the predictions run on (taken before them)
    table = run()
    print()
    print(table)
    by_start = starts()
    print()
    print(by_start)
    if not args.no_readme:
        stamp = f"Generated by `python benchmarks/stand_up.py` at commit {commit} (this 2-core machine):"
        write_block("stand_up", f"{stamp}\n\n{table}\n\nThe 2D reference from six initial guesses (J: "
                    f"Eq. 9 with the normalisation of the 50 N, 1.5 s start of the same variant, lower is better):"
                    f"\n\n{by_start}")


if __name__ == "__main__":
    main()
