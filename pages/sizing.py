"""Sizing page: every input of Eqs. (20.1)-(20.8) editable, results live, Table 20.1 beside ours."""

from __future__ import annotations

import math

import dash
import dash_bootstrap_components as dbc
from dash import Input, Output, State, callback, clientside_callback, dcc, html, no_update

from figures import sizing as sizing_figures
from figures.common import empty_figure
from sizing.compare import QUANTITY_UNITS, table201_comparison
from sizing.model import DM_DEPENDENT

from . import _jsbsim_export as jsbsim_export
from ._forms import (
    FIELDS,
    PRESET_NOTES,
    PRESETS,
    field_group_cards,
    parse_query_fields,
    preset_texts,
)
from ._sizing_core import GROUND_POWER_FORMS, RESULT_ROWS, SizingView, sizing_view

dash.register_page(__name__, path="/sizing", name="Sizing", order=1,
                   title="Sizing · AWE take-off",
                   description="Analytical sizing of the linear take-off, Eqs. (20.1)-(20.8)")

P = "sz"  # id prefix of this page's fields
FIELD_NAMES = list(FIELDS)

FORM_HELP = (
    "The chapter prints Eq. (20.4) twice, and the two forms disagree: expanded, its drag term "
    "is ρ C_D,eq A v*³, twice the product v* F_D with F_D = ½ ρ C_D,eq A v*². Table 20.1 was "
    "computed with the expanded form, so that is the default; the factored form is the "
    "physically plain product v* (F_g + F_D + F_v)."
)


def _link_notes(notes: list[str]):
    return [dbc.Alert(n, color="warning", class_name="py-2 small") for n in notes]


def layout(**query):
    """The page for a link's query (``preset``, any field name, ``form``); cheap: no sizing."""
    texts, preset_error = parse_query_fields(query)
    form, form_error = query.get("form", "expanded"), None
    if form not in GROUND_POWER_FORMS:
        form_error = (f"form={form!r} in the link is not allowed: must be 'expanded' or "
                      "'factored'; the expanded form is used")
        form = "expanded"
    unknown = sorted(set(query) - set(FIELDS) - {"preset", "form"})
    notes = ["Ignored unknown parameters in the link: " + ", ".join(unknown)] if unknown else []
    return dbc.Container([
        html.H2("Sizing the take-off"),
        html.P([
            "Eqs. (20.1)-(20.8) of the chapter for one design: change any input and the "
            "results follow. Hover an input's name for its symbol and the equations it enters. "
            "The battery and motor densities are ", html.Strong("assumptions"),
            " (the chapter does not print them); with 150 Wh/kg and 2.8 kW/kg the equations "
            "reproduce Table 20.1.",
        ], className="lead-sm"),
        html.Div(_link_notes(notes), id=f"{P}-link-notes"),
        dbc.Row([
            dbc.Col([
                dbc.Row([
                    dbc.Label("Preset", html_for=f"{P}-preset", width=3),
                    dbc.Col(dcc.Dropdown(
                        id=f"{P}-preset", placeholder="Load a preset…", clearable=False,
                        options=[{"label": label, "value": key}
                                 for key, (label, _) in PRESETS.items()],
                        value=query.get("preset") if query.get("preset") in PRESETS else None,
                    ), width=9),
                ], class_name="mb-1 align-items-center"),
                html.Div(preset_error, id=f"{P}-preset-feedback", className="small text-danger"),
                html.Div(id=f"{P}-preset-status", className="small text-muted mb-2"),
                dbc.Card([
                    dbc.CardHeader("Eq. (20.4): which printed form", class_name="py-1 small "
                                   "fw-semibold"),
                    dbc.CardBody([
                        dbc.RadioItems(
                            id=f"{P}-form", value=form,
                            options=[{"label": t, "value": k}
                                     for k, t in GROUND_POWER_FORMS.items()],
                            class_name="small"),
                        html.Div(form_error, id=f"{P}-form-feedback",
                                 className="small text-danger"),
                        html.P(FORM_HELP, className="small text-muted mb-0 mt-1"),
                    ], class_name="py-2"),
                ], class_name="mb-2"),
                *field_group_cards(P, texts),
            ], lg=5),
            dbc.Col([
                html.Div(id=f"{P}-notice"),
                dbc.Card([
                    dbc.CardHeader("Results", class_name="py-1 fw-semibold"),
                    # sized on load by the callback: a spinner until it answers
                    dbc.CardBody(dcc.Loading(html.Div(
                        html.Span([dbc.Spinner(size="sm", spinner_class_name="me-2"),
                                   "Sizing the design…"], className="small text-muted",
                                  id=f"{P}-results-pending"),
                        id=f"{P}-results"), delay_show=200, type="circle"),
                        class_name="py-2"),
                ], class_name="mb-2"),
                dcc.Graph(id=f"{P}-terms", config={"displayModeBar": False},
                          figure=empty_figure("")),
                html.Div([
                    dbc.Button("Simulate this design: take-off", id=f"{P}-simulate-takeoff",
                               href="/simulate?aircraft=design", color="primary", size="sm",
                               class_name="me-2"),
                    dbc.Button("full cycle", id=f"{P}-simulate-flight",
                               href="/simulate?mode=flight&aircraft=design",
                               color="outline-primary", size="sm", class_name="me-2"),
                    dbc.Button("landing campaign", id=f"{P}-simulate-campaign",
                               href="/campaign?aircraft=design", color="outline-primary",
                               size="sm", class_name="me-2"),
                    dbc.Button("Power & yield", id=f"{P}-power", href="/power",
                               color="outline-success", size="sm"),
                    html.Div(id=f"{P}-simulate-note", className="small text-muted mt-1"),
                ], className="mt-2", id=f"{P}-simulate"),
                jsbsim_export.controls(P),
                html.Div([
                    html.Span("Link to this design: ", className="small"),
                    html.Code(id=f"{P}-link", className="small"),
                    dcc.Clipboard(target_id=f"{P}-link", title="copy the link",
                                  style={"display": "inline-block", "marginLeft": "0.5em"}),
                ], className="mt-2"),
            ], lg=7),
        ]),
        html.Hr(),
        html.H3("Table 20.1: the chapter's three aircraft, ours beside the printed values"),
        html.P(
            "Shared inputs: AR = 10, w_l = 15 kg/m², C_L = 1, C_D,eq = 0.1, v_c = 1 m/s, "
            "η = 0.7, L = 12 m, h = 100 m, v_w = 15 m/s; c_v = 0.1, 0.3 and 1 kg/s. The chapter "
            "rounds to whole units and computes v* with m alone (the row 'v* (with m + dm)' is "
            "ours only). Every value rounds to the printed one except the 5 m wing's added mass "
            "(about 1.2 kg against 2 kg, set by the battery and motor densities the chapter "
            "does not state) and a 1 m² rounding of A_g. The table follows the Eq. (20.4) form "
            "chosen above.", className="small"),
        html.Div(id=f"{P}-table201"),
        dcc.Graph(id=f"{P}-table201-figure", config={"displayModeBar": False},
                  figure=empty_figure("")),
        dcc.Store(id=f"{P}-query"),
        dcc.Store(id=f"{P}-query-sink"),
    ], fluid=True, class_name="py-3")


def simulate_links(texts: dict[str, object]) -> list:
    """The 'Simulate this design' links (take-off, full cycle, landing campaign) for the
    fields' texts, disabled with the reason while the design is invalid or infeasible."""
    from ._campaign_core import design_campaign_link
    from ._simulate_core import design_link, design_problem

    view = sizing_view(texts)
    if not view.valid:
        why = "Fix the marked inputs to simulate this design."
    elif not view.feasible:
        why = "An infeasible design cannot be simulated."
    else:
        problem = design_problem(texts)
        why = f"This design cannot be simulated: {problem}" if problem else None
    if why:
        return ["/simulate", "/simulate", "/campaign", True, True, True, why]
    return [design_link(texts), design_link(texts, "flight"), design_campaign_link(texts),
            False, False, False,
            "Flies this design with a ground station, rails and tether sized for it, in the "
            "background (the sized plant is shown with the result)."]


@callback(
    Output(f"{P}-simulate-takeoff", "href"),
    Output(f"{P}-simulate-flight", "href"),
    Output(f"{P}-simulate-campaign", "href"),
    Output(f"{P}-simulate-takeoff", "disabled"),
    Output(f"{P}-simulate-flight", "disabled"),
    Output(f"{P}-simulate-campaign", "disabled"),
    Output(f"{P}-simulate-note", "children"),
    [Input(f"{P}-{n}", "value") for n in FIELD_NAMES],
)
def simulate_links_callback(*values):
    return simulate_links(dict(zip(FIELD_NAMES, values, strict=True)))


@callback(
    Output(f"{P}-jsbsim-download", "data"),
    Output(f"{P}-jsbsim-note", "children"),
    Input(f"{P}-jsbsim-button", "n_clicks"),
    [State(f"{P}-{n}", "value") for n in FIELD_NAMES],
    prevent_initial_call=True,
)
def jsbsim_download(_n, *values):
    """The design as a JSBSim aircraft folder (zip), or why not beside the button."""
    return jsbsim_export.sizing_download(dict(zip(FIELD_NAMES, values, strict=True)))


@callback(
    Output(f"{P}-power", "href"),
    Output(f"{P}-power", "disabled"),
    [Input(f"{P}-{n}", "value") for n in FIELD_NAMES],
)
def power_link_callback(*values):
    """The 'Power & yield' link of the design (disabled while invalid or infeasible)."""
    from ._power_core import power_button

    return power_button(dict(zip(FIELD_NAMES, values, strict=True)))


@callback(
    [Output(f"{P}-{n}", "value") for n in FIELD_NAMES],
    Input(f"{P}-preset", "value"),
    prevent_initial_call=True,
)
def apply_preset(preset):
    """Fill every field from the chosen preset."""
    if preset not in PRESETS:
        return [no_update] * len(FIELD_NAMES)
    texts = preset_texts(preset)
    return [texts[n] for n in FIELD_NAMES]


def results_table(view: SizingView):
    """The results as a table; infeasible outputs in words, never NaN."""
    rows = []
    for name, (label, symbol, unit, scale, eq) in RESULT_ROWS.items():
        value = view.outputs[name]
        if name in DM_DEPENDENT and (not view.feasible or math.isnan(value)):
            shown = html.Em("infeasible", className="text-danger")
        else:
            shown = f"{value * scale:.4g}"
        rows.append(html.Tr([html.Td(label), html.Td(symbol, className="symbol"),
                             html.Td(shown, className="text-end num"), html.Td(unit),
                             html.Td(eq, className="text-muted small")]))
    head = html.Thead(html.Tr([html.Th("output"), html.Th("symbol"), html.Th("value"),
                               html.Th("unit"), html.Th("from")]))
    parts = [dbc.Table([head, html.Tbody(rows)], size="sm", hover=True, class_name="mb-1",
                       id=f"{P}-results-table")]
    if not view.feasible:
        parts.insert(0, dbc.Alert([html.Strong("Infeasible design. "), view.explanation],
                                  color="danger", id=f"{P}-infeasible", class_name="small"))
    return parts


def update_view(texts: dict[str, object], form: str, initial: bool):
    """The body of the results callback, without Dash: returns the callback's outputs."""
    view = sizing_view(texts, form)
    invalid = [view.errors[n] is not None for n in FIELD_NAMES]
    feedback = [view.errors[n] or "" for n in FIELD_NAMES]
    link = f"/sizing{view.query}"
    if not view.valid:
        bad = ", ".join(FIELDS[n].symbol for n in FIELD_NAMES if view.errors[n])
        if initial:
            notice = dbc.Alert(f"No results yet: fix the marked input(s) ({bad}).",
                               color="warning", id=f"{P}-notice-alert", class_name="py-2")
        else:
            notice = dbc.Alert(f"The marked input(s) ({bad}) are not valid; the results "
                               "below are for the last valid inputs.", color="warning",
                               id=f"{P}-notice-alert", class_name="py-2")
        results = html.Em("No results for invalid inputs.") if initial else no_update
        terms = empty_figure("fix the marked inputs", height=120) if initial \
            else no_update
        return invalid, feedback, results, terms, notice, view.query, link, no_update
    results = results_table(view)
    if view.feasible:
        terms = sizing_figures.ground_power_breakdown_figure(view.ground_power_terms_W, form)
    else:
        terms = empty_figure("infeasible design: no take-off power to break down",
                             height=120)
    if view.preset:
        status = f"Inputs equal the preset '{PRESETS[view.preset][0]}'."
        if view.preset in PRESET_NOTES:
            status += " " + PRESET_NOTES[view.preset]
    else:
        status = "Custom inputs."
    return invalid, feedback, results, terms, None, view.query, link, status


@callback(
    [Output(f"{P}-{n}", "invalid") for n in FIELD_NAMES],
    [Output(f"{P}-{n}-feedback", "children") for n in FIELD_NAMES],
    Output(f"{P}-results", "children"),
    Output(f"{P}-terms", "figure"),
    Output(f"{P}-notice", "children"),
    Output(f"{P}-query", "data"),
    Output(f"{P}-link", "children"),
    Output(f"{P}-preset-status", "children"),
    [Input(f"{P}-{n}", "value") for n in FIELD_NAMES],
    Input(f"{P}-form", "value"),
)
def update_results(*args):
    texts = dict(zip(FIELD_NAMES, args[:-1], strict=True))
    invalid, feedback, *rest = update_view(texts, args[-1], dash.ctx.triggered_id is None)
    return [*invalid, *feedback, *rest]


@callback(
    Output(f"{P}-table201", "children"),
    Output(f"{P}-table201-figure", "figure"),
    Input(f"{P}-form", "value"),
)
def update_table201(form):
    comparison = table201_comparison(form if form in GROUND_POWER_FORMS else "expanded")
    return (table201_component(comparison),
            sizing_figures.table201_figure(comparison, QUANTITY_UNITS))


def table201_component(comparison):
    rows = sizing_figures.table201_rows(comparison, QUANTITY_UNITS)
    aircraft = list(dict.fromkeys(comparison["aircraft"]))
    head = html.Thead([
        html.Tr([html.Th("quantity", rowSpan=2)]
                + [html.Th(a, colSpan=3, className="text-center") for a in aircraft]),
        html.Tr([html.Th(t, className="text-end") for _ in aircraft
                 for t in ("ours", "chapter", "diff")]),
    ])
    body = html.Tbody([
        html.Tr([html.Td(r["quantity"])] + [
            html.Td(r.get(f"{a}|{k}", ""), className="text-end num"
                    + (" text-muted" if k == "diff" else ""))
            for a in aircraft for k in ("ours", "chapter", "diff")])
        for r in rows])
    return dbc.Table([head, body], size="sm", bordered=True, hover=True, responsive=True,
                     id=f"{P}-table201-table", class_name="small")


# keep the address bar in step with the inputs, without reloading or re-rendering the page
clientside_callback(
    """
    function(query) {
        if (query === undefined || query === null) { return window.dash_clientside.no_update; }
        const url = window.location.pathname + query;
        window.aweUrlSync = {path: window.location.pathname, query: query};
        if (window.location.pathname + window.location.search !== url) {
            window.history.replaceState(window.history.state, "", url);
        }
        return window.dash_clientside.no_update;
    }
    """,
    Output(f"{P}-query-sink", "data"),
    Input(f"{P}-query", "data"),
)
