"""The ground station's high level in a full cycle: its own measurements only.

It sees its motors' angles and speeds, the tether's tension and paid-out length, and the
proximity switch of the cradle; never the aircraft's position. Its states, in order:

* ``TAKEOFF``: the slide runs the take-off step (:class:`~simulation.run.TakeoffRetries`
  retries an aborted one);
* ``BRAKING``: after lift-off the slide brakes to rest;
* ``RETURNING``, ``WAITING``: the slide returns slowly to its waiting position near the rails'
  rear end and waits; the winch holds a low tension (tension feedback), the approach's lower one
  once the paid-out length says the aircraft glides home (``CycleSettings.approach_*``);
* ``CATCH``: the paid-out length has come down to the hold length: the winch stops, the slide
  runs forward under tension control and takes in the rest of the tether, so that the pulley
  meets the aircraft at the design catch point; a tension above the hold's limit (a go-around
  climbing away) sends it back to ``RETURNING``;
* ``CAPTURED``: the cradle holds the aircraft, the slide brakes to rest with it.
"""

from __future__ import annotations

import math
from enum import Enum

from simulation.control.phases import Phase
from simulation.plant import hybrid as H
from simulation.result import Event
from simulation.run import RETURN_SPEED_MS, TakeoffRetries

__all__ = ["StationState", "GroundStationLogic"]


class StationState(Enum):
    """The ground station's state in a full cycle."""

    TAKEOFF = "takeoff"
    BRAKING = "braking"
    RETURNING = "returning"
    WAITING = "waiting"
    CATCH = "catch"
    CAPTURED = "captured"


class GroundStationLogic:
    """The ground station's state machine; :meth:`step` runs once per high-level tick."""

    def __init__(self, flight) -> None:
        gs, gsd, cycle = flight.plant.ground_station, flight.setup.ground_station, flight.cycle
        self.cycle, self.design, self.c = cycle, flight.design, flight.c
        self.rear, self.r1, self.r2 = gs.rear_end_x_m, gs.winch_radius_m, gs.drum_radius_m
        self.l0_init = flight.p[H.P_L0_INIT]
        self.winch_accel = gs.winch_peak_torque_Nm * self.r1 / gs.winch_inertia_kgm2  # m/s^2
        self.tension_ref_N = gsd.tension_ref_N
        # per-tick constants, looked up once
        self.home_m = self.rear + cycle.station.slide_wait_m
        self.arm_length_m = cycle.station.arm_length_m
        self.release_m = cycle.approach.release_m
        self.flight_gain = cycle.station.winch_tension_gain
        self.hold_max_N = flight.hold_max_N
        # the catch's slide, empty (CycleSettings.station.catch_slide_lag): its speed loop's
        # gain, inertia and torque limit, and the high level's period (its latency)
        self.slide_lag = cycle.station.catch_slide_lag
        self.slide_kd = flight.c[H.C_SLIDE_KD]
        self.slide_inertia = gs.drum_inertia_kgm2 + gs.slide_mass_kg * self.r2**2
        self.slide_torque = gs.drum_peak_torque_Nm
        self.tick_s = flight.dt
        # the glide line the hold is checked against (CycleSettings.station.hold_glide_check)
        self.glide_check = cycle.station.hold_glide_check
        self.glide_tan = math.tan(cycle.glide.glide_angle_rad)
        self.aim_x, self.aim_h = flight.aim.x_m, -flight.aim.z_m
        self.glide_margin_m = cycle.go_around.dh_m
        self.retrier = TakeoffRetries(self.rear, gsd.takeoff_travel_m, cycle.takeoff_retries,
                                      flight.settings.retry_wait_s)
        self.state = StationState.TAKEOFF
        self.armed_length = False
        self.seen_far = False
        self.approach_min_lp = math.inf
        self.climbing_out = False
        # in the approach, a slack tether is reeled in with the flight's pull (1 + G) T_ref
        self.approach_gain = cycle.station.winch_tension_gain
        if cycle.station.keep_slack_pull and flight.design.landing_tension_N > 0.0:
            gain = cycle.station.winch_tension_gain
            self.approach_gain = max(gain, (1.0 + gain)
                                     * gsd.tension_ref_N / flight.design.landing_tension_N
                                     - 1.0)

    def step(self, flight, s) -> bool:
        """One tick; True when the flight ends here (``flight.outcome`` says how)."""
        state = self.state
        if state is StationState.WAITING:  # the most of a flight: straight to the winch
            self._tension_or_hold(flight, s)
            return False
        x, c, t = flight.x, self.c, s.t
        slide_at_rest = abs(s.dth2) * self.r2 < 0.01
        if s.ph is Phase.ON_SLIDE and state is StationState.TAKEOFF:
            travel = self.r2 * x[H.X_TH2]
            if self.retrier.step(t, travel, slide_at_rest, c, flight.dt, flight.events):
                # every attempt stopped on the rails: the aircraft never left the slide, the
                # take-off is given up safely
                flight.outcome = "aborted"
                flight.events.append(Event(t, "no_liftoff"))
                return True
        elif state is StationState.BRAKING and slide_at_rest:
            self.state = StationState.RETURNING
            c[H.C_SLIDE_MODE] = H.SLIDE_POSITION
            c[H.C_SLIDE_REF] = self.rear + self.r2 * x[H.X_TH2]
            flight.events.append(Event(t, "slide_stop", {"slide_travel_m": self.r2 * x[H.X_TH2]}))
        elif state is StationState.RETURNING:
            self._return_slide(flight.dt)
        if self.state is StationState.RETURNING or self.state is StationState.WAITING:
            self._tension_or_hold(flight, s)
        elif self.state is StationState.CATCH and s.free and self._climbing_away(flight, x):
            self._release_hold(flight, t)
            self.climbing_out = self.glide_check
        if s.ph is Phase.TOUCHDOWN and slide_at_rest:
            flight.touchdown["slide_stop_x_m"] = self.rear + self.r2 * x[H.X_TH2]
            flight.events.append(Event(t, "slide_stop",
                                       {"x_m": flight.touchdown["slide_stop_x_m"]}))
            flight.outcome = flight.outcome or "landed"
            return True
        return False

    def _return_slide(self, dt: float) -> None:
        c = self.c
        home = self.home_m
        step = RETURN_SPEED_MS * dt
        ref = c[H.C_SLIDE_REF]
        c[H.C_SLIDE_REF] = max(home, ref - step) if ref > home else min(home, ref + step)
        if c[H.C_SLIDE_REF] == home:
            self.state = StationState.WAITING

    def _tension_or_hold(self, flight, s) -> None:
        """The winch's tension in flight and in the approach, until it stops at the hold
        length for the catch."""
        x, c, design = flight.x, self.c, self.design
        lp = self.l0_init + self.r1 * s.th1  # the paid-out length
        self.armed_length = self.armed_length or lp > self.arm_length_m
        # a go-around the glide check let go of (or would not hold): no slack taken up at the
        # flight's gain while it climbs out over the station (reeled in at that rate, the
        # slack tether snapped taut as the aircraft flew on); after a release until it is out
        # past the arm length again, at a refused hold while it stays above the line
        self.climbing_out = self.climbing_out and not self.armed_length
        # the approach: from near the down-wind end back inside the approach range
        self.seen_far = self.seen_far or lp > design.approach_far_m
        landing = self.seen_far and lp < design.approach_range_m
        if landing:
            self.approach_min_lp = min(self.approach_min_lp, lp)
            if lp > self.approach_min_lp + self.release_m:  # climbing away
                self.seen_far, landing, self.approach_min_lp = False, False, math.inf
        c[H.C_T_REF] = design.landing_tension_N if landing else self.tension_ref_N
        c[H.C_T_GAIN] = (0.0 if self.climbing_out else
                         self.approach_gain if landing else self.flight_gain)
        reel_in = max(-x[H.X_DTH1] * self.r1, 0.0)
        stopping = 1.5 * reel_in**2 / (2.0 * self.winch_accel)
        hold = design.hold_length_m
        if self.slide_lag:
            # while the slide speeds up it falls behind the taut tether's pulley, while the
            # braking winch reels in ``stopping`` more, half of which the pulley gains: the
            # aircraft meets a slack pulley twice the difference early
            hold += max(2.0 * self.slide_lag_m(0.5 * reel_in) - stopping, 0.0)
        at_hold = self.armed_length and lp - stopping <= hold
        if at_hold and self.glide_check and not self._on_glide(flight, x):
            self.climbing_out = True  # at the hold length, above the glide line
        elif at_hold:
            # the winch stops at the hold length; the slide runs at half the speed the
            # tether was reeled in at, so the held tether stays as it is and the pulley
            # meets the aircraft at X = x_winch + hold length
            self.state = StationState.CATCH
            c[H.C_WINCH_MODE] = H.WINCH_HOLD
            c[H.C_WINCH_REF] = (hold - self.l0_init) / self.r1
            c[H.C_SLIDE_MODE] = H.SLIDE_SPEED
            c[H.C_SLIDE_REF] = 0.5 * reel_in
            flight.events.append(Event(s.t, "winch_stop", {"paid_out_m": lp,
                                                           "reel_in_ms": reel_in}))

    def _climbing_away(self, flight, x) -> bool:
        """The held winch lets go: the aircraft is above the glide line (with the glide
        check), else the tension is past the hold's limit. With the check, a tension on an
        aircraft still on the line is the slide outrunning it, which the slide's soft
        tension slows (and the kernel's winch pays out past the hold's limit on its own)."""
        if self.glide_check:
            return not self._on_glide(flight, x)
        return H.tension_of(x, flight.p) > self.hold_max_N

    def slide_lag_m(self, speed_ms: float) -> float:
        """How far the empty slide falls behind a pulley running at ``speed_ms`` from rest
        while its speed loop (gain K_d, torque limit) takes it there, one high-level period
        late [m]: at full torque up to the speed where the loop leaves the limit, then with
        the loop's time constant J / K_d."""
        omega, kd = speed_ms / self.r2, self.slide_kd
        accel = self.slide_torque / self.slide_inertia  # rad/s^2 at full torque
        omega_1 = max(omega - self.slide_torque / kd, 0.0) if kd > 0.0 else omega
        t_1 = omega_1 / accel
        tail = (omega - omega_1) * self.slide_inertia / kd if kd > 0.0 else 0.0
        return self.r2 * (omega * t_1 - 0.5 * accel * t_1 * t_1 + tail) + speed_ms * self.tick_s

    def _on_glide(self, flight, x) -> bool:
        """The tether's elevation at the pulley (its angle sensor) and its free length put the
        aircraft within ``glide_margin_m`` above the glide line at its distance."""
        _, _, free, _, _, ez = H.tether_geometry(x, flight.p)
        height = -ez * free
        behind = math.sqrt(max(free * free - height * height, 0.0))
        x_slide = self.rear + self.r2 * x[H.X_TH2]
        line = self.aim_h + self.glide_tan * max(self.aim_x - (x_slide - behind), 0.0)
        return height <= line + self.glide_margin_m

    def _release_hold(self, flight, t: float) -> None:
        """The held winch pays out again: the aircraft is climbing away (a go-around)."""
        c = self.c
        self.state = StationState.RETURNING
        self.armed_length = False
        c[H.C_WINCH_MODE] = H.WINCH_TENSION
        c[H.C_SLIDE_MODE] = H.SLIDE_POSITION
        c[H.C_SLIDE_REF] = self.rear + self.r2 * flight.x[H.X_TH2]
        self.seen_far, self.approach_min_lp = False, math.inf
        flight.events.append(Event(t, "catch_aborted"))

    def lifted_off(self) -> None:
        """The aircraft has left the slide: brake it (the take-off run set the brake)."""
        self.state = StationState.BRAKING

    def captured(self, x) -> None:
        """The cradle has engaged the aircraft: latch it, brake the slide, and let the winch
        line move with the slide."""
        c = self.c
        self.state = StationState.CAPTURED
        c[H.C_V_RELEASE] = 1e9  # the cradle's latch holds the aircraft
        c[H.C_SLIDE_MODE] = H.SLIDE_BRAKE
        c[H.C_WINCH_MODE] = H.WINCH_LATCHED
        c[H.C_WINCH_REF] = x[H.X_TH1] - (self.r2 * x[H.X_TH2]) / self.r1
