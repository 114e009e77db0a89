"""Read back a prediction folder written by ``liftpin predict`` (for ``liftpin export`` and ``liftpin muscles``).

The folder's ``result.json`` and ``task.json`` are checked before use: readable UTF-8 JSON, the keys the writer
puts there with the right types, a converged prediction, the task's model equal to the result's, and a decision
vector of the length the task's problem has. The solution is then rebuilt from the vector and re-checked against
every node constraint; anything else is refused with the reason.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from liftpin.exceptions import LiftpinError
from liftpin.solution import Solution
from liftpin.subject import Subject, load_subject
from liftpin.task import LiftTask, task_from_dict

MAX_FILE_BYTES = 50_000_000


def _read_json(path: Path) -> object:
    if not path.is_file():
        raise LiftpinError(f"{path.parent} has no {path.name} (not a folder written by `liftpin predict`)")
    if path.stat().st_size > MAX_FILE_BYTES:
        raise LiftpinError(f"{path} is larger than {MAX_FILE_BYTES // 1_000_000} MB: not a liftpin result")
    try:
        return json.loads(path.read_bytes().decode("utf-8"))
    except UnicodeDecodeError as err:
        raise LiftpinError(f"{path} is not UTF-8 text (byte {err.start})") from None
    except (json.JSONDecodeError, RecursionError) as err:
        raise LiftpinError(f"{path} is not valid JSON: {str(err)[:120]}") from None


def read_prediction(folder: Path) -> tuple[LiftTask, Subject, Solution]:
    """Task, subject and the rebuilt, re-checked solution of a prediction folder (see the module docstring)."""
    folder = Path(folder)
    result = _read_json(folder / "result.json")
    task_data = _read_json(folder / "task.json")
    where = folder / "result.json"
    if not isinstance(result, dict):
        raise LiftpinError(f"{where}: expected a JSON object, got {type(result).__name__}")
    solver = result.get("solver")
    if not isinstance(solver, dict) or not isinstance(solver.get("success"), bool):
        raise LiftpinError(f"{where}: solver.success (true/false) is missing")
    if not solver["success"]:
        raise LiftpinError(f"{folder}: the prediction did not converge; refusing to use it")
    vector = result.get("decision_vector")
    if not isinstance(vector, list) or not vector or not all(
            isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in vector):
        raise LiftpinError(f"{where}: decision_vector must be a non-empty list of finite numbers")
    if not isinstance(task_data, dict):
        raise LiftpinError(f"{folder / 'task.json'}: expected a JSON object, got {type(task_data).__name__}")
    task_data = dict(task_data)
    source = task_data.pop("source", None)
    task = task_from_dict(task_data, str(folder / "task.json") if source is None else source, record=True)
    if result.get("model") != task.study.model:
        raise LiftpinError(f"{folder}: task.json names model {task.study.model!r} but result.json was computed on "
                           f"{result.get('model')!r}")
    subject = load_subject(task.study.subject)
    from liftpin.solve import solution_from_vector

    sol = solution_from_vector(task, subject, np.array(vector, dtype=float))
    if not sol.success:
        raise LiftpinError(f"{folder}: the decision vector does not satisfy the task's constraints "
                           f"({sol.reason()}); refusing to use it")
    return task, subject, sol
