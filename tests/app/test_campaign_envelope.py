"""The Landing campaign page's turbulence inputs and landing envelope without a browser: the
inputs parsed (good ones to job params, bad ones to a message beside the field), in the link and
restored from a stored run; the envelope figure's axes, levels, threshold and edge; the envelope
of a stored campaign over several intensities redrawn at another threshold; the launch gust
limit (to the job, its messages, shown for the gain-scheduled controllers, restored, stated in
the report)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from figures import envelope as envelope_figures
from jobs import kinds
from pages import _campaign_core as cc
from simulation.envelope import envelope_edges, envelope_table
from simulation.turbulence import LEVELS_W20_MS

BASE = {"aircraft": ["light"], "winds": "0", "flights": "2", "seed": "1",
        "controller": "scheduled+go-around", "kind": "campaign"}


def feedback_of(cmp, out) -> dict[str, str]:
    """The messages beside each input in the validation callback's outputs."""
    start = len(cmp.FLAGGED)
    return dict(zip(cmp.FEEDBACK, out[start:start + len(cmp.FEEDBACK)], strict=True))


def styles_of(cmp, out) -> tuple[dict, dict, str]:
    """The uniform and Dryden inputs' styles and the turbulence in words."""
    start = len(cmp.FLAGGED) + len(cmp.FEEDBACK)
    return out[start], out[start + 1], out[start + 2]


# ----------------------------------------------------------------------------- the inputs


def test_dryden_intensities_are_a_list_of_levels_or_w20_values():
    out = cc.parse_inputs({**BASE, "disturbance": "dryden", "turbulence": "0, light ,12.5 m/s"})
    assert out.valid, out.errors
    assert out.params["disturbance"] == "dryden"
    assert out.params["turbulence"] == [0.0, "light", 12.5]
    # the job takes them as they are and stores W20 in m/s
    stored = kinds.get("campaign").validate(out.params)
    assert stored["turbulence"] == pytest.approx([0.0, LEVELS_W20_MS["light"], 12.5])
    words = cc.turbulence_words(stored)
    assert "W20 0.0 m/s" in words and "light (W20 7.7 m/s)" in words and "12.5" in words
    # auto alone is the job's default (W20 = max(v_w, 3 m/s)): no turbulence param sent
    auto = cc.parse_inputs({**BASE, "disturbance": "dryden", "turbulence": "auto"})
    assert "turbulence" not in auto.params
    assert cc.turbulence_words(auto.params) == "Dryden (MIL-F-8785C), W20 = max(wind, 3 m/s)"


def test_the_uniform_amplitude_is_a_percentage_of_the_wind():
    out = cc.parse_inputs({**BASE, "gust_amplitude": "20", "gust_period": "0.5"})
    assert out.valid and out.params["disturbance"] == "uniform"
    assert out.params["gust_amplitude"] == pytest.approx(0.2)
    assert out.params["gust_period"] == 0.5
    assert cc.turbulence_words(out.params) == ("uniform ±20 % (at least 1 m/s), new sample "
                                               "every 0.5 s")
    # the chapter's values are the job's defaults: nothing more to send
    default = cc.parse_inputs(BASE)
    assert "gust_amplitude" not in default.params and "gust_period" not in default.params
    stored = kinds.get("campaign").validate(default.params)
    assert (stored["gust_amplitude"], stored["gust_period"]) == (0.3, 2.0)


@pytest.mark.parametrize("values, field, words", [
    ({"disturbance": "dryden", "turbulence": "0,storm"}, "turbulence",
     ["'storm' is not allowed", "light", "moderate", "severe", "0 to 40 m/s", "commas"]),
    ({"disturbance": "dryden", "turbulence": "41"}, "turbulence", ["'41' is not allowed"]),
    ({"disturbance": "dryden", "turbulence": "0,,light"}, "turbulence", ["is empty"]),
    ({"gust_amplitude": "150"}, "gust_amplitude",
     ["gust amplitude = 150 % of v_w is not allowed", "from 0 to 100 % of the wind"]),
    ({"gust_amplitude": "abc"}, "gust_amplitude", ["is not a number: 'abc'"]),
    ({"gust_period": "0"}, "gust_period", ["gust period = 0 s", "from 0.05 to 60 s"]),
    ({"disturbance": "storm"}, "disturbance", ["'storm' is not allowed", "dryden"]),
    ({"threshold": "0"}, "threshold", ["threshold = 0 % is not allowed", "≤ 100 %"]),
    ({"threshold": "x"}, "threshold", ["threshold is not a number: 'x'"]),
    ({"launch_gust_limit": "11"}, "launch_gust_limit",
     ["launch gust limit = 11 m/s is not allowed: must be within [0, 10] m/s (0: always "
      "launch; empty: the default)"]),
    ({"launch_gust_limit": "fast"}, "launch_gust_limit",
     ["launch gust limit is not a number: 'fast'", "within [0, 10] m/s"]),
])
def test_bad_turbulence_inputs_are_reported_beside_their_field(page, values, field, words):
    cmp = page("campaign")
    out = cmp.check_view({**BASE, **values}, None)
    message = feedback_of(cmp, out)[field]
    for word in words:
        assert word in message, message
    if field in cmp.FLAGGED:
        assert out[cmp.FLAGGED.index(field)] is True  # the field marked invalid
    # Run disabled, except for the threshold: a view input, the campaign can still run
    assert out[-3] is (field != "threshold")


def test_a_model_shows_its_own_inputs_and_says_what_it_flies(page):
    cmp = page("campaign")
    uniform, dryden, words = styles_of(cmp, cmp.check_view(BASE, None))
    assert uniform == {} and dryden == {"display": "none"}
    assert "uniform ±30 %" in words and "every 2 s" in words
    out = cmp.check_view({**BASE, "disturbance": "dryden", "turbulence": "0,moderate",
                          "gust_amplitude": "not read"}, None)
    uniform, dryden, words = styles_of(cmp, out)
    assert uniform == {"display": "none"} and dryden == {}
    assert words == ("The campaign's random wind: Dryden (MIL-F-8785C) at W20 0.0 m/s, "
                     "moderate (W20 15.4 m/s).")
    assert feedback_of(cmp, out)["gust_amplitude"] == ""  # not the chosen model's input
    none = styles_of(cmp, cmp.check_view({**BASE, "disturbance": "none"}, None))
    assert none[:2] == ({"display": "none"}, {"display": "none"})
    assert "no turbulence" in none[2]


def test_too_many_flights_counts_the_intensities():
    out = cc.parse_inputs({**BASE, "flights": "300", "winds": "0,2",
                           "disturbance": "dryden", "turbulence": "0,light,moderate,severe"})
    assert "× 4 intensities is 2,400 flights" in out.errors["flights"]


def test_the_link_holds_the_chosen_models_inputs_and_the_threshold(page):
    cmp = page("campaign")
    values = {**BASE, "disturbance": "dryden", "turbulence": "0,light", "gust_amplitude": "50",
              "threshold": "90"}
    run = "0123456789abcdef0123456789abcdef"
    query = cmp.check_view(values, run)[-2]
    assert "disturbance=dryden" in query and "turbulence=0%2Clight" in query
    assert "threshold=90" in query and "gust_amplitude" not in query
    assert query.endswith(f"threshold=90&run={run}")
    texts, run_id, notes = cc.parse_query({"disturbance": "dryden", "turbulence": "0,light",
                                           "threshold": "90", "run": "ab12"})
    assert notes == [] and run_id == "ab12"
    assert (texts["turbulence"], texts["threshold"]) == ("0,light", "90")
    assert cc.query_of(texts, run_id) == {"disturbance": "dryden", "turbulence": "0,light",
                                          "threshold": "90", "run": "ab12"}
    uniform = cc.query_of(cc.parse_query({"gust_amplitude": "10", "turbulence": "light"})[0],
                          None)
    assert uniform == {"gust_amplitude": "10"}  # Dryden's intensities are not uniform's


def test_reopening_a_stored_campaign_restores_its_turbulence(svc, page):
    cmp = page("campaign")
    inputs = cc.parse_inputs({**BASE, "disturbance": "dryden", "turbulence": "0,moderate"})
    kind, normal = svc.validate(inputs.kind, inputs.params)
    run_id = svc.store.create_run(kind.name, normal, seed=1, n_chunks=1, units_total=4,
                                  unit_name="flights", backend="inline")
    # /campaign?run=<id>: the page's load writes the run's inputs back into the fields
    _, _, message, *values = cmp.choose_job(svc, None, {}, [], run_id, True)
    restored = dict(zip(cmp.INPUTS, values, strict=True))
    assert message == ""
    assert restored["disturbance"] == "dryden" and restored["turbulence"] == "0,moderate"
    assert (restored["gust_amplitude"], restored["gust_period"]) == ("30", "2")
    again = cc.parse_inputs({**restored, "kind": "campaign"})
    assert kinds.get("campaign").validate(again.params) == normal
    # a uniform run of its own amplitude and period
    uni = kinds.get("campaign").validate({"aircraft": ["heavy"], "wind": [0.0], "flights": 1,
                                          "gust_amplitude": 0.15, "gust_period": 0.5})
    texts = cc.texts_of_params("campaign", uni)
    assert (texts["disturbance"], texts["gust_amplitude"], texts["gust_period"]) == (
        "uniform", "15", "0.5")


def test_a_run_stored_before_the_choice_flew_the_uniform_30_percent_2_s():
    old = {"aircraft": ["heavy"], "wind": [0.0, 2.0], "flights": 3, "seed": 1,
           "controller": "chapter"}
    texts = cc.texts_of_params("campaign", old)
    assert (texts["disturbance"], texts["gust_amplitude"], texts["gust_period"],
            texts["turbulence"]) == ("uniform", "30", "2", "auto")
    assert cc.turbulence_words(old) == "uniform ±30 % (at least 1 m/s), new sample every 2 s"


# ----------------------------------------------------------------------- the launch decision


def launch_styles_of(cmp, out) -> tuple[dict, dict]:
    """The launch gust limit's block and the chapter's note in its place: their styles."""
    start = len(cmp.FLAGGED) + len(cmp.FEEDBACK) + 3
    return out[start], out[start + 1]


def component_of(component, wanted_id):
    """The component of id ``wanted_id`` in a layout tree (None when absent)."""
    if getattr(component, "id", None) == wanted_id:
        return component
    children = getattr(component, "children", None)
    for child in children if isinstance(children, list | tuple) else [children]:
        if child is not None and not isinstance(child, str | int | float):
            found = component_of(child, wanted_id)
            if found is not None:
                return found
    return None


def test_the_launch_gust_limit_reaches_the_campaign_job_only_when_set(page, svc):
    out = cc.parse_inputs({**BASE, "launch_gust_limit": "2.5"})
    assert out.valid and out.params["launch_gust_limit"] == 2.5
    assert kinds.get("campaign").validate(out.params)["launch_gust_limit"] == 2.5
    assert cc.parse_inputs({**BASE, "launch_gust_limit": "0"}).params["launch_gust_limit"] == 0
    default = cc.parse_inputs({**BASE, "launch_gust_limit": ""})
    assert default.valid and "launch_gust_limit" not in default.params
    # the chapter's controller has none: the (hidden) field is not read
    chapter = cc.parse_inputs({**BASE, "controller": "chapter", "launch_gust_limit": "x"})
    assert chapter.valid and "launch_gust_limit" not in chapter.params
    # in the link with a gain-scheduled controller only
    assert cc.query_of(out.texts, None)["launch_gust_limit"] == "2.5"
    assert "launch_gust_limit" not in cc.query_of({**out.texts, "controller": "chapter"}, None)
    assert "launch_gust_limit" not in cc.query_of(default.texts, None)
    texts, _run, notes = cc.parse_query({"controller": "scheduled", "launch_gust_limit": "3"})
    assert notes == [] and texts["launch_gust_limit"] == "3"
    # Run with a bad limit: no job
    cmp = page("campaign")
    _rid, _ids, said, *_ = cmp.choose_job(svc, 1, {**BASE, "launch_gust_limit": "20"}, [],
                                          None, False)
    assert said == "Fix the marked inputs first." and svc.store.count_runs() == 0


def test_the_launch_gust_limit_shows_for_the_gain_scheduled_controllers_only(page):
    cmp = page("campaign")
    assert launch_styles_of(cmp, cmp.check_view(BASE, None)) == ({}, {"display": "none"})
    chapter = {**BASE, "controller": "chapter", "launch_gust_limit": "99"}
    out = cmp.check_view(chapter, None)
    assert launch_styles_of(cmp, out) == ({"display": "none"}, {})
    assert feedback_of(cmp, out)["launch_gust_limit"] == "" and out[-3] is False
    layout = cmp.layout(controller="scheduled")
    field = component_of(layout, "cmp-launch_gust_limit")
    assert field.placeholder == "default" and field.value == ""
    assert component_of(layout, "cmp-launch").style == {}
    assert "the ground station's 300-s wind record has a gust sigma above this" in \
        component_of(layout, "cmp-launch-help").children
    assert component_of(cmp.layout(), "cmp-launch").style == {"display": "none"}  # chapter


def test_reopening_a_campaign_restores_its_launch_gust_limit(svc, page):
    cmp = page("campaign")
    inputs = cc.parse_inputs({**BASE, "launch_gust_limit": "2.5"})
    kind, normal = svc.validate(inputs.kind, inputs.params)
    run_id = svc.store.create_run(kind.name, normal, seed=1, n_chunks=1, units_total=2,
                                  unit_name="flights", backend="inline")
    _, _, message, *values = cmp.choose_job(svc, None, {}, [], run_id, True)
    restored = dict(zip(cmp.INPUTS, values, strict=True))
    assert message == "" and restored["launch_gust_limit"] == "2.5"
    again = cc.parse_inputs({**restored, "kind": "campaign"})
    assert kinds.get("campaign").validate(again.params) == normal
    # a campaign flown at the default: the field empty again
    assert cc.texts_of_params("campaign", {"controller": "scheduled"})["launch_gust_limit"] == ""


def test_the_report_states_the_launch_decision_and_the_refusals(svc, page):
    cmp = page("campaign")
    flights = pd.DataFrame([
        {"aircraft": "light", "wind_ms": 0.0, "seed": i, "outcome": outcome,
         "flight_time_s": time, "touchdown_x_m": 0.5 if outcome == "landed" else math.nan,
         "touchdown_y_m": 0.0 if outcome == "landed" else math.nan,
         "landing_speed_ms": 10.0 if outcome == "landed" else math.nan}
        for i, (outcome, time) in enumerate([("landed", 180.0), ("aborted", 0.0),
                                             ("aborted", 95.0)])])
    # the second never left the rails; the third aborted in the air (go-arounds)
    assert cc.launch_refusals(flights) == 1

    def stored(params):
        params = kinds.get("campaign").validate(params)
        run_id = svc.store.create_run("campaign", params, seed=1, n_chunks=1, units_total=3,
                                      unit_name="flights", backend="inline")
        svc.store.finish(run_id, "succeeded", {"flights": 3}, False, "done", units_done=3,
                         tables={"flights": flights})
        return {"id": run_id, "status": "succeeded", "has_result": True}

    base = {"aircraft": ["light"], "wind": [0.0], "flights": 3,
            "controller": "scheduled+go-around"}
    text = str(cmp.results_view(svc, stored({**base, "launch_gust_limit": 1.2}))[0])
    assert ("Launch gust limit 1.2 m/s; 1 of 3 launches refused (the ground "
            "station's wind record had a gust sigma above the limit") in text
    default = str(cmp.results_view(svc, stored(base))[0])
    assert "Launch gust limit 1.8 m/s (the default); 1 of 3" in default
    chapter = str(cmp.results_view(svc, stored({**base, "controller": "chapter"}))[0])
    assert "No launch decision (the chapter's controller always launches)." in chapter
    assert "refused" not in chapter


def _wilson(k: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """The Wilson score interval in closed form (the oracle of the headline's interval)."""
    p, zz = k / n, z * z
    centre, half = (p + zz / (2 * n)), z * math.sqrt(p * (1 - p) / n + zz / (4 * n * n))
    return (centre - half) / (1 + zz / n), (centre + half) / (1 + zz / n)


def test_the_campaign_headline_leads_with_landed_of_flown_and_its_interval(svc, page):
    # the issue's campaign: 80 flights of the chapter's controller; the headline read "80 of
    # 80 flights: no launch decision ..." and never said how many landed
    cmp = page("campaign")
    outcomes = ["landed"] * 77 + ["off_rails", "off_rails", "stall"]
    rng = np.random.default_rng(3)
    flights = pd.DataFrame([
        {"aircraft": "light" if i % 2 else "heavy", "wind_ms": 2.0 * (i // 2 % 4), "seed": i,
         "outcome": o, "flight_time_s": 180.0,
         "touchdown_x_m": rng.normal(0.0, 0.5) if o != "stall" else math.nan,
         "touchdown_y_m": rng.normal(0.0, 0.02) if o != "stall" else math.nan,
         "landing_speed_ms": rng.normal(12.0, 0.3) if o != "stall" else math.nan}
        for i, o in enumerate(outcomes)])
    params = kinds.get("campaign").validate({"aircraft": ["heavy", "light"],
                                              "wind": [0.0, 2.0, 4.0, 6.0], "flights": 10,
                                              "controller": "chapter"})
    run_id = svc.store.create_run("campaign", params, seed=1, n_chunks=1, units_total=80,
                                  unit_name="flights", backend="inline")
    svc.store.finish(run_id, "succeeded", {"flights": 80, "flights_planned": 80}, False, "done",
                     units_done=80, tables={"flights": flights})
    out = cmp.results_view(svc, {"id": run_id, "status": "succeeded", "has_result": True})
    alert = out[0]
    headline = alert.children[0].children
    low, high = _wilson(77, 80)
    assert headline == (f"77 of 80 flights landed on the rails: 96.2 % (95 % interval "
                        f"{100 * low:.1f} % to {100 * high:.1f} %).")
    text = str(alert)
    assert "The other 3: 2 off rails, 1 stall." in text
    assert text.lower().count("no launch decision") == 1  # once, in its own line
    # the run's own figures beneath "why ours differs", over its rows of Table 20.3
    down = flights[flights["outcome"] != "stall"]
    std_y = down.groupby(["aircraft", "wind_ms"])["touchdown_y_m"].std()
    line = out[5]
    assert f"std Y {std_y.min():.3f}-{std_y.max():.3f} m" in line and "8 rows" in line
    # the reasons' fixed figures say which runs they are about
    note = str(cmp.differences_note("cmp"))
    assert "std Y 0.006-0.069 m" in note and "reference campaigns" in note
    assert "not of the run above" in note
    # a cancelled run: how many of those planned flew
    head, _others = cc.outcome_headline(flights.iloc[-30:], 80, True)
    assert head.startswith("27 of 30 flights landed") and "cancelled after 30 of the 80" in head
    assert cc.outcome_headline(flights.iloc[:0], 80, False) == ("No flight finished", "")


# ----------------------------------------------------------------------------- the envelope


def flights_of(shares: dict[str, dict[float, float]], n: int = 20) -> pd.DataFrame:
    """Flights landing in the given share per aircraft and W20; the others stall or crash."""
    rows = []
    for aircraft, by_w20 in shares.items():
        for w20, share in by_w20.items():
            landed = round(share * n)
            for i in range(n):
                outcome = "landed" if i < landed else ("stall" if i % 2 else "crash")
                rows.append({"aircraft": aircraft, "wind_ms": 0.0, "w20_ms": w20,
                             "seed": i, "outcome": outcome,
                             "touchdown_x_m": 0.5 if outcome == "landed" else math.nan,
                             "touchdown_y_m": 0.0 if outcome == "landed" else math.nan,
                             "landing_speed_ms": 10.0 if outcome == "landed" else math.nan})
    return pd.DataFrame(rows)


def _edge_lines(fig) -> list:
    return [s for s in fig.layout.shapes if s.line.dash == "dash"]


def test_the_envelope_figure_marks_the_edge_at_the_interpolated_w20():
    # landed 100 % at W20 0, 90 % at 10 m/s: below 98 % from 0 + (1 - 0.98) / 0.1 * 10 = 2 m/s
    table = envelope_table(flights_of({"light": {0.0: 1.0, 10.0: 0.9, 20.0: 0.5}}))
    edges = envelope_edges(table, 0.98)
    assert edges["light"] == pytest.approx(2.0)
    fig = envelope_figures.envelope_figure(table, edges, 0.98)
    assert fig.layout.xaxis.title.text == "turbulence intensity W20, the wind at 20 ft [m/s]"
    assert fig.layout.yaxis.title.text == "share of flights [%]"
    [edge] = _edge_lines(fig)
    assert edge.x0 == edge.x1 == pytest.approx(2.0)
    texts = [a.text for a in fig.layout.annotations]
    assert "edge W20 = 2 m/s" in texts and "threshold 98 %" in texts
    # the MIL-F-8785C levels within the axis: dotted lines with their names
    levels = sorted(s.x0 for s in fig.layout.shapes if s.line.dash == "dot" and s.x0 == s.x1)
    assert levels == pytest.approx([LEVELS_W20_MS["light"], LEVELS_W20_MS["moderate"]])
    assert {"light", "moderate"} <= set(texts) and "severe" not in texts
    # the threshold as a dotted line at 98 %; the landed share with its Wilson interval
    assert any(s.y0 == s.y1 == pytest.approx(98.0) for s in fig.layout.shapes)
    landed = next(t for t in fig.data if t.name.startswith("landed"))
    assert list(landed.y) == pytest.approx([100.0, 90.0, 50.0])
    assert np.all(np.asarray(landed.error_y.arrayminus) > 0)
    assert {t.name for t in fig.data if t.type == "bar"} == {"stall", "crash"}
    # at a threshold of 40 % every intensity flown meets it: no edge line, a note instead
    low = envelope_figures.envelope_figure(table, envelope_edges(table, 0.4), 0.4)
    assert _edge_lines(low) == []
    assert any("the edge lies beyond" in a.text for a in low.layout.annotations)


def test_the_envelope_figure_has_a_panel_per_aircraft():
    table = envelope_table(flights_of({"heavy": {0.0: 1.0, 15.0: 0.5},
                                       "light": {0.0: 0.9, 15.0: 0.2}}))
    fig = envelope_figures.envelope_figure(table, envelope_edges(table, 0.98), 0.98)
    assert fig.layout.yaxis.title.text == fig.layout.yaxis2.title.text == "share of flights [%]"
    assert fig.layout.xaxis2.title.text.endswith("[m/s]")
    edges = sorted((s.xref, s.x0) for s in _edge_lines(fig))
    # heavy: 1.0 -> 0.5 over 15 m/s crosses 0.98 at 0.6 m/s; light misses it at the lowest
    assert edges == [("x", pytest.approx(0.6)), ("x2", 0.0)]


def stored_campaign(svc, shares, turbulence):
    """A finished campaign in the store with these flights and the job's own summary."""
    flights = flights_of(shares, n=10)
    params = kinds.get("campaign").validate({
        "aircraft": list(shares), "wind": [0.0], "flights": 10, "disturbance": "dryden",
        "turbulence": turbulence, "controller": "scheduled+go-around"})
    summary = kinds.get("campaign").summarize(params, [], lambda name: flights)
    run_id = svc.store.create_run("campaign", params, seed=1, n_chunks=1,
                                  units_total=len(flights), unit_name="flights",
                                  backend="inline")
    svc.store.finish(run_id, "succeeded", summary, False, "done", units_done=len(flights),
                     tables={"flights": flights})
    return {"id": run_id, "status": "succeeded", "has_result": True}


def test_a_stored_envelope_is_drawn_and_redrawn_at_another_threshold(svc, page):
    cmp = page("campaign")
    done = stored_campaign(svc, {"light": {0.0: 1.0, 10.0: 0.9, 20.0: 0.5}}, [0.0, 10.0, 20.0])
    style, hint, fig, edges, table = cmp.envelope_view(svc, done, "98")
    assert style == {} and hint == ""
    assert _edge_lines(fig)[0].x0 == pytest.approx(2.0)
    assert "falls below 98 % at W20 = 2 m/s" in str(edges)
    text = str(table)
    assert "cmp-envelope-tbl" in text and "95 % interval" in text and "tether break" in text
    assert "90.0" in text and "50.0" in text
    # 80 %: between 10 m/s (90 %) and 20 m/s (50 %), a quarter of the way
    fig80 = cmp.envelope_view(svc, done, "80")[2]
    assert _edge_lines(fig80)[0].x0 == pytest.approx(12.5)
    # a threshold that is no percentage: the job's 98 %, and the title says so
    bad = cmp.envelope_view(svc, done, "150")[2]
    assert _edge_lines(bad)[0].x0 == pytest.approx(2.0) and "not valid" in bad.layout.title.text
    # the stated turbulence beside the results
    outcome = str(cmp.results_view(svc, done)[0])
    assert "Turbulence: Dryden (MIL-F-8785C) at W20 0.0 m/s, W20 10.0 m/s, W20 20.0 m/s" in outcome


def test_one_intensity_flown_shows_a_hint_instead_of_an_envelope(svc, page):
    cmp = page("campaign")
    done = stored_campaign(svc, {"light": {7.0: 1.0}}, [7.0])
    style, hint, fig, edges, table = cmp.envelope_view(svc, done, "98")
    assert style == {"display": "none"} and "several intensities" in hint
    assert edges == [] and table == ""
    assert cmp.envelope_view(svc, None, "98")[:2] == [{"display": "none"}, ""]
