"""Property-based tests: input validation and monotonicity."""

import math
from dataclasses import fields, replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sizing import SizingInputError, SizingInputs, size
from sizing.inputs import INPUT_RULES, check_input

NAMES = [f.name for f in fields(SizingInputs)]
BAD_EVERYWHERE = [math.nan, -1.0, -1e-300]


@given(name=st.sampled_from(NAMES), value=st.sampled_from(BAD_EVERYWHERE))
def test_negative_or_nan_is_rejected_naming_the_input(name, value):
    with pytest.raises(SizingInputError) as err:
        SizingInputs(**{name: value})
    assert name in str(err.value) and "must be" in str(err.value)


@given(name=st.sampled_from([n for n in NAMES if not INPUT_RULES[n][4]]),
       sign=st.sampled_from([1.0, -1.0]))
def test_infinity_rejected_where_not_meaningful(name, sign):
    with pytest.raises(SizingInputError, match=name):
        SizingInputs(**{name: sign * math.inf})


@given(value=st.floats(min_value=1.0000001, max_value=1e9) | st.just(0.0))
def test_efficiency_outside_unit_interval_rejected(value):
    with pytest.raises(SizingInputError, match="propeller_efficiency"):
        SizingInputs(propeller_efficiency=value)


@given(name=st.sampled_from([n for n, r in INPUT_RULES.items() if not r[1]]))
def test_zero_rejected_for_strictly_positive_inputs(name):
    with pytest.raises(SizingInputError, match=name):
        SizingInputs(**{name: 0.0})


@pytest.mark.parametrize("value", [-1.0, 0.0, math.nan, math.inf, 0.5, 2.0, 1e6])
@pytest.mark.parametrize("name", sorted(INPUT_RULES))
def test_one_input_is_checked_as_the_whole_inputs_check_it(name, value):
    """check_input (a form's check of one field) refuses what SizingInputs refuses, with the
    same message."""
    try:
        SizingInputs(**{name: value})
    except SizingInputError as err:
        with pytest.raises(SizingInputError) as one:
            check_input(name, value)
        assert str(one.value) == str(err)
    else:
        check_input(name, value)
    with pytest.raises(KeyError, match="'span' is not a sizing input"):
        check_input("span", 1.0)


def test_a_bad_element_inside_an_array_is_found():
    with pytest.raises(SizingInputError, match="wingspan_m=-2"):
        SizingInputs(wingspan_m=np.array([1.0, 3.0, -2.0]))
    with pytest.raises(SizingInputError, match="non-empty"):
        SizingInputs(wingspan_m=np.array([]))


designs = st.fixed_dictionaries({
    "wingspan_m": st.floats(0.3, 60.0),
    "aspect_ratio": st.floats(4.0, 25.0),
    "lift_coefficient": st.floats(0.3, 2.0),
    "drag_coefficient": st.floats(0.02, 0.4),
    "climb_rate_ms": st.floats(0.2, 5.0),
    "propeller_efficiency": st.floats(0.2, 1.0),
    "rail_length_m": st.floats(1.0, 100.0),
    "target_height_m": st.floats(0.0, 500.0),
    "battery_energy_density_Wh_kg": st.floats(5.0, 400.0),
})


@settings(max_examples=60, deadline=None)
@given(d=designs, lo=st.floats(1.0, 40.0), factor=st.floats(1.01, 3.0))
def test_more_wing_loading_more_ground_power(d, lo, factor):
    r = size(replace(SizingInputs(**d), wing_loading_kg_m2=np.array([lo, lo * factor])))
    if r.feasible.all():
        assert r.ground_power_W[1] > r.ground_power_W[0]
        assert r.onboard_power_W[1] > r.onboard_power_W[0]
        assert r.added_mass_kg[1] >= r.added_mass_kg[0]


@settings(max_examples=60, deadline=None)
@given(d=designs, wl=st.floats(1.0, 60.0))
def test_outputs_finite_where_feasible_and_nan_where_not(d, wl):
    r = size(SizingInputs(wing_loading_kg_m2=wl, **d))
    values = np.array([r.added_mass_kg, r.ground_power_W, r.onboard_power_W, r.thrust_N])
    if r.feasible:
        assert np.isfinite(values).all() and r.added_mass_kg >= 0
    else:
        assert np.isnan(values).all()
