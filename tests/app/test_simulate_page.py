"""The Simulate page's full cycle without a browser (issue 15): the duration follows the mode,
the turbulence inputs, messages in the page's words, a full cycle and a time-out through an
inline job service, the landing figures and a reopened run's inputs."""

from __future__ import annotations

import pytest
from dash import no_update

import jobs
from pages import _jobs_ui as jui
from pages import _simulate_core as sc
from pages import _simulate_results as sr

FLIGHT = {"mode": "flight", "aircraft": "heavy", "wind": "0", "seed": "1", "duration": "900",
          "controller": "chapter"}


def _out(sim, values, component, prop="children"):
    """One output of the validation callback, by its component id and property."""
    return sim.check_view(values, None)[sim.CHECK_OUTPUTS.index((component, prop))]


@pytest.fixture
def default_svc(svc):
    """The inline service as the process default (what ``jui.service()`` finds outside a
    request), for the callbacks that look a run up themselves."""
    jobs.set_default_service(svc)
    yield svc
    jobs.set_default_service(None)


# ------------------------------------------------------------------ mode and duration


def test_the_duration_follows_the_mode_unless_a_reopened_run_set_it():
    from simulation.settings import CycleSettings

    assert float(sc.DURATION_DEFAULTS["flight"]) == CycleSettings().max_flight_s
    assert sc.default_duration("flight") == "900" and sc.default_duration("takeoff") == "20"
    # a change of mode sets the new mode's default, whatever was typed
    assert sc.duration_for_mode("flight", "20") == "900"
    assert sc.duration_for_mode("takeoff", "300") == "20"
    # a reopened run writes mode and duration at once: its own duration stays
    run = {"kind": "flight", "params": {"duration": 600.0}}
    assert sc.duration_for_mode("flight", "600", run) is None
    assert sc.duration_for_mode("flight", "20", run) == "900"
    assert sc.duration_for_mode("takeoff", "600", run) == "20"
    # a link: the mode's default when it names none, and the link leaves it out again
    texts, _, _ = sc.parse_query({"mode": "flight"})
    assert texts["duration"] == "900" and sc.query_of(texts, None) == {"mode": "flight"}
    assert sc.parse_query({"mode": "flight", "duration": "300"})[0]["duration"] == "300"
    assert sc.query_of({**texts, "duration": "20"}, None)["duration"] == "20"
    assert sc.parse_inputs({"mode": "flight"}).params["duration"] == 900.0


def test_the_mode_callback_keeps_a_reopened_runs_duration(default_svc, page):
    sim = page("simulate")
    run_id = default_svc.submit("takeoff", {"aircraft": "heavy", "duration": 0.2, "seed": 1})
    assert sim.follow_mode("takeoff", "0.2", run_id) is no_update  # the run's own, restored
    assert sim.follow_mode("flight", "0.2", run_id) == "900"  # the user changed the mode
    assert sim.follow_mode("takeoff", "900", None) == "20"


# ------------------------------------------------------------------ turbulence


def test_turbulence_inputs_become_the_flight_jobs_params():
    uniform = sc.parse_inputs({**FLIGHT, "gust_amplitude": "50", "gust_period": "0.5"})
    assert uniform.params["disturbance"] == "uniform"
    assert uniform.params["gust_amplitude"] == 0.5 and uniform.params["gust_period"] == 0.5
    assert "turbulence" not in uniform.params
    dryden = sc.parse_inputs({**FLIGHT, "disturbance": "dryden", "turbulence": "Moderate",
                              "gust_amplitude": "junk"})  # the hidden uniform field is ignored
    assert dryden.valid and dryden.params["turbulence"] == "moderate"
    assert not {"gust_amplitude", "gust_period"} & set(dryden.params)
    assert sc.parse_inputs({**FLIGHT, "disturbance": "dryden", "turbulence": "5 m/s"}) \
        .params["turbulence"] == 5.0
    auto = sc.parse_inputs({**FLIGHT, "disturbance": "dryden", "turbulence": "auto"})
    assert "turbulence" not in auto.params  # W20 = max(wind, 3 m/s): the job's default
    assert sc.parse_inputs({**FLIGHT, "disturbance": "none"}).params["disturbance"] == "none"
    # a take-off has no turbulence choice: its fields neither count nor travel
    takeoff = sc.parse_inputs({**FLIGHT, "mode": "takeoff", "duration": "5",
                               "disturbance": "?", "gust_period": "x"})
    assert takeoff.valid and "disturbance" not in takeoff.params
    # each is accepted by the job layer as it is
    for inputs in (uniform, dryden, auto):
        assert jui.kind_problem("flight", inputs.params) == (None, None)
    # the link carries the chosen model's inputs only
    assert sc.query_of({**dryden.texts, "turbulence": "severe"}, None) == {
        "mode": "flight", "disturbance": "dryden", "turbulence": "severe"}
    assert sc.query_of(uniform.texts, None) == {"mode": "flight", "gust_amplitude": "50",
                                                "gust_period": "0.5"}


def test_turbulence_messages_name_the_field_and_what_is_allowed():
    """The Landing campaign page's parser and words (``_campaign_core.parse_turbulence``)."""
    bad = sc.parse_inputs({**FLIGHT, "gust_amplitude": "200", "gust_period": "0"})
    assert bad.errors["gust_amplitude"] == ("gust amplitude = 200 % of v_w is not allowed: "
                                            "must be from 0 to 100 % of the wind (the "
                                            "chapter's 30 %)")
    assert bad.errors["gust_period"] == ("gust period = 0 s is not allowed: must be from 0.05 "
                                         "to 60 s (the chapter's 2 s)")
    w20 = sc.parse_inputs({**FLIGHT, "disturbance": "dryden", "turbulence": "heavy"})
    assert "Dryden intensity W20 'heavy' is not allowed: must be light" in w20.errors[
        "turbulence"]
    assert "light (15 kt = 7.7 m/s)" in w20.errors["turbulence"]
    assert "'50' is not allowed: must be light (15 kt = 7.7 m/s), moderate (30 kt = 15.4 " \
        "m/s), severe (45 kt = 23.2 m/s), a W20 from 0 to 40 m/s, or auto" in sc.parse_inputs(
            {**FLIGHT, "disturbance": "dryden", "turbulence": "50"}).errors["turbulence"]
    several = sc.parse_inputs({**FLIGHT, "disturbance": "dryden", "turbulence": "0,light"})
    assert several.errors["turbulence"] == (
        "Dryden intensity W20 = 0,light: a flight flies one intensity (the Landing campaign "
        "and Design study pages fly several)")
    assert "disturbance='gusty'" in sc.parse_inputs(
        {**FLIGHT, "disturbance": "gusty"}).errors["disturbance"]


def test_the_turbulence_card_shows_the_chosen_models_inputs(page):
    sim = page("simulate")
    assert _out(sim, FLIGHT, "sim-turbulence-card", "style") == {}
    assert _out(sim, {**FLIGHT, "mode": "takeoff"}, "sim-turbulence-card", "style") == \
        {"display": "none"}
    assert _out(sim, FLIGHT, "sim-uniform", "style") == {}
    assert _out(sim, FLIGHT, "sim-dryden", "style") == {"display": "none"}
    dryden = {**FLIGHT, "disturbance": "dryden", "turbulence": "light"}
    assert _out(sim, dryden, "sim-dryden", "style") == {}
    assert _out(sim, dryden, "sim-turbulence-text") == \
        "The flight's wind: Dryden, light (W20 7.7 m/s)."
    assert _out(sim, FLIGHT, "sim-turbulence-text") == ("The flight's wind: uniform ±30 % "
                                                        "(at least 1 m/s), new sample every 2 s.")
    assert "time limit" in _out(sim, FLIGHT, "sim-duration-hint")
    bad = {**FLIGHT, "gust_period": "99"}
    assert _out(sim, bad, "sim-gust_period", "invalid") is True
    assert "from 0.05 to 60 s" in _out(sim, bad, "sim-gust_period-feedback")
    assert _out(sim, bad, "sim-run", "disabled") is True


def test_a_stored_runs_turbulence_comes_back_as_its_texts():
    light = sc.texts_of_params("flight", {"disturbance": "dryden", "turbulence": 15 * 0.514444})
    assert light["disturbance"] == "dryden" and light["turbulence"] == "light"
    assert sc.texts_of_params("flight", {"turbulence": 5.0})["turbulence"] == "5"
    assert sc.texts_of_params("flight", {"turbulence": None})["turbulence"] == "auto"
    uniform = sc.texts_of_params("flight", {"disturbance": "uniform", "gust_period": 0.5,
                                            "gust_amplitude": 0.1, "duration": 900.0})
    assert (uniform["gust_period"], uniform["gust_amplitude"], uniform["duration"]) == \
        ("0.5", "10", "900")
    # a run stored before the choice flew the chapter's uniform wind
    assert sr.turbulence_text({}) == "uniform ±30 % (at least 1 m/s), new sample every 2 s"
    assert sr.turbulence_text({"disturbance": "dryden", "wind": 6.0}) == \
        "Dryden, W20 = max(wind, 3 m/s) = 6 m/s"
    assert sr.turbulence_text({"disturbance": "none"}) == "no turbulence"


# ------------------------------------------------------------------ the launch decision

SCHEDULED = {**FLIGHT, "controller": "scheduled"}


def _find(component, wanted_id):
    """The component of id ``wanted_id`` in a layout tree (None when absent)."""
    if getattr(component, "id", None) == wanted_id:
        return component
    children = getattr(component, "children", None)
    for child in children if isinstance(children, list | tuple) else [children]:
        if child is not None and not isinstance(child, str | int | float):
            found = _find(child, wanted_id)
            if found is not None:
                return found
    return None


def test_the_launch_gust_limit_reaches_the_flight_job_only_when_set():
    from simulation.settings import CycleSettings

    assert CycleSettings().gusts.launch_gust_limit_ms == 1.8
    set_ = sc.parse_inputs({**SCHEDULED, "launch_gust_limit": " 2.5 "})
    assert set_.valid and set_.params["launch_gust_limit"] == 2.5
    assert sc.parse_inputs({**SCHEDULED, "launch_gust_limit": "0"}).params[
        "launch_gust_limit"] == 0.0  # 0: always launch
    assert sc.parse_inputs({**SCHEDULED, "launch_gust_limit": "10 m/s"}).params[
        "launch_gust_limit"] == 10.0
    empty = sc.parse_inputs({**SCHEDULED, "controller": "scheduled+go-around",
                             "launch_gust_limit": ""})
    assert empty.valid and "launch_gust_limit" not in empty.params  # the default: not sent
    # the chapter's controller and a take-off have no launch decision: the field is ignored
    chapter = sc.parse_inputs({**FLIGHT, "launch_gust_limit": "junk"})
    assert chapter.valid and "launch_gust_limit" not in chapter.params
    takeoff = sc.parse_inputs({**SCHEDULED, "mode": "takeoff", "duration": "5",
                               "launch_gust_limit": "3"})
    assert takeoff.valid and "launch_gust_limit" not in takeoff.params
    # the job layer takes it as it is and stores it
    assert jui.kind_problem("flight", set_.params) == (None, None)
    assert jobs.kinds.get("flight").validate(set_.params)["launch_gust_limit"] == 2.5
    # in the link with a gain-scheduled controller only
    assert sc.query_of(set_.texts, None) == {"mode": "flight", "controller": "scheduled",
                                             "launch_gust_limit": "2.5"}
    assert "launch_gust_limit" not in sc.query_of({**set_.texts, "controller": "chapter"}, None)
    assert "launch_gust_limit" not in sc.query_of(empty.texts, None)
    texts, _run, notes = sc.parse_query({"mode": "flight", "controller": "scheduled",
                                         "launch_gust_limit": "2.5"})
    assert notes == [] and texts["launch_gust_limit"] == "2.5"
    assert sc.parse_query({})[0]["launch_gust_limit"] == ""


@pytest.mark.parametrize("text, message", [
    ("12", "launch gust limit = 12 m/s is not allowed: must be within [0, 10] m/s (0: always "
           "launch; empty: the default)"),
    ("-1", "launch gust limit = -1 m/s is not allowed: must be within [0, 10] m/s"),
    ("abc", "launch gust limit is not a number: 'abc'; must be a number within [0, 10] m/s"),
    ("1,5", "launch gust limit is not a number (use a dot as the decimal separator): '1,5'"),
    ("nan", "launch gust limit = nan m/s is not allowed"),
])
def test_a_bad_launch_gust_limit_is_said_beside_the_field_and_nothing_runs(page, svc, text,
                                                                          message):
    sim = page("simulate")
    values = {**SCHEDULED, "launch_gust_limit": text}
    assert message in sc.parse_inputs(values).errors["launch_gust_limit"]
    assert _out(sim, values, "sim-launch_gust_limit", "invalid") is True
    assert message in _out(sim, values, "sim-launch_gust_limit-feedback")
    assert _out(sim, values, "sim-run", "disabled") is True
    # Run pressed all the same: no job
    _rid, _ids, said, *_ = sim.choose_job(svc, 1, values, [], None, False)
    assert said == "Fix the marked inputs first." and svc.store.count_runs() == 0


def test_the_launch_gust_limit_shows_for_the_gain_scheduled_controllers_only(page):
    sim = page("simulate")
    for controller in ("scheduled", "scheduled+go-around"):
        values = {**FLIGHT, "controller": controller}
        assert _out(sim, values, "sim-launch", "style") == {}
        assert _out(sim, values, "sim-launch-note", "style") == {"display": "none"}
    assert _out(sim, FLIGHT, "sim-launch", "style") == {"display": "none"}
    assert _out(sim, FLIGHT, "sim-launch-note", "style") == {}
    assert _out(sim, {**FLIGHT, "launch_gust_limit": "99"}, "sim-launch_gust_limit",
                "invalid") is False  # hidden: not checked
    # the empty field shows the default; its meaning beneath it; the chapter's note
    layout = sim.layout(mode="flight", controller="scheduled")
    field = _find(layout, "sim-launch_gust_limit")
    assert field.placeholder == "default" and field.value == ""
    assert _find(layout, "sim-launch").style == {}
    help_text = _find(layout, "sim-launch-help").children
    assert help_text.startswith("Empty: the default, 1.8 m/s (a sized design: 0.122 of its "
                                "pattern airspeed, stated with the run's results). 0: always "
                                "launch; the flight stays on the rails when the ground "
                                "station's 300-s wind record has a gust sigma above this")
    assert "no launch decision" in _find(layout, "sim-launch-note").children
    assert _find(sim.layout(mode="flight"), "sim-launch").style == {"display": "none"}
    assert _find(sim.layout(mode="flight", controller="scheduled", launch_gust_limit="3"),
                 "sim-launch_gust_limit").value == "3"


def test_a_refused_launch_says_why_and_the_run_reopens_with_its_limit(default_svc, page):
    """A gust limit below the record's sigma: the flight ends aborted on the rails at once; the
    outcome gives the sigma measured and the limit; no figures (nothing flew); reopened, the
    limit comes back."""
    sim = page("simulate")
    values = {**SCHEDULED, "aircraft": "light", "disturbance": "dryden",
              "turbulence": "moderate", "launch_gust_limit": "0.5"}
    run_id, _ids, message, *_ = sim.choose_job(default_svc, 1, values, [], None, False)
    assert message == ""
    assert default_svc.status(run_id)["params"]["launch_gust_limit"] == 0.5
    done = jui.panel_state(default_svc, run_id, None)[-1]
    assert done["has_result"]
    events = sr.events_of(default_svc.result(run_id, tables=["events"]).tables["events"])
    refused = [e for e in events if e["kind"] == "launch_refused"]
    assert len(refused) == 1 and refused[0]["limit_ms"] == 0.5
    sigma = refused[0]["gust_sigma_ms"]
    assert sigma > 0.5
    outcome, *_figures, disabled, style = sim.results_view(default_svc, done)
    text = str(outcome)
    assert "Outcome: aborted" in text and "launch gust limit 0.5 m/s" in text
    assert (f"Launch refused: the ground station's 300-s wind record before the take-off had "
            f"a gust sigma of {sigma:.2f} m/s, above the launch gust limit of 0.5 m/s, so the "
            "aircraft stayed on the rails") in text
    assert disabled is True and style == {"display": "none"}  # no time series to show
    assert sim.landing_view(default_svc, done)[0] == {"display": "none"}
    restored = sim.choose_job(default_svc, None, {}, [], run_id, True)
    filled = dict(zip(sim.INPUTS, restored[3:], strict=True))
    assert (filled["controller"], filled["launch_gust_limit"]) == ("scheduled", "0.5")
    again = sc.parse_inputs(filled)
    assert again.params["launch_gust_limit"] == 0.5
    assert sc.texts_of_params("flight", {"controller": "scheduled"})["launch_gust_limit"] == ""


def test_the_outcome_states_the_launch_decision_flown():
    from pages._forms import launch_limit_words

    assert launch_limit_words("scheduled", None) == "launch gust limit 1.8 m/s (the default)"
    assert launch_limit_words("scheduled+go-around", 2.5) == "launch gust limit 2.5 m/s"
    assert launch_limit_words("scheduled", 0.0) == "launch gust limit 0 (always launch)"
    assert launch_limit_words("chapter", None).startswith("no launch decision")
    # a sized design's default is its own, from its sized plant
    design = {"sized_plant": {"pattern": {"launch_gust_limit_ms": 2.5045}}}
    assert launch_limit_words("scheduled", None, design) == (
        "launch gust limit 2.5 m/s (the sized design's default: 0.122 of its pattern airspeed)")
    assert launch_limit_words("scheduled", 3.0, design) == "launch gust limit 3 m/s"
    assert launch_limit_words("scheduled", None, {"sized_plant": {}}).endswith("(the default)")
    assert sr.launch_refused_text([{"kind": "takeoff"}]) == ""


# ------------------------------------------------------------------ messages


def test_job_layer_messages_are_written_as_the_fields_write_theirs(page):
    assert sc.job_message("wind", "25", "wind=25.0 is not allowed: must be within [0, 20] "
                          "m/s, got '25.0'") == \
        "mean wind at the simulated site = 25 is not allowed: must be within [0, 20] m/s"
    assert sc.job_message("duration", "4000", "duration=4000.0 is not allowed: must be a "
                          "finite number > 0 and <= 3600") == \
        "simulated time = 4000 is not allowed: must be a finite number > 0 and <= 3600"
    assert sc.job_message("wind", "x", "something else") == "something else"
    sim = page("simulate")
    n = len(sim.TEXTS)
    for values, name, expected in (
            ({**FLIGHT, "mode": "takeoff", "wind": "25"}, "wind",
             "mean wind at the simulated site = 25 is not allowed: must be within [0, 20] m/s "
             "(along the rails, against the take-off)"),
            ({**FLIGHT, "mode": "takeoff", "duration": "700"}, "duration",
             "simulated time = 700 s is not allowed: must be within [0.05, 600] s for a "
             "take-off"),
            ({**FLIGHT, "duration": "4000"}, "duration",
             "simulated time = 4000 s is not allowed: must be above 0 and at most 3600 s for a "
             "full cycle (it ends when it lands; 900 s is the cycle's own limit)")):
        out = sim.check_view(values, None)
        message = out[n + sim.TEXTS.index(name)]
        assert message == expected and "got '" not in message and f"{name}=" not in message


def test_a_wing_loading_set_by_the_wingspan_is_said_beside_both_fields(page):
    sim = page("simulate")
    n = len(sim.TEXTS)
    custom = {**FLIGHT, "mode": "takeoff", "duration": "5", "aircraft": "custom",
              "base": "heavy", "mass_kg": "5.5", "wingspan_m": "1.2",
              "propeller_power_W": "600", "peak_thrust_N": "16.6"}
    out = sim.check_view(custom, None)
    i_mass, i_span = sim.TEXTS.index("mass_kg"), sim.TEXTS.index("wingspan_m")
    assert out[i_mass] is True and out[i_span] is True
    mass, span = out[n + i_mass], out[n + i_span]
    assert mass == ("wing loading m/S = 34 kg/m² (S = b²/8.9 = 0.162 m²) is not allowed: "
                    "must be 2 to 15 kg/m²; with b = 1.2 m, a mass m from 0.5 to 2.43 kg would do")
    assert span.endswith("with m = 5.5 kg, a wingspan b from 1.81 to 3 m would do")
    assert "is not allowed: must be 2 to 15 kg/m²" in span
    # a light wing on a long span: the same, from below
    low = sc.wing_loading_messages(0.6, 3.0)
    assert "mass m from 2.02 to 6 kg" in low["mass_kg"] and "b from 1 to 1.63 m" in \
        low["wingspan_m"]
    assert sc.wing_loading_messages(2.0, 2.0) == {}
    assert sim.check_view({**custom, "wingspan_m": "2"}, None)[i_span] is False


# ------------------------------------------------------------------ a full cycle and a time-out


def test_a_full_cycle_with_the_default_inputs_lands_and_shows_its_landing(default_svc, page):
    """Choose 'full cycle', keep every default (the duration becomes 900 s), run: it lands, and
    the outcome box has every metric, the landing figures are built."""
    sim = page("simulate")
    values = dict(sc.DEFAULTS, mode="flight",
                  duration=sim.follow_mode("flight", sc.DEFAULTS["duration"], None))
    run_id, _ids, message, *_ = sim.choose_job(default_svc, 1, values, [], None, False)
    assert message == ""
    done = jui.panel_state(default_svc, run_id, None)[-1]
    assert done["has_result"]
    params = default_svc.status(run_id)["params"]
    assert params["duration"] == 900.0 and params["disturbance"] == "uniform"
    outcome, path, _tension, _cmp, takeoff, _disabled, _style = sim.results_view(default_svc,
                                                                                 done)
    text = str(outcome)
    assert "Outcome: landed" in text and "turbulence: uniform ±30 %" in text
    assert "no launch decision (the chapter's controller always launches)" in text
    assert "s simulated (limit 900 s)" in text
    for label in ("sink rate at touch-down", "go-arounds", "take-off retries", "flight time",
                  "peak tether tension", "slide travel while braking", "horizontal landing "
                  "speed", "touch-down X", "touch-down Y", "catch gap",
                  "speed relative to the slide at engagement", "energy balance"):
        assert label in text, label
    assert path.layout.height == 640 and path.layout.scene.aspectmode == "manual"
    assert "Take-off (to 15 s after lift-off)" in takeoff.layout.title.text
    style, path_md, tension_style, top, side, approach, winch, catch = sim.landing_view(
        default_svc, done)
    assert style == {} and path_md == 12 and tension_style == {"display": "none"}
    assert "way points" in [t.name for t in top.data] and "rails" in [t.name for t in side.data]
    assert {"height", "sink rate", "lateral offset Y", "heading ψ"} <= {t.name for t in
                                                                       approach.data}
    assert "paid-out length" in [t.name for t in winch.data]
    assert any("flight set-point" in (t.name or "") for t in winch.data)
    assert any("relative speed" in a.text for a in catch.layout.annotations)
    # reopened: the turbulence and the full cycle's duration come back
    restored = sim.choose_job(default_svc, None, {}, [], run_id, True)
    filled = dict(zip(sim.INPUTS, restored[3:], strict=True))
    assert (filled["mode"], filled["duration"], filled["disturbance"], filled["gust_period"],
            filled["gust_amplitude"]) == ("flight", "900", "uniform", "2", "30")
    assert sim.follow_mode(filled["mode"], filled["duration"], run_id) is no_update


def test_a_time_out_says_where_the_flight_was(default_svc, page):
    sim = page("simulate")
    values = {**FLIGHT, "duration": "20", "disturbance": "dryden", "turbulence": "moderate"}
    run_id, *_ = sim.choose_job(default_svc, 1, values, [], None, False)
    done = jui.panel_state(default_svc, run_id, None)[-1]
    outcome, *_ = sim.results_view(default_svc, done)
    text = str(outcome)
    assert "Outcome: timeout" in text and "Dryden, moderate (W20 15.4 m/s)" in text
    phases = default_svc.status(run_id)["summary"]["settings"]["phases"]
    assert phases[-1][1:] == [phases[-1][1], "done", "timeout"]  # the phase it was in
    assert f"It ended in the {phases[-1][1]} phase after 20.0 s simulated" in text
    assert "m from the rails (at X = " in text
    assert "raise the simulated time (the cycle's own limit is 900 s)" in text
    # no approach flown: the landing figures say so rather than plot nothing
    _style, _md, _t, _top, side, approach, _winch, catch = sim.landing_view(default_svc, done)
    assert "did not reach the approach" in approach.layout.annotations[0].text
    assert "did not reach the approach" in side.layout.annotations[0].text
    assert "did not touch down" in catch.layout.annotations[0].text
    # reopened: the Dryden level comes back by its name
    restored = dict(zip(sim.INPUTS, sim.choose_job(default_svc, None, {}, [], run_id,
                                                   True)[3:], strict=True))
    assert (restored["disturbance"], restored["turbulence"], restored["duration"]) == \
        ("dryden", "moderate", "20")


def test_a_takeoff_keeps_the_landing_section_hidden(default_svc, page):
    sim = page("simulate")
    run_id, *_ = sim.choose_job(default_svc, 1, {**FLIGHT, "mode": "takeoff", "duration": "1"},
                                [], None, False)
    done = jui.panel_state(default_svc, run_id, None)[-1]
    assert sim.landing_view(default_svc, done)[:3] == [{"display": "none"}, 6, {}]
    assert sim.landing_view(default_svc, None)[0] == {"display": "none"}
    outcome, *_ = sim.results_view(default_svc, done)
    assert "1 s simulated" in str(outcome) and "turbulence" not in str(outcome)


def test_a_design_flight_says_when_its_circuit_needs_more_than_eq20_7():
    from pages._simulate_results import design_comparison_frame, onboard_power_note

    summary = {"design": {"onboard_power_W": 200.0}, "circuit_peak_onboard_power_W": 900.0,
               "circuit_mean_onboard_power_W": 300.0}
    note = onboard_power_note(summary)
    assert "0.9 kW" in note and "4.5 times" in note and "Eq. 20.7" in note
    frame = design_comparison_frame(summary).set_index("quantity")
    row = frame.loc["Peak on-board power of the full cycle against P_ob, Eq. (20.7)"]
    assert row["ratio"] == pytest.approx(4.5)
    assert onboard_power_note({**summary, "circuit_peak_onboard_power_W": 150.0}) == ""
    assert onboard_power_note({"design": {"onboard_power_W": 200.0}}) == ""


# ------------------------------------------------------------------ issue 29: what a user sees


def test_the_controller_is_offered_for_a_full_cycle_only(page):
    sim = page("simulate")
    assert _out(sim, {**FLIGHT, "mode": "takeoff"}, "sim-controller-row", "style") == \
        {"display": "none"}
    assert _out(sim, FLIGHT, "sim-controller-row", "style") == {}
    layout = str(sim.layout())
    assert "full cycle only" not in layout


def test_labels_name_the_simulated_wind_and_leave_the_unit_to_the_field(page):
    """The unit is beside each field: the labels do not repeat it; the wind is the flight's
    mean wind, not the Sizing page's v_w (the wind of the rated power)."""
    sim = page("simulate")
    labels = [label for label, _allowed in sc.FIELD_LABELS.values()] + [
        spec[0] for spec in sc.CUSTOM_FIELDS.values()]
    assert not [label for label in labels if "[" in label]
    assert sc.FIELD_LABELS["wind"][0] == "mean wind at the simulated site"
    assert "v_w" not in sc.FIELD_LABELS["wind"][0] + sim.TURBULENCE_UNITS["gust_amplitude"]
    text = str(sim.layout())
    assert "mean wind at the simulated site" in text and "wind speed v_w" not in text


def test_outcome_figures_read_to_their_meaning_and_a_takeoff_has_no_landing_heading():
    from pages._simulate_results import figure_text, outcome_groups

    summary = {"outcome": "ok", "liftoff_distance_m": 2.913493, "slide_stop_x_m": 3.2061,
               "max_lateral_deviation_m": 8.004e-12, "final_altitude_m": 203.681234,
               "peak_winch_power_W": 141412.3}
    groups = outcome_groups(summary)
    assert "landing" not in groups  # nothing landed: the slide's rest is the take-off's
    rows = dict(groups["take-off"])
    assert rows["largest lateral deviation"] == "0 m"
    assert rows["ground travel to lift-off"] == "2.913 m"
    assert rows["slide at rest at X"] == "3.206 m"
    assert rows["height at the end"] == "203.7 m"
    winch = next(k for k in rows if k.startswith("peak winch power"))
    assert rows[winch] == "141.4 kW" and "take-off figure" in winch and "not P_g" in winch
    landed = outcome_groups({**summary, "touchdown_x_m": 0.41, "touchdown_y_m": -3e-13})
    assert dict(landed["landing"])["touch-down Y"] == "0 m"
    assert "slide at rest at X" in dict(landed["landing"])
    assert figure_text(-1e-12, "m") == "0 m" and figure_text(12345.6, "N") == "12,346 N"


def test_the_final_window_is_named_in_round_metres(default_svc, page, monkeypatch):
    """A sized design's final of 203.681 m is named "the last 204 m" in the figures."""
    sim = page("simulate")
    run_id, *_ = sim.choose_job(default_svc, 1, {**FLIGHT, "duration": "3"}, [], None, False)
    done = jui.panel_state(default_svc, run_id, None)[-1]
    real = sim.cycle_geometry

    def geometry(params, summary):
        return {**real(params, summary), "final_distance_m": 203.681234}

    monkeypatch.setattr(sim, "cycle_geometry", geometry)
    figures = sim.landing_view(default_svc, done)[3:]
    text = " ".join(str(f.to_plotly_json()) for f in figures)
    assert "the last 204 m" in text and "203.68" not in text


def test_a_superscript_digit_in_the_seed_is_a_message_not_a_crash():
    """'²'.isdigit() is True in Python but int('²') fails: the seed must be ASCII digits."""
    from pages._simulate_core import parse_inputs

    checked = parse_inputs({"seed": "²"})
    assert checked.errors["seed"] and "seed" in checked.errors["seed"]
