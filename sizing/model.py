"""The sizing model: Eqs. (20.1)-(20.8) with the added-mass fixed point, for whole arrays.

The added on-board mass ``dm`` appears on both sides: v* (20.3), F_T (20.6) and P_ob (20.7)
depend on ``M = m + dm`` and dm = k P_ob(M) (20.8).  The residual g(dm) = k P_ob(m + dm) - dm is
convex and positive at dm = 0 (P_ob grows faster than linearly in M), so it has either a smallest
root, the physical design, or none: each added kilogram then needs more than a kilogram of
equipment and the design is infeasible.  Newton's method started left of the root climbs to it
monotonically; meeting a point with g > 0 and g' >= 0 proves that no root lies ahead.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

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


class _Design:
    """Per-design constants of Eqs. (20.3), (20.6), (20.7), precomputed once for Newton's method.

    With q0 = g / (rho A C_L): v* = sqrt(2 q0 M), F_T = M (g C_D/C_L) + g v_c M / v*, and
    P_ob = F_T / eta (sqrt(F_T / (2 rho A_prop) + v*^2 / 4) + v* / 2).
    """

    def __init__(self, area, disc_area, lift, drag, climb, eff, rho, g):
        self.q0 = g / (rho * area * lift)
        self.glide_g = g * drag / lift
        self.climb_g = g * climb
        self.inv_2rho_ap = 1.0 / (2.0 * rho * disc_area)
        self.inv_eff = 1.0 / eff

    def subset(self, index) -> _Design:
        new = object.__new__(_Design)
        new.__dict__ = {k: v[index] if np.ndim(v) else v for k, v in self.__dict__.items()}
        return new

    def power(self, M):
        """P_ob(M) [W]."""
        v = np.sqrt(2.0 * self.q0 * M)
        thrust = M * (self.glide_g + self.climb_g / v)
        induced = np.sqrt(thrust * self.inv_2rho_ap + 0.25 * v * v)
        return thrust * (induced + 0.5 * v) * self.inv_eff

    def power_and_slope(self, M):
        """P_ob(M) and dP_ob/dM [W, W/kg]; dv/dM = v / (2M), v dv/dM = q0, d(M/v)/dM = 1/(2v)."""
        v = np.sqrt(2.0 * self.q0 * M)
        inv_v = 1.0 / v
        thrust = M * (self.glide_g + self.climb_g * inv_v)
        d_thrust = self.glide_g + 0.5 * self.climb_g * inv_v
        induced = np.sqrt(thrust * self.inv_2rho_ap + 0.25 * v * v)
        d_induced = (d_thrust * self.inv_2rho_ap + 0.5 * self.q0) / (2.0 * induced)
        power = thrust * (induced + 0.5 * v) * self.inv_eff
        slope = (d_thrust * (induced + 0.5 * v) + thrust * (d_induced + 0.25 * v / M)) \
            * self.inv_eff
        return power, slope


def solve_added_mass(mass, k, area, disc_area, lift, drag, climb, eff, rho, g,
                     rtol=1e-9, max_iter=100):
    """Solve dm = k P_ob(m + dm), Eq. (20.8), for many designs at once.

    ``mass`` is a 1-D array of designs; every other argument is either an array of the same
    length or a scalar shared by all designs.  Returns ``(dm, feasible)``; dm is NaN where no
    fixed point exists.  Converged designs satisfy |dm - k P_ob(m + dm)| <= rtol * dm, checked
    at the dm returned.
    """
    design = _Design(area, disc_area, lift, drag, climb, eff, rho, g)
    dm = np.broadcast_to(k * design.power(mass), mass.shape).copy()  # single pass: left of root
    feasible = np.zeros(dm.shape, dtype=bool)
    active = np.flatnonzero(np.isfinite(dm))
    for _ in range(max_iter):
        if active.size == 0:
            break
        whole = active.size == dm.size  # skip the gathers while every design is still running
        sub = design if whole else design.subset(active)
        d = dm if whole else dm[active]
        ka = k if whole else (k[active] if np.ndim(k) else k)
        M = (mass if whole else mass[active]) + d
        power, slope = sub.power_and_slope(M)
        resid = ka * power - d
        slope = ka * slope - 1.0
        done = np.abs(resid) <= rtol * np.maximum(d, np.finfo(float).tiny)
        # convex residual, positive and not falling: no fixed point ahead
        runaway = ~done & ((slope >= 0.0) | ~np.isfinite(resid) | (d > 1e6 * (M - d)))
        step = np.where(done | runaway, 0.0, -resid / np.where(slope < 0.0, slope, -1.0))
        if whole:
            dm += step
            feasible |= done
        else:
            dm[active] = d + step
            feasible[active[done]] = True
        active = active[~(done | runaway)]
    dm[~feasible] = np.nan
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
