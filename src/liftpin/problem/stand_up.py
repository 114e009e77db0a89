"""The standing-up phase after a set-down (``motion.stand_up``): after the box rests on the table at t = T, the
hands release it and the body returns to upright standing over ``T_up`` seconds.

Its own cubic B-spline ``R`` [:data:`N_CTRL` x (joints + channels)] over the phase's normalised time
``σ = (t - T)/T_up`` and its own node grid (:data:`N_NODES` nodes, trapezoid weights) carry it; ``R`` and
``T_up`` [s] follow the lift time in the decision vector (:class:`liftpin.problem.lift_problem.Layout`).

- **Start:** the set-down posture at rest (``R_0 = R_1 = R_2 = P_last`` for the joints; global rows
  ``stand_up_start``), no load in the hands from σ = 0 (the box is released at once).
- **End:** static (``R_-3 = R_-2 = R_-1``, rows ``stand_up_static_end``) and upright: every rotation of the
  legs, pelvis and trunk at the model's neutral posture, 0 rad (variable bounds on ``R_-1``); the arms
  (shoulder, elbow, forearm, wrist) and the pelvis translations stay free.
- **Node constraints:** every block of the lift that concerns the body, at the bounds it has at t = T
  (strength, foot contact, balance, toes, feet, posture); the blocks of the box (:data:`BOX_BLOCKS`) are free,
  as it stays on the table. The effort of every node enters the objective with the lift's own integrand:
  ``∫₀ᵀ effort dt + ∫_T^{T+T_up} effort dt``.
- **Between nodes:** as in the lift, :meth:`StandUp.check` measures every held row on the phase's check grid
  (:meth:`StandUp.check_times`: ``solver.check_per_interval`` samples per node interval and the 101 samples of
  ``stand_up.csv``); with ``solver.refine`` the solve adds constraint-only nodes where a row exceeds its block's
  tolerance (:meth:`StandUp.refinement_times`, each holding only the blocks exceeded there, objective weight 0)
  and re-solves, and a row still beyond its tolerance seals the solution.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np
from scipy import sparse

from liftpin.problem.blocks import Block
from liftpin.problem.refinement import grid_excess, merged_grid, node_grid, refinement_times
from liftpin.problem.splines import basis

if TYPE_CHECKING:
    from liftpin.problem.lift_problem import LiftProblem

N_CTRL = 8  # control points of the standing-up spline (3 tied to the set-down, 3 static at the end, 2 free)
N_NODES = 16  # objective nodes of its grid, σ = 0 .. 1
OUTPUT_SAMPLES = 101  # the samples of stand_up.csv, part of its between-node check grid
BOX_BLOCKS = ("box_clears_body", "box_above_floor", "box_clears_table", "hand_distance", "box_level",
              "box_facing_forward", "experiment_grf")  # free while standing up: the box rests on the table
ARM_PREFIXES = ("shoulder", "elbow", "forearm", "wrist")  # free at the upright end


class StandUp:
    """The standing-up phase of one :class:`LiftProblem` (see the module docstring)."""

    def __init__(self, prob: LiftProblem) -> None:
        self.prob = prob
        self.objective_s = np.linspace(0.0, 1.0, N_NODES)
        fl = prob.flavour
        joints = prob.joint_specs
        self.upright = [k for k, name in enumerate(fl.independent)
                        if joints[name].kind == "revolute" and not name.startswith(ARM_PREFIXES)]
        self.held = np.array([b not in BOX_BLOCKS for b in prob._row_block])
        # between-node tolerance of each row; inf for the rows the phase does not hold
        self.row_check_tol = np.where(self.held, prob.row_check_tol, np.inf)
        self.set_constraint_times({})

    # --- the node grid --------------------------------------------------------------------------------------
    def set_constraint_times(self, extra: Mapping[float, Iterable[str]]) -> None:
        """The phase's nodes: its objective nodes (every held row, trapezoid weights) and the constraint-only
        nodes ``extra`` (normalised time σ -> the blocks held there, objective weight 0)."""
        self.extra = {float(t): frozenset(b) for t, b in sorted(extra.items())}
        grid = node_grid(self.objective_s, self.extra, (), "stand_up", "stand_up_s=")
        self.s, self.weights, self.labels = grid.s, grid.weights, grid.labels
        self.basis = basis(N_CTRL, self.s)
        self.node_blocks: list[frozenset[str] | None] = grid.node_blocks  # the blocks held at each node (None: all)

    def add_constraint_times(self, new: Mapping[float, Iterable[str]]) -> None:
        """Hold the blocks of ``new`` (σ -> block names) at those times as well, as
        :meth:`LiftProblem.add_constraint_times` does in the lift."""
        self.set_constraint_times(merged_grid(self.extra, new, self.objective_s))

    def check_times(self) -> np.ndarray:
        """The phase's between-node check grid [σ]: ``solver.check_per_interval`` samples per objective-node
        interval and the :data:`OUTPUT_SAMPLES` samples of ``stand_up.csv``."""
        fine = np.linspace(0.0, 1.0, self.prob.task.solver.check_per_interval * (N_NODES - 1) + 1)
        return np.union1d(fine, np.linspace(0.0, 1.0, OUTPUT_SAMPLES))

    def margin(self, x: np.ndarray, s: np.ndarray) -> np.ndarray:
        """Signed distance of each held row outside its bound [rows x len(s)] at the phase's times ``s`` (the
        lift's bounds at t = T, without node margins; -inf for the rows the phase does not hold)."""
        return self._margin_of(self._values(x, s))

    def _values(self, x: np.ndarray, s: np.ndarray) -> np.ndarray:
        """The node constraint rows [rows x len(s)] of ``x`` at the phase's times ``s``."""
        s = np.asarray(s, dtype=float)
        return self.prob.node_rows(self.node_inputs(x, s))[0]

    def _margin_of(self, g: np.ndarray) -> np.ndarray:
        """:meth:`margin` of node values ``g`` [rows x samples] of the phase."""
        out = self.prob.margin_of(g, np.ones(g.shape[1]))
        out[~self.held] = -np.inf
        return out

    def refinement_times(self, x: np.ndarray) -> dict[float, set[str]]:
        """Constraint-only nodes to add to the phase (σ -> the blocks to hold there), found on its check grid as
        the lift's are (:func:`liftpin.problem.refinement.refinement_times`); empty when it is clean."""
        return refinement_times(lambda s: self.margin(x, s), self.check_times(), self.row_check_tol,
                                self.prob._row_block, self.s, self.node_blocks)

    def node_maps(self) -> tuple[sparse.csc_matrix, np.ndarray, sparse.csc_matrix]:
        """``z_k = A_k x + b_k + E_k p`` of the phase's nodes (:meth:`LiftProblem.spline_node_maps`): the joints
        and channels of ``R``, no hand load, the duration ``T_up`` and the effort weight ``p[0]``."""
        lay = self.prob.layout
        return self.prob.spline_node_maps(self.basis, lay.r_index, lay.tr_index, loads=False)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Node bounds [rows x nodes]: the lift's at t = T (with node margins) for the body's rows, free for
        the box's."""
        lb, ub = self.prob.bounds_at(np.ones(len(self.s)))
        lb[~self.held], ub[~self.held] = -np.inf, np.inf
        return lb, ub

    def node_inputs(self, x: np.ndarray, s: np.ndarray, c_effort: float = 1.0) -> np.ndarray:
        """Node inputs ``z`` [nz x len(s)] of the phase at its normalised times ``s`` (no hand load)."""
        lay = self.prob.layout
        return self.prob.spline_node_inputs(lay.return_points(x), np.asarray(s, dtype=float),
                                            np.zeros(lay.n_loads), float(x[lay.tr_index]), c_effort)

    # --- global rows and variable bounds --------------------------------------------------------------------
    def global_blocks(self, x: ca.SX) -> list[Block]:
        """``stand_up_start`` (the first three points at the set-down posture) and ``stand_up_static_end``."""
        lay = self.prob.layout
        ctrl = ca.reshape(x[: lay.n_ctrl * lay.n_splines], lay.n_ctrl, lay.n_splines)
        last = ctrl[lay.n_ctrl - 1, : lay.n]
        r = ca.reshape(x[lay.r_index(0, 0): lay.r_index(0, 0) + N_CTRL * lay.n_splines], N_CTRL, lay.n_splines)
        joints = r[:, : lay.n]
        start = ca.vertcat(*[joints[i, :] - last for i in range(3)])
        return [Block("stand_up_start", ca.vec(start), 0.0, 0.0),
                Block("stand_up_static_end", ca.vec(joints[-2:, :] - joints[-3:-1, :]), 0.0, 0.0)]

    def bound_variables(self, lbx: np.ndarray, ubx: np.ndarray) -> None:
        """Joint ranges on ``R``, the upright end (0 rad) and the phase's time bounds, in place."""
        prob = self.prob
        lay, mo = prob.layout, prob.task.motion
        joints = prob.joint_specs
        for j, name in enumerate(prob.flavour.independent):
            for i in range(N_CTRL):
                lbx[lay.r_index(i, j)], ubx[lay.r_index(i, j)] = joints[name].lower, joints[name].upper
        for j in self.upright:
            lbx[lay.r_index(N_CTRL - 1, j)] = ubx[lay.r_index(N_CTRL - 1, j)] = 0.0
        if mo.stand_up_time_s is not None:
            lbx[lay.tr_index] = ubx[lay.tr_index] = mo.stand_up_time_s
        else:
            lbx[lay.tr_index], ubx[lay.tr_index] = mo.stand_up_time_bounds_s

    def initial(self, x0: np.ndarray) -> np.ndarray:
        """``x0`` with the phase filled in: a ramp from its set-down posture to the same posture with the upright
        joints at 0, the channels held at their set-down values, ``T_up`` the fixed time or the middle of its
        bounds."""
        lay, mo = self.prob.layout, self.prob.task.motion
        x0 = np.array(x0, dtype=float)
        last = lay.control_points(x0)[-1]
        target = last.copy()
        target[self.upright] = 0.0
        ramp = np.clip((np.arange(N_CTRL) - 2) / (N_CTRL - 5), 0.0, 1.0)
        for j in range(lay.n_splines):
            for i in range(N_CTRL):
                value = last[j] + (target[j] - last[j]) * ramp[i] if j < lay.n else last[j]
                x0[lay.r_index(i, j)] = value
        x0[lay.tr_index] = mo.stand_up_time_s or float(np.mean(mo.stand_up_time_bounds_s))
        return x0

    # --- what it did ----------------------------------------------------------------------------------------
    def check(self, x: np.ndarray) -> dict[str, object]:
        """The held rows on the phase's check grid (:meth:`check_times`): the largest excess per block and the
        rows beyond their block's tolerance, as ``(name, value, lower, upper)`` at their worst sample."""
        prob = self.prob
        s = self.check_times()
        g = self._values(x, s)
        lb, ub = prob.bounds_at(np.ones(len(s)), margins=False)  # the lift's bounds at t = T hold throughout
        excess = np.maximum(self._margin_of(g), 0.0)  # 0 for the rows the phase does not hold
        per_block, rows = grid_excess(excess, prob._row_block, self.row_check_tol, self.held)
        t_up, t_lift = float(x[prob.layout.tr_index]), float(x[prob.layout.t_index])
        beyond = [(f"t={t_lift + s[k] * t_up:.4f}s:stand_up:{prob.node_names[i]}", float(g[i, k]), float(lb[i, k]),
                   float(ub[i, k])) for i, k in rows]
        return {"points": len(s), "max_excess_by_constraint": per_block, "beyond_tolerance": beyond}

    def sample(self, x: np.ndarray, s: np.ndarray) -> dict[str, np.ndarray]:
        """Every report quantity of the phase at its normalised times ``s`` (as :meth:`LiftProblem.sample`),
        with ``time`` [s] counted from the start of the lift (``T + s·T_up``) and ``s``."""
        lay = self.prob.layout
        s = np.asarray(s, dtype=float)
        return self.prob.report_at(self.node_inputs(x, s), float(x[lay.t_index]) + s * float(x[lay.tr_index]), s)

    def summary(self, x: np.ndarray, check: dict[str, object]) -> dict[str, object]:
        """The phase in numbers: its time [s], its effort integral ``∫ effort dt`` [s] (the lift's integrand),
        the posture it ends in [rad], and its between-node check (:meth:`check` of ``x``)."""
        prob = self.prob
        lay = prob.layout
        z = self.node_inputs(x, self.s)
        effort = prob.node_rows(z)[1]  # T_up · effort at each node
        end = lay.return_points(x)[-1, : lay.n]
        return {"time_s": float(x[lay.tr_index]), "effort_integral": float(self.weights @ effort),
                "end_posture_rad": dict(zip(prob.flavour.independent, map(float, end), strict=True)),
                "upright_joints": [prob.flavour.independent[j] for j in self.upright],
                "constraint_only_nodes": len(self.extra),
                "check": {"points": check["points"], "max_excess_by_constraint": check["max_excess_by_constraint"],
                          "beyond_tolerance": [v[0] for v in check["beyond_tolerance"]]}}
