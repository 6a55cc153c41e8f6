"""The hybrid plant: full state, pure right-hand side, and the one compiled step kernel.

State ``x`` (``NX = 24``), the 16 states of Eq. (20.14) plus 8 energy accumulators:

====  =========  =====================================================================
 idx  name       meaning [unit]
====  =========  =====================================================================
 0    theta1     winch angle, > 0 pays tether out [rad]
 1    dtheta1    winch speed [rad/s]
 2    theta2     slide-drum angle; the slide is at ``x_s = x_rear + r_2 theta_2`` [rad]
 3    dtheta2    slide-drum speed; the slide's speed is ``r_2 dtheta_2`` [rad/s]
 4-6  pX pY pZ   aircraft centre of mass, inertial, Z down [m]
 7-9  u v w      aircraft velocity (ground-relative), body axes [m/s]
10-12 phi th psi Euler angles [rad]
13-15 p q r      body rates [rad/s]
16    W_M1       work done by the winch motor, integral of u_M1 dtheta1 [J]
17    W_M2       work done by the slide motor [J]
18    W_fric     work of the viscous frictions of winch, drum and rails (<= 0) [J]
19    W_aero     work of the aircraft's aerodynamic force and moment [J]
20    W_prop     work of the thrust on the aircraft [J]
21    W_tload    work of the tether drag and weight lumped at the aircraft [J]
22    E_ob       electrical energy drawn by the propeller, Eq. (20.7) [J]
23    W_cap      energy change of the touch-down capture (mode 2 -> 1, an inelastic jump) [J]
====  =========  =====================================================================

Input ``u`` (``NU = 7``): ``[u_M1, u_M2, aileron, elevator, rudder, flaps, thrust]`` (N m, rad,
N), held over one step (the low-level controllers are sampled once per step).

Modes (Sect. 20.4.2). Mode 1 (``MODE_ON_SLIDE``): the aircraft sits on the slide at the cradle
pitch; aircraft, slide and drum are one rigid body along the rails, driven through the drum line;
the aircraft's states are slaved to the slide (``p_X = x_s + dx``, ``u = v_s cos theta``,
``w = v_s sin theta``), the rails carry the aerodynamic lift and pitching moment. Mode 2
(``MODE_FREE``): separate bodies, the aircraft a 6-DOF rigid body pulled by the tether. The switch
happens when the lift equals the weight (:func:`lift_minus_weight` crosses zero; optionally not
before the slide reaches a release speed, :func:`liftoff_residual`); the kernel locates that
instant inside the step by bisection on the step length.

Energy balance (checked on every run): ``E(t) - E(0) = W_M1 + W_M2 + W_fric + W_aero + W_prop +
W_tload + W_cap``, ``E`` the kinetic energy of drums, slide and aircraft (rotation included), the
aircraft's potential energy and the tether's elastic energy (:func:`mechanical_energy`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from simulation.plant.aircraft import (
    body_to_inertial,
    euler_rates,
    inertial_to_body,
    propeller_power,
    rigid_body_accelerations,
    rotate,
    rotate_back,
    rotation,
    thrust_limit,
)
from simulation.plant.airframe import (
    I_AILERON_MAX,
    I_AILERON_RATE_MAX,
    I_ELEVATOR_MAX,
    I_ELEVATOR_RATE_MAX,
    I_FLAPS_MAX,
    I_FLAPS_MIN,
    I_FLAPS_RATE_MAX,
    I_RUDDER_MAX,
    I_RUDDER_RATE_MAX,
    aero_force_moment_components,
)
from simulation.plant.ground_station import saturate, slide_acceleration, winch_acceleration
from simulation.plant.params import PlantParams
from simulation.plant.tether import tether_elastic_energy, tether_lumped_loads, tether_tension
from simulation.plant.wind import wind_at

# ---- state layout ------------------------------------------------------------------------------
X_TH1, X_DTH1, X_TH2, X_DTH2 = 0, 1, 2, 3
X_PX, X_PY, X_PZ = 4, 5, 6
X_U, X_V, X_W = 7, 8, 9
X_PHI, X_THETA, X_PSI = 10, 11, 12
X_P, X_Q, X_R = 13, 14, 15
X_WM1, X_WM2, X_WFRIC, X_WAERO, X_WPROP, X_WTLOAD, X_EOB, X_WCAP = 16, 17, 18, 19, 20, 21, 22, 23
NX = 24
STATE_NAMES = (
    "theta1_rad", "dtheta1_rad_s", "theta2_rad", "dtheta2_rad_s",
    "pX_m", "pY_m", "pZ_m", "u_ms", "v_ms", "w_ms",
    "phi_rad", "theta_rad", "psi_rad", "p_rad_s", "q_rad_s", "r_rad_s",
    "work_M1_J", "work_M2_J", "work_friction_J", "work_aero_J", "work_thrust_J",
    "work_tether_loads_J", "energy_onboard_J", "work_capture_J",
)

# ---- input layout ------------------------------------------------------------------------------
U_M1, U_M2, U_AIL, U_ELE, U_RUD, U_FLP, U_THR = 0, 1, 2, 3, 4, 5, 6
NU = 7
INPUT_NAMES = (
    "torque_M1_Nm", "torque_M2_Nm", "aileron_rad", "elevator_rad", "rudder_rad", "flaps_rad",
    "thrust_N",
)

MODE_ON_SLIDE = 1
MODE_FREE = 2

# ---- packed plant parameters -------------------------------------------------------------------
P_R1, P_R2, P_J1, P_J2, P_B1, P_B2, P_MS, P_CR, P_TAU1, P_TAU2 = range(10)
P_X_REAR, P_X_FRONT, P_X_WINCH, P_CG_H, P_CG_DX = range(10, 15)
P_EA, P_TD, P_MU, P_TCD, P_TDSHARE, P_TWSHARE, P_EPS_BREAK = range(15, 22)
P_M, P_JX, P_JY, P_JZ, P_JXZ, P_PROP_P, P_PROP_T, P_ETA, P_AP = range(22, 31)
P_RHO, P_G, P_L0_INIT, P_SLIDE_PITCH = range(31, 35)
NP = 35


def pack_plant(params: PlantParams, initial_slack_m: float, slide_pitch_rad: float) -> np.ndarray:
    """Flat float64 array of the plant parameters for the kernel (``P_*`` indices).

    ``initial_slack_m``: tether paid out beyond the taut length at rest on the slide [m];
    ``slide_pitch_rad``: pitch of the aircraft in the slide's cradle [rad].
    """
    gs, te, ac, env = params.ground_station, params.tether, params.aircraft, params.environment
    p = np.zeros(NP)
    p[P_R1], p[P_R2] = gs.winch_radius_m, gs.drum_radius_m
    p[P_J1], p[P_J2] = gs.winch_inertia_kgm2, gs.drum_inertia_kgm2
    p[P_B1], p[P_B2] = gs.winch_friction_Nms, gs.drum_friction_Nms
    p[P_MS], p[P_CR] = gs.slide_mass_kg, gs.rails_friction_kg_s
    p[P_TAU1], p[P_TAU2] = gs.winch_peak_torque_Nm, gs.drum_peak_torque_Nm
    p[P_X_REAR], p[P_X_FRONT], p[P_X_WINCH] = gs.rear_end_x_m, gs.front_end_x_m, gs.winch_x_m
    p[P_CG_H], p[P_CG_DX] = gs.cg_height_on_slide_m, gs.cg_offset_on_slide_m
    p[P_EA], p[P_TD], p[P_MU] = te.axial_stiffness_N, te.diameter_m, te.mass_per_length_kg_m
    p[P_TCD], p[P_TDSHARE], p[P_TWSHARE] = te.drag_coefficient, te.drag_share, te.weight_share
    p[P_EPS_BREAK] = te.breaking_elongation
    p[P_M] = ac.mass_kg
    p[P_JX], p[P_JY], p[P_JZ] = ac.inertia_xx_kgm2, ac.inertia_yy_kgm2, ac.inertia_zz_kgm2
    p[P_JXZ] = ac.inertia_xz_kgm2
    p[P_PROP_P], p[P_PROP_T] = ac.propeller_power_W, ac.peak_thrust_N
    p[P_ETA], p[P_AP] = ac.propeller_efficiency, ac.propeller_disc_area_m2
    p[P_RHO], p[P_G] = env.air_density_kg_m3, env.gravity_m_s2
    free0 = math.hypot(gs.cg_offset_on_slide_m, gs.cg_height_on_slide_m)
    p[P_L0_INIT] = (gs.rear_end_x_m - gs.winch_x_m) + free0 + initial_slack_m
    p[P_SLIDE_PITCH] = slide_pitch_rad
    return p


def initial_state(p: np.ndarray) -> np.ndarray:
    """At rest on the slide at the rails' rear end, tether slack by the initial slack (mode 1)."""
    x = np.zeros(NX)
    x[X_PX] = p[P_X_REAR] + p[P_CG_DX]
    x[X_PZ] = -p[P_CG_H]
    x[X_THETA] = p[P_SLIDE_PITCH]
    return x


# ---- geometry helpers --------------------------------------------------------------------------
@njit(cache=True)
def slide_position(x, p):
    """Slide (pulley) position x_s [m]."""
    return p[P_X_REAR] + p[P_R2] * x[X_TH2]


@njit(cache=True)
def tether_geometry(x, p):
    """``(l, l_0, free, ex, ey, ez)``: stretched, unstretched and free length, unit vector."""
    xs = p[P_X_REAR] + p[P_R2] * x[X_TH2]
    dx = x[X_PX] - xs
    dy = x[X_PY]
    dz = x[X_PZ]
    free = math.sqrt(dx * dx + dy * dy + dz * dz)
    if free > 1e-9:
        ex, ey, ez = dx / free, dy / free, dz / free
    else:
        ex, ey, ez = 1.0, 0.0, 0.0
    length = (xs - p[P_X_WINCH]) + free
    unstretched = p[P_L0_INIT] + p[P_R1] * x[X_TH1]
    return length, unstretched, free, ex, ey, ez


@njit(cache=True)
def tension_of(x, p):
    """Tether tension [N] at state ``x``."""
    length, unstretched, _, _, _, _ = tether_geometry(x, p)
    return tether_tension(length, unstretched, p[P_EA])


@njit(cache=True)
def ground_velocity(x):
    """Aircraft velocity in the inertial frame [m/s]."""
    return body_to_inertial(x[X_PHI], x[X_THETA], x[X_PSI], x[X_U], x[X_V], x[X_W])


@njit(cache=True)
def air_velocity_body(x, wx, wy, wz):
    """Velocity of the aircraft relative to the air, body axes (minus the apparent wind, 20.13)."""
    vx, vy, vz = ground_velocity(x)
    return inertial_to_body(x[X_PHI], x[X_THETA], x[X_PSI], vx - wx, vy - wy, vz - wz)


@njit(cache=True)
def measure(x, t, wind_t, wind_w):
    """The high level's measurements at one tick, in one compiled call (each call from
    Python costs about as much as the little it computes): ``(wx, wy, wz, ur, vr, wr, vx, vy,
    vz)``, the wind at ``t`` (:func:`wind_at`), the air velocity in body axes
    (:func:`air_velocity_body`, Eq. 20.13) and the ground velocity, inertial
    (:func:`ground_velocity`)."""
    wx, wy, wz = wind_at(t, wind_t, wind_w)
    vx, vy, vz = ground_velocity(x)
    ur, vr, wr = inertial_to_body(x[X_PHI], x[X_THETA], x[X_PSI], vx - wx, vy - wy, vz - wz)
    return wx, wy, wz, ur, vr, wr, vx, vy, vz


@njit(cache=True)
def lift_minus_weight(x, u, wx, wy, wz, p, coeffs):
    """Upward aerodynamic force minus weight [N]; its zero crossing ends mode 1 (lift-off)."""
    ur, vr, wr = air_velocity_body(x, wx, wy, wz)
    fx, fy, fz, _, _, _ = aero_force_moment_components(
        ur, vr, wr, 0.0, 0.0, 0.0, u[U_AIL], u[U_ELE], u[U_RUD], u[U_FLP], p[P_RHO], coeffs
    )
    _, _, fzi = body_to_inertial(x[X_PHI], x[X_THETA], x[X_PSI], fx, fy, fz)
    return -fzi - p[P_M] * p[P_G]


@njit(cache=True)
def liftoff_residual(x, u, wx, wy, wz, p, coeffs, release_speed, air=0.0):
    """Lift-off when this turns >= 0: lift >= weight and the cradle's latch open.

    ``min(lift - weight, 10 m (v_s - v_release))`` [N]; the latch opens at the slide speed
    ``release_speed`` (0 = no latch: the chapter's condition, lift equals weight, alone);
    with ``air`` 1 at that airspeed along the rails instead, ``v_s - w_x`` (a tail gust keeps
    it shut).
    """
    lmw = lift_minus_weight(x, u, wx, wy, wz, p, coeffs)
    if release_speed <= 0.0:
        return lmw
    latch = 10.0 * p[P_M] * (p[P_R2] * x[X_DTH2] - air * wx - release_speed)
    return min(lmw, latch)


@njit(cache=True)
def mechanical_energy(x, p):
    """Kinetic + potential + elastic energy of the plant [J] (see the module docstring)."""
    vs = p[P_R2] * x[X_DTH2]
    e = 0.5 * p[P_J1] * x[X_DTH1] ** 2 + 0.5 * p[P_J2] * x[X_DTH2] ** 2
    e += 0.5 * p[P_MS] * vs * vs
    e += 0.5 * p[P_M] * (x[X_U] ** 2 + x[X_V] ** 2 + x[X_W] ** 2)
    pr, qr, rr = x[X_P], x[X_Q], x[X_R]
    e += 0.5 * (p[P_JX] * pr * pr + p[P_JY] * qr * qr + p[P_JZ] * rr * rr)
    e -= p[P_JXZ] * pr * rr
    e += -p[P_M] * p[P_G] * x[X_PZ]
    length, unstretched, _, _, _, _ = tether_geometry(x, p)
    e += tether_elastic_energy(length, unstretched, p[P_EA])
    return e


# ---- right-hand side ---------------------------------------------------------------------------
@njit(cache=True)
def rhs_into(t, x, u, mode, wx, wy, wz, p, coeffs, out):
    """dx/dt of the hybrid plant (Eq. 20.14) written into ``out``; pure in (t, x, u, wind, p).

    Returns the electrical on-board power [W] as a by-product.
    """
    r1, r2 = p[P_R1], p[P_R2]
    m = p[P_M]
    g = p[P_G]
    rho = p[P_RHO]
    vs = r2 * x[X_DTH2]
    length, unstretched, free, ex, ey, ez = tether_geometry(x, p)
    tension = tether_tension(length, unstretched, p[P_EA])

    phi, theta, psi = x[X_PHI], x[X_THETA], x[X_PSI]
    ub, vb, wb = x[X_U], x[X_V], x[X_W]
    pr, qr, rr = x[X_P], x[X_Q], x[X_R]
    rm = rotation(phi, theta, psi)
    vxi, vyi, vzi = rotate(rm, ub, vb, wb)
    ur, vr, wr = rotate_back(rm, vxi - wx, vyi - wy, vzi - wz)
    fax, fay, faz, max_, may, maz = aero_force_moment_components(
        ur, vr, wr, pr, qr, rr, u[U_AIL], u[U_ELE], u[U_RUD], u[U_FLP], rho, coeffs
    )
    fxi, fyi, fzi = rotate(rm, fax, fay, faz)
    thrust = u[U_THR]
    txi = rm[0] * thrust
    lx, ly, lz = tether_lumped_loads(
        ex, ey, ez, free, vxi - wx, vyi - wy, vzi - wz, rho, p[P_TCD], p[P_TD],
        p[P_TDSHARE], p[P_MU], p[P_TWSHARE], g, -x[X_PZ], tension,
    )
    p_ob = propeller_power(thrust, ur, rho, p[P_AP], p[P_ETA])

    for i in range(NX):
        out[i] = 0.0
    # winch
    out[X_TH1] = x[X_DTH1]
    # the motors cannot exceed their peak torques, whatever the input asks
    tau1 = saturate(u[U_M1], p[P_TAU1])
    tau2 = saturate(u[U_M2], p[P_TAU2])
    out[X_DTH1] = winch_acceleration(tau1, tension, x[X_DTH1], r1, p[P_J1], p[P_B1])
    out[X_TH2] = x[X_DTH2]

    if mode == MODE_ON_SLIDE:
        # aircraft + slide + drum, one body along X; rails take Z and the pitching moment
        f_along = fxi + txi + lx - tension
        a_s = slide_acceleration(
            tau2, f_along, vs, r2, p[P_J2], p[P_B2], p[P_MS] + m, p[P_CR]
        )
        out[X_DTH2] = a_s / r2
        out[X_PX] = vs
        out[X_U] = a_s * math.cos(theta)
        out[X_W] = a_s * math.sin(theta)
        out[X_WAERO] = fxi * vs
        out[X_WPROP] = txi * vs
        out[X_WTLOAD] = lx * vs
    else:
        a_s = slide_acceleration(
            tau2, -tension + tension * ex, vs, r2, p[P_J2], p[P_B2], p[P_MS], p[P_CR]
        )
        out[X_DTH2] = a_s / r2
        out[X_PX], out[X_PY], out[X_PZ] = vxi, vyi, vzi
        # external forces on the aircraft, inertial: weight, tether, lumped tether loads
        gx = -tension * ex + lx
        gy = -tension * ey + ly
        gz = -tension * ez + lz + m * g
        gbx, gby, gbz = rotate_back(rm, gx, gy, gz)
        du, dv, dw, dp, dq, dr = rigid_body_accelerations(
            ub, vb, wb, pr, qr, rr,
            fax + thrust + gbx, fay + gby, faz + gbz, max_, may, maz,
            m, p[P_JX], p[P_JY], p[P_JZ], p[P_JXZ],
        )
        out[X_U], out[X_V], out[X_W] = du, dv, dw
        dphi, dth, dpsi = euler_rates(phi, theta, pr, qr, rr)
        out[X_PHI], out[X_THETA], out[X_PSI] = dphi, dth, dpsi
        out[X_P], out[X_Q], out[X_R] = dp, dq, dr
        out[X_WAERO] = fxi * vxi + fyi * vyi + fzi * vzi + max_ * pr + may * qr + maz * rr
        out[X_WPROP] = thrust * ub
        out[X_WTLOAD] = lx * vxi + ly * vyi + lz * vzi

    out[X_WM1] = tau1 * x[X_DTH1]
    out[X_WM2] = tau2 * x[X_DTH2]
    out[X_WFRIC] = -(
        p[P_B1] * x[X_DTH1] ** 2 + p[P_B2] * x[X_DTH2] ** 2 + p[P_CR] * vs * vs
    )
    out[X_EOB] = p_ob
    return p_ob


def rhs(t: float, x: np.ndarray, u: np.ndarray, wind: np.ndarray, p: np.ndarray,
        coeffs: np.ndarray, mode: int = MODE_FREE) -> np.ndarray:
    """dx/dt at ``(t, x, u)`` in the constant wind vector ``wind`` (inertial, m/s); pure.

    ``p`` from :func:`pack_plant`, ``coeffs`` from ``airframe_coefficients``; ``mode`` is
    ``MODE_ON_SLIDE`` or ``MODE_FREE``.
    """
    out = np.zeros(NX)
    rhs_into(
        float(t), np.asarray(x, float), np.asarray(u, float), int(mode),
        float(wind[0]), float(wind[1]), float(wind[2]), p, coeffs, out,
    )
    return out


@njit(cache=True)
def _rk4(t, x, u, mode, h, p, coeffs, wind_t, wind_w, k1, k2, k3, k4, tmp, out):
    wx, wy, wz = wind_at(t, wind_t, wind_w)
    rhs_into(t, x, u, mode, wx, wy, wz, p, coeffs, k1)
    for i in range(NX):
        tmp[i] = x[i] + 0.5 * h * k1[i]
    wx, wy, wz = wind_at(t + 0.5 * h, wind_t, wind_w)
    rhs_into(t + 0.5 * h, tmp, u, mode, wx, wy, wz, p, coeffs, k2)
    for i in range(NX):
        tmp[i] = x[i] + 0.5 * h * k2[i]
    rhs_into(t + 0.5 * h, tmp, u, mode, wx, wy, wz, p, coeffs, k3)
    for i in range(NX):
        tmp[i] = x[i] + h * k3[i]
    wx, wy, wz = wind_at(t + h, wind_t, wind_w)
    rhs_into(t + h, tmp, u, mode, wx, wy, wz, p, coeffs, k4)
    for i in range(NX):
        out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


# ---- low-level controllers, sampled once per step ----------------------------------------------
# controller parameters c[...] (set by the high level between chunks)
C_SLIDE_MODE, C_SLIDE_REF, C_SLIDE_KP, C_SLIDE_KD, C_SLIDE_LIMIT, C_BRAKE_ON = range(6)
C_WINCH_MODE, C_WINCH_KP, C_WINCH_KD, C_T_REF, C_T_GAIN, C_T_ZETA = range(6, 12)
C_AC_MODE, C_PROP_ON, C_FLAPS_CMD, C_ELE_SLIDE, C_V_RELEASE = range(12, 17)
C_WINCH_REF, C_HOLD_T_MAX, C_TD_ARMED, C_CATCH_REACH, C_HOLD_BRAKE = range(17, 22)
#: the cradle's latch opens at an airspeed (1) rather than a slide speed (0)
C_LATCH_AIR = 22
#: the catch's slide speed falls from ``C_SLIDE_REF`` at this tension to zero at twice it
#: (0: the reference at any tension) [N]
C_SLIDE_T_SOFT = 23
NC = 24
#: slide loop modes: torque off / position loop / brake (speed loop to rest, gain ``C_SLIDE_KD``)
#: / speed loop to ``C_SLIDE_REF`` read as a speed [m/s] (the landing's catch)
SLIDE_OFF, SLIDE_POSITION, SLIDE_BRAKE, SLIDE_SPEED = 0, 1, 2, 3
#: winch loop modes: torque off / position latched to the slide (offset ``C_WINCH_REF``) /
#: tension feedback / held at ``C_WINCH_REF`` (tension feedback again while the tension exceeds
#: ``C_HOLD_T_MAX``)
WINCH_OFF, WINCH_LATCHED, WINCH_TENSION, WINCH_HOLD = 0, 1, 2, 3
#: aircraft modes: surfaces held (on the slide) / LQR
AC_HOLD, AC_LQR = 0, 1
# controller state cs[...] (persists between chunks)
CS_AIL, CS_ELE, CS_RUD, CS_FLP, CS_THR = range(5)
NCS = 5
# aircraft LQR state: air-relative u, v, w, then phi, theta, psi, p, q, r
NXA = 9
NUA = 4  # aileron, elevator, rudder, thrust

# events returned by the kernel
EV_NONE, EV_LIFTOFF, EV_TETHER_BREAK, EV_SLIDE_OVERRUN, EV_GROUND, EV_NONFINITE = range(6)
#: the aircraft's centre of mass reached the cradle height (armed by ``C_TD_ARMED``)
EV_TOUCHDOWN = 6


@njit(cache=True)
def _rate_limit(current, command, rate, lo, hi, dt):
    step = rate * dt
    if command > current + step:
        command = current + step
    elif command < current - step:
        command = current - step
    if command > hi:
        command = hi
    elif command < lo:
        command = lo
    return command


@njit(cache=True)
def _wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def _lqr_row(gain, utrim, j, d0, d1, d2, d3, d4, d5, d6, d7, d8):
    """u_j = u_trim,j - K_j (x - x_ref), one row of the LQR law (allocation-free)."""
    return utrim[j] - (
        gain[j, 0] * d0 + gain[j, 1] * d1 + gain[j, 2] * d2 + gain[j, 3] * d3
        + gain[j, 4] * d4 + gain[j, 5] * d5 + gain[j, 6] * d6 + gain[j, 7] * d7
        + gain[j, 8] * d8
    )


@njit(cache=True)
def tension_rate(x, p, tension, unstretched):
    """dT/dt [N/s] from the state (an ideal load-cell differentiator; 0 when slack)."""
    if tension <= 0.0:
        return 0.0
    k = p[P_EA] / unstretched
    vs = p[P_R2] * x[X_DTH2]
    vxi, vyi, vzi = ground_velocity(x)
    _, _, _, ex, ey, ez = tether_geometry(x, p)
    dlen = vs + ex * (vxi - vs) + ey * vyi + ez * vzi
    dl0 = p[P_R1] * x[X_DTH1]
    return k * (dlen - dl0) - tension * dl0 / unstretched


@njit(cache=True)
def touchdown_residual(x, p, reach=0.0):
    """>= 0 once the aircraft's centre of mass is down at the cradle height, or within
    ``reach`` of the pulley (the cradle's catch, 0: height only) [m]."""
    r = x[X_PZ] + p[P_CG_H]
    if reach > 0.0:
        _, _, free, _, _, _ = tether_geometry(x, p)
        r = max(r, reach - free)
    return r


@njit(cache=True)
def capture_onto_slide(x, p):
    """Mode 2 -> 1 at touch-down: the cradle engages the aircraft (an inelastic capture).

    The cradle takes the aircraft and clamps the tether, so aircraft, slide, drum and winch line
    move together along the rails at that instant: their momentum along the rails (drum and
    winch as equivalent masses ``J / r^2``) is conserved; the aircraft is put in the cradle
    (``x_s + dx``, ``Y = 0``, cradle height and pitch, no body rates) and the tether is left
    unstretched. The energy change of the jump (kinetic energy lost, and the tether's elastic energy
    and the aircraft's potential energy of the projection) is added to ``W_cap``, so the energy
    balance still closes. Returns the energy change [J] (<= 0 in a physical capture).
    """
    e0 = mechanical_energy(x, p)
    r1, r2 = p[P_R1], p[P_R2]
    m_a = p[P_M]
    m_s = p[P_MS] + p[P_J2] / (r2 * r2)
    m_w = p[P_J1] / (r1 * r1)
    vx, _, _ = ground_velocity(x)
    v = (m_a * vx + m_s * r2 * x[X_DTH2] + m_w * r1 * x[X_DTH1]) / (m_a + m_s + m_w)
    th = p[P_SLIDE_PITCH]
    x[X_DTH2] = v / r2
    x[X_DTH1] = v / r1
    x[X_PX] = p[P_X_REAR] + r2 * x[X_TH2] + p[P_CG_DX]
    x[X_PY] = 0.0
    x[X_PZ] = -p[P_CG_H]
    x[X_U] = v * math.cos(th)
    x[X_V] = 0.0
    x[X_W] = v * math.sin(th)
    x[X_PHI] = 0.0
    x[X_THETA] = th
    x[X_PSI] = 0.0
    x[X_P] = 0.0
    x[X_Q] = 0.0
    x[X_R] = 0.0
    # the cradle clamps the tether: unstretched at the capture, and from then on the winch
    # line moves with the slide
    length, _, _, _, _, _ = tether_geometry(x, p)
    x[X_TH1] = (length - p[P_L0_INIT]) / r1
    de = mechanical_energy(x, p) - e0
    x[X_WCAP] += de
    return de


@njit(cache=True)
def controllers(t, x, mode, dt, p, coeffs, c, gain, xref, utrim, cs, wx, wy, wz, u):
    """Low-level controllers at one sample: ground-station loops and the aircraft LQR.

    Writes the plant input into ``u`` and updates the surface/thrust states ``cs``.
    """
    r1, r2 = p[P_R1], p[P_R2]
    xs = p[P_X_REAR] + r2 * x[X_TH2]
    vs = r2 * x[X_DTH2]
    length, unstretched, _, ex, _, _ = tether_geometry(x, p)
    tension = tether_tension(length, unstretched, p[P_EA])

    # --- slide drum M2: position loop (PD, loop-shaped) + brake supervisor
    tau2 = 0.0
    if c[C_SLIDE_MODE] == SLIDE_POSITION:
        err = (c[C_SLIDE_REF] - xs) / r2
        tau2 = c[C_SLIDE_KP] * err - c[C_SLIDE_KD] * x[X_DTH2]
    elif c[C_SLIDE_MODE] == SLIDE_BRAKE:
        tau2 = -c[C_SLIDE_KD] * x[X_DTH2]
    elif c[C_SLIDE_MODE] == SLIDE_SPEED:
        # speed loop to the reference speed C_SLIDE_REF [m/s] (same gain as the brake); a
        # tether taut towards an aircraft behind the pulley slows it (the slide outruns a
        # decelerating aircraft), C_SLIDE_T_SOFT
        v_ref = c[C_SLIDE_REF]
        soft = c[C_SLIDE_T_SOFT]
        if soft > 0.0 and tension > soft and ex < 0.0:
            v_ref = v_ref * max(0.0, 2.0 - tension / soft)
        tau2 = c[C_SLIDE_KD] * (v_ref / r2 - x[X_DTH2])
    if c[C_SLIDE_MODE] != SLIDE_OFF and c[C_BRAKE_ON] > 0.0 and vs > 0.0:
        # the aircraft's mass counts once it is on the slide or about to be caught
        loaded = mode == MODE_ON_SLIDE or c[C_TD_ARMED] > 0.0
        moving = p[P_MS] + (p[P_M] if loaded else 0.0)
        m_eq = p[P_J2] / (r2 * r2) + moving
        a_brake = p[P_TAU2] / r2 / m_eq
        # one step of latency margin plus the stopping distance at full brake
        if xs + vs * dt + vs * vs / (2.0 * a_brake) >= c[C_SLIDE_LIMIT]:
            tau2 = -p[P_TAU2]
    u[U_M2] = saturate(tau2, p[P_TAU2])

    # --- winch M1
    tau1 = 0.0
    if c[C_WINCH_MODE] == WINCH_LATCHED:
        ref = (xs - p[P_X_REAR]) / r1 + c[C_WINCH_REF]
        dref = vs / r1
        tau1 = c[C_WINCH_KP] * (ref - x[X_TH1]) + c[C_WINCH_KD] * (dref - x[X_DTH1])
    hold = c[C_WINCH_MODE] == WINCH_HOLD and tension <= c[C_HOLD_T_MAX]
    if hold:
        # position hold with the measured tension fed forward
        err1 = c[C_WINCH_REF] - x[X_TH1]
        tau1 = (
            c[C_WINCH_KP] * err1 - c[C_WINCH_KD] * x[X_DTH1]
            - r1 * tension + p[P_B1] * x[X_DTH1]
        )
        if c[C_HOLD_BRAKE] > 0.0 and err1 * x[X_DTH1] > 0.0:
            # braking curve: once the stopping angle at full torque (plus a step) reaches the
            # angle to go, full torque against the motion; the PD alone switches on a line,
            # too late for a winch whose peak torque stops it over metres (a sized design)
            w1 = abs(x[X_DTH1])
            if w1 * w1 * p[P_J1] / (2.0 * p[P_TAU1]) + w1 * dt >= abs(err1):
                tau1 = -math.copysign(p[P_TAU1], x[X_DTH1])
    elif c[C_WINCH_MODE] == WINCH_TENSION or c[C_WINCH_MODE] == WINCH_HOLD:
        # tension feedback: J1 th1'' = r1 (1 + G)(T - T_ref) + r1 G_d dT/dt (friction compensated)
        gain_t = c[C_T_GAIN]
        k = p[P_EA] / unstretched
        m_w = p[P_J1] / (r1 * r1)
        g_d = 2.0 * c[C_T_ZETA] * math.sqrt((1.0 + gain_t) * m_w / k)
        # tension rate, as an ideal differentiator of the load cell would measure it; it is
        # computed from the state only as a shortcut (a one-sample backward difference at 2 ms
        # makes the re-tensioning snap 4 % step-size dependent)
        dten = tension_rate(x, p, tension, unstretched)
        tref = c[C_T_REF]
        tau1 = (
            -r1 * tref
            + r1 * gain_t * (tension - tref)
            + r1 * g_d * dten
            + p[P_B1] * x[X_DTH1]
        )
    u[U_M1] = saturate(tau1, p[P_TAU1])

    # --- aircraft surfaces and thrust
    if c[C_AC_MODE] == AC_LQR and mode == MODE_FREE:
        ur, vr, wr = air_velocity_body(x, wx, wy, wz)
        dxa0 = ur - xref[0]
        dxa1 = vr - xref[1]
        dxa2 = wr - xref[2]
        dxa3 = x[X_PHI] - xref[3]
        dxa4 = x[X_THETA] - xref[4]
        dxa5 = _wrap(x[X_PSI] - xref[5])
        dxa6 = x[X_P] - xref[6]
        dxa7 = x[X_Q] - xref[7]
        dxa8 = x[X_R] - xref[8]
        a_cmd = _lqr_row(gain, utrim, 0, dxa0, dxa1, dxa2, dxa3, dxa4, dxa5, dxa6, dxa7, dxa8)
        e_cmd = _lqr_row(gain, utrim, 1, dxa0, dxa1, dxa2, dxa3, dxa4, dxa5, dxa6, dxa7, dxa8)
        r_cmd = _lqr_row(gain, utrim, 2, dxa0, dxa1, dxa2, dxa3, dxa4, dxa5, dxa6, dxa7, dxa8)
        t_cmd = _lqr_row(gain, utrim, 3, dxa0, dxa1, dxa2, dxa3, dxa4, dxa5, dxa6, dxa7, dxa8)
        axial = ur
    else:
        a_cmd, e_cmd, r_cmd, t_cmd = 0.0, c[C_ELE_SLIDE], 0.0, 0.0
        axial = 0.0
    amax, emax, rmax = coeffs[I_AILERON_MAX], coeffs[I_ELEVATOR_MAX], coeffs[I_RUDDER_MAX]
    cs[CS_AIL] = _rate_limit(cs[CS_AIL], a_cmd, coeffs[I_AILERON_RATE_MAX], -amax, amax, dt)
    cs[CS_ELE] = _rate_limit(cs[CS_ELE], e_cmd, coeffs[I_ELEVATOR_RATE_MAX], -emax, emax, dt)
    cs[CS_RUD] = _rate_limit(cs[CS_RUD], r_cmd, coeffs[I_RUDDER_RATE_MAX], -rmax, rmax, dt)
    cs[CS_FLP] = _rate_limit(
        cs[CS_FLP], c[C_FLAPS_CMD], coeffs[I_FLAPS_RATE_MAX], coeffs[I_FLAPS_MIN],
        coeffs[I_FLAPS_MAX], dt,
    )
    if c[C_PROP_ON] > 0.0 and mode == MODE_FREE:
        tmax = thrust_limit(axial, p[P_RHO], p[P_AP], p[P_ETA], p[P_PROP_T], p[P_PROP_P])
        cs[CS_THR] = min(max(t_cmd, 0.0), tmax)
    else:
        cs[CS_THR] = 0.0
    u[U_AIL], u[U_ELE], u[U_RUD], u[U_FLP], u[U_THR] = (
        cs[CS_AIL], cs[CS_ELE], cs[CS_RUD], cs[CS_FLP], cs[CS_THR]
    )
    return tension


# ---- logging -----------------------------------------------------------------------------------
L_T = 0
L_X = 1  # NX columns
L_U = L_X + NX  # NU columns
L_TENSION = L_U + NU
L_LPAID, L_LTOTAL, L_XS, L_VS, L_PM1, L_PM2, L_POB, L_MODE = range(L_TENSION + 1, L_TENSION + 9)
L_AIRSPEED, L_ALPHA, L_BETA, L_LMW = range(L_MODE + 1, L_MODE + 5)
NLOG = L_LMW + 1


@njit(cache=True)
def _log_row(row, t, x, u, mode, p, coeffs, wx, wy, wz):
    row[L_T] = t
    for i in range(NX):
        row[L_X + i] = x[i]
    for i in range(NU):
        row[L_U + i] = u[i]
    length, unstretched, _, _, _, _ = tether_geometry(x, p)
    row[L_TENSION] = tether_tension(length, unstretched, p[P_EA])
    row[L_LPAID] = unstretched
    row[L_LTOTAL] = length
    row[L_XS] = p[P_X_REAR] + p[P_R2] * x[X_TH2]
    row[L_VS] = p[P_R2] * x[X_DTH2]
    row[L_PM1] = u[U_M1] * x[X_DTH1]
    row[L_PM2] = u[U_M2] * x[X_DTH2]
    ur, vr, wr = air_velocity_body(x, wx, wy, wz)
    row[L_POB] = propeller_power(u[U_THR], ur, p[P_RHO], p[P_AP], p[P_ETA])
    row[L_MODE] = mode
    va = math.sqrt(ur * ur + vr * vr + wr * wr)
    row[L_AIRSPEED] = va
    row[L_ALPHA] = math.atan2(wr, ur)
    row[L_BETA] = math.asin(vr / va) if va > 1e-9 else 0.0
    row[L_LMW] = lift_minus_weight(x, u, wx, wy, wz, p, coeffs)


# ---- the step kernel ---------------------------------------------------------------------------
@njit(cache=True)
def advance(
    x, t, mode, n_steps, dt, p, coeffs, c, gain, xref, utrim, cs, wind_t, wind_w,
    log, log_row, log_every, step_count,
):
    """Advance the closed loop by up to ``n_steps`` fixed RK4 steps of ``dt``, in place.

    Controllers are sampled at the start of each step (:func:`controllers`). The lift-off (mode 1
    -> 2) is located inside the step by bisection on the step length, and the kernel returns at
    that instant; so is the touch-down (mode 2, armed by ``C_TD_ARMED``: the centre of mass
    reaches the cradle height, or comes within ``C_CATCH_REACH`` of the pulley), after which
    the caller decides whether the cradle engages the aircraft (:func:`capture_onto_slide`,
    mode 2 -> 1). It also returns early on a tether break, a slide overrun, ground contact of
    the aircraft in mode 2, or a non-finite state. Rows of ``log`` are written every
    ``log_every`` steps (``step_count`` counts steps over the whole run).

    Returns ``(t, mode, event, log_row, step_count)``.
    """
    u = np.zeros(NU)
    k1 = np.empty(NX)
    k2 = np.empty(NX)
    k3 = np.empty(NX)
    k4 = np.empty(NX)
    tmp = np.empty(NX)
    xn = np.empty(NX)
    xh = np.empty(NX)
    event = EV_NONE
    n_log = log.shape[0]
    for _ in range(n_steps):
        wx, wy, wz = wind_at(t, wind_t, wind_w)
        controllers(t, x, mode, dt, p, coeffs, c, gain, xref, utrim, cs, wx, wy, wz, u)
        if step_count % log_every == 0 and log_row < n_log:
            _log_row(log[log_row], t, x, u, mode, p, coeffs, wx, wy, wz)
            log_row += 1
        _rk4(t, x, u, mode, dt, p, coeffs, wind_t, wind_w, k1, k2, k3, k4, tmp, xn)
        h_done = dt
        if mode == MODE_ON_SLIDE:
            wx1, wy1, wz1 = wind_at(t + dt, wind_t, wind_w)
            v_rel, l_air = c[C_V_RELEASE], c[C_LATCH_AIR]
            if liftoff_residual(xn, u, wx1, wy1, wz1, p, coeffs, v_rel, l_air) >= 0.0:
                # bisection on the step length for the zero of lift - weight
                lo, hi = 0.0, dt
                for _it in range(60):
                    mid = 0.5 * (lo + hi)
                    _rk4(t, x, u, mode, mid, p, coeffs, wind_t, wind_w, k1, k2, k3, k4, tmp, xh)
                    wxm, wym, wzm = wind_at(t + mid, wind_t, wind_w)
                    if liftoff_residual(xh, u, wxm, wym, wzm, p, coeffs, v_rel, l_air) >= 0.0:
                        hi = mid
                    else:
                        lo = mid
                    if hi - lo < 1e-13:
                        break
                _rk4(t, x, u, mode, hi, p, coeffs, wind_t, wind_w, k1, k2, k3, k4, tmp, xn)
                h_done = hi
                event = EV_LIFTOFF
        elif c[C_TD_ARMED] > 0.0 and touchdown_residual(xn, p, c[C_CATCH_REACH]) >= 0.0:
            # bisection on the step length for the instant the cradle height is reached
            lo, hi = 0.0, dt
            for _it in range(60):
                mid = 0.5 * (lo + hi)
                _rk4(t, x, u, mode, mid, p, coeffs, wind_t, wind_w, k1, k2, k3, k4, tmp, xh)
                if touchdown_residual(xh, p, c[C_CATCH_REACH]) >= 0.0:
                    hi = mid
                else:
                    lo = mid
                if hi - lo < 1e-13:
                    break
            _rk4(t, x, u, mode, hi, p, coeffs, wind_t, wind_w, k1, k2, k3, k4, tmp, xn)
            h_done = hi
            event = EV_TOUCHDOWN
        for i in range(NX):
            x[i] = xn[i]
        t += h_done
        step_count += 1
        if event == EV_LIFTOFF:
            mode = MODE_FREE
            break
        if event == EV_TOUCHDOWN:
            break
        finite = True
        for i in range(NX):
            if not math.isfinite(x[i]):
                finite = False
        if not finite:
            event = EV_NONFINITE
            break
        length, unstretched, _, _, _, _ = tether_geometry(x, p)
        if p[P_EA] > 0.0 and length > unstretched * (1.0 + p[P_EPS_BREAK]):
            event = EV_TETHER_BREAK
            break
        xs_new = p[P_X_REAR] + p[P_R2] * x[X_TH2]
        if xs_new > p[P_X_FRONT] or xs_new < p[P_X_REAR] - 0.05:
            event = EV_SLIDE_OVERRUN
            break
        if mode == MODE_FREE and x[X_PZ] > 0.0:
            event = EV_GROUND
            break
    return t, mode, event, log_row, step_count
