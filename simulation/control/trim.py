"""Straight, level, constant-altitude trim of the free aircraft, found numerically.

The unknowns are the angle of attack (= pitch, since the path is level), the elevator and the
thrust; the equations are the body-axis force balance along x and z and the pitching moment, taken
from the plant's own right-hand side (:func:`simulation.plant.hybrid.rhs`) with the tether
neglected (E A = 0, no tether drag or weight) and no wind. The residual reported is the largest
``|dx/dt|`` over every aircraft state except the along-track position ``p_X`` (which moves at the
trim speed by construction).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import root

from simulation.errors import SimulationParameterError
from simulation.plant import hybrid as H
from simulation.plant.airframe import I_AREA, I_CL0, I_CL_ALPHA, I_CL_FLAP

__all__ = ["Trim", "TrimError", "find_trim", "without_tether"]


class TrimError(SimulationParameterError):
    """No straight level trim for the given airspeed and configuration."""


@dataclass(frozen=True)
class Trim:
    """A straight, level, constant-altitude trim point (no tether, no wind)."""

    #: airspeed [m/s]
    airspeed_ms: float
    #: flap deflection held at trim [rad]
    flaps_rad: float
    #: angle of attack = pitch angle [rad]
    alpha_rad: float
    #: elevator [rad]
    elevator_rad: float
    #: thrust [N]
    thrust_N: float
    #: max |dx/dt| of the aircraft states except p_X [SI]
    residual: float
    #: the full plant state at trim (aircraft at the origin, 100 m up, heading +X)
    state: np.ndarray
    #: the full plant input at trim
    input: np.ndarray

    @property
    def aircraft_state(self) -> np.ndarray:
        """The LQR state at trim: ``[u, v, w, phi, theta, psi, p, q, r]``."""
        x = self.state
        return np.array([x[H.X_U], x[H.X_V], x[H.X_W], x[H.X_PHI], x[H.X_THETA], x[H.X_PSI],
                         x[H.X_P], x[H.X_Q], x[H.X_R]])

    @property
    def aircraft_input(self) -> np.ndarray:
        """The LQR input at trim: ``[aileron, elevator, rudder, thrust]``."""
        return np.array([0.0, self.elevator_rad, 0.0, self.thrust_N])


def without_tether(p: np.ndarray) -> np.ndarray:
    """A copy of the packed plant parameters with the tether removed (E A = 0, no loads)."""
    q = p.copy()
    q[H.P_EA] = 0.0
    q[H.P_MU] = 0.0
    q[H.P_TCD] = 0.0
    return q


def _state_input(z: np.ndarray, airspeed: float, flaps: float) -> tuple[np.ndarray, np.ndarray]:
    alpha, elevator, thrust = z
    x = np.zeros(H.NX)
    x[H.X_PZ] = -100.0
    x[H.X_U] = airspeed * math.cos(alpha)
    x[H.X_W] = airspeed * math.sin(alpha)
    x[H.X_THETA] = alpha
    u = np.zeros(H.NU)
    u[H.U_ELE], u[H.U_FLP], u[H.U_THR] = elevator, flaps, thrust
    return x, u


def _aircraft_residual(dx: np.ndarray) -> np.ndarray:
    return dx[H.X_PY : H.X_R + 1]


def find_trim(
    p: np.ndarray, coeffs: np.ndarray, airspeed_ms: float, flaps_rad: float = 0.0
) -> Trim:
    """Trim at ``airspeed_ms`` with ``flaps_rad``; raises :class:`TrimError` if none exists."""
    if not (math.isfinite(airspeed_ms) and airspeed_ms > 1.0):
        raise TrimError("airspeed_ms", airspeed_ms, "> 1 m/s")
    pn = without_tether(p)
    wind = np.zeros(3)
    m, g, rho = p[H.P_M], p[H.P_G], p[H.P_RHO]
    qs = 0.5 * rho * airspeed_ms**2 * coeffs[I_AREA]
    cl = m * g / qs
    alpha0 = (cl - coeffs[I_CL0] - coeffs[I_CL_FLAP] * flaps_rad) / coeffs[I_CL_ALPHA]

    def fun(z: np.ndarray) -> np.ndarray:
        x, u = _state_input(z, airspeed_ms, flaps_rad)
        dx = H.rhs(0.0, x, u, wind, pn, coeffs, mode=H.MODE_FREE)
        return np.array([dx[H.X_U], dx[H.X_W], dx[H.X_Q]])

    sol = root(fun, np.array([alpha0, 0.0, 0.1 * m * g]), method="hybr",
               options={"xtol": 1e-14})
    x, u = _state_input(sol.x, airspeed_ms, flaps_rad)
    dx = H.rhs(0.0, x, u, wind, pn, coeffs, mode=H.MODE_FREE)
    residual = float(np.max(np.abs(_aircraft_residual(dx))))
    alpha, elevator, thrust = (float(v) for v in sol.x)
    if not residual <= 1e-8 or thrust < 0.0 or abs(alpha) > 0.3:
        raise TrimError(
            "airspeed_ms", airspeed_ms,
            f"a speed with a level trim (residual {residual:.1e}, alpha {alpha:.3f} rad, "
            f"thrust {thrust:.2f} N)",
        )
    return Trim(airspeed_ms, flaps_rad, alpha, elevator, thrust, residual, x, u)
