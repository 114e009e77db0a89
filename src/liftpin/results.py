"""Write a :class:`~liftpin.solution.Solution` to files: ``result.json``, ``trajectories.csv``, ``task.json``.

Columns of ``trajectories.csv`` (one row per time sample, 101 samples over the lift):

- ``time_s``;
- ``q_<dof>`` joint angles [deg] (translations ``pelvis_t*`` [m]), ``qd_<dof>`` [deg/s or m/s],
  ``qdd_<dof>`` [deg/s² or m/s²];
- ``tau_<dof>`` joint torques [N·m] (global DOFs: residual generalized forces, zero up to rounding);
- ``tau_upper_<dof>``, ``tau_lower_<dof>`` strength limits [N·m];
- ``grf_x_N``, ``grf_z_N`` ground reaction on the feet (both feet together in 2D), ``cop_x_m`` centre of pressure;
- ``box_x_m``, ``box_z_m`` box centre, ``grip_x_m``, ``grip_z_m``, ``grip_vz_m_s``, ``grip_az_m_s2`` hands;
- ``l5s1_moment_Nm`` (flexion +), ``l5s1_compression_N``, ``l5s1_shear_N``, ``l5s1_static_compression_N``.

Frames: x forward from the ankle joint centres, z up from the floor (URDF/Pinocchio convention).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pandas as pd

from liftpin.experiment import rms_errors_deg
from liftpin.problem.node2d import ERECTOR_SPINAE_MOMENT_ARM_M
from liftpin.solution import Solution
from liftpin.task import LiftTask

TRANSLATIONS = ("pelvis_tx", "pelvis_ty", "pelvis_tz")


def trajectory_table(sol: Solution) -> pd.DataFrame:
    tr = sol.trajectories
    cols: dict[str, np.ndarray] = {"time_s": tr["time"]}
    for kind, key in (("q", "q"), ("qd", "v"), ("qdd", "a")):
        for j, name in enumerate(sol.joint_names):
            scale = 1.0 if name in TRANSLATIONS else 180 / np.pi
            cols[f"{kind}_{name}"] = tr[key][:, j] * scale
    for j, name in enumerate(sol.joint_names):
        cols[f"tau_{name}"] = tr["tau"][:, j]
    for j, name in enumerate(sol.strength_dofs):
        cols[f"tau_upper_{name}"] = tr["tau_upper"][:, j]
        cols[f"tau_lower_{name}"] = tr["tau_lower"][:, j]
    cols["grf_x_N"], cols["grf_z_N"] = tr["grf"][:, 0], tr["grf"][:, 1]
    cols["cop_x_m"] = -tr["moment_y"][:, 0] / tr["grf"][:, 1]
    cols["box_x_m"], cols["box_z_m"] = tr["box"][:, 0], tr["box"][:, 1]
    cols["grip_x_m"], cols["grip_z_m"] = tr["p_grip"][:, 0], tr["p_grip"][:, 2]
    cols["grip_vz_m_s"], cols["grip_az_m_s2"] = tr["v_grip"][:, 2], tr["a_grip"][:, 2]
    cols["l5s1_moment_Nm"], cols["l5s1_compression_N"], cols["l5s1_shear_N"] = (tr["l5s1"][:, i] for i in range(3))
    cols["l5s1_static_compression_N"] = tr["l5s1_static"][:, 1]
    return pd.DataFrame(cols)


def strength_ratios(sol: Solution, at_nodes: bool = True) -> dict[str, float]:
    """Peak τ/strength per joint (1 = at the limit), over the evaluation nodes (where the constraints are
    imposed) or over the dense 101-sample grid (which also sees between the nodes)."""
    tr = sol.node_trajectories if at_nodes else sol.trajectories
    out = {}
    for j, dof in enumerate(sol.strength_dofs):
        tau = tr["tau"][:, sol.joint_names.index(dof)]
        ratio = np.where(tau >= 0, tau / tr["tau_upper"][:, j], tau / tr["tau_lower"][:, j])
        out[dof] = float(ratio.max())
    return out


def ergonomic_outputs(sol: Solution) -> dict[str, object]:
    """The response variables of Ayoub (1998): load kinematics, joint moments, L5/S1 compression."""
    tr = sol.trajectories
    box = tr["box"]
    path = float(np.sum(np.linalg.norm(np.diff(box, axis=0), axis=1)))
    peaks = {name: float(np.max(np.abs(tr["tau"][:, sol.joint_names.index(name)]))) for name in sol.strength_dofs}
    return {
        "peak_load_vertical_velocity_m_s": float(np.max(tr["v_grip"][:, 2])),
        "peak_load_vertical_acceleration_m_s2": float(np.max(np.abs(tr["a_grip"][:, 2]))),
        "load_distance_travelled_m": path,
        "peak_joint_moments_Nm": peaks,
        "peak_l5s1_static_compression_N": float(np.max(tr["l5s1_static"][:, 1])),
        "peak_l5s1_dynamic_compression_N": float(np.max(tr["l5s1"][:, 1])),
        "back_muscle_model": (
            "single equivalent erector spinae muscle parallel to the trunk axis with a "
            f"{ERECTOR_SPINAE_MOMENT_ARM_M} m moment arm; compression = muscle force + joint reaction along the "
            "trunk axis at L5/S1; static = same posture and box weight with zero velocity and acceleration"),
    }


def result_dict(sol: Solution, task: LiftTask) -> dict[str, object]:
    return {
        "study": task.study.name,
        "model": sol.model,
        "dof": sol.dof,
        "objective_kind": sol.objective_kind,
        "weight_N": sol.weight_N,
        "weight_kg": sol.weight_N / 9.81,
        "lift_time_s": sol.lift_time_s,
        "objective": sol.objective,
        "solver": {
            "status": sol.final.status,
            "success": sol.success,
            "iterations": sol.iterations,
            "build_s": sol.build_s,
            "solve_s": sol.solve_s,
            "runs": [{"label": r.label, "status": r.status, "iterations": r.iterations, "solve_s": r.solve_s,
                      "superseded": r.superseded,
                      "objective": r.objective} for r in sol.runs],
        },
        "max_constraint_violation": sol.max_violation,
        "violated_constraints": [dataclasses.asdict(v) | {"amount": v.amount} for v in sol.violated],
        "peak_torque_strength_ratio": strength_ratios(sol, at_nodes=True),
        "peak_torque_strength_ratio_between_nodes": strength_ratios(sol, at_nodes=False),
        "evaluation_nodes": len(sol.node_trajectories["time"]),
        "check_grid": sol.check_grid,
        "active_constraints": sol.active,
        "normalization": sol.normalization,
        "ergonomics": ergonomic_outputs(sol),
        "experiment_rms_deg": rms_errors_deg(sol, task),
        "decision_vector": [float(v) for v in sol.final.x],
    }


def _jsonable(obj):
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.floating | np.integer):
        return obj.item()
    return obj


def write_results(sol: Solution, task: LiftTask, out: Path) -> dict[str, Path]:
    """Write result.json, trajectories.csv and task.json (the resolved task, defaults filled in) to ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    paths = {"result": out / "result.json", "trajectories": out / "trajectories.csv", "task": out / "task.json"}
    paths["result"].write_text(json.dumps(_jsonable(result_dict(sol, task)), indent=2) + "\n")
    trajectory_table(sol).to_csv(paths["trajectories"], index=False, float_format="%.8g")
    paths["task"].write_text(json.dumps(_jsonable(dataclasses.asdict(task)), indent=2) + "\n")
    return paths
