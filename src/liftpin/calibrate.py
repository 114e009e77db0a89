"""Strength calibration: the z-score at which the predicted maximum weight equals a measured safe maximum.

The method is subject-specific strength percentile determination (Xiang, Zaman, Rakshit & Yang 2019, Multibody
Syst Dyn 46:63, ref. [23] of Zaman et al. 2021, which used it to set Subject #8's z = 1.05): the predicted
maximum weight W(z) rises with the strength z-score, so the z that reproduces a measured maximum is the root of
``W(z) − W_measured``. Each evaluation is a full prediction of the pipeline with the subject's ``strength_z``
replaced. The root is bracketed and found by the Illinois variant of regula falsi (a secant step that keeps the
bracket, with the stale end's value halved so that the bracket shrinks from both sides); it stops when the
predicted weight is within ``tolerance_N`` of the measurement or the bracket is narrower than ``z_tolerance``.

The result is a **calibration**, not a prediction: the calibrated subject file says so in its header, with the
measured weight and its source, and a prediction made with it has been fitted to that measurement. The
difference between the calibrated z and the subject's own (unfitted) z is itself a validity figure of the model.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from liftpin.exceptions import InvalidFieldError, LiftpinError, SolverFailedError
from liftpin.subject import Z_RANGE, Subject
from liftpin.task import LiftTask

METHOD = ("subject-specific strength percentile determination: Xiang, Zaman, Rakshit & Yang (2019), Multibody "
          "Syst Dyn 46:63")
DEFAULT_BRACKET = (-2.0, 2.0)  # z-scores of the 2.3rd and 97.7th percentiles
DEFAULT_TOLERANCE_N = 0.5  # [N] predicted weight within 0.5 N of the measurement
DEFAULT_Z_TOLERANCE = 1e-3  # bracket narrower than 0.001 in z
DEFAULT_MAX_EVALUATIONS = 12  # full predictions, the two bracket ends included


@dataclass(frozen=True)
class Evaluation:
    """One prediction of the calibration: z-score, predicted maximum weight [N], lift time [s]."""

    z: float
    weight_N: float  # noqa: N815
    lift_time_s: float | None = None


@dataclass(frozen=True)
class RootResult:
    """The root of ``W(z) = target`` by :func:`find_root`: z, the evaluations in order, whether it converged."""

    z: float
    weight_N: float  # noqa: N815
    evaluations: list[Evaluation]
    converged: bool
    reason: str


@dataclass(frozen=True)
class Calibration:
    """A calibrated strength z-score with everything needed to report it."""

    subject: str
    pipeline: str | None
    model: str
    z_unfitted: float
    z: float
    weight_N: float  # noqa: N815
    measured_weight_N: float  # noqa: N815
    measured_source: str
    bracket: tuple[float, float]
    converged: bool
    reason: str
    evaluations: list[Evaluation] = field(default_factory=list)
    method: str = METHOD

    @property
    def iterations(self) -> int:
        """Predictions made after the two bracket ends."""
        return max(len(self.evaluations) - 2, 0)

    def to_dict(self) -> dict:
        out = dataclasses.asdict(self)
        out["iterations"] = self.iterations
        out["evaluations"] = [dataclasses.asdict(e) for e in self.evaluations]
        out["bracket"] = list(self.bracket)
        out["kind"] = "calibration"
        return out


def find_root(weight_of: Callable[[float], Evaluation], target_N: float, bracket: tuple[float, float],  # noqa: N803
              tolerance_N: float = DEFAULT_TOLERANCE_N, z_tolerance: float = DEFAULT_Z_TOLERANCE,  # noqa: N803
              max_evaluations: int = DEFAULT_MAX_EVALUATIONS) -> RootResult:
    """The z in ``bracket`` where ``weight_of(z).weight_N`` equals ``target_N`` [N] (Illinois regula falsi).

    ``weight_of`` must rise with z over the bracket; raises :class:`LiftpinError` when it does not, or when the
    target lies outside the weights at the bracket ends (naming both)."""
    lo, hi = float(bracket[0]), float(bracket[1])
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise InvalidFieldError("--z-bracket", list(bracket), "two finite z-scores, the first below the second")
    if max_evaluations < 3:
        raise InvalidFieldError("--max-evaluations", max_evaluations, "an integer >= 3 (two bracket ends + 1)")
    evals = [weight_of(lo), weight_of(hi)]
    f_lo, f_hi = evals[0].weight_N - target_N, evals[1].weight_N - target_N
    ends = f"W(z = {lo:g}) = {evals[0].weight_N:.2f} N and W(z = {hi:g}) = {evals[1].weight_N:.2f} N"
    if evals[1].weight_N <= evals[0].weight_N:
        raise LiftpinError(f"the predicted maximum weight does not rise with the strength z-score over the bracket "
                           f"({ends}): no calibration is possible")
    for e, f in ((evals[0], f_lo), (evals[1], f_hi)):
        if abs(f) <= tolerance_N:
            return RootResult(e.z, e.weight_N, evals, True, f"a bracket end is within {tolerance_N} N")
    if f_lo > 0 or f_hi < 0:
        stuck = (f_hi < 0 and hi >= Z_RANGE[1]) or (f_lo > 0 and lo <= Z_RANGE[0])
        if stuck:
            what = ("cannot lift the measured weight even with the strongest" if f_hi < 0 else
                    "lifts more than the measured weight even with the weakest")
            advice = (f"no z-score within liftpin's range {Z_RANGE[0]:g} .. {Z_RANGE[1]:g} reaches it: the model "
                      f"{what} strength it allows, so no calibration is possible")
        else:
            advice = f"widen --z-bracket (z-scores within {Z_RANGE[0]:g} .. {Z_RANGE[1]:g})"
        raise LiftpinError(f"the measured weight {target_N:.2f} N is outside the predictions at the bracket ends "
                           f"({ends}): {advice}")
    side = 0  # which end was kept last (-1 low, +1 high): Illinois halves the stale end's value
    best = min(evals, key=lambda e: abs(e.weight_N - target_N))
    while len(evals) < max_evaluations:
        z = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        e = weight_of(z)
        evals.append(e)
        f = e.weight_N - target_N
        if abs(f) < abs(best.weight_N - target_N):
            best = e
        if abs(f) <= tolerance_N:
            return RootResult(z, e.weight_N, evals, True, f"predicted weight within {tolerance_N} N")
        if f < 0:
            lo, f_lo = z, f
            if side == -1:
                f_hi /= 2
            side = -1
        else:
            hi, f_hi = z, f
            if side == +1:
                f_lo /= 2
            side = +1
        if hi - lo <= z_tolerance:
            return RootResult(best.z, best.weight_N, evals, True, f"bracket narrower than {z_tolerance} in z")
    return RootResult(best.z, best.weight_N, evals, False,
                      f"not within {tolerance_N} N after {max_evaluations} predictions (closest kept)")


def calibrate(task: LiftTask, subject: Subject, measured_weight_N: float, measured_source: str,  # noqa: N803
              bracket: tuple[float, float] = DEFAULT_BRACKET, tolerance_N: float = DEFAULT_TOLERANCE_N,  # noqa: N803
              max_evaluations: int = DEFAULT_MAX_EVALUATIONS, progress: bool = False) -> Calibration:
    """The strength z-score of ``subject`` at which ``task`` (a ``max_weight`` pipeline) predicts
    ``measured_weight_N`` [N]; each evaluation is a full :func:`liftpin.solve.predict`."""
    from liftpin.solve import predict

    if task.objective.kind != "max_weight":
        raise InvalidFieldError("objective.kind", task.objective.kind,
                                "'max_weight' (calibration matches the predicted maximum weight)", task.source)
    if not (math.isfinite(measured_weight_N) and measured_weight_N > 0):
        raise InvalidFieldError("--measured-weight-N", measured_weight_N, "a finite weight > 0 N")
    for z in bracket:
        if not Z_RANGE[0] <= z <= Z_RANGE[1]:
            raise InvalidFieldError("--z-bracket", list(bracket), f"z-scores within [{Z_RANGE[0]}, {Z_RANGE[1]}]")

    quiet = dataclasses.replace(task, solver=dataclasses.replace(task.solver, progress=False))

    def weight_of(z: float) -> Evaluation:
        sol = predict(quiet, dataclasses.replace(subject, strength_z=float(z)), progress=False)
        if not sol.success:
            raise SolverFailedError(f"the prediction at strength_z = {z:.4g} did not converge: {sol.reason()}")
        if progress:
            print(f"  z = {z:+.4f}: W = {sol.weight_N:.2f} N, T = {sol.lift_time_s:.3f} s", flush=True)
        return Evaluation(float(z), float(sol.weight_N), float(sol.lift_time_s))

    root = find_root(weight_of, measured_weight_N, bracket, tolerance_N, max_evaluations=max_evaluations)
    return Calibration(subject.name, task.source, task.study.model, subject.strength_z, root.z, root.weight_N,
                       measured_weight_N, measured_source, tuple(bracket), root.converged, root.reason,
                       root.evaluations)


def _toml_value(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(value)
    return json.dumps(str(value), ensure_ascii=False)


def calibrated_subject(subject: Subject, cal: Calibration) -> Subject:
    """``subject`` with the calibrated z-score, named ``<name>_calibrated``."""
    return dataclasses.replace(subject, name=f"{subject.name}_calibrated", strength_z=round(cal.z, 4))


def subject_toml(subject: Subject, cal: Calibration) -> str:
    """The calibrated subject as a TOML file, labelled as a calibration in its header."""
    new = calibrated_subject(subject, cal)
    lines = [
        f"# CALIBRATED subject: strength_z = {new.strength_z} was fitted by `liftpin calibrate` so that the",
        f"# predicted maximum weight of {cal.pipeline or cal.model} equals the measured {cal.measured_weight_N} N",
        f"# (source: {cal.measured_source}).",
        f"# Method: {cal.method}.",
        f"# The unfitted subject {subject.name} has strength_z = {subject.strength_z}; predictions with this file",
        "# are fitted to that measurement and must be reported as calibrated.",
    ]
    for key, value in new.to_dict().items():
        if value is not None:
            lines.append(f"{key} = {_toml_value(value)}")
    return "\n".join(lines) + "\n"


def report_text(cal: Calibration) -> str:
    """A short plain-text report of the calibration."""
    out = [f"liftpin calibrate: {cal.subject} on {cal.pipeline or cal.model} ({cal.model})",
           f"method: {cal.method}",
           f"measured safe maximum: {cal.measured_weight_N:.2f} N ({cal.measured_source})",
           f"unfitted strength_z: {cal.z_unfitted:+.4f}",
           f"calibrated strength_z: {cal.z:+.4f} (predicted {cal.weight_N:.2f} N; "
           f"{'converged' if cal.converged else 'NOT converged'}: {cal.reason})",
           f"calibrated minus unfitted z: {cal.z - cal.z_unfitted:+.4f}",
           f"bracket: z in [{cal.bracket[0]:g}, {cal.bracket[1]:g}]; {len(cal.evaluations)} predictions "
           f"({cal.iterations} after the bracket ends)", "", "  #      z     W [N]    T [s]"]
    for k, e in enumerate(cal.evaluations):
        t = "" if e.lift_time_s is None else f"{e.lift_time_s:8.3f}"
        out.append(f"{k + 1:3d} {e.z:+7.4f} {e.weight_N:9.2f} {t}")
    return "\n".join(out) + "\n"


def write_calibration(cal: Calibration, subject: Subject, out: Path) -> dict[str, Path]:
    """Write ``<name>_calibrated.toml``, ``calibration.json`` and ``calibration.txt`` into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    paths = {"subject": out / f"{subject.name}_calibrated.toml", "json": out / "calibration.json",
             "text": out / "calibration.txt"}
    paths["subject"].write_text(subject_toml(subject, cal), encoding="utf-8")
    paths["json"].write_text(json.dumps(cal.to_dict(), indent=2) + "\n", encoding="utf-8")
    paths["text"].write_text(report_text(cal), encoding="utf-8")
    return paths
