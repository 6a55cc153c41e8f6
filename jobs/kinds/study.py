"""The ``design_study`` job kind: simulation across a grid of sized designs
(:mod:`studies.design_study` holds the statistics and the sequential rule).

Chunks, in this order (the queue's order is the order they run in):

1. one still-air take-off per feasible design (``{"t": "takeoff", "d": i}``);
2. round 0 of every design's landing campaign, then round 1, ...: one chunk per design, round,
   wind and at most ``chunk_flights`` flights (``{"t": "flights", "d": i, "r": r, "w": w,
   "f": [start, stop]}``); a study of several Dryden intensities (``turbulence`` a list) has
   one per design, round, intensity ``k``, wind and flights (``{"t": "flights", "d": i, "r": r,
   "k": k, "w": w, "f": [start, stop]}``), the same seeds at every intensity.

With ``sequential`` (the default), a chunk of round ``r >= 1`` depends on the design's chunks
of the earlier rounds at its intensity (:attr:`jobs.kinds.base.JobKind.depends_on`): it reads their
landed counts and, when the sequential rule has decided the design at that intensity, stores no
flight ("saved"). The decision is a function of seeded flights only, so a study's results do
not depend on the backend, the number of workers or the order the chunks ran in. A design
meets the threshold only if it does at every listed intensity
(:func:`studies.design_study.combined_verdict`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from functools import lru_cache
from typing import Any

import numpy as np
import pandas as pd

from vocabulary import CONTROLLERS

from .base import (
    MAX_SEED,
    ChunkOutput,
    JobFailed,
    JobKind,
    JobParamsError,
    check_keys,
    choice,
    integer,
    number,
    seed,
)
from .simulation_params import (
    TURBULENCE_KEYS,
    TURBULENCE_SCHEMA,
    speed_param,
    turbulence_kwargs,
    turbulence_params,
    wind_speeds,
)
from .sweep import sweep_axis

__all__ = ["DESIGN_STUDY", "MAX_STUDY_DESIGNS", "MAX_STUDY_FLIGHTS", "STUDY_DEFAULTS",
           "study_designs", "study_plan", "study_kind", "flight_kwargs"]

#: at most this many designs in one study's grid
MAX_STUDY_DESIGNS = 400
#: at most this many flights in one study's full campaigns (all designs, winds, intensities and
#: rounds): about an hour and a half on two cores at 0.5 s a flight
MAX_STUDY_FLIGHTS = 20_000
#: at most this many flights per wind and design
MAX_FLIGHTS_PER_WIND = 200

#: what a study uses where the request is silent (the issue's reference study)
STUDY_DEFAULTS: dict[str, Any] = {
    "wind": [0.0, 2.0, 4.0, 6.0], "flights": 25, "round_flights": 5,
    "controller": "scheduled+go-around", "disturbance": "uniform", "threshold": 0.98,
    "confidence": 0.95, "objective": "ground_power", "sequential": True, "chunk_flights": 5,
}


def _axis_param(name: str, value: object) -> object:
    from studies.design_flight import DESIGN_OPTIONS

    normal, _values = sweep_axis(name, DESIGN_OPTIONS[name], value)
    return normal


def _axis_values(params: Mapping[str, Any]) -> dict[str, np.ndarray]:
    from studies.design_flight import DESIGN_OPTIONS
    from studies.design_study import AXES

    return {name: sweep_axis(name, DESIGN_OPTIONS[name], params[name])[1]
            for name in AXES if name in params}


def _base_design(params: Mapping[str, Any]) -> dict[str, float]:
    from studies import DesignParamError, design_inputs_from_params
    from studies.design_study import AXES

    given = params.get("design")
    given = {} if given is None else given
    if not isinstance(given, Mapping):
        raise JobParamsError("design", f"design={given!r} is not allowed: must be an object of "
                             "the other sizing inputs by the sizing CLI's names")
    for name in AXES:  # one value of an axis not swept may come with the other inputs
        if name in given and params.get(name) is not None:
            raise JobParamsError(f"design.{name}", f"design.{name} is not allowed with {name}: "
                                 f"{name} is a study axis here (VALUE or START:STOP:STEP)")
    try:
        return design_inputs_from_params(given)
    except DesignParamError as err:
        raise JobParamsError(err.field, str(err)) from None


def _optional_positive(params: Mapping[str, Any], name: str) -> float | None:
    value = params.get(name)
    return None if value is None else number(name, value, lo=0.0, lo_open=True)


def _site(value: Any) -> dict:
    """The study's site (power.site.site_from_params), checked; kept as given."""
    from power.errors import PowerInputError
    from power.site import site_from_params

    try:
        site_from_params(value)
    except PowerInputError as err:
        raise JobParamsError(err.name if err.name.startswith("site") else f"site.{err.name}",
                             str(err)) from None
    return value


def _validate(params: Mapping[str, Any], selftest: bool = False) -> dict:
    from studies.design_study import AXES, BUDGETS, MAXIMISED, OBJECTIVES

    check_keys(params, [*AXES, "design", "wind", "flights", "round_flights", "controller",
                         *TURBULENCE_KEYS, "seed", "threshold", "confidence", *BUDGETS,
                         "objective", "site", "sequential", "chunk_flights",
                         *(["sleep_ms"] if selftest else [])])
    out: dict[str, Any] = {}
    if selftest:
        out["sleep_ms"] = integer("sleep_ms", params.get("sleep_ms", 0), 0, 10_000)
    n_designs = 1
    for name in AXES:
        if params.get(name) is not None:
            out[name] = _axis_param(name, params[name])
            n_designs *= int(np.size(_axis_values({name: out[name]})[name]))
            if n_designs > MAX_STUDY_DESIGNS:
                raise JobParamsError(name, f"the study's grid is too large with {name}: more "
                                     f"than {MAX_STUDY_DESIGNS} designs")
    base = _base_design(params)
    for name in AXES:  # every axis at the top, one value where it is not swept: one normal form
        out.setdefault(name, base[name])
    out["design"] = {k: v for k, v in base.items() if k not in AXES}
    winds = [speed_param("wind", w)
             for w in wind_speeds({"wind": params.get("wind", STUDY_DEFAULTS["wind"])})]
    out["wind"] = winds
    out["flights"] = integer("flights", params.get("flights", STUDY_DEFAULTS["flights"]), 1,
                             MAX_FLIGHTS_PER_WIND)
    out["round_flights"] = integer("round_flights", params.get(
        "round_flights", STUDY_DEFAULTS["round_flights"]), 1, MAX_FLIGHTS_PER_WIND)
    out["controller"] = choice("controller", params.get(
        "controller", STUDY_DEFAULTS["controller"]), CONTROLLERS)
    out.update(_turbulence(params))
    out["seed"] = seed(params)
    out["threshold"] = number("threshold", params.get("threshold",
                                                       STUDY_DEFAULTS["threshold"]),
                               lo=0.0, hi=1.0, lo_open=True)
    out["confidence"] = number("confidence", params.get("confidence",
                                                         STUDY_DEFAULTS["confidence"]),
                                lo=0.5, hi=0.999)
    for name in BUDGETS:
        value = _optional_positive(params, name)
        if value is not None:
            out[name] = value
    out["objective"] = choice("objective", params.get("objective",
                                                       STUDY_DEFAULTS["objective"]),
                               list(OBJECTIVES))
    if params.get("site") is not None:
        out["site"] = _site(params["site"])
    elif out["objective"] in MAXIMISED:
        raise JobParamsError("site", f"site is required by objective {out['objective']!r}: "
                             'a Weibull {"weibull": [A, k]} or a table {"table": '
                             '{"wind_speeds_ms": [...], "frequency": [...]}}')
    sequential = params.get("sequential", STUDY_DEFAULTS["sequential"])
    if not isinstance(sequential, bool):
        raise JobParamsError("sequential", f"sequential={sequential!r} is not allowed: must be "
                             "true or false")
    out["sequential"] = sequential
    out["chunk_flights"] = integer("chunk_flights", params.get(
        "chunk_flights", STUDY_DEFAULTS["chunk_flights"]), 1, MAX_FLIGHTS_PER_WIND)
    try:
        designs = study_designs(out)
    except ArithmeticError:  # the sizing's shared scalars overflow in Python's arithmetic
        raise JobParamsError("design", "design is not allowed: the study's sizing overflows "
                             "(an input far outside any aircraft's range)") from None
    feasible = designs[designs["feasible"].astype(bool)]
    levels = len(_intensities(out))
    total = len(feasible) * out["flights"] * len(winds) * levels
    if total > MAX_STUDY_FLIGHTS:
        many = f" x {levels} intensities" if levels > 1 else ""
        raise JobParamsError("flights", f"flights={out['flights']} for {len(feasible)} feasible "
                             f"designs x {len(winds)} winds{many} is {total:,} flights: at most "
                             f"{MAX_STUDY_FLIGHTS:,} per study")
    if not len(feasible):
        field = next((name for name in AXES if name in out), "design")
        raise JobParamsError(field, f"none of the study's {len(designs)} designs is feasible: "
                             "the added-mass fixed point of Eqs. 20.3-20.8 has no solution (each "
                             "kilogram of batteries and motors needs more than a kilogram more) "
                             "or the sizing no finite value for any of them; lower the wing "
                             "loading or the target height")
    return out


def _turbulence(params: Mapping[str, Any]) -> dict:
    """The stated turbulence (:func:`jobs.kinds.simulation_params.turbulence_params`, errors
    naming the field): ``turbulence`` one intensity as before, or with the Dryden model a list
    of several (the study's turbulence axis); a list of one is that one."""
    out = turbulence_params({"disturbance": STUDY_DEFAULTS["disturbance"], **params}, many=True)
    if len(out["turbulence"]) == 1:
        out["turbulence"] = out["turbulence"][0]
    return out


def _intensities(params: Mapping[str, Any]) -> list:
    w20 = params.get("turbulence")
    return list(w20) if isinstance(w20, list) else [w20]


def _key(params: Mapping[str, Any]) -> str:
    return json.dumps(params, sort_keys=True)


@lru_cache(maxsize=16)
def _designs_of(key: str) -> pd.DataFrame:
    from studies.design_study import grid_designs

    params = json.loads(key)
    frame = grid_designs(_axis_values(params), params["design"])
    values = frame.select_dtypes("number")
    frame["feasible"] = frame["feasible"].astype(bool) & np.isfinite(values).all(axis=1)
    return frame


def study_designs(params: Mapping[str, Any]) -> pd.DataFrame:
    """The study's grid, sized (one row a design; ``inputs`` the design's sizing inputs)."""
    return _designs_of(_key(params)).copy()


@lru_cache(maxsize=16)
def _plan_of(key: str) -> tuple[list, dict]:
    from studies.design_study import rounds

    params = json.loads(key)
    feasible = [int(i) for i in _designs_of(key).query("feasible")["design_index"]]
    chunks: list[dict] = [{"t": "takeoff", "d": d} for d in feasible]
    by_design_round: dict[tuple[int, int, int], list[int]] = {}
    levels = len(_intensities(params))
    for r, (start, stop) in enumerate(rounds(params["flights"], params["round_flights"])):
        for d in feasible:
            for k in range(levels):
                at = {"k": k} if levels > 1 else {}  # a study of one intensity: as before
                for w in range(len(params["wind"])):
                    for a in range(start, stop, params["chunk_flights"]):
                        by_design_round.setdefault((d, k, r), []).append(len(chunks))
                        chunks.append({"t": "flights", "d": d, "r": r, **at, "w": w,
                                       "f": [a, min(a + params["chunk_flights"], stop)]})
    return chunks, by_design_round


def study_plan(params: Mapping[str, Any]) -> list:
    """The chunks of a study (module docstring), a pure function of its parameters."""
    return _plan_of(_key(params))[0]


def _depends_on(params: dict, index: int) -> list[int]:
    chunks, by_design_round = _plan_of(_key(params))
    chunk = chunks[index]
    if not params["sequential"] or chunk["t"] != "flights":
        return []
    return [i for r in range(chunk["r"])
            for i in by_design_round[(chunk["d"], chunk.get("k", 0), r)]]


def _units(params: dict, chunk: dict) -> int:
    return 1 if chunk["t"] == "takeoff" else chunk["f"][1] - chunk["f"][0]


def _inputs_of(params: dict, d: int) -> dict[str, float]:
    return dict(_designs_of(_key(params))["inputs"].iat[d])


def _study_takeoff(params: dict, inputs: dict) -> dict:
    from studies.study_flights import study_takeoff

    return study_takeoff(inputs, winds_ms=params["wind"])


def flight_kwargs(params: dict, k: int | None) -> dict:
    """run_flight's turbulence keywords of the study's ``k``-th intensity (None: its one)."""
    kwargs = turbulence_kwargs(params)
    if k is not None:
        kwargs["w20_ms"] = _intensities(params)[k]
    return kwargs


def _study_flight(params: dict, inputs: dict, wind: float, seed: int,
                  k: int | None = None) -> dict | None:
    from studies.study_flights import study_flight

    return study_flight(inputs, wind, seed, params["controller"], **flight_kwargs(params, k))


def _run_takeoff_chunk(params: dict, chunk: dict, takeoff) -> ChunkOutput:
    try:
        row = takeoff(params, _inputs_of(params, chunk["d"]))
    except Exception as err:  # the simulation's own error, with the design named
        raise JobFailed(f"take-off of design {chunk['d']}: {type(err).__name__}: {err}") \
            from err
    return ChunkOutput(tables={"takeoffs": pd.DataFrame([{"design_index": chunk["d"], **row}])},
                       summary={"t": "takeoff", "d": chunk["d"]}, units=1)


def _decided(params: dict, chunk: dict, results: dict[int, dict]) -> str | None:
    """The sequential rule's verdict on the design from its earlier rounds, or None."""
    from studies.design_study import sequential_verdict

    if not params["sequential"] or chunk["r"] == 0:
        return None
    flown = sum(int(s.get("flown", 0)) for s in results.values())
    landed = sum(int(s.get("landed", 0)) for s in results.values())
    if any(s.get("unflyable") for s in results.values()):
        return "unflyable"
    full = params["flights"] * len(params["wind"])  # of this intensity
    verdict, _rule = sequential_verdict(landed, flown, full, params["threshold"],
                                        params["confidence"])
    return verdict


def _run_flights_chunk(params: dict, chunk: dict, should_cancel, results, fly) -> ChunkOutput:
    from studies.design_study import design_seeds

    d, w, k = chunk["d"], chunk["w"], chunk.get("k")
    start, stop = chunk["f"]
    planned = stop - start
    base = {"t": "flights", "d": d, "r": chunk["r"], **({"k": k} if k is not None else {})}
    verdict = _decided(params, chunk, results or {})
    if verdict == "unflyable":
        return ChunkOutput(summary={**base, "flown": 0, "landed": 0, "unflyable": planned},
                           units=planned)
    if verdict is not None:  # decided by the earlier rounds: these flights are saved
        return ChunkOutput(summary={**base, "flown": 0, "landed": 0, "saved": planned,
                                    "decided": verdict}, units=planned)
    inputs = _inputs_of(params, d)
    seeds = design_seeds(params["seed"], d, len(params["wind"]), params["flights"])[w]
    wind = params["wind"][w]
    # a study of several intensities: the same seeds at each, the intensity in the row
    at = {} if k is None else {"intensity_index": k, "w20_ms": _intensities(params)[k]}
    where = "" if k is None else f", W20 {_w20_text(at['w20_ms'])}"
    rows = []
    for j in range(start, stop):
        if should_cancel():
            break
        try:
            row = fly(params, inputs, wind, int(seeds[j])) if k is None else \
                fly(params, inputs, wind, int(seeds[j]), k)
        except Exception as err:
            raise JobFailed(f"flight {j} of design {d} (wind {wind:g} m/s{where}, seed "
                            f"{seeds[j]}): {type(err).__name__}: {err}") from err
        if row is None:  # the design cannot be made a plant (its take-off row says why)
            return ChunkOutput(summary={**base, "flown": 0, "landed": 0, "unflyable": planned},
                               units=planned)
        rows.append({"design_index": d, "wind_index": w, "wind_ms": wind, **at, "flight": j,
                     "round": chunk["r"], "seed": int(seeds[j]), **row})
    landed = sum(r["outcome"] == "landed" for r in rows)
    partial = len(rows) < planned
    return ChunkOutput(tables={"flights": pd.DataFrame(rows)} if rows else {},
                       summary={**base, "flown": len(rows), "landed": int(landed), "saved": 0},
                       units=len(rows), partial=partial)


def _w20_text(w20: float | None) -> str:
    return "auto" if w20 is None else f"{w20:g} m/s"


def _chunk_runner(takeoff, fly):
    def run_chunk(params, chunk, progress, should_cancel, results=None) -> ChunkOutput:
        if chunk["t"] == "takeoff":
            return _run_takeoff_chunk(params, chunk, takeoff)
        return _run_flights_chunk(params, chunk, should_cancel, results, fly)
    return run_chunk


def _summarize(params, summaries, load_table) -> ChunkOutput:
    from studies.design_study import MAXIMISED, OBJECTIVES, intensity_columns, study_table

    designs = study_designs(params)
    takeoffs, flights = load_table("takeoffs"), load_table("flights")
    if len(flights) and "outcome" not in flights:
        flights = pd.DataFrame(columns=["design_index", "outcome"])
    table = study_table(designs, takeoffs, flights, params)
    flown = int(sum(int(s.get("flown", 0)) for s in summaries))
    saved = int(sum(int(s.get("saved", 0)) for s in summaries))
    unflyable = int(sum(int(s.get("unflyable", 0)) for s in summaries))
    levels = len(_intensities(params))
    full = int(table["feasible"].sum()) * params["flights"] * len(params["wind"]) * levels
    cannot = table[table["verdict"] == "cannot fly"]
    out: dict[str, Any] = {
        "designs": int(len(table)), "feasible": int(table["feasible"].sum()),
        "cannot_fly": int(len(cannot)),
        "meets_threshold": int(table["meets_threshold"].sum()),
        "in_region": int(table["in_region"].sum()),
        "flights_flown": flown, "flights_saved": saved, "flights_full_campaign": full,
        "flights_of_designs_that_cannot_fly": unflyable,
        "flights_not_flown": max(0, full - flown - saved - unflyable),
    }
    if len(cannot):
        out["cannot_fly_reason"] = (f"design {int(cannot['design_index'].iat[0])}: "
                                    + str(cannot["simulation_error"].iat[0]))
    columns = intensity_columns(params)
    if columns:  # the turbulence axis: what the table's per-intensity columns are
        out["intensities"] = [{"w20_ms": c["w20_ms"], "label": c["label"],
                               "landed_share_column": c["share"],
                               "verdict_column": c["verdict"],
                               "meets_threshold": int(table[c["verdict"]].eq("meets").sum())}
                              for c in columns]
        out["envelope_threshold"] = params["threshold"]
    every = " at every intensity" if columns else ""
    if params.get("site") is not None:
        from power.site import site_from_params

        out["site"] = site_from_params(params["site"]).describe()
    best = table[table["recommended"]]
    if len(best):
        row = best.iloc[0]
        out["recommended"] = _recommended(row, params)
        column, label, unit = OBJECTIVES[params["objective"]]
        most = "most" if params["objective"] in MAXIMISED else "least"
        value = f"{row[column]:,.3g}" if params["objective"] in MAXIMISED else f"{row[column]:,.0f}"
        out["message"] = (f"recommended: design {int(row['design_index'])} (wingspan "
                          f"{row['wingspan_m']:g} m, wing loading {row['wing_loading_kg_m2']:g} "
                          f"kg/m2, rail {row['rail_length_m']:g} m): the {most} {label} "
                          f"= {value} {unit} among {out['in_region']} designs that land "
                          f"{100 * params['threshold']:g} % on the rails{every} within the "
                          "budgets")
    else:
        out["recommended"] = None
        out["message"] = _empty_region_message(table, params)
    if len(cannot):
        out["message"] += (f"; {len(cannot)} of the {out['feasible']} feasible designs cannot "
                           f"be flown ({out['cannot_fly_reason']})")
    return ChunkOutput(tables={"designs": table}, summary=out)


def _recommended(row: pd.Series, params: dict) -> dict[str, Any]:
    """The recommended design: its inputs, costs, share landed and margins."""
    from studies.design_study import BUDGETS

    design = {**params["design"], "wingspan": float(row["wingspan_m"]),
              "wing_loading": float(row["wing_loading_kg_m2"]),
              "rail_length": float(row["rail_length_m"])}
    margins = {"landed_share_minus_threshold": float(row["landed_share"] - params["threshold"]),
               "ci_low_minus_threshold": float(row["landed_ci_low"] - params["threshold"])}
    for name, (column, _unit, _symbol) in BUDGETS.items():
        if params.get(name) is not None:
            margins[f"{name}_fraction_left"] = float(1.0 - row[column] / params[name])
    keep = ("design_index", "wingspan_m", "wing_loading_kg_m2", "rail_length_m", "mass_kg",
            "added_mass_kg", "takeoff_speed_ms", "ground_power_W", "onboard_power_W",
            "ground_area_m2", "flights_flown", "landed", "landed_share", "landed_ci_low",
            "landed_ci_high")
    from studies.design_study import YIELD_COLUMNS

    keep += tuple(c for c in YIELD_COLUMNS if c in row.index)
    out = {"design": design, **{k: _plain(row[k]) for k in keep}, "margins": margins}
    from studies.design_study import intensity_columns

    columns = intensity_columns(params)
    if columns:  # its share landed at each intensity (it meets the threshold at every one)
        out["landed_share_at"] = [{"w20_ms": c["w20_ms"], "label": c["label"],
                                   "flights_flown": _plain(row[c["flights"]]),
                                   "landed": _plain(row[c["landed"]]),
                                   "landed_share": _plain(row[c["share"]])} for c in columns]
        out["envelope_edge_w20_ms"] = _plain(row["envelope_edge_w20_ms"])
        margins["least_landed_share_minus_threshold"] = float(
            min(row[c["share"]] for c in columns) - params["threshold"])
    return out


def _plain(value):
    if isinstance(value, np.integer | np.bool_):
        return value.item()
    if isinstance(value, np.floating | float):
        return float(value) if math.isfinite(value) else None
    return value


def _empty_region_message(table: pd.DataFrame, params: dict) -> str:
    threshold = f"{100 * params['threshold']:g} %"
    rails = "on the rails" + (" at every intensity" if len(_intensities(params)) > 1 else "")
    if not table["meets_threshold"].any():
        best = table[table["feasible"]].sort_values("landed_share", ascending=False)
        if len(best) and math.isfinite(best["landed_share"].iat[0]):
            b = best.iloc[0]
            return (f"no design lands {threshold} {rails}: the best, design "
                    f"{int(b['design_index'])}, landed {int(b['landed'])} of "
                    f"{int(b['flights_flown'])}")
        return f"no design lands {threshold} {rails}"
    return (f"{int(table['meets_threshold'].sum())} designs land {threshold} {rails}, but "
            "none of them is within the budgets: "
            + "; ".join(sorted(set(table.loc[table['meets_threshold'], 'limited_by']))) + " break")


_AXIS_SCHEMA = {"oneOf": [{"type": "number"}, {"type": "string"},
                          {"type": "array", "items": {"type": "number"}, "minItems": 1}],
                "description": "VALUE, 'START:STOP:STEP' (as sizing sweep) or a list"}


def _schema() -> dict:
    from studies.design_study import BUDGETS, OBJECTIVES

    props: dict[str, Any] = {
        "wing_loading": {**_AXIS_SCHEMA, "description": "[kg/m2] " + _AXIS_SCHEMA["description"]},
        "wingspan": {**_AXIS_SCHEMA, "description": "[m] " + _AXIS_SCHEMA["description"]},
        "rail_length": {**_AXIS_SCHEMA, "description": "[m] " + _AXIS_SCHEMA["description"]},
        "design": {"type": "object", "description": "the other sizing inputs by the sizing "
                   "CLI's names (defaults: Table 20.1's aircraft 2)"},
        "wind": {"oneOf": [{"type": "number", "minimum": 0, "maximum": 20},
                           {"type": "array", "items": {"type": "number", "minimum": 0,
                                                       "maximum": 20}, "minItems": 1}],
                 "description": "[m/s] nominal winds (default 0, 2, 4, 6)"},
        "flights": {"type": "integer", "minimum": 1, "maximum": MAX_FLIGHTS_PER_WIND,
                    "description": "the full campaign's flights per wind and design (default "
                    "25)"},
        "round_flights": {"type": "integer", "minimum": 1, "maximum": MAX_FLIGHTS_PER_WIND,
                          "description": "flights per wind in one round of the sequential "
                          "test (default 5)"},
        "controller": {"type": "string", "enum": list(CONTROLLERS),
                       "description": "default scheduled+go-around (the best)"},
        **TURBULENCE_SCHEMA,
        "turbulence": {"description": "Dryden intensities, one or a list (the study's "
                       "turbulence axis: every design flies every intensity with the same seeds "
                       "and meets the threshold only if it does at each): W20 [m/s] 0-40 or "
                       "'light', 'moderate', 'severe', or null/'auto' = max(wind, 3 m/s); "
                       "several need disturbance 'dryden'",
                       "anyOf": [{"type": "array", "minItems": 1,
                                  "items": {"anyOf": [{"type": "number", "minimum": 0,
                                                       "maximum": 40}, {"type": "string"},
                                                      {"type": "null"}]}},
                                 {"type": "number", "minimum": 0, "maximum": 40},
                                 {"type": "string"}, {"type": "null"}]},
        "seed": {"type": "integer", "minimum": 0, "maximum": MAX_SEED},
        "threshold": {"type": "number", "exclusiveMinimum": 0, "maximum": 1,
                      "description": "landing-success threshold, share on the rails (default "
                      "0.98)"},
        "confidence": {"type": "number", "minimum": 0.5, "maximum": 0.999,
                       "description": "confidence of the reported Wilson interval and of the "
                       "sequential rule's predicted verdicts (default 0.95)"},
        "objective": {"type": "string", "enum": list(OBJECTIVES),
                      "description": "what the recommended design minimises (ground_power, "
                      "ground_area) or maximises (max_annual_energy*: needs site)"},
        "site": {"type": "object", "description": "the site of the annual energy: "
                 '{"weibull": [A, k]} or {"table": {"wind_speeds_ms": [...], "frequency": '
                 '[...]}}, optional reference_height_m (100 m)',
                 "properties": {"weibull": {"type": "array", "items": {"type": "number"},
                                            "minItems": 2, "maxItems": 2},
                                "table": {"type": "object"},
                                "reference_height_m": {"type": "number",
                                                       "exclusiveMinimum": 0}},
                 "additionalProperties": False},
        "sequential": {"type": "boolean", "description": "stop a design's campaign once the "
                       "sequential rule has decided it (default true)"},
        "chunk_flights": {"type": "integer", "minimum": 1, "maximum": MAX_FLIGHTS_PER_WIND},
    }
    for name, (column, unit, symbol) in BUDGETS.items():
        props[name] = {"type": "number", "exclusiveMinimum": 0,
                       "description": f"[{unit}] budget on {symbol} ({column})"}
    return {"type": "object", "additionalProperties": False, "properties": props}


def study_kind(name: str, description: str, takeoff, fly, selftest: bool = False) -> JobKind:
    """A design-study kind over ``takeoff(params, inputs) -> row`` and ``fly(params, inputs,
    wind, seed[, k]) -> row`` (None: the design cannot be made a plant); with ``selftest`` it
    takes ``sleep_ms`` (the test-only ``selftest_design_study`` of :mod:`jobs.kinds.selftest`:
    the same plan, rule and summary over fake take-offs and flights)."""
    schema = _schema()
    if selftest:
        schema["properties"]["sleep_ms"] = {"type": "integer", "minimum": 0, "maximum": 10_000}
    return JobKind(
        name=name, description=description,
        validate=lambda p: _validate(p, selftest=selftest), plan=study_plan,
        run_chunk=_chunk_runner(takeoff, fly), summarize=_summarize, units=_units,
        unit_name="runs", primary_table="designs", params_schema=schema,
        seed_of=lambda p: p["seed"], depends_on=_depends_on)


#: the study of sized designs (it needs both sizing and simulation)
DESIGN_STUDY = study_kind(
    "design_study", "simulation across a grid of sized designs: take-off ratios to Eqs. "
    "20.3-20.7, landing campaigns with a sequential test, the recommended design",
    _study_takeoff, _study_flight)
