"""The aircraft as a 6-DOF rigid body (12 states; chapter Sect. 20.4.2, Eqs. 20.10-20.13).

State ``x_g = [p_X, p_Y, p_Z, u, v, w, phi, theta, psi, p, q, r]``: inertial position (Z down),
body-frame velocity, Euler angles (roll, pitch, yaw; 3-2-1), body rates. Inputs: surfaces
``(aileron, elevator, rudder, flaps)`` [rad] and thrust [N] along ``x_b`` through the centre of
mass. Forces: aerodynamic (:mod:`simulation.plant.airframe`), thrust, weight, tether (at the
centre of mass, so no tether moment).

Propeller. The electrical on-board power is the momentum-theory power of Eq. (20.7),
``P = T / eta (sqrt(T / (2 rho A_p) + V^2 / 4) + V / 2)`` with ``V`` the axial airspeed; the
thrust is limited both by the peak thrust and by ``P <= P_max`` (:func:`thrust_limit`), which is
the ``T V <= eta P`` bound with the induced velocity included.
"""

from __future__ import annotations

import math

from numba import njit

__all__ = [
    "euler_rates",
    "body_to_inertial",
    "inertial_to_body",
    "rotation",
    "rotate",
    "rotate_back",
    "rigid_body_accelerations",
    "propeller_power",
    "thrust_limit",
]


@njit(cache=True)
def euler_rates(phi, theta, p, q, r):
    """(phi', theta', psi'), Eq. (20.10)."""
    sph, cph = math.sin(phi), math.cos(phi)
    tth = math.tan(theta)
    cth = math.cos(theta)
    return (
        p + (q * sph + r * cph) * tth,
        q * cph - r * sph,
        (q * sph + r * cph) / cth,
    )


@njit(cache=True)
def body_to_inertial(phi, theta, psi, bx, by, bz):
    """Rotate a body-frame vector into the inertial frame (R = R_z(psi) R_y(theta) R_x(phi))."""
    sph, cph = math.sin(phi), math.cos(phi)
    sth, cth = math.sin(theta), math.cos(theta)
    sps, cps = math.sin(psi), math.cos(psi)
    x = cth * cps * bx + (sph * sth * cps - cph * sps) * by + (cph * sth * cps + sph * sps) * bz
    y = cth * sps * bx + (sph * sth * sps + cph * cps) * by + (cph * sth * sps - sph * cps) * bz
    z = -sth * bx + sph * cth * by + cph * cth * bz
    return x, y, z


@njit(cache=True)
def inertial_to_body(phi, theta, psi, ix, iy, iz):
    """Rotate an inertial vector into the body frame (R^T)."""
    sph, cph = math.sin(phi), math.cos(phi)
    sth, cth = math.sin(theta), math.cos(theta)
    sps, cps = math.sin(psi), math.cos(psi)
    x = cth * cps * ix + cth * sps * iy - sth * iz
    y = (sph * sth * cps - cph * sps) * ix + (sph * sth * sps + cph * cps) * iy + sph * cth * iz
    z = (cph * sth * cps + sph * sps) * ix + (cph * sth * sps - sph * cps) * iy + cph * cth * iz
    return x, y, z


@njit(cache=True)
def rotation(phi, theta, psi):
    """Body-to-inertial rotation R = R_z(psi) R_y(theta) R_x(phi) as a row-major 9-tuple."""
    sph, cph = math.sin(phi), math.cos(phi)
    sth, cth = math.sin(theta), math.cos(theta)
    sps, cps = math.sin(psi), math.cos(psi)
    return (
        cth * cps, sph * sth * cps - cph * sps, cph * sth * cps + sph * sps,
        cth * sps, sph * sth * sps + cph * cps, cph * sth * sps - sph * cps,
        -sth, sph * cth, cph * cth,
    )


@njit(cache=True)
def rotate(rm, bx, by, bz):
    """R b: body-frame vector to the inertial frame, ``rm`` from :func:`rotation`."""
    return (
        rm[0] * bx + rm[1] * by + rm[2] * bz,
        rm[3] * bx + rm[4] * by + rm[5] * bz,
        rm[6] * bx + rm[7] * by + rm[8] * bz,
    )


@njit(cache=True)
def rotate_back(rm, ix, iy, iz):
    """R^T v: inertial vector to the body frame, ``rm`` from :func:`rotation`."""
    return (
        rm[0] * ix + rm[3] * iy + rm[6] * iz,
        rm[1] * ix + rm[4] * iy + rm[7] * iz,
        rm[2] * ix + rm[5] * iy + rm[8] * iz,
    )


@njit(cache=True)
def rigid_body_accelerations(u, v, w, p, q, r, fx, fy, fz, mx, my, mz, m, jx, jy, jz, jxz):
    """(u', v', w', p', q', r') of a rigid body with a plane of symmetry (J_xy = J_yz = 0).

    Newton in the rotating body frame, ``v' = F/m - omega x v``, and Euler's equations
    ``J omega' = M - omega x J omega`` (Beard & McLain Eqs. 3.14-3.17).
    """
    du = r * v - q * w + fx / m
    dv = p * w - r * u + fy / m
    dw = q * u - p * v + fz / m
    # h = J omega
    hx = jx * p - jxz * r
    hy = jy * q
    hz = jz * r - jxz * p
    # rhs = M - omega x h
    ax = mx - (q * hz - r * hy)
    ay = my - (r * hx - p * hz)
    az = mz - (p * hy - q * hx)
    det = jx * jz - jxz * jxz
    dp = (jz * ax + jxz * az) / det
    dq = ay / jy
    dr = (jxz * ax + jx * az) / det
    return du, dv, dw, dp, dq, dr


@njit(cache=True)
def propeller_power(thrust_N, axial_speed_ms, rho, disc_area_m2, efficiency):
    """Electrical power [W] for ``thrust_N`` at the axial airspeed, Eq. (20.7)."""
    if thrust_N <= 0.0:
        return 0.0
    v = max(axial_speed_ms, 0.0)
    if rho <= 0.0:
        return thrust_N * v / efficiency
    induced = math.sqrt(thrust_N / (2.0 * rho * disc_area_m2) + 0.25 * v * v)
    return thrust_N / efficiency * (induced + 0.5 * v)


@njit(cache=True)
def thrust_limit(axial_speed_ms, rho, disc_area_m2, efficiency, peak_thrust_N, peak_power_W):
    """Largest thrust [N] with thrust <= peak and Eq. (20.7) power <= peak (bisection)."""
    if propeller_power(peak_thrust_N, axial_speed_ms, rho, disc_area_m2, efficiency) <= (
        peak_power_W
    ):
        return peak_thrust_N
    lo, hi = 0.0, peak_thrust_N
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if propeller_power(mid, axial_speed_ms, rho, disc_area_m2, efficiency) > peak_power_W:
            hi = mid
        else:
            lo = mid
    return lo
