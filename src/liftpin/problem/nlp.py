"""An NLP whose constraints and objective are sums over time nodes, with exact derivatives assembled per node.

Each node k sees a small input vector ``z_k = A_k x + b_k`` (a sparse linear map of the decision vector ``x``:
spline values and derivatives of the joints, the box weight, the lift time, ...). One SX function of ``z`` gives the
node's constraints ``g(z)`` and objective term ``o(z)``; its Jacobian and Hessian are built once, for one node, and
``map``-ped over the grid. IPOPT then receives

    f = Σ_k w_k o(z_k) + f_glob(x)
    ∇f = Σ_k w_k A_kᵀ ∇o(z_k) + ∇f_glob
    g = [g(z_1); ...; g(z_N); g_glob(x)],  ∂g/∂x = [blockdiag(∂g/∂z(z_k)) A; ∂g_glob/∂x]
    ∇²L = Aᵀ blockdiag(σ w_k ∇²o + Σ_i λ_ki ∇²g_i) A + ∇²L_glob

which are exactly CasADi's own derivatives, at a build cost that does not grow with the number of nodes
(``shared/notes/performance.md`` item 3). ``x`` enters the global part ``f_glob``/``g_glob`` as small SX graphs.
"""

from __future__ import annotations

import time
from collections import OrderedDict
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
from scipy import sparse


@dataclass
class NodeGroup:
    """Constraint-only nodes that hold one constraint block: ``function`` maps ``z`` to ``(g_block, 0)``, the
    rows ``rows`` of the node function, at the nodes ``nodes`` (each constraint carries its own grid)."""

    name: str
    function: ca.Function
    rows: np.ndarray
    nodes: np.ndarray


@dataclass
class NodeTerms:
    """The per-node part: ``function`` maps ``z`` [nz] to ``(g [ng], o [1])``; bounds are [ng x N].

    ``z_k = A_k x + b_k + E_k p``: ``e`` places solver parameters ``p`` (objective weights) into every node.
    """

    function: ca.Function
    a: sparse.csc_matrix  # [(N*nz) x nx], node-major
    b: np.ndarray  # [N*nz]
    e: sparse.csc_matrix  # [(N*nz) x np]
    weights: np.ndarray  # [N] objective weights w_k
    lbg: np.ndarray  # [ng x N]
    ubg: np.ndarray  # [ng x N]
    n_var: int | None = None  # the first n_var entries of z depend on x; the rest are constants (subject
    # parameters, carried by b): derivatives are taken with respect to the first n_var only (None: all of z)
    groups: list[NodeGroup] = field(default_factory=list)  # constraint-only nodes, block by block
    main_nodes: np.ndarray | None = None  # the nodes that ``function`` evaluates (every row and the objective);
    # None: all of them. The other nodes have objective weight 0 and hold only their groups' rows

    def main(self) -> np.ndarray:
        return np.arange(self.n_nodes) if self.main_nodes is None else np.asarray(self.main_nodes, dtype=int)

    def row_order(self) -> tuple[np.ndarray, np.ndarray]:
        """(node, row) of every node constraint given to IPOPT, in order: the main nodes node by node with all
        rows, then each group node by node with its rows."""
        ng = self.lbg.shape[0]
        main = self.main()
        nodes = [np.repeat(main, ng)]
        rows = [np.tile(np.arange(ng), len(main))]
        for grp in self.groups:
            nodes.append(np.repeat(grp.nodes, len(grp.rows)))
            rows.append(np.tile(grp.rows, len(grp.nodes)))
        return np.concatenate(nodes).astype(int), np.concatenate(rows).astype(int)

    @property
    def n_nodes(self) -> int:
        return len(self.weights)


@dataclass
class GlobalTerms:
    """The part that is not per node: SX expressions of the SX decision vector ``x`` and parameters ``p``."""

    f: ca.SX
    g: ca.SX
    lbg: np.ndarray
    ubg: np.ndarray


@dataclass
class BuiltNLP:
    """An IPOPT solver ready to call, with its sizes and build time."""

    solver: ca.Function
    nx: int
    ng: int
    n_nodes: int
    ng_node: int
    lbg: np.ndarray
    ubg: np.ndarray
    build_s: float
    functions: dict[str, ca.Function] = field(default_factory=dict)
    compiled: bool = False
    cache_hit: bool | None = None
    progress: object | None = None  # the iteration callback (kept alive with the solver)
    names: list[str] = field(default_factory=list)  # name of every constraint row (set by build_named)
    library: str | None = None  # the compiled node library (None when interpreted)
    node_of_row: np.ndarray = field(default_factory=lambda: np.zeros(0, int))  # node index of each constraint
    # row (-1 for the global rows)


def _dm(m: sparse.spmatrix) -> ca.DM:
    m = sparse.csc_matrix(m)
    m.sort_indices()
    sp = ca.Sparsity(m.shape[0], m.shape[1], m.indptr.tolist(), m.indices.tolist())
    return ca.DM(sp, m.data.tolist())


# Node derivatives by node function (its id, kept alive by the entry), differentiated length, compile flag and
# label: a refinement round rebuilds the NLP on more nodes with the same node function, and re-deriving and
# re-generating its C code (to find the cached library) took about 0.5 s of each 2D rebuild.
_NODE_DERIVATIVES: OrderedDict[tuple, tuple] = OrderedDict()
NODE_DERIVATIVES_KEPT = 4  # the most recent node functions (a sweep builds one problem per person)


def _node_derivatives(fn: ca.Function, nv: int, compile_nodes: bool, label: str):
    """``(f_node SX, (f_node, f_grad, f_jac, f_hess), cache_hit, library)`` of the node function ``fn``: its
    gradient, Jacobian and Lagrangian Hessian with respect to the first ``nv`` entries of its input, compiled
    when asked (see :mod:`.compiled`)."""
    nz, ng_node = fn.size1_in(0), fn.size1_out(0)
    z = ca.SX.sym("z", nz)
    zv = z[:nv]
    lam_o = ca.SX.sym("lam_o")
    lam_g = ca.SX.sym("lam_g", ng_node)
    g_z, o_z = fn(z)
    f_node = ca.Function("node", [z], [g_z, o_z])
    f_grad = ca.Function("node_grad", [z], [ca.gradient(o_z, zv)])
    f_jac = ca.Function("node_jac", [z], [ca.jacobian(g_z, zv)])
    lagr = lam_o * o_z + ca.dot(lam_g, g_z)
    f_hess = ca.Function("node_hess", [z, lam_o, lam_g], [ca.hessian(lagr, zv)[0]])
    functions, cache_hit, library = (f_node, f_grad, f_jac, f_hess), None, None
    if compile_nodes:
        from liftpin.problem.compiled import compile_functions

        compiled, cache_hit, library = compile_functions(list(functions), label)
        functions = tuple(compiled)
    # f and g stay differentiable SX (IPOPT's interface differentiates them once at init)
    return f_node, functions, cache_hit, library


_GROUP_DERIVATIVES: OrderedDict[tuple, tuple] = OrderedDict()
GROUP_DERIVATIVES_KEPT = 64  # block functions of the most recent problems (a dozen or two blocks each)


def _group_derivatives(fn: ca.Function, nv: int, compile_nodes: bool, label: str):
    """:func:`_node_derivatives` of a block function, cached by the function (derived the first time a
    constraint-only node holds that block, so a block never needed between nodes costs nothing)."""
    key = (id(fn), nv, compile_nodes, label)
    if key in _GROUP_DERIVATIVES:
        _GROUP_DERIVATIVES.move_to_end(key)
    else:
        _GROUP_DERIVATIVES[key] = (fn, *_node_derivatives(fn, nv, compile_nodes, label))
        while len(_GROUP_DERIVATIVES) > GROUP_DERIVATIVES_KEPT:
            _GROUP_DERIVATIVES.popitem(last=False)
    return _GROUP_DERIVATIVES[key][1:]


def build_nlp(x_sx: ca.SX, p_sx: ca.SX, nodes: NodeTerms, glob: GlobalTerms, options: dict,
              compile_nodes: bool = False, threads: int = 1, label: str = "lift",
              progress_every_s: float | None = None) -> BuiltNLP:
    """Assemble the IPOPT solver of ``nodes`` + ``glob`` with per-node exact derivatives.

    ``compile_nodes`` replaces the four node functions by compiled C (cached, see :mod:`.compiled`); ``threads``
    evaluates the node maps on that many threads.
    """
    start = time.perf_counter()
    nx, npar = x_sx.numel(), p_sx.numel()
    fn = nodes.function
    nz = fn.size1_in(0)
    n = nodes.n_nodes
    ng_node = fn.size1_out(0)
    nv = nz if nodes.n_var is None else nodes.n_var
    key = (id(fn), nv, compile_nodes, label)
    reused = key in _NODE_DERIVATIVES
    if reused:
        _NODE_DERIVATIVES.move_to_end(key)
    else:
        _NODE_DERIVATIVES[key] = (fn, *_node_derivatives(fn, nv, compile_nodes, label))
        while len(_NODE_DERIVATIVES) > NODE_DERIVATIVES_KEPT:
            _NODE_DERIVATIVES.popitem(last=False)
    _, f_node_sx, (f_node, f_grad, f_jac, f_hess), cache_hit, library = _NODE_DERIVATIVES[key]
    if reused and compile_nodes:
        cache_hit = True  # nothing compiled for this build

    def mapped(f: ca.Function, count: int) -> ca.Function:
        return f.map(count, "thread", threads) if threads > 1 else f.map(count)

    def a_rows(at: np.ndarray) -> ca.DM:
        """The rows of A that feed the differentiated entries of the nodes ``at`` (node-major)."""
        return _dm(nodes.a[(np.asarray(at)[:, None] * nz + np.arange(nv)[None, :]).ravel()])

    if nodes.groups and nodes.main_nodes is None:
        raise ValueError("NodeTerms with groups needs main_nodes: the nodes that are not constraint-only")
    main = nodes.main()
    everywhere = len(main) == n  # the main function at every node: no group, no column selection
    if not everywhere and np.any(nodes.weights[np.setdiff1d(np.arange(n), main)] != 0):
        raise ValueError("a node outside the main nodes has a non-zero objective weight")
    a_dm = _dm(nodes.a)
    a_var = a_rows(main) if (nv < nz or not everywhere) else a_dm
    b_dm = ca.DM(nodes.b)
    w_dm = ca.DM(nodes.weights[main])
    e_dm = _dm(nodes.e)
    x = ca.MX.sym("x", nx)
    p = ca.MX.sym("p", npar)
    zz = ca.reshape(ca.mtimes(a_dm, x) + b_dm + ca.mtimes(e_dm, p), nz, n)

    def columns(at: np.ndarray) -> ca.MX:
        return zz if everywhere and len(at) == n else zz[:, np.asarray(at).tolist()]

    z_main = columns(main)
    nm = len(main)
    g_all, o_all = mapped(f_node_sx, nm)(z_main)
    # global terms as functions of the SX decision vector
    f_glob = ca.Function("f_glob", [x_sx, p_sx], [glob.f, ca.gradient(glob.f, x_sx)])
    jac_glob = ca.Function("g_glob", [x_sx, p_sx], [glob.g, ca.jacobian(glob.g, x_sx)])
    lam_f_sx = ca.SX.sym("lam_f")
    lam_gg_sx = ca.SX.sym("lam_gg", glob.g.numel())
    hess_glob = ca.Function(
        "hess_glob", [x_sx, p_sx, lam_f_sx, lam_gg_sx],
        [ca.hessian(lam_f_sx * glob.f + ca.dot(lam_gg_sx, glob.g), x_sx)[0]],
    )
    fg, dfg = f_glob(x, p)
    gg, jgg = jac_glob(x, p)
    f_expr = ca.mtimes(o_all, w_dm) + fg

    grad_nodes = mapped(f_grad, nm)(z_main)  # nv x nm
    grad = ca.mtimes(a_var.T, ca.vec(grad_nodes * ca.repmat(w_dm.T, nv, 1))) + dfg
    jac_blocks = mapped(f_jac, nm)(z_main)  # ng_node x (nv*nm)
    g_parts = [ca.vec(g_all)]
    jac_parts = [ca.mtimes(ca.diagcat(*ca.horzsplit(jac_blocks, nv)), a_var)]

    n_node_rows = ng_node * nm + sum(len(grp.rows) * len(grp.nodes) for grp in nodes.groups)
    lam_f = ca.MX.sym("lam_f")
    lam_g = ca.MX.sym("lam_g", n_node_rows + glob.g.numel())
    lam_main = ca.reshape(lam_g[: ng_node * nm], ng_node, nm)
    hess_blocks = mapped(f_hess, nm)(z_main, lam_f * w_dm.T, lam_main)  # nv x (nv*nm)
    hess = ca.mtimes(a_var.T, ca.mtimes(ca.diagcat(*ca.horzsplit(hess_blocks, nv)), a_var))
    offset = ng_node * nm
    if nodes.groups and compile_nodes:
        # compiled: the node function itself at every constraint-only node, cut to the rows each node holds
        # (compiling each block's own functions cost more than it saved: 37 s of compiles in the 2D reference)
        extra = np.unique(np.concatenate([grp.nodes for grp in nodes.groups]))
        pos = {int(k): i for i, k in enumerate(extra)}
        picked = [pos[int(k)] * ng_node + int(r) for grp in nodes.groups for k in grp.nodes for r in grp.rows]
        ne, n_sel = len(extra), len(picked)
        select = _dm(sparse.csc_matrix((np.ones(n_sel), (np.arange(n_sel), picked)), shape=(n_sel, ng_node * ne)))
        z_e, a_e = columns(extra), a_rows(extra)
        g_parts.append(ca.mtimes(select, ca.vec(mapped(f_node_sx, ne)(z_e)[0])))
        jac_e = ca.mtimes(ca.diagcat(*ca.horzsplit(mapped(f_jac, ne)(z_e), nv)), a_e)
        jac_parts.append(ca.mtimes(select, jac_e))
        lam_e = ca.reshape(ca.mtimes(select.T, lam_g[offset: offset + n_sel]), ng_node, ne)  # 0: rows not held
        h_e = mapped(f_hess, ne)(z_e, ca.DM.zeros(1, ne), lam_e)
        hess = hess + ca.mtimes(a_e.T, ca.mtimes(ca.diagcat(*ca.horzsplit(h_e, nv)), a_e))
        offset += n_sel
    for grp in nodes.groups if not compile_nodes else ():
        # interpreted: each block's own cut of the node function where it is held (a clearance node costs the
        # kinematics, not the 40-DOF inverse dynamics)
        fb_sx, (_, _, fb_jac, fb_hess), _, _ = _group_derivatives(grp.function, nv, False, f"{label}_{grp.name}")
        m, rows = len(grp.nodes), len(grp.rows)
        z_g, a_g = columns(grp.nodes), a_rows(grp.nodes)
        g_parts.append(ca.vec(mapped(fb_sx, m)(z_g)[0]))
        jac_parts.append(ca.mtimes(ca.diagcat(*ca.horzsplit(mapped(fb_jac, m)(z_g), nv)), a_g))
        lam_b = ca.reshape(lam_g[offset: offset + rows * m], rows, m)
        h_b = mapped(fb_hess, m)(z_g, ca.DM.zeros(1, m), lam_b)
        hess = hess + ca.mtimes(a_g.T, ca.mtimes(ca.diagcat(*ca.horzsplit(h_b, nv)), a_g))
        offset += rows * m
    hess = hess + hess_glob(x, p, lam_f, lam_g[n_node_rows:])
    g_expr = ca.vertcat(*g_parts, gg)
    jac = ca.vertcat(*jac_parts, jgg)
    functions = {
        "grad_f": ca.Function("grad_f", [x, p], [f_expr, grad], ["x", "p"], ["f", "grad_f_x"]),
        "jac_g": ca.Function("jac_g", [x, p], [g_expr, jac], ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("hess_lag", [x, p, lam_f, lam_g], [ca.triu(hess)],
                                ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"]),
    }
    node_of_row, row_of = nodes.row_order()
    lbg = np.concatenate([nodes.lbg[row_of, node_of_row], glob.lbg])
    ubg = np.concatenate([nodes.ubg[row_of, node_of_row], glob.ubg])
    extra = {}
    if progress_every_s is not None:
        from liftpin.progress import Progress

        callback = Progress(label, nx, len(lbg), lbg, ubg, progress_every_s)
        extra = {"iteration_callback": callback}
    solver = ca.nlpsol("lift", "ipopt", {"x": x, "p": p, "f": f_expr, "g": g_expr},
                       {**options, **functions, **extra})
    return BuiltNLP(solver, nx, len(lbg), n, ng_node, lbg, ubg, time.perf_counter() - start,
                    {**functions, "g": ca.Function("g", [x, p], [g_expr]), "f": ca.Function("f", [x, p], [f_expr]),
                     "z": ca.Function("z", [x, p], [zz])}, compile_nodes, cache_hit,
                    extra.get("iteration_callback"), library=None if library is None else str(library),
                    node_of_row=np.concatenate([node_of_row, np.full(glob.g.numel(), -1)]).astype(int))


def ipopt_options(solver, extra: dict | None = None) -> dict:
    """IPOPT options of a task's ``[solver]`` section (exact Hessians are the default)."""
    return {
        "ipopt.max_iter": solver.max_iter, "ipopt.tol": solver.tol, "ipopt.print_level": solver.print_level,
        "print_time": False, "ipopt.sb": "yes", "ipopt.mu_strategy": "adaptive",
        "ipopt.nlp_scaling_method": "gradient-based", **(extra or {}),
    }


def build_named(x: ca.SX, p: ca.SX, nodes: NodeTerms, node_names: list[str], glob: GlobalTerms,
                glob_names: list[str], solver, label: str, progress_every_s: float,
                extra_options: dict | None = None,
                node_labels: list[str] | None = None) -> tuple[BuiltNLP, list[str]]:
    """:func:`build_nlp` with the task's solver options, and the name of every constraint row
    (``<node label>:<name>`` for the node constraints, labels ``node<k>`` by default, then the global ones)."""
    built = build_nlp(x, p, nodes, glob, ipopt_options(solver, extra_options), compile_nodes=solver.compile,
                      threads=solver.threads, label=label,
                      progress_every_s=progress_every_s if solver.progress else None)
    labels = node_labels or [f"node{k}" for k in range(nodes.n_nodes)]
    node_of_row, row_of = nodes.row_order()
    names = [f"{labels[k]}:{node_names[r]}" for k, r in zip(node_of_row, row_of, strict=True)] + glob_names
    built.names = names
    return built, names
