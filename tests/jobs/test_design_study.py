"""The ``design_study`` kind: planning, the sequential rule's early stops, cancel, resume, kill,
and results that do not depend on the backend or the number of workers.

The machinery is tested on ``selftest_design_study`` (the same plan, rule and summary over fake
flights that land with probability 1.5 - wing loading / 10); one small study flies real cycles.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import pandas as pd
import pytest

from jobs import JobParamsError, JobService, kinds
from jobs.backends import EmbeddedBackend, InlineBackend
from jobs.kinds.study import study_plan
from jobs.store import Store

from .conftest import ROOT, wait_finished, wait_for

#: three wing loadings: landing probability 1 (4 kg/m2), 0.5 (10), 0 (15)
STUDY = {"wing_loading": "4:15:5.5", "wingspan": "3:5:2", "wind": [0, 2, 4, 6], "flights": 25,
         "round_flights": 5, "seed": 11}


def _kind():
    return kinds.get("selftest_design_study")


def _result(service: JobService, job: str) -> tuple[dict, pd.DataFrame, pd.DataFrame]:
    res = service.result(job)
    return res.summary, res.tables["designs"], res.tables.get("flights", pd.DataFrame())


def _decisions(designs: pd.DataFrame) -> pd.DataFrame:
    cols = ["design_index", "flights_flown", "landed", "verdict", "meets_threshold",
            "in_region", "recommended"]
    return designs[cols].sort_values("design_index").reset_index(drop=True)


def _flights(flights: pd.DataFrame) -> pd.DataFrame:
    return flights.sort_values(["design_index", "wind_index", "flight"]).reset_index(drop=True)


def test_normalised_parameters_validate_to_themselves():
    for kind in ("design_study", "selftest_design_study"):
        once = kinds.get(kind).validate(STUDY)
        assert kinds.get(kind).validate(once) == once


def test_plan_orders_takeoffs_then_rounds_and_depends_on_earlier_rounds_only():
    kind = _kind()
    params = kind.validate(STUDY)
    plan = study_plan(params)
    assert len(plan) == 6 + 6 * 5 * 4  # a take-off per design; 5 rounds x 4 winds each
    assert [c["t"] for c in plan[:6]] == ["takeoff"] * 6
    assert [c["r"] for c in plan[6:]] == sorted(c["r"] for c in plan[6:])  # round-major
    for i, chunk in enumerate(plan):
        deps = kind.depends_on(params, i)
        assert all(d < i for d in deps)  # the queue's order runs dependencies first
        if chunk["t"] == "takeoff" or chunk["r"] == 0:
            assert deps == []
        else:
            assert {plan[d]["d"] for d in deps} == {chunk["d"]}
            assert {plan[d]["r"] for d in deps} == set(range(chunk["r"]))
            assert len(deps) == 4 * chunk["r"]
    no_rule = kind.validate({**STUDY, "sequential": False})
    assert all(kind.depends_on(no_rule, i) == [] for i in range(len(plan)))


@pytest.mark.parametrize("params, field, words", [
    ({"wing_loading": "20:25:5", "design": {"target_height": 5000}}, "wing_loading",
     "none of the study"),
    ({"wingspan": "1:20:0.5", "wing_loading": "2:20:1"}, "wingspan", "more than 400"),
    ({"design": {"wingspan": 3}, "wingspan": "3:5:1"}, "design.wingspan", "study axis"),
    ({"threshold": 1.5}, "threshold", "<= 1"),
    ({"wingspan": "5:1:1"}, "wingspan", "reversed"),
    ({"flights": 200, "wingspan": "2:10:2", "wing_loading": "2:12:2"}, "flights",
     "at most 20,000"),
    ({"max_ground_power": -1}, "max_ground_power", "> 0"),
    ({"objective": "cost"}, "objective", "ground_power"),
    ({"controller": "pid"}, "controller", "scheduled"),
    ({"sequential": "yes"}, "sequential", "true or false"),
])
def test_bad_study_parameters_name_the_field(params, field, words):
    with pytest.raises(JobParamsError) as err:
        kinds.get("design_study").validate(params)
    assert err.value.field == field and words in str(err.value)


def test_the_sequential_rule_saves_flights_and_keeps_every_decision(inline_service):
    service = inline_service
    seq = service.submit("selftest_design_study", STUDY)
    full = service.submit("selftest_design_study", {**STUDY, "sequential": False})
    s_seq, d_seq, f_seq = _result(service, seq)
    s_full, d_full, f_full = _result(service, full)
    assert s_full["flights_flown"] == 600 and s_full["flights_saved"] == 0
    assert s_seq["flights_flown"] + s_seq["flights_saved"] == 600
    # the two never-landing designs stop after one round, the two always-landing ones after 3
    assert s_seq["flights_saved"] >= 2 * 80 + 2 * 40
    # the same verdicts as the full campaign on every design ...
    assert list(d_seq.sort_values("design_index")["verdict"]) == \
        list(d_full.sort_values("design_index")["verdict"])
    assert list(d_seq["recommended"]) == list(d_full["recommended"])
    # ... from a subset of the full campaign's own flights (same seeds, same rows)
    merged = _flights(f_seq).merge(_flights(f_full), on=["design_index", "wind_index", "flight"],
                                   suffixes=("", "_full"))
    assert len(merged) == len(f_seq)
    assert (merged["outcome"] == merged["outcome_full"]).all()
    assert (merged["seed"] == merged["seed_full"]).all()
    by_design = d_seq.set_index("design_index")
    landing = by_design[by_design["wing_loading_kg_m2"] == 4.0]
    assert (landing["flights_flown"] == 60).all() and (landing["verdict"] == "meets").all()
    assert (landing["decided_by"] == "predicted").all()
    never = by_design[by_design["wing_loading_kg_m2"] == 15.0]
    assert (never["flights_flown"] == 20).all() and (never["verdict"] == "fails").all()
    # the recommended design: the least P_g among those that land (the 3 m span at 4 kg/m2)
    best = s_seq["recommended"]
    assert best["wing_loading_kg_m2"] == 4.0 and best["wingspan_m"] == 3.0
    assert best["design"]["wingspan"] == 3.0 and best["margins"]["landed_share_minus_threshold"] \
        == pytest.approx(best["landed_share"] - 0.98)


def test_a_budget_moves_the_recommendation_or_empties_the_region(inline_service):
    service = inline_service
    base = _result(service, service.submit("selftest_design_study", STUDY))[1]
    cheap = base[base["in_region"]].sort_values("ground_power_W")
    limit = float(cheap["ground_power_W"].iat[0]) * 0.5
    summary, designs, _ = _result(service, service.submit(
        "selftest_design_study", {**STUDY, "max_ground_power": limit}))
    assert summary["recommended"] is None and summary["in_region"] == 0
    assert "none of them is within the budgets" in summary["message"] and "P_g" in \
        summary["message"]
    assert designs["meets_threshold"].sum() == base["meets_threshold"].sum()


def test_results_do_not_depend_on_the_backend(inline_service, service):
    """Inline (one process) against embedded (2 processes) and Celery (2 workers)."""
    params = {**STUDY, "flights": 10, "round_flights": 2, "wind": [0, 6]}
    ref = service_ref = inline_service
    want = _result(service_ref, ref.submit("selftest_design_study", params))
    job = service.submit("selftest_design_study", params)
    assert wait_finished(service, job, 120)["status"] == "succeeded"
    got = _result(service, job)
    pd.testing.assert_frame_equal(_decisions(got[1]), _decisions(want[1]))
    pd.testing.assert_frame_equal(_flights(got[2]), _flights(want[2]), check_like=True)
    assert got[0]["flights_saved"] == want[0]["flights_saved"] > 0


def test_cancel_keeps_the_finished_flights(tmp_path):
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    service = JobService(store, EmbeddedBackend(store, workers=2))
    try:
        job = service.submit("selftest_design_study", {**STUDY, "sleep_ms": 20})
        wait_for(lambda: service.status(job)["units_done"] >= 40, 60, what="study under way")
        service.cancel(job)
        status = wait_finished(service, job, 60)
        assert status["status"] == "cancelled" and status["partial"]
        summary, designs, flights = _result(service, job)
        assert 0 < summary["flights_flown"] == len(flights) < 600
        assert designs["flights_flown"].sum() == len(flights)
    finally:
        service.close()


def _every_flight_once(service: JobService, job: str, want: pd.DataFrame) -> None:
    status = service.status(job)
    assert status["status"] == "succeeded" and not status["partial"], status
    got = _flights(service.result(job).tables["flights"])
    assert not got.duplicated(["design_index", "wind_index", "flight"]).any()
    pd.testing.assert_frame_equal(got[want.columns], want)


def test_embedded_worker_killed_mid_study(tmp_path, inline_service):
    params = {**STUDY, "flights": 10, "round_flights": 2, "sleep_ms": 30}
    want = _flights(_result(inline_service, inline_service.submit(
        "selftest_design_study", params))[2])
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    service = JobService(store, EmbeddedBackend(store, workers=2))
    try:
        job = service.submit("selftest_design_study", params)
        wait_for(lambda: service.status(job)["units_done"] >= 20, 60, what="study under way")
        running = wait_for(lambda: [r["worker"] for r in store.chunk_rows(job)
                                    if r["state"] == "running"], 10, what="a running chunk")
        os.kill(int(running[0].rpartition(":")[2]), signal.SIGKILL)
        wait_finished(service, job, 120)
        _every_flight_once(service, job, want)
    finally:
        service.close()


def test_celery_worker_killed_mid_study(celery_cluster, celery_service, inline_service):
    params = {**STUDY, "flights": 10, "round_flights": 2, "sleep_ms": 60, "seed": 12}
    want = _flights(_result(inline_service, inline_service.submit(
        "selftest_design_study", params))[2])
    service = celery_service
    job = service.submit("selftest_design_study", params)
    wait_for(lambda: service.status(job)["units_done"] >= 20, 60, what="study under way")
    pids = {str(p.pid): name for name, p in celery_cluster.workers.items()}
    victim = wait_for(lambda: [pids[pid] for r in service.store.chunk_rows(job)
                               if r["state"] == "running"
                               and (pid := r["worker"].rpartition(":")[2]) in pids], 10,
                      interval=0.01, what="a running chunk")[0]
    celery_cluster.kill(victim)
    celery_cluster.start()
    wait_finished(service, job, 180)
    _every_flight_once(service, job, want)


APP = textwrap.dedent("""
    import sys, time
    from jobs import JobService, kinds
    from jobs.backends import EmbeddedBackend
    from jobs.store import Store
    if __name__ == "__main__":
        kinds.register_selftest_kinds()
        store = Store(sys.argv[1])
        service = JobService(store, EmbeddedBackend(store, workers=2))
        print(service.submit("selftest_design_study", eval(sys.argv[2])), flush=True)
        time.sleep(600)
""")


def test_a_restarted_app_resumes_the_study(tmp_path, inline_service):
    params = {**STUDY, "flights": 10, "round_flights": 2, "sleep_ms": 30}
    want = _flights(_result(inline_service, inline_service.submit(
        "selftest_design_study", params))[2])
    url = f"sqlite:///{tmp_path}/runs.sqlite"
    script = tmp_path / "app.py"
    script.write_text(APP)
    app = subprocess.Popen([sys.executable, str(script), url, repr(params)], cwd=ROOT,
                           stdout=subprocess.PIPE, text=True, start_new_session=True,
                           env={**os.environ, "PYTHONPATH": str(ROOT)})
    job = app.stdout.readline().strip()
    store = Store(url)
    try:
        wait_for(lambda: store.get_run(job).units_done >= 20, 60, what="study under way")
        os.killpg(app.pid, signal.SIGKILL)
        app.wait(10)
        time.sleep(0.2)
        assert store.get_run(job).status == "running"
        service = JobService(store, EmbeddedBackend(store, workers=2))
        try:
            wait_finished(service, job, 120)
            _every_flight_once(service, job, want)
        finally:
            service.close()
    finally:
        if app.poll() is None:
            os.killpg(app.pid, signal.SIGKILL)
        store.dispose()


def test_a_waiting_chunk_runs_a_dependency_nobody_holds(tmp_path):
    """Chunks handed over out of order (a redelivery queued behind later rounds): the later
    chunk runs its dependencies itself instead of waiting for ever."""
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    backend = InlineBackend(store, run=False)
    service = JobService(store, backend)
    params = {**STUDY, "flights": 4, "round_flights": 2, "wind": [0]}
    job = service.submit("selftest_design_study", params)
    backend.pending.reverse()  # the last round's chunks first
    backend.drain()
    status = service.status(job)
    assert status["status"] == "succeeded", status
    rows = store.chunk_rows(job)
    assert all(r["state"] == "done" for r in rows)


def test_a_small_real_study_flies_and_compares_with_the_equations(inline_service):
    """Two sized designs, real take-offs and full cycles (one wind, two flights each)."""
    service = inline_service
    job = service.submit("design_study", {"wingspan": "3:5:2", "wing_loading": 8, "wind": [4],
                                          "flights": 2, "round_flights": 2, "seed": 3,
                                          "threshold": 0.5})
    summary, designs, flights = _result(service, job)
    assert len(designs) == 2 and len(flights) == 4
    assert set(flights["outcome"]) <= {"landed", "off_rails", "stall", "crash", "tether_break",
                                       "timeout"}
    # the take-off is sized to reach v* in L (issue 12): the ratios are 1 to a few 1e-4
    assert designs["liftoff_speed_over_v_star"].between(0.99, 1.01).all()
    assert designs["travel_over_rail_length"].between(0.99, 1.01).all()
    # Eq. 20.4 on the simulated plant (factored) bounds the peak slide power within 10 %
    assert designs["slide_power_over_eq20_4_factored_plant"].between(0.85, 1.1).all()
    assert (designs["landed"] <= designs["flights_flown"]).all()
    assert summary["flights_flown"] == 4


def test_a_waiting_chunk_returns_when_the_run_fails_meanwhile(tmp_path):
    """Dependencies nobody will ever store (the run failed while a chunk waited on them): the
    wait gives up at once instead of running them again and again."""
    import threading

    from jobs.worker import await_dependencies

    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    service = JobService(store, InlineBackend(store, run=False))
    job = service.submit("selftest_design_study", {**STUDY, "flights": 4, "round_flights": 2,
                                                    "wind": [0]})
    params = store.get_run(job).params
    last = len(study_plan(params)) - 1
    deps = kinds.get("selftest_design_study").depends_on(params, last)
    store.fail(job, "a flight raised")
    outcome = []
    waiter = threading.Thread(target=lambda: outcome.append(
        await_dependencies(store, job, deps, lambda: False)), daemon=True)
    waiter.start()
    waiter.join(10)
    assert outcome == [None] and not waiter.is_alive(), "the wait did not give up"


def test_the_api_serves_the_per_design_table(inline_service):
    import io

    import flask

    from jobs.http import create_blueprint

    app = flask.Flask("study-api")
    app.register_blueprint(create_blueprint(inline_service))
    client = app.test_client()
    res = client.post("/api/jobs", json={"kind": "selftest_design_study", "params": {
        **STUDY, "flights": 4, "round_flights": 2, "wind": [0]}})
    assert res.status_code in (200, 201, 202), res.get_json()
    job = res.get_json()["id"]
    csv = client.get(f"/api/jobs/{job}/result.csv")
    assert csv.status_code == 200
    table = pd.read_csv(io.BytesIO(csv.data))
    assert len(table) == 6 and {"landed_share", "verdict", "recommended"} <= set(table)
    bad = client.post("/api/jobs", json={"kind": "design_study", "params": {"wingspan": "5:1:1"}})
    assert bad.status_code == 400 and bad.get_json()["field"] == "wingspan"


def test_a_cancelled_study_keeps_its_finished_rounds_and_decides_no_partial_one(tmp_path):
    from jobs.worker import execute_chunk

    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    backend = InlineBackend(store, run=False)
    service = JobService(store, backend)
    job = service.submit("selftest_design_study", {**STUDY, "flights": 10, "round_flights": 5,
                                                    "wind": [0, 6]})
    plan = study_plan(store.get_run(job).params)
    # the take-offs, all of round 0, and one wind of round 1 of design 0: then the cancel
    first = [i for i, c in enumerate(plan) if c["t"] == "takeoff" or c["r"] == 0]
    for i in first + [next(i for i, c in enumerate(plan) if c["t"] == "flights"
                           and c["r"] == 1 and c["d"] == 0)]:
        execute_chunk(store, job, i)
    status = service.cancel(job)
    assert status["status"] == "cancelled" and status["partial"]
    summary, designs, flights = _result(service, job)
    by = designs.set_index("design_index")
    assert by.loc[0, "flights_flown"] == 15 and by.loc[0, "verdict"] == "undecided"
    # whole rounds stand: the never-landing designs were curtailed after round 0
    never = by[by["wing_loading_kg_m2"] == 15.0]
    assert (never["verdict"] == "fails").all() and (never["flights_flown"] == 10).all()
    assert summary["flights_flown"] == len(flights) == 6 * 10 + 5
