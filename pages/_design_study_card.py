"""The Design study page's card of a finished study in words: the recommended design, the rule
that decided its verdict, the share landed with its interval and the margin the interval
supports, the objective and the yield; the summary's lines. Plain Python, no Dash."""

from __future__ import annotations

import math
import re
from typing import Any

from ._forms import as_text

__all__ = ["BUDGET_INPUTS", "OBJECTIVES", "objective_words", "flights_to_clear",
           "campaign_flights", "rule_words", "margin_words", "recommended_lines",
           "verdict_message", "summary_lines", "intensity_axis"]

#: budgets: job parameter -> (label, unit)
BUDGET_INPUTS = {"max_ground_power": ("P_g at most", "W"),
                 "max_onboard_power": ("P_ob at most", "W"),
                 "max_ground_area": ("A_g at most", "m²"),
                 "max_added_mass": ("Δm at most", "kg")}
#: the recommendation's objectives (studies.design_study.OBJECTIVES' keys) in words
OBJECTIVES = {"ground_power": "the least ground power P_g",
              "ground_area": "the least ground area A_g",
              "max_annual_energy": "the most annual energy at the site",
              "max_annual_energy_per_ground_power": "the most annual energy per kW of P_g",
              "max_annual_energy_per_ground_area": "the most annual energy per m² of A_g"}


def _pct(x: object) -> str:
    return f"{100 * x:.1f} %" if isinstance(x, int | float) and math.isfinite(x) else "–"


def _finite(x: object) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def _amount(x: float) -> str:
    """A value as the card states it: three figures, whole units from 100 on (1,234)."""
    return f"{x:,.0f}" if abs(x) >= 100 else f"{x:.3g}"


def _unit(unit: str) -> str:
    return unit.replace("m2", "m²")


def objective_words(objective: str, best: dict[str, Any]) -> str | None:
    """What the recommended design is chosen for and its value with the unit (the objective's
    column of :data:`studies.design_study.OBJECTIVES`); None when the design has no value."""
    from studies.design_study import OBJECTIVES as COLUMNS

    if objective not in COLUMNS or not _finite(best.get(COLUMNS[objective][0])):
        return None
    column, _label, unit = COLUMNS[objective]
    return (f"recommended for {OBJECTIVES.get(objective, objective)}: "
            f"{_amount(float(best[column]))} {_unit(unit)}")


def _yield_lines(best: dict[str, Any]) -> list[str]:
    """The design's year at the study's site, the figures it has only (none without a site)."""
    if not _finite(best.get("annual_energy_MWh")):
        return []
    parts = [f"annual energy {_amount(best['annual_energy_MWh'])} MWh/yr"]
    if _finite(best.get("capacity_factor")):
        parts.append(f"capacity factor {_pct(best['capacity_factor'])}")
    if _finite(best.get("rated_power_W")):
        parts.append(f"rated power {best['rated_power_W']:,.0f} W")
    winds = [f"{name} {best[key]:.1f}" for name, key in (
        ("cut-in", "cut_in_wind_ms"), ("rated", "rated_wind_ms"), ("cut-out", "cut_out_wind_ms"))
        if _finite(best.get(key))]
    line = "at the site: " + ", ".join(parts)
    if winds:
        line += "; winds " + ", ".join(winds) + " m/s"
    if _finite(best.get("launches_per_year")):
        line += f"; {best['launches_per_year']:,.0f} launches a year"
    lines = [line]
    unknown = best.get("hours_not_simulated_share")
    if _finite(unknown) and unknown >= 0.005:
        lines.append(f"{100 * unknown:.0f} % of the year's hours are at winds the study did not "
                     "fly: no failed landing is counted there")
    return lines


def _share(x: object) -> str:
    """A share in per cent, to a tenth where it is not whole (72.2 %, 100 %)."""
    if not _finite(x):
        return "–"
    text = f"{100 * float(x):.1f}".removesuffix(".0")
    return f"{text} %"


def flights_to_clear(threshold: float, confidence: float = 0.95) -> int | None:
    """The fewest flights, every one landed, whose Wilson interval lies wholly at or above
    ``threshold`` (None: none can, a threshold of 100 %)."""
    from simulation.envelope import wilson_interval

    if not threshold < 1.0:
        return None
    lo, hi = 1, 1
    while wilson_interval(hi, hi, confidence)[0] < threshold:
        lo, hi = hi, 2 * hi
        if hi > 10**7:
            return None
    while lo < hi:  # the lower end grows with n: the first n at or above the threshold
        mid = (lo + hi) // 2
        lo, hi = (mid + 1, hi) if wilson_interval(mid, mid, confidence)[0] < threshold \
            else (lo, mid)
    return lo


def campaign_flights(params: dict[str, Any]) -> int | None:
    """The full campaign's flights of one design at one intensity (flights x winds)."""
    flights, winds = params.get("flights"), params.get("wind")
    if not isinstance(flights, int) or not isinstance(winds, list) or not winds:
        return None
    return flights * len(winds)


#: the sequential rule's ways to a verdict (``decided_by``), in a few words
_RULE_WORDS = {"full campaign": "the full campaign flown",
               "curtailed": "certain before the campaign's end",
               "predicted": "the sequential rule's prediction"}


def _intervals_at(best: dict[str, Any], confidence: float) -> list[tuple[str, float, float]]:
    """Each intensity's share landed as its Wilson interval: ``(W20 in words, low, high)``."""
    from simulation.envelope import wilson_interval

    out = []
    for a in best.get("landed_share_at") or []:
        if isinstance(a.get("landed"), int) and isinstance(a.get("flights_flown"), int) \
                and a["flights_flown"] > 0:
            low, high = wilson_interval(a["landed"], a["flights_flown"], confidence)
            out.append((_w20_words(a.get("w20_ms")), low, high))
    return out


def rule_words(decided_by: object, best: dict[str, Any], params: dict[str, Any]) -> str:
    """What decided the design's verdict (``decided_by`` of the study table: the sequential
    rule of :mod:`studies.design_study`), in words with its numbers."""
    full = campaign_flights(params)
    threshold = float(params.get("threshold", 0.98))
    confidence = float(params.get("confidence", 0.95))
    rule = as_text(decided_by)
    if full is None or not rule:
        return ""
    allowed = math.floor((1.0 - threshold) * full + 1e-9)
    allow = f"at most {allowed} of {full} may fail ({_share(1.0 - threshold)})"
    if intensity_axis(params):
        how = ", ".join(dict.fromkeys(_RULE_WORDS.get(r.strip().split(" at ")[0], r.strip())
                                      for r in rule.split(",")))
        return (f"decided at each Dryden intensity on its own ({how}): of each intensity's "
                f"full campaign {allow}")
    flown, landed = best.get("flights_flown"), best.get("landed")
    failed = (flown - landed) if isinstance(flown, int) and isinstance(landed, int) else "?"
    if rule == "full campaign":
        return f"decided by the full campaign: {failed} of {flown} flights failed, {allow}"
    if rule == "curtailed":
        return (f"decided before the campaign's end: {failed} of {flown} failed, {allow}, "
                "even if every flight still to fly failed")
    if rule == "predicted":
        return (f"predicted by the sequential rule after {flown} of the full campaign's "
                f"{full} flights: with {failed} failed so far, at most {allowed} failures "
                f"({_share(1.0 - threshold)}) in all has a predictive probability of at least "
                f"{100 * confidence:g} % (such a prediction is wrong for about "
                f"{100 * (1 - confidence):g} % of the designs near the threshold)")
    return f"decided by the sequential rule ({rule}): {allow}"


def margin_words(best: dict[str, Any], params: dict[str, Any]) -> str:
    """The margin to the threshold that the interval supports: its lower end's when that is
    above the threshold, none when the interval straddles it (with the flights it takes)."""
    threshold = float(params.get("threshold", 0.98))
    confidence = float(params.get("confidence", 0.95))
    low, high = best.get("landed_ci_low"), best.get("landed_ci_high")
    at, flown = "", best.get("flights_flown")
    intervals = _intervals_at(best, confidence)
    if intervals:  # the verdict is each intensity's: the least lower end is the margin's
        where, low, high = min(intervals, key=lambda i: i[1])
        at = f" at {where}"
        flown = next(a["flights_flown"] for a in best["landed_share_at"]
                     if _w20_words(a.get("w20_ms")) == where)
    if not (_finite(low) and _finite(high)):
        return ""
    if low >= threshold:
        return (f"margin to the threshold: at least {100 * (low - threshold):+.1f} points "
                f"(the interval's lower end{at}, {_share(low)})")
    if high < threshold:
        return (f"the interval{at} lies below the {_share(threshold)} threshold: "
                f"{100 * (high - threshold):+.1f} points at its upper end")
    needed = flights_to_clear(threshold, confidence)
    more = f" (that takes at least {needed:,} flights, all landed)" if needed else ""
    return (f"margin to the threshold: not supported: the interval{at} reaches below "
            f"{_share(threshold)}, so {flown} flights cannot show a share above the "
            f"threshold{more}")


def recommended_lines(best: dict[str, Any], params: dict[str, Any],
                      decided_by: object = "") -> list[str]:
    """The recommended design in a few lines: what it is, what it costs, how it lands (the
    share with its interval, the verdict and what decided it, the margin the interval
    supports), its margins to each budget."""
    margins = best.get("margins") or {}
    confidence = 100 * float(params.get("confidence", 0.95))
    rule = rule_words(decided_by, best, params)
    lines = [
        f"wingspan d = {best['wingspan_m']:g} m, wing loading w_l = "
        f"{best['wing_loading_kg_m2']:g} kg/m², rail length L = {best['rail_length_m']:g} m "
        f"(m = {best['mass_kg']:.1f} kg + Δm = {best['added_mass_kg']:.2f} kg, v* = "
        f"{best['takeoff_speed_ms']:.1f} m/s)",
        f"P_g = {best['ground_power_W']:,.0f} W, P_ob = {best['onboard_power_W']:,.0f} W, "
        f"A_g = {best['ground_area_m2']:,.0f} m²",
        f"verdict: meets the {_share(params['threshold'])} landing threshold"
        + (f", {rule}" if rule else ""),
        f"landed on the rails in {best['landed']} of {best['flights_flown']} flights"
        + (" over every intensity" if best.get("landed_share_at") else "") + ": "
        f"{_share(best['landed_share'])} ({confidence:g} % interval "
        f"{_share(best['landed_ci_low'])} to {_share(best['landed_ci_high'])})",
    ]
    margin = margin_words(best, params)
    if margin:
        lines.append(margin)
    if best.get("landed_share_at"):
        edge = best.get("envelope_edge_w20_ms")
        intervals = {w: (lo, hi) for w, lo, hi in _intervals_at(
            best, float(params.get("confidence", 0.95)))}
        lines.append("at each intensity: " + ", ".join(
            f"{_w20_words(a['w20_ms'])} {a['landed']} of {a['flights_flown']} "
            f"({_share(a['landed_share'])}"
            + (f"; {_share(intervals[w][0])} to {_share(intervals[w][1])}"
               if (w := _w20_words(a["w20_ms"])) in intervals else "") + ")"
            for a in best["landed_share_at"])
            + "; envelope edge " + (f"W20 = {edge:.1f} m/s" if isinstance(edge, int | float)
                                    else "beyond the largest intensity flown"))
    budget_words = []
    for name, (label, _unit) in BUDGET_INPUTS.items():
        left = margins.get(f"{name}_fraction_left")
        if left is not None:
            budget_words.append(f"{label.split()[0]} {100 * left:.0f} % below its budget")
    if budget_words:
        lines.append("budgets: " + ", ".join(budget_words))
    chosen = objective_words(str(params.get("objective", "ground_power")), best)
    if chosen:
        lines.insert(0, chosen)
    return lines + _yield_lines(best)


#: the job's summary says a design "lands 98 % on the rails" where its verdict meets the
#: threshold: a claim its interval need not support (a verdict of 10 flights)
_LANDS = re.compile(r"\b(land|lands) (\S+ %) on the rails")


def verdict_message(message: str) -> str:
    """The job's summary message as the page states it: a design meets the threshold (the
    sequential rule's verdict), rather than lands that share."""
    return _LANDS.sub(lambda m: ("meet" if m[1] == "land" else "meets")
                      + f" the {m[2]} landing threshold", message)


def summary_lines(summary: dict[str, Any]) -> list[str]:
    lines = [
        verdict_message(summary.get("message", "")),
        f"{summary.get('designs', 0)} designs, {summary.get('feasible', 0)} feasible, "
        f"{summary.get('meets_threshold', 0)} meet the threshold, {summary.get('in_region', 0)}"
        " meet threshold and budgets.",
        f"{summary.get('flights_flown', 0):,} flights flown; the sequential rule saved "
        f"{summary.get('flights_saved', 0):,} of the full campaigns' "
        f"{summary.get('flights_full_campaign', 0):,}.",
    ]
    if summary.get("site"):
        lines.append(f"Site: {summary['site']}; each design's annual energy is in the table.")
    axis = summary.get("intensities") or []
    if axis:
        lines.append("Meeting the threshold at each intensity: " + ", ".join(
            f"{a['meets_threshold']} at {_w20_words(a['w20_ms'])}" for a in axis)
            + "; a design lands reliably only if it does at every one.")
    return lines


def _w20_words(w20: float | None) -> str:
    from simulation.turbulence import intensity_label

    return intensity_label(w20)


def intensity_axis(params: dict[str, Any]) -> list[dict[str, Any]]:
    """The study's turbulence axis (:func:`studies.design_study.intensity_columns`): per
    listed intensity its W20 (None: auto), tag and table columns; empty for a study of one."""
    from studies.design_study import intensity_columns

    try:
        return intensity_columns(params or {})
    except (TypeError, ValueError):  # a stored run's odd parameters: no axis to show
        return []
