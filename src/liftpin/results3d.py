"""Outputs of a 3D prediction: ``result.json``, ``trajectories.csv`` and figures.

The foot wrenches are decision variables at the evaluation nodes only, so the 3D tables are given at the nodes:
``trajectories.csv`` has one row per node with ``time_s``; ``q_<dof>`` [deg or m], ``qd_``, ``qdd_``; ``tau_<dof>``
[N·m]; per foot ``grf_<side>_x/y/z_N``, ``cop_<side>_x/y/z_m`` (on the sole plane, within 2 mm of the floor),
``free_moment_<side>_Nm``; ``box_x/y/z_m``
(box centre); ``grip_<side>_x/y/z_m``. Sides ``r``/``l``; world frame x forward, y left, z up.
"""

from __future__ import annotations

import json
from pathlib import Path

import casadi as ca
import numpy as np
import pandas as pd

from liftpin.problem.ground3d import cop_and_free_moment
from liftpin.problem.lift_problem3d import WRENCH_SCALE
from liftpin.task import LiftTask

TRANSLATIONS = ("pelvis_tx", "pelvis_ty", "pelvis_tz")


def node_table(res: dict) -> pd.DataFrame:
    prob, x = res["problem"], res["x"]
    zz = np.array(res["built"].functions["z"](x, [1.0, 0.0]))  # nz x N
    m = prob.m3
    z = ca.SX.sym("z", m.nz)
    nq = m.quantities(z)
    outs = [nq.q, nq.v, nq.a, nq.tau, nq.w_right, nq.w_left, nq.feet["p_r"], nq.feet["p_l"], nq.p_grip["r"],
            nq.p_grip["l"], ca.vertcat(nq.box["x_centre"], nq.box["y_centre"], nq.box["z_centre"])]
    fn = ca.Function("report3d", [z], outs).map(prob.n_nodes)
    q, v, a, tau, wr, wl, pr, pl, gr, gl, box = (np.array(o) for o in fn(zz))
    model = prob.loaded.model
    time = prob.spline.s * x[prob.i_t]
    cols: dict[str, np.ndarray] = {"time_s": time}
    for key, arr in (("q", q), ("qd", v), ("qdd", a)):
        for name in model.names[1:]:
            scale = 1.0 if name in TRANSLATIONS else 180 / np.pi
            cols[f"{key}_{name}"] = arr[model.joints[model.getJointId(name)].idx_q] * scale
    for name in model.names[1:]:
        cols[f"tau_{name}"] = tau[model.joints[model.getJointId(name)].idx_v]
    for side, w, p in (("r", wr, pr), ("l", wl, pl)):
        cops, frees = [], []
        for k in range(prob.n_nodes):
            c, fm = cop_and_free_moment(ca.DM(w[:, k]), ca.DM(p[:, k]))
            cops.append(np.array(c).ravel())
            frees.append(float(fm))
        cops = np.array(cops)
        for i, axis in enumerate("xyz"):
            cols[f"grf_{side}_{axis}_N"] = w[i]
        cols[f"cop_{side}_x_m"], cols[f"cop_{side}_y_m"], cols[f"cop_{side}_z_m"] = cops[:, 0], cops[:, 1], cops[:, 2]
        cols[f"free_moment_{side}_Nm"] = np.array(frees)
    for i, axis in enumerate("xyz"):
        cols[f"box_{axis}_m"] = box[i]
    for side, g in (("r", gr), ("l", gl)):
        for i, axis in enumerate("xyz"):
            cols[f"grip_{side}_{axis}_m"] = g[i]
    return pd.DataFrame(cols)


def result_dict_3d(res: dict, task: LiftTask, table: pd.DataFrame) -> dict:
    prob = res["problem"]
    g = np.array(res["built"].functions["g"](res["x"], [1.0, 0.0])).ravel()
    names = res["names"]
    ratios: dict[str, float] = {}
    for i, name in enumerate(names):
        if ":strength_" in name:
            joint = name.split("[")[1].rstrip("]")
            value = g[i] if "upper" in name else -g[i]
            ratios[joint] = max(ratios.get(joint, -np.inf), float(value))
    built = res["built"]
    max_v = float(np.max(np.maximum(built.lbg - g, 0) + np.maximum(g - built.ubg, 0), initial=0.0))
    hands = np.hypot(table["grip_r_y_m"] - table["grip_l_y_m"], table["grip_r_x_m"] - table["grip_l_x_m"])
    return {
        "study": task.study.name, "model": "full40", "dof": 40, "objective_kind": task.objective.kind,
        "weight_N": res["weight_right_N"] + res["weight_left_N"], "weight_right_N": res["weight_right_N"],
        "weight_left_N": res["weight_left_N"], "lift_time_s": res["lift_time_s"],
        "objective": res["runs"][-1].objective,
        "solver": {"status": res["runs"][-1].status, "success": res["success"],
                   "iterations": sum(r.iterations for r in res["runs"]), "build_s": res["build_s"],
                   "solve_s": sum(r.solve_s for r in res["runs"]),
                   "runs": [{"label": r.label, "status": r.status, "iterations": r.iterations,
                             "solve_s": r.solve_s, "objective": r.objective} for r in res["runs"]],
                   "variables": prob.nx, "constraints": len(names), "nodes": prob.n_nodes},
        "max_constraint_violation": max_v,
        "violated_constraints": [{"name": v.name, "amount": v.amount} for v in res["violated"]],
        "peak_torque_strength_ratio": ratios,
        "hand_distance_range_m": [float(hands.min()), float(hands.max())],
        "box_level_max_m": float(np.abs(table["grip_r_z_m"] - table["grip_l_z_m"]).max()),
        "peak_vertical_grf_N": {"right": float(table["grf_r_z_N"].max()), "left": float(table["grf_l_z_N"].max())},
        "decision_vector": [float(v) for v in res["x"]],
        "wrench_scale": WRENCH_SCALE,
    }


def write_results_3d(res: dict, task: LiftTask, out: Path) -> dict[str, Path]:
    import dataclasses

    out.mkdir(parents=True, exist_ok=True)
    table = node_table(res)
    paths = {"result": out / "result.json", "trajectories": out / "trajectories.csv", "task": out / "task.json"}
    result = result_dict_3d(res, task, table)
    paths["result"].write_text(json.dumps(result, indent=2) + "\n")
    table.to_csv(paths["trajectories"], index=False, float_format="%.8g")
    from liftpin.results import _jsonable

    paths["task"].write_text(json.dumps(_jsonable(dataclasses.asdict(task)), indent=2) + "\n")
    paths.update(plots_3d(table, res, task, out))
    return paths


def plots_3d(table: pd.DataFrame, res: dict, task: LiftTask, out: Path) -> dict[str, Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from liftpin.plots import save_figure

    t = table["time_s"] / table["time_s"].iloc[-1] * 100
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.6))
    for ax, joint in zip(axes, ("ankle_dorsiflexion", "knee_flexion", "hip_flexion", "elbow_flexion"), strict=True):
        ax.plot(t, table[f"q_{joint}_l"], "o-", ms=3, label="left")
        ax.plot(t, table[f"q_{joint}_r"], "s--", ms=3, label="right")
        ax.set_title(joint)
        ax.set_xlabel("% of lift")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("angle [deg]")
    axes[0].legend()
    save_figure(fig, out / "joint_angles_lr.png")
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, table["grf_l_z_N"], "o-", ms=3, label="left foot")
    ax.plot(t, table["grf_r_z_N"], "s--", ms=3, label="right foot")
    ax.set_xlabel("% of lift")
    ax.set_ylabel("vertical ground reaction [N]")
    ax.grid(alpha=0.3)
    ax.legend()
    save_figure(fig, out / "grf_lr.png")
    paths = {"joint_angles_lr": out / "joint_angles_lr.png", "grf_lr": out / "grf_lr.png"}
    paths["snapshots"] = _snapshots_3d(table, res, task, out / "snapshots.png")
    return paths


CHAINS_3D = [["toe_{s}", "mtp_extension_{s}", "ankle_dorsiflexion_{s}", "knee_flexion_{s}", "hip_flexion_{s}"],
             ["shoulder_flexion_{s}", "elbow_flexion_{s}", "grip_{s}"]]


def _snapshots_3d(table: pd.DataFrame, res: dict, task: LiftTask, path: Path) -> Path:
    import matplotlib.pyplot as plt
    import pinocchio as pin

    from liftpin.plots import save_figure

    model = res["problem"].loaded.model
    data = model.createData()
    idx = np.linspace(0, len(table) - 1, 5).round().astype(int)
    fig = plt.figure(figsize=(16, 4.2))
    for n, k in enumerate(idx):
        q = np.zeros(model.nq)
        for name in model.names[1:]:
            scale = 1.0 if name in TRANSLATIONS else np.pi / 180
            q[model.joints[model.getJointId(name)].idx_q] = table[f"q_{name}"].iloc[k] * scale
        pin.framesForwardKinematics(model, data, q)
        ax = fig.add_subplot(1, len(idx), n + 1, projection="3d")

        def pos(f: str) -> np.ndarray:
            return data.oMf[model.getFrameId(f)].translation

        for s in ("r", "l"):
            for chain in CHAINS_3D:
                pts = np.array([pos(f.format(s=s)) for f in chain])
                ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "-o", ms=2, color="tab:blue" if s == "r" else "tab:green")
        trunk = np.array([pos("hip_flexion_r"), pos("hip_flexion_l"), pos("l5s1"), pos("shoulder_flexion_r"),
                          pos("shoulder_flexion_l"), pos("l5s1")])
        ax.plot(trunk[:, 0], trunk[:, 1], trunk[:, 2], "-", color="0.2")
        bx, by, bz = table["box_x_m"].iloc[k], table["box_y_m"].iloc[k], table["box_z_m"].iloc[k]
        b = task.box
        for dz in (-b.height_m / 2, b.height_m / 2):
            xs = bx + np.array([-1, 1, 1, -1, -1]) * b.depth_m / 2
            ys = by + np.array([-1, -1, 1, 1, -1]) * b.width_m / 2
            ax.plot(xs, ys, np.full(5, bz + dz), color="tab:orange")
        ax.set_xlim(-0.4, 0.9)
        ax.set_ylim(-0.65, 0.65)
        ax.set_zlim(0, 1.9)
        ax.set_box_aspect((1.3, 1.3, 1.9))
        ax.view_init(elev=12, azim=-60)
        ax.set_title(f"t = {table['time_s'].iloc[k]:.2f} s", fontsize=9)
        ax.tick_params(labelsize=6)
    return save_figure(fig, path, dpi=100)
