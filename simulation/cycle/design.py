"""Everything designed before a cycle: the controllers, the circuit and the catch geometry.

:func:`cycle_design` makes a :class:`CycleDesign` for a plant and a controller (the chapter's
one LQR, or the better controllers' LQR gain-scheduled on airspeed with the final's LQR that
holds the rails' axis); :func:`cached_design` makes it once per process.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np

from simulation.control.linearize import linearize
from simulation.control.pattern import PatternGeometry, pattern_geometry, turn_radius
from simulation.control.schedule import (
    GainSchedule,
    design_final_schedule,
    design_schedule,
    steady_turn_bank,
)
from simulation.errors import SimulationParameterError
from simulation.plant import hybrid as H
from simulation.plant.airframe import FOAM_168, Airframe, airframe_coefficients, cl_max
from simulation.plant.params import PlantParams
from simulation.run import ControllerSetup, TrimTable, design_controllers, speed_table
from simulation.settings import CycleSettings, RunSettings
from vocabulary import CONTROLLERS

__all__ = ["CycleDesign", "cycle_design", "circuit", "cached_design"]


@dataclass(frozen=True)
class CycleDesign:
    """Everything designed before a cycle."""

    setup: ControllerSetup
    pattern: PatternGeometry
    schedule: GainSchedule | None
    #: level-flight stall speed with the flight flaps [m/s]
    stall_speed_ms: float
    #: angle of attack of the maximum lift with the flight flaps [rad]
    stall_alpha_rad: float
    #: paid-out length at which the winch stops for the catch [m]
    hold_length_m: float
    #: tension held by the winch in the approach [N]
    landing_tension_N: float
    #: paid-out length below which the approach tension applies, once it has exceeded
    #: ``approach_far_m`` [m]
    approach_range_m: float = math.inf
    approach_far_m: float = math.inf
    #: better controllers: the final's LQR with the lateral position among its states
    final_schedule: GainSchedule | None = None
    extra: dict = field(default_factory=dict)
    #: the controller it was designed for (a chapter design flies only the chapter's laws)
    controller: str = "chapter"
    #: better controllers: limit of the heading error passed to the LQR [rad]
    precise_heading_error_rad: float = 0.2
    #: better controllers: level trims above the pattern trim's airspeed (the gust margin)
    speed_table: TrimTable | None = None
    #: better controllers: turn rate of the LQR's steady turn at the heading-error limit and
    #: the pattern airspeed, g tan(bank) / V (NaN: not designed) [rad/s]
    turn_rate_rad_s: float = math.nan


def cycle_design(plant: PlantParams, controller: str = "chapter",
                 settings: RunSettings | None = None, cycle: CycleSettings | None = None,
                 airframe: Airframe = FOAM_168) -> CycleDesign:
    """Controllers, the circuit and the catch geometry for ``plant``."""
    settings = settings or RunSettings(log_every=10)
    cycle = cycle or CycleSettings()
    if controller not in CONTROLLERS:
        raise SimulationParameterError("controller", controller, f"one of {CONTROLLERS}")
    if controller == "chapter":
        # its one LQR on the cycle's weights, at the same trim as the take-off run's
        setup = design_controllers(plant, settings, airframe, cycle.chapter.state_scales,
                                   cycle.chapter.rudder_scale_rad)
        if cycle.chapter.heading_error_rad is not None:
            setup = replace(setup, guidance=replace(
                setup.guidance, max_heading_error_rad=cycle.chapter.heading_error_rad))
    else:
        setup = design_controllers(plant, settings, airframe)
    v = setup.trim.airspeed_ms
    g = plant.environment.gravity_m_s2
    gs = plant.ground_station
    cradle = math.hypot(gs.cg_offset_on_slide_m, gs.cg_height_on_slide_m)
    pattern, approach_range, approach_far = circuit(plant, cycle, controller, v)
    flaps = setup.trim.flaps_rad
    clmax, alpha_stall = cl_max(airframe, flaps)
    env = plant.environment
    v_stall = math.sqrt(2.0 * plant.aircraft.mass_kg * g
                        / (env.air_density_kg_m3 * airframe.area_m2 * clmax))
    schedule = final_schedule = None
    if controller != "chapter":
        p = H.pack_plant(plant, setup.ground_station.initial_slack_m, airframe.slide_pitch_rad)
        schedule = design_schedule(
            p, airframe_coefficients(airframe), flaps,
            [f * v for f in cycle.schedule.schedule_speed_factors],
            0.5 * plant.aircraft.peak_thrust_N,
            cycle.schedule.schedule_state_scales,
        )
        final_schedule = design_final_schedule(
            p, airframe_coefficients(airframe), flaps,
            [f * v for f in cycle.schedule.schedule_speed_factors],
            0.5 * plant.aircraft.peak_thrust_N,
            cycle.schedule.schedule_state_scales, cycle.final.position_scales,
        )
    hold = cycle.station.catch_x_m - gs.cg_offset_on_slide_m - gs.winch_x_m + cradle
    weight = plant.aircraft.mass_kg * g
    precise_limit = cycle.schedule.precise_heading_error_rad
    bank = cycle.chapter.turn_bank_rad if controller == "chapter" else cycle.schedule.turn_bank_rad
    turn_rate = math.nan
    if controller == "chapter" and bank is not None:
        p = H.pack_plant(plant, setup.ground_station.initial_slack_m, airframe.slide_pitch_rad)
        a, b = linearize(p, airframe_coefficients(airframe), setup.trim)
        k = steady_turn_bank(a, b, setup.lqr.gain)
        setup = replace(setup, guidance=replace(setup.guidance, max_heading_error_rad=bank / k))
    elif controller != "chapter":
        # the scheduled LQR's steady turn at the pattern airspeed: bank per radian of heading
        # error, for the heading-error limit of a sized design and the turn rate of the
        # corners' anticipation
        p = H.pack_plant(plant, setup.ground_station.initial_slack_m, airframe.slide_pitch_rad)
        a, b = linearize(p, airframe_coefficients(airframe), setup.trim)
        gain = np.zeros((4, 9))
        schedule.gain_at(v, gain)
        k = steady_turn_bank(a, b, gain)
        if bank is not None:
            precise_limit = bank / k
        turn_bank = min(abs(k) * precise_limit, cycle.circuit.bank_limit_rad)
        turn_rate = g * math.tan(turn_bank) / v
    table = None
    if controller != "chapter" and cycle.gusts.gust_margin_sigmas > 0.0:
        p = H.pack_plant(plant, setup.ground_station.initial_slack_m, airframe.slide_pitch_rad)
        table = speed_table(p, airframe_coefficients(airframe), setup.trim,
                            cycle.gusts.gust_margin_max_factor * setup.trim.airspeed_ms)
    return CycleDesign(setup, pattern, schedule, v_stall, alpha_stall, hold,
                       cycle.approach.tension_fraction * weight, approach_range, approach_far,
                       final_schedule, controller=controller,
                       precise_heading_error_rad=precise_limit,
                       speed_table=table, turn_rate_rad_s=turn_rate)


def circuit(plant: PlantParams, cycle: CycleSettings, controller: str,
            airspeed_ms: float) -> tuple[PatternGeometry, float, float]:
    """The circuit flown at ``airspeed_ms`` (its turn radius V^2 / (g tan phi)) and the
    paid-out lengths that tell the ground station the approach: ``(pattern, approach range,
    approach far end)`` [-, m, m]."""
    gs = plant.ground_station
    radius = turn_radius(airspeed_ms, cycle.circuit.bank_limit_rad, plant.environment.gravity_m_s2)
    aim_z = -gs.cg_height_on_slide_m + cycle.glide.aim_below_cradle_m
    lead = cycle.glide.aim_lead_m if controller == "chapter" else cycle.glide.aim_lead_precise_m
    pattern = pattern_geometry(radius, cycle.circuit.pattern_altitude_m,
                               cycle.circuit.climb_angle_rad, cycle.glide.glide_angle_rad,
                               cycle.station.catch_x_m - lead, aim_z)
    dist = [math.dist((w.x_m, w.y_m, w.z_m), (gs.winch_x_m, 0.0, 0.0)) for w in pattern.corners]
    if max(dist) > dist[-2]:
        raise SimulationParameterError(
            "pattern", [round(d, 1) for d in dist],
            "a circuit whose down-wind end is its farthest corner from the winch (the ground "
            "station tells the approach by the paid-out length)")
    approach_range = cycle.approach.range_fraction * dist[-1]
    approach_far = cycle.approach.far_fraction * dist[-2]
    if not approach_range < approach_far:
        raise SimulationParameterError("approach_range_fraction", cycle.approach.range_fraction,
                                       f"below {approach_far / dist[-1]:.3f} for this circuit")
    return pattern, approach_range, approach_far


@lru_cache(maxsize=32)
def cached_design(plant: PlantParams, controller: str, settings: RunSettings,
                   cycle: CycleSettings, airframe: Airframe = FOAM_168) -> CycleDesign:
    """:func:`cycle_design`, once per process for equal (frozen, hashable) arguments: the
    better controllers' 14 trims and LQR designs took 0.5 s, half of a campaign flight."""
    return cycle_design(plant, controller, settings, cycle, airframe)
