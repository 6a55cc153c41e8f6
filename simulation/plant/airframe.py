"""Aerodynamic model of the 1.68 m foam airframe (SPEC section 3, Sect. 20.4.2 of the chapter).

The chapter took its coefficients from XFLR5 and does not print them, so this module supplies one
documented, physically consistent set of stability and control derivatives for a foam model of
1.68 m span and aspect ratio 8.9 with flaps, in the coefficient form of

* R. W. Beard and T. W. McLain, *Small Unmanned Aircraft: Theory and Practice*, Princeton
  University Press, 2012, ch. 4 (forces and moments linear in angles, rates and surfaces; the
  sigmoid blend into flat-plate lift past stall) and app. E (the Aerosonde set).

Starting points, checked rather than trusted:

* ROSflight, ``rosflight/rosflight_ros_pkgs``, ``rosflight_sim/params/skyhunter_dynamics.yaml``
  (Sonicmodell Skyhunter 1800 mm, EPO foam, 2.28 kg, b = 1.795 m, S = 0.4296 m2, AR = 7.5).
  Its control derivatives (CL_de 0.13, CD_de 0.0135, Cm_de -0.99, Cl_da 0.17, Cn_da -0.011,
  CY_da 0.075) are copied verbatim from the Aerosonde set of ``aerosonde_dynamics.yaml`` (Beard &
  McLain app. E); the signs its authors flag "to check" are settled here by the sign conventions
  below. Its CD0 = 0.00445 is a fraction of a foam model's zero-lift drag and its
  ``wing_alpha0`` = 3 deg would stall the wing below the climb lift coefficient; neither is used.
* ROSflight, same folder, ``xflr5_anaconda_dynamics.yaml`` (RMRC Anaconda, XFLR5, the chapter's
  method). XFLR5 reports body-axis CZ/CX and its own control-surface sign convention: its
  CL_de = -0.47 and Cl_da = -0.34 have the opposite sign of Beard & McLain's, its rudder
  derivatives too; we use it for magnitudes (rate derivatives, rudder power, CY_r), not signs.

How the set was scaled to our geometry (b = 1.68 m, AR = 8.9, S = b^2/AR = 0.317 m2,
c = b/AR = 0.189 m). The derivatives are non-dimensional (forces by q S, pitching moment by q S c,
roll and yaw by q S b, rates by c/(2V) and b/(2V)), so for an airframe geometrically similar to
the Skyhunter in its tail volumes and tail-arm ratios they carry over unchanged. The exceptions:

* lift slope, by the Helmbold/DATCOM aspect-ratio factor 2 pi AR / (2 + sqrt(AR^2 + 4)):
  5.107 * f(8.9) / f(7.5) = 5.32 /rad; roll damping Cl_p, proportional to it, likewise;
* drag: a parabolic polar CD0 + CL^2 / (pi e AR) with CD0 = 0.038 (foam at Re ~ 1.5e5: wing
  profile, fuselage, tail, the slide hook and skid) and e = 0.65 (small-model Oswald factor,
  low-Re lift-dependent profile drag included); the trimmed maximum glide ratio is 10.7;
* the centre of mass is our choice: Cm_alpha = -0.12 CL_alpha, a 12 % static margin (the
  Skyhunter set implies 25 %, very nose-heavy);
* elevator lift from the tail arm: CL_de = -Cm_de c / l_t with l_t = 3.5 c (0.66 m), 0.28
  (the Aerosonde/Skyhunter 0.13 implies an implausible 7.6 chords);
* flaps (not in either source): plain flaps, 25 % chord on the inner ~55 % of the span,
  DATCOM-style estimate CL_flap = 1.0 /rad, Cm_flap = -0.15 /rad (nose down), CD_flap
  = 0.03 /rad;
* stall: Beard & McLain's blend with their transition rate M = 50 and alpha0 = 15 deg, which puts
  the peak of the lift curve at 12.2 deg with CLmax = 1.33 clean (1.58 with 15 deg of flaps), the
  range of a foam model's cambered section at Re ~ 1.5e5;
* take-off on the slide: flaps 15 deg and the cradle pitch 2.2 deg give CL = 0.776, lift-off of the
  2.54 kg aircraft at 13.0 m/s (SPEC section 3: CL near 0.77).

Kept from the Skyhunter set (rounded): CL0, CL_q, Cm0, Cm_de, CD_de, CY_beta, Cl_beta, Cl_da,
Cn_beta, Cn_p, Cn_r, Cn_da. Chosen between or from the other sources: Cm_q = -15 (Skyhunter
-17.8, XFLR5 Anaconda -13.4); CY_dr = 0.17, Cn_dr = -0.07 (Aerosonde 0.19 / -0.069, the Skyhunter
leaves them 0 "to check"); Cl_dr = 0.01 (Anaconda magnitude); CY_r = 0.2 (fin estimate, Anaconda
0.165); Cl_r = 0.15 (about CL/4 at the climb CL of 0.6). Set to zero: CY_da (the Skyhunter's
0.075, flagged, is the Aerosonde's and has no clear mechanism) and CY_p (the fin and the wing
contributions have opposite signs; the Skyhunter's 0.07 is not supported by either source).
The short-period and Dutch-roll modes this set gives are checked in the tests, with an inertia
estimate (the Skyhunter's, scaled by m b^2): damping ratios about 0.7-0.8 and 0.2-0.3.

Sign conventions (Beard & McLain). Body axes x forward, y right wing, z down; moments about the
centre of mass, positive by the right-hand rule (roll right wing down, pitch nose up, yaw nose
right). alpha = atan2(w_r, u_r), beta = asin(v_r / |V|), with (u_r, v_r, w_r) the velocity of the
aircraft relative to the air mass in body axes. Surfaces [rad]: positive aileron gives a positive
rolling moment (right wing down) with adverse yaw (Cn_da < 0); positive elevator is trailing edge
down and gives more lift and a nose-down moment (CL_de > 0, Cm_de < 0); positive rudder is
trailing edge left: side force to the right, nose-left yaw, a small right-wing-down roll
(CY_dr > 0, Cn_dr < 0, Cl_dr > 0, the fin above the roll axis); flaps are positive trailing edge
down, 0 when retracted. Thrust is not part of this module (it acts along x_b through the centre of
mass in :func:`longitudinal_trim`).

Numba use. :func:`airframe_coefficients` packs a frozen :class:`Airframe` into a flat float64
array read by the kernels through the ``I_*`` index constants. The allocation-free kernel is
:func:`aero_force_moment_components` (scalars in, a 6-tuple out; numba keeps it in registers);
:func:`aero_force_moment` wraps it and returns two new 3-arrays for convenience. Measured in a
numba loop on this machine: about 65 ns per call for the tuple kernel, 120 ns for the array one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from numba import njit
from scipy.optimize import minimize_scalar, root

__all__ = [
    "Airframe",
    "FOAM_168",
    "TrimError",
    "LongitudinalTrim",
    "airframe_coefficients",
    "aero_force_moment",
    "aero_force_moment_components",
    "air_data",
    "MIN_AIRSPEED_MS",
    "lift_coefficient",
    "drag_coefficient",
    "stall_blend",
    "cl_max",
    "longitudinal_trim",
    "glide_ratio_max",
    "helmbold_lift_slope",
    "N_COEFFS",
]


def helmbold_lift_slope(aspect_ratio: float) -> float:
    """Finite-wing lift slope of a thin section, Helmbold/DATCOM form [1/rad]."""
    return 2.0 * math.pi * aspect_ratio / (2.0 + math.sqrt(aspect_ratio**2 + 4.0))


_SKYHUNTER_AR = 1.795**2 / 0.4296
_AR = 8.9
_AR_FACTOR = helmbold_lift_slope(_AR) / helmbold_lift_slope(_SKYHUNTER_AR)


@dataclass(frozen=True)
class Airframe:
    """Geometry, stability and control derivatives of a rigid airframe (Beard & McLain form).

    Non-dimensionalisation: forces by ``q S``, pitching moment by ``q S c``, rolling and yawing
    moments by ``q S b``, the pitch rate by ``c / (2 V)``, roll and yaw rates by ``b / (2 V)``,
    with ``q = rho V^2 / 2``. Angles and deflections in rad.
    """

    # --- geometry ---
    #: wing span b [m]
    span_m: float = 1.68
    #: aspect ratio b^2 / S [-]
    aspect_ratio: float = _AR

    # --- lift ---
    #: lift coefficient at zero angle of attack, flaps and elevator neutral [-]
    CL0: float = 0.31
    #: lift slope dCL/dalpha [1/rad]
    CL_alpha: float = 5.32
    #: lift due to pitch rate dCL/d(q c / 2V) [-]
    CL_q: float = 8.7
    #: lift due to elevator dCL/d(elevator) [1/rad]
    CL_de: float = 0.28
    #: lift due to flaps dCL/d(flaps) [1/rad]
    CL_flap: float = 1.0

    # --- drag: CD0 + (CL_lin)^2 / (pi e AR) + CD_flap |flaps| + sum CD_d* |surface| ---
    #: zero-lift (parasite) drag coefficient [-]
    CD0: float = 0.038
    #: Oswald efficiency factor e of the parabolic polar [-]
    oswald: float = 0.65
    #: drag due to flap deflection dCD/d|flaps| [1/rad]
    CD_flap: float = 0.03
    #: drag due to aileron deflection dCD/d|aileron| [1/rad]
    CD_da: float = 0.01
    #: drag due to elevator deflection dCD/d|elevator| [1/rad]
    CD_de: float = 0.0135
    #: drag due to rudder deflection dCD/d|rudder| [1/rad]
    CD_dr: float = 0.01
    #: drag due to pitch rate dCD/d(q c / 2V) [-]
    CD_q: float = 0.0

    # --- pitching moment (about the centre of mass) ---
    #: pitching moment coefficient at zero alpha, surfaces neutral [-]
    Cm0: float = 0.026
    #: pitch stiffness dCm/dalpha [1/rad] (-0.12 CL_alpha: 12 % static margin)
    Cm_alpha: float = -0.12 * 5.32
    #: pitch damping dCm/d(q c / 2V) [-]
    Cm_q: float = -15.0
    #: elevator power dCm/d(elevator) [1/rad]
    Cm_de: float = -0.99
    #: pitching moment due to flaps dCm/d(flaps) [1/rad]
    Cm_flap: float = -0.15

    # --- side force ---
    #: side force due to sideslip dCY/dbeta [1/rad]
    CY_beta: float = -0.37
    #: side force due to roll rate dCY/d(p b / 2V) [-]
    CY_p: float = 0.0
    #: side force due to yaw rate dCY/d(r b / 2V) [-]
    CY_r: float = 0.2
    #: side force due to aileron dCY/d(aileron) [1/rad]
    CY_da: float = 0.0
    #: side force due to rudder dCY/d(rudder) [1/rad]
    CY_dr: float = 0.17

    # --- rolling moment ---
    #: dihedral effect dCl/dbeta [1/rad]
    Cl_beta: float = -0.08
    #: roll damping dCl/d(p b / 2V) [-]
    Cl_p: float = -0.5077 * _AR_FACTOR
    #: roll due to yaw rate dCl/d(r b / 2V) [-] (about CL/4 at the climb CL 0.6)
    Cl_r: float = 0.15
    #: aileron power dCl/d(aileron) [1/rad]
    Cl_da: float = 0.17
    #: roll due to rudder dCl/d(rudder) [1/rad]
    Cl_dr: float = 0.01

    # --- yawing moment ---
    #: weathercock stability dCn/dbeta [1/rad]
    Cn_beta: float = 0.13
    #: yaw due to roll rate dCn/d(p b / 2V) [-]
    Cn_p: float = -0.036
    #: yaw damping dCn/d(r b / 2V) [-]
    Cn_r: float = -0.15
    #: adverse yaw of the ailerons dCn/d(aileron) [1/rad]
    Cn_da: float = -0.011
    #: rudder power dCn/d(rudder) [1/rad]
    Cn_dr: float = -0.07

    # --- stall (Beard & McLain ch. 4: sigmoid blend into flat-plate lift) ---
    #: sigmoid transition rate M of the stall blend [1/rad]
    stall_rate: float = 50.0
    #: centre alpha0 of the stall blend [rad]; with M = 50 CL peaks about 2.8 deg earlier
    stall_alpha0_rad: float = math.radians(15.0)

    # --- control surfaces: deflection and rate limits ---
    #: aileron deflection limit, symmetric [rad]
    aileron_max_rad: float = math.radians(25.0)
    #: elevator deflection limit, symmetric [rad]
    elevator_max_rad: float = math.radians(25.0)
    #: rudder deflection limit, symmetric [rad]
    rudder_max_rad: float = math.radians(30.0)
    #: flap deflection, lower limit (retracted) [rad]
    flaps_min_rad: float = 0.0
    #: flap deflection, upper limit (fully down) [rad]
    flaps_max_rad: float = math.radians(30.0)
    #: aileron rate limit [rad/s]
    aileron_rate_max_rad_s: float = 5.0
    #: elevator rate limit [rad/s]
    elevator_rate_max_rad_s: float = 5.0
    #: rudder rate limit [rad/s]
    rudder_rate_max_rad_s: float = 5.0
    #: flap rate limit [rad/s]
    flaps_rate_max_rad_s: float = 1.0

    # --- take-off configuration on the slide ---
    #: flap setting for the take-off run [rad]
    takeoff_flaps_rad: float = math.radians(15.0)
    #: pitch of the aircraft in the slide's cradle (= alpha on the slide in still air) [rad]
    slide_pitch_rad: float = math.radians(2.2)

    @property
    def area_m2(self) -> float:
        """Wing reference area S = b^2 / AR [m2]."""
        return self.span_m**2 / self.aspect_ratio

    @property
    def chord_m(self) -> float:
        """Mean aerodynamic chord c = b / AR [m] (rectangular planform)."""
        return self.span_m / self.aspect_ratio

    @property
    def induced_drag_factor(self) -> float:
        """k = 1 / (pi e AR) of the parabolic polar [-]."""
        return 1.0 / (math.pi * self.oswald * self.aspect_ratio)

    @property
    def static_margin(self) -> float:
        """Static margin -Cm_alpha / CL_alpha, a fraction of the chord [-]."""
        return -self.Cm_alpha / self.CL_alpha


#: The airframe of both presets (light 1.2 kg and heavy 2.54 kg; mass and inertia live elsewhere).
FOAM_168 = Airframe()

# ---------------------------------------------------------------------------------------------
# Flat coefficient array for numba. Order fixed here; the derived quantities come last.
# ---------------------------------------------------------------------------------------------
_PACKED_FIELDS = (
    "CL0", "CL_alpha", "CL_q", "CL_de", "CL_flap",
    "CD0", "oswald", "CD_flap", "CD_da", "CD_de", "CD_dr", "CD_q",
    "Cm0", "Cm_alpha", "Cm_q", "Cm_de", "Cm_flap",
    "CY_beta", "CY_p", "CY_r", "CY_da", "CY_dr",
    "Cl_beta", "Cl_p", "Cl_r", "Cl_da", "Cl_dr",
    "Cn_beta", "Cn_p", "Cn_r", "Cn_da", "Cn_dr",
    "stall_rate", "stall_alpha0_rad",
    "aileron_max_rad", "elevator_max_rad", "rudder_max_rad", "flaps_min_rad", "flaps_max_rad",
    "aileron_rate_max_rad_s", "elevator_rate_max_rad_s", "rudder_rate_max_rad_s",
    "flaps_rate_max_rad_s",
    "span_m", "aspect_ratio",
)

I_CL0 = 0
I_CL_ALPHA = 1
I_CL_Q = 2
I_CL_DE = 3
I_CL_FLAP = 4
I_CD0 = 5
I_OSWALD = 6
I_CD_FLAP = 7
I_CD_DA = 8
I_CD_DE = 9
I_CD_DR = 10
I_CD_Q = 11
I_CM0 = 12
I_CM_ALPHA = 13
I_CM_Q = 14
I_CM_DE = 15
I_CM_FLAP = 16
I_CY_BETA = 17
I_CY_P = 18
I_CY_R = 19
I_CY_DA = 20
I_CY_DR = 21
I_CLL_BETA = 22  # CLL_*: rolling moment (lower-case l in Beard & McLain)
I_CLL_P = 23
I_CLL_R = 24
I_CLL_DA = 25
I_CLL_DR = 26
I_CN_BETA = 27
I_CN_P = 28
I_CN_R = 29
I_CN_DA = 30
I_CN_DR = 31
I_STALL_RATE = 32
I_STALL_ALPHA0 = 33
I_AILERON_MAX = 34
I_ELEVATOR_MAX = 35
I_RUDDER_MAX = 36
I_FLAPS_MIN = 37
I_FLAPS_MAX = 38
I_AILERON_RATE_MAX = 39
I_ELEVATOR_RATE_MAX = 40
I_RUDDER_RATE_MAX = 41
I_FLAPS_RATE_MAX = 42
I_SPAN = 43
I_ASPECT_RATIO = 44
# derived
I_AREA = 45  #: S [m2]
I_CHORD = 46  #: c [m]
I_K_INDUCED = 47  #: 1 / (pi e AR) [-]
#: length of the packed array
N_COEFFS = 48


def airframe_coefficients(a: Airframe) -> np.ndarray:
    """Pack ``a`` into a flat float64 array indexed by the module's ``I_*`` constants."""
    out = np.empty(N_COEFFS, dtype=np.float64)
    for i, name in enumerate(_PACKED_FIELDS):
        out[i] = float(getattr(a, name))
    out[I_AREA] = a.area_m2
    out[I_CHORD] = a.chord_m
    out[I_K_INDUCED] = a.induced_drag_factor
    return out


# ---------------------------------------------------------------------------------------------
# Kernels
# ---------------------------------------------------------------------------------------------
#: below this airspeed [m/s] the aerodynamic force and moment are returned as exact zeros
MIN_AIRSPEED_MS = 0.1


@njit(cache=True)
def air_data(u_r, v_r, w_r):
    """Airspeed [m/s], angle of attack and sideslip [rad] from the air-relative body velocity.

    ``alpha = atan2(w_r, u_r)``, ``beta = asin(v_r / |V|)`` (Beard & McLain ch. 2), evaluated
    as ``atan2(v_r, sqrt(u_r^2 + w_r^2))``, the same angle but well conditioned near +/-90 deg
    where asin loses digits; all 0 when ``|V| = 0``.
    """
    va = math.sqrt(u_r * u_r + v_r * v_r + w_r * w_r)
    if va == 0.0:
        return 0.0, 0.0, 0.0
    return va, math.atan2(w_r, u_r), math.atan2(v_r, math.sqrt(u_r * u_r + w_r * w_r))


@njit(cache=True)
def stall_blend(alpha, coeffs):
    """Stall blend sigma(alpha) of Beard & McLain ch. 4: 0 in attached flow, 1 fully stalled."""
    m = coeffs[I_STALL_RATE]
    a0 = coeffs[I_STALL_ALPHA0]
    # clip the exponents so that the product below stays finite (e^600): sigma -> 1 as it should
    e1 = math.exp(min(-m * (alpha - a0), 300.0))
    e2 = math.exp(min(m * (alpha + a0), 300.0))
    return (1.0 + e1 + e2) / ((1.0 + e1) * (1.0 + e2))


@njit(cache=True)
def _cl_linear(alpha, flaps, coeffs):
    return coeffs[I_CL0] + coeffs[I_CL_ALPHA] * alpha + coeffs[I_CL_FLAP] * flaps


@njit(cache=True)
def lift_coefficient(alpha, flaps, elevator, coeffs):
    """Static lift coefficient CL(alpha, flaps, elevator) [-], no rate terms.

    ``(1 - sigma) (CL0 + CL_alpha alpha + CL_flap flaps) + sigma 2 sign(alpha) sin^2 alpha cos
    alpha + CL_de elevator`` (Beard & McLain ch. 4; flaps added inside the blend: their lift,
    like the wing's, is lost at stall).
    """
    sigma = stall_blend(alpha, coeffs)
    sa = math.sin(alpha)
    flat_plate = 2.0 * math.copysign(1.0, alpha) * sa * sa * math.cos(alpha)
    return (
        (1.0 - sigma) * _cl_linear(alpha, flaps, coeffs)
        + sigma * flat_plate
        + coeffs[I_CL_DE] * elevator
    )


@njit(cache=True)
def drag_coefficient(alpha, flaps, coeffs):
    """Static drag coefficient CD(alpha, flaps) [-], no rate or aileron/elevator/rudder terms.

    Attached flow: the parabolic polar ``CD0 + CL_lin^2 / (pi e AR)`` of the linear lift
    (Beard & McLain ch. 4); past stall it blends with the same sigma into the flat-plate drag
    ``CD0 + 2 sin^2 alpha`` (Hoerner), which keeps the drag bounded at large alpha. Plus
    ``CD_flap |flaps|``.
    """
    sigma = stall_blend(alpha, coeffs)
    cl_lin = _cl_linear(alpha, flaps, coeffs)
    sa = math.sin(alpha)
    attached = coeffs[I_CD0] + coeffs[I_K_INDUCED] * cl_lin * cl_lin
    stalled = coeffs[I_CD0] + 2.0 * sa * sa
    return (1.0 - sigma) * attached + sigma * stalled + coeffs[I_CD_FLAP] * abs(flaps)


@njit(cache=True)
def aero_force_moment_components(
    u_r, v_r, w_r, p, q, r, aileron, elevator, rudder, flaps, rho, coeffs
):
    """Aerodynamic force and moment, allocation-free: ``(X, Y, Z, L, M, N)``.

    Scalars in: air-relative body velocity ``u_r, v_r, w_r`` [m/s], body rates ``p, q, r``
    [rad/s], surfaces [rad], air density ``rho`` [kg/m3]. Returns the force [N] and the moment
    about the centre of mass [N m] in body axes (Beard & McLain ch. 4). Below
    ``MIN_AIRSPEED_MS`` returns six exact zeros.
    """
    va2 = u_r * u_r + v_r * v_r + w_r * w_r
    if va2 < MIN_AIRSPEED_MS * MIN_AIRSPEED_MS:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    va, alpha, beta = air_data(u_r, v_r, w_r)

    s = coeffs[I_AREA]
    b = coeffs[I_SPAN]
    c = coeffs[I_CHORD]
    qbar_s = 0.5 * rho * va2 * s
    qn = q * c / (2.0 * va)
    pn = p * b / (2.0 * va)
    rn = r * b / (2.0 * va)

    cl = lift_coefficient(alpha, flaps, elevator, coeffs) + coeffs[I_CL_Q] * qn
    cd = (
        drag_coefficient(alpha, flaps, coeffs)
        + coeffs[I_CD_Q] * qn
        + coeffs[I_CD_DA] * abs(aileron)
        + coeffs[I_CD_DE] * abs(elevator)
        + coeffs[I_CD_DR] * abs(rudder)
    )
    cy = (
        coeffs[I_CY_BETA] * beta
        + coeffs[I_CY_P] * pn
        + coeffs[I_CY_R] * rn
        + coeffs[I_CY_DA] * aileron
        + coeffs[I_CY_DR] * rudder
    )
    cm = (
        coeffs[I_CM0]
        + coeffs[I_CM_ALPHA] * alpha
        + coeffs[I_CM_Q] * qn
        + coeffs[I_CM_DE] * elevator
        + coeffs[I_CM_FLAP] * flaps
    )
    cll = (
        coeffs[I_CLL_BETA] * beta
        + coeffs[I_CLL_P] * pn
        + coeffs[I_CLL_R] * rn
        + coeffs[I_CLL_DA] * aileron
        + coeffs[I_CLL_DR] * rudder
    )
    cn = (
        coeffs[I_CN_BETA] * beta
        + coeffs[I_CN_P] * pn
        + coeffs[I_CN_R] * rn
        + coeffs[I_CN_DA] * aileron
        + coeffs[I_CN_DR] * rudder
    )
    ca = math.cos(alpha)
    sa = math.sin(alpha)
    # stability -> body axes: lift perpendicular to the x-z projection of V, drag opposite it
    fx = qbar_s * (-cd * ca + cl * sa)
    fy = qbar_s * cy
    fz = qbar_s * (-cd * sa - cl * ca)
    return fx, fy, fz, qbar_s * b * cll, qbar_s * c * cm, qbar_s * b * cn


@njit(cache=True)
def aero_force_moment(v_air_body, omega_body, surfaces, rho, coeffs):
    """Aerodynamic force [N] and moment about the centre of mass [N m], body axes.

    ``v_air_body`` = (u_r, v_r, w_r), the aircraft's velocity relative to the air mass in body
    axes [m/s]; ``omega_body`` = (p, q, r) [rad/s]; ``surfaces`` = (aileron, elevator, rudder,
    flaps) [rad]; ``rho`` [kg/m3]; ``coeffs`` from :func:`airframe_coefficients`. Returns
    ``(force_body, moment_body)``, two new float64 3-arrays (finite zeros below
    ``MIN_AIRSPEED_MS``). In a hot loop call :func:`aero_force_moment_components` instead: it
    returns scalars and allocates nothing.
    """
    fx, fy, fz, mx, my, mz = aero_force_moment_components(
        v_air_body[0], v_air_body[1], v_air_body[2],
        omega_body[0], omega_body[1], omega_body[2],
        surfaces[0], surfaces[1], surfaces[2], surfaces[3],
        rho, coeffs,
    )
    force = np.empty(3)
    moment = np.empty(3)
    force[0] = fx
    force[1] = fy
    force[2] = fz
    moment[0] = mx
    moment[1] = my
    moment[2] = mz
    return force, moment


# ---------------------------------------------------------------------------------------------
# Plain-Python helpers
# ---------------------------------------------------------------------------------------------
class TrimError(ValueError):
    """No straight level trim within the airframe's limits for the given inputs."""


@dataclass(frozen=True)
class LongitudinalTrim:
    """Straight, level, constant-altitude flight without tether (theta = alpha, gamma = 0)."""

    #: angle of attack = pitch angle [rad]
    alpha_rad: float
    #: elevator deflection [rad]
    elevator_rad: float
    #: thrust along x_b through the centre of mass [N]
    thrust_N: float
    #: lift coefficient at trim, elevator included [-]
    CL: float
    #: max |residual| of the body-axis force [N] and pitching moment [N m] balance at trim
    residual: float


def _trim_residual(x, coeffs, mass_kg, speed_ms, rho, g, flaps):
    alpha, elevator, thrust = x
    u, w = speed_ms * math.cos(alpha), speed_ms * math.sin(alpha)
    fx, _, fz, _, my, _ = aero_force_moment_components(
        u, 0.0, w, 0.0, 0.0, 0.0, 0.0, elevator, 0.0, flaps, rho, coeffs
    )
    weight = mass_kg * g
    # theta = alpha in level flight; weight in body axes (-W sin theta, 0, W cos theta)
    return np.array(
        [fx + thrust - weight * math.sin(alpha), fz + weight * math.cos(alpha), my]
    )


def cl_max(airframe: Airframe, flaps: float = 0.0) -> tuple[float, float]:
    """Maximum static lift coefficient and the angle where it occurs, ``(CLmax, alpha_stall)``."""
    coeffs = airframe_coefficients(airframe)
    a0 = airframe.stall_alpha0_rad
    res = minimize_scalar(
        lambda a: -lift_coefficient(a, flaps, 0.0, coeffs),
        bounds=(0.0, a0 + 0.2),
        method="bounded",
        options={"xatol": 1e-10},
    )
    return float(-res.fun), float(res.x)


def longitudinal_trim(
    airframe: Airframe,
    mass_kg: float,
    speed_ms: float,
    rho: float = 1.2,
    g: float = 9.81,
    flaps: float = 0.0,
) -> LongitudinalTrim:
    """Alpha, elevator and thrust for straight level flight at ``speed_ms`` (no tether, no wind).

    Solves the body-axis x and z force balance and the pitching moment (thrust along x_b through
    the centre of mass). Raises :class:`TrimError` when there is no solution on the attached
    branch of the lift curve or the elevator would exceed its limit.
    """
    if not mass_kg > 0.0:
        raise TrimError(f"mass_kg = {mass_kg!r}: must be > 0")
    if not speed_ms > MIN_AIRSPEED_MS:
        raise TrimError(f"speed_ms = {speed_ms!r}: must be > {MIN_AIRSPEED_MS} m/s")
    coeffs = airframe_coefficients(airframe)
    qs = 0.5 * rho * speed_ms**2 * airframe.area_m2
    cl_req = mass_kg * g / qs
    alpha_guess = (cl_req - airframe.CL0 - airframe.CL_flap * flaps) / airframe.CL_alpha
    x0 = np.array([alpha_guess, 0.0, 0.1 * mass_kg * g])
    args = (coeffs, mass_kg, speed_ms, rho, g, flaps)
    sol = root(_trim_residual, x0, args=args, method="hybr", options={"xtol": 1e-13})
    alpha, elevator, thrust = (float(v) for v in sol.x)
    residual = float(np.max(np.abs(_trim_residual(sol.x, *args))))
    clmax, alpha_stall = cl_max(airframe, flaps)
    if not sol.success or residual > 1e-8:
        raise TrimError(
            f"speed_ms = {speed_ms} with mass_kg = {mass_kg}: level trim did not converge "
            f"(residual {residual:.2e}); required CL {cl_req:.2f}, CLmax {clmax:.2f}"
        )
    if alpha >= alpha_stall:
        raise TrimError(
            f"speed_ms = {speed_ms} with mass_kg = {mass_kg}: trim alpha "
            f"{math.degrees(alpha):.1f} deg is past the stall at "
            f"{math.degrees(alpha_stall):.1f} deg"
        )
    if abs(elevator) > airframe.elevator_max_rad:
        raise TrimError(
            f"speed_ms = {speed_ms} with mass_kg = {mass_kg}: trim elevator "
            f"{math.degrees(elevator):.1f} deg exceeds the limit "
            f"+/-{math.degrees(airframe.elevator_max_rad):.1f} deg"
        )
    return LongitudinalTrim(
        alpha_rad=alpha,
        elevator_rad=elevator,
        thrust_N=thrust,
        CL=float(lift_coefficient(alpha, flaps, elevator, coeffs)),
        residual=residual,
    )


def glide_ratio_max(airframe: Airframe, flaps: float = 0.0) -> float:
    """Maximum trimmed glide ratio L/D of the airframe alone (no tether, no thrust) [-].

    At each alpha the elevator is set for zero pitching moment; the elevator's lift and drag
    count. Searched over the attached-flow range up to the stall.
    """
    coeffs = airframe_coefficients(airframe)
    _, alpha_stall = cl_max(airframe, flaps)

    def neg_ld(alpha: float) -> float:
        elevator = -(airframe.Cm0 + airframe.Cm_alpha * alpha + airframe.Cm_flap * flaps) / (
            airframe.Cm_de
        )
        cl = lift_coefficient(alpha, flaps, elevator, coeffs)
        cd = drag_coefficient(alpha, flaps, coeffs) + airframe.CD_de * abs(elevator)
        return -cl / cd

    res = minimize_scalar(
        neg_ld, bounds=(-0.05, alpha_stall), method="bounded", options={"xatol": 1e-10}
    )
    return float(-res.fun)


def _check_packing() -> None:
    names = {f.name for f in fields(Airframe)}
    missing = names - set(_PACKED_FIELDS) - {"takeoff_flaps_rad", "slide_pitch_rad"}
    assert not missing, f"Airframe fields not packed: {sorted(missing)}"
    assert len(_PACKED_FIELDS) == I_AREA


_check_packing()
