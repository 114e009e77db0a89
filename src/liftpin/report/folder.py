"""A prediction folder read back: ``result.json``, ``task.json``, ``trajectories.csv`` and the figures.

The report reads nothing else of a prediction (no problem internals): the body stage (subject, model) is rebuilt
from the names in ``task.json``. Every error names the file and the field.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from liftpin.exceptions import LiftpinError
from liftpin.task import LiftTask, task_from_dict

REQUIRED_RESULT_FIELDS = ("model", "weight_N", "lift_time_s", "solver")


@dataclass(frozen=True)
class PredictionFolder:
    """The files of one ``liftpin predict`` output folder."""

    folder: Path
    result: dict
    task: LiftTask
    trajectories: pd.DataFrame

    @property
    def model_name(self) -> str:
        return str(self.result["model"])

    @property
    def weight_N(self) -> float:  # noqa: N802 (unit suffix)
        return float(self.result["weight_N"])

    @property
    def lift_time_s(self) -> float:
        return float(self.result["lift_time_s"])

    @property
    def success(self) -> bool:
        return bool((self.result.get("solver") or {}).get("success", False))

    def figures(self) -> list[Path]:
        """The PNG figures of the folder (the report's own snapshots excluded), in a stable order."""
        return sorted(p for p in self.folder.glob("*.png") if not p.name.startswith("report_"))


def read_prediction(folder: str | Path) -> PredictionFolder:
    """Read a prediction folder; a missing file or field is a :class:`LiftpinError` naming it."""
    folder = Path(folder)
    if not folder.is_dir():
        raise LiftpinError(f"{folder} is not a folder (expected the output folder of `liftpin predict`)")
    result = _read_json(folder / "result.json")
    for key in REQUIRED_RESULT_FIELDS:
        if key not in result:
            raise LiftpinError(f"{folder / 'result.json'} has no field {key!r}")
    task_path = folder / "task.json"
    task_data = _read_json(task_path)
    task_data.pop("source", None)
    try:
        task = task_from_dict(task_data, str(task_path), record=True)
    except LiftpinError as err:
        raise LiftpinError(f"{task_path}: {err}") from None
    csv = folder / "trajectories.csv"
    if not csv.is_file():
        raise LiftpinError(f"{csv} does not exist (not a `liftpin predict` folder?)")
    try:
        traj = pd.read_csv(csv)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
        raise LiftpinError(f"{csv} is not a readable CSV table: {err}") from None
    for column in ("time_s", "box_x_m", "box_z_m"):
        if column not in traj:
            raise LiftpinError(f"{csv} has no column {column!r}")
    if len(traj) < 2:
        raise LiftpinError(f"{csv} has {len(traj)} rows: at least 2 needed")
    return PredictionFolder(folder, result, task, traj)


def _read_json(path: Path) -> dict:
    if not path.is_file():
        raise LiftpinError(f"{path} does not exist (not a `liftpin predict` folder?)")
    try:
        data = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise LiftpinError(f"{path} is not valid JSON: {err}") from None
    if not isinstance(data, dict):
        raise LiftpinError(f"{path} does not hold a JSON object")
    return data
