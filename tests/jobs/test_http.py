"""The HTTP API: errors, results, and 20 jobs at once through a real HTTP server."""

from __future__ import annotations

import io
import statistics
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import flask
import pandas as pd
import pytest
import requests
from werkzeug.serving import WSGIRequestHandler, make_server

from jobs.http import MAX_BODY_BYTES, create_blueprint

from .conftest import wait_for


@pytest.fixture
def client(inline_service):
    app = flask.Flask("jobs-test")
    app.register_blueprint(create_blueprint(inline_service))
    return app.test_client()


@pytest.mark.parametrize(("body", "status", "field"), [
    ({"kind": "nope"}, 400, "kind"),
    ({"params": {}}, 400, "kind"),
    ({"kind": "sweep", "extra": 1}, 400, "extra"),
    ({"kind": "sweep", "params": []}, 400, "params"),
    ({"kind": "sweep", "params": {"wing_loading": -1}}, 400, "wing_loading"),
    ({"kind": "sweep", "params": {"wing_loading": "5:1:1"}}, 400, "wing_loading"),
    ({"kind": "sweep", "params": {"wingspan": "abc"}}, 400, "wingspan"),
    ({"kind": "sweep", "params": {"propeller_efficiency": 1.5}}, 400, "propeller_efficiency"),
    ({"kind": "sweep", "params": {"span": 3}}, 400, "span"),
    ({"kind": "selftest_campaign", "params": {"flights": 2001}}, 400, "flights"),
    ({"kind": "selftest_campaign", "params": {"flights": 500, "wind": [1, 2, 3, 4, 5]}}, 400,
     "flights"),
    ({"kind": "selftest_campaign", "params": {"seed": -1}}, 400, "seed"),
    ([1, 2], 400, "body"),
])
def test_bad_requests_name_the_field(client, body, status, field):
    response = client.post("/api/jobs", json=body)
    assert response.status_code == status
    assert response.json["field"] == field and response.json["error"]


def test_malformed_and_oversized_bodies(client):
    assert client.post("/api/jobs", data="{nope", content_type="application/json").json[
        "field"] == "body"
    assert client.post("/api/jobs", data='{"kind": NaN}').status_code == 400
    big = client.post("/api/jobs", data=b"[" + b"1," * MAX_BODY_BYTES + b"1]",
                      content_type="application/json")
    assert big.status_code == 413 and big.json["field"] == "body"


def test_unknown_ids_are_404(client):
    for path in ("/api/jobs/0123", "/api/jobs/" + "a" * 32, "/api/jobs/" + "a" * 32 + "/cancel",
                 "/api/jobs/" + "b" * 32 + "/result.csv", "/api/jobs/x%00y/result.json"):
        method = client.post if path.endswith("cancel") else client.get
        response = method(path)
        assert response.status_code == 404 and response.json["field"] == "id", path


def test_results_as_csv_and_json(client, inline_service):
    job = client.post("/api/jobs", json={"kind": "sweep", "params": {
        "wingspan": [5, 10, 20], "wing_loading": 15, "viscous_friction": [0.1, 0.3, 1]}}).json[
        "id"]
    status = client.get(f"/api/jobs/{job}").json
    assert status["status"] == "succeeded" and status["progress"] == 1.0
    csv = client.get(f"/api/jobs/{job}/result.csv")
    assert csv.status_code == 200 and csv.mimetype == "text/csv"
    frame = pd.read_csv(io.BytesIO(csv.data))
    pd.testing.assert_frame_equal(frame, inline_service.result(job).tables["designs"],
                                  check_dtype=False)
    full = client.get(f"/api/jobs/{job}/result.json").json
    assert full["summary"]["designs"] == 9 and len(full["tables"]["designs"]) == 9
    assert len(client.get(f"/api/jobs/{job}/result.json?limit=2").json["tables"]["designs"]) == 2
    assert client.get(f"/api/jobs/{job}/result.csv?table=nope").json["field"] == "table"
    runs = client.get("/api/runs?kind=sweep&status=succeeded").json
    assert runs["total"] == 1 and runs["runs"][0]["id"] == job
    assert client.get("/api/runs?status=bogus").json["field"] == "status"
    assert client.get("/api/runs?limit=abc").json["field"] == "limit"


def test_result_of_a_failed_job_is_409(client):
    job = client.post("/api/jobs", json={"kind": "selftest_campaign", "params": {
        "flights": 2, "fail_flight": 1, "fail_message": "motor stalled"}}).json["id"]
    assert client.get(f"/api/jobs/{job}").json["error"] == "flight 1: motor stalled"
    response = client.get(f"/api/jobs/{job}/result.json")
    assert response.status_code == 409 and "motor stalled" in response.json["error"]


def test_openapi_document(client):
    doc = client.get("/api/openapi.json").json
    assert doc["openapi"].startswith("3.")
    assert {"/api/jobs", "/api/jobs/{job_id}", "/api/jobs/{job_id}/cancel",
            "/api/jobs/{job_id}/result.csv", "/api/jobs/{job_id}/result.json",
            "/api/runs"} <= set(doc["paths"])
    kinds = [s["properties"]["kind"]["const"]
             for s in doc["components"]["schemas"]["JobRequest"]["oneOf"]]
    assert "sweep" in kinds and "selftest_campaign" in kinds


class _QuietHandler(WSGIRequestHandler):
    def log_request(self, *args, **kwargs):
        pass


@pytest.fixture
def http_server(service):
    app = flask.Flask("jobs-load")
    app.register_blueprint(create_blueprint(service))
    server = make_server("127.0.0.1", 0, app, threaded=True,
                         request_handler=_QuietHandler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_port}", service
    server.shutdown()


def test_twenty_jobs_at_once_all_complete_in_order(http_server):
    """Promise: first in, first out: jobs start in the order they were created (at most one per
    worker at a time); they may finish out of order."""
    base, service = http_server
    bodies = [{"kind": "selftest_campaign", "params": {"flights": 4, "chunk_flights": 4,
                                                        "sleep_ms": 25, "seed": i}}
              if i % 2 else {"kind": "sweep", "params": {"wingspan": "1:20:1",
                                                         "wing_loading": "2:25:1"}}
              for i in range(20)]
    session = requests.Session()
    t0 = time.monotonic()
    with ThreadPoolExecutor(20) as pool:
        responses = list(pool.map(lambda b: requests.post(f"{base}/api/jobs", json=b,
                                                          timeout=10), bodies))
    submit_s = time.monotonic() - t0
    assert [r.status_code for r in responses] == [202] * 20
    ids = [r.json()["id"] for r in responses]
    assert len(set(ids)) == 20
    latencies = []

    def all_done():
        t = time.monotonic()
        runs = session.get(f"{base}/api/runs?limit=1000", timeout=10).json()["runs"]
        session.get(f"{base}/api/jobs/{ids[-1]}", timeout=10).raise_for_status()
        latencies.append(time.monotonic() - t)
        mine = [r for r in runs if r["id"] in ids]
        return len(mine) == 20 and all(r["status"] == "succeeded" for r in mine) and mine

    runs = wait_for(all_done, 120, interval=0.05, what="20 jobs")
    total_s = time.monotonic() - t0
    by_created = sorted(runs, key=lambda r: (r["created_at"], r["id"]))
    started = [pd.Timestamp(r["started_at"]) for r in by_created]
    # FIFO: no job starts noticeably before one created earlier (two workers race by ms; the
    # slack covers a worker descheduled between taking a job and writing its start on a
    # loaded machine)
    late = [(i, j) for i in range(20) for j in range(i + 1, 20)
            if started[j] < started[i] - pd.Timedelta(milliseconds=500)]
    assert not late, late
    p95 = statistics.quantiles(latencies, n=20)[-1] if len(latencies) >= 2 else latencies[0]
    assert p95 < 0.5 and max(latencies) < 2.0, f"polls: p95 {p95:.3f} s, max {max(latencies):.3f} s"
    print(f"\n20 jobs ({service.backend.name}): submitted in {submit_s:.2f} s, all done in "
          f"{total_s:.2f} s; status polls while busy: median "
          f"{statistics.median(latencies) * 1000:.0f} ms, max {max(latencies) * 1000:.0f} ms "
          f"over {len(latencies)} polls")


def test_broker_down_is_503_and_the_run_is_failed(inline_service, monkeypatch):
    from jobs import JobService
    from jobs.backends import CeleryBackend
    from jobs.celery_app import make_app

    monkeypatch.setenv("REDIS_URL", "redis://127.0.0.1:1/0")  # nothing listens there
    service = JobService(inline_service.store, CeleryBackend(make_app()))
    flask_app = flask.Flask("jobs-down")
    flask_app.register_blueprint(create_blueprint(service))
    response = flask_app.test_client().post("/api/jobs", json={"kind": "sweep"})
    assert response.status_code == 503 and "could not queue" in response.json["error"]
    [run] = service.list_runs()
    assert run["status"] == "failed" and "could not queue" in run["error"]
    health = service.health()
    assert health["ok"] is False and health["store"] == "ok" and health["broker"] != "ok"


@pytest.mark.parametrize(("params", "field"), [
    ({"design": {"span": 3}}, "design.span"),
    ({"design": {"wingspan": "abc"}}, "design.wingspan"),
    ({"design": {"wing_loading": 60, "target_height": 3000}}, "design"),
    ({"design": {"wingspan": 10}, "aircraft": "heavy"}, "aircraft"),
    ({"aircraft": "design"}, "design"),
])
def test_a_bad_design_is_a_400_naming_its_field(client, params, field):
    for kind in ("takeoff", "flight", "campaign"):
        response = client.post("/api/jobs", json={"kind": kind, "params": params})
        assert response.status_code == 400, kind
        assert response.json["field"] == field and response.json["error"]


def test_a_design_take_off_stores_the_sized_plant(client, inline_service):
    job = client.post("/api/jobs", json={"kind": "takeoff", "params": {
        "design": {"wingspan": 5, "viscous_friction": 0.1}, "duration": 3}}).json["id"]
    status = client.get(f"/api/jobs/{job}").json
    assert status["status"] == "succeeded", status
    summary, params = status["summary"], status["params"]
    assert params["aircraft"] == "design" and params["design"]["wing_loading"] == 15.0
    assert summary["sized_plant"]["ground_station"]["rails_length_m"] > 12.0
    assert summary["design"]["takeoff_speed_ms"] == pytest.approx(summary["liftoff_speed_ms"],
                                                                  rel=0.03)
    assert summary["design_comparison"]["liftoff_distance_over_design"] == pytest.approx(
        1.0, abs=0.05)


def test_the_presets_ground_station_is_a_checked_choice(client):
    from jobs.kinds import simulation_params
    from simulation.plant.presets import GROUND_STATIONS

    assert simulation_params.GROUND_STATIONS == tuple(GROUND_STATIONS)
    for params in ({"ground_station": "x"},
                   {"ground_station": "chapter-calibrated", "design": {"wingspan": 5}}):
        response = client.post("/api/jobs", json={"kind": "takeoff", "params": params})
        assert response.status_code == 400 and response.json["field"] == "ground_station"
    job = client.post("/api/jobs", json={"kind": "takeoff", "params": {
        "aircraft": "light", "ground_station": "chapter-calibrated", "duration": 2}}).json["id"]
    status = client.get(f"/api/jobs/{job}").json
    assert status["params"]["ground_station"] == "chapter-calibrated"
    assert status["summary"]["liftoff_distance_m"] == pytest.approx(1.08, abs=0.01)


def test_solve_answers_a_small_grid_at_once(client):
    res = client.post("/api/solve", json={"for": "wing-loading", "direction": "max",
                                          "max_ground_power": 30000, "wingspan": "5:20:5"})
    assert res.status_code == 200, res.get_json()
    body = res.get_json()
    assert body["count"] == 4 and [r["limited_by"] for r in body["rows"]] == ["P_g"] * 4
    assert all(r["ground_power_W"] <= 30000 for r in body["rows"])
    csv = client.post("/api/solve?format=csv", json={"for": "rail-length", "direction": "min",
                                                     "max_ground_power": 30000})
    assert csv.status_code == 200 and csv.data.decode().startswith("wingspan_m,")


@pytest.mark.parametrize("body, field", [
    ({"for": "chord"}, "for"), ({"for": "wingspan", "direction": "up"}, "direction"),
    ({"for": "wingspan", "max_ground_power": -3}, "max_ground_power"),
    ({"for": "wingspan", "wingspan": 3}, "wingspan"),
    ({"for": "wingspan", "wing_loading": "1:10000:0.01"}, "wing_loading"),
    ({"for": "wingspan", "bogus": 1}, "bogus"), ([1, 2], "body"),
    ({"for": "wingspan", "within": [5, 1]}, "within"),
])
def test_bad_solve_requests_are_400_naming_the_field(client, body, field):
    res = client.post("/api/solve", json=body)
    assert res.status_code == 400 and res.get_json()["field"] == field, res.get_json()


def test_the_runs_list_is_compact_and_the_run_keeps_its_full_params(tmp_path):
    """Sweeps of two 2,000-value axes (as the Design space submits them: every grid value
    written out) list in well under 1 kB each; GET /api/jobs/<id> has every value."""
    import json

    import numpy as np

    from jobs import JobService
    from jobs.api import compact
    from jobs.backends import InlineBackend
    from jobs.store import Store

    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    service = JobService(store, InlineBackend(store, run=False))  # stored, never run
    app = flask.Flask("jobs-list-test")
    app.register_blueprint(create_blueprint(service))
    client = app.test_client()
    axis = [float(v) for v in np.linspace(2.0, 25.0, 2000)]
    uneven = [float(v) for v in np.geomspace(1.0, 20.0, 2000)]
    ids = [client.post("/api/jobs", json={"kind": "sweep", "params": {
        "wing_loading": axis, "wingspan": uneven}}).json["id"]
           for _ in range(4)]
    listed = client.get("/api/runs")
    assert listed.status_code == 200 and listed.json["total"] == 4
    assert len(listed.data) < 4 * 1500, len(listed.data)  # 245 kB before, for four
    run = listed.json["runs"][0]
    assert run["params"]["wing_loading"] == {"start": 2.0, "stop": 25.0,
                                             "step": pytest.approx(23 / 1999), "n": 2000}
    assert run["params"]["wingspan"] == {"n": 2000, "first": 1.0, "last": pytest.approx(20.0)}
    # short lists stay as they are, nested ones too; a list of equal values is no range
    assert compact({"wind": [0, 2, 4], "design": {"x": list(range(9))}, "y": [1.0] * 9}) == {
        "wind": [0, 2, 4], "design": {"x": {"start": 0.0, "stop": 8.0, "step": 1.0, "n": 9}},
        "y": {"n": 9, "first": 1.0, "last": 1.0}}
    full = client.get(f"/api/jobs/{ids[0]}")
    assert full.json["params"]["wing_loading"] == axis and len(full.data) > 40_000
    assert json.loads(full.data)["params"]["wingspan"] == uneven
    service.close()
