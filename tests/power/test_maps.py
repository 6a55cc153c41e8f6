"""The map's year of many designs against one design's full evaluation."""

import numpy as np
import pandas as pd
import pytest

import sizing
from power.evaluate import evaluate_design
from power.maps import MAP_COLUMNS, annual_energy_map
from power.site import weibull_site


@pytest.fixture(scope="module")
def grid():
    return sizing.sweep(wing_loading_kg_m2=np.array([3.0, 12.0, 25.0]),
                        wingspan_m=np.array([2.0, 10.0]))


def _map_and_designs(grid, site):
    """The site's map of the grid, each design's own evaluation, and the map's annual energy
    checked against it (within 3 %, or a thousandth of the rated year)."""
    m = annual_energy_map(grid, site)
    for index, row in grid.iterrows():
        dp = evaluate_design(row.to_dict(), site)
        rated_energy = dp.features.rated_power_W * 8766 / 1e6
        assert m.loc[index, "annual_energy_MWh"] == pytest.approx(
            dp.annual.annual_energy_MWh, rel=0.03, abs=1e-3 * rated_energy)
        yield m, index, dp


@pytest.mark.parametrize("scale", [7.0, 10.0])
def test_the_map_agrees_with_each_designs_own_year(grid, scale):
    for m, index, dp in _map_and_designs(grid, weibull_site(scale, 2.0)):
        assert m.loc[index, "rated_power_W"] == pytest.approx(dp.features.rated_power_W,
                                                              rel=0.01)
        # the map reads the cut-in off its 1 m/s curve: the first wind at or above it
        assert dp.features.cut_in_wind_ms <= m.loc[index, "cut_in_wind_ms"] < (
            dp.features.cut_in_wind_ms + 1.0 + 1e-9)
        cf = m.loc[index, "capacity_factor"]
        assert cf == pytest.approx(m.loc[index, "annual_energy_MWh"]
                                   / (m.loc[index, "rated_power_W"] * 8766 / 1e6), rel=1e-12)


def test_an_infeasible_design_has_no_numbers():
    rows = sizing.sweep(wingspan_m=np.array([10.0]), battery_energy_density_Wh_kg=np.array(
        [150.0, 1.0]), wing_loading_kg_m2=25.0)
    assert not rows["feasible"].all()
    m = annual_energy_map(rows, weibull_site(8.5, 2.0))
    bad = rows.index[~rows["feasible"].astype(bool)]
    assert m.loc[bad, list(MAP_COLUMNS)].isna().all().all()
    good = rows.index[rows["feasible"].astype(bool)]
    assert np.isfinite(m.loc[good, "annual_energy_MWh"].to_numpy(float)).all()


def test_an_empty_grid_gives_an_empty_map():
    rows = sizing.sweep(wingspan_m=10.0).iloc[:0]
    m = annual_energy_map(rows, weibull_site(8.5, 2.0))
    assert isinstance(m, pd.DataFrame) and len(m) == 0 and list(m.columns) == list(MAP_COLUMNS)


def test_a_site_at_another_height_moves_the_maps_curve_as_the_designs(grid):
    checked = list(_map_and_designs(grid, weibull_site(7.0, 2.0, reference_height_m=10.0)))
    assert len(checked) == len(grid)


def test_a_low_aspect_ratio_design_keeps_a_retraction_drag():
    from power.design import PowerRules, system_for_design

    rows = sizing.sweep(wingspan_m=10.0, aspect_ratio=4.0, lift_coefficient=2.0)
    system = system_for_design(rows.iloc[0])
    assert system.wing.retraction_drag_coefficient >= PowerRules().zero_lift_drag_min
    m = annual_energy_map(rows, weibull_site(8.5, 2.0))
    assert np.isfinite(m["annual_energy_MWh"].to_numpy(float)).all()
