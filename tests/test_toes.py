"""The toes carry the ground load ahead of the ball of the foot within the MTP flexor strength (issue 11 item 1).

Checked outside liftpin: the ground reaction is re-derived with Pinocchio's numeric RNEA from the motion written
to ``trajectories.csv`` (and from the spline states at the nodes), the ball of the foot is Pinocchio's ``mtp``
frame of the URDF, and the toe torque the floor needs, ``Fz·max(0, x_cop − x_mtp)``, is compared with the MTP
flexor limit, which is Goldmann & Brüggemann's (2012) 6.3 ± 2.6 N·m per foot at mean + z·SD, for both feet.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pinocchio as pin
import pytest

from liftpin.model import load_model
from liftpin.problem.lift_problem import LiftProblem
from liftpin.results import write_results
from liftpin.solve import predict
from liftpin.strength import mtp_flexor_strength
from liftpin.subject import GRAVITY_M_S2, reference_subject
from liftpin.task import task_from_dict
from tests.tasks import small_2d_lift, solved_small_2d_lift

# Goldmann & Brueggemann (2012) J Anat 221:187, MPJ at 0° (foot flat): 6.3 ± 2.6 N·m per foot (typed here
# from the paper's abstract, not read from liftpin)
MTP_MEAN_NM, MTP_SD_NM = 6.3, 2.6
TASK = small_2d_lift("toes_small")


def toe_torque_needed(model: pin.Model, q: np.ndarray, v: np.ndarray, a: np.ndarray, weight_N: float,  # noqa: N803
                      box_centre: np.ndarray) -> tuple[float, float, float]:
    """``(Fz·max(0, x_cop − x_mtp) [N·m], Fz [N], x_cop [m])`` of one state of ``sagittal10``, by numeric
    Pinocchio: the sole wrench (Fx, Fz, My) that zeroes the generalized forces of the three global DOFs with the
    box load ``(W/g)(g − a_grip)`` at ``box_centre`` [3]."""
    data = model.createData()
    grip, sole, mtp = (model.getFrameId(f) for f in ("grip", "sole", "mtp"))
    pin.forwardKinematics(model, data, q, v, a)
    pin.updateFramePlacements(model, data)
    a_grip = pin.getFrameClassicalAcceleration(model, data, grip, pin.LOCAL_WORLD_ALIGNED).linear
    f_box = weight_N / GRAVITY_M_S2 * (np.array([0.0, 0.0, -GRAVITY_M_S2]) - a_grip)

    def tau_with(joint: int, force_at_origin: pin.Force) -> np.ndarray:
        fext = [pin.Force.Zero() for _ in range(model.njoints)]
        fext[joint] = data.oMi[joint].actInv(force_at_origin)
        return pin.rnea(model, data, q, v, a, fext)

    j_grip, j_sole = model.frames[grip].parentJoint, model.frames[sole].parentJoint
    tau_box = tau_with(j_grip, pin.Force(f_box, np.cross(box_centre, f_box)))
    tau_free = pin.rnea(model, data, q, v, a)
    units = (pin.Force(np.array([1.0, 0, 0]), np.zeros(3)), pin.Force(np.array([0, 0, 1.0]), np.zeros(3)),
             pin.Force(np.zeros(3), np.array([0, 1.0, 0])))
    root = [model.joints[model.getJointId(n)].idx_v for n in ("pelvis_tx", "pelvis_tz", "pelvis_tilt")]
    jac = np.array([(tau_with(j_sole, u) - tau_free)[root] for u in units]).T
    fx, fz, my = np.linalg.solve(jac, -tau_box[root])  # about the world origin, on the floor under the ankles
    x_cop = -my / fz
    x_mtp = data.oMf[mtp].translation[0]
    return fz * max(0.0, x_cop - x_mtp), fz, x_cop


@pytest.fixture(scope="module")
def small_prediction(tmp_path_factory):
    task, sol = solved_small_2d_lift()
    out = tmp_path_factory.mktemp("toes")
    write_results(sol, task, out)
    return task, sol, out


def _csv_states(model: pin.Model, table: pd.DataFrame) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    names = list(model.names[1:])
    linear = ("pelvis_tx", "pelvis_tz")

    def col(prefix: str, k: int) -> np.ndarray:
        return np.array([table[f"{prefix}_{n}"][k] if n in linear else np.radians(table[f"{prefix}_{n}"][k])
                         for n in names])

    return [(col("q", k), col("qd", k), col("qdd", k)) for k in range(len(table))]


def test_mtp_flexor_limit_is_the_cited_strength_of_both_feet() -> None:
    subject = reference_subject()
    expected = 2 * (MTP_MEAN_NM + subject.strength_z * MTP_SD_NM)  # both feet in the sagittal model
    assert mtp_flexor_strength(subject, factor=2.0) == pytest.approx(expected, rel=1e-12)
    prob = LiftProblem(task_from_dict(TASK), subject)
    contact = prob.quantities.contacts[0]
    num = prob.flavour.params.number  # the subject's numbers are parameters of the node function
    assert num(contact.toe_strength_Nm) == pytest.approx(expected, rel=1e-12)
    assert num(contact.heel_dx) < 0 < num(contact.mtp_dx) < num(contact.toe_dx)  # ball between heel and toe tip


def test_toes_never_carry_more_than_mtp_strength_at_any_sample_or_node(small_prediction) -> None:
    """Fz·max(0, x_cop − x_mtp) ≤ |τ_mtp limit| on the 101 samples of trajectories.csv and at every node and check
    sample (16 per node interval): the row holds 1e-6 of body weight × 1 m (8e-4 N·m) inside the limit at the
    nodes and none beyond it between them; the csv's 8 significant digits allow 1e-4 N·m of round-off (Fz 1.5 kN
    times a 3e-8 m COP digit). And the limit binds, so the check is not vacuous."""
    task, sol, out = small_prediction
    assert sol.success, sol.summary()
    subject = reference_subject()
    csv_digits = 1e-4  # [N·m] round-off of the csv's 8 significant digits
    limit = 2 * (MTP_MEAN_NM + subject.strength_z * MTP_SD_NM)  # [N·m], both feet
    model = pin.buildModelFromUrdf(str(_urdf_of(subject, "sagittal10", out)))
    table = pd.read_csv(out / "trajectories.csv")
    assert len(table) == 101
    np.testing.assert_allclose(np.abs(table["tau_lower_mtp_extension"]), limit, rtol=1e-6)
    needed = []
    for k, (q, v, a) in enumerate(_csv_states(model, table)):
        centre = np.array([table["box_x_m"][k], 0.0, table["box_z_m"][k]])
        need, fz, x_cop = toe_torque_needed(model, q, v, a, sol.weight_N, centre)
        # the csv's own ground reaction agrees with the numeric one (5e-4 N: the csv's 8 digits)
        assert fz == pytest.approx(table["grf_z_N"][k], abs=5e-3)
        assert x_cop == pytest.approx(table["cop_x_m"][k], abs=1e-6)
        needed.append(need)
    needed = np.array(needed)
    assert needed.max() <= limit + csv_digits, f"toe torque {needed.max():.4f} N·m above the limit {limit:.4f} N·m"
    assert needed.max() >= limit - 0.05 * limit, "the toe limit should bind for a maximum-weight lift"
    # nodes and the check grid, from the spline states of the solution
    s = np.union1d(sol.node_s, np.linspace(0.0, 1.0, 16 * (task.solver.n_nodes - 1) + 1))
    states = sol.sample(s)
    for k in range(len(s)):
        need, _, _ = toe_torque_needed(model, states["q"][k], states["v"][k], states["a"][k], sol.weight_N,
                                       states["box_centre"][k])
        assert need <= limit + 1e-6, f"s = {s[k]:.4f}: toe torque {need:.4f} N·m above {limit:.4f} N·m"


def test_toe_limit_lowers_the_maximum_weight(small_prediction) -> None:
    """Without the toe rows the same lift puts more toe torque on the floor than the toes have, and lifts more:
    the toes were carrying load for free."""
    task, sol, out = small_prediction
    free = dataclasses.replace(task, constraints=dataclasses.replace(task.constraints, disabled=("toe_strength",)))
    sol_free = predict(free)
    assert sol_free.success, sol_free.summary()
    assert sol_free.weight_N > sol.weight_N * 1.02
    subject = reference_subject()
    limit = 2 * (MTP_MEAN_NM + subject.strength_z * MTP_SD_NM)
    tr = sol_free.trajectories
    model = pin.buildModelFromUrdf(str(_urdf_of(subject, "sagittal10", out)))
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    mtp_x = data.oMf[model.getFrameId("mtp")].translation[0]
    fz, x_cop = tr["wrench_feet"][:, 2], -tr["wrench_feet"][:, 4] / tr["wrench_feet"][:, 2]
    assert np.max(fz * np.maximum(0.0, x_cop - mtp_x)) > 1.5 * limit


def _urdf_of(subject, model_name: str, out) -> object:
    """The URDF of ``model_name`` for ``subject``, written into ``out`` (Pinocchio reads it back itself)."""
    from liftpin.urdf import write_urdf

    path = out / f"{model_name}.urdf"
    if not path.exists():
        write_urdf(load_model(model_name, subject).skeleton, path)
    return path


def test_spatial_contacts_have_one_foot_of_toe_strength_each() -> None:
    """In 3D each foot has its own toe row with one foot's strength; the ball lies between heel and toe tip."""
    from pathlib import Path

    from liftpin.task import load_task

    task = load_task(Path(__file__).resolve().parents[1] / "pipelines" / "subject8_3d.toml")
    subject = reference_subject()
    prob = LiftProblem(task, subject)
    assert [n for n in prob.node_names if n.startswith("toe_strength")] == ["toe_strength[r]", "toe_strength[l]"]
    import casadi as ca
    import numpy as np

    fl = prob.flavour
    z0 = np.zeros(fl.nz_variables)
    z0[fl.nz_variables - 2] = 1.0  # T = 1 s; all joints at 0: the standing posture
    z0 = np.concatenate([z0, fl.params.values])
    num = fl.params.number
    for contact in prob.quantities.contacts:
        assert num(contact.toe_strength_Nm) == pytest.approx(MTP_MEAN_NM + subject.strength_z * MTP_SD_NM,
                                                             rel=1e-12)
        # 3D: the ball of the foot where the foot is (an expression of the motion), here standing
        mtp_dx = float(ca.Function("mtp", [fl.node_input(prob.quantities.z)], [contact.mtp_dx])(z0))
        assert num(contact.heel_dx) < 0 < mtp_dx < num(contact.toe_dx)
