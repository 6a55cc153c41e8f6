"""The simulations of a design study: one design's still-air take-off and its landing flights.

Each function takes the design's sizing inputs by the sizing CLI's names (as
:func:`studies.design_flight.design_inputs_from_params` returns them) and returns plain rows; a
design the simulation cannot be sized for gives ``simulation_error`` instead of raising, so one
odd design of a grid does not stop the study.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import lru_cache
from typing import Any

from studies.design_flight import DesignParamError, sized_plant
from studies.design_study import takeoff_ratios

__all__ = ["study_takeoff", "study_flight", "sized_design_of"]


@lru_cache(maxsize=64)
def _sized(items: tuple[tuple[str, float], ...]):
    return sized_plant(dict(items))


def sized_design_of(inputs: Mapping[str, float]):
    """``(sizing row, SizedDesign)`` of a design, once per process (a study's chunks of one
    design reuse the plant; the cycle's controller design is cached below it)."""
    return _sized(tuple(sorted((k, float(v)) for k, v in inputs.items())))


def _check_winds(sized, winds_ms: Sequence[float]) -> None:
    """A :class:`DesignParamError` when a wind is above the design's limit."""
    from simulation.errors import SimulationParameterError

    try:
        sized.check_winds(winds_ms)
    except SimulationParameterError as err:
        raise DesignParamError("wind", f"design cannot be flown in this wind: {err}") from None


def study_takeoff(inputs: Mapping[str, float], duration_s: float = 30.0,
                  winds_ms: Sequence[float] = ()) -> dict[str, Any]:
    """The design's still-air take-off (Table 20.2's 30 s run) and its ratios to Eqs. 20.3,
    20.4 (both forms) and 20.7 (:func:`studies.design_study.takeoff_ratios`); a design the
    study's ``winds_ms`` are too strong for (``ScalingRules.max_wind_fraction``) cannot fly."""
    from simulation.analytic import design_comparison, takeoff_comparison
    from simulation.run import run_takeoff

    try:
        _row, sized = sized_design_of(inputs)
        _check_winds(sized, winds_ms)
    except DesignParamError as err:
        return {"simulation_error": str(err)}
    result = run_takeoff(wind_ms=0.0, duration_s=duration_s, plant=sized.plant,
                         airframe=sized.airframe, settings=sized.run_settings)
    ratios = takeoff_ratios(result.metrics,
                            takeoff_comparison(result.metrics, sized.plant, sized.airframe),
                            design_comparison(result.metrics, sized.design))
    return {"takeoff_outcome": result.outcome.value, **ratios, "simulation_error": ""}


def study_flight(inputs: Mapping[str, float], wind_ms: float, seed: int, controller: str,
                 disturbance: str = "uniform", gust_period_s: float = 2.0,
                 gust_amplitude: float = 0.3,
                 w20_ms: float | None = None) -> dict[str, Any] | None:
    """One full cycle of the design (:func:`simulation.campaign.flight_row`); None when the
    design cannot be made a plant (its take-off row says why)."""
    from simulation.campaign import flight_row

    try:
        _row, sized = sized_design_of(inputs)
        _check_winds(sized, [wind_ms])
    except DesignParamError:
        return None
    return flight_row("design", wind_ms, int(seed), controller, disturbance, gust_period_s,
                      design=sized.design, gust_amplitude=gust_amplitude, w20_ms=w20_ms)
