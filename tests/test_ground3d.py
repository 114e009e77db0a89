"""Ground reaction of the two flavours agree: in a sagittally symmetric motion with equal hand loads and the even
split (``u = 0``), the spatial flavour's left and right foot wrenches are mirror images, their sum is the sagittal
flavour's ground reaction for the same motion, the floating-base equations hold exactly, and the L5/S1 loads
are the same."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from liftpin.model import load_model
from liftpin.problem.sagittal import Sagittal
from liftpin.problem.spatial import Spatial
from liftpin.solution import cop_and_free_moment
from liftpin.subject import reference_subject
from liftpin.task import task_from_dict

TASK = {"study": {"name": "g", "model": "full40"}, "start": {"box_x_m": 0.43, "box_bottom_z_m": 0.0254},
        "end": {"box_x_m": 0.64, "box_bottom_z_m": 1.0}, "table": {"edge_x_m": 0.625, "height_m": 1.0}}


def _flavours():
    subject = reference_subject()
    task = task_from_dict(TASK)
    return Sagittal(task, subject, load_model("sagittal10")), Spatial(task, subject, load_model("full40"))


def test_symmetric_motion_gives_mirror_feet_summing_to_2d(rng) -> None:
    f2, f3 = _flavours()
    z2, z3 = ca.SX.sym("z2", f2.nz_variables), ca.SX.sym("z3", f3.nz_variables)
    n2 = f2.quantities(z2)
    n3 = f3.quantities(z3)
    # the subject's numbers are parameters of the expressions (liftpin.problem.parameters): bind them
    full2 = ca.Function("full2", [z2], f2.params.bind(list(f2.coords.full(z2[:f2.n], z2[f2.n:2 * f2.n],
                                                                           z2[2 * f2.n:3 * f2.n]))))
    l5s1 = ("l5s1_moment", "l5s1_joint_compression", "l5s1_shear", "l5s1_compression")
    quant2 = ca.Function("q2", [z2], f2.params.bind([n2.contacts[0].wrench, n2.tau,
                                                     ca.vertcat(*[n2.extra[k] for k in l5s1])]))
    quant3 = ca.Function("q3", [z3], f3.params.bind([n3.contacts[0].wrench, n3.contacts[1].wrench,
                                                     n3.contacts[0].p_sole, n3.contacts[1].p_sole,
                                                     n3.extra["floating_base_residual"], n3.tau,
                                                     ca.vertcat(*[n3.extra[k] for k in l5s1])]))
    names2 = f2.joint_names
    weight = 200.0
    for _ in range(3):
        qi, qdi, qddi = (rng.uniform(-0.5, 0.5, f2.n) for _ in range(3))
        z2v = np.concatenate([qi, qdi, qddi, [weight, 1.0, 1.0]])  # T = 1 s: s-derivatives are time derivatives
        q2, v2, a2 = (np.array(x).ravel() for x in full2(z2v))
        state3 = []
        for arr in (q2, v2, a2):
            values = {}
            for j, name in enumerate(names2):
                if name.startswith("pelvis"):
                    values[name] = arr[j]
                elif name == "spine_flexion":
                    values["lumbar_flexion"] = arr[j]
                else:
                    values[f"{name}_r"] = values[f"{name}_l"] = arr[j]
            state3.append(np.array([values.get(name, 0.0) for name in f3.independent]))
        z3v = np.concatenate([*state3, np.zeros(6), [weight / 2, weight / 2, 1.0, 1.0]])
        w2, tau2, spine2 = (np.array(x).ravel() for x in quant2(z2v))
        wr, wl, pr, pl, residual, tau3, spine3 = (np.array(x).ravel() for x in quant3(z3v))
        # the same L5/S1 loads: the trunk above the lumbar joint carries the same wrench in both models
        np.testing.assert_allclose(spine3, spine2, rtol=1e-7, atol=1e-6)
        assert np.abs(residual).max() < 1e-8  # the floating-base equations hold exactly
        np.testing.assert_allclose(wr[[0, 2]], wl[[0, 2]], rtol=1e-9, atol=1e-8)  # sagittal forces equal
        np.testing.assert_allclose(wr[1], -wl[1], atol=1e-8)  # lateral forces mirror each other
        np.testing.assert_allclose(wr[0] + wl[0], w2[0], rtol=1e-9, atol=1e-8)
        np.testing.assert_allclose(wr[2] + wl[2], w2[2], rtol=1e-9, atol=1e-8)
        # summed moments about the world y axis (through the origin) equal the 2D one
        my3 = sum(w[4] + np.cross(p, w[:3])[1] for w, p in ((wr, pr), (wl, pl)))
        assert my3 == pytest.approx(w2[4], rel=1e-9, abs=1e-8)
        # and each sagittal joint torque of the 2D model is the sum of the two sides'
        for name in ("hip_flexion", "knee_flexion", "ankle_dorsiflexion"):
            both = sum(tau3[f3.v_index[f"{name}_{s}"]] for s in "rl")
            assert both == pytest.approx(tau2[f2.v_index[name]], rel=1e-7, abs=1e-6), name


def test_3d_trunk_is_as_strong_as_the_2d_spine_at_the_same_thorax_pelvis_angle(rng) -> None:
    """The trunk strength data are measured against the thorax-to-pelvis flexion (the 2D spine joint). The 3D
    model splits that angle into lumbar and thoracic flexion: both joints' limits equal the 2D spine's at the summed
    angle and velocity, however the flexion is split; a paired 2D joint (hip) is twice one 3D side."""
    f2, f3 = _flavours()
    z2, z3 = ca.SX.sym("z2", f2.nz_variables), ca.SX.sym("z3", f3.nz_variables)
    n2, n3 = f2.quantities(z2), f3.quantities(z3)
    trunk = ("lumbar_flexion", "thoracic_flexion")
    lim2 = ca.Function("l2", [z2], f2.params.bind([ca.vertcat(n2.tau_upper[d], n2.tau_lower[d])
                                                   for d in ("spine_flexion", "hip_flexion")]))
    lim3 = ca.Function("l3", [z3], f3.params.bind([ca.vertcat(n3.tau_upper[d], n3.tau_lower[d])
                                                   for d in (*trunk, "hip_flexion_r")]))
    i2 = {name: k for k, name in enumerate(f2.independent)}
    i3 = {name: k for k, name in enumerate(f3.independent)}
    for _ in range(4):
        spine, hip = rng.uniform(-0.3, 1.0), rng.uniform(-0.2, 1.5)
        spine_d, hip_d = rng.uniform(-2.0, 2.0, 2)
        share = rng.uniform(0.0, 1.0)  # the lumbar joint's share of the flexion (and of its velocity)
        q2, v2 = np.zeros(f2.n), np.zeros(f2.n)
        q2[[i2["spine_flexion"], i2["hip_flexion"]]] = spine, hip
        v2[[i2["spine_flexion"], i2["hip_flexion"]]] = spine_d, hip_d
        q3, v3 = np.zeros(f3.n), np.zeros(f3.n)
        rows = [i3["lumbar_flexion"], i3["thoracic_flexion"], i3["hip_flexion_r"]]
        q3[rows] = share * spine, (1 - share) * spine, hip
        v3[rows] = share * spine_d, (1 - share) * spine_d, hip_d
        # T = 1 s: the s-derivatives are time derivatives
        spine2, hip2 = (np.array(x).ravel() for x in lim2(np.concatenate([q2, v2, np.zeros(f2.n), [0.0, 1.0, 1.0]])))
        lumbar3, thoracic3, hip3 = (np.array(x).ravel() for x in lim3(
            np.concatenate([q3, v3, np.zeros(f3.n), np.zeros(6), [0.0, 0.0, 1.0, 1.0]])))
        np.testing.assert_allclose(lumbar3, spine2, rtol=1e-12)
        np.testing.assert_allclose(thoracic3, spine2, rtol=1e-12)
        np.testing.assert_allclose(2.0 * hip3, hip2, rtol=1e-12)


@pytest.mark.parametrize("axis", ["bending", "rotation"])
def test_3d_trunk_bending_and_rotation_strength_at_the_summed_velocity(rng, axis) -> None:
    """Trunk lateral bending (Pan et al. 2025) and rotation (Stockdale 2011) strength are measured with the pelvis
    fixed, for the thorax moving relative to the pelvis: the lumbar and the thoracic joint about that axis both get
    the limits of the whole trunk's angle and velocity, so the limits do not depend on how the motion is split
    between them (and differ from those at the joint's own, smaller velocity)."""
    _, f3 = _flavours()
    z3 = ca.SX.sym("z3", f3.nz_variables)
    n3 = f3.quantities(z3)
    trunk = (f"lumbar_{axis}", f"thoracic_{axis}")
    lim3 = ca.Function("l3", [z3], f3.params.bind([ca.vertcat(n3.tau_upper[d], n3.tau_lower[d]) for d in trunk]))
    i3 = {name: k for k, name in enumerate(f3.independent)}
    rows = [i3[d] for d in trunk]

    def limits(angles, rates):
        q3, v3 = np.zeros(f3.n), np.zeros(f3.n)
        q3[rows], v3[rows] = angles, rates
        out = lim3(np.concatenate([q3, v3, np.zeros(f3.n), np.zeros(6), [0.0, 0.0, 1.0, 1.0]]))  # T = 1 s
        return [np.array(x).ravel() for x in out]

    for _ in range(4):
        angle, rate = rng.uniform(-0.15, 0.15), rng.choice([-1.0, 1.0]) * rng.uniform(0.5, 3.0)
        share = rng.uniform(0.1, 0.9)  # the lumbar joint's share of the motion
        whole = limits([angle, 0.0], [rate, 0.0])[0]  # all of it in the lumbar joint
        lumbar, thoracic = limits([share * angle, (1 - share) * angle], [share * rate, (1 - share) * rate])
        np.testing.assert_allclose(lumbar, whole, rtol=1e-12)
        np.testing.assert_allclose(thoracic, whole, rtol=1e-12)
        own = limits([0.0, 0.0], [share * rate, 0.0])[0]  # the lumbar joint's own velocity alone: stronger
        assert not np.allclose(own, whole, rtol=1e-3)


def test_hands_hold_the_box_in_balance_with_the_smallest_equal_couples(rng) -> None:
    """Each hand's force acts at its grip; with the couples the box adds, the hands hold the box in force and moment
    balance about its centre (the same total wrench as the whole load at the centre), the two couples are equal (the
    smallest that balance it), and in a symmetric static hold with equal loads they vanish up to the box centre's
    height above the grips (the hands do not carry the box cantilevered). In 2D the couple moves the force to the
    box centre."""
    f2, f3 = _flavours()
    z3 = ca.SX.sym("z3", f3.nz_variables)
    n3 = f3.quantities(z3)
    out = ca.Function("hands", [z3], f3.params.bind([n3.box["centre"], n3.grips["r"], n3.grips["l"],
                                                     n3.hand_forces["r"], n3.hand_forces["l"],
                                                     n3.hand_moments["r"], n3.hand_moments["l"]]))
    for symmetric in (False, True):
        q, v, a = (rng.uniform(-0.4, 0.4, f3.n) for _ in range(3))
        loads = rng.uniform(50.0, 120.0, 2)
        if symmetric:
            q[:] = 0.0
            v[:] = a[:] = 0.0
            loads[1] = loads[0]
        c, g_r, g_l, f_r, f_l, m_r, m_l = (np.array(x).ravel() for x in out(
            np.concatenate([q, v, a, np.zeros(6), loads, [1.0, 1.0]])))
        # the box's moment balance about its centre: the hands' forces at the grips and their couples
        np.testing.assert_allclose(np.cross(g_r - c, f_r) + np.cross(g_l - c, f_l) + m_r + m_l, 0.0, atol=1e-9)
        np.testing.assert_allclose(m_r, m_l, rtol=1e-12, atol=1e-12)
        assert np.linalg.norm(f_r + f_l) > 50.0
        if symmetric:  # vertical loads, the centre right above the grips' mid-point: no couple
            np.testing.assert_allclose(0.5 * (g_r + g_l)[:2], c[:2], atol=1e-9)
            np.testing.assert_allclose(m_r, 0.0, atol=1e-9)
    z2 = ca.SX.sym("z2", f2.nz_variables)
    n2 = f2.quantities(z2)
    out2 = ca.Function("hand", [z2], f2.params.bind([n2.box["centre"], n2.grips[""], n2.hand_forces[""],
                                                     n2.hand_moments[""]]))
    z2v = np.concatenate([rng.uniform(-0.4, 0.4, 3 * f2.n), [150.0, 1.0, 1.0]])
    c, g, f, m = (np.array(x).ravel() for x in out2(z2v))
    np.testing.assert_allclose(m, np.cross(c - g, f), rtol=1e-12, atol=1e-12)


def test_cop_and_free_moment_of_a_pure_force() -> None:
    """A force at a floor point (0.1, 0.02) given about the sole point (0, 0.09): COP recovered, free moment 0."""
    p_sole = np.array([[0.0, 0.09, 0.0]])  # on the floor: the COP comes out on the floor
    f = np.array([30.0, -5.0, 400.0])
    cop = np.array([0.1, 0.02, 0.0])
    moment = np.cross(cop - p_sole[0], f)
    c, free = cop_and_free_moment(np.concatenate([f, moment])[None, :], p_sole)
    np.testing.assert_allclose(c[0], cop, atol=1e-12)
    assert abs(float(free[0])) < 1e-9
