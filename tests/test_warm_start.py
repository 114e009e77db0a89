"""``predict(start=...)``: a warm start from a solved lift of the same layout (what a population sweep does)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from liftpin.exceptions import InvalidFieldError
from liftpin.solve import predict
from liftpin.subject import reference_subject
from liftpin.task import load_task

PIPELINE = Path(__file__).resolve().parents[1] / "pipelines" / "ayoub1998_sagittal5_16kg.toml"


@pytest.fixture(scope="module")
def first():
    """The 1998 pipeline's task and its prediction from liftpin's own initial guess."""
    task = load_task(PIPELINE)
    return task, predict(task, progress=False)


def test_a_neighbour_warm_starts_another_person_to_a_converged_lift(first) -> None:
    task, first = first
    other = dataclasses.replace(reference_subject(), mass_kg=90.0)
    warm = predict(task, other, progress=False, start=first)
    again = predict(task, other, progress=False, start=first.x)  # the vector alone does the same
    assert first.success and warm.success
    assert warm.lift_time_s == again.lift_time_s
    # started from its own optimum, a person's lift takes fewer iterations than from liftpin's posture guess
    assert predict(task, progress=False, start=first).iterations < first.iterations


def test_a_start_of_another_layout_is_refused_by_name(first) -> None:
    task, first = first
    with pytest.raises(InvalidFieldError, match="start .*52 values"):
        predict(task, progress=False, start=first.x[:-1])
    with pytest.raises(InvalidFieldError, match="start .*finite"):
        predict(task, progress=False, start=np.full(first.x.shape, np.nan))
