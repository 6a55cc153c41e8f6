"""The measured turbulence the better controllers schedule their margins with.

:class:`GustMonitor` estimates the horizontal gust intensity sigma [m/s] from the wind the
aircraft measures (air data against GPS, Eq. 20.13's ``v_w``): the deviation of each
horizontal component from its mean (a first-order low-pass of ``mean_time_s``), squared and
averaged by a second low-pass of ``variance_time_s``. Before the take-off the ground station has
measured the wind for a while: the estimate starts from a record of that length drawn from the
same random wind model with a seed of its own (an independent record of the same turbulence,
not the one the flight will meet).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["GustMonitor", "record_sigma"]


def record_sigma(times_s: np.ndarray, wind: np.ndarray) -> float:
    """Per-axis horizontal gust intensity of a wind record ``(n, 3)`` [m/s]: the RMS of the
    X and Y components about their means."""
    if len(times_s) < 2:
        return 0.0
    dev = wind[:, :2] - wind[:, :2].mean(axis=0)
    return float(math.sqrt(np.mean(dev * dev)))


@dataclass
class GustMonitor:
    """Running estimate of the horizontal gust intensity (see the module docstring)."""

    #: time constant of the mean wind [s]
    mean_time_s: float = 5.0
    #: time constant of the variance [s]
    variance_time_s: float = 10.0
    #: the mean wind (X, Y) and the variance about it [m/s], [m^2/s^2]
    mean_x: float = math.nan
    mean_y: float = 0.0
    variance: float = 0.0

    def start(self, wx: float, wy: float, sigma_ms: float) -> None:
        """The ground station's measurement before the take-off: mean and intensity."""
        self.mean_x, self.mean_y, self.variance = wx, wy, sigma_ms * sigma_ms

    @property
    def sigma(self) -> float:
        """The present estimate [m/s]."""
        return math.sqrt(max(self.variance, 0.0))

    def update(self, wx: float, wy: float, dt: float) -> float:
        """One tick of the measured wind; returns the intensity sigma [m/s]."""
        if math.isnan(self.mean_x):
            self.mean_x, self.mean_y = wx, wy
        a = dt / self.mean_time_s
        self.mean_x += a * (wx - self.mean_x)
        self.mean_y += a * (wy - self.mean_y)
        dx, dy = wx - self.mean_x, wy - self.mean_y
        self.variance += dt / self.variance_time_s * (0.5 * (dx * dx + dy * dy) - self.variance)
        return math.sqrt(max(self.variance, 0.0))
