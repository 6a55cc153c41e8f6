"""Straight, elastic, tension-only tether (SPEC Sect. 3; chapter Sect. 20.4.2).

Geometry. The tether leaves the winch drum at ``X = winch_x`` (behind the rails), runs along the
rails to a pulley on the slide at ``(x_s, 0, 0)`` and from there straight to the aircraft's centre
of mass ``p``. Its stretched length is ``l = (x_s - winch_x) + |p - p_pulley|``; its unstretched
length is the length paid out by the winch, ``l_0 = l_0,init + r_1 theta_1``. The pulley is
frictionless, so one tension acts along the whole tether:

    T = E A (l - l_0) / l_0  if l > l_0,  else 0     (tension only: a slack tether does not push)

and a strain ``(l - l_0) / l_0`` beyond the breaking elongation (2 %) is a tether break. The
elastic energy is ``E A (l - l_0)^2 / (2 l_0)`` when taut.

Distributed loads, lumped at the aircraft (the usual straight-tether approximation):

* drag: a straight tether rotating about its ground end sees, at a fraction ``s`` of its length,
  the fraction ``s`` of the aircraft's velocity across it; integrating ``1/2 rho C_d d (s v)^2``
  over the length and asking for the same moment about the ground end gives a force
  ``drag_share = 1/4`` of ``1/2 rho C_d d l |v_perp| v_perp`` at the aircraft, against
  ``v_perp``, the aircraft's air-relative velocity perpendicular to the tether;
* weight: ``weight_share = 1/2`` of the free tether's weight ``mu l g`` at the aircraft, the
  rest carried by the pulley (a uniform line supported at both ends), but never more than the
  weight of the tether hanging below the aircraft down to the lowest point of the catenary with
  the present tension, ``mu g s``, ``s = sqrt(h^2 + 2 a h)``, ``a = T / (mu g)``, ``h`` the
  aircraft's height above the ground. A long tether at low tension sags and lies on the ground;
  without the cap a straight tether of 2 km would hang 30 N on a 25 N aircraft. With ``T = 0``
  the cap is the weight of a tether hanging straight down from the aircraft.

Both grow with the free length. Functions here are numba kernels called by the hybrid step.
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["tether_tension", "tether_lumped_loads", "tether_elastic_energy"]


@njit(cache=True)
def tether_tension(length_m, unstretched_m, axial_stiffness_N):
    """Tension T [N] of the tension-only elastic tether: E A (l - l_0) / l_0, 0 when slack."""
    stretch = length_m - unstretched_m
    if stretch <= 0.0 or unstretched_m <= 0.0:
        return 0.0
    return axial_stiffness_N * stretch / unstretched_m


@njit(cache=True)
def tether_elastic_energy(length_m, unstretched_m, axial_stiffness_N):
    """Elastic energy E A (l - l_0)^2 / (2 l_0) [J], 0 when slack."""
    stretch = length_m - unstretched_m
    if stretch <= 0.0 or unstretched_m <= 0.0:
        return 0.0
    return 0.5 * axial_stiffness_N * stretch * stretch / unstretched_m


@njit(cache=True)
def tether_lumped_loads(
    ex, ey, ez, free_length_m, vrx, vry, vrz, rho, drag_coefficient, diameter_m,
    drag_share, mass_per_length, weight_share, g, height_m, tension_N,
):
    """Share of the tether's drag and weight lumped at the aircraft, inertial frame [N].

    ``(ex, ey, ez)``: unit vector from the pulley to the aircraft; ``(vrx, vry, vrz)``: the
    aircraft's velocity relative to the air; ``height_m``: the aircraft's height above the
    ground; ``tension_N``: the tether tension (for the sag cap of the weight). Returns
    ``(Fx, Fy, Fz)``.
    """
    vdot = vrx * ex + vry * ey + vrz * ez
    px = vrx - vdot * ex
    py = vry - vdot * ey
    pz = vrz - vdot * ez
    vp = math.sqrt(px * px + py * py + pz * pz)
    k = 0.5 * rho * drag_coefficient * diameter_m * free_length_m * drag_share * vp
    mug = mass_per_length * g
    fw = weight_share * mug * free_length_m
    if mug > 0.0:
        h = max(height_m, 0.0)
        hanging = mug * math.sqrt(h * h + 2.0 * (tension_N / mug) * h)
        if hanging < fw:
            fw = hanging
    return -k * px, -k * py, -k * pz + fw
