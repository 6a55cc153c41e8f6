"""The ``takeoff`` kind: one take-off and climb-out (``simulation.run.run_takeoff``) of a
preset, a custom aircraft or a sized design; and how a simulation's Result becomes a chunk's
tables and summary (:func:`result_output`, shared with ``flight``)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from vocabulary import AIRCRAFT, GROUND_STATIONS

from .base import (
    MAX_FLIGHT_DURATION_S,
    ChunkOutput,
    JobFailed,
    check_keys,
    choice,
    seed,
    single_chunk,
)
from .simulation_params import (
    SIM_PROPS,
    custom_aircraft_params,
    custom_setup,
    design_params,
    design_setup,
    duration_param,
    ground_station_param,
    speed_param,
)

__all__ = ["TAKEOFF", "result_output", "wrap_simulation_error"]


def _takeoff_validate(params: Mapping[str, Any]) -> dict:
    check_keys(params, ["aircraft", "aircraft_params", "design", "wind", "duration", "seed",
                         "ground_station"])
    design = design_params(params)
    station = ground_station_param(params)
    out = {
        "aircraft": "design" if design is not None else choice(
            "aircraft", params.get("aircraft", "heavy"), (*AIRCRAFT, "custom")),
        "wind": speed_param("wind", params.get("wind", 0.0)),
        "duration": min(duration_param("duration", params.get("duration", 30.0)),
                        MAX_FLIGHT_DURATION_S),
        "seed": seed(params),
        **station,
    }
    if design is not None:
        out["design"] = design
        return out
    custom = custom_aircraft_params(params, "takeoff")
    if custom is not None:
        out["aircraft_params"] = custom
    return out


def _events_frame(events) -> pd.DataFrame:
    rows = [e.as_dict() if hasattr(e, "as_dict") else dict(e) for e in events or []]
    return pd.DataFrame(rows)


def result_output(result) -> ChunkOutput:
    """A simulation Result -> tables ``timeseries`` (t_s a column) and ``events``, summary."""
    summary = result.summary() if hasattr(result, "summary") else {
        **dict(result.metrics), "outcome": getattr(result.outcome, "value", result.outcome)}
    summary.pop("events", None)
    series = result.timeseries
    if series.index.name:
        series = series.reset_index()
    return ChunkOutput(tables={"timeseries": series, "events": _events_frame(result.events)},
                       summary=summary, units=1)


def wrap_simulation_error(func, *args, **kwargs):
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
    result = wrap_simulation_error(run_takeoff, wind_ms=params["wind"],
                                   duration_s=params["duration"], plant=sized.plant,
                                   airframe=sized.airframe, settings=sized.run_settings)
    out = result_output(result)
    out.summary["eq20_4"] = takeoff_comparison(result.metrics, sized.plant, sized.airframe)
    out.summary["design_comparison"] = design_comparison(result.metrics, sized.design)
    out.summary["design"] = row
    out.summary["sized_plant"] = sized.report
    return out


def _takeoff_run(params, progress, should_cancel) -> ChunkOutput:
    from simulation.run import run_takeoff

    if params["aircraft"] == "design":
        return _design_takeoff_run(params)
    if params["aircraft"] == "custom":
        # run_takeoff takes a plant but no airframe: simulate() is what it calls, with it
        from simulation.plant.wind import WindField
        from simulation.run import RunSettings, simulate

        plant, airframe = custom_setup(params["aircraft_params"])
        result = wrap_simulation_error(simulate, plant, WindField(speed_ms=params["wind"]),
                                       params["duration"], RunSettings(), seed=params["seed"],
                                       airframe=airframe)
    else:
        station = {}
        if params.get("ground_station"):
            from simulation.plant.presets import plant_preset

            station = {"plant": plant_preset(params["aircraft"], params["ground_station"])}
        result = wrap_simulation_error(run_takeoff, params["aircraft"], wind_ms=params["wind"],
                                       duration_s=params["duration"], seed=params["seed"],
                                       **station)
    out = result_output(result)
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


TAKEOFF = single_chunk(
    "takeoff", "one take-off and climb-out (simulation.run.run_takeoff)",
    _takeoff_validate, _takeoff_run, units=1, unit_name="simulations",
    primary_table="timeseries", seed_of=lambda p: p["seed"],
    params_schema={"type": "object", "additionalProperties": False, "properties": {
        k: {**SIM_PROPS[k], **({"minimum": 0.05, "maximum": 600} if k == "duration" else {})}
        for k in ("aircraft", "aircraft_params", "design", "ground_station", "wind",
                  "duration", "seed")}})
