"""The simulation kinds with the real simulation package, on both backends.

Skipped while ``simulation`` (issue 3) or its full cycle (issue 4: ``simulation.run.flight_row``,
``run_flight``) is not part of the checkout; the interface itself is tested in test_kinds.py.
"""

from __future__ import annotations

import importlib
import importlib.util

import pandas as pd
import pytest

from jobs import kinds

from .conftest import wait_finished


def _has(module: str, attr: str | None = None) -> bool:
    try:
        if importlib.util.find_spec(module) is None:
            return False
        return attr is None or hasattr(importlib.import_module(module), attr)
    except ImportError:
        return False


pytestmark = pytest.mark.skipif(not _has("simulation.run"), reason="simulation/ not here yet")


def test_takeoff_job_matches_a_direct_run(service):
    from simulation.run import run_takeoff

    assert "takeoff" in kinds.KINDS
    job = service.submit("takeoff", {"aircraft": "heavy", "wind": 2, "duration": 3})
    status = wait_finished(service, job, 120)
    assert status["status"] == "succeeded", status
    direct = run_takeoff("heavy", wind_ms=2.0, duration_s=3.0)
    summary = status["summary"]
    assert summary["outcome"] == direct.outcome.value
    assert summary["liftoff_distance_m"] == pytest.approx(direct.metrics["liftoff_distance_m"])
    assert summary["invariants"]["passed"] is True
    from simulation.analytic import takeoff_comparison
    from simulation.plant.presets import plant_preset

    expected = takeoff_comparison(direct.metrics, plant_preset("heavy"))
    assert summary["eq20_4"] == pytest.approx({k: float(v) for k, v in expected.items()})
    result = service.result(job)
    series = result.tables["timeseries"]
    pd.testing.assert_series_equal(series["altitude_m"], direct.timeseries["altitude_m"]
                                   .reset_index(drop=True), check_names=False)
    assert result.tables["events"]["kind"].tolist() == [e.kind for e in direct.events]


def test_takeoff_params_use_the_simulation_cli_checks(inline_service):
    from jobs import JobParamsError

    with pytest.raises(JobParamsError, match=r"\[0, 20\] m/s") as err:
        inline_service.submit("takeoff", {"wind": 25})
    assert err.value.field == "wind"
    with pytest.raises(JobParamsError) as err:
        inline_service.submit("takeoff", {"duration": 4000})
    assert err.value.field == "duration"


@pytest.mark.skipif(not _has("simulation.run", "flight_row"),
                    reason="simulation.run.flight_row (issue 4) not here yet")
def test_small_campaign_job(service):
    from simulation.campaign import campaign_tasks, run_campaign

    params = {"aircraft": "light", "wind": [2], "flights": 2, "seed": 5, "chunk_flights": 1}
    job = service.submit("campaign", params)
    status = wait_finished(service, job, 600)
    assert status["status"] == "succeeded", status
    flights = service.result(job).tables["flights"]
    direct = run_campaign(campaign_tasks(["light"], [2.0], 2, 5, "chapter"), workers=1).flights
    pd.testing.assert_frame_equal(flights, direct, check_dtype=False)
    assert status["summary"]["table_20_3"][0]["flights"] == 2
