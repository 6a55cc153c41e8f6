"""Runs page: every run of the run store, reopen any in its page, compare two campaigns."""

from __future__ import annotations

import dash
import dash_bootstrap_components as dbc
from dash import ALL, Input, Output, State, callback, ctx, dcc, html, no_update

import figures
import flight_figures

from . import _jobs_ui as jui
from ._campaign_core import csv_name, flights_frame, summary_frame, table_203
from ._forms import encode_query
from ._runs_core import (
    LIST_LIMIT,
    STATUSES,
    campaign_choices,
    parse_query,
    query_of,
    run_rows,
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
        html.P("Table 20.3 of each (the chapter's values after ours) and its touch-down points "
               "(Fig. 20.11), side by side.", className="small"),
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
        "started", *(["by"] if by else []), "kind", "parameters", "status", "open",
        "download")]))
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
    return list_view(jui.service(), kind, status, signature, (a, b))


@callback(
    Output(f"{P}-query", "data"),
    Input(f"{P}-kind", "value"),
    Input(f"{P}-status", "value"),
    Input(f"{P}-a", "value"),
    Input(f"{P}-b", "value"),
)
def update_query(kind, status, a, b):
    return encode_query(query_of({"kind": kind, "status": status, "a": a, "b": b}))


def campaign_view(svc, run_id: str | None, side: str, ranges=None) -> tuple[object, str]:
    """One side of the comparison: (view, message beside its menu). ``ranges``: the
    touch-down figure's ``(x_range, y_range)``, shared by both sides."""
    from jobs.api import JobNotFound, ResultNotReady

    if not run_id:
        return html.P("Choose a campaign.", className="small text-muted"), ""
    rid = jui.check_run_id(run_id)
    if rid is None:
        return "", f"{side}={run_id!r} is not a run id"
    try:
        res = svc.result(rid, tables=["flights"])
    except JobNotFound:
        return "", f"no run with id {rid!r} in the run store"
    except ResultNotReady as err:
        return "", f"run {rid} has no flights to compare: {err}"
    if "flights" not in res.tables or res.kind not in ("campaign", "selftest_campaign"):
        return "", f"run {rid} is a {res.kind!r} run, not a campaign"
    flights = flights_frame(res.tables["flights"])
    fig = (flight_figures.touchdown_figure(flights, title=f"Touch-down points, {rid[:8]}",
                                           rails_m=jui.rails_of_run(res.params, res.summary))
           if len(flights) else figures.empty_figure("no flights", 300))
    if ranges and len(flights):
        fig.update_xaxes(range=ranges[0])
        fig.update_yaxes(range=ranges[1])
    return html.Div([
        html.P([html.Strong(f"{res.kind} {rid[:8]}"), f": {len(flights)} flights"
                + (" (partial)" if res.partial else "")], className="small mb-1"),
        table_203(summary_frame(flights), f"{P}-{side}-table"),
        dcc.Graph(figure=fig, config={"displaylogo": False}, id=f"{P}-{side}-figure"),
    ]), ""


@callback(
    Output(f"{P}-a-view", "children"),
    Output(f"{P}-a-feedback", "children"),
    Output(f"{P}-b-view", "children"),
    Output(f"{P}-b-feedback", "children"),
    Input(f"{P}-a", "value"),
    Input(f"{P}-b", "value"),
)
def compare(a, b):
    svc = jui.service()
    ranges = shared_ranges(svc, [a, b])
    return [*campaign_view(svc, a, "a", ranges), *campaign_view(svc, b, "b", ranges)]


def shared_ranges(svc, run_ids) -> tuple[list[float], list[float]] | None:
    """Axis ranges holding the rails and every touch-down of the chosen campaigns, so the two
    figures compare at one scale (None when there is nothing to plot)."""
    xs, ys = [-flight_figures.RAILS_LENGTH_M / 2, flight_figures.RAILS_LENGTH_M / 2], \
        [-flight_figures.RAILS_WIDTH_M / 2, flight_figures.RAILS_WIDTH_M / 2]
    for run_id in run_ids:
        rid = jui.check_run_id(run_id)
        if rid is None:
            continue
        from jobs.api import JobNotFound, ResultNotReady

        try:
            flights = svc.result(rid, tables=["flights"]).tables.get("flights")
        except (JobNotFound, ResultNotReady):  # campaign_view says why beside the menu
            continue
        if flights is None or "touchdown_x_m" not in flights:
            continue
        xs += [float(flights["touchdown_x_m"].min()), float(flights["touchdown_x_m"].max())]
        ys += [float(flights["touchdown_y_m"].min()), float(flights["touchdown_y_m"].max())]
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
