"""Wind: a constant vector along the rails plus optional seeded random disturbances.

The take-off and landing run against the wind: the aircraft takes off towards ``+X``, so a
nominal wind speed ``v_w > 0`` is the vector ``(-v_w, 0, 0)`` (SPEC Sect. 5).

The wind is precomputed in Python as a time table ``(t_k, w_k)`` and interpolated linearly in the
compiled step (:func:`wind_at`). A disturbance model is any object with
``table(times_s, nominal_ms, rng) -> ndarray (n, 3)``; two are provided now:

* :class:`UniformHoldDisturbance`: a new uniform sample within ``+/- fraction`` of the nominal
  speed (``+/- floor_ms`` when the nominal wind is zero) on each axis every ``period_s``,
  joined by cosine (C1-smooth) interpolation (SPEC Sect. 5, Table 20.3 campaigns);
* the next issue adds a Dryden model (MIL-F-8785C) with the same ``table`` method.

Everything random draws from a caller-supplied ``numpy.random.Generator`` (reproducible seeds).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numba import njit

from simulation.errors import SimulationParameterError

__all__ = ["Disturbance", "UniformHoldDisturbance", "WindField", "wind_at"]


class Disturbance(Protocol):
    """A random wind disturbance: the table of its inertial components at ``times_s``."""

    def table(
        self, times_s: np.ndarray, nominal_ms: float, rng: np.random.Generator
    ) -> np.ndarray: ...


@dataclass(frozen=True)
class UniformHoldDisturbance:
    """Uniform samples every ``period_s`` on all three axes, cosine-interpolated in between."""

    #: half-width of the uniform distribution as a fraction of the nominal speed [-]
    fraction: float = 0.3
    #: half-width used when the nominal wind is below it (chapter: 1 m/s at zero wind) [m/s]
    floor_ms: float = 1.0
    #: time between samples [s]
    period_s: float = 2.0

    def __post_init__(self) -> None:
        if not self.period_s > 0.0:
            raise SimulationParameterError("period_s", self.period_s, "> 0")
        if not (self.fraction >= 0.0 and self.floor_ms >= 0.0):
            raise SimulationParameterError("fraction/floor_ms", self.fraction, ">= 0")

    def table(self, times_s: np.ndarray, nominal_ms: float, rng: np.random.Generator) -> np.ndarray:
        """Disturbance at ``times_s`` [m/s], shape ``(len(times_s), 3)``."""
        amp = max(self.fraction * abs(nominal_ms), self.floor_ms)
        n = int(math.ceil(times_s[-1] / self.period_s)) + 2
        knots = rng.uniform(-amp, amp, size=(n, 3))
        s = times_s / self.period_s
        k = np.minimum(np.floor(s).astype(int), n - 2)
        frac = s - k
        wgt = 0.5 - 0.5 * np.cos(math.pi * frac)
        return knots[k] * (1.0 - wgt)[:, None] + knots[k + 1] * wgt[:, None]


@dataclass(frozen=True)
class WindField:
    """Nominal wind along the rails (against the take-off) plus an optional disturbance."""

    #: nominal wind speed; the wind blows towards -X (a head wind for the take-off) [m/s]
    speed_ms: float = 0.0
    #: random disturbance model, or None for a constant wind
    disturbance: Disturbance | None = None
    #: time step of the precomputed table when there is a disturbance [s]
    table_step_s: float = field(default=0.05)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.speed_ms) and 0.0 <= self.speed_ms <= 20.0):
            raise SimulationParameterError("wind", self.speed_ms, "a speed within [0, 20] m/s")

    @property
    def nominal_vector(self) -> np.ndarray:
        """The constant part, inertial frame [m/s]."""
        return np.array([-self.speed_ms, 0.0, 0.0])

    def table(
        self, duration_s: float, rng: np.random.Generator | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """``(t [s], w [m/s] (n, 3))``, the wind over ``[0, duration_s]`` for :func:`wind_at`."""
        if self.disturbance is None:
            t = np.array([0.0, max(duration_s, 1e-3)])
            return t, np.tile(self.nominal_vector, (2, 1))
        if rng is None:
            raise SimulationParameterError("seed", None, "a seed when the wind is disturbed")
        n = int(math.ceil(duration_s / self.table_step_s)) + 2
        t = np.arange(n) * self.table_step_s
        w = self.nominal_vector[None, :] + self.disturbance.table(t, self.speed_ms, rng)
        return t, np.ascontiguousarray(w)


@njit(cache=True)
def wind_at(t, table_t, table_w):
    """Wind vector at time ``t``, linear interpolation in the table (held beyond its ends)."""
    n = table_t.shape[0]
    if t <= table_t[0]:
        return table_w[0, 0], table_w[0, 1], table_w[0, 2]
    if t >= table_t[n - 1]:
        return table_w[n - 1, 0], table_w[n - 1, 1], table_w[n - 1, 2]
    # uniform tables are the common case; fall back to a search otherwise
    step = (table_t[n - 1] - table_t[0]) / (n - 1)
    k = int((t - table_t[0]) / step)
    if k > n - 2:
        k = n - 2
    while k > 0 and table_t[k] > t:
        k -= 1
    while k < n - 2 and table_t[k + 1] < t:
        k += 1
    a = (t - table_t[k]) / (table_t[k + 1] - table_t[k])
    return (
        table_w[k, 0] + a * (table_w[k + 1, 0] - table_w[k, 0]),
        table_w[k, 1] + a * (table_w[k + 1, 1] - table_w[k, 1]),
        table_w[k, 2] + a * (table_w[k + 1, 2] - table_w[k, 2]),
    )
