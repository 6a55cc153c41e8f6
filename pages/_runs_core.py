"""What the Runs page shows, as plain Python: the run store's list in, table rows and links out."""

from __future__ import annotations

from typing import Any

__all__ = ["reopen_href", "params_text", "when_text", "run_rows", "campaign_choices",
           "parse_query", "query_of", "STATUSES", "COMPARABLE", "LIST_LIMIT"]

STATUSES = ("queued", "running", "succeeded", "failed", "cancelled")
#: kinds whose runs can be compared side by side (flights tables with touch-downs)
COMPARABLE = ("campaign", "selftest_campaign")
#: newest runs listed
LIST_LIMIT = 100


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
        return ",".join(_value_text(v) for v in value)
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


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
    """``aircraft=heavy,light · wind=0,2 · flights=10`` (None values left out)."""
    return " · ".join(
        f"{k}={_design_text(v) if k == 'design' and isinstance(v, dict) else _value_text(v)}"
        for k, v in (params or {}).items() if v is not None)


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
