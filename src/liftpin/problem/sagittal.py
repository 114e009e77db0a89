"""The sagittal flavour (``sagittal5``, ``sagittal10``): feet eliminated, ground reaction solved from the motion.

- ``sagittal10``: the foot is flat and fixed, so the three global DOFs are eliminated
  (:mod:`liftpin.problem.coordinates`) and the sole wrench (Fx, Fz, My) that cancels their generalized forces is
  solved exactly at each instant (:func:`liftpin.problem.ground.floating_2d`).
- ``sagittal5``: the feet are welded to the floor; the floor's wrench is what the world transmits to the moving
  bodies plus the feet's weight (:func:`liftpin.problem.ground.fixed_2d`).

One contact (``label`` "": both feet together) and one grip (both hands). Paired joints have doubled strength.
L5/S1 loads are reported (``extra``): moment (flexion +) [N·m], joint compression and shear along/across the
trunk axis [N], and the compression with a single equivalent extensor muscle.
"""

from __future__ import annotations

import casadi as ca

from liftpin.dynamics import symbolic_dynamics
from liftpin.dynamics.kinematics import frame_classical_acceleration, frame_placement, frame_velocity
from liftpin.model import LoadedModel
from liftpin.problem.box_load import centre_above_grip
from liftpin.problem.coordinates import Coordinates
from liftpin.problem.flavour import ERECTOR_SPINAE_MOMENT_ARM_M, Contact, Flavour, NodeQuantities, l5s1_loads
from liftpin.problem.ground import fixed_2d, floating_2d
from liftpin.strength import joint_strength, mtp_flexor_strength
from liftpin.strength.model import SeriesStrength
from liftpin.subject import Subject
from liftpin.task import LiftTask

STRENGTH_DOFS = ("spine_flexion", "shoulder_flexion", "elbow_flexion", "hip_flexion", "knee_flexion",
                 "ankle_dorsiflexion", "mtp_extension")
PAIRED = ("shoulder_flexion", "elbow_flexion", "hip_flexion", "knee_flexion", "ankle_dorsiflexion", "mtp_extension")


class Sagittal(Flavour):
    """The 2D lift model of ``task`` on ``loaded`` (``sagittal5`` or ``sagittal10``) for ``subject``."""

    kind = "sagittal"
    n_channels = 0
    channel_names: list[str] = []
    hand_labels = [""]
    constraint_names = ("strength", "contact", "collision", "posture", "experiment_grf")
    refused_options = {
        "feet.stance_width_m": "a sagittal model has no stance width (both feet are one contact)",
    }

    descriptions = {"back_muscle_model": (
        "single equivalent erector spinae muscle parallel to the trunk axis with a "
        f"{ERECTOR_SPINAE_MOMENT_ARM_M} m moment arm; compression = muscle force + joint reaction along the trunk "
        "axis at L5/S1; static = same posture and box weight with zero velocity and acceleration")}

    def __init__(self, task: LiftTask, subject: Subject, loaded: LoadedModel, shared: bool = True) -> None:
        super().__init__(task, subject, loaded, shared)
        self.floating = self.name == "sagittal10"
        self.dyn = symbolic_dynamics(loaded.model, ["grip", "sole"] if self.floating else ["grip"],
                                     params=self.params if shared else None)
        self.coords = Coordinates(self.dyn, self.name)
        self.independent = list(self.coords.independent)
        self.strength = self.strength_models(lambda name: 2.0 if name in PAIRED else 1.0)
        if self.name == "sagittal5":  # the trunk-thigh joint: hip (both sides) in series with the lumbar spine
            constant = task.objective.strength == "constant"
            spine = self.strength_parameters("spine_flexion", joint_strength("spine_flexion", subject, 1.0, constant))
            self.strength["hip_flexion"] = SeriesStrength("hip_flexion", self.strength["hip_flexion"], spine)
        stand = self.stand_numeric
        self.heel_x = self.params.scalar("standing.heel_x", stand["heel"][0])
        self.toe_x = self.params.scalar("standing.toe_x", stand["toe"][0])
        self.mtp_x = self.params.scalar("standing.mtp_x", self.mtp_x_standing())
        # toe-flexor torque of both feet together [N·m]: 2 x one foot's isometric MTP flexor strength, Goldmann &
        # Brueggemann (2012) J Anat 221:187, 6.3 ± 2.6 N·m at MPJ 0° (foot flat), mean + z·SD
        self.toe_strength_Nm = self.params.scalar("toe_strength_Nm", mtp_flexor_strength(subject, factor=2.0))

    def strength_kinds(self) -> dict[str, str]:
        return {dof: dof for dof in STRENGTH_DOFS if dof in self.v_index}

    def q_full(self, q_ind: ca.SX) -> ca.SX:
        return self.coords.q_of(q_ind)

    def box_centre_of(self, q: ca.SX) -> ca.SX:
        p_grip = self.dyn.frame_placement("grip")(q)[0]
        return p_grip + ca.DM([0.0, 0.0, centre_above_grip(self.task.box)])

    def quantities(self, z: ca.SX, static: bool = False) -> NodeQuantities:
        """All node quantities of ``z``; ``static`` zeroes velocities and accelerations."""
        qi, qdi, qddi, channels, loads, duration, c_eff = self.split(z)
        if static:
            qdi, qddi = ca.SX.zeros(self.n), ca.SX.zeros(self.n)
        q, v, a = self.coords.full(qi, qdi / duration, qddi / duration**2)
        tree = self.dyn.tree
        fp = tree.forward(q, v, a)  # one kinematic sweep serves every frame (accelerations without gravity)
        grip = tree.frame_id("grip")
        _, p_grip = frame_placement(tree, fp, grip)
        v_grip, _ = frame_velocity(tree, fp, grip)
        a_grip, _ = frame_classical_acceleration(tree, fp, grip)
        centre = p_grip + ca.DM([0.0, 0.0, centre_above_grip(self.task.box)])
        force = self.hand_force(loads[0], a_grip)
        couple = self.hand_moments(centre, {"": p_grip}, {"": force})[""]  # the force moved to the box centre
        box_wrench = ca.vertcat(force, couple)  # about the grip point
        dyn2 = floating_2d(self.dyn, q, v, a, box_wrench) if self.floating else fixed_2d(self.dyn, q, v, a,
                                                                                          box_wrench)
        upper, lower, effort = self.strength_and_effort(q, v, dyn2.tau)
        fx, fz = dyn2.grf[0], dyn2.grf[1]
        # the planar contact: force and moment about the world origin (on the floor under the ankles)
        contact = Contact("", ca.vertcat(fx, 0, fz, 0, dyn2.moment_y, 0), ca.DM.zeros(3), self.heel_x, self.toe_x,
                          0.0, True, self.mtp_x, self.toe_strength_Nm)
        hip = self.position(fp, "hip_flexion")
        points = self.leg_points(fp, "", "thigh") + self.trunk_points(fp, hip, self.position(fp, "shoulder_flexion"))
        nq = NodeQuantities(
            z=z, q=q, v=v, a=a, channels=channels, loads=loads, duration=duration, c_effort=c_eff, tau=dyn2.tau,
            tau_upper=upper, tau_lower=lower, effort=effort, grips={"": p_grip},
            box=self.box_of(centre, a_grip), hand_forces={"": force},
            hand_moments={"": couple}, contacts=[contact], body_points=points,
            trunk_inclination=self.trunk_inclination(fp),
        )
        nq.body_capsules = self.leg_capsules(fp, "", "thigh") + self.trunk_capsules(fp, hip)
        nq.extra = {"box_velocity": v_grip, "p_midhip": hip, **self._l5s1(dyn2)}
        return nq

    def _l5s1(self, dyn2) -> dict[str, ca.SX]:
        """L5/S1 moment [N·m] (flexion +), joint compression and shear [N] along/across the trunk axis, and the
        compression with the single-equivalent extensor muscle (moment arm :data:`ERECTOR_SPINAE_MOMENT_ARM_M`)."""
        model = self.loaded.model
        if self.name == "sagittal10":
            f_lin, f_ang = dyn2.joint_forces[model.getJointId("spine_flexion")]
        else:  # the cut lies inside the rigid trunk: remove the pelvis part's inertial wrench from the hip wrench
            from liftpin.dynamics.spatial import cross_force, inertia_times

            jid = model.getJointId("hip_flexion")
            f_lin, f_ang = dyn2.joint_forces[jid]
            pelvis = next(b for b in self.loaded.skeleton.bodies if b.name == "pelvis")
            ixx, iyy, izz, ixy, ixz, iyz = pelvis.inertia
            par = self.params
            inertia = par.symmetric("pelvis_part.inertia", [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
            mass, com = par.scalar("pelvis_part.mass", pelvis.mass), par.vector("pelvis_part.com", pelvis.com)
            vel, acc = dyn2.forward.velocity[jid], dyn2.forward.acceleration[jid]
            ia = inertia_times(mass, com, inertia, acc)
            bias = cross_force(vel, inertia_times(mass, com, inertia, vel))
            f_lin = f_lin - ia[0] - bias[0]
            lpt = self.loaded.skeleton.joints[[j.child for j in self.loaded.skeleton.joints].index("abdomen")]
            f_ang = f_ang - ia[1] - bias[1] - ca.cross(par.vector("pelvis_part.l5s1", lpt.origin), f_lin)
        return l5s1_loads(f_lin, f_ang)
