"""The flight pattern: way points of a roughly rectangular circuit from the aircraft's turn radius.

The aircraft takes off towards ``+X`` (against the wind) and lands towards ``+X`` too, so the
circuit is a right-hand traffic pattern (``Y`` to the right, ``Z`` down): climb-out
along the rails to the first corner, cross-wind leg to ``Y = W``, down-wind leg back past the
station, base leg to the rails' axis, then the approach and final along ``+X`` to the rails.
Every length follows from the turn radius ``R = V^2 / (g tan phi_max)`` at the pattern airspeed
and bank limit (:func:`turn_radius`), the pattern altitude and the climb and glide angles, so a
heavier aircraft (faster at the same lift coefficient) flies a wider and longer pattern.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from simulation.control.guidance import Waypoint
from simulation.errors import SimulationParameterError

__all__ = ["PatternGeometry", "turn_radius", "pattern_geometry"]


def turn_radius(airspeed_ms: float, bank_limit_rad: float, g: float = 9.81) -> float:
    """Radius of a level coordinated turn at the bank limit, ``V^2 / (g tan phi)`` [m]."""
    if not (airspeed_ms > 0.0 and 0.0 < bank_limit_rad < math.pi / 2):
        raise SimulationParameterError(
            "airspeed/bank", (airspeed_ms, bank_limit_rad), "V > 0, bank within (0, 90) deg"
        )
    return airspeed_ms**2 / (g * math.tan(bank_limit_rad))


@dataclass(frozen=True)
class PatternGeometry:
    """The circuit: corner way points and the final approach's aim point."""

    #: turn radius the pattern was derived from [m]
    turn_radius_m: float
    #: pattern altitude above the rails [m]
    altitude_m: float
    #: corners in the order flown: end of climb-out, cross-wind, down-wind, base (Z down)
    corners: tuple[Waypoint, ...]
    #: X of the start of the glide on the rails' axis (the base corner) [m]
    base_x_m: float
    #: the glide's aim point on the rails' axis (X, Z), Z down [m]
    aim_x_m: float
    aim_z_m: float

    def waypoints(self) -> list[Waypoint]:
        """Corners as a fresh list (a :class:`~simulation.control.guidance.WaypointList` input)."""
        return list(self.corners)


def pattern_geometry(
    turn_radius_m: float,
    altitude_m: float = 30.0,
    climb_angle_rad: float = math.radians(7.0),
    glide_angle_rad: float = math.radians(6.0),
    aim_x_m: float = 0.0,
    aim_z_m: float = 0.0,
    width_turns: float = 4.0,
    final_turns: float = 3.0,
) -> PatternGeometry:
    """Corners of the circuit from the turn radius ``R``.

    * climb-out along ``+X`` to ``X_1 = h / tan(climb angle)`` at the pattern altitude ``h``;
    * cross-wind leg to ``Y = W = width_turns R`` (room for two 90-deg turns);
    * down-wind leg back to ``X_b = aim - h / tan(glide) - final_turns R``: the glide from ``h``
      plus a straight of ``final_turns R`` to settle on the axis after the turn onto final;
    * base leg to ``(X_b, 0)``; then the approach along ``+X`` to the aim point.

    Every corner is switched by proximity at radius ``R`` (the turn starts about one radius
    before the corner).
    """
    r = float(turn_radius_m)
    if not (r > 0.0 and altitude_m > 0.0):
        raise SimulationParameterError("turn_radius/altitude", (r, altitude_m), "both > 0")
    x1 = altitude_m / math.tan(climb_angle_rad)
    w = width_turns * r
    xb = aim_x_m - altitude_m / math.tan(glide_angle_rad) - final_turns * r
    z = -altitude_m
    corners = (
        Waypoint(x1, 0.0, z, r),
        Waypoint(x1, w, z, r),
        Waypoint(xb, w, z, r),
        Waypoint(xb, 0.0, z, r),
    )
    return PatternGeometry(r, altitude_m, corners, xb, aim_x_m, aim_z_m)
