"""Hardening: limits enforced by the server, /healthz, debug off, structured log lines.

Through the Flask test client of the real app (``create_app`` with an inline job service on
SQLite); ``test_topology.py`` repeats the limits and /healthz through gunicorn.
"""

from __future__ import annotations

import io
import json
import logging

import pytest
from sqlalchemy.exc import OperationalError

from jobs import JobService
from jobs.backends import CeleryBackend, InlineBackend
from jobs.http import MAX_BODY_BYTES
from jobs.kinds import MAX_DESIGNS, MAX_FLIGHT_DURATION_S, MAX_FLIGHTS
from jobs.logsetup import JsonFormatter, KeyValueFormatter, configure, dict_config, event
from jobs.store import Store
from web import app as app_module


@pytest.fixture
def service(tmp_path):
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    svc = JobService(store, InlineBackend(store, run=False))
    yield svc
    svc.close()


@pytest.fixture
def client(service):
    return app_module.create_app(service).server.test_client()


def _submit(client, body):
    return client.post("/api/jobs", data=json.dumps(body), content_type="application/json")


# -- request and job size limits ----------------------------------------------------------------

def test_body_over_the_api_limit_is_413(client, service):
    padding = "x" * (MAX_BODY_BYTES + 10)
    r = client.post("/api/jobs", data=json.dumps({"kind": "sweep", "params": {"pad": padding}}),
                    content_type="application/json")
    assert r.status_code == 413 and r.get_json()["field"] == "body"
    assert service.list_runs() == []


def test_body_without_content_length_is_cut_at_the_limit(client, service):
    """A chunked body has no Content-Length: the API still reads at most the limit. (gunicorn
    marks such a body terminated, ``wsgi.input_terminated``, so the app may read it.)"""
    body = json.dumps({"kind": "sweep", "params": {"pad": "x" * (MAX_BODY_BYTES + 10)}})
    r = client.post("/api/jobs", input_stream=io.BytesIO(body.encode()),
                    headers={"Content-Type": "application/json",
                             "Transfer-Encoding": "chunked"},
                    environ_overrides={"wsgi.input_terminated": True})
    assert r.status_code == 413, r.get_data(as_text=True)[:300]
    assert service.list_runs() == []


def test_body_over_the_server_limit_is_refused_on_every_route(client):
    """Dash's own callback route too: Flask's MAX_CONTENT_LENGTH."""
    big = b"{" + b" " * (app_module.MAX_REQUEST_BYTES + 1) + b"}"
    r = client.post("/_dash-update-component", data=big, content_type="application/json")
    assert r.status_code == 413


@pytest.mark.parametrize("body, field", [
    ({"kind": "sweep", "params": {"wingspan": "1:2000:0.001", "wing_loading": "2:25:0.01"}},
     None),
    ({"kind": "campaign", "params": {"aircraft": "light", "flights": MAX_FLIGHTS + 1}},
     "flights"),
    ({"kind": "campaign", "params": {"aircraft": "light,heavy", "wind": [0, 2, 4],
                                     "flights": MAX_FLIGHTS // 4}}, "flights"),
    ({"kind": "campaign", "params": {"aircraft": "light", "wind": list(range(11)) * 200}},
     "wind"),
    ({"kind": "takeoff", "params": {"duration": 601}}, "duration"),
    ({"kind": "flight", "params": {"duration": MAX_FLIGHT_DURATION_S + 1}}, "duration"),
])
def test_jobs_over_the_size_limits_are_400_and_never_queued(client, service, body, field):
    r = _submit(client, body)
    assert r.status_code == 400, r.get_json()
    error = r.get_json()
    if field is not None:
        assert error["field"] == field, error
    else:  # the sweep names the grid: more than MAX_DESIGNS
        assert f"{MAX_DESIGNS:,}" in error["error"], error
    assert service.list_runs() == [] and service.backend.pending == []


def test_jobs_within_the_limits_are_accepted(client, service):
    r = _submit(client, {"kind": "campaign", "params": {"aircraft": "light", "wind": [0, 2],
                                                        "flights": MAX_FLIGHTS // 2}})
    assert r.status_code == 202, r.get_json()
    assert len(service.list_runs()) == 1


# -- /healthz -----------------------------------------------------------------------------------

def test_healthz_ok_without_a_broker(client):
    r = client.get("/healthz")
    assert r.status_code == 200
    assert r.get_json() == {"ok": True, "store": "ok", "broker": "not configured",
                            "backend": "inline"}


def test_healthz_503_when_the_broker_is_down(tmp_path, monkeypatch):
    monkeypatch.setenv("REDIS_URL", "redis://127.0.0.1:1/0")  # nothing listens on port 1
    from jobs.celery_app import make_app

    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    svc = JobService(store, CeleryBackend(make_app()))
    try:
        r = app_module.create_app(svc).server.test_client().get("/healthz")
        body = r.get_json()
        assert r.status_code == 503 and body["ok"] is False
        assert body["store"] == "ok" and body["broker"] not in ("ok", None, "not configured")
        assert body["backend"] == "celery"
    finally:
        svc.close()


class _DownStore(Store):
    def count_runs(self, *args, **kwargs):
        raise OperationalError("select count(*)", {}, ConnectionRefusedError("store down"))


def test_healthz_503_when_the_store_is_down(tmp_path):
    store = _DownStore(f"sqlite:///{tmp_path}/runs.sqlite")
    svc = JobService(store, InlineBackend(store))
    try:
        r = app_module.create_app(svc).server.test_client().get("/healthz")
        assert r.status_code == 503
        body = r.get_json()
        assert body["ok"] is False and "store down" in body["store"]
    finally:
        svc.close()


# -- debug mode ---------------------------------------------------------------------------------

def test_debug_is_off_unless_make_run_asks(monkeypatch):
    """main() (``make run``) turns debug on only with DASH_DEBUG=1; the server gunicorn gets
    from create_app never has it, whatever the environment says."""
    seen = {}
    monkeypatch.setattr("dash.Dash.run", lambda self, **kw: seen.update(kw))
    # without DASH_DEBUG main serves app.server with waitress (_serve) itself: no
    # debugger, no reloader, Flask's debug off
    monkeypatch.setattr(app_module, "_serve", lambda app, host, port: seen.update(
        debug=app.server.debug, served_by="make_server"))
    monkeypatch.setattr(app_module, "_default_job_service", lambda: None)
    monkeypatch.setattr(app_module, "freeze_startup_objects", lambda: None)  # not the tests'
    monkeypatch.delenv("DASH_DEBUG", raising=False)
    app_module.main()
    assert seen == {"debug": False, "served_by": "make_server"}
    seen.clear()
    monkeypatch.setenv("DASH_DEBUG", "1")
    app_module.main()
    assert seen["debug"] is True and "served_by" not in seen
    dash_app = app_module.create_app(None)
    assert dash_app.server.debug is False
    page = dash_app.server.test_client().get("/").get_data(as_text=True)
    assert '"ui":false' in page and '"props_check":false' in page


def test_make_run_does_not_set_dash_debug():
    from .conftest import ROOT

    assert "DASH_DEBUG" not in (ROOT / "Makefile").read_text()
    assert "DASH_DEBUG" not in (ROOT / "docker-compose.yml").read_text()
    assert "DASH_DEBUG" not in (ROOT / "Dockerfile").read_text()


# -- structured logs ----------------------------------------------------------------------------

def _record(msg="job_submitted", **extra):
    logger = logging.getLogger("jobs.test")
    return logger.makeRecord("jobs.test", logging.INFO, __file__, 1, msg, (), None, extra=extra)


def test_key_value_lines_are_greppable():
    line = KeyValueFormatter().format(_record(event="job_submitted", run="ab12", kind="campaign",
                                              chunks=4, ok=True, note="two words"))
    assert " level=info logger=jobs.test event=job_submitted run=ab12 kind=campaign chunks=4 " \
           "ok=true note=\"two words\"" in line
    assert line.startswith("ts=") and "\n" not in line and "msg=" not in line
    plain = KeyValueFormatter().format(_record('Task jobs.run_chunk[1] "received"'))
    assert plain.endswith(r'msg="Task jobs.run_chunk[1] \"received\""')
    access = KeyValueFormatter().format(_record("event=http_request method=GET status=200"))
    assert access.endswith("logger=jobs.test event=http_request method=GET status=200")


def test_exceptions_stay_on_one_line():
    try:
        raise ValueError("boom")
    except ValueError:
        import sys

        record = logging.getLogger("x").makeRecord("x", logging.ERROR, __file__, 1, "failed", (),
                                                   sys.exc_info())
    line = KeyValueFormatter().format(record)
    assert "\n" not in line and "ValueError: boom" in line


def test_json_lines():
    out = json.loads(JsonFormatter().format(_record(event="chunk_finished", run="ab", units=5)))
    assert out["event"] == "chunk_finished" and out["run"] == "ab" and out["units"] == 5
    assert out["level"] == "info" and out["logger"] == "jobs.test" and out["ts"].endswith("Z")


def test_configure_and_event_write_one_line_to_the_stream(monkeypatch):
    monkeypatch.setenv("LOG_FORMAT", "kv")
    stream = io.StringIO()
    root = logging.getLogger()
    old_level, old_handlers = root.level, list(root.handlers)
    try:
        configure("info", stream=stream)
        configure("info", stream=stream)  # idempotent: one handler
        event(logging.getLogger("jobs.worker"), "chunk_started", run="r1", chunk=0)
        logging.getLogger("jobs.worker").debug("not at info")
    finally:
        for h in list(root.handlers):
            if h not in old_handlers:
                root.removeHandler(h)
        root.setLevel(old_level)
    lines = stream.getvalue().splitlines()
    assert len(lines) == 1 and "event=chunk_started run=r1 chunk=0" in lines[0]


def test_bad_log_settings_are_named(monkeypatch):
    monkeypatch.setenv("LOG_FORMAT", "xml")
    with pytest.raises(ValueError, match="LOG_FORMAT"):
        dict_config()
    monkeypatch.setenv("LOG_FORMAT", "json")
    assert dict_config("warning")["root"]["level"] == "WARNING"
    with pytest.raises(ValueError, match="LOG_LEVEL"):
        dict_config("loud")
