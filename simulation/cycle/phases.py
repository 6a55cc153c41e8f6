"""The aircraft's high level in a full cycle: one handler per flight phase.

Each handler ``(flight, s) -> bool`` writes the LQR's references for the tick ``s`` (the
measurements, :class:`Sense`) and moves the phase machine on; True ends the flight
(``flight.outcome`` says how). :data:`HANDLERS` maps each :class:`Phase` to its handler:

* take-off (``ON_SLIDE``) and catch (``TOUCHDOWN``): the aircraft waits (the ground station
  acts);
* climb, circuit (``PATTERN``) and go-around: the way points, Eqs. (20.17)-(20.19), switched by
  proximity (a missed corner is passed); the circuit ends ``aborted`` after a given-up landing;
* approach and final: the alignment law and the glide path of the guidance
  (:mod:`simulation.cycle.guidance`; the precise one's flare is part of its glide path); the
  final's lateral tracker and the go-around monitor.

The kernel's events have handlers too: :func:`lifted_off` and :func:`touched_down` (the catch).
"""

from __future__ import annotations

import math

from simulation.control.guidance import Waypoint, WaypointList
from simulation.control.phases import Phase
from simulation.plant import hybrid as H
from simulation.result import Event
from simulation.run import liftoff_airspeed, start_free_flight

from .laws import classify_touchdown, go_around_reason, passed_corner

__all__ = ["HANDLERS", "Sense", "lifted_off", "touched_down", "ABORT_HEIGHT_FRACTION"]

#: an abandoned landing ends ``aborted`` once the aircraft is back in the circuit above this
#: fraction of its altitude (climbing away, clear of the ground) [-]
ABORT_HEIGHT_FRACTION = 0.8


class Sense:
    """One tick's measurements, as Python floats (the state changes only in the kernel); the
    air velocity is the aircraft's (Eq. 20.13) in free flight, unused on the slide."""

    __slots__ = ("t", "ph", "free", "th1", "dth2", "px", "py", "pz", "v_body", "theta", "psi",
                 "wx", "wy", "wz", "ur", "vr", "wr", "vx", "vy", "vz", "airspeed")

    def __init__(self) -> None:
        self.airspeed = math.nan

    def read(self, flight) -> Sense:
        """This tick's measurements (the airspeed stays the last free tick's until
        measured); one object per flight, read anew each tick."""
        x, kernel = flight.x, flight.kernel
        self.t = t = kernel.t
        self.ph = flight.machine.phase
        (self.th1, _, _, self.dth2, self.px, self.py, self.pz, _, self.v_body, _, _,
         self.theta, self.psi) = x[:H.X_P].tolist()
        (self.wx, self.wy, self.wz, self.ur, self.vr, self.wr,
         self.vx, self.vy, self.vz) = H.measure(x, t, flight.wind_t, flight.wind_w)
        self.free = kernel.mode == H.MODE_FREE
        return self


def wait(flight, s: Sense) -> bool:
    """On the slide (take-off) or in the cradle (catch): the ground station acts."""
    return False


def _follow_corners(flight, s: Sense, arrived: str | None) -> None:
    """The way points (Eqs. 20.17-20.19); ``arrived``: the reason to go to the circuit at a
    corner (the climb's and the go-around's), None in the circuit itself."""
    mem, xref = flight.memory, flight.xref
    target = mem.wps.active
    theta_ref, q_ref, psi_ref, _, _ = flight.circuit_guidance.step(
        s.px, s.py, s.pz, s.theta, s.psi, s.vx, s.vy, s.vz, target.x_m, target.y_m,
        target.z_m, flight.dt)
    xref[4], xref[7] = theta_ref, q_ref
    xref[5] = flight.guidance.circuit_heading(psi_ref, s.psi)
    switched = mem.wps.update(s.px, s.py, s.pz)
    if not switched and passed_corner(mem.wps, mem.leg_start, s.px, s.py):
        mem.wps.index += 1  # a missed corner: go on rather than circle back to it
        switched = True
    if not switched:
        return
    mem.leg_start = (flight.x[H.X_PX], flight.x[H.X_PY])
    flight.events.append(Event(s.t, "waypoint_reached", {"index": float(mem.wps.index - 1)}))
    if arrived:
        flight.machine.go(s.t, Phase.PATTERN, arrived)
    if mem.wps.finished:
        flight.machine.go(s.t, Phase.APPROACH, "base corner reached")
        flight.guidance.reset_final(flight.circuit_guidance)
        mem.align_integral = 0.0


def fly_climb(flight, s: Sense) -> bool:
    _follow_corners(flight, s, "first way point reached")
    return False


def fly_go_around(flight, s: Sense) -> bool:
    _follow_corners(flight, s, "climbed out after the go-around")
    return False


def fly_circuit(flight, s: Sense) -> bool:
    _follow_corners(flight, s, None)
    if flight.memory.aborting and -s.pz >= ABORT_HEIGHT_FRACTION * -flight.pattern_z:
        # the landing given up: back in the circuit at its height, a safe hold
        flight.outcome = "aborted"
        flight.events.append(Event(s.t, "aborted", {"go_arounds": float(flight.memory.go_arounds),
                                                    "altitude_m": -s.pz}))
        return True
    return False


def _track_final_line(flight, s: Sense) -> None:
    """The approach's and the final's references: the alignment heading and the glide path."""
    heading = flight.guidance.align(flight, s)
    flight.guidance.final_references(flight, s, heading)


def fly_approach(flight, s: Sense) -> bool:
    _track_final_line(flight, s)
    flight.utrim[:] = flight.utrim0
    if s.px > flight.final_start_x:
        flight.machine.go(s.t, Phase.FINAL, "final: aligned approach to the rails")
        flight.memory.ga_filtered = [math.nan, math.nan]  # the monitor's filters start afresh
        flight.c[H.C_TD_ARMED] = 1.0
    return False


def fly_final(flight, s: Sense) -> bool:
    _track_final_line(flight, s)
    mem, cycle, final_schedule = flight.memory, flight.cycle, flight.design.final_schedule
    if final_schedule is not None:
        # the final LQR holds the rails' axis itself: heading reference = the crab angle of
        # the measured cross wind, the offset and its integral fed back
        y_err = min(max(s.py, -cycle.final.max_offset_m), cycle.final.max_offset_m)
        lim_i = cycle.final.integral_limit_m_s
        mem.y_integral = min(max(mem.y_integral + y_err * flight.dt, -lim_i), lim_i)
        final_schedule.trim_with_position(s.airspeed, flight.utrim0, y_err, mem.y_integral,
                                          flight.utrim)
        flight.xref[5] = -math.asin(min(max(s.wy / max(s.airspeed, 1.0), -0.5), 0.5))
    else:
        flight.utrim[:] = flight.utrim0
    if flight.go_around_on and (mem.go_arounds < cycle.go_around.max_go_arounds
                                or cycle.go_around.abort_after_go_arounds):
        why = go_around_reason(flight.x, flight.plant, cycle, flight.design, s.airspeed,
                               flight.alpha_stall, s.wx, s.wy, s.wz, mem.ga_filtered, flight.dt,
                               flight.guidance.flare_rad)
        if why:
            go_around(flight, s, why)
    return False


def go_around(flight, s: Sense, why: str) -> None:
    """Abort the final: climb out along the rails to the circuit's first corner; past
    ``max_go_arounds`` the landing is given up (the flight ends in the circuit)."""
    mem, cycle, x, pattern = flight.memory, flight.cycle, flight.x, flight.design.pattern
    if mem.go_arounds >= cycle.go_around.max_go_arounds:
        mem.aborting = True
        why += "; the landing is given up"
    mem.go_arounds += 1
    flight.utrim[:] = flight.utrim0  # the final's lateral tracker ends here
    mem.y_integral = 0.0
    flight.events.append(Event(s.t, "go_around", {"attempt": float(mem.go_arounds)}))
    flight.machine.go(s.t, Phase.GO_AROUND, why)
    flight.c[H.C_TD_ARMED] = 0.0
    climb = Waypoint(x[H.X_PX] + cycle.go_around.climb_m, 0.0, pattern.corners[0].z_m,
                     pattern.turn_radius_m)
    corners = flight.guidance.corners([climb, *pattern.corners[1:]], (x[H.X_PX], x[H.X_PY]),
                                      flight)
    mem.wps = WaypointList(corners)
    mem.leg_start = (x[H.X_PX], x[H.X_PY])
    flight.circuit_guidance.reset(x[H.X_THETA], x[H.X_PSI])


#: the aircraft's handler of each phase
HANDLERS = {
    Phase.ON_SLIDE: wait,
    Phase.CLIMB: fly_climb,
    Phase.PATTERN: fly_circuit,
    Phase.GO_AROUND: fly_go_around,
    Phase.APPROACH: fly_approach,
    Phase.FINAL: fly_final,
    Phase.TOUCHDOWN: wait,
}


def lifted_off(flight, t: float) -> None:
    """The kernel's lift-off: the climb starts (the take-off run's switch-over), the
    lift-off pitch is held near the ground, the lift-off speed ramp starts."""
    x, mem = flight.x, flight.memory
    start_free_flight(t, x, flight.c, flight.xref, flight.circuit_guidance, flight.machine,
                      flight.events, flight.station.rear, flight.station.r2)
    mem.theta_liftoff = float(x[H.X_THETA])
    mem.v_ramp = liftoff_airspeed(flight.setup, x, t, flight.wind_t, flight.wind_w, flight.xref,
                                  flight.utrim0)
    flight.utrim[:] = flight.utrim0  # the ramp's first trim from this step on
    mem.flight_start = t
    flight.station.lifted_off()


def touched_down(flight, t: float) -> bool:
    """The kernel's touch-down at the cradle height (the catch): its metrics and outcome;
    landed, the cradle engages the aircraft. True when the flight ends here."""
    x, c, station = flight.x, flight.c, flight.station
    vx, vy, vz = H.ground_velocity(x)
    xs = station.rear + station.r2 * x[H.X_TH2]
    flight.touchdown = {
        "touchdown_x_m": float(x[H.X_PX]), "touchdown_y_m": float(x[H.X_PY]),
        "landing_speed_ms": math.hypot(vx, vy), "sink_rate_ms": float(vz),
        "catch_gap_m": float(x[H.X_PX] - xs - flight.plant.ground_station.cg_offset_on_slide_m),
        "slide_speed_at_touchdown_ms": station.r2 * x[H.X_DTH2],
        "touchdown_time_s": t,
    }
    flight.events.append(Event(t, "touchdown", dict(flight.touchdown)))
    c[H.C_TD_ARMED] = 0.0
    outcome = classify_touchdown(flight.plant, x[H.X_PX], x[H.X_PY], vz, flight.cycle)
    if outcome != "landed":
        flight.outcome = outcome
        return True
    flight.outcome = None  # landed once the slide is at rest with it
    de = H.capture_onto_slide(x, flight.p)
    flight.events.append(Event(t, "capture", {"energy_change_J": de}))
    flight.kernel.mode = H.MODE_ON_SLIDE
    flight.machine.go(t, Phase.TOUCHDOWN, "engaged by the slide")
    station.captured(x)
    c[H.C_AC_MODE], c[H.C_PROP_ON] = H.AC_HOLD, 0.0
    return False
