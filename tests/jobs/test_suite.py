"""The job suite, run once per backend: embedded (process pool, SQLite) and Celery (real Redis,
real ``celery worker`` processes, PostgreSQL)."""

from __future__ import annotations

import re
import time

import numpy as np
import pandas as pd
import pytest

import sizing
from jobs import JobParamsError
from jobs.store import Store

from .conftest import wait_finished, wait_for


def test_sweep_job_matches_the_sizing_package(service):
    job = service.submit("sweep", {"wingspan": [1.6, 10], "wing_loading": "2:25:0.5",
                                   "viscous_friction": 0.1})
    status = wait_finished(service, job, 60)
    assert status["status"] == "succeeded", status
    assert status["progress"] == 1.0 and status["message"] == "94 / 94 designs"
    assert status["started_at"] and status["finished_at"] >= status["started_at"]
    designs = service.result(job).tables["designs"]
    expected = sizing.sweep(wingspan_m=np.array([1.6, 10]),
                            wing_loading_kg_m2=np.arange(2, 25.001, 0.5),
                            viscous_friction_kg_s=np.array([0.1]))
    pd.testing.assert_frame_equal(designs, expected)
    assert status["summary"]["designs"] == 94
    assert status["summary"]["ground_power_W_max"] == pytest.approx(
        expected["ground_power_W"].max())


def test_campaign_every_flight_once_and_repeatable(service):
    params = {"flights": 12, "wind": [4, 8], "seed": 42, "chunk_flights": 5, "sleep_ms": 2}
    first, second = service.submit("selftest_campaign", params), service.submit(
        "selftest_campaign", params)
    a, b = wait_finished(service, first), wait_finished(service, second)
    assert a["status"] == b["status"] == "succeeded" and not a["partial"]
    fa = service.result(first).tables["flights"]
    fb = service.result(second).tables["flights"]
    assert sorted(fa["flight_index"]) == list(range(24))
    assert fa["flight_index"].is_unique
    assert list(fa["wind_ms"]) == [4.0] * 12 + [8.0] * 12
    pd.testing.assert_frame_equal(fa, fb)  # same params and seed -> same numbers
    assert a["summary"] == b["summary"]
    assert a["seed"] == 42 and a["message"] == "24 / 24 flights"
    other = service.submit("selftest_campaign", {**params, "seed": 43})
    wait_finished(service, other)
    assert not np.allclose(service.result(other).tables["flights"]["touchdown_x_m"],
                           fa["touchdown_x_m"])


def test_cancel_mid_campaign_keeps_the_finished_flights(service):
    params = {"flights": 400, "seed": 7, "chunk_flights": 4, "sleep_ms": 20}
    job = service.submit("selftest_campaign", params)
    running = wait_for(lambda: (s := service.status(job))["units_done"] >= 8 and s, 60,
                       what="some flights done")
    assert running["status"] == "running" and 0 < running["progress"] < 1
    assert re.fullmatch(r"\d+ / 400 flights", running["message"]), running["message"]
    t0 = time.monotonic()
    service.cancel(job)
    status = wait_finished(service, job, 10)
    stop_s = time.monotonic() - t0
    assert status["status"] == "cancelled" and status["partial"] is True
    assert stop_s < 2.0, f"cancel took {stop_s:.2f} s"
    flights = service.result(job).tables["flights"]
    assert 8 <= len(flights) < 400 and flights["flight_index"].is_unique
    assert status["summary"]["flights"] == len(flights) == status["units_done"]
    # the kept flights are exactly what a full run gives for them
    from jobs import kinds

    plan = {f["flight_index"]: f["seed"] for f in kinds.campaign_flights(
        kinds.get("selftest_campaign").validate(params))}
    assert all(plan[i] == s for i, s in zip(flights["flight_index"], flights["seed"],
                                            strict=True))
    again = service.cancel(job)  # idempotent
    assert again["status"] == "cancelled"


def test_cancel_a_queued_job_is_immediate(service):
    blocker = service.submit("selftest_campaign", {"flights": 40, "chunk_flights": 1,
                                                   "sleep_ms": 25, "seed": 1})
    job = service.submit("selftest_campaign", {"flights": 10, "seed": 2})
    status = service.cancel(job)
    assert status["status"] == "cancelled" and status["partial"] is False
    service.cancel(blocker)
    wait_finished(service, blocker, 10)


def test_failing_job_reports_failed_with_its_message(service):
    job = service.submit("selftest_campaign", {"flights": 10, "chunk_flights": 2, "seed": 3,
                                               "fail_flight": 5, "fail_message": "rail jammed"})
    status = wait_finished(service, job, 30)
    assert status["status"] == "failed"
    assert status["error"] == "flight 5: rail jammed"
    with pytest.raises(Exception, match="failed: flight 5: rail jammed"):
        service.result(job)


def test_bad_params_are_refused_at_submission(service):
    before = service.store.count_runs()
    with pytest.raises(JobParamsError) as err:
        service.submit("selftest_campaign", {"flights": 2001})
    assert err.value.field == "flights"
    with pytest.raises(JobParamsError) as err:
        service.submit("sweep", {"wingspan": "1:2000:1", "wing_loading": "1:3000:1"})
    assert err.value.field == "wing_loading" and "4,000,000" in str(err.value)
    assert service.store.count_runs() == before


def test_reopened_store_holds_everything(service):
    job = service.submit("selftest_campaign", {"flights": 6, "seed": 11, "chunk_flights": 2})
    status = wait_finished(service, job)
    flights = service.result(job).tables["flights"]
    reopened = Store(service.store.url, service.store.schema)  # a fresh process would do this
    try:
        run = reopened.get_run(job)
        assert run.status == "succeeded" and run.seed == 11 and run.params["flights"] == 6
        assert run.code_version == status["code_version"] != ""
        assert run.summary == status["summary"]
        pd.testing.assert_frame_equal(reopened.load_table(job, "flights"), flights)
        assert job in [r.id for r in reopened.list_runs(kind="selftest_campaign", limit=1000)]
    finally:
        reopened.dispose()


def test_health_reports_store_and_broker(service):
    health = service.health()
    assert health["ok"] and health["store"] == "ok"
    assert health["broker"] == ("ok" if service.backend.name == "celery" else None)
