"""Bounded work and who submitted it: MAX_ACTIVE_JOBS, MAX_ACTIVE_JOBS_PER_USER, submitter."""

from __future__ import annotations

import flask
import pytest

from jobs import JobService, QueueFull
from jobs.api import _limits
from jobs.backends import EmbeddedBackend, InlineBackend
from jobs.http import create_blueprint
from jobs.store import Store

FAKE = {"flights": 4, "seed": 1, "sleep_ms": 1}


@pytest.fixture
def queued(tmp_path):
    """A service whose jobs stay queued (the backend only records them)."""
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    yield lambda **kw: JobService(store, InlineBackend(store, run=False), **kw)
    store.dispose()


def test_the_third_submission_over_a_limit_of_two_is_429_and_not_stored(queued):
    service = queued(max_active=2)
    app = flask.Flask("limits")
    app.register_blueprint(create_blueprint(service))
    client = app.test_client()
    for _ in range(2):
        assert client.post("/api/jobs", json={"kind": "selftest_campaign",
                                              "params": FAKE}).status_code == 202
    res = client.post("/api/jobs", json={"kind": "selftest_campaign", "params": FAKE})
    assert res.status_code == 429 and int(res.headers["Retry-After"]) > 0
    assert "queue is full (2 jobs" in res.get_json()["error"]
    assert service.store.count_runs() == 2  # the refused job left nothing behind
    # a finished job frees its place
    first = service.list_runs()[-1]["id"]
    service.cancel(first)
    assert client.post("/api/jobs", json={"kind": "selftest_campaign",
                                          "params": FAKE}).status_code == 202


def test_the_per_user_limit_counts_each_submitter_apart(queued):
    service = queued(max_active=0, max_active_per_user=1)
    service.submit("selftest_campaign", FAKE, submitter="ana")
    with pytest.raises(QueueFull) as err:
        service.submit("selftest_campaign", FAKE, submitter="ana")
    assert "for ana" in str(err.value)
    service.submit("selftest_campaign", FAKE, submitter="ben")
    assert sorted(r["submitter"] for r in service.list_runs()) == ["ana", "ben"]


def test_the_defaults_are_a_few_jobs_per_worker(monkeypatch, tmp_path):
    monkeypatch.delenv("MAX_ACTIVE_JOBS", raising=False)
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    embedded = EmbeddedBackend(store, workers=2, recover=False)
    try:
        assert _limits(embedded) == (4 * embedded.workers, 0)
        assert _limits(InlineBackend(store)) == (0, 0)
        monkeypatch.setenv("MAX_ACTIVE_JOBS", "3")
        monkeypatch.setenv("MAX_ACTIVE_JOBS_PER_USER", "1")
        assert _limits(embedded) == (3, 1)
        monkeypatch.setenv("MAX_ACTIVE_JOBS", "many")
        with pytest.raises(ValueError, match="MAX_ACTIVE_JOBS='many'"):
            _limits(embedded)
    finally:
        embedded.shutdown()
        store.dispose()


def test_an_older_store_gains_the_submitter_column(tmp_path):
    import sqlite3

    path = tmp_path / "old.sqlite"
    Store(f"sqlite:///{path}").dispose()
    with sqlite3.connect(path) as conn:  # the tables as a store before this column made them
        conn.execute("DROP INDEX ix_jobs_runs_submitter")
        conn.execute("ALTER TABLE jobs_runs DROP COLUMN submitter")
        # and before migrations (jobs.migrations stamps it 0001 and upgrades it)
        conn.execute("ALTER TABLE jobs_chunks DROP COLUMN duration_s")
        conn.execute("DROP TABLE jobs_counters")
        conn.execute("DROP TABLE jobs_alembic_version")
    store = Store(f"sqlite:///{path}")
    service = JobService(store, InlineBackend(store, run=False))
    job = service.submit("selftest_campaign", FAKE, submitter="ana")
    assert service.status(job)["submitter"] == "ana"
    store.dispose()
