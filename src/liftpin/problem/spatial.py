"""The spatial flavour (``full40``): per-foot contact wrenches, both consistent with the motion at every instant.

The six global DOFs of the pelvis are spline joints like the others (both MTP joints are held at 0: feet flat);
the feet are held on their standing places by inequality constraints (±2 mm, :mod:`.constraints.feet`).

Ground reaction: with both feet down the six floating-base equations fix the *total* floor wrench but not its
distribution. The distribution is a spline (6 channels ``u``: force [N] and moment [N·m], world axes, about the
mid-point ``c`` of the two sole points), and the total ``(F, M_c)`` is the wrench the world must exert on the
whole body for the motion and the hand loads (the recursion's root wrench without foot loads), at each instant:

    right foot: (F/2 + u_F, M_c/2 + u_M),   left foot: (F/2 - u_F, M_c/2 - u_M)   (about c)

each then moved to its own sole point. So the floating-base equations hold at every instant, the foot wrenches
have a meaning between nodes (what the between-node check tests is what the export writes), and ``u = 0`` is the
symmetric split.
"""

from __future__ import annotations

import casadi as ca

from liftpin.dynamics import symbolic_dynamics
from liftpin.dynamics.kinematics import frame_classical_acceleration, frame_placement, frame_velocity
from liftpin.model import LoadedModel
from liftpin.problem.box_load import centre_above_grip
from liftpin.problem.flavour import Contact, Flavour, NodeQuantities, l5s1_loads
from liftpin.strength import mtp_flexor_strength
from liftpin.strength.model import NO_STRENGTH_DATA
from liftpin.subject import Subject
from liftpin.task import LiftTask

ROOT_3D = ("pelvis_tx", "pelvis_ty", "pelvis_tz", "pelvis_tilt", "pelvis_list", "pelvis_rotation")
FRAMES_3D = ("grip_r", "grip_l", "sole_r", "sole_l")
HELD_ZERO = ("mtp_extension_r", "mtp_extension_l")
SIDES = ("r", "l")


class Spatial(Flavour):
    """The 3D lift model of ``task`` on ``full40`` for ``subject``."""

    kind = "spatial"
    n_channels = 6
    channel_names = ["split_fx", "split_fy", "split_fz", "split_mx", "split_my", "split_mz"]
    hand_labels = ["r", "l"]
    constraint_names = ("strength", "contact", "feet", "hands", "collision", "posture", "experiment_grf")
    refused_options = {
        "feet.stance_width_m": "the feet stand below the hip joint centres of the generated skeleton "
                               "(a different stance is not modelled yet)",
    }

    # The trunk strength data (flexion/extension and lateral bending: Pan et al. 2025, seated with the pelvis fixed;
    # Millard's lumbar shape, whose lumbar joint joins pelvis and thorax; rotation: Stockdale 2011, pelvis fixed)
    # are measured for the thorax moving relative to the pelvis: the 2D spine joint, which this model splits into
    # a lumbar and a thoracic joint about each axis. Both joints' strength about an axis is therefore evaluated at
    # their summed angle and velocity about it (flexion: as the 2D spine's at the same posture; bending and
    # rotation, isometric peaks with a Hill curve: at the summed velocity).
    strength_angle_of = {f"{level}_{axis}": (f"lumbar_{axis}", f"thoracic_{axis}")
                         for axis in ("flexion", "bending", "rotation") for level in ("lumbar", "thoracic")}

    descriptions = {"back_muscle_model": (
        "single equivalent erector spinae muscle parallel to the trunk axis with a 0.05 m moment arm; compression = "
        "muscle force + joint reaction along the trunk axis at the lumbar joint (L5/S1); static = same posture and "
        "box weight with zero velocity and acceleration")}

    def __init__(self, task: LiftTask, subject: Subject, loaded: LoadedModel, shared: bool = True) -> None:
        super().__init__(task, subject, loaded, shared)
        self.dyn = symbolic_dynamics(loaded.model, list(FRAMES_3D), params=self.params if shared else None)
        self.independent = [n for n in self.joint_names if n not in HELD_ZERO]
        self.strength = self.strength_models(lambda name: 1.0)
        self.stand = {name: self.standing(name) for name in self.stand_numeric}
        foot = next(b for b in loaded.skeleton.bodies if b.name == "foot_r")
        self.foot_half_width = self.params.scalar("foot_half_width", 0.5 * float(foot.visuals[0].size[1]))
        self.root_rows = [self.v_index[r] for r in ROOT_3D]
        # toe-flexor torque of one foot [N·m]: isometric MTP flexor strength, Goldmann & Brueggemann (2012)
        # J Anat 221:187, 6.3 ± 2.6 N·m at MPJ 0° (foot flat), mean + z·SD
        self.toe_strength_Nm = self.params.scalar("toe_strength_Nm", mtp_flexor_strength(subject, factor=1.0))

    def strength_kinds(self) -> dict[str, str]:
        out = {}
        for name in self.joint_names:
            kind = name.removesuffix("_r").removesuffix("_l")
            if name not in ROOT_3D and kind not in NO_STRENGTH_DATA:
                out[name] = kind
        return out

    def q_full(self, q_ind: ca.SX) -> ca.SX:
        entries = [ca.SX(0)] * self.loaded.model.nq
        for k, name in enumerate(self.independent):
            entries[self.q_index[name]] = q_ind[k]
        return ca.vertcat(*entries)

    def box_centre_of(self, q: ca.SX) -> ca.SX:
        tree = self.dyn.tree
        fp = tree.forward(q)
        grips = [frame_placement(tree, fp, tree.frame_id(f"grip_{s}"))[1] for s in SIDES]
        return 0.5 * (grips[0] + grips[1]) + ca.DM([0.0, 0.0, centre_above_grip(self.task.box)])

    def quantities(self, z: ca.SX, static: bool = False) -> NodeQuantities:
        qi, qdi, qddi, split, loads, duration, c_eff = self.split(z)
        if static:
            qdi, qddi = ca.SX.zeros(self.n), ca.SX.zeros(self.n)
        q, v, a = self.q_full(qi), self.q_full(qdi / duration), self.q_full(qddi / duration**2)
        tree = self.dyn.tree
        fp = tree.forward(q, v, a)
        grips, vel, acc = {}, {}, {}
        for side in SIDES:
            fid = tree.frame_id(f"grip_{side}")
            grips[side] = frame_placement(tree, fp, fid)[1]
            vel[side] = frame_velocity(tree, fp, fid)[0]
            acc[side] = frame_classical_acceleration(tree, fp, fid)[0]
        centre = 0.5 * (grips["r"] + grips["l"]) + ca.DM([0, 0, centre_above_grip(self.task.box)])
        a_centre = 0.5 * (acc["r"] + acc["l"])
        forces = {side: self.hand_force(loads[k], a_centre) for k, side in enumerate(SIDES)}
        couples = self.hand_moments(centre, grips, forces)  # each hand's force at its grip, plus its couple
        hand_wrenches = [ca.vertcat(forces[s], couples[s]) for s in SIDES]
        p_sole = {s: self.position(fp, f"sole_{s}") for s in SIDES}
        mid = 0.5 * (p_sole["r"] + p_sole["l"])
        w_sym = ca.SX.sym("w_feet", 12)  # each foot's wrench about its sole point (world axes)
        tau_w, forces_w, _ = self.dyn.inverse_dynamics(q, v, a, ca.horzcat(*hand_wrenches, w_sym[0:6], w_sym[6:12]))
        # without foot wrenches, the wrench the world must exert on the whole tree (world frame, about the origin)
        # is the floor's total: force and moment, moved to the mid-point of the soles
        total = ca.substitute(ca.vertcat(*forces_w[0]), w_sym, ca.DM.zeros(12))
        force_total, moment_mid = total[0:3], total[3:6] - ca.cross(mid, total[0:3])
        feet = []
        for sign, side in ((1, "r"), (-1, "l")):
            force = force_total / 2 + sign * split[0:3]
            moment = moment_mid / 2 + sign * split[3:6]
            feet.append(ca.vertcat(force, moment + ca.cross(mid - p_sole[side], force)))
        w_feet = ca.vertcat(*feet)
        lumbar = forces_w[self.loaded.model.getJointId("lumbar_rotation")]  # on the trunk above L5/S1 (its frame)
        tau, f_lumbar, m_lumbar = ca.substitute([tau_w, *lumbar], [w_sym], [w_feet])
        w_r, w_l = w_feet[0:6], w_feet[6:12]
        residual = ca.vertcat(*[tau[r] for r in self.root_rows])
        wrench = {"r": w_r, "l": w_l}
        upper, lower, effort = self.strength_and_effort(q, v, tau)
        contacts = []
        r_sole = {s: frame_placement(tree, fp, tree.frame_id(f"sole_{s}"))[0] for s in SIDES}
        for side in SIDES:
            sole = self.stand[f"sole_{side}"]
            # offsets along the foot's own x axis (the standing foot's axes are the world's); the rows measure the
            # COP in the foot's axes, so a foot turned or tilted within its ±2 mm band keeps its own rectangle
            contacts.append(Contact(side, wrench[side], p_sole[side], self.stand[f"heel_{side}"][0] - sole[0],
                                    self.stand[f"toe_{side}"][0] - sole[0], self.foot_half_width, False,
                                    self.stand[f"mtp_{side}"][0] - sole[0], self.toe_strength_Nm,
                                    axes=r_sole[side]))
        points = []
        for side in SIDES:
            points += self.leg_points(fp, f"_{side}", f"thigh_{side}")
        shoulder = 0.5 * (self.position(fp, "shoulder_flexion_r") + self.position(fp, "shoulder_flexion_l"))
        points += self.trunk_points(fp, None, shoulder)
        nq = NodeQuantities(
            z=z, q=q, v=v, a=a, channels=split, loads=loads, duration=duration, c_effort=c_eff, tau=tau,
            tau_upper=upper, tau_lower=lower, effort=effort, grips=grips, box=self.box_of(centre, a_centre),
            hand_forces=forces, hand_moments=couples, contacts=contacts, body_points=points,
            trunk_inclination=self.trunk_inclination(fp),
        )
        mid_hip = 0.5 * (self.position(fp, "hip_flexion_r") + self.position(fp, "hip_flexion_l"))
        nq.body_capsules = [cap for side in SIDES for cap in self.leg_capsules(fp, f"_{side}", f"thigh_{side}")]
        nq.body_capsules += self.trunk_capsules(fp, mid_hip)
        nq.extra = {"box_velocity": 0.5 * (vel["r"] + vel["l"]), "floating_base_residual": residual,
                    **l5s1_loads(f_lumbar, m_lumbar)}
        nq.extra.update({f"R_sole_{s}": r_sole[s] for s in SIDES})
        return nq
