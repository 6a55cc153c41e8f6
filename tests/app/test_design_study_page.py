"""The Design study page without a browser: inputs, messages beside their fields, a finished
study's summary, recommended design, maps, Pareto plot and CSV."""

from __future__ import annotations

from urllib.parse import parse_qs, urlparse

import pytest

from jobs import kinds
from pages import _design_study_core as core

kinds.register_selftest_kinds()

FAKE = {"kind": "selftest_design_study", "wing_loading": "4:15:5.5", "wingspan": "3:5:2",
        "winds": "0,6", "flights": "10", "round_flights": "2"}


def test_the_defaults_are_the_reference_study():
    inputs = core.parse_inputs({})
    assert inputs.valid and inputs.kind == "design_study"
    p = inputs.params
    assert p["wing_loading"] == "4:16:3" and p["wingspan"] == "1.5:10:2.125"
    assert p["rail_length"] == 12.0 and p["wind"] == [0, 2, 4, 6] and p["flights"] == 25
    assert p["controller"] == "scheduled+go-around" and p["threshold"] == pytest.approx(0.98)
    assert kinds.get("design_study").validate(p)["flights"] == 25


@pytest.mark.parametrize("values, field, words", [
    ({"wingspan": "3:x:1"}, "wingspan", "START:STOP:STEP"),
    ({"winds": "0,,6"}, "winds", "v_w"),
    ({"threshold": "150"}, "threshold", "≤ 100"),
    ({"max_ground_power": "-5"}, "max_ground_power", "> 0"),
    ({"flights": "2.5"}, "flights", "integer"),
])
def test_bad_inputs_are_reported_beside_their_field(values, field, words, page):
    study = page("design_study")
    out = study.check_view({**core.DEFAULTS, **values}, None)
    feedback = dict(zip(study.FEEDBACK, out[len(core.TEXT_INPUTS):
                                           len(core.TEXT_INPUTS) + len(study.FEEDBACK)],
                        strict=True))
    assert words in feedback[field], feedback
    assert out[-3] is True  # Run disabled


def test_the_job_kinds_own_checks_land_beside_the_field(page):
    study = page("design_study")
    values = {**core.DEFAULTS, "wing_loading": "20:25:5", "target_height": "5000"}
    out = study.check_view(values, None)
    feedback = dict(zip(study.FEEDBACK, out[len(core.TEXT_INPUTS):
                                           len(core.TEXT_INPUTS) + len(study.FEEDBACK)],
                        strict=True))
    assert "none of the study" in feedback["wing_loading"]
    big = study.check_view({**core.DEFAULTS, "wingspan": "1:20:0.5", "wing_loading": "2:20:1"},
                           None)
    feedback = dict(zip(study.FEEDBACK, big[len(core.TEXT_INPUTS):
                                           len(core.TEXT_INPUTS) + len(study.FEEDBACK)],
                        strict=True))
    # how many designs the grid has: 19 wing loadings (2 to 20 by 1) x 39 wingspans (1 to 20
    # by 0.5), where "more than 400 designs" did not say
    assert feedback["wingspan"] == ("the grid has 741 designs (19 values of wing loading w_l "
                                    "× 39 values of wingspan d): at most 400; widen a STEP "
                                    "or narrow a range")


def _feedback(study, out) -> dict[str, str]:
    return dict(zip(study.FEEDBACK, out[len(core.TEXT_INPUTS):
                                        len(core.TEXT_INPUTS) + len(study.FEEDBACK)],
                    strict=True))


def test_every_fields_error_shows_at_once_in_the_forms_words(page):
    # an empty "flights" field hid the job kind's messages of the other fields, and those
    # named the inputs by their code names ("wing_loading=0 is not allowed")
    study = page("design_study")
    out = study.check_view({**core.DEFAULTS, "flights": "", "wing_loading": "0:16:3",
                            "rail_length": "-1", "aspect_ratio": "0"}, None)
    feedback = _feedback(study, out)
    assert "flights per wind is empty" in feedback["flights"]
    assert feedback["wing_loading"] == ("wing loading w_l = 0 kg/m² is not allowed: must be a "
                                        "finite number > 0")
    assert feedback["rail_length"] == "rail length L = -1 m is not allowed: must be a finite " \
        "number > 0"
    assert "aspect ratio AR = 0 is not allowed" in feedback["aspect_ratio"]
    shown = " ".join(feedback.values())
    assert not any(code in shown for code in ("wing_loading", "rail_length", "aspect_ratio",
                                              "design."))
    invalid = dict(zip(core.TEXT_INPUTS, out[:len(core.TEXT_INPUTS)], strict=True))
    assert invalid["flights"] and invalid["wing_loading"] and invalid["rail_length"]
    assert out[-3] is True  # Run disabled
    # a problem of the whole study (its flights) in the form's words too
    many = _feedback(study, study.check_view({**core.DEFAULTS, "disturbance": "dryden",
                                              "turbulence": "5,severe", "flights": "200"},
                                             None))
    assert many["flights"].startswith("flights per wind = 200 for 25 feasible designs × 4 winds "
                                      "× 2 intensities is 40,000 flights")
    # the command line keeps its option names (its own tests: tests/studies/test_cli_study.py)
    from pages._jobs_ui import kind_problem

    params = core.parse_inputs({**core.DEFAULTS, "wing_loading": "0:16:3"}).params
    assert kind_problem("design_study", params)[1].startswith("wing_loading=0 is not allowed")


def test_a_finished_study_shows_its_recommendation_maps_and_table(svc, page):
    study = page("design_study")
    inputs = core.parse_inputs(FAKE)
    assert inputs.valid, inputs.errors
    job = svc.submit(inputs.kind, inputs.params)
    done = {"id": job, "status": "succeeded", "has_result": True}
    head, card, table, designs_json, disabled = study.results_view(svc, done)
    assert disabled is False and designs_json
    text = str(head)
    assert "recommended: design 0" in text and "flights flown" in text
    card_text = str(card)
    assert "Recommended design" in card_text and "wingspan d = 3 m" in card_text
    link = study.simulate_link(svc.result(job).summary["recommended"])
    query = parse_qs(urlparse(link).query)
    assert query["aircraft"] == ["design"] and query["mode"] == ["flight"]
    assert query["design.wingspan_m"] == ["3"] and query["design.wing_loading_kg_m2"] == ["4"]
    figs = study.maps_view(designs_json, "landed_share", None, "98", "ground_power",
                           svc.result(job).params)
    success, analytic, pareto = figs[:3]
    names = [t.name for t in success.data]
    assert "recommended design" in names and "meets threshold and budgets" in names
    assert success.layout.xaxis.title.text.startswith("wing loading")
    assert success.layout.yaxis.title.text.startswith("wingspan")
    assert "P_g" in analytic.layout.title.text
    assert pareto.layout.xaxis.title.text == "peak ground power P_g [W]"
    assert "Pareto front" in [t.name for t in pareto.data]
    assert figs[3] == []  # two varying axes: no third-axis choice
    data, status = study.download_payload(svc, done)
    assert data["filename"].endswith(".csv") and "6 designs" in status


def test_a_third_axis_is_chosen_one_value_at_a_time(svc, page):
    study = page("design_study")
    inputs = core.parse_inputs({**FAKE, "rail_length": "8:12:4", "winds": "0",
                                "flights": "2"})
    job = svc.submit(inputs.kind, inputs.params)
    designs_json = study.results_view(svc, {"id": job, "status": "succeeded",
                                            "has_result": True})[3]
    figs = study.maps_view(designs_json, "landed_share", None, "98", "ground_power", None)
    assert [o["value"] for o in figs[3]] == [8.0, 12.0] and figs[4] == 8.0
    assert "rail length L [m] = 8" in figs[0].layout.title.text


def test_reopening_a_study_restores_its_inputs(svc):
    inputs = core.parse_inputs({**FAKE, "max_ground_area": "150", "objective": "ground_area",
                                "threshold": "90"})
    job = svc.submit(inputs.kind, inputs.params)
    status = svc.status(job)
    texts = core.texts_of_params(status["kind"], status["params"])
    again = core.parse_inputs(texts)
    assert again.valid and again.kind == "selftest_design_study"
    assert kinds.get(again.kind).validate(again.params) == status["params"] | {
        "seed": status["params"]["seed"]}


def test_the_runs_page_reopens_a_study_on_the_study_page():
    from pages import _runs_core as rc

    assert rc.reopen_href("design_study", "ab12") == "/study?run=ab12"
    assert rc.reopen_href("selftest_design_study", "ab12") == \
        "/study?kind=selftest_design_study&run=ab12"


def test_a_study_of_other_sizing_inputs_reopens_as_it_was(svc, page):
    """A study submitted with inputs the page has no field for (the API, the CLI's
    --viscous-friction) keeps them when reopened, in the link and in a run again."""
    params = kinds.get("selftest_design_study").validate({
        "wing_loading": [3.8, 8.0], "wingspan": 1.68, "design": {"viscous_friction": 0.6},
        "wind": [0], "flights": 2, "round_flights": 1, "seed": 2**63 - 1})
    job = svc.submit("selftest_design_study", params)
    status = svc.status(job)
    texts = core.texts_of_params(status["kind"], status["params"])
    texts["design_extra"] = core.design_extra_of_params(status["params"])
    assert texts["design_extra"] == {"viscous_friction": 0.6}
    assert texts["wing_loading"] == "3.8,8"
    again = core.parse_inputs(texts)
    assert again.valid, again.errors
    assert kinds.get(again.kind).validate(again.params) == status["params"]
    query = core.query_of(texts, None)
    assert query["design.viscous_friction"] == "0.6"
    reparsed, _, notes = core.parse_query(query)
    assert reparsed["design_extra"] == {"viscous_friction": 0.6} and notes == []
    _, _, bad = core.parse_query({"design.bogus": "1", "design.gravity": "x"})
    assert any("design.gravity" in n for n in bad) and any("design.bogus" in n for n in bad)


def _study_outputs(study, out) -> tuple[dict, dict, dict, str]:
    """Messages beside each input, the uniform and Dryden inputs' styles, the words."""
    start = len(core.TEXT_INPUTS)
    feedback = dict(zip(study.FEEDBACK, out[start:start + len(study.FEEDBACK)], strict=True))
    rest = out[start + len(study.FEEDBACK):]
    return feedback, rest[0], rest[1], rest[2]


def test_the_stated_turbulence_goes_to_the_study_job():
    dryden = core.parse_inputs({"disturbance": "dryden", "turbulence": "moderate"})
    assert dryden.valid, dryden.errors
    assert dryden.params["disturbance"] == "dryden" and dryden.params["turbulence"] == "moderate"
    stored = kinds.get("design_study").validate(dryden.params)
    assert stored["turbulence"] == pytest.approx(15.433, abs=1e-3)
    uniform = core.parse_inputs({"gust_amplitude": "20", "gust_period": "1"})
    assert (uniform.params["disturbance"], uniform.params["gust_amplitude"],
            uniform.params["gust_period"]) == ("uniform", pytest.approx(0.2), 1.0)
    stored = kinds.get("design_study").validate(uniform.params)
    assert (stored["gust_amplitude"], stored["gust_period"]) == (pytest.approx(0.2), 1.0)
    assert stored["turbulence"] is None  # the uniform model reads no Dryden intensity


@pytest.mark.parametrize("values, field, words", [
    ({"disturbance": "dryden", "turbulence": "0,,light"}, "turbulence",
     "an intensity is empty in '0,,light'"),
    ({"disturbance": "dryden", "turbulence": "0,gale"}, "turbulence",
     "one or several, separated by commas"),
    ({"disturbance": "dryden", "turbulence": "gale"}, "turbulence", "'gale' is not allowed"),
    ({"gust_amplitude": "-5"}, "gust_amplitude", "from 0 to 100 % of the wind"),
    ({"gust_period": "100"}, "gust_period", "from 0.05 to 60 s"),
])
def test_bad_turbulence_is_reported_beside_its_field(values, field, words, page):
    study = page("design_study")
    out = study.check_view({**core.DEFAULTS, **values}, None)
    feedback = _study_outputs(study, out)[0]
    assert words in feedback[field], feedback
    assert out[core.TEXT_INPUTS.index(field)] is True and out[-3] is True


def test_the_study_page_shows_the_chosen_models_inputs_in_words(page):
    study = page("design_study")
    _, uniform, dryden, words = _study_outputs(study, study.check_view(core.DEFAULTS, None))
    assert (uniform, dryden) == ({}, {"display": "none"})
    assert words == ("The flights' random wind: uniform ±30 % (at least 1 m/s), new sample "
                     "every 2 s.")
    out = study.check_view({**core.DEFAULTS, "disturbance": "dryden", "turbulence": "5"}, None)
    _, uniform, dryden, words = _study_outputs(study, out)
    assert (uniform, dryden) == ({"display": "none"}, {})
    assert words == "The flights' random wind: Dryden (MIL-F-8785C), W20 5.0 m/s."
    assert "disturbance=dryden" in out[-2] and "turbulence=5" in out[-2]


def test_reopening_a_study_restores_its_turbulence(svc, page):
    study = page("design_study")
    inputs = core.parse_inputs({**FAKE, "disturbance": "dryden", "turbulence": "light",
                                "winds": "0", "flights": "2", "round_flights": "2"})
    job = svc.submit(inputs.kind, inputs.params)
    status = svc.status(job)
    assert status["params"]["turbulence"] == pytest.approx(7.7167, abs=1e-3)
    texts = core.texts_of_params(status["kind"], status["params"])
    assert (texts["disturbance"], texts["turbulence"]) == ("dryden", "light")
    assert core.query_of(texts, None)["turbulence"] == "light"
    again = core.parse_inputs(texts)
    assert kinds.get(again.kind).validate(again.params) == status["params"]
    head = study.results_view(svc, {"id": job, "status": "succeeded", "has_result": True})[0]
    assert "Turbulence: Dryden (MIL-F-8785C), light (W20 7.7 m/s)." in str(head)
    # a study stored before the choice: the chapter's uniform 30 %, 2 s
    old = core.texts_of_params("design_study", {"wing_loading": 4.0, "wingspan": 3.0})
    assert (old["disturbance"], old["gust_amplitude"], old["gust_period"]) == (
        "uniform", "30", "2")


def test_a_study_over_several_intensities_shows_its_envelope(svc, page):
    study = page("design_study")
    values = {**FAKE, "disturbance": "dryden", "turbulence": "5,severe", "winds": "0",
              "flights": "4"}
    inputs = core.parse_inputs(values)
    assert inputs.valid, inputs.errors
    assert inputs.params["turbulence"] == [5.0, "severe"]
    out = study.check_view({**core.DEFAULTS, **values}, None)
    assert out[-3] is False  # Run enabled
    assert "turbulence=5%2Csevere" in out[-2] or "turbulence=5,severe" in out[-2]
    job = svc.submit(inputs.kind, inputs.params)
    done = {"id": job, "status": "succeeded", "has_result": True}
    head, card, table, designs_json, _ = study.results_view(svc, done)
    assert "a design lands reliably only if it does at every one" in str(head)
    headers = [c["name"] for c in table.columns]
    assert "landed at W20 5 m/s" in headers and "landed at W20 severe" in headers
    assert "edge W20 [m/s]" in headers and "verdict (every W20)" in headers
    params = svc.result(job).params
    figs = study.maps_view(designs_json, "landed_share", None, "98", "ground_power", params)
    envelope, style = figs[6], figs[7]
    assert style == {} and envelope.layout.xaxis.title.text == "Dryden intensity W20 [m/s]"
    assert envelope.layout.yaxis.title.text == "landed on the rails [%]"
    design_lines = [t for t in envelope.data if t.name and t.name.startswith("#")]
    assert len(design_lines) == 6 and all(list(t.x) == [5.0, pytest.approx(23.15, abs=0.01)]
                                          for t in design_lines)
    edge_map = study.maps_view(designs_json, "envelope_edge_w20_ms", None, "98",
                               "ground_power", params)[0]
    assert edge_map.data[0].colorbar.title.text == "edge W20 [m/s]"
    # one intensity: no envelope, the edge map says why
    one = core.parse_inputs({**FAKE, "winds": "0", "flights": "2"})
    job1 = svc.submit(one.kind, one.params)
    one_json = study.results_view(svc, {"id": job1, "status": "succeeded",
                                        "has_result": True})[3]
    figs1 = study.maps_view(one_json, "envelope_edge_w20_ms", None, "98", "ground_power",
                            svc.result(job1).params)
    assert figs1[7] == {"display": "none"}
    assert "one turbulence intensity" in figs1[0].layout.annotations[0].text
    # reopened: the list comes back
    status = svc.status(job)
    texts = core.texts_of_params(status["kind"], status["params"])
    assert texts["turbulence"] == "5,severe"
    assert kinds.get(inputs.kind).validate(core.parse_inputs(texts).params) == status["params"]


def test_the_page_states_the_rule_over_intensities(page):
    study = page("design_study")
    text = str(study.layout())
    assert core.INTENSITY_RULE in text
    assert "only if it meets the threshold at every one" in core.INTENSITY_RULE


def test_the_recommended_design_lists_its_share_at_each_intensity():
    best = {"wingspan_m": 3.0, "wing_loading_kg_m2": 4.0, "rail_length_m": 12.0,
            "mass_kg": 5.0, "added_mass_kg": 0.5, "takeoff_speed_ms": 9.0,
            "ground_power_W": 160.0, "onboard_power_W": 40.0, "ground_area_m2": 120.0,
            "landed": 8, "flights_flown": 8, "landed_share": 1.0, "landed_ci_low": 0.7,
            "landed_ci_high": 1.0, "margins": {"landed_share_minus_threshold": 0.02},
            "landed_share_at": [{"w20_ms": 5.0, "landed": 4, "flights_flown": 4,
                                 "landed_share": 1.0},
                                {"w20_ms": 7.71666, "landed": 4, "flights_flown": 4,
                                 "landed_share": 1.0}],
            "envelope_edge_w20_ms": None}
    lines = core.recommended_lines(best, {"threshold": 0.98})
    # each intensity's own Wilson interval: 4 of 4 gives 4 / (4 + 1.96²) = 51.0 %
    low = f"{100 * _wilson_low_all_landed(4):.0f} %"
    assert lines[-1] == (f"at each intensity: W20 5.0 m/s 4 of 4 (100 %; {low} to 100 %), "
                         f"light (W20 7.7 m/s) 4 of 4 (100 %; {low} to 100 %); envelope edge "
                         "beyond the largest intensity flown")
    # the verdict is each intensity's: so is the margin, at the least lower end
    assert ("margin to the threshold: not supported: the interval at W20 5.0 m/s reaches "
            "below 98 %, so 4 flights") in " ".join(lines)
    assert "landed on the rails in 8 of 8 flights over every intensity" in " ".join(lines)
    best["envelope_edge_w20_ms"] = 6.25
    assert core.recommended_lines(best, {"threshold": 0.98})[-1].endswith("W20 = 6.2 m/s")


# ------------------------------------------------------- what the card claims of a small sample


def _wilson_low_all_landed(n: int, z: float = 1.959964) -> float:
    """The Wilson interval's lower end for n of n landed, in closed form: n / (n + z²)."""
    return n / (n + z * z)


def test_the_study_card_states_its_verdict_with_interval_and_rule_and_no_unsupported_margin(
        svc, page):
    # the card: 10 flights, 95 % interval 72-100 %, and "margin +2.0 points"
    study = page("design_study")
    inputs = core.parse_inputs({**FAKE, "flights": "5", "round_flights": "5"})
    job = svc.submit(inputs.kind, inputs.params)
    head, card, *_ = study.results_view(svc, {"id": job, "status": "succeeded",
                                              "has_result": True})
    best = svc.result(job).summary["recommended"]
    assert (best["landed"], best["flights_flown"]) == (10, 10)
    text = str(card)
    assert "margin +" not in text and "points" not in text  # no margin the interval lacks
    low = _wilson_low_all_landed(10)
    assert (f"landed on the rails in 10 of 10 flights: 100 % (95 % interval "
            f"{100 * low:.1f} % to 100 %)") in text
    # the verdict, and what decided it: the full campaign of 5 flights x 2 winds, of which
    # floor(2 % of 10) = 0 may fail
    assert ("verdict: meets the 98 % landing threshold, decided by the full campaign: 0 of 10 "
            "flights failed, at most 0 of 10 may fail (2 %)") in text
    # 98 % = n / (n + z²) at n = 0.98 z² / 0.02 = 188.2: 189 flights
    assert ("margin to the threshold: not supported: the interval reaches below 98 %, so 10 "
            "flights cannot show a share above the threshold (that takes at least 189 "
            "flights, all landed)") in text
    # the summary says the designs meet the threshold, not that they land 98 %
    assert "land 98 %" not in str(head) and "meet the 98 % landing threshold" in str(head)


def test_the_card_states_a_margin_only_where_the_interval_clears_the_threshold():
    params = {"threshold": 0.9, "flights": 100, "wind": [0.0, 4.0]}
    low = _wilson_low_all_landed(200)
    best = {"flights_flown": 200, "landed": 200, "landed_share": 1.0, "landed_ci_low": low,
            "landed_ci_high": 1.0}
    assert core.margin_words(best, params) == (
        f"margin to the threshold: at least {100 * (low - 0.9):+.1f} points (the interval's "
        f"lower end, {100 * low:.1f} %)")
    # a prediction after 40 of the 200: what it rests on, and how often it errs
    rule = core.rule_words("predicted", {**best, "flights_flown": 40, "landed": 40}, params)
    assert rule.startswith("predicted by the sequential rule after 40 of the full campaign's "
                           "200 flights: with 0 failed so far, at most 20 failures (10 %)")
    assert "at least 95 %" in rule and "about 5 %" in rule
    below = {**best, "landed_ci_low": 0.70, "landed_ci_high": 0.85}
    assert "lies below the 90 % threshold" in core.margin_words(below, params)
    assert core.flights_to_clear(1.0) is None  # no interval ever lies wholly at 100 %
    for threshold in (0.5, 0.9, 0.98):
        n = core.flights_to_clear(threshold)
        assert _wilson_low_all_landed(n) >= threshold > _wilson_low_all_landed(n - 1)


# ------------------------------------------------------------- the maps and the Pareto axis


def _fake_designs(svc, page):
    import io

    import pandas as pd

    study = page("design_study")
    inputs = core.parse_inputs({**FAKE, "flights": "5", "round_flights": "5"})
    job = svc.submit(inputs.kind, inputs.params)
    designs_json = study.results_view(svc, {"id": job, "status": "succeeded",
                                            "has_result": True})[3]
    return pd.read_json(io.StringIO(designs_json), orient="split")


def test_ratio_maps_are_centred_at_one_and_the_recommended_value_stays_readable(svc, page):
    import numpy as np

    from figures import study as study_figures

    designs = _fake_designs(svc, page)
    # ratios from 1.10 to 1.34, centred near 1.22 as the study: 1 is where the
    # simulated power meets Eq. 20.4, so the diverging colours' centre is 1, not the middle
    designs["slide_power_over_eq20_4"] = np.linspace(1.10, 1.34, len(designs))
    ratio = study_figures.study_map(designs, "slide_power_over_eq20_4")
    heat = ratio.data[0]
    assert heat.zmid == 1.0 and heat.colorscale  # diverging, centred at 1
    assert study_figures.study_map(designs, "ground_power_W").data[0].zmid is None
    # the recommended design: its cell outlined, its value still printed in the cell
    best = designs[designs["recommended"]].iloc[0]
    xs, ys = list(heat.x), list(heat.y)
    j, i = xs.index(best["wing_loading_kg_m2"]), ys.index(best["wingspan_m"])
    assert heat.text[i][j] == f"{best['slide_power_over_eq20_4']:.2f}"
    assert "recommended" in heat.customdata[i][j]  # named in its hover, and in no other's
    assert sum(bool(c) for row in heat.customdata for c in row) == 1
    marks = [t for t in ratio.data if t.name == "recommended design"]
    assert len(marks) == 1 and "open" in marks[0].marker.symbol  # the legend's open square
    assert all(v is None for v in marks[0].x)  # no marker drawn over the value
    rects = [s for s in ratio.layout.shapes if s.type == "rect"]
    assert rects and all(s.x0 < best["wing_loading_kg_m2"] < s.x1
                         and s.y0 < best["wingspan_m"] < s.y1 for s in rects)
    # the outline is the cell's own: half-way to the neighbouring cells
    assert rects[0].x1 == pytest.approx((xs[j] + xs[j + 1]) / 2)


def test_the_pareto_log_axis_reads_whole_values_with_its_unit(svc, page):
    import math

    from figures import study as study_figures

    designs = _fake_designs(svc, page)
    pareto = study_figures.pareto_figure(designs, "ground_power", 0.98)
    axis = pareto.layout.xaxis
    assert axis.type == "log" and axis.title.text == "peak ground power P_g [W]"
    values, labels = list(axis.tickvals), list(axis.ticktext)
    assert len(values) >= 3 and len(labels) == len(values)
    low, high = designs["ground_power_W"].min(), designs["ground_power_W"].max()
    for value, label in zip(values, labels, strict=True):
        assert float(label.replace(",", "")) == pytest.approx(value)  # the whole value
        mantissa = value / 10 ** math.floor(math.log10(value))
        assert round(mantissa, 6) in (1.0, 2.0, 5.0)  # 1-2-5 steps: 3 decades of data
        assert low / 1.2 <= value <= high * 1.2
    assert "1,000" in labels  # thousands with their separator, not "1000 2 3"


def test_the_table_shows_its_key_columns_and_offers_the_others(svc, page):
    # the table needed sideways scrolling for its 22 columns: the key ones are shown, the
    # take-off and power ratios one click away, and the headers wrap
    study = page("design_study")
    inputs = core.parse_inputs({**FAKE, "flights": "5", "round_flights": "5"})
    job = svc.submit(inputs.kind, inputs.params)
    table = study.results_view(svc, {"id": job, "status": "succeeded", "has_result": True})[2]
    ids = [c["id"] for c in table.columns]
    shown = [c for c in ids if c not in table.hidden_columns]
    assert {"wingspan_m", "wing_loading_kg_m2", "ground_power_W", "landed_share",
            "landed_ci_low", "landed_ci_high", "verdict"} <= set(shown)
    assert len(shown) <= 14 and len(ids) > len(shown)
    assert {"slide_power_over_eq20_4", "liftoff_speed_over_v_star", "capacity_factor",
            "rated_power_W"} <= set(table.hidden_columns)
    assert all(c["hideable"] for c in table.columns)  # the column chooser offers every one
    assert table.style_header["whiteSpace"] == "normal"
    assert "'Toggle Columns' above the table shows the others" in str(study.layout())
    # an energy objective's own column is shown beside the key ones
    energy = core.shown_columns(ids + ["annual_energy_per_ground_power_MWh_kW"],
                                {"objective": "max_annual_energy_per_ground_power"})
    assert "annual_energy_per_ground_power_MWh_kW" in energy
