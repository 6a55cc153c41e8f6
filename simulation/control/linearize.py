"""Numerical linearisation of the free aircraft about a trim, tether neglected (Sect. 20.4.3).

State ``[u, v, w, phi, theta, psi, p, q, r]`` (velocity relative to the air, attitude, rates; the
position does not enter the dynamics in still air), input ``[aileron, elevator, rudder,
thrust]``. Central differences on the plant's right-hand side.
"""

from __future__ import annotations

import numpy as np

from simulation.control.trim import Trim, without_tether
from simulation.plant import hybrid as H

__all__ = ["AIRCRAFT_STATES", "AIRCRAFT_INPUTS", "linearize"]

#: plant-state indices of the LQR state
AIRCRAFT_STATES = (H.X_U, H.X_V, H.X_W, H.X_PHI, H.X_THETA, H.X_PSI, H.X_P, H.X_Q, H.X_R)
#: plant-input indices of the LQR input
AIRCRAFT_INPUTS = (H.U_AIL, H.U_ELE, H.U_RUD, H.U_THR)


def linearize(
    p: np.ndarray, coeffs: np.ndarray, trim: Trim, rel_step: float = 1e-6
) -> tuple[np.ndarray, np.ndarray]:
    """``(A, B)`` of ``d(dx)/dt = A dx + B du`` about ``trim`` (9 x 9 and 9 x 4)."""
    pn = without_tether(p)
    wind = np.zeros(3)
    xs, us = list(AIRCRAFT_STATES), list(AIRCRAFT_INPUTS)

    def f(x: np.ndarray, u: np.ndarray) -> np.ndarray:
        return H.rhs(0.0, x, u, wind, pn, coeffs, mode=H.MODE_FREE)[xs]

    a = np.zeros((len(xs), len(xs)))
    b = np.zeros((len(xs), len(us)))
    for j, i in enumerate(xs):
        h = rel_step * max(1.0, abs(trim.state[i]))
        xp, xm = trim.state.copy(), trim.state.copy()
        xp[i] += h
        xm[i] -= h
        a[:, j] = (f(xp, trim.input) - f(xm, trim.input)) / (2.0 * h)
    for j, i in enumerate(us):
        h = rel_step * max(1.0, abs(trim.input[i]))
        up, um = trim.input.copy(), trim.input.copy()
        up[i] += h
        um[i] -= h
        b[:, j] = (f(trim.state, up) - f(trim.state, um)) / (2.0 * h)
    return a, b
