"""The Runs page's words for a run: its parameters as the forms gave them (with units), how
long it took, what it came to; two campaigns compared must be two runs."""

from __future__ import annotations

import sys

import pytest

from jobs import kinds
from pages import _runs_core as rc

kinds.register_selftest_kinds()


@pytest.fixture(scope="module")
def runs_page():
    from web.app import create_app

    create_app()
    return sys.modules["pages.runs"]


def test_parameters_read_as_the_form_gave_them_with_units():
    campaign = rc.params_text(kinds.get("campaign").validate({"wind": [0, 4]}))
    # the form's 30 % (stored as the fraction 0.3), the unit of every number
    assert "gust amplitude = 30 % of the mean wind" in campaign
    assert "mean wind = 0, 4 m/s" in campaign and "gust period = 2 s" in campaign
    assert "gust_amplitude" not in campaign and "0.3" not in campaign
    assert "chunk_flights" not in campaign
    takeoff = rc.params_text(kinds.get("takeoff").validate({"aircraft": "heavy",
                                                            "duration": 20}))
    assert "simulated time = 20 s" in takeoff and "aircraft = heavy" in takeoff
    # only the chosen turbulence model's inputs
    dryden = rc.params_text(kinds.get("flight").validate({
        "aircraft": "heavy", "disturbance": "dryden", "turbulence": "light"}))
    assert "Dryden W20 = 7.72 m/s" in dryden and "gust" not in dryden


def test_a_study_shows_no_empty_design_and_its_fractions_in_percent():
    study = rc.params_text(kinds.get("design_study").validate({}))
    assert "design=()" not in study and "()" not in study
    assert "w_l = 15 kg/m²" in study and "d = 10 m" in study and "L = 12 m" in study
    assert "landing threshold = 98 %" in study and "confidence = 95 %" in study
    changed = rc.params_text(kinds.get("design_study").validate(
        {"design": {"viscous_friction": 1.0}}))
    assert "other sizing inputs: c_v = 1 kg/s" in changed


def test_a_sweep_reads_as_its_ranges_and_grid_points():
    import numpy as np

    text = rc.params_text(kinds.get("sweep").validate({
        "wing_loading": [float(v) for v in np.linspace(2.0, 25.0, 200)],
        "wingspan": [float(v) for v in np.linspace(1.0, 20.0, 50)]}))
    assert "w_l = 2 to 25 kg/m² (200 points)" in text and "d = 1 to 20 m (50 points)" in text


@pytest.mark.parametrize(("started", "finished", "text"), [
    ("2026-12-12T17:05:03.000Z", "2026-12-12T17:05:03.400Z", "0.4 s"),
    ("2026-12-12T17:05:03.000Z", "2026-12-12T17:05:15.000Z", "12 s"),
    ("2026-12-12T17:05:03.000Z", "2026-12-12T17:08:08.000Z", "3 min 05 s"),
    ("2026-12-12T17:05:03.000Z", "2026-12-12T18:07:04.000Z", "1 h 02 min"),
    (None, None, "–"),
])
def test_the_duration_is_from_start_to_end(started, finished, text):
    assert rc.duration_text({"started_at": started, "finished_at": finished}) == text


def test_the_outcome_says_what_a_run_came_to():
    done = {"status": "succeeded"}
    assert rc.outcome_text({**done, "kind": "takeoff", "summary": {
        "outcome": "ok", "liftoff_distance_m": 2.913}}) == "ok: lift-off after 2.91 m"
    assert rc.outcome_text({**done, "kind": "flight", "summary": {
        "outcome": "landed", "touchdown_x_m": -0.4}}) == "landed: touch-down at X = -0.40 m"
    assert rc.outcome_text({**done, "kind": "campaign", "summary": {
        "flights": 80, "outcomes": {"landed": 78, "off_rails": 2}}}) == "78 of 80 flights landed"
    assert rc.outcome_text({**done, "kind": "sweep", "summary": {
        "designs": 1000, "infeasible_designs": 12}}) == "1,000 designs, 12 infeasible"
    assert rc.outcome_text({"status": "running", "kind": "sweep", "summary": None}) == "–"


def test_the_list_has_duration_and_outcome_columns(svc, runs_page):
    run_id = svc.submit("selftest_campaign", {"wind": [0], "flights": 2, "seed": 1,
                                              "sleep_ms": 0})
    table = runs_page.runs_table(rc.run_rows(svc.list_runs()))
    text = str(table)
    assert "took" in text and "outcome" in text
    row = next(r for r in rc.run_rows(svc.list_runs()) if r["id"] == run_id)
    assert row["outcome"].endswith("of 2 flights landed") and row["duration"].endswith(" s")


def test_compare_refuses_one_run_as_both_a_and_b(svc, runs_page):
    run_id = svc.submit("selftest_campaign", {"wind": [0], "flights": 2, "seed": 2,
                                              "sleep_ms": 0})
    a_view, a_message, b_view, b_message, diff = runs_page.compare_view(svc, run_id, run_id)
    assert "same run as A" in b_message and a_message == ""
    assert "runs-a-table" in str(a_view) and b_view == ""
    assert "runs-diff-table" not in str(diff) and "two different campaigns" in str(diff)
    assert rc.same_run_message(run_id, None) == ""


def test_a_screening_run_reads_in_words_and_reopens_on_the_sensitivity_page():
    from pages import _runs_core as rc

    params = {"aircraft": "heavy", "controller": "scheduled+go-around",
              "factors": ["mass", "wind"], "ranges": {"mass": [0.9, 1.1], "wind": [0.0, 6.0]},
              "trajectories": 4, "levels": 4, "flights": 3, "seed": 1, "chunk_points": 2,
              "flights_total": 36}
    text = rc.params_text(params)
    assert "ranges: mass 0.9 to 1.1, wind 0 to 6" in text and "flights per point = 3" in text
    assert "Morris trajectories = 4" in text and "chunk_points" not in text
    assert rc.reopen_href("sensitivity", "abc123") == "/sensitivity?run=abc123"
    run = {"kind": "sensitivity", "status": "succeeded", "summary": {
        "flights": 36, "outcomes": {"landed": 30, "crash": 6},
        "morris": [{"output": "landed_share", "factor": "mass", "label": "aircraft mass",
                    "mu_star": 0.1}, {"output": "landed_share", "factor": "wind",
                                      "label": "mean wind", "mu_star": 0.3}]}}
    assert rc.outcome_text(run) == "30 of 36 flights landed; landings moved most by mean wind"
