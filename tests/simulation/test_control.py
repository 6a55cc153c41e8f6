"""Trim, linearisation, LQR (closed form and closed loop), and the unpowered glide."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simulation.control.linearize import linearize
from simulation.control.lqr import lqr
from simulation.control.trim import TrimError, find_trim, without_tether
from simulation.plant import hybrid as H
from simulation.plant.airframe import (
    FOAM_168,
    airframe_coefficients,
    drag_coefficient,
    lift_coefficient,
)
from simulation.plant.presets import plant_preset
from simulation.plant.wind import WindField
from simulation.run import RunSettings, design_controllers

COEFFS = airframe_coefficients(FOAM_168)


def _packed(name):
    return H.pack_plant(plant_preset(name), 0.1, FOAM_168.slide_pitch_rad)


@pytest.mark.parametrize("name", ["light", "heavy"])
@pytest.mark.parametrize("flaps", [0.0, FOAM_168.takeoff_flaps_rad])
def test_trim_residual_below_1e_8(name, flaps):
    p = _packed(name)
    v = 1.2 * math.sqrt(2 * p[H.P_M] * 9.81 / (1.2 * FOAM_168.area_m2 * 0.8))
    trim = find_trim(p, COEFFS, v, flaps)
    assert trim.residual < 1e-8
    dx = H.rhs(0.0, trim.state, trim.input, np.zeros(3), without_tether(p), COEFFS)
    assert np.max(np.abs(dx[H.X_PY : H.X_R + 1])) < 1e-8
    assert dx[H.X_PX] == pytest.approx(v)
    assert 0.0 < trim.thrust_N < p[H.P_PROP_T]


def test_trim_too_slow_raises():
    with pytest.raises(TrimError, match="airspeed_ms"):
        find_trim(_packed("heavy"), COEFFS, 5.0)


def test_scalar_lqr_matches_closed_form():
    """dx/dt = a x + b u, cost q x^2 + r u^2: K = (a + sqrt(a^2 + b^2 q / r)) / b."""
    for a, b, q, r in [(1.0, 1.0, 1.0, 1.0), (-2.0, 0.5, 3.0, 0.1), (0.3, 2.0, 10.0, 4.0)]:
        design = lqr([[a]], [[b]], [[q]], [[r]])
        k = (a + math.sqrt(a * a + b * b * q / r)) / b
        assert design.gain[0, 0] == pytest.approx(k, rel=1e-10)
        s = r * k / b
        assert design.riccati[0, 0] == pytest.approx(s, rel=1e-10)
        assert design.poles[0].real == pytest.approx(-math.sqrt(a * a + b * b * q / r))


@pytest.mark.parametrize("name", ["light", "heavy"])
def test_lqr_closed_loop_about_trim_is_stable(name):
    setup = design_controllers(plant_preset(name), RunSettings())
    p = _packed(name)
    a, b = linearize(p, COEFFS, setup.trim)
    poles = np.linalg.eigvals(a - b @ setup.lqr.gain)
    assert np.all(poles.real < -0.1)
    np.testing.assert_allclose(np.sort_complex(poles), np.sort_complex(setup.lqr.poles))


def _free_flight_arrays(setup, hold_elevator=None):
    c = np.zeros(H.NC)
    c[H.C_SLIDE_MODE], c[H.C_WINCH_MODE] = H.SLIDE_OFF, H.WINCH_OFF
    c[H.C_FLAPS_CMD] = setup.trim.flaps_rad
    if hold_elevator is None:
        c[H.C_AC_MODE], c[H.C_PROP_ON] = H.AC_LQR, 1.0
    else:
        c[H.C_AC_MODE], c[H.C_PROP_ON], c[H.C_ELE_SLIDE] = H.AC_HOLD, 0.0, hold_elevator
    cs = np.zeros(H.NCS)
    cs[H.CS_FLP] = setup.trim.flaps_rad
    cs[H.CS_ELE] = setup.trim.elevator_rad
    cs[H.CS_THR] = setup.trim.thrust_N
    return c, cs


def _fly(p, x, c, cs, setup, seconds, dt=2e-3):
    wt, ww = WindField().table(seconds + 1)
    log = np.zeros((int(seconds / dt) // 50 + 4, H.NLOG))
    t, mode, ev, row, _ = H.advance(
        x, 0.0, H.MODE_FREE, int(round(seconds / dt)), dt, p, COEFFS, c,
        np.ascontiguousarray(setup.lqr.gain), setup.trim.aircraft_state.copy(),
        setup.trim.aircraft_input.copy(), cs, wt, ww, log, 0, 50, 0,
    )
    assert ev == H.EV_NONE
    return log[:row]


@pytest.mark.parametrize("name", ["light", "heavy"])
def test_nonlinear_closed_loop_recovers_from_a_perturbation(name):
    plant = plant_preset(name)
    setup = design_controllers(plant, RunSettings())
    p = without_tether(_packed(name))
    x = setup.trim.state.copy()
    x[H.X_PHI] += 0.3
    x[H.X_THETA] += 0.1
    x[H.X_V] += 1.0
    x[H.X_Q] += 0.3
    c, cs = _free_flight_arrays(setup)
    _fly(p, x, c, cs, setup, 15.0)
    err = x[list((H.X_U, H.X_V, H.X_W, H.X_PHI, H.X_THETA, H.X_P, H.X_Q, H.X_R))] - (
        setup.trim.state[list((H.X_U, H.X_V, H.X_W, H.X_PHI, H.X_THETA, H.X_P, H.X_Q, H.X_R))]
    )
    assert np.abs(err).max() < 1e-3


def test_glide_without_thrust_settles_at_the_polars_glide_ratio():
    """Surfaces held, no thrust, no tether: the steady glide has tan(gamma) = CD / CL."""
    setup = design_controllers(plant_preset("heavy"), RunSettings(climb_flaps_rad=0.0))
    p = without_tether(_packed("heavy"))
    elevator = setup.trim.elevator_rad
    x = setup.trim.state.copy()
    x[H.X_PZ] = -1000.0
    c, cs = _free_flight_arrays(setup, hold_elevator=elevator)
    cs[H.CS_THR] = 0.0
    log = _fly(p, x, c, cs, setup, 150.0)
    tail = log[log[:, H.L_T] > 120.0]
    dx = tail[-1, H.L_X + H.X_PX] - tail[0, H.L_X + H.X_PX]
    dz = tail[-1, H.L_X + H.X_PZ] - tail[0, H.L_X + H.X_PZ]
    # the polar: steady alpha where the pitching moment vanishes (q = 0), then CL / CD
    af = FOAM_168
    alpha = -(af.Cm0 + af.Cm_de * elevator) / af.Cm_alpha
    cl = lift_coefficient(alpha, 0.0, elevator, COEFFS)
    cd = drag_coefficient(alpha, 0.0, COEFFS) + af.CD_de * abs(elevator)
    assert dx / dz == pytest.approx(cl / cd, rel=0.01)
    assert 8.0 < dx / dz < 12.0
    assert tail[-1, H.L_ALPHA] == pytest.approx(alpha, abs=2e-3)
