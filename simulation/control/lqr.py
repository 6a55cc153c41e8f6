"""Linear-quadratic regulator of the aircraft (Sect. 20.4.3), via scipy's Riccati solver.

``u = u_trim - K (x - x_ref)`` with ``K = R^-1 B^T S`` and ``S`` the stabilising solution of the
continuous algebraic Riccati equation ``A^T S + S A - S B R^-1 B^T S + Q = 0``
(:func:`scipy.linalg.solve_continuous_are`). Weights by Bryson's rule: ``Q = diag(1/dx_max^2)``,
``R = diag(1/du_max^2)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_continuous_are

from simulation.errors import SimulationParameterError

__all__ = ["LqrDesign", "lqr", "bryson_weights", "DEFAULT_STATE_SCALES", "closed_loop_poles"]

#: Bryson scales of [u, v, w, phi, theta, psi, p, q, r] [m/s, m/s, m/s, rad, rad, rad, rad/s x3]
DEFAULT_STATE_SCALES = (1.0, 2.0, 1.0, 0.3, 0.1, 0.3, 1.0, 0.5, 1.0)


@dataclass(frozen=True)
class LqrDesign:
    """An LQR gain and the design it came from."""

    #: state feedback gain K (m x n)
    gain: np.ndarray
    #: Riccati solution S (n x n)
    riccati: np.ndarray
    #: closed-loop eigenvalues of A - B K
    poles: np.ndarray


def bryson_weights(state_scales, input_scales) -> tuple[np.ndarray, np.ndarray]:
    """``(Q, R)`` = ``diag(1 / scale^2)`` for states and inputs."""
    xs = np.asarray(state_scales, float)
    us = np.asarray(input_scales, float)
    if np.any(xs <= 0) or np.any(us <= 0):
        raise SimulationParameterError("scales", (xs, us), "all > 0")
    return np.diag(1.0 / xs**2), np.diag(1.0 / us**2)


def lqr(a: np.ndarray, b: np.ndarray, q: np.ndarray, r: np.ndarray) -> LqrDesign:
    """Continuous-time LQR gain for ``dx/dt = A x + B u`` with cost ``x^T Q x + u^T R u``."""
    a, b, q, r = (np.atleast_2d(np.asarray(m, float)) for m in (a, b, q, r))
    s = solve_continuous_are(a, b, q, r)
    k = np.linalg.solve(r, b.T @ s)
    return LqrDesign(gain=k, riccati=s, poles=np.linalg.eigvals(a - b @ k))


def closed_loop_poles(a: np.ndarray, b: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Eigenvalues of ``A - B K``."""
    return np.linalg.eigvals(np.asarray(a) - np.asarray(b) @ np.asarray(k))
