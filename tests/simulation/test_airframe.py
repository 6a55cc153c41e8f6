"""Airframe aerodynamics: the design targets of SPEC section 3, invariants, and the kernels
against an independent plain-numpy evaluation of Beard & McLain's formulas."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from simulation.plant import airframe as af
from simulation.plant.airframe import FOAM_168

A = FOAM_168
C = af.airframe_coefficients(A)
RHO, G = 1.2, 9.81
HEAVY_KG, LIGHT_KG = 2.54, 1.2
ZERO_SURFACES = np.zeros(4)


def _fm(v, omega=(0.0, 0.0, 0.0), surfaces=ZERO_SURFACES, rho=RHO):
    return af.aero_force_moment(
        np.asarray(v, float), np.asarray(omega, float), np.asarray(surfaces, float), rho, C
    )


def _body_velocity(speed, alpha, beta):
    return np.array(
        [
            speed * math.cos(alpha) * math.cos(beta),
            speed * math.sin(beta),
            speed * math.sin(alpha) * math.cos(beta),
        ]
    )


# ------------------------------------------------------------------ geometry and packing
def test_geometry_matches_the_spec():
    assert A.span_m == 1.68 and A.aspect_ratio == 8.9
    assert A.area_m2 == pytest.approx(0.317, abs=5e-4)
    assert A.chord_m == pytest.approx(0.189, abs=5e-4)


def test_every_field_is_packed_at_its_index():
    for f in dataclasses.fields(af.Airframe):
        if f.name in ("takeoff_flaps_rad", "slide_pitch_rad"):
            continue
        idx = af._PACKED_FIELDS.index(f.name)
        assert C[idx] == getattr(A, f.name)
    assert C.dtype == np.float64 and C.shape == (af.N_COEFFS,)
    assert C[af.I_CL0] == A.CL0 and C[af.I_CLL_P] == A.Cl_p and C[af.I_CN_DR] == A.Cn_dr
    assert C[af.I_AREA] == A.area_m2 and C[af.I_CHORD] == A.chord_m
    assert C[af.I_K_INDUCED] == pytest.approx(1.0 / (math.pi * A.oswald * A.aspect_ratio))


def test_every_field_documents_its_unit():
    import inspect

    src = inspect.getsource(af.Airframe)
    for f in dataclasses.fields(af.Airframe):
        lines = src.split(f"    {f.name}: float")[0].rstrip().splitlines()
        assert lines[-1].strip().startswith("#:"), f.name
        assert "[" in lines[-1] and "]" in lines[-1], f.name


# ------------------------------------------------------------------ design targets
def test_stability_signs():
    assert A.Cm_alpha < 0 and A.Cl_beta < 0 and A.Cn_beta > 0
    assert A.Cl_p < 0 and A.Cm_q < 0 and A.Cn_r < 0
    assert A.CY_beta < 0 and A.CL_alpha > 0


def test_control_signs_are_beard_mclain_and_physically_consistent():
    # positive elevator = trailing edge down: more lift, nose down
    assert A.CL_de > 0 and A.Cm_de < 0
    # positive aileron: right wing down, adverse yaw
    assert A.Cl_da > 0 and A.Cn_da < 0
    # the fin's side force acts behind the centre of mass (yaw of opposite sign) and above the
    # roll axis (roll of the same sign)
    assert A.CY_dr > 0 and A.Cn_dr < 0 and A.Cl_dr > 0
    # flaps add lift and drag, pitch nose down
    assert A.CL_flap > 0 and A.CD_flap > 0 and A.Cm_flap < 0


def test_static_margin_5_to_15_percent():
    sm = -A.Cm_alpha / A.CL_alpha
    assert 0.05 <= sm <= 0.15
    assert A.static_margin == pytest.approx(sm)


def test_zero_lift_drag_is_that_of_a_foam_model():
    assert 0.02 <= A.CD0 <= 0.04


def test_max_glide_ratio_8_to_12():
    ld = af.glide_ratio_max(A)
    assert 8.0 <= ld <= 12.0
    # closed form of the untrimmed parabolic polar bounds it from above
    ld_parabolic = 0.5 / math.sqrt(A.CD0 * A.induced_drag_factor)
    assert ld <= ld_parabolic * 1.0001


def test_takeoff_lift_coefficient_on_the_slide():
    cl = af.lift_coefficient(A.slide_pitch_rad, A.takeoff_flaps_rad, 0.0, C)
    assert 0.72 <= cl <= 0.82
    # Eq. (20.3) with dm = 0: the 8 kg/m2 aircraft lifts off near 13 m/s
    v_liftoff = math.sqrt(2 * HEAVY_KG * G / (RHO * A.area_m2 * cl))
    assert v_liftoff == pytest.approx(13.0, abs=0.5)
    assert A.flaps_min_rad <= A.takeoff_flaps_rad <= A.flaps_max_rad
    # on the slide the wing is well below the stall
    assert A.slide_pitch_rad < af.cl_max(A, A.takeoff_flaps_rad)[1] - math.radians(5)


def test_climb_lift_coefficient_reachable_without_stall():
    clmax, alpha_stall = af.cl_max(A)
    alphas = np.linspace(-0.1, alpha_stall, 200)
    cls = np.array([af.lift_coefficient(x, 0.0, 0.0, C) for x in alphas])
    reach = alphas[np.argmax(cls >= 0.6)]
    assert cls.max() >= 0.6 and reach < alpha_stall - math.radians(5)


def test_stall_angle_and_clmax():
    clmax, alpha_stall = af.cl_max(A)
    assert math.radians(12) <= alpha_stall <= math.radians(15)
    assert 1.1 <= clmax <= 1.4
    clmax_flaps, _ = af.cl_max(A, A.takeoff_flaps_rad)
    assert clmax_flaps > clmax
    # CL rises up to the stall and falls after it
    before = [af.lift_coefficient(alpha_stall - d, 0.0, 0.0, C) for d in (0.05, 0.02, 0.005)]
    after = [af.lift_coefficient(alpha_stall + d, 0.0, 0.0, C) for d in (0.005, 0.02, 0.05)]
    assert before == sorted(before) and after == sorted(after, reverse=True)
    assert after[-1] < 0.8 * clmax
    # far past the stall: flat-plate lift
    for alpha in (math.radians(40), math.radians(60)):
        assert af.lift_coefficient(alpha, 0.0, 0.0, C) == pytest.approx(
            2 * math.sin(alpha) ** 2 * math.cos(alpha), abs=1e-6
        )


def test_drag_is_bounded_and_grows_past_stall():
    cd = [af.drag_coefficient(math.radians(x), 0.0, C) for x in (15, 30, 60, 90)]
    assert cd == sorted(cd) and cd[-1] < 2.1
    assert af.drag_coefficient(0.1, 0.3, C) > af.drag_coefficient(0.1, 0.0, C)


# ------------------------------------------------------------------ trim
@pytest.mark.parametrize("mass_kg", [HEAVY_KG, LIGHT_KG])
@pytest.mark.parametrize("speed_ms", [13.0, 14.0, 15.0, 16.0])
def test_level_trim_exists_within_limits(mass_kg, speed_ms):
    t = af.longitudinal_trim(A, mass_kg, speed_ms)
    assert t.residual < 1e-8
    _, alpha_stall = af.cl_max(A)
    assert t.alpha_rad < alpha_stall
    assert abs(t.elevator_rad) <= A.elevator_max_rad
    assert t.thrust_N > 0
    # lift balances the weight: CL = 2 m g / (rho V^2 S) up to the thrust and drag components
    cl_weight = 2 * mass_kg * G / (RHO * speed_ms**2 * A.area_m2)
    assert t.CL == pytest.approx(cl_weight, rel=0.02)
    # re-evaluate the residual with the kernel directly
    v = _body_velocity(speed_ms, t.alpha_rad, 0.0)
    f, m = _fm(v, surfaces=(0.0, t.elevator_rad, 0.0, 0.0))
    th = t.alpha_rad
    assert f[0] + t.thrust_N - mass_kg * G * math.sin(th) == pytest.approx(0.0, abs=1e-8)
    assert f[2] + mass_kg * G * math.cos(th) == pytest.approx(0.0, abs=1e-8)
    assert m[1] == pytest.approx(0.0, abs=1e-8)


def test_trim_past_stall_is_an_error():
    with pytest.raises(af.TrimError, match="speed_ms"):
        af.longitudinal_trim(A, HEAVY_KG, 7.0)
    with pytest.raises(af.TrimError, match="mass_kg"):
        af.longitudinal_trim(A, -1.0, 14.0)


@pytest.mark.parametrize("mass_kg", [HEAVY_KG, LIGHT_KG])
@pytest.mark.parametrize("speed_ms", [13.0, 20.0])
def test_short_period_and_dutch_roll_are_damped(mass_kg, speed_ms):
    # Classical two-state approximations (Nelson, Flight Stability and Automatic Control, ch. 4
    # and 5). Inertia is not this module's: a test-only estimate, the Skyhunter's (ROSflight
    # skyhunter_dynamics.yaml: 2.28 kg, Jy 0.208, Jz 0.293 kg m2, b 1.795 m) scaled by m b^2.
    scale = mass_kg / 2.28 * (A.span_m / 1.795) ** 2
    jy, jz = 0.208 * scale, 0.293 * scale
    qs = 0.5 * RHO * speed_ms**2 * A.area_m2
    c, b, v = A.chord_m, A.span_m, speed_ms
    z_alpha = -qs * (A.CL_alpha + A.CD0) / mass_kg
    m_alpha = qs * c * A.Cm_alpha / jy
    m_q = qs * c * A.Cm_q * c / (2 * v) / jy
    short_period = np.linalg.eigvals(np.array([[z_alpha / v, 1.0], [m_alpha, m_q]]))
    y_beta = qs * A.CY_beta / mass_kg
    n_beta = qs * b * A.Cn_beta / jz
    n_r = qs * b * A.Cn_r * b / (2 * v) / jz
    dutch_roll = np.linalg.eigvals(np.array([[y_beta / v, -1.0], [n_beta, n_r]]))
    for ev in (short_period, dutch_roll):
        assert np.all(ev.real < 0)
        zeta = -ev[0].real / abs(ev[0])
        assert zeta > 0.15  # damped, and not by a whisker


# ------------------------------------------------------------------ kernel invariants
@given(
    speed=st.floats(1.0, 40.0),
    alpha=st.floats(-0.5, 0.5),
    q=st.floats(-2.0, 2.0),
    elevator=st.floats(-0.4, 0.4),
    flaps=st.floats(0.0, 0.5),
)
@settings(max_examples=200, deadline=None)
def test_symmetric_flight_has_no_lateral_force_or_moment(speed, alpha, q, elevator, flaps):
    f, m = _fm(_body_velocity(speed, alpha, 0.0), (0.0, q, 0.0), (0.0, elevator, 0.0, flaps))
    assert f[1] == 0.0 and m[0] == 0.0 and m[2] == 0.0
    assert np.all(np.isfinite(f)) and np.all(np.isfinite(m))


@given(
    speed=st.floats(2.0, 30.0),
    k=st.floats(0.1, 5.0),  # k * speed stays above MIN_AIRSPEED_MS
    alpha=st.floats(-0.6, 0.6),
    beta=st.floats(-0.5, 0.5),
    rates=st.tuples(*[st.floats(-2.0, 2.0)] * 3),
    surfaces=st.tuples(*[st.floats(-0.4, 0.4)] * 4),
)
@settings(max_examples=200, deadline=None)
def test_force_scales_with_airspeed_squared(speed, k, alpha, beta, rates, surfaces):
    # same angles and same non-dimensional rates (omega scaled with V): F ~ V^2
    v = _body_velocity(speed, alpha, beta)
    f1, m1 = _fm(v, rates, surfaces)
    f2, m2 = _fm(k * v, k * np.asarray(rates), surfaces)
    np.testing.assert_allclose(f2, k**2 * f1, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(m2, k**2 * m1, rtol=1e-9, atol=1e-12)


def test_force_proportional_to_density():
    v = _body_velocity(14.0, 0.05, 0.1)
    f1, m1 = _fm(v, (0.1, 0.2, 0.3), rho=1.2)
    f2, m2 = _fm(v, (0.1, 0.2, 0.3), rho=0.6)
    np.testing.assert_allclose(f2, 0.5 * f1, rtol=1e-12)
    np.testing.assert_allclose(m2, 0.5 * m1, rtol=1e-12)


def test_mirror_symmetry():
    # mirroring in the x-z plane flips beta, p, r, aileron and rudder, and with them Y, L, N
    v = _body_velocity(15.0, 0.08, 0.12)
    f, m = _fm(v, (0.3, 0.2, -0.4), (0.1, 0.05, -0.2, 0.1))
    vm = v * np.array([1, -1, 1])
    fm_, mm = _fm(vm, (-0.3, 0.2, 0.4), (-0.1, 0.05, 0.2, 0.1))
    np.testing.assert_allclose(fm_, f * np.array([1, -1, 1]), rtol=1e-12)
    np.testing.assert_allclose(mm, m * np.array([-1, 1, -1]), rtol=1e-12)


@pytest.mark.parametrize(
    "v", [(0.0, 0.0, 0.0), (0.05, 0.0, 0.0), (0.0, 0.03, -0.05), (1e-300,) * 3]
)
def test_near_zero_airspeed_returns_finite_zeros(v):
    f, m = _fm(v, (1.0, -2.0, 3.0), (0.3, 0.3, 0.3, 0.3))
    assert np.all(f == 0.0) and np.all(m == 0.0)
    assert af.aero_force_moment_components(*v, 1.0, 2.0, 3.0, 0.1, 0.1, 0.1, 0.1, RHO, C) == (
        0.0,
    ) * 6


def test_restoring_moments():
    v0 = _body_velocity(14.0, 0.05, 0.0)
    _, m0 = _fm(v0)
    _, m_up = _fm(_body_velocity(14.0, 0.10, 0.0))
    assert m_up[1] < m0[1]  # more alpha -> nose-down
    _, m_b = _fm(_body_velocity(14.0, 0.05, 0.1))
    assert m_b[2] > 0 and m_b[0] < 0  # weathercock and dihedral
    _, m_p = _fm(v0, (1.0, 0.0, 0.0))
    assert m_p[0] < 0  # roll damping
    _, m_q = _fm(v0, (0.0, 1.0, 0.0))
    assert m_q[1] < m0[1]  # pitch damping
    _, m_r = _fm(v0, (0.0, 0.0, 1.0))
    assert m_r[2] < 0  # yaw damping


@given(v=st.tuples(st.floats(-30, 30), st.floats(-30, 30), st.floats(-30, 30)))
@settings(deadline=None)
def test_air_data(v):
    speed, alpha, beta = af.air_data(*v)
    if speed < af.MIN_AIRSPEED_MS:
        return
    np.testing.assert_allclose(
        _body_velocity(speed, alpha, beta), v, atol=1e-9 * max(1.0, speed)
    )
    assert abs(beta) <= math.pi / 2


def test_lift_and_drag_directions_in_body_axes():
    alpha = 0.1
    f, _ = _fm(_body_velocity(15.0, alpha, 0.0))
    qs = 0.5 * RHO * 15.0**2 * A.area_m2
    # rotate back to the stability frame: drag opposes V, lift perpendicular, upward
    drag = -(f[0] * math.cos(alpha) + f[2] * math.sin(alpha))
    lift = f[0] * math.sin(alpha) - f[2] * math.cos(alpha)
    assert lift / qs == pytest.approx(af.lift_coefficient(alpha, 0.0, 0.0, C), rel=1e-12)
    assert drag / qs == pytest.approx(af.drag_coefficient(alpha, 0.0, C), rel=1e-12)
    assert f[2] < 0  # lift points up (-z_b); at this alpha it tilts x_b forward of the drag
    f0, _ = _fm(_body_velocity(15.0, 0.0, 0.0))
    assert f0[0] < 0  # at zero alpha the x force is pure drag


# ------------------------------------------------------------------ numba vs numpy re-evaluation
def _reference(v, omega, surfaces, rho, a: af.Airframe):
    """Beard & McLain ch. 4 written out again from the dataclass fields, in plain numpy."""
    u, vv, w = v
    p, q, r = omega
    da, de, dr, dfl = surfaces
    speed = np.sqrt(u * u + vv * vv + w * w)
    alpha = np.arctan2(w, u)
    beta = np.arcsin(np.clip(vv / speed, -1, 1))
    s, b, c = a.span_m**2 / a.aspect_ratio, a.span_m, a.span_m / a.aspect_ratio
    mm, a0 = a.stall_rate, a.stall_alpha0_rad
    sig = (1 + np.exp(-mm * (alpha - a0)) + np.exp(mm * (alpha + a0))) / (
        (1 + np.exp(-mm * (alpha - a0))) * (1 + np.exp(mm * (alpha + a0)))
    )
    cl_lin = a.CL0 + a.CL_alpha * alpha + a.CL_flap * dfl
    cl_st = (1 - sig) * cl_lin + sig * 2 * np.sign(alpha) * np.sin(alpha) ** 2 * np.cos(alpha)
    k = 1 / (np.pi * a.oswald * a.aspect_ratio)
    cd_st = (1 - sig) * (a.CD0 + k * cl_lin**2) + sig * (a.CD0 + 2 * np.sin(alpha) ** 2)
    qn, pn, rn = q * c / (2 * speed), p * b / (2 * speed), r * b / (2 * speed)
    cl = cl_st + a.CL_q * qn + a.CL_de * de
    cd = (
        cd_st
        + a.CD_flap * abs(dfl)
        + a.CD_q * qn
        + a.CD_da * abs(da)
        + a.CD_de * abs(de)
        + a.CD_dr * abs(dr)
    )
    cy = a.CY_beta * beta + a.CY_p * pn + a.CY_r * rn + a.CY_da * da + a.CY_dr * dr
    cm = a.Cm0 + a.Cm_alpha * alpha + a.Cm_q * qn + a.Cm_de * de + a.Cm_flap * dfl
    cll = a.Cl_beta * beta + a.Cl_p * pn + a.Cl_r * rn + a.Cl_da * da + a.Cl_dr * dr
    cn = a.Cn_beta * beta + a.Cn_p * pn + a.Cn_r * rn + a.Cn_da * da + a.Cn_dr * dr
    qs = 0.5 * rho * speed**2 * s
    rot = np.array([[np.cos(alpha), -np.sin(alpha)], [np.sin(alpha), np.cos(alpha)]])
    fx, fz = rot @ np.array([-cd, -cl])
    return qs * np.array([fx, cy, fz]), qs * np.array([b * cll, c * cm, b * cn])


@given(
    v=st.tuples(st.floats(0.5, 40.0), st.floats(-15.0, 15.0), st.floats(-20.0, 20.0)),
    omega=st.tuples(*[st.floats(-3.0, 3.0)] * 3),
    surfaces=st.tuples(
        st.floats(-0.45, 0.45), st.floats(-0.45, 0.45), st.floats(-0.5, 0.5), st.floats(0, 0.5)
    ),
    rho=st.floats(0.9, 1.3),
)
@settings(max_examples=300, deadline=None)
def test_kernel_matches_numpy_reference(v, omega, surfaces, rho):
    f, m = _fm(v, omega, surfaces, rho)
    f_ref, m_ref = _reference(v, omega, surfaces, rho, A)
    scale = 0.5 * rho * float(np.dot(v, v)) * A.area_m2
    np.testing.assert_allclose(f, f_ref, rtol=1e-10, atol=1e-12 * scale)
    np.testing.assert_allclose(m, m_ref, rtol=1e-10, atol=1e-12 * scale)


@given(alpha=st.floats(-1.5, 1.5), flaps=st.floats(0.0, 0.5), elevator=st.floats(-0.4, 0.4))
@settings(max_examples=200, deadline=None)
def test_static_coefficients_match_kernel_force(alpha, flaps, elevator):
    f, _ = _fm(_body_velocity(10.0, alpha, 0.0), surfaces=(0.0, elevator, 0.0, flaps))
    qs = 0.5 * RHO * 100.0 * A.area_m2
    lift = f[0] * math.sin(alpha) - f[2] * math.cos(alpha)
    drag = -(f[0] * math.cos(alpha) + f[2] * math.sin(alpha))
    assert lift / qs == pytest.approx(
        af.lift_coefficient(alpha, flaps, elevator, C), rel=1e-9, abs=1e-12
    )
    assert drag / qs == pytest.approx(
        af.drag_coefficient(alpha, flaps, C) + A.CD_de * abs(elevator), rel=1e-9, abs=1e-12
    )
