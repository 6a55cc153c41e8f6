"""Design space page: maps over wing loading, wingspan and rail length; Fig. 20.4; CSV."""

from __future__ import annotations

import uuid

import dash
import dash_bootstrap_components as dbc
from dash import Input, Output, Patch, State, callback, dcc, html, no_update

from figures import sizing as sizing_figures
from figures.common import empty_figure

from . import _jobs_ui as jui
from ._design_space_core import (
    AXES_LABELS,
    BUDGET_CONTROLS,
    CHOICES,
    CONTROL_DEFAULTS,
    CONTROL_LABELS,
    GRID_LIMITS,
    INLINE_MAX_DESIGNS,
    JOB_INPUTS,
    MAX_SPANS,
    PLOT_MAX_PER_AXIS,
    POWER_INLINE_GRID,
    POWER_INLINE_MAX_DESIGNS,
    SITE_HEIGHT_M,
    control_query,
    design_space_frame,
    design_space_view,
    job_matches,
    job_plot_frame,
    lines_figure,
    parse_controls,
    parse_job_inputs,
    parse_query,
    range_rows_view,
    texts_of_sweep_params,
)
from ._forms import FIELDS, PRESETS, field_group_cards, field_query, preset_texts
from ._power_core import DEFAULT_SITE_WORDS

dash.register_page(__name__, path="/design-space", name="Design space", order=2,
                   title="Design space · AWE take-off",
                   description="Take-off power, added mass and ground area over the design space")

P = "ds"
FIELD_NAMES = list(FIELDS)
TEXT_CONTROLS = ["wl_min", "wl_max", "d_min", "d_max", "L_min", "L_max", "nx", "ny", "spans",
                 *BUDGET_CONTROLS, "site"]
CHOICE_CONTROLS = list(CHOICES)  # axes, quantity, kind, scale, form, lines
CONTROLS = CHOICE_CONTROLS + TEXT_CONTROLS
LINE_CONTROLS = ["spans", "lines"]  # the lines callback's own; the map does not need them
MAP_CONTROLS = [k for k in CONTROLS if k not in LINE_CONTROLS]
MAP_TEXT = [k for k in TEXT_CONTROLS if k not in LINE_CONTROLS]
MAP_FEEDBACK = MAP_CONTROLS
RANGE_ROWS = [("wing loading w_l", "kg/m²", "wl", "wing_loading_kg_m2"),
              ("wingspan d", "m", "d", "wingspan_m"),
              ("ground travel L", "m", "L", "rail_length_m")]
HIDDEN, SHOWN = {"display": "none"}, {}


def _text_input(key, value, unit):
    return dbc.InputGroup([
        dbc.Input(id=f"{P}-{key}", value=value, type="text", inputmode="decimal", debounce=0.4,
                  size="sm", autocomplete="off"),
        *([dbc.InputGroupText(unit, class_name="unit")] if unit else []),
        dbc.FormFeedback(id=f"{P}-{key}-feedback", type="invalid"),
    ], size="sm", class_name="has-validation")


def _choice_feedback(key):
    return html.Div(id=f"{P}-{key}-feedback", className="small text-danger")


def _label(text, target, tip):
    return [dbc.Label(text, id=f"{P}-label-{target}", class_name="field-label mb-0"),
            dbc.Tooltip(tip, target=f"{P}-label-{target}", placement="right")]


def _controls_card(v, run_id):
    lo, hi = GRID_LIMITS
    rows = range_rows_view(v["axes"], v)
    return dbc.Card(dbc.CardBody([
        *_label("Axes", "axes", "Which two inputs span the map; the third (w_l, d or L) is held "
                "at its value under 'Other inputs'."),
        dcc.Dropdown(id=f"{P}-axes", value=v["axes"], clearable=False,
                     options=[{"label": t, "value": k} for k, t in AXES_LABELS.items()]),
        _choice_feedback("axes"),
        *_label("Quantity", "quantity", "What the colours show. Fractions are of the rated "
                "mechanical power P_m, Eq. (20.1)."),
        dcc.Dropdown(id=f"{P}-quantity", value=v["quantity"], clearable=False,
                     options=[{"label": t[0], "value": k}
                              for k, t in sizing_figures.MAP_QUANTITIES.items()]),
        _choice_feedback("quantity"),
        dbc.RadioItems(id=f"{P}-kind", value=v["kind"], inline=True, class_name="small mt-1",
                       options=[{"label": "heatmap", "value": "heatmap"},
                                {"label": "contours", "value": "contour"}]),
        _choice_feedback("kind"),
        dbc.RadioItems(id=f"{P}-scale", value=v["scale"], inline=True, class_name="small",
                       options=[{"label": "log colours", "value": "log"},
                                {"label": "linear colours", "value": "linear"}]),
        _choice_feedback("scale"),
        *_label(f"Site: Weibull A,k at {SITE_HEIGHT_M:g} m", "site",
                "For the power quantities (rated power, annual energy, capacity factor, "
                "P_g / P_rated, cut-in wind): the Weibull scale A (m/s) and shape k of the "
                f"wind speeds at {SITE_HEIGHT_M:g} m, as on the Power & yield page. The sizing "
                "quantities do not use it."),
        _text_input("site", v["site"], "A (m/s), k"),
        html.Div(f"Default {CONTROL_DEFAULTS['site']}: {DEFAULT_SITE_WORDS}. Power maps are "
                 f"computed as you type up to {POWER_INLINE_MAX_DESIGNS:,} designs "
                 f"({POWER_INLINE_GRID}).",
                 className="small text-muted mb-1", id=f"{P}-site-note"),
        html.Hr(className="my-2"),
        *_label("Ranges (min, max)", "ranges", "Range of each input on an axis; the grid "
                "spaces its points evenly, ends included. The input off the axes is held at "
                "its value under 'Other inputs'."),
        *[html.Div([
            dbc.Row([
                dbc.Col(html.Span([name], className="small"), width=4),
                dbc.Col(_text_input(f"{key}_min", v[f"{key}_min"], None), width=3),
                dbc.Col(_text_input(f"{key}_max", v[f"{key}_max"], unit), width=5),
            ], class_name="g-1 mb-1 align-items-center", id=f"{P}-range-{key}",
                style=SHOWN if rows[column][0] else HIDDEN),
            html.Div(rows[column][1], id=f"{P}-range-{key}-note",
                     className="small text-muted mb-1"),
        ]) for name, unit, key, column in RANGE_ROWS],
        *_label(f"Grid points (x, y; {lo} to {hi} each)", "grid",
                f"Designs per axis, {lo} to {hi}. Up to {INLINE_MAX_DESIGNS:,} designs "
                "(e.g. 200 × 200) are sized at once, as you type; a larger grid (up to "
                f"{hi} × {hi} = {hi * hi:,}) runs as a background sweep job: press "
                "'Run in background'. A power quantity is computed at once up to "
                f"{POWER_INLINE_MAX_DESIGNS:,} designs ({POWER_INLINE_GRID}) and never in the "
                "background here (the yield_map job of the job API does larger grids)."),
        dbc.Row([
            dbc.Col(_text_input("nx", v["nx"], "x"), width=6),
            dbc.Col(_text_input("ny", v["ny"], "y"), width=6),
        ], class_name="g-1 mb-1"),
        html.Div(id=f"{P}-grid-power", className="small text-danger mb-1"),
        html.Div(f"Up to {INLINE_MAX_DESIGNS:,} designs (200 × 200) are mapped as you type; "
                 f"larger grids (e.g. 1000 × 1000) run in the background, drawn on at most "
                 f"{PLOT_MAX_PER_AXIS} × {PLOT_MAX_PER_AXIS} points (the CSV has them all).",
                 className="small text-muted mb-1", id=f"{P}-grid-note"),
        jui.job_panel(P, run_id, what="Run in background"),
        html.Hr(className="my-2"),
        *_label("Budgets (optional, upper limits)", "budgets", "Upper limits on the analytic "
                "outputs, in the units beside them (powers in kW, as the map shows them): each "
                "one's boundary is drawn on the map, the designs that break any are paler, and "
                "the solved curve is the largest (or smallest) value of one axis within all of "
                "them for each value of the other (sizing.solve; also `python -m sizing "
                "solve`). Empty: no budget."),
        *[dbc.Row([
            dbc.Col(html.Span(symbol, className="small"), width=4),
            dbc.Col(_text_input(key, v[key], unit), width=8),
        ], class_name="g-1 mb-1 align-items-center")
            for key, (_name, _column, symbol, unit, _to_si) in BUDGET_CONTROLS.items()],
        dcc.Dropdown(id=f"{P}-solve", value=v["solve"], clearable=False, options=[
            {"label": "solved curve: largest x for each y", "value": "x-max"},
            {"label": "solved curve: smallest x for each y", "value": "x-min"},
            {"label": "solved curve: largest y for each x", "value": "y-max"},
            {"label": "solved curve: smallest y for each x", "value": "y-min"}]),
        _choice_feedback("solve"),
        dbc.Button("Download the solved curve (CSV)", id=f"{P}-solved-button",
                   color="secondary", size="sm", class_name="mt-1"),
        html.Div(id=f"{P}-solved-status", className="small text-muted"),
        dcc.Download(id=f"{P}-solved-download"),
        html.Hr(className="my-2"),
        *_label("Eq. (20.4) form", "form", "Expanded (default, as Table 20.1): drag term "
                "ρ C_D,eq A v*³. Factored: v* F_D, half as large. The chapter prints both."),
        dbc.RadioItems(id=f"{P}-form", value=v["form"], inline=True, class_name="small",
                       options=[{"label": "expanded", "value": "expanded"},
                                {"label": "factored", "value": "factored"}]),
        _choice_feedback("form"),
        html.Hr(className="my-2"),
        dbc.Button("Download CSV", id=f"{P}-download-button", color="primary", size="sm"),
        html.Div(id=f"{P}-download-status", className="small text-muted"),
        dcc.Download(id=f"{P}-download"),
    ], class_name="py-2"), class_name="mb-2")


def layout(**query):
    """The page for a link's query; cheap: the map is computed by the callback."""
    v, preset_error, notes = parse_query(query)
    run_id = query.get("run") or None
    # a link naming only a run restores that run's grid; an empty one the tab's newest sweep;
    # a link with controls keeps them
    fill = "run" if run_id and set(query) == {"run"} else ("latest" if not query else None)
    return dbc.Container([
        html.H2("Design space of the take-off"),
        html.P(
            "Every design of the grid sized by Eqs. (20.1)-(20.8). Grey cells are infeasible: "
            "there no added mass satisfies Eq. (20.8). Hover a design for its main outputs, "
            "click it for all of them; the link below reproduces this view.",
            className="lead-sm"),
        html.Div([dbc.Alert(n, color="warning", class_name="py-2 small") for n in notes],
                 id=f"{P}-link-notes"),
        dbc.Row([
            dbc.Col([
                _controls_card(v, jui.check_run_id(run_id) or run_id),
                dbc.Accordion([dbc.AccordionItem([
                    html.P("The inputs held fixed over the map (the chapter's Table 20.1 values "
                           "by default). The inputs on the axes take their values from the "
                           "grid.", className="small"),
                    dcc.Dropdown(id=f"{P}-preset", placeholder="Load a preset…",
                                 options=[{"label": t, "value": k}
                                          for k, (t, _) in PRESETS.items()],
                                 className="mb-1"),
                    html.Div(preset_error, id=f"{P}-preset-feedback",
                             className="small text-danger mb-2"),
                    *field_group_cards(P, {n: v[n] for n in FIELD_NAMES}),
                ], title="Other inputs", item_id="other")],
                    # open when the link changes any of them, so the change is in view
                    **({"active_item": "other"} if field_query(v) or preset_error
                       else {"start_collapsed": True}),
                    id=f"{P}-other"),
            ], lg=3),
            dbc.Col([
                html.Div(id=f"{P}-notice"),
                html.Div(id=f"{P}-summary", className="small text-muted"),
                dcc.Loading(dcc.Graph(id=f"{P}-map", figure=empty_figure("…"),
                                      config={"displaylogo": False}), delay_show=300),
                html.Div(html.Span(CLICK_HINT, className="small text-muted"),
                         id=f"{P}-clicked", className="mb-2"),
                html.Div([
                    html.Span("Link to this view: ", className="small"),
                    html.Code(id=f"{P}-link", className="small"),
                    dcc.Clipboard(target_id=f"{P}-link", title="copy the link",
                                  style={"display": "inline-block", "marginLeft": "0.5em"}),
                ], className="mb-3"),
                html.H4("Fig. 20.4: take-off power against wing loading"),
                html.P(
                    "Peak ground power P_g (solid) and on-board power P_ob (dashed) for the "
                    "wingspans given, over the wing-loading range above and with the other "
                    "inputs as set. The chapter's panels are d = 1.6 m (with c_v = 0.1 kg/s) "
                    "and d = 10 m (c_v = 0.3 kg/s); here every wingspan uses the c_v set "
                    "under 'Other inputs'.", className="small"),
                dbc.Row([
                    dbc.Col([
                        *_label(f"Wingspans (m, up to {MAX_SPANS}, comma-separated)", "spans",
                                "One panel per wingspan d."),
                        _text_input("spans", v["spans"], "m"),
                    ], md=6),
                    dbc.Col([
                        dbc.RadioItems(id=f"{P}-lines", value=v["lines"], inline=True,
                                       class_name="small mt-4",
                                       options=[{"label": "kW", "value": "absolute"},
                                                {"label": "% of P_m", "value": "fraction"}]),
                        _choice_feedback("lines"),
                    ], md=6),
                ], class_name="mb-1"),
                dcc.Graph(id=f"{P}-lines-figure", figure=empty_figure("…"),
                          config={"displaylogo": False}),
            ], lg=9),
        ]),
        dcc.Store(id=f"{P}-fill", data=fill),
        dcc.Store(id=f"{P}-power-only", data=False),  # a power quantity: no background sweep
        dcc.Store(id=f"{P}-map-drawn"),  # a token per map drawn (a redraw clears the click)
        dcc.Store(id=f"{P}-query"),
        dcc.Store(id=f"{P}-query-sink"),
    ], fluid=True, class_name="py-3")


CLICK_HINT = "Click a design on the map to simulate it and to see all its outputs."
#: the controls a clicked cell's values are rounded by (the grid's ranges and points)
GRID_CONTROLS = ["wl_min", "wl_max", "d_min", "d_max", "L_min", "L_max", "nx", "ny"]
#: and those its outputs depend on besides the sizing fields
CELL_CONTROLS = ["form", "quantity", "site"]


def outputs_list(rows: list[tuple[str, str, str]]):
    """A clicked design's every output (``cell_outputs``), in columns."""
    return html.Div([
        html.Div("Every output of the clicked design, at its grid values:",
                 className="small fw-semibold mt-1"),
        html.Ul([html.Li(f"{label}: none" if value == "none" else f"{label} = {value} {unit}")
                 for label, value, unit in rows],
                className="small list-unstyled mb-0", style={"columns": "3 15em"}),
    ], id=f"{P}-clicked-outputs")


def clicked_design(click: dict | None, axes: object, values: dict[str, object]):
    """The design of a clicked map cell: its two axis values (rounded to the grid's
    resolution, as the links carry them) with the other inputs as set, the links that fly it
    (Simulate: take-off, full cycle; Landing campaign) and give its year (Power & yield), and
    every output of the cell (the hover has the main ones). ``values``: the sizing fields, and
    the grid's and cell's controls (GRID_CONTROLS, CELL_CONTROLS; their defaults where
    absent)."""
    from ._campaign_core import design_campaign_link
    from ._design_space_cell import cell_outputs, clicked_cell
    from ._power_core import power_link
    from ._simulate_core import design_link, design_problem
    from ._sizing_core import sizing_view

    cell = clicked_cell(click, {**values, "axes": axes})
    if cell is None:
        return html.Span(CLICK_HINT, className="small text-muted")
    x_name, y_name = cell.x_name, cell.y_name
    texts = {**{n: values.get(n) for n in FIELD_NAMES},
             x_name: cell.x_text, y_name: cell.y_text}
    view = sizing_view(texts, str(values.get("form") or "expanded"))
    what = (f"{FIELDS[x_name].symbol} = {cell.x_text} {FIELDS[x_name].unit}, "
            f"{FIELDS[y_name].symbol} = {cell.y_text} {FIELDS[y_name].unit}")
    rows = cell_outputs(cell, {**values, "axes": axes})
    outputs = [outputs_list(rows)] if rows else []
    problem = design_problem(texts) if view.valid and view.feasible else None
    if not view.valid or not view.feasible or problem:
        why = ("not valid with the other inputs." if not view.valid
               else "infeasible: it cannot be simulated." if not view.feasible
               else f"not flyable: {problem}")
        return html.Div([dbc.Alert(f"The clicked design ({what}, outlined on the map) is {why}",
                                   color="secondary", class_name="py-1 small mb-1",
                                   id=f"{P}-clicked-alert"), *outputs])
    return html.Div([
        html.Span(f"Clicked (outlined on the map): {what}. ", className="small"),
        dbc.Button("Simulate this design: take-off", href=design_link(texts), size="sm",
                   color="primary", class_name="me-1", id=f"{P}-simulate-takeoff"),
        dbc.Button("full cycle", href=design_link(texts, "flight"), size="sm",
                   color="outline-primary", class_name="me-1", id=f"{P}-simulate-flight"),
        dbc.Button("landing campaign", href=design_campaign_link(texts), size="sm",
                   color="outline-primary", class_name="me-1", id=f"{P}-simulate-campaign"),
        dbc.Button("Power & yield", href=power_link(texts), size="sm",
                   color="outline-success", id=f"{P}-power-link"),
        *outputs,
    ])


def clicked_view(click: dict | None, axes: object, values: dict[str, object],
                 redrawn: bool = False) -> list:
    """The click callback's body: the clicked design's panel, and the map's outline of its
    cell (a Patch of the figure's shapes). A redrawn map (``redrawn``: new inputs) has no
    outline, and the panel goes back to the hint."""
    from ._design_space_cell import clicked_cell

    if redrawn:
        return [html.Span(CLICK_HINT, className="small text-muted"), no_update]
    cell = clicked_cell(click, {**values, "axes": axes})
    patch = Patch()
    patch["layout"]["shapes"] = [] if cell is None else sizing_figures.mark_cell(
        cell.x, cell.y, cell.dx, cell.dy, f"clicked: {cell.x_text}, {cell.y_text}")
    return [clicked_design(click, axes, values), patch]


@callback(
    Output(f"{P}-clicked", "children"),
    Output(f"{P}-map", "figure", allow_duplicate=True),
    Input(f"{P}-map", "clickData"),
    Input(f"{P}-map-drawn", "data"),
    State(f"{P}-axes", "value"),
    [State(f"{P}-{k}", "value") for k in GRID_CONTROLS + CELL_CONTROLS],
    [State(f"{P}-{n}", "value") for n in FIELD_NAMES],
    prevent_initial_call=True,
)
def clicked(click, _drawn, axes, *values):
    names = GRID_CONTROLS + CELL_CONTROLS + FIELD_NAMES
    return clicked_view(click, axes, dict(zip(names, values, strict=True)),
                        dash.ctx.triggered_id == f"{P}-map-drawn")


@callback(
    [Output(f"{P}-range-{key}", "style") for *_n, key, _c in RANGE_ROWS],
    [Output(f"{P}-range-{key}-note", "children") for *_n, key, _c in RANGE_ROWS],
    Input(f"{P}-axes", "value"),
    [Input(f"{P}-{column}", "value") for *_n, column in RANGE_ROWS],
)
def range_rows(axes, *held):
    """Offer the range of each axis variable on the map's axes; say where a held one's value
    comes from."""
    rows = range_rows_view(axes, dict(zip([c for *_n, c in RANGE_ROWS], held, strict=True)))
    ordered = [rows[column] for *_n, column in RANGE_ROWS]
    return [SHOWN if shown else HIDDEN for shown, _ in ordered] + [note for _, note in ordered]


@callback(
    [Output(f"{P}-{n}", "value") for n in FIELD_NAMES],
    Input(f"{P}-preset", "value"),
    prevent_initial_call=True,
)
def apply_preset(preset):
    if preset not in PRESETS:
        return [no_update] * len(FIELD_NAMES)
    texts = preset_texts(preset)
    return [texts[n] for n in FIELD_NAMES]


def _job_map(svc, c, done, run_id=None) -> tuple[object, object, object, bool, bool]:
    """For a background-sized grid: ``(plot frame, job summary, notice, running, partial)``.

    The frame comes from the page's sweep (``done``, else ``run_id``) when it is this grid and
    it succeeded, or was cancelled with designs finished (``partial``: the map shows those,
    the notice says so); otherwise the frame is None and the notice says why there is no
    map, ``running`` when that sweep is still sizing this grid."""
    from jobs.api import JobNotFound

    status = None
    wanted = (done or {}).get("id") or jui.check_run_id(run_id)
    if wanted and svc is not None:
        try:
            status = svc.status(wanted)
        except JobNotFound:
            status = None
    matches = bool(status) and job_matches(status, c)
    if matches and status["status"] == "succeeded":
        return job_plot_frame(svc.store, status["id"], status["params"]), \
            status.get("summary") or {}, None, False, False
    if matches and status["status"] == "cancelled" and status.get("partial"):
        summary = status.get("summary") or {}
        sized = int(summary.get("designs", status.get("units_done") or 0))
        return job_plot_frame(svc.store, status["id"], status["params"]), summary, dbc.Alert(
            f"Run {status['id']} of this grid was cancelled after {sized:,} / {c.designs:,} "
            "designs: the map shows the designs it finished (blank where it had not got to). "
            "Press 'Run in background' to size the whole grid.", color="warning",
            class_name="py-2 small", id=f"{P}-background-note"), False, True
    if matches and status["status"] in ("queued", "running"):
        return None, None, dbc.Alert(
            f"Run {status['id']} is sizing this grid's {c.designs:,} designs in the "
            "background (progress under 'Run in background'); the map appears when it has "
            "finished.", color="info", class_name="py-2 small", id=f"{P}-background-note"), \
            True, False
    words = (f"This grid has {c.designs:,} designs, more than the {INLINE_MAX_DESIGNS:,} sized "
             "at once: it is sized as a background sweep job. Press 'Run in background'; the "
             "progress bar follows it and the map appears when it has finished.")
    if matches and status["status"] == "cancelled":
        words = (f"Run {status['id']} of this grid was cancelled before it had finished any "
                 "design: no map. Press 'Run in background' to size it again.")
    return None, None, dbc.Alert(words, color="info", class_name="py-2 small",
                                 id=f"{P}-background-note"), False, False


def update_view(values: dict[str, object], initial: bool, done=None, svc=None,
                run_id=None) -> list:
    """The body of the map's callback, without Dash (outputs in the callback's order).

    A grid larger than INLINE_MAX_DESIGNS is mapped from the finished background sweep
    ``done`` (``{"id", "status", "has_result"}`` of the page's job) when it is the same grid,
    read from ``svc``'s run store (a cancelled sweep: the designs it finished); otherwise the
    map says to run it in the background."""
    c = parse_controls(values)
    job_frame = job_summary = bg_notice = None
    running = partial = False
    if c.map_valid and c.background and not c.power:
        job_frame, job_summary, bg_notice, running, partial = _job_map(svc, c, done, run_id)
    view = design_space_view(values, job_frame, job_summary, job_partial=partial, controls=c)
    c = view.controls
    text_invalid = [c.errors[k] is not None for k in MAP_TEXT]
    feedback = [c.errors[k] or "" for k in MAP_FEEDBACK]
    field_invalid = [c.errors[n] is not None for n in FIELD_NAMES]
    field_feedback = [c.errors[n] or "" for n in FIELD_NAMES]
    run_disabled = not (c.map_valid and c.background) or c.power
    power = [view.grid_message, c.power]
    if view.grid_message:  # a power quantity on too many designs: no map, no job
        rest = [empty_figure(f"{c.nx} × {c.ny} = {c.designs:,} designs: no power map "
                             f"(at most {POWER_INLINE_MAX_DESIGNS:,} designs)"), None, ""]
    elif c.map_valid and view.map_figure is None:  # a large grid not sized yet
        rest = [empty_figure(f"{c.nx} × {c.ny} = {c.designs:,} designs: " + (
            "sizing in the background…" if running else "press 'Run in background'")),
            bg_notice, ""]
    elif c.map_valid:
        rest = [view.map_figure, bg_notice, view.summary]  # a cancelled sweep's note
    else:
        bad = [k for k in MAP_FEEDBACK + FIELD_NAMES if c.errors[k]]
        names = ", ".join(FIELDS[k].symbol if k in FIELDS else CONTROL_LABELS[k] for k in bad)
        if initial:
            notice = dbc.Alert(f"No map yet: fix the marked input(s) ({names}).",
                               color="warning", class_name="py-2", id=f"{P}-notice-alert")
            rest = [empty_figure("fix the marked inputs"), notice, ""]
        else:
            notice = dbc.Alert(f"The marked input(s) ({names}) are not valid; the figures "
                               "show the last valid inputs.", color="warning",
                               class_name="py-2", id=f"{P}-notice-alert")
            rest = [no_update, notice, no_update]
    return [*text_invalid, *feedback, *field_invalid, *field_feedback, *power, *rest,
            run_disabled]


@callback(
    [Output(f"{P}-{k}", "invalid") for k in MAP_TEXT],
    [Output(f"{P}-{k}-feedback", "children") for k in MAP_FEEDBACK],
    [Output(f"{P}-{n}", "invalid") for n in FIELD_NAMES],
    [Output(f"{P}-{n}-feedback", "children") for n in FIELD_NAMES],
    Output(f"{P}-grid-power", "children"),
    Output(f"{P}-power-only", "data"),
    Output(f"{P}-map", "figure"),
    Output(f"{P}-notice", "children"),
    Output(f"{P}-summary", "children"),
    Output(f"{P}-run", "disabled"),
    Output(f"{P}-map-drawn", "data"),
    [Input(f"{P}-{k}", "value") for k in MAP_CONTROLS],
    [Input(f"{P}-{n}", "value") for n in FIELD_NAMES],
    Input(f"{P}-done", "data"),
    Input(f"{P}-job", "data"),
)
def update(*args):
    values = dict(zip(MAP_CONTROLS + FIELD_NAMES, args[:-2], strict=True))
    # 'initial' unless an input changed: on page load Dash may call this after the job-id
    # callback (its output is an input here), with that as the trigger
    inputs = {f"{P}-{k}" for k in MAP_CONTROLS + FIELD_NAMES}
    out = update_view(values, dash.ctx.triggered_id not in inputs, args[-2], jui.service(),
                      args[-1])
    # a new map has no clicked cell: a fresh token tells the click callback so
    figure = out[-4]
    return [*out, no_update if figure is no_update else uuid.uuid4().hex]


def choose_job(svc, n_clicks, values, ids, current, fill) -> list:
    """Submit the sweep on 'Run in background'; on page load, the link's run (its grid put
    back in the controls when the link names only the run) or, for a bare link, this tab's
    newest sweep (``jui.choose_job``). A power quantity is never swept in the background
    (``values["power-only"]``, kept by the map's callback)."""
    if n_clicks and values.get("power-only"):
        return [no_update, no_update, "A power quantity is not mapped by a background sweep: "
                f"at most {POWER_INLINE_MAX_DESIGNS:,} designs, at once.",
                *[no_update] * len(JOB_INPUTS)]
    return jui.choose_job(svc, n_clicks, values, ids if fill == "latest" else None, current,
                          bool(fill), parse_inputs=parse_job_inputs,
                          texts_of_params=texts_of_sweep_params, kinds=("sweep",),
                          inputs=JOB_INPUTS, noun="design-space sweep")


# inputs_shared: the preset menu writes the fields too
choose, poll, cancel = jui.register_job_callbacks(
    P, JOB_INPUTS, choose_job, hidden=["power-only"], inputs_shared=True)


def link_view(values: dict[str, object], run_id: object = None) -> tuple[str, str]:
    """The query string of every control and input, and the link shown for it; a large
    grid's link names its background run too."""
    background = parse_controls(values).background if run_id else False
    query = control_query(values, jui.check_run_id(run_id) if background else None)
    return query, f"/design-space{query}"


@callback(
    Output(f"{P}-query", "data"),
    Output(f"{P}-link", "children"),
    [Input(f"{P}-{k}", "value") for k in CONTROLS],
    [Input(f"{P}-{n}", "value") for n in FIELD_NAMES],
    Input(f"{P}-job", "data"),
)
def update_link(*args):
    return link_view(dict(zip(CONTROLS + FIELD_NAMES, args[:-1], strict=True)), args[-1])


def update_lines_view(values: dict[str, object], initial: bool) -> list:
    """The body of the Fig. 20.4 callback: the figure and the wingspans' message."""
    c, fig = lines_figure(values)
    out = [c.errors["spans"] is not None, c.errors["spans"] or "", c.errors["lines"] or ""]
    if fig is None:
        fig = empty_figure("fix the marked inputs") if initial else no_update
    return [fig, *out]


LINE_INPUTS = ["spans", "lines", "wl_min", "wl_max", "form"]


@callback(
    Output(f"{P}-lines-figure", "figure"),
    Output(f"{P}-spans", "invalid"),
    Output(f"{P}-spans-feedback", "children"),
    Output(f"{P}-lines-feedback", "children"),
    [Input(f"{P}-{k}", "value") for k in LINE_INPUTS],
    [Input(f"{P}-{n}", "value") for n in FIELD_NAMES],
)
def update_lines(*args):
    values = dict(zip(LINE_INPUTS + FIELD_NAMES, args, strict=True))
    return update_lines_view(values, dash.ctx.triggered_id is None)


def download_payload(values: dict[str, object], done=None, svc=None):
    """``(dcc.send_data_frame result, status)`` for the CSV of the sweep as shown; a grid
    sized in the background is not sent through the page: the status links to its run's
    full CSV in the job store (``/api/jobs/<id>/result.csv``). A power map's CSV has its
    power columns too (``power_columns``, kept from the map)."""
    from ._design_space_core import power_columns, power_grid_message

    c = parse_controls(values)
    if not c.map_valid:
        return None, "Fix the marked inputs first; nothing was downloaded."
    if c.power_too_large:
        return None, power_grid_message(c)
    if c.background:
        status = None
        if done and done.get("id") and svc is not None:
            from jobs.api import JobNotFound

            try:
                status = svc.status(done["id"])
            except JobNotFound:
                status = None
        partial = bool(status and status["status"] == "cancelled" and status.get("partial"))
        if not (status and (status["status"] == "succeeded" or partial)
                and job_matches(status, c)):
            return None, ("This grid is sized in the background: press 'Run in background' "
                          "first; its CSV is offered when it has finished.")
        n = int((status.get("summary") or {}).get("designs", c.designs))
        return None, html.Span([
            html.A(f"design_space_{c.axes}_{c.nx}x{c.ny}.csv",
                   href=f"/api/jobs/{status['id']}/result.csv?table=designs",
                   id=f"{P}-job-csv", download=f"design_space_{c.axes}_{c.nx}x{c.ny}.csv"),
            f": the {n:,} of {c.designs:,} designs sized before the cancel, streamed from the "
            "job store." if partial else
            f": every one of the {n:,} designs, streamed from the job store."])
    frame = design_space_frame(c)
    if c.power:
        frame = frame.join(power_columns(c, frame))
    name = f"design_space_{c.axes}_{c.nx}x{c.ny}.csv"
    return dcc.send_data_frame(frame.to_csv, name, index=False), \
        f"{name}: {len(frame):,} designs, {len(frame.columns)} columns."


@callback(
    Output(f"{P}-download", "data"),
    Output(f"{P}-download-status", "children"),
    Input(f"{P}-download-button", "n_clicks"),
    [State(f"{P}-{k}", "value") for k in CONTROLS],
    [State(f"{P}-{n}", "value") for n in FIELD_NAMES],
    State(f"{P}-done", "data"),
    prevent_initial_call=True,
)
def download(_n_clicks, *args):
    values = dict(zip(CONTROLS + FIELD_NAMES, args[:-1], strict=True))
    data, status = download_payload(values, args[-1], jui.service())
    return (data if data is not None else no_update), status


def solved_payload(values: dict[str, object]):
    """``(dcc.send_data_frame or None, status)``: the solved curve of these controls as CSV."""
    from ._design_space_core import solved_curve

    c = parse_controls(values)
    if not c.budgets:
        return None, "Give at least one budget: the solved curve is drawn within them."
    if not c.map_valid:
        return None, "Fix the marked inputs first."
    frame, free, _words = solved_curve(c)
    name = f"solved_{free}_{c.solve}_{c.axes}.csv"
    solved = int(frame[free].notna().sum())
    return (dcc.send_data_frame(frame.to_csv, name, index=False),
            f"{name}: {len(frame):,} points, {solved:,} solved.")


@callback(
    Output(f"{P}-solved-download", "data"),
    Output(f"{P}-solved-status", "children"),
    Input(f"{P}-solved-button", "n_clicks"),
    [State(f"{P}-{k}", "value") for k in CONTROLS],
    [State(f"{P}-{n}", "value") for n in FIELD_NAMES],
    prevent_initial_call=True,
)
def solved_download(_n_clicks, *args):
    data, status = solved_payload(dict(zip(CONTROLS + FIELD_NAMES, args, strict=True)))
    return (data if data is not None else no_update), status


jui.register_url_sync(P)

assert set(CONTROLS) == set(CONTROL_DEFAULTS), "a control has no default"
