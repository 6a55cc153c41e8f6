"""One full cycle: take-off, the low-tension pattern, approach, final and the landing on the rails.

High level in Python at ``high_level_hz`` around the compiled kernel, as in
:mod:`simulation.run`; the phases are those of :class:`~simulation.control.phases.Phase`:
``ON_SLIDE -> CLIMB -> PATTERN -> APPROACH -> FINAL -> TOUCHDOWN``, with ``GO_AROUND`` back to
``PATTERN`` when the go-around is enabled.

Aircraft (its own measurements only):

* way points of the circuit from its turn radius (:mod:`simulation.control.pattern`), switched
  by proximity, Eqs. (20.17)-(20.19);
* approach and final towards the aim point on the rails' axis; the heading is the bearing to the
  aim point (20.19) plus the alignment term of Eqs. (20.20)-(20.21) with ``beta_y,ref = 0``
  (proportional plus the chapter's integral yaw-rate law, see :func:`alignment_heading`);
  the path-angle law (20.17) aims slightly below the cradle height, and once that is shallower
  at a point ``flare_time_s`` of ground speed ahead: the glide ends in an exponential flare;
* touch-down: the kernel locates the instant the centre of mass reaches the cradle height.

Ground station (motor angles, tether tension, paid-out length and the proximity switch only):

* after lift-off the slide brakes and stops, then returns slowly to its waiting position near
  the rails' rear end; the winch holds a low tension throughout (tension feedback);
* when the paid-out length, after having exceeded ``arm_length_m``, comes back down to the hold
  length, the winch stops (position hold) and the slide switches to tension control: it runs
  forward and takes in the rest of the tether. With the winch held at length ``L`` the pulley
  meets an aircraft coming in at rail height at ``X = x_winch + L``, the design catch point;
* the proximity switch reports the aircraft in the cradle: the slide brakes to rest with the
  aircraft on it and the winch pays out as it must (tension feedback).

Outcomes (:data:`OUTCOMES`): ``landed`` (touch-down point inside the rails' footprint),
``off_rails`` (touch-down at the cradle height outside it), ``stall`` (angle of attack beyond the
stall for longer than ``stall_time_s``, or airspeed below the stall speed in flight), ``crash``
(ground contact anywhere else, a sink rate above ``max_sink_rate_ms`` at touch-down, the slide
overrunning the rails with the aircraft, or a non-finite state), ``tether_break``, ``timeout``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np

from simulation.control.guidance import Guidance, Waypoint, WaypointList
from simulation.control.gusts import GustMonitor, record_sigma
from simulation.control.linearize import linearize
from simulation.control.pattern import PatternGeometry, pattern_geometry, turn_radius
from simulation.control.phases import Phase, PhaseMachine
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
from simulation.plant.presets import plant_preset
from simulation.plant.wind import WindField
from simulation.result import Event, Outcome, Result
from simulation.run import (
    RETURN_SPEED_MS,
    TERMINAL_EVENTS,
    ControllerSetup,
    KernelRun,
    TakeoffRetries,
    TrimTable,
    _invariants,
    controller_arrays,
    design_controllers,
    liftoff_airspeed,
    speed_table,
    start_free_flight,
    step_plan,
)
from simulation.settings import (  # the settings are re-exported for older callers
    MAX_LAUNCH_GUST_LIMIT_MS,
    CycleSettings,
    RunSettings,
    with_launch_limit,
)
from simulation.turbulence import Turbulence
from vocabulary import CONTROLLERS, DISTURBANCES, OUTCOMES

__all__ = [
    "CONTROLLERS",
    "DISTURBANCES",
    "OUTCOMES",
    "CycleSettings",
    "MAX_LAUNCH_GUST_LIMIT_MS",
    "with_launch_limit",
    "alignment_heading",
    "alpha_protected_pitch",
    "classify_touchdown",
    "on_rails",
    "cycle_design",
    "run_flight",
]



#: an abandoned landing ends ``aborted`` once the aircraft is back in the circuit above this
#: fraction of its altitude (climbing away, clear of the ground) [-]
ABORT_HEIGHT_FRACTION = 0.8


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
                 airframe: Airframe = FOAM_168) -> CycleDesign:  # fmt: skip
    """Controllers, the circuit and the catch geometry for ``plant``."""
    settings = settings or RunSettings(log_every=10)
    cycle = cycle or CycleSettings()
    if controller not in CONTROLLERS:
        raise SimulationParameterError("controller", controller, f"one of {CONTROLLERS}")
    if controller == "chapter":
        # its one LQR on the cycle's weights, at the same trim as the take-off run's
        setup = design_controllers(plant, settings, airframe, cycle.chapter_state_scales,
                                   cycle.chapter_rudder_scale_rad)  # fmt: skip
        if cycle.chapter_heading_error_rad is not None:
            setup = replace(setup, guidance=replace(
                setup.guidance, max_heading_error_rad=cycle.chapter_heading_error_rad))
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
                        / (env.air_density_kg_m3 * airframe.area_m2 * clmax))  # fmt: skip
    schedule = final_schedule = None
    if controller != "chapter":
        p = H.pack_plant(plant, setup.ground_station.initial_slack_m, airframe.slide_pitch_rad)
        schedule = design_schedule(
            p, airframe_coefficients(airframe), flaps,
            [f * v for f in cycle.schedule_speed_factors], 0.5 * plant.aircraft.peak_thrust_N,
            cycle.schedule_state_scales,
        )  # fmt: skip
        final_schedule = design_final_schedule(
            p, airframe_coefficients(airframe), flaps,
            [f * v for f in cycle.schedule_speed_factors], 0.5 * plant.aircraft.peak_thrust_N,
            cycle.schedule_state_scales, cycle.final_position_scales,
        )  # fmt: skip
    hold = cycle.catch_x_m - gs.cg_offset_on_slide_m - gs.winch_x_m + cradle
    weight = plant.aircraft.mass_kg * g
    precise_limit = cycle.precise_heading_error_rad
    bank = cycle.chapter_turn_bank_rad if controller == "chapter" else cycle.turn_bank_rad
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
        turn_bank = min(abs(k) * precise_limit, cycle.bank_limit_rad)
        turn_rate = g * math.tan(turn_bank) / v
    table = None
    if controller != "chapter" and cycle.gust_margin_sigmas > 0.0:
        p = H.pack_plant(plant, setup.ground_station.initial_slack_m, airframe.slide_pitch_rad)
        table = speed_table(p, airframe_coefficients(airframe), setup.trim,
                            cycle.gust_margin_max_factor * setup.trim.airspeed_ms)
    return CycleDesign(setup, pattern, schedule, v_stall, alpha_stall, hold,
                       cycle.approach_tension_fraction * weight, approach_range, approach_far,
                       final_schedule, controller=controller,
                       precise_heading_error_rad=precise_limit,
                       speed_table=table, turn_rate_rad_s=turn_rate)  # fmt: skip


def circuit(plant: PlantParams, cycle: CycleSettings, controller: str,
            airspeed_ms: float) -> tuple[PatternGeometry, float, float]:
    """The circuit flown at ``airspeed_ms`` (its turn radius V^2 / (g tan phi)) and the
    paid-out lengths that tell the ground station the approach: ``(pattern, approach range,
    approach far end)`` [-, m, m]."""
    gs = plant.ground_station
    radius = turn_radius(airspeed_ms, cycle.bank_limit_rad, plant.environment.gravity_m_s2)
    aim_z = -gs.cg_height_on_slide_m + cycle.aim_below_cradle_m
    lead = cycle.aim_lead_m if controller == "chapter" else cycle.aim_lead_precise_m
    pattern = pattern_geometry(radius, cycle.pattern_altitude_m, cycle.climb_angle_rad,
                               cycle.glide_angle_rad, cycle.catch_x_m - lead, aim_z)  # fmt: skip
    dist = [math.dist((w.x_m, w.y_m, w.z_m), (gs.winch_x_m, 0.0, 0.0)) for w in pattern.corners]
    if max(dist) > dist[-2]:
        raise SimulationParameterError(
            "pattern", [round(d, 1) for d in dist],
            "a circuit whose down-wind end is its farthest corner from the winch (the ground "
            "station tells the approach by the paid-out length)")
    approach_range = cycle.approach_range_fraction * dist[-1]
    approach_far = cycle.approach_far_fraction * dist[-2]
    if not approach_range < approach_far:
        raise SimulationParameterError("approach_range_fraction", cycle.approach_range_fraction,
                                       f"below {approach_far / dist[-1]:.3f} for this circuit")
    return pattern, approach_range, approach_far


@lru_cache(maxsize=32)
def _cached_design(plant: PlantParams, controller: str, settings: RunSettings,
                   cycle: CycleSettings, airframe: Airframe = FOAM_168) -> CycleDesign:  # fmt: skip
    """:func:`cycle_design`, once per process for equal (frozen, hashable) arguments: the
    better controllers' 14 trims and LQR designs took 0.5 s, half of a campaign flight."""
    return cycle_design(plant, controller, settings, cycle, airframe)


def alignment_heading(
    px: float,
    py: float,
    aim_x: float,
    integral: float,
    k_align: float,
    min_lookahead_m: float,
    max_lookahead_m: float = math.inf,
) -> float:
    """Heading reference of the approach and final, Eqs. (20.19)-(20.21) [rad].

    ``beta_y = atan(p_Y / (x_aim - p_X))`` is the angle of the aircraft's position seen from the
    aim point on the rails, against the approach axis (the aircraft comes in from ``-X``;
    positive to the right, ``+Y``). Flying at the aim point (Eq. 20.19, heading ``-beta_y``)
    keeps ``beta_y`` constant; the chapter's yaw-rate law ``dpsi_ref = k_beta (beta_y,ref -
    beta_y)`` (20.21) turns beyond it but alone is an undamped double integrator of ``beta_y``.
    The reference used is its proportional-plus-integral form with ``beta_y,ref = 0``:
    ``psi_ref = -atan(p_Y (1 + k_align) / d) + integral``, ``d`` the distance to go floored at
    ``min_lookahead_m`` (so the law does not turn violently in the last metres) and capped at
    ``max_lookahead_m`` (the better controllers: a constant look-ahead far out, so an offset
    left by the turn onto the final decays early rather than in the last metres), ``integral``
    the running integral of (20.21) kept by the caller. Far out, ``beta_y`` decays as the
    ``k_align``-th power of the distance to go.
    """
    d = min(max(aim_x - px, min_lookahead_m), max_lookahead_m)
    return -math.atan2(py * (1.0 + k_align), d) + integral


def anticipated_corners(points: list[Waypoint], start: tuple[float, float], wind_ms: float,
                        airspeed_ms: float, turn_rate_rad_s: float) -> list[Waypoint]:
    """``points`` with switching radii widened by the tail wind's drift over each turn onto
    the next leg, in a mean head wind of ``wind_ms`` along the rails (blowing towards -X),
    flown from ``start`` (X, Y) [m]; the last corner turns onto the rails' axis (+X). See
    ``CycleSettings.turn_anticipation``."""
    if not math.isfinite(turn_rate_rad_s) or turn_rate_rad_s <= 0.0:
        return list(points)
    out, prev = [], start
    for i, wp in enumerate(points):
        lx, ly = wp.x_m - prev[0], wp.y_m - prev[1]
        nx, ny = ((points[i + 1].x_m - wp.x_m, points[i + 1].y_m - wp.y_m)
                  if i + 1 < len(points) else (1.0, 0.0))
        n_in, n_out = math.hypot(lx, ly), math.hypot(nx, ny)
        if n_in < 1e-6 or n_out < 1e-6:
            out.append(wp)
            prev = (wp.x_m, wp.y_m)
            continue
        cos_turn = (lx * nx + ly * ny) / (n_in * n_out)
        turn = math.acos(min(max(cos_turn, -1.0), 1.0))
        tail = max(-wind_ms * lx / n_in, 0.0)
        lead = wp.radius_m + tail * turn / turn_rate_rad_s
        out.append(replace(wp, radius_m=max(wp.radius_m, min(lead, 0.5 * n_in))))
        prev = (wp.x_m, wp.y_m)
    return out


def alpha_protected_pitch(theta_ref: float, theta: float, alpha: float, alpha_stall: float,
                          margin: float) -> float:
    """Envelope protection of the better controllers against gusts [rad]: when the angle of
    attack comes within ``margin`` of the stall, the pitch reference drops below the present
    pitch by the excess (with a 0.5 s gust period, 46 of 400 flights stalled in the pattern
    without it, 28 with it; at the 2 s period nothing changed)."""
    excess = alpha - (alpha_stall - margin)
    return min(theta_ref, theta - excess) if excess > 0.0 else theta_ref


def energy_pitch_cap(cycle: CycleSettings, airspeed_lp: float, energy_speed: float,
                     height_fraction: float, trim_pitch: float) -> float:
    """The energy protection's ceiling on the pitch reference in the circuit and the approach
    [rad] (``energy_*`` of :class:`CycleSettings`): none (inf) while the low-passed airspeed
    is at least ``energy_speed``; short of it, the level trim's pitch, less a dive of
    ``energy_pitch_gain`` per m/s of the shortfall (at most ``energy_max_pitch_rad``) that
    fades in over ``energy_fade_fraction`` of the circuit's altitude above the floor
    (``height_fraction``: the height over the circuit's altitude)."""
    if not airspeed_lp < energy_speed:
        return math.inf
    height = height_fraction - cycle.energy_floor_fraction
    fade = (min(max(height / cycle.energy_fade_fraction, 0.0), 1.0)
            if cycle.energy_fade_fraction > 0.0 else float(height > 0.0))
    return trim_pitch - fade * min(cycle.energy_pitch_gain * (energy_speed - airspeed_lp),
                                   cycle.energy_max_pitch_rad)


def flare_angle(cycle: CycleSettings, ground_speed_ms: float) -> float:
    """The flare's angle [rad]: the one that sinks ``flare_sink_rate_ms`` at this ground
    speed, never steeper than the glide angle."""
    return min(cycle.glide_angle_rad,
               math.atan(cycle.flare_sink_rate_ms / max(ground_speed_ms, 1.0)))


def glide_rise(cycle: CycleSettings, to_go_m: float, flare_rad: float | None = None) -> float:
    """Height of the better controllers' glide path above the aim point ``to_go_m`` before
    it [m]: the flare's line at ``flare_rad`` (None: the glide angle, no flare) over its last
    ``flare_distance_m``, the glide angle's line beyond (continuous; the chapter controller
    flies the straight line)."""
    d_f = cycle.flare_distance_m
    t_g = math.tan(cycle.glide_angle_rad)
    t_f = t_g if flare_rad is None else math.tan(flare_rad)
    if to_go_m <= d_f:
        return to_go_m * t_f
    return d_f * t_f + (to_go_m - d_f) * t_g


def on_rails(plant: PlantParams, x_m: float, y_m: float) -> bool:
    """Whether ``(x_m, y_m)`` lies in the rails' footprint (5 m x 0.4 m about the origin)."""
    gs = plant.ground_station
    return gs.rear_end_x_m <= x_m <= gs.front_end_x_m and abs(y_m) <= 0.5 * gs.rails_width_m


def classify_touchdown(plant: PlantParams, x_m: float, y_m: float, sink_rate_ms: float,
                       cycle: CycleSettings) -> str:  # fmt: skip
    """Outcome of a touch-down at the cradle height: ``crash`` (sink rate above the limit),
    ``landed`` (inside the rails' footprint, the cradle engages) or ``off_rails``."""
    if sink_rate_ms > cycle.max_sink_rate_ms:
        return "crash"
    return "landed" if on_rails(plant, x_m, y_m) else "off_rails"


def _disturbance(name, gust_period_s: float = 2.0, gust_amplitude: float = 0.3,
                 w20_ms: float | str | None = None):
    """The wind disturbance model: an object with ``table`` as it is, a :class:`Turbulence`,
    or a model name with its intensity (validated by :class:`Turbulence`)."""
    if hasattr(name, "table"):  # a disturbance model object (see plant.wind.Disturbance)
        return name
    if isinstance(name, Turbulence):
        return name.disturbance()
    if name not in DISTURBANCES:
        raise SimulationParameterError("disturbance", name, f"one of {DISTURBANCES}")
    return Turbulence(name, gust_period_s, gust_amplitude, w20_ms).disturbance()


def run_flight(
    aircraft: str = "heavy",
    wind_ms: float = 0.0,
    seed: int | None = 0,
    controller: str = "chapter",
    disturbance: str = "uniform",
    settings: RunSettings | None = None,
    cycle: CycleSettings | None = None,
    plant: PlantParams | None = None,
    design: CycleDesign | None = None,
    airframe: Airframe = FOAM_168,
    gust_period_s: float = 2.0,
    gust_amplitude: float = 0.3,
    w20_ms: float | str | None = None,
) -> Result:
    """One full cycle of the ``aircraft`` preset in ``wind_ms`` of nominal head wind.

    ``disturbance``: ``"uniform"`` (the chapter's +/-30 %, +/-1 m/s at zero wind, a new sample
    every 2 s, cosine-interpolated), ``"dryden"`` (MIL-F-8785C), ``"none"``, or a model object
    with the ``table(times_s, nominal_ms, rng)`` method of :mod:`simulation.plant.wind`; seeded
    by ``seed``. ``controller``: ``"chapter"`` (one LQR, no go-around), ``"scheduled"`` (LQR gain
    scheduled on airspeed) or ``"scheduled+go-around"``. ``plant`` and ``airframe``: another
    aircraft than the preset (e.g. :func:`simulation.plant.presets.custom_plant`).
    ``gust_period_s``, ``gust_amplitude``: the uniform disturbance's time between samples [s]
    and half-width (fraction of the wind); ``w20_ms``: the Dryden intensity W20 [m/s] or level
    (``light``, ``moderate``, ``severe``; None: max(wind, 3 m/s)), see
    :class:`simulation.turbulence.Turbulence`.
    """
    if controller not in CONTROLLERS:
        raise SimulationParameterError("controller", controller, f"one of {CONTROLLERS}")
    plant = plant or plant_preset(aircraft)
    settings = settings or RunSettings(log_every=10)
    cycle = cycle or CycleSettings()
    dist = _disturbance(disturbance, gust_period_s, gust_amplitude, w20_ms)
    if dist is not None and seed is None:
        raise SimulationParameterError("seed", seed, "an integer when the wind is disturbed")
    wind = WindField(speed_ms=float(wind_ms), disturbance=dist)
    if design is not None and design.controller != controller:
        raise SimulationParameterError(
            "design", design.controller, f"a design made for the {controller!r} controller")
    # the design does not depend on the logging or the time-out: one design for all of them
    design = design or _cached_design(plant, controller, replace(settings, log_every=1),
                                      replace(cycle, max_flight_s=1.0), airframe)  # fmt: skip
    return _simulate_cycle(plant, wind, seed, controller, settings, cycle, design, airframe)


def _simulate_cycle(plant, wind, seed, controller, settings, cycle, design,
                    airframe: Airframe = FOAM_168) -> Result:  # fmt: skip
    setup = design.setup
    gsd, gs = setup.ground_station, plant.ground_station
    p = H.pack_plant(plant, gsd.initial_slack_m, airframe.slide_pitch_rad)
    coeffs = airframe_coefficients(airframe)
    rng = np.random.default_rng(seed) if seed is not None else None
    duration = cycle.max_flight_s
    wind_t, wind_w = wind.table(duration + 1.0, rng)
    _, alpha_stall_to = cl_max(airframe, airframe.takeoff_flaps_rad)
    alpha_stall = design.stall_alpha_rad
    go_around_on = controller == "scheduled+go-around"
    # the better controllers also track the glide line and the course over the ground
    precise = controller != "chapter"

    plan = step_plan(settings, duration)
    dt_hl = plan.dt_hl

    x = H.initial_state(p)
    x0 = x.copy()
    c, cs, gain, xref, utrim = controller_arrays(plant, setup, airframe)
    utrim0 = utrim.copy()
    y_integral = 0.0
    c = np.concatenate([c, np.zeros(H.NC - len(c))]) if len(c) < H.NC else c
    weight_N = plant.aircraft.mass_kg * plant.environment.gravity_m_s2
    hold_max_N = cycle.hold_max_tension_weights * weight_N
    c[H.C_HOLD_T_MAX] = hold_max_N
    c[H.C_T_GAIN] = cycle.winch_tension_gain
    c[H.C_CATCH_REACH] = cycle.catch_reach_m
    c[H.C_HOLD_BRAKE] = 1.0 if cycle.winch_hold_brake else 0.0

    machine = PhaseMachine()
    kernel = KernelRun(plan, x, p, coeffs, (c, cs, gain, xref, utrim), wind_t, wind_w, machine,
                       settings.log_every)  # fmt: skip
    guidance = Guidance(setup.guidance)
    # the better controllers' final: faster path-angle law (Eq. 20.18 gain and rate limit)
    final_guidance = Guidance(replace(setup.guidance, k_gamma=cycle.final_k_gamma,
                                      max_pitch_rate_rad_s=0.6,
                                      min_ground_speed_ms=cycle.final_min_ground_speed_ms))
    # the chapter's final: Eq. (20.17) at the aim point with its own k_gamma (Eq. 20.18)
    chapter_final = Guidance(replace(setup.guidance, k_gamma=cycle.chapter_final_k_gamma,
                                     max_pitch_rate_rad_s=0.6,
                                     min_ground_speed_ms=cycle.final_min_ground_speed_ms))
    # the better controllers' gust margin: the airspeed reference rises with the measured
    # turbulence (the ground station's record before the take-off, then the aircraft's)
    speeds = design.speed_table if precise else None
    gusts = GustMonitor()
    gust_limit = cycle.launch_gust_limit_ms
    if precise and (speeds is not None or gust_limit > 0.0):
        rec_t, rec_w = wind.table(cycle.gust_record_s, np.random.default_rng(
            [int(seed), 0x6775]) if seed is not None else None)
        gusts.start(float(rec_w[:, 0].mean()), float(rec_w[:, 1].mean()),
                    record_sigma(rec_t, rec_w))
    # the launch decision: past its turbulence limit the aircraft stays on the rails
    launch_refused = precise and gust_limit > 0.0 and gusts.sigma > gust_limit
    if speeds is not None:
        v_trim, v_top = speeds.airspeeds_ms[0], speeds.airspeeds_ms[-1]
        if setup.ramp is None:
            speeds.write(v_trim, xref, utrim0)
    pattern = design.pattern
    # the circuit's turning sense: +1 when its corners turn the heading positive (right)
    c0, c1, c2 = pattern.corners[:3]
    pattern_turn = math.copysign(1.0, (c1.x_m - c0.x_m) * (c2.y_m - c1.y_m)
                                 - (c1.y_m - c0.y_m) * (c2.x_m - c1.x_m))
    anticipate = precise and cycle.turn_anticipation
    corners = pattern.waypoints()
    if anticipate:
        corners = anticipated_corners(corners, (0.0, 0.0), wind.speed_ms,
                                      setup.trim.airspeed_ms, design.turn_rate_rad_s)
    wps = WaypointList(corners)
    leg_start = (0.0, 0.0)
    aim = Waypoint(pattern.aim_x_m, 0.0, pattern.aim_z_m, 0.0)
    events: list[Event] = []
    outcome = None
    stall_time = 0.0
    slow_time = 0.0
    rear = gs.rear_end_x_m
    r1, r2 = gs.winch_radius_m, gs.drum_radius_m
    l0_init = p[H.P_L0_INIT]
    winch_accel = gs.winch_peak_torque_Nm * r1 / gs.winch_inertia_kgm2  # line, m/s^2
    retrier = TakeoffRetries(rear, gsd.takeoff_travel_m, cycle.takeoff_retries,
                             settings.retry_wait_s)
    # ground station's own state
    gs_state = "takeoff"  # takeoff -> braking -> returning -> waiting -> catch -> captured
    armed_length = False
    seen_far = False
    approach_min_lp = math.inf
    # in the approach, a slack tether is reeled in with the flight's pull (1 + G) T_ref
    approach_gain = cycle.winch_tension_gain
    if cycle.keep_slack_pull and design.landing_tension_N > 0.0:
        approach_gain = max(cycle.winch_tension_gain, (1.0 + cycle.winch_tension_gain)
                            * gsd.tension_ref_N / design.landing_tension_N - 1.0)  # fmt: skip
    align_integral = 0.0
    go_arounds = 0
    touchdown: dict[str, float] = {}
    flight_start = math.nan

    # per-tick constants, looked up once
    schedule, final_schedule = design.schedule, design.final_schedule
    precise_limit = design.precise_heading_error_rad
    heading_limit = setup.guidance.max_heading_error_rad
    if precise:
        heading_limit = min(heading_limit, precise_limit)
    pattern_z = pattern.corners[-1].z_m
    stall_speed = design.stall_speed_ms
    protect_speed = cycle.protect_speed_factor * stall_speed
    energy_speed = cycle.energy_speed_fraction * setup.trim.airspeed_ms
    airspeed_lp = math.nan  # the airspeed low-passed over energy_filter_s (NaN: not yet)
    energy_lp_gain = min(dt_hl / cycle.energy_filter_s, 1.0) if cycle.energy_filter_s > 0 else 1.0
    ff_phases = {Phase[n.upper()] for n in cycle.vertical_gust_feedforward_phases}
    lateral_velocity = not precise and cycle.chapter_ground_lateral_velocity
    final_start_x = pattern.aim_x_m - cycle.final_distance_m

    def set_final_refs(px: float, py: float, pz: float, theta: float, psi: float, vx: float,
                       vy: float, vz: float, heading_ref: float) -> None:
        """References of the approach and final (aircraft side) towards the aim point."""
        if precise:
            # track the glide line (through the aim point at the glide angle) at a point
            # glide_lookahead_m ahead, Eq. (20.17) towards it, rather than the aim itself
            ahead = px + cycle.glide_lookahead_m
            z_line = aim.z_m - glide_rise(cycle, aim.x_m - ahead, flare_rad)
            if cycle.glide_from_below:
                # not above the pattern altitude: the glide line is met from below, as a
                # glide slope is, rather than climbed to (at the base corner it lies 6-7 m
                # above the circuit, and the climb to it slowed the aircraft in its turn)
                z_line = max(z_line, pattern_z)
            theta_ref, q_ref, _, _, _ = final_guidance.step(
                px, py, pz, theta, psi, vx, vy, vz, ahead, 0.0, z_line, dt_hl)
            # heading_ref is a course over the ground: correct the heading by the drift angle
            # (floored along X so that a slow ground speed in a head wind keeps it defined)
            course = math.atan2(vy, max(vx, 1.0))
            psi_ref = psi + heading_ref - course
            if vx < -1.0 and math.cos(psi) < 0.0:
                # flying away from the rails, nose too (a corner missed, a small aircraft held
                # back by its tether): turn the circuit's way until the course points at them
                # again; the floored course read about 0 and the aircraft flew on, and the true
                # one, near +/-180 deg, flipped the turn from side to side. (Nose at the rails
                # but blown backwards by a head wind above the airspeed: no turn.)
                psi_ref = psi + 0.5 * math.pi * pattern_turn
        else:
            theta_ref, q_ref, _, _, _ = chapter_final.step(
                px, py, pz, theta, psi, vx, vy, vz, aim.x_m, aim.y_m, aim.z_m, dt_hl)
            psi_ref = heading_ref
        err = (psi_ref - psi + math.pi) % (2 * math.pi) - math.pi
        xref[4], xref[7] = theta_ref, q_ref
        xref[5] = psi + min(max(err, -heading_limit), heading_limit)

    v_margin_ref = -1.0  # the margin's airspeed reference last written (-1: none yet)
    k_gust = cycle.gust_margin_sigmas
    if precise and settings.release_speed_fraction > 0.0:
        # the latch opens later in light winds: a gust cannot lift the aircraft off early
        v_lo = setup.release_speed_ms / settings.release_speed_fraction
        # at an airspeed along the rails (the aircraft's air data), so that a tail gust keeps
        # it shut: the slide speed alone let a 2.4 m/s tail gust and an up-gust lift the
        # heavy aircraft off at 9.3 m/s airspeed in still air, and it sank back
        c[H.C_V_RELEASE] = max(setup.release_speed_ms + wind.speed_ms,
                               cycle.release_airspeed_fraction * v_lo)
        c[H.C_LATCH_AIR] = 1.0
    # the flare's angle, from the nominal ground speed (trim airspeed less the mean wind)
    flare_rad = flare_angle(cycle, setup.trim.airspeed_ms - wind.speed_ms) if precise \
        and cycle.flare_distance_m > 0.0 else None
    theta_liftoff = 0.0  # the pitch at lift-off, held near the ground [rad]
    aborting = False  # a go-around past max_go_arounds: the flight ends at the pattern
    ga_filtered = [math.nan, math.nan]  # the go-around monitor's low-passed dh and vy
    v_ramp = math.inf  # the lift-off speed ramp's airspeed reference (inf: none)
    if launch_refused:
        outcome = "aborted"
        events.append(Event(0.0, "launch_refused", {"gust_sigma_ms": gusts.sigma,
                                                    "limit_ms": gust_limit}))
    while not kernel.done and not launch_refused:
        t = kernel.t
        ph = machine.phase
        # the tick's measurements, as Python floats (the state changes only in the kernel);
        # the air velocity is the aircraft's (Eq. 20.13) in free flight, unused on the slide
        th1, _, _, dth2, px, py, pz, _, v_body, _, _, theta, psi = x[:H.X_P].tolist()
        wx, wy, wz, ur, vr, wr, vx, vy, vz = H.measure(x, t, wind_t, wind_w)
        if setup.ramp is not None and v_ramp < math.inf:
            v_ramp = setup.ramp.apply(v_ramp, dt_hl, xref, utrim0)
        free = kernel.mode == H.MODE_FREE
        if speeds is not None:
            sigma = gusts.update(wx, wy, dt_hl)
            if free and v_ramp == math.inf and ph is not Phase.TOUCHDOWN:
                v_want = min(v_trim + k_gust * sigma, v_top)
                if abs(v_want - v_margin_ref) > 0.02:  # rewrite the trims only on a change
                    speeds.write(v_want, xref, utrim0)
                    v_margin_ref = v_want
        if free:
            airspeed = math.sqrt(ur * ur + vr * vr + wr * wr)
            if final_schedule is not None and ph is Phase.FINAL:
                final_schedule.gain_at(airspeed, gain)
            elif schedule is not None:
                schedule.gain_at(airspeed, gain)
        if ph is not Phase.FINAL:
            utrim[:] = utrim0
            y_integral = 0.0
        if ph is not Phase.APPROACH and ph is not Phase.FINAL:
            xref[1] = 0.0  # the trim's sideslip (the chapter's approach overrides it)
        # ---- aircraft high level
        if ph is Phase.PATTERN or ph is Phase.CLIMB or ph is Phase.GO_AROUND:
            target = wps.active
            theta_ref, q_ref, psi_ref, _, _ = guidance.step(
                px, py, pz, theta, psi, vx, vy, vz, target.x_m, target.y_m, target.z_m, dt_hl)
            xref[4], xref[7] = theta_ref, q_ref
            if precise:
                err = (psi_ref - psi + math.pi) % (2 * math.pi) - math.pi
                psi_ref = psi + min(max(err, -precise_limit), precise_limit)
            xref[5] = psi_ref
            switched = wps.update(px, py, pz)
            if not switched and _passed(wps, leg_start, px, py):
                wps.index += 1  # a missed corner: go on rather than circle back to it
                switched = True
            if switched:
                leg_start = (x[H.X_PX], x[H.X_PY])
                events.append(Event(t, "waypoint_reached", {"index": float(wps.index - 1)}))
                if ph is Phase.CLIMB:
                    machine.go(t, Phase.PATTERN, "first way point reached")
                elif ph is Phase.GO_AROUND:
                    machine.go(t, Phase.PATTERN, "climbed out after the go-around")
                if wps.finished:
                    machine.go(t, Phase.APPROACH, "base corner reached")
                    final_guidance.reset(guidance.theta_ref, guidance.psi_filtered)
                    chapter_final.reset(guidance.theta_ref, guidance.psi_filtered)
                    align_integral = 0.0
            if aborting and ph is Phase.PATTERN and -pz >= ABORT_HEIGHT_FRACTION * -pattern_z:
                # the landing given up: back in the circuit at its height, a safe hold
                outcome = "aborted"
                events.append(Event(t, "aborted", {"go_arounds": float(go_arounds),
                                                   "altitude_m": -pz}))
                break
        elif ph is Phase.APPROACH or ph is Phase.FINAL:
            if precise:
                d_go = min(max(pattern.aim_x_m - px, cycle.min_lookahead_precise_m),
                           cycle.max_lookahead_precise_m)  # fmt: skip
                beta_y = math.atan2(py, d_go)
                k_i = cycle.k_align_integral_precise
            else:
                beta_y = math.atan2(py, max(-px, 1.0))
                k_i = 0.1 * setup.guidance.k_beta
            if precise or abs(beta_y) < cycle.align_integral_window_rad:
                # conditional integration: the turn onto the final leaves metres of offset,
                # integrated from there the term overshot the axis by a metre (light)
                align_integral -= k_i * beta_y * dt_hl  # Eq. (20.21), beta_y,ref = 0
            align_integral = min(max(align_integral, -0.3), 0.3)
            lookahead = cycle.min_lookahead_precise_m if precise else cycle.min_lookahead_m
            k_align = cycle.k_align_precise if precise else cycle.k_align
            cap = cycle.max_lookahead_precise_m if precise else math.inf
            corr = alignment_heading(px, py, aim.x_m, align_integral, k_align, lookahead, cap)
            set_final_refs(px, py, pz, theta, psi, vx, vy, vz, corr)
            if lateral_velocity:
                # the chapter's LQR tracks the state's velocity, which is over the ground:
                # its lateral error is the drift over the ground, not the sideslip
                xref[1] = vr - v_body
            if ph is Phase.FINAL and final_schedule is not None:
                # the final LQR holds the rails' axis itself: heading reference = the crab
                # angle of the measured cross wind, the offset and its integral fed back
                y_err = min(max(py, -cycle.final_max_offset_m), cycle.final_max_offset_m)
                lim_i = cycle.final_integral_limit_m_s
                y_integral = min(max(y_integral + y_err * dt_hl, -lim_i), lim_i)
                final_schedule.trim_with_position(airspeed, utrim0, y_err, y_integral, utrim)
                xref[5] = -math.asin(min(max(wy / max(airspeed, 1.0), -0.5), 0.5))
            else:
                utrim[:] = utrim0
            if ph is Phase.APPROACH and px > final_start_x:
                machine.go(t, Phase.FINAL, "final: aligned approach to the rails")
                ga_filtered = [math.nan, math.nan]  # the monitor's filters start afresh
                c[H.C_TD_ARMED] = 1.0
            if ph is Phase.FINAL and go_around_on and (
                    go_arounds < cycle.max_go_arounds or cycle.abort_after_go_arounds):
                why = _go_around_reason(x, plant, cycle, design, airspeed, alpha_stall, wx, wy,
                                        wz, ga_filtered, dt_hl, flare_rad)  # fmt: skip
                if why:
                    if go_arounds >= cycle.max_go_arounds:
                        aborting = True
                        why += "; the landing is given up"
                    go_arounds += 1
                    utrim[:] = utrim0  # the final's lateral tracker ends here
                    y_integral = 0.0
                    events.append(Event(t, "go_around", {"attempt": float(go_arounds)}))
                    machine.go(t, Phase.GO_AROUND, why)
                    c[H.C_TD_ARMED] = 0.0
                    climb = Waypoint(x[H.X_PX] + cycle.go_around_climb_m, 0.0,
                                     pattern.corners[0].z_m, pattern.turn_radius_m)  # fmt: skip
                    corners = [climb, *pattern.corners[1:]]
                    if anticipate:
                        corners = anticipated_corners(corners, (x[H.X_PX], x[H.X_PY]),
                                                      wind.speed_ms, setup.trim.airspeed_ms,
                                                      design.turn_rate_rad_s)  # fmt: skip
                    wps = WaypointList(corners)
                    leg_start = (x[H.X_PX], x[H.X_PY])
                    guidance.reset(x[H.X_THETA], x[H.X_PSI])
        if precise and free and ph in ff_phases and cycle.vertical_gust_feedforward > 0.0:
            # the measured vertical gust (air data against GPS, Eq. 20.13) changes the angle
            # of attack by w / V: pitch with it, so the lift and the path over the ground stay
            # as they were (the guidance's laws alone act once the path has bent)
            xref[4] += cycle.vertical_gust_feedforward * wz / max(airspeed, 1.0)
        near_ground = ph is Phase.CLIMB and -pz < cycle.climb_ground_height_m
        if precise and free and near_ground:
            # just off the rails (a gust may have lifted it off early): no height to trade
            # for speed; hold at least the lift-off pitch, within the angle-of-attack margin
            xref[4] = alpha_protected_pitch(max(xref[4], theta_liftoff), theta,
                                            math.atan2(wr, ur), alpha_stall_to,
                                            cycle.protect_alpha_margin_rad)
        elif precise and free and airspeed < protect_speed:
            # envelope protection of the better controllers: near the stall speed the pitch
            # reference may not exceed the present pitch (the LQR then trades height for speed)
            xref[4] = min(xref[4], theta - 0.02)
        if precise and free and energy_speed > 0.0:
            airspeed_lp = airspeed if math.isnan(airspeed_lp) else \
                airspeed_lp + energy_lp_gain * (airspeed - airspeed_lp)
            if ph is Phase.PATTERN or ph is Phase.APPROACH:
                # the thrust has run out (the tether's drag in the far turn): no climb while
                # short of speed, and above the floor trade height, a bounded descent below
                # the level trim's pitch (not below the present pitch, which would ratchet
                # down while the speed stays low)
                xref[4] = min(xref[4], energy_pitch_cap(
                    cycle, airspeed_lp, energy_speed, pz / pattern.corners[0].z_m,
                    setup.trim.alpha_rad))
        if precise and free and ph is not Phase.CLIMB:
            xref[4] = alpha_protected_pitch(xref[4], theta, math.atan2(wr, ur), alpha_stall,
                                            cycle.protect_alpha_margin_rad)
        if free and ph is not Phase.TOUCHDOWN:
            alpha = math.atan2(wr, ur)
            a_lim = alpha_stall_to if ph is Phase.CLIMB else alpha_stall
            stall_time = stall_time + dt_hl if alpha > a_lim else 0.0
            slow = airspeed < stall_speed and t > flight_start + 2.0
            slow_time = slow_time + dt_hl if slow else 0.0
            if stall_time > settings.stall_time_s or (slow and slow_time > cycle.low_speed_time_s):
                outcome = "stall"
                events.append(Event(t, "stall", {"alpha_rad": alpha, "airspeed_ms": airspeed}))
                break
        # ---- ground station high level (local measurements only)
        slide_at_rest = abs(dth2) * r2 < 0.01
        if ph is Phase.ON_SLIDE and gs_state == "takeoff":
            travel = r2 * x[H.X_TH2]
            if retrier.step(t, travel, slide_at_rest, c, dt_hl, events):
                # every attempt stopped on the rails: the aircraft never left the slide, the
                # take-off is given up safely
                outcome = "aborted"
                events.append(Event(t, "no_liftoff"))
                break
        elif gs_state == "braking" and slide_at_rest:
            gs_state = "returning"
            c[H.C_SLIDE_MODE] = H.SLIDE_POSITION
            c[H.C_SLIDE_REF] = rear + r2 * x[H.X_TH2]
            events.append(Event(t, "slide_stop", {"slide_travel_m": r2 * x[H.X_TH2]}))
        elif gs_state == "returning":
            home = rear + cycle.slide_wait_m
            step = RETURN_SPEED_MS * dt_hl
            ref = c[H.C_SLIDE_REF]
            c[H.C_SLIDE_REF] = max(home, ref - step) if ref > home else min(home, ref + step)
            if c[H.C_SLIDE_REF] == home:
                gs_state = "waiting"
        if gs_state == "returning" or gs_state == "waiting":
            lp = l0_init + r1 * th1  # the paid-out length
            armed_length = armed_length or lp > cycle.arm_length_m
            # the approach: from near the down-wind end back inside the approach range
            seen_far = seen_far or lp > design.approach_far_m
            landing = seen_far and lp < design.approach_range_m
            if landing:
                approach_min_lp = min(approach_min_lp, lp)
                if lp > approach_min_lp + cycle.approach_release_m:  # climbing away
                    seen_far, landing, approach_min_lp = False, False, math.inf
            c[H.C_T_REF] = design.landing_tension_N if landing else gsd.tension_ref_N
            c[H.C_T_GAIN] = approach_gain if landing else cycle.winch_tension_gain
            reel_in = max(-x[H.X_DTH1] * r1, 0.0)
            stopping = 1.5 * reel_in**2 / (2.0 * winch_accel)
            if armed_length and lp - stopping <= design.hold_length_m:
                # the winch stops at the hold length; the slide runs at half the speed the
                # tether was reeled in at, so the held tether stays as it is and the pulley
                # meets the aircraft at X = x_winch + hold length
                gs_state = "catch"
                c[H.C_WINCH_MODE] = H.WINCH_HOLD
                c[H.C_WINCH_REF] = (design.hold_length_m - l0_init) / r1
                c[H.C_SLIDE_MODE] = H.SLIDE_SPEED
                c[H.C_SLIDE_REF] = 0.5 * reel_in
                events.append(Event(t, "winch_stop", {"paid_out_m": lp, "reel_in_ms": reel_in}))
        elif gs_state == "catch" and free and H.tension_of(x, p) > hold_max_N:
            # the held winch pays out again: the aircraft is climbing away (a go-around)
            gs_state = "returning"
            armed_length = False
            c[H.C_WINCH_MODE] = H.WINCH_TENSION
            c[H.C_SLIDE_MODE] = H.SLIDE_POSITION
            c[H.C_SLIDE_REF] = rear + r2 * x[H.X_TH2]
            seen_far, approach_min_lp = False, math.inf
            events.append(Event(t, "catch_aborted"))
        if ph is Phase.TOUCHDOWN and slide_at_rest:
            touchdown["slide_stop_x_m"] = rear + r2 * x[H.X_TH2]
            events.append(Event(t, "slide_stop", {"x_m": touchdown["slide_stop_x_m"]}))
            outcome = outcome or "landed"
            break

        # ---- integrate one high-level period
        kernel.tick()
        stop = False
        while (ev := kernel.advance()) != H.EV_NONE:
            t = kernel.t
            if ev == H.EV_LIFTOFF:
                start_free_flight(t, x, c, xref, guidance, machine, events, rear, r2)
                theta_liftoff = float(x[H.X_THETA])
                v_ramp = liftoff_airspeed(setup, x, t, wind_t, wind_w, xref, utrim0)
                utrim[:] = utrim0  # the ramp's first trim from this step on
                flight_start = t
                gs_state = "braking"
                continue
            if ev == H.EV_TOUCHDOWN:
                vx, vy, vz = H.ground_velocity(x)
                xs = rear + r2 * x[H.X_TH2]
                touchdown = {
                    "touchdown_x_m": float(x[H.X_PX]), "touchdown_y_m": float(x[H.X_PY]),
                    "landing_speed_ms": math.hypot(vx, vy), "sink_rate_ms": float(vz),
                    "catch_gap_m": float(x[H.X_PX] - xs - gs.cg_offset_on_slide_m),
                    "slide_speed_at_touchdown_ms": r2 * x[H.X_DTH2],
                    "touchdown_time_s": t,
                }  # fmt: skip
                events.append(Event(t, "touchdown", dict(touchdown)))
                c[H.C_TD_ARMED] = 0.0
                outcome = classify_touchdown(plant, x[H.X_PX], x[H.X_PY], vz, cycle)
                if outcome == "landed":
                    outcome = None  # landed once the slide is at rest with it
                else:
                    stop = True
                    break
                de = H.capture_onto_slide(x, p)
                events.append(Event(t, "capture", {"energy_change_J": de}))
                kernel.mode = H.MODE_ON_SLIDE
                machine.go(t, Phase.TOUCHDOWN, "engaged by the slide")
                gs_state = "captured"
                c[H.C_V_RELEASE] = 1e9  # the cradle's latch holds the aircraft
                c[H.C_SLIDE_MODE] = H.SLIDE_BRAKE
                # the winch line moves with the slide: latch the winch to it
                c[H.C_WINCH_MODE] = H.WINCH_LATCHED
                c[H.C_WINCH_REF] = x[H.X_TH1] - (r2 * x[H.X_TH2]) / r1
                c[H.C_AC_MODE], c[H.C_PROP_ON] = H.AC_HOLD, 0.0
                continue
            outcome = "tether_break" if ev == H.EV_TETHER_BREAK else "crash"
            events.append(Event(t, TERMINAL_EVENTS[ev]))
            stop = True
            break
        if stop:
            break

    t = kernel.t
    if outcome is None:
        outcome = "timeout"
        events.append(Event(t, "timeout"))
    machine.go(t, Phase.DONE, outcome)
    df = kernel.timeseries()
    invariants = _invariants(x0, x, p, setup.trim.residual, settings.energy_tolerance)
    nan = math.nan
    lo = [e for e in events if e.kind == "liftoff"]
    metrics = {
        "touchdown_x_m": touchdown.get("touchdown_x_m", nan),
        "touchdown_y_m": touchdown.get("touchdown_y_m", nan),
        "landing_speed_ms": touchdown.get("landing_speed_ms", nan),
        "sink_rate_ms": touchdown.get("sink_rate_ms", nan),
        "catch_gap_m": touchdown.get("catch_gap_m", nan),
        "slide_stop_x_m": touchdown.get("slide_stop_x_m", nan),
        "peak_tension_N": float(df["tension_N"].max()) if len(df) else 0.0,
        "mean_tension_flight_N": float(df.loc[df["mode"] == H.MODE_FREE, "tension_N"].mean())
        if len(df) else nan,
        "go_arounds": go_arounds,
        "takeoff_retries": retrier.retries,
        "flight_time_s": t,
        "liftoff_distance_m": lo[0].data["slide_travel_m"] if lo else nan,
        "liftoff_speed_ms": lo[0].data["speed_ms"] if lo else nan,
        "turn_radius_m": pattern.turn_radius_m,
        "max_tether_paid_out_m": float(df["tether_paid_out_m"].max()) if len(df) else nan,
    }
    return Result(
        timeseries=df,
        events=events,
        outcome=Outcome(outcome),
        metrics=metrics,
        invariants=invariants,
        settings={
            "aircraft": plant.aircraft.name, "wind_ms": wind.speed_ms, "seed": seed,
            "controller": controller, "dt_s": plan.dt, "high_level_hz": settings.high_level_hz,
            "waypoints": [(w.x_m, w.y_m, w.z_m) for w in pattern.corners],
            "aim_m": (pattern.aim_x_m, 0.0, pattern.aim_z_m),
            # the glide path flown (the better controllers' flare: glide_rise)
            "glide_angle_rad": cycle.glide_angle_rad,
            "flare_m_rad": (cycle.flare_distance_m if precise else 0.0,
                            cycle.glide_angle_rad if flare_rad is None else flare_rad),
            "phases": [(t_, a.value, b.value, why) for t_, a, b, why in machine.history],
        },
    )


def _passed(wps: WaypointList, leg_start: tuple[float, float], px: float, py: float) -> bool:
    """True when the active way point lies behind the aircraft at ``(px, py)`` along its leg
    (a missed corner: switching by proximity alone would make the aircraft circle back to
    it)."""
    if wps.finished:
        return False
    wp = wps.active
    lx, ly = wp.x_m - leg_start[0], wp.y_m - leg_start[1]
    n = math.hypot(lx, ly)
    if n < 1e-6:
        return False
    return ((wp.x_m - px) * lx + (wp.y_m - py) * ly) / n < 0.0


def _go_around_reason(x, plant, cycle, design, airspeed, alpha_stall, wx, wy, wz,
                      filtered: list | None = None, dt: float = 0.04,
                      flare_rad: float | None = None) -> str:
    """Why the final should be aborted now, or '' (the go-around monitor, aircraft side).

    Near the stall (airspeed below ``go_around_stall_margin`` times the stall speed, or the
    angle of attack within 2 deg of the stall): abort at once. Otherwise, between
    ``go_around_window_m`` and ``go_around_last_m`` before the catch point (decided before the
    ground station holds its winch): abort when the aircraft is more than
    ``go_around_dh_m`` above or below the glide line (along X a height error ``dh`` moves the
    touch-down by ``dh / tan(glide)``; above it, the aircraft would reach the pulley still high
    and break the held tether), or when the touch-down predicted by extrapolating its lateral
    position and ground velocity over the time to go lies more than ``go_around_y_m`` off the
    axis.

    ``filtered``: ``[dh, vy]`` low-passed over ``go_around_filter_s`` (updated here at every
    tick of the final, ``dt`` apart; NaN to start): the height error and the lateral ground
    speed the decision uses are then those, not a gust's instant (None: instantaneous).
    """
    to_go = design.pattern.aim_x_m - x[H.X_PX]
    z_line = design.pattern.aim_z_m - glide_rise(cycle, to_go, flare_rad)
    dh = z_line - x[H.X_PZ]  # > 0: above the line
    vx, vy, _ = H.ground_velocity(x)
    if filtered is not None:
        a = min(dt / cycle.go_around_filter_s, 1.0) if cycle.go_around_filter_s > 0 else 1.0
        for k, raw in enumerate((dh, vy)):
            filtered[k] = raw if math.isnan(filtered[k]) else filtered[k] + a * (raw - filtered[k])
        dh, vy = filtered
    if airspeed < cycle.go_around_stall_margin * design.stall_speed_ms:
        return "near the stall speed"
    ur, _, wr = H.air_velocity_body(x, wx, wy, wz)
    if math.atan2(wr, ur) > alpha_stall - math.radians(2.0):
        return "angle of attack near the stall"
    before_catch = cycle.catch_x_m - x[H.X_PX]
    if not cycle.go_around_last_m <= before_catch <= cycle.go_around_window_m:
        return ""
    if abs(dh) > cycle.go_around_dh_m:
        return f"{dh:+.2f} m off the glide line"
    tgo = min(max(to_go, 0.0) / max(vx, 1.0), cycle.go_around_horizon_s)
    yp = x[H.X_PY] + vy * tgo
    if abs(yp) > cycle.go_around_y_m:
        return f"predicted touch-down at Y = {yp:.2f} m"
    return ""
