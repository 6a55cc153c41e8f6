"""The landing envelope in headless Chromium: a small real campaign over two Dryden intensities
on the embedded backend (the light aircraft, one wind, two flights, W20 0 and moderate, the
gain-scheduled controller with go-around), its envelope figure with threshold and edge, the
table beneath, the threshold redrawn without a re-run, and the run reopened by its id with its
turbulence inputs; the Design study page's turbulence inputs."""

from __future__ import annotations

import time

from .conftest import click, screenshot, severe_logs, text_of, visible
from .test_jobs_pages import query, type_into, wait_until

ENVELOPE = ("/campaign?aircraft=light&winds=0&flights=2&controller=scheduled%2Bgo-around"
            "&disturbance=dryden&turbulence=0,moderate")


def test_a_campaign_over_two_intensities_draws_its_envelope(app_duo, job_service):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + ENVELOPE)
    duo.wait_for_text_to_equal("#cmp-availability", "")
    # Dryden's intensities shown, the uniform model's amplitude and period not
    assert visible(duo, "#cmp-turbulence") and not visible(duo, "#cmp-gust_amplitude")
    duo.wait_for_contains_text("#cmp-turbulence-text",
                               "Dryden (MIL-F-8785C) at W20 0.0 m/s, moderate (W20 15.4 m/s)")
    screenshot(duo, "envelope_inputs")
    click(duo, "#cmp-run")
    duo.wait_for_contains_text("#cmp-job-status", "(campaign)", timeout=10)
    duo.wait_for_contains_text("#cmp-job-status", "Finished", timeout=240)
    run_id = query(duo)["run"]
    assert job_service.status(run_id)["params"]["turbulence"][1] > 15.4
    duo.wait_for_contains_text("#cmp-outcome-alert", "of 4 flights landed", timeout=15)
    assert "Turbulence: Dryden (MIL-F-8785C) at W20 0.0 m/s, moderate" in text_of(
        duo, "#cmp-turbulence-stated")
    duo.wait_for_contains_text("#cmp-envelope .gtitle", "Landing envelope", timeout=15)
    figure = duo.find_element("#cmp-envelope").text
    assert "threshold 98 %" in figure and "light aircraft" in figure
    assert "moderate" in figure  # the MIL-F-8785C level marked on the axis
    assert "edge W20 =" in figure or "the edge lies beyond" in figure
    assert "[m/s]" in figure and "share of flights [%]" in figure
    edges = duo.find_element("#cmp-envelope-edges").text
    assert edges.startswith("light: ") and "98 %" in edges
    table = duo.find_element("#cmp-envelope-tbl").text
    assert "95 % interval" in table and "15.4 (moderate)" in table and "tether break" in table
    assert "W20" in duo.find_element("#cmp-table-203").text  # Table 20.3 per intensity
    time.sleep(0.5)
    screenshot(duo, "envelope_finished")
    # another threshold redraws the edge from the stored run, without a new run
    runs_before = job_service.store.count_runs()
    type_into(duo, "#cmp-threshold", "40")
    wait_until(lambda: "threshold 40 %" in text_of(duo, "#cmp-envelope"), 15,
               "the envelope redrawn at 40 %")
    assert "40 %" in duo.find_element("#cmp-envelope-edges").text
    wait_until(lambda: query(duo).get("threshold") == "40", 10, "threshold=40 in the link")
    assert job_service.store.count_runs() == runs_before
    type_into(duo, "#cmp-threshold", "0")
    duo.wait_for_contains_text("#cmp-threshold-feedback", "threshold = 0 % is not allowed")
    # the run reopened by its id: the turbulence inputs come back with it
    duo.wait_for_page(url=duo.server_url + f"/campaign?run={run_id}")
    duo.wait_for_contains_text("#cmp-outcome-alert", "of 4 flights landed", timeout=15)
    wait_until(lambda: duo.find_element("#cmp-turbulence").get_attribute("value")
               == "0,moderate", 10, "the Dryden intensities restored")
    assert "Dryden" in duo.find_element("#cmp-disturbance").text
    duo.wait_for_contains_text("#cmp-envelope .gtitle", "Landing envelope", timeout=15)
    assert severe_logs(duo) == []


def test_the_study_page_states_its_turbulence(app_duo):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/study?disturbance=dryden&turbulence=light,gale")
    duo.wait_for_contains_text("#study-turbulence-feedback", "'gale' is not allowed")
    assert duo.find_element("#study-run").get_attribute("disabled") is not None
    # several intensities: the study's turbulence axis
    type_into(duo, "#study-turbulence", "light,severe")
    duo.wait_for_contains_text("#study-turbulence-text", "light (W20 7.7 m/s), severe")
    assert "at every one" in duo.find_element("#study-intensity-rule").text
    type_into(duo, "#study-turbulence", "moderate")
    duo.wait_for_contains_text("#study-turbulence-text", "moderate (W20 15.4 m/s)")
    assert not visible(duo, "#study-gust_amplitude")
    wait_until(lambda: query(duo).get("turbulence") == "moderate", 10, "the link updated")
    duo.select_dcc_dropdown("#study-disturbance", value="uniform (the chapter's)")
    duo.wait_for_contains_text("#study-turbulence-text", "uniform ±30 %")
    assert visible(duo, "#study-gust_amplitude") and not visible(duo, "#study-turbulence")
    screenshot(duo, "study_turbulence")
    assert severe_logs(duo) == []
