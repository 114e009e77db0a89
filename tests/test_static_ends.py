"""Static ends of a lift (liftpin.static_ends, issue 11): the joints at a range limit and whether the task forces
them there; the least-static-effort end (``motion.end_posture``).

The static test is checked on cases whose answer follows from the physics: a light box set on the 1 m table can
be held with the spine well inside its flexion limit, a 900 N box cannot be held with the spine
near upright; the room inside a limit shrinks as the box gets heavier; a margin wider than the
range is refused; the words in the report and the README say which is which.
"""

from __future__ import annotations

from types import SimpleNamespace

import casadi as ca
import numpy as np
import pytest

from liftpin.exceptions import LiftpinError
from liftpin.problem.lift_problem import WEIGHT_SCALE_N, LiftProblem
from liftpin.report.limits import range_bound_texts
from liftpin.solve import _single_thread, initial_guess, predict, predict_posture
from liftpin.static_ends import (
    AT_BOUND_RAD,
    LEAST_EFFORT_PULL,
    StaticHold,
    joints_at_bounds,
    least_static_effort_end,
    range_bounds,
)
from liftpin.subject import load_subject
from liftpin.task import task_from_dict
from tests.tasks import small_2d_lift, small_3d_lift


def _joint(name: str, lower: float, upper: float) -> SimpleNamespace:
    return SimpleNamespace(name=name, lower=lower, upper=upper)


def test_joints_at_bounds_finds_limits_within_half_a_degree_and_skips_translations():
    joints = [_joint("pelvis_tx", -1.0, 1.0), _joint("hip", -0.5, 2.0), _joint("knee", 0.0, 2.5),
              _joint("spine", -0.4, 1.1), _joint("pelvis_tilt", -1.5, 1.5)]
    q = np.array([1.0, 2.0 - 0.9 * AT_BOUND_RAD, 1.0, -0.4 + 1.1 * AT_BOUND_RAD, -1.5])
    found = joints_at_bounds(q, joints)
    assert [(e["joint"], e["limit"]) for e in found] == [("hip", "upper"), ("pelvis_tilt", "lower")]
    assert found[0]["limit_deg"] == pytest.approx(np.degrees(2.0))
    assert found[0]["angle_deg"] == pytest.approx(np.degrees(q[1]))


def _end_hold(weight_N: float) -> tuple[StaticHold, int]:  # noqa: N803
    """The static end of the 2D reference task (box on the 1 m table, 0.64 m ahead) holding ``weight_N``, seeded
    by liftpin's own static end posture at 50 N."""
    task = task_from_dict(small_2d_lift("range_bounds"))
    prob = LiftProblem(task, load_subject("subject8"))
    lay, fl = prob.layout, prob.flavour
    with _single_thread():
        q_end = predict_posture(prob, 1.0, 50.0)
    x = np.zeros(lay.nx)
    for i in range(lay.n_ctrl):
        for j in range(fl.n):
            x[lay.p_index(i, j)] = q_end[j]
    x[lay.load_index] = weight_N / WEIGHT_SCALE_N
    x[lay.t_index] = 1.5
    return StaticHold.of_solution(prob, x, 1.0), fl.independent.index("spine_flexion")


def test_light_box_is_held_off_the_spine_limit_and_a_heavy_one_is_not():
    light, spine = _end_hold(50.0)
    assert light.holds(spine, "upper", np.radians(20.0))[0]
    heavy, _ = _end_hold(900.0)
    ok, why = heavy.holds(spine, "upper", np.radians(50.0), explain=True)
    assert not ok
    assert "strength" in why or "balance" in why or "toe" in why, why
    room_light, _ = light.room(spine, "upper")
    room_heavy, why_heavy = heavy.room(spine, "upper")
    assert room_light > room_heavy + np.radians(5.0)  # a heavier box leaves less room inside the limit
    assert why_heavy  # something stops the spine further inside, and the diagnosis names it


def test_margin_wider_than_the_range_is_refused():
    hold, spine = _end_hold(50.0)
    ok, why = hold.holds(spine, "upper", float(hold.hi[spine] - hold.lo[spine]) + 0.1)
    assert not ok and "narrower" in why


def test_range_bounds_of_a_posture_at_its_limit_and_the_words():
    """A lift whose end posture has the spine exactly at its flexion limit: reported at the end, tested, and
    (50 N on the table) the objective's choice with room inside."""
    hold, spine = _end_hold(50.0)
    prob = hold.prob
    lay = prob.layout
    x = np.zeros(lay.nx)
    q = np.clip(hold.q_pred, hold.lo, hold.hi)
    q[spine] = hold.hi[spine]
    for i in range(lay.n_ctrl):
        for j in range(prob.flavour.n):
            x[lay.p_index(i, j)] = q[j]
    x[lay.load_index] = 50.0 / WEIGHT_SCALE_N
    x[lay.t_index] = 1.5
    out = range_bounds(prob, x)
    end = [e for e in out["end"] if e["joint"] == "spine_flexion"]
    assert end and end[0]["limit"] == "upper" and end[0]["forced"] is False
    assert end[0]["room_deg"] >= 5.0
    texts = range_bound_texts({"joints_at_range_bounds": out})
    assert any(t.startswith("spine_flexion at its upper limit") and "objective's choice" in t for t in texts["end"])
    forced = {"joints_at_range_bounds": {"end": [{"joint": "elbow_flexion", "limit": "lower", "limit_deg": 0.0,
                                                  "angle_deg": 0.0, "room_deg": 0.0, "forced": True,
                                                  "why": "out of reach: with every joint ..."}]}}
    assert "forced by the task" in range_bound_texts(forced)["end"][0]


# --- motion.end_posture = "least_static_effort" ------------------------------------------------------------------
HELD_END = {"box_x_m": 0.35, "box_bottom_z_m": 1.03}


def _held_15kg(model: str = "sagittal10", **motion) -> dict:
    """A coarse version of pipelines/lift15kg_held_2d.toml (15 kg from the floor, held at the end, no table)."""
    data = small_3d_lift("held") if model == "full40" else small_2d_lift("held")
    data["study"]["model"] = model
    data["end"], data["table"] = dict(HELD_END), {"kind": "none"}
    data["objective"] = {"kind": "min_effort", "effort": "strength"}
    data["motion"] = {"box_weight_N": 147.15, "lift_time_bounds_s": [0.5, 3.0], **motion}
    return data


@pytest.mark.parametrize(("change", "needs"), [
    ({"table": {"edge_x_m": 0.625, "height_m": 1.0}, "end": {"box_x_m": 0.64, "box_bottom_z_m": 1.0}},
     "table.kind = 'none'"),
    ({"objective": {"kind": "max_weight"}, "motion": {"end_posture": "least_static_effort"}},
     "objective.kind = 'min_effort'"),
    ({"motion": {"box_weight_N": 147.15, "end_posture": "least_static_effort", "hold_end_s": 2.0}},
     "motion.hold_end_s = 0"),
])
def test_least_static_effort_end_is_refused_where_it_does_not_apply(change: dict, needs: str) -> None:
    data = _held_15kg(end_posture="least_static_effort")
    data.update(change)
    with pytest.raises(LiftpinError) as err:
        task_from_dict(data)
    text = str(err.value)
    assert "motion.end_posture" in text and "least_static_effort" in text and needs in text, text


def test_end_posture_is_typed() -> None:
    with pytest.raises(LiftpinError, match="end_posture"):
        task_from_dict(_held_15kg(end_posture="upright"))


def test_least_static_effort_end_agrees_with_the_posture_prediction_from_another_seed() -> None:
    """Two searches for the same static optimum: predict_posture (its own seeds) and least_static_effort_end
    from a stooped end posture. Same posture to 0.01 rad, and it satisfies every end row."""
    task = task_from_dict(_held_15kg(end_posture="least_static_effort"))
    prob = LiftProblem(task, load_subject("subject8"))
    lay, fl = prob.layout, prob.flavour
    with _single_thread():
        q_ref = predict_posture(prob, 1.0, 147.15)
    stoop = {"spine_flexion": 0.9, "hip_flexion": 0.8, "knee_flexion": 0.1, "shoulder_flexion": 0.6,
             "elbow_flexion": 0.3}
    x0 = np.zeros(lay.nx)
    for j, name in enumerate(fl.independent):
        x0[lay.p_index(lay.n_ctrl - 1, j)] = stoop.get(name, 0.0)
    x0[lay.load_index] = 147.15 / WEIGHT_SCALE_N
    x0[lay.t_index] = 1.5
    q = least_static_effort_end(prob, x0)
    assert np.max(np.abs(q - q_ref)) < 0.01, np.degrees(q - q_ref)


def test_least_static_effort_end_in_3d_holds_the_box_within_every_row() -> None:
    """3D: from the standing posture, a static end that holds the box at its place (x, z; y = 0), inside every
    node row of t = T with the margins, and left-right symmetric within the task's 0.1 rad."""
    task = task_from_dict(_held_15kg("full40", end_posture="least_static_effort"))
    prob = LiftProblem(task, load_subject("subject8"))
    lay, fl = prob.layout, prob.flavour
    x0 = np.zeros(lay.nx)
    x0[lay.load_index] = 147.15 / 2 / WEIGHT_SCALE_N
    x0[lay.t_index] = 1.5
    q = least_static_effort_end(prob, x0)
    hold = StaticHold(prob, 1.0, np.array([147.15 / 2] * 2), q, np.zeros(fl.n_channels), margins=True,
                      pull=LEAST_EFFORT_PULL, pull_to=np.zeros(fl.n))
    ok, w = hold.solve(lo=q, hi=q)  # the posture held fixed, the ground-reaction split free: feasible
    assert ok and np.max(np.abs(w[:fl.n] - q)) < 1e-9
    g = np.array(ca.Function("g", [hold.w], [hold.g])(w)).ravel()
    assert np.all(g >= hold.lbg - 1e-6) and np.all(g <= hold.ubg + 1e-6)
    centre = np.array(ca.Function("c", [hold.q], [fl.params.bind(fl.box_centre_of(fl.q_full(hold.q)))])(q)).ravel()
    assert centre[0] == pytest.approx(HELD_END["box_x_m"], abs=1e-6)
    assert centre[1] == pytest.approx(0.0, abs=1e-6)


def test_a_15kg_lift_with_the_least_static_effort_end_ends_on_it_off_every_limit() -> None:
    """The coarse 15 kg held lift: trusted, its end is the fixed least-static-effort posture, no joint there at a
    range limit (the free end of the same lift ends with the spine on its limit: README kinematics block)."""
    task = task_from_dict(_held_15kg(end_posture="least_static_effort"))
    sol = predict(task, progress=False)
    assert sol.success, sol.reason()
    q_end = sol.sample(np.array([1.0]))["q"][0]
    prob = LiftProblem(task, load_subject("subject8"))
    idx = [sol.joint_names.index(n) for n in prob.flavour.independent]
    with _single_thread():
        q_ref = predict_posture(prob, 1.0, 147.15)
    assert np.max(np.abs(q_end[idx] - q_ref)) < 0.01
    assert sol.range_bounds["end"] == [], sol.range_bounds["end"]


# --- motion.end_range_margin_deg ---------------------------------------------------------------------------------
def _with_margin(data: dict, margin_deg: float, **motion) -> dict:
    data["motion"] = {**data.get("motion", {}), "end_range_margin_deg": margin_deg, **motion}
    return data


SAGITTAL10_HELD = ["hip_flexion", "knee_flexion", "ankle_dorsiflexion", "spine_flexion", "shoulder_flexion",
                   "elbow_flexion"]  # its pelvis tilt is eliminated, its MTP held at 0


@pytest.mark.parametrize(("model", "stand_up"), [("sagittal10", False), ("full40", False), ("sagittal10", True)])
def test_end_range_margin_narrows_the_end_posture_only(model: str, stand_up: bool) -> None:
    """Both flavours: the end posture's control points (the last three, which the static end ties together, and
    with ``stand_up`` the phase's first three, tied to it) of every revolute spline joint are 7° inside its range;
    the pelvis translations and every other variable keep their bounds; the full40 pelvis rotations are held."""
    data = small_2d_lift("m") if model == "sagittal10" else small_3d_lift("m")
    if stand_up:
        data["motion"] = {**data["motion"], "stand_up": True}
    subject = load_subject("subject8")
    base = LiftProblem(task_from_dict(data), subject)
    prob = LiftProblem(task_from_dict(_with_margin(data, 7.0)), subject)
    (lb0, ub0), (lb, ub) = base.bounds(), prob.bounds()
    lay, m = prob.layout, np.radians(7.0)
    held = prob.end_margin_joints()
    if model == "sagittal10":
        assert held == SAGITTAL10_HELD
    else:
        translations = {"pelvis_tx", "pelvis_ty", "pelvis_tz"}
        assert {"pelvis_tilt", "pelvis_list", "pelvis_rotation"} <= set(held) and not translations & set(held)
        assert len(held) == len(prob.flavour.independent) - len(translations & set(prob.flavour.independent))
    changed = np.zeros(lay.nx, dtype=bool)
    for name in held:
        j = prob.flavour.independent.index(name)
        ks = [lay.p_index(i, j) for i in (lay.n_ctrl - 3, lay.n_ctrl - 2, lay.n_ctrl - 1)]
        ks += [lay.r_index(i, j) for i in range(3)] if stand_up else []
        for k in ks:
            assert lb[k] == pytest.approx(lb0[k] + m) and ub[k] == pytest.approx(ub0[k] - m), name
            changed[k] = True
    np.testing.assert_array_equal(lb[~changed], lb0[~changed])
    np.testing.assert_array_equal(ub[~changed], ub0[~changed])


@pytest.mark.parametrize(("model", "margin", "motion", "words"), [
    ("sagittal10", 44.5, {}, ["motion.end_range_margin_deg", "44.5", "less than 44.1°", "spine_flexion (88.2°)"]),
    ("full40", 10.0, {}, ["motion.end_range_margin_deg", "less than 10°", "thoracic_bending (20°)"]),
    ("full40", 25.0, {}, ["motion.end_range_margin_deg", "25", "thoracic_bending"]),
    ("sagittal10", 5.0, {"end_posture_rad": {"spine_flexion": 1.08}},
     ["motion.end_posture_rad.spine_flexion", "1.08", "5° inside"]),  # 61.9°, limit 63.5°
])
def test_end_range_margin_that_cannot_hold_is_refused_by_name(model, margin, motion, words) -> None:
    data = small_2d_lift("m") if model == "sagittal10" else small_3d_lift("m")
    with pytest.raises(LiftpinError) as err:
        LiftProblem(task_from_dict(_with_margin(data, margin, **motion)), load_subject("subject8")).bounds()
    for word in words:
        assert word in str(err.value), str(err.value)


@pytest.mark.parametrize("margin", [-1.0, 46.0, float("nan")])
def test_end_range_margin_is_typed(margin: float) -> None:
    with pytest.raises(LiftpinError, match="end_range_margin_deg"):
        task_from_dict(_with_margin(small_2d_lift("m"), margin))


def test_least_static_effort_end_is_sought_within_the_end_margin() -> None:
    """The coarse 15 kg held lift's least-static-effort end has its hip 12.4° inside its extension limit (measured;
    every other joint 17° or more inside its range). With a 15° end margin that posture is sought within the margin:
    every joint lies 15° inside its range and the hip on the margin."""
    task = task_from_dict(_with_margin(_held_15kg(end_posture="least_static_effort"), 15.0))
    prob = LiftProblem(task, load_subject("subject8"))
    lbx, ubx = prob.bounds()
    x0 = np.clip(initial_guess(prob, 147.15, 1.5, progress=False), lbx, ubx)
    end = least_static_effort_end(prob, x0)
    joints = {j.name: j for j in prob.loaded.skeleton.joints}
    m = np.radians(15.0)
    for name in prob.end_margin_joints():
        value = end[prob.flavour.independent.index(name)]
        assert joints[name].lower + m - 1e-7 <= value <= joints[name].upper - m + 1e-7, name
    hip = end[prob.flavour.independent.index("hip_flexion")]
    assert hip == pytest.approx(joints["hip_flexion"].lower + m, abs=np.radians(0.5))


def _fixed_150N(name: str) -> dict:
    """The coarse 2D table lift with a 150 N box in 1.5 s (minimum effort, node-only: a few seconds)."""
    return small_2d_lift(name, objective={"kind": "min_effort"}, motion={"box_weight_N": 150.0, "lift_time_s": 1.5},
                         solver={"n_control_points": 8, "n_nodes": 16, "progress": False, "refine": False})


def test_a_lift_with_an_end_margin_ends_inside_every_range_and_says_the_task_held_it() -> None:
    """The coarse 2D table lift ends with the spine on its flexion limit; with a 5° end margin every rotational
    joint ends at least 5° inside its range, nothing is at a range limit at t = T, and each joint on the margin is
    reported forced by the task, in result.json's entries and in the report's words."""
    free = predict(task_from_dict(_fixed_150N("free")))
    assert free.success, free.reason()
    task = task_from_dict(_with_margin(_fixed_150N("margin"), 5.0))
    prob = LiftProblem(task, load_subject("subject8"))
    joints = {j.name: j for j in prob.loaded.skeleton.joints}
    skeleton = [joints[n] for n in free.joint_names]
    assert joints_at_bounds(free.sample(np.array([1.0]))["q"][0], skeleton)  # measured: the spine at 63.5°
    sol = predict(task)
    assert sol.success, sol.reason()
    q_end = sol.sample(np.array([1.0]))["q"][0]
    assert not joints_at_bounds(q_end, skeleton)
    m = np.radians(5.0)
    for name in prob.end_margin_joints():
        value = q_end[sol.joint_names.index(name)]
        assert joints[name].lower + m - 1e-7 <= value <= joints[name].upper - m + 1e-7, name
    end = sol.range_bounds["end"]
    assert end and all(e["task_margin_deg"] == 5.0 and e["forced"] is True for e in end), end
    texts = range_bound_texts({"joints_at_range_bounds": sol.range_bounds})["end"]
    assert all("5° inside its" in t and "forced by the task (motion.end_range_margin_deg)" in t for t in texts)


# --- motion.end_range_margin_joints ------------------------------------------------------------------------------
@pytest.mark.parametrize(("model", "named", "margin"), [
    ("sagittal10", ["spine_flexion"], 7.0),
    ("sagittal10", ["knee_flexion", "spine_flexion"], 7.0),
    ("full40", ["thoracic_flexion", "lumbar_flexion"], 8.0),  # thoracic flexion spans 20.2°
    # thoracic bending (20°) is not held, so the margin may exceed 10°: half the lumbar flexion range is 34°
    ("full40", ["lumbar_flexion"], 12.0),
])
def test_end_range_margin_joints_narrow_only_the_joints_named(model: str, named: list[str], margin: float) -> None:
    """With ``end_range_margin_joints`` only the joints named (in the flavour's order, whatever the order given)
    have the end posture's control points narrowed; every other bound is the task's without the margin."""
    data = small_2d_lift("m") if model == "sagittal10" else small_3d_lift("m")
    subject = load_subject("subject8")
    base = LiftProblem(task_from_dict(data), subject)
    prob = LiftProblem(task_from_dict(_with_margin(data, margin, end_range_margin_joints=named)), subject)
    held = prob.end_margin_joints()
    assert held == [n for n in prob.flavour.independent if n in named]
    (lb0, ub0), (lb, ub) = base.bounds(), prob.bounds()
    lay, m = prob.layout, np.radians(margin)
    changed = np.zeros(lay.nx, dtype=bool)
    for name in held:
        j = prob.flavour.independent.index(name)
        for k in [lay.p_index(i, j) for i in (lay.n_ctrl - 3, lay.n_ctrl - 2, lay.n_ctrl - 1)]:
            assert lb[k] == pytest.approx(lb0[k] + m) and ub[k] == pytest.approx(ub0[k] - m), name
            changed[k] = True
    assert changed.sum() == 3 * len(named)
    np.testing.assert_array_equal(lb[~changed], lb0[~changed])
    np.testing.assert_array_equal(ub[~changed], ub0[~changed])


@pytest.mark.parametrize(("model", "margin", "named", "words"), [
    ("sagittal10", 5.0, ["lumbar_flexion"], ["motion.end_range_margin_joints", "lumbar_flexion", "spine_flexion"]),
    ("full40", 5.0, ["pelvis_tx"], ["motion.end_range_margin_joints", "pelvis_tx", "pelvis_tilt"]),
    ("sagittal10", 5.0, ["pelvis_tilt"], ["motion.end_range_margin_joints", "pelvis_tilt"]),  # eliminated in 2D
    ("sagittal10", 0.0, ["spine_flexion"], ["end_range_margin_joints", "end_range_margin_deg > 0"]),
    ("sagittal10", 5.0, ["spine_flexion", "spine_flexion"], ["end_range_margin_joints", "without repeats"]),
    ("full40", 10.0, ["thoracic_bending", "lumbar_flexion"], ["end_range_margin_deg", "thoracic_bending (20°)"]),
])
def test_end_range_margin_joints_that_cannot_be_held_are_refused_by_name(model, margin, named, words) -> None:
    """A name that is not a revolute spline joint of the flavour is refused with the names allowed; the list needs
    a margin, has no repeats, and the narrowest-range rule applies to the joints named."""
    data = small_2d_lift("m") if model == "sagittal10" else small_3d_lift("m")
    with pytest.raises(LiftpinError) as err:
        LiftProblem(task_from_dict(_with_margin(data, margin, end_range_margin_joints=named)),
                    load_subject("subject8")).bounds()
    for word in words:
        assert word in str(err.value), str(err.value)


def test_a_margin_on_the_spine_alone_holds_the_spine_and_tests_the_rest() -> None:
    """The coarse 2D table lift with a 5° end margin on the spine alone: the spine ends at least 5° inside its
    range and is reported forced by the task; every other joint at a range limit at t = T is tested as without
    the margin (it carries a verdict, not the task's margin)."""
    task = task_from_dict(_with_margin(_fixed_150N("spine"), 5.0, end_range_margin_joints=["spine_flexion"]))
    sol = predict(task)
    assert sol.success, sol.reason()
    prob = LiftProblem(task, load_subject("subject8"))
    joints = {j.name: j for j in prob.loaded.skeleton.joints}
    spine = sol.sample(np.array([1.0]))["q"][0][sol.joint_names.index("spine_flexion")]
    assert spine <= joints["spine_flexion"].upper - np.radians(5.0) + 1e-7
    end = sol.range_bounds["end"]
    margin = [e for e in end if e.get("task_margin_deg") is not None]
    assert [e["joint"] for e in margin] in ([], ["spine_flexion"])
    for e in end:
        if e.get("task_margin_deg") is None:
            assert e["joint"] != "spine_flexion" and e["forced"] is not None and e["room_deg"] is not None, e


def test_the_3d_guess_task_carries_the_joint_options_in_sagittal_names() -> None:
    """A full40 task names full40 joints; its initial guess solves the sagittal10 task, which must get them in
    sagittal10's names (before, ``end_range_margin_joints`` or a fixed posture with full40 names was refused
    there, so the 3D task could not start): the end margin on lumbar + thoracic flexion holds the 2D spine,
    both hips' fixed angles give the 2D hip their mean, lumbar + thoracic flexion the spine their sum, and a
    joint with no sagittal counterpart (the wrist, the forearms) is left out; the 2D problem then poses."""
    from liftpin.solve import sagittal_guess_task

    data = small_3d_lift("g")
    data["motion"] = {**data["motion"], "end_range_margin_deg": 5.0,
                      "end_range_margin_joints": ["lumbar_flexion", "thoracic_flexion", "forearm_pronation_r",
                                                  "forearm_pronation_l"],
                      "start_posture_rad": {"hip_flexion_r": 1.0, "hip_flexion_l": 1.2, "lumbar_flexion": 0.5,
                                            "thoracic_flexion": 0.1, "wrist_flexion_r": 0.1}}
    subject = load_subject("subject8")
    task2 = sagittal_guess_task(task_from_dict(data), subject)
    assert task2.study.model == "sagittal10"
    assert task2.motion.end_range_margin_joints == ("spine_flexion",) and task2.motion.end_range_margin_deg == 5.0
    assert task2.motion.start_posture_rad == pytest.approx({"spine_flexion": 0.6, "hip_flexion": 1.1})
    LiftProblem(task2, subject).bounds()  # poses: every name is sagittal10's
    data["motion"]["end_range_margin_joints"] = ["forearm_pronation_r", "forearm_pronation_l"]
    task2 = sagittal_guess_task(task_from_dict(data), subject)
    assert task2.motion.end_range_margin_joints == () and task2.motion.end_range_margin_deg == 0.0


@pytest.mark.slow
def test_a_3d_task_with_fixed_side_postures_solves() -> None:
    """End to end (about 25 s here): a full40 task that fixes both hips' start angle (full40 names) gets its 2D
    initial guess and converges with the hips at that angle (it failed with "unknown joint of sagittal10")."""
    data = small_3d_lift("g")
    data["motion"] = {**data["motion"], "start_posture_rad": {"hip_flexion_r": 1.9, "hip_flexion_l": 1.9}}
    data["solver"] = {**data.get("solver", {}), "progress": False}
    sol = predict(task_from_dict(data))
    assert sol.success, sol.reason()
    q0 = sol.sample(np.array([0.0]))["q"][0]
    for name in ("hip_flexion_r", "hip_flexion_l"):
        assert q0[sol.joint_names.index(name)] == pytest.approx(1.9, abs=1e-9)
