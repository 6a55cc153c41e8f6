"""Dryden turbulence (MIL-F-8785C, low altitude) as a wind disturbance table.

A second disturbance model beside the chapter's uniform samples (SPEC Sect. 5); it has the same
``table(times_s, nominal_ms, rng)`` method as :class:`simulation.plant.wind.UniformHoldDisturbance`
and plugs into :class:`simulation.plant.wind.WindField`.

Model (MIL-F-8785C, also MIL-HDBK-1797, low-altitude form, h below 1000 ft), converted to SI:

* turbulence intensities: sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
  with W20 the wind speed at 20 ft (6.1 m) and h in feet;
* scale lengths: L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2 (feet, converted to m);
* forming filters, with T = L / V (V the aircraft's airspeed, Taylor's frozen-field hypothesis):
  H_u(s) ~ 1 / (1 + T_u s) and H_v,w(s) ~ (1 + sqrt(3) T s) / (1 + T s)^2.

We apply the three components along the inertial axes X (the rails and the nominal wind), Y and Z
rather than the aircraft's body axes: the aircraft flies a pattern at low altitude and the
campaign needs one wind history per flight, independent of its trajectory.  The altitude and the
airspeed that set the time scales are therefore fixed per table (defaults: 30 m, 15 m/s, the
pattern of the 1.68 m aircraft).  Each filter is realised in state space, its gain normalised so
that the stationary standard deviation is exactly sigma (solved with a Lyapunov equation, so the
PSD convention cannot be got wrong), and discretised exactly (Van Loan): the sampled sequence has
the continuous process's autocorrelation at every lag, whatever the table step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.linalg import cholesky, expm, solve_continuous_lyapunov

__all__ = ["DrydenTurbulence", "dryden_scales", "dryden_autocorrelation"]

FT = 0.3048  # m per foot


def dryden_scales(altitude_m: float, w20_ms: float) -> tuple[np.ndarray, np.ndarray]:
    """Scale lengths (L_u, L_v, L_w) [m] and intensities (sigma_u, sigma_v, sigma_w) [m/s].

    MIL-F-8785C low-altitude model; the altitude is clipped to 10 ft ... 1000 ft, its range.
    """
    h_ft = min(max(altitude_m / FT, 10.0), 1000.0)
    base = 0.177 + 0.000823 * h_ft
    l_uv = h_ft / base**1.2 * FT
    sigma_w = 0.1 * w20_ms
    sigma_uv = sigma_w / base**0.4
    return np.array([l_uv, l_uv, h_ft * FT]), np.array([sigma_uv, sigma_uv, sigma_w])


def dryden_autocorrelation(lag_s, scale_m: float, sigma_ms: float, airspeed_ms: float,
                           longitudinal: bool):
    """Closed-form autocorrelation of the Dryden components at ``lag_s`` [m^2/s^2].

    Longitudinal: sigma^2 exp(-x/L); lateral and vertical: sigma^2 (1 - x/(2L)) exp(-x/L), with
    x = V |lag|.  Used by the tests as the oracle of the generator.
    """
    x = airspeed_ms * np.abs(np.asarray(lag_s, dtype=float)) / scale_m
    if longitudinal:
        return sigma_ms**2 * np.exp(-x)
    return sigma_ms**2 * (1.0 - 0.5 * x) * np.exp(-x)


def _state_space(time_constant: float, longitudinal: bool):
    """(A, B, C) of the unit-gain forming filter; the output gain is normalised later."""
    T = time_constant
    if longitudinal:
        return np.array([[-1.0 / T]]), np.array([[1.0]]), np.array([[1.0 / T]])
    a = np.array([[0.0, 1.0], [-1.0 / T**2, -2.0 / T]])
    return a, np.array([[0.0], [1.0]]), np.array([[1.0 / T**2, math.sqrt(3.0) / T]])


def _discretise(a: np.ndarray, b: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact discretisation of dx = A x dt + B dW: (Ad, Qd) by Van Loan's method."""
    n = a.shape[0]
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n] = -a
    m[:n, n:] = b @ b.T
    m[n:, n:] = a.T
    e = expm(m * dt)
    ad = e[n:, n:].T
    qd = ad @ e[:n, n:]
    return ad, 0.5 * (qd + qd.T)


@dataclass(frozen=True)
class DrydenTurbulence:
    """Dryden turbulence on the inertial X, Y, Z axes (MIL-F-8785C, low altitude).

    The intensity follows the nominal wind: W20 = ``w20_factor`` x nominal speed, with a floor
    ``floor_ms`` at low wind (the chapter's campaigns disturb the zero-wind case by +/-1 m/s).
    """

    #: altitude that sets the scale lengths and intensity ratios [m]
    altitude_m: float = 30.0
    #: airspeed of the aircraft through the frozen turbulence field [m/s]
    airspeed_ms: float = 15.0
    #: ratio of the wind at 20 ft (6.1 m) to the nominal wind speed [-]
    w20_factor: float = 1.0
    #: smallest W20 used, so that zero nominal wind still has turbulence [m/s]
    floor_ms: float = 3.0

    def __post_init__(self) -> None:
        from simulation.errors import SimulationParameterError

        for name in ("altitude_m", "airspeed_ms"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise SimulationParameterError(name, value, "a finite number > 0")
        for name in ("w20_factor", "floor_ms"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise SimulationParameterError(name, value, "a finite number >= 0")

    def intensities(self, nominal_ms: float) -> np.ndarray:
        """(sigma_u, sigma_v, sigma_w) at this nominal wind [m/s]."""
        w20 = max(self.w20_factor * abs(nominal_ms), self.floor_ms)
        return dryden_scales(self.altitude_m, w20)[1]

    def table(self, times_s: np.ndarray, nominal_ms: float, rng: np.random.Generator) -> np.ndarray:
        """Turbulence at ``times_s`` (uniformly spaced) [m/s], shape ``(len(times_s), 3)``.

        Each component starts in its stationary distribution, so there is no transient.
        """
        times_s = np.asarray(times_s, dtype=float)
        n = times_s.size
        dt = float(times_s[1] - times_s[0]) if n > 1 else 1.0
        scales, sigmas = dryden_scales(self.altitude_m, max(
            self.w20_factor * abs(nominal_ms), self.floor_ms))
        out = np.zeros((n, 3))
        for axis in range(3):
            longitudinal = axis == 0
            a, b, c = _state_space(scales[axis] / self.airspeed_ms, longitudinal)
            p = solve_continuous_lyapunov(a, -b @ b.T)
            gain = sigmas[axis] / math.sqrt((c @ p @ c.T).item())
            ad, qd = _discretise(a, b, dt)
            lq = cholesky(qd + 1e-300 * np.eye(a.shape[0]), lower=True)
            x = cholesky(p, lower=True) @ rng.standard_normal(a.shape[0])
            noise = rng.standard_normal((n, a.shape[0])) @ lq.T
            out[:, axis] = gain * (_propagate(ad, x, noise) @ c[0])
        return out


@njit(cache=True)
def _propagate(ad, x0, noise):
    """States of x_{k+1} = Ad x_k + noise_k from x0, one row per sample."""
    n, m = noise.shape
    states = np.empty((n, m))
    states[0] = x0
    # element by element: ``ad @ x`` allocated a vector per sample (2 us a sample)
    for k in range(n - 1):
        for i in range(m):
            acc = 0.0
            for j in range(m):
                acc += ad[i, j] * states[k, j]
            states[k + 1, i] = acc + noise[k, i]
    return states
