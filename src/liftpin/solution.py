"""A solved lift: what IPOPT reported, whether it can be trusted, and its quantities on any time grid.

``Solution.success`` is IPOPT's own success in every run *and* a re-check of every constraint at the returned
point and on the between-node check grid; ``violated`` names each constraint row (``node<k>:<name>[entry]``,
``s=<s>:<name>`` for a constraint-only node, ``t=<time>s:<name>`` on the check grid, ``stand_up<k>:<name>`` and
``t=<time>s:stand_up:<name>`` for the standing-up phase, or a global name) violated
by more than its tolerance, with the amount. A solution that is not trusted is *sealed* (as OpenSim Moco seals a
failed MocoTrajectory): its trajectories, sampling and decision vector raise :class:`SealedSolutionError` until
``unseal()`` acknowledges the failure, so nothing downstream uses it by accident.

Named quantities (``sample(s)``, ``trajectories``, ``node_trajectories``; arrays with time along axis 0): ``time`` [s],
``s`` (t/T), ``q`` [nq] (rad, m), ``v`` [nv] (rad/s, m/s), ``a`` [nv] (rad/s², m/s²), ``tau`` [nv] (N·m, N),
``tau_upper`` / ``tau_lower`` [strength_dofs] (N·m), ``box_centre`` [3] (m), ``box_acceleration`` [3] (m/s²),
``effort``, ``body_points`` [3 x points] (m), ``trunk_inclination`` (rad); per contact ``c`` (``feet`` in 2D,
``r``/``l`` in 3D): ``wrench_<c>`` [6] (force [N] and moment [N·m] about ``p_sole_<c>`` [3], world axes, on the foot);
per hand ``h`` (``hands`` in 2D, ``r``/``l`` in 3D): ``grip_<h>`` [3] (m), ``hand_force_<h>`` [3] (N, world axes: the
box on the hand, applied at ``grip_<h>``), ``hand_moment_<h>`` [3] (the couple the box adds to that hand, N·m, world
axes: an equal share of the box's moment balance, see ``Flavour.hand_moments``); ``box_velocity`` [3] (m/s); in the
trunk's frame at L5/S1 (x forward, y left, z along the trunk; ``flavour.l5s1_loads``): ``l5s1_moment`` (N·m, flexion +),
``l5s1_compression``, ``l5s1_joint_compression``, ``l5s1_shear``, ``l5s1_static_compression`` (N; 3D also
``l5s1_lateral_shear``); 2D ``p_midhip`` [3] (m); 3D ``floating_base_residual`` [6] (N for the pelvis translations, N·m
for its rotations).
World frame: x forward, y left, z up, origin on the floor under the ankle joint centres.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from liftpin.exceptions import LiftpinError

SUCCESS_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
VIOLATION_TOL = 1e-5
OUTPUT_POINTS = 101  # samples of trajectories.csv
TRANSLATIONS = ("pelvis_tx", "pelvis_ty", "pelvis_tz")  # joints in metres (the others are in radians)


class SealedSolutionError(LiftpinError):
    """A solution that did not converge was used before its failure was acknowledged (``unseal()``)."""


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
    superseded: bool = False  # a failed run repeated from another point (a refinement re-solve, see solve.Refiner,
    # or run B of Eq. 9, see solve.solve_sequence)
    # wall time [s] and calls of each NLP function (f, g, grad_f, jac_g, hess_l, callback: the progress lines), as
    # CasADi measured them; the rest of ``solve_s`` is IPOPT itself (mostly its linear solves)
    timings: dict[str, float] = field(default_factory=dict)
    size: dict[str, int] = field(default_factory=dict)  # variables, constraints, nodes of the problem it solved
    node_of_row: np.ndarray | None = None  # node index of each constraint row (-1: a global row)
    row_in_fn: np.ndarray | None = None  # row of the node function of each constraint row (-1: a global row)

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
    flavour: str  # "sagittal" | "spatial"
    dof: int
    objective_kind: str
    loads_N: dict[str, float]  # noqa: N815  hand load by hand label ("hands" in 2D; "r", "l" in 3D) [N]
    lift_time_s: float
    objective: float
    runs: list[SolverRun]
    build_s: float
    max_violation: float
    violated: list[Violation]
    sampler: Callable[[np.ndarray], dict[str, np.ndarray]]
    x_final: np.ndarray
    node_s: np.ndarray  # normalised times of the objective nodes
    normalization: dict[str, float] = field(default_factory=dict)
    # min_effort from several initial lift times: per start its initial lift time [s], objective, lift time [s],
    # whether it was clean on the check grid and whether it was kept (see solve._best_start); empty otherwise
    starts: list[dict] = field(default_factory=list)
    active: list[dict] = field(default_factory=list)  # {"name", "block", "entry", "time_s"} per active row
    joint_names: list[str] = field(default_factory=list)
    strength_dofs: list[str] = field(default_factory=list)
    contacts: list[str] = field(default_factory=list)  # "feet" or "r", "l"
    hands: list[str] = field(default_factory=list)  # "hands" or "r", "l"
    # the between-node check: LiftProblem.check (beyond_tolerance as row names; dropped when read back) plus
    # solve's constraint_only_nodes, constraint_only_nodes_by_block and refinements
    check_grid: dict[str, object] = field(default_factory=dict)
    failure: str | None = None  # why the run sequence stopped early, if it did
    sizes: dict[str, int] = field(default_factory=dict)  # variables, constraints, nodes of the final problem
    descriptions: dict[str, str] = field(default_factory=dict)  # models behind reported quantities, in words
    # computes the joints at a range limit at "start" and "end" (liftpin.static_ends.range_bounds): see
    # :attr:`range_bounds`, which calls it once, when first asked
    range_check: Callable[[], dict[str, list[dict]]] | None = None
    # the standing-up phase after the set-down (motion.stand_up; None without one): time_s [s], effort_integral
    # [s] (∫ effort dt, the lift's integrand), end_posture_rad, upright_joints and its between-node check
    stand_up: dict[str, object] | None = None
    # the joint-limit discomfort D of the posture at t = T (liftpin.problem.discomfort: 1 per joint at a limit), its
    # weight in the objective (objective.w_end_discomfort, 0: not priced) and each joint's share above 1e-6
    # (LiftProblem.end_discomfort_summary); None for a solution without a problem (a failed sweep member)
    end_discomfort: dict[str, object] | None = None
    # the phase's report quantities at its normalised times (time counted from the start of the lift)
    stand_up_sampler: Callable[[np.ndarray], dict[str, np.ndarray]] | None = None
    _unsealed: bool = False
    _cache: dict[str, dict] = field(default_factory=dict, repr=False)

    # --- trust -------------------------------------------------------------------------------------------------
    @property
    def success(self) -> bool:
        return (self.failure is None and all(r.converged for r in self.runs if not r.superseded)
                and not self.violated)

    @property
    def sealed(self) -> bool:
        return not self.success and not self._unsealed

    def unseal(self) -> Solution:
        """Acknowledge that this solution is not trusted, so that it can be inspected and written (marked)."""
        self._unsealed = True
        return self

    def _check_seal(self) -> None:
        if self.sealed:
            raise SealedSolutionError(
                f"the {self.model} prediction did not converge ({self.reason()}); call unseal() to use it anyway")

    def reason(self) -> str:
        if self.failure:
            return self.failure
        bad = [r for r in self.runs if not r.converged and not r.superseded]
        if bad:
            return f"run {bad[0].label!r}: {bad[0].status}"
        if self.violated:
            v = self.violated[0]
            return f"{len(self.violated)} constraint rows violated, worst {v.name} by {v.amount:.3g}"
        return "converged"

    # --- numbers -------------------------------------------------------------------------------------------------
    @property
    def weight_N(self) -> float:  # noqa: N802
        """Total box weight [N]."""
        return float(sum(self.loads_N.values()))

    @property
    def final(self) -> SolverRun:
        return self.runs[-1]

    @property
    def x(self) -> np.ndarray:
        """The final decision vector."""
        self._check_seal()
        return self.x_final

    @property
    def iterations(self) -> int:
        return sum(r.iterations for r in self.runs)

    @property
    def solve_s(self) -> float:
        return sum(r.solve_s for r in self.runs)

    def sample(self, s: np.ndarray | int) -> dict[str, np.ndarray]:
        """Every named quantity at normalised times ``s`` (or at that many equally spaced times)."""
        self._check_seal()
        grid = np.linspace(0.0, 1.0, s) if isinstance(s, int) else np.asarray(s, dtype=float)
        return self.sampler(grid)

    @property
    def trajectories(self) -> dict[str, np.ndarray]:
        """:meth:`sample` on the 101-sample output grid."""
        if "dense" not in self._cache:
            self._cache["dense"] = self.sample(OUTPUT_POINTS)
        return self._cache["dense"]

    @property
    def stand_up_trajectories(self) -> dict[str, np.ndarray] | None:
        """The standing-up phase (``motion.stand_up``) on 101 equally spaced samples, as :attr:`trajectories`
        (``time`` from the start of the lift, so from T to T + T_up); None without one."""
        self._check_seal()
        if self.stand_up_sampler is None:
            return None
        if "stand_up" not in self._cache:
            self._cache["stand_up"] = self.stand_up_sampler(np.linspace(0.0, 1.0, OUTPUT_POINTS))
        return self._cache["stand_up"]

    @property
    def node_trajectories(self) -> dict[str, np.ndarray]:
        """:meth:`sample` at the objective nodes."""
        if "nodes" not in self._cache:
            self._cache["nodes"] = self.sample(self.node_s)
        return self._cache["nodes"]

    @property
    def range_bounds(self) -> dict[str, list[dict]]:
        """The joints at a range limit at ``"start"`` and ``"end"``, each with the room [deg] inside it at which
        a static posture still holds the box and whether the task forces the limit
        (:func:`liftpin.static_ends.range_bounds`; computed on first use, a few seconds in 2D and about a minute
        in 3D); empty for a solution without the problem behind it."""
        if "range_bounds" not in self._cache:
            self._cache["range_bounds"] = self.range_check() if self.range_check is not None else {}
        return self._cache["range_bounds"]

    def column(self, name: str, traj: dict[str, np.ndarray] | None = None) -> np.ndarray:
        """Joint angle [rad or m] of joint ``name`` over the output grid."""
        tr = self.trajectories if traj is None else traj
        return tr["q"][:, self.joint_names.index(name)]

    def summary(self) -> str:
        """One line with the answer; the runs were printed as they finished."""
        state = "converged" if self.success else f"NOT converged ({self.reason()})"
        split = ", ".join(f"{k} {v:.2f}" for k, v in self.loads_N.items())
        loads = "" if len(self.loads_N) == 1 else f" ({split})"
        return (f"{self.model} ({self.dof} DOF), {self.objective_kind}: {state}; W = {self.weight_N:.2f} N{loads}, "
                f"T = {self.lift_time_s:.3f} s; {len(self.runs)} runs, {self.iterations} iterations, build "
                f"{self.build_s:.2f} s, solve {self.solve_s:.2f} s, max violation {self.max_violation:.1e}")

    def run_table(self) -> str:
        """The runs as a table whose first column fits its longest label."""
        width = max([len(r.label) for r in self.runs] + [5])
        lines = [f"  {'run':<{width}}  {'status':<28} {'iter':>5} {'time':>8}  objective"]
        for r in self.runs:
            mark = " (superseded)" if r.superseded else ""
            lines.append(f"  {r.label:<{width}}  {r.status:<28} {r.iterations:>5} {r.solve_s:>7.2f}s  "
                         f"{r.objective:.6g}{mark}")
        for v in self.violated[:10]:
            lines.append(f"  violated: {v.name} = {v.value:.4g} (bounds [{v.lower:.4g}, {v.upper:.4g}], "
                         f"off by {v.amount:.3g})")
        return "\n".join(lines)


def cop_and_free_moment(wrench: np.ndarray, p_sole: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Centre of pressure [time x 3] (m) on the sole plane and free moment [time] (N·m) about the vertical through it of
    wrenches [time x 6] (N, N·m; world axes) given about ``p_sole`` [time x 3] (m): the force at the COP plus the free
    moment is the same wrench exactly."""
    f, m = wrench[:, 0:3], wrench[:, 3:6]
    cop = np.column_stack([p_sole[:, 0] - m[:, 1] / f[:, 2], p_sole[:, 1] + m[:, 0] / f[:, 2], p_sole[:, 2]])
    r = p_sole - cop
    return cop, m[:, 2] + r[:, 0] * f[:, 1] - r[:, 1] * f[:, 0]
