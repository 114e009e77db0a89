"""The functions of ``benchmarks/independent_checks.py`` on known geometry, so that the script cannot pass by
computing nothing: hand-computed box–segment distances, the toe torque of a known centre of pressure, the cited
MTP limit, the README markers, and one committed result folder when present."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))  # the script imports its sibling readme_blocks
_SPEC = importlib.util.spec_from_file_location("independent_checks", REPO / "benchmarks" / "independent_checks.py")
ic = importlib.util.module_from_spec(_SPEC)
sys.modules["independent_checks"] = ic
_SPEC.loader.exec_module(ic)

BOX = ic.box_of(0.475, 0.575, 0.35, 0.15)  # x 0.30…0.65, z 0.50…0.65 [m]


def test_box_of_gives_the_faces() -> None:
    assert BOX == pytest.approx({"x_back": 0.30, "x_front": 0.65, "z_bottom": 0.50, "z_top": 0.65})


@pytest.mark.parametrize(("a", "b", "exact"), [
    ((0.10, 0.0), (0.10, 0.90), 0.20),  # a vertical shank 20 cm behind the back face
    ((0.20, 0.80), (0.20, 0.80), float(np.hypot(0.10, 0.15))),  # a point off the back-top corner
    ((0.00, 0.30), (0.20, 0.55), 0.10),  # its end 10 cm behind the back face
    ((0.10, 0.40), (0.50, 0.45), 0.05),  # a thigh under the box: its end 5 cm below the bottom
    ((0.20, 0.70), (0.70, 0.70), 0.05),  # a segment 5 cm above the top face
    ((0.20, 0.575), (0.80, 0.575), -0.075),  # through the box, both ends outside: 7.5 cm half height deep
    ((0.40, 0.52), (0.40, 0.52), -0.02),  # a point inside, 2 cm above the bottom face
])
def test_exact_distance_of_known_geometries(a, b, exact) -> None:
    assert ic.exact_distance(np.array(a), np.array(b), BOX) == pytest.approx(exact, abs=1e-7)


def test_exact_distance_agrees_with_the_brute_force_support_distance(rng) -> None:
    overlaps = 0
    for _ in range(200):
        a = rng.uniform([-0.2, 0.0], [1.0, 1.2])
        b = a + rng.uniform(0.0, 0.6) * np.array([np.cos(t := rng.uniform(0, 2 * np.pi)), np.sin(t)])
        exact, brute = ic.exact_distance(a, b, BOX), ic.support_distance(a, b, BOX, 20000)
        # the brute force is a lower bound, off by at most about length × π/n at a segment's normal
        assert brute - 1e-12 <= exact <= brute + 0.6 * np.pi / 20000 + 1e-9, (a, b)
        overlaps += exact < 0
    assert overlaps > 0  # the overlapping (penetration depth) branch was exercised too


def test_toe_torque_of_a_cop_one_centimetre_ahead_of_the_mtp() -> None:
    assert ic.toe_torque_Nm(1000.0, 0.135, 0.125) == pytest.approx(10.0, rel=1e-12)
    assert ic.toe_torque_Nm(1000.0, 0.115, 0.125) == 0.0  # behind the ball of the foot: the toes carry nothing


def test_mtp_limit_is_the_cited_strength() -> None:
    assert ic.mtp_limit_Nm(0.0, 1) == pytest.approx(6.3)
    assert ic.mtp_limit_Nm(1.05, 2) == pytest.approx(2 * (6.3 + 1.05 * 2.6))


def test_rewrite_refuses_without_markers(tmp_path) -> None:
    readme = tmp_path / "README.md"
    readme.write_text("no markers here\n", encoding="utf-8")
    with pytest.raises(SystemExit, match="markers"):
        ic.rewrite_readme("| table |", readme)
    assert readme.read_text(encoding="utf-8") == "no markers here\n"
    readme.write_text(f"a\n{ic.START}\nold\n{ic.END}\nb\n", encoding="utf-8")
    ic.rewrite_readme("| table |", readme)
    text = readme.read_text(encoding="utf-8")
    assert "old" not in text and "| table |" in text and text.startswith("a\n") and text.endswith("b\n")


def test_committed_2d_result_reproduces_its_ground_reaction() -> None:
    """On the committed 2D reference: the re-derived ground reaction matches the csv's, and the toe limit binds
    (the checks see a real, non-trivial lift)."""
    folder = REPO / "export" / "subject8_2d"
    if not (folder / "trajectories.csv").exists():
        pytest.skip("export/subject8_2d is absent")
    rows = {r.check: r for r in ic.check_case(folder)}
    toe = next(r for c, r in rows.items() if c.startswith("toe torque"))
    worst, limit = float(toe.worst.split()[0]), float(toe.limit.split()[1])
    assert limit == pytest.approx(2 * (6.3 + 1.05 * 2.6))
    assert 0.95 * limit <= worst <= limit + 1e-3
    ground = rows["re-derived ground reaction against the csv"].worst
    assert float(ground.split()[1]) < 5e-3


@settings(max_examples=200, deadline=None)
@given(roll=st.floats(-0.05, 0.05), pitch=st.floats(-0.05, 0.05), yaw=st.floats(-0.3, 0.3),
       dx=st.floats(-0.1, 0.25), dy=st.floats(-0.05, 0.05), fz=st.floats(10.0, 1500.0))
def test_the_toe_row_and_the_check_measure_one_moment(roll, pitch, yaw, dx, dy, fz) -> None:
    """liftpin's toe row (``contact.toe_moment_terms``, from the wrench about the sole point) and the independent
    check (``ahead_of_mtp_m`` on the COP and the MTP frame) give the same toe moment for a foot turned and tilted,
    and both equal the moment of the vertical load about the MTP axis by the cross product."""
    import casadi as ca
    import pinocchio as pin

    from liftpin.problem.constraints.contact import toe_moment_terms
    from liftpin.problem.flavour import Contact

    rot = pin.rpy.rpyToMatrix(roll, pitch, yaw)
    p, mtp_dx = np.array([0.1, -0.09, 0.001]), 0.125
    cop = p + np.array([dx, dy, 0.0])  # on the sole point's plane
    force = np.array([0.0, 0.0, fz])
    moment = np.cross(cop - p, force)  # about the sole point, world axes
    contact = Contact("r", ca.DM(np.r_[force, moment]), ca.DM(p), -0.066, 0.2, 0.05, False, mtp_dx, 9.03,
                      axes=ca.DM(rot))
    ahead, ball = toe_moment_terms(contact, fz, moment[0], moment[1])
    row = float(ahead - ball)
    mtp = p + mtp_dx * rot[:, 0]
    check = fz * ic.ahead_of_mtp_m(cop[:2], mtp[:2], rot[:, 1])
    about_axis = float(np.cross(cop - mtp, force) @ -rot[:, 1])  # toes flex about -y: a COP ahead is positive
    assert row == pytest.approx(check, rel=1e-9, abs=1e-9)
    assert row == pytest.approx(about_axis, rel=1e-9, abs=1e-9)


def test_the_offset_ahead_of_a_turned_mtp_axis() -> None:
    """A foot turned 0.3 rad about the vertical, COP 1 cm ahead of the ball in world x: the offset square to
    the MTP axis is 1 cm × cos 0.3; behind the ball it is negative."""
    axis = np.array([-np.sin(0.3), np.cos(0.3), 0.0])
    assert ic.ahead_of_mtp_m(np.array([0.135, 0.0]), np.array([0.125, 0.0]), axis) == pytest.approx(
        0.01 * np.cos(0.3), rel=1e-12)
    assert ic.ahead_of_mtp_m(np.array([0.115, 0.0]), np.array([0.125, 0.0]), axis) < 0
