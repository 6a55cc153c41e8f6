"""Landing campaign in headless Chromium at a 1400 px wide window: the Table 20.3 comparison
fits its column (no failures column hidden behind a sideways scroll), before a campaign, after
a real one and with the widest values a campaign prints; the reasons for the differences
stand beneath it with the full note (docs/simulation.md) folded out on a click."""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

from pages._jobs_ui import kind_problem

from .conftest import click, screenshot, severe_logs, text_of
from .test_jobs_pages import finish, query, wait_until

FITS = """
const box = document.getElementById(arguments[0] + '-box');
const table = document.getElementById(arguments[0]);
const column = box.closest('.col-lg-9') || box.parentElement;
const last = table.querySelector('tbody tr td:last-child').getBoundingClientRect();
return {scroll: box.scrollWidth, client: box.clientWidth, window: window.innerWidth,
        last_right: last.right, column_right: column.getBoundingClientRect().right};
"""


def assert_fits(duo, table_id: str) -> dict:
    duo.wait_for_element(f"#{table_id}", timeout=30)
    size = duo.driver.execute_script(FITS, table_id)
    assert size["window"] >= 1380, f"the window is not 1400 px wide: {size}"
    assert size["scroll"] <= size["client"], f"#{table_id} is wider than its column: {size}"
    assert size["last_right"] <= size["column_right"] + 0.5, f"failures column cut: {size}"
    return size


def _widest_campaign(service) -> str:
    """A stored, finished campaign whose Table 20.3 rows print the widest numbers a campaign
    gives (negative means with every decimal, failures of 33.3 %, both aircraft, 4 winds)."""
    params = {"aircraft": ["heavy", "light"], "wind": [0.0, 2.0, 4.0, 6.0], "flights": 3,
              "seed": 1, "controller": "chapter"}
    _kind, normal = service.validate("campaign", params)
    rows = []
    for aircraft in ("heavy", "light"):
        for wind in (0.0, 2.0, 4.0, 6.0):
            for i, outcome in enumerate(("landed", "off_rails", "stall")):
                rows.append({"flight_index": len(rows), "aircraft": aircraft, "wind_ms": wind,
                             "seed": len(rows), "outcome": outcome,
                             "touchdown_x_m": [-1.234, -3.876, np.nan][i],
                             "touchdown_y_m": [-0.1234, -0.0567, np.nan][i],
                             "landing_speed_ms": [17.123, 10.987, np.nan][i]})
    flights = pd.DataFrame(rows)
    run_id = service.store.create_run("campaign", normal, seed=1, n_chunks=1,
                                      units_total=len(rows), unit_name="flights",
                                      backend="inline")
    assert service.store.finish(run_id, "succeeded", {"flights": len(rows),
                                                      "flights_planned": len(rows)},
                                False, f"{len(rows)} / {len(rows)} flights", len(rows),
                                tables={"flights": flights})
    return run_id


def test_table_20_3_fits_a_1400_px_window_with_the_reasons_beneath(app_duo, job_service):
    duo = app_duo
    # before a campaign: the chapter's values alone, and why ours differ
    duo.wait_for_page(url=duo.server_url + "/campaign")
    assert_fits(duo, "cmp-table-chapter")
    duo.wait_for_contains_text("#cmp-differences", "Why ours differs from the chapter's")
    reasons = text_of(duo, "#cmp-differences")
    assert "Landing speed" in reasons and "std X" in reasons
    note = duo.find_element("#cmp-note-text")
    assert not note.is_displayed()  # folded until asked for
    click(duo, "#cmp-note summary")
    wait_until(lambda: duo.find_element("#cmp-note-text").is_displayed(), 5, "the full note")
    assert "2-mm height error" in duo.find_element("#cmp-note-text").text
    time.sleep(0.3)
    screenshot(duo, "campaign_table_chapter_fits")
    # the widest values a campaign prints
    widest = _widest_campaign(job_service)
    duo.wait_for_page(url=duo.server_url + f"/campaign?run={widest}")
    duo.wait_for_contains_text("#cmp-outcome-alert", "of 24 flights landed", timeout=20)
    size = assert_fits(duo, "cmp-table-203")
    table = duo.find_element("#cmp-table-203").text
    assert "-2.55" in table and "-0.090" in table and "33.3" in table  # X, Y means; failures
    time.sleep(0.3)
    screenshot(duo, "campaign_table_widest_fits")
    # a real campaign (the fake one when the simulation's kind is not in this build)
    params = {"aircraft": ["heavy", "light"], "wind": [0.0, 6.0], "flights": 2, "seed": 1,
              "controller": "chapter"}
    real = kind_problem("campaign", params)[0] is None
    link = ("/campaign?winds=0,6&flights=2" if real
            else "/campaign?kind=selftest_campaign&winds=0,6&flights=2&sleep_ms=1")
    duo.wait_for_page(url=duo.server_url + link)
    duo.wait_for_text_to_equal("#cmp-availability", "", timeout=10)
    click(duo, "#cmp-run")
    run_id = wait_until(lambda: query(duo).get("run"), 10, "the run id in the link")
    assert finish(job_service, run_id, timeout=150)["status"] == "succeeded"
    duo.wait_for_contains_text("#cmp-outcome-alert", "of 8 flights landed", timeout=20)
    assert_fits(duo, "cmp-table-203")
    time.sleep(0.5)
    screenshot(duo, "campaign_table_real_fits")
    assert size["client"] > 0 and severe_logs(duo) == []
