"""The sizing model: Eqs. (20.1)-(20.8) with the added-mass fixed point, for whole arrays.

The added on-board mass ``dm`` appears on both sides: v* (20.3), F_T (20.6) and P_ob (20.7)
depend on ``M = m + dm`` and dm = k P_ob(M) (20.8).  The residual g(dm) = k P_ob(m + dm) - dm is
convex and positive at dm = 0 (P_ob grows faster than linearly in M), so it has either a smallest
root, the physical design, or none: each added kilogram then needs more than a kilogram of
equipment and the design is infeasible.  Newton's method started left of the root climbs to it
monotonically; meeting a point with g > 0 and g' >= 0 proves that no root lies ahead. The
Newton loop is one compiled kernel (numba), run over every design of the (flattened) grid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from numba import njit

from . import equations as eq
from .inputs import GroundPowerForm, SizingInputs

__all__ = ["SizingResult", "size", "solve_added_mass", "OUTPUT_NAMES", "DM_DEPENDENT"]

WH_TO_J = 3600.0
#: outputs that depend on the added mass: NaN where the design is infeasible
DM_DEPENDENT = (
    "added_mass_kg", "total_mass_kg", "takeoff_speed_ms", "ground_power_W", "onboard_power_W",
    "thrust_N", "ground_power_frac", "onboard_power_frac",
)


@dataclass(frozen=True)
class SizingResult:
    """Outputs of the sizing model, each an array of the inputs' broadcast shape."""

    #: wing area A [m^2]
    wing_area_m2: np.ndarray
    #: mean chord c [m]
    chord_m: np.ndarray
    #: aircraft mass m without take-off equipment, Eq. (20.2) [kg]
    mass_kg: np.ndarray
    #: added on-board mass dm, fixed point of Eq. (20.8) [kg]
    added_mass_kg: np.ndarray
    #: m + dm [kg]
    total_mass_kg: np.ndarray
    #: take-off speed with m + dm, Eq. (20.3) [m/s]
    takeoff_speed_ms: np.ndarray
    #: take-off speed with m alone, as Table 20.1 prints it, Eq. (20.3) [m/s]
    takeoff_speed_no_dm_ms: np.ndarray
    #: peak ground power P_g, Eq. (20.4) [W]
    ground_power_W: np.ndarray
    #: on-board propeller power P_ob, Eq. (20.7) [W]
    onboard_power_W: np.ndarray
    #: climb thrust F_T, Eq. (20.6) [N]
    thrust_N: np.ndarray
    #: ground area A_g, Eq. (20.5) [m^2]
    ground_area_m2: np.ndarray
    #: rated mechanical power P_m, Eq. (20.1) [W]
    mech_power_W: np.ndarray
    #: P_g / P_m [-]
    ground_power_frac: np.ndarray
    #: P_ob / P_m [-]
    onboard_power_frac: np.ndarray
    #: True where the fixed point of Eq. (20.8) exists and was found
    feasible: np.ndarray

    def as_dict(self) -> dict[str, np.ndarray]:
        return {f.name: getattr(self, f.name) for f in fields(self)}


OUTPUT_NAMES = tuple(f.name for f in fields(SizingResult))


@njit(cache=True)
def _newton(mass, k, q0, glide_g, climb_g, inv_2rho_ap, inv_eff, rtol, max_iter, dm, feasible):
    """Newton's method on g(dm) = k P_ob(m + dm) - dm, one design at a time (compiled loop).

    With q0 = g / (rho A C_L): v* = sqrt(2 q0 M) (20.3), F_T = M (g C_D/C_L + g v_c / v*)
    (20.6), P_ob = F_T / eta (sqrt(F_T / (2 rho A_prop) + v*^2 / 4) + v*/2) (20.7); the slope
    uses dv/dM = v / (2M), v dv/dM = q0 and d(M/v)/dM = 1/(2v).  Every argument but the two
    outputs is an array of the designs' length (scalars come in broadcast, zero-stride).
    """
    for i in range(mass.shape[0]):
        m, ki, gg, cg, ia, ie = mass[i], k[i], glide_g[i], climb_g[i], inv_2rho_ap[i], inv_eff[i]
        two_q0 = 2.0 * q0[i]
        d = 0.0
        for it in range(max_iter + 1):
            M = m + d
            v = math.sqrt(two_q0 * M)
            thrust = M * (gg + cg / v)
            induced = math.sqrt(thrust * ia + 0.25 * v * v)
            power = thrust * (induced + 0.5 * v) * ie
            if it == 0:  # the single pass, left of the root: start Newton there
                d = ki * power
                continue
            resid = ki * power - d
            if not math.isfinite(resid):
                break
            if abs(resid) <= rtol * max(d, 1e-300):
                dm[i] = d
                feasible[i] = True
                break
            d_thrust = gg + 0.5 * cg / v
            d_induced = (d_thrust * ia + 0.25 * two_q0) / (2.0 * induced)
            slope = ki * (d_thrust * (induced + 0.5 * v) + thrust * (d_induced + 0.25 * v / M)) \
                * ie - 1.0
            # convex residual, positive and not falling: no fixed point ahead
            if slope >= 0.0 or d > 1e6 * m:
                break
            d -= resid / slope


def solve_added_mass(mass, k, area, disc_area, lift, drag, climb, eff, rho, g,
                     rtol=1e-9, max_iter=100):
    """Solve dm = k P_ob(m + dm), Eq. (20.8), for many designs at once.

    ``mass`` is a 1-D array of designs; every other argument is either an array of the same
    length or a scalar shared by all designs.  Returns ``(dm, feasible)``; dm is NaN where no
    fixed point exists.  Converged designs satisfy |dm - k P_ob(m + dm)| <= rtol * dm, checked
    at the dm returned.
    """
    n = mass.shape[0]

    def per_design(a):
        return np.broadcast_to(np.asarray(a, dtype=float), (n,))

    dm = np.full(n, np.nan)
    feasible = np.zeros(n, dtype=bool)
    _newton(per_design(mass), per_design(k), per_design(g / (rho * area * lift)),
            per_design(g * drag / lift), per_design(g * climb),
            per_design(1.0 / (2.0 * rho * disc_area)), per_design(1.0 / eff),
            float(rtol), int(max_iter), dm, feasible)
    return dm, feasible


def size(inputs: SizingInputs, ground_power_form: GroundPowerForm = "expanded") -> SizingResult:
    """Size the take-off of every design in ``inputs`` (any broadcast shape), Eqs. (20.1)-(20.8).

    ``ground_power_form`` picks the printed form of Eq. (20.4): "expanded" (default, as Table 20.1)
    or "factored" (drag term half as large).
    """
    if ground_power_form not in ("expanded", "factored"):
        from .inputs import SizingInputError

        raise SizingInputError("ground_power_form", ground_power_form, "'expanded' or 'factored'")
    shape = inputs.shape
    n = int(np.prod(shape))
    x = {f.name: np.asarray(getattr(inputs, f.name), dtype=float) for f in fields(inputs)}

    def per_design(a):
        """A scalar stays a scalar (cheap inside the fixed point); anything else becomes 1-D."""
        a = np.asarray(a, dtype=float)
        return a.item() if a.size == 1 else np.broadcast_to(a, shape).reshape(n)

    d, ar = x["wingspan_m"], x["aspect_ratio"]
    lift, drag = per_design(x["lift_coefficient"]), per_design(x["drag_coefficient"])
    rho, g = per_design(x["air_density_kg_m3"]), per_design(x["gravity_ms2"])
    climb, eff = per_design(x["climb_rate_ms"]), per_design(x["propeller_efficiency"])

    area = per_design(eq.wing_area(d, ar))
    chord = per_design(eq.chord(d, ar))
    disc = eq.propeller_disc_area(chord)
    mass = np.broadcast_to(eq.aircraft_mass(x["wing_loading_kg_m2"], eq.wing_area(d, ar)),
                           shape).reshape(n)
    k = per_design(eq.equipment_mass_per_watt(
        x["target_height_m"], x["climb_rate_ms"], x["battery_energy_density_Wh_kg"] * WH_TO_J,
        x["motor_power_density_W_kg"],
    ))
    rail, friction = per_design(x["rail_length_m"]), per_design(x["viscous_friction_kg_s"])
    dm, feasible = solve_added_mass(mass, k, area, disc, lift, drag, climb, eff, rho, g)
    total = mass + dm
    speed = eq.takeoff_speed(total, area, lift, rho, g)
    thrust = eq.climb_thrust(total, speed, lift, drag, climb, g)
    p_ob = eq.onboard_power(thrust, speed, disc, eff, rho)
    p_g = eq.ground_power(
        total, speed, area, drag, rail, friction, rho, form=ground_power_form,
    )
    p_m = eq.mechanical_power(area, lift, drag, per_design(x["wind_speed_ms"]), rho)
    frac_g, frac_ob = p_g / p_m, p_ob / p_m
    out = dict(
        wing_area_m2=area, chord_m=chord, mass_kg=mass, added_mass_kg=dm, total_mass_kg=total,
        takeoff_speed_ms=speed, takeoff_speed_no_dm_ms=eq.takeoff_speed(mass, area, lift, rho, g),
        ground_power_W=p_g, onboard_power_W=p_ob, thrust_N=thrust,
        ground_area_m2=eq.ground_area(rail, per_design(d)), mech_power_W=p_m,
        ground_power_frac=frac_g, onboard_power_frac=frac_ob, feasible=feasible,
    )
    return SizingResult(**{name: np.broadcast_to(a, (n,)).reshape(shape)
                           for name, a in out.items()})
