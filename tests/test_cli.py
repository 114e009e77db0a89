"""The command line: every subcommand has --help; `models` writes the three URDFs and the segment table."""

from __future__ import annotations

import json

import pinocchio as pin
import pytest

from liftpin.cli import get_argument_parser, main


def _subcommands() -> list[str]:
    parser = get_argument_parser()
    action = next(a for a in parser._actions if a.dest == "command")
    return list(action.choices)


@pytest.mark.parametrize("command", _subcommands())
def test_every_subcommand_has_help(command: str, capsys) -> None:
    with pytest.raises(SystemExit) as info:
        main([command, "--help"])
    assert info.value.code == 0
    assert "usage: liftpin" in capsys.readouterr().out


def test_models_writes_three_urdfs_with_the_subject_mass(tmp_path, capsys) -> None:
    assert main(["models", "--out", str(tmp_path)]) == 0
    for name, nq in (("sagittal5", 5), ("sagittal10", 10), ("full40", 40)):
        model = pin.buildModelFromUrdf(str(tmp_path / f"{name}.urdf"))
        assert model.nq == model.nv == nq
        assert sum(y.mass for y in model.inertias) == pytest.approx(83.73, rel=1e-9)
    table = json.loads((tmp_path / "subject.json").read_text())
    assert table["total_mass_kg"] == pytest.approx(83.73)
    assert table["subject"]["stature_m"] == 1.82


def test_models_table_and_dofs_print(capsys) -> None:
    assert main(["models", "--table"]) == 0
    out = capsys.readouterr().out
    assert "thigh" in out and "total mass 83.730 kg" in out
    assert main(["models", "--dofs", "sagittal10"]) == 0
    out = capsys.readouterr().out
    assert "10 DOFs" in out and "knee_flexion" in out


def test_bad_subject_file_is_a_one_line_error(tmp_path, capsys) -> None:
    path = tmp_path / "s.toml"
    path.write_text('name = "p"\nstature_m = 3.0\nmass_kg = 70\nsex = "male"\n')
    assert main(["models", "--subject", str(path), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "subject.stature_m = 3.0" in err and "[1.0, 2.3] m" in err


def test_predict_writes_results_and_figures(tmp_path, capsys) -> None:
    """`liftpin predict` on the 1998 pipeline (compiled derivatives off to keep the test fast)."""
    from pathlib import Path

    src = Path(__file__).resolve().parents[1] / "pipelines" / "ayoub1998_sagittal5_16kg.toml"
    pipeline = tmp_path / "ayoub1998_sagittal5_16kg.toml"
    pipeline.write_text(src.read_text())
    out = tmp_path / "out"
    assert main(["predict", str(pipeline), "--out", str(out), "--quiet"]) == 0
    result = json.loads((out / "result.json").read_text())
    assert result["solver"]["success"] is True
    assert result["model"] == "sagittal5" and result["trusted"] is True
    from liftpin.provenance import code_digest

    assert result["provenance"]["code_sha256"] == code_digest()
    assert max(result["peak_torque_strength_ratio"].values()) <= 1 + 1e-6
    for name in ("trajectories.csv", "task.json", "snapshots.png", "joint_angles.png", "torques.png",
                 "grf_cop.png"):
        assert (out / name).is_file(), name
    import pandas as pd

    from liftpin.subject import reference_subject

    table = pd.read_csv(out / "trajectories.csv")
    # at rest at both ends: the floor carries body and box weight, the box pulls with its weight only
    for k in (0, -1):
        assert table["grf_z_N"].iloc[k] == pytest.approx(reference_subject().weight_N + result["weight_N"], rel=1e-9)
        assert table["grf_x_N"].iloc[k] == pytest.approx(0.0, abs=1e-6)
    # `liftpin export` reads the folder back: the rebuilt solution is re-checked and exported
    assert main(["export", str(out), "--to", str(tmp_path / "again")]) == 0
    assert (tmp_path / "again" / "ayoub1998_sagittal5_16kg_grf.mot").is_file()


def test_predict_no_plots_writes_no_png(tmp_path) -> None:
    from pathlib import Path

    src = Path(__file__).resolve().parents[1] / "pipelines" / "ayoub1998_sagittal5_16kg.toml"
    pipeline = tmp_path / "a.toml"
    pipeline.write_text(src.read_text() + "refine = false\n")
    out = tmp_path / "out"
    assert main(["predict", str(pipeline), "--out", str(out), "--quiet", "--no-plots", "--no-export"]) == 0
    assert (out / "result.json").is_file() and not list(out.rglob("*.png")) and not (out / "opensim").exists()


def test_export_refuses_a_damaged_folder(tmp_path, capsys) -> None:
    """A result whose model differs from its task, or whose decision vector is short, is refused by name."""
    from pathlib import Path

    src = Path(__file__).resolve().parents[1] / "pipelines" / "ayoub1998_sagittal5_16kg.toml"
    pipeline = tmp_path / "a.toml"
    pipeline.write_text(src.read_text() + "refine = false\n")
    out = tmp_path / "out"
    assert main(["predict", str(pipeline), "--out", str(out), "--quiet", "--no-plots", "--no-export"]) == 0
    good = json.loads((out / "result.json").read_text())
    for change, message in ((lambda r: r.update(model="sagittal10"), "computed on 'sagittal10'"),
                            (lambda r: r.update(decision_vector=r["decision_vector"][:-3]), "decision_vector has"),
                            (lambda r: r["solver"].update(success=False), "did not converge"),
                            (lambda r: r.pop("solver"), "solver.success")):
        bad = json.loads(json.dumps(good))
        change(bad)
        (out / "result.json").write_text(json.dumps(bad))
        assert main(["export", str(out), "--to", str(tmp_path / "x")]) == 2
        assert message in capsys.readouterr().err
    for text, message in ((b"\xff\xfe garbage", "not UTF-8"), (b"", "not valid JSON"),
                          (json.dumps(good).encode()[:200], "not valid JSON"), (b"[]", "expected a JSON object"),
                          (b"{}", "solver.success")):
        (out / "result.json").write_bytes(text)
        assert main(["export", str(out), "--to", str(tmp_path / "x")]) == 2
        assert message in capsys.readouterr().err, message
    assert not (tmp_path / "x").exists()  # nothing written by any refused export



def test_strength_plot_is_written_whole_into_a_new_folder(tmp_path, capsys) -> None:
    png = tmp_path / "figures" / "strength.png"
    assert main(["strength", "--plot", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["figures", "strength.png"]  # no temporary left
    assert f"wrote {png}" in capsys.readouterr().out


def test_models_replaces_its_files_in_an_existing_folder_and_keeps_others(tmp_path, capsys) -> None:
    (tmp_path / "sagittal5.urdf").write_text("old")
    (tmp_path / "notes.txt").write_text("mine")
    assert main(["models", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "sagittal5.urdf").read_text().startswith("<")
    assert (tmp_path / "notes.txt").read_text() == "mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["full40.urdf", "notes.txt", "sagittal10.urdf",
                                                          "sagittal5.urdf", "subject.json"]


def test_a_failed_solve_exits_3_and_writes_only_when_allowed(tmp_path, capsys) -> None:
    """max_iter = 1 makes the Eq. 9 normalisation runs fail: exit code 3 and nothing written; with
    --allow-unconverged the result is written, marked untrusted, and nothing is exported to OpenSim."""
    from pathlib import Path

    src = Path(__file__).resolve().parents[1] / "pipelines" / "subject8_2d.toml"
    pipeline = tmp_path / "fail.toml"
    pipeline.write_text(src.read_text().replace("[solver]\n", "[solver]\nmax_iter = 1\n"))
    out = tmp_path / "out"
    assert main(["predict", str(pipeline), "--out", str(out), "--quiet"]) == 3
    assert not out.exists()
    assert "did not converge" in capsys.readouterr().err
    assert main(["predict", str(pipeline), "--out", str(out), "--quiet", "--allow-unconverged", "--no-report"]) == 3
    result = json.loads((out / "result.json").read_text())
    assert result["trusted"] is False and result["solver"]["success"] is False
    assert not (out / "opensim").exists()
    assert main(["export", str(out), "--to", str(tmp_path / "x")]) == 2  # an untrusted result is not exported


def test_sigterm_during_predict_cleans_up_like_ctrl_c(tmp_path) -> None:
    """SIGTERM while `liftpin predict` writes its folder (the `.partial-*` folder beside the target exists):
    exit code 143, one line on stderr, no traceback, and neither a partial nor a target folder left."""
    import os
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    src = Path(__file__).resolve().parents[1] / "pipelines" / "ayoub1998_sagittal5_16kg.toml"
    pipeline = tmp_path / "a.toml"
    pipeline.write_text(src.read_text() + "refine = false\n")
    out = tmp_path / "out"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(Path(__file__).resolve().parents[1] / "src"),
                                                         os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.Popen([sys.executable, "-m", "liftpin.cli", "predict", str(pipeline), "--out", str(out),
                             "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.monotonic() + 300
    while not list(tmp_path.glob(".out.partial-*")):
        assert proc.poll() is None, f"finished before writing: {proc.communicate()}"
        assert time.monotonic() < deadline, "no partial folder within 300 s"
        time.sleep(0.01)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143, err
    assert "Traceback" not in err and err.strip().splitlines() == ["liftpin: terminated (SIGTERM)"], err
    assert not list(tmp_path.glob(".out.partial-*")) and not out.exists()
