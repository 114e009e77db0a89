"""Where to add constraint-only nodes: the between-node check of one spline phase (the lift, or the standing up
after it), shared by :meth:`liftpin.problem.lift_problem.LiftProblem.refinement_times` and
:meth:`liftpin.problem.stand_up.StandUp.refinement_times`, and its numbers (:func:`grid_excess`), shared by
:meth:`~liftpin.problem.lift_problem.LiftProblem.check` and :meth:`~liftpin.problem.stand_up.StandUp.check`.

A phase is described by its ``margin`` function: normalised times ``s`` [len(s)] -> the signed distance of every
node constraint row outside its bounds [rows x len(s)] (positive = violated by that much, -inf for a row the
phase does not hold). Times are the phase's own normalised times (0 .. 1).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from liftpin.problem.splines import trapezoid_weights

Margin = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Refinements:
    """Constraint-only nodes of a lift problem, phase by phase: normalised time -> the blocks held there, in the
    lift (``s = t/T``) and in the standing-up phase after it (``σ = (t - T)/T_up``, ``motion.stand_up``)."""

    lift: Mapping[float, Iterable[str]]
    stand_up: Mapping[float, Iterable[str]] = field(default_factory=dict)

    def __len__(self) -> int:
        """The number of nodes, in both phases."""
        return len(self.lift) + len(self.stand_up)


@dataclass(frozen=True)
class NodeGrid:
    """The nodes of one spline phase: normalised times ``s``, objective weights (trapezoid rule over the
    objective nodes, 0 elsewhere), labels, and the blocks held at each node (None: every block)."""

    s: np.ndarray
    weights: np.ndarray
    labels: list[str]
    node_blocks: list[frozenset[str] | None]


def node_grid(objective_s: np.ndarray, extra: Mapping[float, frozenset[str]], everywhere: Sequence[float],
              label: str, extra_label: str) -> NodeGrid:
    """The nodes of a phase: its objective nodes (labelled ``<label><k>``), the times of ``everywhere`` (every
    block, no objective weight) and the constraint-only nodes ``extra`` (time -> the blocks held there); the last
    two labelled ``<extra_label><time>``. The lift (:meth:`LiftProblem.set_constraint_times`) and the standing up
    (:meth:`StandUp.set_constraint_times`) share it."""
    s = np.union1d(np.union1d(objective_s, np.array(sorted(extra), dtype=float)), np.asarray(everywhere, float))
    on_objective = np.searchsorted(s, objective_s)
    weights = np.zeros(len(s))
    weights[on_objective] = trapezoid_weights(objective_s)
    k_obj = {int(k): i for i, k in enumerate(on_objective)}
    labels = [f"{label}{k_obj[k]}" if k in k_obj else f"{extra_label}{v:.5f}" for k, v in enumerate(s)]
    every = set(np.asarray(objective_s, float).tolist()) | {float(t) for t in everywhere}
    node_blocks = [None if v in every else extra[float(v)] for v in s]
    return NodeGrid(s, weights, labels, node_blocks)


def grid_excess(excess: np.ndarray, row_block: Sequence[str], row_tol: np.ndarray,
                counted: np.ndarray | None = None) -> tuple[dict[str, float], list[tuple[int, int]]]:
    """A phase's between-node check in numbers, from ``excess`` [rows x samples] (how far each row is outside its
    bounds on the check grid, 0 inside): the largest excess of each block over the rows ``counted`` (a boolean
    mask; every row by default), and the rows beyond their tolerance ``row_tol``, each as (row, the sample of its
    largest excess). :meth:`LiftProblem.check` (the lift) and :meth:`StandUp.check` share it."""
    per_block: dict[str, float] = {}
    for i, block in enumerate(row_block):
        if counted is None or counted[i]:
            per_block[block] = max(per_block.get(block, 0.0), float(excess[i].max()))
    beyond = [(int(i), int(np.argmax(excess[i]))) for i in np.flatnonzero(excess.max(axis=1) > row_tol)]
    return per_block, beyond


def merge_time(times: dict[float, set[str]], t: float, blocks: Iterable[str]) -> None:
    """Add ``blocks`` to the entry of ``times`` within 1e-9 of ``t`` (a new entry at ``t`` if none)."""
    near = [o for o in times if abs(o - t) <= 1e-9]
    times.setdefault(near[0] if near else t, set()).update(blocks)


def merged_grid(extra: dict[float, frozenset[str]], new: dict[float, Iterable[str]],
                everywhere: Sequence[float]) -> dict[float, set[str]]:
    """The constraint-only nodes ``extra`` with those of ``new`` added: a time within 1e-9 of a node of
    ``extra`` adds its blocks to that node; one within 1e-9 of a time of ``everywhere`` (the nodes that hold
    every block) adds nothing."""
    merged = {t: set(b) for t, b in extra.items()}
    every = np.asarray(everywhere, dtype=float)
    for t, blocks in new.items():
        if every.size and np.min(np.abs(every - t)) <= 1e-9:
            continue  # a node that holds every block already
        merge_time(merged, float(t), blocks)
    return merged


def refinement_times(margin: Margin, s: np.ndarray, row_tol: np.ndarray, row_block: Sequence[str],
                     known_s: np.ndarray, node_blocks: Sequence[frozenset[str] | None]) -> dict[float, set[str]]:
    """Constraint-only nodes to add to a phase, as normalised time -> the blocks to hold there: on the check
    grid ``s``, the local peaks of every row whose margin exceeds its tolerance ``row_tol`` (inf: not enforced
    between nodes), each placed by a bounded search for the row's maximum between the neighbouring samples; the
    row's block is held at that time. A peak on a node of the phase (``known_s``, holding ``node_blocks``: None
    = every block) that does not hold the block yet adds it there. Empty when no row is beyond its tolerance."""
    rows = np.flatnonzero(np.isfinite(row_tol))
    values = margin(s)[rows]
    found: list[tuple[int, int]] = []  # (row, check sample of one of its peaks)
    for r, row in zip(rows, values, strict=True):
        bad = row > row_tol[r]
        if not bad.any():
            continue
        peaks = np.flatnonzero(bad & (row >= np.roll(row, 1)) & (row >= np.roll(row, -1)))
        peaks = np.union1d(peaks, [i for i in (0, len(s) - 1) if bad[i]])
        found += [(int(r), int(i)) for i in peaks]
    out: dict[float, set[str]] = {}
    for (r, _), t in zip(found, peak_times(margin, found, s), strict=True):
        block = row_block[r]
        k = int(np.argmin(np.abs(known_s - t)))
        if abs(known_s[k] - t) <= 1e-9:
            if node_blocks[k] is None or block in node_blocks[k]:
                continue  # held there already
            t = float(known_s[k])
        merge_time(out, t, {block})
    return out


def peak_times(margin: Margin, found: list[tuple[int, int]], s: np.ndarray, xtol: float = 1e-9) -> list[float]:
    """For each (row, check sample ``i``) of ``found``, the time of the row's largest margin between the samples
    around ``s[i]``: a golden-section search of all of them at once (one batched evaluation per step), kept only
    where it beats the sample itself; the sample itself at the ends of the phase."""
    if not found:
        return []
    rows = np.array([r for r, _ in found])
    at = np.array([s[i] for _, i in found])
    interior = np.array([0 < i < len(s) - 1 for _, i in found])
    lo = np.array([s[max(i - 1, 0)] for _, i in found])
    hi = np.array([s[min(i + 1, len(s) - 1)] for _, i in found])
    cols = np.arange(len(found))

    def value(t: np.ndarray) -> np.ndarray:
        return margin(t)[rows, cols]

    ratio = (np.sqrt(5.0) - 1.0) / 2.0
    c, d = hi - ratio * (hi - lo), lo + ratio * (hi - lo)
    fc, fd = value(c), value(d)
    while np.max(hi - lo) > xtol:
        left = fc >= fd  # the maximum lies in [lo, d]
        hi = np.where(left, d, hi)
        lo = np.where(left, lo, c)
        c_new, d_new = hi - ratio * (hi - lo), lo + ratio * (hi - lo)
        f_new = value(np.where(left, c_new, d_new))
        c, d = np.where(left, c_new, d), np.where(left, c, d_new)
        fc, fd = np.where(left, f_new, fd), np.where(left, fc, f_new)
    best = np.where(fc >= fd, c, d)
    better = np.maximum(fc, fd) >= value(at)
    return [float(b) if inside and ok else float(a) for a, b, inside, ok in zip(at, best, interior, better,
                                                                                  strict=True)]


BRACKET_REACH = 8  # check-grid intervals: a new peak this close to a node of its block is bracketed


def bracket_times(new: Mapping[float, Iterable[str]], known_s: np.ndarray,
                  node_blocks: Sequence[frozenset[str] | None], spacing: float,
                  reach: float = BRACKET_REACH) -> dict[float, set[str]]:
    """Constraint-only nodes that bracket the drifting peaks of ``new`` (time -> blocks, as
    :func:`refinement_times` gives): where a peak lies within ``reach`` check-grid intervals (``spacing``, in
    normalised time) of a constraint-only node that holds its block, the row's maximum between those nodes has
    moved with the solution, as it does every round when nodes are only ever added at the peaks (the exchange
    method converges to the final peak one bisection a round). Holding the block also midway to that node and as
    far beyond the peak brackets the peak's next places at once. A node that holds every block (None in
    ``node_blocks``) is no constraint-only node and brackets nothing. Times outside (0, 1) are left out."""
    out: dict[float, set[str]] = {}
    for t, blocks in new.items():
        for block in blocks:
            held = np.array([v for v, b in zip(known_s, node_blocks, strict=True) if b is not None and block in b])
            if not len(held):
                continue
            near = float(held[np.argmin(np.abs(held - t))])
            if 0.0 < abs(t - near) < reach * spacing:
                for extra in (0.5 * (t + near), t + 0.5 * (t - near)):
                    if 0.0 < extra < 1.0:
                        merge_time(out, float(extra), {block})
    return out
