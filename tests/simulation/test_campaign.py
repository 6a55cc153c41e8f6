"""Campaign bookkeeping: seeds, order, parallelism, cancellation and the Table 20.3 summary.

The flight here is a cheap stand-in (a deterministic function of the seed), so these tests check
the machinery; the physics of a flight is tested with the plant.
"""

import numpy as np
import pandas as pd
import pytest

from simulation.campaign import (
    campaign_tasks,
    derive_seeds,
    run_campaign,
    summarise,
)
from simulation.reference import table_20_3


def fake_flight(task):
    rng = np.random.default_rng(task.seed)
    u = rng.uniform()
    outcome = "landed" if u < 0.7 else "off_rails" if u < 0.9 else "stall"
    touched = outcome != "stall"
    return {
        "outcome": outcome,
        "touchdown_x_m": rng.normal(0.1, 0.2) if touched else np.nan,
        "touchdown_y_m": rng.normal(0.0, 0.05) if touched else np.nan,
        "landing_speed_ms": rng.normal(15.0, 2.0) if touched else np.nan,
    }


def test_seeds_are_reproducible_distinct_and_prefix_stable():
    a, b = derive_seeds(42, 100), derive_seeds(42, 100)
    assert a == b and len(set(a)) == 100
    assert derive_seeds(43, 5) != a[:5]
    tasks = campaign_tasks(["light", "heavy"], [0, 2], 3, master_seed=42)
    assert [t.index for t in tasks] == list(range(12))
    assert [(t.aircraft, t.wind_ms) for t in tasks[:4]] == [("light", 0.0)] * 3 + [("light", 2.0)]


def test_parallel_and_serial_campaigns_agree_row_for_row():
    tasks = campaign_tasks(["light", "heavy"], [0, 4], 6, master_seed=7)
    serial = run_campaign(tasks, workers=1, flight=fake_flight)
    parallel = run_campaign(tasks, workers=2, flight=fake_flight)
    pd.testing.assert_frame_equal(serial.flights, parallel.flights)
    assert list(serial.flights["index"]) == list(range(24)) and not serial.partial


def test_cancel_keeps_the_flights_done_and_marks_partial():
    tasks = campaign_tasks(["light"], [0], 20, master_seed=1)
    done = []
    result = run_campaign(tasks, workers=1, flight=fake_flight,
                          progress=lambda d, n: done.append(d),
                          should_cancel=lambda: len(done) >= 5)
    assert result.partial and len(result.flights) == 5 and done == [1, 2, 3, 4, 5]


def test_summary_in_the_layout_of_table_20_3():
    tasks = campaign_tasks(["light", "heavy"], [0, 6], 40, master_seed=3)
    flights = run_campaign(tasks, workers=1, flight=fake_flight).flights
    summary = summarise(flights)
    assert set(table_20_3().columns) - {"failure_pct"} <= set(summary.columns)
    for _, row in summary.iterrows():
        group = flights[(flights.aircraft == row.aircraft) & (flights.wind_ms == row.wind_ms)]
        down = group[group.outcome.isin(["landed", "off_rails"])]
        assert row.flights == 40
        assert row.landed_pct + row.off_rails_pct + row.failure_pct == pytest.approx(100.0)
        assert row.failure_pct == pytest.approx(100 * (group.outcome == "stall").mean())
        assert row.mean_x_m == pytest.approx(np.mean(down.touchdown_x_m))
        assert row.std_y_m == pytest.approx(np.std(down.touchdown_y_m, ddof=1))
        assert row.mean_speed_ms == pytest.approx(np.mean(down.landing_speed_ms))


def test_empty_campaign_summary_has_the_columns():
    assert list(summarise(pd.DataFrame()).columns)[:3] == ["aircraft", "wind_ms", "flights"]
