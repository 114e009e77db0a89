"""Dynamic joint strength: ``τᴸ(q, q̇) ≤ τ ≤ τᵁ(q, q̇)`` per joint, as ``τ/τᵁ ≤ 1`` and ``τ/(-τᴸ) ≥ -1``; ``q, q̇``
are the joint's own, or the sums named by ``Flavour.strength_angle_of`` (3D trunk flexion)."""

from __future__ import annotations

import casadi as ca

from liftpin.problem.blocks import INF, Block

CHECK_TOL = 1e-6  # between nodes: 1e-6 relative to the strength


def blocks(m, nq) -> list[Block]:
    dofs = list(nq.tau_upper)
    up = ca.vertcat(*[nq.tau[m.v_index[d]] / nq.tau_upper[d] for d in dofs])
    lo = ca.vertcat(*[nq.tau[m.v_index[d]] / (-nq.tau_lower[d]) for d in dofs])
    return [Block("strength_upper", up, -INF, 1.0, dofs, CHECK_TOL),
            Block("strength_lower", lo, -1.0, INF, dofs, CHECK_TOL)]
