"""The cycle's laws, each a pure function of its measurements: unit-testable alone.

The alignment heading of the approach and final (Eqs. 20.19-20.21), the corners anticipated in
a tail wind, the envelope and energy protections of the better controllers, the glide path with
its flare, the go-around monitor, and the touch-down's outcome.
"""

from __future__ import annotations

import math
from dataclasses import replace

from simulation.control.guidance import Waypoint, WaypointList
from simulation.plant import hybrid as H
from simulation.plant.params import PlantParams
from simulation.settings import CycleSettings

__all__ = [
    "alignment_heading",
    "alpha_protected_pitch",
    "anticipated_corners",
    "classify_touchdown",
    "energy_pitch_cap",
    "flare_angle",
    "glide_rise",
    "go_around_reason",
    "on_rails",
    "passed_corner",
]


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
    height = height_fraction - cycle.energy.floor_fraction
    fade = (min(max(height / cycle.energy.fade_fraction, 0.0), 1.0)
            if cycle.energy.fade_fraction > 0.0 else float(height > 0.0))
    return trim_pitch - fade * min(cycle.energy.pitch_gain * (energy_speed - airspeed_lp),
                                   cycle.energy.max_pitch_rad)


def flare_angle(cycle: CycleSettings, ground_speed_ms: float) -> float:
    """The flare's angle [rad]: the one that sinks ``flare_sink_rate_ms`` at this ground
    speed, never steeper than the glide angle."""
    return min(cycle.glide.glide_angle_rad,
               math.atan(cycle.glide.flare_sink_rate_ms / max(ground_speed_ms, 1.0)))


def glide_rise(cycle: CycleSettings, to_go_m: float, flare_rad: float | None = None) -> float:
    """Height of the better controllers' glide path above the aim point ``to_go_m`` before
    it [m]: the flare's line at ``flare_rad`` (None: the glide angle, no flare) over its last
    ``flare_distance_m``, the glide angle's line beyond (continuous; the chapter controller
    flies the straight line)."""
    d_f = cycle.glide.flare_distance_m
    t_g = math.tan(cycle.glide.glide_angle_rad)
    t_f = t_g if flare_rad is None else math.tan(flare_rad)
    if to_go_m <= d_f:
        return to_go_m * t_f
    return d_f * t_f + (to_go_m - d_f) * t_g


def on_rails(plant: PlantParams, x_m: float, y_m: float) -> bool:
    """Whether ``(x_m, y_m)`` lies in the rails' footprint (5 m x 0.4 m about the origin)."""
    gs = plant.ground_station
    return gs.rear_end_x_m <= x_m <= gs.front_end_x_m and abs(y_m) <= 0.5 * gs.rails_width_m


def classify_touchdown(plant: PlantParams, x_m: float, y_m: float, sink_rate_ms: float,
                       cycle: CycleSettings) -> str:
    """Outcome of a touch-down at the cradle height: ``crash`` (sink rate above the limit),
    ``landed`` (inside the rails' footprint, the cradle engages) or ``off_rails``."""
    if sink_rate_ms > cycle.max_sink_rate_ms:
        return "crash"
    return "landed" if on_rails(plant, x_m, y_m) else "off_rails"


def passed_corner(wps: WaypointList, leg_start: tuple[float, float], px: float, py: float) -> bool:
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


def go_around_reason(x, plant, cycle, design, airspeed, alpha_stall, wx, wy, wz,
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
        a = min(dt / cycle.go_around.filter_s, 1.0) if cycle.go_around.filter_s > 0 else 1.0
        for k, raw in enumerate((dh, vy)):
            filtered[k] = raw if math.isnan(filtered[k]) else filtered[k] + a * (raw - filtered[k])
        dh, vy = filtered
    if airspeed < cycle.go_around.stall_margin * design.stall_speed_ms:
        return "near the stall speed"
    ur, _, wr = H.air_velocity_body(x, wx, wy, wz)
    if math.atan2(wr, ur) > alpha_stall - math.radians(2.0):
        return "angle of attack near the stall"
    before_catch = cycle.station.catch_x_m - x[H.X_PX]
    if not cycle.go_around.last_m <= before_catch <= cycle.go_around.window_m:
        return ""
    if abs(dh) > cycle.go_around.dh_m:
        return f"{dh:+.2f} m off the glide line"
    tgo = min(max(to_go, 0.0) / max(vx, 1.0), cycle.go_around.horizon_s)
    yp = x[H.X_PY] + vy * tgo
    if abs(yp) > cycle.go_around.y_m:
        return f"predicted touch-down at Y = {yp:.2f} m"
    return ""
