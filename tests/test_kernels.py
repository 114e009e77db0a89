"""liftpin's native kernels (:mod:`liftpin.kernels`): the instruction tapes give the same bits as CasADi's own
virtual machine, for every operation CasADi has and for the lift's node derivatives at many nodes at once; a tape
survives its cache; and the KKT solver behind IPOPT's MA27 interface solves IPOPT-shaped systems to round-off with
the inertia of Sylvester's law."""

from __future__ import annotations

import ctypes

import casadi as ca
import numpy as np
import pytest

from liftpin.kernels import Tape, native
from liftpin.kernels.tape import KNOWN_CODES, _operation_codes
from liftpin.problem.assembly import node_derivatives
from liftpin.problem.lift_problem import LiftProblem
from liftpin.subject import reference_subject
from liftpin.task import task_from_dict
from tests.tasks import small_2d_lift


def test_casadi_numbers_its_operations_as_the_kernels_do() -> None:
    """Every SX operation's code in the installed CasADi is the one kernels.c implements."""
    assert _operation_codes() == KNOWN_CODES


def test_every_operation_gives_casadis_bits(rng) -> None:
    """A function using each SX operation, at 7 points: the tape's results equal CasADi's bit for bit."""
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    exprs = [x + y, x - y, x * y, x / y, -x, ca.exp(x), ca.log(y), x**y, x**2.5, ca.sqrt(y), x**2, 2 * x,
             ca.sin(x), ca.cos(x), ca.tan(x), ca.asin(x / 3), ca.acos(x / 3), ca.atan(x), x < y, x <= y, x == y,
             x != y, ca.logic_not(x), ca.logic_and(x, y), ca.logic_or(x, y), ca.floor(x), ca.ceil(x), ca.fmod(x, y),
             ca.fabs(x), ca.sign(x), ca.copysign(x, y), ca.if_else(x > 0.3, y, 0), ca.erf(x), ca.fmin(x, y),
             ca.fmax(x, y), 1 / x, ca.sinh(x), ca.cosh(x), ca.tanh(x), ca.asinh(x), ca.acosh(y + 1), ca.atanh(x / 3),
             ca.atan2(x, y), ca.log1p(y), ca.expm1(x), ca.hypot(x, y), ca.SX(3.25) * x + 1.5]
    fn = ca.Function("ops", [x, y], [ca.vertcat(*exprs)])
    xs, ys = rng.uniform(-1.0, 1.0, (1, 7)), rng.uniform(0.2, 2.0, (1, 7))
    (got,) = Tape.of(fn)(xs, ys)
    ref = np.array(fn.map(7)(xs, ys))
    assert np.array_equal(got, ref, equal_nan=True)


@pytest.fixture(scope="module")
def problem() -> LiftProblem:
    return LiftProblem(task_from_dict(small_2d_lift("kernels")), reference_subject())


def test_node_derivative_tapes_give_casadis_bits_at_many_nodes(problem, rng) -> None:
    """The value, Jacobian and Lagrangian-Hessian tapes of the node function at 9 nodes equal CasADi's map of the
    same SX functions bit for bit."""
    derivs = node_derivatives(problem.node_function, problem.flavour.nz_variables, "test_node")
    lbx, ubx = problem.bounds()
    x = np.where(np.isfinite(lbx), lbx, -1.0) + rng.uniform(0.3, 0.7, len(lbx)) * (
        np.where(np.isfinite(ubx), ubx, 1.0) - np.where(np.isfinite(lbx), lbx, -1.0))
    z = problem.node_inputs(x, np.linspace(0.0, 1.0, 9))
    sigma, lam = rng.uniform(0.5, 2.0, (1, 9)), rng.normal(size=(derivs.ng, 9))
    for tape, args in ((derivs.value, (z,)), (derivs.jac, (z,)), (derivs.hess, (z, sigma, lam))):
        fn = tape_function(problem, tape.name)
        outs = fn.map(9)(*args)
        outs = outs if isinstance(outs, tuple | list) else [outs]
        for got, want in zip(tape(*args), outs, strict=True):
            want = np.array(ca.DM(want).nonzeros()).reshape(9, -1).T
            assert np.array_equal(got, want)


def tape_function(problem: LiftProblem, name: str) -> ca.Function:
    """The SX function a node-derivative tape was made of (rebuilt as :class:`NodeDerivatives` builds it)."""
    fn, nv = problem.node_function, problem.flavour.nz_variables
    z = ca.SX.sym("z", fn.size1_in(0))
    g, o = fn(z)
    if name.endswith("_value"):
        return ca.Function("v", [z], [g, o])
    if name.endswith("_jac"):
        return ca.Function("j", [z], [ca.gradient(o, z[:nv]), ca.jacobian(g, z[:nv])])
    sigma, lam = ca.SX.sym("s"), ca.SX.sym("l", fn.size1_out(0))
    return ca.Function("h", [z, sigma, lam], [ca.triu(ca.hessian(sigma * o + ca.dot(lam, g), z[:nv])[0])])


def test_a_tape_survives_its_cache(tmp_path, rng, monkeypatch) -> None:
    """Saved and loaded, a tape gives the same results; a cached tape is found under its key without building
    its function again."""
    monkeypatch.setenv("LIFTPIN_CACHE", str(tmp_path / "cache"))
    x = ca.SX.sym("x", 3)
    fn = ca.Function("f", [x], [ca.vertcat(ca.sin(x[0]) * x[1], x[2] ** 2, 4.0)])
    tape = Tape.of(fn)
    tape.save(tmp_path / "f.npz")
    back = Tape.load(tmp_path / "f.npz")
    pts = rng.normal(size=(3, 5))
    assert np.array_equal(tape(pts)[0], back(pts)[0])
    built = []
    key = ["test", "f"]
    first = Tape.cached(key, lambda: built.append(1) or fn)
    again = Tape.cached(key, lambda: built.append(1) or fn)
    assert built == [1] and np.array_equal(first(pts)[0], again(pts)[0])


# --- the KKT solver ------------------------------------------------------------------------------------------------
def ipopt_shaped(rng, n: int, md: int, mc: int, density: float = 0.3) -> np.ndarray:
    """A symmetric matrix with the structure of IPOPT's augmented system: variables (an indefinite Hessian),
    slacks of the inequality rows (positive diagonal), the equality and inequality multipliers."""
    w = rng.normal(size=(n, n))
    w = w + w.T
    jc = rng.normal(size=(mc, n)) * (rng.random((mc, n)) < density)
    jd = rng.normal(size=(md, n)) * (rng.random((md, n)) < density)
    size = n + md + mc + md
    k = np.zeros((size, size))
    xs, ss, yc, yd = (np.arange(n), n + np.arange(md), n + md + np.arange(mc), n + md + mc + np.arange(md))
    k[np.ix_(xs, xs)] = w
    k[np.ix_(yc, xs)], k[np.ix_(xs, yc)] = jc, jc.T
    k[np.ix_(yd, xs)], k[np.ix_(xs, yd)] = jd, jd.T
    k[ss, ss] = rng.uniform(1e-4, 1e4, md)
    k[yd, ss] = k[ss, yd] = -1.0
    k[yd, yd] = -1e-9
    return k


def solve_ma27(k: np.ndarray, b: np.ndarray) -> tuple[int, int, np.ndarray, tuple[int, int]]:
    """(flag, negative eigenvalues, solution, (dense block size, pairs)) of ``k x = b`` by the library's
    ma27ad/bd/cd, called as IPOPT calls them (the lower triangle as 1-based triplets)."""
    lib = ctypes.CDLL(str(native.library_path()))
    n = k.shape[0]
    rows, cols = np.nonzero(np.tril(k) != 0)
    irn, icn = (rows + 1).astype(np.int32), (cols + 1).astype(np.int32)
    nz = len(irn)
    icntl, cntl = np.zeros(30, np.int32), np.zeros(5)
    ikeep, iw1, info = np.zeros(3 * n, np.int32), np.zeros(2 * n, np.int32), np.zeros(20, np.int32)
    nsteps, iflag, ops = ctypes.c_int(0), ctypes.c_int(0), ctypes.c_double(0.0)
    ref = ctypes.byref
    p = lambda a: a.ctypes.data_as(ctypes.c_void_p)  # noqa: E731
    n_c, nz_c = ctypes.c_int(n), ctypes.c_int(nz)
    lib.ma27id_(p(icntl), p(cntl))
    iw = np.zeros(1, np.int32)
    lib.ma27ad_(ref(n_c), ref(nz_c), p(irn), p(icn), p(iw), ref(ctypes.c_int(1)), p(ikeep), p(iw1), ref(nsteps),
                ref(iflag), p(icntl), p(cntl), p(info), ref(ops))
    assert info[0] == 0
    la, liw = int(info[4]), int(info[5])
    a = np.zeros(la)
    a[:nz] = k[rows, cols]
    iw = np.zeros(liw, np.int32)
    la_c, liw_c, maxfrt = ctypes.c_int(la), ctypes.c_int(liw), ctypes.c_int(0)
    lib.ma27bd_(ref(n_c), ref(nz_c), p(irn), p(icn), p(a), ref(la_c), p(iw), ref(liw_c), p(ikeep), ref(nsteps),
                ref(maxfrt), p(iw1), p(icntl), p(cntl), p(info))
    flag, neg = int(info[0]), int(info[14])
    x = b.copy()
    if flag == 0:
        work = np.zeros(max(maxfrt.value, 1))
        lib.ma27cd_(ref(n_c), p(a), ref(la_c), p(iw), ref(liw_c), p(work), ref(maxfrt), p(x), p(iw1), ref(nsteps),
                    p(icntl), p(info))
    return flag, neg, x, (int(iw[0]), int(iw[1]))


@pytest.mark.parametrize(("n", "md", "mc"), [(5, 3, 0), (10, 40, 3), (38, 900, 6), (30, 200, 0), (7, 0, 2)])
def test_kkt_solver_solves_ipopt_systems_with_their_inertia(n: int, md: int, mc: int, rng) -> None:
    """Every inequality's slack and multiplier are eliminated as a pair (the dense block is the variables and the
    equality multipliers), the solution's residual is at round-off, and the negative eigenvalues it reports are
    numpy's."""
    k = ipopt_shaped(rng, n, md, mc)
    b = rng.normal(size=k.shape[0])
    flag, neg, x, (dense, pairs) = solve_ma27(k, b)
    assert flag == 0 and (dense, pairs) == (n + mc, md)
    assert neg == int((np.linalg.eigvalsh(k) < 0).sum())
    assert np.linalg.norm(k @ x - b) <= 1e-10 * np.linalg.norm(b) * np.linalg.cond(k) ** 0.5


def test_kkt_solver_factors_a_matrix_without_pairs_densely(rng) -> None:
    """A symmetric indefinite matrix with no slack structure is one dense block: solved, with its inertia."""
    m = rng.normal(size=(12, 12))
    k = m + m.T
    b = rng.normal(size=12)
    flag, neg, x, (dense, pairs) = solve_ma27(k, b)
    assert flag == 0 and (dense, pairs) == (12, 0)
    assert neg == int((np.linalg.eigvalsh(k) < 0).sum())
    np.testing.assert_allclose(k @ x, b, atol=1e-10 * np.linalg.cond(k))


def test_kkt_solver_reports_a_singular_matrix(rng) -> None:
    """A rank-deficient system is reported singular (MA27's flag 3), as IPOPT expects, so that it perturbs it."""
    k = ipopt_shaped(rng, 6, 8, 2)
    k[[6 + 8, 6 + 8 + 1]] = 0.0  # two equality rows that are the same (both zero): rank deficient
    k[:, [6 + 8, 6 + 8 + 1]] = 0.0
    flag, _, _, _ = solve_ma27(k, rng.normal(size=k.shape[0]))
    assert flag == 3
