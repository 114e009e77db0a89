"""The active constraints of a prediction in words: "hip extension strength at 0.31 s", "balance at the toes".

Reads ``result.json``'s ``active_constraints_detail`` (``{"name", "block", "entry", "time_s"}``) when present,
else parses the row names of ``active_constraints``: ``node<k>:<block>[<entry>]`` (node k of the
``evaluation_nodes`` N sits at t = k/(N - 1)·T), ``s=<t/T>:<block>[<entry>]`` (a constraint-only node at
normalised time s) or a global ``<block>[<entry>]`` without a time. Rows of the same block and entry are grouped
into one phrase with their times ("from 1.21 to 1.47 s").
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from liftpin.constraint_words import (  # noqa: F401 (re-exported: the report's tables)
    BODY_POINTS,
    COP_EDGES,
    DOF_WORDS,
    PER_SIDE,
    SIDES,
    _split_side,
    words,
)

# Blocks that define the task (start and end positions, rest at both ends) rather than limit the lift.
TASK_BLOCKS = frozenset({"static_start", "static_end", "box_start", "box_end", "experiment", "experiment_grf",
                         "start_posture", "end_posture", "global_dofs"})
# Blocks that hold the model together (3D feet on their place, hands on the box, left-right symmetry): at their
# bounds they shape the motion, but they are modelling tolerances, not limits of the person; listed apart.
MODEL_BLOCKS = frozenset({"foot_flat", "foot_fixed", "kinematic_symmetry", "mirror_symmetry", "hand_distance",
                          "box_level", "box_facing_forward", "hand_load_difference"})

_ROW = re.compile(r"^(?:(?:node(?P<node>\d+)|s=(?P<s>[0-9.eE+-]+)):)?(?P<block>[A-Za-z_0-9]+?)"
                  r"(?:\[(?P<entry>[^\]]*)\])?$")


@dataclass(frozen=True)
class ActiveRow:
    """One active constraint row: block, entry (joint, body point, edge, ...) and time [s] (None if global)."""

    name: str
    block: str
    entry: str | None
    time_s: float | None


@dataclass(frozen=True)
class Limit:
    """Rows of one block and entry grouped: the phrase in words, the times [s] and the row count."""

    block: str
    entry: str | None
    words: str
    times_s: tuple[float, ...]
    is_task_condition: bool

    def text(self, lift_time_s: float) -> str:
        """The phrase with its times, e.g. "balance at the toes from 1.21 to 1.47 s and at 1.55 s"."""
        when = describe_times(self.times_s, lift_time_s)
        return f"{self.words} {when}".strip()


def parse_row(name: str, evaluation_nodes: int | None, lift_time_s: float) -> ActiveRow:
    """An ``active_constraints`` row name as block, entry and time (node k of N at k/(N-1)·T, s=x at x·T)."""
    match = _ROW.match(name.strip())
    if not match:
        return ActiveRow(name, name, None, None)
    time_s = None
    if match["node"] is not None and evaluation_nodes and evaluation_nodes > 1:
        time_s = int(match["node"]) / (evaluation_nodes - 1) * lift_time_s
    elif match["s"] is not None:
        time_s = float(match["s"]) * lift_time_s
    return ActiveRow(name, match["block"], match["entry"], time_s)


def active_rows(result: dict) -> list[ActiveRow]:
    """The active rows of ``result.json``: ``active_constraints_detail`` when present, else the parsed names."""
    lift_time = float(result.get("lift_time_s") or 0.0)
    detail = result.get("active_constraints_detail")
    if detail:
        return [ActiveRow(d.get("name", ""), d.get("block", ""), d.get("entry"),
                          None if d.get("time_s") is None else float(d["time_s"])) for d in detail]
    nodes = result.get("evaluation_nodes") or (result.get("solver") or {}).get("nodes")
    return [parse_row(n, nodes, lift_time) for n in result.get("active_constraints") or []]


def group_limits(rows: list[ActiveRow]) -> list[Limit]:
    """Group rows of the same block and entry, first the limits of the lift (by first time), then the task
    conditions."""
    groups: dict[tuple[str, str | None], list[ActiveRow]] = {}
    for row in rows:
        entry = row.entry
        if row.block in TASK_BLOCKS or row.block in ("kinematic_symmetry", "mirror_symmetry"):
            entry = None  # one phrase per block, not one per coordinate
        elif row.block in PER_SIDE and entry and entry[:2] in ("r_", "l_"):
            entry = entry[0]  # one phrase per side
        groups.setdefault((row.block, entry), []).append(row)
    limits = []
    for (block, entry), members in groups.items():
        times = tuple(sorted({round(m.time_s, 6) for m in members if m.time_s is not None}))
        limits.append(Limit(block, entry, words(block, entry), times, block in TASK_BLOCKS | MODEL_BLOCKS))
    limits.sort(key=lambda lim: (lim.is_task_condition, lim.times_s[0] if lim.times_s else float("inf")))
    return limits


def describe_times(times_s: tuple[float, ...], lift_time_s: float) -> str:
    """Times as "at 0.31 s", "from 1.21 to 1.47 s", joined by "and"; clusters split at gaps > 10 % of T."""
    if not times_s:
        return ""
    gap = 0.1 * lift_time_s if lift_time_s > 0 else 0.1
    clusters: list[list[float]] = [[times_s[0]]]
    for t in times_s[1:]:
        if t - clusters[-1][-1] > gap:
            clusters.append([t])
        else:
            clusters[-1].append(t)
    parts = []
    for c in clusters:
        if f"{c[0]:.2f}" == f"{c[-1]:.2f}":
            parts.append(f"at {c[0]:.2f} s")
        else:
            parts.append(f"from {c[0]:.2f} to {c[-1]:.2f} s")
    return " and ".join(parts)


def strength_ratio_limits(result: dict, threshold: float = 0.999) -> list[str]:
    """For results without ``active_constraints`` (today's 3D): the joints whose peak torque reaches
    ``threshold`` of their strength, in words, left and right merged ("hip flexion/extension strength (both
    sides)"); the ratio does not tell the direction."""
    ratios = result.get("peak_torque_strength_ratio") or {}
    sides: dict[str, set[str]] = {}
    for dof, ratio in ratios.items():
        if ratio is not None and float(ratio) >= threshold:
            base, side = _split_side(dof)
            sides.setdefault(base, set()).add(side)
    out = []
    for base, which in sides.items():
        joint, positive, negative = DOF_WORDS.get(base, (base.replace("_", " "), "positive", "negative"))
        where = " (both sides)" if which == {"right", "left"} else (f" ({next(iter(which))})" if which - {""} else "")
        out.append(f"{joint} {positive}/{negative} strength{where}")
    return out


def range_bound_texts(result: dict) -> dict[str, list[str]]:
    """``result.json``'s ``joints_at_range_bounds`` in words, by instant ("start", "end"): "spine_flexion at its
    upper limit (63.5°): the objective's choice; the box could be held with it 13.7° inside (further in: strength:
    spine extension needs 287 N·m, can give 286 N·m (100 %))" or "...: forced by the task (...)", and a joint that
    ``motion.end_range_margin_deg`` holds inside its range as such. Nothing for a result written before the test
    existed."""
    out: dict[str, list[str]] = {}
    for instant, entries in (result.get("joints_at_range_bounds") or {}).items():
        texts = []
        for e in entries:
            head = f"{e['joint']} at its {e['limit']} limit ({e['limit_deg']:.1f}°)"
            room, why = e.get("room_deg"), _why_words(e.get("why") or "")
            if e.get("task_margin_deg") is not None:
                texts.append(f"{e['joint']} {e['task_margin_deg']:g}° inside its {e['limit']} limit "
                             f"({e['limit_deg']:.1f}°): forced by the task (motion.end_range_margin_deg)")
            elif e.get("forced") is None:
                texts.append(f"{head}: not tested ({e.get('why') or 'no test'})")
            elif e["forced"]:
                held = f"at most {room:.1f}° inside it" if room and room > 0 else "not even 1° inside it"
                texts.append(f"{head}: forced by the task (the box can be held {held}{why})")
            else:
                more = " or more" if e.get("room_is_lower_bound") else ""
                texts.append(f"{head}: the objective's choice; the box could be held with it "
                             f"{room:.1f}°{more} inside{why}")
        out[instant] = texts
    return out


def _why_words(why: str) -> str:
    """The diagnosis message as a trailing clause, " (further in: strength: ...)"; empty when there is none."""
    if not why:
        return ""
    why = why.removeprefix("the box is within reach, but no posture holds it there within every limit; the closest "
                           "one (least violation) exceeds ")
    return f" (further in: {why})"
