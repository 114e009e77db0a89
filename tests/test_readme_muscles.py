"""``benchmarks/readme_results.py`` ``muscles_section``: the README's muscle table is written from the
``summary.json`` files it finds, with each column's prediction, and says when a column's prediction is no longer
the folder's."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def _module():
    sys.path.insert(0, str(REPO / "benchmarks"))
    spec = importlib.util.spec_from_file_location("readme_results", REPO / "benchmarks" / "readme_results.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _summary(weight: float) -> dict:
    group = {"muscles": 3, "sum_min_N": 100.4, "sum_max_N": 2000.6, "largest_muscle": "m_r",
             "largest_muscle_peak_N": 1500.2}
    return {"box_weight_N": weight, "lift_time_s": 1.5, "time_step_s": 0.005, "frames": 301,
            "residual_force_rms_N": 3.21, "residual_moment_rms_Nm": 9.5,
            "residual_force_rms_percent_of_body_plus_box_weight": 0.31,
            "muscle_groups_right": {"glutei": group, "hamstrings": group},
            "l5s1": {"joint": "back", "compression_peak_N": 690.0, "shear_ap_peak_abs_N": 600.0},
            "reserve_peak_Nm": {"hip_flexion_r": 12.4, "hip_flexion_l": 12.5},
            "reserve_peak_ratio": {"hip_flexion_r": 0.06, "hip_flexion_l": 0.07},
            "timings_s": {"so_s": 184.2, "joint_reaction_s": 27.0}}


def test_muscle_table_from_summaries(tmp_path, monkeypatch) -> None:
    mod = _module()
    monkeypatch.setattr(mod, "REPO", tmp_path)
    assert "no `liftpin muscles` result" in mod.muscles_section()
    for study, weight in (("subject8_2d", 229.7), ("subject8_3d", 171.5)):
        (tmp_path / "export" / study).mkdir(parents=True)
        (tmp_path / "export" / study / "result.json").write_text(json.dumps({"weight_N": weight}))
    so = tmp_path / "export" / "subject8_2d" / "muscles_rajagopal2016_so"
    so.mkdir()
    (so / "summary.json").write_text(json.dumps(_summary(229.7)))
    old = tmp_path / "export" / "subject8_3d" / "muscles_pose2sim_so"
    old.mkdir()
    (old / "summary.json").write_text(json.dumps(_summary(196.3)))
    text = mod.muscles_section()
    head = next(line for line in text.splitlines() if line.startswith("|  | paper"))
    assert "3D → pose2sim SO (W = 196.3 N, T = 1.500 s, an older prediction (now 171.5 N))" in head
    assert "2D → rajagopal2016 SO (W = 229.7 N, T = 1.500 s)" in head
    glutei = next(line for line in text.splitlines() if line.startswith("| glutei"))
    assert glutei == "| glutei | 3100-3400 | 100-2001 (3; m_r 1500) | 100-2001 (3; m_r 1500) |"
    erector = next(line for line in text.splitlines() if line.startswith("| erector spinae"))
    assert erector == "| erector spinae | shown |  |  |"
    assert "| hip flexion reserve peak (/ ID peak), r / l | – | 12.4 / 12.5 N·m (0.06 / 0.07) |" in text
    assert "5 ms, 301, 184 s + 27 s" in text


def test_results_header_names_the_machine_of_each_result(tmp_path, monkeypatch) -> None:
    """The results block's header takes the machine from each ``result.json``'s provenance: one machine once; two
    machines each with its studies; a result without a recorded CPU as an unrecorded machine."""
    mod = _module()
    monkeypatch.setattr(mod, "REPO", tmp_path)
    epyc = {"cpu": "AMD EPYC", "cores": 2, "machine": "x86_64", "python": "3.11.7"}
    for study in ("subject8_2d", "subject8_3d"):
        (tmp_path / "export" / study).mkdir(parents=True)
        (tmp_path / "export" / study / "result.json").write_text(json.dumps({"provenance": epyc}))
    assert mod.measured_on() == "AMD EPYC, 2 cores (x86_64, Python 3.11.7) (each `result.json`'s provenance)"
    (tmp_path / "export" / "subject8_3d" / "result.json").write_text(json.dumps({"provenance": {}}))
    assert mod.measured_on() == ("AMD EPYC, 2 cores (x86_64, Python 3.11.7) (`subject8_2d`); an unrecorded machine "
                                 "(`subject8_3d`) (each `result.json`'s provenance)")
