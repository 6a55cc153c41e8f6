"""What a sized design is, and the rules that make it a plant (:mod:`simulation.plant.scaling`).

:class:`DesignInputs`: a sized design as plain numbers (the sizing's output columns);
:class:`ScalingRules`: every scaling rule one field with its unit and reason (the module
docstring of :mod:`simulation.plant.scaling` and docs/simulation.md, "Sized designs");
:data:`DESIGN_LIMITS`; :class:`DesignError`, a design that cannot be flown.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, fields
from typing import Any

from simulation.errors import SimulationParameterError
from simulation.plant.aircraft import propeller_power

__all__ = ["DESIGN_LIMITS", "DesignError", "DesignInputs", "ScalingRules", "REF_AIRSPEED_MS"]

#: the heavy preset's pattern airspeed [m/s] (the LQR trim at C_L 0.6, Table 20.2's 2.54 kg):
#: the scale of a design's airspeeds
REF_AIRSPEED_MS = 14.77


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
                     "ground_power_W"):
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
    #: rails must stop it (the heavy preset's rails allow 1.07). At 1.1, a downdraft of 0.3
    #: m/s at a light wing's v* of 9.5 m/s (the chapter's zero-wind gusts are +/-1 m/s) kept
    #: the lift below the weight up to the rails' top speed: 25 retried take-offs in 20
    #: flights of a 17.7 m wing at 5.4 kg/m^2, one flight aborted after 8 retries; at 1.2, 6
    #: retries and none aborted (seed 6007; four other designs of 1.6-18.5 m: 21 retries
    #: against 9). Rails 20 % longer; the lift-off in still air is unchanged [-]
    abort_speed_factor: float = 1.2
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
    #: the winch's tension set-point in flight is at most this fraction of the slide's peak
    #: force (else the presets' 10 % of the weight): behind the rails both of the tether's
    #: runs pull the waiting slide back, and the tension loop overshoots its set-point by
    #: about 17 %; at 10 % of the weight a 2 kg/m^2 wing's slide (0.22 weights) was pulled
    #: past the rails' rear end in 3 of 20 approaches [-]
    slide_hold_tension_fraction: float = 0.35
    #: the catch's slide slows from this tension and stops at twice it, in weights
    #: (``CycleSettings.station.catch_soft_tension_weights``; well below the hold's 2.5, well
    #: above the approach's 0.02; at 0.5 a 1 m wing's short stiff line went from it to the
    #: hold's 2.5 within the slide's stopping distance) [-]
    catch_soft_tension_weights: float = 0.25
    #: pattern altitude: at least 25 m (the presets'), and this many spans [m], [-]
    pattern_altitude_min_m: float = 25.0
    pattern_altitude_spans: float = 1.5
    #: the circuit's thrust budget: at the circuit's far corner (its farthest point from the
    #: winch) the tether, across the flight, drags a quarter of 1/2 rho C_d d l V^2 at the
    #: pattern airspeed; what the thrust left after the aircraft's own drag and the winch's
    #: pull does not cover, flown across the base leg (the circuit's width), would cost
    #: ``(drag - thrust left) / weight x width`` of height. That height may be at most this
    #: many circuit altitudes; a design above it cannot fly the circuit and is refused before
    #: a flight. The aircraft slows and the drag falls with the square of its speed, so the
    #: height it really loses is a fraction of this measure; the limit is measured on 1-3 m
    #: wings (best controller, the chapter's disturbance, 0 and 6 m/s, 20 flights each, seed
    #: 2024; docs/simulation.md "Circuits and the tether's drag"): every design at 7.5
    #: altitudes or less (up to 188 m on a 25 m circuit) landed at least 17 of 20 (the 17 by
    #: tether breaks, not by the circuit), every one from 9.5 (237 m) up at most 17, most none
    #: (0: no budget) [-]
    circuit_height_loss_altitudes: float = 8.0
    #: the strongest mean wind a sized design is flown in, as a fraction of its pattern
    #: airspeed; a flight, campaign or study in a stronger one is refused before a flight.
    #: Measured at 6 m/s on 1.6, 5 and 10 m wings (best controller, the chapter's
    #: disturbance, 10 flights each; docs/simulation.md "Circuits and the tether's drag"):
    #: 0.62 and 0.65 of the airspeed landed 60 of 60 on two seeds, 0.69 30 of 30 on one
    #: and 17 of 20 (0 and 6 m/s) on another, 0.73 19 of 30, 0.78 9 of 30, 0.82 1-2 of 10
    #: per span; the presets fly 6 m/s at 0.41 and 0.59 of theirs. With the catch and the
    #: latch of issue 24 (20 flights each, seed 7001): 2-2.2 kg/m^2 wings of 3, 4.8 and 10 m
    #: landed 60 of 60 at 0.54 and 0.59 of their airspeed and 53 of 60 at 0.64 (stalls in
    #: the long climb into the wind); 3.3-3.5 kg/m^2 wings 40 of 40 at 0.56-0.62 [-]
    max_wind_fraction: float = 0.6
    #: the circuit's wind limit: in a mean wind w the chapter's gusts (``circuit_gust_fraction``
    #: of w, a new one every ``circuit_gust_period_s``) take that much airspeed away each
    #: period, and regaining it costs m a w / P of the thrust left at the far corner; what is
    #: left must still be this fraction of the tether's drag there. Measured at 3-6 m/s
    #: (best controller, 20 flights each, docs/simulation.md "Circuits and the tether's
    #: drag"): at 0.18 and below the designs crashed in the far turn in 2-10 of 20 flights
    #: (1 m at 12 and 12.5 kg/m^2, 1.2 m at 14, 1.4 m at 15, all landing 20 of 20 at 4.5 m/s),
    #: at 0.185-0.19 1.6 m at 16 kg/m^2 landed 58 of 60 (three seeds) and 19 of 20 at its
    #: 5.9 m/s limit at 0.19, 1.2 m at 13 19 of 20 and 1 m at 11 20 of 20; from 0.2 every
    #: design 20 of 20 [-]
    circuit_gust_thrust_ratio: float = 0.2
    #: the gusts the circuit's wind limit is sized for: the chapter's uniform disturbance,
    #: +/- this fraction of the mean wind, a new sample every period [-], [s]
    circuit_gust_fraction: float = 0.3
    circuit_gust_period_s: float = 2.0
    #: the better controllers' latch opens at this fraction of the still-air lift-off speed
    #: as airspeed (``CycleSettings.protection.release_airspeed_fraction``; the presets'
    #: 0.9), below the abort speed (``abort_speed_factor``): at 0.9 the 1.6 m wing at 2
    #: kg/m^2 (v* 5.8 m/s) lifted off in the chapter's +1 m/s gusts below v* and fell back
    #: onto the ground in 13 of 20 flights at 0 m/s, at 1.05 it landed 20 of 20 (the 10 m
    #: wing at 15 kg/m^2: 20 of 20 at 0.9, 0.95 and 1.1) [-]
    release_airspeed_fraction: float = 1.05
    #: ... and at most at this multiple of it in a head wind
    #: (``CycleSettings.protection.release_airspeed_cap``): uncapped, a head wind adds to the
    #: latch's airspeed, and an 18.3 m wing at 2.1 kg/m^2 (v* 5.9 m/s) in 4.8 m/s stayed
    #: latched lifting 3.5 times its weight, its slide short of the 10.1 m/s asked against
    #: the wing's drag: 2 of 10 flights aborted after 8 take-offs [-]
    release_airspeed_cap: float = 1.3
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
    launch_gust_fraction: float = 1.8 / REF_AIRSPEED_MS

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in ("guidance_time_exponent", "circuit_height_loss_altitudes"):
                continue
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0.0):
                raise SimulationParameterError(f"rules.{f.name}", value, "a finite number > 0")
        if not (math.isfinite(self.circuit_height_loss_altitudes)
                and 0.0 <= self.circuit_height_loss_altitudes <= 100.0):
            raise SimulationParameterError("rules.circuit_height_loss_altitudes",
                                           self.circuit_height_loss_altitudes,
                                           "within [0, 100] circuit altitudes (0: no budget)")
        if not 0.0 <= self.guidance_time_exponent <= 1.0:
            raise SimulationParameterError("rules.guidance_time_exponent",
                                           self.guidance_time_exponent, "within [0, 1]")
        for name in ("rails_friction_share",):
            if not getattr(self, name) <= 1.0:
                raise SimulationParameterError(f"rules.{name}", getattr(self, name), "<= 1")
        if not self.slide_hold_tension_fraction < 0.5:
            raise SimulationParameterError(
                "rules.slide_hold_tension_fraction", self.slide_hold_tension_fraction,
                "< 0.5 (both of the tether's runs pull on the slide)")
        if not self.stall_margin >= 1.0 or not self.abort_speed_factor >= 1.0:
            raise SimulationParameterError("rules.stall_margin / abort_speed_factor",
                                           (self.stall_margin, self.abort_speed_factor), ">= 1")
