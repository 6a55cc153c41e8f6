"""The Simulate page's full cycle in headless Chromium (issue 15), through the embedded job
backend: a full cycle with the default inputs lands and shows its landing, the turbulence
choices, a time-out that says where the flight was, messages in the page's words."""

from __future__ import annotations

import time

from .conftest import click, screenshot, severe_logs, text_of
from .test_jobs_pages import finish, query, type_into, wait_until

LANDING_FIGURES = {"#sim-topview": "Top view", "#sim-sideview": "Side view",
                   "#sim-approach": "Approach and final", "#sim-winch": "Winch",
                   "#sim-catch": "The catch"}


def value_of(duo, selector: str) -> str:
    return duo.find_element(selector).get_attribute("value")


def test_a_full_cycle_with_the_default_inputs_lands_and_shows_its_landing(app_duo, job_service):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/simulate")
    duo.wait_for_contains_text("#sim-job-status", "No run yet")
    assert value_of(duo, "#sim-duration") == "20"
    assert not duo.find_element("#sim-turbulence-card").is_displayed()
    # choosing the full cycle gives it the cycle's own time limit and its turbulence choices
    click(duo, "#sim-mode input[value='flight']")
    wait_until(lambda: value_of(duo, "#sim-duration") == "900", 10, "the cycle's 900 s")
    duo.wait_for_contains_text("#sim-duration-hint", "time limit")
    assert duo.find_element("#sim-turbulence-card").is_displayed()
    assert duo.find_element("#sim-gust_period").is_displayed()
    assert value_of(duo, "#sim-gust_period") == "2"
    assert value_of(duo, "#sim-gust_amplitude") == "30"
    assert not duo.find_element("#sim-turbulence").is_displayed()
    duo.wait_for_contains_text("#sim-turbulence-text", "uniform ±30 %")
    # the Dryden model shows its intensity instead, and says what it is
    duo.select_dcc_dropdown("#sim-disturbance", value="Dryden (MIL-F-8785C)")
    wait_until(lambda: duo.find_element("#sim-turbulence").is_displayed(), 10, "the W20 field")
    assert not duo.find_element("#sim-gust_period").is_displayed()
    duo.wait_for_contains_text("#sim-turbulence-text", "Dryden, W20 = max(wind, 3 m/s)")
    type_into(duo, "#sim-turbulence", "50")
    duo.wait_for_contains_text("#sim-turbulence-feedback",
                               "a W20 from 0 to 40 m/s, or auto")
    assert duo.find_element("#sim-run").get_attribute("disabled") is not None
    screenshot(duo, "simulate_cycle_turbulence_choices")
    duo.select_dcc_dropdown("#sim-disturbance", value="uniform (the chapter's)")
    wait_until(lambda: duo.find_element("#sim-gust_period").is_displayed(), 10, "uniform inputs")
    wait_until(lambda: query(duo) == {"mode": "flight"}, 10, "the link of the defaults")
    wait_until(lambda: duo.find_element("#sim-run").get_attribute("disabled") is None, 10,
               "Run enabled")
    click(duo, "#sim-run")
    run_id = wait_until(lambda: query(duo).get("run"), 10, "the run id in the link")
    status = finish(job_service, run_id, timeout=120)
    assert status["status"] == "succeeded", status.get("error")
    assert status["kind"] == "flight" and status["params"]["duration"] == 900.0
    duo.wait_for_contains_text("#sim-outcome-alert", "Outcome: landed", timeout=30)
    alert = duo.find_element("#sim-outcome-alert").text
    assert "turbulence: uniform ±30 %" in alert and "(limit 900 s)" in alert
    metrics = duo.find_element("#sim-metrics").text
    for label in ("sink rate at touch-down", "go-arounds", "take-off retries", "flight time",
                  "peak tether tension", "slide travel while braking", "touch-down X",
                  "touch-down Y", "horizontal landing speed",
                  "speed relative to the slide at engagement"):
        assert label in metrics, label
    for selector, title in LANDING_FIGURES.items():
        duo.wait_for_contains_text(f"{selector} .gtitle", title, timeout=20)
    assert duo.find_element("#sim-landing").is_displayed()
    assert not duo.find_element("#sim-tension-col").is_displayed()  # the winch panel has it
    duo.wait_for_element("#sim-path .gl-container, #sim-path canvas", timeout=20)
    # every landing panel's axes are titled with their units
    titles = duo.driver.execute_script(
        "return Array.from(document.querySelectorAll('#sim-landing text[class$=\"title\"]'))"
        ".filter(e => /^[xy]\\d*title$/.test(e.getAttribute('class')))"
        ".map(e => e.textContent);")
    assert len(titles) >= 16 and all("(" in t and ")" in t for t in titles), titles
    # the 3-D path is as wide as the results and its axis titles lie inside the graph
    inside = duo.driver.execute_script("""
        const gd = document.querySelector('#sim-path .js-plotly-plot');
        return [gd.getBoundingClientRect().width, gd._fullLayout.height,
                gd._fullLayout.scene.xaxis.title.text, gd._fullLayout.scene.zaxis.title.text];""")
    assert inside[0] > 900 and inside[1] == 640 and "(m)" in inside[2] and "(m)" in inside[3]
    time.sleep(1.0)
    screenshot(duo, "simulate_full_cycle_landed")
    # reopened by its id alone: the mode, the duration and the turbulence come back and stay
    duo.wait_for_page(url=duo.server_url + f"/simulate?run={run_id}")
    duo.wait_for_contains_text("#sim-outcome-alert", "Outcome: landed", timeout=30)
    time.sleep(1.0)  # the mode's callback has run after the restored inputs
    assert duo.find_element("#sim-mode input[value='flight']").is_selected()
    assert value_of(duo, "#sim-duration") == "900"
    assert value_of(duo, "#sim-gust_amplitude") == "30"
    # a typed duration is kept, until the mode changes
    type_into(duo, "#sim-duration", "300")
    wait_until(lambda: query(duo).get("duration") == "300", 10, "the typed duration")
    click(duo, "#sim-mode input[value='takeoff']")
    wait_until(lambda: value_of(duo, "#sim-duration") == "20", 10, "the take-off's 20 s")
    assert not duo.find_element("#sim-turbulence-card").is_displayed()
    assert severe_logs(duo) == []


def test_a_full_cycle_that_times_out_says_where_it_was(app_duo, job_service):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/simulate?mode=flight&duration=20&seed=2")
    assert value_of(duo, "#sim-duration") == "20"
    wait_until(lambda: duo.find_element("#sim-run").get_attribute("disabled") is None, 10,
               "Run enabled")
    click(duo, "#sim-run")
    run_id = wait_until(lambda: query(duo).get("run"), 10, "the run id in the link")
    assert finish(job_service, run_id, timeout=90)["status"] == "succeeded"
    duo.wait_for_contains_text("#sim-outcome-alert", "Outcome: timeout", timeout=30)
    where = duo.find_element("#sim-where").text
    assert "phase after 20.0 s simulated" in where and "m from the rails" in where
    assert "raise the simulated time (the cycle's own limit is 900 s)" in where
    duo.wait_for_contains_text("#sim-approach", "did not reach the approach", timeout=20)
    time.sleep(0.5)
    screenshot(duo, "simulate_full_cycle_timeout")
    assert severe_logs(duo) == []


def test_messages_are_in_the_pages_words_and_beside_the_field_to_fix(app_duo):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/simulate?wind=25")
    duo.wait_for_text_to_equal("#sim-wind-feedback", "mean wind at the simulated site = 25 is "
                               "not allowed: must be within [0, 20] m/s (along the rails, "
                               "against the take-off)")
    # a wing loading the wingspan makes too high: said beside both fields, with what would do
    duo.wait_for_page(url=duo.server_url + "/simulate?aircraft=custom&mass_kg=5.5&wingspan_m=2")
    duo.wait_for_element("#sim-wingspan_m")
    type_into(duo, "#sim-wingspan_m", "1.2")
    duo.wait_for_contains_text("#sim-wingspan_m-feedback", "wingspan b from 1.81 to 3 m would do")
    duo.wait_for_contains_text("#sim-mass_kg-feedback", "mass m from 0.5 to 2.43 kg would do")
    assert "34 kg/m²" in text_of(duo, "#sim-wingspan_m-feedback")
    assert duo.find_element("#sim-run").get_attribute("disabled") is not None
    screenshot(duo, "simulate_wing_loading_message")
    type_into(duo, "#sim-wingspan_m", "2")
    duo.wait_for_text_to_equal("#sim-mass_kg-feedback", "")
    assert text_of(duo, "#sim-wingspan_m-feedback") == ""
    assert severe_logs(duo) == []
