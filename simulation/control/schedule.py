"""Gain-scheduled LQR: designs at several level trims, interpolated on the measured airspeed.

The chapter designs one LQR at one trim and names gain scheduling as future work (Sect.
20.4.3). Here the same design (linearisation of the free aircraft without tether, Bryson
weights) is repeated at trims spanning the airspeeds met in flight, and the gain used at each
high-level tick is the linear interpolation in airspeed between the two neighbouring designs
(held at the ends of the table). The reference (velocity, attitude) and the trim input stay
those of the commanded flight condition; only the feedback gain is scheduled.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from simulation.control.linearize import linearize
from simulation.control.lqr import DEFAULT_STATE_SCALES, bryson_weights, lqr
from simulation.control.trim import TrimError, find_trim
from simulation.errors import SimulationParameterError
from simulation.plant import hybrid as H

__all__ = ["GainSchedule", "design_schedule", "design_final_schedule", "interpolate_gain",
           "lateral_position_model", "position_trim"]


@dataclass(frozen=True)
class GainSchedule:
    """LQR gains at increasing design airspeeds."""

    #: design airspeeds, increasing [m/s]
    airspeeds_ms: np.ndarray
    #: gains, shape (n, 4, 9)
    gains: np.ndarray
    #: closed-loop eigenvalues of each design (n, 9; n, 11 with the position states)
    poles: np.ndarray
    #: gains on the lateral position Y and its integral, shape (n, 4, 2), or None
    position_gains: np.ndarray | None = None

    def position_gain_at(self, airspeed_ms: float) -> np.ndarray:
        """The interpolated gains (4 x 2) on ``[Y, integral of Y]`` at ``airspeed_ms``."""
        if self.position_gains is None:
            raise SimulationParameterError("position_gains", None, "a lateral tracker design")
        return interpolate_gain(self.airspeeds_ms, self.position_gains, float(airspeed_ms),
                                np.empty(self.position_gains.shape[1:]))

    def gain_at(self, airspeed_ms: float, out: np.ndarray | None = None) -> np.ndarray:
        """The interpolated gain (4 x 9) at ``airspeed_ms`` (held outside the table)."""
        if out is None:
            out = np.empty(self.gains.shape[1:])
        return interpolate_gain(self.airspeeds_ms, self.gains, float(airspeed_ms), out)

    def trim_with_position(self, airspeed_ms: float, utrim0: np.ndarray, y_m: float,
                           y_integral_m_s: float, out: np.ndarray) -> np.ndarray:
        """``out = u_trim - K_Y Y - K_I integral(Y)``, the final LQR's feedback of the lateral
        offset and its integral (gains at ``airspeed_ms``) folded into its trim input."""
        if self.position_gains is None:
            raise SimulationParameterError("position_gains", None, "a lateral tracker design")
        return position_trim(self.airspeeds_ms, self.position_gains, float(airspeed_ms),
                             utrim0, y_m, y_integral_m_s, out)


@njit(cache=True)
def _weights(speeds, airspeed):
    """``(k, a)``: the design airspeeds ``speeds[k] <= airspeed <= speeds[k + 1]`` around
    ``airspeed`` (held at the ends of the table) and its fraction of the way between them."""
    n = speeds.shape[0]
    s = min(max(airspeed, speeds[0]), speeds[n - 1])
    k = 0
    while k < n - 2 and speeds[k + 1] <= s:
        k += 1
    return k, (s - speeds[k]) / (speeds[k + 1] - speeds[k])


@njit(cache=True)
def interpolate_gain(speeds, gains, airspeed, out):
    """``out = (1 - a) K_k + a K_(k+1)``: the gains ``gains`` (n, rows, cols) designed at
    ``speeds`` interpolated linearly at ``airspeed`` (compiled: called at every tick, where
    numpy's per-call overhead on a 4 x 9 array cost more than the arithmetic)."""
    k, a = _weights(speeds, airspeed)
    for i in range(gains.shape[1]):
        for j in range(gains.shape[2]):
            out[i, j] = gains[k, i, j] * (1.0 - a) + a * gains[k + 1, i, j]
    return out


@njit(cache=True)
def position_trim(speeds, position_gains, airspeed, utrim0, y_m, y_integral, out):
    """``out_j = u_trim,j - K_Y,j Y - K_I,j integral(Y)``, the position gains interpolated at
    ``airspeed`` as in :func:`interpolate_gain`."""
    k, a = _weights(speeds, airspeed)
    for j in range(position_gains.shape[1]):
        ky = (1.0 - a) * position_gains[k, j, 0] + a * position_gains[k + 1, j, 0]
        ki = (1.0 - a) * position_gains[k, j, 1] + a * position_gains[k + 1, j, 1]
        out[j] = utrim0[j] - ky * y_m - ki * y_integral
    return out


def design_schedule(
    p: np.ndarray,
    coeffs: np.ndarray,
    flaps_rad: float,
    airspeeds_ms,
    thrust_scale_N: float,
    state_scales=DEFAULT_STATE_SCALES,
    position_scales: tuple[float, float] | None = None,
) -> GainSchedule:
    """LQR designs at the trims of ``airspeeds_ms`` (those without a level trim are skipped).

    ``state_scales``: Bryson scales of the 9 LQR states (default: the chapter design's);
    ``position_scales``: with them [m, m s], each design also has the lateral offset ``Y`` and
    its integral as states (:func:`lateral_position_model`), their gains in ``position_gains``.
    """
    speeds, gains, pos, poles = [], [], [], []
    q, r = bryson_weights(state_scales, (0.2, 0.2, 0.3, thrust_scale_N))
    if position_scales is not None:
        q = np.diag(np.concatenate([np.diag(q), 1.0 / np.asarray(position_scales, float) ** 2]))
    for v in sorted(float(s) for s in airspeeds_ms):
        try:
            trim = find_trim(p, coeffs, v, flaps_rad)
        except TrimError:
            continue
        a, b = linearize(p, coeffs, trim)
        if position_scales is not None:
            a, b = lateral_position_model(a, b, trim.state)
        d = lqr(a, b, q, r)
        speeds.append(v)
        gains.append(d.gain[:, :9])
        pos.append(d.gain[:, 9:])
        poles.append(d.poles)
    if len(speeds) < 2:
        raise SimulationParameterError("airspeeds_ms", list(airspeeds_ms), "two or more trims")
    position_gains = np.array(pos) if position_scales is not None else None
    return GainSchedule(np.array(speeds), np.array(gains), np.array(poles), position_gains)


def lateral_position_model(a: np.ndarray, b: np.ndarray, trim_state: np.ndarray):
    """``(A, B)`` of the 9-state model augmented with ``Y`` and its integral (11 states).

    Ground-track kinematics linearised about straight flight along +X at the trim (psi = 0,
    phi = 0, pitch theta_0, body velocity u_0, w_0; no wind):
    ``dY/dt = (u_0 cos theta_0 + w_0 sin theta_0) psi + v - w_0 phi``.
    """
    if max(abs(trim_state[H.X_V]), abs(trim_state[H.X_PHI]), abs(trim_state[H.X_PSI])) > 1e-9:
        raise SimulationParameterError("trim_state", "v, phi, psi", "a symmetric trim (all 0)")
    u0, w0, th0 = trim_state[H.X_U], trim_state[H.X_W], trim_state[H.X_THETA]
    n, m = a.shape[0], b.shape[1]
    aa = np.zeros((n + 2, n + 2))
    aa[:n, :n] = a
    aa[n, 1] = 1.0  # v
    aa[n, 3] = -w0  # phi
    aa[n, 5] = u0 * np.cos(th0) + w0 * np.sin(th0)  # psi
    aa[n + 1, n] = 1.0  # integral of Y
    bb = np.zeros((n + 2, m))
    bb[:n] = b
    return aa, bb


def design_final_schedule(
    p: np.ndarray,
    coeffs: np.ndarray,
    flaps_rad: float,
    airspeeds_ms,
    thrust_scale_N: float,
    state_scales,
    position_scales=(0.1, 0.2),
) -> GainSchedule:
    """The final's LQR: the 9 states plus the lateral offset ``Y`` from the rails' axis and its
    integral (Bryson scales ``position_scales`` [m, m s]), designed at each trim of
    ``airspeeds_ms`` and interpolated on airspeed like :func:`design_schedule`.

    The chapter aligns the heading with Eqs. (20.20)-(20.21), a guidance law around an LQR that
    knows nothing of the position; here the lateral position is a state of the LQR itself, so the
    roll, yaw and position loops are designed together (damped), and the integral removes a
    steady offset (cross wind, propeller torque, tether).
    """
    return design_schedule(p, coeffs, flaps_rad, airspeeds_ms, thrust_scale_N, state_scales,
                           position_scales)


def steady_turn_bank(a: np.ndarray, b: np.ndarray, gain: np.ndarray) -> float:
    """Bank angle [rad] per radian of heading error held by the closed loop in a steady turn.

    The guidance turns the aircraft by passing the LQR a heading reference a constant error
    ``e`` ahead of the heading (the reference turns with the aircraft), so the LQR settles in a
    steady turn whose bank follows from the linear closed loop ``A - B K`` with the heading
    error fixed: every other state's derivative zero (the 9-state model of
    :func:`simulation.control.linearize.linearize`, whose heading enters no other equation).
    A larger, slower-rolling aircraft under the same Bryson weights banks less per radian
    (the heavy preset's scheduled LQR 1.73, a 20 m design's 1.04), so its turns are wider
    than the circuit's radius unless its heading-error limit is raised.
    """
    acl = a - b @ gain[:, :9]
    keep = [0, 1, 2, 3, 4, 6, 7, 8]  # all but the heading
    # heading error e = +1 (the reference 1 rad to the right): the LQR sees psi - psi_ref = -1
    x = np.linalg.solve(acl[np.ix_(keep, keep)], acl[keep, 5])
    return float(x[3])
