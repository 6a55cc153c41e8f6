"""Sensitivity page: how sure a result is. Sobol' indices of the sizing's outputs over uncertain
inputs (computed at once), Table 20.1 and Fig. 20.4 with their bands, a map of the dominant
input, and a Morris screening of landings as a background job; all in the link, all as CSV."""

from __future__ import annotations

import dash
import dash_bootstrap_components as dbc
from dash import Input, Output, State, callback, dcc, html, no_update

from figures import sensitivity as sensitivity_figures
from figures.common import empty_figure
from sizing.sensitivity import DISTRIBUTIONS, SENSITIVITY_OUTPUTS

from . import _jobs_ui as jui
from ._forms import FIELDS, HIDDEN_STYLE, SHOWN, encode_query, field_group_cards
from ._sensitivity_core import (
    AIRCRAFT,
    ENERGY_ROWS,
    MAP_GRID,
    MAP_OUTPUTS,
    MAP_ROWS,
    MORRIS_OUTPUT_UNITS,
    SAMPLES,
    SCREEN_DEFAULTS,
    SIZING_DEFAULTS,
    compute_sizing,
    flight_statement,
    fmt,
    input_labels,
    morris_frame,
    parse_query,
    parse_screening,
    parse_sizing,
    query_of,
    screening_texts_of_params,
    table201_view,
    uncertain_rows,
)

dash.register_page(__name__, path="/sensitivity", name="Sensitivity", order=5.7,
                   title="Sensitivity · AWE take-off",
                   description="Sobol' indices and uncertainty bands of the sizing; Morris "
                   "screening of landings")

P, M = "sen", "scr"
DESIGN = list(FIELDS)
SIZING = list(SIZING_DEFAULTS)
SCREEN = ["aircraft", "factors", "trajectories", "flights", "mseed"]
GRAPH_CONFIG = {"displaylogo": False}
OUTPUT_TITLES = {k: f"{s} [{u}]" for k, (s, u) in SENSITIVITY_OUTPUTS.items()}


def _small_table(frame, table_id: str):
    return dbc.Table.from_dataframe(frame, striped=True, bordered=False, hover=True, size="sm",
                                    class_name="small mb-2", id=table_id)


def _choice(prefix, name, label, value, options, tip):
    return html.Div([
        dbc.Label(label, id=f"{prefix}-label-{name}", class_name="field-label mb-0 mt-1"),
        dbc.Tooltip(tip, target=f"{prefix}-label-{name}"),
        dcc.Dropdown(id=f"{prefix}-{name}", value=value, clearable=False,
                     options=[{"label": t, "value": k} for k, t in options.items()]),
        html.Div(id=f"{prefix}-{name}-feedback", className="small text-danger"),
    ])


def _text(prefix, name, value, label, tip):
    return html.Div([
        dbc.Label(label, id=f"{prefix}-label-{name}", html_for=f"{prefix}-{name}",
                  class_name="field-label mb-0 mt-1"),
        dbc.Tooltip(tip, target=f"{prefix}-label-{name}"),
        dbc.Input(id=f"{prefix}-{name}", value=value, type="text", debounce=0.4, size="sm",
                  autocomplete="off"),
        dbc.FormFeedback(id=f"{prefix}-{name}-feedback", type="invalid"),
    ])


def _sizing_card(texts):
    return dbc.Card(dbc.CardBody([
        html.H5("Uncertain inputs of the sizing", className="mb-1"),
        html.P("Each uncertain input over a range LO:HI with a distribution; every other "
               "input stays at the design's value (the fields on the left). The syntax is the "
               "command line's: NAME=LO:HI[:DISTRIBUTION] or NAME=P% (± P % of the design's "
               "value), NAME the input as python -m sizing sweep spells it.",
               className="small mb-1"),
        dbc.Label("uncertain inputs", id=f"{P}-label-vary", html_for=f"{P}-vary",
                  class_name="field-label mb-0"),
        dbc.Tooltip("For example battery-energy-density=100:250,drag-coefficient=30%. The "
                    "defaults are the chapter's unprinted or estimated inputs: battery and "
                    "motor densities, C_D,eq, c_v and the propeller efficiency.",
                    target=f"{P}-label-vary"),
        dbc.Textarea(id=f"{P}-vary", value=texts["vary"], rows=2, debounce=True, size="sm",
                     class_name="font-monospace small"),
        dbc.FormFeedback(id=f"{P}-vary-feedback", type="invalid"),
        html.Div(id=f"{P}-uncertain-table"),
        dbc.Row([
            dbc.Col(_choice(P, "distribution", "distribution (where NAME gives none)",
                            texts["distribution"], {k: k for k in DISTRIBUTIONS},
                            " ".join(f"{k}: {v}." for k, v in DISTRIBUTIONS.items())), md=4),
            dbc.Col(_choice(P, "samples", "Saltelli rows N", texts["samples"],
                            {s: f"{int(s):,}" for s in SAMPLES},
                            "N (2 D + 2) designs are sized for D uncertain inputs; the "
                            "intervals shrink as 1 / sqrt(N)."), md=4),
            dbc.Col(_text(P, "sseed", texts["sseed"], "seed",
                          "Seed of the scrambled Sobol' sequence and of the bootstrap: the "
                          "same seed gives the same indices."), md=4),
        ], class_name="g-2"),
        _text(P, "site", texts["site"], "also the annual energy at a Weibull site A,k "
              "(m/s at 100 m, -; empty: not computed)",
              f"E_year and P_rated of each sample by the pumping cycle's model (as the Design "
              f"space map computes them), Saltelli N = {ENERGY_ROWS} without second order: "
              "a few seconds, wide intervals. For example 8.5,2."),
        dbc.Button("Compute", id=f"{P}-compute", color="primary", size="sm",
                   class_name="mt-2 me-2"),
        html.Span(id=f"{P}-compute-feedback", className="small text-danger"),
    ]), class_name="mb-2")


def _screening_card(texts, run_id):
    from simulation.screening import MORRIS_FACTORS

    factors = texts["factors"] if texts["factors"] is not None else list(MORRIS_FACTORS)
    return dbc.Card(dbc.CardBody([
        html.H5("Which uncertain plant parameter makes landings fail: Morris screening",
                className="mb-1"),
        html.P("Elementary effects (Morris; mu* with a 95 % bootstrap interval, and sigma) of "
               "each factor on the landed share and the touch-down dispersion. The "
               "controllers are designed for the nominal plant and fly the perturbed one; "
               "every point flies the same seeds. The model has no sensor noise or delay (the "
               "controllers read the true state), so neither is a factor.",
               className="small mb-1"),
        _choice(M, "aircraft", "aircraft", texts["aircraft"], AIRCRAFT,
                "A preset of Table 20.2, or the design of the fields on the left (its ground "
                "station, rails and tether sized for it)."),
        dbc.Label("factors and their ranges", class_name="field-label mb-0 mt-1"),
        dbc.Checklist(id=f"{M}-factors", value=factors, class_name="small",
                      options=[{"label": f"{f.label}: {f.low:g} to {f.high:g} {f.unit} "
                                f"({f.reason})", "value": k}
                               for k, f in MORRIS_FACTORS.items()]),
        html.Div(id=f"{M}-factors-feedback", className="small text-danger"),
        dbc.Row([
            dbc.Col(_text(M, "trajectories", texts["trajectories"], "trajectories r",
                          "One-at-a-time paths through the factors' grid (4 levels): r (k + 1) "
                          "points for k factors."), md=4),
            dbc.Col(_text(M, "flights", texts["flights"], "flights per point",
                          "Full cycles at every point, the same seeds everywhere (the landed "
                          "share of a point is out of these)."), md=4),
            dbc.Col(_text(M, "mseed", texts["mseed"], "seed",
                          "Seed of the Morris sample and of the flights."), md=4),
        ], class_name="g-2"),
        *jui.run_and_download(M, run_id, "Download the Morris table (CSV)"),
    ]), class_name="mb-2")


def layout(**query):
    design, texts, run_id, notes = parse_query(query)
    fill = bool(run_id) and not (set(query) & set(SCREEN_DEFAULTS))
    downloads = [("indices", "Sobol' indices"), ("table201", "Table 20.1 with bands"),
                 ("fig204", "Fig. 20.4 with bands"), ("map", "dominant-input map")]
    return dbc.Container([
        html.H2("Sensitivity: how sure a result is"),
        html.P("Several inputs of the sizing are guesses: the chapter prints no battery or "
               "motor density, and C_D,eq, c_v and the propeller efficiency are estimates. "
               "Which of them moves P_g, P_ob, dm or v*, and by how much? Sobol' indices "
               "(Saltelli's sampling, SALib's estimators) split each output's variance among "
               "the uncertain inputs: S1 the share an input explains alone, ST with its "
               "interactions. The bands give the 5-50-95 % values.", className="lead-sm"),
        html.Div([dbc.Alert(n, color="warning", class_name="py-2 small") for n in notes]),
        dbc.Row([
            dbc.Col([html.H5("The design (fixed inputs)"), *field_group_cards(P, design)],
                    lg=3),
            dbc.Col([
                _sizing_card(texts),
                dcc.Loading(html.Div([
                    html.Div(id=f"{P}-headline"),
                    dcc.Graph(id=f"{P}-indices", config=GRAPH_CONFIG,
                              figure=empty_figure("press Compute", 430)),
                    html.Div(id=f"{P}-ranking"),
                    html.H5("Bands of this design"),
                    html.Div(id=f"{P}-bands"),
                    html.H5("Table 20.1 with the bands of these inputs"),
                    html.P("Per aircraft of Table 20.1 (their own wingspan and c_v, the rest "
                           "the design's defaults), the chapter's printed value beside ours "
                           "and the 5-50-95 % values; 'inside' allows half the printed last "
                           "digit.", className="small mb-1"),
                    html.Div(id=f"{P}-table201"),
                    dcc.Graph(id=f"{P}-fig204", config=GRAPH_CONFIG,
                              figure=empty_figure("press Compute", 420)),
                    _choice(P, "map_output", "map of the dominant input for", texts["map_output"],
                            MAP_OUTPUTS, f"Over wing loading {MAP_GRID['wing_loading_kg_m2'][0]:g}"
                            f"-{MAP_GRID['wing_loading_kg_m2'][-1]:g} kg/m² x wingspan "
                            f"{MAP_GRID['wingspan_m'][0]:g}-{MAP_GRID['wingspan_m'][-1]:g} m, "
                            f"{MAP_ROWS} Saltelli rows per cell (point estimates)."),
                    dcc.Graph(id=f"{P}-map", config=GRAPH_CONFIG,
                              figure=empty_figure("press Compute", 440)),
                ]), type="default"),
                html.Div([dbc.Button(f"Download {what} (CSV)", id=f"{P}-download-{key}",
                                     color="secondary", size="sm", class_name="me-2 mb-1")
                          for key, what in downloads]),
                html.Div(id=f"{P}-download-status", className="small text-muted mb-2"),
                dcc.Download(id=f"{P}-download"),
                html.Hr(),
                _screening_card(texts, run_id),
                html.Div(id=f"{M}-outcome"),
                html.Div([
                    _choice(M, "output", "output shown", "landed_share",
                            {k: k.replace("_", " ") + f" [{u}]"
                             for k, u in MORRIS_OUTPUT_UNITS.items()},
                            "The output whose elementary effects are plotted."),
                    dcc.Graph(id=f"{M}-figure", config=GRAPH_CONFIG,
                              figure=empty_figure("no screening yet", 460)),
                    html.Div(id=f"{M}-table"),
                ], id=f"{M}-results", style=HIDDEN_STYLE),
                jui.view_link(P),
            ], lg=9),
        ]),
        dcc.Store(id=f"{P}-results"),
        dcc.Store(id=f"{M}-design", data=design),
        dcc.Store(id=f"{M}-fill", data=fill),
        dcc.Store(id=f"{P}-query"),
        dcc.Store(id=f"{P}-query-sink"),
    ], fluid=True, class_name="py-3")


def check_sizing(design_values: dict, values: dict) -> list:
    """Invalid flags and messages of the design's fields, the sensitivity's messages and the
    uncertain inputs' table."""
    view = parse_sizing(design_values, values)
    table = (_small_table(uncertain_rows(view.uncertain), f"{P}-uncertain-rows")
             if view.uncertain and not view.errors["vary"] else "")
    return [*[view.errors[n] is not None for n in DESIGN], *[view.errors[n] or "" for n in DESIGN],
            view.errors["vary"] is not None, view.errors["vary"] or "",
            view.errors["distribution"] or "", view.errors["samples"] or "",
            view.errors["sseed"] is not None, view.errors["sseed"] or "",
            view.errors["site"] is not None, view.errors["site"] or "", table]


@callback(
    [Output(f"{P}-{n}", "invalid") for n in DESIGN],
    [Output(f"{P}-{n}-feedback", "children") for n in DESIGN],
    Output(f"{P}-vary", "invalid"), Output(f"{P}-vary-feedback", "children"),
    Output(f"{P}-distribution-feedback", "children"),
    Output(f"{P}-samples-feedback", "children"),
    Output(f"{P}-sseed", "invalid"), Output(f"{P}-sseed-feedback", "children"),
    Output(f"{P}-site", "invalid"), Output(f"{P}-site-feedback", "children"),
    Output(f"{P}-uncertain-table", "children"),
    [Input(f"{P}-{n}", "value") for n in DESIGN],
    [Input(f"{P}-{n}", "value") for n in SIZING],
)
def check(*args):
    design = dict(zip(DESIGN, args[:len(DESIGN)], strict=True))
    return check_sizing(design, dict(zip(SIZING, args[len(DESIGN):], strict=True)))


def sizing_results(design_values: dict, values: dict) -> list:
    """The Compute callback's body: headline, indices figure, ranking, bands, Table 20.1,
    Fig. 20.4, map, the results for download, the note beside Compute."""
    view = parse_sizing(design_values, values)
    blank = [no_update] * 8
    if not view.valid:
        return [*blank, "Fix the marked inputs first."]
    out = compute_sizing(view)
    res, labels = out["result"], input_labels()
    results = dict(res.results)
    frame = res.frame()
    titles = dict(OUTPUT_TITLES)
    if out["energy"] is not None:
        import pandas as pd

        from power.sensitivity import ENERGY_OUTPUTS

        results.update(out["energy"])
        titles.update({k: f"{s} [{u}]" for k, (s, u) in ENERGY_OUTPUTS.items()})
        frame = pd.concat([frame, *[r.frame() for r in out["energy"].values()]],
                          ignore_index=True)
    constant = {k for k, r in results.items() if r.constant}
    shown = {k: v for k, v in titles.items() if k in results}
    fig = sensitivity_figures.indices_figure(frame, labels, shown, constant)
    times = out["times"]
    headline = dbc.Alert([
        html.Strong(f"{res.designs_sized:,} designs sized (Saltelli N = {res.rows:,}, "
                    f"{len(res.uncertain)} uncertain inputs, seed {res.seed}) in "
                    f"{times['indices']:.2f} s"),
        f"; infeasible samples (no dm fixed point): {res.infeasible_share:.1%}"
        + (" (the indices use the rows whose designs are all feasible; the feasibility "
           "share has indices of its own below)" if res.infeasible_share else "") + ".",
        html.Div(f"Bands and Table 20.1 in {times['bands']:.2f} s, the map in "
                 f"{times['map']:.2f} s" + (
                     f"; the annual energy at {view.site.describe()} from N = {ENERGY_ROWS} "
                     f"({ENERGY_ROWS * (len(res.uncertain) + 2):,} designs through the "
                     f"pumping cycle) in {times['energy']:.1f} s" if "energy" in times else "")
                 + ".", className="small"),
    ], color="info", class_name="py-2 mb-1", id=f"{P}-headline-alert")
    ranking = []
    for name, r in results.items():
        title = titles.get(name, "feasibility (share of designs with a dm)")
        if r.constant:
            ranking.append(html.Li(f"{title}: constant, no uncertain input moves it."))
            continue
        order = sorted(range(len(r.inputs)), key=lambda k: -r.ST[k])
        ranking.append(html.Li(f"{title}: " + ", ".join(
            f"{labels[r.inputs[k]]} ST {r.ST[k]:.2f} ± {r.ST_conf[k]:.2f}" for k in order)))
    bands = res.bands.assign(output=[OUTPUT_TITLES[o] for o in res.bands["output"]])
    bands = bands.assign(**{c: [fmt(v, 4) for v in bands[c]] for c in ("p5", "p50", "p95")},
                         infeasible_share=[f"{v:.1%}" for v in bands["infeasible_share"]])
    t201 = out["table201"]
    t201_view = table201_view(t201)
    fig204 = sensitivity_figures.fig204_bands_figure(out["fig204"])
    the_map = (sensitivity_figures.dominant_map_figure(
        out["map"], "wing_loading_kg_m2", "wingspan_m", labels,
        MAP_OUTPUTS[view.texts["map_output"]], ("wing loading w_l [kg/m²]", "wingspan d [m]"))
        if out["map"] is not None else empty_figure(
            "no map: wing loading or wingspan is an uncertain input here", 440))
    store = {"indices": frame.to_json(orient="split"),
             "table201": t201.to_json(orient="split"),
             "fig204": out["fig204"].to_json(orient="split"),
             "map": out["map"].to_json(orient="split") if out["map"] is not None else None}
    return [headline, fig, html.Ul(ranking, className="small"),
            _small_table(bands, f"{P}-bands-table"), _small_table(t201_view, f"{P}-t201-table"),
            fig204, the_map, store, ""]


@callback(
    Output(f"{P}-headline", "children"),
    Output(f"{P}-indices", "figure"),
    Output(f"{P}-ranking", "children"),
    Output(f"{P}-bands", "children"),
    Output(f"{P}-table201", "children"),
    Output(f"{P}-fig204", "figure"),
    Output(f"{P}-map", "figure"),
    Output(f"{P}-results", "data"),
    Output(f"{P}-compute-feedback", "children"),
    Input(f"{P}-compute", "n_clicks"),
    Input(f"{P}-map_output", "value"),
    [State(f"{P}-{n}", "value") for n in DESIGN],
    [State(f"{P}-{n}", "value") for n in SIZING if n != "map_output"],
)
def compute(_n, map_output, *args):
    design = dict(zip(DESIGN, args[:len(DESIGN)], strict=True))
    values = dict(zip([n for n in SIZING if n != "map_output"], args[len(DESIGN):],
                      strict=True))
    return sizing_results(design, {**values, "map_output": map_output})


def download_payload(key: str | None, stored: dict | None):
    import io

    import pandas as pd

    names = {"indices": "sobol_indices.csv", "table201": "table201_bands.csv",
             "fig204": "fig204_bands.csv", "map": "dominant_input_map.csv"}
    if key not in names:
        return None, ""
    if not stored or not stored.get(key):
        return None, "Nothing computed to download yet: press Compute."
    frame = pd.read_json(io.StringIO(stored[key]), orient="split")
    return (dcc.send_data_frame(frame.to_csv, names[key], index=False),
            f"{names[key]}: {len(frame):,} rows, {len(frame.columns)} columns.")


@callback(
    Output(f"{P}-download", "data"),
    Output(f"{P}-download-status", "children"),
    [Input(f"{P}-download-{k}", "n_clicks") for k in ("indices", "table201", "fig204", "map")],
    State(f"{P}-results", "data"),
    prevent_initial_call=True,
)
def download(*args):
    trigger = dash.ctx.triggered_id or ""
    data, status = download_payload(str(trigger).removeprefix(f"{P}-download-"), args[-1])
    return (data if data is not None else no_update), status


# ------------------------------------------------------------------------------ screening


@callback(Output(f"{M}-design", "data"), [Input(f"{P}-{n}", "value") for n in DESIGN])
def keep_design(*values):
    return dict(zip(DESIGN, values, strict=True))


def check_screening(values: dict, design: dict) -> list:
    inputs = parse_screening(values, design or {})
    e = inputs.errors
    statement = ""
    if e["trajectories"] is None and e["flights"] is None and not e["factors"]:
        statement = "This screening flies " + flight_statement(
            inputs.params["trajectories"], len(inputs.params["factors"]),
            inputs.params["flights"]) + "."
    return [e["aircraft"] or "", e["factors"] or "", e["trajectories"] is not None,
            e["trajectories"] or "", e["flights"] is not None, e["flights"] or "",
            e["mseed"] is not None, e["mseed"] or "", statement, not inputs.valid]


@callback(
    Output(f"{M}-aircraft-feedback", "children"), Output(f"{M}-factors-feedback", "children"),
    Output(f"{M}-trajectories", "invalid"), Output(f"{M}-trajectories-feedback", "children"),
    Output(f"{M}-flights", "invalid"), Output(f"{M}-flights-feedback", "children"),
    Output(f"{M}-mseed", "invalid"), Output(f"{M}-mseed-feedback", "children"),
    Output(f"{M}-availability", "children"), Output(f"{M}-run", "disabled"),
    [Input(f"{M}-{k}", "value") for k in SCREEN],
    Input(f"{M}-design", "data"),
)
def check_screen(*args):
    return check_screening(dict(zip(SCREEN, args[:-1], strict=True)), args[-1])


def choose_job(svc, n_clicks, values, ids, current, fill) -> list:
    return jui.choose_job(svc, n_clicks, values, ids, current, fill,
                          parse_inputs=lambda v: parse_screening(v, v.get("design") or {}),
                          texts_of_params=screening_texts_of_params, kinds=("sensitivity",),
                          inputs=SCREEN, noun="screening")


jui.register_job_callbacks(M, SCREEN, choose_job, hidden=["design"])


def screening_view(svc, done: dict | None, output: str) -> list:
    """The screening's outcome line, figure, table and the results' style."""
    if not done:
        return ["", no_update, "", HIDDEN_STYLE]
    if not done.get("has_result"):
        return [dbc.Alert(f"Run {done['id']} {done['status']} without flights to show.",
                          color="secondary", class_name="py-2 small"), no_update, "",
                HIDDEN_STYLE]
    res = svc.result(done["id"], tables=[])
    summary = res.summary
    table = morris_frame(summary)
    outcomes = ", ".join(f"{n} {k.replace('_', ' ')}" for k, n in
                         (summary.get("outcomes") or {}).items())
    head = (f"{summary.get('flights', 0):,} of {summary.get('flights_planned', 0):,} flights "
            f"at {summary.get('points', 0)} of {summary.get('points_planned', 0)} points"
            + (f" ({outcomes})" if outcomes else "") + ".")
    if table is None:
        return [dbc.Alert([html.Strong(head), " " + summary.get("morris_note", "")],
                          color="warning", class_name="py-2 small"), no_update, "",
                HIDDEN_STYLE]
    unit = MORRIS_OUTPUT_UNITS.get(output, "-")
    fig = sensitivity_figures.morris_figure(table, output, unit)
    part = table[table["output"] == output].sort_values("mu_star", ascending=False)
    view = part.assign(**{c: [fmt(v) for v in part[c]] for c in ("mu", "mu_star", "sigma",
                                                                 "mu_star_conf")},
                       range=[f"{lo:g} to {hi:g} {u}" for lo, hi, u in
                              zip(part["low"], part["high"], part["unit"], strict=True)],
                       used=[f"{u} of {t}" for u, t in zip(part["effects_used"],
                                                          part["effects_total"], strict=True)])
    per = f"[{unit} per step]"
    view = view[["label", "range", "mu_star", "mu_star_conf", "mu", "sigma", "used"]].rename(
        columns={"label": "factor", "mu_star": f"mu* {per}", "mu_star_conf": "mu* 95 % ±",
                 "mu": f"mu {per}", "sigma": f"sigma {per}", "used": "effects used"})
    top = part.iloc[0]
    lead = (f"For {output.replace('_', ' ')}, {top['label']} matters most (mu* "
            f"{fmt(top['mu_star'])} ± {fmt(top['mu_star_conf'])} {unit} per step of "
            f"{int(res.params.get('levels', 4))} levels)." if top["mu_star"] > 0 else
            f"No factor moved {output.replace('_', ' ')} in these flights.")
    return [dbc.Alert([html.Strong(head), html.Div(lead, className="small")],
                      color="success", class_name="py-2 mb-1", id=f"{M}-outcome-alert"),
            fig, _small_table(view, f"{M}-morris-table"), SHOWN]


@callback(
    Output(f"{M}-outcome", "children"),
    Output(f"{M}-figure", "figure"),
    Output(f"{M}-table", "children"),
    Output(f"{M}-results", "style"),
    Output(f"{M}-download-button", "disabled"),
    Input(f"{M}-done", "data"),
    Input(f"{M}-output", "value"),
)
def screening_results(done, output):
    out = screening_view(jui.service(), done, output)
    return [*out, out[-1] is HIDDEN_STYLE]


def screening_download(svc, done):
    if not done or not done.get("has_result"):
        return None, "No finished screening to download."
    res = svc.result(done["id"], tables=[])
    table = morris_frame(res.summary)
    if table is None:
        return None, "The screening has no Morris table yet (not every point was flown)."
    name = f"morris_{res.id}.csv"
    return (dcc.send_data_frame(table.to_csv, name, index=False),
            f"{name}: {len(table):,} rows (outputs x factors).")


jui.register_download_callback(M, screening_download)


@callback(
    Output(f"{P}-query", "data"),
    Output(f"{P}-link", "children"),
    [Input(f"{P}-{n}", "value") for n in DESIGN],
    [Input(f"{P}-{n}", "value") for n in SIZING],
    [Input(f"{M}-{n}", "value") for n in SCREEN],
    Input(f"{M}-job", "data"),
)
def link(*args):
    design = dict(zip(DESIGN, args[:len(DESIGN)], strict=True))
    rest = args[len(DESIGN):]
    texts = dict(zip(SIZING + SCREEN, rest[:-1], strict=True))
    query = encode_query(query_of(design, texts, jui.check_run_id(rest[-1])))
    return query, f"/sensitivity{query}"


jui.register_url_sync(P)
