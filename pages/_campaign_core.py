"""What the Landing campaign page shows, as plain Python: inputs in, job params or messages out;
a finished campaign's flights in, the Table 20.3 comparison, the touch-down figure and, for a
campaign over several turbulence intensities, the landing envelope out.

The turbulence inputs (model; the uniform model's amplitude and period; Dryden's intensities) are
parsed here for this page, the Design study page and the Simulate page (:func:`parse_turbulence`).

The page submits the ``campaign`` job kind (needs ``simulation.campaign.flight_row``; until it
exists the page says so beside the Run button). A link with ``kind=selftest_campaign`` submits the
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

from ._forms import (
    LAUNCH_CONTROLLERS,
    LAUNCH_LIMIT,
    as_text,
    format_value,
    parse_launch_limit,
    parse_number,
    parse_winds,
)
from ._jobs_ui import JobInputs

__all__ = [
    "AIRCRAFT", "CONTROLLERS", "DISTURBANCES", "DEFAULTS", "KINDS", "PAGE_KINDS",
    "parse_inputs", "parse_query", "query_of", "texts_of_params", "flights_frame",
    "summary_frame", "comparison_frame", "COMPARED", "csv_name", "table_203",
    "chapter_only", "design_campaign_link", "design_summary_text", "DESIGN_PREFIX",
    "DIFFERENCES", "full_note", "differences_note", "TURBULENCE_TEXTS", "TURBULENCE_DEFAULTS",
    "TURBULENCE_FIELDS", "parse_turbulence", "turbulence_query", "turbulence_texts_of_params",
    "turbulence_words", "parse_threshold", "envelope_of_run", "envelope_edge_lines",
    "envelope_table_view", "ENVELOPE_HINT", "VIEW_DEFAULTS", "launch_refusals",
    "outcome_headline", "run_figures_line",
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
#: the turbulence inputs' texts: the uniform model's amplitude [% of v_w] and period [s], the
#: Dryden intensities (levels or W20 in m/s; auto = max(v_w, 3 m/s)); the job kinds' defaults,
#: which are also what a run stored before the choice flew
TURBULENCE_DEFAULTS = {"gust_amplitude": "30", "gust_period": "2", "turbulence": "auto"}
TURBULENCE_TEXTS = tuple(TURBULENCE_DEFAULTS)
DEFAULTS = {"aircraft": "heavy,light", "winds": "0,2,4,6", "flights": "10", "seed": "1",
            "controller": "chapter", "disturbance": "uniform", **TURBULENCE_DEFAULTS,
            # empty: the launch decision's default (the gain-scheduled controllers only)
            LAUNCH_LIMIT: "",
            "kind": "campaign", "sleep_ms": "5"}
#: what the link carries besides the job's inputs: the envelope's threshold [%], which redraws
#: the edge of a finished campaign without running it again
VIEW_DEFAULTS = {"threshold": "98"}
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
    turbulence = parse_turbulence(texts, errors, many=True)
    levels = len(turbulence.get("turbulence") or [None])
    if "flights" in counts and winds and aircraft and errors["aircraft"] is None:
        total = counts["flights"] * len(winds) * len(aircraft) * levels
        if total > MAX_FLIGHTS:
            errors["flights"] = (f"{counts['flights']} flights × {len(winds)} winds × "
                                 f"{len(aircraft)} aircraft"
                                 + (f" × {levels} intensities" if levels > 1 else "")
                                 + f" is {total:,} flights: at most {MAX_FLIGHTS:,} per "
                                 "campaign")
    if texts["controller"] not in CONTROLLERS:
        errors["controller"] = (f"controller={texts['controller']!r} is not allowed: must be one "
                                "of " + ", ".join(CONTROLLERS))
    # the launch decision: the gain-scheduled controllers' only (the field is hidden otherwise)
    launch_limit = None
    if texts["controller"] in LAUNCH_CONTROLLERS and texts["kind"] == "campaign":
        launch_limit, errors[LAUNCH_LIMIT] = parse_launch_limit(texts[LAUNCH_LIMIT])
    if texts["kind"] not in KINDS:
        errors["kind"] = f"kind={texts['kind']!r} is not allowed: must be one of " + ", ".join(
            KINDS)
    out = JobInputs(texts=texts, errors=errors,
                         kind=texts["kind"] if texts["kind"] in KINDS else "campaign")
    if out.valid:
        if out.kind == "campaign":
            out.params = {"aircraft": aircraft, "wind": winds, "flights": counts["flights"],
                          "seed": counts["seed"], "controller": texts["controller"],
                          **turbulence}
            if launch_limit is not None:
                out.params[LAUNCH_LIMIT] = launch_limit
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
    texts.update({k: str(query.get(k, v)) for k, v in VIEW_DEFAULTS.items()})
    unknown = sorted(k for k in set(query) - set(DEFAULTS) - set(VIEW_DEFAULTS) - {"run"}
                     if not (k.startswith(DESIGN_PREFIX)
                             and k[len(DESIGN_PREFIX):] in texts["design"]))
    notes = ["Ignored unknown parameters in the link: " + ", ".join(unknown)] if unknown else []
    return texts, query.get("run") or None, notes


def query_of(texts: dict[str, Any], run_id: str | None) -> dict[str, str]:
    """The link's parameters: the inputs that differ from the defaults (of the turbulence,
    the chosen model's own only), the envelope's threshold, then the run id."""
    out = {}
    for k, default in DEFAULTS.items():
        if k in ("disturbance", *TURBULENCE_TEXTS):
            continue
        if k == LAUNCH_LIMIT and as_text(texts.get("controller")) not in LAUNCH_CONTROLLERS:
            continue  # no launch decision: the field is hidden
        value = ",".join(_aircraft_list(texts.get(k))) if k == "aircraft" else as_text(
            texts.get(k, default))
        if value != default:
            out[k] = value
    out.update(turbulence_query(texts))
    out.update({k: as_text(texts.get(k, v)) for k, v in VIEW_DEFAULTS.items()
                if as_text(texts.get(k, v)) != v})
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
        texts.update(turbulence_texts_of_params(params))
        limit = params.get(LAUNCH_LIMIT)
        if isinstance(limit, int | float) and not isinstance(limit, bool):
            texts[LAUNCH_LIMIT] = format_value(float(limit))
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


# ------------------------------------------------------------------------- the stated turbulence

#: the turbulence inputs: name -> (label, unit, what is allowed in words); the Dryden field's
#: words are the campaign's (several intensities) and the study's (one)
TURBULENCE_FIELDS = {
    "gust_amplitude": ("gust amplitude", "% of v_w", "from 0 to 100 % of the wind (the "
                       "chapter's 30 %)"),
    "gust_period": ("gust period", "s", "from 0.05 to 60 s (the chapter's 2 s)"),
    "turbulence": ("Dryden intensity W20", "m/s or level", "light (15 kt = 7.7 m/s), moderate "
                   "(30 kt = 15.4 m/s), severe (45 kt = 23.2 m/s), a W20 from 0 to 40 m/s, or "
                   "auto (W20 = max(v_w, 3 m/s))"),
}
#: which turbulence inputs each model reads
MODEL_INPUTS = {"uniform": ("gust_amplitude", "gust_period"), "dryden": ("turbulence",),
                "none": ()}
_NUMBER_RANGES = {"gust_amplitude": (0.0, 100.0), "gust_period": (0.05, 60.0)}


def _intensity(part: str) -> float | str | None:
    """One Dryden intensity as the job takes it: a level's name, W20 in m/s, None for auto;
    raises ValueError."""
    from simulation.turbulence import LEVELS_W20_MS, MAX_W20_MS

    text = part.strip().lower()
    if text == "auto":
        return None
    if text in LEVELS_W20_MS:
        return text
    x = parse_number(text.removesuffix("m/s").strip())
    if not (math.isfinite(x) and 0.0 <= x <= MAX_W20_MS):
        raise ValueError("out of range")
    return x


def parse_turbulence(texts: dict[str, Any], errors: dict[str, str | None],
                     many: bool) -> dict[str, Any]:
    """The stated turbulence as job params (``disturbance``, ``gust_amplitude`` as a fraction,
    ``gust_period``, ``turbulence``: a list with ``many``, one value otherwise); a message beside
    each bad input in ``errors``. Only the chosen model's inputs are read, and a value equal
    to the job kind's default is left out (the kind fills it in and stores it with the run)."""
    model = texts["disturbance"]
    if model not in DISTURBANCES:
        errors["disturbance"] = (f"turbulence model {model!r} is not allowed: one of "
                                 + ", ".join(DISTURBANCES))
        return {}
    out: dict[str, Any] = {"disturbance": model}
    for name in MODEL_INPUTS[model]:
        label, unit, allowed = TURBULENCE_FIELDS[name]
        text = as_text(texts.get(name))
        if name == "turbulence":
            parts = text.split(",") if text else ["auto"]
            try:
                values = list(dict.fromkeys(_intensity(p) for p in parts))
            except ValueError:
                bad = next(p.strip() for p in parts if not _is_intensity(p))
                many_words = ("; one or several, separated by commas (e.g. 0,light,moderate)"
                              if many else "")
                errors[name] = (f"{label} {bad!r} is not allowed: must be {allowed}"
                                f"{many_words}" if bad else f"{label}: an intensity is empty "
                                f"in {text!r}; each must be {allowed}{many_words}")
                continue
            if not many and len(values) > 1:
                errors[name] = (f"{label} = {text}: a flight flies one intensity (the "
                                "Landing campaign and Design study pages fly several)")
                continue
            if values != [None]:  # auto alone: the job's default
                out[name] = values if many else values[0]
            continue
        lo, hi = _NUMBER_RANGES[name]
        try:
            x = parse_number(text)
        except ValueError as err:
            errors[name] = (f"{label} {err}" + (f": {text!r}" if text else "")
                            + f"; must be a number {allowed}")
            continue
        if not (math.isfinite(x) and lo <= x <= hi):
            errors[name] = f"{label} = {text} {unit} is not allowed: must be {allowed}"
            continue
        value = x / 100.0 if name == "gust_amplitude" else x
        if value != {"gust_amplitude": 0.3, "gust_period": 2.0}[name]:
            out[name] = value
    return out


def _is_intensity(part: str) -> bool:
    try:
        _intensity(part)
    except ValueError:
        return False
    return True


def turbulence_query(texts: dict[str, Any]) -> dict[str, str]:
    """The link's turbulence parameters: the model when not the default, and the chosen
    model's own inputs that differ from their defaults."""
    model = as_text(texts.get("disturbance", DEFAULTS["disturbance"]))
    out = {"disturbance": model} if model != DEFAULTS["disturbance"] else {}
    for name in MODEL_INPUTS.get(model, ()):
        value = as_text(texts.get(name, TURBULENCE_DEFAULTS[name]))
        if value != TURBULENCE_DEFAULTS[name]:
            out[name] = value
    return out


def _intensity_text(w20: object) -> str:
    """A stored W20 [m/s] as the field shows it: a level's name where it is one."""
    from simulation.turbulence import LEVELS_W20_MS

    if w20 is None:
        return "auto"
    if isinstance(w20, str):
        return w20
    level = [n for n, w in LEVELS_W20_MS.items() if abs(w - float(w20)) < 1e-6]
    return level[0] if level else format_value(float(w20))


def turbulence_texts_of_params(params: dict[str, Any]) -> dict[str, str]:
    """The turbulence inputs' texts of a run (one stored before the choice: the chapter's
    uniform model, 30 %, 2 s)."""
    texts = {"disturbance": DEFAULTS["disturbance"], **TURBULENCE_DEFAULTS}
    if isinstance(params.get("disturbance"), str):
        texts["disturbance"] = params["disturbance"]
    amp, period = params.get("gust_amplitude"), params.get("gust_period")
    if isinstance(amp, int | float) and not isinstance(amp, bool):
        texts["gust_amplitude"] = format_value(round(100.0 * amp, 10))
    if isinstance(period, int | float) and not isinstance(period, bool):
        texts["gust_period"] = format_value(float(period))
    w20 = params.get("turbulence")
    values = w20 if isinstance(w20, list) else [w20]
    if values and all(v is None or isinstance(v, str | int | float) for v in values):
        texts["turbulence"] = ",".join(_intensity_text(v) for v in values) or "auto"
    return texts


def turbulence_words(params: dict[str, Any]) -> str:
    """A run's stated turbulence in words (``simulation.turbulence``'s labels), as the page
    shows it beside the results: 'Dryden, light (W20 7.7 m/s)', 'uniform ±30 % ...'; several
    Dryden intensities listed; a run stored before the choice flew the uniform 30 %, 2 s."""
    from simulation.errors import SimulationParameterError
    from simulation.turbulence import Turbulence, intensity_label, parse_intensity

    model = str(params.get("disturbance", "uniform"))
    w20 = params.get("turbulence")
    values = w20 if isinstance(w20, list) else [w20]
    try:
        w20s = [parse_intensity(v) for v in values] or [None]
        turb = Turbulence(model, float(params.get("gust_period", 2.0)),
                          float(params.get("gust_amplitude", 0.3)), w20s[0])
    except (SimulationParameterError, TypeError, ValueError):
        return ""
    if model == "dryden" and len(w20s) > 1:
        return "Dryden (MIL-F-8785C) at " + ", ".join(intensity_label(w) for w in w20s)
    if model == "none":
        return "no turbulence (the constant nominal wind)"
    return turb.label().replace("+/-", "±").replace("Dryden,", "Dryden (MIL-F-8785C),")


def launch_refusals(flights: pd.DataFrame) -> int:
    """How many flights the launch decision kept on the rails: the aborted ones that never
    flew (flight time 0; a go-around's abort ends in the air, later)."""
    if not len(flights) or not {"outcome", "flight_time_s"} <= set(flights):
        return 0
    time = pd.to_numeric(flights["flight_time_s"], errors="coerce")
    return int(((flights["outcome"] == "aborted") & (time == 0.0)).sum())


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


def _share_text(share: float) -> str:
    """A share in per cent, to a tenth where it is not whole (97.5 %, 100 %)."""
    return f"{100 * share:.1f}".removesuffix(".0") + " %"


def outcome_headline(flights: pd.DataFrame, planned: int, partial: bool) -> tuple[str, str]:
    """The campaign's outcome in two parts: the headline (landed of flown, the share and its
    Wilson 95 % interval; a cancelled run's flights of those planned) and how the other
    flights ended."""
    from simulation.envelope import wilson_interval

    flown = int(len(flights))
    counts = flights["outcome"].value_counts().to_dict() if flown else {}
    landed = int(counts.pop("landed", 0))
    if not flown:
        head = "No flight finished"
    else:
        low, high = wilson_interval(landed, flown)
        head = (f"{landed} of {flown} flights landed on the rails: {_share_text(landed / flown)}"
                f" (95 % interval {_share_text(low)} to {_share_text(high)})")
    if partial:
        head += f"; cancelled after {flown} of the {planned} planned flights"
    rest = ", ".join(f"{n} {k.replace('_', ' ')}" for k, n in counts.items())
    others = (f"The other {flown - landed}: {rest}." if rest else
              "Every flight landed." if flown else "")
    return head, others


def comparison_frame(ours: pd.DataFrame) -> pd.DataFrame:
    """Our Table 20.3 rows with the chapter's beside them (``<col>`` and ``<col>_chapter``),
    rows of the chapter we did not fly left out; ``landed_pct`` and ``off_rails_pct`` ours."""
    from simulation.reference import table_20_3

    chapter = table_20_3().rename(columns={c: f"{c}_chapter" for c in COMPARED})
    merged = ours.merge(chapter, on=["aircraft", "wind_ms"], how="left")
    # a campaign over several turbulence intensities has a row per intensity (W20)
    cols = ["aircraft", *(["w20_ms"] if "w20_ms" in ours else []), "wind_ms", "flights",
            "landed_pct", "off_rails_pct"]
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
    results column (web/assets/jobs.css wraps its headers)."""
    frame = comparison_frame(summary)
    w20 = "w20_ms" in frame
    head = html.Thead([
        html.Tr([html.Th("aircraft", rowSpan=2),
                 *([html.Th(["W20", html.Br(), "[m/s]"], rowSpan=2)] if w20 else []),
                 html.Th(["v_w", html.Br(), "[m/s]"], rowSpan=2),
                 html.Th("flights", rowSpan=2), html.Th(["landed", html.Br(), "[%]"], rowSpan=2),
                 html.Th(["off rails", html.Br(), "[%]"], rowSpan=2),
                 *[html.Th(f"{label} [{unit}]", colSpan=2, className="text-center")
                   for label, unit in COMPARED.values()]]),
        html.Tr([html.Th(t, className="small") for _ in COMPARED for t in ("ours", "ch.")]),
    ])
    body = html.Tbody([html.Tr([
        html.Td(r["aircraft"]), *([html.Td(_fmt(r["w20_ms"]))] if w20 else []),
        html.Td(_fmt(r["wind_ms"])), html.Td(int(r["flights"])),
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

#: the runs the reasons' figures are about (docs/simulation.md): not the campaign on screen
REFERENCE_RUNS = ("The figures in these lines are those of the reference campaigns in "
                  "docs/simulation.md (the chapter's controller, seven campaigns of 50 flights "
                  "per aircraft and wind, master seeds 777, 1357, 8642, 4242 and 2024, two of "
                  "them also in Dryden turbulence), not of the run above; its own are in the "
                  "table and in the line beneath.")

#: the reasons, in a few lines (the figures are the note's, docs/simulation.md)
DIFFERENCES = (
    ("Landing speed: ", "ours lands near the trim airspeed (10-11 m/s light, 15-15.6 m/s heavy "
     "at zero wind); the chapter's 16.2 and 17.1 m/s suggest its aircraft sped up on the "
     "glide, as ours did before the approach tension was added."),
    ("Spread along the rails (std X): ", "Eq. (20.17) aims at a point, so height errors in "
     "the last metres move the touch-down: ours 0.3-0.95 m; the chapter's 0.03 m (light, "
     "0 m/s) is a 2-mm height error at the end of a 4.5° glide, out of reach in our gusts."),
    ("Across the rails and failures: ", "std Y 0.006-0.069 m against the chapter's "
     "0.013-0.034 m; the "
     "chapter's heavy aircraft stalls in 4 % at 4-6 m/s, ours not. Its failures are stalls, "
     "ours every stall, crash, tether break and timeout."),
    ("Controller: ", "the chapter's laws with LQR weights and gains of our own (it prints "
     "none), a heading-error limit and our approach guidance constants."),
)


def _span(values: pd.Series, column: str, unit: str) -> str | None:
    """A column's range over Table 20.3's rows, to the chapter's decimals ('0.005-0.048 m');
    None when no row has a value."""
    finite = pd.to_numeric(values, errors="coerce").dropna()
    if not len(finite):
        return None
    low, high = _fixed(finite.min(), column), _fixed(finite.max(), column)
    return f"{low} {unit}" if low == high else f"{low}-{high} {unit}"


def run_figures_line(summary: pd.DataFrame) -> str:
    """The run's own figures of the reasons above, over its rows of Table 20.3 (ours): std X,
    std Y, the landing speed and the failures ('' with no flight that touched down)."""
    if not len(summary):
        return ""
    parts = [f"{label} {span}" for column, label, unit in (
        ("std_x_m", "std X", "m"), ("std_y_m", "std Y", "m"),
        ("mean_speed_ms", "landing speed V", "m/s"), ("failure_pct", "failures", "%"))
        if column in summary and (span := _span(summary[column], column, unit))]
    if not parts:
        return ""
    return (f"This run's own figures, over its {len(summary)} rows of the table: "
            + ", ".join(parts) + ".")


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
        html.P(REFERENCE_RUNS, className="small text-muted mb-1", id=f"{prefix}-reference-runs"),
        html.Ul([html.Li([html.Strong(head), text]) for head, text in DIFFERENCES],
                className="small mb-1 ps-3"),
        html.P(id=f"{prefix}-differences-run", className="small mb-1"),
        html.Details([html.Summary("The full note (docs/simulation.md)", className="small"),
                      full],
                     id=f"{prefix}-note", className="mb-2"),
    ], id=f"{prefix}-differences")


# ------------------------------------------------------------------------ the landing envelope

#: shown where the envelope would be when a campaign flew one turbulence intensity
ENVELOPE_HINT = ("One turbulence intensity flown: no landing envelope. For one, choose Dryden "
                 "turbulence and give several intensities, e.g. 0,light,moderate,severe or "
                 "3,6,9,12 (m/s): the same seeds fly at each, and the page draws the landing "
                 "success against W20.")
#: the envelope table's outcome columns: (envelope_table column, header)
ENVELOPE_OUTCOMES = (("off_rails_share", "off rails"), ("aborted_share", "aborted"),
                     ("stall_share", "stall"), ("crash_share", "crash"),
                     ("tether_break_share", "tether break"), ("timeout_share", "timeout"))


def parse_threshold(text: object) -> tuple[float | None, str | None]:
    """The envelope's threshold: ``(fraction, None)`` from a percentage in (0, 100], or
    ``(None, message)``."""
    shown = as_text(text)
    try:
        x = parse_number(text)
    except ValueError as err:
        return None, (f"threshold {err}" + (f": {shown!r}" if shown else "")
                      + "; the landed share in %, e.g. 98")
    if not (math.isfinite(x) and 0.0 < x <= 100.0):
        return None, (f"threshold = {shown} % is not allowed: must be > 0 and ≤ 100 % (the "
                      "landed share where the envelope ends)")
    return x / 100.0, None


def envelope_of_run(params: dict[str, Any], summary: dict[str, Any],
                    load_flights) -> pd.DataFrame | None:
    """The envelope table of a finished campaign (``simulation.envelope.envelope_table``), or
    None when it flew one intensity: the summary's, or computed from the flights
    (``load_flights()``) of a run whose summary lacks it."""
    w20 = params.get("turbulence")
    if not (isinstance(w20, list) and len(w20) > 1):
        return None
    records = summary.get("envelope")
    if isinstance(records, list) and records:
        return pd.DataFrame.from_records(records)
    from simulation.envelope import envelope_table

    flights = load_flights()
    return envelope_table(flights_frame(flights)) if len(flights) else None


def envelope_edge_lines(table: pd.DataFrame, edges: dict[str, float | None],
                        threshold: float) -> list[str]:
    """Each aircraft's edge in words: where its landed share falls below the threshold."""
    lines = []
    for aircraft, group in table.groupby("aircraft", sort=False):
        g = group.sort_values("w20_ms")
        edge = edges.get(aircraft)
        pct = f"{100 * threshold:g} %"
        if edge is None:
            lines.append(f"{aircraft}: landed ≥ {pct} at every W20 flown (up to "
                         f"{g['w20_ms'].max():.3g} m/s): the edge lies beyond.")
        elif g["landed_share"].iloc[0] < threshold:
            lines.append(f"{aircraft}: landed below {pct} already at the lowest W20 flown, "
                         f"{edge:.3g} m/s.")
        else:
            lines.append(f"{aircraft}: the landed share falls below {pct} at W20 = "
                         f"{edge:.3g} m/s (interpolated between the intensities flown).")
    return lines


def _pct(share: object, digits: int = 0) -> str:
    try:
        x = 100.0 * float(share)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return "–"
    return "–" if not math.isfinite(x) else f"{x:.{digits}f}"


def envelope_table_view(table: pd.DataFrame, table_id: str):
    """The envelope as an HTML table: per aircraft and W20 the flights, landed % with its
    Wilson 95 % interval, and every other outcome's %."""
    from simulation.turbulence import intensity_label

    head = html.Thead(html.Tr([
        html.Th("aircraft"), html.Th(["W20", html.Br(), "[m/s]"]), html.Th("flights"),
        html.Th(["landed", html.Br(), "[%]"]), html.Th(["95 % interval", html.Br(), "[%]"]),
        *[html.Th([h, html.Br(), "[%]"]) for _, h in ENVELOPE_OUTCOMES]]))
    rows = []
    for _, r in table.sort_values(["aircraft", "w20_ms"], kind="stable").iterrows():
        level = intensity_label(float(r["w20_ms"])).split(" (")[0]
        rows.append(html.Tr([
            html.Td(r["aircraft"]),
            html.Td(f"{r['w20_ms']:.3g}" + (f" ({level})" if not level.startswith("W20")
                                            else ""), className="num"),
            html.Td(int(r["flights"]), className="num"),
            html.Td(_pct(r["landed_share"], 1), className="num"),
            html.Td(f"{_pct(r['ci_low'])} to {_pct(r['ci_high'])}", className="num"),
            *[html.Td(_pct(r.get(c, math.nan), 1), className="num")
              for c, _ in ENVELOPE_OUTCOMES]]))
    return html.Div(dbc.Table([head, html.Tbody(rows)], size="sm", bordered=True, hover=True,
                              class_name="small mb-1", id=table_id),
                    className="table-responsive", id=f"{table_id}-box")
