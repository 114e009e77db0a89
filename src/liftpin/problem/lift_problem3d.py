"""The 3D lift NLP (``full40``): the 2D formulation plus Table 1 rows 6-9 of Zaman et al. (2021).

Decision vector ``x``, in this order: spline control points ``P`` [n_ctrl x 38] (joint by joint), ``W_R/100``,
``W_L/100`` (hand loads, hectonewtons), ``T`` [s], then per node the two foot wrenches divided by 100
(``w_r``, ``w_l``: 12 values per node). Global constraints: static start and end, box centre at its start and end
locations, kinematic symmetry ``|P_right - P_left| ≤ 0.1 rad`` on every paired joint (control points, so it holds at
every instant), and ``0 ≤ W_R - W_L ≤ 20 N`` (Eq. 12). Objective as in 2D with ``W = W_R + W_L``.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
from scipy import sparse

from liftpin.exceptions import LiftpinError
from liftpin.model import LoadedModel
from liftpin.problem import constraints3d
from liftpin.problem.blocks import Block, stack
from liftpin.problem.box_load import centre_above_grip
from liftpin.problem.nlp import BuiltNLP, GlobalTerms, NodeTerms, build_named
from liftpin.problem.node3d import Lift3D
from liftpin.problem.splines import basis, node_entries, trapezoid_weights
from liftpin.subject import Subject
from liftpin.task import LiftTask

WEIGHT_SCALE_N = 100.0
WRENCH_SCALE = 100.0
SYMMETRY_RAD = 0.1
WEIGHT_DIFFERENCE_N = (0.0, 20.0)


class LiftProblem3D:
    """Builds the IPOPT problem of a 3D lift task."""

    def __init__(self, task: LiftTask, subject: Subject, loaded: LoadedModel) -> None:
        self.task, self.subject, self.loaded = task, subject, loaded
        if task.motion.start_posture_rad or task.motion.end_posture_rad:
            raise LiftpinError("motion.start_posture_rad / end_posture_rad are 2D options; the 3D problem does not "
                               "support fixed postures yet")
        self.m3 = Lift3D(task, subject, loaded)
        sv = task.solver
        self.n_ctrl, self.n = sv.n_control_points, self.m3.n
        self.n_nodes = sv.n_nodes
        self.spline = basis(self.n_ctrl, np.linspace(0.0, 1.0, self.n_nodes))
        self.n_p = self.n_ctrl * self.n
        self.i_wr, self.i_wl, self.i_t = self.n_p, self.n_p + 1, self.n_p + 2
        self.i_wrench = self.n_p + 3
        self.nx = self.i_wrench + 12 * self.n_nodes
        z = ca.SX.sym("z", self.m3.nz)
        nq = self.m3.quantities(z)
        blocks = [b for fn in constraints3d.NODE_CONSTRAINTS for b in fn(self.m3, nq)]
        g, lbg, ubg, names = stack(blocks)
        objective = nq.c_effort * nq.duration * nq.effort
        g, objective = ca.cse([g, objective])
        self.node_function = ca.Function("lift3d_node", [z], [g, objective], ["z"], ["g", "o"])
        self.node_names = names
        self.node_lbg = np.repeat(lbg[:, None], self.n_nodes, axis=1)
        self.node_ubg = np.repeat(ubg[:, None], self.n_nodes, axis=1)
        self.node_lbg[names.index("box_clears_table"), -1] = -np.inf
        self.quantities = nq

    def p_index(self, i: int, j: int) -> int:
        return j * self.n_ctrl + i

    def node_maps(self):
        sp, nz, n = self.spline, self.m3.nz, self.n
        rows, cols, vals, e_rows = [], [], [], []
        for k in range(self.n_nodes):
            base = k * nz
            r, c, v = node_entries(sp, k, n, base, self.p_index)
            rows, cols, vals = rows + r, cols + c, vals + v
            for c in range(12):
                rows.append(base + 3 * n + c)
                cols.append(self.i_wrench + 12 * k + c)
                vals.append(WRENCH_SCALE)
            for c, col in enumerate((self.i_wr, self.i_wl, self.i_t)):
                rows.append(base + 3 * n + 12 + c)
                cols.append(col)
                vals.append(WEIGHT_SCALE_N if c < 2 else 1.0)
            e_rows.append(base + 3 * n + 15)
        shape = (self.n_nodes * nz, self.nx)
        a = sparse.csc_matrix((vals, (rows, cols)), shape=shape)
        e = sparse.csc_matrix((np.ones(len(e_rows)), (e_rows, np.zeros(len(e_rows), int))),
                              shape=(self.n_nodes * nz, 2))
        return a, np.zeros(self.n_nodes * nz), e

    def global_terms(self, x: ca.SX, p: ca.SX):
        m, task = self.m3, self.task
        ctrl = ca.reshape(x[: self.n_p], self.n_ctrl, self.n)
        blocks = [
            Block("static_start", ca.vec(ctrl[1:3, :] - ctrl[0:2, :]), 0.0, 0.0),
            Block("static_end", ca.vec(ctrl[-2:, :] - ctrl[-3:-1, :]), 0.0, 0.0),
        ]
        tree = m.dyn.tree
        for label, loc, row in (("box_start", task.start, 0), ("box_end", task.end, -1)):
            q = m.full_q(ctrl[row, :].T)
            fp = tree.forward(q)
            from liftpin.dynamics.kinematics import frame_placement

            grips = [frame_placement(tree, fp, tree.frame_id(f"grip_{s}"))[1] for s in "rl"]
            centre = 0.5 * (grips[0] + grips[1])
            bottom = centre[2] + centre_above_grip(task.box) - task.box.height_m / 2
            blocks.append(Block(label, ca.vertcat(centre[0] - loc.box_x_m, centre[1], bottom - loc.box_bottom_z_m),
                                0.0, 0.0, ["x", "y", "z"]))
        pairs = [(j, m.independent.index(name[:-2] + "_l")) for j, name in enumerate(m.independent)
                 if name.endswith("_r")]
        sym = ca.vertcat(*[ctrl[:, jr] - ctrl[:, jl] for jr, jl in pairs])
        blocks.append(Block("kinematic_symmetry", sym, -SYMMETRY_RAD, SYMMETRY_RAD))
        blocks.append(Block("hand_load_difference", WEIGHT_SCALE_N * (x[self.i_wr] - x[self.i_wl]),
                            *WEIGHT_DIFFERENCE_N))
        blocks += self.experiment_blocks(x, ctrl)
        g, lbg, ubg, names = stack(blocks)
        total = WEIGHT_SCALE_N * (x[self.i_wr] + x[self.i_wl])
        return GlobalTerms(-p[1] * ca.log(total + 10.0), g, lbg, ubg), names

    def experiment_blocks(self, x: ca.SX, ctrl: ca.SX) -> list[Block]:
        """Measured joint angles (per side) and per-foot vertical GRFs, when the task has them (Table 1 rows 12-13)."""
        from liftpin.experiment import grf_targets, posture_targets

        blocks = []
        targets = posture_targets(self.task, self.m3.independent)
        if targets:
            b = basis(self.n_ctrl, np.array([s for s, _ in targets]))
            tol = self.task.experiment.tolerance_rad
            for k, (s, values) in enumerate(targets):
                q_s = ca.mtimes(ca.DM(b.values[k : k + 1, :]), ctrl).T
                idx = [j for j, v in enumerate(values) if np.isfinite(v)]
                blocks.append(Block(f"experiment_posture_s{s:.2f}", ca.vertcat(*[q_s[j] - values[j] for j in idx]),
                                    -tol, tol, [self.m3.independent[j] for j in idx]))
        tol_n = self.task.experiment.grf_tolerance_N
        for s, right, left in grf_targets(self.task):
            u = s * (self.n_nodes - 1)  # the wrenches live at the nodes: interpolate linearly between two of them
            k0 = min(int(np.floor(u)), self.n_nodes - 2)
            frac = u - k0
            fz = []
            for side in range(2):
                col = [self.i_wrench + 12 * k + 6 * side + 2 for k in (k0, k0 + 1)]
                fz.append(WRENCH_SCALE * ((1 - frac) * x[col[0]] + frac * x[col[1]]))
            blocks.append(Block(f"experiment_grf_s{s:.2f}", ca.vertcat(fz[0] - right, fz[1] - left), -tol_n, tol_n,
                                ["right", "left"]))
        return blocks

    def bounds(self):
        lbx, ubx = np.full(self.nx, -np.inf), np.full(self.nx, np.inf)
        joints = {j.name: j for j in self.loaded.skeleton.joints}
        for j, name in enumerate(self.m3.independent):
            for i in range(self.n_ctrl):
                lbx[self.p_index(i, j)], ubx[self.p_index(i, j)] = joints[name].lower, joints[name].upper
        mo = self.task.motion
        if self.task.objective.kind == "min_effort":
            half = mo.box_weight_N / 2 / WEIGHT_SCALE_N
            lbx[[self.i_wr, self.i_wl]] = ubx[[self.i_wr, self.i_wl]] = half
        else:
            lbx[[self.i_wr, self.i_wl]] = mo.weight_bounds_N[0] / 2 / WEIGHT_SCALE_N
            ubx[[self.i_wr, self.i_wl]] = mo.weight_bounds_N[1] / 2 / WEIGHT_SCALE_N
        if mo.lift_time_s is not None:
            lbx[self.i_t] = ubx[self.i_t] = mo.lift_time_s
        else:
            lbx[self.i_t], ubx[self.i_t] = mo.lift_time_bounds_s
        return lbx, ubx

    def build(self, ipopt_options: dict | None = None) -> tuple[BuiltNLP, list[str]]:
        x = ca.SX.sym("x", self.nx)
        p = ca.SX.sym("p", 2)
        glob, glob_names = self.global_terms(x, p)
        a, b, e = self.node_maps()
        nodes = NodeTerms(self.node_function, a, b, e, trapezoid_weights(self.spline.s), self.node_lbg, self.node_ubg)
        return build_named(x, p, nodes, self.node_names, glob, glob_names, self.task.solver, "full40_node", 5.0,
                           ipopt_options)
