"""The run store on SQLite and on the real PostgreSQL server."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from jobs.store import Store, database_url
from jobs.worker import execute_chunk, try_finish


def _run(store: Store, n_chunks: int = 3) -> str:
    return store.create_run("selftest_campaign", {"flights": 6, "wind": [0.0], "seed": 5,
                                                  "chunk_flights": 2, "sleep_ms": 0,
                                                  "fail_flight": None, "fail_message": "x"},
                            seed=5, n_chunks=n_chunks, units_total=6, unit_name="flights",
                            backend="inline")


def test_chunk_delivered_twice_is_stored_once(any_store):
    store = any_store
    run = _run(store)
    frame = pd.DataFrame({"flight_index": [0, 1], "x": [0.5, np.nan]})
    assert store.claim_chunk(run, 0)
    assert store.complete_chunk(run, 0, tables={"flights": frame}, summary={"n": 2}, units=2,
                                partial=False)
    # the second delivery: claims nothing, stores nothing
    assert not store.claim_chunk(run, 0)
    assert not store.complete_chunk(run, 0, tables={"flights": frame}, summary={"n": 2},
                                    units=2, partial=False)
    assert store.table_rows(run, "flights") == 2
    assert store.get_run(run).units_done == 2
    pd.testing.assert_frame_equal(store.load_table(run, "flights"), frame)
    [row] = store.chunk_rows(run)
    assert row["state"] == "done" and row["attempts"] == 1


def test_execute_chunk_twice_runs_once_and_finishes_once(any_store):
    store = any_store
    run = _run(store)
    assert [execute_chunk(store, run, i) for i in (0, 1, 1, 2)] == [
        "stored", "stored", "already final", "stored"]
    assert execute_chunk(store, run, 0) == "run succeeded"
    record = store.get_run(run)
    assert record.status == "succeeded" and record.summary["flights"] == 6
    assert try_finish(store, run) is None  # finishing happens once
    assert list(store.load_table(run, "flights")["flight_index"]) == list(range(6))


def test_a_failed_run_logs_job_finished_once(any_store, caplog):
    store = any_store
    run = store.create_run("selftest_campaign", {"flights": 6, "wind": [0.0], "seed": 5,
                                                 "chunk_flights": 2, "sleep_ms": 0,
                                                 "fail_flight": 1, "fail_message": "jammed"},
                           seed=5, n_chunks=3, units_total=6, unit_name="flights",
                           backend="inline")
    with caplog.at_level("INFO", logger="jobs.worker"):
        assert execute_chunk(store, run, 0) == "failed"
        assert execute_chunk(store, run, 1) == "run failed"
    finished = [r for r in caplog.records if getattr(r, "event", None) == "job_finished"]
    assert len(finished) == 1
    assert finished[0].status == "failed" and finished[0].run == run
    assert "jammed" in finished[0].error
    assert store.get_run(run).status == "failed"


def test_reopen_holds_everything_and_filters(any_store):
    store = any_store
    a, b = _run(store), _run(store)
    for i in range(3):
        execute_chunk(store, a, i)
    store.fail(b, "boom")
    again = Store(store.url, store.schema)
    try:
        ra, rb = again.get_run(a), again.get_run(b)
        assert ra.status == "succeeded" and ra.params["flights"] == 6 and ra.seed == 5
        assert rb.status == "failed" and rb.error == "boom" and rb.finished_at is not None
        assert [r.id for r in again.list_runs(status="failed")] == [b]
        assert {r.id for r in again.list_runs(kind="selftest_campaign")} == {a, b}
        assert again.list_runs(kind="sweep") == []
        pd.testing.assert_frame_equal(again.load_table(a, "flights"),
                                      store.load_table(a, "flights"))
    finally:
        again.dispose()
    assert not store.fail(a, "too late")  # a finished run stays finished


def test_json_columns_hold_no_nan(any_store):
    store = any_store
    run = _run(store, n_chunks=1)
    store.finish(run, "succeeded", {"mean": float("nan"), "arr": [np.float64(1.5)]}, False, "ok")
    assert store.get_run(run).summary == {"mean": None, "arr": [1.5]}


def test_database_url_defaults_to_sqlite_under_the_data_dir(tmp_path, monkeypatch):
    monkeypatch.delenv("DATABASE_URL", raising=False)
    monkeypatch.setenv("AWE_DATA_DIR", str(tmp_path / "d"))
    assert database_url() == f"sqlite:///{tmp_path / 'd' / 'runs.sqlite'}"
    store = Store()
    try:
        assert (tmp_path / "d" / "runs.sqlite").exists()
    finally:
        store.dispose()
    monkeypatch.setenv("DATABASE_URL", "postgresql://u@h/db")
    assert database_url() == "postgresql://u@h/db"


@pytest.mark.parametrize("flights", [1, 7])
def test_partial_chunk_and_skipped_chunks_make_a_partial_cancel(any_store, flights):
    store = any_store
    run = _run(store)
    execute_chunk(store, run, 0)
    store.request_cancel(run)
    store.skip_unstarted_chunks(run, 3)
    assert try_finish(store, run) == "cancelled"
    record = store.get_run(run)
    assert record.partial and record.units_done == 2 and record.summary["flights"] == 2


def test_missing_service_skips_locally_and_fails_under_ci(monkeypatch):
    from _pytest.outcomes import Failed, Skipped

    from .conftest import require

    monkeypatch.setenv("CI", "false")
    with pytest.raises(Skipped):
        require(False, "Redis is down")
    monkeypatch.setenv("CI", "true")
    with pytest.raises(Failed, match="CI=true and Redis is down"):
        require(False, "Redis is down")
    require(True, "unused")


def _open_store(url: str, schema: str) -> None:
    Store(url, schema).dispose()


def test_processes_creating_a_fresh_postgresql_store_at_once(pg_schema_factory):
    """docker compose starts web and workers together on an empty database."""
    import multiprocessing

    from .conftest import PG_URL, SESSION

    schema = f"awe_test_{SESSION}_race"
    ctx = multiprocessing.get_context("spawn")
    procs = [ctx.Process(target=_open_store, args=(PG_URL, schema)) for _ in range(4)]
    for p in procs:
        p.start()
    for p in procs:
        p.join(60)
    pg_schema_factory("race")  # the same schema: checked, then dropped at the end
    assert [p.exitcode for p in procs] == [0, 0, 0, 0]
