"""Population sweeps on a real Dask cluster of worker processes (issue 16): a worker killed with SIGKILL in the
middle of a solve, and a sweep interrupted (SIGTERM, handled as Ctrl-C) and resumed. Both sweep the same four
people on a fast 5-link fixed-weight lift from one start (5 to 8 s per solve here; liftpin's three starts took 13
to 20 s), so the resumed sweep is compared number for number with the one that lost a worker: with start =
"default" each sample's answer depends on that sample alone."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import liftpin
from liftpin.sweep import load_population, run_sweep

PEOPLE = {  # name: (stature [m], mass [kg], sex, strength z); each converges on the task below
    "f000": (1.562, 59.4, "female", 0.461),
    "m000": (1.858, 101.0, "male", 0.916),
    "m001": (1.726, 79.0, "male", -0.215),
    "m002": (1.82, 83.73, "male", 1.05),
}
TASK = """[study]
name = "sweep_test"
model = "sagittal5"
[objective]
kind = "min_effort"
effort = "strength"
[motion]
box_weight_N = 98.1
[box]
depth_m = 0.305
width_m = 0.305
height_m = 0.305
grip_above_bottom_m = 0.1525
[start]
box_x_m = 0.50
box_bottom_z_m = 0.20
[end]
box_x_m = 0.68
box_bottom_z_m = 0.80
[table]
edge_x_m = 0.665
height_m = 0.80
[collision]
body = "points"
[constraints]
disabled = ["toe_strength"]
[solver]
n_control_points = 8
n_nodes = 17
initial_lift_times_s = [1.5]
"""


def _files(folder: Path) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "task.toml").write_text(TASK)
    for name, (h, m, sex, z) in PEOPLE.items():
        (folder / f"{name}.toml").write_text(f'name = "{name}"\nstature_m = {h}\nmass_kg = {m}\nsex = "{sex}"\n'
                                             f"strength_z = {z}\n")
    subjects = ", ".join(f'"{name}.toml"' for name in PEOPLE)
    path = folder / "population.toml"
    path.write_text(f'[sweep]\nname = "sweep_test"\ntask = "task.toml"\n[population]\nsubjects = [{subjects}]\n')
    return path


def _env() -> dict:
    src = str(Path(liftpin.__file__).resolve().parents[1])
    return dict(os.environ, PYTHONPATH=src + os.pathsep + os.environ.get("PYTHONPATH", ""))


@pytest.fixture(scope="module")
def killed_worker_sweep(tmp_path_factory):
    """A sweep on an existing 2-worker cluster (``--scheduler``) in which one worker process is killed with
    SIGKILL while it solves a sample. Returns (results, the killed sample's key, the killed pid)."""
    from distributed import Client, LocalCluster

    folder = tmp_path_factory.mktemp("killed")
    spec = load_population(_files(folder))
    saved = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = _env()["PYTHONPATH"]  # the spawned workers import this liftpin
    try:
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=50)
    finally:
        if saved is None:
            os.environ.pop("PYTHONPATH")
        else:
            os.environ["PYTHONPATH"] = saved
    client = Client(cluster)
    outcome: dict = {}

    def sweep() -> None:
        try:
            outcome["summary"] = run_sweep(spec, folder / "out", scheduler=cluster.scheduler_address, progress=False)
        except BaseException as err:  # noqa: BLE001 (reported by the test)
            outcome["error"] = err

    thread = threading.Thread(target=sweep)
    thread.start()
    killed = None
    deadline = time.monotonic() + 60
    while killed is None and time.monotonic() < deadline:
        for address, keys in client.processing().items():
            keys = [k for k in keys if str(k).startswith("liftpin-sweep-")]
            if keys:
                time.sleep(0.5)  # inside the solve (the build takes about 0.5 s)
                pid = client.run(os.getpid, workers=[address])[address]
                os.kill(pid, signal.SIGKILL)
                killed = (str(keys[0]), pid)
                break
        time.sleep(0.05)
    thread.join(timeout=240)
    client.close()
    cluster.close()
    assert killed is not None, "no sample was seen running on a worker"
    assert "error" not in outcome, outcome.get("error")
    return pd.read_parquet(folder / "out" / "results.parquet"), outcome["summary"], killed


def test_a_killed_worker_does_not_lose_a_sample(killed_worker_sweep) -> None:
    df, summary, (key, pid) = killed_worker_sweep
    assert sorted(df["sample_id"]) == sorted(f"t00/{name}" for name in PEOPLE)  # every sample, once
    assert df["converged"].all() and (df["attempts"] == 1).all()
    assert pid not in set(df["pid"])  # the killed process finished nothing: its samples ran elsewhere
    killed_sample = key.removeprefix("liftpin-sweep-t00-").rsplit("-", 2)[0]
    assert killed_sample in set(df["person_id"])
    assert summary["converged"] == 4 and summary["samples"] == 4
    assert summary["engine"].startswith("dask.distributed") and "scheduler tcp://" in summary["engine"]


@pytest.mark.slow  # 34 s; the default suite keeps the killed-worker test on the same sweep
def test_an_interrupted_sweep_resumes_without_recomputing(tmp_path, killed_worker_sweep) -> None:
    population = _files(tmp_path)
    out = tmp_path / "out"
    results = out / "results.parquet"
    cmd = [sys.executable, "-m", "liftpin.cli", "sweep", str(population), "--out", str(out), "--workers", "2",
           "--quiet"]
    proc = subprocess.Popen(cmd, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 600  # a loaded machine: the cluster start and a first compile take minutes
    while time.monotonic() < deadline and proc.poll() is None:
        if results.exists() and len(pd.read_parquet(results)) >= 1:
            break
        time.sleep(0.1)
    assert proc.poll() is None and results.exists(), "no sample finished before the sweep ended or timed out"
    # SIGTERM, as a batch scheduler or `kill` stops a job (liftpin handles it as Ctrl-C, exit 143). With SIGINT
    # the sweep ran to its end (exit 0) in two fresh-clone `make test` runs started in the background, though
    # not when the test ran alone; liftpin leaves a SIGINT that its parent ignores ignored (not yet explained)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    first = pd.read_parquet(results)
    assert proc.returncode == 143, err
    assert 1 <= len(first) < len(PEOPLE), "the sweep was not interrupted in the middle"
    assert not list(out.glob(".*.tmp")) and not (out / "summary.json").exists()

    done = subprocess.run(cmd, env=_env(), capture_output=True, text=True, timeout=240)
    assert done.returncode == 0, done.stderr
    resumed = pd.read_parquet(results)
    assert sorted(resumed["sample_id"]) == sorted(f"t00/{name}" for name in PEOPLE)
    kept = resumed.set_index("sample_id").loc[first["sample_id"]]
    for column in ("finished_utc", "wall_s", "pid", "weight_N", "lift_time_s"):  # the done rows were not redone
        assert list(kept[column]) == list(first.set_index("sample_id")[column]), column
    summary = json.loads((out / "summary.json").read_text())
    assert summary["solves_this_run"] == len(PEOPLE) - len(first)
    assert summary["converged"] == len(PEOPLE)

    full = killed_worker_sweep[0].set_index("sample_id").sort_index()
    again = resumed.set_index("sample_id").sort_index()
    for column in ("lift_time_s", "objective", "l5s1_peak_compression_N"):  # the same answers as a full sweep
        np.testing.assert_allclose(again[column], full[column], rtol=1e-7, err_msg=column)
    assert list(again["iterations"]) == list(full["iterations"])


def test_nearest_start_records_the_neighbour(tmp_path) -> None:
    population = _files(tmp_path)
    text = population.read_text().replace('task = "task.toml"', 'task = "task.toml"\nstart = "nearest"')
    population.write_text(text.replace('"f000.toml", "m000.toml", ', ""))  # m001 and m002
    spec = load_population(population)
    summary = run_sweep(spec, tmp_path / "out", workers=1, progress=False)
    df = pd.read_parquet(tmp_path / "out" / "results.parquet").set_index("person_id")
    assert summary["converged"] == 2 and summary["start"] == "nearest"
    assert (df.loc["m001", "start"], df.loc["m001", "start_from"]) == ("default", "")  # nothing solved yet
    assert (df.loc["m002", "start"], df.loc["m002", "start_from"]) == ("nearest", "t00/m001")
    assert df.loc["m002", "converged"] and len(df.loc["m002", "x"]) == len(df.loc["m001", "x"])


@pytest.mark.slow
def test_the_demo_sweep_writes_its_outputs(tmp_path) -> None:
    """The issue's "done when": the demo on 2 workers writes results.parquet, percent_capable.png and summary.json
    with the engine named (4 to 7 minutes on a 2-core machine)."""
    demo = Path(__file__).resolve().parents[1] / "pipelines" / "population_demo.toml"
    out = tmp_path / "demo"
    done = subprocess.run([sys.executable, "-m", "liftpin.cli", "sweep", str(demo), "--out", str(out), "--workers",
                           "2", "--quiet"], env=_env(), capture_output=True, text=True, timeout=1800)
    assert done.returncode == 0, done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["engine"].startswith("dask.distributed ") and "LocalCluster 2 workers" in summary["engine"]
    assert summary["samples"] == 8 and summary["converged"] >= 6 and summary["throughput_per_min"] > 0
    assert (out / "percent_capable.png").stat().st_size > 10_000
    df = pd.read_parquet(out / "results.parquet")
    assert sorted(df["sample_id"]) == sorted(s.sample_id for s in load_population(demo).samples)
    capable = summary["percent_capable"]["t00"]["all"]
    assert capable["100"] >= capable["150"] >= capable["200"] >= capable["250"]
