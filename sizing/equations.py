"""The take-off sizing equations of Sect. 20.3, one vectorised function each.

Every function takes numpy arrays (or scalars) that broadcast against each other and returns an
array; none of them validates (``SizingInputs`` does), so they stay cheap inside the fixed point.
SI units throughout: m, kg, s, N, W, J.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "wing_area",
    "chord",
    "propeller_disc_area",
    "mechanical_power",
    "aircraft_mass",
    "takeoff_speed",
    "ground_power",
    "ground_area",
    "climb_thrust",
    "onboard_power",
    "added_mass",
    "equipment_mass_per_watt",
]


def wing_area(wingspan, aspect_ratio):
    """Wing area A = d^2 / AR [m^2]."""
    return np.asarray(wingspan) ** 2 / aspect_ratio


def chord(wingspan, aspect_ratio):
    """Mean chord c = d / AR [m]."""
    return np.asarray(wingspan) / aspect_ratio


def propeller_disc_area(chord_m):
    """Total disc area of the two propellers of diameter c/2: A_prop = 2 pi (c/4)^2 [m^2]."""
    return 2.0 * np.pi * (np.asarray(chord_m) / 4.0) ** 2


def mechanical_power(area, lift_coefficient, drag_coefficient, wind_speed, air_density):
    """Peak mechanical power of crosswind pumping, Eq. (20.1) [W].

    P_m = 2/27 rho A C_L^3 / C_D,eq^2 v_w^3.
    """
    return (
        2.0 / 27.0 * air_density * area * lift_coefficient**3 / drag_coefficient**2
        * np.asarray(wind_speed) ** 3
    )


def aircraft_mass(wing_loading, area):
    """Aircraft mass without take-off equipment, m = w_l A, Eq. (20.2) [kg]."""
    return np.asarray(wing_loading) * area


def takeoff_speed(total_mass, area, lift_coefficient, air_density, gravity):
    """Take-off speed, lift equal to weight, Eq. (20.3) [m/s].

    v* = sqrt(2 (m + dm) g / (rho A C_L)); pass ``total_mass = m`` for the chapter's printed value.
    """
    return np.sqrt(2.0 * total_mass * gravity / (air_density * area * lift_coefficient))


def ground_power(
    total_mass, speed, area, drag_coefficient, rail_length, viscous_friction, air_density,
    form="expanded",
):
    """Peak ground power at the end of the ground travel, Eq. (20.4) [W].

    P_g = v* (F_g + k F_D + F_v) with F_g = (m + dm) v*^2 / (2 L), F_D = 1/2 rho C_D,eq A v*^2,
    F_v = c_v v*.  The chapter prints (20.4) twice and the two forms differ in the drag term:
    ``form="expanded"`` (the default, k = 2) is the expanded form, drag term rho C_D,eq A v*^3,
    which Table 20.1 follows; ``form="factored"`` (k = 1) is the product form v* F_D.
    """
    if form == "expanded":
        drag_factor = 2.0
    elif form == "factored":
        drag_factor = 1.0
    else:
        raise ValueError(f"form={form!r} is not allowed: must be 'expanded' or 'factored'")
    inertial = total_mass * speed**2 / (2.0 * rail_length)
    drag = 0.5 * air_density * drag_coefficient * area * speed**2
    friction = viscous_friction * speed
    return speed * (inertial + drag_factor * drag + friction)


def ground_area(rail_length, wingspan):
    """Land occupied when the rails may point in any direction, Eq. (20.5) [m^2].

    A_g = pi L^2 / 4 + pi d^2 / 4.
    """
    return np.pi * np.asarray(rail_length) ** 2 / 4.0 + np.pi * np.asarray(wingspan) ** 2 / 4.0


def climb_thrust(total_mass, forward_speed, lift_coefficient, drag_coefficient, climb_rate,
                 gravity):
    """Thrust of the powered climb in zero wind (worst case), Eq. (20.6) [N].

    F_T = (m + dm) g (C_D,eq / C_L + c_r), c_r = v_c / v_fwd, with v_fwd = v*.
    """
    return total_mass * gravity * (drag_coefficient / lift_coefficient + climb_rate / forward_speed)


def onboard_power(thrust, forward_speed, disc_area, efficiency, air_density):
    """On-board propeller power by momentum theory, Eq. (20.7) [W].

    P_ob = F_T / eta (sqrt(F_T / (2 rho A_prop) + v_fwd^2 / 4) + v_fwd / 2).
    """
    induced = np.sqrt(thrust / (2.0 * air_density * disc_area) + forward_speed**2 / 4.0)
    return thrust / efficiency * (induced + forward_speed / 2.0)


def equipment_mass_per_watt(target_height, climb_rate, battery_energy_density_J_kg,
                            motor_power_density_W_kg):
    """The factor k of Eq. (20.8): kilograms of batteries and motors per watt on board [kg/W].

    k = h / (v_c E_batt) + 1 / E_mot (batteries for a climb of duration h / v_c, plus motors).
    """
    return (
        np.asarray(target_height) / (climb_rate * battery_energy_density_J_kg)
        + 1.0 / np.asarray(motor_power_density_W_kg)
    )


def added_mass(onboard_power_W, target_height, climb_rate, battery_energy_density_J_kg,
               motor_power_density_W_kg):
    """Added on-board mass of the take-off equipment, Eq. (20.8) [kg].

    dm = P_ob (h / (v_c E_batt) + 1 / E_mot).
    """
    k = equipment_mass_per_watt(
        target_height, climb_rate, battery_energy_density_J_kg, motor_power_density_W_kg
    )
    return np.asarray(onboard_power_W) * k
