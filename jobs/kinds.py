"""The job kinds: what each kind accepts, how it is split into chunks, how a chunk runs.

A kind is a :class:`JobKind`:

- ``validate(params) -> params``: the same checks as the command line (it reuses the packages'
  own validation), returning normalised, JSON-serialisable parameters; a bad value raises
  :class:`JobParamsError` naming the parameter. Job size limits are enforced here.
- ``plan(params) -> list``: the chunks (JSON-serialisable specs), a pure function of the
  parameters, so every worker recomputes the same plan. A backend runs chunks anywhere, in any
  order, possibly twice; the store keeps each chunk once.
- ``run_chunk(params, chunk, progress, should_cancel) -> ChunkOutput``: the work. ``progress(done)``
  reports units done in this chunk; ``should_cancel()`` is polled between units (flights, blocks of
  designs); a cancelled chunk returns what it finished with ``partial=True``.
- ``summarize(params, chunk_summaries, load_table) -> dict``: the run's summary metrics.

Kinds that are one piece of work (``takeoff``, ``flight``) are built with :func:`single_chunk`
from a plain ``run(params, progress, should_cancel) -> ChunkOutput``.

``takeoff``, ``flight`` and ``campaign`` import :mod:`simulation` lazily and are registered only
when it is importable (see :func:`register_simulation_kinds`); ``selftest_campaign`` (fake flights,
for the tests of the fan-out, kill and cancel machinery) is registered by
:func:`register_selftest_kinds`, or at import when ``AWE_JOBS_SELFTEST=1``.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import json
import math
import os
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from vocabulary import AIRCRAFT, CONTROLLERS, DISTURBANCES, GROUND_STATIONS

__all__ = [
    "JobKind", "ChunkOutput", "JobParamsError", "JobFailed", "KINDS", "get", "register",
    "names", "MAX_FLIGHTS", "MAX_FLIGHT_DURATION_S", "MAX_DESIGNS", "derive_seeds",
    "register_simulation_kinds", "register_selftest_kinds",
]

#: at most this many flights in one campaign job
MAX_FLIGHTS = 2_000
#: at most this many simulated seconds per flight (take-off or full cycle)
MAX_FLIGHT_DURATION_S = 3_600.0
#: at most this many designs in one sweep job (the sizing package's own limit)
MAX_DESIGNS = 4_000_000
#: designs sized per sweep chunk (and per cancel check inside a chunk)
SWEEP_CHUNK_DESIGNS = 200_000
SWEEP_BLOCK_DESIGNS = 50_000
#: the largest master seed (seeds are stored as signed 64-bit integers)
MAX_SEED = 2**63 - 1

Progress = Callable[[float], None]
ShouldCancel = Callable[[], bool]
TableLoader = Callable[[str], pd.DataFrame]


class JobParamsError(ValueError):
    """Bad job parameters; names the parameter (``field``), the value and what is allowed."""

    def __init__(self, field: str, message: str):
        self.field = field
        super().__init__(message)


class JobFailed(Exception):
    """A job that cannot complete; its message is shown to the user as the run's error."""


@dataclass
class ChunkOutput:
    """What one chunk produced: tables (stored as Parquet), a summary, units of work done."""

    tables: dict[str, pd.DataFrame] = field(default_factory=dict)
    summary: dict[str, Any] = field(default_factory=dict)
    units: int = 0
    partial: bool = False


@dataclass(frozen=True)
class JobKind:
    """One kind of job; see the module docstring for the contract of each function."""

    name: str
    description: str
    validate: Callable[[Mapping[str, Any]], dict]
    plan: Callable[[dict], list]
    run_chunk: Callable[[dict, Any, Progress, ShouldCancel], ChunkOutput]
    summarize: Callable[[dict, list[dict], TableLoader], dict]
    #: units of work of one chunk spec, ``units(params, chunk)`` (designs, flights, runs)
    units: Callable[[dict, Any], int]
    unit_name: str
    #: the table that result.csv returns by default
    primary_table: str
    #: JSON schema of ``params`` (used in the OpenAPI document)
    params_schema: dict = field(default_factory=dict)
    #: the master seed of normalised params, or None for deterministic kinds
    seed_of: Callable[[dict], int | None] = lambda params: None
    #: ``depends_on(params, index) -> [chunk indices]`` whose results chunk ``index`` needs;
    #: a kind that sets it gets ``run_chunk(params, chunk, progress, should_cancel, results)``
    #: with ``results`` their summaries by index (the worker waits for them, or runs them)
    depends_on: Callable[[dict, int], list[int]] | None = None


#: the registry: kind name -> JobKind
KINDS: dict[str, JobKind] = {}


def register(kind: JobKind) -> JobKind:
    """Add (or replace) a kind in the registry."""
    KINDS[kind.name] = kind
    return kind


def names() -> list[str]:
    return sorted(KINDS)


def get(name: object) -> JobKind:
    """The kind called ``name``; an unknown name raises JobParamsError on ``kind``."""
    if not isinstance(name, str) or name not in KINDS:
        raise JobParamsError("kind", f"kind={name!r} is not allowed: must be one of "
                             + ", ".join(names()))
    return KINDS[name]


def single_chunk(name: str, description: str, validate, run, summarize=None, *, units,
                 unit_name: str, primary_table: str, params_schema=None, seed_of=None) -> JobKind:
    """A kind that is one chunk: ``run(params, progress, should_cancel) -> ChunkOutput``."""

    def run_chunk(params, chunk, progress, should_cancel):
        return run(params, progress, should_cancel)

    def default_summary(params, summaries, load_table):
        return dict(summaries[0]) if summaries else {}

    return JobKind(name=name, description=description, validate=validate,
                   plan=lambda params: [0], run_chunk=run_chunk,
                   summarize=summarize or default_summary,
                   units=lambda params, chunk, _u=units: _u, unit_name=unit_name,
                   primary_table=primary_table, params_schema=params_schema or {},
                   seed_of=seed_of or (lambda params: None))


# ---------------------------------------------------------------------------------------------
# parameter helpers shared by the kinds


def _check_keys(params: Mapping[str, Any], allowed: Sequence[str]) -> None:
    if not isinstance(params, Mapping):
        raise JobParamsError("params", "params must be a JSON object")
    for key in params:
        if key not in allowed:
            raise JobParamsError(str(key), f"unknown parameter {key!r}: allowed are "
                                 + ", ".join(allowed))


def _number(name: str, value: object, *, lo: float | None = None, hi: float | None = None,
            lo_open: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise JobParamsError(name, f"{name}={value!r} is not allowed: must be a number")
    x = float(value)
    bad = not math.isfinite(x) or (lo is not None and (x <= lo if lo_open else x < lo)) or (
        hi is not None and x > hi)
    if bad:
        rng = []
        if lo is not None:
            rng.append(f"{'>' if lo_open else '>='} {lo:g}")
        if hi is not None:
            rng.append(f"<= {hi:g}")
        raise JobParamsError(name, f"{name}={value!r} is not allowed: must be a finite number "
                             + " and ".join(rng))
    return x


def _integer(name: str, value: object, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | float) or (
            isinstance(value, float) and not value.is_integer()) or not lo <= value <= hi:
        raise JobParamsError(name, f"{name}={value!r} is not allowed: must be an integer "
                             f"from {lo:,} to {hi:,}")
    return int(value)


def _choice(name: str, value: object, allowed: Sequence[str]) -> str:
    if value not in allowed:
        raise JobParamsError(name, f"{name}={value!r} is not allowed: must be one of "
                             + ", ".join(map(str, allowed)))
    return str(value)


def _seed(params: Mapping[str, Any]) -> int:
    """The master seed; a missing one is drawn once and stored, so the run can be repeated."""
    if params.get("seed") is None:
        return int(np.random.SeedSequence().entropy % (MAX_SEED + 1))
    return _integer("seed", params["seed"], 0, MAX_SEED)


def derive_seeds(master_seed: int, n: int) -> list[int]:
    """The per-flight seeds of a campaign: flight i always gets the same seed for one master."""
    state = np.random.SeedSequence(master_seed).generate_state(2 * n, dtype=np.uint32)
    pairs = state.reshape(n, 2).astype(np.uint64)
    return [int((hi << np.uint64(31)) ^ lo) for hi, lo in pairs]


def _flight_chunks(total: int, chunk_flights: int) -> list[list[int]]:
    """Flight indices [start, stop) of each chunk."""
    return [[s, min(s + chunk_flights, total)] for s in range(0, total, chunk_flights)]


# ---------------------------------------------------------------------------------------------
# sweep: a large sizing grid


def _sizing_options() -> dict[str, str]:
    """Job parameter name -> SizingInputs field: the CLI option without '--', '-' -> '_'."""
    from sizing.cli import OPTION_OF_INPUT

    return {option.lstrip("-").replace("-", "_"): name
            for name, (option, _unit) in OPTION_OF_INPUT.items()}


def sizing_job_param(field_name: str) -> str:
    """The sweep job's parameter for a ``SizingInputs`` field (``wingspan_m`` -> ``wingspan``)."""
    return {v: k for k, v in _sizing_options().items()}[field_name]


def sweep_grid_shape(params: dict) -> tuple[int, ...]:
    """Points per given parameter, in the grid's order (first slowest): the designs table's
    row ``i`` is ``numpy.unravel_index(i, shape)`` of the normalised ``params``."""
    return tuple(v.size for v in _sweep_axes(params).values())


def _sweep_axis(param: str, field_name: str, value: object) -> tuple[object, np.ndarray]:
    """One sweep parameter -> (normalised JSON value, values)."""
    from sizing import SizingInputError, SizingInputs
    from sizing.cli import CliError, parse_range

    if isinstance(value, str):
        try:
            values = parse_range(value.strip(), param)
        except CliError as err:
            raise JobParamsError(param, str(err)) from None
        normal: object = value.strip()
    elif isinstance(value, list):
        if not value or len(value) > 100_000:
            raise JobParamsError(param, f"{param} is not allowed: a list must hold 1 to "
                                 "100,000 numbers")
        for v in value:
            if isinstance(v, bool) or not isinstance(v, int | float):
                raise JobParamsError(param, f"{param}={v!r} is not allowed: list items must "
                                     "be numbers")
        values = np.asarray(value, dtype=float)
        normal = [float(v) for v in value]
    elif isinstance(value, int | float) and not isinstance(value, bool):
        values = np.asarray([float(value)])
        normal = float(value)
    else:
        raise JobParamsError(param, f"{param}={value!r} is not allowed: must be a number, a "
                             "'START:STOP:STEP' string or a list of numbers")
    try:
        SizingInputs(**{field_name: values})
    except SizingInputError as err:
        shown = f"{err.value:g}" if isinstance(err.value, float) else repr(err.value)
        raise JobParamsError(param, f"{param}={shown} is not allowed: must be {err.allowed}") \
            from None
    return normal, values


def _sweep_validate(params: Mapping[str, Any]) -> dict:
    options = _sizing_options()
    _check_keys(params, [*options, "ground_power_form"])
    out: dict[str, Any] = {}
    n = 1
    for param, field_name in options.items():
        if param in params and params[param] is not None:
            out[param], values = _sweep_axis(param, field_name, params[param])
            n *= values.size
            if n > MAX_DESIGNS:
                raise JobParamsError(param, f"the sweep grid is too large with {param}: more "
                                     f"than {MAX_DESIGNS:,} designs")
    out["ground_power_form"] = _choice("ground_power_form",
                                       params.get("ground_power_form", "expanded"),
                                       ["expanded", "factored"])
    return out


def _sweep_axes(params: dict) -> dict[str, np.ndarray]:
    options = _sizing_options()
    axes = {}
    for param, field_name in options.items():
        if param in params:
            _, axes[field_name] = _sweep_axis(param, field_name, params[param])
    return axes


def _sweep_size(params: dict) -> int:
    return int(np.prod([v.size for v in _sweep_axes(params).values()], dtype=np.int64))


def _sweep_plan(params: dict) -> list:
    n = _sweep_size(params)
    return [[s, min(s + SWEEP_CHUNK_DESIGNS, n)] for s in range(0, n, SWEEP_CHUNK_DESIGNS)]


def sweep_designs(params: dict, start: int, stop: int) -> pd.DataFrame:
    """Rows ``start:stop`` of the full grid of ``params`` (first axis slowest), as ``sweep``."""
    from sizing import SizingInputs, sweep

    axes = _sweep_axes(params)
    shape = tuple(v.size for v in axes.values())
    index = np.unravel_index(np.arange(start, stop), shape) if axes else ()
    designs = {name: values[i] for (name, values), i in zip(axes.items(), index, strict=True)}
    return sweep(SizingInputs(**designs), params["ground_power_form"])


_SWEEP_SUMMARY = ("ground_power_W", "onboard_power_W", "added_mass_kg", "takeoff_speed_ms",
                  "ground_area_m2")


def _sweep_run_chunk(params, chunk, progress, should_cancel) -> ChunkOutput:
    start, stop = chunk
    frames = []
    done = 0
    for s in range(start, stop, SWEEP_BLOCK_DESIGNS):
        if should_cancel():
            break
        frame = sweep_designs(params, s, min(s + SWEEP_BLOCK_DESIGNS, stop))
        frames.append(frame)
        done += len(frame)
        progress(done)
    designs = pd.concat(frames, ignore_index=True) if frames else sweep_designs(
        params, start, start + 1).iloc[:0]
    feasible = designs[designs["feasible"]]
    summary: dict[str, Any] = {"designs": len(designs), "feasible_designs": len(feasible)}
    for col in _SWEEP_SUMMARY:
        summary[f"{col}_min"] = float(feasible[col].min()) if len(feasible) else None
        summary[f"{col}_max"] = float(feasible[col].max()) if len(feasible) else None
    return ChunkOutput(tables={"designs": designs}, summary=summary, units=len(designs),
                       partial=done < stop - start)


def _sweep_summarize(params, summaries, load_table) -> dict:
    out: dict[str, Any] = {"designs": sum(s["designs"] for s in summaries),
                           "feasible_designs": sum(s["feasible_designs"] for s in summaries)}
    out["infeasible_designs"] = out["designs"] - out["feasible_designs"]
    for col in _SWEEP_SUMMARY:
        lows = [s[f"{col}_min"] for s in summaries if s.get(f"{col}_min") is not None]
        highs = [s[f"{col}_max"] for s in summaries if s.get(f"{col}_max") is not None]
        out[f"{col}_min"] = min(lows) if lows else None
        out[f"{col}_max"] = max(highs) if highs else None
    return out


def _sweep_schema() -> dict:
    from sizing.cli import OPTION_OF_INPUT
    from sizing.inputs import INPUT_RULES

    props = {}
    for name, (option, unit) in OPTION_OF_INPUT.items():
        lo, lo_in, hi, hi_in, _inf_ok = INPUT_RULES[name]
        number: dict[str, Any] = {"type": "number", ("minimum" if lo_in else "exclusiveMinimum"):
                                  lo}
        if math.isfinite(hi):
            number["maximum" if hi_in else "exclusiveMaximum"] = hi
        props[option.lstrip("-").replace("-", "_")] = {
            "oneOf": [number, {"type": "string", "pattern": r"^\s*[^:]+(:[^:]+:[^:]+)?\s*$"},
                      {"type": "array", "items": number, "minItems": 1}],
            "description": f"[{unit}] VALUE, 'START:STOP:STEP' (STOP included on the grid) "
                           "or a list of values"}
    props["ground_power_form"] = {"type": "string", "enum": ["expanded", "factored"]}
    return {"type": "object", "properties": props, "additionalProperties": False}


SWEEP = JobKind(
    name="sweep", description="full grid of sizing inputs, Eqs. (20.1)-(20.8); one row a design",
    validate=_sweep_validate, plan=_sweep_plan, run_chunk=_sweep_run_chunk,
    summarize=_sweep_summarize, units=lambda params, chunk: chunk[1] - chunk[0],
    unit_name="designs", primary_table="designs", params_schema=_sweep_schema())


# ---------------------------------------------------------------------------------------------
# campaigns: shared plan (flights x winds, seeds from the master seed, chunks of flights)



def _winds(params: Mapping[str, Any]) -> list[float]:
    value = params.get("wind", 0.0)
    if isinstance(value, str):  # the CLI's comma list
        try:
            value = [float(v) for v in value.split(",")]
        except ValueError:
            raise JobParamsError("wind", f"wind={value!r} is not allowed: must be a number "
                                 "or a list of numbers") from None
    values = value if isinstance(value, list) else [value]
    if not values or len(values) > MAX_FLIGHTS:
        raise JobParamsError("wind", f"wind is not allowed: 1 to {MAX_FLIGHTS:,} wind speeds")
    return [_number("wind", v, lo=0.0, hi=30.0) for v in values]


def campaign_flights(params: dict) -> list[dict]:
    """Every flight of a campaign: index, wind and seed (derived from the master seed)."""
    winds = params["wind"]
    per_wind = params["flights"]
    seeds = derive_seeds(params["seed"], per_wind * len(winds))
    return [{"flight_index": i, "wind_ms": winds[i // per_wind], "seed": seeds[i]}
            for i in range(per_wind * len(winds))]


def _campaign_validate_common(params: Mapping[str, Any], extra: Sequence[str]) -> dict:
    _check_keys(params, ["wind", "flights", "seed", "chunk_flights", *extra])
    out: dict[str, Any] = {"wind": _winds(params)}
    out["flights"] = _integer("flights", params.get("flights", 10), 1, MAX_FLIGHTS)
    total = out["flights"] * len(out["wind"])
    if total > MAX_FLIGHTS:
        raise JobParamsError("flights", f"flights={out['flights']} with {len(out['wind'])} "
                             f"winds is {total:,} flights: at most {MAX_FLIGHTS:,} per job")
    out["seed"] = _seed(params)
    out["chunk_flights"] = _integer("chunk_flights", params.get("chunk_flights", 5), 1,
                                    MAX_FLIGHTS)
    return out


def _campaign_plan(params: dict) -> list:
    return _flight_chunks(params["flights"] * len(params["wind"]), params["chunk_flights"])


def _run_flights(params, chunk, progress, should_cancel, fly) -> ChunkOutput:
    """Fly flights ``chunk = [start, stop)`` one by one with ``fly(params, flight) -> row``."""
    start, stop = chunk
    rows = []
    for flight in campaign_flights(params)[start:stop]:
        if should_cancel():
            break
        try:
            rows.append({**flight, **fly(params, flight)})
        except JobFailed:
            raise
        except Exception as err:  # the simulation's own error, with the flight named
            raise JobFailed(f"flight {flight['flight_index']} (wind {flight['wind_ms']:g} m/s, "
                            f"seed {flight['seed']}): {type(err).__name__}: {err}") from err
        progress(len(rows))
    return ChunkOutput(tables={"flights": pd.DataFrame(rows)}, summary={"flights": len(rows)},
                       units=len(rows), partial=len(rows) < stop - start)


def _campaign_summarize(params, summaries, load_table) -> dict:
    flights = load_table("flights")
    out: dict[str, Any] = {"flights": int(len(flights)),
                           "flights_planned": params["flights"] * len(params["wind"])}
    if len(flights) and "outcome" in flights:
        by_wind = flights.groupby("wind_ms")["outcome"]
        out["outcomes"] = {str(k): int(v) for k, v in flights["outcome"].value_counts().items()}
        out["outcomes_by_wind"] = {f"{w:g}": {str(k): int(v) for k, v in s.value_counts().items()}
                                   for w, s in by_wind}
    numeric = flights.select_dtypes("number").drop(columns=["flight_index", "seed", "wind_ms"],
                                                   errors="ignore")
    for col in numeric:
        values = numeric[col].to_numpy(dtype=float)
        values = values[np.isfinite(values)]
        out[f"{col}_mean"] = float(values.mean()) if values.size else None
        out[f"{col}_std"] = float(values.std()) if values.size else None
    return out


_CAMPAIGN_SCHEMA_PROPS = {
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


# ---------------------------------------------------------------------------------------------
# selftest_campaign: fake flights, for testing the fan-out, kill and cancel machinery


def _selftest_validate(params: Mapping[str, Any]) -> dict:
    out = _campaign_validate_common(params, ["sleep_ms", "fail_flight", "fail_message"])
    out["sleep_ms"] = _number("sleep_ms", params.get("sleep_ms", 5), lo=0, hi=10_000)
    fail = params.get("fail_flight")
    out["fail_flight"] = None if fail is None else _integer("fail_flight", fail, 0, MAX_FLIGHTS)
    message = params.get("fail_message", "the selftest flight was told to fail")
    if not isinstance(message, str) or len(message) > 500:
        raise JobParamsError("fail_message", "fail_message must be a string of at most 500 "
                             "characters")
    out["fail_message"] = message
    return out


def _selftest_fly(params: dict, flight: dict) -> dict:
    time.sleep(params["sleep_ms"] / 1000.0)
    if params["fail_flight"] == flight["flight_index"]:
        raise JobFailed(f"flight {flight['flight_index']}: {params['fail_message']}")
    rng = np.random.default_rng(flight["seed"])
    x, y = rng.normal(0.0, 1.5), rng.normal(0.0, 0.3)
    landed = abs(x) < 3.0 and abs(y) < 0.5
    return {"outcome": "landed" if landed else "off_rails", "touchdown_x_m": float(x),
            "touchdown_y_m": float(y)}


def _selftest_run_chunk(params, chunk, progress, should_cancel) -> ChunkOutput:
    return _run_flights(params, chunk, progress, should_cancel, _selftest_fly)


SELFTEST_CAMPAIGN = JobKind(
    name="selftest_campaign",
    description="test-only: fake flights that sleep sleep_ms and return per-seed numbers",
    validate=_selftest_validate, plan=_campaign_plan, run_chunk=_selftest_run_chunk,
    summarize=_campaign_summarize, units=lambda params, chunk: chunk[1] - chunk[0],
    unit_name="flights", primary_table="flights",
    params_schema={"type": "object", "additionalProperties": False, "properties": {
        **_CAMPAIGN_SCHEMA_PROPS,
        "sleep_ms": {"type": "number", "minimum": 0, "maximum": 10_000},
        "fail_flight": {"type": ["integer", "null"], "minimum": 0},
        "fail_message": {"type": "string", "maxLength": 500}}},
    seed_of=lambda params: params["seed"])


def register_selftest_kinds() -> None:
    register(SELFTEST_CAMPAIGN)
    if _importable("studies.design_study"):
        from .study_kind import register_study_kind

        register_study_kind(selftest=True)


# ---------------------------------------------------------------------------------------------
# simulation kinds: takeoff, flight, campaign (simulation is imported lazily, inside the functions)
#
# Written against simulation/ on main (issues 3 and 4):
# - simulation.run.run_takeoff(aircraft, wind_ms, duration_s, seed, ...) -> Result with
#   .timeseries (indexed by t_s), .events (Event.as_dict()), .outcome (Enum), .metrics,
#   .invariants, .summary(); the CLI's checks in simulation.__main__ (_speed, _duration).
# - simulation.campaign: campaign_tasks(aircraft, winds_ms, flights, master_seed, controller,
#   disturbance),
#   run_campaign(tasks, workers, progress, should_cancel) -> CampaignResult, summarise(flights)
#   (Table 20.3); its default flight is simulation.campaign.flight_row (issue 4).
# - simulation.cycle.run_flight(...) -> Result for one full cycle (issue 4).
# A kind whose simulation function is not there yet refuses submission with a clear message.

#: the landed share that marks a landing envelope's edge in a campaign's summary (the design
#: studies' default threshold; the page redraws the edge at any other)
ENVELOPE_THRESHOLD = 0.98
#: the job parameters that state the turbulence (simulation.turbulence.Turbulence)
TURBULENCE_KEYS = ("disturbance", "turbulence", "gust_amplitude", "gust_period")


def turbulence_params(params: Mapping[str, Any], many: bool = False) -> dict:
    """The stated turbulence of a job: ``disturbance`` (model), ``turbulence`` (Dryden W20 in
    m/s or a MIL-F-8785C level, None = max(wind, 3 m/s); with ``many`` a list, the landing
    envelope's axis), ``gust_amplitude`` and ``gust_period`` (uniform model), each checked as
    :class:`simulation.turbulence.Turbulence` does, errors naming the job field."""
    from simulation.errors import SimulationParameterError
    from simulation.turbulence import Turbulence, parse_intensity

    model = _choice("disturbance", params.get("disturbance", "uniform"), DISTURBANCES)
    raw = params.get("turbulence")
    values = [raw]
    if many and isinstance(raw, str):
        values = raw.split(",")
    elif many and isinstance(raw, list):
        values = raw
    if not isinstance(values, list) or not values:
        raise JobParamsError("turbulence", f"turbulence={raw!r} is not allowed: a list of "
                             "levels (light, moderate, severe) or W20 values in m/s")
    try:
        w20s = list(dict.fromkeys(parse_intensity(v) for v in values))
    except SimulationParameterError as err:
        raise JobParamsError("turbulence", f"turbulence={err.value!r} is not allowed: must be "
                             f"{err.allowed}") from None
    if len(w20s) > 1 and model != "dryden":
        raise JobParamsError("turbulence", "several turbulence intensities need "
                             "disturbance='dryden'")
    amp = _number("gust_amplitude", params.get("gust_amplitude", 0.3), lo=0.0, hi=1.0)
    period = _number("gust_period", params.get("gust_period", 2.0), lo=0.05, hi=60.0)
    Turbulence(model, period, amp, None)
    return {"disturbance": model, "turbulence": w20s if many else w20s[0],
            "gust_amplitude": amp, "gust_period": period}


def turbulence_kwargs(params: Mapping[str, Any]) -> dict:
    """run_flight's keywords of a validated job (runs stored before the choice: the chapter's
    uniform wind)."""
    w20 = params.get("turbulence")
    return {"disturbance": params.get("disturbance", "uniform"),
            "gust_period_s": params.get("gust_period", 2.0),
            "gust_amplitude": params.get("gust_amplitude", 0.3),
            "w20_ms": w20[0] if isinstance(w20, list) else w20}


def launch_limit_param(params: Mapping[str, Any]) -> dict:
    """``{"launch_gust_limit": m/s}`` when the job sets the best controllers' launch decision
    (0-10 m/s, 0: always launch), else ``{}`` (the default, ``CycleSettings``', a sized
    design's own)."""
    if params.get("launch_gust_limit") is None:
        return {}
    return {"launch_gust_limit": _number("launch_gust_limit", params["launch_gust_limit"],
                                         lo=0.0, hi=10.0)}


LAUNCH_LIMIT_SCHEMA = {"launch_gust_limit": {
    "type": "number", "minimum": 0, "maximum": 10,
    "description": "[m/s] the best controllers' launch decision: the largest gust sigma of the "
    "ground station's wind record at which the aircraft takes off (0: always launch; default "
    "1.8, simulation.cycle.CycleSettings.launch_gust_limit_ms; a sized design's scales with "
    "its pattern airspeed, simulation.plant.scaling.ScalingRules.launch_gust_fraction)"}}


TURBULENCE_SCHEMA = {
    "disturbance": {"type": "string", "enum": list(DISTURBANCES),
                    "description": "random wind: 'uniform' (the chapter's: +/- gust_amplitude "
                    "x the wind, at least 1 m/s, a new sample every gust_period), 'dryden' "
                    "(MIL-F-8785C, intensity 'turbulence') or 'none'"},
    "turbulence": {"description": "Dryden intensity: W20 [m/s] 0-40, or 'light' (15 kt), "
                   "'moderate' (30 kt), 'severe' (45 kt), or null/'auto' = max(wind, 3 m/s)",
                   "anyOf": [{"type": "number", "minimum": 0, "maximum": 40},
                             {"type": "string"}, {"type": "null"}]},
    "gust_amplitude": {"type": "number", "minimum": 0, "maximum": 1,
                       "description": "[-] uniform model: half-width, a fraction of the wind"},
    "gust_period": {"type": "number", "minimum": 0.05, "maximum": 60,
                    "description": "[s] uniform model: time between samples"},
}


def _cli_check(name: str, value: object, check_name: str, fallback_hi: float,
               positive: bool = False) -> float:
    """A number checked by the simulation CLI's own argparse type (``_speed``, ``_duration``);
    without it (an older simulation), a finite number in [0, fallback_hi] (or (0, ...])."""
    x = _number(name, value)
    try:
        import argparse

        check = getattr(importlib.import_module("simulation.__main__"), check_name)
    except (ImportError, AttributeError):
        return _number(name, x, lo=0.0, hi=fallback_hi, lo_open=positive)
    try:
        return float(check(repr(x)))
    except argparse.ArgumentTypeError as err:
        raise JobParamsError(name, f"{name}={value!r} is not allowed: {err}") from None


def _needs(module: str, attr: str, kind: str) -> Any:
    try:
        return getattr(importlib.import_module(module), attr)
    except (ImportError, AttributeError):
        raise JobParamsError("kind", f"kind={kind!r} is not available in this build: it needs "
                             f"{module}.{attr}") from None


#: a custom aircraft's parameters (``aircraft_params`` of ``takeoff`` and ``flight`` with
#: ``aircraft: "custom"``): name -> (lowest, highest, unit, words). The same as
#: ``simulation.plant.presets.CUSTOM_LIMITS``, which the checks use (tested equal); kept here
#: for the JSON schema, built without importing simulation (numba) at import.
CUSTOM_AIRCRAFT_LIMITS: dict[str, tuple[float, float, str, str]] = {
    "mass_kg": (0.5, 6.0, "kg", "total mass m"),
    "wingspan_m": (1.0, 3.0, "m", "wingspan b (aspect ratio 8.9 kept: wing area S = b^2 / 8.9)"),
    "propeller_power_W": (50.0, 3000.0, "W", "peak on-board propeller power P_prop"),
    "peak_thrust_N": (1.0, 60.0, "N", "peak static thrust F_T,max"),
}
#: the wingspan of the airframe of both presets (simulation.plant.airframe.FOAM_168) [m]
PRESET_WINGSPAN_M = 1.68


def _aircraft_params(params: Mapping[str, Any], kind: str) -> dict | None:
    """``aircraft_params`` checked and completed from its base preset (so a stored run names
    every value it flew with), or None for a preset aircraft."""
    aircraft = _choice("aircraft", params.get("aircraft", "heavy"), (*AIRCRAFT, "custom"))
    given = params.get("aircraft_params")
    if aircraft != "custom":
        if given is not None:
            raise JobParamsError("aircraft_params", "aircraft_params is only for "
                                 f"aircraft='custom' (aircraft={aircraft!r} is a preset)")
        return None
    if not isinstance(given, Mapping):
        raise JobParamsError("aircraft_params", f"aircraft_params={given!r} is not allowed: "
                             "aircraft='custom' needs aircraft_params, an object with base "
                             "(heavy | light) and any of " + ", ".join(CUSTOM_AIRCRAFT_LIMITS))
    for key in given:
        if key != "base" and key not in CUSTOM_AIRCRAFT_LIMITS:
            raise JobParamsError(f"aircraft_params.{key}", f"aircraft_params.{key!s} is not "
                                 "a parameter of a custom aircraft: allowed are base, "
                                 + ", ".join(CUSTOM_AIRCRAFT_LIMITS))
    from simulation.errors import SimulationParameterError
    from simulation.plant.presets import CUSTOM_LIMITS, custom_aircraft

    base = _choice("aircraft_params.base", given.get("base", "heavy"), AIRCRAFT)
    out: dict[str, Any] = {"base": base}
    for name, (lo, hi, unit, _words) in CUSTOM_LIMITS.items():
        if given.get(name) is None:
            continue
        value = given[name]
        if isinstance(value, bool) or not isinstance(value, int | float) or not (
                math.isfinite(value) and lo <= value <= hi):
            raise JobParamsError(f"aircraft_params.{name}", f"aircraft_params.{name}="
                                 f"{value!r} is not allowed: must be a number from {lo:g} to "
                                 f"{hi:g} {unit}")
        out[name] = float(value)
    try:
        aircraft_obj, airframe = custom_aircraft(base, **{k: v for k, v in out.items()
                                                          if k != "base"})
    except SimulationParameterError as err:
        raise JobParamsError(f"aircraft_params.{err.name}",
                             f"aircraft_params.{err}") from None
    out = {"base": base, "mass_kg": aircraft_obj.mass_kg, "wingspan_m": airframe.span_m,
           "propeller_power_W": aircraft_obj.propeller_power_W,
           "peak_thrust_N": aircraft_obj.peak_thrust_N}
    return out


def _ground_station(params: Mapping[str, Any]) -> dict:
    """``{"ground_station": name}`` for a preset flown from another ground station than Table
    20.2's, else ``{}`` (the default is not stored, so older runs compare equal)."""
    value = params.get("ground_station")
    if value is None:
        return {}
    name = _choice("ground_station", value, GROUND_STATIONS)
    if params.get("aircraft", "heavy") not in AIRCRAFT or params.get("design") is not None:
        raise JobParamsError("ground_station", "ground_station is only for the presets "
                             "(heavy, light): a custom aircraft flies Table 20.2's, a sized "
                             "design its own")
    return {} if name == GROUND_STATIONS[0] else {"ground_station": name}


def _design_params(params: Mapping[str, Any]) -> dict | None:
    """``design`` (a sized design, by the sizing CLI's names) checked, completed with the
    sizing's defaults and checked to be flyable (sized and made a plant), or None. The
    ``aircraft`` given with it may only be its label, ``"design"`` (a campaign's list form:
    ``["design"]``)."""
    given = params.get("design")
    labelled = params.get("aircraft") in ("design", ["design"])
    if given is None:
        if labelled:
            raise JobParamsError("design", "aircraft='design' needs design, an object of sizing "
                                 'inputs by the sizing CLI\'s names, e.g. {"wingspan": 10}')
        return None
    if "aircraft" in params and not labelled:
        raise JobParamsError("aircraft", f"aircraft={params.get('aircraft')!r} is not allowed "
                             "with design: a sized design is flown instead of a preset (leave "
                             "aircraft out or give 'design')")
    from studies import DesignParamError, design_inputs_from_params, sized_plant

    try:
        inputs = design_inputs_from_params(given)
        sized_plant(inputs)
    except DesignParamError as err:
        raise JobParamsError(err.field, str(err)) from None
    return inputs


def design_setup(inputs: Mapping[str, float]):
    """``(sizing row, SizedDesign)`` of a validated ``design``."""
    from studies import sized_plant

    return sized_plant(inputs)


def custom_setup(aircraft_params: Mapping[str, Any]):
    """``(PlantParams, Airframe)`` of validated ``aircraft_params`` (``custom_plant``)."""
    from simulation.plant.presets import custom_plant

    return custom_plant(aircraft_params["base"], **{k: v for k, v in aircraft_params.items()
                                                    if k != "base"})


def _takeoff_validate(params: Mapping[str, Any]) -> dict:
    _check_keys(params, ["aircraft", "aircraft_params", "design", "wind", "duration", "seed",
                         "ground_station"])
    _needs("simulation.run", "run_takeoff", "takeoff")
    design = _design_params(params)
    station = _ground_station(params)
    out = {
        "aircraft": "design" if design is not None else _choice(
            "aircraft", params.get("aircraft", "heavy"), (*AIRCRAFT, "custom")),
        "wind": _cli_check("wind", params.get("wind", 0.0), "_speed", 20.0),
        "duration": min(_cli_check("duration", params.get("duration", 30.0), "_duration",
                                   MAX_FLIGHT_DURATION_S, positive=True), MAX_FLIGHT_DURATION_S),
        "seed": _seed(params),
        **station,
    }
    if design is not None:
        out["design"] = design
        return out
    custom = _aircraft_params(params, "takeoff")
    if custom is not None:
        out["aircraft_params"] = custom
    return out


def _events_frame(events) -> pd.DataFrame:
    rows = [e.as_dict() if hasattr(e, "as_dict") else dict(e) for e in events or []]
    return pd.DataFrame(rows)


def _result_output(result) -> ChunkOutput:
    """A simulation Result -> tables ``timeseries`` (t_s a column) and ``events``, summary."""
    summary = result.summary() if hasattr(result, "summary") else {
        **dict(result.metrics), "outcome": getattr(result.outcome, "value", result.outcome)}
    summary.pop("events", None)
    series = result.timeseries
    if series.index.name:
        series = series.reset_index()
    return ChunkOutput(tables={"timeseries": series, "events": _events_frame(result.events)},
                       summary=summary, units=1)


def _wrap_simulation_error(func, *args, **kwargs):
    try:
        return func(*args, **kwargs)
    except ValueError as err:  # SimulationParameterError is a ValueError naming the parameter
        raise JobFailed(f"{type(err).__name__}: {err}") from err


def _design_takeoff_run(params) -> ChunkOutput:
    """The take-off of a sized design; the summary holds the sizing row, the sized plant and
    the design's equations against the simulation."""
    from simulation.analytic import design_comparison, takeoff_comparison
    from simulation.run import run_takeoff

    row, sized = design_setup(params["design"])
    result = _wrap_simulation_error(run_takeoff, wind_ms=params["wind"],
                                    duration_s=params["duration"], plant=sized.plant,
                                    airframe=sized.airframe, settings=sized.run_settings)
    out = _result_output(result)
    out.summary["eq20_4"] = takeoff_comparison(result.metrics, sized.plant, sized.airframe)
    out.summary["design_comparison"] = design_comparison(result.metrics, sized.design)
    out.summary["design"] = row
    out.summary["sized_plant"] = sized.report
    return out


def _takeoff_run(params, progress, should_cancel) -> ChunkOutput:
    run_takeoff = _needs("simulation.run", "run_takeoff", "takeoff")
    if params["aircraft"] == "design":
        return _design_takeoff_run(params)
    if params["aircraft"] == "custom":
        # run_takeoff takes a plant but no airframe: simulate() is what it calls, with it
        from simulation.plant.wind import WindField
        from simulation.run import RunSettings, simulate

        plant, airframe = custom_setup(params["aircraft_params"])
        result = _wrap_simulation_error(simulate, plant, WindField(speed_ms=params["wind"]),
                                        params["duration"], RunSettings(), seed=params["seed"],
                                        airframe=airframe)
    else:
        station = {}
        if params.get("ground_station"):
            from simulation.plant.presets import plant_preset

            station = {"plant": plant_preset(params["aircraft"], params["ground_station"])}
        result = _wrap_simulation_error(run_takeoff, params["aircraft"], wind_ms=params["wind"],
                                        duration_s=params["duration"], seed=params["seed"],
                                        **station)
    out = _result_output(result)
    try:
        from simulation.analytic import takeoff_comparison
        from simulation.plant.presets import plant_preset

        if params["aircraft"] == "custom":
            plant, airframe = custom_setup(params["aircraft_params"])
            out.summary["eq20_4"] = takeoff_comparison(result.metrics, plant, airframe)
        else:
            out.summary["eq20_4"] = takeoff_comparison(result.metrics, plant_preset(
                params["aircraft"], params.get("ground_station", GROUND_STATIONS[0])))
    except ImportError:
        pass
    return out


def _flight_validate(params: Mapping[str, Any]) -> dict:
    _check_keys(params, ["aircraft", "aircraft_params", "design", "wind", "duration", "seed",
                         "controller", "ground_station", *TURBULENCE_KEYS,
                         "launch_gust_limit"])
    _needs("simulation.cycle", "run_flight", "flight")
    design = _design_params(params)
    station = _ground_station(params)
    custom = None if design is not None else _aircraft_params(params, "flight")
    return {
        "aircraft": "design" if design is not None else _choice(
            "aircraft", params.get("aircraft", "heavy"), (*AIRCRAFT, "custom")),
        **({"aircraft_params": custom} if custom is not None else {}),
        **({"design": design} if design is not None else {}),
        "wind": _cli_check("wind", params.get("wind", 0.0), "_speed", 20.0),
        "duration": _number("duration", params.get("duration", 900.0), lo=0.0,
                            hi=MAX_FLIGHT_DURATION_S, lo_open=True),
        "seed": _seed(params),
        "controller": _choice("controller", params.get("controller", "chapter"), CONTROLLERS),
        **turbulence_params(params),
        **launch_limit_param(params),
        **station,
    }


def _flight_run(params, progress, should_cancel) -> ChunkOutput:
    run_flight = _needs("simulation.cycle", "run_flight", "flight")
    accepted = inspect.signature(run_flight).parameters
    extra = {k: v for k, v in (("controller", params["controller"]), ("progress", progress),
                               ("should_cancel", should_cancel),
                               ("duration_s", params["duration"])) if k in accepted}
    if "duration_s" not in accepted:
        # the full cycle ends by itself; the job's duration is its time-out (max_flight_s)
        try:
            from simulation.cycle import CycleSettings
        except ImportError:
            pass
        else:
            extra["cycle"] = CycleSettings(max_flight_s=params["duration"])
    aircraft = params["aircraft"]
    row = sized = None
    if aircraft == "custom":
        plant, airframe = custom_setup(params["aircraft_params"])
        extra["plant"] = plant  # run_flight flies the plant given; the name is for reports
        extra["airframe"] = airframe
        aircraft = params["aircraft_params"]["base"]
    elif params.get("ground_station"):
        from simulation.plant.presets import plant_preset

        extra["plant"] = plant_preset(aircraft, params["ground_station"])
    elif aircraft == "design":
        import dataclasses

        row, sized = design_setup(params["design"])
        extra.update(plant=sized.plant, airframe=sized.airframe,
                     settings=dataclasses.replace(sized.run_settings, log_every=10),
                     cycle=dataclasses.replace(sized.cycle_settings,
                                               max_flight_s=params["duration"]))
    if "w20_ms" in accepted:
        extra.update(turbulence_kwargs(params))
    if params.get("launch_gust_limit") is not None:
        from simulation.cycle import with_launch_limit

        extra["cycle"] = with_launch_limit(extra.get("cycle"), params["launch_gust_limit"])
    result = _wrap_simulation_error(run_flight, aircraft, wind_ms=params["wind"],
                                    seed=params["seed"], **extra)
    out = _result_output(result)
    if sized is not None:
        out.summary["design"] = row
        out.summary["sized_plant"] = sized.report
    return out


def _names_list(name: str, value: object, allowed: Sequence[str]) -> list[str]:
    values = value.split(",") if isinstance(value, str) else value
    if not isinstance(values, list) or not values:
        raise JobParamsError(name, f"{name}={value!r} is not allowed: one of "
                             + ", ".join(allowed) + ", or a list of them")
    return [_choice(name, v.strip() if isinstance(v, str) else v, allowed) for v in values]


def _campaign_validate(params: Mapping[str, Any]) -> dict:
    _check_keys(params, ["aircraft", "design", "wind", "flights", "seed", "controller",
                         *TURBULENCE_KEYS, "launch_gust_limit", "chunk_flights"])
    _needs("simulation.campaign", "campaign_tasks", "campaign")
    _needs("simulation.campaign", "flight_row", "campaign")
    design = _design_params(params)
    aircraft = ["design"] if design is not None else _names_list(
        "aircraft", params.get("aircraft", "heavy"), AIRCRAFT)
    winds = [_cli_check("wind", w, "_speed", 20.0) for w in _winds(params)]
    flights = _integer("flights", params.get("flights", 10), 1, MAX_FLIGHTS)
    turbulence = turbulence_params(params, many=True)
    levels = len(turbulence["turbulence"])
    total = flights * len(winds) * len(aircraft) * levels
    if total > MAX_FLIGHTS:
        raise JobParamsError("flights", f"flights={flights} for {len(aircraft)} aircraft x "
                             f"{len(winds)} winds x {levels} intensities is {total:,} flights: "
                             f"at most {MAX_FLIGHTS:,} per job")
    return {"aircraft": aircraft, **({"design": design} if design is not None else {}),
            "wind": winds, "flights": flights, "seed": _seed(params),
            "controller": _choice("controller", params.get("controller", "chapter"),
                                  CONTROLLERS),
            **turbulence, **launch_limit_param(params),
            "chunk_flights": _integer("chunk_flights", params.get("chunk_flights", 5), 1,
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


_CUSTOM_SCHEMA = {
    "type": "object", "additionalProperties": False,
    "description": "with aircraft 'custom' only: a variation of the preset 'base' (what is not "
    "given keeps its value); the airframe is the 1.68 m foam model scaled to the wingspan "
    "(aspect ratio 8.9 and its aerodynamic derivatives kept), inertias by the presets' "
    "radii-of-gyration recipe; the wing loading m / S must be 2 to 15 kg/m2.",
    "properties": {"base": {"type": "string", "enum": list(AIRCRAFT)}, **{
        name: {"type": "number", "minimum": lo, "maximum": hi,
               "description": f"[{unit}] {words}"}
        for name, (lo, hi, unit, words) in CUSTOM_AIRCRAFT_LIMITS.items()}},
}

_DESIGN_SCHEMA = {
    "type": "object", "additionalProperties": True,
    "description": "a sized design flown instead of a preset: sizing inputs by the sizing "
    "CLI's option names without dashes (wingspan, aspect_ratio, wing_loading, "
    "lift_coefficient, drag_coefficient, climb_rate, propeller_efficiency, rail_length, "
    "target_height, viscous_friction, battery_energy_density [Wh/kg], motor_power_density, "
    "wind_speed, air_density, gravity), each one number; what is not given keeps the sizing's "
    "default (Table 20.1's aircraft 2). The job sizes it (Eqs. 20.1-20.8), makes it a plant "
    "(simulation.plant.scaling.plant_for_design) and stores the sized plant with the run.",
}

_SIM_PROPS = {
    "aircraft": {"type": "string", "enum": [*AIRCRAFT, "custom", "design"],
                 "description": "Table 20.2 preset, 'custom' (with aircraft_params) or "
                 "'design' (with design)"},
    "aircraft_params": _CUSTOM_SCHEMA,
    "design": _DESIGN_SCHEMA,
    "ground_station": {"type": "string", "enum": list(GROUND_STATIONS),
                       "description": "the presets' ground station: Table 20.2 as printed "
                       "(default) or 'chapter-calibrated' (a 3.5 kg slide on 6 m rails, which "
                       "matches the chapter's take-off figures)"},
    "wind": {"type": "number", "minimum": 0, "maximum": 20,
             "description": "[m/s] wind along the rails, against the take-off"},
    "duration": {"type": "number", "exclusiveMinimum": 0, "maximum": MAX_FLIGHT_DURATION_S,
                 "description": "[s] simulated time"},
    "seed": {"type": "integer", "minimum": 0, "maximum": MAX_SEED},
    "controller": {"type": "string", "enum": list(CONTROLLERS)},
}


def _importable(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        return False


def register_simulation_kinds(force: bool = False) -> list[str]:
    """Register takeoff / flight / campaign when simulation (and its campaign module) is there.

    Only the modules' presence is checked here (importing simulation.run loads numba); a kind
    whose function is missing refuses submission with a JobParamsError on ``kind``."""
    added = []
    if force or _importable("simulation.run"):
        register(single_chunk(
            "takeoff", "one take-off and climb-out (simulation.run.run_takeoff)",
            _takeoff_validate, _takeoff_run, units=1, unit_name="simulations",
            primary_table="timeseries", seed_of=lambda p: p["seed"],
            params_schema={"type": "object", "additionalProperties": False, "properties": {
                k: {**_SIM_PROPS[k], **({"minimum": 0.05, "maximum": 600}
                                        if k == "duration" else {})}
                for k in ("aircraft", "aircraft_params", "design", "ground_station", "wind",
                          "duration", "seed")}}))
        register(single_chunk(
            "flight", "one full cycle: take-off, pattern, landing (simulation.cycle.run_flight)",
            _flight_validate, _flight_run, units=1, unit_name="simulations",
            primary_table="timeseries", seed_of=lambda p: p["seed"],
            params_schema={"type": "object", "additionalProperties": False,
                           "properties": {**_SIM_PROPS, **TURBULENCE_SCHEMA,
                                          **LAUNCH_LIMIT_SCHEMA}}))
        added += ["takeoff", "flight"]
    if force or _importable("simulation.campaign"):
        preset = {"type": "string", "enum": [*AIRCRAFT, "design"], "description": "Table 20.2 "
                  "preset, or 'design' (with design)"}
        list_of = {"aircraft": {"oneOf": [preset, {
            "type": "array", "items": preset, "minItems": 1}]},
            "wind": {"oneOf": [_SIM_PROPS["wind"], {"type": "array", "items": _SIM_PROPS["wind"],
                                                    "minItems": 1}]}}
        register(JobKind(
            name="campaign", description="Monte Carlo landing campaign (Table 20.3): flights "
            "per aircraft and wind, seeds from the master seed",
            validate=_campaign_validate,
            plan=lambda p: _flight_chunks(_campaign_total(p), p["chunk_flights"]),
            run_chunk=_sim_campaign_run_chunk, summarize=_sim_campaign_summarize,
            units=lambda params, chunk: chunk[1] - chunk[0], unit_name="flights",
            primary_table="flights", seed_of=lambda p: p["seed"],
            params_schema={"type": "object", "additionalProperties": False, "properties": {
                **_CAMPAIGN_SCHEMA_PROPS, **list_of, "controller": _SIM_PROPS["controller"],
                "design": _DESIGN_SCHEMA, **TURBULENCE_SCHEMA, **LAUNCH_LIMIT_SCHEMA,
                "turbulence": {"description": "Dryden intensities, one or a list (the landing "
                               "envelope's axis): W20 [m/s] 0-40 or 'light', 'moderate', "
                               "'severe', or null/'auto' = max(wind, 3 m/s)",
                               "anyOf": [{"type": "array"}, {"type": "number"},
                                         {"type": "string"}, {"type": "null"}]}}}))
        added.append("campaign")
    return added


register(SWEEP)
register_simulation_kinds()
if _importable("studies.design_study"):
    from .study_kind import register_study_kind

    register_study_kind()
if _importable("power.maps"):
    from .power_kinds import register_power_kinds

    register_power_kinds()
if os.environ.get("AWE_JOBS_SELFTEST") == "1":
    register_selftest_kinds()
