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
from simulation.plant.circuit_budget import (
    CircuitBudget,
    circuit_budget,
    disc_area,
    flight_tension_N,
    flight_tension_ref,
    gust_thrust_per_ms,
)
from simulation.plant.design_rules import (  # re-exported: the types of a sized design
    DESIGN_LIMITS,
    REF_AIRSPEED_MS,
    DesignError,
    DesignInputs,
    ScalingRules,
)
from simulation.plant.params import (
    AircraftParams,
    EnvironmentParams,
    GroundStationParams,
    PlantParams,
    TetherParams,
)
from simulation.plant.presets import scaled_inertias
from simulation.settings import FLAT_NAMES, MAX_LAUNCH_GUST_LIMIT_MS, CycleSettings, RunSettings

__all__ = ["DesignInputs", "ScalingRules", "SizedDesign", "DesignError", "plant_for_design",
           "scaled_airframe", "DESIGN_LIMITS"]

#: the reference airframe's span [m] and the heavy preset's pattern airspeed [m/s] (the LQR
#: trim at C_L 0.6, Table 20.2's 2.54 kg): the scales of the cycle's lengths
_REF_SPAN_M = FOAM_168.span_m
_REF_AIRSPEED_MS = REF_AIRSPEED_MS
#: the lengths of the landing in CycleSettings that scale with the Froude distance
_DYNAMIC_LENGTHS = ("final_distance_m", "glide_lookahead_m", "min_lookahead_m",
                    "min_lookahead_precise_m", "max_lookahead_precise_m", "go_around_window_m",
                    "go_around_last_m", "go_around_climb_m", "arm_length_m",
                    "approach_release_m")
#: ... and those that scale with the span (geometry of the aircraft and the rails). The glide's
#: aim below the cradle height stays the presets' 2 cm: it only makes the glide line cross the
#: cradle height, and scaled with the span (24 cm at 20 m) it moved the 20 m design's mean
#: touch-down 4 m short of the aim point on a 3.35-deg glide
_GEOMETRIC_LENGTHS = ("catch_reach_m", "go_around_dh_m", "go_around_y_m", "aim_lead_m",
                      "aim_lead_precise_m")
#: the guidance rates [1/s] of CycleSettings that scale with the inverse Froude time
_RATES = ("final_k_gamma", "chapter_final_k_gamma")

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

    @property
    def max_wind_ms(self) -> float:
        """The strongest mean wind the design is flown in (``ScalingRules.max_wind_fraction``
        of its pattern airspeed) [m/s]."""
        return self.report["pattern"]["max_wind_ms"]

    def _gust_thrust_needed(self, wind_ms: float) -> float:
        """The peak thrust whose far-corner margin meets the circuit's wind limit at
        ``wind_ms`` (``ScalingRules.circuit_gust_*``) [N]."""
        rules, pattern = self.rules, self.report["pattern"]
        need = (rules.circuit_gust_thrust_ratio * pattern["far_corner_tether_drag_N"]
                + gust_thrust_per_ms(self.plant.aircraft.mass_kg, rules) * wind_ms)
        return self.report["propulsion"]["peak_thrust_N"] + need - pattern["thrust_left_N"]

    def check_winds(self, winds_ms, name: str = "wind") -> None:
        """Refuse a mean wind above :attr:`max_wind_ms`, naming it and the limit."""
        limit, pattern = self.max_wind_ms, self.report["pattern"]
        for wind in winds_ms:
            if float(wind) <= limit:
                continue
            if limit < pattern["airspeed_wind_limit_ms"]:
                why = ("in a stronger wind the chapter's gusts "
                       f"({self.rules.circuit_gust_fraction:g} of the wind) leave less than "
                       f"{self.rules.circuit_gust_thrust_ratio:g} of the far corner's "
                       f"{pattern['far_corner_tether_drag_N']:.3g} N of tether drag as thrust "
                       "(ScalingRules.circuit_gust_thrust_ratio); a peak thrust of at least "
                       f"{self._gust_thrust_needed(float(wind)):.3g} N, or a smaller circuit, "
                       "would fly it")
            else:
                why = (f"{self.rules.max_wind_fraction:g} of its "
                       f"{self.report['aircraft']['pattern_airspeed_ms']:.3g} m/s pattern "
                       "airspeed (ScalingRules.max_wind_fraction); in a stronger wind its "
                       "circuit stalls")
            raise DesignError(name, float(wind), f"at most {limit:.3g} m/s for this design: "
                              + why)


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
    )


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


def _lengths(flat: dict[str, Any], names: tuple[str, ...], scale: float) -> dict[str, float]:
    return {n: flat[n] * scale for n in names}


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

    Sized section by section, each one function: the airframe and its take-off configuration,
    the propulsion, the ground station, the tether, the cycle and the run's settings.
    """
    d = design if isinstance(design, DesignInputs) else DesignInputs.from_mapping(design)
    rules = rules or ScalingRules()
    overrides = _checked_overrides(overrides)
    env = EnvironmentParams(air_density_kg_m3=d.air_density_kg_m3, gravity_m_s2=d.gravity_ms2)
    s = _Scales(d, rules, env)
    af = _size_airframe(s, overrides.pop("airframe", {}))
    aircraft, climb = _size_propulsion(s, af, overrides.pop("aircraft", {}))
    st = _size_ground_station(s, af, aircraft, overrides.pop("ground_station", {}))
    tether = _size_tether(s, overrides.pop("tether", {}))
    plant = PlantParams(aircraft=aircraft, ground_station=st.gs, tether=tether, environment=env)
    cycle, pattern = _size_cycle(s, af, aircraft, st, climb, tether, overrides.pop("cycle", {}))
    run = _size_run(s, af, st, pattern, overrides.pop("run", {}))
    report = _report(s, af, aircraft, climb, st, tether, cycle, pattern)
    return SizedDesign(d, plant, airframe=af.airframe, run_settings=run, cycle_settings=cycle,
                       report=report, rules=rules)


def _checked_overrides(overrides: dict[str, dict[str, Any]] | None) -> dict[str, dict]:
    """The caller's overrides, each group a fresh dict (popped as the sections use them)."""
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
    return overrides


class _Scales:
    """What every section of the sizing shares: the design, the rules, the environment, the
    weight and the span's and the Froude time's scales against the 1.68 m foam model."""

    def __init__(self, d: DesignInputs, rules: ScalingRules, env: EnvironmentParams) -> None:
        self.d, self.rules = d, rules
        self.rho, self.g = env.air_density_kg_m3, env.gravity_m_s2
        self.mass = d.total_mass_kg
        self.weight = self.mass * self.g
        self.span_scale = d.wingspan_m / _REF_SPAN_M
        self.froude_time = math.sqrt(self.span_scale)


@dataclass(frozen=True)
class _SizedAirframe:
    airframe: Airframe
    coeffs: Any
    #: the lift and drag coefficients on the slide, the wing area, the lift-off speed v*
    cl_slide: float
    cd_slide: float
    area: float
    v_star: float
    #: the stall speed with the take-off flaps [m/s]: the cradle's latch opens at the stall
    #: margin over it, so an updraft cannot lift the aircraft off closer to the stall than
    #: its design does
    v_stall_takeoff: float


def _size_airframe(s: _Scales, changes: dict[str, Any]) -> _SizedAirframe:
    """The airframe scaled to the design, its take-off flaps and its pitch on the slide."""
    d, rules = s.d, s.rules
    airframe = scaled_airframe(d.wingspan_m, d.aspect_ratio)
    flaps, pitch = _takeoff_configuration(airframe, d.lift_coefficient, rules.stall_margin)
    airframe = dataclasses.replace(airframe, takeoff_flaps_rad=flaps, slide_pitch_rad=pitch)
    airframe = _apply(airframe, changes, "airframe")
    coeffs = airframe_coefficients(airframe)
    cl_slide = float(lift_coefficient(airframe.slide_pitch_rad, airframe.takeoff_flaps_rad, 0.0,
                                      coeffs))
    cd_slide = float(drag_coefficient(airframe.slide_pitch_rad, airframe.takeoff_flaps_rad,
                                      coeffs))
    area = airframe.area_m2
    v_star = math.sqrt(2.0 * s.weight / (s.rho * area * cl_slide))
    v_stall = math.sqrt(2.0 * s.weight / (s.rho * area * cl_max(airframe,
                                                                airframe.takeoff_flaps_rad)[0]))
    return _SizedAirframe(airframe, coeffs, cl_slide, cd_slide, area, v_star, v_stall)


@dataclass(frozen=True)
class _Climb:
    #: the steady climb's thrust [N], airspeed [m/s], lift and drag coefficients [-]
    thrust_N: float
    speed_ms: float
    cl: float
    cd: float


def _size_propulsion(s: _Scales, af: _SizedAirframe, changes: dict[str, Any]
                     ) -> tuple[AircraftParams, _Climb]:
    """Two propellers of c / 2, with the thrust for the climb the guidance flies; the mass
    and the inertias of the design."""
    d, rules, rho, weight = s.d, s.rules, s.rho, s.weight
    flaps, coeffs, area = af.airframe.takeoff_flaps_rad, af.coeffs, af.area
    cl_climb = RunSettings().climb_lift_coefficient
    v_climb = math.sqrt(2.0 * weight / (rho * area * cl_climb))
    alpha_climb = brentq(lambda a: lift_coefficient(a, flaps, 0.0, coeffs) - cl_climb,
                         math.radians(-10.0), math.radians(12.0))
    cd_climb = float(drag_coefficient(alpha_climb, flaps, coeffs))
    climb_thrust = weight * (math.sin(math.radians(rules.climb_angle_deg)) + cd_climb / cl_climb)
    peak_thrust = rules.thrust_margin * climb_thrust
    prop_d = 0.5 * d.chord_m
    disc = disc_area(prop_d)
    peak_power = float(propeller_power(peak_thrust, rules.power_speed_factor * v_climb, rho,
                                       disc, d.propeller_efficiency))
    jxx, jyy, jzz = scaled_inertias(s.mass, s.span_scale)
    aircraft = AircraftParams(
        name=f"design {d.wingspan_m:g} m",
        mass_kg=s.mass, inertia_xx_kgm2=jxx, inertia_yy_kgm2=jyy, inertia_zz_kgm2=jzz,
        inertia_xz_kgm2=0.0, propeller_power_W=peak_power, peak_thrust_N=peak_thrust,
        propeller_efficiency=d.propeller_efficiency, propeller_diameter_m=prop_d,
        propeller_count=2,
        inertia_source=f"Roskam radii of gyration at span {d.wingspan_m:g} m (airframe mass "
        "scaled with the wing area) + CG box; see presets.py")
    aircraft = _apply(aircraft, changes, "aircraft")
    return aircraft, _Climb(climb_thrust, v_climb, cl_climb, cd_climb)


@dataclass(frozen=True)
class _SizedStation:
    gs: GroundStationParams
    #: the design's rail length L, the travel to the abort speed, the brake's margin and the
    #: take-off step's travel [m]
    design_travel_m: float
    abort_travel_m: float
    brake_margin_m: float
    takeoff_travel_m: float
    #: the mass the slide motor accelerates, the winch line's mass [kg]; the slide's drag
    #: factor 1/2 rho C_D S [kg/m]
    m_loaded: float
    m_w: float
    drag_k: float
    #: the sized winch and drum radii [m] and winch inertia [kg m^2] (before any override)
    r1: float
    r2: float
    j1: float


def _slide_force(s: _Scales, m_loaded: float, friction: float, drag_k: float, v_star: float
                 ) -> float:
    """The slide motor's force that reaches v* at the design's rail length L [N]."""
    d, L = s.d, s.d.rail_length_m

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
        return brentq(lambda f: travel(f, v_star) - L, f_lo, f_hi, xtol=1e-10, rtol=1e-12)
    except (ValueError, ArithmeticError):
        raise DesignError("design.viscous_friction_kg_s", d.viscous_friction_kg_s,
                          "a friction the slide motor can accelerate against: no force "
                          f"reaches v* = {v_star:.3g} m/s in L = {L:.3g} m") from None


def _size_ground_station(s: _Scales, af: _SizedAirframe, aircraft: AircraftParams,
                         changes: dict[str, Any]) -> _SizedStation:
    """The slide and its motor (v* within L), the rails (the abort speed's stop and a
    margin), the winch, the cradle; a slide motor that cannot reach v* on overridden rails is
    an error."""
    d, rules, mass, span_scale, v_star = s.d, s.rules, s.mass, s.span_scale, af.v_star
    slide_mass = rules.slide_mass_ref_kg * (mass / 2.54) ** rules.slide_mass_exponent
    r2 = v_star / rules.drum_speed_rad_s
    drum_mass = rules.drum_mass_fraction * slide_mass
    c_rails = rules.rails_friction_share * d.viscous_friction_kg_s
    c_drum = d.viscous_friction_kg_s - c_rails
    m_loaded = aircraft.mass_kg + slide_mass + drum_mass
    drag_k = 0.5 * s.rho * af.cd_slide * af.area
    friction = c_rails + c_drum
    force = _slide_force(s, m_loaded, friction, drag_k, v_star)
    v_abort = rules.abort_speed_factor * v_star
    x_abort = _travel_to_speed(force, v_abort, m_loaded, friction, drag_k)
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
    )
    if "rails_length_m" in changes and "winch_x_m" not in changes:
        rails = changes["rails_length_m"]  # the winch stays its distance behind the rails
        if isinstance(rails, int | float):
            changes["winch_x_m"] = gs.winch_x_m + 0.5 * (gs.rails_length_m - rails)
    gs = _apply(gs, changes, "ground_station")
    takeoff_travel = _checked_takeoff_travel(gs, aircraft, v_star, drag_k, brake_margin)
    return _SizedStation(gs, d.rail_length_m, x_abort, brake_margin, takeoff_travel, m_loaded,
                         m_w, drag_k, r1, r2, j1)


def _checked_takeoff_travel(gs: GroundStationParams, aircraft: AircraftParams, v_star: float,
                            drag_k: float, brake_margin: float) -> float:
    """The take-off step's travel: to the brake limit less a margin [m]; with overridden
    values the slide motor must still reach v* on the rails, with the aircraft on the slide."""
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
    return takeoff_travel


def _size_tether(s: _Scales, changes: dict[str, Any]) -> TetherParams:
    """The tether: its breaking load a multiple of the weight, at the rules' strength."""
    rules = s.rules
    break_N = rules.tether_break_weights * s.weight
    t_area = break_N / rules.tether_strength_Pa
    tether = TetherParams(
        youngs_modulus_Pa=rules.tether_modulus_Pa,
        diameter_m=math.sqrt(4.0 * t_area / math.pi), density_kg_m3=rules.tether_density_kg_m3,
        breaking_elongation=rules.tether_strength_Pa / rules.tether_modulus_Pa,
    )
    return _apply(tether, changes, "tether")


@dataclass(frozen=True)
class _Pattern:
    #: the pattern's airspeed [m/s], the landing's length scale and the Froude time [-], the
    #: circuit's altitude [m]
    v_pattern: float
    s_dyn: float
    altitude_m: float
    budget: CircuitBudget


def _bryson(scales: tuple[float, ...], v_ratio: float, froude_time: float) -> tuple[float, ...]:
    """An LQR's Bryson scales for the design: velocities with the airspeed, rates with the
    Froude time, angles unchanged."""
    return (*(v * v_ratio for v in scales[:3]), *scales[3:6],
            *(r / froude_time for r in scales[6:9]))


def _size_cycle(s: _Scales, af: _SizedAirframe, aircraft: AircraftParams, st: _SizedStation,
                climb: _Climb, tether: TetherParams, changes: dict[str, Any]
                ) -> tuple[CycleSettings, _Pattern]:
    """The pattern, the landing and the guidance: lengths with the Froude distance or the
    span, rates with the Froude time, the glide within the sink-rate cap, the catch point
    where the loaded slide can stop."""
    d, rules, gs, g, rho = s.d, s.rules, st.gs, s.g, s.rho
    span_scale, froude_time = s.span_scale, s.froude_time
    v_pattern = math.sqrt(2.0 * aircraft.mass_kg * g / (rho * af.airframe.area_m2 * climb.cl))
    s_dyn = (v_pattern / _REF_AIRSPEED_MS) * froude_time
    base_cycle = CycleSettings()
    base_flat = base_cycle.flat()  # the scaling rules name the settings by their flat names
    altitude = max(rules.pattern_altitude_min_m, rules.pattern_altitude_spans * d.wingspan_m)
    v_land = v_pattern  # at zero wind, the touch-down over the ground
    r1, r2, j1 = st.r1, st.r2, st.j1
    m_catch = aircraft.mass_kg + gs.slide_mass_kg + gs.drum_inertia_kgm2 / r2**2 + j1 / r1**2
    v_after = aircraft.mass_kg * v_land / m_catch  # momentum shared at the capture
    stop_after = v_after**2 / (2.0 * gs.drum_peak_torque_Nm / r2 / st.m_loaded)
    catch_x = min(base_cycle.station.catch_x_m * span_scale,
                  gs.front_end_x_m - st.brake_margin_m - 1.5 * stop_after)
    sink_cap = rules.max_glide_sink_fraction * base_cycle.max_sink_rate_ms
    glide = min(base_cycle.glide.glide_angle_rad, math.asin(min(1.0, sink_cap / v_pattern)))
    v_ratio = v_pattern / _REF_AIRSPEED_MS
    cycle_values: dict[str, Any] = {
        "glide_angle_rad": glide,
        **_lengths(base_flat, _DYNAMIC_LENGTHS, s_dyn),
        **_lengths(base_flat, _GEOMETRIC_LENGTHS, span_scale),
        **{n: base_flat[n] / froude_time for n in _RATES},
        "pattern_altitude_m": altitude, "catch_x_m": catch_x,
        "launch_gust_limit_ms": min(MAX_LAUNCH_GUST_LIMIT_MS,
                                    rules.launch_gust_fraction * v_pattern),
        "turn_bank_rad": rules.turn_bank_rad, "chapter_turn_bank_rad": rules.chapter_turn_bank_rad,
        "winch_hold_brake": True,
        "catch_soft_tension_weights": rules.catch_soft_tension_weights,
        "catch_slide_lag": True, "hold_glide_check": True,
        "release_airspeed_fraction": rules.release_airspeed_fraction,
        "release_airspeed_cap": rules.release_airspeed_cap,
        "winch_tension_gain": max(1.0, rules.slack_takeup_accel_ms2 * st.m_w / (0.1 * s.weight)
                                  - 1.0),
        # the LQRs' Bryson scales; positions with the span (and time)
        "schedule_state_scales": _bryson(base_cycle.schedule.schedule_state_scales, v_ratio,
                                         froude_time),
        "chapter_state_scales": _bryson(base_cycle.chapter.state_scales, v_ratio, froude_time),
        "final_position_scales": (base_cycle.final.position_scales[0] * span_scale,
                                  base_cycle.final.position_scales[1] * span_scale
                                  * froude_time),
        "final_max_offset_m": base_cycle.final.max_offset_m * span_scale,
        "final_integral_limit_m_s": base_cycle.final.integral_limit_m_s * span_scale
        * froude_time,
    }
    cycle = base_cycle.replace_flat(**cycle_values)
    budget = circuit_budget(s, aircraft, st.gs, tether, climb, cycle, v_pattern)
    cycle = _apply_flat(cycle, changes)
    return cycle, _Pattern(v_pattern, s_dyn, budget.altitude_m, budget)


def _size_run(s: _Scales, af: _SizedAirframe, st: _SizedStation, pattern: _Pattern,
              changes: dict[str, Any]) -> RunSettings:
    """The run's settings: the guidance's gains in the design's time, the take-off step, the
    cradle's latch, the lift-off speed ramp, the first climb way point."""
    rules, g = s.rules, s.g
    base_gains = GuidanceGains()
    tg = s.froude_time ** rules.guidance_time_exponent
    gains = dataclasses.replace(
        base_gains, k_gamma=base_gains.k_gamma / tg,
        max_pitch_rate_rad_s=base_gains.max_pitch_rate_rad_s / tg,
        heading_filter_s=base_gains.heading_filter_s * tg,
        k_beta=base_gains.k_beta / tg)
    climb_alt = pattern.altitude_m * 30.0 / 25.0
    v_ratio = pattern.v_pattern / _REF_AIRSPEED_MS
    latch = rules.stall_margin * af.v_stall_takeoff / af.v_star
    run = RunSettings(
        takeoff_travel_m=st.takeoff_travel_m, brake_margin_m=st.brake_margin_m,
        initial_slack_m=rules.takeoff_slack_m, guidance=gains,
        lqr_state_scales=_bryson(DEFAULT_STATE_SCALES, v_ratio, s.froude_time),
        liftoff_speed_ramp_ms2=rules.liftoff_speed_ramp_g * g, slide_loop_with_aircraft=True,
        release_speed_fraction=min(0.95, max(0.6, latch)),
        liftoff_thrust_fraction=rules.liftoff_thrust_fraction,
        climb_waypoint_m=(climb_alt * 250.0 / 30.0, -climb_alt),
        tension_ref_N=flight_tension_ref(s, st.gs))
    return _apply(run, changes, "run")


def _report(s: _Scales, af: _SizedAirframe, aircraft: AircraftParams, climb: _Climb,
            st: _SizedStation, tether: TetherParams, cycle: CycleSettings,
            pattern: _Pattern) -> dict[str, dict[str, float]]:
    """The sized quantities and their analytic counterparts, by group (the sized-plant table
    of the pages and the command line)."""
    d, weight, airframe, gs = s.d, s.weight, af.airframe, st.gs
    cl_slide, v_star, v_stall_to = af.cl_slide, af.v_star, af.v_stall_takeoff
    v_pattern, climb_thrust, v_climb = pattern.v_pattern, climb.thrust_N, climb.speed_ms
    L, x_abort = st.design_travel_m, st.abort_travel_m
    s_dyn, span_scale, froude_time = pattern.s_dyn, s.span_scale, s.froude_time
    return {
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
            "catch_x_m": cycle.station.catch_x_m,
        },
        "tether": {
            "diameter_m": tether.diameter_m, "youngs_modulus_Pa": tether.youngs_modulus_Pa,
            "breaking_tension_N": tether.breaking_tension_N,
            "breaking_elongation": tether.breaking_elongation,
            "mass_per_length_kg_m": tether.mass_per_length_kg_m,
            "hold_release_tension_N": cycle.station.hold_max_tension_weights * weight,
            # ScalingRules.slide_hold_tension_fraction: both runs' pull within the slide's hold
            "flight_tension_ref_N": flight_tension_N(s, gs, weight),
            "catch_slide_slows_from_N": cycle.station.catch_soft_tension_weights * weight,
        },
        "pattern": {
            "pattern_altitude_m": cycle.circuit.pattern_altitude_m, "length_scale": s_dyn,
            "span_scale": span_scale, "froude_time_scale": froude_time,
            "final_distance_m": cycle.final.distance_m,
            "winch_tension_gain": cycle.station.winch_tension_gain,
            "glide_angle_deg": math.degrees(cycle.glide.glide_angle_rad),
            "launch_gust_limit_ms": cycle.gusts.launch_gust_limit_ms,
            "far_corner_m": pattern.budget.far_corner_m,
            "far_corner_tether_drag_N": pattern.budget.tether_drag_N,
            "thrust_left_N": pattern.budget.thrust_left_N,
            "base_leg_m": pattern.budget.base_leg_m,
            "circuit_height_loss_m": pattern.budget.height_loss_m,
            "circuit_height_loss_limit_m": s.rules.circuit_height_loss_altitudes
            * pattern.budget.altitude_m,
            "airspeed_wind_limit_ms": s.rules.max_wind_fraction * v_pattern,
            "circuit_wind_limit_ms": pattern.budget.wind_limit_ms(s.rules, s.g),
            "max_wind_ms": min(s.rules.max_wind_fraction * v_pattern,
                               pattern.budget.wind_limit_ms(s.rules, s.g)),
        },
    }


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


def _apply_flat(cycle: CycleSettings, changes: dict[str, Any]) -> CycleSettings:
    """``cycle`` with the caller's overrides, by the settings' flat names (as stored runs and
    job parameters name them; unknown fields named in the error)."""
    if not changes:
        return cycle
    for key in changes:
        if key not in FLAT_NAMES:
            raise SimulationParameterError("overrides.cycle", key, "a field of CycleSettings")
    try:
        return cycle.replace_flat(**changes)
    except TypeError as exc:
        raise SimulationParameterError("overrides.cycle", changes, str(exc)) from None
