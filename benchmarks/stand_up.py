"""The reference predictions (2D, 1998, 3D) with the standing up after the set-down costed (``motion.stand_up``),
beside the papers' objectives alone (Eq. 9 of Zaman et al. 2021 / Eq. 1 of Ayoub 1998: nothing after t = T is costed;
the table-end pipelines' end discomfort, ``objective.w_end_discomfort``, is set to 0 here, :data:`EQ9_ALONE`: the
standing up is an alternative to it).

Variants of ``pipelines/subject8_2d.toml`` and ``pipelines/ayoub1998_sagittal5_16kg.toml``: Eq. 9 (Eq. 1) alone; with
``stand_up = true`` and a free standing-up time (within 0.5-3 s); for ``subject8_2d`` also with the time fixed at 1 s
and at 2 s; ``pipelines/subject8_3d.toml`` with a free standing-up time (Eq. 9 alone),
from the pipeline's 2D initial guess and from the six-start one (see below). Columns: the weight and lift time, the
standing-up time, the effort integrals of the lift and of the standing up (``∫ Σ(τ/(τᵁ−τᴸ))² dt`` [s], the objective's
integrand), and the joints at a range bound at t = T with liftpin's test of each (``liftpin.static_ends``: forced by the
task, or the objective's choice, with the room inside the limit). No parameter is fitted to the experiment. Then the 2D
reference from six initial guesses with liftpin's multi-start (one Eq. 9 normalisation for all starts, the lowest clean
objective kept), with and without the standing up.

Run: ``python benchmarks/stand_up.py [--no-readme]`` (about 40 minutes here alone, most of it the two 3D rows). Prints a
markdown table and rewrites the README between ``<!-- stand_up:start -->`` and ``<!-- stand_up:end -->``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from liftpin.exceptions import LiftpinError
from liftpin.problem.splines import trapezoid_weights
from liftpin.results import task_dict
from liftpin.solve import predict
from liftpin.task import LiftTask, load_task, task_from_dict
from readme_blocks import machine, tree_commit, write_block
from sensitivity import EXPERIMENT_N

REPO = Path(__file__).resolve().parents[1]
START_WEIGHTS_N, START_TIMES_S = (50.0, 150.0), (1.0, 1.5, 2.0)  # the six starts: W0 [N] × T0 [s]
SIX_STARTS = {"initial_weights_N": list(START_WEIGHTS_N), "initial_lift_times_s": list(START_TIMES_S)}
# The papers' objectives alone: the table-end pipelines add the end discomfort (objective.w_end_discomfort), which
# this study and end_off_limits.py leave out, being alternatives to it for the end posture.
EQ9_ALONE = {"w_end_discomfort": 0.0}
# (label, [motion] options, [solver] options) per pipeline
VARIANTS: dict[str, list[tuple[str, dict, dict]]] = {
    "subject8_2d": [("Eq. 9 alone", {}, {}), ("+ standing up, free time", {"stand_up": True}, {}),
                    ("+ standing up in 1 s", {"stand_up": True, "stand_up_time_s": 1.0}, {}),
                    ("+ standing up in 2 s", {"stand_up": True, "stand_up_time_s": 2.0}, {})],
    "ayoub1998_sagittal5_16kg": [("the pipeline (Eq. 1)", {}, {}),
                                 ("+ standing up, free time", {"stand_up": True}, {})],
    # 3D: the standing up only (its Eq. 9-alone row is in the end_discomfort study; one 3D solve is minutes),
    # from the pipeline's one 2D start and from the six 2D starts (3D has no multi-start of its own: its initial
    # guess is the 2D prediction of the same task, which uses the starts)
    "subject8_3d": [("+ standing up, free time", {"stand_up": True}, {}),
                    ("+ standing up, free time, 2D guess from six starts", {"stand_up": True}, SIX_STARTS)],
}


def variant(name: str, motion: dict, solver: dict, objective: dict | None = None) -> LiftTask:
    """Pipeline ``name`` with ``motion``, ``solver`` and ``objective`` options replaced (progress lines off)."""
    data = task_dict(load_task(REPO / "pipelines" / f"{name}.toml"))
    data.pop("source", None)
    data["motion"].update(motion)
    data["objective"].update(objective or {})
    data["solver"].update(solver)
    data["solver"]["progress"] = False
    return task_from_dict(data)


def attempt(task: LiftTask) -> tuple[object | None, bool, str]:
    """``predict(task)`` for a table row: (the solution, unsealed when it is not trusted; whether it is trusted;
    "") or, when the task cannot be posed or solved, (None, False, the error on one line with its pipes escaped)."""
    try:
        sol = predict(task)
    except LiftpinError as err:  # a variant that cannot be posed or solved is a row, not a crash
        return None, False, " ".join(str(err).split()).replace("|", "\\|")
    trusted = sol.success
    if not trusted:
        sol.unseal()
    return sol, trusted, ""


def lift_effort(sol) -> float:
    """The lift's effort integral ``T ∫ Σ(τ/(τᵁ−τᴸ))² ds`` [s] over its nodes (the objective's integrand)."""
    return sol.lift_time_s * float(trapezoid_weights(sol.node_s) @ sol.node_trajectories["effort"].ravel())


def bounds_text(entries: list[dict]) -> str:
    """The joints of ``entries`` (a list of ``Solution.range_bounds``) as "joint angle (verdict, room)" text."""
    if not entries:
        return "none"
    out = []
    for e in entries:
        if e.get("task_margin_deg") is not None:
            out.append(f"{e['joint']} {e['angle_deg']:.1f}° (on the {e['task_margin_deg']:g}° end margin: forced by "
                       "the task)")
            continue
        verdict = "not tested" if e["forced"] is None else ("forced" if e["forced"] else "choice")
        room = "" if e.get("room_deg") is None else (f", {e['room_deg']:.0f}°{'+' if e['room_is_lower_bound'] else ''}"
                                                    " of room")
        out.append(f"{e['joint']} {e['angle_deg']:.1f}° ({verdict}{room})")
    return ", ".join(out)


def run() -> str:
    rows = ["| case | variant | W [N] | vs experiment | T [s] | standing up [s] | ∫effort: lift / standing up [s] | "
            "at a range bound at t = T | trusted | time |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, variants in VARIANTS.items():
        for label, motion, solver in variants:
            t0 = time.perf_counter()
            sol, trusted, error = attempt(variant(name, motion, solver, EQ9_ALONE))
            if sol is None:
                rows.append(f"| `{name}` | {label} | - | - | - | - | - | - | NO: {error} | "
                            f"{time.perf_counter() - t0:.0f} s |")
                print(rows[-1], flush=True)
                continue
            lift = lift_effort(sol)
            up = sol.stand_up
            vs = f"{100.0 * (sol.weight_N / EXPERIMENT_N - 1.0):+.1f} %" if name.startswith("subject8") else "-"
            rows.append(f"| `{name}` | {label} | {sol.weight_N:.2f} | {vs} | {sol.lift_time_s:.3f} | "
                        f"{'-' if up is None else format(up['time_s'], '.3f')} | {lift:.4f} / "
                        f"{'-' if up is None else format(up['effort_integral'], '.4f')} | "
                        f"{bounds_text(sol.range_bounds['end'])} | {'yes' if trusted else 'NO: ' + sol.reason()} | "
                        f"{time.perf_counter() - t0:.0f} s |")
            print(rows[-1], flush=True)
    return "\n".join(rows)


def starts() -> str:
    """``subject8_2d`` from six initial guesses (``solver.initial_weights_N`` × ``solver.initial_lift_times_s``,
    :data:`START_WEIGHTS_N` × :data:`START_TIMES_S`), as the pipeline and with a free standing-up time: liftpin's
    multi-start normalises Eq. 9 by the best runs A and B over the starts, so that the starts' objectives
    compare; one row per start (its C run's weight, lift time and objective), the kept one with its joints at a
    range bound at t = T."""
    rows = ["| variant | start: W₀ [N], T₀ [s] | W [N] | T [s] | J (one normalisation) | clean | kept: at a range "
            "bound at t = T |", "|---|---|---|---|---|---|---|"]
    for label, motion in (("Eq. 9 alone", {}), ("+ standing up, free time", {"stand_up": True})):
        task = variant("subject8_2d", motion, SIX_STARTS, EQ9_ALONE)
        t0 = time.perf_counter()
        sol = predict(task)
        elapsed = time.perf_counter() - t0
        trusted = sol.success
        if not trusted:
            sol.unseal()
        for s in sol.starts:
            start = f"{s['initial_weight_N']:.0f}, {s['initial_lift_time_s']:.1f}"
            if s.get("error") or s["weight_N"] is None:
                why = s.get("error") or "no run C (its run B failed)"
                rows.append(f"| {label} | {start} | - | - | - | NO: {why} | - |")
                continue
            kept = "-"
            if s["kept"]:
                verdict = "yes" if trusted else "NO: " + sol.reason()
                kept = (f"{bounds_text(sol.range_bounds['end'])} (trusted: {verdict}; {len(sol.starts)} starts in "
                        f"{elapsed / 60:.1f} min)")
            rows.append(f"| {label} | {start} | {s['weight_N']:.2f} | {s['lift_time_s']:.3f} | {s['objective']:.5f} | "
                        f"{'yes' if s['clean'] else 'no'} | {kept} |")
        norm = sol.normalization
        rows.append(f"| {label} | normalisation | A from {norm.get('A_from')}, B from {norm.get('B_from')} "
                    "| | | | |")
        print("\n".join(rows[-len(sol.starts) - 1:]), flush=True)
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
        stamp = f"Generated by `python benchmarks/stand_up.py` at commit {commit} ({machine()}):"
        write_block("stand_up", f"{stamp}\n\n{table}\n\nThe 2D reference from six initial guesses "
                    "(`solver.initial_weights_N = [50, 150]`, `solver.initial_lift_times_s = [1, 1.5, 2]`; J: Eq. 9 "
                    f"under the normalisation shared by the starts, lower is better):\n\n{by_start}")


if __name__ == "__main__":
    main()
