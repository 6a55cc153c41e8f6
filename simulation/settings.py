"""The settings of a run and of a full cycle: frozen dataclasses, a unit and a reason per field.

Below both the plant scaling (:mod:`simulation.plant.scaling`, which sizes them for a design)
and the runs that use them (:mod:`simulation.run`, :mod:`simulation.cycle`). The measurements
behind the defaults are in docs/simulation.md, which the fields cite.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import Any, ClassVar

from simulation.control.guidance import GuidanceGains
from simulation.control.phases import Phase
from simulation.errors import SimulationParameterError

__all__ = ["RunSettings", "CycleSettings", "FLAT_NAMES", "GROUPS", "MAX_LAUNCH_GUST_LIMIT_MS",
           "with_launch_limit"]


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
    #: the winch's tension set-point in flight (None: :func:`design_ground_station`'s 10 % of
    #: the weight) [N]
    tension_ref_N: float | None = None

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
        for name in ("takeoff_travel_m", "initial_slack_m", "liftoff_speed_ramp_ms2",
                     "tension_ref_N"):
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


#: the largest launch decision's gust limit accepted (above MIL-F-8785C severe's sigma) [m/s]
MAX_LAUNCH_GUST_LIMIT_MS = 10.0


def _tuple(value):
    """A sequence as a tuple of floats (None stays), so that equal settings hash alike."""
    return None if value is None else tuple(float(v) for v in value)


@dataclass(frozen=True)
class CircuitSettings:
    """The circuit flown after the climb-out (docs/simulation.md, "The cycle's settings")."""

    PREFIX: ClassVar[str] = ""
    #: bank limit the circuit is sized with (turn radius V^2 / (g tan phi)) [rad]
    bank_limit_rad: float = math.radians(30.0)
    #: the circuit's altitude above the rails [m]
    pattern_altitude_m: float = 25.0
    #: climb-out angle that places the first corner [rad]
    climb_angle_rad: float = math.radians(7.0)
    #: better controllers: a corner is switched earlier by a tail wind's drift over the turn
    turn_anticipation: bool = True

    def __post_init__(self) -> None:
        if not 0.0 < self.bank_limit_rad < math.radians(60.0):
            raise SimulationParameterError("bank_limit_rad", self.bank_limit_rad, "(0, 60) deg")
        if not 5.0 <= self.pattern_altitude_m <= 200.0:
            raise SimulationParameterError(
                "pattern_altitude_m", self.pattern_altitude_m, "within [5, 200] m")


@dataclass(frozen=True)
class GlideSettings:
    """The glide path of the approach and final, with the better controllers' flare."""

    PREFIX: ClassVar[str] = ""
    #: glide angle of the approach [rad]
    glide_angle_rad: float = math.radians(4.5)
    #: better controllers: the last metres before the aim point flown on a shallower line
    #: (0: no flare) [m]
    flare_distance_m: float = 10.0
    #: ... at the angle that sinks this at the nominal ground speed [m/s]
    flare_sink_rate_ms: float = 0.55
    #: the chapter's glide aims this far before the catch point (the cradle height must be
    #: reached before the pulley is) [m]
    aim_lead_m: float = 1.0
    #: the same for the better controllers, which track the glide line closely [m]
    aim_lead_precise_m: float = 0.5
    #: the glide aims this far below the cradle height, so that it reaches it [m]
    aim_below_cradle_m: float = 0.02
    #: better controllers: the glide line is tracked at a point this far ahead [m]
    glide_lookahead_m: float = 6.0
    #: better controllers: the glide line is met from below, capped at the circuit's altitude
    glide_from_below: bool = True


@dataclass(frozen=True)
class FinalSettings:
    """The final: its start and the better controllers' final LQR."""

    PREFIX: ClassVar[str] = "final_"
    #: better controllers: k_gamma of Eq. (20.18) in the final [1/s]
    k_gamma: float = 10.0
    #: the approach's and final's path angle divides by the ground speed floored at this [m/s]
    min_ground_speed_ms: float = 1.0
    #: better controllers: Bryson scales of the final LQR's lateral offset and its integral
    #: [m], [m s]
    position_scales: tuple[float, float] = (0.1, 0.2)
    #: better controllers: the offset fed to the final LQR is limited to this [m]
    max_offset_m: float = 1.0
    #: ... and its integral to this [m s]
    integral_limit_m_s: float = 0.5
    #: the final starts this far (along X) before the catch point [m]
    distance_m: float = 60.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "position_scales", _tuple(self.position_scales))


@dataclass(frozen=True)
class ChapterSettings:
    """The chapter's controller in the cycle: its one LQR and its final."""

    PREFIX: ClassVar[str] = "chapter_"
    #: the LQR's lateral velocity error in the approach and final is the velocity over the
    #: ground (the chapter's state) rather than the sideslip
    ground_lateral_velocity: bool = True
    #: k_gamma of Eq. (20.18) in the approach and final [1/s]
    final_k_gamma: float = 5.0
    #: Bryson scales of the LQR's states [u, v, w, phi, theta, psi, p, q, r] for the whole
    #: cycle (None: the take-off run's) [m/s, rad, rad/s]
    state_scales: tuple[float, ...] | None = (1.0, 0.2, 1.0, 0.3, 0.1, 0.02, 1.0, 0.5, 1.0)
    #: limit of the heading error passed to the LQR (None: the guidance gains') [rad]
    heading_error_rad: float | None = 0.1
    #: Bryson scale of the LQR's rudder input (None: the take-off run's 0.3 rad) [rad]
    rudder_scale_rad: float | None = 0.15
    #: when set, the heading-error limit is derived so that the LQR's steady turn at the
    #: pattern airspeed banks this much (a sized design: the heavy preset's 0.55 rad) [rad]
    turn_bank_rad: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "state_scales", _tuple(self.state_scales))
        if self.state_scales is not None and (
                len(self.state_scales) != 9 or not all(v > 0.0 for v in self.state_scales)):
            raise SimulationParameterError(
                "chapter_state_scales", self.state_scales,
                "9 positive Bryson scales [u, v, w, phi, theta, psi, p, q, r]")
        for name in ("heading_error_rad", "rudder_scale_rad"):
            value = getattr(self, name)
            if value is not None and not value > 0.0:
                raise SimulationParameterError(f"chapter_{name}", value, "> 0 or None")


@dataclass(frozen=True)
class ApproachSettings:
    """The ground station's approach tension: the winch eases off while the aircraft glides
    home, told by the paid-out length."""

    PREFIX: ClassVar[str] = "approach_"
    #: the tension held in the approach, in weights of the aircraft [-]
    tension_fraction: float = 0.02
    #: ... once the paid-out length falls below this fraction of the distance to the last
    #: corner [-]
    range_fraction: float = 0.85
    #: ... after it came near the down-wind end: this fraction of the distance to it [-]
    far_fraction: float = 0.9
    #: ... until the paid-out length grows again by this (a go-around climbing away) [m]
    release_m: float = 20.0


@dataclass(frozen=True)
class StationSettings:
    """The ground station's catch: the hold length, the winch's tension, the slide."""

    PREFIX: ClassVar[str] = ""
    #: design catch point on the rails (the pulley meets the aircraft there) [m]
    catch_x_m: float = 1.5
    #: the cradle engages an aircraft whose centre of mass comes within this of the pulley,
    #: even above the cradle height (0: only at the cradle height) [m]
    catch_reach_m: float = 0.35
    #: slide waiting position during the flight, ahead of the rails' rear end [m]
    slide_wait_m: float = 0.3
    #: the approach's tension-feedback gain keeps the flight's pull (1 + G) T_ref on a slack
    #: tether
    keep_slack_pull: bool = True
    #: the ground station arms its catch once the paid-out length has exceeded this [m]
    arm_length_m: float = 50.0
    #: tension above which the held winch pays out again (climbing away), in weights [-]
    hold_max_tension_weights: float = 2.5
    #: the held winch brakes on its full-torque stopping curve (a sized design's winch)
    winch_hold_brake: bool = False
    #: gain G of the winch's tension feedback in flight [-]
    winch_tension_gain: float = 20.0
    #: the catch's slide slows as the tension rises past this, and stops at twice it, in
    #: weights (0: it keeps its speed; a sized design: 0.5, below the hold's 2.5): a slide
    #: running at half the reel-in speed outran a light aircraft slowing in a head wind, and
    #: the taut tether's tension read as a go-around [-]
    catch_soft_tension_weights: float = 0.0
    #: the winch holds a longer tether by the way the slide loses while it speeds up,
    #: (v_slide^2 / a_slide), so that the slack pulley still meets the aircraft at the catch
    #: point (a sized design; the presets' slide is at speed within centimetres): a small
    #: fast design met the lagging pulley 4 m early, still above its cradle, and overran it
    catch_slide_lag: bool = False
    #: the winch holds only when the tether's elevation at the pulley (its angle sensor) puts
    #: the aircraft within the go-around monitor's height limit (``go_around_dh_m``) above
    #: the glide line at its distance, and a hold is released when it climbs above it (a
    #: sized design; off: the paid-out length alone): a go-around climbing low over a
    #: long-rail station otherwise met the held winch (at twice the limit a 20 m wing's
    #: go-around, 7 m above the line, was still held) [-]
    hold_glide_check: bool = False

    def __post_init__(self) -> None:
        if not (math.isfinite(self.catch_soft_tension_weights)
                and self.catch_soft_tension_weights >= 0.0):
            raise SimulationParameterError("catch_soft_tension_weights",
                                           self.catch_soft_tension_weights, ">= 0 (0: off)")


@dataclass(frozen=True)
class AlignSettings:
    """The alignment law of the approach and final (Eqs. 20.19-20.21)."""

    PREFIX: ClassVar[str] = ""
    #: proportional gain of the alignment law, the chapter controller's [-]
    k_align: float = 16.0
    #: ... the better controllers' [-]
    k_align_precise: float = 1.0
    #: gain of the integral (Eq. 20.21) term, better controllers (chapter: 0.1 k_beta) [1/s]
    k_align_integral_precise: float = 0.5
    #: chapter controller: the integral runs only while |beta_y| is below this [rad]
    align_integral_window_rad: float = 0.01
    #: the alignment law's distance to go is floored at this, chapter controller [m]
    min_lookahead_m: float = 60.0
    #: ... better controllers, which align the course over the ground [m]
    min_lookahead_precise_m: float = 20.0
    #: better controllers: the distance to go is capped at this [m]
    max_lookahead_precise_m: float = 40.0


@dataclass(frozen=True)
class ProtectionSettings:
    """The better controllers' envelope protections (and the stall check's low-speed time)."""

    PREFIX: ClassVar[str] = ""
    #: below this multiple of the stall speed the pitch reference is held under the pitch [-]
    protect_speed_factor: float = 1.2
    #: within this of the stall angle of attack the pitch reference is lowered by the
    #: excess [rad]
    protect_alpha_margin_rad: float = math.radians(4.0)
    #: the pitch reference rises by this times the measured vertical gust over the airspeed
    #: (0: off) [-]
    vertical_gust_feedforward: float = 1.0
    #: ... in these phases
    vertical_gust_feedforward_phases: tuple[str, ...] = ("climb", "pattern", "approach", "final",
                                                         "go_around")
    #: in the climb below this height the pitch reference is at least the lift-off pitch [m]
    climb_ground_height_m: float = 3.0
    #: airspeed below the 1-g stall speed for longer than this ends the flight a stall [s]
    low_speed_time_s: float = 0.0
    #: the cradle's latch opens at this fraction of the still-air lift-off speed as
    #: airspeed along the rails [-]
    release_airspeed_fraction: float = 0.9
    #: ... and at most at this multiple of it, whatever the head wind (0: no cap, the
    #: presets'; the head wind otherwise adds to the latch's airspeed) [-]
    release_airspeed_cap: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.release_airspeed_cap) and self.release_airspeed_cap >= 0.0):
            raise SimulationParameterError("release_airspeed_cap", self.release_airspeed_cap,
                                           ">= 0 (0: no cap)")
        object.__setattr__(self, "vertical_gust_feedforward_phases",
                           tuple(str(v) for v in self.vertical_gust_feedforward_phases))
        for name in self.vertical_gust_feedforward_phases:
            if name.upper() not in Phase.__members__:
                raise SimulationParameterError(
                    "vertical_gust_feedforward_phases", name,
                    f"phases among {[p.value for p in Phase]}")


@dataclass(frozen=True)
class EnergySettings:
    """The better controllers' energy protection: short of speed, trade height for it."""

    PREFIX: ClassVar[str] = "energy_"
    #: it acts below this fraction of the pattern trim's airspeed (0: off) [-]
    speed_fraction: float = 0.9
    #: ... the airspeed low-passed over this [s]
    filter_s: float = 1.0
    #: the pitch reference drops this much per m/s of the shortfall [rad/(m/s)]
    pitch_gain: float = 0.25
    #: ... at most this [rad]
    max_pitch_rad: float = 0.25
    #: ... above this fraction of the circuit's altitude [-]
    floor_fraction: float = 0.6
    #: ... fading out over this fraction of it above the floor [-]
    fade_fraction: float = 0.1

    def __post_init__(self) -> None:
        for name in ("fade_fraction", "floor_fraction"):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0.0 <= value <= 1.0):
                raise SimulationParameterError(f"energy_{name}", value,
                                               "within [0, 1] of the circuit's altitude")


@dataclass(frozen=True)
class GoAroundSettings:
    """The go-around monitor of the final (``scheduled+go-around``)."""

    PREFIX: ClassVar[str] = "go_around_"
    #: the monitor checks the approach from this far before the catch point [m]
    window_m: float = 40.0
    #: height off the glide line above this aborts [m]
    dh_m: float = 0.3
    #: the climb-out aims at the pattern altitude this far ahead [m]
    climb_m: float = 100.0
    #: the monitor decides no later than this far before the catch point [m]
    last_m: float = 30.0
    #: time constant of the low-pass of the height error and lateral ground speed (0: none) [s]
    filter_s: float = 0.0
    #: predicted |Y| at touch-down above this aborts [m]
    y_m: float = 0.5
    #: ... extrapolated over the time to go, at most this long [s]
    horizon_s: float = 1.0
    #: airspeed below this multiple of the stall speed aborts [-]
    stall_margin: float = 1.1
    #: at most this many aborted approaches [-]
    max_go_arounds: int = field(default=2, metadata={"flat": "max_go_arounds"})
    #: past them the landing is given up (ends ``aborted`` in the circuit) rather than flown
    abort_after_go_arounds: bool = field(default=True, metadata={"flat": "abort_after_go_arounds"})

    def __post_init__(self) -> None:
        if self.max_go_arounds < 0:
            raise SimulationParameterError("max_go_arounds", self.max_go_arounds, ">= 0")


@dataclass(frozen=True)
class GustSettings:
    """The launch decision and the optional gust margin, from the measured turbulence."""

    PREFIX: ClassVar[str] = ""
    #: better controllers: above this gust intensity in the wind record the aircraft stays
    #: on the rails (0: always launch) [m/s]
    launch_gust_limit_ms: float = 1.8
    #: better controllers, an option (0: off): the airspeed reference rises by this many
    #: measured gust intensities sigma [-]
    gust_margin_sigmas: float = 0.0
    #: ... never above this multiple of the pattern trim's airspeed [-]
    gust_margin_max_factor: float = 1.1
    #: the ground station's record of the wind before the take-off [s]
    gust_record_s: float = 300.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.launch_gust_limit_ms)
                and 0.0 <= self.launch_gust_limit_ms <= MAX_LAUNCH_GUST_LIMIT_MS):
            raise SimulationParameterError(
                "launch_gust_limit_ms", self.launch_gust_limit_ms,
                f"within [0, {MAX_LAUNCH_GUST_LIMIT_MS:g}] m/s (0: always launch)")


@dataclass(frozen=True)
class ScheduleSettings:
    """The better controllers' LQR, gain-scheduled on airspeed."""

    PREFIX: ClassVar[str] = ""
    #: design airspeeds of the schedule, multiples of the pattern airspeed [-]
    schedule_speed_factors: tuple[float, ...] = (0.8, 0.9, 1.0, 1.15, 1.3, 1.5, 1.75)
    #: Bryson scales of its states [u, v, w, phi, theta, psi, p, q, r] [m/s, rad, rad/s]
    schedule_state_scales: tuple[float, ...] = (1.0, 1.0, 0.5, 0.2, 0.05, 0.1, 1.0, 0.5, 1.0)
    #: the heading error passed to the LQR is limited to this [rad]
    precise_heading_error_rad: float = 0.2
    #: when set, the limit is derived so that the LQR's steady turn at the pattern airspeed
    #: banks this much (a sized design: the heavy preset's 0.35 rad) [rad]
    turn_bank_rad: float | None = None

    def __post_init__(self) -> None:
        for name in ("schedule_speed_factors", "schedule_state_scales"):
            object.__setattr__(self, name, _tuple(getattr(self, name)))


#: the groups of :class:`CycleSettings`: attribute -> class
GROUPS = {
    "circuit": CircuitSettings, "glide": GlideSettings, "final": FinalSettings,
    "chapter": ChapterSettings, "approach": ApproachSettings, "station": StationSettings,
    "align": AlignSettings, "protection": ProtectionSettings, "energy": EnergySettings,
    "go_around": GoAroundSettings, "gusts": GustSettings, "schedule": ScheduleSettings,
}


def _flat_names() -> dict[str, tuple[str | None, str]]:
    """Flat name (the CLIs', the job parameters', the stored runs') -> (group, field); the
    one place the two spellings meet. Top-level fields map to (None, name)."""
    out: dict[str, tuple[str | None, str]] = {}
    for group, cls in GROUPS.items():
        for f in fields(cls):
            out[f.metadata.get("flat", cls.PREFIX + f.name)] = (group, f.name)
    for name in ("max_sink_rate_ms", "takeoff_retries", "max_flight_s"):
        out[name] = (None, name)
    return out


@dataclass(frozen=True)
class CycleSettings:
    """Settings of the cycle beyond those of the take-off (:class:`RunSettings`), in groups.

    Each field's meaning and unit is its ``#:`` line; the measurements behind the values are
    in docs/simulation.md, "The cycle's settings", by flat name. ``CycleSettings.from_flat``
    and :meth:`replace_flat` take the flat names, :meth:`flat` gives them.
    """

    circuit: CircuitSettings = field(default_factory=CircuitSettings)
    glide: GlideSettings = field(default_factory=GlideSettings)
    final: FinalSettings = field(default_factory=FinalSettings)
    chapter: ChapterSettings = field(default_factory=ChapterSettings)
    approach: ApproachSettings = field(default_factory=ApproachSettings)
    station: StationSettings = field(default_factory=StationSettings)
    align: AlignSettings = field(default_factory=AlignSettings)
    protection: ProtectionSettings = field(default_factory=ProtectionSettings)
    energy: EnergySettings = field(default_factory=EnergySettings)
    go_around: GoAroundSettings = field(default_factory=GoAroundSettings)
    gusts: GustSettings = field(default_factory=GustSettings)
    schedule: ScheduleSettings = field(default_factory=ScheduleSettings)
    #: sink rate above this at touch-down is a crash [m/s]
    max_sink_rate_ms: float = 2.0
    #: aborted take-off runs retried before the flight counts as failed [-]
    takeoff_retries: int = 8
    #: longest flight before a timeout [s]
    max_flight_s: float = 900.0

    def __post_init__(self) -> None:
        bank = self.circuit.bank_limit_rad
        for name, value in (("turn_bank_rad", self.schedule.turn_bank_rad),
                            ("chapter_turn_bank_rad", self.chapter.turn_bank_rad)):
            if value is not None and not 0.0 < value < bank:
                raise SimulationParameterError(name, value, "within (0, bank_limit_rad) or None")
        if not self.max_flight_s > 0.0:
            raise SimulationParameterError("max_flight_s", self.max_flight_s, "> 0")

    @classmethod
    def from_flat(cls, **values: Any) -> CycleSettings:
        """The defaults with ``values`` given by flat name (``go_around_dh_m=0.1``)."""
        return cls().replace_flat(**values)

    def replace_flat(self, **values: Any) -> CycleSettings:
        """A copy with ``values`` changed, by flat name; an unknown name is an error."""
        groups: dict[str, dict[str, Any]] = {}
        top: dict[str, Any] = {}
        for name, value in values.items():
            if name not in FLAT_NAMES:
                raise SimulationParameterError("cycle", name,
                                               "a field of CycleSettings (its flat name)")
            group, key = FLAT_NAMES[name]
            if group is None:
                top[key] = value
            else:
                groups.setdefault(group, {})[key] = value
        changes = {g: replace(getattr(self, g), **kw) for g, kw in groups.items()}
        return replace(self, **changes, **top)

    def flat(self) -> dict[str, Any]:
        """Every field by its flat name."""
        return {name: getattr(self, key) if group is None else getattr(getattr(self, group), key)
                for name, (group, key) in FLAT_NAMES.items()}


#: flat name -> (group, field) of :class:`CycleSettings` (top-level fields: (None, name))
FLAT_NAMES = _flat_names()



def with_launch_limit(cycle: CycleSettings | None, limit_ms: float | None) -> CycleSettings:
    """``cycle`` (None: the defaults) with another launch decision (None: as it is)."""
    cycle = cycle or CycleSettings()
    if limit_ms is None:
        return cycle
    return cycle.replace_flat(launch_gust_limit_ms=float(limit_ms))
