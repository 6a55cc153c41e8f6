"""The circuit's thrust budget of a sized design (:mod:`simulation.plant.scaling`): at the
circuit's far corner the tether's drag against the thrust left, the height the shortfall would
cost across the base leg (``ScalingRules.circuit_height_loss_altitudes``), the wind whose gusts
the thrust left still carries (``ScalingRules.circuit_gust_*``), and the flight tension the
waiting slide can hold (``ScalingRules.slide_hold_tension_fraction``).

``s`` is the sizing's scales (``scaling._Scales``: the design ``d``, the ``rules``, ``rho``,
``g``, ``weight``) and ``climb`` its climb trim (``scaling._Climb``: ``cd``, ``cl``,
``speed_ms``), passed in by :mod:`~simulation.plant.scaling`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from simulation.control.ground_station import TENSION_REF_WEIGHTS
from simulation.control.pattern import pattern_geometry, turn_radius
from simulation.plant.aircraft import propeller_power
from simulation.plant.design_rules import DesignError, ScalingRules
from simulation.plant.params import AircraftParams, GroundStationParams, TetherParams
from simulation.settings import CycleSettings

__all__ = ["CircuitBudget", "circuit_budget", "disc_area", "flight_tension_N",
           "flight_tension_ref", "gust_thrust_per_ms"]


def disc_area(propeller_diameter_m: float) -> float:
    """The two propellers' disc area [m^2]."""
    return 2.0 * math.pi * 0.25 * propeller_diameter_m**2


@dataclass(frozen=True)
class CircuitBudget:
    """The circuit's thrust budget at its far corner
    (``ScalingRules.circuit_height_loss_altitudes``)."""

    #: the circuit's altitude [m] and its width, the base leg's length [m]
    altitude_m: float
    base_leg_m: float
    #: the far corner's distance from the winch (the tether paid out there) [m]
    far_corner_m: float
    #: the tether's drag there at the pattern airspeed, the tether across the flight [N]
    tether_drag_N: float
    #: the peak thrust less the aircraft's drag and the winch's pull at the pattern airspeed [N]
    thrust_left_N: float
    #: the aircraft's weight [N]
    weight_N: float

    def wind_limit_ms(self, rules: ScalingRules, g: float) -> float:
        """The strongest mean wind whose gusts leave ``rules.circuit_gust_thrust_ratio`` of
        the tether's drag as thrust at the far corner (``ScalingRules.circuit_gust_*``) [m/s]."""
        spare = self.thrust_left_N - rules.circuit_gust_thrust_ratio * self.tether_drag_N
        return max(spare / gust_thrust_per_ms(self.weight_N / g, rules), 0.0)

    @property
    def height_loss_m(self) -> float:
        """The height the drag the thrust does not cover would cost across the base leg [m]."""
        return max(self.tether_drag_N - self.thrust_left_N, 0.0) / self.weight_N \
            * self.base_leg_m


def gust_thrust_per_ms(mass_kg: float, rules: ScalingRules) -> float:
    """The thrust the chapter's gusts take per m/s of mean wind: their airspeed
    (``circuit_gust_fraction`` of the wind) regained within one ``circuit_gust_period_s``
    [N s/m]."""
    return mass_kg * rules.circuit_gust_fraction / rules.circuit_gust_period_s


def flight_tension_N(s: Any, gs: GroundStationParams, weight_N: float) -> float:
    """The winch's tension set-point in flight: :func:`flight_tension_ref`, else the presets'
    10 % of ``weight_N`` [N]."""
    pull = flight_tension_ref(s, gs)
    return TENSION_REF_WEIGHTS * weight_N if pull is None else pull


def _circuit_shape(s: Any, gs: GroundStationParams, cycle: CycleSettings, v: float
                   ) -> tuple[float, float]:
    """The farthest corner of the circuit from the winch and its width (the base leg) [m]
    (the circuit of :func:`simulation.cycle.design.circuit`, with either controller's aim)."""
    radius = turn_radius(v, cycle.circuit.bank_limit_rad, s.g)
    aim_z = -gs.cg_height_on_slide_m + cycle.glide.aim_below_cradle_m
    far = width = 0.0
    for lead in (cycle.glide.aim_lead_m, cycle.glide.aim_lead_precise_m):
        pattern = pattern_geometry(radius, cycle.circuit.pattern_altitude_m,
                                   cycle.circuit.climb_angle_rad, cycle.glide.glide_angle_rad,
                                   cycle.station.catch_x_m - lead, aim_z)
        far = max(far, *(math.dist((w.x_m, w.y_m, w.z_m), (gs.winch_x_m, 0.0, 0.0))
                         for w in pattern.corners))
        width = max(width, *(abs(w.y_m) for w in pattern.corners))
    return far, width


def flight_tension_ref(s: Any, gs: GroundStationParams) -> float | None:
    """The winch's tension set-point in flight when ``ScalingRules.slide_hold_tension_fraction``
    of the slide's peak force caps it [N]; None: the presets' 10 % of the weight."""
    cap = s.rules.slide_hold_tension_fraction * gs.drum_peak_torque_Nm / gs.drum_radius_m
    return cap if cap < TENSION_REF_WEIGHTS * s.weight else None


def circuit_budget(s: Any, aircraft: AircraftParams, gs: GroundStationParams,
                    tether: TetherParams, climb: Any, cycle: CycleSettings, v: float
                    ) -> CircuitBudget:
    """The circuit's thrust budget; a :class:`DesignError` naming the numbers that would fix
    it when the circuit misses ``ScalingRules.circuit_height_loss_altitudes``.

    Lowering the circuit, which shortens its glide and so its down-wind leg, was tried and
    does not help: the 1.6 m wing at 17-19 kg/m^2 lowered to 15 m still crashed in 7-20 of
    20 flights, with less height to trade."""
    weight = aircraft.mass_kg * s.g
    drag_per_m = 0.25 * 0.5 * s.rho * tether.drag_coefficient * tether.diameter_m * v * v
    left = (aircraft.peak_thrust_N - weight * climb.cd / climb.cl
            - flight_tension_N(s, gs, weight))
    far, width = _circuit_shape(s, gs, cycle, v)
    budget = CircuitBudget(cycle.circuit.pattern_altitude_m, width, far, drag_per_m * far,
                           left, weight)
    limit = s.rules.circuit_height_loss_altitudes * budget.altitude_m
    if limit == 0.0 or budget.height_loss_m <= limit:
        return budget
    raise DesignError("design.peak_thrust_N", round(aircraft.peak_thrust_N, 3),
                      _cannot_fly_text(s, aircraft, climb, budget, limit))


def _cannot_fly_text(s: Any, aircraft: AircraftParams, climb: Any,
                     budget: CircuitBudget, limit_m: float) -> str:
    """Why the circuit cannot be flown, and the peak thrust (power) or circuit that would."""
    d = s.d
    # the thrust left at which the height lost across the base leg is the limit
    covered = budget.tether_drag_N - limit_m * budget.weight_N / budget.base_leg_m
    need = aircraft.peak_thrust_N + covered - budget.thrust_left_N
    disc = disc_area(aircraft.propeller_diameter_m)
    power = float(propeller_power(need, s.rules.power_speed_factor * climb.speed_ms, s.rho, disc,
                                  aircraft.propeller_efficiency))
    far_max = (budget.thrust_left_N + limit_m * budget.weight_N / budget.base_leg_m) \
        / (budget.tether_drag_N / budget.far_corner_m)
    return (f"at least {need:.3g} N to fly the circuit: at its far corner, "
            f"{budget.far_corner_m:.0f} m from the winch, the tether's drag at the pattern "
            f"airspeed is {budget.tether_drag_N:.3g} N and the thrust left after the aircraft's "
            f"drag and the winch's pull {budget.thrust_left_N:.3g} N; across the "
            f"{budget.base_leg_m:.0f} m base leg the difference would cost "
            f"{budget.height_loss_m:.0f} m of height, more than the {limit_m:.0f} m "
            f"(ScalingRules.circuit_height_loss_altitudes x the {budget.altitude_m:g} m "
            f"circuit); a peak on-board power of {power:.3g} W against the sized "
            f"{aircraft.propeller_power_W:.3g} W (Eq. 20.7: {d.onboard_power_W:.3g} W), or a "
            f"circuit whose far corner is at most {far_max:.0f} m")
