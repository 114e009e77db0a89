"""Write a :class:`~liftpin.solution.Solution` to files: ``result.json``, ``trajectories.csv``, ``task.json``, for
both body flavours (one schema; the 3D result adds its per-side fields).

Columns of ``trajectories.csv`` (one row per time sample, 101 samples over the lift):

- ``time_s``;
- ``q_<dof>`` joint angles [deg] (translations ``pelvis_t*`` [m]), ``qd_<dof>`` [deg/s or m/s],
  ``qdd_<dof>`` [deg/s² or m/s²];
- ``tau_<dof>`` joint torques [N·m; N for ``pelvis_t*``] (global DOFs: residual generalized forces, zero up to
  rounding);
- ``tau_upper_<dof>``, ``tau_lower_<dof>`` strength limits [N·m];
- ground reaction on the feet: 2D (both feet together) ``grf_x_N``, ``grf_z_N``, ``cop_x_m``; 3D per foot
  ``grf_<side>_{x,y,z}_N``, ``cop_<side>_{x,y,z}_m`` (on the sole plane, within 2 mm of the floor),
  ``free_moment_<side>_Nm`` (about the vertical through the centre of pressure);
- ``box_x_m``, (3D ``box_y_m``), ``box_z_m`` box centre, ``box_vz_m_s``, ``box_az_m_s2``; hands: 2D ``grip_x_m``,
  ``grip_z_m``, ``grip_vz_m_s``, ``grip_az_m_s2``; 3D ``grip_<side>_{x,y,z}_m``;
- ``l5s1_moment_Nm`` (flexion +), ``l5s1_compression_N``, ``l5s1_shear_N``, ``l5s1_static_compression_N``;
  3D also ``l5s1_lateral_shear_N`` (trunk frame at the lumbar joint).

``stand_up.csv`` (``motion.stand_up`` only): the same columns without the box's (it rests on the table), over
the standing up after the set-down, 101 samples, ``time_s`` from T to T + T_up.

Frames: x forward from the ankle joint centres, y left, z up from the floor (URDF/Pinocchio convention). Sides
``r``/``l``.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pandas as pd

from liftpin.experiment import rms_errors_deg
from liftpin.provenance import provenance
from liftpin.solution import TRANSLATIONS, Solution, cop_and_free_moment
from liftpin.subject import GRAVITY_M_S2
from liftpin.task import LiftTask


def angle_scale(name: str) -> float:
    """Factor from the model's unit of joint ``name`` to the files' unit (rad -> deg; m stays m)."""
    return 1.0 if name in TRANSLATIONS else 180 / np.pi


def trajectory_table(sol: Solution, tr: dict[str, np.ndarray] | None = None) -> pd.DataFrame:
    """The columns of the module docstring from the sampled quantities ``tr`` (default: the output grid)."""
    tr = sol.trajectories if tr is None else tr
    cols: dict[str, np.ndarray] = {"time_s": tr["time"]}
    for kind, key in (("q", "q"), ("qd", "v"), ("qdd", "a")):
        for j, name in enumerate(sol.joint_names):
            cols[f"{kind}_{name}"] = tr[key][:, j] * angle_scale(name)
    for j, name in enumerate(sol.joint_names):
        cols[f"tau_{name}"] = tr["tau"][:, j]
    for j, name in enumerate(sol.strength_dofs):
        cols[f"tau_upper_{name}"] = tr["tau_upper"][:, j]
        cols[f"tau_lower_{name}"] = tr["tau_lower"][:, j]
    spatial = sol.flavour == "spatial"
    for c in sol.contacts:
        pre = f"{c}_" if spatial else ""
        w = tr[f"wrench_{c}"]
        cop, free = cop_and_free_moment(w, tr[f"p_sole_{c}"])
        for i, axis in enumerate("xyz"):
            if spatial or axis != "y":
                cols[f"grf_{pre}{axis}_N"] = w[:, i]
        for i, axis in enumerate("xyz" if spatial else "x"):
            cols[f"cop_{pre}{axis}_m"] = cop[:, i]
        if spatial:
            cols[f"free_moment_{pre}Nm"] = free
    box = tr["box_centre"]
    for i, axis in enumerate("xyz"):
        if spatial or axis != "y":
            cols[f"box_{axis}_m"] = box[:, i]
    cols["box_vz_m_s"], cols["box_az_m_s2"] = tr["box_velocity"][:, 2], tr["box_acceleration"][:, 2]
    for h in sol.hands:
        grip = tr[f"grip_{h}"]
        if spatial:
            for i, axis in enumerate("xyz"):
                cols[f"grip_{h}_{axis}_m"] = grip[:, i]
        else:
            cols["grip_x_m"], cols["grip_z_m"] = grip[:, 0], grip[:, 2]
            cols["grip_vz_m_s"], cols["grip_az_m_s2"] = tr["box_velocity"][:, 2], tr["box_acceleration"][:, 2]
    if "l5s1_moment" in tr:
        cols["l5s1_moment_Nm"] = tr["l5s1_moment"][:, 0]
        cols["l5s1_compression_N"] = tr["l5s1_compression"][:, 0]
        cols["l5s1_shear_N"] = tr["l5s1_shear"][:, 0]
        cols["l5s1_static_compression_N"] = tr["l5s1_static_compression"][:, 0]
        if spatial:
            cols["l5s1_lateral_shear_N"] = tr["l5s1_lateral_shear"][:, 0]
    return pd.DataFrame(cols)


def strength_ratios(sol: Solution, at_nodes: bool = True) -> dict[str, float]:
    """Peak τ/strength per joint (1 = at the limit), over the objective nodes or over the 101-sample grid."""
    tr = sol.node_trajectories if at_nodes else sol.trajectories
    out = {}
    for j, dof in enumerate(sol.strength_dofs):
        tau = tr["tau"][:, sol.joint_names.index(dof)]
        ratio = np.where(tau >= 0, tau / tr["tau_upper"][:, j], tau / tr["tau_lower"][:, j])
        out[dof] = float(ratio.max())
    return out


def ergonomic_outputs(sol: Solution) -> dict[str, object]:
    """The response variables of Ayoub (1998): load kinematics, joint moments, L5/S1 compression (2D)."""
    tr = sol.trajectories
    box = tr["box_centre"]
    out: dict[str, object] = {
        "peak_load_vertical_velocity_m_s": float(np.max(tr["box_velocity"][:, 2])),
        "peak_load_vertical_acceleration_m_s2": float(np.max(np.abs(tr["box_acceleration"][:, 2]))),
        "load_distance_travelled_m": float(np.sum(np.linalg.norm(np.diff(box, axis=0), axis=1))),
        "peak_joint_moments_Nm": {name: float(np.max(np.abs(tr["tau"][:, sol.joint_names.index(name)])))
                                  for name in sol.strength_dofs},
    }
    if "l5s1_compression" in tr:
        out.update({
            "peak_l5s1_static_compression_N": float(np.max(tr["l5s1_static_compression"])),
            "peak_l5s1_dynamic_compression_N": float(np.max(tr["l5s1_compression"])),
            "peak_l5s1_shear_N": float(np.max(np.abs(tr["l5s1_shear"]))),
            "back_muscle_model": sol.descriptions.get("back_muscle_model"),
        })
    return out


def result_dict(sol: Solution, task: LiftTask) -> dict[str, object]:
    """The ``result.json`` of a solution (the same keys for both flavours; 3D adds its per-side fields)."""
    out: dict[str, object] = {
        "study": task.study.name,
        "model": sol.model,
        "flavour": sol.flavour,
        "dof": sol.dof,
        "objective_kind": sol.objective_kind,
        "trusted": sol.success,
        "weight_N": sol.weight_N,
        "weight_kg": sol.weight_N / GRAVITY_M_S2,
        "lift_time_s": sol.lift_time_s,
        "objective": sol.objective,
        "solver": {
            "status": sol.final.status,
            "success": sol.success,
            "failure": sol.failure,
            "iterations": sol.iterations,
            "build_s": sol.build_s,
            "solve_s": sol.solve_s,
            **sol.sizes,
            "starts": sol.starts,
            "runs": [{"label": r.label, "status": r.status, "iterations": r.iterations, "solve_s": r.solve_s,
                      "superseded": r.superseded, "objective": r.objective, **r.size, "timings": r.timings}
                     for r in sol.runs],
        },
        "max_constraint_violation": sol.max_violation,
        "violated_constraints": [dataclasses.asdict(v) | {"amount": v.amount} for v in sol.violated],
        "peak_torque_strength_ratio": strength_ratios(sol, at_nodes=True),
        "peak_torque_strength_ratio_between_nodes": strength_ratios(sol, at_nodes=False),
        "evaluation_nodes": len(sol.node_s),
        "check_grid": sol.check_grid,
        "active_constraints": [a["name"] for a in sol.active],
        "active_constraints_detail": sol.active,
        "normalization": sol.normalization,
        "ergonomics": ergonomic_outputs(sol),
        "experiment_rms_deg": rms_errors_deg(sol, task),
        "joints_at_range_bounds": sol.range_bounds,
        "stand_up": sol.stand_up,
        "end_discomfort": sol.end_discomfort,
    }
    if sol.flavour == "spatial":
        tr = sol.trajectories
        d = tr["grip_r"] - tr["grip_l"]
        out.update({
            "weight_right_N": sol.loads_N["r"], "weight_left_N": sol.loads_N["l"],
            "hand_distance_range_m": [float(np.linalg.norm(d, axis=1).min()), float(np.linalg.norm(d, axis=1).max())],
            "box_level_max_m": float(np.abs(d[:, 2]).max()),
            "peak_vertical_grf_N": {c: float(tr[f"wrench_{c}"][:, 2].max()) for c in sol.contacts},
            "floating_base_residual_max": float(np.abs(tr["floating_base_residual"]).max()),
        })
    out["provenance"] = provenance()
    out["decision_vector"] = [float(v) for v in sol.x]
    return out


def jsonable(obj):
    """``obj`` for strict JSON: numpy scalars as Python numbers, NaN and infinity (numpy's too) as null,
    dicts and sequences element by element."""
    if isinstance(obj, dict):
        return {k: jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.floating | np.integer):
        return jsonable(obj.item())
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


def task_dict(task: LiftTask) -> dict:
    """The resolved task (defaults filled in) as written to ``task.json``."""
    return jsonable(dataclasses.asdict(task))


def write_results(sol: Solution, task: LiftTask, out: Path) -> dict[str, Path]:
    """Write result.json, trajectories.csv and task.json to ``out`` (a sealed solution raises)."""
    out.mkdir(parents=True, exist_ok=True)
    paths = {"result": out / "result.json", "trajectories": out / "trajectories.csv", "task": out / "task.json"}
    paths["result"].write_text(json.dumps(jsonable(result_dict(sol, task)), indent=2) + "\n")
    trajectory_table(sol).to_csv(paths["trajectories"], index=False, float_format="%.8g")
    if sol.stand_up_trajectories is not None:  # the standing up after the set-down: the box rests on the table
        paths["stand_up"] = out / "stand_up.csv"
        table = trajectory_table(sol, sol.stand_up_trajectories)
        table.drop(columns=[c for c in table.columns if c.startswith("box_")]).to_csv(
            paths["stand_up"], index=False, float_format="%.8g")
    paths["task"].write_text(json.dumps(task_dict(task), indent=2) + "\n")
    return paths
