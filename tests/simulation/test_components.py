"""Components: tether, wind, ground-station loops, propeller."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simulation.control.ground_station import design_ground_station, loop_margins, pd_for_crossover
from simulation.errors import SimulationParameterError
from simulation.plant import hybrid as H
from simulation.plant.aircraft import propeller_power, thrust_limit
from simulation.plant.airframe import FOAM_168, airframe_coefficients
from simulation.plant.presets import plant_preset
from simulation.plant.tether import tether_elastic_energy, tether_tension
from simulation.plant.wind import UniformHoldDisturbance, WindField, wind_at

EA = 5.3e9 * math.pi * 1e-6


def test_tension_only_elastic_tether():
    assert tether_tension(9.99, 10.0, EA) == 0.0  # slack: no push
    assert tether_tension(10.0, 10.0, EA) == 0.0
    assert tether_tension(10.01, 10.0, EA) == pytest.approx(EA * 0.001)
    assert tether_elastic_energy(10.01, 10.0, EA) == pytest.approx(0.5 * EA * 0.01**2 / 10.0)


def _free_state(p):
    x = H.initial_state(p)
    x[H.X_PX], x[H.X_PZ], x[H.X_U], x[H.X_THETA] = 20.0, -10.0, 14.0, 0.05
    return x


def test_slack_tether_exerts_no_force():
    """With the tether slack, the aircraft's accelerations equal those without any tether."""
    pp = plant_preset("heavy")
    p = H.pack_plant(pp, 0.1, FOAM_168.slide_pitch_rad)
    coeffs = airframe_coefficients(FOAM_168)
    x = _free_state(p)
    length, _, _, _, _, _ = H.tether_geometry(x, p)
    x[H.X_TH1] = (length + 5.0 - p[H.P_L0_INIT]) / p[H.P_R1]  # 5 m of slack paid out
    assert H.tension_of(x, p) == 0.0
    u = np.zeros(H.NU)
    u[H.U_THR] = 3.0
    with_tether = H.rhs(0.0, x, u, np.zeros(3), p, coeffs)
    q = p.copy()
    q[H.P_EA] = 0.0
    q[H.P_MU] = 0.0
    q[H.P_TCD] = 0.0
    without = H.rhs(0.0, x, u, np.zeros(3), q, coeffs)
    aircraft = slice(H.X_PX, H.X_R + 1)
    # only the lumped tether drag and weight (about 0.2 N and 0.04 N at 25 m) make a difference
    assert np.abs(with_tether[aircraft] - without[aircraft]).max() < 0.1
    p_nodist = p.copy()
    p_nodist[H.P_MU] = 0.0
    p_nodist[H.P_TCD] = 0.0
    slack_only = H.rhs(0.0, x, u, np.zeros(3), p_nodist, coeffs)
    np.testing.assert_array_equal(slack_only[aircraft], without[aircraft])
    # the winch sees no tension either: only its friction decelerates it
    assert slack_only[H.X_DTH1] == pytest.approx(-p[H.P_B1] * x[H.X_DTH1] / p[H.P_J1])


def test_taut_tether_pulls_towards_the_pulley():
    pp = plant_preset("heavy")
    p = H.pack_plant(pp, 0.1, FOAM_168.slide_pitch_rad)
    p[H.P_MU] = 0.0
    p[H.P_TCD] = 0.0
    coeffs = airframe_coefficients(FOAM_168)
    x = _free_state(p)
    length, _, _, _, _, _ = H.tether_geometry(x, p)
    x[H.X_TH1] = (length / 1.001 - p[H.P_L0_INIT]) / p[H.P_R1]
    tension = H.tension_of(x, p)
    assert tension == pytest.approx(EA * 0.001, rel=1e-6)
    u = np.zeros(H.NU)
    q = p.copy()
    q[H.P_EA] = 0.0
    dx_t = H.rhs(0.0, x, u, np.zeros(3), p, coeffs)
    dx_0 = H.rhs(0.0, x, u, np.zeros(3), q, coeffs)
    # the tether pulls along -e (towards the pulley); project on body x and z
    _, _, _, ex, ey, ez = H.tether_geometry(x, p)
    th = x[H.X_THETA]
    along_x = ex * math.cos(th) - ez * math.sin(th)
    along_z = ex * math.sin(th) + ez * math.cos(th)
    m = pp.aircraft.mass_kg
    assert dx_t[H.X_U] - dx_0[H.X_U] == pytest.approx(-tension * along_x / m, rel=1e-9)
    assert dx_t[H.X_W] - dx_0[H.X_W] == pytest.approx(-tension * along_z / m, rel=1e-9)
    assert dx_t[H.X_V] == dx_0[H.X_V] == 0.0


def test_wind_table_constant_and_disturbed_reproducible():
    t, w = WindField(speed_ms=4.0).table(10.0)
    assert wind_at(3.3, t, w) == (-4.0, 0.0, 0.0)
    field = WindField(speed_ms=4.0, disturbance=UniformHoldDisturbance(period_s=1.0))
    t1, w1 = field.table(20.0, np.random.default_rng(7))
    t2, w2 = field.table(20.0, np.random.default_rng(7))
    np.testing.assert_array_equal(w1, w2)
    dev = w1 - field.nominal_vector
    assert np.all(np.abs(dev) <= 0.3 * 4.0 + 1e-12) and np.abs(dev).max() > 0.3
    assert np.abs(np.diff(w1, axis=0)).max() < 1.2 * 4.0 * 0.3 * math.pi * 0.05  # smooth
    # interpolation is linear between table entries
    mid = wind_at(0.5 * (t1[3] + t1[4]), t1, w1)
    np.testing.assert_allclose(mid, 0.5 * (w1[3] + w1[4]))
    zero = WindField(0.0, UniformHoldDisturbance()).table(5.0, np.random.default_rng(1))[1]
    assert np.abs(zero).max() <= 1.0 and np.abs(zero).max() > 0.2  # +/- 1 m/s at zero wind


def test_wind_rejects_bad_speed():
    with pytest.raises(SimulationParameterError, match="wind"):
        WindField(speed_ms=-1.0)


@pytest.mark.parametrize("wc,pm", [(25.0, 60.0), (60.0, 45.0), (5.0, 70.0)])
def test_loop_shaping_hits_crossover_and_margin(wc, pm):
    gains = pd_for_crossover(0.03, 0.016, wc, pm)
    measured_wc, measured_pm = loop_margins(gains)
    assert measured_wc == pytest.approx(wc, rel=1e-3)
    assert measured_pm == pytest.approx(pm, abs=0.05)


def test_ground_station_design_documented_figures():
    d = design_ground_station(plant_preset("heavy"))
    assert loop_margins(d.slide)[1] == pytest.approx(60.0, abs=0.1)
    assert loop_margins(d.winch)[0] == pytest.approx(60.0, rel=1e-3)
    assert d.brake_limit_x_m < 2.5


def test_propeller_power_and_limit():
    area = math.pi * 0.127**2
    # momentum theory, Eq. (20.7), static and forward flight
    static = propeller_power(10.0, 0.0, 1.2, area, 0.7)
    assert static == pytest.approx(10.0 / 0.7 * math.sqrt(10.0 / (2 * 1.2 * area)))
    assert propeller_power(10.0, 15.0, 1.2, area, 0.7) > 10.0 * 15.0 / 0.7
    t_max = thrust_limit(20.0, 1.2, area, 0.7, 16.6, 600.0)
    assert t_max < 16.6
    assert propeller_power(t_max, 20.0, 1.2, area, 0.7) == pytest.approx(600.0, rel=1e-6)
    assert thrust_limit(0.0, 1.2, area, 0.7, 16.6, 600.0) == 16.6


def test_lumped_tether_weight_half_when_short_capped_by_the_sag_when_long():
    from simulation.plant.tether import tether_lumped_loads

    mu, g = 970 * math.pi * 1e-6, 9.81
    # short, taut: half the weight of the free length
    _, _, fz = tether_lumped_loads(1.0, 0.0, 0.0, 20.0, 0.0, 0.0, 0.0, 1.2, 1.0, 0.002,
                                   0.25, mu, 0.5, g, 10.0, 50.0)
    assert fz == pytest.approx(0.5 * mu * g * 20.0)
    # 2 km at 3 N and 30 m up: only the hanging part down to the catenary's lowest point
    _, _, fz = tether_lumped_loads(1.0, 0.0, 0.0, 2000.0, 0.0, 0.0, 0.0, 1.2, 1.0, 0.002,
                                   0.25, mu, 0.5, g, 30.0, 3.0)
    a = 3.0 / (mu * g)
    assert fz == pytest.approx(mu * g * math.sqrt(30.0**2 + 2 * a * 30.0))
    assert fz < 0.1 * 0.5 * mu * g * 2000.0
    # slack: a tether hanging straight down
    _, _, fz = tether_lumped_loads(1.0, 0.0, 0.0, 2000.0, 0.0, 0.0, 0.0, 1.2, 1.0, 0.002,
                                   0.25, mu, 0.5, g, 30.0, 0.0)
    assert fz == pytest.approx(mu * g * 30.0)


def test_lumped_tether_drag_opposes_the_cross_flow_only():
    from simulation.plant.tether import tether_lumped_loads

    # motion along the tether: no drag; across it: 1/4 of 1/2 rho Cd d l v^2
    assert tether_lumped_loads(1.0, 0.0, 0.0, 100.0, 10.0, 0.0, 0.0, 1.2, 1.0, 0.002, 0.25,
                               0.0, 0.5, 9.81, 10.0, 0.0) == (0.0, 0.0, 0.0)
    fx, fy, fz = tether_lumped_loads(1.0, 0.0, 0.0, 100.0, 0.0, 10.0, 0.0, 1.2, 1.0, 0.002,
                                     0.25, 0.0, 0.5, 9.81, 10.0, 0.0)
    assert (fx, fz) == (0.0, 0.0)
    assert fy == pytest.approx(-0.25 * 0.5 * 1.2 * 0.002 * 100.0 * 100.0)


def test_motor_torques_saturate_in_the_plant():
    p = H.pack_plant(plant_preset("heavy"), 0.1, FOAM_168.slide_pitch_rad)
    coeffs = airframe_coefficients(FOAM_168)
    x = H.initial_state(p)
    u = np.zeros(H.NU)
    u[H.U_M1], u[H.U_M2] = 1e4, -1e4
    dx = H.rhs(0.0, x, u, np.zeros(3), p, coeffs, mode=H.MODE_ON_SLIDE)
    assert dx[H.X_DTH1] == pytest.approx(220.0 / 0.08)
    m_eq = 0.01 / 0.01 + 2.0 + 2.54
    assert dx[H.X_DTH2] * 0.1 == pytest.approx(-220.0 / m_eq)


def test_free_fall_in_vacuum():
    """No air, no tether, no thrust: the aircraft falls at g whatever its attitude."""
    p = H.pack_plant(plant_preset("heavy"), 0.1, FOAM_168.slide_pitch_rad)
    p[H.P_RHO] = 0.0
    p[H.P_EA] = 0.0
    p[H.P_MU] = 0.0
    coeffs = airframe_coefficients(FOAM_168)
    x = H.initial_state(p)
    x[H.X_PX], x[H.X_PZ] = 50.0, -100.0
    x[H.X_PHI], x[H.X_THETA], x[H.X_PSI] = 0.3, -0.2, 1.0
    x[H.X_U], x[H.X_V], x[H.X_W] = 10.0, 1.0, -2.0
    dx = H.rhs(0.0, x, np.zeros(H.NU), np.zeros(3), p, coeffs)
    # inertial acceleration = R (v_b' + omega x v_b); with omega = 0 it is R v_b'
    from simulation.plant.aircraft import body_to_inertial

    acc = body_to_inertial(x[H.X_PHI], x[H.X_THETA], x[H.X_PSI], dx[H.X_U], dx[H.X_V], dx[H.X_W])
    np.testing.assert_allclose(acc, (0.0, 0.0, 9.81), atol=1e-12)
    vel = body_to_inertial(x[H.X_PHI], x[H.X_THETA], x[H.X_PSI], 10.0, 1.0, -2.0)
    np.testing.assert_allclose(dx[H.X_PX : H.X_PZ + 1], vel, atol=1e-12)


def test_torque_free_rotation_conserves_energy_and_momentum_with_jxz():
    """Vacuum, no tether: a tumbling body with J_xz != 0 keeps its kinetic energy and its
    inertial angular momentum (checks Euler's equations and the energy of the balance)."""
    from simulation.plant.aircraft import rigid_body_accelerations

    m, jx, jy, jz, jxz = 2.0, 0.05, 0.06, 0.09, 0.01
    w = np.array([1.0, -2.0, 0.5])

    def f(w):
        _, _, _, dp, dq, dr = rigid_body_accelerations(0, 0, 0, *w, 0, 0, 0, 0, 0, 0, m, jx, jy,
                                                       jz, jxz)
        return np.array([dp, dq, dr])

    j = np.array([[jx, 0, -jxz], [0, jy, 0], [-jxz, 0, jz]])
    e0 = 0.5 * w @ j @ w
    h0 = np.linalg.norm(j @ w)  # |h| is frame-independent
    h = 1e-3
    for _ in range(5000):
        k1 = f(w)
        k2 = f(w + 0.5 * h * k1)
        k3 = f(w + 0.5 * h * k2)
        k4 = f(w + h * k3)
        w = w + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert 0.5 * w @ j @ w == pytest.approx(e0, rel=1e-9)
    assert np.linalg.norm(j @ w) == pytest.approx(h0, rel=1e-9)
