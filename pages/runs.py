"""Runs page: every run of the run store, reopen any in its page, compare two campaigns."""

from __future__ import annotations

from typing import NamedTuple

import dash
import dash_bootstrap_components as dbc
import pandas as pd
from dash import ALL, Input, Output, State, callback, ctx, dcc, html, no_update

from figures import flight as flight_figures
from figures.common import empty_figure

from . import _jobs_ui as jui
from ._campaign_core import COMPARED, comparison_frame, csv_name, flights_frame, summary_frame
from ._forms import encode_query
from ._runs_core import (
    COMPARABLE,
    DIFFERENCED,
    LIST_LIMIT,
    STATUSES,
    campaign_choices,
    difference_frame,
    number_text,
    parse_query,
    query_of,
    run_rows,
    same_run_message,
    wind_colours,
)

dash.register_page(__name__, path="/runs", name="Runs", order=6, title="Runs · AWE take-off",
                   description="Past simulations, campaigns and sweeps; compare two campaigns")

P = "runs"
REFRESH_MS = 2000
_BADGE = {"queued": "secondary", "running": "info", "succeeded": "success", "failed": "danger",
          "cancelled": "warning"}


def layout(**query):
    """The page for a link (``kind``, ``status``, ``a`` and ``b`` to compare); cheap."""
    from jobs import kinds

    values, notes = parse_query(query)
    chosen = _with_chosen([], [values["a"], values["b"]])
    return dbc.Container([
        html.H2("Runs"),
        html.P("Every simulation, campaign and sweep in the run store, newest first (the "
               f"{LIST_LIMIT} newest shown), whoever started it. Open one in its page, "
               "download its main table, or compare two campaigns below.",
               className="lead-sm"),
        html.Div([dbc.Alert(n, color="warning", class_name="py-2 small") for n in notes],
                 id=f"{P}-link-notes"),
        dbc.Row([
            dbc.Col([dbc.Label("Kind", class_name="field-label mb-0"),
                     dcc.Dropdown(id=f"{P}-kind", value=values["kind"],
                                  placeholder="every kind",
                                  options=[{"label": k, "value": k} for k in kinds.names()])],
                    md=3),
            dbc.Col([dbc.Label("Status", class_name="field-label mb-0"),
                     dcc.Dropdown(id=f"{P}-status", value=values["status"],
                                  placeholder="every status",
                                  options=[{"label": s, "value": s} for s in STATUSES])],
                    md=3),
        ], class_name="mb-2 g-2"),
        html.Div(id=f"{P}-list", children=html.P("Loading…", className="small text-muted")),
        html.Div(id=f"{P}-download-status", className="small text-muted"),
        dcc.Download(id=f"{P}-download"),
        dcc.Interval(id=f"{P}-refresh", interval=REFRESH_MS),
        html.Hr(),
        html.H3("Compare two campaigns"),
        html.P("B − A per aircraft and wind, then Table 20.3 of each (the chapter's value "
               "under ours) and its touch-down points (Fig. 20.11) side by side, a wind in "
               "one colour on both sides.", className="small"),
        dbc.Row([
            dbc.Col([dcc.Dropdown(id=f"{P}-a", value=values["a"], options=chosen,
                                  placeholder="campaign A…",
                                  optionHeight=50),
                     html.Div(id=f"{P}-a-feedback", className="small text-danger")], md=6),
            dbc.Col([dcc.Dropdown(id=f"{P}-b", value=values["b"], options=chosen,
                                  placeholder="campaign B…",
                                  optionHeight=50),
                     html.Div(id=f"{P}-b-feedback", className="small text-danger")], md=6),
        ], class_name="g-2 mb-2"),
        html.Div(id=f"{P}-diff"),
        dbc.Row([dbc.Col(html.Div(id=f"{P}-a-view"), md=6),
                 dbc.Col(html.Div(id=f"{P}-b-view"), md=6)], class_name="g-2"),
        dcc.Store(id=f"{P}-signature"),
        dcc.Store(id=f"{P}-query"),
        dcc.Store(id=f"{P}-query-sink"),
    ], fluid=True, class_name="py-3")


def runs_table(rows: list[dict]):
    if not rows:
        return html.P("No runs in the store yet (with these filters).",
                      className="small text-muted", id=f"{P}-empty")
    by = any(r["submitter"] for r in rows)  # only with access control on: who ran it
    head = html.Thead(html.Tr([html.Th(t) for t in (
        "started", *(["by"] if by else []), "kind", "parameters", "status", "took", "outcome",
        "open", "download")]))
    body = []
    for r in rows:
        status = [dbc.Badge(r["status"], color=_BADGE[r["status"]], class_name="me-1"),
                  html.Span(f"{r['progress_pct']:.0f} %", className="small num")]
        if r["partial"]:
            status.append(html.Span(" partial", className="small text-muted"))
        if r["error"]:
            status.append(html.Div(r["error"], className="small text-danger run-error"))
        body.append(html.Tr([
            html.Td(r["when"], className="small num text-nowrap"),
            *([html.Td(r["submitter"] or "–", className="small")] if by else []),
            html.Td(r["kind"], className="small"),
            html.Td(r["params"], className="small text-break"),
            html.Td(status),
            html.Td(r["duration"], className="small num text-nowrap"),
            html.Td(r["outcome"], className="small"),
            html.Td(dcc.Link("open", href=r["href"], className="small",
                             id={"type": "runs-open", "id": r["id"]}) if r["href"] else ""),
            html.Td(dbc.Button("CSV", id={"type": "runs-dl", "id": r["id"]}, size="sm",
                               color="link", class_name="p-0 align-baseline",
                               style={"fontSize": "0.8rem"})
                    if r["downloadable"] else ""),
        ], id={"type": "runs-row", "id": r["id"]}))
    return dbc.Table([head, html.Tbody(body)], size="sm", hover=True, striped=True,
                     class_name="small", id=f"{P}-table")


def _with_chosen(options: list[dict], chosen: list) -> list[dict]:
    """The options plus any chosen id that is not among them (so a link's choice stays and its
    message shows beside the menu)."""
    known = {o["value"] for o in options}
    return options + [{"label": f"{c} (not a finished campaign here)", "value": c}
                      for c in dict.fromkeys(c for c in chosen if c and c not in known)]


def list_view(svc, kind, status, signature=None, chosen=()) -> list:
    """The list callback's body: the table, the compare menus' options, and a signature of
    what is shown (nothing is sent again while it stays the same)."""
    runs = svc.list_runs(kind=kind or None, status=status or None, limit=LIST_LIMIT)
    every = svc.list_runs(limit=LIST_LIMIT) if (kind or status) else runs
    rows = run_rows(runs)
    # lists, not tuples: the signature comes back from the browser as JSON
    new = [kind, status, [[r["id"], r["status"], round(r["progress_pct"], 1)] for r in rows],
           [[r["id"], r["status"]] for r in every], list(chosen)]
    if new == signature:
        return [no_update, no_update, no_update, no_update]
    options = _with_chosen(campaign_choices(every), list(chosen))
    return [runs_table(rows), options, options, new]


@callback(
    Output(f"{P}-list", "children"),
    Output(f"{P}-a", "options"),
    Output(f"{P}-b", "options"),
    Output(f"{P}-signature", "data"),
    Input(f"{P}-kind", "value"),
    Input(f"{P}-status", "value"),
    Input(f"{P}-refresh", "n_intervals"),
    State(f"{P}-signature", "data"),
    State(f"{P}-a", "value"),
    State(f"{P}-b", "value"),
)
def update_list(kind, status, _n, signature, a, b):
    from sqlalchemy.exc import OperationalError

    try:
        return list_view(jui.service(), kind, status, signature, (a, b))
    except OperationalError as err:  # the store restarts: say so; the list comes back
        return [html.Div(jui.store_problem(err), className="text-danger small"), no_update,
                no_update, None]


@callback(
    Output(f"{P}-query", "data"),
    Input(f"{P}-kind", "value"),
    Input(f"{P}-status", "value"),
    Input(f"{P}-a", "value"),
    Input(f"{P}-b", "value"),
)
def update_query(kind, status, a, b):
    return encode_query(query_of({"kind": kind, "status": status, "a": a, "b": b}))


class _Campaign(NamedTuple):
    """One side of the comparison, loaded once (no dataclass: Dash's page loader leaves the
    module out of sys.modules while it runs, which dataclasses look up)."""

    id: str
    kind: str
    partial: bool
    flights: pd.DataFrame
    summary: pd.DataFrame  # Table 20.3 layout
    rails: tuple[float, float]  # length, width [m]


def load_campaign(svc, run_id: str | None, side: str) -> tuple[_Campaign | None, str]:
    """The chosen campaign, or None and why (beside its menu; "" when none is chosen)."""
    from jobs.api import JobNotFound, ResultNotReady

    if not run_id:
        return None, ""
    rid = jui.check_run_id(run_id)
    if rid is None:
        return None, f"{side}={run_id!r} is not a run id"
    try:
        res = svc.result(rid, tables=["flights"])
    except JobNotFound:
        return None, f"no run with id {rid!r} in the run store"
    except ResultNotReady as err:
        return None, f"run {rid} has no flights to compare: {err}"
    if "flights" not in res.tables or res.kind not in COMPARABLE:
        return None, f"run {rid} is a {res.kind!r} run, not a campaign"
    flights = flights_frame(res.tables["flights"])
    return _Campaign(rid, res.kind, res.partial, flights, summary_frame(flights),
                     jui.rails_of_run(res.params, res.summary)), ""


#: the comparison's tables: small type, cells wrap between words (two tables fit side by
#: side in a 1400 px window)
_COMPACT = {"fontSize": "0.75rem"}


def _wind_cell(wind: float, colours: dict[float, str]):
    """The wind with its dot in the figures' colour."""
    return html.Td([html.Span("● ", style={"color": colours.get(float(wind), "inherit")}),
                    number_text(wind)], className="num text-nowrap")


def side_table(summary: pd.DataFrame, colours: dict[float, str], table_id: str):
    """Table 20.3 of one campaign, narrow enough for half the page: the chapter's value in
    small type under ours instead of a column of its own."""
    frame = comparison_frame(summary)
    columns = {"landed_pct": ("landed", "%"), "off_rails_pct": ("off rails", "%"), **COMPARED}
    head = html.Thead(html.Tr([html.Th(t) for t in (
        "aircraft", "v_w [m/s]", "flights",
        *(f"{label} [{unit}]" for label, unit in columns.values()))]))

    def cell(row, col):
        chapter = row.get(f"{col}_chapter")
        under = ([html.Br(), html.Span(f"ch. {number_text(chapter)}", className="text-muted")]
                 if chapter is not None and chapter == chapter else [])
        return html.Td([number_text(row[col]), *under], className="num")

    body = html.Tbody([html.Tr([
        html.Td(r["aircraft"]), _wind_cell(r["wind_ms"], colours), html.Td(int(r["flights"])),
        *[cell(r, c) for c in columns]]) for _, r in frame.iterrows()])
    return dbc.Table([head, body], size="sm", bordered=True, class_name="mb-1 runs-compare",
                     style=_COMPACT, id=table_id)


def difference_table(a: _Campaign, b: _Campaign, colours: dict[float, str]):
    """B - A per aircraft and wind, for every metric of :data:`DIFFERENCED`."""
    frame = difference_frame(a.summary, b.summary)
    head = html.Thead([
        html.Tr([html.Th("aircraft", rowSpan=2), html.Th("v_w [m/s]", rowSpan=2),
                 html.Th("flights", colSpan=2, className="text-center"),
                 html.Th("B − A", colSpan=len(DIFFERENCED), className="text-center")]),
        html.Tr([html.Th("A"), html.Th("B"),
                 *[html.Th(f"{label} [{'% points' if unit == '%' else unit}]")
                   for label, unit in DIFFERENCED.values()]]),
    ])
    body = html.Tbody([html.Tr([
        html.Td(r["aircraft"]), _wind_cell(r["wind_ms"], colours),
        html.Td(number_text(r["flights_a"]), className="num"),
        html.Td(number_text(r["flights_b"]), className="num"),
        *[html.Td(number_text(r[f"{c}_diff"], signed=True), className="num")
          for c in DIFFERENCED]]) for _, r in frame.iterrows()])
    return html.Div([
        html.P([html.Strong("Difference"), f": B ({b.id[:8]}) minus A ({a.id[:8]}) per aircraft "
                "and wind; – where only one of them flew it."], className="small mb-1"),
        dbc.Table([head, body], size="sm", bordered=True, striped=True, style=_COMPACT,
                  class_name="mb-3 runs-compare", id=f"{P}-diff-table"),
    ])


def side_view(c: _Campaign, side: str, ranges=None, colours=None):
    """One side of the comparison: its Table 20.3 and touch-down figure, winds coloured by
    ``colours`` (shared by both sides), axes at ``ranges`` (shared too)."""
    colours = colours or wind_colours(c.flights["wind_ms"])
    if len(c.flights):
        fig = flight_figures.touchdown_figure(c.flights, title=f"Touch-down points, {c.id[:8]}",
                                              rails_m=c.rails)
        for trace in fig.data:  # the figure colours its own winds in order: use the shared map
            wind = float(trace.legendgroup[1:])
            trace.marker.color = colours.get(wind, trace.marker.color)
        if ranges:
            fig.update_xaxes(range=ranges[0])
            fig.update_yaxes(range=ranges[1][::-1], autorange=False)  # +Y down, as drawn
    else:
        fig = empty_figure("no flights", 300)
    return html.Div([
        html.P([html.Strong(f"{c.kind} {c.id[:8]}"), f": {len(c.flights)} flights"
                + (" (partial)" if c.partial else "")], className="small mb-1"),
        side_table(c.summary, colours, f"{P}-{side}-table"),
        dcc.Graph(figure=fig, config={"displaylogo": False}, id=f"{P}-{side}-figure"),
    ])


def campaign_view(svc, run_id: str | None, side: str, ranges=None) -> tuple[object, str]:
    """One side of the comparison on its own: (view, message beside its menu)."""
    c, message = load_campaign(svc, run_id, side)
    if c is None:
        return (html.P("Choose a campaign.", className="small text-muted")
                if not run_id else ""), message
    return side_view(c, side, ranges), ""


def compare_view(svc, a: str | None, b: str | None) -> list:
    """Both sides (view, message each) and their difference: one wind colour map and one
    scale for both figures."""
    same = same_run_message(a, b)
    if same:  # one run on both sides: refused beside B, A shown alone
        view, message = campaign_view(svc, a, "a")
        return [view, message, "", same,
                html.P("Choose two different campaigns to see B − A.",
                       className="small text-muted")]
    sides = [load_campaign(svc, run_id, side) for run_id, side in ((a, "a"), (b, "b"))]
    loaded = [c for c, _ in sides if c is not None]
    colours = wind_colours(*(c.flights["wind_ms"] for c in loaded))
    ranges = shared_ranges(loaded)
    out = []
    for (c, message), run_id, side in zip(sides, (a, b), ("a", "b"), strict=True):
        view = (side_view(c, side, ranges, colours) if c is not None else
                "" if run_id else html.P("Choose a campaign.", className="small text-muted"))
        out += [view, message]
    both = [c for c, _ in sides]
    diff = (difference_table(*both, colours) if None not in both else
            html.P("Choose two campaigns to see B − A.", className="small text-muted"))
    return [*out, diff]


@callback(
    Output(f"{P}-a-view", "children"),
    Output(f"{P}-a-feedback", "children"),
    Output(f"{P}-b-view", "children"),
    Output(f"{P}-b-feedback", "children"),
    Output(f"{P}-diff", "children"),
    Input(f"{P}-a", "value"),
    Input(f"{P}-b", "value"),
)
def compare(a, b):
    return compare_view(jui.service(), a, b)


def shared_ranges(campaigns: list[_Campaign]) -> tuple[list[float], list[float]]:
    """Axis ranges holding the rails and every touch-down of the campaigns, so the two figures
    compare at one scale."""
    xs, ys = [-flight_figures.RAILS_LENGTH_M / 2, flight_figures.RAILS_LENGTH_M / 2], \
        [-flight_figures.RAILS_WIDTH_M / 2, flight_figures.RAILS_WIDTH_M / 2]
    for c in campaigns:
        xs += [-c.rails[0] / 2, c.rails[0] / 2,
               *c.flights["touchdown_x_m"].agg(["min", "max"]).astype(float)]
        ys += [-c.rails[1] / 2, c.rails[1] / 2,
               *c.flights["touchdown_y_m"].agg(["min", "max"]).astype(float)]
    xs = [x for x in xs if x == x]
    ys = [y for y in ys if y == y]
    pad_x, pad_y = 0.05 * (max(xs) - min(xs)) + 0.1, 0.05 * (max(ys) - min(ys)) + 0.05
    return [min(xs) - pad_x, max(xs) + pad_x], [min(ys) - pad_y, max(ys) + pad_y]


def download_payload(svc, run_id: str):
    res = svc.result(run_id)
    from jobs import kinds

    kind = kinds.KINDS.get(res.kind)
    table = kind.primary_table if kind and kind.primary_table in res.tables else \
        next(iter(res.tables), None)
    if table is None:
        return None, f"Run {run_id} has no tables."
    frame = res.tables[table]
    name = (csv_name(res.kind, run_id) if table == "flights"
            else f"{res.kind}_{table}_{run_id[:8]}.csv")
    return (dcc.send_data_frame(frame.to_csv, name, index=False),
            f"{name}: {len(frame):,} rows, {len(frame.columns)} columns.")


@callback(
    Output(f"{P}-download", "data"),
    Output(f"{P}-download-status", "children"),
    Input({"type": "runs-dl", "id": ALL}, "n_clicks"),
    prevent_initial_call=True,
)
def download(clicks):
    trigger = ctx.triggered_id
    if not isinstance(trigger, dict) or not any(clicks):
        return no_update, no_update  # the table was redrawn, nothing was clicked
    data, status = download_payload(jui.service(), trigger["id"])
    return (data if data is not None else no_update), status


jui.register_url_sync(P)
