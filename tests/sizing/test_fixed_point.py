"""The added-mass fixed point of Eq. (20.8): convergence, infeasibility, mixed grids."""

import math
from dataclasses import replace

import numpy as np
import pytest

from sizing import SizingInputs, size
from sizing.model import WH_TO_J


def _scalar_reference(d, wl, e_batt_wh, e_mot=2800.0, iterations=200_000):
    """Plain fixed-point iteration from dm = 0 (slow but obviously right); None if it diverges."""
    area, c = d**2 / 10, d / 10
    m = wl * area
    a_prop = 2 * math.pi * (c / 4) ** 2
    k = 100 / (1.0 * e_batt_wh * WH_TO_J) + 1 / e_mot
    dm = 0.0
    for _ in range(iterations):
        M = m + dm
        v = math.sqrt(2 * M * 9.81 / (1.2 * area))
        f = M * 9.81 * (0.1 + 1.0 / v)
        new = k * f / 0.7 * (math.sqrt(f / (2 * 1.2 * a_prop) + v * v / 4) + v / 2)
        if new > 1e6 * m:
            return None
        if abs(new - dm) <= 1e-13 * new:
            return new
        dm = new
    return None


def _residual(r, inputs):
    x = inputs.arrays()
    k = x["target_height_m"] / (x["climb_rate_ms"] * x["battery_energy_density_Wh_kg"] * WH_TO_J) \
        + 1 / x["motor_power_density_W_kg"]
    return np.abs(r.added_mass_kg - k * r.onboard_power_W) / r.added_mass_kg


def test_converged_designs_satisfy_eq_20_8_to_1e_9():
    inputs = replace(SizingInputs(), wing_loading_kg_m2=np.linspace(2, 25, 40)[:, None],
                     wingspan_m=np.linspace(1, 30, 30)[None, :])
    r = size(inputs)
    assert r.feasible.all()
    assert _residual(r, inputs).max() <= 1e-9


def test_tiny_battery_energy_density_is_infeasible_and_nan():
    r = size(SizingInputs(battery_energy_density_Wh_kg=1.0))
    assert not r.feasible
    for name in ("added_mass_kg", "total_mass_kg", "ground_power_W", "onboard_power_W",
                 "takeoff_speed_ms", "thrust_N", "ground_power_frac", "onboard_power_frac"):
        assert np.isnan(getattr(r, name)), name
    # quantities that do not depend on dm stay defined
    assert r.wing_area_m2 == 10.0 and np.isfinite(r.ground_area_m2)


def test_mixed_grid_gets_each_design_right():
    densities = np.array([1.0, 5.0, 10.0, 20.0, 40.0, 150.0, 400.0])
    loadings = np.array([2.0, 8.0, 15.0, 25.0])
    inputs = replace(SizingInputs(wingspan_m=4.0), battery_energy_density_Wh_kg=densities[:, None],
                     wing_loading_kg_m2=loadings[None, :])
    r = size(inputs)
    assert r.feasible.any() and not r.feasible.all()
    for i, e in enumerate(densities):
        for j, wl in enumerate(loadings):
            ref = _scalar_reference(4.0, wl, e)
            if ref is None:
                assert not r.feasible[i, j] and np.isnan(r.added_mass_kg[i, j])
            else:
                assert r.feasible[i, j]
                assert r.added_mass_kg[i, j] == pytest.approx(ref, rel=1e-9)


def test_feasibility_boundary_neither_hangs_nor_lies():
    # densities on a fine grid through the boundary: each answer is a true fixed point or flagged
    inputs = replace(SizingInputs(wingspan_m=4.0, wing_loading_kg_m2=15.0),
                     battery_energy_density_Wh_kg=np.linspace(1.0, 30.0, 2001))
    r = size(inputs)
    assert r.feasible.any() and not r.feasible.all()
    ok = r.feasible
    assert (_residual(r, inputs)[ok] <= 1e-9).all()
    # feasibility is monotone in the battery energy density: one switch along the line
    assert np.count_nonzero(np.diff(ok.astype(int))) == 1


def test_added_mass_zero_without_climb_battery_and_weightless_motors():
    r = size(SizingInputs(target_height_m=0.0, motor_power_density_W_kg=math.inf))
    assert r.feasible and r.added_mass_kg == 0.0
