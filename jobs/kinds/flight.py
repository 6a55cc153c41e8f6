"""The ``flight`` kind: one full cycle, take-off, pattern and landing
(``simulation.cycle.run_flight``), of a preset, a custom aircraft or a sized design."""

from __future__ import annotations

import inspect
from collections.abc import Mapping
from typing import Any

from vocabulary import AIRCRAFT, CONTROLLERS

from .base import MAX_FLIGHT_DURATION_S, ChunkOutput, check_keys, choice, number, seed, single_chunk
from .simulation_params import (
    LAUNCH_LIMIT_SCHEMA,
    SIM_PROPS,
    TURBULENCE_KEYS,
    TURBULENCE_SCHEMA,
    check_design_winds,
    custom_aircraft_params,
    custom_setup,
    design_params,
    design_setup,
    ground_station_param,
    launch_limit_param,
    speed_param,
    turbulence_kwargs,
    turbulence_params,
)
from .takeoff import result_output, wrap_simulation_error

__all__ = ["FLIGHT"]


def _flight_validate(params: Mapping[str, Any]) -> dict:
    check_keys(params, ["aircraft", "aircraft_params", "design", "wind", "duration", "seed",
                         "controller", "ground_station", *TURBULENCE_KEYS,
                         "launch_gust_limit"])
    design = design_params(params)
    station = ground_station_param(params)
    custom = None if design is not None else custom_aircraft_params(params, "flight")
    wind = speed_param("wind", params.get("wind", 0.0))
    if design is not None:
        check_design_winds(design, [wind])
    return {
        "aircraft": "design" if design is not None else choice(
            "aircraft", params.get("aircraft", "heavy"), (*AIRCRAFT, "custom")),
        **({"aircraft_params": custom} if custom is not None else {}),
        **({"design": design} if design is not None else {}),
        "wind": wind,
        "duration": number("duration", params.get("duration", 900.0), lo=0.0,
                           hi=MAX_FLIGHT_DURATION_S, lo_open=True),
        "seed": seed(params),
        "controller": choice("controller", params.get("controller", "chapter"), CONTROLLERS),
        **turbulence_params(params),
        **launch_limit_param(params),
        **station,
    }


def _flight_run(params, progress, should_cancel) -> ChunkOutput:
    from simulation.cycle import run_flight

    accepted = inspect.signature(run_flight).parameters
    extra = {k: v for k, v in (("controller", params["controller"]), ("progress", progress),
                               ("should_cancel", should_cancel),
                               ("duration_s", params["duration"])) if k in accepted}
    if "duration_s" not in accepted:
        # the full cycle ends by itself; the job's duration is its time-out (max_flight_s)
        from simulation.cycle import CycleSettings

        extra["cycle"] = CycleSettings.from_flat(max_flight_s=params["duration"])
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
    result = wrap_simulation_error(run_flight, aircraft, wind_ms=params["wind"],
                                   seed=params["seed"], **extra)
    out = result_output(result)
    if sized is not None:
        out.summary["design"] = row
        out.summary["sized_plant"] = sized.report
    return out


FLIGHT = single_chunk(
    "flight", "one full cycle: take-off, pattern, landing (simulation.cycle.run_flight)",
    _flight_validate, _flight_run, units=1, unit_name="simulations",
    primary_table="timeseries", seed_of=lambda p: p["seed"],
    params_schema={"type": "object", "additionalProperties": False,
                   "properties": {**SIM_PROPS, **TURBULENCE_SCHEMA, **LAUNCH_LIMIT_SCHEMA}})
