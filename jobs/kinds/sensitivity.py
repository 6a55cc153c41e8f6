"""The ``sensitivity`` kind: Morris screening of landings (:mod:`simulation.screening`) for a
preset or a sized design, in chunks of ``chunk_points`` Morris points.

The flights are stated up front: ``trajectories`` x (factors + 1) points x ``flights`` per point,
at most :data:`jobs.kinds.base.MAX_FLIGHTS`. The plan, the Morris sample and each point's seeds
are pure functions of the parameters, so any backend flies the same flights and a resumed run
flies only the chunks it lacks."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from vocabulary import AIRCRAFT, BEST_CONTROLLER, CONTROLLERS

from .base import (
    MAX_FLIGHTS,
    MAX_SEED,
    ChunkOutput,
    JobFailed,
    JobKind,
    JobParamsError,
    check_keys,
    choice,
    derive_seeds,
    integer,
    number,
    seed,
)
from .simulation_params import DESIGN_SCHEMA, SIM_PROPS, design_params, design_setup

__all__ = ["SENSITIVITY", "screening_flights"]

_KEYS = ("aircraft", "design", "controller", "factors", "ranges", "trajectories", "levels",
         "flights", "seed", "chunk_points")


def _factor_table() -> dict:
    from simulation.screening import MORRIS_FACTORS

    return MORRIS_FACTORS


def _factors(params: Mapping[str, Any]) -> list[str]:
    known = _factor_table()
    given = params.get("factors", list(known))
    values = given.split(",") if isinstance(given, str) else given
    if not isinstance(values, list) or len(values) < 2:
        raise JobParamsError("factors", f"factors={given!r} is not allowed: at least two of "
                             + ", ".join(known))
    out = [choice("factors", v.strip() if isinstance(v, str) else v, list(known))
           for v in values]
    if len(set(out)) != len(out):
        raise JobParamsError("factors", f"factors={given!r} is not allowed: each factor once")
    return out


def _ranges(params: Mapping[str, Any], factors: list[str], max_wind: float | None) -> dict:
    """Each factor's [low, high]: its stated default, or the user's; the wind within a sized
    design's limit."""
    table, given = _factor_table(), params.get("ranges") or {}
    if not isinstance(given, Mapping):
        raise JobParamsError("ranges", "ranges must be an object: factor -> [low, high]")
    out = {}
    for name in given:
        if name not in factors:
            raise JobParamsError("ranges", f"ranges: {name!r} is not a screened factor (one of "
                                 + ", ".join(factors) + ")")
    for name in factors:
        f = table[name]
        lo, hi = given.get(name, [f.low, f.high if name != "wind" or max_wind is None
                                  else min(f.high, max_wind)])
        lo = number(f"ranges.{name}", lo, lo=0.0)
        hi = number(f"ranges.{name}", hi, lo=0.0)
        if not lo < hi:
            raise JobParamsError("ranges", f"ranges.{name}=[{lo:g}, {hi:g}] is not allowed: "
                                 "low must be < high")
        if f.kind == "scale" and lo <= 0.0:
            raise JobParamsError("ranges", f"ranges.{name}=[{lo:g}, {hi:g}] is not allowed: "
                                 "a multiplier of the nominal value must be > 0")
        if name == "wind" and max_wind is not None and hi > max_wind:
            raise JobParamsError("ranges", f"ranges.wind=[{lo:g}, {hi:g}] is not allowed: at "
                                 f"most {max_wind:.3g} m/s for this design (its wind limit)")
        if name == "gust" and hi > 1.0:
            raise JobParamsError("ranges", f"ranges.gust=[{lo:g}, {hi:g}] is not allowed: the "
                                 "uniform model's amplitude is a fraction of the wind, <= 1")
        out[name] = [lo, hi]
    return out


def _validate(params: Mapping[str, Any]) -> dict:
    check_keys(params, _KEYS)
    design = design_params(params)
    aircraft = "design" if design is not None else choice(
        "aircraft", params.get("aircraft", "heavy"), AIRCRAFT)
    max_wind = design_setup(design)[1].max_wind_ms if design is not None else None
    factors = _factors(params)
    trajectories = integer("trajectories", params.get("trajectories", 6), 2, 100)
    levels = integer("levels", params.get("levels", 4), 2, 20)
    if levels % 2:
        raise JobParamsError("levels", f"levels={levels} is not allowed: an even number (the "
                             "Morris grid's step is levels / (2 (levels - 1)))")
    flights = integer("flights", params.get("flights", 4), 1, MAX_FLIGHTS)
    total = trajectories * (len(factors) + 1) * flights
    if total > MAX_FLIGHTS:
        raise JobParamsError("flights", f"{trajectories} trajectories x {len(factors) + 1} "
                             f"points x {flights} flights is {total:,} flights: at most "
                             f"{MAX_FLIGHTS:,} per job")
    return {"aircraft": aircraft, **({"design": design} if design is not None else {}),
            "controller": choice("controller", params.get("controller", BEST_CONTROLLER),
                                 CONTROLLERS),
            "factors": factors, "ranges": _ranges(params, factors, max_wind),
            "trajectories": trajectories, "levels": levels, "flights": flights,
            "seed": seed(params),
            "chunk_points": integer("chunk_points", params.get("chunk_points", 2), 1, 1000),
            "flights_total": total}


def _points(params: dict) -> int:
    return params["trajectories"] * (len(params["factors"]) + 1)


def _screened(params: dict) -> dict:
    """The screened factors with the run's ranges."""
    from dataclasses import replace

    table = _factor_table()
    return {name: replace(table[name], low=lo, high=hi)
            for name, (lo, hi) in params["ranges"].items()}


def _sample(params: dict):
    from simulation.screening import morris_points

    return morris_points(_screened(params), params["trajectories"], params["levels"],
                         params["seed"] % (2 ** 32))


def _base(params: dict):
    from simulation.screening import screening_base

    sized = design_setup(params["design"])[1] if params.get("design") is not None else None
    return screening_base(params["aircraft"], sized, params["controller"])


def screening_flights(params: dict, start: int, stop: int, progress=lambda done: None,
                      should_cancel=lambda: False) -> tuple[pd.DataFrame, bool]:
    """The flights of points ``start`` to ``stop - 1``: one row each, with the point's factor
    values; and whether a cancel cut them short."""
    from simulation.screening import factor_values, fly_point

    factors = _screened(params)
    unit = _sample(params)
    seeds = derive_seeds(params["seed"], params["flights"])
    base, rows, partial = _base(params), [], False
    for point in range(start, stop):
        values = factor_values(factors, unit[point])
        flown = fly_point(base, values, seeds, should_cancel)
        rows += [{"point": point, **values, **row} for row in flown]
        progress(len(rows))
        if len(flown) < len(seeds):
            partial = True
            break
    return pd.DataFrame(rows), partial


def _run_chunk(params, chunk, progress, should_cancel) -> ChunkOutput:
    start, stop = chunk
    try:
        flights, partial = screening_flights(params, start, stop, progress, should_cancel)
    except Exception as err:  # the simulation's own error: the run fails with it
        raise JobFailed(f"points {start}-{stop - 1}: {type(err).__name__}: {err}") from err
    return ChunkOutput(tables={"flights": flights}, summary={"flights": len(flights)},
                       units=len(flights), partial=partial)


def _summarize(params, summaries, load_table) -> dict:
    import numpy as np

    from simulation.screening import MORRIS_OUTPUTS, morris_indices, point_outputs

    flights = load_table("flights")
    out: dict[str, Any] = {"flights": int(len(flights)),
                           "flights_planned": params["flights_total"],
                           "points_planned": _points(params)}
    if not len(flights):
        return out
    factors = _screened(params)
    unit = _sample(params)
    per_point = {p: point_outputs(g) for p, g in flights.groupby("point")}
    complete = [p for p, g in flights.groupby("point") if len(g) == params["flights"]]
    out["points"] = len(complete)
    out["outcomes"] = {str(k): int(v) for k, v in flights["outcome"].value_counts().items()}
    if len(complete) < _points(params):
        out["morris_note"] = (f"{len(complete)} of {_points(params)} points flown: the effects "
                              "are computed once every point is (resume the run)")
        return out
    outputs = {name: np.array([per_point[p][name] for p in range(_points(params))])
               for name in MORRIS_OUTPUTS}
    table = morris_indices(factors, unit, outputs, params["levels"], params["seed"] % (2 ** 32))
    out["morris"] = [{k: (None if isinstance(v, float) and not np.isfinite(v) else v)
                      for k, v in row.items()} for row in table.to_dict(orient="records")]
    out["point_outputs"] = [{"point": p, **{k: (None if not np.isfinite(v) else v)
                                            for k, v in per_point[p].items()}}
                            for p in range(_points(params))]
    if params.get("design") is not None:
        row, sized = design_setup(params["design"])
        out["design"] = row
    return out


SENSITIVITY = JobKind(
    name="sensitivity",
    description="Morris screening of landings: elementary effects of the plant's uncertain "
    "parameters (mass, inertia, lift slope, Cm_alpha, CD0, tether modulus and drag, wind, "
    "gusts) on the landed share and the touch-down dispersion; controllers designed for the "
    "nominal plant",
    validate=_validate,
    plan=lambda p: [[s, min(s + p["chunk_points"], _points(p))]
                    for s in range(0, _points(p), p["chunk_points"])],
    run_chunk=_run_chunk, summarize=_summarize,
    units=lambda params, chunk: (chunk[1] - chunk[0]) * params["flights"], unit_name="flights",
    primary_table="flights", seed_of=lambda p: p["seed"],
    params_schema={"type": "object", "additionalProperties": False, "properties": {
        "aircraft": {"type": "string", "enum": [*AIRCRAFT, "design"],
                     "description": "Table 20.2 preset, or 'design' (with design)"},
        "design": DESIGN_SCHEMA, "controller": SIM_PROPS["controller"],
        "factors": {"type": "array", "items": {"type": "string"}, "minItems": 2,
                    "description": "the screened factors (default all): mass, inertia, "
                    "lift_slope, cm_alpha, parasite_drag, tether_modulus, tether_drag, wind, "
                    "gust"},
        "ranges": {"type": "object", "description": "factor -> [low, high]: multipliers of "
                   "the nominal value, or m/s (wind), or a fraction of the wind (gust)"},
        "trajectories": {"type": "integer", "minimum": 2, "maximum": 100,
                         "description": "Morris trajectories r (r (k + 1) points)"},
        "levels": {"type": "integer", "minimum": 2, "maximum": 20,
                   "description": "levels p of the Morris grid (even)"},
        "flights": {"type": "integer", "minimum": 1, "maximum": MAX_FLIGHTS,
                    "description": "flights per point, the same seeds at every point"},
        "seed": {"type": "integer", "minimum": 0, "maximum": MAX_SEED},
        "chunk_points": {"type": "integer", "minimum": 1, "maximum": 1000,
                         "description": "points per chunk (a unit of fan-out and of progress)"}}})
