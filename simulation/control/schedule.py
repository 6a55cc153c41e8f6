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

from simulation.control.linearize import linearize
from simulation.control.lqr import DEFAULT_STATE_SCALES, bryson_weights, lqr
from simulation.control.trim import TrimError, find_trim
from simulation.errors import SimulationParameterError

__all__ = ["GainSchedule", "design_schedule"]


@dataclass(frozen=True)
class GainSchedule:
    """LQR gains at increasing design airspeeds."""

    #: design airspeeds, increasing [m/s]
    airspeeds_ms: np.ndarray
    #: gains, shape (n, 4, 9)
    gains: np.ndarray
    #: closed-loop eigenvalues of each design (n, 9)
    poles: np.ndarray

    def gain_at(self, airspeed_ms: float, out: np.ndarray | None = None) -> np.ndarray:
        """The interpolated gain (4 x 9) at ``airspeed_ms`` (held outside the table)."""
        v = self.airspeeds_ms
        s = float(np.clip(airspeed_ms, v[0], v[-1]))
        k = int(np.searchsorted(v, s, side="right")) - 1
        k = min(max(k, 0), len(v) - 2)
        a = (s - v[k]) / (v[k + 1] - v[k])
        g = (1.0 - a) * self.gains[k] + a * self.gains[k + 1]
        if out is None:
            return g
        out[:, :] = g
        return out


def design_schedule(
    p: np.ndarray,
    coeffs: np.ndarray,
    flaps_rad: float,
    airspeeds_ms,
    thrust_scale_N: float,
    state_scales=DEFAULT_STATE_SCALES,
) -> GainSchedule:
    """LQR designs at the trims of ``airspeeds_ms`` (those without a level trim are skipped).

    ``state_scales``: Bryson scales of the 9 LQR states (default: the chapter design's)."""
    speeds, gains, poles = [], [], []
    q, r = bryson_weights(state_scales, (0.2, 0.2, 0.3, thrust_scale_N))
    for v in sorted(float(s) for s in airspeeds_ms):
        try:
            trim = find_trim(p, coeffs, v, flaps_rad)
        except TrimError:
            continue
        a, b = linearize(p, coeffs, trim)
        d = lqr(a, b, q, r)
        speeds.append(v)
        gains.append(d.gain)
        poles.append(d.poles)
    if len(speeds) < 2:
        raise SimulationParameterError("airspeeds_ms", list(airspeeds_ms), "two or more trims")
    return GainSchedule(np.array(speeds), np.array(gains), np.array(poles))
