"""One simulated run: the take-off and the climb-out (Sect. 20.5).

The full cycle (:mod:`simulation.cycle`: ``run_flight``, ``flight_row``) builds on this module;
this module imports nothing of it.

The high level (phase machine, guidance, ground-station set-points) runs here in Python at
``high_level_hz``; between its updates the compiled kernel
(:func:`simulation.plant.hybrid.advance`) integrates the plant with the low-level controllers at
every step. The kernel returns early at the lift-off instant, so the propeller starts and the
slide brakes exactly then, not at the next high-level tick.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import NamedTuple

import numpy as np
import pandas as pd

from simulation.control.ground_station import GroundStationDesign, design_ground_station
from simulation.control.guidance import Guidance, GuidanceGains, Waypoint, WaypointList
from simulation.control.linearize import linearize
from simulation.control.lqr import DEFAULT_STATE_SCALES, LqrDesign, bryson_weights, lqr
from simulation.control.phases import Phase, PhaseMachine
from simulation.control.trim import Trim, find_trim
from simulation.errors import SimulationParameterError
from simulation.plant import hybrid as H
from simulation.plant.airframe import (
    FOAM_168,
    Airframe,
    airframe_coefficients,
    cl_max,
    lift_coefficient,
)
from simulation.plant.params import PlantParams
from simulation.plant.presets import plant_preset
from simulation.plant.wind import Disturbance, WindField, wind_at
from simulation.result import Event, InvariantReport, Outcome, Result
from simulation.settings import RunSettings

__all__ = [
    "RunSettings",
    "ControllerSetup",
    "controller_arrays",
    "design_controllers",
    "lqr_input_scales",
    "run_takeoff",
    "simulate",
]


@dataclass(frozen=True)
class ControllerSetup:
    """Everything designed before a run: ground-station loops, trim, LQR, guidance gains."""

    ground_station: GroundStationDesign
    trim: Trim
    lqr: LqrDesign
    guidance: GuidanceGains = field(default_factory=GuidanceGains)
    #: slide speed at which the cradle's latch opens (0: no latch) [m/s]
    release_speed_ms: float = 0.0
    #: level trims from the lift-off to the climb airspeed, for the lift-off speed ramp
    #: (``RunSettings.liftoff_speed_ramp_ms2``), or None
    ramp: TrimTable | None = None


@dataclass(frozen=True)
class TrimTable:
    """Level trims at increasing airspeeds: the LQR's references along the lift-off ramp."""

    #: airspeeds [m/s], increasing; the last is the climb trim's
    airspeeds_ms: tuple[float, ...]
    #: the LQR states [u, v, w, phi, theta, psi, p, q, r] and inputs [aileron, elevator,
    #: rudder, thrust] of each trim
    states: tuple[tuple[float, ...], ...]
    inputs: tuple[tuple[float, ...], ...]
    #: rate of the ramp [m/s^2]
    rate_ms2: float
    #: thrust trim while the ramp lasts (None: the level trims'); take-off power [N]
    thrust_N: float | None = None

    @cached_property
    def _columns(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[np.ndarray]]:
        # the tables as arrays once, not at every tick of the ramp
        st, ip = np.asarray(self.states), np.asarray(self.inputs)
        return (np.asarray(self.airspeeds_ms), st[:, 0].copy(), st[:, 2].copy(),
                [ip[:, j].copy() for j in range(4)])

    def write(self, v_ref: float, xref: np.ndarray, utrim: np.ndarray) -> None:
        """The trim interpolated at the airspeed ``v_ref`` (held at the table's ends) into
        ``xref`` (u, w) and ``utrim``."""
        v, u_col, w_col, input_cols = self._columns
        xref[0] = np.interp(v_ref, v, u_col)
        xref[2] = np.interp(v_ref, v, w_col)
        for j in range(4):
            utrim[j] = np.interp(v_ref, v, input_cols[j])

    def apply(self, v_ref: float, dt: float, xref: np.ndarray, utrim: np.ndarray) -> float:
        """Advance the airspeed reference ``v_ref`` by one period ``dt`` and write the
        interpolated trim into ``xref`` (u, w) and ``utrim``; returns the new reference
        (``inf`` once the climb trim is reached: the ramp is over)."""
        v, u_col, w_col, input_cols = self._columns
        v_ref = min(max(v_ref, v[0]) + self.rate_ms2 * dt, v[-1])
        xref[0] = np.interp(v_ref, v, u_col)
        xref[2] = np.interp(v_ref, v, w_col)
        for j in range(4):
            utrim[j] = np.interp(v_ref, v, input_cols[j])
        if self.thrust_N is not None and v_ref < v[-1]:
            utrim[3] = self.thrust_N
        return math.inf if v_ref >= v[-1] else v_ref


def speed_table(p: np.ndarray, coeffs: np.ndarray, trim: Trim, top_ms: float,
                n: int = 6) -> TrimTable:
    """Level trims from ``trim``'s airspeed up to ``top_ms`` (those without a trim skipped):
    the references of a faster flight (the cycle's gust margin)."""
    speeds = [trim.airspeed_ms]
    states = [tuple(float(a) for a in trim.aircraft_state)]
    inputs = [tuple(float(a) for a in trim.aircraft_input)]
    for v in np.linspace(trim.airspeed_ms, top_ms, n)[1:]:
        try:
            t = find_trim(p, coeffs, float(v), trim.flaps_rad)
        except SimulationParameterError:
            continue
        speeds.append(float(v))
        states.append(tuple(float(a) for a in t.aircraft_state))
        inputs.append(tuple(float(a) for a in t.aircraft_input))
    return TrimTable(tuple(speeds), tuple(states), tuple(inputs), 0.0)


def _trim_table(p: np.ndarray, coeffs: np.ndarray, flaps: float, v_low: float,
                trim: Trim, rate: float, thrust_N: float | None = None) -> TrimTable | None:
    """Level trims from ``v_low`` up to the climb trim (those without a trim are skipped), or
    None when the aircraft leaves the slide at the climb speed or faster (no ramp to fly)."""
    if not v_low < trim.airspeed_ms:
        return None
    speeds, states, inputs = [], [], []
    for v in np.linspace(v_low, trim.airspeed_ms, 7)[:-1]:
        try:
            t = find_trim(p, coeffs, float(v), flaps)
        except SimulationParameterError:
            continue
        speeds.append(float(v))
        states.append(tuple(float(a) for a in t.aircraft_state))
        inputs.append(tuple(float(a) for a in t.aircraft_input))
    speeds.append(trim.airspeed_ms)
    states.append(tuple(float(a) for a in trim.aircraft_state))
    inputs.append(tuple(float(a) for a in trim.aircraft_input))
    return TrimTable(tuple(speeds), tuple(states), tuple(inputs), rate, thrust_N)


#: speed of the slide's return to the rear end before a retried take-off [m/s]
RETURN_SPEED_MS = 1.0
#: the return stops this far ahead of the rear end (the loop's overshoot stays on the rails) [m]
RETURN_CLEARANCE_M = 0.03
#: the return's reference slows down at this rate before the rear end [m/s^2]: a reference
#: that stopped dead from 1 m/s made the slide loop of a light sized design (its slide heavy
#: against the aircraft) overshoot the rear end by more than the 5 cm the rails allow
RETURN_DECEL_MS2 = 0.25


@dataclass
class TakeoffRetries:
    """Supervisor of an aborted take-off (slide at rest, no lift-off): return the slide to the
    rear end on a reference ramp (the winch stays latched and reels in), wait, and try again.

    Shared by the take-off run and the full cycle; :meth:`step` runs at the high-level rate.
    """

    #: rear end of the slide's travel [m]
    rear_m: float
    #: take-off travel of the slide's step reference [m]
    takeoff_travel_m: float
    #: attempts allowed after the first [-]
    max_retries: int
    #: pause at the rear end before the next attempt [s]
    wait_s: float
    state: str = "run"
    start_s: float = 0.0
    retries: int = 0
    wait_until_s: float = 0.0

    def step(self, t: float, travel_m: float, at_rest: bool, c: np.ndarray, dt_hl: float,
             events: list[Event]) -> bool:
        """Advance the supervisor; True when the last attempt was aborted (give up)."""
        if self.state == "run" and t > self.start_s + 0.1 and at_rest:
            # the take-off step ended (or the supervisor braked) without lift-off
            events.append(Event(t, "takeoff_aborted", {"slide_travel_m": travel_m}))
            if self.retries >= self.max_retries:
                return True
            self.retries += 1
            self.state = "return"
            c[H.C_SLIDE_REF] = self.rear_m + travel_m
        elif self.state == "return":
            home = self.rear_m + RETURN_CLEARANCE_M
            left = max(0.0, c[H.C_SLIDE_REF] - home)
            speed = min(RETURN_SPEED_MS, math.sqrt(2.0 * RETURN_DECEL_MS2 * left) + 0.02)
            c[H.C_SLIDE_REF] = max(home, c[H.C_SLIDE_REF] - speed * dt_hl)
            if c[H.C_SLIDE_REF] == home and at_rest and travel_m < 2 * RETURN_CLEARANCE_M:
                self.state, self.wait_until_s = "wait", t + self.wait_s
        elif self.state == "wait" and t >= self.wait_until_s:
            self.state, self.start_s = "run", t
            c[H.C_SLIDE_REF] = self.rear_m + self.takeoff_travel_m
            events.append(Event(t, "takeoff_retry", {"attempt": float(self.retries + 1)}))
        return False


def lqr_input_scales(plant: PlantParams) -> tuple[float, float, float, float]:
    """Bryson scales of the LQR's inputs: aileron, elevator, rudder [rad], thrust [N]."""
    return (0.2, 0.2, 0.3, 0.5 * plant.aircraft.peak_thrust_N)


def design_controllers(
    plant: PlantParams, settings: RunSettings, airframe: Airframe = FOAM_168,
    state_scales: tuple[float, ...] | None = None, rudder_scale_rad: float | None = None,
) -> ControllerSetup:
    """Ground-station gains, climb trim and LQR for ``plant``; the LQR's Bryson scales are
    ``state_scales`` (None: DEFAULT_STATE_SCALES) and :func:`lqr_input_scales` with the
    rudder's replaced by ``rudder_scale_rad`` when given."""
    if not plant.environment.air_density_kg_m3 > 0.0:
        raise SimulationParameterError(
            "air_density_kg_m3", plant.environment.air_density_kg_m3, "> 0 to design the LQR"
        )
    overrides = {name: getattr(settings, name) for name in
                 ("takeoff_travel_m", "brake_margin_m", "initial_slack_m", "tension_ref_N")
                 if getattr(settings, name) is not None}
    if settings.slide_loop_with_aircraft:
        overrides["slide_design_mass_kg"] = plant.aircraft.mass_kg
    gsd = design_ground_station(plant, **overrides)
    p = H.pack_plant(plant, gsd.initial_slack_m, airframe.slide_pitch_rad)
    coeffs = airframe_coefficients(airframe)
    flaps = airframe.takeoff_flaps_rad if settings.climb_flaps_rad is None else (
        settings.climb_flaps_rad
    )
    env = plant.environment
    v_climb = math.sqrt(
        2.0 * plant.aircraft.mass_kg * env.gravity_m_s2
        / (env.air_density_kg_m3 * airframe.area_m2 * settings.climb_lift_coefficient)
    )
    trim = find_trim(p, coeffs, v_climb, flaps)
    a, b = linearize(p, coeffs, trim)
    inputs = list(lqr_input_scales(plant))
    if rudder_scale_rad is not None:
        inputs[2] = rudder_scale_rad
    q, r = bryson_weights(state_scales or settings.lqr_state_scales or DEFAULT_STATE_SCALES,
                          inputs)
    cl_slide = float(lift_coefficient(airframe.slide_pitch_rad, airframe.takeoff_flaps_rad, 0.0,
                                      coeffs))
    v_liftoff = math.sqrt(
        2.0 * plant.aircraft.mass_kg * env.gravity_m_s2
        / (env.air_density_kg_m3 * airframe.area_m2 * cl_slide)
    )
    ramp = None
    if settings.liftoff_speed_ramp_ms2 is not None:
        # from the lowest airspeed the aircraft can leave the slide at (the cradle's latch)
        v_low = settings.release_speed_fraction * v_liftoff or v_liftoff
        ramp = _trim_table(p, coeffs, flaps, v_low, trim, settings.liftoff_speed_ramp_ms2,
                           settings.liftoff_thrust_fraction * plant.aircraft.peak_thrust_N
                           if settings.liftoff_thrust_fraction is not None else None)
    return ControllerSetup(
        ground_station=gsd,
        trim=trim,
        lqr=lqr(a, b, q, r),
        guidance=settings.guidance or GuidanceGains(),
        release_speed_ms=settings.release_speed_fraction * v_liftoff,
        ramp=ramp,
    )


def _timeseries(log: np.ndarray, phases: np.ndarray) -> pd.DataFrame:
    cols = ["t_s", *H.STATE_NAMES, *H.INPUT_NAMES, "tension_N", "tether_paid_out_m",
            "tether_length_m", "slide_x_m", "slide_speed_ms", "power_M1_W", "power_M2_W",
            "power_onboard_W", "mode", "airspeed_ms", "alpha_rad", "beta_rad",
            "lift_minus_weight_N"]
    df = pd.DataFrame(log, columns=cols)
    df["mode"] = df["mode"].astype(int)
    df["phase"] = pd.Categorical.from_codes(phases, categories=[ph.value for ph in Phase])
    df["altitude_m"] = -df["pZ_m"]
    return df.set_index("t_s")


def controller_arrays(
    plant: PlantParams, setup: ControllerSetup, airframe: Airframe = FOAM_168
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Kernel arrays ``(c, cs, gain, xref, utrim)`` for the start of a take-off.

    ``c``: controller set-points and gains (``C_*``), slide on its take-off step, winch latched,
    surfaces held, propeller off; ``cs``: surface/thrust states (take-off flaps);
    ``gain``, ``xref``, ``utrim``: the LQR about the climb trim.
    """
    gsd, gs = setup.ground_station, plant.ground_station
    c = np.zeros(H.NC)
    c[H.C_SLIDE_MODE] = H.SLIDE_POSITION
    c[H.C_SLIDE_REF] = gs.rear_end_x_m + gsd.takeoff_travel_m
    c[H.C_SLIDE_KP], c[H.C_SLIDE_KD] = gsd.slide.kp_Nm_rad, gsd.slide.kd_Nms_rad
    c[H.C_SLIDE_LIMIT], c[H.C_BRAKE_ON] = gsd.brake_limit_x_m, 1.0
    c[H.C_WINCH_MODE] = H.WINCH_LATCHED
    c[H.C_WINCH_KP], c[H.C_WINCH_KD] = gsd.winch.kp_Nm_rad, gsd.winch.kd_Nms_rad
    c[H.C_T_REF], c[H.C_T_GAIN] = gsd.tension_ref_N, gsd.tension_gain
    c[H.C_T_ZETA] = gsd.tension_damping_ratio
    c[H.C_AC_MODE], c[H.C_PROP_ON] = H.AC_HOLD, 0.0
    c[H.C_FLAPS_CMD] = airframe.takeoff_flaps_rad
    c[H.C_ELE_SLIDE] = 0.0
    c[H.C_V_RELEASE] = setup.release_speed_ms
    cs = np.zeros(H.NCS)
    cs[H.CS_FLP] = airframe.takeoff_flaps_rad
    gain = np.array(setup.lqr.gain, order="C")  # a copy: the scheduled LQR writes into it
    xref = setup.trim.aircraft_state.copy()
    utrim = setup.trim.aircraft_input.copy()
    return c, cs, gain, xref, utrim


class StepPlan(NamedTuple):
    """The fixed-step schedule and the preallocated log of one simulation."""

    dt: float
    #: integration steps in all, and per high-level period
    n_total: int
    chunk: int
    #: the high-level period [s]
    dt_hl: float
    log: np.ndarray
    phase_of_row: np.ndarray
    phase_codes: dict


def step_plan(settings: RunSettings, duration_s: float) -> StepPlan:
    """Steps of ``settings.dt_s`` over ``duration_s``, the high level every ``chunk`` steps,
    a log row every ``settings.log_every`` steps (with rows to spare for the event rows)."""
    dt = settings.dt_s
    n_total = int(round(duration_s / dt))
    chunk = max(1, int(round(1.0 / (settings.high_level_hz * dt))))
    n_log = n_total // settings.log_every + 16
    return StepPlan(dt, n_total, chunk, chunk * dt, np.zeros((n_log, H.NLOG)),
                    np.zeros(n_log, dtype=np.int8), {ph: i for i, ph in enumerate(Phase)})


#: kernel events that end a run, and the names of the events recorded for them
TERMINAL_EVENTS = {
    H.EV_TETHER_BREAK: "tether_break",
    H.EV_SLIDE_OVERRUN: "slide_overrun",
    H.EV_GROUND: "ground_contact",
    H.EV_NONFINITE: "non_finite_state",
}


#: the take-off run's outcome of each terminal kernel event
_TERMINAL_OUTCOMES = {
    H.EV_TETHER_BREAK: Outcome.TETHER_BREAK,
    H.EV_SLIDE_OVERRUN: Outcome.SLIDE_OVERRUN,
    H.EV_GROUND: Outcome.CRASH,
    H.EV_NONFINITE: Outcome.CRASH,
}


class KernelRun:
    """The compiled kernel's integration state between two high-level ticks (time, mode,
    step count, log row) around the arrays it works in, for the take-off run and the full
    cycle alike.

    Per tick: :meth:`tick` with the steps to run, then :meth:`advance` until it returns
    ``H.EV_NONE``; each call runs the steps left, stops at the kernel's first event (lift-off,
    touch-down, or one of :data:`TERMINAL_EVENTS`), and labels the rows logged since the last
    call with ``machine``'s phase at that moment, i.e. before the caller handles the event."""

    def __init__(self, plan: StepPlan, x: np.ndarray, p: np.ndarray, coeffs: np.ndarray,
                 arrays: tuple, wind_t: np.ndarray, wind_w: np.ndarray,
                 machine: PhaseMachine, log_every: int) -> None:
        self.plan, self.x, self.p, self.coeffs = plan, x, p, coeffs
        self.c, self.cs, self.gain, self.xref, self.utrim = arrays
        self.wind_t, self.wind_w = wind_t, wind_w
        self.machine, self.log_every = machine, log_every
        self.t, self.mode, self.row, self.steps = 0.0, H.MODE_ON_SLIDE, 0, 0
        self.n_total = plan.n_total
        self._left, self._row0 = 0, 0
        # rows from _segment on are labelled with _phase once the phase changes (or at the
        # end): one slice assignment per phase rather than one per kernel call
        self._segment, self._phase = 0, machine.phase

    @property
    def done(self) -> bool:
        return self.steps >= self.n_total

    def tick(self) -> None:
        """Start a high-level period: its steps, at most those left in the run."""
        self._left = min(self.plan.chunk, self.n_total - self.steps)
        self._row0 = self.row

    def advance(self) -> int:
        """Run the tick's steps left up to the next event; returns it (``H.EV_NONE``: the
        tick is over)."""
        ev = H.EV_NONE
        if self._left > 0:
            s0 = self.steps
            self.t, self.mode, ev, self.row, self.steps = H.advance(
                self.x, self.t, self.mode, self._left, self.plan.dt, self.p, self.coeffs,
                self.c, self.gain, self.xref, self.utrim, self.cs, self.wind_t, self.wind_w,
                self.plan.log, self.row, self.log_every, self.steps,
            )
            self._left -= self.steps - s0
        if self.machine.phase is not self._phase:
            self._label(self._row0)
            self._phase = self.machine.phase
        self._row0 = self.row
        return ev

    def _label(self, end: int) -> None:
        """Label the rows from the present segment's start to ``end`` with its phase."""
        self.plan.phase_of_row[self._segment:end] = self.plan.phase_codes[self._phase]
        self._segment = end

    def stop(self) -> None:
        """End the run: no steps after the present one."""
        self.n_total = self.steps
        self._left = 0

    def timeseries(self) -> pd.DataFrame:
        """The logged rows as the run's time series."""
        self._label(self.row)
        return _timeseries(self.plan.log[:self.row], self.plan.phase_of_row[:self.row])


def start_free_flight(t: float, x: np.ndarray, c: np.ndarray, xref: np.ndarray,
                      guidance: Guidance, machine: PhaseMachine, events: list[Event],
                      rear: float, r2: float) -> float:
    """Lift-off (the kernel stopped where lift equals weight): record it, switch to the climb,
    brake the slide, hand the winch to tension feedback, start the LQR and the propeller from
    the present attitude. Returns the slide's position [m]."""
    xs = rear + r2 * x[H.X_TH2]
    events.append(Event(t, "liftoff", {
        "slide_travel_m": xs - rear, "speed_ms": r2 * x[H.X_DTH2], "x_m": x[H.X_PX]}))
    machine.go(t, Phase.CLIMB, "lift equals weight")
    c[H.C_SLIDE_MODE] = H.SLIDE_BRAKE
    c[H.C_WINCH_MODE] = H.WINCH_TENSION
    c[H.C_AC_MODE], c[H.C_PROP_ON] = H.AC_LQR, 1.0
    guidance.reset(x[H.X_THETA], x[H.X_PSI])
    xref[4], xref[5] = x[H.X_THETA], x[H.X_PSI]
    return xs


def liftoff_airspeed(setup: ControllerSetup, x: np.ndarray, t: float, wind_t: np.ndarray,
                     wind_w: np.ndarray, xref: np.ndarray, utrim: np.ndarray) -> float:
    """At lift-off: the lift-off speed ramp's first airspeed reference (the airspeed now),
    its references written into ``xref`` and ``utrim``; ``inf`` without a ramp."""
    if setup.ramp is None:
        return math.inf
    ur, vr, wr = H.air_velocity_body(x, *wind_at(t, wind_t, wind_w))
    return setup.ramp.apply(math.sqrt(ur * ur + vr * vr + wr * wr), 0.0, xref, utrim)


def simulate(
    plant: PlantParams,
    wind: WindField,
    duration_s: float,
    settings: RunSettings = RunSettings(),
    seed: int | None = None,
    airframe: Airframe = FOAM_168,
    setup: ControllerSetup | None = None,
) -> Result:
    """Take-off and climb-out of ``plant`` in ``wind`` for ``duration_s``."""
    if not (math.isfinite(duration_s) and 0.05 <= duration_s <= 600.0):
        raise SimulationParameterError("duration", duration_s, "within [0.05, 600] s")
    setup = setup or design_controllers(plant, settings, airframe)
    gsd = setup.ground_station
    gs = plant.ground_station
    p = H.pack_plant(plant, gsd.initial_slack_m, airframe.slide_pitch_rad)
    coeffs = airframe_coefficients(airframe)
    rng = np.random.default_rng(seed) if seed is not None else None
    wind_t, wind_w = wind.table(duration_s + 1.0, rng)
    _, alpha_stall = cl_max(airframe, airframe.takeoff_flaps_rad)

    plan = step_plan(settings, duration_s)
    dt, dt_hl = plan.dt, plan.dt_hl

    x = H.initial_state(p)
    x0 = x.copy()
    arrays = controller_arrays(plant, setup, airframe)
    c, xref = arrays[0], arrays[3]

    machine = PhaseMachine()
    kernel = KernelRun(plan, x, p, coeffs, arrays, wind_t, wind_w, machine, settings.log_every)
    guidance = Guidance(setup.guidance)
    wps = WaypointList([
        Waypoint(settings.climb_waypoint_m[0], 0.0, settings.climb_waypoint_m[1], 15.0),
        Waypoint(settings.climb_waypoint_m[0] + 1000.0, 0.0, settings.climb_waypoint_m[1], 15.0),
    ])
    events: list[Event] = []
    outcome = Outcome.OK
    stall_time = 0.0
    slide_stopped = False
    rear = gs.rear_end_x_m
    r2 = gs.drum_radius_m
    retrier = TakeoffRetries(rear, gsd.takeoff_travel_m, settings.takeoff_retries,
                             settings.retry_wait_s)

    v_ramp = math.inf  # the lift-off speed ramp's airspeed reference (inf: none)
    utrim = arrays[4]
    while not kernel.done:
        t = kernel.t
        ph = machine.phase
        # ---- high level, once per tick
        if setup.ramp is not None and v_ramp < math.inf:
            v_ramp = setup.ramp.apply(v_ramp, dt_hl, xref, utrim)
        if ph in (Phase.CLIMB, Phase.PATTERN):
            ur, vr, wr = H.air_velocity_body(x, *wind_at(t, wind_t, wind_w))
            target = wps.active
            if wps.finished:  # past the last way point: straight ahead at its altitude
                psi = x[H.X_PSI]
                target = Waypoint(x[H.X_PX] + 1000.0 * math.cos(psi),
                                  x[H.X_PY] + 1000.0 * math.sin(psi), target.z_m)
            out = guidance.update(x, target, dt_hl)
            xref[4], xref[5], xref[7] = out.theta_ref, out.psi_ref, out.q_ref
            if wps.update(x[H.X_PX], x[H.X_PY], x[H.X_PZ]):
                events.append(Event(t, "waypoint_reached", {"index": float(wps.index - 1)}))
                if ph is Phase.CLIMB:
                    machine.go(t, Phase.PATTERN, "first way point reached")
            alpha = math.atan2(wr, ur)
            stall_time = stall_time + dt_hl if alpha > alpha_stall else 0.0
            if stall_time > settings.stall_time_s:
                outcome = Outcome.STALL
                events.append(Event(t, "stall", {"alpha_rad": alpha}))
                break
            if not slide_stopped and abs(x[H.X_DTH2]) * r2 < 0.01:
                slide_stopped = True
                c[H.C_SLIDE_MODE] = H.SLIDE_POSITION
                c[H.C_SLIDE_REF] = rear + r2 * x[H.X_TH2]
                events.append(Event(t, "slide_stop", {"slide_travel_m": c[H.C_SLIDE_REF] - rear}))
        elif ph is Phase.ON_SLIDE:
            at_rest = abs(x[H.X_DTH2]) * r2 < 0.01
            travel = r2 * x[H.X_TH2]
            if retrier.step(t, travel, at_rest, c, dt_hl, events):
                outcome = Outcome.NO_LIFTOFF
                break
        kernel.tick()
        while (ev := kernel.advance()) != H.EV_NONE:
            if ev == H.EV_LIFTOFF:
                xs = start_free_flight(kernel.t, x, c, xref, guidance, machine, events, rear, r2)
                v_ramp = liftoff_airspeed(setup, x, kernel.t, wind_t, wind_w, xref, utrim)
                events.append(Event(kernel.t, "propeller_start"))
                events.append(Event(kernel.t, "slide_brake", {"x_m": xs}))
                continue
            outcome = _TERMINAL_OUTCOMES[ev]
            events.append(Event(kernel.t, TERMINAL_EVENTS[ev]))
            kernel.stop()
            break

    if outcome is Outcome.OK and machine.phase is Phase.ON_SLIDE:
        outcome = Outcome.NO_LIFTOFF  # the run ended with the aircraft still on the slide
    machine.go(kernel.t, Phase.DONE, outcome.value)
    df = kernel.timeseries()
    invariants = _invariants(x0, x, p, setup.trim.residual, settings.energy_tolerance)
    metrics = _metrics(df, events, gs.rear_end_x_m, plant)
    return Result(
        timeseries=df,
        events=events,
        outcome=outcome,
        metrics=metrics,
        invariants=invariants,
        settings={
            "aircraft": plant.aircraft.name,
            "wind_ms": wind.speed_ms,
            "duration_s": duration_s,
            "dt_s": dt,
            "high_level_hz": settings.high_level_hz,
            "seed": seed,
            "phases": [(t_, a.value, b.value, why) for t_, a, b, why in machine.history],
        },
    )


def _invariants(x0, x1, p, trim_residual, tol) -> InvariantReport:
    de = H.mechanical_energy(x1, p) - H.mechanical_energy(x0, p)
    idx = [*range(H.X_WM1, H.X_WTLOAD + 1), H.X_WCAP]
    works = x1[idx] - x0[idx]
    w = float(np.sum(works))
    scale = float(np.sum(np.abs(works)) + abs(de))
    rel = abs(de - w) / scale if scale > 0 else 0.0
    return InvariantReport(float(de), w, rel, tol, float(trim_residual))


def _metrics(df: pd.DataFrame, events: list[Event], rear: float, plant: PlantParams):
    lo = [e for e in events if e.kind == "liftoff"]
    nan = float("nan")
    t_lo = lo[0].t_s if lo else nan
    after = df[df.index >= t_lo] if lo else df.iloc[0:0]
    climb = df[df["phase"] == Phase.CLIMB.value]
    climb_rate = nan
    if len(climb) > 10:
        tail = climb[climb.index >= climb.index[0] + 0.5 * (climb.index[-1] - climb.index[0])]
        if len(tail) > 2:
            climb_rate = float(
                (tail["altitude_m"].iloc[-1] - tail["altitude_m"].iloc[0])
                / (tail.index[-1] - tail.index[0])
            )
    return {
        "liftoff_time_s": t_lo,
        "liftoff_distance_m": lo[0].data["slide_travel_m"] if lo else nan,
        "liftoff_speed_ms": lo[0].data["speed_ms"] if lo else nan,
        "slide_travel_m": float(df["slide_x_m"].max() - rear),
        "slide_stop_x_m": float(df["slide_x_m"].iloc[-1]),
        "peak_slide_power_W": float(df["power_M2_W"].abs().max()),
        "peak_slide_power_accelerating_W": float(df["power_M2_W"].max()),
        "peak_slide_torque_Nm": float(df["torque_M2_Nm"].abs().max()),
        "peak_onboard_power_W": float(after["power_onboard_W"].max()) if len(after) else 0.0,
        "peak_thrust_N": float(after["thrust_N"].max()) if len(after) else 0.0,
        "final_onboard_power_W": float(df["power_onboard_W"].iloc[-1]),
        "peak_winch_power_W": float(df["power_M1_W"].abs().max()),
        "max_tension_N": float(df["tension_N"].max()),
        "mean_tension_after_liftoff_N": float(after["tension_N"].mean()) if len(after) else nan,
        "breaking_tension_N": plant.tether.breaking_tension_N,
        "climb_rate_ms": climb_rate,
        "final_altitude_m": float(df["altitude_m"].iloc[-1]),
        "final_airspeed_ms": float(df["airspeed_ms"].iloc[-1]),
        "max_lateral_deviation_m": float(df["pY_m"].abs().max()),
    }


def run_takeoff(
    aircraft: str = "heavy",
    wind_ms: float = 0.0,
    duration_s: float = 30.0,
    seed: int | None = None,
    disturbance: Disturbance | None = None,
    settings: RunSettings | None = None,
    plant: PlantParams | None = None,
    airframe: Airframe = FOAM_168,
) -> Result:
    """Take-off and climb-out of the ``aircraft`` preset (``"light"`` or ``"heavy"``), or of
    ``plant`` with ``airframe`` (e.g. a sized design, :func:`simulation.plant.scaling.
    plant_for_design`, whose ``run_settings`` go with it).

    ``wind_ms``: nominal wind along the rails, against the take-off [m/s]; ``disturbance``: an
    optional random wind model drawing from ``numpy.random.default_rng(seed)``.
    """
    plant = plant or plant_preset(aircraft)
    settings = settings or RunSettings()
    wind = WindField(speed_ms=float(wind_ms), disturbance=disturbance)
    if disturbance is not None and seed is None:
        raise SimulationParameterError("seed", seed, "an integer when the wind is disturbed")
    return simulate(plant, wind, duration_s, settings, seed=seed, airframe=airframe)
