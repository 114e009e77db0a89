"""Export a prediction (either flavour) to OpenSim: coordinates, ground reaction and hand loads, ExternalLoads, a
matching model and tool setups, in ``<out>/opensim/``. The solution is re-evaluated at ``rate_hz`` (100-2000 Hz, default
200; ⌈T·rate⌉ + 1 evenly spaced samples over [0, T]) from its spline, so the files carry the predicted motion exactly,
not an interpolation of the CSV.

Files (``<name>`` is the study name):

- ``<name>_coordinates.mot``: time [s] and every model coordinate, rotations in degrees (``inDegrees=yes``),
  translations in m, named as in ``<name>.osim``.
- ``<name>_grf.mot``: ``ground_force_v{x,y,z}`` [N], ``ground_force_p{x,y,z}`` [m] (centre of pressure on the
  floor), ``ground_torque_{x,y,z}`` [N·m] (free moment; zero in 2D), then ``box_force_v{x,y,z}`` [N],
  ``box_force_p{x,y,z}`` [m] and ``box_torque_{x,y,z}`` [N·m] (the box load on the hands: its force at the grip
  point, both flavours, and the couple that goes with it, ``Flavour.hand_moments``: in 2D the moment that moves
  the force to the box centre, in 3D each hand's equal share of the couple balancing the box). 3D: the
  same per foot (``ground_force_r_v*``, ``ground_force_r_p*``, ``ground_torque_r_*``, then ``_l_``) and per hand
  (``box_force_r_v*``, ``box_force_r_p*``, ``box_torque_r_*``, then ``_l_``); the foot wrenches are the
  solution's own at every sample (what the between-node check tested), not an interpolation. OpenSim ground
  frame: Y up, X forward, Z right; forces act *on* the body (the floor pushes up, the box pulls down).
- ``<name>_external_loads.xml``: the ExternalForces, each with force, point and torque columns: 2D two
  (``ground_reaction``, ``box_on_hands``), 3D four (``ground_reaction_r``/``_l``, ``box_on_hand_r``/``_l``);
  data file by relative path.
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
from liftpin.solution import TRANSLATIONS, Solution, cop_and_free_moment
from liftpin.subject import Subject
from liftpin.task import LiftTask

PAD_S = 0.25  # [s] of the static start (end) posture added before (after) the lift
MAX_RATE_HZ = 2000.0
STATIC_KEYS = ("v", "a", "box_velocity", "box_acceleration")  # zero in the padding (the lift starts at rest)


def _pad(tr: dict[str, np.ndarray], rate_hz: float) -> dict[str, np.ndarray]:
    """Extend every trajectory by :data:`PAD_S` of its first and last sample (the lift starts and ends at rest,
    so this is exact): OpenSim's quintic-spline fit of the coordinates then has its end effects outside [0, T]."""
    k = int(round(PAD_S * rate_hz))
    out = {}
    for key, value in tr.items():
        if key in ("time", "s"):
            dt = value[1] - value[0]
            before, after = value[0] - dt * np.arange(k, 0, -1), value[-1] + dt * np.arange(1, k + 1)
            out[key] = np.concatenate([before, value, after])
        else:
            head = np.repeat(value[:1], k, axis=0)
            tail = np.repeat(value[-1:], k, axis=0)
            if key in STATIC_KEYS:
                head, tail = np.zeros_like(head), np.zeros_like(tail)
            out[key] = np.concatenate([head, value, tail])
    return out


def export(sol: Solution, task: LiftTask, subject: Subject, out: Path, rate_hz: float = 200.0,
           target: str | None = None, target_model: Path | None = None) -> dict[str, Path]:
    """Write the OpenSim files of ``sol`` to ``out`` (``.../opensim``); a sealed solution raises.

    The files span [-0.25 s, T + 0.25 s] (the static start and end postures held), the tool setups [0, T].
    ``target``: also map the prediction onto a musculoskeletal model (``liftpin/data/targets``), scaled to
    the subject with OpenSim's ScaleTool (needs OpenSim).
    """
    if not (math.isfinite(rate_hz) and 100.0 <= rate_hz <= MAX_RATE_HZ):
        raise LiftpinError(f"export rate_hz = {rate_hz} is invalid: allowed [100, {MAX_RATE_HZ:g}] Hz")
    loaded = load_model(task.study.model, subject)
    duration = sol.lift_time_s
    n = int(math.ceil(duration * rate_hz)) + 1
    tr = _pad(sol.sample(n), (n - 1) / duration)
    n = len(tr["time"])
    model, skeleton = loaded.model, loaded.skeleton
    name = task.study.name
    out.mkdir(parents=True, exist_ok=True)
    time = tr["time"]
    coords = list(model.names[1:])
    angles = np.column_stack([
        tr["q"][:, model.joints[model.getJointId(c)].idx_q] * (1.0 if c in TRANSLATIONS else 180 / np.pi)
        for c in coords])
    paths = {"coordinates": write_mot(out / f"{name}_coordinates.mot", coords, time, angles, True,
                                      f"{name}_coordinates")}
    spatial = sol.flavour == "spatial"
    columns: dict[str, np.ndarray] = {}
    loads: list[Load] = []
    for c in sol.contacts:  # each floor wrench as a force at its centre of pressure plus the free moment
        pre = f"{c}_" if spatial else ""
        w = tr[f"wrench_{c}"]
        cop, free = cop_and_free_moment(w, tr[f"p_sole_{c}"])
        columns[f"ground_force_{pre}v"] = vec(w[:, 0:3])
        columns[f"ground_force_{pre}p"] = vec(cop)
        columns[f"ground_torque_{pre}"] = vec(np.column_stack([np.zeros(n), np.zeros(n), free]))
        loads.append(Load(f"ground_reaction{'_' + c if spatial else ''}",
                          body_of_frame(model, skeleton, f"heel{'_' + c if spatial else ''}"),
                          f"ground_force_{pre}v", f"ground_force_{pre}p", f"ground_torque_{pre}"))
    for h in sol.hands:  # each hand's share of the box load: its force at the grip, and its couple
        pre = f"{h}_" if spatial else ""
        columns[f"box_force_{pre}v"] = vec(tr[f"hand_force_{h}"])
        columns[f"box_force_{pre}p"] = vec(tr[f"grip_{h}"])
        columns[f"box_torque_{pre}"] = vec(tr[f"hand_moment_{h}"])
        loads.append(Load(f"box_on_hand{'_' + h if spatial else 's'}",
                          body_of_frame(model, skeleton, f"grip{'_' + h if spatial else ''}"),
                          f"box_force_{pre}v", f"box_force_{pre}p", f"box_torque_{pre}"))
    labels, data = [], []
    for prefix, values in columns.items():
        for k, axis in enumerate("xyz"):
            labels.append(f"{prefix}{axis}")
            data.append(values[:, k])
    paths["grf"] = write_mot(out / f"{name}_grf.mot", labels, time, np.column_stack(data), False, f"{name}_grf")
    paths["external_loads"] = write_external_loads(out / f"{name}_external_loads.xml", f"{name}_loads", loads,
                                                   paths["grf"].name)
    paths["model"] = write_osim(model, skeleton, out / f"{name}.osim", name)
    t0, t1 = 0.0, duration
    paths["id_setup"] = inverse_dynamics_setup(out / f"{name}_id_setup.xml", name, paths["model"].name,
                                               paths["coordinates"].name, paths["external_loads"].name, t0, t1)
    paths["so_setup"] = static_optimization_setup(out / f"{name}_so_setup.xml", name, paths["model"].name,
                                                  paths["coordinates"].name, paths["external_loads"].name, t0, t1)
    if not spatial and "pelvis_tx" in coords:  # feet fixed on the floor: also the same mechanism rooted at the foot
        import pinocchio as pin

        pdata = model.createData()
        pin.forwardKinematics(model, pdata, tr["q"][0])
        foot = body_of_frame(model, skeleton, "heel")
        foot_joint = model.frames[model.getFrameId("heel")].parentJoint
        paths["feet_rooted_model"] = write_osim(model, skeleton, out / f"{name}_feet_rooted.osim",
                                                f"{name}_feet_rooted", root=foot,
                                                root_location=vec(pdata.oMi[foot_joint].translation))
        paths["feet_rooted_id_setup"] = inverse_dynamics_setup(
            out / f"{name}_feet_rooted_id_setup.xml", f"{name}_feet_rooted", paths["feet_rooted_model"].name,
            paths["coordinates"].name, paths["external_loads"].name, t0, t1)
    # the predicted torques at the same samples, for comparison with OpenSim's inverse dynamics
    torques = np.column_stack([tr["tau"][:, model.joints[model.getJointId(c)].idx_v] for c in coords])
    paths["torques"] = write_mot(out / f"{name}_predicted_torques.sto",
                                 [f"{c}_{'force' if c in TRANSLATIONS else 'moment'}" for c in coords], time,
                                 torques, False, f"{name}_predicted_torques")
    if target and target != "liftpin":
        paths.update(_map_target(target, target_model, task, subject, coords, model, tr, columns, out, name,
                                  t0, t1))
    (out / "README.txt").write_text(__doc__ or "")
    (out / "export.json").write_text(json.dumps({k: p.name for k, p in paths.items()}, indent=2) + "\n")
    return paths


def _midhip(model, tr: dict) -> np.ndarray:
    """Midpoint of the hip joint centres [rows x 3], OpenSim axes [m]: 2D ``p_midhip``; 3D from the model."""
    if "p_midhip" in tr:
        return vec(np.array(tr["p_midhip"]))
    import pinocchio as pin

    data = model.createData()
    ids = [model.getJointId(f"hip_flexion_{s}") for s in ("r", "l")]
    out = []
    for q in tr["q"]:
        pin.forwardKinematics(model, data, q)
        out.append(0.5 * (data.oMi[ids[0]].translation + data.oMi[ids[1]].translation))
    return vec(np.array(out))


def _map_target(target: str, target_model: Path | None, task: LiftTask, subject: Subject, coords: list[str],
                model, tr: dict, columns: dict[str, np.ndarray], out: Path, name: str, t0: float,
                t1: float) -> dict[str, Path]:
    """The files of a musculoskeletal target model: the target scaled to the subject (ScaleTool setup and
    model), coordinates, loads, actuators, ID and SO setups, and the mapping report."""
    import shutil

    from liftpin import opensim_tools
    from liftpin.export.targets import (
        disable_contacts,
        load_target,
        map_coordinates,
        map_to_target,
        scale_factors,
        scale_pairs,
        scale_setup,
    )

    if target_model is None or not Path(target_model).is_file():
        raise LiftpinError(f"--target {target} needs the target model file (--model), got {target_model}")
    if not opensim_tools.available():
        raise LiftpinError(f"--target {target}: scaling the target to the subject needs OpenSim: "
                           "pip install 'liftpin[opensim]'")
    spec = load_target(target)
    if task.study.model not in spec.sources:
        raise LiftpinError(f"--target {target} maps predictions of {spec.sources}, not of {task.study.model}")
    generic = out / f"{name}_{target}_generic.osim"
    if Path(target_model).resolve() != generic.resolve():
        shutil.copyfile(target_model, generic)
    contacts_off = disable_contacts(generic)
    info = opensim_tools.run("model_info", model=str(generic.resolve()), pairs=scale_pairs(spec))
    if spec.models and info["name"] not in spec.models:
        raise LiftpinError(f"--model {target_model} is the OpenSim model {info['name']!r}; target {target} maps "
                           f"onto {spec.models}")
    scaled = out / f"{name}_{target}_scaled.osim"
    factors = scale_factors(spec, subject, info["distances"]) if spec.scale else {}
    setup = scale_setup(out / f"{name}_{target}_scale_setup.xml", generic.name, scaled.name, subject.mass_kg,
                        factors, 1000.0 * subject.stature_m)
    scale = opensim_tools.run("scale", setup=str(setup))
    # ScaleTool.run() returns false when the marker placer is off (no markers): the check is the model itself
    if not scaled.is_file() or abs(scale["mass"] - subject.mass_kg) > 1e-3 * subject.mass_kg:
        raise LiftpinError(f"OpenSim ScaleTool did not write {scaled.name} with the subject's mass "
                           f"{subject.mass_kg} kg (setup {setup}; got {scale.get('mass')})")
    info_scaled = opensim_tools.run("model_info", model=str(scaled.resolve()))
    q = np.column_stack([tr["q"][:, model.joints[model.getJointId(c)].idx_q] for c in coords])
    independent, _ = map_coordinates(spec, task.study.model, coords, q, info_scaled)
    dependent = opensim_tools.run("couplers", model=str(scaled.resolve()),
                                  values={k: v.tolist() for k, v in independent.items()})
    spatial = "ground_force_r_v" in columns
    if spatial:
        loads = dict(columns)
    else:
        loads = {"grf": columns["ground_force_v"], "cop": columns["ground_force_p"],
                 "box_force": columns["box_force_v"], "box_point": columns["box_force_p"],
                 "box_torque": columns["box_torque_"]}
    mapped = map_to_target(target, scaled, task.study.model, coords, tr["time"], q, _midhip(model, tr), loads, out,
                           name, info_scaled, dependent)
    mp = mapped["paths"]
    paths = {f"{target}_{k}": v for k, v in mp.items()}
    paths[f"{target}_model"] = scaled
    paths[f"{target}_generic_model"] = generic
    paths[f"{target}_scale_setup"] = setup
    paths[f"{target}_id_setup"] = inverse_dynamics_setup(
        out / f"{name}_{target}_id_setup.xml", f"{name}_{target}", scaled.name, mp["coordinates"].name,
        mp["external_loads"].name, t0, t1, results=f"id_{target}")
    paths[f"{target}_so_setup"] = static_optimization_setup(
        out / f"{name}_{target}_so_setup.xml", f"{name}_{target}", scaled.name, mp["coordinates"].name,
        mp["external_loads"].name, t0, t1, results=f"so_{target}", actuators=mp["actuators"].name)
    (out / f"{name}_{target}_mapping.json").write_text(json.dumps({
        "target": target, "source_model": task.study.model, "flavour": "3D" if spatial else "2D",
        "unmapped_target_coordinates": mapped["unmapped"], "liftpin_coordinates_not_used": mapped["dropped"],
        "out_of_range": mapped["out_of_range"], "spread_divisors": mapped["spread_divisors"],
        "dependent_coordinates": sorted(dependent), "contact_forces_switched_off": contacts_off,
        "scale_factors": factors, "generic_mass_kg": info["mass"], "scaled_mass_kg": scale["mass"],
        "subject_mass_kg": subject.mass_kg}, indent=2) + "\n")
    return paths
