"""Closed-form checks of the sizing equations, each against an independent evaluation."""

import math
from dataclasses import replace

import numpy as np
import pytest

from sizing import SizingInputs, size
from sizing import equations as eq


def test_takeoff_speed_independent_of_wingspan_at_fixed_wing_loading():
    r = size(replace(SizingInputs(), wingspan_m=np.linspace(1.0, 40.0, 50)))
    assert np.ptp(r.takeoff_speed_no_dm_ms) < 1e-12
    # dm / m is the same for every span at fixed w_l and AR, so v* with dm is too
    assert np.ptp(r.takeoff_speed_ms) / r.takeoff_speed_ms.mean() < 1e-9
    expected = math.sqrt(2 * 15 * 9.81 / (1.2 * 1.0))
    assert r.takeoff_speed_no_dm_ms[0] == pytest.approx(expected, rel=1e-14)


def test_ground_area_is_exact():
    spans, rails = np.array([[1.0], [7.0]]), np.array([[3.0, 12.0, 40.0]])
    r = size(replace(SizingInputs(), wingspan_m=spans, rail_length_m=rails))
    assert np.array_equal(r.ground_area_m2, np.pi * rails**2 / 4 + np.pi * spans**2 / 4)


def test_mechanical_power_proportional_to_area_and_cube_of_wind():
    base = size(SizingInputs(wingspan_m=10.0, wind_speed_ms=10.0)).mech_power_W
    double_area = size(SizingInputs(wingspan_m=10.0 * math.sqrt(2), wind_speed_ms=10.0))
    double_wind = size(SizingInputs(wingspan_m=10.0, wind_speed_ms=20.0))
    assert double_area.mech_power_W == pytest.approx(2 * base, rel=1e-12)
    assert double_wind.mech_power_W == pytest.approx(8 * base, rel=1e-12)
    assert base == pytest.approx(2 / 27 * 1.2 * 10 * 1 / 0.01 * 1000, rel=1e-12)


def test_weightless_equipment_collapses_to_single_pass():
    inputs = SizingInputs(battery_energy_density_Wh_kg=math.inf, motor_power_density_W_kg=math.inf,
                          wingspan_m=np.array([2.0, 10.0]), wing_loading_kg_m2=np.array([4., 20.]))
    r = size(inputs)
    assert np.all(r.added_mass_kg == 0.0) and np.all(r.feasible)
    for i, (d, wl) in enumerate([(2.0, 4.0), (10.0, 20.0)]):
        area, c = d**2 / 10, d / 10
        m = wl * area
        v = math.sqrt(2 * m * 9.81 / (1.2 * area * 1.0))
        f_t = m * 9.81 * (0.1 / 1.0 + 1.0 / v)
        a_prop = 2 * math.pi * (c / 4) ** 2
        p_ob = f_t / 0.7 * (math.sqrt(f_t / (2 * 1.2 * a_prop) + v**2 / 4) + v / 2)
        p_g = v * (m * v**2 / 24 + 2 * 0.5 * 1.2 * 0.1 * area * v**2 + 0.3 * v)
        assert r.takeoff_speed_ms[i] == pytest.approx(v, rel=1e-13)
        assert r.thrust_N[i] == pytest.approx(f_t, rel=1e-13)
        assert r.onboard_power_W[i] == pytest.approx(p_ob, rel=1e-13)
        assert r.ground_power_W[i] == pytest.approx(p_g, rel=1e-13)


def test_expanded_form_matches_printed_expansion_and_exceeds_factored_by_the_drag_term():
    inputs = SizingInputs()
    exp, fac = size(inputs, "expanded"), size(inputs, "factored")
    M, A, v = exp.total_mass_kg, exp.wing_area_m2, exp.takeoff_speed_ms
    g, rho, cl, cd, L, cv = 9.81, 1.2, 1.0, 0.1, 12.0, 0.3
    printed = (math.sqrt(2) * M**2.5 * g**1.5 / (L * (rho * A * cl) ** 1.5)
               + cd * (2 * g * M) ** 1.5 / math.sqrt(rho * A * cl**3)
               + 2 * g * M * cv / (rho * A * cl))
    assert exp.ground_power_W == pytest.approx(printed, rel=1e-12)
    assert exp.ground_power_W - fac.ground_power_W == pytest.approx(0.5 * rho * cd * A * v**3,
                                                                   rel=1e-12)


def test_fractions_are_ratios_to_rated_power():
    r = size(SizingInputs(wingspan_m=np.array([3.0, 12.0])))
    assert np.allclose(r.ground_power_frac, r.ground_power_W / r.mech_power_W, rtol=1e-15)
    assert np.allclose(r.onboard_power_frac, r.onboard_power_W / r.mech_power_W, rtol=1e-15)


def test_equations_broadcast():
    area = eq.wing_area(np.array([[1.0], [2.0]]), np.array([8.0, 10.0, 12.0]))
    assert area.shape == (2, 3)
    assert eq.ground_area(np.ones((4, 1)), np.ones(5)).shape == (4, 5)


def test_result_keeps_the_broadcast_shape():
    r = size(replace(SizingInputs(), wingspan_m=np.ones((3, 1)) * 5,
                     wing_loading_kg_m2=np.linspace(2, 20, 4), rail_length_m=np.ones((2, 1, 1))))
    assert all(np.shape(v) == (2, 3, 4) for v in r.as_dict().values())
