"""The aircraft's guidance in a full cycle: the chapter's and the precise one, one interface.

:class:`ChapterGuidance` flies the chapter's laws: Eq. (20.17) at the aim point in the approach
and final, the alignment law of Eqs. (20.20)-(20.21) with its conditional integral, and no
protection beyond the stall check every controller has. :class:`PreciseGuidance`, the better
controllers', tracks the glide line (with its flare) at a look-ahead point, aligns the course
over the ground, anticipates the corners in a tail wind, and protects the envelope (the launch
decision, the latch, the vertical gust feed-forward, the low-speed, angle-of-attack and energy
protections, the optional gust margin). Both answer the same calls from the phase handlers
(:mod:`simulation.cycle.phases`):

* ``prepare(flight)``: before the flight (the launch decision, the cradle's latch);
* ``before_tick(flight, s)``: at the start of each tick (the gust margin's airspeed);
* ``circuit_heading(psi_ref, psi)``: the circuit's heading reference as given to the LQR;
* ``corners(points, start, flight)``: the circuit's corners as flown;
* ``reset_final(circuit_guidance)``: the approach starts;
* ``align(flight, s)``: the approach and final's heading reference (Eqs. 20.19-20.21);
* ``final_references(flight, s, heading_ref)``: the approach and final's references;
* ``protect(flight, s)``: the envelope protections, after the phase's references.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from simulation.control.guidance import Guidance
from simulation.control.gusts import GustMonitor, record_sigma
from simulation.control.phases import Phase
from simulation.plant import hybrid as H
from simulation.result import Event
from vocabulary import PRECISE_CONTROLLERS

from .laws import (
    alignment_heading,
    alpha_protected_pitch,
    anticipated_corners,
    energy_pitch_cap,
    flare_angle,
    glide_rise,
)

__all__ = ["ChapterGuidance", "PreciseGuidance", "guidance_for"]


class ChapterGuidance:
    """The chapter's laws (one LQR, the aim point, the alignment law)."""

    precise = False

    def __init__(self, flight) -> None:
        cycle, setup = flight.cycle, flight.setup
        self.cycle = cycle
        self.heading_limit = setup.guidance.max_heading_error_rad
        # the approach and final: Eq. (20.17) with their own k_gamma (Eq. 20.18)
        self.final = Guidance(replace(setup.guidance, k_gamma=self.final_k_gamma(cycle),
                                      max_pitch_rate_rad_s=0.6,
                                      min_ground_speed_ms=cycle.final.min_ground_speed_ms))
        self.k_integral = 0.1 * setup.guidance.k_beta
        self.k_align = cycle.align.k_align
        self.lookahead_m = cycle.align.min_lookahead_m
        self.max_lookahead_m = math.inf
        #: the LQR's lateral velocity error is the drift over the ground, not the sideslip
        self.lateral_velocity = cycle.chapter.ground_lateral_velocity
        self.flare_rad: float | None = None
        self.flare_distance_m = 0.0

    @staticmethod
    def final_k_gamma(cycle) -> float:
        """k_gamma of Eq. (20.18) in the approach and final [1/s]."""
        return cycle.chapter.final_k_gamma

    def prepare(self, flight) -> None:
        """Nothing before the flight: the chapter's controller always launches."""

    def before_tick(self, flight, s) -> None:
        """Nothing at the start of a tick."""

    def circuit_heading(self, psi_ref: float, psi: float) -> float:
        return psi_ref

    def corners(self, points, start, flight):
        return list(points)

    def reset_final(self, circuit: Guidance) -> None:
        self.final.reset(circuit.theta_ref, circuit.psi_filtered)

    def beta_y(self, px: float, py: float, aim_x: float) -> float:
        """The angle of the aircraft seen from the rails (Eq. 20.20) [rad]."""
        return math.atan2(py, max(-px, 1.0))

    def integrates(self, beta_y: float) -> bool:
        """Conditional integration: the turn onto the final leaves metres of offset,
        integrated from there the term overshot the axis by a metre (light)."""
        return abs(beta_y) < self.cycle.align.align_integral_window_rad

    def align(self, flight, s) -> float:
        """The heading reference of the approach and final, Eqs. (20.19)-(20.21) [rad]."""
        mem, aim_x = flight.memory, flight.aim.x_m
        beta_y = self.beta_y(s.px, s.py, aim_x)
        if self.integrates(beta_y):
            mem.align_integral -= self.k_integral * beta_y * flight.dt  # (20.21), beta_y,ref 0
        mem.align_integral = min(max(mem.align_integral, -0.3), 0.3)
        return alignment_heading(s.px, s.py, aim_x, mem.align_integral, self.k_align,
                                 self.lookahead_m, self.max_lookahead_m)

    def final_references(self, flight, s, heading_ref: float) -> None:
        """Eq. (20.17) towards the aim point; the heading as the alignment law gives it."""
        aim = flight.aim
        theta_ref, q_ref, _, _, _ = self.final.step(
            s.px, s.py, s.pz, s.theta, s.psi, s.vx, s.vy, s.vz, aim.x_m, aim.y_m, aim.z_m,
            flight.dt)
        self._write(flight.xref, s.psi, theta_ref, q_ref, heading_ref)
        if self.lateral_velocity:
            # the chapter's LQR tracks the state's velocity, which is over the ground: its
            # lateral error is the drift over the ground, not the sideslip
            flight.xref[1] = s.vr - s.v_body

    def _write(self, xref, psi: float, theta_ref: float, q_ref: float, psi_ref: float) -> None:
        err = (psi_ref - psi + math.pi) % (2 * math.pi) - math.pi
        xref[4], xref[7] = theta_ref, q_ref
        xref[5] = psi + min(max(err, -self.heading_limit), self.heading_limit)

    def protect(self, flight, s) -> None:
        """No envelope protection (the stall check is every controller's)."""


class PreciseGuidance(ChapterGuidance):
    """The better controllers' laws: the glide line, the course, the protections."""

    precise = True

    def __init__(self, flight) -> None:
        super().__init__(flight)
        cycle, design, setup = flight.cycle, flight.design, flight.setup
        self.precise_limit = design.precise_heading_error_rad
        self.heading_limit = min(self.heading_limit, self.precise_limit)
        self.k_integral = cycle.align.k_align_integral_precise
        self.k_align = cycle.align.k_align_precise
        self.lookahead_m = cycle.align.min_lookahead_precise_m
        self.max_lookahead_m = cycle.align.max_lookahead_precise_m
        self.lateral_velocity = False
        self.anticipate = cycle.circuit.turn_anticipation
        # the flare's angle, from the nominal ground speed (trim airspeed less the mean wind)
        self.flare_rad = flare_angle(cycle, setup.trim.airspeed_ms - flight.wind.speed_ms) \
            if cycle.glide.flare_distance_m > 0.0 else None
        self.flare_distance_m = cycle.glide.flare_distance_m
        # the gust margin: the airspeed reference rises with the measured turbulence (the
        # ground station's record before the take-off, then the aircraft's)
        self.speeds = design.speed_table
        self.gusts = GustMonitor()
        self.k_gust = cycle.gusts.gust_margin_sigmas
        self.v_margin_ref = -1.0  # the margin's airspeed reference last written (-1: none yet)
        self.protect_speed = cycle.protection.protect_speed_factor * design.stall_speed_ms
        self.energy_speed = cycle.energy.speed_fraction * setup.trim.airspeed_ms
        self.energy_lp_gain = (min(flight.dt / cycle.energy.filter_s, 1.0)
                               if cycle.energy.filter_s > 0 else 1.0)
        self.ff_phases = {Phase[n.upper()]
                          for n in cycle.protection.vertical_gust_feedforward_phases}
        # per-tick constants, looked up once
        self.ff_gain = cycle.protection.vertical_gust_feedforward
        self.ground_height_m = cycle.protection.climb_ground_height_m
        self.alpha_margin = cycle.protection.protect_alpha_margin_rad
        self.glide_lookahead_m = cycle.glide.glide_lookahead_m
        self.glide_from_below = cycle.glide.glide_from_below
        self.circuit_z = design.pattern.corners[0].z_m
        self.trim_alpha = setup.trim.alpha_rad

    @staticmethod
    def final_k_gamma(cycle) -> float:
        """The final's faster path-angle law (Eq. 20.18) [1/s]."""
        return cycle.final.k_gamma

    def prepare(self, flight) -> None:
        """The ground station's record of the wind and the launch decision (past its
        turbulence limit the aircraft stays on the rails); the gust margin's first trim; the
        cradle's latch."""
        cycle, seed, setup = flight.cycle, flight.seed, flight.setup
        limit = cycle.gusts.launch_gust_limit_ms
        if self.speeds is not None or limit > 0.0:
            rec_t, rec_w = flight.wind.table(cycle.gusts.gust_record_s, np.random.default_rng(
                [int(seed), 0x6775]) if seed is not None else None)
            self.gusts.start(float(rec_w[:, 0].mean()), float(rec_w[:, 1].mean()),
                             record_sigma(rec_t, rec_w))
        if limit > 0.0 and self.gusts.sigma > limit:
            flight.outcome = "aborted"
            flight.events.append(Event(0.0, "launch_refused", {"gust_sigma_ms": self.gusts.sigma,
                                                               "limit_ms": limit}))
        if self.speeds is not None:
            self.v_trim, self.v_top = self.speeds.airspeeds_ms[0], self.speeds.airspeeds_ms[-1]
            if setup.ramp is None:
                self.speeds.write(self.v_trim, flight.xref, flight.utrim0)
        if flight.settings.release_speed_fraction > 0.0:
            # the latch opens later in light winds: a gust cannot lift the aircraft off early
            v_lo = setup.release_speed_ms / flight.settings.release_speed_fraction
            # at an airspeed along the rails (the aircraft's air data), so that a tail gust
            # keeps it shut: the slide speed alone let a 2.4 m/s tail gust and an up-gust lift
            # the heavy aircraft off at 9.3 m/s airspeed in still air, and it sank back
            latch = setup.release_speed_ms + flight.wind.speed_ms
            if cycle.protection.release_airspeed_cap > 0.0:
                # a head wind near a light wing's lift-off speed held it down lifting three
                # times its weight, at an airspeed the slide could not reach against its drag
                latch = min(latch, cycle.protection.release_airspeed_cap * v_lo)
            flight.c[H.C_V_RELEASE] = max(latch,
                                          cycle.protection.release_airspeed_fraction * v_lo)
            flight.c[H.C_LATCH_AIR] = 1.0

    def before_tick(self, flight, s) -> None:
        """The gust margin: the airspeed reference follows the measured gust intensity."""
        if self.speeds is None:
            return
        sigma = self.gusts.update(s.wx, s.wy, flight.dt)
        if s.free and flight.memory.v_ramp == math.inf and s.ph is not Phase.TOUCHDOWN:
            v_want = min(self.v_trim + self.k_gust * sigma, self.v_top)
            if abs(v_want - self.v_margin_ref) > 0.02:  # rewrite the trims only on a change
                self.speeds.write(v_want, flight.xref, flight.utrim0)
                self.v_margin_ref = v_want

    def circuit_heading(self, psi_ref: float, psi: float) -> float:
        err = (psi_ref - psi + math.pi) % (2 * math.pi) - math.pi
        return psi + min(max(err, -self.precise_limit), self.precise_limit)

    def corners(self, points, start, flight):
        if not self.anticipate:
            return list(points)
        return anticipated_corners(points, start, flight.wind.speed_ms,
                                   flight.setup.trim.airspeed_ms, flight.design.turn_rate_rad_s)

    def beta_y(self, px: float, py: float, aim_x: float) -> float:
        d_go = min(max(aim_x - px, self.lookahead_m), self.max_lookahead_m)
        return math.atan2(py, d_go)

    def integrates(self, beta_y: float) -> bool:
        return True

    def final_references(self, flight, s, heading_ref: float) -> None:
        """Track the glide line (through the aim point at the glide angle, with the flare) at
        a point ``glide_lookahead_m`` ahead, Eq. (20.17) towards it rather than the aim
        itself; ``heading_ref`` is a course over the ground."""
        aim = flight.aim
        ahead = s.px + self.glide_lookahead_m
        z_line = aim.z_m - glide_rise(self.cycle, aim.x_m - ahead, self.flare_rad)
        if self.glide_from_below:
            # not above the pattern altitude: the glide line is met from below, as a glide
            # slope is, rather than climbed to (at the base corner it lies 6-7 m above the
            # circuit, and the climb to it slowed the aircraft in its turn)
            z_line = max(z_line, flight.pattern_z)
        theta_ref, q_ref, _, _, _ = self.final.step(
            s.px, s.py, s.pz, s.theta, s.psi, s.vx, s.vy, s.vz, ahead, 0.0, z_line, flight.dt)
        # correct the heading by the drift angle (floored along X so that a slow ground speed
        # in a head wind keeps it defined)
        course = math.atan2(s.vy, max(s.vx, 1.0))
        psi_ref = s.psi + heading_ref - course
        if s.vx < -1.0 and math.cos(s.psi) < 0.0:
            # flying away from the rails, nose too (a corner missed, a small aircraft held back
            # by its tether): turn the circuit's way until the course points at them again;
            # the floored course read about 0 and the aircraft flew on, and the true one, near
            # +/-180 deg, flipped the turn from side to side. (Nose at the rails but blown
            # backwards by a head wind above the airspeed: no turn.)
            psi_ref = s.psi + 0.5 * math.pi * flight.pattern_turn
        self._write(flight.xref, s.psi, theta_ref, q_ref, psi_ref)

    def protect(self, flight, s) -> None:
        """The envelope protections in free flight, in order: the vertical gust feed-forward,
        the lift-off pitch near the ground or the low-speed cap, the energy protection, and
        the angle-of-attack margin (not in the climb)."""
        if not s.free:
            return
        xref, mem, ph = flight.xref, flight.memory, s.ph
        airspeed, theta = s.airspeed, s.theta
        if ph in self.ff_phases and self.ff_gain > 0.0:
            # the measured vertical gust (air data against GPS, Eq. 20.13) changes the angle
            # of attack by w / V: pitch with it, so the lift and the path over the ground
            # stay as they were (the guidance's laws alone act once the path has bent)
            xref[4] += self.ff_gain * s.wz / max(airspeed, 1.0)
        if ph is Phase.CLIMB and -s.pz < self.ground_height_m:
            # just off the rails (a gust may have lifted it off early): no height to trade
            # for speed; hold at least the lift-off pitch, within the angle-of-attack margin
            xref[4] = alpha_protected_pitch(max(xref[4], mem.theta_liftoff), theta,
                                            math.atan2(s.wr, s.ur), flight.alpha_stall_to,
                                            self.alpha_margin)
        elif airspeed < self.protect_speed:
            # near the stall speed the pitch reference may not exceed the present pitch (the
            # LQR then trades height for speed)
            xref[4] = min(xref[4], theta - 0.02)
        if self.energy_speed > 0.0:
            self._energy(flight, s)
        if ph is not Phase.CLIMB:
            xref[4] = alpha_protected_pitch(xref[4], theta, math.atan2(s.wr, s.ur),
                                            flight.alpha_stall, self.alpha_margin)

    def _energy(self, flight, s) -> None:
        """The energy protection: when the thrust has run out (the tether's drag in the far
        turn), no climb while short of speed, and above the floor trade height, a bounded
        descent below the level trim's pitch (not below the present pitch, which would
        ratchet down while the speed stays low)."""
        mem, airspeed = flight.memory, s.airspeed
        mem.airspeed_lp = airspeed if math.isnan(mem.airspeed_lp) else \
            mem.airspeed_lp + self.energy_lp_gain * (airspeed - mem.airspeed_lp)
        if s.ph is Phase.PATTERN or s.ph is Phase.APPROACH:
            flight.xref[4] = min(flight.xref[4], energy_pitch_cap(
                self.cycle, mem.airspeed_lp, self.energy_speed,
                s.pz / self.circuit_z, self.trim_alpha))


def guidance_for(controller: str, flight) -> ChapterGuidance:
    """The guidance a controller flies: the chapter's, or the precise one of the better
    controllers (:data:`vocabulary.PRECISE_CONTROLLERS`)."""
    return PreciseGuidance(flight) if controller in PRECISE_CONTROLLERS else ChapterGuidance(flight)
