"""studies.design_flight: one design sized and made a plant, by the sizing CLI's names."""

from __future__ import annotations

import pytest

from sizing import SizingInputs, sweep
from studies import DESIGN_OPTIONS, DesignParamError, design_inputs_from_params, sized_plant


def test_inputs_are_completed_with_the_sizing_defaults():
    inputs = design_inputs_from_params({"wingspan": 5})
    assert set(inputs) == set(DESIGN_OPTIONS)
    assert inputs["wingspan"] == 5.0 and inputs["wing_loading"] == 15.0
    assert inputs["battery_energy_density"] == 150.0  # the CLI's unit, Wh/kg


def test_the_sizing_row_is_the_sizing_package_s():
    row, sized = sized_plant(design_inputs_from_params({"wingspan": 20, "viscous_friction": 1}))
    ref = sweep(SizingInputs(wingspan_m=20.0, viscous_friction_kg_s=1.0)).iloc[0]
    assert row["ground_power_W"] == pytest.approx(ref["ground_power_W"], rel=1e-12)
    assert sized.design.takeoff_speed_ms == pytest.approx(ref["takeoff_speed_ms"], rel=1e-12)
    assert sized.plant.aircraft.mass_kg == pytest.approx(ref["total_mass_kg"], rel=1e-12)


@pytest.mark.parametrize(("design", "field", "words"), [
    ({"span": 3}, "design.span", "not a sizing input"),
    ({"wingspan": "ten"}, "design.wingspan", "one number"),
    ({"wingspan": True}, "design.wingspan", "one number"),
    ({"wingspan": -2}, "design.wingspan", "> 0"),
    ({"propeller_efficiency": 1.5}, "design.propeller_efficiency", "<= 1"),
    ([], "design", "an object"),
    ({"wing_loading": 60, "target_height": 3000}, "design", "infeasible"),
    ({"lift_coefficient": 1.58}, "design.lift_coefficient", "cannot be flown"),
])
def test_bad_designs_name_the_field(design, field, words):
    with pytest.raises(DesignParamError, match=words) as err:
        sized_plant(design_inputs_from_params(design))
    assert err.value.field == field


def test_an_empty_design_is_the_sizing_s_defaults():
    row, sized = sized_plant(design_inputs_from_params({}))
    assert row["wingspan_m"] == 10.0 and sized.plant.aircraft.mass_kg == pytest.approx(
        row["total_mass_kg"])


def test_a_plant_error_names_the_sizing_input_to_fix():
    with pytest.raises(DesignParamError) as err:
        sized_plant(design_inputs_from_params({"wingspan": 1, "wing_loading": 5,
                                               "viscous_friction": 30}))
    assert err.value.field == "design.viscous_friction"


@pytest.mark.parametrize("design", [{"drag_coefficient": 1e300}, {"drag_coefficient": 1e-300},
                                    {"wingspan": 1e-300}, {"lift_coefficient": 1e300}])
def test_extreme_inputs_are_refused_not_raised(design):
    with pytest.raises(DesignParamError):
        sized_plant(design_inputs_from_params(design))
