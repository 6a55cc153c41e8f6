"""The parameters the simulation kinds share (``takeoff``, ``flight``, ``campaign``, and the
design study's winds and turbulence): each checked as the simulation checks it, errors naming the
job field; their JSON schemas, built without importing the simulation (numba).

The simulation is imported lazily, inside the functions. The kinds are written against:

- ``simulation.run.run_takeoff(aircraft, wind_ms, duration_s, seed, ...) -> Result`` with
  ``.timeseries`` (indexed by t_s), ``.events`` (``Event.as_dict()``), ``.outcome`` (Enum),
  ``.metrics``, ``.invariants``, ``.summary()``; the CLI's checks in ``simulation.__main__``
  (``_speed``, ``_duration``);
- ``simulation.campaign``: ``campaign_tasks(aircraft, winds_ms, flights, master_seed,
  controller, disturbance, ...)``, ``run_campaign(tasks, workers, progress, should_cancel) ->
  CampaignResult``, ``summarise(flights)`` (Table 20.3), its flight ``flight_row``;
- ``simulation.cycle.run_flight(...) -> Result`` for one full cycle.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable, Mapping
from typing import Any

from vocabulary import AIRCRAFT, CONTROLLERS, DISTURBANCES, GROUND_STATIONS

from .base import MAX_FLIGHT_DURATION_S, MAX_FLIGHTS, MAX_SEED, JobParamsError, choice, number

__all__ = [
    "TURBULENCE_KEYS", "TURBULENCE_SCHEMA", "LAUNCH_LIMIT_SCHEMA", "CUSTOM_AIRCRAFT_LIMITS",
    "PRESET_WINGSPAN_M", "CUSTOM_SCHEMA", "DESIGN_SCHEMA", "SIM_PROPS", "wind_speeds",
    "check_design_winds",
    "turbulence_params", "turbulence_kwargs", "launch_limit_param", "speed_param",
    "duration_param", "custom_aircraft_params", "ground_station_param", "design_params",
    "design_setup", "custom_setup",
]

#: the job parameters that state the turbulence (simulation.turbulence.Turbulence)
TURBULENCE_KEYS = ("disturbance", "turbulence", "gust_amplitude", "gust_period")


def wind_speeds(params: Mapping[str, Any]) -> list[float]:
    """A job's ``wind`` [m/s]: one speed, a list or the CLI's comma list, each 0 to 30 m/s."""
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
    return [number("wind", v, lo=0.0, hi=30.0) for v in values]


def turbulence_params(params: Mapping[str, Any], many: bool = False) -> dict:
    """The stated turbulence of a job: ``disturbance`` (model), ``turbulence`` (Dryden W20 in
    m/s or a MIL-F-8785C level, None = max(wind, 3 m/s); with ``many`` a list, the landing
    envelope's axis), ``gust_amplitude`` and ``gust_period`` (uniform model), each checked as
    :class:`simulation.turbulence.Turbulence` does, errors naming the job field."""
    from simulation.errors import SimulationParameterError
    from simulation.turbulence import Turbulence, parse_intensity

    model = choice("disturbance", params.get("disturbance", "uniform"), DISTURBANCES)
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
    amp = number("gust_amplitude", params.get("gust_amplitude", 0.3), lo=0.0, hi=1.0)
    period = number("gust_period", params.get("gust_period", 2.0), lo=0.05, hi=60.0)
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
    return {"launch_gust_limit": number("launch_gust_limit", params["launch_gust_limit"],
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


def _cli_checked(name: str, value: object, check: Callable[[str], float]) -> float:
    """A number checked by one of the simulation CLI's own argparse types."""
    x = number(name, value)
    try:
        return float(check(repr(x)))
    except argparse.ArgumentTypeError as err:
        raise JobParamsError(name, f"{name}={value!r} is not allowed: {err}") from None


def speed_param(name: str, value: object) -> float:
    """A wind speed [m/s] as ``python -m simulation --wind`` takes it (0 to 20 m/s)."""
    from simulation.__main__ import _speed

    return _cli_checked(name, value, _speed)


def duration_param(name: str, value: object) -> float:
    """A take-off's duration [s] as ``python -m simulation takeoff --duration`` takes it."""
    from simulation.__main__ import _duration

    return _cli_checked(name, value, _duration)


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


def custom_aircraft_params(params: Mapping[str, Any], kind: str) -> dict | None:
    """``aircraft_params`` checked and completed from its base preset (so a stored run names
    every value it flew with), or None for a preset aircraft."""
    aircraft = choice("aircraft", params.get("aircraft", "heavy"), (*AIRCRAFT, "custom"))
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

    base = choice("aircraft_params.base", given.get("base", "heavy"), AIRCRAFT)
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


def ground_station_param(params: Mapping[str, Any]) -> dict:
    """``{"ground_station": name}`` for a preset flown from another ground station than Table
    20.2's, else ``{}`` (the default is not stored, so older runs compare equal)."""
    value = params.get("ground_station")
    if value is None:
        return {}
    name = choice("ground_station", value, GROUND_STATIONS)
    if params.get("aircraft", "heavy") not in AIRCRAFT or params.get("design") is not None:
        raise JobParamsError("ground_station", "ground_station is only for the presets "
                             "(heavy, light): a custom aircraft flies Table 20.2's, a sized "
                             "design its own")
    return {} if name == GROUND_STATIONS[0] else {"ground_station": name}


def design_params(params: Mapping[str, Any]) -> dict | None:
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
    from studies import DesignParamError, design_inputs_from_params

    try:
        inputs = design_inputs_from_params(given)
        design_setup(inputs)
    except DesignParamError as err:
        raise JobParamsError(err.field, str(err)) from None
    return inputs


def check_design_winds(inputs: Mapping[str, float], winds: list[float]) -> None:
    """Refuse mean winds above a sized design's limit (``ScalingRules.max_wind_fraction`` of
    its pattern airspeed) as a :class:`JobParamsError` on ``wind``."""
    from simulation.errors import SimulationParameterError

    try:
        design_setup(inputs)[1].check_winds(winds)
    except SimulationParameterError as err:
        raise JobParamsError("wind", str(err)) from None


def design_setup(inputs: Mapping[str, float]):
    """``(sizing row, SizedDesign)`` of a validated ``design``, once per process (the
    validation, the wind check and the run share it)."""
    from studies.study_flights import sized_design_of

    return sized_design_of(inputs)


def custom_setup(aircraft_params: Mapping[str, Any]):
    """``(PlantParams, Airframe)`` of validated ``aircraft_params`` (``custom_plant``)."""
    from simulation.plant.presets import custom_plant

    return custom_plant(aircraft_params["base"], **{k: v for k, v in aircraft_params.items()
                                                    if k != "base"})


CUSTOM_SCHEMA = {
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

DESIGN_SCHEMA = {
    "type": "object", "additionalProperties": True,
    "description": "a sized design flown instead of a preset: sizing inputs by the sizing "
    "CLI's option names without dashes (wingspan, aspect_ratio, wing_loading, "
    "lift_coefficient, drag_coefficient, climb_rate, propeller_efficiency, rail_length, "
    "target_height, viscous_friction, battery_energy_density [Wh/kg], motor_power_density, "
    "wind_speed, air_density, gravity), each one number; what is not given keeps the sizing's "
    "default (Table 20.1's aircraft 2). The job sizes it (Eqs. 20.1-20.8), makes it a plant "
    "(simulation.plant.scaling.plant_for_design) and stores the sized plant with the run.",
}

SIM_PROPS = {
    "aircraft": {"type": "string", "enum": [*AIRCRAFT, "custom", "design"],
                 "description": "Table 20.2 preset, 'custom' (with aircraft_params) or "
                 "'design' (with design)"},
    "aircraft_params": CUSTOM_SCHEMA,
    "design": DESIGN_SCHEMA,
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
