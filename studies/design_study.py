"""Design studies: the sizing (Eqs. 20.1-20.8) checked by simulation across a grid of designs,
and the design that lands reliably at the least cost.

A study is a grid over up to three design axes (wing loading, wingspan, rail length) with the
other sizing inputs fixed. For every feasible design it flies one still-air take-off (its ratios
to the design's own Eqs. 20.3, 20.4 and 20.7) and a landing campaign over the given winds.

**The sequential rule** (:func:`sequential_verdict`). The campaign is flown in rounds of
``round_flights`` flights per wind. What the rule decides is the *full campaign's* verdict: the
design meets the threshold when at most ``allowed = floor((1 - threshold) N)`` of its ``N``
flights fail. After each round, with ``f`` failures in ``n`` flights and ``m = N - n`` to go,
the failures still to come are predicted by the beta-binomial distribution of a Jeffreys prior
(Beta(f + 1/2, n - f + 1/2) on the failure rate), and ``P_meet = P(f + F_rest <= allowed)``:

1. *fails* when ``f > allowed``: the full campaign can no longer meet it (certain);
2. at ``n = N``: *meets* when ``f <= allowed`` (the full campaign's own decision);
3. *meets* when ``f + m <= allowed``: it can no longer miss it (certain);
4. *meets* when ``P_meet >= confidence`` and *fails* when ``P_meet <= 1 - confidence``: the
   full campaign's share lies, at that predictive probability, above or below the threshold
   (a one-sided predictive interval of the full campaign's share, 95 % by default).

Otherwise the design flies the next round: flights go to the designs whose full campaign is still
in doubt. Rules 1-3 never disagree with the full campaign; rule 4 can, with a probability
of about ``1 - confidence`` for a design near the threshold and far less for one clearly away
from it (the benchmark counts the disagreements on the reference study). At 98 % and 100
flights a design with no failure stops after 60 flights (``P_meet = 0.977``), one with two
failures in its first 20 after 20 (``P_meet = 0.017``). The share landed is reported with its
Wilson interval (:func:`wilson_interval`), which is not used to stop: with a 98 % threshold no
design of 100 flights or fewer has a 95 % Wilson interval above it (100 of 100 gives 0.963).

Seeds: flight ``j`` of wind ``w`` of design ``d`` has a seed of its own, from the master seed
and ``(d, w, j)`` only, so a study flies the same winds in any order, on any backend, with any
number of workers, and its sequential flights are a prefix of the full campaign's.

**Turbulence as an axis.** With the Dryden model a study may list several intensities W20
(``turbulence``: levels, numbers in m/s or auto). Every design then flies its campaign at every
listed intensity with the same seeds (common random numbers, as a landing campaign does: flight
``(d, w, j)`` keeps its seed at every W20), and the sequential rule runs on each
(design, intensity) on its own, so one intensity's flights and verdict are those of a study of
that intensity alone. **A design lands reliably (meets the threshold) only if it meets it at
every listed intensity**; it fails when it fails at any one; otherwise it is undecided. The
table gives per design the share landed at each intensity (``landed_share_w20_<label>``,
:func:`intensity_columns`) and the envelope's edge ``envelope_edge_w20_ms``
(:func:`simulation.envelope.envelope_edges`: the W20 where the share landed falls below the
threshold, linear between the bracketing intensities; NaN when no intensity flown misses it,
the edge lies beyond the largest). ``landed_share`` and its interval pool every intensity.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from vocabulary import OUTCOMES

__all__ = [
    "AXES", "BUDGETS", "OBJECTIVES", "MAXIMISED", "OUTCOMES", "wilson_interval",
    "sequential_verdict", "yield_table",
    "full_campaign_meets_probability",
    "rounds", "design_seeds", "grid_designs", "budget_checks", "takeoff_ratios",
    "design_outcomes", "study_intensities", "intensity_label", "intensity_columns",
    "combined_verdict", "study_table", "recommend", "replay_sequential",
]

#: the study's design axes: parameter (the sizing CLI's name) -> sizing column
AXES: dict[str, str] = {"wing_loading": "wing_loading_kg_m2", "wingspan": "wingspan_m",
                        "rail_length": "rail_length_m"}

#: budgets on the analytic outputs: parameter -> (sizing column, unit, symbol)
BUDGETS: dict[str, tuple[str, str, str]] = {
    "max_ground_power": ("ground_power_W", "W", "P_g"),
    "max_onboard_power": ("onboard_power_W", "W", "P_ob"),
    "max_ground_area": ("ground_area_m2", "m2", "A_g"),
    "max_added_mass": ("added_mass_kg", "kg", "dm"),
}

#: what the recommended design minimises or maximises: objective -> (column, label, unit)
OBJECTIVES: dict[str, tuple[str, str, str]] = {
    "ground_power": ("ground_power_W", "peak ground power P_g", "W"),
    "ground_area": ("ground_area_m2", "ground area A_g", "m2"),
    "max_annual_energy": ("annual_energy_MWh", "annual energy", "MWh/yr"),
    "max_annual_energy_per_ground_power": (
        "annual_energy_per_ground_power_MWh_kW", "annual energy per kW of P_g", "MWh/yr/kW"),
    "max_annual_energy_per_ground_area": (
        "annual_energy_per_ground_area_MWh_m2", "annual energy per m2 of A_g", "MWh/yr/m2"),
}
#: the objectives that are maximised (they need a site: the study's ``site`` parameter)
MAXIMISED: frozenset[str] = frozenset(o for o in OBJECTIVES if o.startswith("max_"))

#: a flight's outcomes (simulation.result.Outcome values), success first


# -- statistics -------------------------------------------------------------------------------

def wilson_interval(landed: int, flown: int, confidence: float = 0.95) -> tuple[float, float]:
    """The Wilson score interval of a share ``landed / flown``
    (:func:`simulation.envelope.wilson_interval`); ``(nan, nan)`` with no flight."""
    from simulation.envelope import wilson_interval as interval

    return interval(landed, flown, confidence)


def full_campaign_meets_probability(failures: int, flown: int, full_flights: int,
                                    threshold: float) -> float:
    """``P_meet``: the predictive probability that the full campaign of ``full_flights`` ends
    with at most ``floor((1 - threshold) N)`` failures, after ``failures`` in ``flown`` (the
    beta-binomial of a Jeffreys prior; module docstring, rule 4)."""
    from scipy.stats import betabinom

    allowed = math.floor((1.0 - threshold) * full_flights + 1e-9)
    rest = full_flights - flown
    if failures > allowed:
        return 0.0
    if failures + rest <= allowed:
        return 1.0
    return float(betabinom.cdf(allowed - failures, rest, failures + 0.5,
                               flown - failures + 0.5))


def sequential_verdict(landed: int, flown: int, full_flights: int, threshold: float,
                       confidence: float = 0.95) -> tuple[str | None, str]:
    """``("meets" | "fails" | None, rule)`` after ``flown`` flights of a design whose full
    campaign is ``full_flights``; None: fly another round (module docstring, rules 1-4)."""
    if flown <= 0:
        return None, ""
    failures = flown - landed
    allowed = math.floor((1.0 - threshold) * full_flights + 1e-9)
    if failures > allowed:
        return "fails", "curtailed"
    if flown >= full_flights:
        return ("meets" if failures <= allowed else "fails"), "full campaign"
    if failures + (full_flights - flown) <= allowed:
        return "meets", "curtailed"
    p_meet = full_campaign_meets_probability(failures, flown, full_flights, threshold)
    if p_meet >= confidence:
        return "meets", "predicted"
    if p_meet <= 1.0 - confidence:
        return "fails", "predicted"
    return None, ""


def rounds(flights: int, round_flights: int) -> list[tuple[int, int]]:
    """The rounds of a campaign of ``flights`` per wind: ``[start, stop)`` flight indices."""
    return [(s, min(s + round_flights, flights)) for s in range(0, flights, round_flights)]


def design_seeds(master_seed: int, design_index: int, n_winds: int, flights: int) -> np.ndarray:
    """``(n_winds, flights)`` independent 63-bit seeds of one design's flights: flight ``j`` of
    wind ``w`` keyed by ``(design_index, w, j)`` (numpy SeedSequence), so a seed does not
    depend on the other designs, on the number of winds or on the campaign's length."""
    seeds = [[int(np.random.SeedSequence(master_seed, spawn_key=(int(design_index), w, j))
                  .generate_state(1, dtype=np.uint64)[0] >> np.uint64(1))
              for j in range(flights)] for w in range(n_winds)]
    return np.asarray(seeds, dtype=np.int64).reshape(n_winds, flights)


# -- the grid ---------------------------------------------------------------------------------

def grid_designs(axes: Mapping[str, np.ndarray], base: Mapping[str, float]) -> pd.DataFrame:
    """Every design of the grid (first axis slowest), sized: the sizing sweep's columns, plus
    ``design_index`` and each design's inputs by the sizing CLI's names (``design.<name>``
    columns are not used; the inputs are the ``inputs`` column, a dict a design job takes)."""
    from sizing import SizingInputs, sweep
    from studies.design_flight import DESIGN_OPTIONS

    fields = {DESIGN_OPTIONS[k]: float(v) for k, v in base.items() if k not in axes}
    with np.errstate(all="ignore"):
        frame = sweep(SizingInputs(**fields), **{DESIGN_OPTIONS[k]: np.asarray(v, dtype=float)
                                                 for k, v in axes.items()})
    frame.insert(0, "design_index", np.arange(len(frame)))
    shape = [np.size(v) for v in axes.values()]
    if axes:
        for pos, name in zip(np.unravel_index(np.arange(len(frame)), shape), axes, strict=True):
            frame[f"{name}_index"] = pos
    inputs = []
    for i in range(len(frame)):
        design = {k: float(v) for k, v in base.items()}
        for name, values in axes.items():
            design[name] = float(np.asarray(values, dtype=float)[frame[f"{name}_index"].iat[i]])
        inputs.append(design)
    frame["inputs"] = inputs
    return frame


def budget_checks(designs: pd.DataFrame, budgets: Mapping[str, float | None]) -> pd.DataFrame:
    """``within_<budget>`` per given budget, ``meets_budgets`` (every one) and
    ``limited_by`` (the budgets a design breaks, as ``"P_g, A_g"``)."""
    out = designs.copy()
    ok = np.ones(len(out), dtype=bool)
    broken = [[] for _ in range(len(out))]
    for name, limit in budgets.items():
        if limit is None:
            continue
        column, _unit, symbol = BUDGETS[name]
        within = (out[column].to_numpy(dtype=float) <= float(limit))
        out[f"within_{name}"] = within
        ok &= within
        for i in np.flatnonzero(~within):
            broken[i].append(symbol)
    out["meets_budgets"] = ok & out["feasible"].to_numpy(dtype=bool)
    out["limited_by"] = [", ".join(b) for b in broken]
    return out


# -- results ----------------------------------------------------------------------------------

def takeoff_ratios(metrics: Mapping[str, float], eq20_4: Mapping[str, float],
                   comparison: Mapping[str, float]) -> dict[str, float]:
    """The still-air take-off against the design's equations: lift-off speed / v* (Eq. 20.3),
    ground travel / L, peak slide-motor power / Eq. 20.4 (the design's P_g, and Eq. 20.4 on the
    simulated plant in its expanded and its factored form), peak on-board power / Eq. 20.7."""
    def ratio(a, b):
        a, b = float(a), float(b)
        return a / b if math.isfinite(a) and math.isfinite(b) and b > 0 else math.nan

    peak = float(metrics.get("peak_slide_power_accelerating_W", math.nan))
    return {
        "liftoff_speed_over_v_star": float(comparison.get("liftoff_speed_over_design", math.nan)),
        "travel_over_rail_length": float(comparison.get("liftoff_distance_over_design",
                                                        math.nan)),
        "slide_power_over_eq20_4": float(comparison.get("peak_slide_power_over_design",
                                                        math.nan)),
        "slide_power_over_eq20_4_expanded_plant": ratio(
            peak, eq20_4.get("eq20_4_ground_power_W", math.nan)),
        "slide_power_over_eq20_4_factored_plant": ratio(
            peak, eq20_4.get("eq20_4_ground_power_factored_W", math.nan)),
        "onboard_power_over_eq20_7": float(comparison.get("peak_onboard_power_over_design",
                                                          math.nan)),
        "peak_slide_power_W": peak,
        "peak_onboard_power_W": float(metrics.get("peak_onboard_power_W", math.nan)),
    }


def _mean_std(values: pd.Series) -> tuple[float, float]:
    v = values.dropna().to_numpy(dtype=float)
    if not v.size:
        return math.nan, math.nan
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0


def design_outcomes(flights: pd.DataFrame, threshold: float, full_flights: int,
                    confidence: float = 0.95) -> dict[str, Any]:
    """One design's landing campaign: the share landed on the rails with its Wilson interval,
    the count of each outcome, touch-down statistics and the verdict of the sequential rule."""
    n = int(len(flights))
    outcome = flights["outcome"] if n else pd.Series([], dtype=object)
    landed = int((outcome == "landed").sum())
    lo, hi = wilson_interval(landed, n, confidence)
    out: dict[str, Any] = {"flights_flown": n, "landed": landed,
                           "landed_share": landed / n if n else math.nan,
                           "landed_ci_low": lo, "landed_ci_high": hi}
    for name in OUTCOMES[1:]:
        out[f"n_{name}"] = int((outcome == name).sum())
    down = flights[outcome.isin(("landed", "off_rails"))] if n else flights
    for col, key in (("touchdown_x_m", "x_m"), ("touchdown_y_m", "y_m"),
                     ("landing_speed_ms", "speed_ms"), ("sink_rate_ms", "sink_ms")):
        mean, std = _mean_std(down[col]) if n and col in down else (math.nan, math.nan)
        out[f"touchdown_{key}_mean"], out[f"touchdown_{key}_std"] = mean, std
    verdict, rule = sequential_verdict(landed, n, full_flights, threshold, confidence)
    out["verdict"] = verdict or "undecided"
    out["decided_by"] = rule
    return out


# -- the turbulence axis ----------------------------------------------------------------------

def study_intensities(params: Mapping[str, Any]) -> list[float | None]:
    """The study's Dryden intensities W20 [m/s] (None: auto, max(wind, 3 m/s)): the list of a
    study of several, else its one stated value (None for the other models) as a list of one."""
    w20 = params.get("turbulence")
    return list(w20) if isinstance(w20, list) else [w20]


def intensity_label(w20_ms: float | None) -> str:
    """An intensity as a column's tag: a MIL-F-8785C level's name (``light``), ``auto``, or
    W20 in m/s with ``p`` for the decimal point (``2p5`` is 2.5 m/s)."""
    from simulation.turbulence import LEVELS_W20_MS

    if w20_ms is None:
        return "auto"
    for name, w in LEVELS_W20_MS.items():
        if abs(w - float(w20_ms)) < 1e-6:
            return name
    return f"{float(w20_ms):g}".replace(".", "p").replace("-", "m").replace("+", "")


def intensity_columns(params: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Per listed intensity of a study of several (none for a study of one): its ``w20_ms``
    (None: auto), ``label`` (:func:`intensity_label`) and its columns in the study table,
    ``flights`` (flown), ``landed``, ``share`` (landed share) and ``verdict``."""
    intensities = study_intensities(params)
    if len(intensities) < 2:
        return []
    out, seen = [], set()
    for k, w20 in enumerate(intensities):
        label = intensity_label(w20)
        label = label if label not in seen else f"{label}_{k}"
        seen.add(label)
        out.append({"index": k, "w20_ms": w20, "label": label,
                    "flights": f"flights_w20_{label}", "landed": f"landed_w20_{label}",
                    "share": f"landed_share_w20_{label}", "verdict": f"verdict_w20_{label}"})
    return out


def combined_verdict(verdicts: Sequence[str]) -> str:
    """A design's verdict over the listed intensities: ``meets`` only when it meets the
    threshold at every one, ``fails`` when it fails at any, otherwise ``undecided``."""
    if any(v == "fails" for v in verdicts):
        return "fails"
    if verdicts and all(v == "meets" for v in verdicts):
        return "meets"
    return "undecided"


def _campaign_outcomes(group: pd.DataFrame, params: Mapping[str, Any],
                       stops: set[int]) -> dict[str, Any]:
    """One design's campaign at one intensity (or a study's only one): outcomes and the
    sequential rule's verdict, decided on whole rounds only."""
    full = int(params["flights"]) * len(params["wind"])
    out = design_outcomes(group, float(params["threshold"]), full,
                          float(params.get("confidence", 0.95)))
    if out["decided_by"] not in ("", "curtailed") and not _whole_rounds(
            group, len(params["wind"]), stops):
        # a cancelled study: the rule decides on whole rounds only (a certain verdict stands)
        out["verdict"], out["decided_by"] = "undecided", ""
    return out


def _outcomes_over_intensities(group: pd.DataFrame, params: Mapping[str, Any],
                               stops: set[int], columns: list[dict]) -> dict[str, Any]:
    """One design's campaigns at every listed intensity: the pooled share, each intensity's
    share and verdict, and the combined verdict (:func:`combined_verdict`)."""
    full = int(params["flights"]) * len(params["wind"]) * len(columns)
    out = design_outcomes(group, float(params["threshold"]), full,
                          float(params.get("confidence", 0.95)))
    verdicts, rules = [], []
    for col in columns:
        at = (group[group["intensity_index"] == col["index"]]
              if len(group) and "intensity_index" in group else group)
        one = _campaign_outcomes(at, params, stops)
        out[col["flights"]], out[col["landed"]] = one["flights_flown"], one["landed"]
        out[col["share"]], out[col["verdict"]] = one["landed_share"], one["verdict"]
        verdicts.append(one["verdict"])
        rules.append((col["label"], one["verdict"], one["decided_by"]))
    out["verdict"] = combined_verdict(verdicts)
    if out["verdict"] == "fails":
        label, _v, rule = next(r for r in rules if r[1] == "fails")
        out["decided_by"] = f"{rule} at {label}"
    elif out["verdict"] == "meets":
        out["decided_by"] = ", ".join(dict.fromkeys(r[2] for r in rules))
    else:
        out["decided_by"] = ""
    return out


def _envelope_edges(flights: pd.DataFrame, threshold: float) -> dict[int, float]:
    """Per design, the W20 [m/s] where its landed share falls below ``threshold``
    (:func:`simulation.envelope.envelope_edges` over its flights); NaN beyond the largest."""
    from simulation.envelope import envelope_edges, envelope_table

    if not len(flights) or "w20_ms" not in flights:
        return {}
    frame = flights.assign(aircraft=flights["design_index"].astype(int),
                           w20_ms=pd.to_numeric(flights["w20_ms"], errors="coerce"))
    edges = envelope_edges(envelope_table(frame), threshold)
    return {int(d): math.nan if e is None else float(e) for d, e in edges.items()}


def study_table(designs: pd.DataFrame, takeoffs: pd.DataFrame, flights: pd.DataFrame,
                params: Mapping[str, Any]) -> pd.DataFrame:
    """The per-design table of a study: sizing, budgets, take-off ratios, landing campaign,
    ``meets_threshold``, ``in_region`` (threshold and budgets) and ``recommended``; with
    several intensities also each intensity's flights, share and verdict
    (:func:`intensity_columns`) and ``envelope_edge_w20_ms`` (module docstring)."""
    table = budget_checks(designs, {k: params.get(k) for k in BUDGETS})
    table = table.drop(columns=["inputs"], errors="ignore")
    if len(takeoffs):
        table = table.merge(takeoffs, on="design_index", how="left")
    rows = []
    groups = dict(tuple(flights.groupby("design_index"))) if len(flights) else {}
    stops = {stop for _start, stop in rounds(int(params["flights"]),
                                             int(params.get("round_flights", 1)))}
    columns = intensity_columns(params)
    for i in table["design_index"]:
        group = groups.get(int(i), pd.DataFrame(columns=["outcome"]))
        out = (_outcomes_over_intensities(group, params, stops, columns) if columns
               else _campaign_outcomes(group, params, stops))
        rows.append({"design_index": int(i), **out})
    table = table.merge(pd.DataFrame(rows), on="design_index", how="left")
    table = table.merge(circuit_onboard_power(table, flights), on="design_index", how="left")
    if columns:
        edges = _envelope_edges(flights, float(params["threshold"]))
        table["envelope_edge_w20_ms"] = [edges.get(int(i), math.nan)
                                         for i in table["design_index"]]
    flyable = table["feasible"].to_numpy(dtype=bool).copy()
    if "simulation_error" in table:
        table["simulation_error"] = table["simulation_error"].fillna("")
        flyable &= table["simulation_error"].eq("").to_numpy()
        table.loc[table["simulation_error"].ne(""), "verdict"] = "cannot fly"
    table.loc[~table["feasible"].astype(bool), "verdict"] = "infeasible"
    table["meets_threshold"] = flyable & table["verdict"].eq("meets").to_numpy()
    table["in_region"] = table["meets_threshold"] & table["meets_budgets"]
    if params.get("site") is not None:
        table = table.merge(yield_table(table, flights, params), on="design_index", how="left")
    best = recommend(table, params.get("objective", "ground_power"))
    table["recommended"] = table["design_index"] == (best if best is not None else -1)
    return table


#: the on-board power the simulated circuits needed, per design, beside Eq. (20.7)
ONBOARD_COLUMNS = ("circuit_peak_onboard_power_W", "circuit_mean_onboard_power_W",
                   "circuit_peak_onboard_over_eq20_7", "circuit_mean_onboard_over_eq20_7",
                   "onboard_power_below_circuit")


def circuit_onboard_power(table: pd.DataFrame, flights: pd.DataFrame) -> pd.DataFrame:
    """Per design, the on-board power its full cycles needed: the highest peak and the mean of
    the flights' means (free flight, :func:`simulation.campaign.flight_row`) [W], each over
    the design's Eq. (20.7) ``onboard_power_W``, and whether the sizing's P_ob is below the
    flights' peak (flights of an older store without the columns: NaN, False)."""
    out = pd.DataFrame({"design_index": table["design_index"].astype(int)})
    if len(flights) and "circuit_peak_onboard_power_W" in flights:
        by = flights.groupby("design_index")
        peak = by["circuit_peak_onboard_power_W"].max()
        mean = by["circuit_mean_onboard_power_W"].mean()
    else:
        peak = mean = pd.Series(dtype=float)
    p_ob = table.set_index("design_index")["onboard_power_W"].astype(float)
    out["circuit_peak_onboard_power_W"] = out["design_index"].map(peak).astype(float)
    out["circuit_mean_onboard_power_W"] = out["design_index"].map(mean).astype(float)
    eq = out["design_index"].map(p_ob).astype(float)
    out["circuit_peak_onboard_over_eq20_7"] = out["circuit_peak_onboard_power_W"] / eq
    out["circuit_mean_onboard_over_eq20_7"] = out["circuit_mean_onboard_power_W"] / eq
    out["onboard_power_below_circuit"] = (eq < out["circuit_peak_onboard_power_W"]).to_numpy()
    return out


def _whole_rounds(group: pd.DataFrame, n_winds: int, stops: set[int]) -> bool:
    """Whether a design's flights are whole rounds: every wind flown to the same round's end."""
    if not len(group) or "wind_index" not in group:
        return False
    counts = group.groupby("wind_index").size()
    return len(counts) == n_winds and counts.nunique() == 1 and int(counts.iat[0]) in stops


def recommend(table: pd.DataFrame, objective: str = "ground_power") -> int | None:
    """The design index with the least ``objective`` (the most, for the ``max_`` objectives)
    inside the region (threshold and budgets met); ties go to the higher share landed, then the
    lower index. None: an empty region (or, for an energy objective, no design with power)."""
    column = OBJECTIVES[objective][0]
    region = table[table["in_region"].astype(bool)]
    if objective in MAXIMISED:
        if column not in region:
            return None
        region = region[region[column].fillna(0.0) > 0.0]
    if not len(region):
        return None
    order = region.sort_values([column, "landed_share", "design_index"],
                               ascending=[objective not in MAXIMISED, False, True],
                               kind="stable")
    return int(order["design_index"].iat[0])


#: the yield's columns in a study's table (beside each loss cause's ``lost_<cause>_MWh``)
YIELD_COLUMNS = ("annual_energy_MWh", "capacity_factor", "rated_power_W", "cut_in_wind_ms",
                 "rated_wind_ms", "cut_out_wind_ms", "launches_per_year",
                 "landings_failed_per_year", "hours_not_simulated_share",
                 "annual_energy_per_ground_power_MWh_kW", "annual_energy_per_ground_area_MWh_m2")


def _landing_record(group: pd.DataFrame, winds: Sequence[float], index: int):
    """The study's own landed share per wind of one design (its flights)."""
    from power.annual import LandingRecord

    if not len(group) or "wind_index" not in group:
        return None
    shares, flown = [], []
    for w_index, wind in enumerate(winds):
        g = group[group["wind_index"] == w_index]
        if len(g):
            flown.append(float(wind))
            shares.append(float((g["outcome"] == "landed").mean()))
    if not flown:
        return None
    order = np.argsort(flown)
    return LandingRecord(tuple(np.asarray(flown)[order]), tuple(np.asarray(shares)[order]),
                         f"design {index}: the study's flights")


def yield_table(table: pd.DataFrame, flights: pd.DataFrame,
                params: Mapping[str, Any]) -> pd.DataFrame:
    """Per feasible design, its power curve's landmarks and its year at the study's ``site``
    (:mod:`power`), the landing success measured by the study at its winds."""
    from power.evaluate import evaluate_design
    from power.site import site_from_params

    site = site_from_params(params["site"])
    groups = dict(tuple(flights.groupby("design_index"))) if len(flights) else {}
    rows = []
    for _, row in table.iterrows():
        i = int(row["design_index"])
        out: dict[str, Any] = {"design_index": i}
        if bool(row["feasible"]):
            landing = _landing_record(groups.get(i, pd.DataFrame()), params["wind"], i)
            dp = evaluate_design(row.to_dict(), site, landing=landing)
            a, f = dp.annual, dp.features
            out.update(a.row())
            out.update(cut_in_wind_ms=f.cut_in_wind_ms, rated_wind_ms=f.rated_wind_ms,
                       cut_out_wind_ms=f.cut_out_wind_ms)
            out["annual_energy_per_ground_power_MWh_kW"] = (
                a.annual_energy_MWh / (float(row["ground_power_W"]) / 1e3))
            out["annual_energy_per_ground_area_MWh_m2"] = (
                a.annual_energy_MWh / float(row["ground_area_m2"]))
        rows.append(out)
    return pd.DataFrame(rows)


def replay_sequential(flights: pd.DataFrame, winds: Sequence[float], flights_per_wind: int,
                      round_flights: int, threshold: float,
                      confidence: float = 0.95) -> pd.DataFrame:
    """Apply the sequential rule to a *full* campaign's flights (one row each, with
    ``design_index``, ``wind_index``, ``flight``, ``outcome``): per design, the flights the rule
    would have flown, its verdict, and the full campaign's verdict. The benchmark's comparison."""
    full = flights_per_wind * len(winds)
    out = []
    for d, group in flights.groupby("design_index"):
        landed_at = {}
        for _start, stop in rounds(flights_per_wind, round_flights):
            prefix = group[group["flight"] < stop]
            k = int((prefix["outcome"] == "landed").sum())
            verdict, rule = sequential_verdict(k, len(prefix), full, threshold, confidence)
            landed_at = {"flown": len(prefix), "verdict": verdict, "rule": rule}
            if verdict is not None:
                break
        k_all = int((group["outcome"] == "landed").sum())
        full_verdict = sequential_verdict(k_all, len(group), len(group), threshold)[0]
        out.append({"design_index": int(d), "flights_full": int(len(group)),
                    "flights_sequential": landed_at["flown"],
                    "verdict_sequential": landed_at["verdict"], "rule": landed_at["rule"],
                    "verdict_full": full_verdict})
    return pd.DataFrame(out)
