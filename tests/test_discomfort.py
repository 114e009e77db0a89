"""objective.w_end_discomfort: the joint-limit discomfort of the end posture (liftpin.problem.discomfort).

The penalty's published values, its symmetry, the term in the NLP (absent at weight 0, ``p[2]·D(q(T))`` otherwise),
the refusal where the end is fixed, and a solve whose end leaves the limit the same lift ends on without it."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from liftpin.exceptions import LiftpinError
from liftpin.problem.discomfort import discomfort, joint_discomfort, limit_penalty
from liftpin.problem.lift_problem import LOG_OFFSET_N, N_PARAMS, LiftProblem
from liftpin.problem.splines import trapezoid_weights
from liftpin.solve import predict
from liftpin.subject import reference_subject
from liftpin.task import task_from_dict
from tests.tasks import small_2d_lift, small_3d_lift, solved_small_2d_lift


def test_penalty_is_one_at_the_limit_and_vanishes_beyond_a_tenth_of_the_range() -> None:
    """(0.5 sin(5r + π/2) + 0.5)^100 = cos(2.5 r)^200 (half-angle identity): 1 at r = 0, 0.21 at 5 % of the range,
    0.0018 at 10 %, strictly decreasing."""
    assert limit_penalty(0.0) == 1.0
    for r in (0.01, 0.05, 0.1, 0.2, 0.5):
        assert limit_penalty(r) == pytest.approx(math.cos(2.5 * r) ** 200, rel=1e-9)
    assert limit_penalty(0.05) == pytest.approx(0.2088, abs=5e-4)
    assert limit_penalty(0.10) == pytest.approx(0.00180, abs=5e-5)
    assert limit_penalty(0.20) < 1e-9
    r = np.linspace(0.0, 0.3, 200)  # strictly down while the values are representable (7e-28 at r = 0.3)
    assert np.all(np.diff(limit_penalty(r)) < 0)


@settings(max_examples=60, deadline=None)
@given(lower=st.floats(-3.0, 1.0), span=st.floats(0.05, 3.0), share=st.floats(0.0, 1.0))
def test_joint_discomfort_is_mirror_symmetric_and_bounded(lower: float, span: float, share: float) -> None:
    upper = lower + span
    d = share * span
    a, b = joint_discomfort(lower + d, lower, upper), joint_discomfort(upper - d, lower, upper)
    assert a == pytest.approx(b, rel=1e-9, abs=1e-15)
    assert 0.0 <= a <= 1.0 + 1e-12
    q = ca.SX.sym("q")
    assert float(ca.Function("d", [q], [joint_discomfort(q, lower, upper)])(lower + d)) == pytest.approx(
        a, rel=1e-12, abs=1e-15)


def test_a_range_must_be_positive() -> None:
    for lower, upper in ((1.0, 1.0), (1.0, 0.5), (-math.inf, 1.0), (0.0, math.nan)):
        with pytest.raises(ValueError, match="upper > lower"):
            joint_discomfort(0.0, lower, upper)


def _problem(w: float) -> LiftProblem:
    data = small_2d_lift("discomfort")
    data["objective"] = dict(data["objective"], w_end_discomfort=w)
    return LiftProblem(task_from_dict(data), reference_subject())


def test_the_term_is_absent_at_weight_zero_and_p2_times_d_otherwise(rng) -> None:
    """At weight 0 the objective does not depend on p[2] (the papers' problem, unchanged); with a weight it is
    p[2] · Σ (QU + QL) of the last control point over every revolute independent joint (the pelvis translations
    left out), recomputed here from the joint ranges of the skeleton."""
    plain = _problem(0.0)
    x, p = ca.SX.sym("x", plain.layout.nx), ca.SX.sym("p", N_PARAMS)
    off = plain.global_terms(x, p)[0].f
    assert not ca.depends_on(off, p[2])
    prob = _problem(0.3)
    f = ca.Function("f", [x, p], [prob.global_terms(x, p)[0].f])
    lay, fl = prob.layout, prob.flavour
    joints = {j.name: j for j in prob.loaded.skeleton.joints}
    held = prob.discomfort_joints()
    assert not any(n.startswith("pelvis") for n in held)
    assert {"spine_flexion", "knee_flexion", "hip_flexion"} <= set(held)
    lbx, ubx = prob.bounds()
    for _ in range(3):
        xv = rng.uniform(np.where(np.isfinite(lbx), lbx, -0.3), np.where(np.isfinite(ubx), ubx, 0.3))
        k = lay.p_index(lay.n_ctrl - 1, fl.independent.index("spine_flexion"))
        xv[k] = joints["spine_flexion"].upper  # one joint at its limit: at least 1
        expected = sum(joint_discomfort(xv[lay.p_index(lay.n_ctrl - 1, fl.independent.index(n))],
                                        joints[n].lower, joints[n].upper) for n in held)
        assert expected >= 1.0
        c = float(rng.uniform(0.1, 2.0))
        assert float(f(xv, [0.5, 0.0, c])) - float(f(xv, [0.5, 0.0, 0.0])) == pytest.approx(c * expected, rel=1e-12)
        summary = prob.end_discomfort_summary(xv)
        assert summary["discomfort"] == pytest.approx(expected, rel=1e-12)
        assert summary["joints"]["spine_flexion"] >= 1.0 - 1e-12


def test_the_virtual_pelvis_rotations_are_not_priced() -> None:
    """full40: every revolute spline joint but the three pelvis rotations, whose ±90° bounds are no anatomical
    range; the end margin still holds all of them."""
    data = small_3d_lift("discomfort_3d")
    data["objective"] = dict(data["objective"], w_end_discomfort=0.1)
    prob = LiftProblem(task_from_dict(data), reference_subject())
    priced, margin = prob.discomfort_joints(), prob.revolute_joints()
    assert set(margin) - set(priced) == {"pelvis_tilt", "pelvis_list", "pelvis_rotation"}
    assert {"lumbar_flexion", "thoracic_flexion", "knee_flexion_r", "forearm_pronation_l"} <= set(priced)


def test_refused_when_every_priced_joint_is_fixed_at_the_end() -> None:
    data = small_2d_lift("all_fixed")
    data["objective"] = dict(data["objective"], w_end_discomfort=0.1)
    prob = LiftProblem(task_from_dict(small_2d_lift("names")), reference_subject())
    joints = {j.name: j for j in prob.loaded.skeleton.joints}
    fixed = {n: (joints[n].lower + joints[n].upper) / 2 for n in prob.discomfort_joints()}
    data["motion"] = dict(data["motion"], end_posture_rad=fixed)
    with pytest.raises(LiftpinError) as err:
        LiftProblem(task_from_dict(data), reference_subject())
    assert "objective.w_end_discomfort" in str(err.value) and "end_posture_rad" in str(err.value)
    fixed.pop("knee_flexion")  # one joint left free: allowed
    data["motion"]["end_posture_rad"] = fixed
    LiftProblem(task_from_dict(data), reference_subject())


def test_refused_when_the_end_posture_is_fixed_before_the_lift() -> None:
    data = small_2d_lift("fixed_end")
    data["end"], data["table"] = {"box_x_m": 0.35, "box_bottom_z_m": 1.03}, {"kind": "none"}
    data["objective"] = {"kind": "min_effort", "effort": "strength", "w_end_discomfort": 0.1}
    data["motion"] = {"box_weight_N": 147.15, "lift_time_bounds_s": [0.5, 3.0], "end_posture": "least_static_effort"}
    with pytest.raises(LiftpinError) as err:
        task_from_dict(data)
    text = str(err.value)
    assert "objective.w_end_discomfort" in text and "least_static_effort" in text, text
    for bad in (-0.1, float("nan"), 11.0, "0.1"):
        data["objective"]["w_end_discomfort"] = bad
        data["motion"].pop("end_posture", None)
        with pytest.raises(LiftpinError, match="w_end_discomfort"):
            task_from_dict(data)


def test_the_coarse_reference_lift_ends_off_the_spine_limit_with_the_term() -> None:
    """The coarse 2D reference (tests/tasks.py) ends with the spine on its flexion limit; with w = 0.1 (Eq. 9's
    normalised units) it ends with no joint within 0.5° of a range limit, trusted. The normalisation runs A and B
    leave the term out (the same normalisation as without it), the objective is Eq. 9 + 0.1 · D, and the reported
    discomfort equals the formula applied to the end angles of the output trajectories."""
    _, plain = solved_small_2d_lift()
    assert plain.success and plain.end_discomfort["w_end_discomfort"] == 0.0
    assert plain.end_discomfort["discomfort"] >= 1.0 - 1e-6  # the spine on its limit
    assert "spine_flexion" in {b["joint"] for b in plain.range_bounds["end"]}
    data = small_2d_lift("discomfort_solve")
    data["objective"] = dict(data["objective"], w_end_discomfort=0.1)
    task = task_from_dict(data)
    sol = predict(task)
    assert sol.success, sol.reason()
    assert sol.range_bounds["end"] == []
    for key in ("effort_A", "effort_B", "weight_A_N", "weight_B_N", "c_effort", "c_weight"):
        assert sol.normalization[key] == pytest.approx(plain.normalization[key], rel=1e-9, abs=1e-12), key
    norm = sol.normalization
    assert norm["c_discomfort"] == 0.1 and "c_discomfort" not in plain.normalization
    effort = sol.lift_time_s * float(trapezoid_weights(sol.node_s) @ sol.node_trajectories["effort"].ravel())
    eq9 = norm["c_effort"] * effort - norm["c_weight"] * math.log(sol.weight_N + LOG_OFFSET_N)
    assert sol.objective == pytest.approx(eq9 + 0.1 * sol.end_discomfort["discomfort"], rel=1e-9)
    prob = LiftProblem(task, reference_subject())
    joints = {j.name: j for j in prob.loaded.skeleton.joints}
    names = prob.discomfort_joints()
    end = sol.trajectories["q"][-1]
    recomputed = discomfort(np.array([end[sol.joint_names.index(n)] for n in names]),
                            np.array([joints[n].lower for n in names]), np.array([joints[n].upper for n in names]))
    assert sol.end_discomfort["discomfort"] == pytest.approx(recomputed, rel=1e-6, abs=1e-12)
    assert sol.end_discomfort["w_end_discomfort"] == 0.1
    assert 0.0 < sol.end_discomfort["discomfort"] < 0.2  # every joint more than 5 % of its range inside
