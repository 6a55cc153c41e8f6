"""The launch decision's gust limit as a page input (issue 17) in headless Chromium, through the
embedded job backend: on the Simulate page typed, refused when out of range, in the link, sent
with the run (a limit below the record's sigma: the launch refused, said with the sigma and the
limit), restored when the run is reopened, hidden for the chapter's controller; on the Landing
campaign page the same field, its message and its hiding."""

from __future__ import annotations

from .conftest import click, screenshot, severe_logs, text_of, visible
from .test_jobs_pages import finish, query, type_into, wait_until

#: a full cycle of the light aircraft, gain-scheduled, in moderate Dryden turbulence: the
#: ground station's record has a gust sigma near 2.7 m/s
SIMULATE = ("/simulate?mode=flight&aircraft=light&controller=scheduled&disturbance=dryden"
            "&turbulence=moderate")


def test_the_simulate_page_takes_a_launch_gust_limit(app_duo, job_service):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + SIMULATE)
    duo.wait_for_text_to_equal("#sim-availability", "")
    wait_until(lambda: visible(duo, "#sim-launch_gust_limit"), 10, "the launch gust limit")
    field = duo.find_element("#sim-launch_gust_limit")
    assert field.get_attribute("value") == "" and field.get_attribute("placeholder") == \
        "default"
    assert "0: always launch; the flight stays on the rails when the ground station's 300-s " \
        "wind record has a gust sigma above this" in text_of(duo, "#sim-launch-help")
    assert not visible(duo, "#sim-launch-note")
    # out of range: the message beside it, Run disabled
    type_into(duo, "#sim-launch_gust_limit", "12")
    duo.wait_for_contains_text("#sim-launch_gust_limit-feedback",
                               "launch gust limit = 12 m/s is not allowed: must be within "
                               "[0, 10] m/s")
    assert duo.find_element("#sim-run").get_attribute("disabled") is not None
    screenshot(duo, "launch_limit_simulate_bad")
    # below the record's sigma: in the link, and the launch is refused
    type_into(duo, "#sim-launch_gust_limit", "0.5")
    duo.wait_for_text_to_equal("#sim-launch_gust_limit-feedback", "")
    wait_until(lambda: query(duo).get("launch_gust_limit") == "0.5", 10, "the limit in the link")
    wait_until(lambda: duo.find_element("#sim-run").get_attribute("disabled") is None, 10,
               "Run enabled")
    click(duo, "#sim-run")
    run_id = wait_until(lambda: query(duo).get("run"), 10, "the run id in the link")
    status = finish(job_service, run_id, timeout=120)
    assert status["status"] == "succeeded", status.get("error")
    assert status["params"]["launch_gust_limit"] == 0.5
    duo.wait_for_contains_text("#sim-outcome-alert", "Outcome: aborted", timeout=30)
    alert = text_of(duo, "#sim-outcome-alert")
    assert "launch gust limit 0.5 m/s" in alert
    assert "Launch refused: the ground station's 300-s wind record before the take-off had a " \
        "gust sigma of" in alert and "above the launch gust limit of 0.5 m/s" in alert
    assert not visible(duo, "#sim-results-area")  # nothing flew: no figures
    screenshot(duo, "launch_limit_simulate_refused")
    # reopened by its id: the limit comes back with the other inputs
    duo.wait_for_page(url=duo.server_url + f"/simulate?run={run_id}")
    duo.wait_for_contains_text("#sim-outcome-alert", "Launch refused", timeout=30)
    wait_until(lambda: duo.find_element("#sim-launch_gust_limit").get_attribute("value")
               == "0.5", 10, "the launch gust limit restored")
    # the chapter's controller has no launch decision: the field gives way to a note
    duo.select_dcc_dropdown("#sim-controller", value="the chapter's controller")
    wait_until(lambda: not visible(duo, "#sim-launch_gust_limit"), 10, "the field hidden")
    assert visible(duo, "#sim-launch-note")
    assert "no launch decision" in text_of(duo, "#sim-launch-note")
    wait_until(lambda: "launch_gust_limit" not in query(duo), 10, "the limit out of the link")
    screenshot(duo, "launch_limit_simulate_chapter")
    assert severe_logs(duo) == []


def test_the_campaign_page_takes_a_launch_gust_limit(app_duo):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/campaign?controller=scheduled%2Bgo-around")
    duo.wait_for_text_to_equal("#cmp-availability", "")
    wait_until(lambda: visible(duo, "#cmp-launch_gust_limit"), 10, "the launch gust limit")
    assert duo.find_element("#cmp-launch_gust_limit").get_attribute("placeholder") == \
        "default"
    type_into(duo, "#cmp-launch_gust_limit", "fast")
    duo.wait_for_contains_text("#cmp-launch_gust_limit-feedback",
                               "launch gust limit is not a number: 'fast'")
    assert duo.find_element("#cmp-run").get_attribute("disabled") is not None
    type_into(duo, "#cmp-launch_gust_limit", "2.5")
    duo.wait_for_text_to_equal("#cmp-launch_gust_limit-feedback", "")
    wait_until(lambda: query(duo).get("launch_gust_limit") == "2.5", 10, "the limit in the link")
    screenshot(duo, "launch_limit_campaign")
    duo.select_dcc_dropdown("#cmp-controller", value="the chapter's controller")
    wait_until(lambda: not visible(duo, "#cmp-launch_gust_limit"), 10, "the field hidden")
    assert visible(duo, "#cmp-launch-note")
    wait_until(lambda: "launch_gust_limit" not in query(duo), 10, "the limit out of the link")
    assert duo.find_element("#cmp-run").get_attribute("disabled") is None
    assert severe_logs(duo) == []
