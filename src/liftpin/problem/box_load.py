"""The box relative to the hands. The box is held level and moves with the grips (it translates, it does not
rotate), so each hand's force is exactly ``(W_h/g)(g - a_box)`` [N] (:meth:`Flavour.hand_force`), acting at that
hand's grip together with a couple (:meth:`Flavour.hand_moments`) that balances the box about its centre; its
rotational inertia does no work. In 2D the one ``grip`` frame carries both hands' share, and its force and couple
together equal the force acting at the box centre.
"""

from __future__ import annotations

from liftpin.task import Box


def centre_above_grip(box: Box) -> float:
    """Height of the box centre above the grip point [m]."""
    return box.height_m / 2 - box.grip_above_bottom_m
