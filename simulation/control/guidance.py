"""High-level aircraft guidance: way points, altitude and heading laws (Eqs. 20.15-20.21).

* path angle (chapter's sign, Z down: positive when descending) ``gamma = alpha - theta``
  (20.15) with ``alpha = atan(w / u)`` (20.16), ``u, w`` the ground-relative body velocities
  of the state; for wings level this is the path angle over the ground, computed as such by
  :func:`ground_path_angle` (horizontal ground speed floored for strong head winds);
* path-angle reference towards the active way point
  ``gamma_ref = atan((pZ_wp - p_Z) / d_h)`` (20.17), ``d_h`` the horizontal distance to the way
  point (the chapter writes ``pX_wp - p_X``, the same when flying along X; ``d_h`` keeps the law
  valid on every leg of a pattern);
* pitch-rate reference ``q_ref = -k_gamma (gamma_ref - gamma)`` (20.18); the LQR tracks it and its
  integral, the pitch reference (with anti-windup: the pitch reference stays within
  ``max_pitch_lead_rad`` of the measured pitch and within the pitch limits);
* heading reference ``psi_ref = atan2(pY_wp - p_Y, pX_wp - p_X)`` (20.19), low-pass filtered
  with time constant ``heading_filter_s`` and limited to ``max_heading_error_rad`` from the
  measured heading;
* landing alignment (next issue): ``beta_y = atan(p_Y / p_X)`` (20.20), yaw-rate reference
  ``dpsi_ref = k_beta (beta_y,ref - beta_y)`` (20.21), provided by :func:`alignment_yaw_rate`.

Way points switch by proximity (:class:`WaypointList`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from simulation.errors import SimulationParameterError
from simulation.plant import hybrid as H

__all__ = [
    "GuidanceGains",
    "Waypoint",
    "WaypointList",
    "Guidance",
    "GuidanceOutput",
    "path_angle",
    "ground_path_angle",
    "path_angle_reference",
    "pitch_rate_reference",
    "heading_reference",
    "alignment_yaw_rate",
]


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def path_angle(u_air: float, w_air: float, theta: float) -> float:
    """gamma = alpha - theta, Eqs. (20.15)-(20.16) (positive descending) [rad]."""
    return math.atan2(w_air, u_air) - theta


def ground_path_angle(vx: float, vy: float, vz: float, min_ground_speed_ms: float) -> float:
    """Path angle over the ground, chapter's sign (positive descending) [rad].

    For wings-level flight without sideslip, Eqs. (20.15)-(20.16) with the ground-relative
    ``u, w`` equal ``atan2(dZ/dt, v_h)``, ``v_h`` the horizontal ground speed; computed here in
    that form with ``v_h`` floored at ``min_ground_speed_ms``, so the law stays defined (and
    becomes a climb-rate law) when a head wind nearly cancels the airspeed.
    """
    return math.atan2(vz, max(math.hypot(vx, vy), min_ground_speed_ms))


def path_angle_reference(pz_wp: float, pz: float, horizontal_distance_m: float) -> float:
    """gamma_ref = atan((pZ_wp - p_Z) / d_h), Eq. (20.17) [rad]."""
    return math.atan2(pz_wp - pz, max(horizontal_distance_m, 1e-6))


def pitch_rate_reference(k_gamma: float, gamma_ref: float, gamma: float) -> float:
    """q_ref = -k_gamma (gamma_ref - gamma), Eq. (20.18) [rad/s]."""
    return -k_gamma * (gamma_ref - gamma)


def heading_reference(px_wp: float, py_wp: float, px: float, py: float) -> float:
    """psi_ref = atan2(pY_wp - p_Y, pX_wp - p_X), Eq. (20.19) [rad]."""
    return math.atan2(py_wp - py, px_wp - px)


def alignment_yaw_rate(k_beta: float, px: float, py: float, beta_y_ref: float = 0.0) -> float:
    """dpsi_ref = k_beta (beta_y,ref - beta_y), beta_y = atan(p_Y / p_X), Eqs. (20.20)-(20.21)."""
    beta_y = math.atan2(py, px) if px >= 0.0 else math.atan2(-py, -px)
    return k_beta * (beta_y_ref - beta_y)


@dataclass(frozen=True)
class GuidanceGains:
    """Gains and limits of the high-level laws."""

    #: k_gamma of Eq. (20.18) [1/s]
    k_gamma: float = 1.0
    #: limit of |q_ref| [rad/s]
    max_pitch_rate_rad_s: float = 0.3
    #: pitch reference limits [rad]
    min_pitch_rad: float = math.radians(-15.0)
    max_pitch_rad: float = math.radians(20.0)
    #: anti-windup: |theta_ref - theta| at most this [rad]
    max_pitch_lead_rad: float = 0.15
    #: time constant of the heading-reference low-pass filter [s]
    heading_filter_s: float = 1.0
    #: limit of |psi_ref - psi| passed to the LQR [rad]
    max_heading_error_rad: float = 0.5
    #: k_beta of Eq. (20.21) [1/s]
    k_beta: float = 1.0
    #: floor of the horizontal ground speed in the path angle (strong head winds) [m/s]
    min_ground_speed_ms: float = 5.0

    def __post_init__(self) -> None:
        names = ("k_gamma", "max_pitch_rate_rad_s", "heading_filter_s", "max_heading_error_rad")
        for name in names:
            if not getattr(self, name) > 0.0:
                raise SimulationParameterError(f"GuidanceGains.{name}", getattr(self, name), "> 0")


@dataclass(frozen=True)
class Waypoint:
    """A way point, inertial frame (Z down) [m], and its switching radius [m]."""

    x_m: float
    y_m: float
    z_m: float
    radius_m: float = 10.0


@dataclass
class WaypointList:
    """Way points flown in order, switched when within the active one's radius."""

    points: list[Waypoint]
    index: int = 0

    def __post_init__(self) -> None:
        if not self.points:
            raise SimulationParameterError("waypoints", self.points, "at least one way point")

    @property
    def active(self) -> Waypoint:
        return self.points[min(self.index, len(self.points) - 1)]

    @property
    def finished(self) -> bool:
        return self.index >= len(self.points)

    def update(self, px: float, py: float, pz: float) -> bool:
        """Advance past the active way point if within its radius; True if it switched."""
        if self.finished:
            return False
        wp = self.active
        if math.dist((px, py, pz), (wp.x_m, wp.y_m, wp.z_m)) <= wp.radius_m:
            self.index += 1
            return True
        return False


@dataclass
class GuidanceOutput:
    """References for the LQR and diagnostics of one guidance update."""

    theta_ref: float
    q_ref: float
    psi_ref: float
    gamma: float
    gamma_ref: float


@dataclass
class Guidance:
    """The altitude and heading laws with their two internal states (pitch ref, filtered psi)."""

    gains: GuidanceGains = field(default_factory=GuidanceGains)
    theta_ref: float = 0.0
    psi_filtered: float = 0.0

    def reset(self, theta: float, psi: float) -> None:
        """Start the references from the measured attitude (bumpless)."""
        self.theta_ref = theta
        self.psi_filtered = psi

    def update(self, x: np.ndarray, wp: Waypoint, dt: float) -> GuidanceOutput:
        """One update at the high-level rate ``1/dt`` from the plant state ``x``.

        The path angle is taken over the ground (the chapter's ``u, w`` in Eq. 20.16 are the
        state's ground-relative body velocities), so a vertical gust does not look like a
        climb; see :func:`ground_path_angle`.
        """
        vx, vy, vz = H.ground_velocity(x)
        return GuidanceOutput(*self.step(
            x[H.X_PX], x[H.X_PY], x[H.X_PZ], x[H.X_THETA], x[H.X_PSI], vx, vy, vz,
            wp.x_m, wp.y_m, wp.z_m, dt))

    def step(self, px: float, py: float, pz: float, theta: float, psi: float, vx: float,
             vy: float, vz: float, wp_x: float, wp_y: float, wp_z: float,
             dt: float) -> tuple[float, float, float, float, float]:
        """:meth:`update` from the measurements themselves (position, pitch, heading, ground
        velocity) and the way point's coordinates, the cycle's per-tick form (no state array
        to index, no way point or output object to build): ``(theta_ref, q_ref, psi_ref,
        gamma, gamma_ref)``, Eqs. (20.17)-(20.19)."""
        g = self.gains
        gamma = ground_path_angle(vx, vy, vz, g.min_ground_speed_ms)
        dh = math.hypot(wp_x - px, wp_y - py)
        gamma_ref = path_angle_reference(wp_z, pz, dh)
        q_ref = pitch_rate_reference(g.k_gamma, gamma_ref, gamma)
        q_ref = min(max(q_ref, -g.max_pitch_rate_rad_s), g.max_pitch_rate_rad_s)
        th = self.theta_ref + q_ref * dt
        th = min(max(th, theta - g.max_pitch_lead_rad), theta + g.max_pitch_lead_rad)
        self.theta_ref = min(max(th, g.min_pitch_rad), g.max_pitch_rad)
        psi_ref = heading_reference(wp_x, wp_y, px, py)
        a = dt / (g.heading_filter_s + dt)
        self.psi_filtered = _wrap(self.psi_filtered + a * _wrap(psi_ref - self.psi_filtered))
        err = _wrap(self.psi_filtered - psi)
        err = min(max(err, -g.max_heading_error_rad), g.max_heading_error_rad)
        return self.theta_ref, q_ref, _wrap(psi + err), gamma, gamma_ref
