"""Design study page: simulation across a grid of sized designs, in the background; ratio and
landing-success maps, the region meeting threshold and budgets, the recommended design, a
Pareto plot and the per-design CSV; over several Dryden intensities, each design's landing
envelope (share landed against W20, the edge on the map); with a site, each design's annual
energy there (a map, the card, the table) and the energy objectives."""

from __future__ import annotations

import dash
import dash_bootstrap_components as dbc
import pandas as pd
from dash import Input, Output, State, callback, dash_table, dcc, html

from figures import study as study_figures
from figures.common import empty_figure

from . import _jobs_ui as jui
from ._design_study_core import (
    AXIS_INPUTS,
    BASE_INPUTS,
    BUDGET_INPUTS,
    CONTROLLERS,
    DEFAULTS,
    DISTURBANCES,
    INTENSITY_RULE,
    KINDS,
    OBJECTIVES,
    SITE_NOTE,
    SITE_TABLE_WORDS,
    TABLE_COLUMNS,
    TEXT_INPUTS,
    TURBULENCE_TEXTS,
    csv_name,
    intensity_axis,
    kind_errors,
    parse_inputs,
    parse_query,
    power_page_link,
    query_of,
    recommended_lines,
    shown_columns,
    simulate_link,
    site_words,
    summary_lines,
    table_columns,
    texts_of_params,
    turbulence_words,
)
from ._forms import (
    UNIFORM_GUST_LABELS,
    encode_query,
    text_row,
    turbulence_fields,
    turbulence_styles,
    wide_text_row,
)

dash.register_page(__name__, path="/study", name="Design study", order=5,
                   title="Design study · AWE take-off",
                   description="Simulation across the design space and the robust design it "
                   "recommends")

P = "study"
CHOICES = ["controller", "disturbance", "objective", "sequential"]
#: ``site_stored``: a hidden input holding a reopened study's table site (JSON), which the site
#: field shows as SITE_TABLE_WORDS (an input, so reopening a run fills it like the others)
INPUTS = [*TEXT_INPUTS, *CHOICES, "site_stored"]
HIDDEN = ["kind", "sleep_ms", "design_extra"]
GRAPH_CONFIG = {"displaylogo": False}
LABELS = {
    "winds": ("winds v_w", "m/s", "Nominal winds along the rails, comma-separated; each gets "
              "its flights per design."),
    "flights": ("flights per wind (at most)", None, "The full campaign of one design: this "
                "many flights per wind. The sequential rule stops a design earlier once it is "
                "decided."),
    "round_flights": ("flights per wind per round", None, "The sequential test looks at a "
                      "design after each round of this many flights per wind."),
    "seed": ("master seed", None, "Every flight's seed comes from it and the flight's design, "
             "wind and number: a study re-run flies the same winds."),
    "threshold": ("landing-success threshold", "%", "The share of flights that must land on "
                  "the rails (default 98 %)."),
    **UNIFORM_GUST_LABELS,
    "turbulence": ("Dryden intensity W20", "m/s or level", "MIL-F-8785C intensity by W20, the "
                   "wind at 20 ft: light (7.7 m/s), moderate (15.4 m/s), severe (23.2 m/s), a "
                   "value in m/s (0 to 40), or auto = max(v_w, 3 m/s); one, or several "
                   "separated by commas (e.g. 0,light,moderate): every design flies each with "
                   "the same seeds and lands reliably only if it meets the threshold at every "
                   "one."),
}
LABELS["site"] = ("Site: Weibull A,k at 100 m", "A [m/s], k", "The year's wind at 100 m: "
                  "Weibull scale A and shape k (8.5,2 is a good onshore site); 'A,k at H m' "
                  "at another height; none: no annual energy. Every design's year there "
                  "counts its landing success as the study measured it.")
for _name, (_label, _unit) in {**AXIS_INPUTS, **BASE_INPUTS}.items():
    LABELS[_name] = (_label, _unit, "VALUE or START:STOP:STEP (STOP included when it falls on "
                     "the grid), as `sizing sweep`" if _name in AXIS_INPUTS else
                     "one number for every design (the sizing's default otherwise)")
for _name, (_label, _unit) in BUDGET_INPUTS.items():
    LABELS[_name] = (_label, _unit, "optional budget on the analytic output; empty: none")


def _text_row(name, value):
    label, unit, tip = LABELS[name]
    return text_row(P, name, value, label, unit, tip, label_width=6)


def _wide_text_row(name, value):
    return wide_text_row(P, name, value, *LABELS[name])


def _dropdown(name: str, label: str, value: str, choices: dict[str, str]) -> list:
    return [dbc.Label(label, class_name="field-label mb-0 mt-1"),
            dcc.Dropdown(id=f"{P}-{name}", value=value, clearable=False,
                         options=[{"label": t, "value": k} for k, t in choices.items()]),
            html.Div(id=f"{P}-{name}-feedback", className="small text-danger")]


def _turbulence_inputs(texts: dict) -> list:
    """The stated turbulence: model, the chosen model's own inputs only, in words below."""
    model = texts["disturbance"]
    return [
        *_dropdown("disturbance", "Turbulence", model, DISTURBANCES),
        *turbulence_fields(P, texts, _text_row, _wide_text_row),
        html.Div(INTENSITY_RULE, id=f"{P}-intensity-rule", className="small text-muted"),
    ]


def _site_inputs(texts: dict, run_id: str | None) -> list:
    """The site: its field, what the default is and what a site adds, the chosen site in
    words (the check callback), and the hidden table site of a reopened study."""
    stored = texts.get("site_stored", "")
    if not stored and run_id and texts["site"].lower() == SITE_TABLE_WORDS:
        stored = _run_site_stored(run_id)  # the link names the table: the run's own
    return [
        html.Div(_wide_text_row("site", texts["site"]), className="mt-2"),
        html.Div(SITE_NOTE, id=f"{P}-site-note", className="small text-muted"),
        html.Div(id=f"{P}-site-text", className="small"),
        dcc.Input(id=f"{P}-site_stored", type="hidden", value=stored),
    ]


def _section(title: str, names: list[str], texts: dict, row=_text_row) -> list:
    return [html.H6(title, className="mt-2 mb-1"), *[row(n, texts[n]) for n in names]]


def layout(**query):
    texts, run_id, notes = parse_query(query)
    fill = bool(run_id) and not (set(query) & (set(DEFAULTS) - {"kind"}))
    if fill:  # the other sizing inputs are no input the job panel writes back: the run's own
        texts["design_extra"] = _run_design_extra(run_id) or texts["design_extra"]
    extra_note = ([html.Div("Other sizing inputs from the link or the run: " + ", ".join(
        f"{k} = {v:g}" for k, v in sorted(texts["design_extra"].items())),
        className="small text-muted")] if texts["design_extra"] else [])
    test_note = ([dbc.Alert(f"Test mode: this link runs the job layer's fake study "
                            f"(kind={texts['kind']}), not the simulation.", color="info",
                            class_name="py-2 small")] if texts["kind"] != "design_study" else [])
    return dbc.Container([
        html.H2("Design study"),
        html.P("The take-off sizing checked by simulation across a grid of designs: for every "
               "feasible design a still-air take-off (its lift-off speed, ground travel, peak "
               "slide-motor and on-board power against Eqs. 20.3, 20.4 and 20.7) and a landing "
               "campaign in turbulent wind, flown in the background with a ground station "
               "sized for each design. The recommended design is the cheapest one that lands "
               "reliably within the budgets.", className="lead-sm"),
        html.Div([dbc.Alert(n, color="warning", class_name="py-2 small") for n in notes]
                 + test_note),
        dbc.Row([
            dbc.Col([dbc.Card(dbc.CardBody([
                # a range (1.5:10:2.125) does not fit beside its label: under it, full width
                *_section("Design axes", list(AXIS_INPUTS), texts, _wide_text_row),
                *_section("Other sizing inputs (Table 20.1 otherwise)", list(BASE_INPUTS),
                          texts),
                *extra_note,
                *_section("Landing campaign", ["winds", "flights", "round_flights", "seed",
                                               "threshold"], texts),
                dbc.Checklist(id=f"{P}-sequential", value=["on"] if texts["sequential"] != "off"
                              else [], options=[{"label": "stop a design once the sequential "
                                                 "rule has decided it", "value": "on"}],
                              class_name="small", switch=True),
                html.Div(id=f"{P}-sequential-feedback", className="small text-danger"),
                *_dropdown("controller", "Landing controller", texts["controller"],
                           CONTROLLERS),
                *_turbulence_inputs(texts),
                *_section("Budgets (optional)", list(BUDGET_INPUTS), texts),
                # radio items: the energy objectives' words are longer than the column
                dbc.Label("Recommend", class_name="field-label mb-0 mt-1"),
                dbc.RadioItems(id=f"{P}-objective", value=texts["objective"],
                               class_name="small", options=[
                                   {"label": t, "value": k} for k, t in OBJECTIVES.items()]),
                html.Div(id=f"{P}-objective-feedback", className="small text-danger"),
                *_site_inputs(texts, run_id),
                html.Div(id=f"{P}-kind-feedback", className="small text-danger"),
                html.Div(id=f"{P}-sleep_ms-feedback", className="small text-danger"),
                *jui.run_and_download(P, run_id, "Download the per-design table (CSV)"),
            ], class_name="py-2"), class_name="mb-2"), jui.view_link(P)], lg=3),
            dbc.Col([
                html.Div(id=f"{P}-outcome"),
                html.Div(id=f"{P}-recommended"),
                dbc.Row([
                    dbc.Col([dbc.Label("Map", class_name="field-label mb-0"),
                             dcc.Dropdown(id=f"{P}-map-value", value="landed_share",
                                          clearable=False, options=[
                                              {"label": v[0], "value": k}
                                              for k, v in study_figures.MAP_VALUES.items()])],
                            md=8),
                    dbc.Col([dbc.Label("Third axis at", class_name="field-label mb-0"),
                             dcc.Dropdown(id=f"{P}-slice", clearable=False, options=[])],
                            md=4, id=f"{P}-slice-col"),
                ], class_name="mb-1"),
                dcc.Graph(id=f"{P}-map", config=GRAPH_CONFIG,
                          figure=empty_figure("no study yet", 420)),
                dcc.Graph(id=f"{P}-analytic-map", config=GRAPH_CONFIG,
                          figure=empty_figure("no study yet", 420)),
                html.Div(dcc.Graph(id=f"{P}-energy-map", config=GRAPH_CONFIG,
                                   figure=empty_figure("no study yet", 420)),
                         id=f"{P}-energy-col", style={"display": "none"}),
                dcc.Graph(id=f"{P}-pareto", config=GRAPH_CONFIG,
                          figure=empty_figure("no study yet", 420)),
                html.Div(dcc.Graph(id=f"{P}-envelope", config=GRAPH_CONFIG,
                                   figure=empty_figure("no study yet", 420)),
                         id=f"{P}-envelope-col", style={"display": "none"}),
                html.H5("Every design"),
                html.Div(TABLE_NOTE, className="small text-muted mb-1", id=f"{P}-table-note"),
                html.Div(id=f"{P}-table"),
            ], lg=9),
        ]),
        dcc.Store(id=f"{P}-kind", data=texts["kind"]),
        dcc.Store(id=f"{P}-sleep_ms", data=texts["sleep_ms"]),
        dcc.Store(id=f"{P}-design_extra", data=texts["design_extra"]),
        dcc.Store(id=f"{P}-fill", data=fill),
        dcc.Store(id=f"{P}-designs"),
        dcc.Store(id=f"{P}-query"),
        dcc.Store(id=f"{P}-query-sink"),
    ], fluid=True, class_name="py-3")


def _run_site_stored(run_id: str) -> str:
    """The table site of the stored study ``run_id`` (JSON; "" without one)."""
    from ._design_study_core import site_texts_of_params

    status = jui.stored_run(run_id)
    return "" if status is None else site_texts_of_params(
        (status.get("params") or {}).get("site"))[1]


def _run_design_extra(run_id: str) -> dict | None:
    """The other sizing inputs of the stored study ``run_id`` (None: no such run)."""
    from ._design_study_core import design_extra_of_params

    status = jui.stored_run(run_id)
    return None if status is None else design_extra_of_params(status.get("params") or {})


ALL = INPUTS + HIDDEN
FEEDBACK = [*TEXT_INPUTS, "controller", "disturbance", "objective", "sequential", "kind",
            "sleep_ms"]


def check_view(values: dict[str, object], run_id: object) -> list:
    """The validation callback's body: invalid flags, messages beside their inputs, Run
    enabled, the link."""
    inputs = parse_inputs(values)
    errors = dict(inputs.errors)
    # the job kind's own checks too, on every input that has no message of its own: an empty
    # field no longer hides the others' problems
    found = kind_errors(inputs.kind, inputs.params, errors)
    errors.update(found)
    ready = inputs.valid and not found
    query = encode_query(query_of(inputs.texts, jui.check_run_id(run_id)))
    model = inputs.texts["disturbance"]
    turbulence = not any(errors.get(k) for k in ("disturbance", *TURBULENCE_TEXTS))
    words = turbulence_words(inputs.params) if turbulence else ""
    site = inputs.params.get("site")
    site_text = ("" if errors.get("site") else
                 f"The site: {site_words(site)}." if site else
                 "No site: the study reports no annual energy.")
    return [*[errors[k] is not None for k in TEXT_INPUTS], *[errors[k] or "" for k in FEEDBACK],
            *turbulence_styles(model),
            f"The flights' random wind: {words}." if words else "",
            site_text, "", not ready, query, f"/study{query}"]


@callback(
    [Output(f"{P}-{k}", "invalid") for k in TEXT_INPUTS],
    [Output(f"{P}-{k}-feedback", "children") for k in FEEDBACK],
    Output(f"{P}-uniform", "style"),
    Output(f"{P}-dryden", "style"),
    Output(f"{P}-turbulence-text", "children"),
    Output(f"{P}-site-text", "children"),
    Output(f"{P}-availability", "children"),
    Output(f"{P}-run", "disabled"),
    Output(f"{P}-query", "data"),
    Output(f"{P}-link", "children"),
    [Input(f"{P}-{k}", "value") for k in INPUTS],
    [Input(f"{P}-{k}", "data") for k in HIDDEN],
    Input(f"{P}-job", "data"),
)
def check(*args):
    return check_view(dict(zip(ALL, args[:-1], strict=True)), args[-1])


def _texts_of_params(kind, params):
    texts = texts_of_params(kind, params)
    texts["sequential"] = ["on"] if texts["sequential"] == "on" else []
    return texts


def choose_job(svc, n_clicks, values, ids, current, fill) -> list:
    return jui.choose_job(svc, n_clicks, values, ids, current, fill, parse_inputs=parse_inputs,
                          texts_of_params=_texts_of_params, kinds=KINDS, inputs=INPUTS,
                          noun="design study")


choose, poll, cancel = jui.register_job_callbacks(P, INPUTS, choose_job, hidden=HIDDEN)


#: what the table shows at first, and where the rest is
TABLE_NOTE = ("The key columns: the design, its costs, how it landed and its verdict. "
              "'Toggle Columns' above the table shows the others (the take-off and power "
              "ratios among them); the CSV has every column.")


def _table(designs: pd.DataFrame, params: dict | None = None):
    """The per-design table: its key columns shown (:func:`shown_columns`), the others one
    click away in its column chooser, headers wrapped so it fits its column."""
    columns = table_columns(params or {}) if params else TABLE_COLUMNS
    cols = [c for c in columns if c in designs]
    frame = designs[cols].copy()
    fmt = {c: columns[c][1] for c in cols}
    shown = shown_columns(cols, params or {})
    return dash_table.DataTable(
        id=f"{P}-designs-table", data=frame.to_dict("records"), page_size=25,
        sort_action="native", hidden_columns=[c for c in cols if c not in shown],
        columns=[{"name": columns[c][0], "id": c, "type": "numeric" if fmt[c] else "text",
                  "hideable": True,
                  **({"format": dash_table.FormatTemplate.percentage(1)} if "%" in fmt[c] else
                     {"format": {"specifier": fmt[c]}} if fmt[c] else {})} for c in cols],
        style_table={"overflowX": "auto"}, style_cell={"fontSize": 12, "padding": "2px 6px"},
        style_header={"whiteSpace": "normal", "height": "auto", "fontWeight": "bold"},
        css=[{"selector": ".show-hide", "rule": "font-size: 12px; margin-bottom: 4px"}],
        style_data_conditional=[
            {"if": {"filter_query": "{verdict} = meets"}, "backgroundColor": "#e8f5e9"},
            {"if": {"filter_query": "{verdict} = fails"}, "backgroundColor": "#fdecea"}])


def _decided_by(designs: pd.DataFrame, best: dict) -> str:
    """What decided the recommended design's verdict (the table's ``decided_by``)."""
    if "decided_by" not in designs or "design_index" not in designs:
        return ""
    row = designs[designs["design_index"] == best.get("design_index")]
    return str(row["decided_by"].iat[0]) if len(row) and pd.notna(row["decided_by"].iat[0]) \
        else ""


def results_view(svc, done: dict | None) -> list:
    """The results callback's body: the summary, the recommended design, the table and the
    designs (for the maps), the download button's state."""
    if not done:
        return ["", "", "", None, True]
    if not done.get("has_result"):
        return [dbc.Alert(f"Run {done['id']} {done['status']} without designs to show.",
                          color="secondary", class_name="py-2 small"), "", "", None, True]
    res = svc.result(done["id"], tables=["designs"])
    designs = res.tables["designs"]
    summary = res.summary
    lines = summary_lines(summary)
    words = turbulence_words(res.params)
    if words:
        lines.append(f"Turbulence: {words}.")
    if res.partial:
        lines.insert(0, "Cancelled: the results below are the designs' flights finished "
                        "before the cancel.")
    best = summary.get("recommended")
    head = dbc.Alert([html.Div(line, className="mb-0") for line in lines],
                     color="success" if best else "warning", class_name="py-2 mb-2 small",
                     id=f"{P}-summary")
    if best:
        card = dbc.Card(dbc.CardBody([
            html.H5("Recommended design", className="card-title mb-1"),
            *[html.Div(line, className="small") for line in recommended_lines(
                best, res.params, _decided_by(designs, best))],
            html.Div([dbc.Button("Fly it on the Simulate page (full cycle)", size="sm",
                                 color="primary", href=simulate_link(best, "flight"),
                                 id=f"{P}-simulate-link", class_name="me-2 mt-2"),
                      dbc.Button("its take-off", size="sm", color="secondary",
                                 href=simulate_link(best, "takeoff"), class_name="me-2 mt-2"),
                      dbc.Button("its power & yield", size="sm", color="outline-success",
                                 href=power_page_link(best, res.params.get("site")),
                                 id=f"{P}-power-link",
                                 class_name="mt-2")]),
        ]), class_name="mb-2 border-success", id=f"{P}-recommended-card")
    else:
        card = ""
    return [head, card, _table(designs, res.params), designs.to_json(orient="split"), False]


@callback(
    Output(f"{P}-outcome", "children"),
    Output(f"{P}-recommended", "children"),
    Output(f"{P}-table", "children"),
    Output(f"{P}-designs", "data"),
    Output(f"{P}-download-button", "disabled"),
    Input(f"{P}-done", "data"),
)
def results(done):
    return results_view(jui.service(), done)


#: the analytic map beside the success map, per objective (A_g for the area objectives)
_ANALYTIC = {"ground_area": "ground_area_m2", "max_annual_energy_per_ground_area":
             "ground_area_m2"}


def _value_map(designs: pd.DataFrame, value: str, slice_value):
    """The chosen map, or why this study has none (no site, one intensity)."""
    if value == "envelope_edge_w20_ms" and value not in designs:
        return empty_figure("this study flew one turbulence intensity: no landing "
                            "envelope edge (list several Dryden intensities)", 420)
    if value in study_figures.YIELD_VALUES and value not in designs:
        return empty_figure("this study has no site: no annual energy (give one "
                            "under Site and run it again)", 420)
    return study_figures.study_map(designs, value, slice_value)


def maps_view(designs_json: str | None, value: str, slice_value, threshold_text: str,
              objective: str, params: dict | None = None) -> list:
    """The figures, the third axis' choices for the stored designs, with several intensities
    the landing envelope and with a site the annual energy map (each hidden otherwise)."""
    hidden = {"display": "none"}
    if not designs_json:
        empty = empty_figure("no finished study yet", 420)
        return [empty, empty, empty, [], None, hidden, empty, hidden, empty, hidden]
    import io

    designs = pd.read_json(io.StringIO(designs_json), orient="split")
    axes = study_figures.varying_axes(designs)
    options, style = [], {"display": "none"}
    if len(axes) > 2:
        vals = sorted(designs[axes[2]].unique())
        options = [{"label": f"{v:g}", "value": float(v)} for v in vals]
        slice_value = slice_value if slice_value in [o["value"] for o in options] else \
            options[0]["value"]
        style = {}
    threshold = (params or {}).get("threshold", 0.98)
    objective = objective if objective in study_figures.PARETO_AXES else "ground_power"
    analytic = _ANALYTIC.get(objective, "ground_power_W")
    axis = intensity_axis(params or {})
    envelope = (study_figures.envelope_figure(designs, axis, threshold) if axis
                else empty_figure("one turbulence intensity", 420))
    energy = "annual_energy_MWh" in designs
    return [_value_map(designs, value, slice_value),
            study_figures.study_map(designs, analytic, slice_value),
            study_figures.pareto_figure(designs, objective, threshold),
            options, slice_value if options else None, style,
            envelope, {} if axis else hidden,
            study_figures.study_map(designs, "annual_energy_MWh", slice_value) if energy
            else empty_figure("no site: no annual energy", 420),
            {} if energy else hidden]


@callback(
    Output(f"{P}-map", "figure"),
    Output(f"{P}-analytic-map", "figure"),
    Output(f"{P}-pareto", "figure"),
    Output(f"{P}-slice", "options"),
    Output(f"{P}-slice", "value"),
    Output(f"{P}-slice-col", "style"),
    Output(f"{P}-envelope", "figure"),
    Output(f"{P}-envelope-col", "style"),
    Output(f"{P}-energy-map", "figure"),
    Output(f"{P}-energy-col", "style"),
    Input(f"{P}-designs", "data"),
    Input(f"{P}-map-value", "value"),
    Input(f"{P}-slice", "value"),
    State(f"{P}-threshold", "value"),
    State(f"{P}-done", "data"),
)
def maps(designs_json, value, slice_value, threshold_text, done):
    params, objective = None, "ground_power"
    if done and done.get("id"):
        try:
            status = jui.service().status(done["id"])
            params = status.get("params") or {}
            objective = params.get("objective", objective)
        except Exception:  # the figures still draw from the stored table
            params = None
    return maps_view(designs_json, value or "landed_share", slice_value, threshold_text,
                     objective, params)


def download_payload(svc, done: dict | None):
    return jui.finished_table_download(svc, done, "designs", lambda res: csv_name(res.id),
                                       "design study", "designs")


jui.register_download_callback(P, download_payload)
jui.register_url_sync(P)
