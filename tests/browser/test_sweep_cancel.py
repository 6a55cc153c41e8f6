"""Design space in headless Chromium: a background sweep cancelled mid-way draws the designs it
finished, right after the cancel and when reopened by its link; the job panel's notes and
label stay honest (the 'already under way' note goes, the label is not clipped, no "100 %"
while designs are missing)."""

from __future__ import annotations

import re
import time

from .conftest import click, screenshot, severe_logs, text_of
from .test_jobs_pages import query, wait_until

#: the largest grid (4,000,000 designs, 20 chunks of jobs.kinds.SWEEP_CHUNK_DESIGNS): long
#: enough on two workers to be cancelled part-way
GRID = "/design-space?nx=2000&ny=2000"

MAP_DATA = """
const gd = document.querySelector('#ds-map .js-plotly-plot');
if (!gd || !gd._fullData || !gd._fullData.length || !gd.calcdata) { return null; }
const z = gd._fullData[0].z;
if (!z || !z.length) { return null; }
let finite = 0, cells = 0;
for (const row of z) { for (const v of row) { cells += 1;
    if (v !== null && Number.isFinite(v)) { finite += 1; } } }
return {type: gd._fullData[0].type, finite: finite, cells: cells,
        title: gd.layout.title.text || ''};
"""

LABEL_FITS = """
const bar = document.querySelector('#ds-progress .progress-bar');
const track = document.querySelector('#ds-progress');
const range = document.createRange(); range.selectNodeContents(bar);
const text = range.getBoundingClientRect(), box = track.getBoundingClientRect();
return {label: bar.textContent, left: text.left, right: text.right,
        box_left: box.left, box_right: box.right};
"""


def _count_and_percent(text: str) -> tuple[int, int, int] | None:
    """``(done, total, percent)`` of a status line 'Running: N / M designs. P % done.'."""
    m = re.search(r"([\d,]+) / ([\d,]+) designs\. (\d+) % done", text)
    return None if m is None else (int(m[1].replace(",", "")), int(m[2].replace(",", "")),
                                   int(m[3]))


def _map_drawn(duo) -> dict | None:
    data = duo.driver.execute_script(MAP_DATA)
    return data if data and data["finite"] > 0 else None


def test_a_cancelled_sweep_draws_the_designs_it_finished(app_duo, job_service):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + GRID)
    duo.wait_for_contains_text("#ds-background-note", "4,000,000 designs", timeout=20)
    click(duo, "#ds-run")
    run_id = wait_until(lambda: query(duo).get("run"), 10, "the run id in the link")
    # Run pressed again for the same grid: the red note, no second job
    click(duo, "#ds-run")
    duo.wait_for_contains_text("#ds-run-feedback", "already under way", timeout=10)
    # the status line while it runs: its percent is its own counts', never 100 % before all
    seen = []

    def some_designs_done():
        text = text_of(duo, "#ds-job-status")
        if (parsed := _count_and_percent(text)) is not None:
            seen.append(parsed)
        return job_service.status(run_id)["units_done"] >= 400_000 and parsed

    wait_until(some_designs_done, 90, "two chunks of the sweep")
    for done, total, pct in seen:
        assert pct == 100 * done // total and pct < 100, (done, total, pct)
    label = duo.driver.execute_script(LABEL_FITS)
    assert "/ 4,000,000 designs" in label["label"]
    assert label["left"] >= label["box_left"] - 1 and label["right"] <= label["box_right"] + 1, \
        f"the progress label is clipped: {label}"
    screenshot(duo, "design_space_sweep_before_cancel")
    click(duo, "#ds-cancel")
    duo.wait_for_contains_text("#ds-job-status", "Cancelled after", timeout=30)
    status = job_service.status(run_id)
    assert status["status"] == "cancelled" and status["partial"], status["status"]
    sized, total = int(status["summary"]["designs"]), 4_000_000
    assert 0 < sized < total
    assert f"Cancelled after {sized:,} / {total:,} designs" in text_of(duo, "#ds-job-status")
    duo.wait_for_text_to_equal("#ds-run-feedback", "", timeout=10)  # the red note is gone
    # the partial map: a heatmap with data, saying how many of how many
    drawn = wait_until(lambda: _map_drawn(duo), 60, "the partial map")
    assert drawn["type"] == "heatmap" and drawn["finite"] < drawn["cells"] == 400 * 400
    assert f"{sized:,} of {total:,} designs sized" in drawn["title"]
    duo.wait_for_contains_text("#ds-background-note", f"cancelled after {sized:,} / "
                               f"{total:,} designs", timeout=10)
    assert f"{sized:,} of {total:,} designs" in text_of(duo, "#ds-summary")
    time.sleep(0.5)
    screenshot(duo, "design_space_sweep_cancelled")
    # reopened by its link alone: the grid comes back from the run, and its partial map
    duo.wait_for_page(url=duo.server_url + f"/design-space?run={run_id}")
    duo.wait_for_contains_text("#ds-job-status", "Cancelled after", timeout=20)
    again = wait_until(lambda: _map_drawn(duo), 60, "the partial map of the reopened run")
    assert again["finite"] == drawn["finite"] and f"{sized:,} of {total:,}" in again["title"]
    assert duo.find_element("#ds-nx").get_attribute("value") == "2000"
    assert text_of(duo, "#ds-run-feedback") == ""
    time.sleep(0.5)
    screenshot(duo, "design_space_sweep_reopened")
    assert severe_logs(duo) == []
