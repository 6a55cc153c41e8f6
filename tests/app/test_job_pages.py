"""Simulate, Landing campaign and Runs without a browser: inputs, job flow, views, links."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from dash import no_update
from hypothesis import given, settings
from hypothesis import strategies as st

from jobs import kinds
from pages import _campaign_core as cc
from pages import _jobs_ui as jui
from pages import _runs_core as rc
from pages import _simulate_core as sc
from pages import _simulate_results as sr

kinds.register_selftest_kinds()


SIM = {"mode": "takeoff", "aircraft": "heavy", "wind": "0", "seed": "1", "duration": "1",
       "controller": "chapter"}
CMP = {"aircraft": ["heavy"], "winds": "0,2", "flights": "3", "seed": "1",
       "controller": "chapter", "kind": "selftest_campaign", "sleep_ms": "0"}


def test_simulate_inputs_are_checked_beside_each_field():
    ok = sc.parse_inputs(SIM)
    assert ok.valid and ok.kind == "takeoff"
    assert ok.params == {"aircraft": "heavy", "wind": 0.0, "duration": 1.0, "seed": 1}
    bad = sc.parse_inputs({**SIM, "wind": "abc", "seed": "1.5", "mode": "x"})
    assert "'abc'" in bad.errors["wind"] and "integer" in bad.errors["seed"]
    assert "mode='x'" in bad.errors["mode"] and not bad.params
    assert sc.parse_inputs({**SIM, "mode": "flight"}).params["controller"] == "chapter"


def test_simulate_check_uses_the_job_layers_ranges_and_availability(page):
    sim = page("simulate")
    n = len(sim.TEXTS)
    out = sim.check_view({**SIM, "wind": "25"}, None)
    assert out[0] is True and "within [0, 20] m/s" in out[n]
    assert out[-5] is True  # Run disabled
    assert out[-2] == {"display": "none"} and out[-1] == ""  # no custom aircraft fields
    out = sim.check_view({**SIM, "wind": "3"}, "0" * 32)
    assert out[-4] == f"?wind=3&duration=1&run={'0' * 32}" and out[-5] is False
    field, _ = jui.kind_problem("flight", {"aircraft": "heavy"})
    flight = sim.check_view({**SIM, "mode": "flight"}, None)
    if field == "kind":
        assert "Not available yet" in str(flight[-6]) and flight[-5] is True
    else:
        assert flight[-6] == ""
    assert jui.kind_problem("nope")[0] == "kind"


def test_simulate_runs_a_takeoff_and_shows_it(svc, page):
    sim = page("simulate")
    run_id, ids, message, *_ = sim.choose_job(svc, 1, SIM, ["f" * 32], None, False)
    assert message == "" and ids == ["f" * 32, run_id]
    state = jui.panel_state(svc, run_id, None)
    assert state[0] == 100.0 and state[5] is True and state[6] is True
    done = state[-1]
    assert done == {"id": run_id, "status": "succeeded", "has_result": True}
    assert jui.panel_state(svc, run_id, done)[-1] is no_update  # results built once
    outcome, path, tension, comparison, takeoff, disabled, style = sim.results_view(svc, done)
    assert "Outcome: ok" in str(outcome) and disabled is False and style == {}
    assert path.data[0].type == "scatter3d" and "way points" in [t.name for t in path.data]
    assert "Eq. (20.4)" in str(comparison) and "tension" in str(tension.data[0].name)
    assert len(takeoff.data) >= 6
    payload, status = sim.download_payload(svc, done)
    assert payload["filename"].startswith("takeoff_heavy_wind0ms_seed1_") and "rows" in status
    header = payload["content"].splitlines()[0].split(",")
    assert header[0] == "t_s" and {"pX_m", "tension_N", "phase"} <= set(header)
    # reopened from the tab's job list: the inputs come back from the run's parameters
    restored = sim.choose_job(svc, None, SIM, [run_id], None, False)
    assert restored[0] == run_id and restored[3:15] == ["takeoff", "heavy", "chapter", "heavy",
                                                         "table-20.2", "0", "1", "1", "2.54",
                                                         "1.68", "600", "16.6"]
    # a preset's run leaves the design inputs at the sizing's defaults
    assert restored[15:15 + len(sim.DESIGN_INPUTS)] == [sim.DEFAULTS[k] for k in sim.DESIGN_INPUTS]


def test_simulate_bad_or_unknown_run_ids_are_reported(svc, page):
    sim = page("simulate")
    assert "No run with id 'x'" in str(jui.panel_state(svc, "x", None)[4])
    assert "No run with id" in str(jui.panel_state(svc, "a" * 32, None)[4])
    sweep = svc.submit("sweep", {"wingspan": 5, "wing_loading": 10})
    out = sim.choose_job(svc, None, SIM, [], sweep, False)
    assert out[0] is None and "'sweep' run" in out[2]
    assert "Fix the marked" in sim.choose_job(svc, 1, {**SIM, "seed": "x"}, [], None, False)[2]


def test_failed_job_shows_its_message(svc):
    run_id = svc.submit("selftest_campaign", {"wind": 0, "flights": 2, "fail_flight": 1,
                                              "fail_message": "the wing fell off"})
    state = jui.panel_state(svc, run_id, None)
    assert "the wing fell off" in str(state[4]) and state[2] == "danger"
    assert state[-1]["has_result"] is False


def test_comparison_frame_and_waypoints():
    summary = {"liftoff_speed_ms": 13.0, "peak_slide_power_accelerating_W": 2800.0,
               "eq20_4": {"eq20_4_ground_power_W": 3000.0, "eq20_4_travel_m": 2.3,
                          "eq20_4_moving_mass_kg": 5.5}}
    frame = sr.comparison_frame(summary, "heavy")
    row = frame.iloc[0]
    assert row.analytic == 3.0 and row.simulated == 2.8 and row.chapter_analytic == 3.1
    assert sr.comparison_frame(summary, "light").chapter_simulated.isna().all()
    assert "M = 5.5 kg" in sr.eq20_4_inputs_text(summary)
    assert sr.waypoints_of({"settings": {"waypoints_m": [[1, 2, 3], [4, 5, 6]]}}).shape == (2, 3)
    ts = pd.DataFrame({"pX_m": [0.0, 10.0], "pY_m": [0.0, 0.0], "pZ_m": [0.0, -1.0]})
    wps = sr.waypoints_of({})
    assert len(sr.waypoints_in_view(ts, wps)) == 1 and len(wps) == 2
    assert len(sr.thin(pd.DataFrame({"a": range(10_001)}), 1000)) <= 1001


def test_campaign_inputs():
    ok = cc.parse_inputs({**CMP, "kind": "campaign", "aircraft": ["heavy", "light"]})
    assert ok.params == {"aircraft": ["heavy", "light"], "wind": [0.0, 2.0], "flights": 3,
                         "seed": 1, "controller": "chapter", "disturbance": "uniform"}
    dryden = cc.parse_inputs({**CMP, "kind": "campaign", "disturbance": "dryden"})
    assert dryden.params["disturbance"] == "dryden"
    assert "not allowed" in cc.parse_inputs({**CMP, "disturbance": "storm"}).errors["disturbance"]
    assert cc.texts_of_params("campaign", dryden.params)["disturbance"] == "dryden"
    bad = cc.parse_inputs({**CMP, "aircraft": [], "winds": "0,,2", "flights": "1001"})
    assert bad.errors["aircraft"] and "is empty" in bad.errors["winds"]
    assert "2,000" in cc.parse_inputs({**CMP, "flights": "1001"}).errors["flights"]
    assert "within [0, 20]" in cc.parse_inputs({**CMP, "winds": "30"}).errors["winds"]
    assert cc.query_of(cc.parse_query({"winds": "0", "run": "ab"})[0], "ab") == {
        "winds": "0", "run": "ab"}


def test_campaign_flow_with_the_fake_campaign(svc, page):
    cmp = page("campaign")
    assert cmp.check_view(CMP, None)[-4] == ""
    run_id, ids, message, *_ = cmp.choose_job(svc, 1, CMP, [], None, False)
    done = jui.panel_state(svc, run_id, None)[-1]
    outcome, table, fig, disabled, _style, _figures = cmp.results_view(svc, done)
    assert "-0.46" in str(cmp.results_view(svc, None)[1])  # the chapter's table alone
    assert "of 6 flights landed on the rails" in str(outcome) and disabled is False
    assert "selftest" in str(table) and fig.layout.title.text.startswith("Fig. 20.11")
    payload, _ = cmp.download_payload(svc, done)
    assert payload["content"].splitlines()[0].startswith("flight_index,wind_ms,seed,outcome")
    texts = cc.texts_of_params("selftest_campaign", svc.status(run_id)["params"])
    assert texts["flights"] == "3" and texts["winds"] == "0,2"


def test_run_pressed_again_while_the_same_job_is_under_way_queues_nothing(svc, page):
    cmp = page("campaign")
    checked = cc.parse_inputs(CMP)
    kind, normal = svc.validate(checked.kind, checked.params)
    # a run of the same job that no worker has picked up yet
    queued = svc.store.create_run(kind.name, normal, seed=1, n_chunks=1, units_total=6,
                                  unit_name="flights", backend="inline")
    before = svc.store.count_runs()
    run_id, _, message, *_ = cmp.choose_job(svc, 2, CMP, [queued], queued, False)
    assert svc.store.count_runs() == before and queued in message
    # other parameters, or the same once the first has finished: a new run
    other = dict(CMP, seed="2")
    run_id, *_ = cmp.choose_job(svc, 3, other, [queued], queued, False)
    assert run_id != queued and svc.store.count_runs() == before + 1
    svc.store.request_cancel(queued)  # Cancel pressed: the same job may be run again at once
    run_id, *_ = cmp.choose_job(svc, 4, CMP, [queued], queued, False)
    assert run_id != queued and svc.store.count_runs() == before + 2
    finished = svc.store.create_run(kind.name, normal, seed=1, n_chunks=1, units_total=6,
                                    unit_name="flights", backend="inline")
    svc.store.fail(finished, "stopped by hand")
    run_id, *_ = cmp.choose_job(svc, 5, CMP, [finished], finished, False)
    assert run_id != finished and svc.store.count_runs() == before + 4


def test_campaign_without_its_kind_says_so_at_the_run_button(page):
    cmp = page("campaign")
    field, _ = jui.kind_problem("campaign", {"aircraft": ["heavy"], "wind": [0.0],
                                             "flights": 1, "seed": 1})
    out = cmp.check_view({**CMP, "kind": "campaign"}, None)
    if field == "kind":
        assert "not available yet" in str(out[-4]) and out[-3] is True
    else:
        assert out[-4] == "" and out[-3] is False


def test_table_20_3_comparison_beside_the_chapter():
    flights = pd.DataFrame({"aircraft": ["heavy"] * 3, "wind_ms": [0.0] * 3,
                            "outcome": ["landed", "landed", "off_rails"],
                            "touchdown_x_m": [-0.4, -0.5, 3.0], "touchdown_y_m": [0, 0.1, 0.3],
                            "landing_speed_ms": [17.0, 17.2, 16.8]})
    frame = cc.comparison_frame(cc.summary_frame(flights))
    row = frame.iloc[0]
    assert row.mean_x_m == pytest.approx(2.1 / 3) and row.mean_x_m_chapter == -0.46
    assert row.landed_pct == pytest.approx(200 / 3)


def test_runs_rows_links_and_compare(svc, page):
    runs = page("runs")
    a = svc.submit("selftest_campaign", {"wind": [0, 4], "flights": 2, "seed": 1,
                                         "sleep_ms": 0})
    b = svc.submit("takeoff", {"aircraft": "light", "duration": 0.2, "seed": 3})
    rows = rc.run_rows(svc.list_runs())
    assert [r["id"] for r in rows] == [b, a]
    assert rows[0]["href"] == f"/simulate?run={b}" and "aircraft = light" in rows[0]["params"]
    assert rows[1]["href"] == f"/campaign?kind=selftest_campaign&run={a}"
    assert rc.reopen_href("sweep", "x") == "/design-space?run=x"
    assert [o["value"] for o in rc.campaign_choices(svc.list_runs())] == [a]
    table, opts_a, opts_b, sig = runs.list_view(svc, None, None)
    assert b in str(table) and opts_a == opts_b and len(opts_a) == 1
    import json

    again = runs.list_view(svc, None, None, json.loads(json.dumps(sig)))  # as the browser has it
    assert again[0] is no_update  # nothing changed: nothing sent
    view, message = runs.campaign_view(svc, a, "a")
    assert message == "" and "runs-a-table" in str(view)
    assert "not a campaign" in runs.campaign_view(svc, b, "b")[1]
    assert "not a run id" in runs.campaign_view(svc, "zz", "b")[1]
    payload, status = runs.download_payload(svc, b)
    assert payload["filename"].startswith("takeoff_timeseries_") and "rows" in status
    values, notes = rc.parse_query({"kind": "zz", "status": "done", "x": "1"})
    assert values["kind"] is None and len(notes) == 3


def test_layouts_read_no_job_and_compute_nothing(page, monkeypatch):
    def forbidden(*args, **kwargs):
        raise AssertionError("job store read at layout time")

    monkeypatch.setattr(jui, "service", forbidden)
    for name, query in (("simulate", {"run": "abc", "wind": "x"}),
                        ("campaign", {"winds": "q", "kind": "zz"}),
                        ("runs", {"a": "1", "kind": "zz"})):
        assert page(name).layout(**query) is not None

TEXT = st.one_of(st.none(), st.text(max_size=12), st.integers().map(str),
                 st.floats(allow_nan=True).map(str))


@settings(max_examples=150, deadline=None)
@given(wind=TEXT, seed=TEXT, duration=TEXT, mode=TEXT)
def test_any_simulate_text_is_a_value_or_a_message(wind, seed, duration, mode):
    out = sc.parse_inputs({**SIM, "wind": wind, "seed": seed, "duration": duration,
                           "mode": mode})
    assert all(m is None or (isinstance(m, str) and m) for m in out.errors.values())
    assert bool(out.params) == out.valid
    if out.valid:
        assert isinstance(out.params["seed"], int) and out.params["seed"] >= 0


@settings(max_examples=150, deadline=None)
@given(winds=TEXT, flights=TEXT, seed=TEXT,
       aircraft=st.lists(st.sampled_from(["heavy", "light", "x"]), max_size=3))
def test_any_campaign_text_is_a_value_or_a_message(winds, flights, seed, aircraft):
    out = cc.parse_inputs({**CMP, "winds": winds, "flights": flights, "seed": seed,
                           "aircraft": aircraft})
    assert all(m is None or (isinstance(m, str) and m) for m in out.errors.values())
    if out.valid:
        total = out.params["flights"] * len(out.params["wind"])
        assert 1 <= total <= 2000 * 2 and all(0 <= w <= 20 for w in out.params["wind"])


def test_a_full_cycle_gets_the_takeoff_comparison_from_its_time_series():
    t = [0.0, 0.1, 0.2, 0.3, 5.0, 30.0]
    ts = pd.DataFrame({"t_s": t, "phase": ["on_slide"] * 3 + ["climb", "climb", "pattern"],
                       "power_M2_W": [0.0, 900.0, 1500.0, -800.0, 0.0, 0.0],
                       "power_onboard_W": [0.0, 0.0, 0.0, 90.0, 80.0, 300.0]}).set_index("t_s")
    summary = {"liftoff_speed_ms": 10.8, "liftoff_distance_m": 1.6, "outcome": "landed"}
    out = sr.takeoff_summary(ts, summary, "heavy")
    assert out["liftoff_time_s"] == 0.3 and out["peak_slide_power_accelerating_W"] == 1500.0
    assert out["peak_onboard_power_W"] == 90.0  # the climb, not the pattern 30 s later
    assert out["eq20_4"]["eq20_4_speed_ms"] == 10.8 and out["eq20_4"]["eq20_4_ground_power_W"] > 0
    assert sr.takeoff_summary(ts, {**summary, "eq20_4": {"x": 1}}, "heavy")["eq20_4"] == {"x": 1}


# ------------------------------------------------------------------ Design space: large grids


def test_design_space_large_grid_runs_as_a_sweep_job_and_maps_its_result(svc, page):
    from pages import _design_space_core as dc

    ds = page("design_space")
    values = {"nx": "450", "ny": "300", "quantity": "added_mass_kg"}  # 135,000 designs
    c = dc.parse_controls(values)
    assert c.background and c.designs == 135_000
    out = ds.update_view(values, initial=True, done=None, svc=svc)
    assert out[-1] is False and "Run in background" in str(out[-3])  # run enabled, said why
    assert "press 'Run in background'" in out[-4].layout.annotations[0].text
    assert "Run in background" in ds.download_payload(values, None, svc)[1]
    # a small grid stays inline and cannot go to the background
    small = ds.update_view({"nx": "200", "ny": "200"}, initial=True, done=None, svc=svc)
    assert small[-1] is True and small[-4].data and "40,000 designs" in small[-2]
    # a run of this grid still queued: the map says it is being sized
    queued = svc.store.create_run("sweep", kinds.get("sweep").validate(dc.sweep_job_params(c)),
                                  seed=None, n_chunks=1, units_total=c.designs,
                                  unit_name="designs", backend="inline")
    waiting = ds.update_view(values, initial=False, done=None, svc=svc, run_id=queued)
    assert f"Run {queued} is sizing this grid's 135,000 designs" in str(waiting[-3])
    assert "sizing in the background" in waiting[-4].layout.annotations[0].text
    run_id, ids, message, *_ = ds.choose_job(svc, 1, {k: values.get(k) for k in
                                                      dc.JOB_INPUTS}, [], None, None)
    assert message == "" and ids == [run_id]
    status = svc.status(run_id)
    assert status["status"] == "succeeded" and status["summary"]["designs"] == 135_000
    assert dc.job_matches(status, c)
    panel = jui.panel_state(svc, run_id, None)
    done = panel[-1]
    assert done == {"id": run_id, "status": "succeeded", "has_result": True}
    out = ds.update_view(values, initial=False, done=done, svc=svc)
    fig, summary = out[-4], out[-2]
    heat = fig.data[0]
    assert np.shape(heat.z) == (300, 400)  # 450 wing loadings thinned to 400 for the plot
    assert heat.x[0] == 2.0 and heat.x[-1] == 25.0 and heat.y[-1] == 20.0
    assert "135,000 designs (450 × 300, sized in the background)" in summary
    assert "shown on 400 × 300" in summary
    assert "120,000 of 135,000 designs drawn" in fig.layout.title.text
    assert "400 × 300" not in panel[1] and "135,000 / 135,000 designs" in panel[1]
    # the thinned map holds the job's own values at the kept grid points
    full = svc.result(run_id, tables=["designs"]).tables["designs"]
    kept = dc.job_plot_frame(svc.store, run_id, status["params"])
    merged = kept.merge(full, on=["wing_loading_kg_m2", "wingspan_m"], suffixes=("", "_full"))
    assert len(merged) == len(kept) == 120_000
    assert np.allclose(merged["ground_power_W"], merged["ground_power_W_full"], equal_nan=True)
    # another grid is not this run's: no map from it
    other = ds.update_view({**values, "ny": "301"}, initial=False, done=done, svc=svc)
    assert "press 'Run in background'" in other[-4].layout.annotations[0].text
    # the CSV: a link to the run's full table in the job store
    data, link = ds.download_payload(values, done, svc)
    assert data is None and f"/api/jobs/{run_id}/result.csv?table=designs" in str(link)
    # the link holds the run; reopening it by id alone gives back the grid
    query, _ = ds.link_view(values, run_id)
    assert f"run={run_id}" in query and "nx=450" in query
    assert ds.link_view({"nx": "20"}, run_id)[0] == "?nx=20"  # a small grid: no run in it
    back = ds.choose_job(svc, None, {}, [], run_id, "run")
    filled = dict(zip(dc.JOB_INPUTS, back[3:], strict=True))
    assert (filled["nx"], filled["ny"], filled["axes"]) == ("450", "300", "wl-d")
    assert (filled["wl_min"], filled["wl_max"], filled["d_max"]) == ("2", "25", "20")
    # a bare link restores the tab's newest sweep, a link with controls keeps its own
    assert ds.choose_job(svc, None, {}, [run_id], None, "latest")[0] == run_id
    assert ds.choose_job(svc, None, {}, [run_id], None, None)[0] is no_update


def test_design_space_plot_indices_are_even_and_keep_both_ends():
    from pages._design_space_core import plot_indices

    assert list(plot_indices(5)) == [0, 1, 2, 3, 4]
    idx = plot_indices(1000)
    assert len(idx) == 400 and idx[0] == 0 and idx[-1] == 999
    assert np.ptp(np.diff(idx)) <= 1  # evenly spread


# ------------------------------------------------------------------ Simulate: custom aircraft

CUSTOM = {**SIM, "aircraft": "custom", "base": "heavy", "mass_kg": "2", "wingspan_m": "2",
          "propeller_power_W": "700", "peak_thrust_N": "18"}


def test_simulate_custom_aircraft_inputs_are_checked_beside_each_field(page):
    ok = sc.parse_inputs(CUSTOM)
    assert ok.valid and ok.params["aircraft_params"] == {
        "base": "heavy", "mass_kg": 2.0, "wingspan_m": 2.0, "propeller_power_W": 700.0,
        "peak_thrust_N": 18.0}
    bad = sc.parse_inputs({**CUSTOM, "mass_kg": "abc", "wingspan_m": "9", "base": "medium"})
    assert "mass m is not a number: 'abc'; allowed: 0.5 to 6 kg" in bad.errors["mass_kg"]
    assert "wingspan b = 9 is not allowed: must be 1 to 3 m" == bad.errors["wingspan_m"]
    assert "base='medium'" in bad.errors["base"] and not bad.params
    # a preset ignores the custom fields (hidden), and the link leaves them out
    assert sc.parse_inputs({**CUSTOM, "aircraft": "heavy", "mass_kg": "abc"}).valid
    assert sc.query_of({**CUSTOM, "aircraft": "heavy"}, None) == {"duration": "1"}
    assert sc.query_of(CUSTOM, None) == {
        "aircraft": "custom", "duration": "1", "mass_kg": "2", "wingspan_m": "2",
        "propeller_power_W": "700", "peak_thrust_N": "18"}
    sim = page("simulate")
    n = len(sim.TEXTS)
    i_mass, i_span = sim.TEXTS.index("mass_kg"), sim.TEXTS.index("wingspan_m")
    out = sim.check_view(CUSTOM, None)
    assert out[-2] == {} and out[-5] is False  # fields shown, Run enabled
    assert out[-1] == "wing area S = b²/8.9 = 0.449 m², wing loading w_l = m/S = 4.45 kg/m²"
    # within the field's own range, but a wing loading the job layer refuses: said beside m
    heavy_wing = sim.check_view({**CUSTOM, "mass_kg": "5.5", "wingspan_m": "1.2"}, None)
    assert heavy_wing[i_mass] is True and "wing loading" in heavy_wing[n + i_mass]
    assert heavy_wing[-5] is True
    # a bad value from a link is reported beside its input
    texts, _, _ = sc.parse_query({"aircraft": "custom", "peak_thrust_N": "lots"})
    linked = sim.check_view(texts, None)
    i_thrust = sim.TEXTS.index("peak_thrust_N")
    assert linked[i_thrust] is True and "'lots'" in linked[n + i_thrust]
    # a full cycle flies the custom airframe too: the same fields are fine for a flight
    flight = sim.check_view({**CUSTOM, "mode": "flight"}, None)
    assert flight[i_span] is False and flight[-5] is False
    assert sim.fill_custom(1, "light") == ["1.2", "1.68", "320", "8"]


def test_simulate_runs_a_custom_takeoff_and_reopens_it(svc, page):
    sim = page("simulate")
    run_id, _ids, message, *_ = sim.choose_job(svc, 1, CUSTOM, [], None, False)
    assert message == ""
    done = jui.panel_state(svc, run_id, None)[-1]
    assert done["has_result"]
    outcome, path, _tension, comparison, _takeoff, _disabled, _style = sim.results_view(svc, done)
    assert "custom aircraft from the heavy preset (m = 2 kg, b = 2 m, P_prop = 700 W, " \
        "F_T,max = 18 N)" in str(outcome)
    summary = svc.status(run_id)["summary"]
    assert summary["eq20_4"]["eq20_4_moving_mass_kg"] == pytest.approx(5.0)  # 2 + slide + drum
    assert "M = 5 kg" in str(comparison)
    restored = sim.choose_job(svc, None, {}, [], run_id, True)
    filled = dict(zip(sim.INPUTS, restored[3:], strict=True))
    assert {k: filled[k] for k in ("aircraft", "base", "mass_kg", "wingspan_m",
                                   "propeller_power_W", "peak_thrust_N")} == {
        "aircraft": "custom", "base": "heavy", "mass_kg": "2", "wingspan_m": "2",
        "propeller_power_W": "700", "peak_thrust_N": "18"}
    row = rc.run_rows(svc.list_runs(kind="takeoff"))[0]
    assert ("custom aircraft from the heavy preset (mass m = 2 kg, wingspan b = 2 m, "
            "propeller power P_prop = 700 W") in row["params"]


def test_runs_params_text_shortens_long_lists_and_hides_internal_ones():
    axis = [float(v) for v in np.linspace(2.0, 25.0, 2000)]  # as the Design space submits
    assert rc.params_text({"wing_loading": axis}) == "w_l = 2 to 25 kg/m² (2,000 points)"
    # a long list that is no range: its first values, the last and how many
    uneven = [float(v) for v in np.geomspace(1.0, 20.0, 1000)]
    assert rc.params_text({"wingspan": uneven}) == \
        "d = 1, 1.003, 1.00602, …, 20 m (1,000 values)"
    # short lists stay as written, also when they are ranges (the range text is not shorter)
    assert rc.params_text({"wind": [0.0, 2.0, 4.0], "aircraft": ["heavy", "light"]}) == \
        "mean wind = 0, 2, 4 m/s · aircraft = heavy, light"
    assert rc.params_text({"wind": [0.0, 1.0, 5.0, 6.0]}) == "mean wind = 0, 1, 5, 6 m/s"
    assert rc.params_text({"x": [1.0] * 20}) == "x = 1, 1, 1, …, 1 (20 values)"  # no range
    # chunking is internal; a study's round_flights is the user's
    text = rc.params_text({"wind": 0.0, "flights": 10, "chunk_flights": 5, "round_flights": 2})
    assert text == "mean wind = 0 m/s · flights per wind = 10 · flights per wind in a round = 2"
    assert rc.params_text({"flights": 4, "chunk_points": 2}) == "flights = 4"  # no winds
    # a campaign's Dryden intensities: None follows the wind
    assert rc.params_text({"disturbance": "dryden", "turbulence": [None, 7.5]}) == \
        ("turbulence = Dryden (MIL-F-8785C) · Dryden W20 = auto (max(mean wind, 3 m/s)), "
         "7.5 m/s")


def test_runs_list_of_large_sweeps_stays_short(svc):
    """A sweep's params of 2,000-value axes make a row of one line, not thousands of numbers."""
    for n in (1000, 2000):
        svc.store.create_run("sweep", {"wing_loading": list(np.linspace(2, 25, n)),
                                       "wingspan": list(np.linspace(1, 20, n)),
                                       "ground_power_form": "expanded"},
                             seed=None, n_chunks=1, units_total=n * n, unit_name="designs",
                             backend="inline")
    rows = rc.run_rows(svc.list_runs())
    assert rows[0]["params"] == ("w_l = 2 to 25 kg/m² (2,000 points) · "
                                 "d = 1 to 20 m (2,000 points) · "
                                 "Eq. (20.4) form = expanded")
    assert "(1,000 points)" in rows[1]["params"] and len(rows[1]["params"]) < 120


def test_runs_compare_shares_wind_colours_and_shows_b_minus_a(svc, page):
    runs = page("runs")
    a = svc.submit("selftest_campaign", {"wind": [0, 4], "flights": 3, "seed": 1,
                                         "sleep_ms": 0})
    b = svc.submit("selftest_campaign", {"wind": [4, 8], "flights": 5, "seed": 2,
                                         "sleep_ms": 0})
    a_view, a_msg, b_view, b_msg, diff = runs.compare_view(svc, a, b)
    assert a_msg == b_msg == ""
    colours = rc.wind_colours([0, 4], [4, 8])
    for view, winds in ((a_view, (0.0, 4.0)), (b_view, (4.0, 8.0))):
        figure = next(c for c in _walk(view) if getattr(c, "id", "").endswith("-figure")).figure
        assert {float(t.legendgroup[1:]): t.marker.color for t in figure.data} == \
            {w: colours[w] for w in winds}
    assert "runs-diff-table" in str(diff) and "B − A" in str(diff)
    # the difference: B - A where both flew the wind, missing where only one did
    frame = rc.difference_frame(runs.load_campaign(svc, a, "a")[0].summary,
                                runs.load_campaign(svc, b, "b")[0].summary)
    assert list(frame["wind_ms"]) == [0.0, 4.0, 8.0]
    both = frame[frame["wind_ms"] == 4.0].iloc[0]
    assert both["flights_a"] == 3 and both["flights_b"] == 5
    assert both["mean_x_m_diff"] == pytest.approx(both["mean_x_m_b"] - both["mean_x_m_a"])
    assert frame["landed_pct_diff"].isna().tolist() == [True, False, True]
    assert rc.number_text(0.1234, signed=True) == "+0.123" and rc.number_text(np.nan) == "–"
    # one side missing or wrong: no difference, the reason beside the menu
    out = runs.compare_view(svc, a, "zz")
    assert "not a run id" in out[3] and "Choose two campaigns" in str(out[4])


def _walk(component):
    """A Dash component and every component inside it."""
    yield component
    children = getattr(component, "children", None)
    for child in children if isinstance(children, list) else [children]:
        if hasattr(child, "to_plotly_json"):
            yield from _walk(child)
