"""The spline products liftpin computes itself (``liftpin.problem.splines.combine`` and ``least_squares``) equal
NumPy's ``@`` and ``lstsq`` to round-off, on random shapes (hypothesis); their point is the fixed summation order
(tests/test_determinism.py checks the bits under two BLAS kernels)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from liftpin.problem.splines import basis, combine, least_squares


@settings(max_examples=60, deadline=None)
@given(m=st.integers(1, 40), k=st.integers(1, 20), n=st.integers(0, 6), seed=st.integers(0, 2**31 - 1))
def test_combine_is_the_matrix_product(m: int, k: int, n: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    w = rng.normal(size=(m, k))
    for p in (rng.normal(size=(k, n)), rng.normal(size=k)):  # n = 0: no splines (sagittal10's channels)
        out = combine(w, p)
        assert out.shape == (w @ p).shape
        scale = max(1.0, np.abs(w).sum(1).max() * (np.abs(p).max() if p.size else 0.0))
        np.testing.assert_allclose(out, w @ p, rtol=0, atol=1e-12 * scale)


def test_bad_shapes_are_refused() -> None:
    """A product or fit of mismatched shapes raises instead of broadcasting, and a basis with fewer samples than
    control points (least squares not determined) is refused rather than answered with NaNs."""
    with pytest.raises(ValueError, match="combine"):
        combine(np.ones((3, 4)), np.ones((4, 2, 2)))
    with pytest.raises(ValueError, match="combine"):
        combine(np.ones((3, 4)), np.ones((5, 2)))
    with pytest.raises(ValueError, match="least_squares"):
        least_squares(basis(10, np.linspace(0.0, 1.0, 6)).values, np.zeros(6))


@settings(max_examples=30, deadline=None)
@given(n_ctrl=st.integers(4, 40), seed=st.integers(0, 2**31 - 1))
def test_least_squares_fits_as_lstsq_does(n_ctrl: int, seed: int) -> None:
    """On the 101-sample basis the 3D initial guess fits (4 to 40 control points), the normal equations solved by
    casadi give LAPACK's least-squares control points, and an exact spline is recovered exactly."""
    rng = np.random.default_rng(seed)
    b = basis(n_ctrl, np.linspace(0.0, 1.0, 101)).values
    target = rng.normal(size=101)
    np.testing.assert_allclose(least_squares(b, target), np.linalg.lstsq(b, target, rcond=None)[0], atol=1e-9)
    ctrl = rng.normal(size=n_ctrl)
    np.testing.assert_allclose(least_squares(b, b @ ctrl), ctrl, atol=1e-9)
