"""Both hands on the box (spatial flavour): the distance between the grips equals the box width within ±5 mm
(Zaman et al. 2021, Eq. 10), the grips are at the same height within ±5 mm (Eq. 11, the box stays level) and
side by side within ±1 cm (the box faces forward)."""

from __future__ import annotations

import casadi as ca

from liftpin.problem.blocks import Block

HAND_TOL_M = 0.005
CHECK_TOL = 1e-3  # [m]


def blocks(m, nq) -> list[Block]:
    d = nq.grips["r"] - nq.grips["l"]
    width = m.task.box.width_m
    return [
        Block("hand_distance", ca.sqrt(ca.sumsqr(d)) - width, -HAND_TOL_M, HAND_TOL_M, None, CHECK_TOL),
        Block("box_level", d[2], -HAND_TOL_M, HAND_TOL_M, None, CHECK_TOL),
        Block("box_facing_forward", d[0], -2 * HAND_TOL_M, 2 * HAND_TOL_M, None, CHECK_TOL),
    ]
