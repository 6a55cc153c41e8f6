"""Landing campaign page: Monte Carlo landings in the background; the stated turbulence; Table
20.3; Fig. 20.11; the landing envelope over several turbulence intensities; CSV."""

from __future__ import annotations

import dash
import dash_bootstrap_components as dbc
from dash import Input, Output, callback, dcc, html, no_update

from figures import envelope as envelope_figures
from figures import flight as flight_figures
from figures.common import empty_figure

from . import _jobs_ui as jui
from ._campaign_core import (
    AIRCRAFT,
    CONTROLLERS,
    DEFAULTS,
    DISTURBANCES,
    ENVELOPE_HINT,
    PAGE_KINDS,
    TURBULENCE_TEXTS,
    VIEW_DEFAULTS,
    chapter_only,
    csv_name,
    design_summary_text,
    differences_note,
    envelope_edge_lines,
    envelope_of_run,
    envelope_table_view,
    flights_frame,
    launch_refusals,
    outcome_headline,
    parse_inputs,
    parse_query,
    parse_threshold,
    parse_turbulence,
    query_of,
    run_figures_line,
    summary_frame,
    table_203,
    texts_of_params,
    turbulence_words,
)
from ._forms import (
    HIDDEN_STYLE,
    LAUNCH_CONTROLLERS,
    LAUNCH_LIMIT,
    SHOWN,
    UNIFORM_GUST_LABELS,
    encode_query,
    launch_limit_field,
    launch_limit_styles,
    launch_limit_words,
    text_row,
    turbulence_fields,
    turbulence_styles,
    wide_text_row,
)

dash.register_page(__name__, path="/campaign", name="Landing campaign", order=4,
                   title="Landing campaign · AWE take-off",
                   description="Monte Carlo landing campaigns against the chapter's Table 20.3")

P = "cmp"
TEXTS = ["winds", "flights", "seed"]
#: the turbulence model's numbers (gust amplitude and period; Dryden intensities)
TURBULENCE = list(TURBULENCE_TEXTS)
INPUTS = ["aircraft", "winds", "flights", "seed", "controller", "disturbance", *TURBULENCE,
          LAUNCH_LIMIT]
#: inputs of the view only (in the link, not the job's): the envelope's threshold
VIEW = list(VIEW_DEFAULTS)
#: from the link only: the test-only fake campaign's kind and sleep, and a sized design
HIDDEN = ["kind", "sleep_ms", "design"]
GRAPH_CONFIG = {"displaylogo": False}
LABELS = {
    "winds": ("wind speeds v_w [m/s]", "m/s", "Nominal winds along the rails, comma-separated "
              "(Table 20.3: 0, 2, 4, 6 m/s); each gets its flights."),
    "flights": ("flights per wind", None, "Flights per aircraft and wind, each with its own "
                "random wind (seeds derived from the master seed); the chapter flew 50. At "
                "most 2,000 flights per campaign."),
    "seed": ("master seed", None, "Every flight's seed is derived from this one, so a "
             "campaign re-run with the same inputs flies the same winds."),
    **UNIFORM_GUST_LABELS,
    "turbulence": ("Dryden intensities W20", "m/s or level", "MIL-F-8785C intensity by W20, "
                   "the wind at 20 ft: light (7.7 m/s), moderate (15.4 m/s), severe "
                   "(23.2 m/s), a value in m/s (0 to 40), or auto = max(v_w, 3 m/s). Several, "
                   "separated by commas (e.g. 0,light,moderate,severe), fly the same seeds at "
                   "each and draw the landing envelope."),
    "threshold": ("landing-success threshold", "%", "The landed share where the envelope "
                  "ends: its edge is the W20 where the landed share falls below this, "
                  "interpolated between the intensities flown. Redraws without running again."),
}


def _text_row(name, value):
    label, unit, tip = LABELS[name]
    return text_row(P, name, value, label, unit, tip, label_width=5)


def _wide_text_row(name, value):
    return wide_text_row(P, name, value, *LABELS[name])


def _choice_row(name: str, label: str, value: str, choices: dict[str, str], tip: str) -> list:
    """A labelled dropdown with its tooltip and its feedback line."""
    return [
        dbc.Label(label, id=f"{P}-label-{name}", class_name="field-label mb-0 mt-1"),
        dbc.Tooltip(tip, target=f"{P}-label-{name}"),
        dcc.Dropdown(id=f"{P}-{name}", value=value, clearable=False,
                     options=[{"label": t, "value": k} for k, t in choices.items()]),
        html.Div(id=f"{P}-{name}-feedback", className="small text-danger"),
    ]


def _turbulence_card(texts) -> html.Div:
    """The stated turbulence: model, and the chosen model's own inputs only; in words below."""
    model = texts["disturbance"]
    return html.Div([
        *_choice_row("disturbance", "Turbulence", model, DISTURBANCES,
                     "The random wind on top of the nominal wind v_w: the chapter's uniform "
                     "model (a new sample within ± the gust amplitude times v_w, at least "
                     "± 1 m/s, on each axis every gust period), MIL-F-8785C Dryden turbulence "
                     "at one or several intensities W20 (several: the landing envelope), or "
                     "none (the constant nominal wind)."),
        *turbulence_fields(P, texts, _text_row, _wide_text_row),
        # the launch decision reads the ground station's record of this wind
        launch_limit_field(P, texts[LAUNCH_LIMIT], texts["controller"]),
    ], id=f"{P}-turbulence-card")


def _envelope_section(texts) -> html.Div:
    """The landing envelope (shown for a campaign over several intensities) and its hint."""
    return html.Div([
        html.Div(id=f"{P}-envelope-hint", className="small text-muted mb-1"),
        html.Div([
            html.H4("Landing envelope: landing success against turbulence"),
            html.P("Per aircraft and Dryden intensity W20, over every wind flown: the share "
                   "landed on the rails with its Wilson 95 % interval, and how the other "
                   "flights ended. The edge is where the landed share falls below the "
                   "threshold.", className="small mb-1"),
            dbc.Row(dbc.Col(_text_row("threshold", texts["threshold"]), md=6, lg=5)),
            dcc.Graph(id=f"{P}-envelope", config=GRAPH_CONFIG,
                      figure=empty_figure("no envelope yet", 400)),
            html.Ul(id=f"{P}-envelope-edges", className="small mb-1 ps-3"),
            html.Div(id=f"{P}-envelope-table"),
        ], id=f"{P}-envelope-area", style=HIDDEN_STYLE, className="mb-2"),
    ])


def _run_design_texts(run_id: str) -> dict | None:
    """The sized design's field texts of the stored run ``run_id``, or None (no such run, or
    a campaign of the presets)."""
    status = jui.stored_run(run_id)
    if status is None:
        return None
    params = status.get("params") or {}
    if not isinstance(params.get("design"), dict):
        return None
    return texts_of_params(status.get("kind", "campaign"), params)["design"]


def _sizing_href(design_texts: dict) -> str:
    from ._forms import field_query

    return "/sizing" + encode_query(field_query(design_texts))


def layout(**query):
    """The page for a link (inputs, ``run=<id>``); cheap: results come from callbacks."""
    texts, run_id, notes = parse_query(query)
    # reopening a run by its id (and kind) alone: fill the inputs from the run's parameters
    fill = bool(run_id) and not (set(query) & (set(DEFAULTS) - {"kind"}))
    if fill:
        # the sized design is no input the job panel writes back: take it from the run here
        texts["design"] = _run_design_texts(run_id) or texts["design"]
    test_note = ([dbc.Alert(f"Test mode: this link runs the job layer's fake campaign "
                            f"(kind={texts['kind']}, {texts['sleep_ms']} ms a flight), not "
                            "the simulation.", color="info", class_name="py-2 small")]
                 if texts["kind"] != "campaign" else [])
    return dbc.Container([
        html.H2("Landing campaign"),
        html.P(
            "Many full cycles (take-off, low-tension pattern, landing on the rails) per aircraft "
            "and wind, each in its own random wind, flown in the background; summarised as the "
            "chapter's Table 20.3 (touch-down point X, Y and horizontal landing speed V) beside "
            "the printed values, and drawn on the rails' rectangle as in Fig. 20.11.",
            className="lead-sm"),
        html.Div([dbc.Alert(n, color="warning", class_name="py-2 small") for n in notes]
                 + test_note, id=f"{P}-link-notes"),
        dbc.Row([
            dbc.Col([
                dbc.Card(dbc.CardBody([
                    dbc.Label("Aircraft (Table 20.2, or a sized design)",
                              class_name="field-label mb-0"),
                    dbc.Checklist(id=f"{P}-aircraft", value=texts["aircraft"], inline=True,
                                  class_name="small",
                                  options=[{"label": t, "value": k}
                                           for k, t in AIRCRAFT.items()]),
                    html.Div(id=f"{P}-aircraft-feedback", className="small text-danger"),
                    html.Div(["The sized design: ",
                              html.Span(design_summary_text(texts["design"]),
                                        id=f"{P}-design-text"), " (",
                              dcc.Link("edit on the Sizing page", id=f"{P}-design-edit",
                                       href=_sizing_href(texts["design"])),
                              "; its ground station, rails and tether are sized for it). "
                              "A custom aircraft flies one take-off or full cycle on the ",
                              dcc.Link("Simulate", href="/simulate?aircraft=custom"), " page."],
                             className="small text-muted", id=f"{P}-presets-only"),
                    html.Hr(className="my-2"),
                    *[_text_row(n, texts[n]) for n in TEXTS],
                    *_choice_row("controller", "Landing controller", texts["controller"],
                                 CONTROLLERS, "The chapter's controller, or gain-scheduled "
                                 "(with a go-around when the approach is off)."),
                    _turbulence_card(texts),
                    html.Div(id=f"{P}-kind-feedback", className="small text-danger"),
                    html.Div(id=f"{P}-sleep_ms-feedback", className="small text-danger"),
                    *jui.run_and_download(P, run_id, "Download all flights (CSV)"),
                ], class_name="py-2"), class_name="mb-2"),
                jui.view_link(P),
            ], lg=3),
            dbc.Col([
                html.Div(id=f"{P}-outcome"),
                _envelope_section(texts),
                html.H4("Table 20.3: ours beside the chapter's"),
                html.P("Mean and standard deviation over the flights that touched down (on or "
                       "off the rails); the chapter's value after each of ours ('ch.'). Its "
                       "failures are stalls; ours count stall, crash, tether break and "
                       "timeout.", className="small"),
                html.Div(id=f"{P}-table"),
                differences_note(P),
                html.Div(dcc.Graph(id=f"{P}-touchdown", config=GRAPH_CONFIG,
                                   figure=empty_figure("no campaign yet", 360)),
                         id=f"{P}-touchdown-area", style={"display": "none"}),
            ], lg=9),
        ]),
        dcc.Store(id=f"{P}-kind", data=texts["kind"]),
        dcc.Store(id=f"{P}-design", data=texts["design"]),
        dcc.Store(id=f"{P}-sleep_ms", data=texts["sleep_ms"]),
        dcc.Store(id=f"{P}-fill", data=fill),
        dcc.Store(id=f"{P}-query"),
        dcc.Store(id=f"{P}-query-sink"),
    ], fluid=True, class_name="py-3")


ALL = INPUTS + HIDDEN + VIEW
#: the text inputs with an invalid flag, and every input with a message beside it
FLAGGED = TEXTS + TURBULENCE + [LAUNCH_LIMIT] + VIEW
FEEDBACK = FLAGGED + ["aircraft", "controller", "disturbance", "kind", "sleep_ms"]


def _turbulence_line(texts: dict) -> str:
    """The chosen turbulence in words under its inputs ('' while one of them is wrong)."""
    errors: dict = {}
    params = parse_turbulence(texts, errors, many=True)
    if any(errors.values()):
        return ""
    words = turbulence_words(params)
    return f"The campaign's random wind: {words}." if words else ""


def check_view(values: dict[str, object], run_id: object) -> list:
    """The validation callback's body: invalid flags, messages, what is shown of the
    turbulence and of the launch decision, availability, link (the last four in that
    order)."""
    inputs = parse_inputs(values)
    errors = dict(inputs.errors)
    threshold = values.get("threshold", VIEW_DEFAULTS["threshold"])
    errors["threshold"] = parse_threshold(threshold)[1]
    note, ready = "", inputs.valid
    if inputs.valid:
        bad_field, message = jui.kind_problem(inputs.kind, inputs.params)
        bad_field = {"wind": "winds"}.get(bad_field, bad_field)
        if bad_field in errors and bad_field != "kind":
            errors[bad_field] = message
            ready = False
        elif bad_field is not None:
            note = dbc.Alert([html.Strong("Landing campaigns are not available yet. "),
                              f"The job layer says: {message}. The full-cycle simulation "
                              "(simulation.campaign.flight_row) is being built; once it is merged "
                              "this button runs the campaign."],
                             color="warning", class_name="py-2 small mb-1",
                             id=f"{P}-unavailable")
            ready = False
    query = encode_query(query_of({**inputs.texts, "threshold": threshold},
                                  jui.check_run_id(run_id)))
    model = inputs.texts["disturbance"]
    return [*[errors[k] is not None for k in FLAGGED], *[errors[k] or "" for k in FEEDBACK],
            *turbulence_styles(model), _turbulence_line(inputs.texts),
            *launch_limit_styles(inputs.texts["controller"]), note, not ready, query,
            f"/campaign{query}"]


@callback(
    [Output(f"{P}-{k}", "invalid") for k in FLAGGED],
    [Output(f"{P}-{k}-feedback", "children") for k in FEEDBACK],
    Output(f"{P}-uniform", "style"),
    Output(f"{P}-dryden", "style"),
    Output(f"{P}-turbulence-text", "children"),
    Output(f"{P}-launch", "style"),
    Output(f"{P}-launch-note", "style"),
    Output(f"{P}-availability", "children"),
    Output(f"{P}-run", "disabled"),
    Output(f"{P}-query", "data"),
    Output(f"{P}-link", "children"),
    [Input(f"{P}-{k}", "value") for k in INPUTS],
    [Input(f"{P}-{k}", "data") for k in HIDDEN],
    [Input(f"{P}-{k}", "value") for k in VIEW],
    Input(f"{P}-job", "data"),
)
def check(*args):
    return check_view(dict(zip(ALL, args[:-1], strict=True)), args[-1])


def choose_job(svc, n_clicks, values, ids, current, fill) -> list:
    """Submit on Run; on page load, the link's run or this tab's newest (``jui.choose_job``)."""
    return jui.choose_job(svc, n_clicks, values, ids, current, fill, parse_inputs=parse_inputs,
                          texts_of_params=texts_of_params, kinds=PAGE_KINDS, inputs=INPUTS,
                          noun="campaign")


choose, poll, cancel = jui.register_job_callbacks(P, INPUTS, choose_job, hidden=HIDDEN)


def results_view(svc, done: dict | None) -> list:
    """The results callback's body: outcome, Table 20.3 comparison, touch-down figure,
    download button disabled, the figure's area style, the run's own figures beneath the
    reasons why ours differs."""
    empty = [html.Div([html.P("No finished campaign yet: the chapter's values alone.",
                              className="small text-muted mb-1"),
                       table_203(chapter_only(), f"{P}-table-chapter")]),
             no_update, True, {"display": "none"}, ""]
    if not done:
        return ["", *empty]
    if not done.get("has_result"):
        return [dbc.Alert(f"Run {done['id']} {done['status']} without flights to show.",
                          color="secondary", class_name="py-2 small"), *empty]
    res = svc.result(done["id"], tables=["flights"])
    flights = flights_frame(res.tables["flights"])
    summary = summary_frame(flights)
    counts = flights["outcome"].value_counts().to_dict() if len(flights) else {}
    planned = res.summary.get("flights_planned", len(flights))
    headline, others = outcome_headline(flights, planned, res.partial)
    turbulence = turbulence_words(res.params)
    launch = ""
    if res.kind == "campaign":  # the launch decision flown, and what it refused
        controller = res.params.get("controller")
        words = launch_limit_words(controller, res.params.get(LAUNCH_LIMIT), res.summary)
        launch = words[0].upper() + words[1:]
        refused = launch_refusals(flights) if controller in LAUNCH_CONTROLLERS else 0
        if refused:
            launch += (f"; {refused} of {len(flights)} launches refused (the ground station's "
                       "wind record had a gust sigma above the limit: those flights stayed on "
                       "the rails and count as aborted)")
        elif controller in LAUNCH_CONTROLLERS and len(flights):
            launch += "; no launch refused"
        launch += "."
    header = dbc.Alert([
        html.Strong(headline + "."), *([" ", others] if others else []),
        *([html.Div(f"Turbulence: {turbulence}.", className="small",
                    id=f"{P}-turbulence-stated")] if turbulence and res.kind == "campaign"
          else []),
        *([html.Div(launch, className="small", id=f"{P}-launch-stated")] if launch else []),
    ], color="success" if counts.get("landed", 0) == len(flights) and not res.partial
        else "warning", class_name="py-2 mb-1",
        id=f"{P}-outcome-alert")
    fig = (flight_figures.touchdown_figure(flights, title="Fig. 20.11: touch-down points on "
                                           "the rails (○ on the rails, × off)",
                                           rails_m=jui.rails_of_run(res.params, res.summary))
           if len(flights) else empty_figure("no flights finished", 360))
    return [header, table_203(summary, f"{P}-table-203"), fig, False, {},
            run_figures_line(summary)]


@callback(
    Output(f"{P}-outcome", "children"),
    Output(f"{P}-table", "children"),
    Output(f"{P}-touchdown", "figure"),
    Output(f"{P}-download-button", "disabled"),
    Output(f"{P}-touchdown-area", "style"),
    Output(f"{P}-differences-run", "children"),
    Input(f"{P}-done", "data"),
)
def results(done):
    return results_view(jui.service(), done)


def envelope_view(svc, done: dict | None, threshold_text: object) -> list:
    """The envelope callback's body: the area's style, the hint for a campaign of one
    intensity, the figure, the edges in words and the table. The edge is drawn at the
    threshold typed (at the job's own, 98 %, while the typed one is not valid: its message
    stands beside it)."""
    hidden = [HIDDEN_STYLE, "", no_update, [], ""]
    if not done or not done.get("has_result"):
        return hidden
    res = svc.result(done["id"], tables=[])
    if res.kind != "campaign":
        return hidden
    table = envelope_of_run(res.params, res.summary,
                            lambda: svc.result(done["id"], tables=["flights"]).tables["flights"])
    if table is None or not len(table):
        return [HIDDEN_STYLE, ENVELOPE_HINT, no_update, [], ""]
    from simulation.envelope import envelope_edges

    threshold, bad = parse_threshold(threshold_text)
    if bad:
        threshold = float(res.summary.get("envelope_threshold", 0.98))
    edges = envelope_edges(table, threshold)
    title = (f"Landing envelope, {res.summary.get('flights', len(table))} flights: the edge "
             f"where landed < {100 * threshold:g} %"
             + (" (the job's threshold: the one typed is not valid)" if bad else ""))
    fig = envelope_figures.envelope_figure(table, edges, threshold, title=title)
    return [SHOWN, "", fig, [html.Li(line) for line in envelope_edge_lines(table, edges,
                                                                            threshold)],
            envelope_table_view(table, f"{P}-envelope-tbl")]


@callback(
    Output(f"{P}-envelope-area", "style"),
    Output(f"{P}-envelope-hint", "children"),
    Output(f"{P}-envelope", "figure"),
    Output(f"{P}-envelope-edges", "children"),
    Output(f"{P}-envelope-table", "children"),
    Input(f"{P}-done", "data"),
    Input(f"{P}-threshold", "value"),
)
def envelope(done, threshold):
    return envelope_view(jui.service(), done, threshold)


def download_payload(svc, done: dict | None):
    return jui.finished_table_download(svc, done, "flights",
                                       lambda res: csv_name(res.kind, res.id), "campaign",
                                       "flights")


jui.register_download_callback(P, download_payload)


jui.register_url_sync(P)
