"""Clamped uniform cubic B-splines: sparse basis matrices of values and derivatives at the evaluation nodes.

A trajectory is ``q(s) = Σ_j B_j(s) P_j`` over normalised time ``s = t/T ∈ [0, 1]``; physical derivatives are
``dq/dt = q'(s)/T`` and ``d²q/dt² = q''(s)/T²``. Because B-spline bases are non-negative and sum to one, bounding
the control points bounds the whole trajectory (convex-hull property), and ``P_0 = P_1 = P_2`` makes velocity and
acceleration zero at ``s = 0`` (likewise at ``s = 1``).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline

DEGREE = 3


@dataclass(frozen=True)
class SplineBasis:
    """Basis matrices [n_nodes x n_ctrl] at the nodes ``s``: values, first and second s-derivatives."""

    n_ctrl: int
    s: np.ndarray
    values: np.ndarray
    d1: np.ndarray
    d2: np.ndarray

    @property
    def n_nodes(self) -> int:
        return len(self.s)


def knots(n_ctrl: int) -> np.ndarray:
    """Clamped uniform knot vector on [0, 1] for ``n_ctrl`` control points (degree 3)."""
    if n_ctrl < DEGREE + 1:
        raise ValueError(f"a cubic B-spline needs at least {DEGREE + 1} control points, got {n_ctrl}")
    inner = np.linspace(0.0, 1.0, n_ctrl - DEGREE + 1)
    return np.concatenate([np.zeros(DEGREE), inner, np.ones(DEGREE)])


@functools.cache
def _basis_splines(n_ctrl: int) -> tuple[BSpline, BSpline, BSpline]:
    """The basis functions of ``n_ctrl`` control points (column j: the basis function j) and their first and
    second derivatives, made once."""
    spl = BSpline(knots(n_ctrl), np.eye(n_ctrl), DEGREE, extrapolate=False)
    return spl, spl.derivative(1), spl.derivative(2)


def basis(n_ctrl: int, s: np.ndarray) -> SplineBasis:
    """Basis matrices at normalised times ``s`` (exact zeros outside each basis function's support)."""
    if n_ctrl < DEGREE + 1:
        raise ValueError(f"a cubic B-spline needs at least {DEGREE + 1} control points, got {n_ctrl}")
    s = np.clip(np.asarray(s, dtype=float), 0.0, 1.0)
    mats = []
    for spl in _basis_splines(n_ctrl):
        m = np.array(spl(s)).reshape(len(s), n_ctrl)
        m[np.abs(m) < 1e-13] = 0.0
        m = np.nan_to_num(m)
        mats.append(m)
    return SplineBasis(n_ctrl, s, *mats)


def combine(weights: np.ndarray, points: np.ndarray) -> np.ndarray:
    """``weights @ points`` ([m x k] times [k x n] or [k]), summed over k in a fixed order by elementwise products
    and sums, each a separate NumPy operation (no fused multiply-add). Correctly rounded elementwise arithmetic
    gives the same bits on any x86-64 CPU with the same wheels; a BLAS product does not: its rounding follows the
    kernel OpenBLAS picks for the CPU (README, "Reproducibility across machines"), and these products decide where
    the between-node check adds nodes and where the 3D initial guess starts."""
    w, p = np.asarray(weights, dtype=float), np.asarray(points, dtype=float)
    if w.ndim != 2 or p.ndim not in (1, 2) or w.shape[1] != p.shape[0]:
        raise ValueError(f"combine: weights {w.shape} and points {p.shape} are not [m x k] and [k x n] or [k]")
    out = np.zeros((w.shape[0],) + p.shape[1:])
    for j in range(w.shape[1]):
        out += (w[:, j, None] if p.ndim == 2 else w[:, j]) * p[j]
    return out


def least_squares(b: np.ndarray, target: np.ndarray) -> np.ndarray:
    """The control points [k] whose spline best fits ``target`` [m] at the rows of the basis matrix ``b`` [m x k]
    (least squares), by the normal equations in casadi's own dense arithmetic, not LAPACK's, for the same reason
    as :func:`combine`; a basis matrix of a clamped cubic B-spline sampled densely is well conditioned."""
    import casadi as ca

    b = np.asarray(b, dtype=float)
    if b.ndim != 2 or b.shape[0] < b.shape[1] or np.shape(target) != (b.shape[0],):
        raise ValueError(f"least_squares: a basis {b.shape} with at least as many rows as columns and a target of "
                         f"its rows, got {np.shape(target)}")
    bt = np.ascontiguousarray(b.T)
    a = ca.mtimes(ca.DM(bt), ca.DM(b))
    rhs = ca.mtimes(ca.DM(bt), ca.DM(np.asarray(target, dtype=float)))
    ctrl = np.array(ca.solve(a, rhs)).ravel()
    if not np.all(np.isfinite(ctrl)):
        raise ValueError("least_squares: the basis does not determine the control points (singular normal equations)")
    return ctrl


def trapezoid_weights(s: np.ndarray) -> np.ndarray:
    """Trapezoid quadrature weights of the nodes ``s`` (sum = s[-1] - s[0])."""
    w = np.zeros_like(s)
    ds = np.diff(s)
    w[:-1] += ds / 2
    w[1:] += ds / 2
    return w
