"""The settings of a run and of a full cycle: frozen dataclasses, a unit and a reason per field.

Below both the plant scaling (:mod:`simulation.plant.scaling`, which sizes them for a design)
and the runs that use them (:mod:`simulation.run`, :mod:`simulation.cycle`). The measurements
behind the defaults are in docs/simulation.md, which the fields cite.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from simulation.control.guidance import GuidanceGains
from simulation.control.phases import Phase
from simulation.errors import SimulationParameterError

__all__ = ["RunSettings", "CycleSettings", "MAX_LAUNCH_GUST_LIMIT_MS", "with_launch_limit"]


@dataclass(frozen=True)
class RunSettings:
    """Numerical and high-level settings of a run."""

    #: integration step of the fixed-step RK4 kernel (controllers sampled at the same rate) [s]
    dt_s: float = 2e-3
    #: rate of the high-level logic (phases, guidance, set-points) [Hz]
    high_level_hz: float = 25.0
    #: log every n-th step
    log_every: int = 5
    #: lift coefficient of the climb trim the LQR is designed on (chapter: about 0.6) [-]
    climb_lift_coefficient: float = 0.6
    #: flaps kept during the climb-out (None: the take-off setting) [rad]
    climb_flaps_rad: float | None = None
    #: first way point, ahead along the rails and up [m] (X, Z with Z down)
    climb_waypoint_m: tuple[float, float] = (250.0, -30.0)
    #: angle of attack beyond the stall for longer than this ends the run as a stall [s]
    stall_time_s: float = 0.5
    #: relative tolerance of the energy balance reported with the run [-]
    energy_tolerance: float = 0.01
    #: the cradle's latch opens at this fraction of the still-air lift-off speed (0: no latch;
    #: lift-off then happens whenever lift equals weight, even at rest in a gust) [-]
    release_speed_fraction: float = 0.6
    #: aborted take-offs (the slide stopped with the aircraft on it) retried this many times
    #: (the take-off run; the full cycle uses ``CycleSettings.takeoff_retries``)
    takeoff_retries: int = 3
    #: pause at the rear end before a retry [s]
    retry_wait_s: float = 1.0
    #: ground station: slide travel of the take-off step from the rear end, the brake
    #: supervisor's margin before the front end, the tether's slack on the slide [m]
    #: (None: :func:`design_ground_station`'s defaults for Table 20.2's 5 m rails)
    takeoff_travel_m: float | None = None
    brake_margin_m: float | None = None
    initial_slack_m: float | None = None
    #: the high-level guidance gains (None: :class:`GuidanceGains`' defaults)
    guidance: GuidanceGains | None = None
    #: Bryson scales of the take-off run's LQR states (None: ``DEFAULT_STATE_SCALES``)
    lqr_state_scales: tuple[float, ...] | None = None
    #: after lift-off the LQR's airspeed reference climbs from the lift-off airspeed to the
    #: climb trim's at this rate, with the level trims along the way as its references of
    #: u, w, elevator and thrust (None: the climb trim at once, the presets' way) [m/s^2]
    liftoff_speed_ramp_ms2: float | None = None
    #: thrust trim of the LQR along the lift-off speed ramp, a fraction of the peak thrust
    #: (take-off power; None: the level trims' thrust) [-]
    liftoff_thrust_fraction: float | None = None
    #: the slide's position loop is designed with the aircraft on the slide (None/False:
    #: on drum and slide alone, Table 20.2's 1.8 times lighter than loaded; a sized design's
    #: cradle carries 5-6 times its own mass, and the loop designed empty overshot the rear
    #: end on a retried take-off)
    slide_loop_with_aircraft: bool = False

    def __post_init__(self) -> None:
        if not 1e-4 <= self.dt_s <= 0.01:
            raise SimulationParameterError("dt_s", self.dt_s, "within [1e-4, 0.01] s")
        if not 1.0 <= self.high_level_hz <= 200.0:
            raise SimulationParameterError("high_level_hz", self.high_level_hz, "within [1, 200]")
        if self.log_every < 1:
            raise SimulationParameterError("log_every", self.log_every, "an integer >= 1")
        if not 0.0 <= self.release_speed_fraction < 1.0:
            raise SimulationParameterError(
                "release_speed_fraction", self.release_speed_fraction, "within [0, 1)"
            )
        if self.takeoff_retries < 0:
            raise SimulationParameterError("takeoff_retries", self.takeoff_retries, ">= 0")
        for name in ("takeoff_travel_m", "initial_slack_m", "liftoff_speed_ramp_ms2"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0.0):
                raise SimulationParameterError(name, value, "a finite number > 0 or None")
        if self.brake_margin_m is not None and not (math.isfinite(self.brake_margin_m)
                                                    and self.brake_margin_m >= 0.0):
            raise SimulationParameterError("brake_margin_m", self.brake_margin_m,
                                           "a finite number >= 0 or None")
        if self.liftoff_thrust_fraction is not None and not 0.0 < self.liftoff_thrust_fraction \
                <= 1.0:
            raise SimulationParameterError("liftoff_thrust_fraction",
                                           self.liftoff_thrust_fraction, "within (0, 1] or None")
        if self.lqr_state_scales is not None:
            scales = tuple(float(v) for v in self.lqr_state_scales)
            if len(scales) != 9 or not all(v > 0.0 and math.isfinite(v) for v in scales):
                raise SimulationParameterError("lqr_state_scales", self.lqr_state_scales,
                                               "9 positive Bryson scales or None")
            object.__setattr__(self, "lqr_state_scales", scales)


@dataclass(frozen=True)
class CycleSettings:
    """Settings of the cycle beyond those of the take-off (:class:`RunSettings`)."""

    #: bank limit the circuit is sized with (turn radius V^2 / (g tan phi)) [rad]
    bank_limit_rad: float = math.radians(30.0)
    #: pattern altitude above the rails [m]
    pattern_altitude_m: float = 25.0
    #: climb-out angle that places the first corner [rad]
    climb_angle_rad: float = math.radians(7.0)
    #: glide angle of the approach [rad]
    glide_angle_rad: float = math.radians(4.5)
    #: better controllers: the last ``flare_distance_m`` before the aim point are flown on a
    #: shallower line, at the angle that sinks ``flare_sink_rate_ms`` at the nominal ground
    #: speed (trim airspeed less the measured mean wind; never steeper than the glide; the
    #: line above joins it, lowered by the difference): a vertical gust adds its speed to the
    #: sink rate at touch-down, and on the 4.5-deg line the heavy aircraft's 1.2-1.3 m/s sink
    #: in still air left 0.7 m/s to the 2 m/s limit, less than the +/-1 m/s of the chapter's
    #: zero-wind gusts; in a 6 m/s head wind the light aircraft sinks 0.35 m/s on the glide
    #: line, and a fixed 2-deg flare (0.16 m/s) let down-gusts put it 3-4 m short of the rails
    #: [m], [m/s] (0 m: no flare)
    flare_distance_m: float = 10.0
    flare_sink_rate_ms: float = 0.55
    #: design catch point on the rails (the pulley meets the aircraft there) [m]
    catch_x_m: float = 1.5
    #: the cradle engages an aircraft whose centre of mass comes within this distance of the
    #: pulley even above the cradle height (0: only at the cradle height) [m]
    catch_reach_m: float = 0.35
    #: the glide aims this far before the catch point: the aircraft must reach the cradle
    #: height before the pulley does (passing over a held tether breaks it) [m]. Chapter
    #: controller: 1.0 m puts its mean touch-down near the rails' centre (1.5 m: 0.3-0.7 m
    #: behind it, and the heavy aircraft's short landings fell off the rails' rear end)
    aim_lead_m: float = 1.0
    #: the same for the better controllers (they track the glide line closely) [m]
    aim_lead_precise_m: float = 0.5
    #: the glide aims this far below the cradle height, so that it reaches it [m]
    aim_below_cradle_m: float = 0.02
    #: better controllers: the glide line is tracked at a point this far ahead [m]
    glide_lookahead_m: float = 6.0
    #: better controllers: the glide line is capped at the pattern altitude (intercepted from
    #: below rather than climbed to)
    glide_from_below: bool = True
    #: better controllers: k_gamma of Eq. (20.18) in the final [1/s]
    final_k_gamma: float = 10.0
    #: chapter controller, approach and final: the LQR's lateral velocity error is the
    #: state's body velocity v over the ground (the chapter's state) rather than the sideslip
    chapter_ground_lateral_velocity: bool = True
    #: chapter controller: k_gamma of Eq. (20.18) in the approach and final [1/s]
    chapter_final_k_gamma: float = 5.0
    #: chapter controller: Bryson scales of its one LQR's states [u, v, w, phi, theta, psi, p,
    #: q, r] for the whole cycle (None: the take-off run's, DEFAULT_STATE_SCALES). The chapter
    #: gives no weights; with the take-off's loose lateral ones (v 2 m/s, psi 0.3 rad) the
    #: aircraft drifted with each 2-s lateral gust and the light one touched down off the
    #: rails in 8-78 % of the flights (std Y 0.12-0.56 m). Holding the heading and the
    #: lateral velocity over the ground tightly rejects the drift; tighter still (psi
    #: 0.015 rad) made the heavy aircraft's yaw oscillate in some flights
    chapter_state_scales: tuple[float, ...] | None = (1.0, 0.2, 1.0, 0.3, 0.1, 0.02, 1.0, 0.5, 1.0)
    #: chapter controller: limit of the heading error passed to its LQR (None: the guidance
    #: gains' max_heading_error_rad); with the tight heading weight above, the 0.5 rad of the
    #: take-off run banked the heavy aircraft past 90 deg in the first turn [rad]
    chapter_heading_error_rad: float | None = 0.1
    #: chapter controller: Bryson scale of its LQR's rudder input (the take-off run's: 0.3 rad)
    #: [rad]. With 0.3 and the tight heading weight above the heavy aircraft's yaw loop had
    #: closed-loop poles at -27 +/- 26j rad/s and went into a rudder-saturated limit cycle
    #: in fast (0.1-s) gusts; a dearer rudder turns through the bank instead
    chapter_rudder_scale_rad: float | None = 0.15
    #: approach and final (all controllers): the path angle over the ground divides by
    #: the ground speed floored at this (the climb and pattern: 5 m/s); in a 6 m/s head wind
    #: gust the light aircraft's ground speed fell to 2 m/s, the floored angle read half the
    #: true descent and it touched down 3.3 m short [m/s]
    final_min_ground_speed_ms: float = 1.0
    #: better controllers: Bryson scales of the final LQR's lateral offset from the rails'
    #: axis and of its integral [m], [m s]
    final_position_scales: tuple[float, float] = (0.1, 0.2)
    #: better controllers: the offset fed to the final LQR is limited to this [m], its
    #: integral to this [m s]
    final_max_offset_m: float = 1.0
    final_integral_limit_m_s: float = 0.5
    #: the final starts this far (along X) before the catch point [m]
    final_distance_m: float = 60.0
    #: slide waiting position during the flight, ahead of the rails' rear end [m]
    slide_wait_m: float = 0.3
    #: approach tension: once the paid-out length has come near the down-wind leg's far end
    #: (``approach_far_fraction`` of the distance from the winch to that corner, the farthest
    #: of the circuit) and then falls below ``approach_range_fraction`` of the distance to
    #: the last corner (the aircraft glides home), the winch holds this fraction of the
    #: aircraft's weight, until the paid-out length grows again by ``approach_release_m``
    #: (a go-around climbing away) [-], [-], [-], [m].
    #: The tether pulls the gliding aircraft towards the rails: at the flight's 10 % that pull
    #: exceeds the drag left over on a 4.5-deg glide and the aircraft accelerated from its
    #: 14.8 m/s trim to 21 m/s (heavy); 50 % was tried, to let the tether guide the final, and
    #: broke it when the winch stopped
    approach_tension_fraction: float = 0.02
    approach_range_fraction: float = 0.85
    approach_far_fraction: float = 0.9
    approach_release_m: float = 20.0
    #: the tension-feedback gain G in the approach keeps (1 + G) T_ref, the pull with which a
    #: slack tether is reeled in, that of the flight [-]
    keep_slack_pull: bool = True
    #: the ground station arms its catch once the paid-out length has exceeded this [m]
    arm_length_m: float = 50.0
    #: tension above which the held winch pays out again (aircraft climbing away), in
    #: weights of the aircraft [-] (light 29 N, heavy 62 N)
    hold_max_tension_weights: float = 2.5
    #: the held winch brakes on its full-torque stopping curve rather than on its PD's
    #: switching line (a sized design's winch stops over metres; the presets' in centimetres,
    #: where the PD alone is enough)
    winch_hold_brake: bool = False
    #: gain G of the winch's tension feedback in flight: a slack tether is reeled in with
    #: (1 + G) times the set-point, fast enough to follow the aircraft's turns [-]
    winch_tension_gain: float = 20.0
    #: proportional gain of the alignment law (Eq. 20.20's beta_y): ``k_align`` the chapter
    #: controller's, ``k_align_precise`` the better controllers' [-]. Chapter: with its 60-m
    #: floor, 0.28 rad of heading per metre of offset. Measured over 24 flights per case with
    #: the tight LQR above, the light aircraft's std Y at 6 m/s was 0.11 / 0.07 / 0.045 /
    #: 0.036 / 0.027 m at 4 / 8 / 12 / 16 / 24; 16 keeps the position loop (about 3 rad/s
    #: light, 4 rad/s heavy) below the heading loop's
    k_align: float = 16.0
    k_align_precise: float = 1.0
    #: gain of the integral (Eq. 20.21) term, chapter: 0.1 k_beta; better controllers [1/s]
    k_align_integral_precise: float = 0.5
    #: chapter controller: the integral of Eq. (20.21) runs only while |beta_y| is below this
    #: [rad] (conditional integration, anti-windup)
    align_integral_window_rad: float = 0.01
    #: the alignment law's distance to go is floored at this [m]
    min_lookahead_m: float = 60.0
    #: the same for the better controllers, which align the course over the ground [m]
    min_lookahead_precise_m: float = 20.0
    #: better controllers: the distance to go of the alignment law is capped at this [m]
    max_lookahead_precise_m: float = 40.0
    #: better controllers, in ``vertical_gust_feedforward_phases``: the pitch reference rises
    #: by this times the measured vertical gust over the airspeed, w / V (air data against GPS,
    #: Eq. 20.13; positive down: a down-gust pitches up), which keeps the angle of attack, so
    #: the lift and the path over the ground (0: off) [-]. A 0.5-s vertical gust of 1 m/s moved
    #: the heavy aircraft 0.1-0.2 m off its line, 3-5 m along the rails on the 2.1-deg flare:
    #: in 0.5-s gusts 359 of 400 development flights landed without it, 388 with it in the
    #: final, 397 in every phase of free flight (docs/simulation.md, "Turbulence"); in the
    #: climb it ended the take-offs a down-gust put back on the ground (14 of 800 before)
    vertical_gust_feedforward: float = 1.0
    vertical_gust_feedforward_phases: tuple[str, ...] = ("climb", "pattern", "approach", "final",
                                                         "go_around")
    #: sink rate above this at touch-down is a crash [m/s]
    max_sink_rate_ms: float = 2.0
    #: aborted take-off runs retried before the flight counts as failed (a run aborts when a
    #: down-gust keeps the lift under the weight up to the speed at which the slide can still
    #: stop; with +/-1 m/s vertical gusts about a third of the heavy aircraft's runs do, so
    #: the take-off CLI's 3 retries failed about 1 flight in 50) [-]
    takeoff_retries: int = 8
    #: longest flight before a timeout [s]
    max_flight_s: float = 900.0
    #: better controllers: below this multiple of the stall speed the pitch reference is held
    #: under the present pitch (envelope protection) [-]
    protect_speed_factor: float = 1.2
    #: better controllers, in the circuit and the approach above ``energy_floor_fraction`` of
    #: the circuit's altitude (at 0.8 the heavy aircraft had descended to it at the far corner
    #: and stalled there): when the airspeed,
    #: low-passed over ``energy_filter_s`` (a gust's dip is not a trend), falls below
    #: ``energy_speed_fraction`` of the pattern trim, the pitch reference drops below the
    #: level trim's pitch by ``energy_pitch_gain`` per m/s of the shortfall (at most
    #: ``energy_max_pitch_rad``): the aircraft trades height for speed when its thrust runs
    #: out (0: off) [-], [s], [rad/(m/s)], [rad]. In the turn onto the base leg, 380-400 m
    #: from the winch, the tether's drag across it saturated the light aircraft's 8 N of
    #: thrust even in still air, and holding the height it slowed from 9.9 to 7.9 m/s
    #: (stall 6.3 m/s): in 0.5-s gusts at 6 m/s a quarter of its flights stalled there
    energy_speed_fraction: float = 0.9
    energy_filter_s: float = 1.0
    energy_pitch_gain: float = 0.25
    energy_max_pitch_rad: float = 0.25
    energy_floor_fraction: float = 0.6
    #: ... the descent fades out over this fraction of the circuit's altitude above the
    #: floor, and below it the pitch reference stays at most the level trim's (no climb
    #: while short of speed) [-]. Without it, in light turbulence the light aircraft reached
    #: the floor at the far corner, the approach's glide law pitched it up at 1.4 rad/s to
    #: 0.52 rad to regain the glide line 11 m above, and it stalled (development seed 4848)
    energy_fade_fraction: float = 0.1
    #: better controllers: within this of the stall angle of attack the pitch reference is
    #: lowered by the excess (envelope protection against gusts) [rad]
    protect_alpha_margin_rad: float = math.radians(4.0)
    #: better controllers, the launch decision: when the ground station's record of the wind
    #: before the take-off (``gust_record_s``) has a horizontal gust intensity sigma above
    #: this, the aircraft stays on the rails and the flight ends ``aborted`` (0: always
    #: launch) [m/s]. Measured on the presets (docs/simulation.md, "Turbulence"): both land
    #: about 95 % of their flights in MIL-F-8785C light turbulence (the record's sigma
    #: 1.05-1.61 m/s in 199 of 200 records), while in moderate (2.1-3.2 m/s) a third to a
    #: half of their flights stalled, crashed or broke the tether; 1.8 m/s lies between.
    #: A sized design's scales with its pattern airspeed
    #: (``simulation.plant.scaling.ScalingRules.launch_gust_fraction``)
    launch_gust_limit_ms: float = 1.8
    #: better controllers: in the climb below this height the pitch reference is at least
    #: the lift-off pitch (angle-of-attack protected) and the low-speed protection, which
    #: trades height for speed, waits: a gust lifted the heavy aircraft off at 9.3 m/s in
    #: still air, the protection pitched it down and it sank from 0.15 m onto the ground [m]
    climb_ground_height_m: float = 3.0
    #: airspeed below the 1-g stall speed (after the first 2 s of flight) for longer than
    #: this ends the flight as a stall, whatever the angle of attack [s]
    low_speed_time_s: float = 0.0
    #: go-around: maximum number of aborted approaches; after them a further reason to go
    #: around aborts the landing (``abort_after_go_arounds``) or is ignored (it lands)
    max_go_arounds: int = 2
    #: go-around: past ``max_go_arounds`` the aircraft climbs away once more and the flight
    #: ends ``aborted`` at the pattern altitude (a safe hold: landed elsewhere or retried
    #: later), rather than landing regardless into what made it go around
    abort_after_go_arounds: bool = True
    #: better controllers, an option (off: 0): the airspeed reference rises above the pattern
    #: trim by this many measured horizontal gust intensities sigma
    #: (:mod:`simulation.control.gusts`) [-]. Measured with 2.5 (docs/simulation.md,
    #: "Turbulence"): the light aircraft's stalls in 0.5-s gusts at 6 m/s are thrust-limited
    #: at the circuit's far corner, where a faster flight needs more of the thrust it lacks;
    #: the presets' turns degrade above 1.1-1.2 times the trim speed, and the 10 m sized
    #: design's final drifted 1.5 m off the axis; so the default leaves it off
    gust_margin_sigmas: float = 0.0
    #: ... and never above this multiple of the pattern trim's airspeed [-]
    gust_margin_max_factor: float = 1.1
    #: the ground station's record of the wind before the take-off: the launch decision's and
    #: the gust estimate's; over 60 s the sigma of MIL-F-8785C light and moderate records
    #: overlapped (1-99 %: 0.81-1.73 and 1.62-3.46 m/s), over 300 s they do not [s]
    gust_record_s: float = 300.0
    #: better controllers: the cradle's latch opens at this fraction of the still-air lift-off
    #: speed as airspeed along the rails (never below the take-off run's latch,
    #: ``RunSettings.release_speed_fraction`` of it as slide speed in the nominal wind): at
    #: 0.6 a gust lifted the light aircraft off at 6.5 m/s in still air and it sank back
    #: onto the ground [-]
    release_airspeed_fraction: float = 0.9
    #: go-around: the monitor checks the approach from this far before the catch point [m]
    go_around_window_m: float = 40.0
    #: go-around: height off the glide line above this aborts [m]
    go_around_dh_m: float = 0.3
    #: go-around: the climb-out aims at the pattern altitude this far ahead [m]
    go_around_climb_m: float = 100.0
    #: go-around: the monitor decides no later than this far before the catch point [m]
    go_around_last_m: float = 30.0
    #: go-around: time constant of the low-pass of the height error and the lateral ground
    #: speed the monitor decides on (0: their instant values, the default) [s]. Measured on
    #: the light aircraft's ten 0.5-s-gust flights at 6 m/s (docs/simulation.md,
    #: "Turbulence"): 1 s let 5 land and 4 touch down off the rails, 0.3 s and 0 s aborted 9
    #: and 10 of them; an off-rails touch-down is a failure, an abort is safe
    go_around_filter_s: float = 0.0
    #: go-around: predicted |Y| at touch-down above this aborts [m]; the prediction
    #: extrapolates the lateral ground speed over the time to go, at most this long [s].
    #: The decision falls 30-40 m before the catch, 3-8 s before the touch-down, time the
    #: final's lateral tracker has to correct: with 0.2 m (the rails' half-width) 6 of the
    #: light aircraft's ten flights in 0.5-s gusts at 6 m/s aborted on lateral gust
    #: readings, and with the check at 1 m the same flights touched down within 0.07 m of
    #: the axis (docs/simulation.md, "Turbulence")
    go_around_y_m: float = 0.5
    go_around_horizon_s: float = 1.0
    #: go-around: airspeed below this multiple of the stall speed aborts [-]
    go_around_stall_margin: float = 1.1
    #: better controllers: a corner is switched earlier by the tail wind's drift over the turn
    #: onto the next leg, ``w_tail dpsi / omega``: ``omega`` the turn rate of the LQR's steady
    #: turn at the heading-error limit and the pattern airspeed, ``w_tail`` the mean wind's
    #: component along the leg (the wind the ground station measured; in still air and on
    #: legs across or into the wind the corners are unchanged). Without
    #: it, in a 6 m/s wind the presets finished the turn onto the base leg 55-100 m beyond its
    #: corner, 430-530 m from the winch, where the tether's drag across the base leg (1/4 of
    #: 1/2 rho C_d d l v^2, 7 N on the light aircraft at 430 m) left its 8 N of thrust too
    #: little and it stalled (0.5-s gusts: 13 of 40 flights at 6 m/s)
    turn_anticipation: bool = True
    #: design airspeeds of the scheduled LQR, as multiples of the pattern airspeed [-]
    schedule_speed_factors: tuple[float, ...] = (0.8, 0.9, 1.0, 1.15, 1.3, 1.5, 1.75)
    #: Bryson scales of the scheduled LQR's states [u, v, w, phi, theta, psi, p, q, r]
    schedule_state_scales: tuple[float, ...] = (1.0, 1.0, 0.5, 0.2, 0.05, 0.1, 1.0, 0.5, 1.0)
    #: the better controllers' heading error passed to the LQR is limited to this (their
    #: tighter heading loop would otherwise bank into a stall in the turn onto the final) [rad]
    precise_heading_error_rad: float = 0.2
    #: when set, the heading-error limits passed to the LQRs (``precise_heading_error_rad``,
    #: ``chapter_heading_error_rad``) are derived instead, so that the LQR's steady turn at the
    #: pattern airspeed banks this much (:func:`~simulation.control.schedule.steady_turn_bank`);
    #: a sized design sets it to the heavy preset's 0.35 rad, so that it turns the circuit's
    #: radius whatever its roll response (None: the limits as given) [rad]
    turn_bank_rad: float | None = None
    #: the same for the chapter controller's one LQR (a sized design: the heavy preset's
    #: 0.55 rad) [rad]
    chapter_turn_bank_rad: float | None = None

    def __post_init__(self) -> None:
        # tuples, so that equal settings hash alike (the design is cached on them)
        for name in ("final_position_scales", "schedule_speed_factors", "schedule_state_scales",
                     "chapter_state_scales"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))
        object.__setattr__(self, "vertical_gust_feedforward_phases",
                           tuple(str(v) for v in self.vertical_gust_feedforward_phases))
        for name in self.vertical_gust_feedforward_phases:
            if name.upper() not in Phase.__members__:
                raise SimulationParameterError(
                    "vertical_gust_feedforward_phases", name,
                    f"phases among {[p.value for p in Phase]}")
        if not 0.0 < self.bank_limit_rad < math.radians(60.0):
            raise SimulationParameterError("bank_limit_rad", self.bank_limit_rad, "(0, 60) deg")
        if not 5.0 <= self.pattern_altitude_m <= 200.0:
            raise SimulationParameterError(
                "pattern_altitude_m", self.pattern_altitude_m, "within [5, 200] m"
            )
        if self.chapter_state_scales is not None and (
                len(self.chapter_state_scales) != 9
                or not all(v > 0.0 for v in self.chapter_state_scales)):
            raise SimulationParameterError(
                "chapter_state_scales", self.chapter_state_scales,
                "9 positive Bryson scales [u, v, w, phi, theta, psi, p, q, r]")
        for name in ("chapter_heading_error_rad", "chapter_rudder_scale_rad"):
            value = getattr(self, name)
            if value is not None and not value > 0.0:
                raise SimulationParameterError(name, value, "> 0 or None")
        for name in ("turn_bank_rad", "chapter_turn_bank_rad"):
            value = getattr(self, name)
            if value is not None and not 0.0 < value < self.bank_limit_rad:
                raise SimulationParameterError(name, value, "within (0, bank_limit_rad) or None")
        if not (math.isfinite(self.launch_gust_limit_ms)
                and 0.0 <= self.launch_gust_limit_ms <= MAX_LAUNCH_GUST_LIMIT_MS):
            raise SimulationParameterError(
                "launch_gust_limit_ms", self.launch_gust_limit_ms,
                f"within [0, {MAX_LAUNCH_GUST_LIMIT_MS:g}] m/s (0: always launch)")
        for name in ("energy_fade_fraction", "energy_floor_fraction"):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0.0 <= value <= 1.0):
                raise SimulationParameterError(name, value,
                                               "within [0, 1] of the circuit's altitude")
        if self.max_go_arounds < 0:
            raise SimulationParameterError("max_go_arounds", self.max_go_arounds, ">= 0")
        if not self.max_flight_s > 0.0:
            raise SimulationParameterError("max_flight_s", self.max_flight_s, "> 0")


#: the largest launch decision's gust limit accepted (above MIL-F-8785C severe's sigma) [m/s]
MAX_LAUNCH_GUST_LIMIT_MS = 10.0


def with_launch_limit(cycle: CycleSettings | None, limit_ms: float | None) -> CycleSettings:
    """``cycle`` (None: the defaults) with another launch decision (None: as it is)."""
    cycle = cycle or CycleSettings()
    if limit_ms is None:
        return cycle
    return replace(cycle, launch_gust_limit_ms=float(limit_ms))
