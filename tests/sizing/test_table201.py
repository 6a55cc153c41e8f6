"""Table 20.1 reproduced from Eqs. (20.1)-(20.8) with the default equipment densities."""

import pytest

from sizing import size
from sizing.compare import table201, table201_comparison
from sizing.reference import TABLE_20_1_INPUTS, TABLE_20_1_PRINTED


def _ours(aircraft):
    return {k: v.item() for k, v in size(TABLE_20_1_INPUTS[aircraft]).as_dict().items()}


@pytest.mark.parametrize("aircraft", ["Aircraft 2", "Aircraft 3"])
@pytest.mark.parametrize(
    "quantity, scale, digits",
    [("takeoff_speed_no_dm_ms", 1.0, 1), ("ground_power_W", 1e-3, 0),
     ("onboard_power_W", 1e-3, 0), ("mech_power_W", 1e-3, 0), ("added_mass_kg", 1.0, 0)],
)
def test_large_wings_round_to_the_printed_values(aircraft, quantity, scale, digits):
    printed = TABLE_20_1_PRINTED[aircraft][quantity] * scale
    assert round(_ours(aircraft)[quantity] * scale, digits) == pytest.approx(printed)


@pytest.mark.parametrize("aircraft", list(TABLE_20_1_INPUTS))
def test_ground_area_within_one_square_metre(aircraft):
    assert abs(_ours(aircraft)["ground_area_m2"] - TABLE_20_1_PRINTED[aircraft]["ground_area_m2"]) \
        <= 1.0


def test_small_wing_added_mass_within_one_kilogram():
    # the chapter prints 2 kg; the equations give about 1.2 kg (see docs: rounding upstream)
    assert abs(_ours("Aircraft 1")["added_mass_kg"] - 2.0) <= 1.0


@pytest.mark.parametrize("aircraft", list(TABLE_20_1_INPUTS))
def test_geometry_matches_exactly(aircraft):
    ours = _ours(aircraft)
    for q in ("chord_m", "wing_area_m2", "mass_kg"):
        assert ours[q] == pytest.approx(TABLE_20_1_PRINTED[aircraft][q], rel=1e-12)


def test_takeoff_speed_with_added_mass_is_higher_than_printed():
    ours = _ours("Aircraft 2")
    assert ours["takeoff_speed_ms"] > ours["takeoff_speed_no_dm_ms"]
    assert ours["takeoff_speed_ms"] == pytest.approx(15.9, abs=0.05)


def test_comparison_table_has_every_aircraft_and_relative_differences():
    long = table201_comparison()
    assert set(long["aircraft"]) == set(TABLE_20_1_INPUTS)
    row = long[(long.aircraft == "Aircraft 2") & (long.quantity == "ground_power_W")].iloc[0]
    assert row["relative_difference"] == pytest.approx((row["ours"] - 31e3) / 31e3)
    assert list(table201()["wingspan_m"]) == [5.0, 10.0, 20.0]
