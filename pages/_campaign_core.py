"""What the Landing campaign page shows, as plain Python: inputs in, job params or messages out;
a finished campaign's flights in, the Table 20.3 comparison and the touch-down figure out.

The page submits the ``campaign`` job kind (needs ``simulation.cycle.flight_row``; until it exists
the page says so beside the Run button). A link with ``kind=selftest_campaign`` submits the
job layer's test-only fake campaign instead, when that kind is registered
(``AWE_JOBS_SELFTEST=1``): it exercises progress and cancel with flights of ``sleep_ms`` each.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path
from typing import Any

import dash_bootstrap_components as dbc
import pandas as pd
from dash import dcc, html

from ._forms import as_text, format_value, parse_number, parse_winds
from ._jobs_ui import JobInputs

__all__ = [
    "AIRCRAFT", "CONTROLLERS", "DISTURBANCES", "DEFAULTS", "KINDS", "PAGE_KINDS",
    "parse_inputs", "parse_query", "query_of", "texts_of_params", "flights_frame",
    "summary_frame", "comparison_frame", "COMPARED", "csv_name", "table_203",
    "chapter_only", "design_campaign_link", "design_summary_text", "DESIGN_PREFIX",
    "DIFFERENCES", "full_note", "differences_note",
]

AIRCRAFT = {"heavy": "heavy (8 kg/m²)", "light": "light (3.8 kg/m²)",
            "design": "the sized design of the link"}
#: a sized design's inputs travel as ``design.<SizingInputs field>`` (as on the Simulate page)
DESIGN_PREFIX = "design."
CONTROLLERS = {"chapter": "the chapter's controller", "scheduled": "gain-scheduled",
               "scheduled+go-around": "gain-scheduled with go-around"}
DISTURBANCES = {"uniform": "uniform (the chapter's)", "dryden": "Dryden (MIL-F-8785C)",
                "none": "none"}
KINDS = ("campaign", "selftest_campaign")
PAGE_KINDS = KINDS
DEFAULTS = {"aircraft": "heavy,light", "winds": "0,2,4,6", "flights": "10", "seed": "1",
            "controller": "chapter", "disturbance": "uniform", "kind": "campaign",
            "sleep_ms": "5"}
MAX_FLIGHTS = 2000
#: the columns simulation.campaign.summarise needs, filled with NaN when a kind lacks them
FLIGHT_COLUMNS = ("aircraft", "wind_ms", "outcome", "touchdown_x_m", "touchdown_y_m",
                  "landing_speed_ms")


def _design_texts(value: object) -> dict[str, str]:
    """The design's field texts (SizingInputs field -> text), the sizing's defaults filled in."""
    from ._forms import DEFAULT_TEXTS

    given = value if isinstance(value, dict) else {}
    return {k: as_text(given.get(k, v)) for k, v in DEFAULT_TEXTS.items()}


def design_campaign_link(texts: dict[str, object]) -> str:
    """The Landing campaign page's link for a design given by the Sizing page's field texts."""
    from ._forms import encode_query, field_query

    return "/campaign" + encode_query({
        "aircraft": "design", "controller": "scheduled+go-around",
        **{DESIGN_PREFIX + k: v for k, v in field_query(
            {k: as_text(v) for k, v in texts.items()}).items()}})


def design_summary_text(design_texts: dict[str, str]) -> str:
    """The design in a few symbols (what the campaign page shows of it)."""
    from ._forms import FIELDS

    keys = ("wingspan_m", "wing_loading_kg_m2", "rail_length_m", "aspect_ratio",
            "lift_coefficient")
    return ", ".join(f"{FIELDS[k].symbol} = {design_texts.get(k, '?')} {FIELDS[k].unit}"
                     .replace(" –", "") for k in keys)


def _aircraft_list(value: object) -> list[str]:
    if isinstance(value, list | tuple):
        return [str(v) for v in value]
    return [v.strip() for v in as_text(value).split(",") if v.strip()]


def parse_inputs(values: dict[str, object]) -> JobInputs:
    """Check each input: aircraft (one or both), winds (a comma list in m/s), flights per wind
    (an integer), seed, controller; the job layer's own checks are applied on top."""
    texts = {k: values.get(k, DEFAULTS[k]) for k in DEFAULTS}
    aircraft = _aircraft_list(texts["aircraft"])
    texts["aircraft"] = aircraft
    for k in DEFAULTS:
        if k != "aircraft":
            texts[k] = as_text(texts[k])
    errors: dict[str, str | None] = {k: None for k in DEFAULTS}
    design_texts = _design_texts(values.get("design"))
    texts["design"] = design_texts
    design: dict[str, float] = {}
    if not aircraft:
        errors["aircraft"] = "choose at least one aircraft"
    elif any(a not in AIRCRAFT for a in aircraft):
        errors["aircraft"] = ("aircraft=" + ",".join(aircraft) + " is not allowed: heavy, "
                              "light, both, or the sized design")
    elif "design" in aircraft and len(aircraft) > 1:
        errors["aircraft"] = ("a sized design flies its campaign alone: uncheck heavy and "
                              "light (or the design)")
    elif "design" in aircraft:
        from ._forms import design_job_params

        design, bad = design_job_params(design_texts)
        if bad:
            errors["aircraft"] = (f"the design's {next(iter(bad.values()))} (edit it on the "
                                  "Sizing page)")
    winds, errors["winds"] = parse_winds(texts["winds"])
    counts = {}
    for name, label, lo in (("flights", "flights per wind", 1), ("seed", "seed", 0),
                            ("sleep_ms", "sleep per fake flight", 0)):
        try:
            x = parse_number(texts[name])
        except ValueError as err:
            errors[name] = f"{label} {err}" + (f": {texts[name]!r}" if texts[name] else "")
            continue
        if not (x.is_integer() and x >= lo):
            errors[name] = f"{label} = {texts[name]} is not allowed: must be an integer ≥ {lo}"
            continue
        counts[name] = int(x)
    if "flights" in counts and winds and aircraft and errors["aircraft"] is None:
        total = counts["flights"] * len(winds) * len(aircraft)
        if total > MAX_FLIGHTS:
            errors["flights"] = (f"{counts['flights']} flights × {len(winds)} winds × "
                                 f"{len(aircraft)} aircraft is {total:,} flights: at most "
                                 f"{MAX_FLIGHTS:,} per campaign")
    if texts["controller"] not in CONTROLLERS:
        errors["controller"] = (f"controller={texts['controller']!r} is not allowed: must be one "
                                "of " + ", ".join(CONTROLLERS))
    if texts["disturbance"] not in DISTURBANCES:
        errors["disturbance"] = (f"disturbance={texts['disturbance']!r} is not allowed: must be "
                                 "one of " + ", ".join(DISTURBANCES))
    if texts["kind"] not in KINDS:
        errors["kind"] = f"kind={texts['kind']!r} is not allowed: must be one of " + ", ".join(
            KINDS)
    out = JobInputs(texts=texts, errors=errors,
                         kind=texts["kind"] if texts["kind"] in KINDS else "campaign")
    if out.valid:
        if out.kind == "campaign":
            out.params = {"aircraft": aircraft, "wind": winds, "flights": counts["flights"],
                          "seed": counts["seed"], "controller": texts["controller"],
                          "disturbance": texts["disturbance"]}
            if design:
                out.params["design"] = design
        else:  # the fake campaign has no aircraft or controller; one flight a chunk
            out.params = {"wind": winds, "flights": counts["flights"] * len(aircraft),
                          "seed": counts["seed"], "sleep_ms": counts["sleep_ms"],
                          "chunk_flights": 1}
    return out


def parse_query(query: dict[str, str]) -> tuple[dict[str, Any], str | None, list[str]]:
    texts: dict[str, Any] = {k: str(query.get(k, v)) for k, v in DEFAULTS.items()}
    texts["aircraft"] = _aircraft_list(texts["aircraft"])
    texts["design"] = _design_texts({k[len(DESIGN_PREFIX):]: v for k, v in query.items()
                                     if k.startswith(DESIGN_PREFIX)})
    unknown = sorted(k for k in set(query) - set(DEFAULTS) - {"run"}
                     if not (k.startswith(DESIGN_PREFIX)
                             and k[len(DESIGN_PREFIX):] in texts["design"]))
    notes = ["Ignored unknown parameters in the link: " + ", ".join(unknown)] if unknown else []
    return texts, query.get("run") or None, notes


def query_of(texts: dict[str, Any], run_id: str | None) -> dict[str, str]:
    out = {}
    for k, default in DEFAULTS.items():
        value = ",".join(_aircraft_list(texts.get(k))) if k == "aircraft" else as_text(texts.get(k))
        if value != default:
            out[k] = value
    if "design" in _aircraft_list(texts.get("aircraft")):
        from ._forms import field_query

        out.update({DESIGN_PREFIX + k: v
                    for k, v in field_query(_design_texts(texts.get("design"))).items()})
    if run_id:
        out["run"] = run_id
    return out


def texts_of_params(kind: str, params: dict[str, Any]) -> dict[str, Any]:
    """The inputs that reproduce a campaign's parameters (reopening it)."""
    texts: dict[str, Any] = dict(DEFAULTS, kind=kind if kind in KINDS else "campaign")
    texts["aircraft"] = _aircraft_list(DEFAULTS["aircraft"])
    wind = params.get("wind")
    winds = wind if isinstance(wind, list) else [wind] if wind is not None else []
    if winds:
        texts["winds"] = ",".join(format_value(float(w)) for w in winds)
    if kind == "campaign":
        if params.get("aircraft"):
            texts["aircraft"] = _aircraft_list(params["aircraft"])
        if isinstance(params.get("controller"), str):
            texts["controller"] = params["controller"]
        if isinstance(params.get("disturbance"), str):
            texts["disturbance"] = params["disturbance"]
        if isinstance(params.get("design"), dict):
            from studies import DESIGN_OPTIONS

            texts["design"] = _design_texts({
                DESIGN_OPTIONS[k]: format_value(float(v)) for k, v in params["design"].items()
                if k in DESIGN_OPTIONS and isinstance(v, int | float)})
        n = params.get("flights")
    else:
        texts["aircraft"] = ["heavy"]  # one stand-in aircraft: flights per wind as submitted
        n = params.get("flights")
        if isinstance(params.get("sleep_ms"), int | float):
            texts["sleep_ms"] = format_value(float(params["sleep_ms"]))
    if isinstance(n, int):
        texts["flights"] = str(n)
    if isinstance(params.get("seed"), int):
        texts["seed"] = str(params["seed"])
    return texts


def flights_frame(flights: pd.DataFrame) -> pd.DataFrame:
    """The flights table with every column the summary and the figure need (a fake campaign
    has no aircraft: it is called 'selftest')."""
    out = flights.copy()
    for col in FLIGHT_COLUMNS:
        if col not in out:
            out[col] = "selftest" if col == "aircraft" else math.nan
    return out


def summary_frame(flights: pd.DataFrame) -> pd.DataFrame:
    """Table 20.3 layout of the flights (``simulation.campaign.summarise``)."""
    from simulation.campaign import summarise

    return summarise(flights_frame(flights))


#: compared columns: ours -> (label, unit)
COMPARED = {
    "mean_x_m": ("X mean", "m"), "std_x_m": ("X std", "m"),
    "mean_y_m": ("Y mean", "m"), "std_y_m": ("Y std", "m"),
    "mean_speed_ms": ("V mean", "m/s"), "std_speed_ms": ("V std", "m/s"),
    "failure_pct": ("failures", "%"),
}


def comparison_frame(ours: pd.DataFrame) -> pd.DataFrame:
    """Our Table 20.3 rows with the chapter's beside them (``<col>`` and ``<col>_chapter``),
    rows of the chapter we did not fly left out; ``landed_pct`` and ``off_rails_pct`` ours."""
    from simulation.reference import table_20_3

    chapter = table_20_3().rename(columns={c: f"{c}_chapter" for c in COMPARED})
    merged = ours.merge(chapter, on=["aircraft", "wind_ms"], how="left")
    cols = ["aircraft", "wind_ms", "flights", "landed_pct", "off_rails_pct"]
    for c in COMPARED:
        cols += [c, f"{c}_chapter"]
    return merged[cols]


def chapter_only() -> pd.DataFrame:
    """Table 20.3's rows with no flights of ours (what the page shows before a campaign)."""
    from simulation.reference import table_20_3

    rows = table_20_3()[["aircraft", "wind_ms"]].copy()
    rows["flights"] = 0
    for col in ("landed_pct", "off_rails_pct", *COMPARED):
        rows[col] = math.nan
    return rows


def csv_name(kind: str, run_id: str) -> str:
    return f"{kind}_flights_{run_id[:8]}.csv"


# ----------------------------------------------------------------------------- components


def _fmt(value: object, digits: int = 3) -> str:
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return str(value)
    return "–" if not math.isfinite(x) else f"{x:.{digits}g}"


#: decimals of each compared column, as the chapter prints them (X 2, Y 3, V 1, std V 2):
#: fixed places keep the columns narrow where 3 significant digits would print -0.00482
DECIMALS = {"mean_x_m": 2, "std_x_m": 2, "mean_y_m": 3, "std_y_m": 3, "mean_speed_ms": 1,
            "std_speed_ms": 2}


def _fixed(value: object, column: str) -> str:
    """A compared value to its column's decimals ('–' when missing; no '-0.00')."""
    if column not in DECIMALS:
        return _fmt(value)
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return str(value)
    if not math.isfinite(x):
        return "–"
    text = f"{x:.{DECIMALS[column]}f}"
    return text.lstrip("-") if float(text) == 0.0 else text


def table_203(summary, table_id: str):
    """Our Table 20.3 beside the chapter's, as an HTML table narrow enough for the page's
    results column (assets/jobs.css wraps its headers)."""
    frame = comparison_frame(summary)
    head = html.Thead([
        html.Tr([html.Th("aircraft", rowSpan=2), html.Th(["v_w", html.Br(), "[m/s]"], rowSpan=2),
                 html.Th("flights", rowSpan=2), html.Th(["landed", html.Br(), "[%]"], rowSpan=2),
                 html.Th(["off rails", html.Br(), "[%]"], rowSpan=2),
                 *[html.Th(f"{label} [{unit}]", colSpan=2, className="text-center")
                   for label, unit in COMPARED.values()]]),
        html.Tr([html.Th(t, className="small") for _ in COMPARED for t in ("ours", "ch.")]),
    ])
    body = html.Tbody([html.Tr([
        html.Td(r["aircraft"]), html.Td(_fmt(r["wind_ms"])), html.Td(int(r["flights"])),
        html.Td(_fmt(r["landed_pct"])), html.Td(_fmt(r["off_rails_pct"])),
        *[cell for c in COMPARED for cell in (
            html.Td(_fixed(r[c], c), className="num"),
            html.Td(_fixed(r[f"{c}_chapter"], c), className="num text-muted"))],
    ]) for _, r in frame.iterrows()])
    return html.Div(dbc.Table([head, body], size="sm", bordered=True, hover=True,
                              class_name="small table-203 mb-1", id=table_id),
                    className="table-responsive", id=f"{table_id}-box")


# ------------------------------------------------------------ why ours differs from Table 20.3

#: docs/simulation.md, where the differences from Table 20.3 are measured and explained
SIMULATION_NOTE = Path(__file__).resolve().parents[1] / "docs" / "simulation.md"
#: the note's passages shown in full on the page: (first line starts with, ends before)
NOTE_PASSAGES = (
    ("* **Landing speed** over the ground", "## Figures of the full cycle"),
    ("* The chapter controller lands wider along the rails than Table 20.3", "\n* "),
)

#: the reasons, in a few lines (the figures are the note's, docs/simulation.md)
DIFFERENCES = (
    ("Landing speed: ", "ours lands near the trim airspeed (10-11 m/s light, 15-15.6 m/s heavy "
     "at zero wind); the chapter's 16.2 and 17.1 m/s suggest its aircraft sped up on the "
     "glide, as ours did before the approach tension was added."),
    ("Spread along the rails (std X): ", "Eq. (20.17) aims at a point, so height errors in "
     "the last metres move the touch-down: ours 0.3-0.95 m; the chapter's 0.03 m (light, "
     "0 m/s) is a 2-mm height error at the end of a 4.5° glide, out of reach in our gusts."),
    ("Across the rails and failures: ", "std Y 0.006-0.069 m against 0.013-0.034 m; the "
     "chapter's heavy aircraft stalls in 4 % at 4-6 m/s, ours not. Its failures are stalls, "
     "ours every stall, crash, tether break and timeout."),
    ("Controller: ", "the chapter's laws with LQR weights and gains of our own (it prints "
     "none), a heading-error limit and our approach guidance constants."),
)


@functools.lru_cache(maxsize=1)
def full_note() -> str:
    """The passages of docs/simulation.md on Table 20.3, as Markdown ('' when the file or a
    passage is missing: the page then names the file instead)."""
    try:
        text = SIMULATION_NOTE.read_text(encoding="utf-8")
    except OSError:
        return ""
    parts = []
    for first, end in NOTE_PASSAGES:
        start = text.find(first)
        if start < 0:
            return ""
        stop = text.find(end, start + len(first))
        parts.append(text[start:stop if stop >= 0 else len(text)].rstrip())
    # the passages speak of "the figures below": say where they are
    return "\n".join(parts) + ("\n\nEvery campaign's figures: docs/simulation.md, 'Figures "
                               "of the full cycle'.")


def differences_note(prefix: str):
    """Why ours differs from Table 20.3, in a few lines, and the full note folded beneath."""
    note = full_note()
    full = (dcc.Markdown(note, className="small mb-0 mt-1", id=f"{prefix}-note-text")
            if note else html.P("See docs/simulation.md ('What differs from the issue and "
                                "why') in the repository.", className="small mb-0"))
    return html.Div([
        html.H6("Why ours differs from the chapter's", className="mb-1 mt-2"),
        html.Ul([html.Li([html.Strong(head), text]) for head, text in DIFFERENCES],
                className="small mb-1 ps-3"),
        html.Details([html.Summary("The full note (docs/simulation.md)", className="small"),
                      full],
                     id=f"{prefix}-note", className="mb-2"),
    ], id=f"{prefix}-differences")
