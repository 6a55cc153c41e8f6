"""The Runs page of issue 15 in headless Chromium: short with large sweeps stored, and a
comparison of two campaigns that fits a 1400 px window, one colour per wind, with B - A.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from jobs import kinds

from .conftest import screenshot, severe_logs, text_of
from .test_jobs_pages import finish, wait_until


def store_finished_sweep(service, n: int) -> str:
    """A sweep of two ``n``-value axes as the Design space submits them (every grid value
    written out), stored as finished without computing its n x n designs: the list reads only
    the run's row, so the row is what matters here."""
    params = kinds.get("sweep").validate({
        "wing_loading": [float(v) for v in np.linspace(2.0, 25.0, n)],
        "wingspan": [float(v) for v in np.geomspace(1.0, 20.0, n)]})
    run_id = service.store.create_run("sweep", params, seed=None, n_chunks=1,
                                      units_total=n * n, unit_name="designs", backend="inline")
    service.store.finish(run_id, "succeeded", {"designs": n * n}, partial=False,
                         message=f"{n * n:,} designs")
    return run_id


@pytest.fixture(scope="module")
def stored(job_service):
    """Four large sweeps (one really run: a 2,000-value axis by two values) and two small
    campaigns that share one wind (4 m/s)."""
    real = job_service.submit("sweep", {
        "wing_loading": [float(v) for v in np.linspace(2.0, 25.0, 2000)],
        "wingspan": [5.0, 10.0]})
    fake = [store_finished_sweep(job_service, n) for n in (1000, 1500, 2000)]
    campaigns = [job_service.submit("selftest_campaign", {
        "wind": winds, "flights": 6, "seed": seed, "sleep_ms": 1})
        for winds, seed in (([0.0, 4.0], 1), ([4.0, 8.0], 2))]
    for run_id in (real, *campaigns):
        assert finish(job_service, run_id)["status"] == "succeeded"
    return {"real": real, "fake": fake, "a": campaigns[0], "b": campaigns[1]}


def test_runs_page_stays_short_with_large_sweeps(app_duo, stored):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/runs")
    row = f"#runs-list tr[id*='{stored['real']}']"
    duo.wait_for_element(row, timeout=20)
    assert "w_l = 2 to 25 kg/m² (2,000 points)" in duo.find_element(row).text
    for run_id in stored["fake"]:
        text = duo.find_element(f"#runs-list tr[id*='{run_id}']").text
        assert "points)" in text and "values)" in text  # the range, and the uneven axis
    time.sleep(0.5)
    height = duo.driver.execute_script("return document.body.scrollHeight")
    screenshot(duo, "runs_large_sweeps")
    assert height < 3000, f"the Runs page is {height} px tall"
    assert severe_logs(duo) == []


OVERFLOW = """return ['#runs-diff', '#runs-a-view', '#runs-b-view', 'html'].map(s => {
    const e = document.querySelector(s);
    return [s, e.scrollWidth, e.clientWidth];
});"""

COLOURS = """return ['a', 'b'].map(side =>
    Object.fromEntries(document.querySelector('#runs-' + side + '-figure .js-plotly-plot').data
        .map(t => [t.legendgroup, t.marker.color])));"""


def test_compare_fits_the_window_with_shared_colours_and_a_difference(app_duo, stored):
    duo = app_duo
    assert duo.driver.get_window_size()["width"] == 1400
    duo.wait_for_page(url=duo.server_url + f"/runs?a={stored['a']}&b={stored['b']}")
    duo.wait_for_element("#runs-diff-table", timeout=20)
    for side in ("a", "b"):
        duo.wait_for_element(f"#runs-{side}-figure .js-plotly-plot", timeout=20)
    header = duo.find_element("#runs-diff-table thead").text
    for label in ("B − A", "landed [% points]", "X mean [m]", "Y std [m]", "V mean [m/s]"):
        assert label in header
    # a row per wind flown by either; B - A only where both flew it (4 m/s)
    rows = [r.text for r in duo.find_elements("#runs-diff-table tbody tr")]
    assert len(rows) == 3 and rows[1].split()[:5] == ["selftest", "●", "4", "6", "6"]
    assert rows[0].count("–") >= 7 and "–" not in rows[1].split()[5]
    time.sleep(0.5)
    widths = duo.driver.execute_script(OVERFLOW)
    assert all(scroll <= client for _, scroll, client in widths), widths
    colours = wait_until(lambda: duo.driver.execute_script(COLOURS), 10, "the figures' data")
    assert colours[0]["w4.0"] == colours[1]["w4.0"]  # one wind, one colour on both sides
    assert len({*colours[0].values(), *colours[1].values()}) == 3
    screenshot(duo, "runs_compare_difference")
    assert severe_logs(duo) == []


def test_rows_say_how_long_and_what_came_of_it_and_compare_refuses_one_run_twice(app_duo,
                                                                                stored):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + f"/runs?a={stored['a']}&b={stored['a']}")
    row = f"#runs-list tr[id*='{stored['a']}']"
    duo.wait_for_element(row, timeout=20)
    head = duo.find_element("#runs-table thead").text
    assert "took" in head and "outcome" in head
    cells = [c.text for c in duo.find_elements(f"{row} td")]
    assert any(c.endswith("of 12 flights landed") for c in cells), cells  # 6 flights x 2 winds
    assert any(c.endswith(" s") and c[0].isdigit() for c in cells), cells
    # one campaign as both A and B: refused beside B, no B - A table
    wait_until(lambda: "same run as A" in text_of(duo, "#runs-b-feedback"), 20,
               "the same-run message beside B")
    assert duo.find_elements("#runs-diff-table") == []
    assert "two different campaigns" in text_of(duo, "#runs-diff")
    screenshot(duo, "runs_same_run_refused")
    assert severe_logs(duo) == []
