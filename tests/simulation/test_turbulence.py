"""Turbulence as a stated input (simulation.turbulence) and the landing envelope
(simulation.envelope)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from simulation.campaign import campaign_tasks, summarise
from simulation.envelope import envelope_edges, envelope_table, wilson_interval
from simulation.errors import SimulationParameterError
from simulation.plant.dryden import dryden_scales
from simulation.turbulence import LEVELS_W20_MS, Turbulence, parse_intensity


def test_levels_are_mil_f_8785c_knots():
    assert LEVELS_W20_MS["light"] == pytest.approx(15 * 0.514444)
    assert LEVELS_W20_MS["moderate"] == pytest.approx(2 * LEVELS_W20_MS["light"])
    assert LEVELS_W20_MS["severe"] == pytest.approx(3 * LEVELS_W20_MS["light"])
    assert parse_intensity("Moderate") == LEVELS_W20_MS["moderate"]
    assert parse_intensity("12.5") == 12.5 and parse_intensity(4) == 4.0
    assert parse_intensity("auto") is None and parse_intensity(None) is None


@pytest.mark.parametrize("bad", ["gale", -1, 41, math.nan, True, "1e9"])
def test_bad_intensity_names_turbulence(bad):
    with pytest.raises(SimulationParameterError, match="turbulence"):
        parse_intensity(bad)


@pytest.mark.parametrize("kwargs, name", [({"model": "storm"}, "disturbance"),
                                          ({"gust_period_s": 0.0}, "gust_period_s"),
                                          ({"gust_amplitude": 1.5}, "gust_amplitude")])
def test_bad_turbulence_names_the_field(kwargs, name):
    with pytest.raises(SimulationParameterError, match=name):
        Turbulence(**kwargs)


def test_dryden_intensity_is_the_stated_w20_whatever_the_wind():
    rng = np.random.default_rng(3)
    t = np.arange(40_000) * 0.05
    model = Turbulence("dryden", w20_ms="moderate").disturbance()
    table = model.table(t, 6.0, rng)
    expected = dryden_scales(30.0, LEVELS_W20_MS["moderate"])[1]
    # a long record's standard deviation is the MIL-F-8785C intensity, per axis
    np.testing.assert_allclose(table.std(axis=0), expected, rtol=0.1)
    assert Turbulence("dryden").w20_at(6.0) == 6.0 and Turbulence("dryden").w20_at(1.0) == 3.0


def test_uniform_amplitude_bounds_the_samples():
    t = np.arange(2000) * 0.05
    for amp in (0.1, 0.5):
        table = Turbulence("uniform", 0.5, amp).disturbance().table(t, 10.0,
                                                                   np.random.default_rng(1))
        assert np.abs(table).max() <= amp * 10.0 + 1e-12
        assert np.abs(table).max() > 0.8 * amp * 10.0


def test_intensities_share_seeds_and_one_intensity_keeps_the_old_order():
    one = campaign_tasks(["light"], [0, 6], 3, 11, "scheduled")
    two = campaign_tasks(["light"], [0, 6], 3, 11, "scheduled", "dryden", w20s_ms=[4.0, 8.0])
    assert [t.seed for t in two[:6]] == [t.seed for t in one] == [t.seed for t in two[6:]]
    assert [t.w20_ms for t in two] == [4.0] * 6 + [8.0] * 6
    assert [t.index for t in two] == list(range(12))


def test_wilson_interval_is_its_closed_form():
    z = 1.959963984540054
    for k, n in [(0, 10), (7, 10), (100, 100), (57, 60)]:
        p = k / n
        centre = (p + z * z / (2 * n)) / (1 + z * z / n)
        half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
        assert wilson_interval(k, n) == pytest.approx((max(0.0, centre - half),
                                                       min(1.0, centre + half)), abs=1e-12)
    assert all(math.isnan(v) for v in wilson_interval(0, 0))


def _flights(shares: dict[float, list[str]]) -> pd.DataFrame:
    rows = [{"aircraft": "light", "wind_ms": 0.0, "w20_ms": w, "outcome": o}
            for w, outcomes in shares.items() for o in outcomes]
    return pd.DataFrame(rows)


def test_envelope_edge_interpolates_between_the_bracketing_intensities():
    flights = _flights({2.0: ["landed"] * 10, 6.0: ["landed"] * 9 + ["crash"],
                        4.0: ["landed"] * 10})
    table = envelope_table(flights)
    assert list(table["w20_ms"]) == [2.0, 4.0, 6.0]
    assert table["crash_share"].tolist() == [0.0, 0.0, 0.1]
    # share 1.0 at 4 m/s, 0.9 at 6 m/s: 0.95 is crossed half-way
    assert envelope_edges(table, 0.95)["light"] == pytest.approx(5.0)
    assert envelope_edges(table, 0.85)["light"] is None
    assert envelope_edges(envelope_table(_flights({1.0: ["stall"]})), 0.5)["light"] == 1.0


def test_summary_splits_by_intensity_only_when_several_were_flown():
    flights = _flights({2.0: ["landed", "aborted"], 6.0: ["stall", "landed"]})
    flights["touchdown_x_m"] = flights["touchdown_y_m"] = flights["landing_speed_ms"] = 0.0
    table = summarise(flights)
    assert list(table["w20_ms"]) == [2.0, 6.0]
    assert list(table["aborted_pct"]) == [50.0, 0.0] and list(table["failure_pct"]) == [0, 50]
    assert "w20_ms" not in summarise(flights[flights.w20_ms == 2.0]).columns
