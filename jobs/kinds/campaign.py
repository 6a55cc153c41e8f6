"""The ``campaign`` kind: the Monte Carlo landing campaign of Table 20.3 (flights per
aircraft, wind and Dryden intensity, seeds from the master seed, ``simulation.campaign``) in
chunks of ``chunk_flights`` flights; with several intensities its summary adds the landing
envelope. :func:`flight_chunks` and :data:`CAMPAIGN_SCHEMA_PROPS` are the campaigns' shared plan
and parameters (``selftest_campaign`` flies the same plan)."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from typing import Any

from vocabulary import AIRCRAFT, CONTROLLERS

from .base import (
    MAX_FLIGHTS,
    MAX_SEED,
    ChunkOutput,
    JobFailed,
    JobKind,
    JobParamsError,
    check_keys,
    choice,
    integer,
    seed,
)
from .simulation_params import (
    DESIGN_SCHEMA,
    LAUNCH_LIMIT_SCHEMA,
    SIM_PROPS,
    TURBULENCE_KEYS,
    TURBULENCE_SCHEMA,
    check_design_winds,
    design_params,
    design_setup,
    launch_limit_param,
    speed_param,
    turbulence_params,
    wind_speeds,
)

__all__ = ["CAMPAIGN", "CAMPAIGN_SCHEMA_PROPS", "ENVELOPE_THRESHOLD", "flight_chunks"]

#: the landed share that marks a landing envelope's edge in a campaign's summary (the design
#: studies' default threshold; the page redraws the edge at any other)
ENVELOPE_THRESHOLD = 0.98


def flight_chunks(total: int, chunk_flights: int) -> list[list[int]]:
    """Flight indices [start, stop) of each chunk."""
    return [[s, min(s + chunk_flights, total)] for s in range(0, total, chunk_flights)]


CAMPAIGN_SCHEMA_PROPS = {
    "wind": {"oneOf": [{"type": "number", "minimum": 0, "maximum": 30},
                       {"type": "array", "items": {"type": "number", "minimum": 0,
                                                   "maximum": 30}, "minItems": 1}],
             "description": "[m/s] wind speed, or a list of them (flights per wind each)"},
    "flights": {"type": "integer", "minimum": 1, "maximum": MAX_FLIGHTS,
                "description": f"flights per wind; at most {MAX_FLIGHTS} flights in all"},
    "seed": {"type": "integer", "minimum": 0, "maximum": MAX_SEED,
             "description": "master seed; each flight's seed is derived from it"},
    "chunk_flights": {"type": "integer", "minimum": 1, "maximum": MAX_FLIGHTS,
                      "description": "flights per chunk (a unit of fan-out and of progress)"},
}


def _names_list(name: str, value: object, allowed: Sequence[str]) -> list[str]:
    values = value.split(",") if isinstance(value, str) else value
    if not isinstance(values, list) or not values:
        raise JobParamsError(name, f"{name}={value!r} is not allowed: one of "
                             + ", ".join(allowed) + ", or a list of them")
    return [choice(name, v.strip() if isinstance(v, str) else v, allowed) for v in values]


def _campaign_validate(params: Mapping[str, Any]) -> dict:
    check_keys(params, ["aircraft", "design", "wind", "flights", "seed", "controller",
                         *TURBULENCE_KEYS, "launch_gust_limit", "chunk_flights"])
    design = design_params(params)
    aircraft = ["design"] if design is not None else _names_list(
        "aircraft", params.get("aircraft", "heavy"), AIRCRAFT)
    winds = [speed_param("wind", w) for w in wind_speeds(params)]
    if design is not None:
        check_design_winds(design, winds)
    flights = integer("flights", params.get("flights", 10), 1, MAX_FLIGHTS)
    turbulence = turbulence_params(params, many=True)
    levels = len(turbulence["turbulence"])
    total = flights * len(winds) * len(aircraft) * levels
    if total > MAX_FLIGHTS:
        raise JobParamsError("flights", f"flights={flights} for {len(aircraft)} aircraft x "
                             f"{len(winds)} winds x {levels} intensities is {total:,} flights: "
                             f"at most {MAX_FLIGHTS:,} per job")
    return {"aircraft": aircraft, **({"design": design} if design is not None else {}),
            "wind": winds, "flights": flights, "seed": seed(params),
            "controller": choice("controller", params.get("controller", "chapter"),
                                 CONTROLLERS),
            **turbulence, **launch_limit_param(params),
            "chunk_flights": integer("chunk_flights", params.get("chunk_flights", 5), 1,
                                     MAX_FLIGHTS)}


def _campaign_total(params: dict) -> int:
    return (params["flights"] * len(params["wind"]) * len(params["aircraft"])
            * len(params.get("turbulence") or [None]))


def _campaign_tasks(params: dict):
    from simulation.campaign import campaign_tasks

    design = None
    if params.get("design") is not None:
        design = design_setup(params["design"])[1].design
    # runs stored before the turbulence choice flew the uniform wind
    return campaign_tasks(params["aircraft"], params["wind"], params["flights"],
                          params["seed"], params["controller"],
                          params.get("disturbance", "uniform"), params.get("gust_period", 2.0),
                          design, gust_amplitude=params.get("gust_amplitude", 0.3),
                          w20s_ms=params.get("turbulence") or [None],
                          **({"launch_gust_limit_ms": params["launch_gust_limit"]}
                             if params.get("launch_gust_limit") is not None else {}))


def _sim_campaign_run_chunk(params, chunk, progress, should_cancel) -> ChunkOutput:
    from simulation.campaign import run_campaign

    start, stop = chunk
    tasks = _campaign_tasks(params)[start:stop]
    try:
        res = run_campaign(tasks, workers=1, progress=lambda done, total: progress(done),
                           should_cancel=should_cancel)
    except Exception as err:  # the simulation's own error: the run fails with it
        raise JobFailed(f"flights {start}-{stop - 1}: {type(err).__name__}: {err}") from err
    return ChunkOutput(tables={"flights": res.flights}, summary={"flights": len(res.flights)},
                       units=len(res.flights), partial=bool(res.partial))


def _sim_campaign_summarize(params, summaries, load_table) -> dict:
    from simulation.campaign import summarise

    flights = load_table("flights")
    out: dict[str, Any] = {"flights": int(len(flights)), "flights_planned": _campaign_total(params)}
    if len(flights) and "outcome" in flights:
        out["outcomes"] = {str(k): int(v) for k, v in flights["outcome"].value_counts().items()}
        out["table_20_3"] = json.loads(summarise(flights).to_json(orient="records"))
        if len(params.get("turbulence") or []) > 1:
            from simulation.envelope import envelope_edges, envelope_table

            table = envelope_table(flights)
            out["envelope"] = json.loads(table.to_json(orient="records"))
            out["envelope_threshold"] = ENVELOPE_THRESHOLD
            out["envelope_edge_w20_ms"] = envelope_edges(table, ENVELOPE_THRESHOLD)
    if params.get("design") is not None:
        row, sized = design_setup(params["design"])
        out["design"] = row
        out["sized_plant"] = sized.report
    return out


_PRESET = {"type": "string", "enum": [*AIRCRAFT, "design"], "description": "Table 20.2 "
           "preset, or 'design' (with design)"}
_LIST_OF = {"aircraft": {"oneOf": [_PRESET, {"type": "array", "items": _PRESET, "minItems": 1}]},
            "wind": {"oneOf": [SIM_PROPS["wind"], {"type": "array", "items": SIM_PROPS["wind"],
                                                   "minItems": 1}]}}

CAMPAIGN = JobKind(
    name="campaign", description="Monte Carlo landing campaign (Table 20.3): flights "
    "per aircraft and wind, seeds from the master seed",
    validate=_campaign_validate,
    plan=lambda p: flight_chunks(_campaign_total(p), p["chunk_flights"]),
    run_chunk=_sim_campaign_run_chunk, summarize=_sim_campaign_summarize,
    units=lambda params, chunk: chunk[1] - chunk[0], unit_name="flights",
    primary_table="flights", seed_of=lambda p: p["seed"],
    params_schema={"type": "object", "additionalProperties": False, "properties": {
        **CAMPAIGN_SCHEMA_PROPS, **_LIST_OF, "controller": SIM_PROPS["controller"],
        "design": DESIGN_SCHEMA, **TURBULENCE_SCHEMA, **LAUNCH_LIMIT_SCHEMA,
        "turbulence": {"description": "Dryden intensities, one or a list (the landing "
                       "envelope's axis): W20 [m/s] 0-40 or 'light', 'moderate', "
                       "'severe', or null/'auto' = max(wind, 3 m/s)",
                       "anyOf": [{"type": "array"}, {"type": "number"},
                                 {"type": "string"}, {"type": "null"}]}}})
