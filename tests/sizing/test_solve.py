"""Inverse sizing (sizing.solve): monotonicity, the solved value at its budget, brute force."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sizing import SizingInputs, size
from sizing.solve import BUDGETS, FREE_INPUTS, SEARCH_RANGES, SolveError, solve

QUANTITIES = {"P_g": "ground_power_W", "P_ob": "onboard_power_W", "A_g": "ground_area_m2",
              "dm": "added_mass_kg", "v*": "takeoff_speed_ms"}
#: the module docstring's table: +1 increasing, -1 decreasing, 0 constant
DIRECTION = {
    "wing_loading_kg_m2": {"P_g": 1, "P_ob": 1, "A_g": 0, "dm": 1, "v*": 1},
    "wingspan_m": {"P_g": 1, "P_ob": 1, "A_g": 1, "dm": 1, "v*": 0},
    "rail_length_m": {"P_g": -1, "P_ob": 0, "A_g": 1, "dm": 0, "v*": 0},
}

points = st.fixed_dictionaries({
    "wingspan_m": st.floats(1.0, 30.0), "aspect_ratio": st.floats(5.0, 20.0),
    "wing_loading_kg_m2": st.floats(2.0, 25.0), "rail_length_m": st.floats(3.0, 40.0),
    "lift_coefficient": st.floats(0.6, 1.8), "drag_coefficient": st.floats(0.03, 0.2),
    "viscous_friction_kg_s": st.floats(0.0, 2.0), "target_height_m": st.floats(20.0, 300.0),
    "climb_rate_ms": st.floats(0.5, 3.0),
})


@given(points, st.sampled_from(list(DIRECTION)))
@settings(max_examples=60, deadline=None)
def test_the_budget_quantities_are_monotone_as_the_table_says(point, free):
    values = np.geomspace(0.5, 2.0, 41) * point[free]
    r = size(SizingInputs(**{**point, free: values}))
    ok = r.feasible
    if free == "wing_loading_kg_m2":  # feasible below a largest w_l: a prefix
        assert not np.any(np.diff(ok.astype(int)) > 0)
    else:  # all or none
        assert ok.all() or not ok.any()
    for symbol, column in QUANTITIES.items():
        q = np.asarray(getattr(r, column))[ok]
        if q.size < 2:
            continue
        diff = np.diff(q)
        scale = 1e-12 * np.abs(q).max()
        sign = DIRECTION[free][symbol]
        if sign > 0:
            assert (diff > 0).all(), (symbol, free)
        elif sign < 0:
            assert (diff < 0).all(), (symbol, free)
        else:
            assert (np.abs(diff) <= scale).all(), (symbol, free)


budgets = st.fixed_dictionaries({}, optional={
    "max_ground_power": st.floats(50.0, 2e5), "max_onboard_power": st.floats(20.0, 5e4),
    "max_ground_area": st.floats(20.0, 3000.0), "max_added_mass": st.floats(0.05, 50.0),
    "max_takeoff_speed": st.floats(5.0, 30.0)})


def _meets(r, b: dict, i=None) -> bool:
    for name, limit in b.items():
        q = np.asarray(getattr(r, BUDGETS[name][0])).reshape(-1)
        q = q if i is None else q[i:i + 1]
        if not (q <= limit).all():
            return False
    return bool(np.asarray(r.feasible).all())


@given(points, st.sampled_from(list(FREE_INPUTS)), st.sampled_from(["max", "min"]), budgets)
@settings(max_examples=120, deadline=None)
def test_the_solved_value_meets_every_budget_and_one_step_on_breaks_the_binding_one(
        point, free, direction, b):
    column = FREE_INPUTS[free]
    others = {k: v for k, v in point.items() if k != column}
    row = solve(SizingInputs(**others), free, direction, b).iloc[0]
    lo, hi = SEARCH_RANGES[column]
    if not math.isfinite(row[column]):
        assert row["reason"], row
        # nothing in the range meets them: a dense look finds nothing either
        xs = np.geomspace(lo, hi, 4001)
        r = size(SizingInputs(**{**others, column: xs}))
        good = np.ones(xs.size, dtype=bool) & r.feasible
        for name, limit in b.items():
            good &= np.asarray(getattr(r, BUDGETS[name][0])) <= limit
        assert not good.any(), (row["reason"], xs[good][:3])
        return
    x = float(row[column])
    assert lo <= x <= hi and row["reason"] == ""
    here = size(SizingInputs(**{**others, column: x}))
    assert _meets(here, b), (point, free, direction, b, dict(row))
    step = x * (1 + 1e-6) if direction == "max" else x * (1 - 1e-6)
    if row["limited_by"] == "range":
        assert x == pytest.approx(hi if direction == "max" else lo, rel=1e-12)
        return
    beyond = size(SizingInputs(**{**others, column: step}))
    if row["limited_by"] == "feasibility":
        assert not beyond.feasible
        return
    name = next(n for n, (_c, symbol, _u) in BUDGETS.items() if symbol == row["limited_by"])
    assert float(getattr(beyond, BUDGETS[name][0])) > b[name], row


@given(points, st.sampled_from(list(FREE_INPUTS)), budgets)
@settings(max_examples=40, deadline=None)
def test_against_a_dense_sweep(point, free, b):
    """The largest value of a dense sweep that meets the budgets lies just below the solved
    one (the solve is the sweep's limit)."""
    column = FREE_INPUTS[free]
    others = {k: v for k, v in point.items() if k != column}
    x = float(solve(SizingInputs(**others), free, "max", b).iloc[0][column])
    xs = np.geomspace(*SEARCH_RANGES[column], 20001)
    r = size(SizingInputs(**{**others, column: xs}))
    good = r.feasible.copy()
    for name, limit in b.items():
        good &= np.asarray(getattr(r, BUDGETS[name][0])) <= limit
    if not good.any():
        assert math.isnan(x)
        return
    best = xs[good].max()
    ratio = xs[1] / xs[0]
    assert best <= x * (1 + 1e-12) and x <= best * ratio * (1 + 1e-12), (best, x)


def test_a_grid_is_solved_point_by_point():
    spans = np.array([2.0, 5.0, 10.0, 20.0])
    frame = solve(None, "wing-loading", "max", {"max_ground_power": 3e4,
                                                "max_onboard_power": 1e4}, wingspan_m=spans)
    assert list(frame["wingspan_m"]) == list(spans)
    assert list(frame["limited_by"]) == ["P_g", "P_g", "P_g", "P_ob"]
    assert (frame["ground_power_W"] <= 3e4).all() and (frame["onboard_power_W"] <= 1e4).all()
    # the larger the span, the lighter the wing the same budgets allow
    assert (np.diff(frame["wing_loading_kg_m2"]) < 0).all()
    assert (frame["battery_energy_density_Wh_kg"] == 150.0).all()  # the input's own unit


def test_budgets_that_cannot_be_met_are_reported():
    r = solve(None, "rail-length", "min", {"max_ground_power": 3e4, "max_ground_area": 200},
              wingspan_m=np.array([10.0])).iloc[0]
    assert math.isnan(r["rail_length_m"]) and "conflict" in r["reason"]
    assert "P_g" in r["reason"] and "A_g" in r["reason"]
    r = solve(None, "wingspan", "max", {"max_takeoff_speed": 5.0}).iloc[0]
    assert math.isnan(r["wingspan_m"]) and "v* is over its budget for every wingspan" in \
        r["reason"]
    r = solve(None, "wing-loading", "max", {"max_ground_area": 10.0}).iloc[0]
    assert math.isnan(r["wing_loading_kg_m2"]) and "A_g" in r["reason"]
    r = solve(None, "wing-loading", "max", {"max_ground_power": 1e-3}).iloc[0]
    assert math.isnan(r["wing_loading_kg_m2"]) and "already at" in r["reason"]


@pytest.mark.parametrize("kwargs, name", [
    ({"free": "chord"}, "for"), ({"direction": "up"}, "direction"),
    ({"budgets": {"max_cost": 3}}, "max_cost"), ({"budgets": {"max_ground_power": -1}},
                                                 "max_ground_power"),
    ({"within": (5.0, 1.0)}, "within"), ({"wing_loading_kg_m2": np.array([3.0])},
                                         "wing_loading_kg_m2"),
])
def test_bad_requests_name_the_argument(kwargs, name):
    with pytest.raises(SolveError) as err:
        solve(None, **{"free": "wing-loading", "direction": "max", **kwargs})
    assert err.value.name == name
