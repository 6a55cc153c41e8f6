"""Morris screening of landings: the elementary effects against SALib's analysis and a linear
closed form, the perturbed plant, and a nominal point flying exactly the unperturbed flight with
the nominal plant's controllers."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from SALib.analyze import morris as salib_morris

from simulation.screening import (
    MORRIS_FACTORS,
    elementary_effects,
    factor_values,
    fly_point,
    morris_indices,
    morris_points,
    perturbed,
    point_outputs,
    screening_base,
)

FACTORS = {k: MORRIS_FACTORS[k] for k in ("mass", "cm_alpha", "wind", "gust")}


def _problem():
    return {"num_vars": len(FACTORS), "names": list(FACTORS), "bounds": [[0, 1]] * len(FACTORS)}


def test_effects_match_salib_on_a_nonlinear_function():
    X = morris_points(FACTORS, 20, 4, seed=3)
    y = np.sin(3 * X[:, 0]) + X[:, 1] * X[:, 2] + 0.1 * X[:, 3] ** 2
    ours = morris_indices(FACTORS, X, {"y": y}, 4, seed=0)
    theirs = salib_morris.analyze(_problem(), X, y, num_levels=4, seed=0)
    np.testing.assert_allclose(ours["mu"], theirs["mu"], rtol=1e-12)
    np.testing.assert_allclose(ours["mu_star"], theirs["mu_star"], rtol=1e-12)
    np.testing.assert_allclose(ours["sigma"], theirs["sigma"], rtol=1e-12)


def test_a_linear_function_has_its_coefficients_as_effects_and_no_spread():
    coef = np.array([2.0, -1.0, 0.5, 0.0])
    X = morris_points(FACTORS, 10, 6, seed=1)
    table = morris_indices(FACTORS, X, {"y": X @ coef}, 6)
    np.testing.assert_allclose(table["mu"], coef, atol=1e-12)
    np.testing.assert_allclose(table["mu_star"], np.abs(coef), atol=1e-12)
    np.testing.assert_allclose(table["sigma"], 0.0, atol=1e-12)


def test_effects_with_a_nan_end_are_left_out_and_counted():
    X = morris_points(FACTORS, 6, 4, seed=2)
    y = X @ np.array([1.0, 1.0, 1.0, 1.0])
    y[0] = math.nan                               # the first trajectory's first point
    ee, moved = elementary_effects(X, y, 4)
    assert np.isnan(ee[0, moved[0, 0]]) and np.isfinite(ee[1:]).all()
    table = morris_indices(FACTORS, X, {"y": y}, 4)
    used = dict(zip(table["factor"], table["effects_used"], strict=True))
    assert used[list(FACTORS)[moved[0, 0]]] == 5 and sum(used.values()) == 6 * 4 - 1


def test_the_factors_perturb_what_they_name():
    base = screening_base("heavy")
    values = {"mass": 1.1, "inertia": 0.9, "lift_slope": 1.05, "cm_alpha": 0.8,
              "parasite_drag": 1.2, "tether_modulus": 0.7, "tether_drag": 1.3, "wind": 4.0,
              "gust": 0.2}
    plant, airframe, wind, gust = perturbed(base, values)
    a0, a1 = base.plant.aircraft, plant.aircraft
    assert a1.mass_kg == pytest.approx(1.1 * a0.mass_kg)
    assert a1.inertia_yy_kgm2 == pytest.approx(0.9 * a0.inertia_yy_kgm2)
    assert a1.inertia_xz_kgm2 == pytest.approx(0.9 * a0.inertia_xz_kgm2)
    assert airframe.CL_alpha == pytest.approx(1.05 * base.airframe.CL_alpha)
    assert airframe.Cm_alpha == pytest.approx(0.8 * base.airframe.Cm_alpha)
    assert airframe.CD0 == pytest.approx(1.2 * base.airframe.CD0)
    t0, t1 = base.plant.tether, plant.tether
    assert t1.youngs_modulus_Pa == pytest.approx(0.7 * t0.youngs_modulus_Pa)
    assert t1.drag_coefficient == pytest.approx(1.3 * t0.drag_coefficient)
    assert (wind, gust) == (4.0, 0.2)
    assert plant.ground_station == base.plant.ground_station


def test_the_nominal_point_flies_the_unperturbed_flight():
    from simulation.cycle import run_flight

    base = screening_base("heavy")
    nominal = {"mass": 1.0, "inertia": 1.0, "lift_slope": 1.0, "cm_alpha": 1.0,
               "parasite_drag": 1.0, "tether_modulus": 1.0, "tether_drag": 1.0, "wind": 3.0,
               "gust": 0.3}
    rows = fly_point(base, nominal, [11])
    direct = run_flight("heavy", 3.0, 11, base.controller, "uniform", settings=base.settings)
    assert rows[0]["outcome"] == direct.outcome.value
    assert rows[0]["touchdown_x_m"] == direct.metrics["touchdown_x_m"]
    assert rows[0]["sink_rate_ms"] == direct.metrics["sink_rate_ms"]


def test_point_outputs_use_the_touched_down_flights():
    flights = pd.DataFrame({"outcome": ["landed", "landed", "crash", "off_rails"],
                            "touchdown_x_m": [1.0, 3.0, math.nan, 5.0],
                            "touchdown_y_m": [0.0, 0.2, math.nan, 0.4],
                            "landing_speed_ms": [10.0, 12.0, math.nan, 14.0],
                            "sink_rate_ms": [1.0, 1.2, math.nan, 1.4]})
    out = point_outputs(flights)
    assert out["landed_share"] == 0.5
    assert out["mean_x_m"] == pytest.approx(3.0) and out["std_x_m"] == pytest.approx(2.0)
    assert out["mean_sink_ms"] == pytest.approx(1.2)
    assert math.isnan(point_outputs(flights.iloc[2:3])["std_x_m"])


def test_factor_values_map_the_unit_cube_to_the_ranges():
    values = factor_values(FACTORS, [0.0, 1.0, 0.5, 0.25])
    assert values == pytest.approx({"mass": 0.9, "cm_alpha": 1.2, "wind": 3.0, "gust": 0.2})
