"""The assembled NLP derivatives (per-node Jacobians and Hessians evaluated by tapes and assembled through the
sparse node maps, :mod:`liftpin.problem.assembly`) equal CasADi's own derivatives of the whole problem; the NLP over
the free variables of the problem's ties is the same NLP; and every constraint block's node Jacobian agrees with
central finite differences."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from liftpin.problem.lift_problem import N_PARAMS, LiftProblem
from liftpin.subject import reference_subject
from liftpin.task import task_from_dict

BASE = {"start": {"box_x_m": 0.43, "box_bottom_z_m": 0.0254}, "end": {"box_x_m": 0.64, "box_bottom_z_m": 1.0},
        "table": {"edge_x_m": 0.625, "height_m": 1.0}}


def _problem(model: str, motion: dict | None = None, objective: dict | None = None, **solver) -> LiftProblem:
    task = task_from_dict({"study": {"name": "d", "model": model}, **BASE, "motion": motion or {},
                           "objective": objective or {},
                           "solver": {"n_nodes": 7, "n_control_points": 6, "progress": False, **solver}})
    return LiftProblem(task, reference_subject())


def _point(prob: LiftProblem, rng) -> np.ndarray:
    lbx, ubx = prob.bounds()
    lo = np.where(np.isfinite(lbx), lbx, -1.0)
    hi = np.where(np.isfinite(ubx), ubx, 1.0)
    return lo + (hi - lo) * rng.uniform(0.3, 0.7, len(lbx))


def _reference(prob: LiftProblem, names: list[str]):
    """f, g of the whole problem as one SX graph, and CasADi's own gradient, Jacobian and Lagrangian Hessian; the
    node rows in the order the built problem names them (``<node label>:<row name>``)."""
    lay = prob.layout
    x, p = ca.SX.sym("x", lay.nx), ca.SX.sym("p", N_PARAMS)
    a, b, e, weights, _, _, labels = prob.all_nodes()  # the lift's nodes, then the standing-up phase's
    z_all = ca.mtimes(ca.DM(a.toarray()), x) + ca.DM(b) + ca.mtimes(ca.DM(e.toarray()), p)
    nz = prob.flavour.nz
    node_of = {label: k for k, label in enumerate(labels)}
    row_of = {name: r for r, name in enumerate(prob.node_names)}
    outs = [prob.node_function(z_all[k * nz:(k + 1) * nz]) for k in range(len(weights))]
    f = sum(weights[k] * o_k for k, (_, o_k) in enumerate(outs))
    gs = []
    for name in names:
        label, _, row = name.partition(":")
        if label in node_of:
            gs.append(outs[node_of[label]][0][row_of[row]])
    glob, _ = prob.global_terms(x, p)
    f = f + glob.f
    g = ca.vertcat(*gs, glob.g)
    lam_f, lam_g = ca.SX.sym("lf"), ca.SX.sym("lg", g.numel())
    hess = ca.hessian(lam_f * f + ca.dot(lam_g, g), x)[0]
    return ca.Function("ref", [x, p, lam_f, lam_g], [f, ca.gradient(f, x), g, ca.jacobian(g, x), hess])


@pytest.mark.parametrize(("model", "motion", "objective"), [
    ("sagittal5", {}, {"w_end_discomfort": 0.4}), ("sagittal10", {}, {}),
    ("sagittal10", {"stand_up": True}, {}),
    pytest.param("full40", {}, {"w_end_discomfort": 0.4}, marks=pytest.mark.slow)])  # full40: 80 s
def test_assembled_derivatives_equal_casadi_own(model: str, motion: dict, objective: dict, rng) -> None:
    """Also with constraint-only nodes that hold some blocks only (each constraint on its own grid), with the
    standing-up phase's nodes and rows (motion.stand_up), and with the end posture's discomfort term
    (objective.w_end_discomfort, weighted by p[2])."""
    prob = _problem(model, motion, objective)
    blocks = sorted({b.name for b in prob.blocks})
    prob.set_constraint_times({0.23: {blocks[0]}, 0.61: set(blocks[1:3])})
    assert prob.row_mask()[:, np.searchsorted(prob.node_s, 0.23)].sum() < len(prob.node_names)
    if prob.stand_up is not None:  # and constraint-only nodes of the standing-up phase
        prob.stand_up.set_constraint_times({0.37: {"strength_upper"}, 0.9: {"cop_in_foot", "toe_strength"}})
    built, names = prob.build(tied=False)
    if prob.stand_up is not None:
        assert sum(n.startswith("stand_up_s=0.37000:strength_upper[") for n in names) == len(
            prob.block_rows("strength_upper"))
        assert not [n for n in names if n.startswith("stand_up_s=0.37000:") and "strength_upper" not in n]
    ref = _reference(prob, names)
    for _ in range(2):
        x = _point(prob, rng)
        p = rng.uniform(0.1, 2.0, N_PARAMS)
        lam_f = float(rng.uniform(0.5, 2.0))
        lam_g = rng.normal(size=built.ng)
        f_ref, grad_ref, g_ref, jac_ref, hess_ref = (np.array(ca.densify(v)) for v in ref(x, p, lam_f, lam_g))
        f, grad = (np.array(ca.densify(v)) for v in built.functions["grad_f"](x, p))
        g, jac = (np.array(ca.densify(v)) for v in built.functions["jac_g"](x, p))
        hess = np.array(ca.densify(built.functions["hess_lag"](x, p, lam_f, lam_g)))
        scale = lambda m: max(1.0, float(np.abs(m).max()))  # noqa: E731
        np.testing.assert_allclose(f, f_ref, rtol=1e-10, atol=1e-10 * scale(f_ref))
        np.testing.assert_allclose(grad.ravel(), grad_ref.ravel(), atol=1e-9 * scale(grad_ref))
        np.testing.assert_allclose(g.ravel(), g_ref.ravel(), atol=1e-9 * scale(g_ref))
        np.testing.assert_allclose(jac, jac_ref, atol=1e-9 * scale(jac_ref))
        # IPOPT receives the upper triangle of the Lagrangian Hessian
        np.testing.assert_allclose(hess, np.triu(hess_ref), atol=1e-8 * scale(hess_ref))


def test_every_block_jacobian_matches_central_differences(rng) -> None:
    """Generic finite-difference check of each node constraint block of both flavours at random node inputs."""
    for model in ("sagittal10", "full40"):
        prob = _problem(model)
        fl = prob.flavour
        z = ca.SX.sym("z", fl.nz)
        g_z = prob.node_function(z)[0]
        jac = ca.Function("j", [z], [ca.jacobian(g_z, z)])
        g_fn = ca.Function("g", [z], [g_z])
        x = _point(prob, rng)
        z0 = prob.node_inputs(x, np.array([0.37]))[:, 0]
        j_exact = np.array(ca.densify(jac(z0)))
        h = 1e-6
        j_fd = np.column_stack([(np.array(g_fn(z0 + h * e)) - np.array(g_fn(z0 - h * e))).ravel() / (2 * h)
                                for e in np.eye(fl.nz)])
        row = 0
        for block in prob.blocks:
            n = block.expr.numel()
            exact, fd = j_exact[row:row + n], j_fd[row:row + n]
            err = np.abs(exact - fd).max()
            assert err <= 1e-5 * max(1.0, np.abs(exact).max()), (model, block.name, err)
            row += n


@pytest.mark.parametrize("motion", [{}, {"stand_up": True}])
def test_the_tied_nlp_is_the_same_nlp(motion: dict, rng) -> None:
    """Over the free variables of :meth:`LiftProblem.tie` (x = T xi: the static start and end, and the
    standing-up phase's start and end, as identities), f and g equal the untied NLP's at x = T xi, its gradient
    and Jacobian are T^T times the untied ones, its Hessian T^T H T, and the tied rows (static_start, ...) are left
    out: they are identities there."""
    prob = _problem("sagittal10", motion)
    blocks = sorted({b.name for b in prob.blocks})
    prob.set_constraint_times({0.41: {blocks[0]}})
    untied, names_u = prob.build(tied=False)
    tied, names_t = prob.build()
    tie = tied.tie
    assert tie.n_free < untied.nx
    dropped = [n for n in names_u if n not in set(names_t)]
    assert dropped and {n.split("[")[0] for n in dropped} == set(prob.tied_blocks())
    keep = np.array([names_u.index(n) for n in names_t])
    t = np.zeros((untied.nx, tie.n_free))
    t[np.arange(untied.nx), tie.position] = 1.0
    lbx, ubx = prob.bounds()
    lo, hi = np.where(np.isfinite(lbx), lbx, -1.0), np.where(np.isfinite(ubx), ubx, 1.0)
    xi = tie.reduce(lo + (hi - lo) * rng.uniform(0.3, 0.7, len(lo)))
    x = tie.expand(xi)
    p = rng.uniform(0.1, 2.0, N_PARAMS)
    lam = rng.normal(size=tied.ng)
    lam_u = np.zeros(untied.ng)
    lam_u[keep] = lam
    f_u, grad_u = (np.array(ca.densify(v)) for v in untied.functions["grad_f"](x, p))
    f_t, grad_t = (np.array(ca.densify(v)) for v in tied.functions["grad_f"](xi, p))
    g_u, jac_u = (np.array(ca.densify(v)) for v in untied.functions["jac_g"](x, p))
    g_t, jac_t = (np.array(ca.densify(v)) for v in tied.functions["jac_g"](xi, p))
    h_u = np.array(ca.densify(untied.functions["hess_lag"](x, p, 0.8, lam_u)))
    h_t = np.array(ca.densify(tied.functions["hess_lag"](xi, p, 0.8, lam)))
    full = lambda m: m + np.triu(m, 1).T  # noqa: E731
    np.testing.assert_allclose(f_t, f_u, rtol=1e-12)
    np.testing.assert_allclose(grad_t.ravel(), t.T @ grad_u.ravel(), atol=1e-10 * np.abs(grad_u).max())
    np.testing.assert_allclose(g_t.ravel(), g_u.ravel()[keep], atol=1e-12)
    np.testing.assert_allclose(jac_t, jac_u[keep] @ t, atol=1e-10 * np.abs(jac_u).max())
    np.testing.assert_allclose(full(h_t), t.T @ full(h_u) @ t, atol=1e-9 * np.abs(h_u).max())
    assert tied.f(x, p) == pytest.approx(float(f_u.ravel()[0]), rel=1e-12)
