"""A solved lift: what IPOPT reported, whether it can be trusted, and its trajectories on a dense time grid.

``Solution.success`` is IPOPT's own success *and* a re-check of every constraint at the returned point;
``violations`` names each constraint row (``node<k>:<name>[entry]`` or a global name) that is violated by more
than the tolerance, with the amount. Export and the CLI refuse an unconverged solution unless asked otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

SUCCESS_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
VIOLATION_TOL = 1e-5


@dataclass
class SolverRun:
    """One IPOPT run."""

    label: str
    status: str
    iterations: int
    solve_s: float
    objective: float
    x: np.ndarray
    lam_g: np.ndarray
    lam_x: np.ndarray | None = None
    names: list[str] | None = None  # constraint row names of the problem this run solved
    superseded: bool = False  # a failed refinement re-solve, repeated from the same point (see solve.Refiner)

    @property
    def converged(self) -> bool:
        return self.status in SUCCESS_STATUSES


@dataclass
class Violation:
    name: str
    value: float
    lower: float
    upper: float

    @property
    def amount(self) -> float:
        return float(max(self.lower - self.value, self.value - self.upper, 0.0))


def violations(g: np.ndarray, lbg: np.ndarray, ubg: np.ndarray, names: list[str],
               tol: float = VIOLATION_TOL) -> list[Violation]:
    """Constraint rows outside their bounds by more than ``tol``, largest first."""
    out = [Violation(names[i], float(g[i]), float(lbg[i]), float(ubg[i])) for i in range(len(g))
           if g[i] < lbg[i] - tol or g[i] > ubg[i] + tol]
    return sorted(out, key=lambda v: -v.amount)


@dataclass
class Solution:
    """The final result of a prediction (see the module docstring)."""

    model: str
    dof: int
    objective_kind: str
    weight_N: float  # noqa: N815
    lift_time_s: float
    objective: float
    runs: list[SolverRun]
    build_s: float
    max_violation: float
    violated: list[Violation]
    trajectories: dict[str, np.ndarray]
    node_trajectories: dict[str, np.ndarray]
    normalization: dict[str, float] = field(default_factory=dict)
    active: list[str] = field(default_factory=list)
    joint_names: list[str] = field(default_factory=list)
    strength_dofs: list[str] = field(default_factory=list)
    check_grid: dict[str, object] = field(default_factory=dict)  # the between-node check (2D), see solve.check_grid

    @property
    def final(self) -> SolverRun:
        return self.runs[-1]

    @property
    def success(self) -> bool:
        return all(r.converged for r in self.runs if not r.superseded) and not self.violated

    @property
    def iterations(self) -> int:
        return sum(r.iterations for r in self.runs)

    @property
    def solve_s(self) -> float:
        return sum(r.solve_s for r in self.runs)

    def summary(self) -> str:
        state = "converged" if self.success else "NOT converged"
        lines = [f"{self.model} ({self.dof} DOF), {self.objective_kind}: {state}; W = {self.weight_N:.2f} N, "
                 f"T = {self.lift_time_s:.3f} s; {self.iterations} iterations, build {self.build_s:.2f} s, "
                 f"solve {self.solve_s:.2f} s, max violation {self.max_violation:.1e}"]
        for r in self.runs:
            lines.append(f"  {r.label:<22} {r.status:<28} {r.iterations:>5} it {r.solve_s:>7.2f} s  "
                         f"J = {r.objective:.6g}")
        for v in self.violated[:10]:
            lines.append(f"  violated: {v.name} = {v.value:.4g} (bounds [{v.lower:.4g}, {v.upper:.4g}], "
                         f"off by {v.amount:.3g})")
        return "\n".join(lines)
