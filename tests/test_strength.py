"""Strength model: signs, velocity ordering, percentile monotonicity, the published peaks, smoothness."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from liftpin.skeletons.ranges import range_rad
from liftpin.strength import DOF_EXERTIONS, joint_strength
from liftpin.strength.data import ANDERSON_2007
from liftpin.subject import GRAVITY_M_S2, Subject, reference_subject

Q, QD = ca.SX.sym("q"), ca.SX.sym("qd")


def _limits(dof: str, subject: Subject, factor: float = 1.0) -> ca.Function:
    up, lo = joint_strength(dof, subject, factor).limits(Q, QD)
    return ca.Function("lim", [Q, QD], [up, lo, ca.jacobian(ca.vertcat(up, lo), ca.vertcat(Q, QD))])


@pytest.mark.parametrize("dof", [d for d in DOF_EXERTIONS if d != "lumbar_flexion"])
def test_limits_bracket_zero_are_finite_and_smooth(dof: str) -> None:
    f = _limits(dof, reference_subject())
    lo_q, hi_q, _ = range_rad(dof)
    for q in np.linspace(lo_q - 0.3, hi_q + 0.3, 25):  # also outside the range: bounded, never sign-flipped
        for w in (-12.0, -2.0, -0.01, 0.0, 0.01, 2.0, 12.0):
            up, lo, jac = (np.array(x, dtype=float) for x in f(q, w))
            assert up > 0 > lo
            assert np.all(np.isfinite(jac))


@pytest.mark.parametrize("dof", ["hip_flexion", "knee_flexion", "elbow_flexion", "spine_flexion"])
def test_concentric_below_isometric_below_eccentric(dof: str) -> None:
    """Flexion capacity (upper limit) falls when the joint flexes (concentric) and rises when it extends."""
    f = _limits(dof, reference_subject())
    q = 0.5
    conc, iso, ecc = (float(f(q, w)[0]) for w in (2.0, 0.0, -2.0))
    assert conc < iso < ecc
    lo_conc, lo_iso, lo_ecc = (float(f(q, w)[1]) for w in (-2.0, 0.0, 2.0))  # extension: concentric is w < 0
    assert lo_conc > lo_iso > lo_ecc


def test_stronger_percentile_gives_higher_limits_and_pairing_doubles() -> None:
    ref = reference_subject()
    weak = Subject(**{**ref.to_dict(), "strength_z": -1.0})
    for dof in ("hip_flexion", "shoulder_flexion", "spine_flexion"):
        up_s, lo_s, _ = _limits(dof, ref)(0.3, 0.5)
        up_w, lo_w, _ = _limits(dof, weak)(0.3, 0.5)
        assert float(up_s) > float(up_w) and float(lo_s) < float(lo_w)
        up2, lo2, _ = _limits(dof, ref, 2.0)(0.3, 0.5)
        assert float(up2) == pytest.approx(2 * float(up_s)) and float(lo2) == pytest.approx(2 * float(lo_s))


def test_anderson_isometric_peak_at_c3_is_c1_m_g_h() -> None:
    """At the optimal angle C3 and zero velocity the hip-extension capacity is (C1 + z SD) m g H."""
    s = reference_subject()
    row = ANDERSON_2007[("hip_extension", "male", "young")]
    _, lo, _ = _limits("hip_flexion", s)(row.c3, 0.0)
    expected = (row.c1 + s.strength_z * row.sd_c1) * s.mass_kg * GRAVITY_M_S2 * s.stature_m
    assert -float(lo) == pytest.approx(expected, rel=1e-6)


def test_women_weaker_than_men_in_absolute_torque() -> None:
    man = Subject("m", 1.75, 75.0, "male")
    woman = Subject("w", 1.75, 75.0, "female")
    for dof in ("elbow_flexion", "shoulder_flexion", "spine_flexion"):
        assert float(_limits(dof, woman)(0.3, 0)[0]) < float(_limits(dof, man)(0.3, 0)[0])


def test_every_full40_joint_has_a_cited_limit_or_is_listed_without_data() -> None:
    """Every physical DOF of the 3D model maps to a strength model (per side, not doubled), except those listed
    in NO_STRENGTH_DATA; all limits bracket zero at rest."""
    from liftpin.model import load_model
    from liftpin.strength.model import NO_STRENGTH_DATA

    model = load_model("full40").model
    for name in model.names[7:]:  # after the six global DOFs
        kind = name.removesuffix("_r").removesuffix("_l")
        if kind in NO_STRENGTH_DATA:
            continue
        js = joint_strength(kind, reference_subject())
        assert js.factor == 1.0
        assert js.positive.source and js.negative.source
        up, lo, _ = _limits(kind, reference_subject())(0.0, 0.0)
        assert float(up) > 0 > float(lo), name


# --- angle- and velocity-dependent shapes for spine, shoulder and elbow (issue 11, item 3) ----------------------

AVERAGE_MAN = Subject("m", 1.75, 75.0, "male")  # strength_z = 0: the population value itself
SHAPED_DOF = {"spine": "spine_flexion", "shoulder": "shoulder_flexion", "elbow": "elbow_flexion"}


def _exertion(name: str, subject: Subject):
    from liftpin.strength.model import shaped_exertion

    return shaped_exertion(name, subject, 1.0)


def _cap(ex, q: float, w: float) -> float:
    return float(ca.Function("c", [Q, QD], [ex.capacity(Q, QD)])(q, w))


@pytest.mark.parametrize("sex", ["male", "female"])
def test_shaped_strength_is_the_population_value_at_its_measurement_angle_and_peaks_at_one(sex: str) -> None:
    """At z = 0 the capacity equals the cited population value at the angle where it was measured (or at the
    peak when that angle is unknown), and the normalised shape is 1 at its peak θ0 and below 1 elsewhere."""
    from liftpin.strength.data import SHAPED, shape_value, shaped_peak_Nm

    subject = Subject("s", 1.75, 75.0, sex)
    for (name, row_sex), row in SHAPED.items():
        if row_sex != sex:
            continue
        ex = _exertion(name, subject)
        at = row.measured_at_rad if row.measured_at_rad is not None else (row.gaussian or (0.0, 1.0))[0]
        assert _cap(ex, at, 0.0) == pytest.approx(row.population_Nm, rel=1e-9), name
        assert ex.peak_Nm == pytest.approx(shaped_peak_Nm(row), rel=1e-12)
        if row.gaussian is not None:
            theta0 = row.gaussian[0]
            assert shape_value(row, theta0) == 1.0
            grid = np.linspace(theta0 - 2.0, theta0 + 2.0, 81)
            assert max(shape_value(row, t) for t in grid) <= 1.0
            assert _cap(ex, theta0, 0.0) == pytest.approx(ex.peak_Nm, rel=1e-12)


def test_published_shape_ratios() -> None:
    """Ratios of the Millard et al. (2019) shapes quoted in shared/notes/strength_shapes.md: lumbar extension at
    upright is about 40 % of its peak; shoulder flexion at 0° and 90° is 79 % and 87 % of its peak (72 and 79 of
    91 N·m in the note's arithmetic)."""
    from liftpin.strength.data import SHAPED, shape_value

    lumbar = SHAPED[("spine_extension", "male")]
    assert shape_value(lumbar, 0.0) == pytest.approx(0.400, abs=0.002)
    shoulder = SHAPED[("shoulder_flexion", "male")]
    assert shape_value(shoulder, 0.0) == pytest.approx(72 / 91.1388, abs=0.01)
    assert shape_value(shoulder, np.pi / 2) == pytest.approx(79 / 91.1388, abs=0.01)
    flexion = SHAPED[("spine_flexion", "male")]
    assert flexion.gaussian is None  # no angle effect in the source (sigma = 2 pi)


@pytest.mark.parametrize("name", ["spine_extension", "spine_flexion", "shoulder_flexion", "shoulder_extension",
                                  "elbow_flexion", "elbow_extension"])
def test_shaped_strength_falls_with_concentric_velocity_and_rises_eccentrically(name: str) -> None:
    """Concentric capacity decreases monotonically with velocity towards zero at ω_max; eccentric capacity is
    above isometric and below the eccentric plateau; the Hill curve passes through Millard's tvHalf."""
    from liftpin.strength.data import MILLARD_2019, SHAPED

    row = SHAPED[(name, "male")]
    ex = _exertion(name, AVERAGE_MAN)
    q = row.gaussian[0] if row.gaussian else 0.0
    iso = _cap(ex, q, 0.0)
    speeds = np.linspace(0.0, 0.9 * row.omega_max, 30)
    caps = [_cap(ex, q, w) for w in speeds]
    assert all(b < a for a, b in zip(caps, caps[1:], strict=False))
    assert _cap(ex, q, row.omega_max) < 0.02 * iso
    for w in (-0.5, -2.0, -8.0):
        assert iso < _cap(ex, q, w) < row.eccentric_plateau * iso * (1 + 1e-9)
    if not name.startswith("elbow"):  # the elbow uses Frey-Law's population velocity data instead
        tv_half = MILLARD_2019[name][4]
        assert _cap(ex, q, row.omega_max / 2) / iso == pytest.approx(tv_half, abs=0.01)


def test_shaped_strength_scales_with_the_population_spread() -> None:
    """T(z) = T(0)·(1 + z·CV): monotone in z, with each joint's own published CV."""
    from liftpin.strength.data import SHAPED

    for (name, sex), row in SHAPED.items():
        if sex != "male":
            continue
        caps = [_exertion(name, Subject("s", 1.75, 75.0, "male", strength_z=z)).peak_Nm for z in (-1.0, 0.0, 1.05)]
        assert caps[0] < caps[1] < caps[2]
        assert caps[2] / caps[1] == pytest.approx(1 + 1.05 * row.cv, rel=1e-12)
        assert 0.1 < row.cv < 0.35 and row.spread_source


def test_mtp_flexor_strength_is_goldmann_2012_and_drives_the_model() -> None:
    """MTP flexor strength: mean + z·SD of Goldmann & Brueggemann (2012) at MPJ 0° (6.3 ± 2.6 N·m), 14.2 ± 5.8
    N·m with the toes dorsiflexed, times the pairing factor; the 2D MTP joint's flexion limit is the same value."""
    from liftpin.strength import mtp_flexor_strength

    assert mtp_flexor_strength(AVERAGE_MAN) == pytest.approx(6.3)
    ref = reference_subject()
    assert mtp_flexor_strength(ref) == pytest.approx(6.3 + ref.strength_z * 2.6)
    assert mtp_flexor_strength(ref, 2.0) == pytest.approx(2 * (6.3 + ref.strength_z * 2.6))
    assert mtp_flexor_strength(ref, toes_dorsiflexed=True) == pytest.approx(14.2 + ref.strength_z * 5.8)
    _, lo, _ = _limits("mtp_extension", ref, 2.0)(0.0, 0.0)
    assert -float(lo) == pytest.approx(mtp_flexor_strength(ref, 2.0), rel=1e-6)



W = ca.SX.sym("w")


def _velocity(exertion) -> ca.Function:
    v = exertion.velocity_factor(W)
    dv = ca.jacobian(v, W)
    return ca.Function("v", [W], [v, dv, ca.jacobian(dv, W)])


@pytest.mark.parametrize("dof", ["hip_flexion", "knee_flexion", "ankle_dorsiflexion", "elbow_flexion",
                                 "spine_flexion", "shoulder_flexion"])
def test_velocity_factor_is_smooth_through_rest_and_isometric_there(dof: str, monkeypatch) -> None:
    """V(ω) has continuous first and second derivatives through ω = 0, where the joints at rest sit (a kink of
    the eccentric branch there stalled IPOPT in 3D), V(0) = 1 (the isometric strength at rest), and away from
    rest the smoothing changes V by less than 2e-3 of the exact min(ω, 0)."""
    from liftpin.strength import model

    js = joint_strength(dof, reference_subject())
    for ex in (js.positive, js.negative):
        f = _velocity(ex)
        v0, _, d2_0 = (float(x) for x in f(0.0))
        assert v0 == pytest.approx(1.0, abs=1e-12)
        for h in (1e-6, 1e-5):
            (_, d1_m, d2_m), (_, d1_p, d2_p) = ([float(x) for x in f(w)] for w in (-h, h))
            curvature = max(abs(d2_m), abs(d2_p), abs(d2_0))
            assert abs(d1_p - d1_m) <= 2.0 * h * curvature * 1.01 + 1e-9, (ex.name, h, d1_m, d1_p)
            assert abs(d2_p - d2_m) <= 1e-2 * curvature, (ex.name, h, d2_m, d2_p)
        smooth = {w: float(f(w)[0]) for w in (-5.0, -2.0, -0.5, -0.05, 0.05, 0.5, 2.0)}
        monkeypatch.setattr(model, "ECCENTRIC_MIN_RAD_S", 1e-9)  # the exact min, to round-off
        exact = _velocity(ex)
        for w, value in smooth.items():
            assert value == pytest.approx(float(exact(w)[0]), rel=2e-3), (ex.name, w)
        monkeypatch.undo()
