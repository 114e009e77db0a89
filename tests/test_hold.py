"""``motion.hold_end_s``: the static effort of the end posture over a holding time after the lift is added to the
effort of the lift, in both flavours and both objectives; refused with a table (nothing is held there)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from liftpin.exceptions import LiftpinError
from liftpin.problem.lift_problem import N_PARAMS, LiftProblem
from liftpin.subject import reference_subject
from liftpin.task import task_from_dict
from tests.tasks import small_2d_lift, small_3d_lift

HELD_END = {"box_x_m": 0.35, "box_bottom_z_m": 1.03}


def _held(model: str, hold: float, kind: str) -> dict:
    data = small_3d_lift("hold") if model == "full40" else small_2d_lift("hold")
    data["study"]["model"] = model
    data["end"], data["table"] = dict(HELD_END), {"kind": "none"}
    if kind == "min_effort":
        data["objective"] = {"kind": "min_effort"}
        data["motion"] = {"box_weight_N": 100.0, "lift_time_bounds_s": [0.5, 3.0], "hold_end_s": hold}
    else:
        data["objective"] = {"kind": "max_weight"}
        data["motion"] = {"lift_time_bounds_s": [0.5, 3.0], "weight_bounds_N": [0.0, 1500.0], "hold_end_s": hold}
    return data


@pytest.mark.parametrize(("model", "kind"), [("sagittal5", "min_effort"), ("sagittal10", "max_weight"),
                                             ("full40", "min_effort")])
def test_hold_adds_the_static_effort_of_the_end_posture(model: str, kind: str, rng) -> None:
    """J(hold) - J(0) = hold · c_effort · effort(s = 1), at random decision vectors and objective weights; the end
    node is static, so its effort is the effort of holding that posture."""
    hold = 2.5
    prob = LiftProblem(task_from_dict(_held(model, hold, kind)), reference_subject())
    lay = prob.layout
    x, p = ca.SX.sym("x", lay.nx), ca.SX.sym("p", N_PARAMS)
    term = ca.Function("hold", [x, p], [prob.hold_effort(x, p)])
    base = LiftProblem(task_from_dict(_held(model, 0.0, kind)), reference_subject())
    assert float(ca.Function("h0", [x, p], [base.hold_effort(x, p)])(np.zeros(lay.nx), [1.0, 0.0, 0.0])) == 0.0
    lbx, ubx = prob.bounds()
    for _ in range(3):
        xv = rng.uniform(np.where(np.isfinite(lbx), lbx, -0.3), np.where(np.isfinite(ubx), ubx, 0.3))
        c_e = float(rng.uniform(0.2, 3.0))
        z = prob.node_inputs(xv, np.array([1.0]), c_effort=c_e)
        o_end = float(prob.node_function(z)[1])  # c_effort · T · effort(s = 1)
        expected = hold * o_end / xv[lay.t_index]
        assert float(term(xv, [c_e, 0.7, 0.0])) == pytest.approx(expected, rel=1e-12, abs=1e-14)
        assert expected > 0


def test_hold_is_refused_with_a_table() -> None:
    data = small_2d_lift("hold_table")
    data["motion"] = dict(data["motion"], hold_end_s=1.0)
    with pytest.raises(LiftpinError) as err:
        task_from_dict(data)
    assert "motion.hold_end_s" in str(err.value) and "table.kind = 'none'" in str(err.value)


def test_hold_is_typed() -> None:
    data = _held("sagittal10", 0.0, "min_effort")
    for bad in (-1.0, "2", float("nan"), 601.0):
        data["motion"]["hold_end_s"] = bad
        with pytest.raises(LiftpinError, match="hold_end_s"):
            task_from_dict(data)
