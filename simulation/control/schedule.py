"""Gain-scheduled LQR: designs at several level trims, interpolated on the measured airspeed.

The chapter designs one LQR at one trim and names gain scheduling as future work (Sect.
20.4.3). Here the same design (linearisation of the free aircraft without tether, Bryson
weights) is repeated at trims spanning the airspeeds met in flight, and the gain used at each
high-level tick is the linear interpolation in airspeed between the two neighbouring designs
(held at the ends of the table). The reference (velocity, attitude) and the trim input stay
those of the commanded flight condition; only the feedback gain is scheduled.
"""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from simulation.control.linearize import linearize
from simulation.control.lqr import DEFAULT_STATE_SCALES, bryson_weights, lqr
from simulation.control.trim import TrimError, find_trim
from simulation.errors import SimulationParameterError
from simulation.plant import hybrid as H

__all__ = ["GainSchedule", "design_schedule", "design_final_schedule", "lateral_position_model"]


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

    @cached_property
    def _speeds(self) -> tuple[float, ...]:
        return tuple(float(v) for v in self.airspeeds_ms)

    def _weights(self, airspeed_ms: float) -> tuple[int, float]:
        # plain Python on a handful of speeds: called every 40-ms tick, where numpy's
        # per-call overhead on scalars cost a sixth of a flight's wall time
        v = self._speeds
        s = min(max(float(airspeed_ms), v[0]), v[-1])
        k = min(max(bisect_right(v, s) - 1, 0), len(v) - 2)
        return k, (s - v[k]) / (v[k + 1] - v[k])

    def position_gain_at(self, airspeed_ms: float) -> np.ndarray:
        """The interpolated gains (4 x 2) on ``[Y, integral of Y]`` at ``airspeed_ms``."""
        if self.position_gains is None:
            raise SimulationParameterError("position_gains", None, "a lateral tracker design")
        k, a = self._weights(airspeed_ms)
        return (1.0 - a) * self.position_gains[k] + a * self.position_gains[k + 1]

    def gain_at(self, airspeed_ms: float, out: np.ndarray | None = None) -> np.ndarray:
        """The interpolated gain (4 x 9) at ``airspeed_ms`` (held outside the table)."""
        k, a = self._weights(airspeed_ms)
        if out is None:
            return (1.0 - a) * self.gains[k] + a * self.gains[k + 1]
        np.multiply(self.gains[k], 1.0 - a, out=out)
        out += a * self.gains[k + 1]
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
                           position_scales)  # fmt: skip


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
