"""What the Runs page shows, as plain Python: the run store's list in, table rows and links out."""

from __future__ import annotations

from typing import Any

__all__ = ["reopen_href", "params_text", "when_text", "run_rows", "campaign_choices",
           "parse_query", "query_of", "wind_colours", "difference_frame", "number_text",
           "STATUSES", "COMPARABLE", "LIST_LIMIT", "HIDDEN", "DIFFERENCED"]

STATUSES = ("queued", "running", "succeeded", "failed", "cancelled")
#: kinds whose runs can be compared side by side (flights tables with touch-downs)
COMPARABLE = ("campaign", "selftest_campaign")
#: newest runs listed
LIST_LIMIT = 100
#: parameters that only say how a run is cut into chunks: not shown
HIDDEN = ("chunk_flights",)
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
    return None


def _value_text(value: Any) -> str:
    if isinstance(value, dict):  # a custom aircraft's aircraft_params
        return "(" + ", ".join(f"{k}={_value_text(v)}" for k, v in value.items()) + ")"
    if isinstance(value, list):
        return _list_text(value)
    if isinstance(value, float):
        return f"{value:g}"
    if value is None:  # in a list: a Dryden intensity that follows the wind
        return "auto"
    return str(value)


def _list_text(values: list) -> str:
    """A list as written, or shorter: an evenly spaced one as ``START:STOP:STEP (N points)``
    when that is shorter (a sweep's axis of 2,000 grid values), another long one as its first
    values, ``…``, its last and ``(N values)``."""
    from jobs.api import COMPACT_LIST, evenly_spaced

    plain = ",".join(_value_text(v) for v in values)
    grid = evenly_spaced(values)
    if grid:
        ranged = f"{grid[0]:g}:{grid[1]:g}:{grid[2]:.6g} ({len(values)} points)"
        if len(ranged) < len(plain):
            return ranged
    if len(values) > COMPACT_LIST:
        return (",".join(_value_text(v) for v in values[:_FIRST])
                + f",…,{_value_text(values[-1])} ({len(values)} values)")
    return plain


def _design_text(design: dict[str, Any]) -> str:
    """A sized design: its span, wing loading and rail length, and the other sizing inputs
    only where they differ from the sizing's defaults (a row stays readable)."""
    from studies import DESIGN_OPTIONS

    from ._forms import DEFAULTS

    key = ("wingspan", "wing_loading", "rail_length")
    shown = [f"{k}={_value_text(design[k])}" for k in key if k in design]
    for k, v in design.items():
        default = getattr(DEFAULTS, DESIGN_OPTIONS.get(k, ""), None)
        if k not in key and isinstance(v, int | float) and v != default:
            shown.append(f"{k}={_value_text(v)}")
    return "(" + ", ".join(shown) + ")"


def params_text(params: dict[str, Any] | None) -> str:
    """``aircraft=heavy,light · wind=0,2 · flights=10`` (None values and :data:`HIDDEN` ones
    left out; long lists shortened)."""
    return " · ".join(
        f"{k}={_design_text(v) if k == 'design' and isinstance(v, dict) else _value_text(v)}"
        for k, v in (params or {}).items() if v is not None and k not in HIDDEN)


def when_text(iso: str | None) -> str:
    """``2026-12-12 17:05:03 UTC`` from the store's ISO time (UTC, ``...Z``)."""
    if not iso:
        return ""
    return iso.replace("T", " ")[:19] + " UTC"


def run_rows(runs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per run: id, kind, params, status, progress %, when, the page link, whether it
    has a result to download, its error."""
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
            "submitter": r.get("submitter") or "",
        })
    return out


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
