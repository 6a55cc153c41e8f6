"""One full cycle flown: the driver loop over the phase handlers, around the compiled kernel.

:func:`run_flight` is the entry point. :class:`CycleFlight` holds one flight: the packed plant
and the controller arrays the kernel reads, the guidance (:mod:`.guidance`), the ground
station's logic (:mod:`.station`), the aircraft's memory from tick to tick
(:class:`FlightMemory`), and :meth:`CycleFlight.fly`, the loop that steps the plant at the
high-level rate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from simulation.control.guidance import Guidance, Waypoint, WaypointList
from simulation.control.phases import Phase, PhaseMachine
from simulation.errors import SimulationParameterError
from simulation.plant import hybrid as H
from simulation.plant.airframe import FOAM_168, Airframe, airframe_coefficients, cl_max
from simulation.plant.params import PlantParams
from simulation.plant.presets import plant_preset
from simulation.plant.wind import WindField
from simulation.result import Event, Outcome, Result
from simulation.run import TERMINAL_EVENTS, KernelRun, _invariants, controller_arrays, step_plan
from simulation.settings import CycleSettings, RunSettings
from simulation.turbulence import Turbulence
from vocabulary import CONTROLLERS, DISTURBANCES

from .design import CycleDesign, cached_design
from .guidance import guidance_for
from .phases import HANDLERS, Sense, lifted_off, touched_down
from .station import GroundStationLogic

__all__ = ["run_flight", "CycleFlight", "FlightMemory"]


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
    design = design or cached_design(plant, controller, replace(settings, log_every=1),
                                      replace(cycle, max_flight_s=1.0), airframe)
    return CycleFlight(plant, wind, seed, controller, settings, cycle, design, airframe).fly()


@dataclass
class FlightMemory:
    """What the aircraft's high level carries from one tick to the next."""

    #: the way points ahead, and where the present leg started (X, Y) [m]
    wps: WaypointList
    leg_start: tuple[float, float] = (0.0, 0.0)
    #: the running integral of Eq. (20.21) [rad]; the final's lateral offset integral [m s]
    align_integral: float = 0.0
    y_integral: float = 0.0
    #: the go-around monitor's low-passed height error and lateral ground speed
    ga_filtered: list[float] = field(default_factory=lambda: [math.nan, math.nan])
    #: the airspeed low-passed over ``energy_filter_s`` (NaN: not yet) [m/s]
    airspeed_lp: float = math.nan
    #: how long the angle of attack has been past the stall, the airspeed below it [s]
    stall_time: float = 0.0
    slow_time: float = 0.0
    #: the lift-off speed ramp's airspeed reference (inf: none) [m/s]
    v_ramp: float = math.inf
    #: the pitch at lift-off, held near the ground [rad]
    theta_liftoff: float = 0.0
    #: a go-around past ``max_go_arounds``: the flight ends in the circuit
    aborting: bool = False
    go_arounds: int = 0
    #: the time of lift-off (NaN: on the slide) [s]
    flight_start: float = math.nan


class CycleFlight:
    """One full cycle of ``plant`` in ``wind`` with ``design``'s controllers."""

    def __init__(self, plant: PlantParams, wind: WindField, seed: int | None, controller: str,
                 settings: RunSettings, cycle: CycleSettings, design: CycleDesign,
                 airframe: Airframe = FOAM_168) -> None:
        self.plant, self.wind, self.seed, self.controller = plant, wind, seed, controller
        self.settings, self.cycle, self.design = settings, cycle, design
        self.setup = setup = design.setup
        self.p = H.pack_plant(plant, setup.ground_station.initial_slack_m,
                              airframe.slide_pitch_rad)
        rng = np.random.default_rng(seed) if seed is not None else None
        self.wind_t, self.wind_w = wind.table(cycle.max_flight_s + 1.0, rng)
        _, self.alpha_stall_to = cl_max(airframe, airframe.takeoff_flaps_rad)
        self.alpha_stall = design.stall_alpha_rad
        self.stall_speed = design.stall_speed_ms
        self.stall_time_s = settings.stall_time_s
        self.low_speed_time_s = cycle.protection.low_speed_time_s
        self.go_around_on = controller == "scheduled+go-around"
        self.plan = step_plan(settings, cycle.max_flight_s)
        self.dt = self.plan.dt_hl
        self._arrays(plant, setup, airframe)
        self.machine = PhaseMachine()
        self.kernel = KernelRun(self.plan, self.x, self.p, airframe_coefficients(airframe),
                                (self.c, self.cs, self.gain, self.xref, self.utrim), self.wind_t,
                                self.wind_w, self.machine, settings.log_every)
        self.circuit_guidance = Guidance(setup.guidance)
        self.events: list[Event] = []
        self.outcome: str | None = None
        self.touchdown: dict[str, float] = {}
        pattern = design.pattern
        self.pattern_z = pattern.corners[-1].z_m
        self.aim = Waypoint(pattern.aim_x_m, 0.0, pattern.aim_z_m, 0.0)
        self.final_start_x = pattern.aim_x_m - cycle.final.distance_m
        # the circuit's turning sense: +1 when its corners turn the heading positive (right)
        c0, c1, c2 = pattern.corners[:3]
        self.pattern_turn = math.copysign(1.0, (c1.x_m - c0.x_m) * (c2.y_m - c1.y_m)
                                          - (c1.y_m - c0.y_m) * (c2.x_m - c1.x_m))
        self.guidance = guidance_for(controller, self)
        self.guidance.prepare(self)
        self.memory = FlightMemory(WaypointList(self.guidance.corners(
            pattern.waypoints(), (0.0, 0.0), self)))
        self.station = GroundStationLogic(self)

    def _arrays(self, plant: PlantParams, setup, airframe: Airframe) -> None:
        """The state and the controller arrays the kernel reads, with the cycle's constants."""
        cycle = self.cycle
        self.x = H.initial_state(self.p)
        self.x0 = self.x.copy()
        c, self.cs, self.gain, self.xref, self.utrim = controller_arrays(plant, setup, airframe)
        self.utrim0 = self.utrim.copy()
        c = np.concatenate([c, np.zeros(H.NC - len(c))]) if len(c) < H.NC else c
        weight_N = plant.aircraft.mass_kg * plant.environment.gravity_m_s2
        self.hold_max_N = cycle.station.hold_max_tension_weights * weight_N
        c[H.C_HOLD_T_MAX] = self.hold_max_N
        c[H.C_T_GAIN] = cycle.station.winch_tension_gain
        c[H.C_CATCH_REACH] = cycle.station.catch_reach_m
        c[H.C_HOLD_BRAKE] = 1.0 if cycle.station.winch_hold_brake else 0.0
        c[H.C_SLIDE_T_SOFT] = cycle.station.catch_soft_tension_weights * weight_N
        self.c = c

    def fly(self) -> Result:
        """The loop: each tick, the measurements, the phase's handler, the protections, the
        stall check, the ground station, then one high-level period of the kernel."""
        sense, kernel = Sense(), self.kernel
        # bound once: the loop runs 25 times per simulated second
        before, protect, stalled = self._before_phase, self.guidance.protect, self._stalled
        station, integrate = self.station.step, self._integrate
        phase, handler = None, None
        while self.outcome is None and not kernel.done:
            s = sense.read(self)
            before(s)
            if s.ph is not phase:
                phase, handler = s.ph, HANDLERS[s.ph]
            if handler(self, s):
                break
            protect(self, s)
            if stalled(s) or station(self, s) or integrate():
                break
        return self._result()

    def _before_phase(self, s: Sense) -> None:
        """What every phase shares at the start of a tick: the lift-off speed ramp, the gust
        margin, the airspeed and the LQR's gains scheduled on it, the final's trims reset."""
        mem, ramp, ph = self.memory, self.setup.ramp, s.ph
        if ramp is not None and mem.v_ramp < math.inf:
            mem.v_ramp = ramp.apply(mem.v_ramp, self.dt, self.xref, self.utrim0)
        self.guidance.before_tick(self, s)
        if s.free:
            s.airspeed = airspeed = math.sqrt(s.ur * s.ur + s.vr * s.vr + s.wr * s.wr)
            design = self.design
            if design.final_schedule is not None and ph is Phase.FINAL:
                design.final_schedule.gain_at(airspeed, self.gain)
            elif design.schedule is not None:
                design.schedule.gain_at(airspeed, self.gain)
        if ph is not Phase.FINAL:
            self.utrim[:] = self.utrim0
            mem.y_integral = 0.0
            if ph is not Phase.APPROACH:
                self.xref[1] = 0.0  # the trim's sideslip (the chapter's approach overrides it)

    def _stalled(self, s: Sense) -> bool:
        """The stall check of every controller: the angle of attack past the stall for
        ``stall_time_s``, or the airspeed below the stall speed for ``low_speed_time_s``."""
        if not s.free or s.ph is Phase.TOUCHDOWN:
            return False
        mem, dt = self.memory, self.dt
        alpha = math.atan2(s.wr, s.ur)
        a_lim = self.alpha_stall_to if s.ph is Phase.CLIMB else self.alpha_stall
        mem.stall_time = mem.stall_time + dt if alpha > a_lim else 0.0
        slow = s.airspeed < self.stall_speed and s.t > mem.flight_start + 2.0
        mem.slow_time = mem.slow_time + dt if slow else 0.0
        if mem.stall_time > self.stall_time_s or (slow and mem.slow_time > self.low_speed_time_s):
            self.outcome = "stall"
            self.events.append(Event(s.t, "stall", {"alpha_rad": alpha,
                                                    "airspeed_ms": s.airspeed}))
            return True
        return False

    def _integrate(self) -> bool:
        """One high-level period of the kernel, stopping at each of its events; True when an
        event ends the flight."""
        kernel = self.kernel
        kernel.tick()
        while (ev := kernel.advance()) != H.EV_NONE:
            t = kernel.t
            if ev == H.EV_LIFTOFF:
                lifted_off(self, t)
                continue
            if ev == H.EV_TOUCHDOWN:
                if touched_down(self, t):
                    return True
                continue
            self.outcome = "tether_break" if ev == H.EV_TETHER_BREAK else "crash"
            self.events.append(Event(t, TERMINAL_EVENTS[ev]))
            return True
        return False

    def _result(self) -> Result:
        t, pattern, cycle = self.kernel.t, self.design.pattern, self.cycle
        if self.outcome is None:
            self.outcome = "timeout"
            self.events.append(Event(t, "timeout"))
        self.machine.go(t, Phase.DONE, self.outcome)
        df = self.kernel.timeseries()
        flare_rad = self.guidance.flare_rad
        return Result(
            timeseries=df,
            events=self.events,
            outcome=Outcome(self.outcome),
            metrics=self._metrics(df),
            invariants=_invariants(self.x0, self.x, self.p, self.setup.trim.residual,
                                   self.settings.energy_tolerance),
            settings={
                "aircraft": self.plant.aircraft.name, "wind_ms": self.wind.speed_ms,
                "seed": self.seed, "controller": self.controller, "dt_s": self.plan.dt,
                "high_level_hz": self.settings.high_level_hz,
                "waypoints": [(w.x_m, w.y_m, w.z_m) for w in pattern.corners],
                "aim_m": (pattern.aim_x_m, 0.0, pattern.aim_z_m),
                # the glide path flown (the better controllers' flare: glide_rise)
                "glide_angle_rad": cycle.glide.glide_angle_rad,
                "flare_m_rad": (self.guidance.flare_distance_m,
                                cycle.glide.glide_angle_rad if flare_rad is None else flare_rad),
                "phases": [(t_, a.value, b.value, why)
                           for t_, a, b, why in self.machine.history],
            },
        )

    def _metrics(self, df) -> dict[str, float]:
        nan, td = math.nan, self.touchdown
        lo = [e for e in self.events if e.kind == "liftoff"]
        return {
            "touchdown_x_m": td.get("touchdown_x_m", nan),
            "touchdown_y_m": td.get("touchdown_y_m", nan),
            "landing_speed_ms": td.get("landing_speed_ms", nan),
            "sink_rate_ms": td.get("sink_rate_ms", nan),
            "catch_gap_m": td.get("catch_gap_m", nan),
            "slide_stop_x_m": td.get("slide_stop_x_m", nan),
            "peak_tension_N": float(df["tension_N"].max()) if len(df) else 0.0,
            "mean_tension_flight_N": float(df.loc[df["mode"] == H.MODE_FREE, "tension_N"]
                                           .mean()) if len(df) else nan,
            "go_arounds": self.memory.go_arounds,
            "takeoff_retries": self.station.retrier.retries,
            "flight_time_s": self.kernel.t,
            "liftoff_distance_m": lo[0].data["slide_travel_m"] if lo else nan,
            "liftoff_speed_ms": lo[0].data["speed_ms"] if lo else nan,
            "turn_radius_m": self.design.pattern.turn_radius_m,
            "max_tether_paid_out_m": float(df["tether_paid_out_m"].max()) if len(df) else nan,
            **_onboard_power(df),
        }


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


def _onboard_power(df) -> dict[str, float]:
    """The on-board power the flight needed, in free flight: its peak (at the log's rate) and
    its mean (the on-board energy over the time flown) [W] (NaN: no free flight)."""
    free = df[df["mode"] == H.MODE_FREE] if len(df) else df
    if len(free) < 2:
        return {"circuit_peak_onboard_power_W": math.nan, "circuit_mean_onboard_power_W": math.nan}
    spent = float(free["energy_onboard_J"].iloc[-1] - free["energy_onboard_J"].iloc[0])
    flown = float(free.index[-1] - free.index[0])
    return {"circuit_peak_onboard_power_W": float(free["power_onboard_W"].max()),
            "circuit_mean_onboard_power_W": spent / flown if flown > 0 else math.nan}
