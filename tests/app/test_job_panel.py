"""The job panel's words and the Landing campaign's Table 20.3 comparison, without a browser."""

from __future__ import annotations

import pandas as pd
from dash import no_update
from hypothesis import given
from hypothesis import strategies as st

from pages import _campaign_core as cc
from pages import _jobs_ui as jui

SWEEP = {"id": "a" * 32, "kind": "sweep", "unit": "designs", "units_total": 1_000_000,
         "partial": False, "message": ""}


def test_status_words_and_bar_use_the_same_counts():
    # the worker's message lags a chunk behind the stored units: the page follows the units
    running = jui.job_view({**SWEEP, "status": "running", "units_done": 800_000.0,
                            "progress": 0.8, "message": "600,000 / 1,000,000 designs"})
    assert running.message == ("Run " + "a" * 32 + " (sweep): Running: 800,000 / 1,000,000 "
                               "designs. 80 % done.")
    assert running.label == "80 % (800,000 / 1,000,000 designs)" and running.progress_pct == 80
    # rounded down: not "100 %" while a design is missing (the progress field said 1.0)
    almost = jui.job_view({**SWEEP, "status": "running", "units_done": 999_999.0,
                           "progress": 1.0})
    assert almost.progress_pct == 99 and "99 % done" in almost.message
    assert almost.label.startswith("99 % (999,999 / 1,000,000")
    finished = jui.job_view({**SWEEP, "status": "succeeded", "units_done": 1_000_000.0,
                             "progress": 1.0})
    assert finished.label == "100 % (1,000,000 / 1,000,000 designs)"


def test_a_cancelled_run_says_after_how_many_units():
    cancelled = jui.job_view({**SWEEP, "status": "cancelled", "units_done": 400_000.0,
                              "progress": 0.4, "partial": True})
    assert "Cancelled after 400,000 / 1,000,000 designs: the results shown are the part " \
        "finished before the cancel." in cancelled.message
    assert "% done" not in cancelled.message and cancelled.has_result
    nothing = jui.job_view({**SWEEP, "status": "cancelled", "units_done": 0.0, "progress": 0.0})
    assert "Cancelled after 0 / 1,000,000 designs, before any result was finished." in \
        nothing.message and not nothing.has_result
    # a kind without unit counts keeps its own message
    takeoff = jui.job_view({"id": "b" * 32, "kind": "takeoff", "status": "running",
                            "progress": 0.0, "message": "flying", "units_total": None})
    assert "Running: flying." in takeoff.message


@given(done=st.integers(0, 4_000_000), total=st.integers(1, 4_000_000))
def test_percent_is_whole_and_100_only_when_all_is_done(done, total):
    done = min(done, total)
    pct = jui.percent_done(done / total)
    assert pct == int(pct) and 0 <= pct <= 100
    assert (pct == 100) == (done == total)
    assert pct <= 100 * done / total


def test_the_already_under_way_note_clears_when_the_job_ends_or_is_cancelled(page):
    note = f"This design-space sweep {jui.UNDER_WAY} (run {'c' * 32}): its progress is below."
    assert jui.stale_feedback(note, idle=True) == ""
    assert jui.stale_feedback(note, idle=False) is no_update  # still running: it still holds
    assert jui.stale_feedback("Fix the marked inputs first.", idle=True) is no_update
    ds = page("design_space")
    assert ds.cancel(1, None) == ("Cancel", "")  # Cancel clears it at once


def test_table_20_3_columns_are_fixed_decimals():
    # 3 significant digits would print -0.00482 and 0.345: the columns' places keep it narrow
    flights = pd.DataFrame({"aircraft": ["light"] * 3, "wind_ms": [0.0] * 3,
                            "outcome": ["landed", "landed", "stall"],
                            "touchdown_x_m": [0.3456, 0.3456, float("nan")],
                            "touchdown_y_m": [-0.00482, -0.00482, float("nan")],
                            "landing_speed_ms": [10.71, 10.71, float("nan")]})
    text = str(cc.table_203(cc.summary_frame(flights), "t"))
    assert "-0.00482" not in text and "-0.005" in text and "0.346" not in text
    assert "0.35" in text and "10.7" in text
    assert cc._fixed(-0.0004, "mean_x_m") == "0.00" and cc._fixed(-0.0123, "mean_y_m") == \
        "-0.012"
    assert cc._fixed(float("nan"), "std_x_m") == "–" and cc._fixed(25.0, "failure_pct") == "25"


def test_the_campaign_page_says_why_ours_differs_and_holds_the_full_note(page):
    note = cc.full_note()
    # the passages of docs/simulation.md: a missing one would fold away an empty note
    assert "2-mm height error" in note and "16.2 and 17.1 m/s" in note
    assert "aims at a point" in note
    block = str(cc.differences_note("cmp"))
    assert "Why ours differs from the chapter's" in block and "docs/simulation.md" in block
    assert 3 <= len(cc.DIFFERENCES) <= 5
    layout = str(page("campaign").layout())
    assert "cmp-differences" in layout and "cmp-note-text" in layout
