"""OpenSim export: the writer refuses bad tables; real OpenSim reads every file, and its inverse dynamics on the
exported model reproduces the predicted torques."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from liftpin import opensim_tools
from liftpin.exceptions import LiftpinError
from liftpin.export.mot import write_mot
from liftpin.export.opensim_export import export
from liftpin.solve import predict
from liftpin.subject import reference_subject
from liftpin.task import load_task

REPO = Path(__file__).resolve().parents[1]
needs_opensim = pytest.mark.skipif(not opensim_tools.available(), reason="opensim is not installed")


def test_mot_writer_refuses_bad_tables(tmp_path: Path) -> None:
    t = np.linspace(0, 1, 10)
    good = np.zeros((10, 2))
    write_mot(tmp_path / "ok.mot", ["a", "b"], t, good, True)
    text = (tmp_path / "ok.mot").read_text().splitlines()
    assert text[1:6] == ["version=1", "nRows=10", "nColumns=3", "inDegrees=yes", "endheader"]
    bad = good.copy()
    bad[3, 1] = np.nan
    with pytest.raises(LiftpinError, match="NaN"):
        write_mot(tmp_path / "x.mot", ["a", "b"], t, bad, True)
    with pytest.raises(LiftpinError, match="increase strictly"):
        write_mot(tmp_path / "x.mot", ["a", "b"], t[::-1], good, True)
    with pytest.raises(LiftpinError, match="shape"):
        write_mot(tmp_path / "x.mot", ["a"], t, good, True)
    with pytest.raises(LiftpinError, match="without spaces"):
        write_mot(tmp_path / "x.mot", ["a b", "c"], t, good, True)


@pytest.fixture(scope="module", params=["ayoub1998_sagittal5_16kg", "subject8_2d"])
def exported(request, tmp_path_factory):
    task = load_task(REPO / "pipelines" / f"{request.param}.toml")
    # the export is what is tested: node-only constraints (no between-node refinement) keep the solve short
    task = dataclasses.replace(task, solver=dataclasses.replace(task.solver, progress=False,
                                                                refine=False))
    sol = predict(task)
    assert sol.success
    out = tmp_path_factory.mktemp(request.param) / "opensim"
    return task, sol, out, export(sol, task, reference_subject(), out)


def _read_sto(path: Path) -> tuple[list[str], np.ndarray]:
    lines = path.read_text().splitlines()
    k = lines.index("endheader")
    return lines[k + 1].split("\t"), np.array([[float(v) for v in ln.split("\t")] for ln in lines[k + 2:]])


def test_export_files_are_complete_and_consistent(exported) -> None:
    task, sol, out, paths = exported
    labels, coords = _read_sto(paths["coordinates"])
    assert labels[0] == "time" and np.all(np.diff(coords[:, 0]) > 0)
    assert 1 / np.diff(coords[:, 0]).max() >= 100 - 1e-6  # at least 100 Hz
    assert coords[0, 0] < 0 and coords[-1, 0] > sol.lift_time_s  # static padding around [0, T]
    glabels, grf = _read_sto(paths["grf"])
    assert glabels[1:4] == ["ground_force_vx", "ground_force_vy", "ground_force_vz"]
    assert np.allclose(grf[:, 0], coords[:, 0])
    fy = grf[:, glabels.index("ground_force_vy")]
    assert np.all(fy > 0)  # the floor pushes up on the feet (OpenSim Y up)
    by = grf[:, glabels.index("box_force_vy")]
    weight = sol.weight_N
    assert by[0] == pytest.approx(-weight, rel=1e-9)  # at rest the box pulls the hands down by its weight


@needs_opensim
def test_opensim_reads_every_file(exported) -> None:
    task, sol, out, paths = exported
    info = opensim_tools.run("check", folder=str(out), model=paths["model"].name,
                             coordinates=paths["coordinates"].name, grf=paths["grf"].name,
                             loads=paths["external_loads"].name)
    assert info["mass"] == pytest.approx(83.73, rel=1e-9)
    assert info["coordinates"] == {"sagittal5": 5, "sagittal10": 10}[sol.model]
    rows = len(_read_sto(paths["coordinates"])[1])
    assert info["coordinate_rows"] == [rows, rows] and info["in_degrees"] is True
    assert info["external_forces"] == ["ground_reaction", "box_on_hands"]


@needs_opensim
def test_opensim_inverse_dynamics_reproduces_predicted_torques(exported) -> None:
    """OpenSim ID (its own quintic-spline derivatives of the exported angles) against liftpin's torques:
    joints within 1 N·m and 0.5 % of the peak, global residuals within 2 N / 1 N·m."""
    task, sol, out, paths = exported
    result = opensim_tools.run("inverse_dynamics", setup=str(paths["id_setup"]))
    assert result["ok"]
    labels, predicted = _read_sto(paths["torques"])
    time, osim = np.array(result["time"]), np.array(result["data"])
    assert time[0] == pytest.approx(0.0) and time[-1] == pytest.approx(sol.lift_time_s)
    for j, label in enumerate(labels[1:], start=1):
        ours = np.interp(time, predicted[:, 0], predicted[:, j])
        theirs = osim[:, result["labels"].index(label)]
        err = np.abs(ours - theirs).max()
        if label.startswith("pelvis"):
            assert err < (2.0 if label.endswith("force") else 1.0), label
        else:
            assert err < max(1.0, 0.005 * np.abs(ours).max()), (label, err)


@needs_opensim
def test_feet_rooted_model_gives_the_same_joint_torques(exported) -> None:
    """The sagittal10 model re-rooted at the foot (no pelvis coordinates, reversed leg joints): OpenSim inverse
    dynamics on the same coordinates and loads gives the same joint torques as liftpin (the ground reaction now
    acts on the welded root and changes nothing), within 1 N·m and 0.5 % of the peak."""
    task, sol, out, paths = exported
    if "feet_rooted_model" not in paths:
        pytest.skip("the model's feet are welded already (sagittal5)")
    text = paths["feet_rooted_model"].read_text()
    assert "pelvis_tx" not in text and "<WeldJoint" in text
    result = opensim_tools.run("inverse_dynamics", setup=str(paths["feet_rooted_id_setup"]))
    assert result["ok"]
    labels, predicted = _read_sto(paths["torques"])
    time, osim = np.array(result["time"]), np.array(result["data"])
    compared = 0
    for j, label in enumerate(labels[1:], start=1):
        if label.startswith("pelvis"):
            assert label not in result["labels"]
            continue
        ours = np.interp(time, predicted[:, 0], predicted[:, j])
        theirs = osim[:, result["labels"].index(label)]
        assert np.abs(ours - theirs).max() < max(1.0, 0.005 * np.abs(ours).max()), label
        compared += 1
    assert compared == 7
