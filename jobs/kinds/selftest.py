"""The test-only kinds: fake flights, no simulation, for the tests of the fan-out, kill, cancel
and early-stopping machinery (registered by :func:`jobs.kinds.register_selftest_kinds`, or at
import when ``AWE_JOBS_SELFTEST=1``).

- ``selftest_campaign``: flights that sleep ``sleep_ms`` and return per-seed numbers, planned as
  a campaign is (flights x winds, seeds from the master seed, chunks of ``chunk_flights``);
- ``selftest_design_study``: the design study's plan, rule and summary over fake take-offs and
  flights (:func:`_selftest_flight`) that take ``sleep_ms`` each.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from .base import (
    MAX_FLIGHTS,
    ChunkOutput,
    JobFailed,
    JobKind,
    JobParamsError,
    check_keys,
    derive_seeds,
    integer,
    number,
    seed,
)
from .campaign import CAMPAIGN_SCHEMA_PROPS, flight_chunks
from .simulation_params import wind_speeds
from .study import flight_kwargs, study_kind

__all__ = ["SELFTEST_CAMPAIGN", "SELFTEST_DESIGN_STUDY", "campaign_flights"]


# ---------------------------------------------------------------------------------------------
# the campaigns' plan: flights x winds, seeds from the master seed, chunks of flights


def campaign_flights(params: dict) -> list[dict]:
    """Every flight of a campaign: index, wind and seed (derived from the master seed)."""
    winds = params["wind"]
    per_wind = params["flights"]
    seeds = derive_seeds(params["seed"], per_wind * len(winds))
    return [{"flight_index": i, "wind_ms": winds[i // per_wind], "seed": seeds[i]}
            for i in range(per_wind * len(winds))]


def _campaign_validate_common(params: Mapping[str, Any], extra: Sequence[str]) -> dict:
    check_keys(params, ["wind", "flights", "seed", "chunk_flights", *extra])
    out: dict[str, Any] = {"wind": wind_speeds(params)}
    out["flights"] = integer("flights", params.get("flights", 10), 1, MAX_FLIGHTS)
    total = out["flights"] * len(out["wind"])
    if total > MAX_FLIGHTS:
        raise JobParamsError("flights", f"flights={out['flights']} with {len(out['wind'])} "
                             f"winds is {total:,} flights: at most {MAX_FLIGHTS:,} per job")
    out["seed"] = seed(params)
    out["chunk_flights"] = integer("chunk_flights", params.get("chunk_flights", 5), 1,
                                   MAX_FLIGHTS)
    return out


def _campaign_plan(params: dict) -> list:
    return flight_chunks(params["flights"] * len(params["wind"]), params["chunk_flights"])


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


# ---------------------------------------------------------------------------------------------
# selftest_campaign


def _selftest_validate(params: Mapping[str, Any]) -> dict:
    out = _campaign_validate_common(params, ["sleep_ms", "fail_flight", "fail_message"])
    out["sleep_ms"] = number("sleep_ms", params.get("sleep_ms", 5), lo=0, hi=10_000)
    fail = params.get("fail_flight")
    out["fail_flight"] = None if fail is None else integer("fail_flight", fail, 0, MAX_FLIGHTS)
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
        **CAMPAIGN_SCHEMA_PROPS,
        "sleep_ms": {"type": "number", "minimum": 0, "maximum": 10_000},
        "fail_flight": {"type": ["integer", "null"], "minimum": 0},
        "fail_message": {"type": "string", "maxLength": 500}}},
    seed_of=lambda params: params["seed"])


# ---------------------------------------------------------------------------------------------
# selftest_design_study


def _selftest_takeoff(params: dict, inputs: dict) -> dict:
    """A fake take-off: every ratio 1 (tests of the fan-out, early stopping and faults)."""
    time.sleep(params["sleep_ms"] / 1000.0)
    return {"takeoff_outcome": "ok", "liftoff_speed_over_v_star": 1.0,
            "slide_power_over_eq20_4": 1.0, "simulation_error": ""}


def _selftest_flight(params: dict, inputs: dict, wind: float, seed: int,
                     k: int | None = None) -> dict:
    """A fake flight: landed with probability 1.5 - wing loading / 10 - W20 / 50 (W20 [m/s]
    of a stated Dryden intensity, else 0; clipped to [0, 1]), drawn from the flight's seed, so
    a study's verdicts are known without simulating."""
    time.sleep(params["sleep_ms"] / 1000.0)
    kwargs = flight_kwargs(params, k)
    w20 = kwargs["w20_ms"] if kwargs["disturbance"] == "dryden" else None
    p = min(1.0, max(0.0, 1.5 - inputs["wing_loading"] / 10.0 - (w20 or 0.0) / 50.0))
    u = np.random.default_rng(seed).random()
    return {"outcome": "landed" if u < p else "crash", "touchdown_x_m": u - 0.5,
            "touchdown_y_m": 0.0, "landing_speed_ms": 10.0 + u, "sink_rate_ms": 1.0}


SELFTEST_DESIGN_STUDY = study_kind("selftest_design_study",
                                   "a design study of fake flights (tests only)",
                                   _selftest_takeoff, _selftest_flight, selftest=True)
