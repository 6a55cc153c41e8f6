"""The Landing campaign's headline in headless Chromium: landed of flown with the Wilson
interval first, the launch decision said once, and beneath 'why ours differs' the run's own
figures beside the reference campaigns' (issue 29)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from .conftest import screenshot, severe_logs, text_of
from .test_jobs_pages import wait_until


def _stored_campaign(service) -> tuple[str, pd.DataFrame]:
    """A finished campaign of the chapter's controller, 40 flights: 38 landed, 1 off the
    rails, 1 stall."""
    params = {"aircraft": ["heavy", "light"], "wind": [0.0, 2.0, 4.0, 6.0], "flights": 5,
              "seed": 1, "controller": "chapter"}
    _kind, normal = service.validate("campaign", params)
    rng = np.random.default_rng(7)
    rows = []
    for aircraft in ("heavy", "light"):
        for wind in (0.0, 2.0, 4.0, 6.0):
            for _ in range(5):
                i = len(rows)
                outcome = {38: "off_rails", 39: "stall"}.get(i, "landed")
                rows.append({"flight_index": i, "aircraft": aircraft, "wind_ms": wind,
                             "seed": i, "outcome": outcome, "flight_time_s": 200.0,
                             "touchdown_x_m": np.nan if outcome == "stall"
                             else rng.normal(0.0, 0.4),
                             "touchdown_y_m": np.nan if outcome == "stall"
                             else rng.normal(0.0, 0.01 + 0.005 * wind),
                             "landing_speed_ms": np.nan if outcome == "stall"
                             else rng.normal(12.0, 0.2)})
    flights = pd.DataFrame(rows)
    run_id = service.store.create_run("campaign", normal, seed=1, n_chunks=1, units_total=40,
                                      unit_name="flights", backend="inline")
    service.store.finish(run_id, "succeeded", {"flights": 40, "flights_planned": 40}, False,
                         "40 / 40 flights", 40, tables={"flights": flights})
    return run_id, flights


def test_the_campaign_headline_leads_with_landed_of_flown(app_duo, job_service):
    duo = app_duo
    run_id, flights = _stored_campaign(job_service)
    duo.wait_for_page(url=duo.server_url + f"/campaign?run={run_id}")
    duo.wait_for_contains_text("#cmp-outcome-alert", "flights landed", timeout=20)
    alert = text_of(duo, "#cmp-outcome-alert")
    assert alert.startswith("38 of 40 flights landed on the rails: 95 % (95 % interval "), alert
    assert "The other 2: 1 off rails, 1 stall." in alert
    assert alert.lower().count("no launch decision") == 1, alert
    # the run's own figures, and which runs the reasons' fixed figures are about
    down = flights[flights["outcome"] != "stall"]
    std_y = down.groupby(["aircraft", "wind_ms"])["touchdown_y_m"].std()
    wait_until(lambda: "This run's own figures" in text_of(duo, "#cmp-differences-run"), 20,
               "the run's own figures")
    assert f"std Y {std_y.min():.3f}-{std_y.max():.3f} m" in text_of(duo, "#cmp-differences-run")
    assert "reference campaigns" in text_of(duo, "#cmp-reference-runs")
    screenshot(duo, "campaign-headline")
    assert severe_logs(duo) == []
