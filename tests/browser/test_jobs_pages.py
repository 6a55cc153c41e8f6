"""Simulate, Landing campaign and Runs in headless Chromium, through the embedded job backend.

A take-off of 5 s and fake campaigns (``selftest_campaign``: the job layer's test kind) run
through the real background machinery; a real campaign runs once the ``campaign`` kind can
(issue 4's ``simulation.campaign.flight_row``), and skips with that reason until then, except under
CI=true.
"""

from __future__ import annotations

import csv
import os
import time
from pathlib import Path
from urllib.parse import parse_qs, urlparse

import pytest
from selenium.webdriver.common.keys import Keys

from jobs.store import FINAL_STATES
from pages._jobs_ui import kind_problem

from .conftest import click, screenshot, severe_logs, wait_until

PAGES = [
    ("/simulate", "#sim-job-status", "simulate"),
    ("/campaign", "#cmp-job-status", "campaign"),
    ("/runs", "#runs-list table, #runs-empty", "runs"),
]


def type_into(duo, selector, text):
    elem = duo.find_element(selector)
    elem.send_keys(Keys.CONTROL, "a")
    elem.send_keys(Keys.DELETE)
    elem.send_keys(text, Keys.ENTER)


def query(duo) -> dict[str, str]:
    return {k: v[0] for k, v in parse_qs(urlparse(duo.driver.current_url).query).items()}


def wait_download(duo, name: str, timeout: float = 15) -> list[dict]:
    target = Path(duo.download_path) / name
    wait_until(lambda: target.exists() and target.stat().st_size > 0, timeout,
               f"{name} in {list(Path(duo.download_path).iterdir())}")
    time.sleep(0.2)
    with target.open() as f:
        return list(csv.DictReader(f))


def finish(service, run_id: str, timeout: float = 60) -> dict:
    return wait_until(lambda: (s := service.status(run_id))["status"] in FINAL_STATES and s,
                      timeout, f"job {run_id}")


@pytest.mark.parametrize(("path", "ready", "name"), PAGES, ids=[p[2] for p in PAGES])
def test_job_pages_load_without_console_errors(app_duo, path, ready, name):
    app_duo.wait_for_page(url=app_duo.server_url + path)
    app_duo.wait_for_element(ready, timeout=20)
    time.sleep(0.5)
    screenshot(app_duo, name)
    assert severe_logs(app_duo) == []


def test_simulate_takeoff_runs_in_background_and_downloads(app_duo, job_service):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/simulate?duration=5")
    duo.wait_for_contains_text("#sim-job-status", "No run yet")
    # an input changes what is shown: the link, and a bad value is reported beside it
    type_into(duo, "#sim-wind", "2")
    duo.wait_for_text_to_equal("#sim-link", "/simulate?wind=2&duration=5")
    assert query(duo) == {"wind": "2", "duration": "5"}
    type_into(duo, "#sim-wind", "25")
    duo.wait_for_contains_text("#sim-wind-feedback", "within [0, 20] m/s")
    assert duo.find_element("#sim-run").get_attribute("disabled") is not None
    type_into(duo, "#sim-wind", "2")
    duo.wait_for_text_to_equal("#sim-wind-feedback", "")
    click(duo, "#sim-run")
    duo.wait_for_contains_text("#sim-job-status", "(takeoff)", timeout=10)
    run_id = wait_until(lambda: query(duo).get("run"), 10, "the run id in the link")
    duo.wait_for_contains_text("#sim-job-status", "Finished", timeout=60)
    duo.wait_for_contains_text("#sim-outcome-alert", "Outcome: ok", timeout=20)
    assert "100 %" in duo.find_element("#sim-progress").text
    duo.wait_for_element("#sim-path .gl-container, #sim-path canvas", timeout=20)
    duo.wait_for_contains_text("#sim-takeoff .gtitle", "Take-off", timeout=10)
    duo.wait_for_contains_text("#sim-comparison-table", "Eq. (20.4) expanded")
    assert "tension" in duo.find_element("#sim-tension").text
    assert job_service.status(run_id)["params"]["wind"] == 2.0
    time.sleep(0.5)
    screenshot(duo, "simulate_takeoff_finished")
    # the CSV of the time series
    click(duo, "#sim-download-button")
    rows = wait_download(duo, f"takeoff_heavy_wind2ms_seed1_{run_id[:8]}.csv")
    for column in ("t_s", "pX_m", "pZ_m", "altitude_m", "slide_x_m", "tension_N",
                   "tether_length_m", "torque_M2_Nm", "thrust_N", "power_M2_W", "phase"):
        assert column in rows[0]
    assert len(rows) > 100 and float(rows[-1]["t_s"]) == pytest.approx(5.0, abs=0.05)
    # away and back by the navbar (no run in the link): the tab's job store brings it back
    click(duo, "#nav-sizing")
    duo.wait_for_element("#sz-results-table")
    click(duo, "#nav-simulate")
    duo.wait_for_contains_text("#sim-outcome-alert", "Outcome: ok", timeout=20)
    assert duo.find_element("#sim-wind").get_attribute("value") == "2"
    assert severe_logs(duo) == []


def test_simulate_full_cycle_is_offered_only_when_its_kind_can_run(app_duo):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/simulate?mode=flight")
    field, _ = kind_problem("flight", {"aircraft": "heavy"})
    if field == "kind":
        duo.wait_for_contains_text("#sim-availability", "Not available yet: full cycle")
        assert duo.find_element("#sim-run").get_attribute("disabled") is not None
        screenshot(duo, "simulate_full_cycle_unavailable")
    else:
        duo.wait_for_text_to_equal("#sim-availability", "")
        assert duo.find_element("#sim-run").get_attribute("disabled") is None
    duo.find_element("#sim-mode input[value='takeoff']").click()
    duo.wait_for_text_to_equal("#sim-availability", "")
    assert severe_logs(duo) == []


def test_simulate_full_cycle_runs_when_its_kind_is_available(app_duo, job_service):
    """A full cycle (the ``flight`` kind) with the path, the way points and the outcome; skips
    (fails under CI=true) while the kind cannot run in this build."""
    field, message = kind_problem("flight", {"aircraft": "light", "wind": 2.0, "seed": 3,
                                             "duration": 300.0})
    if field == "kind":
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"CI=true and the flight kind cannot run: {message}")
        pytest.skip(f"the flight kind cannot run in this build: {message}")
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/simulate?mode=flight&aircraft=light&wind=2&seed=3"
                      "&duration=300")
    duo.wait_for_text_to_equal("#sim-availability", "")
    click(duo, "#sim-run")
    run_id = wait_until(lambda: query(duo).get("run"), 10, "the run id in the link")
    assert job_service.status(run_id)["kind"] == "flight"
    status = finish(job_service, run_id, timeout=110)
    assert status["status"] == "succeeded", f"the full cycle {status['status']}: " \
        f"{status['error']}"
    duo.wait_for_contains_text("#sim-outcome-alert", "Outcome:", timeout=20)
    duo.wait_for_contains_text("#sim-takeoff .gtitle", "Take-off", timeout=10)
    time.sleep(0.5)
    screenshot(duo, "simulate_full_cycle_finished")
    assert severe_logs(duo) == []


SELFTEST = "/campaign?kind=selftest_campaign&aircraft=heavy&winds=0,2"


def test_campaign_progress_reload_and_cancel(app_duo, job_service):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + SELFTEST + "&flights=40&sleep_ms=250")
    duo.wait_for_contains_text("#cmp-link-notes", "Test mode")
    click(duo, "#cmp-run")
    duo.wait_for_contains_text("#cmp-job-status", "Running", timeout=15)
    duo.wait_for_contains_text("#cmp-job-status", "/ 80 flights")
    wait_until(lambda: float(duo.find_element("#cmp-progress .progress-bar")
                             .get_attribute("aria-valuenow") or 0) > 0, 15, "progress above 0")
    run_id = query(duo)["run"]
    screenshot(duo, "campaign_running")
    duo.driver.refresh()  # the link holds the run: still running after a reload
    duo.wait_for_contains_text("#cmp-job-status", "Running", timeout=15)
    assert job_service.status(run_id)["status"] == "running"
    assert duo.find_element("#cmp-cancel").get_attribute("disabled") is None
    click(duo, "#cmp-cancel")
    duo.wait_for_contains_text("#cmp-job-status", "Cancelled", timeout=15)
    status = job_service.status(run_id)
    assert status["status"] == "cancelled" and status["partial"]
    duo.wait_for_contains_text("#cmp-outcome-alert", "cancelled", timeout=10)
    duo.wait_for_element("#cmp-table-203")
    assert severe_logs(duo) == []


def test_campaign_finishes_with_table_figure_and_csv(app_duo):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + SELFTEST + "&flights=6&sleep_ms=5")
    click(duo, "#cmp-run")
    duo.wait_for_contains_text("#cmp-job-status", "Finished", timeout=30)
    duo.wait_for_contains_text("#cmp-outcome-alert", "of 12 flights landed", timeout=10)
    table = duo.find_element("#cmp-table-203").text
    assert "selftest" in table and "ours" in table and "ch." in table
    duo.wait_for_contains_text("#cmp-touchdown .gtitle", "Fig. 20.11")
    run_id = query(duo)["run"]
    screenshot(duo, "campaign_finished")
    click(duo, "#cmp-download-button")
    rows = wait_download(duo, f"selftest_campaign_flights_{run_id[:8]}.csv")
    assert list(rows[0]) == ["flight_index", "wind_ms", "seed", "outcome", "touchdown_x_m",
                             "touchdown_y_m"]
    assert len(rows) == 12 and {r["wind_ms"] for r in rows} == {"0.0", "2.0"}
    # the tab's job list holds it (both job pages write that list)
    ids = duo.driver.execute_script("return JSON.parse(sessionStorage.getItem('job-ids'))")
    assert ids[-1] == run_id
    click(duo, "#nav-runs")
    duo.wait_for_element(f"#runs-list tr[id*='{run_id}']", timeout=15)
    click(duo, "#nav-campaign")  # back by the navbar: the campaign comes back
    duo.wait_for_contains_text("#cmp-outcome-alert", "of 12 flights landed", timeout=15)
    assert query(duo)["run"] == run_id
    assert severe_logs(duo) == []


CAMPAIGN_PARAMS = {"aircraft": ["heavy"], "wind": [0.0], "flights": 2, "seed": 1,
                   "controller": "chapter"}


def test_real_campaign_runs_when_its_kind_is_available(app_duo):
    field, message = kind_problem("campaign", CAMPAIGN_PARAMS)
    if field == "kind":
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"CI=true and the campaign kind cannot run: {message}")
        duo = app_duo
        duo.wait_for_page(url=duo.server_url + "/campaign")
        duo.wait_for_contains_text("#cmp-availability", "not available yet")
        assert duo.find_element("#cmp-run").get_attribute("disabled") is not None
        screenshot(duo, "campaign_unavailable")
        pytest.skip(f"the campaign kind cannot run in this build: {message}")
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/campaign?aircraft=heavy&winds=0&flights=2")
    duo.wait_for_text_to_equal("#cmp-availability", "")
    click(duo, "#cmp-run")
    duo.wait_for_contains_text("#cmp-job-status", "(campaign)", timeout=10)
    duo.wait_for_contains_text("#cmp-job-status", "Finished", timeout=110)
    duo.wait_for_contains_text("#cmp-outcome-alert", "of 2 flights landed", timeout=10)
    assert "heavy" in duo.find_element("#cmp-table-203").text
    duo.wait_for_contains_text("#cmp-touchdown .gtitle", "Fig. 20.11")
    screenshot(duo, "campaign_real_finished")
    assert severe_logs(duo) == []


def test_runs_lists_reopens_and_compares(app_duo, job_service):
    duo = app_duo
    ids = [job_service.submit("selftest_campaign", {"wind": [0.0, 4.0], "flights": n,
                                                    "seed": n, "sleep_ms": 1})
           for n in (4, 8)]
    for run_id in ids:
        assert finish(job_service, run_id)["status"] == "succeeded"
    duo.wait_for_page(url=duo.server_url + "/runs")
    duo.wait_for_element(f"#runs-list tr[id*='{ids[1]}']", timeout=15)
    row = duo.find_element(f"#runs-list tr[id*='{ids[1]}']").text
    assert "selftest_campaign" in row and "succeeded" in row and "flights per wind = 8" in row
    # filtering by kind changes the list
    duo.select_dcc_dropdown("#runs-kind", value="takeoff")
    wait_until(lambda: not duo.driver.find_elements("css selector",
                                                   f"#runs-list tr[id*='{ids[1]}']"), 10,
               "the campaign to leave the takeoff list")
    assert query(duo) == {"kind": "takeoff"}
    # compare two campaigns side by side, from a link
    duo.wait_for_page(url=duo.server_url + f"/runs?a={ids[0]}&b={ids[1]}")
    duo.wait_for_element("#runs-a-table", timeout=15)
    duo.wait_for_element("#runs-b-table", timeout=15)
    assert "8 flights" in duo.find_element("#runs-a-view").text
    assert "16 flights" in duo.find_element("#runs-b-view").text
    time.sleep(0.5)
    screenshot(duo, "runs_compare")
    # download one run's flights from the list
    duo.find_element(f"#runs-list tr[id*='{ids[0]}'] button").click()
    rows = wait_download(duo, f"selftest_campaign_flights_{ids[0][:8]}.csv")
    assert len(rows) == 8 and "touchdown_x_m" in rows[0]
    # reopen it in its page
    duo.find_element(f"#runs-list tr[id*='{ids[0]}'] a").click()
    duo.wait_for_contains_text("#cmp-outcome-alert", "of 8 flights landed", timeout=15)
    assert query(duo)["run"] == ids[0]
    assert duo.find_element("#cmp-flights").get_attribute("value") == "4"
    duo.wait_for_page(url=duo.server_url + "/runs?a=nothing&kind=zz")
    duo.wait_for_contains_text("#runs-a-feedback", "is not a run id")
    duo.wait_for_contains_text("#runs-link-notes", "kind='zz'")
    assert severe_logs(duo) == []


def test_bad_link_values_are_reported_beside_their_inputs(app_duo):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/simulate?wind=abc&seed=-1&mode=hover&zoom=2")
    duo.wait_for_contains_text("#sim-wind-feedback", "is not a number: 'abc'")
    duo.wait_for_contains_text("#sim-seed-feedback", "seed = -1 is not allowed")
    duo.wait_for_contains_text("#sim-mode-feedback", "mode='hover' is not allowed")
    assert "zoom" in duo.find_element("#sim-link-notes").text
    assert duo.find_element("#sim-run").get_attribute("disabled") is not None
    screenshot(duo, "simulate_bad_link")
    duo.wait_for_page(url=duo.server_url + "/campaign?winds=0,x&flights=0&run=nope")
    duo.wait_for_contains_text("#cmp-winds-feedback", "is not a number: 'x'")
    duo.wait_for_contains_text("#cmp-flights-feedback", "must be an integer ≥ 1")
    duo.wait_for_contains_text("#cmp-job-status", "No run with id 'nope'")
    assert severe_logs(duo) == []


def test_design_space_large_grid_runs_in_background_with_progress(app_duo, job_service):
    """An 800 x 800 grid (640,000 designs, four chunks) goes to the job backend: progress
    bar, the run id in the link, a reload finds it, and the finished map is drawn from the
    job's stored result (thinned to 400 x 400 for the plot; the CSV link serves it all)."""
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/design-space?nx=800&ny=800")
    duo.wait_for_contains_text("#ds-background-note", "640,000 designs", timeout=20)
    assert "Run in background" in duo.find_element("#ds-map").text
    duo.find_element("#ds-run").click()
    run_id = wait_until(lambda: query(duo).get("run"), 10, "the run id in the link")
    duo.wait_for_contains_text("#ds-job-status", f"Run {run_id} (sweep)", timeout=10)
    seen = wait_until(lambda: duo.find_element("#ds-job-status").text, 10, "a status line")
    if "Running" in seen or "Queued" in seen:
        assert duo.find_element("#ds-cancel").get_attribute("disabled") is None
        screenshot(duo, "design_space_job_running")
    # a reload while the job runs (or after) finds it by the id in the link
    duo.driver.refresh()
    duo.wait_for_contains_text("#ds-job-status", f"Run {run_id} (sweep)", timeout=20)
    assert duo.find_element("#ds-nx").get_attribute("value") == "800"
    duo.wait_for_contains_text("#ds-job-status", "Finished", timeout=120)
    assert "100 %" in duo.find_element("#ds-progress").text
    duo.wait_for_contains_text("#ds-summary", "640,000 designs (800 × 800, sized in the "
                               "background) (shown on 400 × 400", timeout=60)
    duo.wait_for_element("#ds-map .hm, #ds-map .heatmaplayer", timeout=20)
    shape = duo.driver.execute_script(
        "const gd = document.querySelector('#ds-map .js-plotly-plot');"
        "const c = gd.calcdata[0][0]; const d = gd._fullData[0];"
        "return [c.z.length, c.z[0].length, d.x[0], d.x[d.x.length - 1]];")
    assert shape == [400, 400, 2, 25]
    status = job_service.status(run_id)
    assert status["status"] == "succeeded" and status["summary"]["designs"] == 640_000
    click(duo, "#ds-download-button")
    duo.wait_for_element("#ds-job-csv", timeout=10)
    assert duo.find_element("#ds-job-csv").get_attribute("href").endswith(
        f"/api/jobs/{run_id}/result.csv?table=designs")
    time.sleep(0.5)
    screenshot(duo, "design_space_job_finished")
    assert severe_logs(duo) == []


def test_simulate_custom_aircraft_takeoff(app_duo, job_service):
    """A custom aircraft (a variation of the heavy preset) from a link: its fields, a bad
    value reported beside its input, a short take-off with plots and Eq. (20.4) for the same
    aircraft, and a reopened run that puts the custom values back."""
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/simulate?aircraft=custom&mass_kg=2&wingspan_m=2"
                      "&duration=3")
    duo.wait_for_contains_text("#sim-custom-geometry", "wing area S = b²/8.9 = 0.449 m²")
    assert duo.find_element("#sim-custom").is_displayed()
    assert duo.find_element("#sim-mass_kg").get_attribute("value") == "2"
    type_into(duo, "#sim-mass_kg", "9")
    duo.wait_for_contains_text("#sim-mass_kg-feedback", "must be 0.5 to 6 kg")
    assert duo.find_element("#sim-run").get_attribute("disabled") is not None
    type_into(duo, "#sim-mass_kg", "5.5")  # in range, but 12 kg/m2 too much on a 2 m wing?
    duo.wait_for_text_to_equal("#sim-mass_kg-feedback", "")  # 12.3 kg/m2: allowed
    type_into(duo, "#sim-wingspan_m", "1.2")  # 34 kg/m2: the job layer says no, beside m
    duo.wait_for_contains_text("#sim-mass_kg-feedback", "wing loading", timeout=10)
    type_into(duo, "#sim-mass_kg", "2")
    type_into(duo, "#sim-wingspan_m", "2")
    type_into(duo, "#sim-peak_thrust_N", "18")
    duo.wait_for_text_to_equal("#sim-mass_kg-feedback", "")
    wait_until(lambda: query(duo).get("peak_thrust_N") == "18", 10, "the thrust in the link")
    click(duo, "#sim-run")
    run_id = wait_until(lambda: query(duo).get("run"), 10, "the run id in the link")
    duo.wait_for_contains_text("#sim-job-status", "Finished", timeout=60)
    duo.wait_for_contains_text("#sim-outcome-alert", "custom aircraft from the heavy preset "
                               "(m = 2 kg, b = 2 m, P_prop = 600 W, F_T,max = 18 N)", timeout=20)
    duo.wait_for_element("#sim-path .gl-container, #sim-path canvas", timeout=20)
    duo.wait_for_contains_text("#sim-takeoff .gtitle", "Take-off", timeout=10)
    duo.wait_for_contains_text("#sim-comparison", "M = 5 kg")  # 2 kg + slide + drum
    status = job_service.status(run_id)
    assert status["params"]["aircraft_params"]["peak_thrust_N"] == 18.0
    assert status["summary"]["outcome"] == "ok"
    time.sleep(0.5)
    screenshot(duo, "simulate_custom_takeoff")
    # reopened by its id alone: the custom fields come back from the run
    duo.wait_for_page(url=duo.server_url + f"/simulate?run={run_id}")
    duo.wait_for_contains_text("#sim-outcome-alert", "custom aircraft", timeout=20)
    assert duo.find_element("#sim-custom").is_displayed()
    assert duo.find_element("#sim-wingspan_m").get_attribute("value") == "2"
    assert duo.find_element("#sim-peak_thrust_N").get_attribute("value") == "18"
    assert severe_logs(duo) == []


def test_a_sized_design_from_the_sizing_page_flies_on_the_simulate_page(app_duo, job_service):
    """Sizing (Table 20.1's 20 m wing) -> 'Simulate this design' -> a take-off with the sized
    plant and the design's equations beside the simulation."""
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/sizing?preset=table201-3")
    duo.wait_for_element("#sz-results-table")
    button = duo.wait_for_element("#sz-simulate-takeoff")
    wait_until(lambda: "design.wingspan_m=20" in (button.get_attribute("href") or ""), 10,
               "the design in the Simulate link")
    click(duo, "#sz-simulate-takeoff")
    duo.wait_for_element("#sim-design-wingspan_m", timeout=20)
    assert duo.find_element("#sim-design-wingspan_m").get_attribute("value") == "20"
    type_into(duo, "#sim-duration", "5")
    wait_until(lambda: duo.find_element("#sim-run").get_attribute("disabled") is None, 10,
               "Run enabled")
    click(duo, "#sim-run")
    run_id = wait_until(lambda: query(duo).get("run"), 10, "the run id in the link")
    duo.wait_for_contains_text("#sim-outcome-alert", "Outcome: ok", timeout=90)
    duo.wait_for_contains_text("#sim-design-comparison-table", "Take-off speed v*, Eq. (20.3)")
    duo.wait_for_contains_text("#sim-sized-plant-table", "rails length")
    params = job_service.status(run_id)["params"]
    assert params["aircraft"] == "design" and params["design"]["wingspan"] == 20.0
    time.sleep(0.5)
    screenshot(duo, "simulate_sized_design")
    # a design that cannot fly says why beside the input to change, and Run stays disabled
    type_into(duo, "#sim-design-lift_coefficient", "1.58")
    duo.wait_for_contains_text("#sim-design-lift_coefficient-feedback", "cannot be flown",
                               timeout=20)
    assert duo.find_element("#sim-run").get_attribute("disabled") is not None
    assert severe_logs(duo) == []
