"""Eq. (20.4) evaluated for the simulated take-off, for the theory-versus-simulation comparison.

A small, local re-statement of the chapter's peak ground power (the ``sizing`` package holds the
full analytical model; ``simulation`` does not import it, and the comparison of both will live
above them):

``P_g = v* (F_g + F_D + F_v)``, ``F_g = M v*^2 / (2 L)``, ``F_D = k rho C_D A v*^2``,
``F_v = c_v v*``, with ``k = 1`` in the chapter's expanded form (the one Table 20.1 was computed
with; the default) and ``k = 1/2`` in its factored form (SPEC Sect. 2).

For the simulated linear motion system the "same parameters" are: ``M`` everything the slide
motor accelerates up to lift-off (aircraft, slide, drum inertia ``J_2 / r_2^2``), ``L`` the
simulated lift-off travel, ``v*`` the simulated lift-off speed, ``C_D`` the aircraft's drag
coefficient on the slide (take-off flaps, cradle pitch), ``c_v`` the rails' friction plus the
drum's ``b_2 / r_2^2``. The variant with the aircraft's mass alone (the chapter's ``m + dm``) is
reported too.
"""

from __future__ import annotations

import math
from typing import Literal

from simulation.errors import SimulationParameterError
from simulation.plant.airframe import FOAM_168, Airframe, airframe_coefficients, drag_coefficient
from simulation.plant.params import PlantParams

__all__ = ["ground_power_eq_20_4", "takeoff_comparison", "design_comparison"]


def ground_power_eq_20_4(
    mass_kg: float,
    takeoff_speed_ms: float,
    travel_m: float,
    drag_coefficient: float,
    area_m2: float,
    viscous_friction_kg_s: float,
    rho: float = 1.2,
    form: Literal["expanded", "factored"] = "expanded",
) -> float:
    """Peak ground power P_g [W], Eq. (20.4), expanded (default) or factored form."""
    if form not in ("expanded", "factored"):
        raise SimulationParameterError("form", form, "'expanded' or 'factored'")
    if not travel_m > 0.0:
        raise SimulationParameterError("travel_m", travel_m, "> 0")
    v = takeoff_speed_ms
    k = 1.0 if form == "expanded" else 0.5
    f_g = mass_kg * v * v / (2.0 * travel_m)
    f_d = k * rho * drag_coefficient * area_m2 * v * v
    f_v = viscous_friction_kg_s * v
    return v * (f_g + f_d + f_v)


def takeoff_comparison(
    metrics: dict[str, float], plant: PlantParams, airframe: Airframe = FOAM_168
) -> dict[str, float]:
    """Eq. (20.4) for the simulated lift-off against the simulated peak slide-motor power."""
    gs = plant.ground_station
    coeffs = airframe_coefficients(airframe)
    cd = float(drag_coefficient(airframe.slide_pitch_rad, airframe.takeoff_flaps_rad, coeffs))
    m_all = plant.aircraft.mass_kg + gs.slide_mass_kg + gs.drum_inertia_kgm2 / gs.drum_radius_m**2
    c_v = gs.rails_friction_kg_s + gs.drum_friction_Nms / gs.drum_radius_m**2
    v, travel = metrics["liftoff_speed_ms"], metrics["liftoff_distance_m"]
    rho = plant.environment.air_density_kg_m3
    out = {
        "eq20_4_moving_mass_kg": m_all,
        "eq20_4_drag_coefficient": cd,
        "eq20_4_viscous_friction_kg_s": c_v,
        "eq20_4_travel_m": travel,
        "eq20_4_speed_ms": v,
    }
    if not (math.isfinite(v) and math.isfinite(travel) and travel > 0):
        return out
    area = airframe.area_m2
    out["eq20_4_ground_power_W"] = ground_power_eq_20_4(m_all, v, travel, cd, area, c_v, rho)
    out["eq20_4_ground_power_factored_W"] = ground_power_eq_20_4(
        m_all, v, travel, cd, area, c_v, rho, form="factored"
    )
    out["eq20_4_ground_power_aircraft_mass_only_W"] = ground_power_eq_20_4(
        plant.aircraft.mass_kg, v, travel, cd, area, c_v, rho
    )
    out["simulated_peak_slide_power_W"] = metrics["peak_slide_power_accelerating_W"]
    out["simulated_over_eq20_4"] = (
        metrics["peak_slide_power_accelerating_W"] / out["eq20_4_ground_power_W"]
    )
    return out


def design_comparison(metrics: dict[str, float], design) -> dict[str, float]:
    """The simulated take-off of a sized design against the design's own equations.

    ``design``: the plain numbers of the sizing (:class:`simulation.plant.scaling.
    DesignInputs`). Lift-off speed against v* (Eq. 20.3), lift-off travel against L, the peak
    slide-motor power against P_g (Eq. 20.4 with the design's m + dm and c_v), the peak
    on-board power and thrust against Eqs. (20.7) and (20.6). The last two are a finding of the
    tool: the simulated climb needs several times the analysis' steady-climb figures.
    """
    def ratio(a: float, b: float) -> float:
        return a / b if math.isfinite(a) and b > 0 else math.nan

    return {
        "design_takeoff_speed_ms": design.takeoff_speed_ms,
        "liftoff_speed_over_design": ratio(metrics["liftoff_speed_ms"], design.takeoff_speed_ms),
        "design_rail_length_m": design.rail_length_m,
        "liftoff_distance_over_design": ratio(metrics["liftoff_distance_m"],
                                              design.rail_length_m),
        "design_ground_power_W": design.ground_power_W,
        "peak_slide_power_over_design": ratio(metrics["peak_slide_power_accelerating_W"],
                                              design.ground_power_W),
        "design_onboard_power_W": design.onboard_power_W,
        "peak_onboard_power_over_design": ratio(metrics["peak_onboard_power_W"],
                                                design.onboard_power_W),
        "design_thrust_N": design.thrust_N,
        "peak_thrust_over_design": ratio(metrics["peak_thrust_N"], design.thrust_N),
    }
