"""Ground station: winch (motor M1), slide drum (motor M2), slide on the rails (Table 20.2).

* Winch: a rotating inertia ``J_1`` with viscous friction ``b_1``; ``theta_1 > 0`` pays tether
  out, the tension pulls it that way: ``J_1 theta_1'' = u_M1 + r_1 T - b_1 theta_1'``.
* Slide drum: inertia ``J_2``, friction ``b_2``, coiling the two auxiliary lines that pull the
  slide; the slide's position is tied to the drum angle, ``x_s = x_rear + r_2 theta_2`` (no
  line stretch), so drum and slide are one degree of freedom with the equivalent mass
  ``J_2 / r_2^2 + m_s`` (plus the aircraft's mass in mode 1) and the equivalent friction
  ``b_2 / r_2^2 + c_r`` (rails), driven by ``u_M2 / r_2``.
* Torques saturate at the motors' peak values.
"""

from __future__ import annotations

from numba import njit

__all__ = ["saturate", "winch_acceleration", "slide_acceleration"]


@njit(cache=True)
def saturate(value, limit):
    """``value`` clipped to ``[-limit, limit]``."""
    if value > limit:
        return limit
    if value < -limit:
        return -limit
    return value


@njit(cache=True)
def winch_acceleration(torque_Nm, tension_N, speed_rad_s, radius_m, inertia_kgm2, friction_Nms):
    """theta_1'' [rad/s^2] of the winch: (u_M1 + r_1 T - b_1 theta_1') / J_1."""
    return (torque_Nm + radius_m * tension_N - friction_Nms * speed_rad_s) / inertia_kgm2


@njit(cache=True)
def slide_acceleration(
    torque_Nm, force_on_slide_N, speed_ms, radius_m, drum_inertia_kgm2, drum_friction_Nms,
    moving_mass_kg, rails_friction_kg_s,
):
    """x_s'' [m/s^2] of the slide tied to the drum.

    ``(u_M2 / r_2 - (b_2 / r_2^2 + c_r) x_s' + F) / (J_2 / r_2^2 + m)``, ``F`` the other
    forces along the rails on the moving body (tether, aircraft in mode 1), ``m`` its mass.
    """
    r2 = radius_m * radius_m
    m_eq = drum_inertia_kgm2 / r2 + moving_mass_kg
    c_eq = drum_friction_Nms / r2 + rails_friction_kg_s
    return (torque_Nm / radius_m - c_eq * speed_ms + force_on_slide_N) / m_eq
