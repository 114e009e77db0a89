"""Export a 2D prediction to OpenSim: coordinates, ground reaction and hand loads, ExternalLoads, a matching
model and tool setups, in ``<out>/opensim/``. The solution is re-evaluated at ``rate_hz`` (≥ 100 Hz) from its
spline, so the files carry the predicted motion exactly, not an interpolation of the CSV.

Files (``<name>`` is the study name):

- ``<name>_coordinates.mot``: time [s] and every model coordinate, rotations in degrees (``inDegrees=yes``),
  translations in m, named as in ``<name>.osim``.
- ``<name>_grf.mot``: ``ground_force_v{x,y,z}`` [N], ``ground_force_p{x,y,z}`` [m] (centre of pressure on the
  floor), ``ground_torque_{x,y,z}`` [N·m] (free moment; zero in 2D), then ``box_force_v{x,y,z}`` and
  ``box_force_p{x,y,z}`` (the box load on the hands, applied at the box centre). OpenSim ground frame: Y up,
  X forward, Z right; forces act *on* the body (the floor pushes up, the box pulls down).
- ``<name>_external_loads.xml``: the two ExternalForces (foot, hands), data file by relative path.
- ``<name>.osim``: bodies, joints, coordinate names and ranges of the skeleton (see :mod:`.osim_model`), with a
  CoordinateActuator per coordinate.
- ``<name>_feet_rooted.osim`` (models with a floating pelvis): the same bodies and coordinates rooted at the
  foot, welded to the floor where the foot stands (the pelvis coordinates are gone; the leg joints are reversed
  with negated axes, so every coordinate keeps its name, value and sign, and its generalized force is the same
  joint torque). For tools that need the feet fixed without a kinematic constraint (Moco, CMC).
  ``<name>_feet_rooted_id_setup.xml`` runs inverse dynamics on it with the same files.
- ``<name>_id_setup.xml``, ``<name>_so_setup.xml``: InverseDynamicsTool and AnalyzeTool/StaticOptimization,
  over the lift [0, T]; the data files also hold 0.25 s of the static start and end postures on either side.
- ``<name>_predicted_torques.sto``: liftpin's joint torques at the same samples (``<coord>_moment`` /
  ``<coord>_force``, as OpenSim names its inverse-dynamics columns), to compare with OpenSim's.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from liftpin.exceptions import LiftpinError
from liftpin.export.external_loads import Load, write_external_loads
from liftpin.export.frames import vec
from liftpin.export.mot import write_mot
from liftpin.export.osim_model import body_of_frame, write_osim
from liftpin.export.setups import inverse_dynamics_setup, static_optimization_setup
from liftpin.model import load_model
from liftpin.problem.box_load import centre_above_grip
from liftpin.problem.lift_problem import LiftProblem2D
from liftpin.solve import dense_trajectories
from liftpin.subject import GRAVITY_M_S2, Subject
from liftpin.task import LiftTask

TRANSLATIONS = ("pelvis_tx", "pelvis_ty", "pelvis_tz")


PAD_S = 0.25  # [s] of the static start (end) posture added before (after) the lift


def _pad(tr: dict[str, np.ndarray], rate_hz: float) -> dict[str, np.ndarray]:
    """Extend every trajectory by :data:`PAD_S` of its first and last sample (the lift starts and ends at rest,
    so this is exact): OpenSim's quintic-spline fit of the coordinates then has its end effects outside [0, T]."""
    k = int(round(PAD_S * rate_hz))
    out = {}
    for key, value in tr.items():
        if key == "time":
            dt = value[1] - value[0]
            before, after = value[0] - dt * np.arange(k, 0, -1), value[-1] + dt * np.arange(1, k + 1)
            out[key] = np.concatenate([before, value, after])
        else:
            head = np.repeat(value[:1], k, axis=0)
            tail = np.repeat(value[-1:], k, axis=0)
            if key in ("v", "a", "v_grip", "a_grip"):
                head, tail = np.zeros_like(head), np.zeros_like(tail)
            out[key] = np.concatenate([head, value, tail])
    return out


def export_2d(task: LiftTask, subject: Subject, x: np.ndarray, out: Path, rate_hz: float = 200.0,
              target: str | None = None, target_model: Path | None = None) -> dict[str, Path]:
    """Write the OpenSim files of the 2D solution ``x`` (decision vector) to ``out`` (``.../opensim``).

    The files span [-0.25 s, T + 0.25 s] (the static start and end postures held), the tool setups [0, T].
    """
    if rate_hz < 100:
        raise LiftpinError(f"export rate_hz = {rate_hz} is invalid: allowed >= 100 Hz")
    loaded = load_model(task.study.model, subject)
    prob = LiftProblem2D(task, subject, loaded)
    duration = float(x[prob.layout.t_index])
    n = int(math.ceil(duration * rate_hz)) + 1
    tr = _pad(dense_trajectories(prob, x, n), (n - 1) / duration)
    n = len(tr["time"])
    model = loaded.model
    name = task.study.name
    out.mkdir(parents=True, exist_ok=True)
    time = tr["time"]
    coords = list(model.names[1:])
    angles = np.column_stack([
        tr["q"][:, model.joints[model.getJointId(c)].idx_q] * (1.0 if c in TRANSLATIONS else 180 / np.pi)
        for c in coords])
    paths = {"coordinates": write_mot(out / f"{name}_coordinates.mot", coords, time, angles, True,
                                      f"{name}_coordinates")}
    # ground reaction at the centre of pressure, and the box load at the box centre, in OpenSim axes
    grf = np.column_stack([tr["grf"][:, 0], np.zeros(n), tr["grf"][:, 1]])
    cop = np.column_stack([-tr["moment_y"][:, 0] / tr["grf"][:, 1], np.zeros(n), np.zeros(n)])
    weight = float(x[prob.layout.w_index]) * 100.0
    mass_box = weight / GRAVITY_M_S2
    f_box = mass_box * (np.array([0.0, 0.0, -GRAVITY_M_S2]) - tr["a_grip"])
    p_box = tr["p_grip"] + np.array([0.0, 0.0, centre_above_grip(task.box)])
    columns = {
        "ground_force_v": vec(grf), "ground_force_p": vec(cop), "ground_torque_": np.zeros((n, 3)),
        "box_force_v": vec(f_box), "box_force_p": vec(p_box),
    }
    labels, data = [], []
    for prefix, values in columns.items():
        for k, axis in enumerate("xyz"):
            labels.append(f"{prefix}{axis}")
            data.append(values[:, k])
    paths["grf"] = write_mot(out / f"{name}_grf.mot", labels, time, np.column_stack(data), False, f"{name}_grf")
    skeleton = loaded.skeleton
    loads = [
        Load("ground_reaction", body_of_frame(model, skeleton, "heel"), "ground_force_v", "ground_force_p",
             "ground_torque_"),
        Load("box_on_hands", body_of_frame(model, skeleton, "grip"), "box_force_v", "box_force_p"),
    ]
    paths["external_loads"] = write_external_loads(out / f"{name}_external_loads.xml", f"{name}_loads", loads,
                                                   paths["grf"].name)
    paths["model"] = write_osim(model, skeleton, out / f"{name}.osim", name)
    t0, t1 = 0.0, duration
    paths["id_setup"] = inverse_dynamics_setup(out / f"{name}_id_setup.xml", name, paths["model"].name,
                                               paths["coordinates"].name, paths["external_loads"].name, t0, t1)
    paths["so_setup"] = static_optimization_setup(out / f"{name}_so_setup.xml", name, paths["model"].name,
                                                  paths["coordinates"].name, paths["external_loads"].name, t0, t1)
    if "pelvis_tx" in coords:  # feet fixed on the floor: also the same mechanism rooted at the foot
        import pinocchio as pin

        data = model.createData()
        pin.forwardKinematics(model, data, tr["q"][0])
        foot = body_of_frame(model, skeleton, "heel")
        foot_joint = model.frames[model.getFrameId("heel")].parentJoint
        paths["feet_rooted_model"] = write_osim(model, skeleton, out / f"{name}_feet_rooted.osim",
                                                f"{name}_feet_rooted", root=foot,
                                                root_location=vec(data.oMi[foot_joint].translation))
        paths["feet_rooted_id_setup"] = inverse_dynamics_setup(
            out / f"{name}_feet_rooted_id_setup.xml", f"{name}_feet_rooted", paths["feet_rooted_model"].name,
            paths["coordinates"].name, paths["external_loads"].name, t0, t1)
    # the predicted torques at the same samples, for comparison with OpenSim's inverse dynamics
    torques = np.column_stack([tr["tau"][:, model.joints[model.getJointId(c)].idx_v] for c in coords])
    paths["torques"] = write_mot(out / f"{name}_predicted_torques.sto",
                                 [f"{c}_{'force' if c in TRANSLATIONS else 'moment'}" for c in coords], time,
                                 torques, False, f"{name}_predicted_torques")
    if target and target != "liftpin":
        import shutil

        from liftpin.export.targets import map_to_target

        if target_model is None or not Path(target_model).is_file():
            raise LiftpinError(f"--target {target} needs the target model file (--model), got {target_model}")
        copied = out / Path(target_model).name
        if Path(target_model).resolve() != copied.resolve():
            shutil.copyfile(target_model, copied)
        p_midhip = np.array(tr["p_midhip"])
        mapped = map_to_target(target, copied, task.study.model, coords, time, np.column_stack(
            [tr["q"][:, model.joints[model.getJointId(c)].idx_q] for c in coords]), p_midhip,
            {"grf": vec(grf), "cop": vec(cop), "box_force": vec(f_box), "box_point": vec(p_box)}, out, name)
        mp = mapped["paths"]
        paths.update({f"{target}_{k}": v for k, v in mp.items()})
        paths[f"{target}_model"] = copied
        paths[f"{target}_so_setup"] = static_optimization_setup(
            out / f"{name}_{target}_so_setup.xml", f"{name}_{target}", copied.name, mp["coordinates"].name,
            mp["external_loads"].name, t0, t1, results=f"so_{target}", actuators=mp["actuators"].name)
        (out / f"{name}_{target}_mapping.json").write_text(json.dumps(
            {"unmapped_target_coordinates": mapped["unmapped"], "liftpin_coordinates_not_used": mapped["dropped"]},
            indent=2) + "\n")
    (out / "README.txt").write_text(__doc__ or "")
    (out / "export.json").write_text(json.dumps({k: p.name for k, p in paths.items()}, indent=2) + "\n")
    return paths
