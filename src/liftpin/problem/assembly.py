"""An NLP whose constraints and objective are sums over time nodes, assembled per node from tapes, for IPOPT.

Each node k sees a small input vector ``z_k = A_k x + b_k + E_k p`` (a sparse linear map of the decision vector
``x`` and the objective weights ``p``: spline values and derivatives of the joints, the hand loads, the lift
time, ...). One SX function of ``z`` gives the node's constraint rows ``g(z)`` and objective term ``o(z)``; its
derivatives with respect to the first ``nv`` entries of ``z`` are built once for one node and evaluated at all
nodes of a batch at once (:class:`liftpin.kernels.Tape`). The NLP IPOPT receives is

    f = Σ_k w_k o(z_k) + f_glob(x, p)
    g = [the working set's node rows; g_glob(x, p)]
    ∂g/∂x = (rows of ∂g/∂z(z_k)) A_k;   ∇²L = Σ_k A_kᵀ (σ w_k ∇²o + Σ_i λ_ki ∇²g_i)(z_k) A_k + ∇²L_glob

which are exactly CasADi's own derivatives (tests/test_nlp_derivatives.py), assembled by the sparse chain rule of
the native kernels in a fixed order.

**Working set.** Of the node rows the grid holds (every row at an objective node, a block's rows at its
constraint-only nodes), only those of the *working set* (``NodeTerms.active``) are given to IPOPT: an interior
point method factors every row in every iteration, and most rows lie far from their bounds. The solve chooses the
set and checks every held row after each run (:mod:`liftpin.solve`); a row left out is never assumed to hold.

**Evaluation.** At a node that holds every row (an objective node) the node function's own derivatives are
evaluated; at a constraint-only node each block it holds is evaluated by its own cut of the node function (a
clearance row costs the kinematics, not the 40-DOF inverse dynamics). f and g at one point share one evaluation,
as do the gradient and the Jacobian. No MX graph is built: building an NLP for another working set or grid takes
milliseconds.
"""

from __future__ import annotations

import hashlib
import time
from collections import OrderedDict
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
from scipy import sparse

from liftpin.kernels import Pattern, Tape, native


# --- the per-node derivatives -----------------------------------------------------------------------------------
@dataclass
class NodeDerivatives:
    """Tapes of one node-level SX function ``fn: z -> (g, o)`` and of its derivatives with respect to ``z[:nv]``:

    - ``value``: ``z -> (g [ng], o [1])``;
    - ``jac``: ``z -> (∇o [nv], ∂g/∂z [ng x nv])``;
    - ``hess``: ``(z, σ, λ [ng]) -> triu(∇²(σ o + λᵀ g)) [nv x nv]``.
    """

    name: str
    ng: int
    nv: int
    value: Tape
    jac: Tape
    hess: Tape

    @classmethod
    def of(cls, fn: ca.Function, nv: int, name: str, key: str) -> NodeDerivatives:
        """The derivatives of ``fn`` (its tapes cached on disk under ``key``, a digest of ``fn``, and ``nv``)."""
        nz, ng = fn.size1_in(0), fn.size1_out(0)
        built: dict[str, ca.Function] = {}

        def derive() -> dict[str, ca.Function]:
            if not built:
                z = ca.SX.sym("z", nz)
                zv = z[:nv]
                g, o = fn(z)
                sigma, lam = ca.SX.sym("sigma"), ca.SX.sym("lam", ng)
                built["value"] = ca.Function(f"{name}_value", [z], [g, o])
                built["jac"] = ca.Function(f"{name}_jac", [z], [ca.gradient(o, zv), ca.jacobian(g, zv)])
                hess = ca.hessian(sigma * o + ca.dot(lam, g), zv)[0]
                built["hess"] = ca.Function(f"{name}_hess", [z, sigma, lam], [ca.triu(hess)])
            return built

        tapes = {kind: Tape.cached([key, str(nv), kind], lambda kind=kind: derive()[kind])
                 for kind in ("value", "jac", "hess")}
        return cls(name, ng, nv, tapes["value"], tapes["jac"], tapes["hess"])


def function_digest(fn: ca.Function) -> str:
    """A digest of an SX function's algorithm (its serialisation): the key of the tapes derived from it."""
    return hashlib.sha256(fn.serialize().encode()).hexdigest()[:24]


_DERIVATIVES: OrderedDict[tuple, NodeDerivatives] = OrderedDict()
DERIVATIVES_KEPT = 96  # node and block functions of the most recent problems (a sweep builds one per person)


def node_derivatives(fn: ca.Function, nv: int, name: str) -> NodeDerivatives:
    """:meth:`NodeDerivatives.of`, kept in memory by the function (by identity) for the next build."""
    key = (id(fn), nv)
    if key in _DERIVATIVES and _DERIVATIVES[key][0] is fn:
        _DERIVATIVES.move_to_end(key)
        return _DERIVATIVES[key][1]
    derivs = NodeDerivatives.of(fn, nv, name, function_digest(fn))
    _DERIVATIVES[key] = (fn, derivs)
    while len(_DERIVATIVES) > DERIVATIVES_KEPT:
        _DERIVATIVES.popitem(last=False)
    return derivs


# --- what the problem gives ---------------------------------------------------------------------------------------
@dataclass
class NodeTerms:
    """The nodes of the NLP (both phases, stacked) and the working set.

    ``a`` [(N·nz) x nx], ``b`` [N·nz], ``e`` [(N·nz) x np]: ``z_k = A_k x + b_k + E_k p``, node-major.
    ``weights`` [N]: objective weights w_k (0 at a constraint-only node). ``lbg``/``ubg`` [ng x N]: node bounds.
    ``held`` [ng x N]: the rows the grid holds at each node. ``full`` [N]: the nodes evaluated with the whole
    node function (every row held there). ``active`` [ng x N]: the working set, the held rows given to IPOPT
    (None: every held row with a finite bound). ``blocks``: block name -> its rows in the node function.
    """

    a: sparse.csr_matrix
    b: np.ndarray
    e: sparse.csr_matrix
    weights: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    held: np.ndarray
    full: np.ndarray
    blocks: dict[str, np.ndarray]
    active: np.ndarray | None = None

    @property
    def n_nodes(self) -> int:
        return len(self.weights)

    def working_set(self) -> np.ndarray:
        """[ng x N] bool: the rows given to IPOPT (the held rows with a finite bound, by default)."""
        finite = np.isfinite(self.lbg) | np.isfinite(self.ubg)
        active = self.held if self.active is None else (self.active & self.held)
        return active & finite


@dataclass
class GlobalTerms:
    """The part that is not per node: SX expressions of the SX decision vector ``x`` and parameters ``p``."""

    f: ca.SX
    g: ca.SX
    lbg: np.ndarray
    ubg: np.ndarray


@dataclass
class GlobalFunctions:
    """:class:`GlobalTerms` over the free variables ``xi`` of a :class:`Tie`, with their derivatives:
    ``f(xi, p) -> (f, ∇f)``, ``g(xi, p) -> (g, ∂g/∂xi)``, ``h(xi, p, σ, λ) -> triu ∇²(σ f + λᵀ g)``. They do
    not change with the grid, so a problem makes them once."""

    f: ca.Function
    g: ca.Function
    h: ca.Function
    lbg: np.ndarray
    ubg: np.ndarray

    @classmethod
    def of(cls, x_sx: ca.SX, p_sx: ca.SX, glob: GlobalTerms, tie: Tie) -> GlobalFunctions:
        xi = ca.SX.sym("xi", tie.n_free)
        x_of_xi = tie.expand_sx(xi)
        f, g = ca.substitute(glob.f, x_sx, x_of_xi), ca.substitute(glob.g, x_sx, x_of_xi)
        lam_f, lam_g = ca.SX.sym("lam_f"), ca.SX.sym("lam_gg", g.numel())
        return cls(ca.Function("f_glob", [xi, p_sx], [f, ca.gradient(f, xi)]),
                   ca.Function("g_glob", [xi, p_sx], [g, ca.jacobian(g, xi)]),
                   ca.Function("h_glob", [xi, p_sx, lam_f, lam_g],
                               [ca.triu(ca.hessian(lam_f * f + ca.dot(lam_g, g), xi)[0])]),
                   np.asarray(glob.lbg, dtype=float), np.asarray(glob.ubg, dtype=float))

    @property
    def n_rows(self) -> int:
        return self.g.size1_out(0)


@dataclass(frozen=True)
class Tie:
    """Decision variables tied to others by linear identities of the problem (a static start holds the first
    three control points of every joint equal, ...): ``x[i] = x[source[i]]``. IPOPT then sees only the free
    entries ``x[free]`` (``source[free] == free``), ``xi``, and the identities are exact, not rows to satisfy.
    """

    source: np.ndarray  # [nx] int

    @classmethod
    def none(cls, nx: int) -> Tie:
        return cls(np.arange(nx))

    @property
    def free(self) -> np.ndarray:
        return np.flatnonzero(self.source == np.arange(len(self.source)))

    @property
    def n_free(self) -> int:
        return len(self.free)

    @property
    def position(self) -> np.ndarray:
        """[nx]: the index in ``xi`` of each entry's source."""
        pos = np.full(len(self.source), -1)
        pos[self.free] = np.arange(self.n_free)
        return pos[self.source]

    def expand(self, xi: np.ndarray) -> np.ndarray:
        """The full decision vector of ``xi``."""
        return np.asarray(xi, dtype=float)[self.position]

    def expand_sx(self, xi: ca.SX) -> ca.SX:
        return ca.vertcat(*[xi[int(k)] for k in self.position])

    def reduce(self, x: np.ndarray) -> np.ndarray:
        """The free entries of a full vector."""
        return np.asarray(x, dtype=float)[self.free]

    def reduce_bounds(self, lbx: np.ndarray, ubx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of ``xi``: the intersection of the bounds of every entry tied to it."""
        lo, hi = np.full(self.n_free, -np.inf), np.full(self.n_free, np.inf)
        np.maximum.at(lo, self.position, np.asarray(lbx, dtype=float))
        np.minimum.at(hi, self.position, np.asarray(ubx, dtype=float))
        return lo, hi

    def columns(self, a: sparse.spmatrix) -> sparse.csr_matrix:
        """``a @ T`` for ``x = T xi``: every column moved to its source's position (duplicates summed)."""
        coo = sparse.coo_matrix(a)
        out = sparse.csr_matrix((coo.data, (coo.row, self.position[coo.col])), shape=(a.shape[0], self.n_free))
        out.sum_duplicates()
        out.sort_indices()
        return out


# --- one batch: a function evaluated at several nodes ---------------------------------------------------------------
class _Batch:
    """One node-level function (the whole node function, or one block's cut) at the nodes ``nodes``, with the
    rows of it that the working set gives to IPOPT, and the plans that put its values into f, g, their
    derivatives and the Hessian."""

    def __init__(self, derivs: NodeDerivatives, nodes: np.ndarray, rows_in_fn: np.ndarray, node_pos: np.ndarray,
                 out_rows: np.ndarray, weights: np.ndarray | None, a_csr: sparse.csr_matrix, nz: int) -> None:
        self.d = derivs
        self.nodes = nodes  # [m] node indices
        self.m = len(nodes)
        self.rows_in_fn, self.node_pos, self.out_rows = rows_in_fn, node_pos, out_rows  # selected rows
        self.weights = weights  # [m] objective weights, or None (no objective)
        nv = derivs.nv
        # the rows of A feeding the differentiated entries of these nodes, node-major [(m·nv) x nx]
        self.a_var = a_csr[(nodes[:, None] * nz + np.arange(nv)[None, :]).ravel()].tocsr()
        self.a_var.sort_indices()
        self.g_index = rows_in_fn * self.m + node_pos  # into the value tape's g [ng x m], flattened
        # Hessian pattern of one node (upper triangle), from the tape's output sparsity
        h_row, h_col = derivs.hess.out_patterns[0].triplets()
        self.h_row, self.h_col = h_row.astype(np.int32), h_col.astype(np.int32)
        self.a_ptr = self.a_var.indptr.astype(np.int64)
        self.a_col = self.a_var.indices.astype(np.int32)
        self.a_val = np.ascontiguousarray(self.a_var.data, dtype=float)
        # the batch's node inputs [nz x m] as one gather from the stacked node inputs [N*nz]
        self.z_gather = (np.arange(nz)[:, None] + nodes[None, :] * nz).astype(np.int64)
        # the Hessian tape's input buffer [nz + 1 + ng x m]: z, σ w_k, λ (rows not selected stay 0)
        self.h_in = np.zeros((nz + 1 + derivs.ng, self.m))
        self.h_lam = ((nz + 1 + rows_in_fn) * self.m + node_pos).astype(np.int64)  # flat positions of λ
        if weights is not None:
            self.h_weights = np.asarray(weights, dtype=float)
        self.h_args = (self.m, nv, len(self.h_row), self.h_row.ctypes.data, self.h_col.ctypes.data)
        self.a_args = (self.a_ptr.ctypes.data, self.a_col.ctypes.data, self.a_val.ctypes.data)

    def jac_triplets(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(output row, x column, index into the Jacobian tape's values [nnz x m] flattened, A coefficient) of
        every term of the selected rows' Jacobian (the selected rows in order, each row's Jacobian entries in
        the tape's order, each entry's map coefficients in column order)."""
        pat = self.d.jac.out_patterns[1]  # [ng x nv]
        jr, jc = pat.triplets()
        order = np.argsort(jr, kind="stable")  # the tape's entries row by row
        row_ptr = np.concatenate([[0], np.cumsum(np.bincount(jr, minlength=self.d.ng))])
        # (selected row, Jacobian entry) pairs
        sel = _expand(row_ptr[self.rows_in_fn], np.diff(row_ptr)[self.rows_in_fn])
        pair_row = np.repeat(np.arange(len(self.rows_in_fn)), np.diff(row_ptr)[self.rows_in_fn])
        entry = order[sel]
        node = self.node_pos[pair_row]
        a_row = node * self.d.nv + jc[entry]
        counts = np.diff(self.a_ptr)[a_row]
        term = _expand(self.a_ptr[a_row], counts)
        pair = np.repeat(np.arange(len(a_row)), counts)
        return (self.out_rows[pair_row][pair].astype(np.int64), self.a_col[term].astype(np.int64),
                (entry * self.m + node)[pair].astype(np.int64), self.a_val[term])

    def grad_triplets(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(x column, index into the gradient values [nv x m] flattened, w_k · A coefficient) of the objective's
        gradient terms (nodes in order, entries in the tape's order)."""
        if self.weights is None:
            z = np.zeros(0, np.int64)
            return z, z, np.zeros(0)
        entries = self.d.jac.out_patterns[0].row  # [nv x 1]
        weighted = np.flatnonzero(self.weights != 0)
        node = np.repeat(weighted, len(entries))
        entry = np.tile(np.arange(len(entries)), len(weighted))
        a_row = node * self.d.nv + entries[entry]
        counts = np.diff(self.a_ptr)[a_row]
        term = _expand(self.a_ptr[a_row], counts)
        pair = np.repeat(np.arange(len(a_row)), counts)
        return (self.a_col[term].astype(np.int64), (entry * self.m + node)[pair].astype(np.int64),
                self.weights[node][pair] * self.a_val[term])


def _expand(starts: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """The concatenated ranges ``starts[i] .. starts[i] + counts[i] - 1``."""
    counts = np.asarray(counts, dtype=np.int64)
    total = int(counts.sum())
    if total == 0:
        return np.zeros(0, np.int64)
    offsets = np.cumsum(counts) - counts
    return np.repeat(np.asarray(starts, dtype=np.int64) - offsets, counts) + np.arange(total)


# --- the NLP -------------------------------------------------------------------------------------------------------
class AssembledNLP:
    """f, g and their derivatives of :class:`NodeTerms` + :class:`GlobalTerms`, evaluated by tapes and
    assembled by the native kernels; ``row_node`` / ``row_in_fn`` name each node row given to IPOPT."""

    def __init__(self, nodes: NodeTerms, glob: GlobalFunctions, full: NodeDerivatives,
                 blocks: dict[str, NodeDerivatives], tie: Tie, n_params: int) -> None:
        self.tie = tie
        self.nx, self.npar = tie.n_free, n_params
        self.nodes = nodes
        nz = nodes.a.shape[0] // nodes.n_nodes
        self.nz = nz
        ng = nodes.lbg.shape[0]
        active = nodes.working_set()
        a_csr = tie.columns(sparse.csr_matrix(nodes.a))
        self.a_csr, self.e_csr = a_csr, sparse.csr_matrix(nodes.e)
        self.b = np.asarray(nodes.b, dtype=float)
        # rows given to IPOPT, in order: the full nodes node by node (row order), then each block's nodes
        full_nodes = np.flatnonzero(nodes.full)
        self.batches: list[_Batch] = []
        row_node, row_fn = [], []
        out = 0

        def take(derivs: NodeDerivatives, at: np.ndarray, fn_rows: np.ndarray, weights) -> None:
            nonlocal out
            sel = active[np.ix_(fn_rows, at)]  # [rows of fn x nodes]
            node_pos, r_local = np.nonzero(sel.T)  # node-major order
            rows_node = at[node_pos]
            n = len(node_pos)
            out_rows = np.arange(out, out + n)
            out += n
            row_node.append(rows_node)
            row_fn.append(fn_rows[r_local])
            self.batches.append(_Batch(derivs, at, r_local, node_pos, out_rows, weights, a_csr, nz))

        if len(full_nodes):
            take(full, full_nodes, np.arange(ng), nodes.weights[full_nodes])
        others = np.flatnonzero(~nodes.full)
        for name, rows in nodes.blocks.items():
            at = others[np.any(active[np.ix_(rows, others)], axis=0)] if len(others) else others
            if len(at):
                take(blocks[name], at, rows, None)
        self.row_node = np.concatenate(row_node) if row_node else np.zeros(0, int)
        self.row_in_fn = np.concatenate(row_fn) if row_fn else np.zeros(0, int)
        self.n_node_rows = out
        # global terms
        self.f_glob, self.g_glob, self.h_glob = glob.f, glob.g, glob.h
        self.n_glob = glob.n_rows
        self.ng = out + self.n_glob
        self.lbg = np.concatenate([nodes.lbg[self.row_in_fn, self.row_node], glob.lbg])
        self.ubg = np.concatenate([nodes.ubg[self.row_in_fn, self.row_node], glob.ubg])
        self._plan()
        self._cache_x: bytes | None = None
        self._cache_jx: bytes | None = None
        self._cache_z: bytes | None = None

    # --- plans -----------------------------------------------------------------------------------------------
    def _plan(self) -> None:
        nx, n_rows = self.nx, self.ng
        # Jacobian: node terms then the global rows; pattern in CasADi's column-major order
        rows, cols, srcs, coefs = [], [], [], []
        for bt in self.batches:
            r, c, s, k = bt.jac_triplets()
            rows.append(r)
            cols.append(c)
            srcs.append(s)
            coefs.append(k)
        jg = self.g_glob.sparsity_out(1)
        g_rows, g_cols = Pattern.of(jg).triplets()
        rows.append(g_rows + self.n_node_rows)
        cols.append(g_cols)
        r_all, c_all = np.concatenate(rows), np.concatenate(cols)
        key = c_all * n_rows + r_all
        uniq, inverse = np.unique(key, return_inverse=True)
        self.jac_sparsity = ca.Sparsity.triplet(n_rows, nx, (uniq % n_rows).tolist(), (uniq // n_rows).tolist())
        offsets = np.cumsum([0] + [len(r) for r in rows])
        nb = len(self.batches)
        self.jac_dst = [inverse[offsets[i]:offsets[i + 1]].astype(np.int64) for i in range(nb)]
        self.jac_src, self.jac_coef = srcs, coefs
        self.jac_glob_dst = inverse[offsets[nb]:].astype(np.int64)
        self.jac_nnz = len(uniq)
        # gradient plans
        self.grad_plans = [bt.grad_triplets() for bt in self.batches]
        # Hessian pattern: every pair of columns a node depends on (its node Hessian is dense), and the global one
        mask = np.zeros((nx, nx), dtype=bool)
        column_sets = set()  # the columns each node depends on; nodes of one knot span share them
        for bt in self.batches:
            ptr, col = bt.a_var.indptr, bt.a_var.indices
            for k in range(bt.m):
                column_sets.add(tuple(np.unique(col[ptr[k * bt.d.nv]:ptr[(k + 1) * bt.d.nv]])))
        for cols_k in column_sets:
            mask[np.ix_(cols_k, cols_k)] = True
        hg = Pattern.of(self.h_glob.sparsity_out(0))
        hr, hc = hg.triplets()
        mask[hr, hc] = True
        mask = np.triu(mask)
        hc_idx, hr_idx = np.nonzero(mask.T)  # column-major: by column, then row
        self.hess_sparsity = ca.Sparsity.triplet(nx, nx, hr_idx.tolist(), hc_idx.tolist())
        # CasADi sorts triplets into its own order: read it back
        sp_r, sp_c = Pattern.of(self.hess_sparsity).triplets()
        self.hess_flat = (sp_r * nx + sp_c).astype(np.int64)
        pos = np.full(nx * nx, -1, dtype=np.int64)
        pos[self.hess_flat] = np.arange(len(self.hess_flat))
        self.hess_glob_dst = pos[hr * nx + hc]
        self.hess_acc = np.zeros(nx * nx)
        sp_r, sp_c = Pattern.of(self.jac_sparsity).triplets()
        check = sp_c * n_rows + sp_r
        if not np.array_equal(check, uniq):  # pragma: no cover (CasADi keeps the sorted order it was given)
            raise RuntimeError("Jacobian pattern order differs from CasADi's")

    # --- evaluation ------------------------------------------------------------------------------------------
    def _z(self, x: np.ndarray, p: np.ndarray) -> np.ndarray:
        """Node inputs, stacked node-major [N*nz], at ``x``, ``p`` (kept for the next call at the same point)."""
        key = x.tobytes() + p.tobytes()
        if key != self._cache_z:
            z = self.a_csr @ x + self.b
            if self.npar:
                z = z + self.e_csr @ p
            self._z_value, self._cache_z = z, key
        return self._z_value

    def _values(self, x: np.ndarray, p: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
        key = x.tobytes() + p.tobytes()
        if key != self._cache_x:
            z = self._z(x, p)
            self._vals = [bt.d.value(z[bt.z_gather]) for bt in self.batches]
            self._cache_x = key
        return self._vals

    def f(self, x: np.ndarray, p: np.ndarray) -> float:
        total = 0.0
        for bt, (_, o) in zip(self.batches, self._values(x, p), strict=True):
            if bt.weights is not None:
                total += _dot(bt.weights, o[0])
        fg = self.f_glob(x, p)[0]
        return total + float(fg)

    def g(self, x: np.ndarray, p: np.ndarray, out: np.ndarray) -> None:
        for bt, (g, _) in zip(self.batches, self._values(x, p), strict=True):
            out[bt.out_rows] = g.ravel()[bt.g_index]
        out[self.n_node_rows:] = np.array(self.g_glob(x, p)[0]).ravel()

    def _jacobians(self, x: np.ndarray, p: np.ndarray) -> list[list[np.ndarray]]:
        key = x.tobytes() + p.tobytes()
        if key != self._cache_jx:
            z = self._z(x, p)
            self._jacs = [bt.d.jac(z[bt.z_gather]) for bt in self.batches]
            self._cache_jx = key
        return self._jacs

    def grad_f(self, x: np.ndarray, p: np.ndarray, out: np.ndarray) -> None:
        out[:] = 0.0
        lib = native.library()
        for (cols, src, coef), (grad, _) in zip(self.grad_plans, self._jacobians(x, p), strict=True):
            if len(cols):
                vals = np.ascontiguousarray(grad.ravel())
                lib.lp_scatter(len(cols), native.ptr(cols), native.ptr(src), native.ptr(coef), native.ptr(vals),
                               native.ptr(out))
        out += np.array(self.f_glob(x, p)[1]).ravel()

    def jac_g(self, x: np.ndarray, p: np.ndarray, out: np.ndarray) -> None:
        out[:] = 0.0
        lib = native.library()
        for dst, src, coef, (_, jac) in zip(self.jac_dst, self.jac_src, self.jac_coef, self._jacobians(x, p),
                                            strict=True):
            if len(dst):
                vals = np.ascontiguousarray(jac.ravel())
                lib.lp_scatter(len(dst), native.ptr(dst), native.ptr(src), native.ptr(coef), native.ptr(vals),
                               native.ptr(out))
        jg = self.g_glob(x, p)[1]
        out[self.jac_glob_dst] += np.array(jg.nonzeros()) if jg.nnz() else 0.0

    def hess(self, x: np.ndarray, p: np.ndarray, sigma: float, lam: np.ndarray, out: np.ndarray) -> None:
        z = self._z(x, p)
        lib = native.library()
        acc = self.hess_acc
        nz = self.nz
        for bt in self.batches:
            buf = bt.h_in
            buf[:nz] = z[bt.z_gather]
            if bt.weights is not None:
                np.multiply(bt.h_weights, sigma, out=buf[nz])
            buf.ravel()[bt.h_lam] = lam[bt.out_rows]
            h = bt.d.hess.run(buf)
            lib.lp_hess_assemble(*bt.h_args, h.ctypes.data, *bt.a_args, self.nx, acc.ctypes.data)
        lib.lp_gather_clear(len(self.hess_flat), native.ptr(self.hess_flat), native.ptr(acc), native.ptr(out))
        hg = self.h_glob(x, p, sigma, lam[self.n_node_rows:])
        if hg.nnz():
            out[self.hess_glob_dst] += np.array(hg.nonzeros())


def _dot(w: np.ndarray, v: np.ndarray) -> float:
    """Σ w_k v_k in index order (no BLAS: the same rounding on every CPU)."""
    total = 0.0
    for a, b in zip(w.tolist(), v.tolist(), strict=True):
        total += a * b
    return total


# --- CasADi functions over the assembled NLP, for IPOPT --------------------------------------------------------------
class _Eval(ca.Callback):
    """A CasADi function evaluated by a method of :class:`AssembledNLP` (buffers passed without copies)."""

    def __init__(self, name: str, nlp: AssembledNLP, n_in: list[int], out: list[ca.Sparsity], fn) -> None:
        ca.Callback.__init__(self)
        self.nlp, self._n_in, self._out, self._fn = nlp, n_in, out, fn
        self.construct(name, {"enable_fd": False})

    def get_n_in(self) -> int:
        return len(self._n_in)

    def get_n_out(self) -> int:
        return len(self._out)

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        return ca.Sparsity.dense(self._n_in[i], 1)

    def get_sparsity_out(self, i: int) -> ca.Sparsity:
        return self._out[i]

    def has_eval_buffer(self) -> bool:
        return True

    def eval_buffer(self, arg, res) -> int:
        ins = [np.frombuffer(a, dtype=float) if a is not None else np.zeros(n) for a, n in zip(arg, self._n_in,
                                                                                               strict=True)]
        outs = [np.frombuffer(r, dtype=float) if r is not None else None for r in res]
        self._fn(ins, outs)
        return 0


@dataclass
class BuiltNLP:
    """An IPOPT solver ready to call, with its sizes, build time and row identities."""

    solver: ca.Function
    nx: int
    ng: int
    n_nodes: int
    ng_node: int
    lbg: np.ndarray
    ubg: np.ndarray
    build_s: float
    functions: dict[str, ca.Function] = field(default_factory=dict)
    progress: object | None = None
    names: list[str] = field(default_factory=list)
    node_of_row: np.ndarray = field(default_factory=lambda: np.zeros(0, int))  # -1 for the global rows
    row_in_fn: np.ndarray = field(default_factory=lambda: np.zeros(0, int))  # node function row; -1: global
    nlp: AssembledNLP | None = None
    node_keys: list[tuple[str, float]] = field(default_factory=list)  # (phase, normalised time) of every node

    @property
    def tie(self) -> Tie:
        return self.nlp.tie

    def solve(self, x0: np.ndarray, p, lbx: np.ndarray, ubx: np.ndarray, lam_g0: np.ndarray | None = None,
              lam_x0: np.ndarray | None = None) -> dict[str, np.ndarray]:
        """IPOPT from the full decision vector ``x0`` within ``lbx``/``ubx`` (full vectors; tied entries take
        the intersection of their bounds); ``x`` of the result is full again, ``lam_x`` is that of the free
        entries. ``lam_g0``/``lam_x0``: a warm start's multipliers."""
        tie = self.tie
        lo, hi = tie.reduce_bounds(lbx, ubx)
        xi0 = np.clip(tie.reduce(x0), lo, hi)
        warm = {} if lam_g0 is None else {"lam_g0": lam_g0, "lam_x0": lam_x0}
        res = self.solver(x0=xi0, p=p, lbx=lo, ubx=hi, lbg=self.lbg, ubg=self.ubg, **warm)
        return {"x": tie.expand(np.array(res["x"]).ravel()), "f": float(res["f"]),
                "lam_g": np.array(res["lam_g"]).ravel(), "lam_x": np.array(res["lam_x"]).ravel()}

    def f(self, x: np.ndarray, p) -> float:
        """The objective at the full decision vector ``x``."""
        return self.nlp.f(self.tie.reduce(x), np.asarray(p, dtype=float))

    def g(self, x: np.ndarray, p) -> np.ndarray:
        """The rows given to IPOPT at the full decision vector ``x``."""
        out = np.zeros(self.ng)
        self.nlp.g(self.tie.reduce(x), np.asarray(p, dtype=float), out)
        return out


def build_nlp(nodes: NodeTerms, glob: GlobalFunctions, tie: Tie, n_params: int, options: dict,
              full: NodeDerivatives, blocks: dict[str, NodeDerivatives], label: str = "lift",
              progress_every_s: float | None = None) -> BuiltNLP:
    """The IPOPT solver of ``nodes`` (its working set) + ``glob``, over the free entries of ``tie``."""
    start = time.perf_counter()
    nlp = AssembledNLP(nodes, glob, full, blocks, tie, n_params)
    nx, npar, ng = nlp.nx, nlp.npar, nlp.ng
    scalar, dx, dg = ca.Sparsity.dense(1, 1), ca.Sparsity.dense(nx, 1), ca.Sparsity.dense(ng, 1)

    def f_fn(ins, outs):
        outs[0][0] = nlp.f(ins[0], ins[1])

    def g_fn(ins, outs):
        nlp.g(ins[0], ins[1], outs[0])

    def grad_fn(ins, outs):
        if outs[0] is not None:
            outs[0][0] = nlp.f(ins[0], ins[1])
        if outs[1] is not None:
            nlp.grad_f(ins[0], ins[1], outs[1])

    def jac_fn(ins, outs):
        if outs[0] is not None:
            nlp.g(ins[0], ins[1], outs[0])
        if outs[1] is not None:
            nlp.jac_g(ins[0], ins[1], outs[1])

    def hess_fn(ins, outs):
        nlp.hess(ins[0], ins[1], float(ins[2][0]), ins[3], outs[0])

    cbs = {
        "f": _Eval("f", nlp, [nx, npar], [scalar], f_fn),
        "g": _Eval("g", nlp, [nx, npar], [dg], g_fn),
        "grad_f": _Eval("grad_f", nlp, [nx, npar], [scalar, dx], grad_fn),
        "jac_g": _Eval("jac_g", nlp, [nx, npar], [dg, nlp.jac_sparsity], jac_fn),
        "hess_lag": _Eval("hess_lag", nlp, [nx, npar, 1, ng], [nlp.hess_sparsity], hess_fn),
    }
    x, p = ca.MX.sym("x", nx), ca.MX.sym("p", npar)
    options = dict(options)
    n_dense = nx + int(np.sum(nlp.lbg == nlp.ubg))  # the KKT solver's dense block: variables, equality rows
    if options.get("ipopt.linear_solver") == "ma27" and n_dense > KKT_DENSE_LIMIT:
        options["ipopt.linear_solver"] = "mumps"  # a dense block this large is MUMPS' work, not a dense LDL's
        options.pop("ipopt.hsllib", None)
    extra = {}
    if progress_every_s is not None:
        from liftpin.progress import Progress

        extra = {"iteration_callback": Progress(label, nx, ng, nlp.lbg, nlp.ubg, progress_every_s)}
    solver = ca.nlpsol(label, "ipopt", {"x": x, "p": p, "f": cbs["f"](x, p), "g": cbs["g"](x, p)},
                       {**options, "grad_f": cbs["grad_f"], "jac_g": cbs["jac_g"], "hess_lag": cbs["hess_lag"],
                        "no_nlp_grad": True, "calc_lam_p": False, **extra})
    return BuiltNLP(solver, nx, ng, nodes.n_nodes, nodes.lbg.shape[0], nlp.lbg, nlp.ubg,
                    time.perf_counter() - start, dict(cbs), extra.get("iteration_callback"),
                    node_of_row=np.concatenate([nlp.row_node, np.full(nlp.n_glob, -1)]).astype(int),
                    row_in_fn=np.concatenate([nlp.row_in_fn, np.full(nlp.n_glob, -1)]).astype(int), nlp=nlp)


KKT_DENSE_LIMIT = 2000  # the largest dense block (variables + equality rows) given to liftpin's KKT solver


def ipopt_options(solver, extra: dict | None = None) -> dict:
    """IPOPT options of a task's ``[solver]`` section (exact Hessians are the default); the linear solver is
    liftpin's KKT solver (:mod:`liftpin.kernels`, ``kkt.c``) behind IPOPT's MA27 interface."""
    from liftpin.kernels.native import library_path

    return {
        "ipopt.max_iter": solver.max_iter, "ipopt.tol": solver.tol, "ipopt.print_level": solver.print_level,
        "print_time": False, "ipopt.sb": "yes", "ipopt.mu_strategy": "adaptive",
        "ipopt.nlp_scaling_method": "gradient-based",
        "ipopt.linear_solver": "ma27", "ipopt.hsllib": str(library_path()), **(extra or {}),
    }
