"""Simulate page: one take-off (or full cycle) in the background; path, time series, Eq. (20.4)."""

from __future__ import annotations

import math

import dash
import dash_bootstrap_components as dbc
import numpy as np
from dash import Input, Output, State, callback, dcc, html, no_update

from figures import flight as flight_figures
from figures.common import empty_figure

from . import _jobs_ui as jui
from . import _jsbsim_export as jsbsim_export
from ._forms import (
    FIELD_GROUPS,
    FIELDS,
    LAUNCH_LIMIT,
    encode_query,
    launch_limit_field,
    launch_limit_styles,
    launch_limit_words,
    turbulence_fields,
    turbulence_styles,
)
from ._simulate_core import (
    AIRCRAFT,
    BASES,
    CONTROLLERS,
    CUSTOM_FIELDS,
    DEFAULTS,
    DESIGN_INPUTS,
    DESIGN_PREFIX,
    DISTURBANCES,
    DURATION_DEFAULTS,
    FIELD_LABELS,
    GROUND_STATIONS,
    MODES,
    PAGE_KINDS,
    aircraft_text,
    custom_geometry_text,
    design_power_link,
    duration_for_mode,
    input_of_field,
    job_message,
    parse_inputs,
    parse_query,
    preset_custom_texts,
    query_of,
    texts_of_params,
)
from ._simulate_results import (
    TAKEOFF_WINDOW_S,
    comparison_frame,
    cycle_geometry,
    design_comparison_frame,
    eq20_4_inputs_text,
    events_of,
    launch_refused_text,
    liftoff_time,
    onboard_power_note,
    outcome_groups,
    sized_plant_rows,
    takeoff_summary,
    thin,
    timeseries_csv_name,
    turbulence_text,
    waypoints_in_view,
    waypoints_of,
    where_flight_ended,
)

dash.register_page(__name__, path="/simulate", name="Simulate", order=3,
                   title="Simulate · AWE take-off",
                   description="Simulate the take-off (or a full cycle) of a Table 20.2 aircraft")

P = "sim"
#: the turbulence of a full cycle: its model (a choice) and the model's numbers
TURBULENCE = ["turbulence", "gust_amplitude", "gust_period"]
TEXTS = ["wind", "seed", "duration", *CUSTOM_FIELDS, *DESIGN_INPUTS, *TURBULENCE,
         LAUNCH_LIMIT]
CHOICES = ["mode", "aircraft", "controller", "base", "ground_station"]
INPUTS = CHOICES + TEXTS + ["disturbance"]
GRAPH_CONFIG = {"displaylogo": False}
HIDDEN, SHOWN = {"display": "none"}, {}
#: the units shown beside the turbulence inputs
TURBULENCE_UNITS = {"gust_amplitude": "% of mean wind", "gust_period": "s",
                    "turbulence": "m/s or level"}
PLACEHOLDER = dbc.Card(dbc.CardBody([
    html.H5("No results yet", className="text-muted"),
    html.P("When a run finishes, this shows its outcome, the 3-D flight path with the way "
           "points and the rails, tension and tether length, Eq. (20.4) beside the simulated "
           "take-off and the chapter's numbers, and the take-off time series (heights, slide "
           "position, torques, thrust, powers); a full cycle also its landing: top and side "
           "views, the approach and final, the winch and the slide's catch.",
           className="small text-muted mb-0"),
]), class_name="placeholder-card", id=f"{P}-placeholder")


def _text_row(name, value, unit):
    """A labelled text input with its unit, the allowed values in its tooltip."""
    label, allowed = FIELD_LABELS[name]
    return dbc.Row([
        dbc.Label(label, id=f"{P}-label-{name}", html_for=f"{P}-{name}", width=5,
                  class_name="field-label"),
        dbc.Col(dbc.InputGroup([
            dbc.Input(id=f"{P}-{name}", value=value, type="text", debounce=0.4, size="sm",
                      autocomplete="off"),
            *([dbc.InputGroupText(unit, class_name="unit")] if unit else []),
            dbc.FormFeedback(id=f"{P}-{name}-feedback", type="invalid"),
        ], size="sm", class_name="has-validation"), width=7),
        dbc.Tooltip(f"{label}: {allowed}.", target=f"{P}-label-{name}", placement="top"),
    ], class_name="mb-1 g-1 align-items-center")


def _dropdown(name, label, value, choices, tip):
    """A labelled dropdown with its tooltip (the feedback line follows it separately)."""
    return [dbc.Label(label, id=f"{P}-label-{name}", class_name="field-label mb-0 mt-1"),
            dbc.Tooltip(tip, target=f"{P}-label-{name}"),
            dcc.Dropdown(id=f"{P}-{name}", value=value, clearable=False,
                         options=[{"label": t, "value": k} for k, t in choices.items()])]


def _choice_feedback(name):
    return html.Div(id=f"{P}-{name}-feedback", className="small text-danger")


def _turbulence_card(texts):
    """A full cycle's turbulence (the flight job's disturbance, turbulence, gust_amplitude,
    gust_period; the CLI's --disturbance, --turbulence, --gust-amplitude, --gust-period): the
    chosen model's own inputs shown, the choice in words below them."""
    model = texts["disturbance"]

    def row(name, value):
        return _text_row(name, value, TURBULENCE_UNITS[name])

    return html.Div([
        *_dropdown("disturbance", "Turbulence (full cycle)", model, DISTURBANCES,
                   "The random wind of the full cycle: the chapter's uniform model (a new "
                   "sample within ± the gust amplitude times the wind, at least ± 1 m/s, on each "
                   "axis every gust period, cosine-interpolated), MIL-F-8785C Dryden turbulence "
                   "of intensity W20 (the wind at 20 ft), or none (the constant nominal wind). "
                   "The take-off run flies the chapter's model."),
        _choice_feedback("disturbance"),
        *turbulence_fields(P, texts, row, row),  # one W20 here: beside its label
        # the launch decision reads the ground station's record of this wind
        launch_limit_field(P, texts[LAUNCH_LIMIT], texts["controller"]),
    ], id=f"{P}-turbulence-card", className="mt-1",
        style=SHOWN if texts["mode"] == "flight" else HIDDEN)


def _custom_row(name, value):
    label, unit, _lo, _hi, what = CUSTOM_FIELDS[name]
    return dbc.Row([
        dbc.Label(label, id=f"{P}-label-{name}", html_for=f"{P}-{name}", width=5,
                  class_name="field-label"),
        dbc.Col(dbc.InputGroup([
            dbc.Input(id=f"{P}-{name}", value=value, type="text", inputmode="decimal",
                      debounce=0.4, size="sm", autocomplete="off"),
            dbc.InputGroupText(unit, class_name="unit"),
            dbc.FormFeedback(id=f"{P}-{name}-feedback", type="invalid"),
        ], size="sm", class_name="has-validation"), width=7),
        dbc.Tooltip(f"{label}: {what}.", target=f"{P}-label-{name}", placement="top"),
    ], class_name="mb-1 g-1 align-items-center")


def _custom_card(texts):
    """The custom aircraft's inputs (shown when the aircraft is 'custom')."""
    return html.Div([
        dbc.Row([
            dbc.Label("varies the preset", id=f"{P}-label-base", width=5,
                      class_name="field-label"),
            dbc.Col(dcc.Dropdown(id=f"{P}-base", value=texts["base"], clearable=False,
                                 options=[{"label": t, "value": k} for k, t in BASES.items()]),
                    width=7),
            dbc.Tooltip("The Table 20.2 preset the custom aircraft starts from: what is not "
                        "changed here (propeller efficiency and diameter, the ground station, "
                        "the tether) is the preset's, and the aerodynamic derivatives are the "
                        "1.68 m airframe's.", target=f"{P}-label-base", placement="top"),
        ], class_name="mb-1 g-1 align-items-center"),
        _choice_feedback("base"),
        *[_custom_row(name, texts[name]) for name in CUSTOM_FIELDS],
        html.Div([
            html.Span(id=f"{P}-custom-geometry", className="small text-muted me-2"),
            dbc.Button("use the preset's values", id=f"{P}-custom-fill", color="link",
                       size="sm", class_name="p-0 small"),
        ]),
    ], id=f"{P}-custom", className="custom-aircraft border-start ps-2 mb-1",
        style=SHOWN if texts["aircraft"] == "custom" else HIDDEN)


def cid(name: str) -> str:
    """A component id of an input (a design input's dot is a dash: Dash ids have no dots)."""
    return f"{P}-{name.replace('.', '-')}"


def _design_row(key, text):
    """One design input: the Sizing page's label, symbol, unit and range."""
    spec = FIELDS[key[len(DESIGN_PREFIX):]]
    label_id = f"{cid(key)}-label"
    return dbc.Row([
        dbc.Label([spec.label, " ", html.Span(spec.symbol, className="symbol")], id=label_id,
                  html_for=cid(key), width=6, class_name="field-label"),
        dbc.Col(dbc.InputGroup([
            dbc.Input(id=cid(key), value=text, type="text", inputmode="decimal", debounce=0.4,
                      size="sm", autocomplete="off"),
            dbc.InputGroupText(spec.unit, class_name="unit"),
            dbc.FormFeedback(id=f"{cid(key)}-feedback", type="invalid"),
        ], size="sm", class_name="has-validation"), width=6),
        dbc.Tooltip(f"{spec.symbol}: {spec.label.lower()} [{spec.unit}]. Enters "
                    f"{spec.equations}.", target=label_id, placement="top"),
    ], class_name="mb-1 g-1 align-items-center")


def _design_card(texts):
    """A sized design's inputs (shown when the aircraft is 'design'): the Sizing page's."""
    main = ("Wing", "Linear motion system")
    return html.Div([
        html.P(["The design is sized (Eqs. 20.1-20.8) and made a plant: the 1.68 m airframe "
                "scaled to its span and aspect ratio, two propellers, a ground station, rails "
                "and tether sized for it by stated rules (docs/simulation.md, 'Sized designs'). ",
                html.A("Edit on the Sizing page", id=f"{P}-design-sizing-link",
                       href="/sizing")], className="small text-muted mb-1"),
        *[html.Div([html.Div(title, className="small fw-semibold mt-1"),
                    *[_design_row(DESIGN_PREFIX + n, texts[DESIGN_PREFIX + n]) for n in names]])
          for title, names in FIELD_GROUPS.items() if title in main],
        html.Details([
            html.Summary("more sizing inputs (climb, equipment densities, environment)",
                         className="small"),
            *[html.Div([html.Div(title, className="small fw-semibold mt-1"),
                        *[_design_row(DESIGN_PREFIX + n, texts[DESIGN_PREFIX + n])
                          for n in names]])
              for title, names in FIELD_GROUPS.items() if title not in main],
        ]),
        _choice_feedback("design"),
    ], id=f"{P}-design", className="custom-aircraft border-start ps-2 mb-1",
        style=SHOWN if texts["aircraft"] == "design" else HIDDEN)


def _landing_section():
    """A full cycle's landing figures (hidden for a take-off)."""
    def graph(name, height):
        return dcc.Graph(id=f"{P}-{name}", config=GRAPH_CONFIG,
                         figure=empty_figure("no landing yet", height))

    return html.Div([
        html.H4("Landing", className="mt-2"),
        html.P("The way home and onto the rails: the ground track with the circuit's way "
               "points (to scale, and the last metres with Y magnified), the height against X "
               "beside the glide line, the approach and final against time (the final shaded), "
               "the winch reeling the tether in and holding it for the catch, and the slide "
               "meeting the aircraft and braking it.", className="small"),
        graph("topview", 500),
        graph("sideview", 460),
        graph("approach", 880),
        dbc.Row([dbc.Col(graph("winch", 600), md=6), dbc.Col(graph("catch", 600), md=6)],
                class_name="g-2"),
    ], id=f"{P}-landing", style=HIDDEN)


def layout(**query):
    """The page for a link (inputs, ``run=<id>``); cheap: results come from callbacks."""
    texts, run_id, notes = parse_query(query)
    # reopening a run by its id alone: fill the inputs from the run's own parameters
    fill = bool(run_id) and not (set(query) & set(DEFAULTS))
    return dbc.Container([
        html.H2("Simulate a take-off or a full cycle"),
        html.P(
            "The hybrid model of the chapter's Sect. 20.4 (aircraft, tether, winch M1, slide "
            "and rails with motor M2, wind) flown by its controllers, in the background: the "
            "page keeps only the run's id (in the link too), so it can be closed, reloaded or "
            "shared while the simulation runs. Presets are the Table 20.2 aircraft; a custom "
            "aircraft varies one of them (mass, wingspan, propeller power and thrust); a sized "
            "design (from the Sizing or Design-space page) flies with a ground station sized "
            "for it.",
            className="lead-sm"),
        html.Div([dbc.Alert(n, color="warning", class_name="py-2 small") for n in notes],
                 id=f"{P}-link-notes"),
        dbc.Row([
            dbc.Col([
                dbc.Card(dbc.CardBody([
                    dbc.Label("What to simulate", class_name="field-label mb-0"),
                    dbc.RadioItems(id=f"{P}-mode", value=texts["mode"], class_name="small",
                                   options=[{"label": t, "value": k} for k, t in MODES.items()]),
                    _choice_feedback("mode"),
                    dbc.Label("Aircraft", class_name="field-label mb-0 mt-1"),
                    dbc.RadioItems(id=f"{P}-aircraft", value=texts["aircraft"],
                                   class_name="small",
                                   options=[{"label": t, "value": k}
                                            for k, t in AIRCRAFT.items()]),
                    _choice_feedback("aircraft"),
                    html.Div(_dropdown(
                        "ground_station", "Ground station (presets)", texts["ground_station"],
                        GROUND_STATIONS, "Table 20.2 as printed (the default), or calibrated to "
                        "the chapter's take-off figures: 1.5 kg more moving mass on the slide "
                        "(3.5 kg) on 6 m rails, the one change that matches the chapter's 2.9 m "
                        "and 1.1 m of lift-off travel (an inference; the chapter does not say "
                        "where that mass is)."), id=f"{P}-ground-station-row",
                        style=SHOWN if texts["aircraft"] in ("heavy", "light") else HIDDEN),
                    _choice_feedback("ground_station"),
                    _custom_card(texts),
                    _design_card(texts),
                    html.Hr(className="my-2"),
                    _text_row("wind", texts["wind"], "m/s"),
                    _text_row("seed", texts["seed"], None),
                    _text_row("duration", texts["duration"], "s"),
                    html.Div(id=f"{P}-duration-hint", className="small text-muted"),
                    html.Div([
                        *_dropdown("controller", "Controller", texts["controller"],
                                   CONTROLLERS, "The landing controller of a full cycle: the "
                                   "chapter's, or gain-scheduled (with a go-around when the "
                                   "approach is off). The take-off uses the same controller in "
                                   "each."),
                        _choice_feedback("controller"),
                    ], id=f"{P}-controller-row",  # a take-off has no choice of controller
                        style=SHOWN if texts["mode"] == "flight" else HIDDEN),
                    _turbulence_card(texts),
                    *jui.run_and_download(P, run_id, "Download time series (CSV)"),
                    jsbsim_export.controls(P),
                ], class_name="py-2"), class_name="mb-2"),
                jui.view_link(P),
            ], lg=3),
            dbc.Col([
                html.Div(id=f"{P}-outcome"),
                html.Div(id=f"{P}-results-area", style=HIDDEN, children=[
                    dbc.Row([
                        dbc.Col(dcc.Graph(id=f"{P}-path", config=GRAPH_CONFIG,
                                          figure=empty_figure("no run yet", 420)), md=6,
                                id=f"{P}-path-col"),
                        dbc.Col(dcc.Graph(id=f"{P}-tension", config=GRAPH_CONFIG,
                                          figure=empty_figure("no run yet", 420)), md=6,
                                id=f"{P}-tension-col"),
                    ], class_name="g-2"),
                    _landing_section(),
                    html.H4("Analytic against simulated", className="mt-2"),
                    html.P([
                        "A preset or custom aircraft: Eq. (20.4) evaluated with the simulated "
                        "lift-off (its speed v*, its ground travel L, everything the slide motor "
                        "accelerates as M), beside the simulated peak power of the slide motor M2 "
                        "and the chapter's numbers for the heavy aircraft (Sect. 20.5). A sized "
                        "design: its own sizing equations (20.3, 20.4, 20.6, 20.7) beside the "
                        "simulation, and the sized plant. The Sizing page holds the presets "
                        "with the chapter's design inputs: ",
                        dcc.Link("heavy", href="/sizing?preset=table202-heavy"), ", ",
                        dcc.Link("light", href="/sizing?preset=table202-light"), "."],
                        className="small"),
                    html.Div(id=f"{P}-comparison"),
                    dcc.Graph(id=f"{P}-takeoff", config=GRAPH_CONFIG,
                              figure=empty_figure("no run yet", 300)),
                ]),
            ], lg=9),
        ]),
        dcc.Store(id=f"{P}-fill", data=fill),
        dcc.Store(id=f"{P}-query"),
        dcc.Store(id=f"{P}-query-sink"),
    ], fluid=True, class_name="py-3")


#: the inputs whose job-layer message the page rewrites in its own words (a design's and the
#: aircraft's messages are the page's already)
_OWN_WORDS = ("wind", "seed", "duration", *CUSTOM_FIELDS, *TURBULENCE, "disturbance",
              LAUNCH_LIMIT)


def check_view(values: dict[str, object], run_id: object) -> list:
    """The validation callback's body: invalid flags and messages, what is shown of the
    custom aircraft, the design, the turbulence, availability, link."""
    inputs = parse_inputs(values)
    errors = dict(inputs.errors)
    note, ready = "", inputs.valid
    if inputs.valid:
        bad_field, message = jui.kind_problem(inputs.kind, inputs.params)
        bad_field = input_of_field(bad_field)
        if bad_field in errors:
            shown = job_message(bad_field, inputs.texts.get(bad_field), message) \
                if bad_field in _OWN_WORDS else message
            errors[bad_field] = shown
            if bad_field in ("mass_kg", "wingspan_m") and "wing loading" in message:
                # both fields set m / S: the message goes where either can fix it
                errors["mass_kg"] = errors["wingspan_m"] = shown
            ready = False
        elif bad_field is not None:
            what = MODES.get(inputs.kind, inputs.kind)
            note = dbc.Alert([html.Strong(f"Not available yet: {what}. "),
                              f"The job layer says: {message}. ",
                              "The take-off and climb-out runs now."
                              if inputs.kind != "takeoff" else ""],
                             color="warning", class_name="py-2 small mb-1",
                             id=f"{P}-unavailable")
            ready = False
    query = encode_query(query_of(inputs.texts, jui.check_run_id(run_id)))
    custom = inputs.texts["aircraft"] == "custom"
    design = inputs.texts["aircraft"] == "design"
    flight = inputs.texts["mode"] == "flight"
    model = inputs.texts["disturbance"]
    geometry = custom_geometry_text(inputs.params.get("aircraft_params")) if custom else ""
    sizing_link = "/sizing" + encode_query({k[len(DESIGN_PREFIX):]: inputs.texts[k]
                                            for k in DESIGN_INPUTS
                                            if inputs.texts[k] != DEFAULTS[k]})
    preset = inputs.texts["aircraft"] in ("heavy", "light")
    turbulence = ""
    if flight and inputs.valid:
        turbulence = f"The flight's wind: {turbulence_text(inputs.params)}."
    hint = ("A full cycle ends by itself once it has landed; this is its time limit "
            f"(the cycle's own is {DURATION_DEFAULTS['flight']} s)." if flight else "")
    return [*[errors[k] is not None for k in TEXTS], *[errors[k] or "" for k in TEXTS],
            *[errors[k] or "" for k in CHOICES], errors.get("design") or "",
            SHOWN if design else HIDDEN, sizing_link, SHOWN if preset else HIDDEN,
            errors.get("disturbance") or "", SHOWN if flight else HIDDEN,
            SHOWN if flight else HIDDEN, *turbulence_styles(model),
            turbulence, *launch_limit_styles(inputs.texts["controller"]), hint, note,
            not ready, query, f"/simulate{query}",
            SHOWN if custom else HIDDEN, geometry]


#: what the validation callback writes, in the order of :func:`check_view`'s list
CHECK_OUTPUTS = [
    *[(cid(k), "invalid") for k in TEXTS],
    *[(f"{cid(k)}-feedback", "children") for k in TEXTS],
    *[(f"{cid(k)}-feedback", "children") for k in CHOICES],
    (f"{P}-design-feedback", "children"),
    (f"{P}-design", "style"),
    (f"{P}-design-sizing-link", "href"),
    (f"{P}-ground-station-row", "style"),
    (f"{P}-disturbance-feedback", "children"),
    (f"{P}-turbulence-card", "style"),
    (f"{P}-controller-row", "style"),
    (f"{P}-uniform", "style"),
    (f"{P}-dryden", "style"),
    (f"{P}-turbulence-text", "children"),
    (f"{P}-launch", "style"),
    (f"{P}-launch-note", "style"),
    (f"{P}-duration-hint", "children"),
    (f"{P}-availability", "children"),
    (f"{P}-run", "disabled"),
    (f"{P}-query", "data"),
    (f"{P}-link", "children"),
    (f"{P}-custom", "style"),
    (f"{P}-custom-geometry", "children"),
]


@callback(
    [Output(i, prop) for i, prop in CHECK_OUTPUTS],
    [Input(cid(k), "value") for k in INPUTS],
    Input(f"{P}-job", "data"),
)
def check(*args):
    return check_view(dict(zip(INPUTS, args[:-1], strict=True)), args[-1])


def follow_mode(mode, duration, run_id):
    """The mode-change callback's body: the simulated time becomes the new mode's default,
    except when the page has just reopened a run of that mode with its own duration (the run's
    inputs are written back together, and the mode's change calls this after them)."""
    run = jui.stored_run(run_id) if run_id else None
    out = duration_for_mode(mode, duration, run)
    return no_update if out is None else out


@callback(
    Output(cid("duration"), "value", allow_duplicate=True),
    Input(cid("mode"), "value"),
    State(cid("duration"), "value"),
    State(f"{P}-job", "data"),
    prevent_initial_call=True,
)
def mode_duration(mode, duration, run_id):
    return follow_mode(mode, duration, run_id)


@callback(
    [Output(f"{P}-{k}", "value", allow_duplicate=True) for k in CUSTOM_FIELDS],
    Input(f"{P}-custom-fill", "n_clicks"),
    State(f"{P}-base", "value"),
    prevent_initial_call=True,
)
def fill_custom(_n, base):
    """The chosen preset's values into the custom fields."""
    texts = preset_custom_texts(base)
    return [texts[k] for k in CUSTOM_FIELDS]


def choose_job(svc, n_clicks, values, ids, current, fill) -> list:
    """Submit on Run; on page load, the link's run or this tab's newest (``jui.choose_job``)."""
    return jui.choose_job(svc, n_clicks, values, ids, current, fill, parse_inputs=parse_inputs,
                          texts_of_params=texts_of_params, kinds=PAGE_KINDS,
                          inputs=INPUTS, noun="simulation")


choose, poll, cancel = jui.register_job_callbacks(P, INPUTS, choose_job,
                                                  component_id=cid)


def _cell(value: float) -> str:
    return "–" if not math.isfinite(value) else f"{value:.3g}"


def comparison_table(summary: dict, aircraft: str):
    frame = comparison_frame(summary, aircraft)
    head = html.Thead(html.Tr([html.Th("quantity"), html.Th("unit"),
                               html.Th("analytic (Eq. 20.4, simulated lift-off)"),
                               html.Th("simulated"), html.Th("chapter: analytic"),
                               html.Th("chapter: simulated")]))
    body = html.Tbody([html.Tr([html.Td(r.quantity), html.Td(r.unit),
                                *[html.Td(_cell(v), className="num") for v in
                                  (r.analytic, r.simulated, r.chapter_analytic,
                                   r.chapter_simulated)]])
                       for r in frame.itertuples()])
    return html.Div([
        dbc.Table([head, body], size="sm", striped=True, bordered=False, hover=True,
                  class_name="small mb-1", id=f"{P}-comparison-table"),
        html.P(eq20_4_inputs_text(summary) + (" The chapter has no numbers for a custom "
                                               "aircraft." if aircraft == "custom" else ""),
               className="small text-muted"),
    ])


def design_comparison_table(summary: dict):
    """The design's own equations beside the simulated take-off."""
    frame = design_comparison_frame(summary)
    note = onboard_power_note(summary)
    head = html.Thead(html.Tr([html.Th("quantity"), html.Th("unit"),
                               html.Th("design (sizing equations)"), html.Th("simulated"),
                               html.Th("simulated / design")]))
    body = html.Tbody([html.Tr([html.Td(r.quantity), html.Td(r.unit),
                                *[html.Td(_cell(v), className="num")
                                  for v in (r.design, r.simulated, r.ratio)]])
                       for r in frame.itertuples()])
    return html.Div([
        dbc.Table([head, body], size="sm", striped=True, bordered=False, hover=True,
                  class_name="small mb-1", id=f"{P}-design-comparison-table"),
        html.P("The sizing's P_g uses m + dm and the design's c_v; the simulated slide also "
               "accelerates the slide and the drum (Eq. 20.4 for the simulated plant beside "
               "it). The simulated climb follows the guidance's 7-deg climb-out at C_L 0.6 and "
               "accelerates from v*: its thrust and power are several times Eqs. (20.6)-(20.7)'s "
               "steady climb at v_c (the chapter saw five times).",
               className="small text-muted"),
        *([html.P(note, className="small text-warning", id=f"{P}-onboard-power-note")]
          if note else []),
    ])


def _power_button(params: dict):
    """'Power & yield of this design': what the flown design yields at a site."""
    href = design_power_link(params)
    if href is None:
        return ""
    return dbc.Button("Power & yield of this design", href=href, id=f"{P}-power-link",
                      size="sm", color="secondary", outline=True, class_name="mt-2")


def sized_plant_table(report: dict | None):
    rows = sized_plant_rows(report)
    if not rows:
        return ""
    body = html.Tbody([html.Tr([html.Td(g), html.Td(q), html.Td(u),
                                html.Td(_cell(v), className="num")]) for g, q, u, v in rows])
    return html.Div([
        html.H4("Sized plant", className="mt-2"),
        html.P("What the design flies with, from the scaling rules (each stated with its unit "
               "and reason in simulation/plant/scaling.py and docs/simulation.md).",
               className="small"),
        dbc.Table([html.Thead(html.Tr([html.Th("part"), html.Th("quantity"), html.Th("unit"),
                                       html.Th("value")])), body],
                  size="sm", striped=True, bordered=False, hover=True, class_name="small",
                  id=f"{P}-sized-plant-table"),
    ])


def _header(res, ts, summary, events=None) -> list:
    """The outcome line: what flew in which wind and for how long, and a full cycle's launch
    decision; for a full cycle that did not land, where it was when it ended (and, on a
    time-out, what to change; on a refused launch, the gust sigma measured and the limit)."""
    params = res.params
    outcome = summary.get("outcome", "?")
    times = np.asarray(ts.index if ts.index.name == "t_s" else ts.get("t_s", []), dtype=float)
    simulated = float(times[-1]) if times.size else math.nan
    limit = float(params.get("duration", 0) or 0)
    flight = res.kind == "flight"
    words = [html.Strong(f"Outcome: {outcome}"),
             f" · {aircraft_text(params)}, mean wind {params.get('wind', 0):g} m/s, "
             f"seed {params.get('seed')}"]
    if flight:
        launch = launch_limit_words(params.get("controller"), params.get(LAUNCH_LIMIT), summary)
        words.append(f", {CONTROLLERS.get(params.get('controller'), params.get('controller'))}"
                     f", turbulence: {turbulence_text(params)}, {launch}"
                     + (f"; {simulated:.1f} s simulated (limit {limit:g} s)"
                        if math.isfinite(simulated) else "; nothing simulated"))
    else:
        words.append(f", {limit:g} s simulated")
    if res.partial:
        words.append(" (cancelled: partial)")
    refused = launch_refused_text(events) if flight else ""
    if refused:
        words += [html.Br(), html.Span(refused, id=f"{P}-launch-refused")]
    elif flight and outcome != "landed":
        where = where_flight_ended(ts, summary, jui.rails_of_run(params, summary))
        more = ""
        if outcome == "timeout":
            own = float(DURATION_DEFAULTS["flight"])
            more = (f" Not landed within the {limit:g} s limit"
                    + (": a full cycle needs a few hundred seconds to fly its circuit and "
                       f"land; raise the simulated time (the cycle's own limit is {own:g} s)."
                       if limit < own else "."))
        words += [html.Br(), html.Span(where + more, id=f"{P}-where")]
    return words


def _metrics(summary, events, ts):
    """Every metric of the run, by group, in columns."""
    groups = outcome_groups(summary, events, ts)
    return html.Div([
        html.Div([html.Div(group, className="small fw-semibold"),
                  html.Ul([html.Li([f"{label}: ", html.Span(value, className="num")])
                           for label, value in rows], className="small mb-1 ps-3")],
                 className="metric-group", style={"breakInside": "avoid"})
        for group, rows in groups.items()
    ], className="columns-3 mb-2", id=f"{P}-metrics")


def results_view(svc, done: dict | None) -> list:
    """The results callback's body: outcome, path, tension, comparison, take-off figure,
    download button disabled, the results area's style (hidden until there is a result)."""
    empty = [no_update, no_update, "", no_update, True, HIDDEN]
    if not done:
        return [PLACEHOLDER, *empty]
    if not done.get("has_result"):
        return [dbc.Alert(f"Run {done['id']} {done['status']} without a result to show.",
                          color="secondary", class_name="py-2 small"), *empty]
    res = svc.result(done["id"], tables=["timeseries", "events"])
    ts = res.tables["timeseries"]
    if "t_s" in ts:
        ts = ts.set_index("t_s")
    events = events_of(res.tables.get("events"))
    shown = thin(ts)
    params = res.params
    summary = takeoff_summary(ts, res.summary, str(params.get("aircraft")),
                              params.get("aircraft_params"),
                              params.get("ground_station") or "table-20.2")
    outcome = summary.get("outcome", "?")
    colour = "success" if outcome in ("ok", "landed") else "warning"
    header = dbc.Alert(_header(res, ts, summary, events), color=colour,
                       class_name="py-2 mb-1", id=f"{P}-outcome-alert")
    if not len(ts):  # a refused launch: the outcome and its reason, no flight to draw
        return [html.Div([header, _metrics(summary, events, ts)]), *empty]
    until, title = None, "Take-off: positions, torques and thrust, powers"
    t_lo = liftoff_time(ts, summary)
    flight = res.kind == "flight"
    if flight and math.isfinite(t_lo):
        until = t_lo + TAKEOFF_WINDOW_S
        title = (f"Take-off (to {TAKEOFF_WINDOW_S:g} s after lift-off): positions, torques and "
                 "thrust, powers")
    waypoints = waypoints_of(summary)
    path = flight_figures.flight_path_figure(
        shown, waypoints if flight else waypoints_in_view(shown, waypoints),
        title="Flight path", rails_m=jui.rails_of_run(params, summary))
    # its box, its scale and its camera are the figure's (the same for a take-off and a full
    # cycle); the margins leave room for the axis titles
    path.update_layout(height=640 if flight else 460, margin=dict(l=10, r=10, t=90, b=10))
    # every row: the figure finds the winch's peak before it thins them
    takeoff = flight_figures.takeoff_figure(ts, until_s=until, title=title)
    # the legend below the time axis' title, whatever width the column has
    takeoff.update_layout(legend=dict(orientation="h", yanchor="top", y=-0.1),
                          margin=dict(b=120))
    design = params.get("aircraft") == "design"
    return [
        html.Div([header, _metrics(summary, events, ts)]),
        path,
        flight_figures.tension_figure(shown),
        html.Div([_power_button(params), design_comparison_table(summary),
                  sized_plant_table(summary.get("sized_plant"))]) if design
        else comparison_table(summary, str(params.get("aircraft"))),
        takeoff,
        False, SHOWN,
    ]


@callback(
    Output(f"{P}-outcome", "children"),
    Output(f"{P}-path", "figure"),
    Output(f"{P}-tension", "figure"),
    Output(f"{P}-comparison", "children"),
    Output(f"{P}-takeoff", "figure"),
    Output(f"{P}-download-button", "disabled"),
    Output(f"{P}-results-area", "style"),
    Input(f"{P}-done", "data"),
)
def results(done):
    return results_view(jui.service(), done)


def landing_view(svc, done: dict | None) -> list:
    """The landing callback's body: the landing section's style, the widths of the path's and
    the tension's columns (a full cycle's path spans the row; its tension is in the winch
    panel), then the top view, side view, approach, winch and catch figures."""
    keep = [no_update] * 5
    if not done or not done.get("has_result"):
        return [HIDDEN, 6, SHOWN, *keep]
    status = svc.status(done["id"])
    if status.get("kind") != "flight":
        return [HIDDEN, 6, SHOWN, *keep]
    res = svc.result(done["id"], tables=["timeseries", "events"])
    ts = res.tables["timeseries"]
    if not len(ts):  # a refused launch: no landing to draw
        return [HIDDEN, 6, SHOWN, *keep]
    if "t_s" in ts:
        ts = ts.set_index("t_s")
    events = events_of(res.tables.get("events"))
    summary, params = res.summary, res.params
    rails = jui.rails_of_run(params, summary)
    geo = cycle_geometry(params, summary)
    down = (summary.get("touchdown_x_m"), summary.get("touchdown_y_m"))
    down = tuple(float(v) for v in down) if all(isinstance(v, int | float) for v in down) \
        else None
    final = geo["final_distance_m"] if math.isfinite(geo["final_distance_m"]) else 60.0
    final = float(f"{final:.3g}")  # the window the figures name: "the last 204 m", not 203.681
    return [
        SHOWN, 12, HIDDEN,
        flight_figures.top_view_figure(ts, waypoints_of(summary), rails, touchdown_xy=down,
                                       final_m=final, title="Top view: ground track"),
        flight_figures.side_view_figure(ts, geo["aim_m"], geo["glide_angle_rad"],
                                        geo["pattern_altitude_m"], rails, final_m=final,
                                        title="Side view: height against X",
                                        flare=geo.get("flare")),
        flight_figures.approach_figure(ts, geo["aim_m"], geo["glide_angle_rad"],
                                       geo["pattern_altitude_m"], rails,
                                       max_sink_rate_ms=geo["max_sink_rate_ms"],
                                       flare=geo.get("flare"),
                                       title="Approach and final: height, speeds, sink rate, "
                                       "lateral offset, heading"),
        flight_figures.winch_figure(ts, events, geo["tension_setpoints_N"],
                                    title="Winch"),
        flight_figures.catch_figure(ts, events, rails,
                                    title="The catch"),
    ]


@callback(
    Output(f"{P}-landing", "style"),
    Output(f"{P}-path-col", "md"),
    Output(f"{P}-tension-col", "style"),
    Output(f"{P}-topview", "figure"),
    Output(f"{P}-sideview", "figure"),
    Output(f"{P}-approach", "figure"),
    Output(f"{P}-winch", "figure"),
    Output(f"{P}-catch", "figure"),
    Input(f"{P}-done", "data"),
)
def landing(done):
    return landing_view(jui.service(), done)


def download_payload(svc, done: dict | None):
    return jui.finished_table_download(
        svc, done, "timeseries", lambda res: timeseries_csv_name(res.kind, res.params, res.id),
        "run", "rows")


jui.register_download_callback(P, download_payload)


@callback(
    Output(f"{P}-jsbsim-download", "data"),
    Output(f"{P}-jsbsim-note", "children"),
    Input(f"{P}-jsbsim-button", "n_clicks"),
    [State(cid(k), "value") for k in INPUTS],
    prevent_initial_call=True,
)
def jsbsim_download(_n, *values):
    """The form's aircraft as a JSBSim aircraft folder (zip), or why not beside the button."""
    return jsbsim_export.simulate_download(dict(zip(INPUTS, values, strict=True)))


jui.register_url_sync(P)
