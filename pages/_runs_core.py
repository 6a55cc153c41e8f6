"""What the Runs page shows, as plain Python: the run store's list in, table rows and links out."""

from __future__ import annotations

from typing import Any

__all__ = ["reopen_href", "params_text", "when_text", "run_rows", "campaign_choices",
           "duration_text", "outcome_text", "PARAM_WORDS", "same_run_message",
           "parse_query", "query_of", "wind_colours", "difference_frame", "number_text",
           "STATUSES", "COMPARABLE", "LIST_LIMIT", "HIDDEN", "DIFFERENCED"]

STATUSES = ("queued", "running", "succeeded", "failed", "cancelled")
#: kinds whose runs can be compared side by side (flights tables with touch-downs)
COMPARABLE = ("campaign", "selftest_campaign")
#: newest runs listed
LIST_LIMIT = 100
#: parameters that only say how a run is cut into chunks: not shown
HIDDEN = ("chunk_flights", "chunk_points")
#: a long list that is no range shows this many values, "…" and its last
_FIRST = 3


def reopen_href(kind: str, run_id: str) -> str | None:
    """The page that shows this run, with its id in the link (None: no page shows it)."""
    if kind in ("takeoff", "flight"):
        return f"/simulate?run={run_id}"
    if kind == "campaign":
        return f"/campaign?run={run_id}"
    if kind == "selftest_campaign":
        return f"/campaign?kind=selftest_campaign&run={run_id}"
    if kind == "sweep":
        return f"/design-space?run={run_id}"
    if kind == "design_study":
        return f"/study?run={run_id}"
    if kind == "selftest_design_study":
        return f"/study?kind=selftest_design_study&run={run_id}"
    if kind == "sensitivity":
        return f"/sensitivity?run={run_id}"
    return None


def _value_text(value: Any) -> str:
    if isinstance(value, dict):  # a parameter the list has no words for
        return "(" + ", ".join(f"{k}={_value_text(v)}" for k, v in value.items()) + ")"
    if isinstance(value, list):
        return _list_text(value)
    if isinstance(value, float):
        return f"{value:g}"
    if value is None:  # in a list: a Dryden intensity that follows the wind
        return "auto"
    return str(value)


def _list_text(values: list, unit: str = "") -> str:
    """A list as written, or shorter: an evenly spaced one as ``START to STOP (N points)``
    when that is shorter (a sweep's axis of 2,000 grid values, as the Design space's range
    and grid points give it), another long one as its first values, ``…``, its last and
    ``(N values)``; the unit after the numbers."""
    from jobs.api import COMPACT_LIST, evenly_spaced

    unit = f" {unit}" if unit else ""
    plain = ", ".join(_value_text(v) for v in values) + unit
    grid = evenly_spaced(values)
    if grid:
        ranged = f"{grid[0]:g} to {grid[1]:g}{unit} ({len(values):,} points)"
        if len(ranged) < len(plain):
            return ranged
    if len(values) > COMPACT_LIST:
        return (", ".join(_value_text(v) for v in values[:_FIRST])
                + f", …, {_value_text(values[-1])}{unit} ({len(values):,} values)")
    return plain


#: how the list words a job parameter, as the pages' forms do: parameter -> (words, unit,
#: shown per stored unit: 100 for a stored fraction the form takes in %)
PARAM_WORDS: dict[str, tuple[str, str, float]] = {
    "aircraft": ("aircraft", "", 1.0),
    "wind": ("mean wind", "m/s", 1.0),
    "duration": ("simulated time", "s", 1.0),
    "seed": ("seed", "", 1.0),
    "controller": ("controller", "", 1.0),
    "ground_station": ("ground station", "", 1.0),
    "disturbance": ("turbulence", "", 1.0),
    "turbulence": ("Dryden W20", "m/s", 1.0),
    "gust_amplitude": ("gust amplitude", "% of the mean wind", 100.0),
    "gust_period": ("gust period", "s", 1.0),
    "launch_gust_limit": ("launch gust limit", "m/s", 1.0),
    "flights": ("flights per wind", "", 1.0),
    "round_flights": ("flights per wind in a round", "", 1.0),
    "threshold": ("landing threshold", "%", 100.0),
    "confidence": ("confidence", "%", 100.0),
    "objective": ("objective", "", 1.0),
    "sequential": ("sequential test", "", 1.0),
    "ground_power_form": ("Eq. (20.4) form", "", 1.0),
    "sleep_ms": ("sleep per flight", "ms", 1.0),
    "factors": ("factors", "", 1.0),
    "trajectories": ("Morris trajectories", "", 1.0),
    "levels": ("Morris levels", "", 1.0),
    "flights_total": ("flights in all", "", 1.0),
}
#: the three sizing inputs a design is known by: always shown (others only where they differ
#: from the sizing's defaults)
_DESIGN_KEY = ("wingspan", "wing_loading", "rail_length")


def _sizing_text(option: str, value: Any) -> str | None:
    """A sizing input (the sizing CLI's option name) as ``d = 10 m``, a list of them as its
    range; None for a number at the sizing's default (other than d, w_l and L)."""
    from studies import DESIGN_OPTIONS

    from ._forms import DEFAULTS, FIELDS

    spec = FIELDS[DESIGN_OPTIONS[option]]
    unit = "" if spec.unit in ("", "–", "-") else spec.unit
    if isinstance(value, list):
        return f"{spec.symbol} = {_list_text(value, unit)}"
    if (option not in _DESIGN_KEY and isinstance(value, int | float)
            and value == getattr(DEFAULTS, DESIGN_OPTIONS[option])):
        return None
    return f"{spec.symbol} = {_value_text(value)}" + (f" {unit}" if unit else "")


def _design_text(design: dict[str, Any]) -> str:
    """A sized design: its span, wing loading and rail length, and the other sizing inputs
    only where they differ from the sizing's defaults (a row stays readable); empty when
    it holds nothing but defaults (a study's other inputs)."""
    from studies import DESIGN_OPTIONS

    keys = [k for k in _DESIGN_KEY if k in design] + [k for k in design if k not in _DESIGN_KEY]
    shown = [_sizing_text(k, design[k]) if k in DESIGN_OPTIONS else f"{k} = {design[k]}"
             for k in keys]
    return ", ".join(t for t in shown if t)


def _custom_text(custom: dict[str, Any]) -> str:
    """A custom aircraft as the Simulate page's fields give it."""
    from ._simulate_core import CUSTOM_FIELDS

    shown = [f"{CUSTOM_FIELDS[k][0]} = {_value_text(v)} {CUSTOM_FIELDS[k][1]}"
             for k, v in custom.items() if k in CUSTOM_FIELDS]
    return f"custom aircraft from the {custom.get('base')} preset ({', '.join(shown)})"


def _word_text(key: str, value: Any) -> str:
    """One parameter with the form's words, its unit and scale (PARAM_WORDS)."""
    from ._simulate_core import CONTROLLERS

    words, unit, scale = PARAM_WORDS.get(key, (key, "", 1.0))
    if key == "controller":
        value = CONTROLLERS.get(value, value) if isinstance(value, str) else value
    if key == "disturbance":
        from ._simulate_core import DISTURBANCES

        value = DISTURBANCES.get(value, value) if isinstance(value, str) else value
    if key == "objective" and isinstance(value, str):
        from studies.design_study import MAXIMISED, OBJECTIVES

        if value in OBJECTIVES:
            most = "most" if value in MAXIMISED else "least"
            return f"recommends the {most} {OBJECTIVES[value][1]}"
    if key == "turbulence":  # Dryden W20s: m/s, or auto (follows the mean wind)
        w20s = value if isinstance(value, list) else [value]
        return f"{words} = " + ", ".join(
            f"{v:.3g} m/s" if isinstance(v, int | float) else "auto (max(mean wind, 3 m/s))"
            if v in (None, "auto") else str(v) for v in w20s)
    if key == "site" and isinstance(value, dict) and isinstance(value.get("weibull"), list):
        a, k = (value["weibull"] + [None, None])[:2]
        return f"site: Weibull A = {_value_text(a)} m/s, k = {_value_text(k)}"
    if isinstance(value, bool):
        return f"{words}: {'yes' if value else 'no'}"
    if isinstance(value, list):
        scaled = [v * scale if isinstance(v, int | float) and not isinstance(v, bool) else v
                  for v in value]
        return f"{words} = {_list_text(scaled, unit)}"
    if isinstance(value, int | float):
        value = value * scale if scale != 1.0 else value
        return f"{words} = {_value_text(value)}" + (f" {unit}" if unit else "")
    return f"{words} = {_value_text(value)}" + (f" {unit}" if unit and value != "auto" else "")


def params_text(params: dict[str, Any] | None) -> str:
    """A run's parameters as its page's form words them, with units: ``aircraft = heavy ·
    mean wind = 0, 2 m/s · flights per wind = 10 · gust amplitude = 30 % of the mean
    wind``; a sized design by d, w_l, L and what differs from the sizing's defaults; only
    the chosen turbulence model's own inputs; None values and :data:`HIDDEN` ones left out;
    long lists shortened."""
    from studies import DESIGN_OPTIONS

    params = dict(params or {})
    model = params.get("disturbance", "uniform")
    parts = []
    for key, value in params.items():
        if value is None or key in HIDDEN:
            continue
        if key in ("gust_amplitude", "gust_period") and model != "uniform":
            continue
        if key == "turbulence" and model != "dryden":
            continue
        if key == "fail_message" and params.get("fail_flight") is None:
            continue  # a self-test's failure words, for a flight told to fail: none is
        if key == "aircraft" and value in ("custom", "design") and isinstance(
                params.get("aircraft_params" if value == "custom" else "design"), dict):
            continue  # said by the custom aircraft's or the design's own words
        if key == "aircraft_params" and isinstance(value, dict):
            parts.append(_custom_text(value))
        elif key == "design" and isinstance(value, dict):
            text = _design_text(value)  # empty: a study's other inputs, all the defaults
            if text:
                parts.append(("sized design: " if params.get("aircraft") == "design"
                              else "other sizing inputs: ") + text)
        elif key in DESIGN_OPTIONS:
            text = _sizing_text(key, value)
            if text:
                parts.append(text)
        elif key == "ranges" and isinstance(value, dict):  # a screening's factor ranges
            parts.append("ranges: " + ", ".join(
                f"{k} {_value_text(v[0])} to {_value_text(v[1])}" if isinstance(v, list)
                and len(v) == 2 else f"{k} {_value_text(v)}" for k, v in value.items()))
        elif key == "flights" and "trajectories" in params:
            parts.append(f"flights per point = {_value_text(value)}")
        elif key in ("flights", "round_flights") and "wind" not in params:
            parts.append(_word_text(key, value).replace(" per wind", ""))  # no winds to fly
        else:
            parts.append(_word_text(key, value))
    return " · ".join(parts)


def duration_text(run: dict[str, Any]) -> str:
    """How long a run took (from its start to its end; still running: so far, with
    ``now``), ``–`` before it started: ``0.4 s``, ``12 s``, ``3 min 05 s``, ``1 h 02 min``."""
    from datetime import UTC, datetime

    def parse(iso):
        return datetime.fromisoformat(iso.replace("Z", "+00:00")) if iso else None

    start, end = parse(run.get("started_at")), parse(run.get("finished_at"))
    if start is None:
        return "–"
    if end is None:
        end = datetime.now(UTC) if start.tzinfo else datetime.now(UTC).replace(tzinfo=None)
    seconds = max((end - start).total_seconds(), 0.0)
    if seconds < 10:
        text = f"{seconds:.1f} s"
    elif seconds < 60:
        text = f"{seconds:.0f} s"
    elif seconds < 3600:
        text = f"{int(seconds // 60)} min {int(seconds % 60):02d} s"
    else:
        text = f"{int(seconds // 3600)} h {int(seconds % 3600 // 60):02d} min"
    return text + (" so far" if run.get("finished_at") is None else "")


def outcome_text(run: dict[str, Any]) -> str:
    """What a finished run came to, in a few words from its summary: a flight's outcome
    (and lift-off or touch-down), a campaign's landed share, a sweep's designs, a study's
    recommendation; ``–`` while it runs or when it failed (the status says why)."""
    summary = run.get("summary") or {}
    if run.get("status") not in ("succeeded", "cancelled") or not summary:
        return "–"
    kind = str(run.get("kind"))
    if kind in ("takeoff", "flight"):
        outcome = str(summary.get("outcome", "?")).replace("_", " ")
        down = summary.get("touchdown_x_m")
        if isinstance(down, int | float) and down == down:
            return f"{outcome}: touch-down at X = {down:.2f} m"
        travel = summary.get("liftoff_distance_m")
        if isinstance(travel, int | float) and travel == travel:
            return f"{outcome}: lift-off after {travel:.2f} m"
        return outcome
    if kind == "sensitivity" and "morris" in summary:
        outcomes = summary.get("outcomes") or {}
        landed = summary.get("morris") and [r for r in summary["morris"]
                                            if r.get("output") == "landed_share"]
        top = max(landed, key=lambda r: r.get("mu_star") or 0.0) if landed else None
        text = (f"{int(outcomes.get('landed', 0)):,} of {int(summary.get('flights', 0)):,} "
                "flights landed")
        if top and (top.get("mu_star") or 0.0) > 0:
            text += f"; landings moved most by {top.get('label', top.get('factor'))}"
        return text
    if "outcomes" in summary or kind in ("campaign", "selftest_campaign"):
        outcomes = summary.get("outcomes") or {}
        flown = int(summary.get("flights", sum(outcomes.values())))
        return f"{int(outcomes.get('landed', 0)):,} of {flown:,} flights landed"
    if kind in ("design_study", "selftest_design_study"):
        best = summary.get("recommended")
        if isinstance(best, dict):
            return (f"recommended: d = {best.get('wingspan_m', float('nan')):g} m, w_l = "
                    f"{best.get('wing_loading_kg_m2', float('nan')):g} kg/m², L = "
                    f"{best.get('rail_length_m', float('nan')):g} m")
        return f"no design recommended ({int(summary.get('designs', 0)):,} designs)"
    if "designs" in summary:
        designs = int(summary["designs"])
        bad = summary.get("infeasible_designs")
        return f"{designs:,} designs" + (f", {int(bad):,} infeasible"
                                         if isinstance(bad, int | float) else "")
    return str(run.get("message") or "–")


def when_text(iso: str | None) -> str:
    """``2026-12-12 17:05:03 UTC`` from the store's ISO time (UTC, ``...Z``)."""
    if not iso:
        return ""
    return iso.replace("T", " ")[:19] + " UTC"


def run_rows(runs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per run: id, kind, params, status, progress %, when, how long it took, its
    outcome, the page link, whether it has a result to download, its error."""
    out = []
    for r in runs:
        downloadable = r["status"] == "succeeded" or (r["status"] == "cancelled"
                                                      and r.get("partial"))
        out.append({
            "id": r["id"], "kind": r["kind"], "params": params_text(r.get("params")),
            "status": r["status"], "progress_pct": 100.0 * float(r.get("progress") or 0.0),
            "when": when_text(r.get("created_at")), "finished": when_text(r.get("finished_at")),
            "href": reopen_href(r["kind"], r["id"]), "downloadable": bool(downloadable),
            "error": r.get("error") or "", "partial": bool(r.get("partial")),
            "submitter": r.get("submitter") or "", "duration": duration_text(r),
            "outcome": outcome_text(r),
        })
    return out


def same_run_message(a: str | None, b: str | None) -> str:
    """For beside campaign B: it is the campaign chosen as A (nothing to compare), else ""."""
    if a and b and str(a).strip() == str(b).strip():
        return ("B is the same run as A: choose another campaign to compare (B − A of one "
                "run is zero by construction)")
    return ""


def campaign_choices(runs: list[dict[str, Any]]) -> list[dict[str, str]]:
    """Dropdown options: the finished campaigns with flights, newest first."""
    return [{"label": f"{when_text(r.get('created_at'))} · {r['kind']} · "
                      f"{params_text(r.get('params'))} · {r['id'][:8]}",
             "value": r["id"]}
            for r in runs if r["kind"] in COMPARABLE and (
                r["status"] == "succeeded" or (r["status"] == "cancelled" and r.get("partial")))]


def parse_query(query: dict[str, str]) -> tuple[dict[str, str | None], list[str]]:
    """``kind``, ``status``, ``a``, ``b`` from the link; notes on what was not understood."""
    from jobs import kinds

    notes, out = [], {"kind": None, "status": None, "a": None, "b": None}
    kind, status = query.get("kind"), query.get("status")
    if kind:
        if kind in kinds.KINDS:
            out["kind"] = kind
        else:
            notes.append(f"kind={kind!r} in the link is not a job kind (known: "
                         + ", ".join(kinds.names()) + "); every kind is listed")
    if status:
        if status in STATUSES:
            out["status"] = status
        else:
            notes.append(f"status={status!r} in the link is not allowed (one of "
                         + ", ".join(STATUSES) + "); every status is listed")
    for key in ("a", "b"):
        if query.get(key):
            out[key] = query[key]
    unknown = sorted(set(query) - set(out))
    if unknown:
        notes.append("Ignored unknown parameters in the link: " + ", ".join(unknown))
    return out, notes


def query_of(values: dict[str, str | None]) -> dict[str, str]:
    return {k: v for k, v in values.items() if v}


# ----------------------------------------------------------------------------- comparison

#: the metrics compared between two campaigns, per aircraft and wind: column -> (label, unit)
DIFFERENCED = {
    "landed_pct": ("landed", "%"), "mean_x_m": ("X mean", "m"), "std_x_m": ("X std", "m"),
    "mean_y_m": ("Y mean", "m"), "std_y_m": ("Y std", "m"),
    "mean_speed_ms": ("V mean", "m/s"), "std_speed_ms": ("V std", "m/s"),
}


def wind_colours(*winds) -> dict[float, str]:
    """One colour per nominal wind [m/s] of all the campaigns given (iterables of winds), in
    increasing wind: both sides of a comparison draw a wind in the same colour."""
    from figures.flight import _WIND_COLOURS

    every = sorted({float(w) for side in winds for w in side})
    return {w: _WIND_COLOURS[k % len(_WIND_COLOURS)] for k, w in enumerate(every)}


def difference_frame(a, b):
    """Two Table 20.3 summaries (``simulation.campaign.summarise``) -> one row per aircraft and
    wind flown by either: ``flights_a``, ``flights_b`` and, per :data:`DIFFERENCED` column,
    ``<col>_a``, ``<col>_b`` and ``<col>_diff`` = B - A (NaN where one side did not fly it)."""
    keys, cols = ["aircraft", "wind_ms"], ["flights", *DIFFERENCED]
    merged = a[keys + cols].merge(b[keys + cols], on=keys, how="outer", suffixes=("_a", "_b"))
    for c in DIFFERENCED:
        merged[f"{c}_diff"] = merged[f"{c}_b"].astype(float) - merged[f"{c}_a"].astype(float)
    return merged.sort_values(keys, ignore_index=True)


def number_text(value: Any, digits: int = 3, signed: bool = False) -> str:
    """``0.123``, ``+0.123`` (signed, for a difference), ``–`` for a missing value."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        return str(value)
    if x != x or x in (float("inf"), float("-inf")):
        return "–"
    return f"{x:+.{digits}g}" if signed else f"{x:.{digits}g}"
