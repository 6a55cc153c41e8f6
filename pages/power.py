"""Power & yield page: a sized design's pumping-cycle power curve and its year at a site."""

from __future__ import annotations

import dash
import dash_bootstrap_components as dbc
from dash import Input, Output, State, callback, dash_table, dcc, html, no_update

from figures.common import empty_figure

from . import _jobs_ui as jui
from ._forms import text_row
from ._power_core import (
    DEFAULT_SITE_WORDS,
    INPUTS,
    LANDING_GROUND_HEIGHT_M,
    RETRACTIONS,
    TABLE_COLUMNS,
    TEXT_INPUTS,
    PowerView,
    curve_download,
    parse_query,
    power_view,
)

dash.register_page(__name__, path="/power", name="Power & yield", order=5.5,
                   title="Power & yield · AWE take-off",
                   description="A sized design's pumping-cycle power curve and annual energy "
                               "at a site")

P = "pw"  # id prefix of this page's fields
INPUT_NAMES = list(INPUTS)
GRAPHS = ("curve", "distribution", "budget")

TIPS = {
    "weibull": ("The site's wind speed distribution at 100 m: a Weibull scale A [m/s] and "
                "shape k [-], e.g. 8.5,2. A in (0, 50] m/s, k in [1, 10]."),
    "turbulence": ("The turbulence of each wind bin, which the launch decision reads: auto "
                   "(W20 = max(wind at 20 ft, 3 m/s), the simulation's default), a MIL-F-8785C "
                   "level (light, moderate, severe), a W20 in m/s within [0, 40], or ti:X (a "
                   "turbulence intensity X within [0, 1])."),
    "landing": ("The landed shares a landing campaign of this design measured, as "
                f"WIND:SHARE pairs: the ground wind at {LANDING_GROUND_HEIGHT_M:g} m [m/s] and "
                "the share of flights landed [0-1], e.g. 0:1,6:0.95. Linear between the winds "
                "given, never beyond them. Empty: not simulated (no landing loss counted)."),
}
HELP = {
    "weibull": f"Default 8.5,2: {DEFAULT_SITE_WORDS} (mean wind 7.5 m/s).",
    "turbulence": "auto, light, moderate, severe, a W20 [m/s], or ti:X.",
    "landing": "WIND:SHARE,... at the ground (10 m), e.g. 0:1,6:0.95; empty: not simulated.",
}
LABELS = {"weibull": "Site: Weibull A,k at 100 m", "turbulence": "Turbulence per wind bin",
          "landing": "Landed shares measured"}


def _text_input(name: str, text: str):
    return html.Div([
        text_row(P, name, text, LABELS[name], None, TIPS[name],
                 placeholder="not simulated" if name == "landing" else None),
        html.Div(HELP[name], className="small text-muted mb-2"),
    ])


def layout(**query):
    """The page for a link's query (the inputs and the design's ``design.<name>`` keys);
    cheap: the curve is computed by the callback."""
    texts, design_texts, notes = parse_query(query)
    return dbc.Container([
        html.H2("Power & yield"),
        html.P([
            "What a sized design yields flying pumping cycles, beyond the chapter: its power "
            "curve by the quasi-steady model of van der Vlugt et al. (2019), written for a "
            "rigid wing, and its year at a site: the curve over the site's wind distribution, "
            "less the launches its launch decision refuses, the landings that fail and the "
            "take-offs' and landings' own energy (", html.Code("python -m power yield"),
            " computes the same).",
        ], className="lead-sm"),
        html.Div([dbc.Alert(n, color="warning", class_name="py-2 small") for n in notes],
                 id=f"{P}-link-notes"),
        dbc.Row([
            dbc.Col([
                dbc.Card([
                    dbc.CardHeader("Site and operation", class_name="py-1 small fw-semibold"),
                    dbc.CardBody([
                        _text_input("weibull", texts["weibull"]),
                        dbc.Label("Retraction", html_for=f"{P}-retraction",
                                  class_name="field-label mb-0"),
                        dbc.RadioItems(id=f"{P}-retraction", value=texts["retraction"],
                                       options=[{"label": t, "value": k}
                                                for k, t in RETRACTIONS.items()],
                                       class_name="small"),
                        html.Div(id=f"{P}-retraction-feedback",
                                 className="small text-danger mb-2"),
                        _text_input("turbulence", texts["turbulence"]),
                        _text_input("landing", texts["landing"]),
                        html.Div(id=f"{P}-site-text", className="small text-muted"),
                    ], class_name="py-2"),
                ], class_name="mb-2"),
                dbc.Card([
                    dbc.CardHeader("The design", class_name="py-1 small fw-semibold"),
                    dbc.CardBody(html.Div(id=f"{P}-design-summary"), class_name="py-2"),
                ], class_name="mb-2"),
            ], lg=4),
            dbc.Col([
                html.Div(id=f"{P}-notice"),
                html.Div(id=f"{P}-cards"),
                html.Div(id=f"{P}-landing-note"),
                *[dcc.Graph(id=f"{P}-{g}", config={"displayModeBar": False},
                            figure=empty_figure("")) for g in GRAPHS],
            ], lg=8),
        ]),
        html.Hr(),
        html.H3("The power curve, wind by wind"),
        html.P("The optimised cycle at each wind of the curve (the controls of most mean "
               "power within the limits); a wind without a steady cycle says why. The CSV "
               "holds every column of the curve, SI units in the column names.",
               className="small"),
        html.Div([
            dbc.Button("Download the power curve (CSV)", id=f"{P}-download-button",
                       color="primary", size="sm", disabled=True),
            html.Span(id=f"{P}-download-status", className="small text-muted ms-2"),
            dcc.Download(id=f"{P}-download"),
        ], className="mb-2"),
        html.Div(id=f"{P}-table"),
        dcc.Store(id=f"{P}-design", data=design_texts),
        dcc.Store(id=f"{P}-query"),
        dcc.Store(id=f"{P}-query-sink"),
    ], fluid=True, class_name="py-3")


def _card(key: str, label: str, value: str, note: str):
    return dbc.Col(dbc.Card(dbc.CardBody([
        html.Div(label, className="small text-muted"),
        html.Div(value, className="fs-4 fw-semibold num", id=f"{P}-card-{key}"),
        html.Div(note, className="small text-muted"),
    ], class_name="py-2"), class_name="h-100"), md=4, class_name="mb-2")


def design_summary(view: PowerView):
    """The design, its limits with their rules, and its link back to the Sizing page."""
    back = html.Div(dcc.Link("Change the design on the Sizing page", href=view.sizing_link),
                    className="small mt-1")
    if view.design_errors:
        return [*[dbc.Alert(m, color="danger", class_name="py-2 small mb-1")
                  for m in view.design_errors], back]
    if not view.design:
        return back
    rows = [html.Tr([html.Td(k), html.Td(v, className="num")]) for k, v in view.design]
    limits = [html.Tr([html.Td(k), html.Td(v, className="text-end num text-nowrap"),
                       html.Td(rule, className="text-muted")]) for k, v, rule in view.limits]
    return [
        dbc.Table(html.Tbody(rows), size="sm", class_name="small mb-2", id=f"{P}-design-table"),
        html.Div("Limits of the cycle (power.design.PowerRules) and the launch decision",
                 className="small fw-semibold"),
        dbc.Table([html.Thead(html.Tr([html.Th("limit"), html.Th("value"), html.Th("rule")])),
                   html.Tbody(limits)], size="sm", class_name="small mb-1",
                  id=f"{P}-limits-table"),
        back,
    ]


def curve_table(view: PowerView):
    return dash_table.DataTable(
        id=f"{P}-curve-table", data=view.table, page_size=30,
        columns=[{"name": heading, "id": col, "type": "numeric" if fmt else "text",
                  **({"format": {"specifier": fmt}} if fmt else {})}
                 for col, (heading, fmt, _scale) in TABLE_COLUMNS.items()],
        style_table={"overflowX": "auto"}, style_cell={"fontSize": 12, "padding": "2px 6px"},
        style_header={"whiteSpace": "normal", "height": "auto"},
        style_cell_conditional=[{"if": {"column_id": "reason"}, "textAlign": "left",
                                 "whiteSpace": "normal", "minWidth": "22em"}],
        style_data_conditional=[{"if": {"filter_query": '{reason} != ""'},
                                 "color": "#7f7f7f"}])


def update_view(texts: dict[str, object], design_texts: object, initial: bool) -> list:
    """The body of the results callback, without Dash: returns the callback's outputs."""
    view = power_view(texts, design_texts if isinstance(design_texts, dict) else {})
    invalid = [view.errors[n] is not None for n in TEXT_INPUTS]
    feedback = [view.errors[n] or "" for n in INPUT_NAMES]
    if not view.valid:
        bad = ", ".join([INPUTS[n] for n in INPUT_NAMES if view.errors[n]]
                        + (["the design"] if view.design_errors else []))
        keep = not initial and not view.design_errors
        words = (f"The marked input(s) ({bad}) are not valid; the results below are for the "
                 "last valid inputs." if keep else
                 f"No results: fix the marked input(s) ({bad}).")
        notice = dbc.Alert(words, color="warning", id=f"{P}-notice-alert", class_name="py-2")
        if keep:
            return [*invalid, *feedback, notice, *[no_update] * 8, view.query, no_update]
        empty = empty_figure("fix the marked inputs", height=120)
        return [*invalid, *feedback, notice, "", design_summary(view), "", None,
                empty, empty, empty, "", view.query, True]
    cards = dbc.Row([_card(k, *v) for k, v in view.cards.items()], class_name="g-2")
    note = (dbc.Alert(view.landing_note, color="info", class_name="py-2 small",
                      id=f"{P}-not-simulated") if view.landing_note else None)
    return [*invalid, *feedback, None, view.site_text, design_summary(view), cards, note,
            view.curve_figure, view.distribution_figure, view.budget_figure,
            curve_table(view), view.query, False]


@callback(
    [Output(f"{P}-{n}", "invalid") for n in TEXT_INPUTS],
    [Output(f"{P}-{n}-feedback", "children") for n in INPUT_NAMES],
    Output(f"{P}-notice", "children"),
    Output(f"{P}-site-text", "children"),
    Output(f"{P}-design-summary", "children"),
    Output(f"{P}-cards", "children"),
    Output(f"{P}-landing-note", "children"),
    [Output(f"{P}-{g}", "figure") for g in GRAPHS],
    Output(f"{P}-table", "children"),
    Output(f"{P}-query", "data"),
    Output(f"{P}-download-button", "disabled"),
    [Input(f"{P}-{n}", "value") for n in INPUT_NAMES],
    Input(f"{P}-design", "data"),
)
def update_results(*args):
    texts = dict(zip(INPUT_NAMES, args[:-1], strict=True))
    return update_view(texts, args[-1], dash.ctx.triggered_id is None)


def download_payload(texts: dict[str, object], design_texts: object):
    """``(dcc.send_data_frame result or no_update, status)`` for the curve shown."""
    frame, name = curve_download(texts, design_texts if isinstance(design_texts, dict) else {})
    if frame is None:
        return no_update, name
    return dcc.send_data_frame(frame.to_csv, name, index=False), f"{name}: {len(frame)} winds."


@callback(
    Output(f"{P}-download", "data"),
    Output(f"{P}-download-status", "children"),
    Input(f"{P}-download-button", "n_clicks"),
    [State(f"{P}-{n}", "value") for n in INPUT_NAMES],
    State(f"{P}-design", "data"),
    prevent_initial_call=True,
)
def download(_n, *args):
    return download_payload(dict(zip(INPUT_NAMES, args[:-1], strict=True)), args[-1])


jui.register_url_sync(P)
