"""The functions of ``benchmarks/independent_checks.py`` on known geometry, so that the script cannot pass by
computing nothing: hand-computed box–segment distances, the toe torque of a known centre of pressure, the cited
MTP limit, the README markers, and one committed result folder when present."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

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
