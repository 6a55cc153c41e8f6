"""A simulated plant from a sized design: aircraft, propulsion, ground station and tether.

The sizing (Sect. 20.3, Eqs. 20.1-20.8, package ``sizing``) gives a design as plain numbers;
:func:`plant_for_design` turns them into the :class:`~simulation.plant.params.PlantParams`, the
:class:`~simulation.plant.airframe.Airframe` and the run and cycle settings the design flies
with. ``simulation`` does not import ``sizing``: the design arrives as floats
(:class:`DesignInputs`, whose field names are the sizing's output columns, so one row of
``python -m sizing sweep --format json`` is a valid input).

Every rule is one named field of :class:`ScalingRules` with its unit and reason; every sized
value can be overridden (``overrides=``). The rules, in short (docs/simulation.md, "Sized
designs"):

* **Aircraft.** The 1.68 m foam airframe scaled geometrically to the design's span ``b`` and
  aspect ratio: non-dimensional derivatives carried over; the lift slope and the roll damping by
  the Helmbold aspect-ratio factor (as :mod:`~simulation.plant.airframe` does from the
  Skyhunter), the pitch stiffness with them (12 % static margin kept); surface rate limits
  scaled with the Froude time ``sqrt(b / 1.68 m)``. Mass ``m + dm``; inertias by the presets'
  recipe at that size (:func:`simulation.plant.presets.scaled_inertias`). On the slide the
  aircraft sits at the pitch (take-off flaps, more if needed) at which its lift coefficient is
  the design's ``C_L``, so it lifts off at the design's ``v*`` (Eq. 20.3); a ``C_L`` the
  airframe cannot hold with ``stall_margin`` on the stall speed is an error.
* **Propulsion.** Two propellers of diameter ``c / 2`` (as Eq. 20.7 assumes). The peak thrust
  is ``thrust_margin`` times the steady climb at the climb-out angle the guidance flies, at the
  LQR's climb trim (drag of the airframe with take-off flaps, ``C_L`` 0.6); the peak power is
  Eq. (20.7) for that thrust at ``power_speed_factor`` times the climb speed. Eq. (20.6)'s
  steady-climb thrust at ``v_c`` is far lower; the ratio is reported.
* **Ground station.** The slide motor's peak force accelerates aircraft, slide and drum from
  rest to ``v*`` in exactly ``L`` against the rails' friction and the aircraft's drag (the
  integral of the motion, solved for the force); the drum turns at ``drum_speed_rad_s`` at
  ``v*``; slide mass, drum and winch inertias scale from Table 20.2 by stated rules; the rails
  hold ``L``, an acceleration on to ``abort_speed_factor v*`` for a take-off that does not lift
  off, and the loaded slide's full-torque stop from there (the brake supervisor's guarantee);
  their width scales with the span (0.4 m at 1.68 m).
* **Tether.** A braided UHMWPE line (``tether_*`` fields) whose diameter gives a breaking load
  of ``tether_break_weights`` aircraft weights; the tension limits of the cycle (the winch's
  hold, 2.5 weights) lie below it.
* **Pattern and guidance.** Turn radius from the airspeed (as for the presets); the lengths of
  the landing (final, look-aheads, go-around window, arm length) scale with the distance flown
  in one Froude time, ``s = (V / 14.8 m/s) sqrt(b / 1.68 m)`` against the heavy preset; the
  geometric ones (catch reach, go-around height and lateral limits, cradle height) with the
  span; the final's path-angle gain with the Froude time (the climb's and pattern's guidance
  gains are the presets'). The LQRs are designed for the scaled plant by the same numerical
  design as the presets'. The launch decision's gust limit scales with the pattern airspeed
  (``launch_gust_fraction``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field, fields
from typing import Any

from scipy.optimize import brentq

from simulation.control.guidance import GuidanceGains
from simulation.control.lqr import DEFAULT_STATE_SCALES
from simulation.errors import SimulationParameterError
from simulation.plant.aircraft import propeller_power
from simulation.plant.airframe import (
    FOAM_168,
    Airframe,
    airframe_coefficients,
    cl_max,
    drag_coefficient,
    helmbold_lift_slope,
    lift_coefficient,
)
from simulation.plant.params import (
    AircraftParams,
    EnvironmentParams,
    GroundStationParams,
    PlantParams,
    TetherParams,
)
from simulation.plant.presets import scaled_inertias
from simulation.settings import MAX_LAUNCH_GUST_LIMIT_MS, CycleSettings, RunSettings

__all__ = ["DesignInputs", "ScalingRules", "SizedDesign", "DesignError", "plant_for_design",
           "scaled_airframe", "DESIGN_LIMITS"]

#: the reference airframe's span [m] and the heavy preset's pattern airspeed [m/s] (the LQR
#: trim at C_L 0.6, Table 20.2's 2.54 kg): the scales of the cycle's lengths
_REF_SPAN_M = FOAM_168.span_m
_REF_AIRSPEED_MS = 14.77
#: the lengths of the landing in CycleSettings that scale with the Froude distance
_DYNAMIC_LENGTHS = ("final_distance_m", "glide_lookahead_m", "min_lookahead_m",
                    "min_lookahead_precise_m", "max_lookahead_precise_m", "go_around_window_m",
                    "go_around_last_m", "go_around_climb_m", "arm_length_m",
                    "approach_release_m")  # fmt: skip
#: ... and those that scale with the span (geometry of the aircraft and the rails). The glide's
#: aim below the cradle height stays the presets' 2 cm: it only makes the glide line cross the
#: cradle height, and scaled with the span (24 cm at 20 m) it moved the 20 m design's mean
#: touch-down 4 m short of the aim point on a 3.35-deg glide
_GEOMETRIC_LENGTHS = ("catch_reach_m", "go_around_dh_m", "go_around_y_m", "aim_lead_m",
                      "aim_lead_precise_m")  # fmt: skip
#: the guidance rates [1/s] of CycleSettings that scale with the inverse Froude time
_RATES = ("final_k_gamma", "chapter_final_k_gamma")

#: what a design may be: field -> (lowest, highest, unit); the sizing's ranges with room
DESIGN_LIMITS: dict[str, tuple[float, float, str]] = {
    "wingspan_m": (0.5, 40.0, "m"),
    "aspect_ratio": (4.0, 20.0, "-"),
    "wing_loading_kg_m2": (1.0, 40.0, "kg/m^2"),
    "lift_coefficient": (0.3, 1.6, "-"),
    "rail_length_m": (0.5, 100.0, "m"),
    "mass_kg": (0.2, 20000.0, "kg"),
    "added_mass_kg": (0.0, 20000.0, "kg"),
    "air_density_kg_m3": (0.3, 1.5, "kg/m^3"),
    "gravity_ms2": (1.0, 30.0, "m/s^2"),
}


class DesignError(SimulationParameterError):
    """A design that cannot be flown; the message names the cause."""


@dataclass(frozen=True)
class DesignInputs:
    """One sized design as plain numbers: the sizing's inputs and outputs (SI; the names are
    the sizing's output columns)."""

    #: wingspan d [m]
    wingspan_m: float
    #: aspect ratio AR [-]
    aspect_ratio: float
    #: wing loading w_l [kg/m^2]
    wing_loading_kg_m2: float
    #: lift coefficient C_L at take-off [-]
    lift_coefficient: float
    #: equivalent drag coefficient C_D,eq [-]
    drag_coefficient: float
    #: climb rate v_c [m/s]
    climb_rate_ms: float
    #: propeller efficiency eta [-]
    propeller_efficiency: float
    #: ground travel L to take-off speed [m]
    rail_length_m: float
    #: target height h [m]
    target_height_m: float
    #: viscous friction c_v of the linear motion system [kg/s]
    viscous_friction_kg_s: float
    #: aircraft mass without the take-off equipment m, Eq. (20.2) [kg]
    mass_kg: float
    #: added on-board mass dm, Eq. (20.8) [kg]
    added_mass_kg: float
    #: take-off speed v*, Eq. (20.3) with m + dm [m/s]
    takeoff_speed_ms: float
    #: peak ground power P_g, Eq. (20.4) [W]
    ground_power_W: float
    #: peak on-board power P_ob, Eq. (20.7) [W]
    onboard_power_W: float
    #: climb thrust F_T, Eq. (20.6) [N]
    thrust_N: float
    #: wing area A [m^2]
    wing_area_m2: float
    #: air density rho [kg/m^3]
    air_density_kg_m3: float = 1.2
    #: gravity g [m/s^2]
    gravity_ms2: float = 9.81

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            try:
                number = float(value) if not isinstance(value, bool | str) else math.nan
            except (TypeError, ValueError, OverflowError):
                number = math.nan
            if not math.isfinite(number):
                raise DesignError(f"design.{f.name}", value,
                                  "a finite number (an infeasible sizing has none)")
            object.__setattr__(self, f.name, number)
        for name, (lo, hi, unit) in DESIGN_LIMITS.items():
            value = getattr(self, name)
            if not lo <= value <= hi:
                raise DesignError(f"design.{name}", value, f"within [{lo:g}, {hi:g}] {unit}")
        for name in ("drag_coefficient", "climb_rate_ms", "takeoff_speed_ms", "wing_area_m2",
                     "air_density_kg_m3", "gravity_ms2", "thrust_N", "onboard_power_W",
                     "ground_power_W"):  # fmt: skip
            if not getattr(self, name) > 0.0:
                raise DesignError(f"design.{name}", getattr(self, name), "> 0")
        if not 0.0 < self.propeller_efficiency <= 1.0:
            raise DesignError("design.propeller_efficiency", self.propeller_efficiency,
                              "within (0, 1]")
        if self.viscous_friction_kg_s < 0.0 or self.target_height_m < 0.0:
            raise DesignError("design.viscous_friction_kg_s / target_height_m",
                              (self.viscous_friction_kg_s, self.target_height_m), ">= 0")
        area = self.wingspan_m**2 / self.aspect_ratio
        if abs(area - self.wing_area_m2) > 1e-6 * area:
            raise DesignError("design.wing_area_m2", self.wing_area_m2,
                              f"wingspan^2 / aspect ratio = {area:.6g} m^2")
        if abs(self.mass_kg - self.wing_loading_kg_m2 * area) > 1e-6 * self.mass_kg:
            raise DesignError("design.mass_kg", self.mass_kg,
                              f"wing loading x area = {self.wing_loading_kg_m2 * area:.6g} kg "
                              "(Eq. 20.2)")
        # the outputs the comparison uses must be this design's (Eqs. 20.3, 20.6, 20.7)
        m_all, rho, g = self.total_mass_kg, self.air_density_kg_m3, self.gravity_ms2
        v = math.sqrt(2.0 * m_all * g / (rho * area * self.lift_coefficient))
        thrust = m_all * g * (self.drag_coefficient / self.lift_coefficient
                              + self.climb_rate_ms / v)
        disc = 2.0 * math.pi * (self.chord_m / 4.0) ** 2
        power = float(propeller_power(thrust, v, rho, disc, self.propeller_efficiency))
        for name, value in (("takeoff_speed_ms", v), ("thrust_N", thrust),
                            ("onboard_power_W", power)):
            if abs(getattr(self, name) - value) > 1e-6 * value:
                raise DesignError(f"design.{name}", getattr(self, name),
                                  f"this design's own value, {value:.6g} (Eqs. 20.3, 20.6, "
                                  "20.7 of its inputs)")

    @classmethod
    def from_mapping(cls, row: dict[str, Any]) -> DesignInputs:
        """From a mapping with at least the fields (e.g. one sizing row; other keys ignored).
        A row the sizing marked infeasible is refused with that cause."""
        if not isinstance(row, dict):
            raise DesignError("design", type(row).__name__,
                              "one design: a mapping of the sizing's columns")
        if row.get("feasible") is False:
            raise DesignError("design", "infeasible",
                              "a feasible sizing: the added-mass fixed point has no solution "
                              "(each kilogram of batteries and motors needs more than a "
                              "kilogram more)")
        names = [f.name for f in fields(cls)]
        missing = [n for n in names if n not in row and
                   next(f for f in fields(cls) if f.name == n).default is dataclasses.MISSING]
        if missing:
            raise DesignError("design", sorted(missing)[0],
                              "present: a design needs the sizing's fields "
                              + ", ".join(n for n in names))
        return cls(**{n: row[n] for n in names if n in row})

    @property
    def total_mass_kg(self) -> float:
        """m + dm [kg]."""
        return self.mass_kg + self.added_mass_kg

    @property
    def chord_m(self) -> float:
        """c = d / AR [m]."""
        return self.wingspan_m / self.aspect_ratio


@dataclass(frozen=True)
class ScalingRules:
    """The rules that size a plant for a design; each can be overridden. Units in the names."""

    #: the lift-off speed v* is at least this multiple of the stall speed with the take-off
    #: flaps (the usual margin of a lift-off speed, e.g. CS-23's V_LOF >= 1.1 V_S) [-]
    stall_margin: float = 1.1
    #: peak thrust over the steady climb thrust at the climb trim and the climb-out angle:
    #: half for the climb, half for the acceleration from v* to the climb speed and for gusts
    #: (a 10 m design with 1.0 of it crashed in gusts; the presets have 2.9) [-]
    thrust_margin: float = 2.0
    #: the climb-out angle the guidance flies (the circuit's climb angle) [deg]
    climb_angle_deg: float = 7.0
    #: full thrust is available up to this multiple of the climb speed (sets the peak power by
    #: Eq. 20.7; the heavy preset's 600 W give its 16.6 N to about 1.2 x its climb speed) [-]
    power_speed_factor: float = 1.2
    #: slide-drum speed at v* (the heavy preset's: 13 m/s on a 0.1 m drum), which sets the
    #: drum radius r_2 = v* / omega: the same motor speed class at every size [rad/s]
    drum_speed_rad_s: float = 130.0
    #: slide mass of Table 20.2 (2 kg under 2.54 kg), scaled with the aircraft's mass to the
    #: power ``slide_mass_exponent`` (a cradle sized by the loads it carries: mass ~ load^(2/3)
    #: for a structure of similar shape at equal stress) [kg], [-]
    slide_mass_ref_kg: float = 2.0
    slide_mass_exponent: float = 2.0 / 3.0
    #: the drum's equivalent mass J_2 / r_2^2 as a fraction of the slide's (Table 20.2:
    #: 1 kg to 2 kg) [-]
    drum_mass_fraction: float = 0.5
    #: share of the design's viscous friction c_v on the rails; the rest is the drum's
    #: b_2 / r_2^2 (Table 20.2: 0.6 of 1.6 kg/s) [-]
    rails_friction_share: float = 0.375
    #: winch line mass J_1 / r_1^2 of Table 20.2 (8 kg under 2.54 kg), scaled like the slide
    #: (a drum that stores the tether and takes its pull) [kg]
    winch_line_mass_ref_kg: float = 8.0
    #: the winch's peak line acceleration over the slide's (Table 20.2: 275 over 40 m/s^2):
    #: latched to the slide, it must follow it inside the tether's slack [-]
    winch_accel_ratio: float = 7.0
    #: the winch's viscous friction as a fraction of its inertia (Table 20.2: 0.04 / 0.08) [1/s]
    winch_friction_per_inertia_s: float = 0.5
    #: a take-off that does not lift off may accelerate to this multiple of v* before the
    #: rails must stop it (the heavy preset's rails allow 1.07) [-]
    abort_speed_factor: float = 1.1
    #: rails' width per metre of span (Table 20.2: 0.4 m at 1.68 m) [-]
    rails_width_per_span: float = 0.4 / 1.68
    #: tether: breaking strength and modulus of a braided UHMWPE (Dyneema SK75) rope: the
    #: fibre's 3.5 GPa tenacity and 110 GPa modulus (DSM datasheet) reduced by a braid's
    #: strength and stiffness efficiency, and chosen so that they break at Table 20.2's 2 %
    #: [Pa], [Pa]; density of UHMWPE [kg/m^3]
    tether_strength_Pa: float = 1.1e9
    tether_modulus_Pa: float = 55e9
    tether_density_kg_m3: float = 975.0
    #: the tether breaks at this many aircraft weights (the winch's hold pays out at 2.5;
    #: Table 20.2's 2 mm line: 13 weights of the heavy aircraft) [-]
    tether_break_weights: float = 10.0
    #: line acceleration with which the winch takes up a slack tether in flight, (1 + G)
    #: T_ref / (J_1 / r_1^2): the heavy preset's (G = 20, T_ref 10 % of 24.9 N, 8 kg of line
    #: mass); the design's tension gain G follows from it. Accelerations are invariant under
    #: Froude scaling; the presets' G = 20 on a lighter winch (relative to the aircraft) takes
    #: the slack in 4 times faster and snapped a 10 m design's tether taut at lift-off [m/s^2]
    slack_takeup_accel_ms2: float = 21.0 * 0.1 * 2.54 * 9.81 / 8.0
    #: bank of the LQR's steady turn in the circuit: the heavy preset's (its scheduled LQR
    #: banks 1.73 rad per rad of its 0.2 rad heading-error limit: 66 % of the 30-deg bank the
    #: circuit is sized with); a design's heading-error limits are derived from it [rad]
    turn_bank_rad: float = 0.346
    #: the same for the chapter controller: its LQR on the heavy preset banks 5.46 rad per rad
    #: of its 0.1 rad limit (0.55 rad, past the circuit's 30-deg sizing bank), held just
    #: under that bank [rad]
    chapter_turn_bank_rad: float = 0.5
    #: the tether's slack on the slide before the take-off (Table 20.2's 0.1 m: the latched
    #: winch follows the slide within millimetres; a larger slack is taken up at lift-off
    #: with a larger relative speed, and 0.6 m snapped a 10 m design's tether to 4 weights)
    #: [m]
    takeoff_slack_m: float = 0.1
    #: after lift-off the LQR's airspeed reference climbs from the lift-off speed to the climb
    #: trim's at this acceleration, along the level trims (the design lifts off at C_L 1.0
    #: and climbs at 0.6, 29 % faster; asked for the climb trim at once, the LQR lowered the
    #: angle of attack to it and a downdraft then put the aircraft back on the ground)
    #: [g]
    liftoff_speed_ramp_g: float = 0.1
    #: the climb's and pattern's guidance rates (k_gamma, pitch-rate limit, k_beta) scale with
    #: the Froude time to this power, its heading filter's time constant likewise. 0: the
    #: presets' values: scaled (1), a 10 m design pitched up at 0.12 rad/s after lift-off and
    #: a downdraft put it back on the ground in 1 of 12 flights at 6 m/s (none of 12 with
    #: 0); the final's k_gamma does scale (unscaled, the 20 m design flared too hard and
    #: touched down at 2.7-4 m/s in 4 of 16 flights) [-]
    guidance_time_exponent: float = 0.0
    #: along that ramp the propellers run at this fraction of their peak thrust (take-off
    #: power): at the level trims' thrust a 1.68 m design lifted off in an updraft, could not
    #: climb when it decayed and touched the ground in 6 of 10 flights at 0 m/s (none of 30
    #: at 0-6 m/s with full thrust) [-]
    liftoff_thrust_fraction: float = 1.0
    #: pattern altitude: at least 25 m (the presets'), and this many spans [m], [-]
    pattern_altitude_min_m: float = 25.0
    pattern_altitude_spans: float = 1.5
    #: the glide of the approach is the presets' 4.5 deg, or shallower so that its still-air
    #: sink rate at the pattern airspeed stays below this fraction of the crash limit (the
    #: heavy preset's 4.5 deg at 14.8 m/s: 1.16 m/s, 58 % of 2 m/s; the Table 20.1 designs
    #: fly 20.6 m/s, and 4.5 deg sank at 1.9 m/s, a gust away from a crash) [-]
    max_glide_sink_fraction: float = 0.6
    #: the launch decision (``CycleSettings.launch_gust_limit_ms``) as a fraction of the
    #: pattern airspeed: the presets' 1.8 m/s at the heavy preset's 14.77 m/s. A gust acts
    #: on the angle of attack as w / V and on the margin over the stall speed as u / V, so a
    #: faster design tolerates proportionally larger gusts: Table 20.1's designs (20.6 m/s:
    #: 2.5 m/s) launched in MIL-F-8785C moderate turbulence with no launch decision landed
    #: 29 of 30 flights and aborted one, no failure (docs/simulation.md, "Turbulence"); the
    #: presets at 1.8 m/s stalled or crashed in a third of theirs [-]
    launch_gust_fraction: float = 1.8 / _REF_AIRSPEED_MS

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "guidance_time_exponent":
                continue
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0.0):
                raise SimulationParameterError(f"rules.{f.name}", value, "a finite number > 0")
        if not 0.0 <= self.guidance_time_exponent <= 1.0:
            raise SimulationParameterError("rules.guidance_time_exponent",
                                           self.guidance_time_exponent, "within [0, 1]")
        for name in ("rails_friction_share",):
            if not getattr(self, name) <= 1.0:
                raise SimulationParameterError(f"rules.{name}", getattr(self, name), "<= 1")
        if not self.stall_margin >= 1.0 or not self.abort_speed_factor >= 1.0:
            raise SimulationParameterError("rules.stall_margin / abort_speed_factor",
                                           (self.stall_margin, self.abort_speed_factor), ">= 1")


@dataclass(frozen=True)
class SizedDesign:
    """A design made a plant: what :func:`simulation.run.run_takeoff` and
    :func:`simulation.cycle.run_flight` fly, and the figures it was sized with."""

    design: DesignInputs
    plant: PlantParams
    airframe: Airframe
    #: settings of the run (ground-station design, guidance gains, first climb way point)
    run_settings: Any
    #: settings of the cycle (pattern, landing, go-around), scaled
    cycle_settings: Any
    #: sized quantities and their analytic counterparts, by group, for reports
    report: dict[str, dict[str, float]] = field(default_factory=dict)
    rules: ScalingRules = field(default_factory=ScalingRules)


def scaled_airframe(span_m: float, aspect_ratio: float, base: Airframe = FOAM_168) -> Airframe:
    """``base`` scaled geometrically to ``span_m`` and ``aspect_ratio``.

    Non-dimensional derivatives carried over, except the lift slope and the roll damping
    (proportional to it), which follow the Helmbold/DATCOM aspect-ratio factor, and the pitch
    stiffness, which keeps the base's static margin; surface rate limits scale with the
    inverse Froude time ``sqrt(base span / span)`` (a geometrically similar actuator moving
    through the same angles in the aircraft's own time).
    """
    factor = helmbold_lift_slope(aspect_ratio) / helmbold_lift_slope(base.aspect_ratio)
    froude = math.sqrt(base.span_m / span_m)
    cl_alpha = base.CL_alpha * factor
    return dataclasses.replace(
        base, span_m=float(span_m), aspect_ratio=float(aspect_ratio),
        CL_alpha=cl_alpha, Cl_p=base.Cl_p * factor, Cm_alpha=-base.static_margin * cl_alpha,
        aileron_rate_max_rad_s=base.aileron_rate_max_rad_s * froude,
        elevator_rate_max_rad_s=base.elevator_rate_max_rad_s * froude,
        rudder_rate_max_rad_s=base.rudder_rate_max_rad_s * froude,
        flaps_rate_max_rad_s=base.flaps_rate_max_rad_s * froude,
    )  # fmt: skip


def _takeoff_configuration(airframe: Airframe, cl_design: float,
                           stall_margin: float) -> tuple[float, float]:
    """``(flaps, slide pitch)`` [rad] at which the airframe on the slide has the lift
    coefficient ``cl_design``: the airframe's take-off flaps, more in whole degrees up to the
    flap limit if the stall margin needs them."""
    coeffs = airframe_coefficients(airframe)
    flaps_options = [airframe.takeoff_flaps_rad]
    deg = math.ceil(math.degrees(airframe.takeoff_flaps_rad)) + 1
    while math.radians(deg) <= airframe.flaps_max_rad + 1e-12:
        flaps_options.append(math.radians(deg))
        deg += 1
    best = None
    for flaps in flaps_options:
        clmax, alpha_max = cl_max(airframe, flaps)
        best = (flaps, clmax)
        if cl_design * stall_margin**2 > clmax:
            continue
        lo = math.radians(-4.0)
        if lift_coefficient(lo, flaps, 0.0, coeffs) > cl_design:
            raise DesignError(
                "design.lift_coefficient", cl_design,
                f"at least {lift_coefficient(lo, flaps, 0.0, coeffs):.2f}: the airframe on "
                "the slide at -4 deg of pitch with its take-off flaps lifts more")
        pitch = brentq(lambda a, f=flaps: lift_coefficient(a, f, 0.0, coeffs) - cl_design,
                       lo, alpha_max, xtol=1e-12)
        return flaps, pitch
    flaps, clmax = best
    raise DesignError(
        "design.lift_coefficient", cl_design,
        f"at most {math.floor(clmax / stall_margin**2 * 1000) / 1000:.3f}: the airframe's "
        f"C_Lmax with "
        f"{math.degrees(flaps):.0f} deg of flaps is {clmax:.2f}, and lift-off needs "
        f"{stall_margin:g} x the stall speed")


def _travel_to_speed(force_N: float, speed_ms: float, mass_kg: float, friction_kg_s: float,
                     drag_N_per_ms2: float) -> float:
    """Distance [m] to accelerate ``mass_kg`` from rest to ``speed_ms`` with a constant force
    against viscous friction ``c v`` and quadratic drag ``k v^2``: the integral of
    ``m v dv / (F - c v - k v^2)`` in closed form (partial fractions over the roots of the
    denominator); ``inf`` when the force cannot reach the speed."""
    f, c, k, v = force_N, friction_kg_s, drag_N_per_ms2, speed_ms
    if f - c * v - k * v * v <= 0.0:
        return math.inf
    if k > 0.0:
        root = math.sqrt(c * c + 4.0 * k * f)
        a = 2.0 * f / (c + root)  # the speed where the force is used up (> v); no cancellation
        b = -(c + root) / (2.0 * k)  # < 0
        return -(mass_kg / k) * (a * math.log1p(-v / a) - b * math.log1p(-v / b)) / (a - b)
    if c > 0.0:
        return mass_kg * (-v / c - f / (c * c) * math.log1p(-c * v / f))
    return mass_kg * v * v / (2.0 * f)


def _lengths(settings: Any, names: tuple[str, ...], scale: float) -> dict[str, float]:
    return {n: getattr(settings, n) * scale for n in names}


def plant_for_design(design: DesignInputs | dict[str, Any], rules: ScalingRules | None = None,
                     overrides: dict[str, dict[str, Any]] | None = None) -> SizedDesign:
    """The plant, airframe and settings a sized design flies with (rules: module docstring).

    ``design``: a :class:`DesignInputs` or a mapping (one sizing row). ``overrides``: sized
    values to replace, by group: ``{"aircraft": {...AircraftParams fields}, "airframe": {...},
    "ground_station": {...}, "tether": {...}, "run": {...RunSettings}, "cycle":
    {...CycleSettings}}``. An override replaces the sized value as given; what was sized from
    it is not sized again (a heavier aircraft keeps the design's slide motor and lifts off
    later), except that the winch follows overridden rails, the take-off step runs to the
    overridden rails' end and a slide motor that then cannot reach v* on them is an error.
    Raises :class:`DesignError` naming the cause when the design cannot be flown (its C_L
    beyond the airframe's, a friction the slide cannot beat, ...).
    """
    d = design if isinstance(design, DesignInputs) else DesignInputs.from_mapping(design)
    rules = rules or ScalingRules()
    overrides = {k: dict(v) if isinstance(v, dict) else v
                 for k, v in (overrides or {}).items()}
    if not all(isinstance(v, dict) for v in overrides.values()):
        raise SimulationParameterError("overrides", overrides,
                                       "groups of field values: {group: {field: value}}")
    unknown = set(overrides) - {"aircraft", "airframe", "ground_station", "tether", "run",
                                "cycle"}
    if unknown:
        raise SimulationParameterError("overrides", sorted(unknown)[0],
                                       "one of aircraft, airframe, ground_station, tether, run, "
                                       "cycle")
    env = EnvironmentParams(air_density_kg_m3=d.air_density_kg_m3, gravity_m_s2=d.gravity_ms2)
    rho, g = env.air_density_kg_m3, env.gravity_m_s2
    mass = d.total_mass_kg
    weight = mass * g
    span_scale = d.wingspan_m / _REF_SPAN_M
    froude_time = math.sqrt(span_scale)

    # ---- airframe and take-off configuration
    airframe = scaled_airframe(d.wingspan_m, d.aspect_ratio)
    flaps, pitch = _takeoff_configuration(airframe, d.lift_coefficient, rules.stall_margin)
    airframe = dataclasses.replace(airframe, takeoff_flaps_rad=flaps, slide_pitch_rad=pitch)
    airframe = _apply(airframe, overrides.pop("airframe", {}), "airframe")
    coeffs = airframe_coefficients(airframe)
    cl_slide = float(lift_coefficient(airframe.slide_pitch_rad, airframe.takeoff_flaps_rad, 0.0,
                                      coeffs))
    cd_slide = float(drag_coefficient(airframe.slide_pitch_rad, airframe.takeoff_flaps_rad,
                                      coeffs))
    area = airframe.area_m2
    v_star = math.sqrt(2.0 * weight / (rho * area * cl_slide))

    # ---- propulsion: two propellers of c / 2, thrust for the climb the guidance flies
    cl_climb = RunSettings().climb_lift_coefficient
    v_climb = math.sqrt(2.0 * weight / (rho * area * cl_climb))
    alpha_climb = brentq(lambda a: lift_coefficient(a, flaps, 0.0, coeffs) - cl_climb,
                         math.radians(-10.0), math.radians(12.0))
    cd_climb = float(drag_coefficient(alpha_climb, flaps, coeffs))
    climb_thrust = weight * (math.sin(math.radians(rules.climb_angle_deg)) + cd_climb / cl_climb)
    peak_thrust = rules.thrust_margin * climb_thrust
    prop_d = 0.5 * d.chord_m
    disc = 2.0 * math.pi * 0.25 * prop_d**2
    peak_power = float(propeller_power(peak_thrust, rules.power_speed_factor * v_climb, rho,
                                       disc, d.propeller_efficiency))
    jxx, jyy, jzz = scaled_inertias(mass, span_scale)
    aircraft = AircraftParams(
        name=f"design {d.wingspan_m:g} m",
        mass_kg=mass, inertia_xx_kgm2=jxx, inertia_yy_kgm2=jyy, inertia_zz_kgm2=jzz,
        inertia_xz_kgm2=0.0, propeller_power_W=peak_power, peak_thrust_N=peak_thrust,
        propeller_efficiency=d.propeller_efficiency, propeller_diameter_m=prop_d,
        propeller_count=2,
        inertia_source=f"Roskam radii of gyration at span {d.wingspan_m:g} m (airframe mass "
        "scaled with the wing area) + CG box; see presets.py")
    aircraft = _apply(aircraft, overrides.pop("aircraft", {}), "aircraft")

    # ---- ground station
    slide_mass = rules.slide_mass_ref_kg * (mass / 2.54) ** rules.slide_mass_exponent
    r2 = v_star / rules.drum_speed_rad_s
    drum_mass = rules.drum_mass_fraction * slide_mass
    c_rails = rules.rails_friction_share * d.viscous_friction_kg_s
    c_drum = d.viscous_friction_kg_s - c_rails
    m_loaded = aircraft.mass_kg + slide_mass + drum_mass
    drag_k = 0.5 * rho * cd_slide * area
    friction = c_rails + c_drum
    L = d.rail_length_m

    def travel(force: float, speed: float) -> float:
        return _travel_to_speed(force, speed, m_loaded, friction, drag_k)

    resist = friction * v_star + drag_k * v_star**2
    f_lo = resist * (1.0 + 1e-9) + 1e-9
    f_hi = max(10.0 * m_loaded * v_star**2 / (2.0 * L) + 2.0 * resist, 1.0)
    for _ in range(200):  # travel falls with the force: widen until it is inside L
        if travel(f_hi, v_star) < L:
            break
        f_hi *= 2.0
    try:
        force = brentq(lambda f: travel(f, v_star) - L, f_lo, f_hi, xtol=1e-10, rtol=1e-12)
    except (ValueError, ArithmeticError):
        raise DesignError("design.viscous_friction_kg_s", d.viscous_friction_kg_s,
                          "a friction the slide motor can accelerate against: no force "
                          f"reaches v* = {v_star:.3g} m/s in L = {L:.3g} m") from None
    v_abort = rules.abort_speed_factor * v_star
    x_abort = travel(force, v_abort)
    if not math.isfinite(x_abort):
        raise DesignError("design.viscous_friction_kg_s", d.viscous_friction_kg_s,
                          f"a friction that lets the slide motor sized for L accelerate on to "
                          f"{rules.abort_speed_factor:g} v* (the rails must stop a take-off "
                          "that does not lift off from there)")
    a_brake_loaded = force / m_loaded  # the brake supervisor's (resistances neglected)
    dt = RunSettings().dt_s
    stop_loaded = v_abort**2 / (2.0 * a_brake_loaded) + v_abort * dt
    brake_margin = 0.15 * span_scale
    brake_limit = x_abort + stop_loaded  # from the rear end
    rails_length = brake_limit + brake_margin
    r1 = r2
    m_w = rules.winch_line_mass_ref_kg * (mass / 2.54) ** rules.slide_mass_exponent
    j1 = m_w * r1 * r1
    a_slide = force / m_loaded
    winch_torque = rules.winch_accel_ratio * a_slide * m_w * r1
    cradle_h = 0.15 * span_scale
    gs = GroundStationParams(
        winch_radius_m=r1, drum_radius_m=r2, winch_inertia_kgm2=j1,
        drum_inertia_kgm2=drum_mass * r2 * r2,
        winch_friction_Nms=rules.winch_friction_per_inertia_s * j1,
        drum_friction_Nms=c_drum * r2 * r2, slide_mass_kg=slide_mass,
        rails_friction_kg_s=c_rails, winch_peak_torque_Nm=winch_torque,
        drum_peak_torque_Nm=force * r2, rails_length_m=rails_length,
        rails_width_m=rules.rails_width_per_span * d.wingspan_m,
        winch_x_m=-0.5 * rails_length - 0.5 * span_scale, cg_height_on_slide_m=cradle_h,
    )  # fmt: skip
    gs_changes = overrides.pop("ground_station", {})
    if "rails_length_m" in gs_changes and "winch_x_m" not in gs_changes:
        rails = gs_changes["rails_length_m"]  # the winch stays its distance behind the rails
        if isinstance(rails, int | float):
            gs_changes["winch_x_m"] = gs.winch_x_m + 0.5 * (gs.rails_length_m - rails)
    gs = _apply(gs, gs_changes, "ground_station")
    # the take-off step runs to the brake limit less a margin; with overridden values the
    # slide motor must still reach v* on the rails, with the aircraft on the slide
    takeoff_travel = gs.rails_length_m - 2.0 * brake_margin
    m_moving = aircraft.mass_kg + gs.slide_mass_kg + gs.drum_inertia_kgm2 / gs.drum_radius_m**2
    c_moving = gs.rails_friction_kg_s + gs.drum_friction_Nms / gs.drum_radius_m**2
    reach = _travel_to_speed(gs.drum_peak_torque_Nm / gs.drum_radius_m, v_star, m_moving,
                             c_moving, drag_k)
    if not (takeoff_travel > 0.0 and reach <= takeoff_travel):
        need = f"{reach:.3g} m" if math.isfinite(reach) else "more force than it has"
        raise DesignError(
            "ground_station.drum_peak_torque_Nm", gs.drum_peak_torque_Nm,
            f"a slide motor that reaches v* = {v_star:.3g} m/s on the rails: with the aircraft "
            f"on the slide it needs {need}, and the take-off step runs "
            f"{max(takeoff_travel, 0.0):.3g} m (rails {gs.rails_length_m:.3g} m)")

    # ---- tether
    break_N = rules.tether_break_weights * weight
    t_area = break_N / rules.tether_strength_Pa
    tether = TetherParams(
        youngs_modulus_Pa=rules.tether_modulus_Pa,
        diameter_m=math.sqrt(4.0 * t_area / math.pi), density_kg_m3=rules.tether_density_kg_m3,
        breaking_elongation=rules.tether_strength_Pa / rules.tether_modulus_Pa,
    )  # fmt: skip
    tether = _apply(tether, overrides.pop("tether", {}), "tether")
    plant = PlantParams(aircraft=aircraft, ground_station=gs, tether=tether, environment=env)

    # ---- pattern, landing and guidance
    v_pattern = math.sqrt(2.0 * aircraft.mass_kg * g / (rho * airframe.area_m2 * cl_climb))
    s_dyn = (v_pattern / _REF_AIRSPEED_MS) * froude_time
    base_cycle = CycleSettings()
    altitude = max(rules.pattern_altitude_min_m, rules.pattern_altitude_spans * d.wingspan_m)
    v_land = v_pattern  # at zero wind, the touch-down over the ground
    m_catch = aircraft.mass_kg + gs.slide_mass_kg + gs.drum_inertia_kgm2 / r2**2 + j1 / r1**2
    v_after = aircraft.mass_kg * v_land / m_catch  # momentum shared at the capture
    stop_after = v_after**2 / (2.0 * gs.drum_peak_torque_Nm / r2 / m_loaded)
    catch_x = min(base_cycle.catch_x_m * span_scale,
                  gs.front_end_x_m - brake_margin - 1.5 * stop_after)
    sink_cap = rules.max_glide_sink_fraction * base_cycle.max_sink_rate_ms
    glide = min(base_cycle.glide_angle_rad, math.asin(min(1.0, sink_cap / v_pattern)))
    cycle_values: dict[str, Any] = {
        "glide_angle_rad": glide,
        **_lengths(base_cycle, _DYNAMIC_LENGTHS, s_dyn),
        **_lengths(base_cycle, _GEOMETRIC_LENGTHS, span_scale),
        **{n: getattr(base_cycle, n) / froude_time for n in _RATES},
        "pattern_altitude_m": altitude, "catch_x_m": catch_x,
        "launch_gust_limit_ms": min(MAX_LAUNCH_GUST_LIMIT_MS,
                                    rules.launch_gust_fraction * v_pattern),
        "turn_bank_rad": rules.turn_bank_rad, "chapter_turn_bank_rad": rules.chapter_turn_bank_rad,
        "winch_hold_brake": True,
        "winch_tension_gain": max(1.0, rules.slack_takeup_accel_ms2 * m_w / (0.1 * weight)
                                  - 1.0),
    }
    # the LQRs' Bryson scales: velocities with the airspeed, rates with the Froude time,
    # angles unchanged; positions with the span (and time)
    v_ratio = v_pattern / _REF_AIRSPEED_MS

    def bryson(scales: tuple[float, ...]) -> tuple[float, ...]:
        return (*(v * v_ratio for v in scales[:3]), *scales[3:6],
                *(r / froude_time for r in scales[6:9]))

    cycle_values.update(
        schedule_state_scales=bryson(base_cycle.schedule_state_scales),
        chapter_state_scales=bryson(base_cycle.chapter_state_scales),
        final_position_scales=(base_cycle.final_position_scales[0] * span_scale,
                               base_cycle.final_position_scales[1] * span_scale * froude_time),
        final_max_offset_m=base_cycle.final_max_offset_m * span_scale,
        final_integral_limit_m_s=base_cycle.final_integral_limit_m_s * span_scale
        * froude_time,
    )
    cycle = dataclasses.replace(base_cycle, **cycle_values)
    cycle = _apply(cycle, overrides.pop("cycle", {}), "cycle")
    base_gains = GuidanceGains()
    tg = froude_time ** rules.guidance_time_exponent
    gains = dataclasses.replace(
        base_gains, k_gamma=base_gains.k_gamma / tg,
        max_pitch_rate_rad_s=base_gains.max_pitch_rate_rad_s / tg,
        heading_filter_s=base_gains.heading_filter_s * tg,
        k_beta=base_gains.k_beta / tg)  # fmt: skip
    climb_alt = altitude * 30.0 / 25.0
    # the cradle's latch opens at the stall margin over the stall speed with the take-off
    # flaps: an updraft cannot lift the aircraft off closer to the stall than its design does
    v_stall_to = math.sqrt(2.0 * weight / (rho * area * cl_max(airframe,
                                                              airframe.takeoff_flaps_rad)[0]))
    latch = rules.stall_margin * v_stall_to / v_star
    run = RunSettings(
        takeoff_travel_m=takeoff_travel, brake_margin_m=brake_margin,
        initial_slack_m=rules.takeoff_slack_m, guidance=gains,
        lqr_state_scales=bryson(DEFAULT_STATE_SCALES),
        liftoff_speed_ramp_ms2=rules.liftoff_speed_ramp_g * g, slide_loop_with_aircraft=True,
        release_speed_fraction=min(0.95, max(0.6, latch)),
        liftoff_thrust_fraction=rules.liftoff_thrust_fraction,
        climb_waypoint_m=(climb_alt * 250.0 / 30.0, -climb_alt))  # fmt: skip
    run = _apply(run, overrides.pop("run", {}), "run")

    report = {
        "aircraft": {
            "wingspan_m": airframe.span_m, "aspect_ratio": airframe.aspect_ratio,
            "wing_area_m2": airframe.area_m2, "chord_m": airframe.chord_m,
            "mass_kg": aircraft.mass_kg, "inertia_xx_kgm2": aircraft.inertia_xx_kgm2,
            "inertia_yy_kgm2": aircraft.inertia_yy_kgm2,
            "inertia_zz_kgm2": aircraft.inertia_zz_kgm2,
            "lift_slope_per_rad": airframe.CL_alpha,
            "takeoff_flaps_deg": math.degrees(airframe.takeoff_flaps_rad),
            "slide_pitch_deg": math.degrees(airframe.slide_pitch_rad),
            "slide_lift_coefficient": cl_slide,
            "stall_speed_takeoff_flaps_ms": v_stall_to,
            "liftoff_speed_ms": v_star, "design_takeoff_speed_ms": d.takeoff_speed_ms,
            "pattern_airspeed_ms": v_pattern,
            "surface_rate_limit_rad_s": airframe.aileron_rate_max_rad_s,
        },
        "propulsion": {
            "propellers": 2.0, "propeller_diameter_m": aircraft.propeller_diameter_m,
            "peak_thrust_N": aircraft.peak_thrust_N,
            "peak_power_W": aircraft.propeller_power_W,
            "steady_climb_thrust_N": climb_thrust, "climb_speed_ms": v_climb,
            "eq20_6_thrust_N": d.thrust_N, "eq20_7_onboard_power_W": d.onboard_power_W,
            "peak_thrust_over_eq20_6": aircraft.peak_thrust_N / d.thrust_N,
            "peak_power_over_eq20_7": aircraft.propeller_power_W / d.onboard_power_W,
            "thrust_to_weight": aircraft.peak_thrust_N / weight,
        },
        "ground_station": {
            "rails_length_m": gs.rails_length_m, "rails_width_m": gs.rails_width_m,
            "design_travel_m": L, "abort_travel_m": x_abort,
            "slide_mass_kg": gs.slide_mass_kg, "drum_radius_m": gs.drum_radius_m,
            "drum_inertia_kgm2": gs.drum_inertia_kgm2,
            "slide_peak_force_N": gs.drum_peak_torque_Nm / gs.drum_radius_m,
            "slide_peak_torque_Nm": gs.drum_peak_torque_Nm,
            "slide_motor_peak_power_W": gs.drum_peak_torque_Nm / gs.drum_radius_m * v_star,
            "eq20_4_ground_power_W": d.ground_power_W,
            "slide_motor_power_over_eq20_4": gs.drum_peak_torque_Nm / gs.drum_radius_m
            * v_star / d.ground_power_W,
            "winch_radius_m": gs.winch_radius_m, "winch_inertia_kgm2": gs.winch_inertia_kgm2,
            "winch_peak_torque_Nm": gs.winch_peak_torque_Nm,
            "winch_peak_line_force_N": gs.winch_peak_torque_Nm / gs.winch_radius_m,
            "rails_friction_kg_s": gs.rails_friction_kg_s,
            "drum_friction_Nms": gs.drum_friction_Nms,
            "catch_x_m": cycle.catch_x_m,
        },
        "tether": {
            "diameter_m": tether.diameter_m, "youngs_modulus_Pa": tether.youngs_modulus_Pa,
            "breaking_tension_N": tether.breaking_tension_N,
            "breaking_elongation": tether.breaking_elongation,
            "mass_per_length_kg_m": tether.mass_per_length_kg_m,
            "hold_release_tension_N": cycle.hold_max_tension_weights * weight,
        },
        "pattern": {
            "pattern_altitude_m": cycle.pattern_altitude_m, "length_scale": s_dyn,
            "span_scale": span_scale, "froude_time_scale": froude_time,
            "final_distance_m": cycle.final_distance_m,
            "winch_tension_gain": cycle.winch_tension_gain,
            "glide_angle_deg": math.degrees(cycle.glide_angle_rad),
            "launch_gust_limit_ms": cycle.launch_gust_limit_ms,
        },
    }
    return SizedDesign(d, plant, airframe, run, cycle, report, rules)


def _apply(obj: Any, changes: dict[str, Any], group: str) -> Any:
    """``obj`` with the caller's overrides of ``group`` (unknown fields named in the error)."""
    if not changes:
        return obj
    names = {f.name for f in fields(obj)}
    for key in changes:
        if key not in names:
            raise SimulationParameterError(f"overrides.{group}", key,
                                           "a field of " + type(obj).__name__)
    try:
        return dataclasses.replace(obj, **changes)
    except TypeError as exc:
        raise SimulationParameterError(f"overrides.{group}", changes, str(exc)) from None
