"""Figures of a 2D prediction: stick-figure snapshots with the box, joint angles, torques against strength limits,
ground reaction and centre of pressure. All from the solution's dense trajectories; PNG files."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pinocchio as pin  # noqa: E402

from liftpin.model import load_model  # noqa: E402
from liftpin.solution import Solution  # noqa: E402
from liftpin.subject import Subject  # noqa: E402


def save_figure(fig, path: Path, dpi: int = 110) -> Path:
    """Lay out ``fig``, write it to ``path`` (PNG at ``dpi``), close it and return ``path``."""
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
from liftpin.task import LiftTask  # noqa: E402

CHAIN_2D = [["toe", "mtp_extension", "ankle_dorsiflexion", "knee_flexion", "hip_flexion", "l5s1",
             "shoulder_flexion", "elbow_flexion", "grip"], ["heel", "mtp"]]


def _frame_positions(model: pin.Model, q: np.ndarray, names: list[str]) -> np.ndarray:
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    return np.array([data.oMf[model.getFrameId(n)].translation for n in names if model.existFrame(n)])


def snapshots(sol: Solution, task: LiftTask, subject: Subject, path: Path, n_frames: int = 6) -> Path:
    model = load_model(sol.model, subject).model
    tr = sol.trajectories
    idx = np.linspace(0, len(tr["time"]) - 1, n_frames).round().astype(int)
    fig, axes = plt.subplots(1, n_frames, figsize=(2.6 * n_frames, 4.2), sharey=True)
    b = task.box
    for ax, k in zip(axes, idx, strict=True):
        q = tr["q"][k]
        for chain in CHAIN_2D:
            pts = _frame_positions(model, q, chain)
            ax.plot(pts[:, 0], pts[:, 2], "-o", color="0.2", ms=3, lw=2)
        head = _frame_positions(model, q, ["head"])
        if len(head):
            ax.add_patch(plt.Circle((head[0, 0], head[0, 2] + 0.12), 0.1, fill=False, color="0.2", lw=2))
        bx, bz = tr["box"][k]
        ax.add_patch(plt.Rectangle((bx - b.depth_m / 2, bz - b.height_m / 2), b.depth_m, b.height_m,
                                   color="tab:orange", alpha=0.7))
        t = task.table
        ax.add_patch(plt.Rectangle((t.edge_x_m, t.height_m - 0.04), 0.6, 0.04, color="tab:brown"))
        ax.plot([t.edge_x_m + 0.05] * 2, [0, t.height_m - 0.04], color="tab:brown")
        ax.axhline(0, color="k", lw=1)
        ax.set_aspect("equal")
        ax.set_xlim(-0.5, 1.2)
        ax.set_ylim(-0.05, 2.0)
        ax.set_title(f"t = {tr['time'][k]:.2f} s")
        ax.set_xlabel("x [m]")
    axes[0].set_ylabel("z [m]")
    fig.suptitle(f"{sol.model}: W = {sol.weight_N:.1f} N, T = {sol.lift_time_s:.2f} s")
    return save_figure(fig, path)


def joint_angles(sol: Solution, path: Path) -> Path:
    tr = sol.trajectories
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for dof in sol.strength_dofs:
        ax.plot(tr["time"], np.degrees(tr["q"][:, sol.joint_names.index(dof)]), label=dof)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("angle [deg]")
    ax.legend(fontsize=8, ncol=2)
    ax.grid(alpha=0.3)
    return save_figure(fig, path)


def torques(sol: Solution, path: Path) -> Path:
    tr = sol.trajectories
    dofs = sol.strength_dofs
    fig, axes = plt.subplots(2, (len(dofs) + 1) // 2, figsize=(14, 6), sharex=True)
    for ax, (j, dof) in zip(axes.ravel(), enumerate(dofs), strict=False):
        ax.plot(tr["time"], tr["tau"][:, sol.joint_names.index(dof)], label="torque")
        ax.plot(tr["time"], tr["tau_upper"][:, j], "--", color="tab:red", label="limits")
        ax.plot(tr["time"], tr["tau_lower"][:, j], "--", color="tab:red")
        ax.set_title(dof, fontsize=9)
        ax.grid(alpha=0.3)
    for ax in axes.ravel()[len(dofs):]:
        ax.axis("off")
    axes.ravel()[0].legend(fontsize=8)
    fig.supxlabel("time [s]")
    fig.supylabel("torque [N·m]")
    return save_figure(fig, path)


def grf_cop(sol: Solution, subject: Subject, path: Path) -> Path:
    tr = sol.trajectories
    model = load_model(sol.model, subject).model
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    heel, toe = (data.oMf[model.getFrameId(n)].translation[0] for n in ("heel", "toe"))
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    a1.plot(tr["time"], tr["grf"][:, 1], label="vertical")
    a1.plot(tr["time"], tr["grf"][:, 0], label="horizontal")
    a1.axhline(subject.weight_N, color="0.5", ls=":", label="body weight")
    a1.set_ylabel("ground reaction [N]")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    a2.plot(tr["time"], -tr["moment_y"][:, 0] / tr["grf"][:, 1], label="COP")
    a2.axhline(heel, color="tab:red", ls="--", label="heel / toe")
    a2.axhline(toe, color="tab:red", ls="--")
    a2.set_ylabel("COP x [m]")
    a2.set_xlabel("time [s]")
    a2.legend(fontsize=8)
    a2.grid(alpha=0.3)
    return save_figure(fig, path)


def experiment_comparison(sol: Solution, task: LiftTask, path: Path) -> Path | None:
    """Predicted against measured joint angles, with the RMS error per joint; None without measured data."""
    from liftpin.experiment import measured_angles, rms_errors_deg

    measured = measured_angles(task, sol.strength_dofs)
    if measured is None:
        return None
    s_meas, angles = measured
    rms = rms_errors_deg(sol, task)
    tr = sol.trajectories
    fig, axes = plt.subplots(1, len(angles), figsize=(3.2 * len(angles), 3.4), squeeze=False)
    for ax, (joint, values) in zip(axes[0], angles.items(), strict=True):
        ax.plot(tr["time"] / tr["time"][-1] * 100, np.degrees(tr["q"][:, sol.joint_names.index(joint)]),
                label="predicted")
        ax.plot(s_meas * 100, np.degrees(values), "k--", label="measured")
        ax.set_title(f"{joint}\nRMS {rms[joint]:.1f} deg", fontsize=9)
        ax.set_xlabel("% of lift")
        ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("angle [deg]")
    axes[0, 0].legend(fontsize=8)
    return save_figure(fig, path)


def all_plots(sol: Solution, task: LiftTask, subject: Subject, out: Path) -> dict[str, Path]:
    out.mkdir(parents=True, exist_ok=True)
    comparison = experiment_comparison(sol, task, out / "experiment.png")
    extra = {"experiment": comparison} if comparison else {}
    return {**extra,
        "snapshots": snapshots(sol, task, subject, out / "snapshots.png"),
        "joint_angles": joint_angles(sol, out / "joint_angles.png"),
        "torques": torques(sol, out / "torques.png"),
        "grf_cop": grf_cop(sol, subject, out / "grf_cop.png"),
    }
