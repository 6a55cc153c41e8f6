"""``GET /metrics`` (jobs.metrics): the Prometheus figures of the job layer, read from the store,
so another process's jobs and refusals count the same; behind the login like /api."""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import bcrypt
import pytest
from prometheus_client.parser import text_string_to_metric_families

from jobs import JobService, kinds
from jobs.backends import InlineBackend
from jobs.metrics import BUCKETS
from jobs.store import Store, now
from web import app as app_module

ROOT = Path(__file__).resolve().parents[2]
TOKEN = "metrics-token-0123456789abcdefghijklmnopqrstuvwxyz"
CAMPAIGN = {"flights": 6, "chunk_flights": 2, "sleep_ms": 15, "seed": 3}

kinds.register_selftest_kinds()


def _samples(text: str) -> dict[tuple[str, tuple], float]:
    """(sample name, sorted labels) -> value, as Prometheus's own parser reads the page."""
    out = {}
    for family in text_string_to_metric_families(text):
        for s in family.samples:
            out[(s.name, tuple(sorted(s.labels.items())))] = s.value
    return out


def _value(samples, name: str, **labels) -> float:
    return samples[(name, tuple(sorted(labels.items())))]


@pytest.fixture
def served(tmp_path):
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    service = JobService(store, InlineBackend(store), max_active=0)
    app = app_module.create_app(service, auth=None)
    yield app.server.test_client(), service
    service.close()


def test_the_endpoint_after_a_few_inline_jobs(served):
    client, service = served
    for seed in (1, 2):
        res = client.post("/api/jobs", json={"kind": "selftest_campaign",
                                             "params": {**CAMPAIGN, "seed": seed}})
        assert res.status_code == 202
    failed = service.submit("selftest_campaign", {**CAMPAIGN, "fail_flight": 3})
    assert service.status(failed)["status"] == "failed"
    assert client.post("/api/jobs", json={"kind": "selftest_campaign",
                                          "params": {"flights": -1}}).status_code == 400
    assert client.post("/api/jobs", data="{not json").status_code == 400
    assert client.post("/api/jobs", json={"kind": "no-such-kind"}).status_code == 400

    res = client.get("/metrics")
    assert res.status_code == 200
    assert res.headers["Content-Type"].startswith("text/plain; version=")
    samples = _samples(res.get_data(as_text=True))
    assert _value(samples, "awe_store_up") == 1
    kind = "selftest_campaign"
    assert _value(samples, "awe_jobs_finished_total", kind=kind, state="succeeded") == 2
    assert _value(samples, "awe_jobs_finished_total", kind=kind, state="failed") == 1
    assert _value(samples, "awe_jobs_finished_total", kind="sweep", state="succeeded") == 0
    assert _value(samples, "awe_jobs_active", kind=kind, state="queued") == 0
    # the stored chunks, as the store has them
    stored = [c for r in service.store.list_runs() for c in service.store.chunk_rows(r.id)
              if c["state"] in ("done", "partial")]
    flights = sum(c["units"] for c in stored)
    assert flights == 2 * 6 + 2  # two campaigns, and the failed one's first chunk
    assert _value(samples, "awe_job_units_stored_total", kind=kind, unit="flights") == flights
    assert _value(samples, "awe_chunk_duration_seconds_count", kind=kind) == len(stored)
    total = _value(samples, "awe_chunk_duration_seconds_sum", kind=kind)
    assert total == pytest.approx(sum(c["duration_s"] for c in stored))
    assert total >= flights * CAMPAIGN["sleep_ms"] / 1000  # each flight sleeps that long
    cumulative = [_value(samples, "awe_chunk_duration_seconds_bucket", kind=kind,
                         le=repr(float(b))) for b in BUCKETS]
    assert cumulative == sorted(cumulative)
    assert _value(samples, "awe_chunk_duration_seconds_bucket", kind=kind, le="+Inf") \
        == len(stored)
    assert cumulative[0] == sum(c["duration_s"] <= BUCKETS[0] for c in stored)
    # the refusals: bad params of a known kind, an unknown kind, a body that is not JSON
    assert _value(samples, "awe_job_submissions_refused_total", reason="bad_params",
                  kind=kind) == 1
    assert _value(samples, "awe_job_submissions_refused_total", reason="bad_params",
                  kind="unknown") == 1
    assert _value(samples, "awe_job_submissions_refused_total", reason="bad_request",
                  kind="unknown") == 1
    assert _value(samples, "awe_chunk_heartbeat_age_max_seconds") == 0


def test_queued_jobs_and_429s_are_counted(tmp_path):
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    service = JobService(store, InlineBackend(store, run=False), max_active=2)
    client = app_module.create_app(service, auth=None).server.test_client()
    try:
        body = {"kind": "selftest_campaign", "params": CAMPAIGN}
        assert [client.post("/api/jobs", json=body).status_code for _ in range(4)] == [
            202, 202, 429, 429]
        samples = _samples(client.get("/metrics").get_data(as_text=True))
        assert _value(samples, "awe_jobs_active", kind="selftest_campaign", state="queued") == 2
        assert _value(samples, "awe_jobs_active_limit") == 2
        assert _value(samples, "awe_job_submissions_refused_total", reason="queue_full",
                      kind="selftest_campaign") == 2
    finally:
        service.close()


def test_another_process_counts_into_the_same_figures(served):
    """A second gunicorn worker (here: another process on the same store) refuses a job and
    runs one: the first process's /metrics shows both."""
    client, service = served
    code = (
        "import sys; from jobs import JobService, JobParamsError, kinds; "
        "from jobs.backends import InlineBackend; from jobs.store import Store; "
        "kinds.register_selftest_kinds(); s = Store(sys.argv[1]); "
        "svc = JobService(s, InlineBackend(s), max_active=0); "
        "svc.submit('selftest_campaign', {'flights': 2, 'chunk_flights': 1})\n"
        "try:\n    svc.submit('selftest_campaign', {'flights': 0})\n"
        "except JobParamsError:\n    pass\n")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, "-c", code, service.store.url], cwd=ROOT, env=env,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    samples = _samples(client.get("/metrics").get_data(as_text=True))
    kind = "selftest_campaign"
    assert _value(samples, "awe_jobs_finished_total", kind=kind, state="succeeded") == 1
    assert _value(samples, "awe_job_units_stored_total", kind=kind, unit="flights") == 2
    assert _value(samples, "awe_chunk_duration_seconds_count", kind=kind) == 2
    assert _value(samples, "awe_job_submissions_refused_total", reason="bad_params",
                  kind=kind) == 1


def test_a_chunk_whose_worker_stopped_beating_shows_its_age(served):
    client, service = served
    store = service.store
    run = store.create_run("selftest_campaign", CAMPAIGN, seed=3, n_chunks=3, units_total=6,
                           unit_name="flights", backend="celery")
    store.claim_chunk(run, 0, "lost-host:1")
    from datetime import timedelta

    with store.engine.begin() as conn:
        conn.execute(store.chunks.update().values(heartbeat_at=now() - timedelta(seconds=400)))
    samples = _samples(client.get("/metrics").get_data(as_text=True))
    assert 400 <= _value(samples, "awe_chunk_heartbeat_age_max_seconds") < 460
    assert _value(samples, "awe_jobs_active", kind="selftest_campaign", state="queued") == 1


def test_a_store_that_does_not_answer_is_up_0_not_an_error(served, monkeypatch):
    client, service = served
    from sqlalchemy.exc import OperationalError

    def down(*args, **kwargs):
        raise OperationalError("SELECT 1", {}, Exception("the disk is gone"))

    monkeypatch.setattr(service.store.engine, "connect", down)
    res = client.get("/metrics")
    assert res.status_code == 200
    samples = _samples(res.get_data(as_text=True))
    assert _value(samples, "awe_store_up") == 0
    assert not [k for k in samples if k[0].startswith("awe_jobs_finished")]


@pytest.fixture
def secured(tmp_path, monkeypatch):
    users = tmp_path / "users"
    users.write_text("ana:" + bcrypt.hashpw(b"s3cret-pass", bcrypt.gensalt(4)).decode() + "\n")
    tokens = tmp_path / "tokens"
    tokens.write_text(f"prometheus:sha256:{hashlib.sha256(TOKEN.encode()).hexdigest()}\n")
    monkeypatch.setenv("AUTH_USERS_FILE", str(users))
    monkeypatch.setenv("API_TOKENS_FILE", str(tokens))
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    service = JobService(store, InlineBackend(store, run=False))
    yield app_module.create_app(service).server.test_client()
    service.close()


def test_with_login_on_metrics_needs_the_api_token(secured):
    client = secured
    res = client.get("/metrics")
    assert res.status_code == 401 and b"awe_" not in res.data
    assert "Bearer" in res.headers["WWW-Authenticate"]
    assert client.get("/metrics", headers={"Authorization": "Bearer wrong"}).status_code == 401
    res = client.get("/metrics", headers={"Authorization": f"Bearer {TOKEN}"})
    assert res.status_code == 200 and b"awe_store_up 1.0" in res.data
    import base64

    basic = base64.b64encode(b"ana:s3cret-pass").decode()
    assert client.get("/metrics", headers={"Authorization": f"Basic {basic}"}).status_code \
        == 200
    # a token still opens no page
    assert client.get("/", headers={"Authorization": f"Bearer {TOKEN}"}).status_code == 401
