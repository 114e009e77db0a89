"""The lift NLP of either body flavour: decision vector, node grid, node and global constraints, bounds, and the
between-node check.

Decision vector ``x`` (size ``n_ctrl·(n + n_channels) + n_loads + 1``), in this order:

- ``P`` [n_ctrl x (n + n_channels)]: cubic B-spline control points over normalised time ``s = t/T``, stored
  column by column: the ``n`` independent joints [rad or m], then the flavour's extra channels divided by
  :data:`CHANNEL_SCALE` (spatial: the foot-load distribution [N, N·m]; none in the sagittal flavour);
- the hand loads divided by :data:`WEIGHT_SCALE_N` (one in 2D, right and left in 3D) [hN];
- ``T``: lift time [s];
- with ``motion.stand_up`` only: ``R`` [N_CTRL x (n + n_channels)], the standing-up spline's control points
  (column by column, channels scaled as in ``P``), then ``T_up``, its duration [s]
  (:mod:`liftpin.problem.stand_up`).

Parameters ``p = (c_effort, c_weight, c_discomfort)`` weight the objective terms, so the runs of the Eq. 9
normalisation share one build: ``J = c_effort·∫ effort dt - c_weight·log(W + LOG_OFFSET_N) + c_discomfort·D(q(T))``,
``W`` the total box weight, ``D`` the joint-limit discomfort of the end posture (:mod:`liftpin.problem.discomfort`;
a term of the objective only with ``objective.w_end_discomfort`` > 0).

Node constraints (:mod:`liftpin.problem.constraints`, the modules the flavour lists) hold at every node of the
grid: the objective nodes and the times some blocks ask for (``Block.times``) hold every block; the
constraint-only nodes added by the between-node check (:meth:`LiftProblem.refinement_times`) hold only the blocks
whose rows were exceeded there, each evaluated by its own cut of the node function (each constraint carries its
own grid, :meth:`LiftProblem.row_mask`). Global constraints: static start and end
(``P0 = P1 = P2`` for the joints, likewise at the end), the box at its start and end locations, the measured
postures of an experiment, and the flavour's own (3D: kinematic symmetry, Eq. 12). Joint ranges bound the
control points, which bounds the whole trajectory (convex hull).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy import sparse

from liftpin.exceptions import InvalidFieldError, UnknownNameError
from liftpin.model import LoadedModel, load_model
from liftpin.problem.assembly import (
    BuiltNLP,
    GlobalFunctions,
    GlobalTerms,
    NodeTerms,
    Tie,
    build_nlp,
    ipopt_options,
    node_derivatives,
)
from liftpin.problem.blocks import Block, disable, stack
from liftpin.problem.constraints import NODE_CONSTRAINTS
from liftpin.problem.discomfort import discomfort, joint_discomfort
from liftpin.problem.flavour import Flavour
from liftpin.problem.refinement import (
    Refinements,
    bracket_times,
    grid_excess,
    merge_time,
    merged_grid,
    node_grid,
    refinement_times,
)
from liftpin.problem.sagittal import Sagittal
from liftpin.problem.spatial import Spatial
from liftpin.problem.splines import SplineBasis, basis, combine
from liftpin.problem.stand_up import N_CTRL as STAND_UP_CTRL
from liftpin.problem.stand_up import N_NODES as STAND_UP_NODES
from liftpin.problem.stand_up import StandUp
from liftpin.subject import Subject
from liftpin.task import LiftTask

WEIGHT_SCALE_N = 100.0  # hand-load variables in hectonewtons (order 1)
CHANNEL_SCALE = 100.0  # extra spline channels in hN / hN·m
LOG_OFFSET_N = 10.0  # the 10 N of log(W + 10) in Eq. 9 (Zaman et al. 2021)
SYMMETRY_RAD = 0.1  # 3D: |P_right - P_left| <= 0.1 rad on every paired joint's control points (Table 1 row 9)
# 3D: the joints without a left-right pair that the sagittal mirror turns into their negatives (lateral bending
# and axial rotation of pelvis and spine): the same rule on the mirror image, |P - (-P)| <= SYMMETRY_RAD
MIRROR_RAD = SYMMETRY_RAD / 2
WEIGHT_DIFFERENCE_N = (0.0, 20.0)  # 3D: 0 <= W_R - W_L <= 20 N (Eq. 12)
GLOBAL_BLOCKS = ("static_start", "static_end", "box_start", "box_end")
N_PARAMS = 3  # the objective weights p = (c_effort, c_weight, c_discomfort)
STAND_UP_BLOCKS = ("stand_up_start", "stand_up_static_end")  # motion.stand_up only
SPATIAL_GLOBAL_BLOCKS = ("kinematic_symmetry", "mirror_symmetry", "hand_load_difference")  # 3D only
FLAVOURS = {"sagittal5": Sagittal, "sagittal10": Sagittal, "full40": Spatial}


@dataclass(frozen=True)
class Layout:
    """Index ranges of the decision vector (see the module docstring)."""

    n_ctrl: int
    n: int  # independent joints
    n_channels: int
    n_loads: int
    n_return_ctrl: int = 0  # control points of the standing-up spline (0: no standing-up phase)

    @property
    def n_splines(self) -> int:
        return self.n + self.n_channels

    @property
    def nx(self) -> int:
        lift = self.n_ctrl * self.n_splines + self.n_loads + 1
        return lift + (self.n_return_ctrl * self.n_splines + 1 if self.n_return_ctrl else 0)

    def r_index(self, i: int, j: int) -> int:
        """Index of control point ``i`` of the standing-up spline ``j`` (joints first, then channels)."""
        return self.t_index + 1 + j * self.n_return_ctrl + i

    @property
    def tr_index(self) -> int:
        """Index of the standing-up time ``T_up`` [s]."""
        if not self.n_return_ctrl:
            raise IndexError("no standing-up phase (motion.stand_up = false)")
        return self.t_index + 1 + self.n_return_ctrl * self.n_splines

    def return_points(self, x: np.ndarray) -> np.ndarray:
        """Control points [n_return_ctrl x n_splines] of the standing-up spline of ``x``."""
        start = self.t_index + 1
        block = np.asarray(x[start: start + self.n_return_ctrl * self.n_splines])
        return block.reshape(self.n_splines, self.n_return_ctrl).T

    def p_index(self, i: int, j: int) -> int:
        """Index of control point ``i`` of spline ``j`` (joints first, then channels)."""
        return j * self.n_ctrl + i

    @property
    def load_index(self) -> list[int]:
        base = self.n_ctrl * self.n_splines
        return list(range(base, base + self.n_loads))

    @property
    def t_index(self) -> int:
        return self.n_ctrl * self.n_splines + self.n_loads

    def control_points(self, x: np.ndarray) -> np.ndarray:
        """Control points [n_ctrl x n_splines] of ``x``."""
        return np.asarray(x[: self.n_ctrl * self.n_splines]).reshape(self.n_splines, self.n_ctrl).T

    def loads_N(self, x: np.ndarray) -> np.ndarray:  # noqa: N802
        return WEIGHT_SCALE_N * np.asarray(x)[self.load_index]

    def weight_N(self, x: np.ndarray) -> float:  # noqa: N802
        """Total box weight [N] of ``x``."""
        return float(self.loads_N(x).sum())


class LiftProblem:
    """Builds the IPOPT problem of a lift task on its model's flavour (see the module docstring)."""

    def __init__(self, task: LiftTask, subject: Subject, loaded: LoadedModel | None = None,
                 shared: bool | None = None) -> None:
        """``shared``: the subject's numbers are parameters of the node function (one compiled library serves every
        subject of the model, :mod:`liftpin.problem.parameters`); ``False`` bakes them in; None: the task's
        ``solver.share_structure``."""
        shared = task.solver.share_structure if shared is None else shared
        loaded = loaded or load_model(task.study.model, subject)
        self.task, self.subject, self.loaded = task, subject, loaded
        self.joint_specs = {j.name: j for j in loaded.skeleton.joints}  # the skeleton's joints by name
        self.flavour: Flavour = FLAVOURS[loaded.name](task, subject, loaded, shared)
        self.flavour.check_options()
        fl, sv = self.flavour, task.solver
        self.layout = Layout(sv.n_control_points, fl.n, fl.n_channels, fl.n_loads,
                             STAND_UP_CTRL if task.motion.stand_up else 0)
        self.objective_s = np.linspace(0.0, 1.0, sv.n_nodes)
        z = ca.SX.sym("z", fl.nz_variables)
        nq = fl.quantities(z)
        blocks: list[Block] = [b for name in fl.constraint_names for b in NODE_CONSTRAINTS[name](fl, nq)]
        self.blocks = blocks
        g, lbg, ubg, names = stack(blocks)
        objective = nq.c_effort * nq.duration * nq.effort
        g, objective = ca.cse([g, objective])  # common subexpressions once: smaller derivative graphs
        fl.params.freeze()  # the report's static quantities (report_function) need no other parameter
        self.node_function = ca.Function("lift_node", [fl.node_input(z)], [g, objective], ["z"], ["g", "o"])
        self._g_sx, self._z_in = g, fl.node_input(z)
        self._block_functions: dict[str, ca.Function] = {}
        self.node_names = names
        node_blocks = {b.name for b in blocks}
        # the names constraints.disabled may give: a 3D-only block in 2D is refused by name, not ignored
        own_globals = GLOBAL_BLOCKS + (SPATIAL_GLOBAL_BLOCKS if fl.kind == "spatial" else ())
        own_globals += STAND_UP_BLOCKS if task.motion.stand_up else ()
        self.block_names = node_blocks | set(own_globals) | {"experiment_posture"}
        disable(names, lbg, ubg, task.constraints.disabled, self.block_names)
        self.row_lbg, self.row_ubg = lbg, ubg
        self._row_block = [nm.split("[")[0] for nm in names]
        tols = {b.name: b.check_tol for b in blocks}
        for name, tol in task.solver.check_tolerances.items():
            if name not in node_blocks:
                raise UnknownNameError(f"constraint of {loaded.name} in solver.check_tolerances", name, node_blocks)
            tols[name] = tol
        self.check_tolerances = {k: v for k, v in tols.items() if np.isfinite(v)}
        # between-node tolerance of each row (inf: measured, not enforced between nodes)
        self.row_check_tol = np.array([tols[b] if b not in task.constraints.disabled else np.inf
                                       for b in self._row_block])
        self.pinned_s = sorted({float(t) for b in blocks for t in b.times})
        self.quantities = nq
        # the standing-up phase after a set-down (motion.stand_up), None without one
        self.stand_up: StandUp | None = StandUp(self) if task.motion.stand_up else None
        self._report = None
        # [rad] the independent joints at t = T, fixed (motion.end_posture = "least_static_effort", set by the
        # solve before the runs); None: the end is free within the joint ranges
        self.fixed_end: np.ndarray | None = None
        self.set_constraint_times({})
        self._check_discomfort()

    def _check_discomfort(self) -> None:
        """Refuse ``objective.w_end_discomfort`` when ``motion.end_posture_rad`` fixes every joint it prices (the
        term would be a constant), naming them."""
        w, names = self.task.objective.w_end_discomfort, self.discomfort_joints()
        if w > 0 and set(names) <= set(self.task.motion.end_posture_rad):
            raise InvalidFieldError("objective.w_end_discomfort", w,
                                    f"0 when motion.end_posture_rad fixes every joint it prices in {self.name} "
                                    f"({', '.join(names)}): their end angles cannot change")

    @property
    def name(self) -> str:
        return self.loaded.name

    # ----------------------------------------------------------------------------------------------------------
    def set_constraint_times(self, extra: Mapping[float, Iterable[str]] | Iterable[float]) -> None:
        """Evaluate the node constraints at the objective nodes and at the times the blocks ask for (every row
        there), and at the constraint-only nodes ``extra`` (objective weight 0): a mapping of normalised time to
        the names of the blocks held at that time (each constraint carries its own grid), or bare times, which
        hold every block."""
        if not isinstance(extra, Mapping):
            extra = {float(t): frozenset(self._row_block) for t in extra}
        self.extra = {float(t): frozenset(b) for t, b in sorted(extra.items())}
        grid = node_grid(self.objective_s, self.extra, self.pinned_s, "node", "s=")
        self.spline: SplineBasis = basis(self.layout.n_ctrl, grid.s)
        self.weights, self.node_labels = grid.weights, grid.labels
        self.node_lbg, self.node_ubg = self.bounds_at(grid.s)
        self.node_blocks: list[frozenset[str] | None] = grid.node_blocks  # the blocks held at each node (None: all)

    @property
    def extra_s(self) -> np.ndarray:
        """Normalised times of the constraint-only nodes."""
        return np.array(sorted(self.extra), dtype=float)

    def add_constraint_times(self, new: Mapping[float, Iterable[str]]) -> None:
        """Hold the blocks of ``new`` (normalised time -> block names) at those times as well: a time within 1e-9
        of a constraint-only node adds the blocks to that node; one within 1e-9 of an objective or pinned node
        (which holds every block) adds nothing."""
        everywhere = sorted(set(self.objective_s.tolist()) | set(self.pinned_s))
        merged = merged_grid(self.extra, new, everywhere)
        self.set_constraint_times(merged)

    def block_rows(self, name: str) -> np.ndarray:
        """Indices of block ``name``'s rows in the node function's output."""
        return np.flatnonzero(np.array(self._row_block) == name)

    def block_function(self, name: str) -> ca.Function:
        """``z -> (rows of block name, 0)``: the node function cut to one block (the subexpressions it needs
        only), evaluated at the constraint-only nodes that hold that block. Made once per problem."""
        if name not in self._block_functions:
            rows = self.block_rows(name)
            if len(rows) == 0:
                raise UnknownNameError(f"node constraint block of {self.name}", name, sorted(set(self._row_block)))
            self._block_functions[name] = ca.Function(
                f"lift_node_{name}", [self._z_in], [self._g_sx[rows.tolist()], ca.SX.zeros(1, 1)], ["z"], ["g", "o"])
        return self._block_functions[name]

    def row_mask(self) -> np.ndarray:
        """[rows x nodes] bool: the node constraint rows given to IPOPT, those of the blocks held at each node.
        Free rows (disabled: both bounds infinite) stay: removing them changes IPOPT's linear algebra enough to
        move the 1998 case to another local optimum (objective 2.75 against 2.32), for no measurable gain."""
        block = np.array(self._row_block)
        held = np.column_stack([np.ones(len(block), bool) if b is None else np.isin(block, sorted(b))
                                for b in self.node_blocks])
        return held

    @property
    def node_s(self) -> np.ndarray:
        """Normalised times of every node of the grid."""
        return self.spline.s

    def bounds_at(self, s: np.ndarray, margins: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Bounds [rows x len(s)] of the node constraints at normalised times ``s`` (each block's own): with
        ``margins`` those held at the nodes (finite lower bounds raised by each block's node margin), without
        them the bounds the between-node check measures against."""
        s = np.asarray(s, dtype=float)
        lbg = np.repeat(self.row_lbg[:, None], len(s), axis=1)
        ubg = np.repeat(self.row_ubg[:, None], len(s), axis=1)
        row = 0
        for b in self.blocks:
            n = b.expr.numel()
            if b.name not in self.task.constraints.disabled:
                if b.bounds_at is not None:
                    lb, ub = b.bounds_at(s)
                    lbg[row:row + n], ubg[row:row + n] = lb, ub
                if margins:
                    part = lbg[row:row + n]
                    lbg[row:row + n] = np.where(np.isfinite(part), part + b.margin_at(s), part)
            row += n
        return lbg, ubg

    def node_maps(self) -> tuple[sparse.csc_matrix, np.ndarray, sparse.csc_matrix]:
        """``z_k = A_k x + b_k + E_k p`` for every node, stacked node-major."""
        return self.spline_node_maps(self.spline, self.layout.p_index, self.layout.t_index, loads=True)

    def spline_node_maps(self, sp: SplineBasis, index, time_index: int,
                         loads: bool) -> tuple[sparse.csc_matrix, np.ndarray, sparse.csc_matrix]:
        """The node maps of a spline phase: at the nodes of ``sp``, the joints and channels of the control points
        ``index(i, j)``, the hand loads (``loads``; else 0), the duration ``x[time_index]`` [s] and the effort
        weight ``p[0]``; stacked node-major. The lift (:meth:`node_maps`) and the standing up share it."""
        lay, fl = self.layout, self.flavour
        nz, n, nc = fl.nz, fl.n, lay.n_channels
        base = np.arange(sp.n_nodes)[:, None] * nz  # [nodes x 1]
        rows, cols, vals = [], [], []
        for mat, off, splines, scale in ((sp.values, 0, range(n), 1.0), (sp.d1, n, range(n), 1.0),
                                         (sp.d2, 2 * n, range(n), 1.0),
                                         (sp.values, 2 * n, range(n, n + nc), CHANNEL_SCALE)):  # channels: row 3n + ch
            k, i = np.nonzero(mat)  # every non-zero basis entry, node by node
            for j in splines:
                rows.append(base[k, 0] + off + j)
                cols.append(np.asarray(index(i, j)))
                vals.append(scale * mat[k, i])
        off = base[:, 0] + 3 * n + nc
        for w, col in enumerate(lay.load_index if loads else []):
            rows.append(off + w)
            cols.append(np.full(sp.n_nodes, col))
            vals.append(np.full(sp.n_nodes, WEIGHT_SCALE_N))
        rows.append(off + lay.n_loads)
        cols.append(np.full(sp.n_nodes, time_index))
        vals.append(np.ones(sp.n_nodes))
        e_rows = off + lay.n_loads + 1
        rows, cols, vals = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
        shape = (sp.n_nodes * nz, lay.nx)
        a = sparse.csc_matrix((vals, (rows, cols)), shape=shape)
        e = sparse.csc_matrix((np.ones(len(e_rows)), (e_rows, np.zeros(len(e_rows), int))),
                              shape=(sp.n_nodes * nz, N_PARAMS))
        b = np.zeros((sp.n_nodes, nz))
        b[:, fl.nz_variables:] = fl.params.values  # the subject parameters, constant at every node
        return a, b.ravel(), e

    def node_inputs(self, x: np.ndarray, s: np.ndarray, c_effort: float = 1.0) -> np.ndarray:
        """Node inputs ``z`` [nz x len(s)] of the decision vector ``x`` at normalised times ``s``."""
        lay = self.layout
        return self.spline_node_inputs(lay.control_points(x), s, lay.loads_N(x), float(x[lay.t_index]), c_effort)

    def spline_node_inputs(self, ctrl: np.ndarray, s: np.ndarray, loads_N: np.ndarray, duration: float,  # noqa: N803
                           c_effort: float = 1.0) -> np.ndarray:
        """Node inputs ``z`` [nz x len(s)] of a spline phase with control points ``ctrl`` [points x splines] at its
        normalised times ``s``, hand loads ``loads_N`` [N] and ``duration`` [s] (the lift and the standing up)."""
        lay = self.layout
        b = basis(len(ctrl), s)
        m = len(b.s)
        joints, channels = ctrl[:, : lay.n], ctrl[:, lay.n:]
        zs = np.hstack([combine(b.values, joints), combine(b.d1, joints), combine(b.d2, joints),
                        CHANNEL_SCALE * combine(b.values, channels),
                        np.tile(loads_N, (m, 1)), np.full((m, 1), duration), np.full((m, 1), c_effort),
                        np.tile(self.flavour.params.values, (m, 1))])
        return zs.T

    def check_times(self) -> np.ndarray:
        """The between-node check grid: ``check_per_interval`` samples per objective-node interval and the
        101-sample output grid of ``trajectories.csv``."""
        sv = self.task.solver
        fine = np.linspace(0.0, 1.0, sv.check_per_interval * (sv.n_nodes - 1) + 1)
        return np.union1d(fine, np.linspace(0.0, 1.0, 101))

    def node_values(self, x: np.ndarray, s: np.ndarray) -> np.ndarray:
        """The node constraint rows [rows x len(s)] of ``x`` at normalised times ``s``."""
        return self.node_rows(self.node_inputs(x, s))[0]

    def node_rows(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The node function at the node inputs ``z`` [nz x m]: its rows [rows x m] and objective term [m]
        (evaluated by its tape, :mod:`liftpin.kernels`: the same numbers as CasADi's)."""
        value = node_derivatives(self.node_function, self.flavour.nz_variables, f"{self.name}_node").value
        g, o = value(np.ascontiguousarray(z, dtype=float))
        return g, o[0]

    def margin(self, x: np.ndarray, s: np.ndarray) -> np.ndarray:
        """Signed distance of each node constraint row outside its bounds [rows x len(s)]: positive = violated
        by that much, negative = inside (-inf for a free row, +inf where the row is not a number)."""
        return self.margin_of(self.node_values(x, s), s)

    def margin_of(self, g: np.ndarray, s: np.ndarray) -> np.ndarray:
        """:meth:`margin` of node values ``g`` [rows x len(s)], against the bounds without the node margins."""
        lbg, ubg = self.bounds_at(s, margins=False)
        with np.errstate(invalid="ignore"):
            out = np.maximum(lbg - g, g - ubg)
        return np.where(np.isnan(g), np.inf, out)

    def check(self, x: np.ndarray) -> dict[str, object]:
        """Every node constraint of ``x`` on the lift's between-node check grid (:meth:`check_times`): its size,
        the largest excess per block (0 = holds everywhere on the grid; in each row's normalised unit: torque /
        strength, force / body weight, m, rad), each enforced block's tolerance (blocks that are only measured
        are left out), and the rows
        beyond their tolerance as ``(name, value, lower, upper)`` at their worst sample, named
        ``t=<time>s:<row>`` (the standing-up phase's counterpart is :meth:`StandUp.check`)."""
        s = self.check_times()
        g = self.node_values(x, s)
        lbg, ubg = self.bounds_at(s, margins=False)
        excess = np.maximum(self.margin_of(g, s), 0.0)
        per_block, rows = grid_excess(excess, self._row_block, self.row_check_tol)
        duration = float(x[self.layout.t_index])
        beyond = [(f"t={s[k] * duration:.4f}s:{self.node_names[i]}", float(g[i, k]), float(lbg[i, k]),
                   float(ubg[i, k])) for i, k in rows]
        return {"points": len(s), "tolerances": dict(self.check_tolerances),
                "max_excess": float(excess.max(initial=0.0)), "max_excess_by_constraint": per_block,
                "beyond_tolerance": beyond}

    def refinement_times(self, x: np.ndarray) -> dict[float, set[str]]:
        """Constraint-only nodes to add to the lift, as normalised time -> the blocks to hold there: on the check
        grid, the local peaks of every row that exceeds its bound by more than its check tolerance
        (:func:`liftpin.problem.refinement.refinement_times`). Empty when no row is violated beyond its
        tolerance."""
        return refinement_times(lambda s: self.margin(x, s), self.check_times(), self.row_check_tol,
                                self._row_block, self.spline.s, self.node_blocks)

    def pending_refinements(self, x: np.ndarray, bracket: bool = False) -> Refinements:
        """The constraint-only nodes the between-node check of ``x`` asks for, in the lift and in the standing-up
        phase (:meth:`refinement_times`, :meth:`StandUp.refinement_times`); empty when ``x`` is clean on both
        check grids. ``bracket``: with the nodes that bracket a peak drifting beside a node of its block
        (:func:`liftpin.problem.refinement.bracket_times`)."""
        lift = self.refinement_times(x)
        up = {} if self.stand_up is None else self.stand_up.refinement_times(x)
        if bracket:
            sv = self.task.solver
            for times, more in ((lift, bracket_times(lift, self.spline.s, self.node_blocks,
                                                     1.0 / (sv.check_per_interval * (sv.n_nodes - 1)))),
                                (up, {} if self.stand_up is None else bracket_times(
                                    up, self.stand_up.s, self.stand_up.node_blocks,
                                    1.0 / (sv.check_per_interval * (STAND_UP_NODES - 1))))):
                for t, blocks in more.items():
                    merge_time(times, t, blocks)
        return Refinements(lift, up)

    def add_refinements(self, new: Refinements) -> None:
        """Hold the constraint-only nodes of ``new`` as well (:meth:`add_constraint_times` for the lift, its
        counterpart for the standing up)."""
        self.add_constraint_times(new.lift)
        if new.stand_up:
            self.stand_up.add_constraint_times(new.stand_up)

    @property
    def grid(self) -> Refinements:
        """The constraint-only nodes of both phases now (a copy), to restore with :meth:`set_grid`."""
        return Refinements(dict(self.extra), {} if self.stand_up is None else dict(self.stand_up.extra))

    def set_grid(self, grid: Refinements) -> None:
        """Hold exactly the constraint-only nodes of ``grid`` (:attr:`grid`), in both phases."""
        self.set_constraint_times(grid.lift)
        if self.stand_up is not None:
            self.stand_up.set_constraint_times(grid.stand_up)

    # ----------------------------------------------------------------------------------------------------------
    def global_blocks(self, x: ca.SX) -> list[Block]:
        """Static ends, box start and end, measured postures, and the flavour's own global constraints."""
        lay, task, fl = self.layout, self.task, self.flavour
        ctrl = ca.reshape(x[: lay.n_ctrl * lay.n_splines], lay.n_ctrl, lay.n_splines)
        joints = ctrl[:, : lay.n]
        blocks = [
            Block("static_start", ca.vec(joints[1:3, :] - joints[0:2, :]), 0.0, 0.0),
            Block("static_end", ca.vec(joints[-2:, :] - joints[-3:-1, :]), 0.0, 0.0),
        ]
        spatial = fl.kind == "spatial"
        for label, loc, row in (("box_start", task.start, 0), ("box_end", task.end, -1)):
            centre = fl.box_centre_of(fl.q_full(joints[row, :].T))
            bottom = centre[2] - task.box.height_m / 2
            rows = [centre[0] - loc.box_x_m, bottom - loc.box_bottom_z_m] + ([centre[1]] if spatial else [])
            blocks.append(Block(label, ca.vertcat(*rows), 0.0, 0.0, ["x", "z"] + (["y"] if spatial else [])))
        blocks += self.experiment_blocks(joints)
        if self.stand_up is not None:
            blocks += self.stand_up.global_blocks(x)
        if spatial:
            blocks += self.symmetry_blocks(joints)
            w_r, w_l = (x[i] for i in lay.load_index)
            blocks.append(Block("hand_load_difference", WEIGHT_SCALE_N * (w_r - w_l), *WEIGHT_DIFFERENCE_N))
        return blocks

    def symmetry_pairs(self) -> list[tuple[int, int]]:
        """(right, left) indices in ``flavour.independent`` of the paired joints that the 3D kinematic symmetry
        holds within ±:data:`SYMMETRY_RAD` (Zaman et al. 2021, Table 1 row 9)."""
        ind = self.flavour.independent
        return [(j, ind.index(name[:-2] + "_l")) for j, name in enumerate(ind) if name.endswith("_r")]

    def symmetry_blocks(self, joints: ca.SX) -> list[Block]:
        """The 3D symmetry rows of ``joints`` [points x independent joints] (the control points, or one posture
        as a row): ``kinematic_symmetry``, paired joints within ±:data:`SYMMETRY_RAD` of each other (Table 1
        row 9), and ``mirror_symmetry``, the unpaired lateral joints within ±:data:`MIRROR_RAD`
        (:meth:`mirror_joints`); entries labelled ``<joint>_P<point>``. Used by the lift and the static range
        test alike."""
        ind, lateral, points = self.flavour.independent, self.mirror_joints(), range(joints.size1())
        sym = ca.vertcat(*[joints[:, jr] - joints[:, jl] for jr, jl in self.symmetry_pairs()])
        return [Block("kinematic_symmetry", sym, -SYMMETRY_RAD, SYMMETRY_RAD),
                Block("mirror_symmetry", ca.vec(joints[:, lateral]), -MIRROR_RAD, MIRROR_RAD,
                      [f"{ind[j]}_P{i}" for j in lateral for i in points])]

    def mirror_joints(self) -> list[int]:
        """Indices in ``flavour.independent`` of the 3D rotations without a left-right pair whose axis at the
        neutral posture lies in the sagittal plane's normal directions, x (anterior: list, lateral bending) or z
        (vertical: axial rotation). The mirror image of a lift in the sagittal plane turns each into its negative,
        so the rule of Table 1 row 9 applied to the mirror image, |q - (-q)| <= :data:`SYMMETRY_RAD`, holds each
        within ±:data:`MIRROR_RAD` (the ``mirror_symmetry`` block; without it a symmetric lift can twist the
        trunk, lumbar and thoracic bending at opposite range limits, at almost no effort). Empty in 2D."""
        if self.flavour.kind != "spatial":
            return []
        joints = self.joint_specs
        out = []
        for k, name in enumerate(self.flavour.independent):
            j = joints[name]
            if j.kind != "revolute" or name.endswith(("_r", "_l")):
                continue
            axis = np.abs(np.asarray(j.axis, dtype=float))
            if axis[0] > 0.99 or axis[2] > 0.99:
                out.append(k)
        return out

    def experiment_blocks(self, joints: ca.SX) -> list[Block]:
        """Measured joint angles at t = 0, T/4, T/2, 3T/4, T within the task tolerance (none without data)."""
        from liftpin.experiment import posture_targets

        targets = posture_targets(self.task, self.flavour.independent)
        if not targets:
            return []
        b = basis(self.layout.n_ctrl, np.array([s for s, _ in targets]))
        blocks = []
        tol = self.task.experiment.tolerance_rad
        for k, (s, values) in enumerate(targets):
            q_s = ca.mtimes(ca.DM(b.values[k : k + 1, :]), joints).T
            idx = [j for j, v in enumerate(values) if np.isfinite(v)]
            diff = ca.vertcat(*[q_s[j] - values[j] for j in idx])
            blocks.append(Block(f"experiment_posture_s{s:.2f}", diff, -tol, tol,
                                [self.flavour.independent[j] for j in idx]))
        return blocks

    def global_functions(self, tied: bool, maps=None) -> tuple[GlobalFunctions, list[str], Tie]:
        """The global rows and objective terms as functions of the free variables of :meth:`tie` (``tied``; else
        of every variable), their row names and the tie; made once per problem (they do not change with the
        grid: the holding term reads the end node, which every grid has)."""
        cache = self.__dict__.setdefault("_global_functions", {})
        if tied not in cache:
            x, p = ca.SX.sym("x", self.layout.nx), ca.SX.sym("p", N_PARAMS)
            glob, names = self.global_terms(x, p, maps, omit=self.tied_blocks() if tied else ())
            tie = self.tie() if tied else Tie.none(self.layout.nx)
            cache[tied] = (GlobalFunctions.of(x, p, glob, tie), names, tie)
        return cache[tied]

    def global_terms(self, x: ca.SX, p: ca.SX, maps=None, omit: tuple[str, ...] = ()) -> tuple[GlobalTerms, list[str]]:
        """The rows and objective terms that are not per node, without the blocks ``omit`` (identities of a
        :meth:`tie`); ``maps``: :meth:`node_maps`, when the caller has them (the holding term needs the end
        node's)."""
        blocks = [b for b in self.global_blocks(x) if b.name not in omit]
        g, lbg, ubg, names = stack(blocks)
        g = self.flavour.params.bind(g)  # small graphs of x, not compiled: the subject's numbers go in directly
        disabled = self.task.constraints.disabled
        if "experiment_posture" in disabled:
            disabled = disabled + tuple(b.name for b in blocks if b.name.startswith("experiment_posture"))
        disable(names, lbg, ubg, disabled, self.block_names | {b.name for b in blocks})
        weight = WEIGHT_SCALE_N * ca.sum1(x[self.layout.load_index])
        f = -p[1] * ca.log(weight + LOG_OFFSET_N) + self.hold_effort(x, p, maps) + self.end_discomfort(x, p)
        return GlobalTerms(f, g, lbg, ubg), names

    def revolute_joints(self) -> list[str]:
        """Every revolute independent joint of the flavour (the pelvis rotations included; not the pelvis
        translations, nor an eliminated joint such as the sagittal10 pelvis tilt): the joints
        ``motion.end_range_margin_deg`` may hold."""
        joints = self.joint_specs
        return [n for n in self.flavour.independent if joints[n].kind == "revolute"]

    def discomfort_joints(self) -> list[str]:
        """The joints whose end angle ``objective.w_end_discomfort`` prices: :meth:`revolute_joints` without the
        virtual ones (the full40 pelvis rotations, whose ±90° bounds keep the body near its start and are no
        anatomical range, ``skeletons/ranges.py``)."""
        joints = self.joint_specs
        return [n for n in self.revolute_joints() if not joints[n].source.startswith("virtual DOF")]

    def end_discomfort(self, x: ca.SX, p: ca.SX) -> ca.SX:
        """``p[2] · D(q(T))``: the joint-limit discomfort (:func:`liftpin.problem.discomfort.discomfort`) of the
        posture at t = T, the last control point of the clamped spline, over :meth:`discomfort_joints`; nothing
        (no term, so the problem is unchanged) when ``objective.w_end_discomfort`` is 0."""
        if self.task.objective.w_end_discomfort == 0:
            return ca.SX(0)
        q_end, lower, upper = self.end_discomfort_joints(x)
        return p[2] * discomfort(q_end, lower, upper)

    def end_discomfort_joints(self, x) -> tuple[object, np.ndarray, np.ndarray]:
        """``(q(T), lower, upper)`` of :meth:`discomfort_joints` [rad]: their end angles in ``x`` (SX or NumPy) and
        their ranges."""
        lay, fl = self.layout, self.flavour
        joints = self.joint_specs
        names = self.discomfort_joints()
        idx = [lay.p_index(lay.n_ctrl - 1, fl.independent.index(n)) for n in names]
        q_end = ca.vertcat(*[x[k] for k in idx]) if isinstance(x, ca.SX) else np.asarray(x, float)[idx]
        return (q_end, np.array([joints[n].lower for n in names]), np.array([joints[n].upper for n in names]))

    def end_discomfort_summary(self, x: np.ndarray) -> dict[str, object]:
        """The end posture's joint-limit discomfort in ``x``, for the result (whether or not the objective prices
        it): the weight ``w_end_discomfort`` (0: not in the objective), ``D`` and each joint's ``QU + QL`` (joints
        above 1e-6 only)."""
        q_end, lower, upper = self.end_discomfort_joints(x)
        per = {n: float(joint_discomfort(q_end[i], lower[i], upper[i]))
               for i, n in enumerate(self.discomfort_joints())}
        return {"w_end_discomfort": self.task.objective.w_end_discomfort, "discomfort": float(sum(per.values())),
                "joints": {n: v for n, v in per.items() if v > 1e-6}}

    def hold_effort(self, x: ca.SX, p: ca.SX, maps=None) -> ca.SX:
        """``motion.hold_end_s · c_effort · effort(s = 1)``: the static effort of the end posture over the holding
        time after the lift (0 without one). The end is static, so its node's effort is that of holding.
        ``maps``: :meth:`node_maps` if already made."""
        hold = self.task.motion.hold_end_s
        if hold == 0:
            return ca.SX(0)
        a, b, e = maps if maps is not None else self.node_maps()
        nz, k = self.flavour.nz, len(self.node_s) - 1
        assert self.node_s[k] == 1.0
        rows = slice(k * nz, (k + 1) * nz)
        z_end = ca.mtimes(ca.DM(a[rows]), x) + ca.DM(b[rows]) + ca.mtimes(ca.DM(e[rows]), p)
        o_end = self.node_function(z_end)[1]  # c_effort · T · effort(s = 1)
        return hold * o_end / x[self.layout.t_index]

    def end_margin_joints(self) -> list[str]:
        """The joints that ``motion.end_range_margin_deg`` holds inside their ranges at t = T: those named by
        ``motion.end_range_margin_joints`` (in the flavour's order), or, when it is empty, every revolute
        independent joint (not the pelvis translations). A name that is not such a joint is refused, with the
        names allowed."""
        allowed = self.revolute_joints()
        named = self.task.motion.end_range_margin_joints
        for name in named:
            if name not in allowed:
                raise UnknownNameError(f"joint of {self.name} in motion.end_range_margin_joints (a revolute "
                                       "spline joint)", name, allowed)
        return [n for n in allowed if n in named] if named else allowed

    def _end_range_margin(self, lbx: np.ndarray, ubx: np.ndarray, joints: dict) -> None:
        """Narrow the bounds of the posture at t = T (the last control point) by ``motion.end_range_margin_deg``
        for :meth:`end_margin_joints`, and those of the points the static end (the last three) and the standing-up
        phase's start (its first three) tie to it, so that an initial guess clipped to the bounds keeps them
        tied; an angle fixed by ``motion.end_posture_rad`` must already lie inside. The margin must be less than
        half the narrowest of those ranges (the refusal names that joint and the largest margin allowed)."""
        margin_deg = self.task.motion.end_range_margin_deg
        if margin_deg <= 0:
            return
        lay, fl, m = self.layout, self.flavour, np.radians(margin_deg)
        held = self.end_margin_joints()
        narrowest = min(held, key=lambda n: joints[n].upper - joints[n].lower)
        span = joints[narrowest].upper - joints[narrowest].lower
        if span <= 2 * m:
            raise InvalidFieldError("motion.end_range_margin_deg", margin_deg,
                                    f"less than {np.degrees(span) / 2:.4g}° in {self.name}: half the range of "
                                    f"{narrowest} ({np.degrees(span):.4g}°), its narrowest held joint")
        disabled = self.task.constraints.disabled
        rows = [lay.n_ctrl - 1] + ([lay.n_ctrl - 2, lay.n_ctrl - 3] if "static_end" not in disabled else [])
        fixed = self.task.motion.end_posture_rad
        for name in held:
            lo, hi = joints[name].lower, joints[name].upper
            if name in fixed and not lo + m <= fixed[name] <= hi - m:
                raise InvalidFieldError(f"motion.end_posture_rad.{name}", fixed[name],
                                        f"at least motion.end_range_margin_deg = {margin_deg:g}° inside the range "
                                        f"[{lo:.4g}, {hi:.4g}] rad")
            j = fl.independent.index(name)
            ks = [lay.p_index(i, j) for i in rows]
            if self.stand_up is not None and "stand_up_start" not in disabled:
                ks += [lay.r_index(i, j) for i in range(3)]
            for k in ks:
                lbx[k], ubx[k] = max(lbx[k], lo + m), min(ubx[k], hi - m)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Variable bounds: joint ranges on the control points (fixed start/end postures by joint name, and
        :attr:`fixed_end`), the weight and time bounds of the task. The extra channels are free (their rows bound
        them)."""
        lay, task, fl = self.layout, self.task, self.flavour
        lbx, ubx = np.full(lay.nx, -np.inf), np.full(lay.nx, np.inf)
        joints = self.joint_specs
        for j, name in enumerate(fl.independent):
            for i in range(lay.n_ctrl):
                lbx[lay.p_index(i, j)], ubx[lay.p_index(i, j)] = joints[name].lower, joints[name].upper
        mo = task.motion
        for label, posture, row in (("start_posture_rad", mo.start_posture_rad, 0),
                                    ("end_posture_rad", mo.end_posture_rad, lay.n_ctrl - 1)):
            for name, angle in posture.items():
                if name not in fl.independent:
                    raise UnknownNameError(f"joint of {self.name} in motion.{label}", name, fl.independent)
                lo, hi = joints[name].lower, joints[name].upper
                if not lo <= angle <= hi:
                    raise InvalidFieldError(f"motion.{label}.{name}", angle, f"within the joint range [{lo:.4g}, "
                                            f"{hi:.4g}] rad")
                k = lay.p_index(row, fl.independent.index(name))
                lbx[k] = ubx[k] = angle
        if self.stand_up is not None:
            self.stand_up.bound_variables(lbx, ubx)
        self._end_range_margin(lbx, ubx, joints)
        if self.fixed_end is not None:
            for j, angle in enumerate(self.fixed_end):
                k = lay.p_index(lay.n_ctrl - 1, j)
                lbx[k] = ubx[k] = angle
        share = 1.0 / lay.n_loads
        if task.objective.kind == "min_effort":
            lbx[lay.load_index] = ubx[lay.load_index] = share * mo.box_weight_N / WEIGHT_SCALE_N
        else:
            lbx[lay.load_index] = share * mo.weight_bounds_N[0] / WEIGHT_SCALE_N
            ubx[lay.load_index] = share * mo.weight_bounds_N[1] / WEIGHT_SCALE_N
        if mo.lift_time_s is not None:
            lbx[lay.t_index] = ubx[lay.t_index] = mo.lift_time_s
        else:
            lbx[lay.t_index], ubx[lay.t_index] = mo.lift_time_bounds_s
        return lbx, ubx

    def all_nodes(self, maps=None) -> tuple[sparse.csc_matrix, np.ndarray, sparse.csc_matrix, np.ndarray,
                                            np.ndarray, np.ndarray, list[str]]:
        """Every node of the NLP: node maps ``(A, b, E)`` (:meth:`node_maps`), objective weights, bounds [rows x
        nodes] and labels, the lift's grid followed by the standing-up phase's (``stand_up<k>``), if any.
        ``maps``: :meth:`node_maps`, when the caller has them."""
        a, b, e = maps if maps is not None else self.node_maps()
        weights, lbg, ubg, labels = self.weights, self.node_lbg, self.node_ubg, list(self.node_labels)
        if self.stand_up is not None:
            up = self.stand_up
            a_up, b_up, e_up = up.node_maps()
            lb_up, ub_up = up.bounds()
            a, b, e = sparse.vstack([a, a_up]).tocsc(), np.concatenate([b, b_up]), sparse.vstack([e, e_up]).tocsc()
            weights = np.concatenate([weights, up.weights])
            lbg, ubg = np.hstack([lbg, lb_up]), np.hstack([ubg, ub_up])
            labels += up.labels
        return a, b, e, weights, lbg, ubg, labels

    def held_mask(self) -> np.ndarray:
        """[rows x nodes] bool: the node rows the grid holds at every node of the NLP (the lift's, then the
        standing-up phase's): every row at a node that holds every block, a block's rows at its constraint-only
        nodes."""
        held_at = self.node_blocks + ([] if self.stand_up is None else self.stand_up.node_blocks)
        block = np.array(self._row_block)
        return np.column_stack([np.ones(len(block), bool) if b is None else np.isin(block, sorted(b))
                                for b in held_at])

    def node_terms(self, maps=None, active: np.ndarray | None = None):
        """The nodes of the NLP as :class:`liftpin.problem.assembly.NodeTerms`, with the working set ``active``
        [rows x nodes] (None: every held row with a finite bound)."""
        a, b, e, weights, lbg, ubg, _ = self.all_nodes(maps)
        held_at = self.node_blocks + ([] if self.stand_up is None else self.stand_up.node_blocks)
        full = np.array([h is None for h in held_at])
        names = sorted(set(self._row_block))
        return NodeTerms(sparse.csr_matrix(a), b, sparse.csr_matrix(e), weights, lbg, ubg, self.held_mask(), full,
                         {n: self.block_rows(n) for n in names}, active)

    def node_keys(self) -> list[tuple[str, float]]:
        """Every node of the NLP as (phase, normalised time): the lift's (``"lift"``, s) then the standing-up
        phase's (``"stand_up"``, σ). A node keeps its key when the grid gains nodes (its index does not)."""
        keys = [("lift", float(v)) for v in self.spline.s]
        if self.stand_up is not None:
            keys += [("stand_up", float(v)) for v in self.stand_up.s]
        return keys

    def node_slack(self, x: np.ndarray) -> np.ndarray:
        """[rows x nodes]: how far inside its node bounds (node margins included) each held row of ``x`` lies at
        every node of the NLP (negative: violated by that much; +inf for a row not held there or without a
        finite bound), in the rows' normalised units."""
        z = self.node_inputs(x, self.spline.s)
        if self.stand_up is not None:
            z = np.hstack([z, self.stand_up.node_inputs(x, self.stand_up.s)])
        g = self.node_rows(z)[0]
        _, _, _, _, lbg, ubg, _ = self.all_nodes()
        with np.errstate(invalid="ignore"):
            slack = np.minimum(g - lbg, ubg - g)
        slack = np.where(np.isnan(slack), -np.inf, slack)
        return np.where(self.held_mask(), slack, np.inf)

    def tie(self) -> Tie:
        """The decision variables the problem's linear identities tie together
        (:class:`liftpin.problem.assembly.Tie`): a static start holds the first three control points of every
        joint equal (``static_start``), a static end the last three (``static_end``); with a standing-up phase
        its first three points equal the set-down posture (``stand_up_start``) and its last three are equal
        (``stand_up_static_end``). A block named in ``constraints.disabled`` ties nothing. The tied rows are then
        identities, left out of the NLP (:meth:`global_terms`)."""
        lay, disabled = self.layout, self.task.constraints.disabled
        src = np.arange(lay.nx)
        n_c = lay.n_ctrl

        def tie(i: int, to: int) -> None:
            src[i] = src[to]

        for j in range(lay.n):
            if "static_start" not in disabled:
                tie(lay.p_index(1, j), lay.p_index(0, j))
                tie(lay.p_index(2, j), lay.p_index(0, j))
            if "static_end" not in disabled:
                tie(lay.p_index(n_c - 3, j), lay.p_index(n_c - 1, j))
                tie(lay.p_index(n_c - 2, j), lay.p_index(n_c - 1, j))
            if self.stand_up is not None:
                if "stand_up_start" not in disabled:
                    for i in range(3):
                        tie(lay.r_index(i, j), lay.p_index(n_c - 1, j))
                if "stand_up_static_end" not in disabled:
                    n_r = lay.n_return_ctrl
                    tie(lay.r_index(n_r - 3, j), lay.r_index(n_r - 1, j))
                    tie(lay.r_index(n_r - 2, j), lay.r_index(n_r - 1, j))
        return Tie(src)

    def tied_blocks(self) -> tuple[str, ...]:
        """The global blocks that :meth:`tie` makes identities."""
        names = ["static_start", "static_end"] + (["stand_up_start", "stand_up_static_end"] if self.stand_up
                                                   is not None else [])
        return tuple(n for n in names if n not in self.task.constraints.disabled)

    def build(self, options: dict | None = None, active: np.ndarray | None = None,
              tied: bool = True) -> tuple[BuiltNLP, list[str]]:
        """The IPOPT solver of the node-assembled NLP (:mod:`liftpin.problem.assembly`) on the current grid, with
        the working set ``active`` [rows x nodes] (None: every held row with a finite bound) and, with ``tied``,
        over the free variables of :meth:`tie` only; and the names of its rows (``<node label>:<row>`` then the
        global ones)."""
        maps = self.node_maps()
        glob, glob_names, tie = self.global_functions(tied, maps)
        nodes = self.node_terms(maps, active)
        nv = self.flavour.nz_variables
        full = node_derivatives(self.node_function, nv, f"{self.name}_node")
        working = nodes.working_set()
        needed = {n for n, rows in nodes.blocks.items() if np.any(working[np.ix_(rows, ~nodes.full)])}
        blocks = {n: node_derivatives(self.block_function(n), nv, f"{self.name}_{n}") for n in sorted(needed)}
        sv = self.task.solver
        built = build_nlp(nodes, glob, tie, N_PARAMS, ipopt_options(sv, options), full, blocks, f"{self.name}_node",
                          (2.0 if self.flavour.kind == "sagittal" else 5.0) if sv.progress else None)
        _, _, _, _, _, _, labels = self.all_nodes(maps)
        names = [f"{labels[k]}:{self.node_names[r]}" for k, r in zip(built.nlp.row_node, built.nlp.row_in_fn,
                                                                       strict=True)] + glob_names
        built.names = names
        built.node_keys = self.node_keys()
        return built, names

    # ----------------------------------------------------------------------------------------------------------
    def report_function(self) -> ca.Function:
        """``z -> named outputs`` of every report quantity (see :mod:`liftpin.solution` for names and units)."""
        if self._report is None:
            fl = self.flavour
            z = ca.SX.sym("z", fl.nz_variables)
            nq = fl.quantities(z)
            dofs = list(nq.tau_upper)
            outs: dict[str, ca.SX] = {
                "q": nq.q, "v": nq.v, "a": nq.a, "tau": nq.tau,
                "tau_upper": ca.vertcat(*[nq.tau_upper[d] for d in dofs]),
                "tau_lower": ca.vertcat(*[nq.tau_lower[d] for d in dofs]),
                "box_centre": nq.box["centre"], "box_acceleration": nq.box["a_centre"], "effort": nq.effort,
                "body_points": ca.horzcat(*[pt for _, pt, _ in nq.body_points]),
                "trunk_inclination": nq.trunk_inclination,
            }
            for c in nq.contacts:
                outs[f"wrench_{c.label or 'feet'}"] = c.wrench
                outs[f"p_sole_{c.label or 'feet'}"] = c.p_sole
            for h in fl.hand_labels:
                outs[f"grip_{h or 'hands'}"] = nq.grips[h]
                outs[f"hand_force_{h or 'hands'}"] = nq.hand_forces[h]
                outs[f"hand_moment_{h or 'hands'}"] = nq.hand_moments[h]
            for key, value in nq.extra.items():
                if not key.startswith("R_"):
                    outs[key] = value
            static = fl.quantities(z, static=True)
            outs["l5s1_static_compression"] = static.extra["l5s1_compression"]
            self._report = ca.Function("report", [fl.node_input(z)], list(outs.values()), ["z"], list(outs))
        return self._report

    def sample(self, x: np.ndarray, s: np.ndarray) -> dict[str, np.ndarray]:
        """Every report quantity of ``x`` at normalised times ``s`` (arrays with time along axis 0), plus
        ``time`` [s] and ``s``."""
        s = np.asarray(s, dtype=float)
        return self.report_at(self.node_inputs(x, s), s * float(x[self.layout.t_index]), s)

    def report_at(self, z: np.ndarray, time: np.ndarray, s: np.ndarray) -> dict[str, np.ndarray]:
        """Every report quantity of the node inputs ``z`` [nz x len(s)] (arrays with time along axis 0), plus
        ``time`` [s] and ``s``."""
        fn = self.report_function().map(len(s))
        outs = fn(z)
        traj = {"time": time, "s": s}
        for name, value in zip(fn.name_out(), outs, strict=True):
            arr = np.array(value)
            if arr.shape[1] == len(s):
                traj[name] = arr.T  # [time x entries]
            else:  # a matrix per node, stacked side by side: [time x rows x cols]
                traj[name] = arr.reshape(arr.shape[0], len(s), -1).transpose(1, 0, 2)
        return traj
