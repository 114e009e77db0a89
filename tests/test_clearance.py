"""Continuous clearance (issue 11 item 4): the box as a box against body segments as capsules, and the box's
corner against the table edge.

The reference distance is computed here independently, by brute force: for two convex sets the signed distance
is the largest separation ``min over the box of n·p − max over the segment of n·p`` over all unit directions n,
here over 20 000 directions (error below 1e-8 m at these sizes).
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest

from liftpin.problem.constraints.collision import max_below, segment_box_distance
from liftpin.subject import reference_subject
from tests.tasks import solved_small_2d_lift

SCALE = 0.01  # [m] collision.smoothing_m default
# the smooth distance is never above the exact one and at most this far below it (measured 7.2 mm on 400 random
# segments at a 1 cm smoothing; the bound leaves room for other shapes): 0.75 x smoothing
BELOW_TOL = 0.75 * SCALE
BOX = {"x_back": 0.30, "x_front": 0.65, "z_bottom": 0.50, "z_top": 0.65}

_A, _B, _X = ca.SX.sym("a", 3), ca.SX.sym("b", 3), ca.SX.sym("box", 4)
_BOXSX = {"x_back": _X[0], "x_front": _X[1], "z_bottom": _X[2], "z_top": _X[3]}
SMOOTH_SEGMENT = ca.Function("d", [_A, _B, _X], [segment_box_distance(_A, _B, _BOXSX, SCALE)])
SMOOTH_POINT = ca.Function("d", [_A, _X], [segment_box_distance(_A, None, _BOXSX, SCALE)])


def exact_distance(a, b, box: dict, n_dir: int = 20000) -> float:
    """Signed distance [m] between the segment a–b (x, z) and the box rectangle, by brute force over directions."""
    th = np.linspace(0.0, 2 * np.pi, n_dir, endpoint=False)
    n = np.stack([np.cos(th), np.sin(th)], axis=1)
    corners = np.array([[x, z] for x in (box["x_back"], box["x_front"]) for z in (box["z_bottom"], box["z_top"])])
    ends = np.array([a, b])
    return float(np.max((n @ corners.T).min(axis=1) - (n @ ends.T).max(axis=1)))


def _smooth(a, b, box=BOX) -> float:
    vec = [box["x_back"], box["x_front"], box["z_bottom"], box["z_top"]]
    if b is None:
        return float(SMOOTH_POINT([a[0], 0.0, a[1]], vec))
    return float(SMOOTH_SEGMENT([a[0], 0.0, a[1]], [b[0], 0.0, b[1]], vec))


@pytest.mark.parametrize(("a", "b", "exact"), [
    ((0.10, 0.0), (0.10, 0.90), 0.20),  # a vertical shank 20 cm behind the box: a face
    ((0.20, 0.80), None, float(np.hypot(0.10, 0.15))),  # a point off the back-top corner
    ((0.00, 0.30), (0.20, 0.55), 0.10),  # its end 10 cm behind the back face
    ((0.10, 0.40), (0.50, 0.45), 0.05),  # a thigh under the box: its end point 5 cm below the bottom
])
def test_smooth_distance_of_known_geometries(a, b, exact) -> None:
    """Hand-computed distances: the smooth one is never above and at most 0.75 × smoothing below."""
    assert exact_distance(a, b if b is not None else a, BOX) == pytest.approx(exact, abs=1e-7)
    d = _smooth(a, b)
    assert exact - BELOW_TOL <= d <= exact + 1e-9


def test_a_segment_through_the_box_between_points_is_caught() -> None:
    """A segment that crosses the box with both end points (and its middle third points) outside it: discrete
    points at its ends miss the overlap, the capsule row sees it (negative, about the 7.5 cm half height)."""
    a, b = (0.20, 0.575), (0.80, 0.575)
    assert exact_distance(a, b, BOX) == pytest.approx(-0.075, abs=1e-6)
    assert _smooth(a, b) < -0.075 + 1e-9


def test_smooth_distance_is_a_close_lower_bound_on_random_segments(rng) -> None:
    for _ in range(300):
        a = rng.uniform([-0.2, 0.0], [1.0, 1.2])
        length, angle = rng.uniform(0.0, 0.6), rng.uniform(0, 2 * np.pi)
        b = a + length * np.array([np.cos(angle), np.sin(angle)])
        exact, d = exact_distance(a, b, BOX), _smooth(a, b)
        if exact >= 0:
            assert d <= exact + 1e-9, (a, b)
        assert d >= exact - BELOW_TOL, (a, b)
        if abs(exact) > BELOW_TOL:
            assert np.sign(d) == np.sign(exact), (a, b)


def test_max_below_never_exceeds_the_max(rng) -> None:
    v = ca.SX.sym("v", 7)
    f = ca.Function("m", [v], [max_below([v[i] for i in range(7)], SCALE)])
    for _ in range(500):
        x = rng.normal(0.0, rng.choice([0.001, 0.01, 0.1]), 7)
        m = float(f(x))
        assert m <= x.max() + 1e-12
        assert m >= x.max() - 3 * 0.233 * SCALE  # three tree levels, at most 0.233 x scale each


# --- on a prediction --------------------------------------------------------------------------------------------


def capsules_of(model: pin.Model, skeleton, q: np.ndarray, collision) -> list[tuple[str, np.ndarray, np.ndarray,
                                                                                      float]]:
    """Capsule end points (x, z) and radii of one configuration, by Pinocchio's numeric kinematics."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)

    def joint(name: str) -> np.ndarray:
        return data.oMi[model.getJointId(name)].translation

    def frame(name: str) -> pin.SE3:
        return data.oMf[model.getFrameId(name)]

    head = next(b for b in skeleton.bodies if b.name == "head")
    head_centre = frame("head").act(np.array([0.0, 0.0, head.visuals[0].origin[2]]))
    thigh = next(b for b in skeleton.bodies if b.name == "thigh")
    knee_r = collision.knee_m if collision.knee_m is not None else float(thigh.visuals[0].size[0])
    ankle, knee, hip = joint("ankle_dorsiflexion"), joint("knee_flexion"), joint("hip_flexion")
    caps = [("toe", frame("toe").translation, frame("toe").translation, 0.02),
            ("shank", ankle, knee, collision.shank_m), ("knee", knee, knee, knee_r),
            ("thigh", knee, hip, collision.thigh_m), ("trunk", hip, frame("head").translation, collision.trunk_m),
            ("head", head_centre, head_centre, collision.head_m)]
    return [(n, a[[0, 2]], b[[0, 2]], r) for n, a, b, r in caps]


def test_prediction_box_clears_every_capsule_and_the_table_at_every_sample() -> None:
    """On the 101-sample output grid the box never enters a body capsule (exact distances), nor the table by more
    than the table row's 1 mm between-node tolerance."""
    from liftpin.model import load_model

    task, sol = solved_small_2d_lift()
    assert sol.success, sol.summary()
    loaded = load_model("sagittal10", reference_subject())
    tr = sol.trajectories
    half_d, half_h = task.box.depth_m / 2, task.box.height_m / 2
    closest = np.inf
    for k in range(len(tr["time"])):
        cx, cz = tr["box_centre"][k, 0], tr["box_centre"][k, 2]
        box = {"x_back": cx - half_d, "x_front": cx + half_d, "z_bottom": cz - half_h, "z_top": cz + half_h}
        for name, a, b, radius in capsules_of(loaded.model, loaded.skeleton, tr["q"][k], task.collision):
            clearance = exact_distance(a, b, box, 4000) - radius
            closest = min(closest, clearance)
            assert clearance >= -1e-4, f"t = {tr['time'][k]:.3f} s: box {clearance * 1e3:.2f} mm into the {name}"
        if k < len(tr["time"]) - 1:  # it rests on the table at the end
            over = box["z_bottom"] - task.table.height_m
            before = task.table.edge_x_m - box["x_front"]
            # 1 mm clear at the nodes (fading over the last 10 %), not into the table between them (0.1 µm)
            assert max(over, before) >= -1e-7, f"t = {tr['time'][k]:.3f} s: box corner in the table"
    assert closest < 0.05  # the clearance binds somewhere: the check is not vacuous
