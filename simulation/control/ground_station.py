"""Ground-station control (Sect. 20.4.3): two low-level loops and the take-off high level.

Low level (compiled, in :func:`simulation.plant.hybrid.controllers`):

* **Slide drum M2, position loop.** Plant from torque to drum angle ``1 / (s (J s + b))`` with
  ``J = J_2 + m r_2^2`` and ``b = b_2 + c_r r_2^2`` (drum, slide and, in mode 1, the aircraft).
  Controller: PD on the position error with the derivative on the measured speed,
  ``u = K_p e - K_d theta'``, i.e. a lead compensator with its pole far above the crossover.
  Loop shaping: the crossover ``omega_c`` and the phase margin ``PM`` are chosen, the gains follow
  in closed form (:func:`pd_for_crossover`) and :func:`loop_margins` checks them numerically on
  the loop transfer function. The torque saturates at 22 N m, so a step of the whole take-off
  travel runs the motor at its limit while accelerating and braking.
  Designed on drum + slide (J = 0.03 kg m^2): crossover 25 rad/s, phase margin 60 deg
  (K_p = 9.72 N m/rad, K_d = 0.642 N m s/rad); with the heavy aircraft on the slide
  (J = 0.055 kg m^2) the same gains give 16 rad/s and 48 deg, with the light one 19 rad/s and
  53 deg; the gain margin is infinite (second-order loop, no delay modelled). After lift-off
  the slide brakes to rest (``SLIDE_BRAKE``: ``u = -K_d theta'``, saturated, i.e. full torque
  down to 3.4 m/s) and then holds its position.
* **Brake supervisor** (high-level guarantee, evaluated every step): when the stopping distance
  at full brake torque plus one step of travel reaches the brake limit (the front end minus a
  margin), the full brake torque is applied. The slide never passes the front end unless the
  physics cannot stop it, which the kernel reports as ``slide_overrun``.
* **Winch M1.** Mode 1: position loop (PD with the reference speed) whose reference is *latched*
  to the slide, ``theta_1,ref = (x_s - x_rear) / r_1``, so the tether keeps its initial slack
  while the slide runs (crossover 60 rad/s, 60 deg: K_p = 146 N m/rad, K_d = 4.14 N m s/rad;
  it lags a 40 m/s^2 slide by about 2 cm, inside the 0.1 m slack). After lift-off: tension
  feedback,
  ``u_M1 = -r_1 T_ref + r_1 G (T - T_ref) + r_1 G_d dT/dt + b_1 theta_1'``, which gives
  ``J_1 theta_1'' = r_1 (1 + G)(T - T_ref) + r_1 G_d dT/dt``: the tether pulls the winch out
  whenever the tension exceeds ``T_ref``, and a slack tether is reeled in gently. ``G_d`` is
  scheduled with the measured paid-out length so that the tether-winch spring (stiffness
  ``E A / l_0``, winch line mass ``J_1 / r_1^2 / (1 + G)``) has the damping ratio ``zeta``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from simulation.errors import SimulationParameterError
from simulation.plant.params import PlantParams

__all__ = [
    "PDGains",
    "pd_for_crossover",
    "loop_margins",
    "GroundStationDesign",
    "design_ground_station",
]

#: the winch's tension set-point in flight, in weights of the aircraft: low, so that the
#: tether neither pulls the aircraft nor sags onto the ground [-]
TENSION_REF_WEIGHTS = 0.1


@dataclass(frozen=True)
class PDGains:
    """Gains of one PD position loop and the design figures they were chosen for."""

    #: proportional gain on the angle error [N m/rad]
    kp_Nm_rad: float
    #: derivative gain on the angular speed [N m s/rad]
    kd_Nms_rad: float
    #: inertia of the design plant [kg m^2]
    inertia_kgm2: float
    #: viscous friction of the design plant [N m s/rad]
    friction_Nms: float
    #: crossover frequency asked for [rad/s]
    crossover_rad_s: float
    #: phase margin asked for [deg]
    phase_margin_deg: float


def pd_for_crossover(
    inertia_kgm2: float, friction_Nms: float, crossover_rad_s: float, phase_margin_deg: float
) -> PDGains:
    """PD gains putting the crossover of ``(K_p + K_d s) / (s (J s + b))`` at ``omega_c`` with
    phase margin ``PM`` (closed form: the plant phase at ``omega_c`` is
    ``-90 - atan(J omega_c / b)``, the PD adds ``atan(K_d omega_c / K_p)``)."""
    if not 0.0 < phase_margin_deg < 90.0:
        raise SimulationParameterError("phase_margin_deg", phase_margin_deg, "within (0, 90)")
    if not crossover_rad_s > 0.0:
        raise SimulationParameterError("crossover_rad_s", crossover_rad_s, "> 0")
    w = crossover_rad_s
    plant_phase = -math.pi / 2 - math.atan2(inertia_kgm2 * w, friction_Nms)
    lead = math.radians(phase_margin_deg) - math.pi - plant_phase
    if not 0.0 <= lead < math.pi / 2:
        raise SimulationParameterError(
            "phase_margin_deg", phase_margin_deg, "reachable with a PD at this crossover"
        )
    plant_mag = 1.0 / (w * math.hypot(inertia_kgm2 * w, friction_Nms))
    pd_mag = 1.0 / plant_mag
    kp = pd_mag * math.cos(lead)
    kd = pd_mag * math.sin(lead) / w
    return PDGains(kp, kd, inertia_kgm2, friction_Nms, crossover_rad_s, phase_margin_deg)


def loop_margins(gains: PDGains) -> tuple[float, float]:
    """Measured ``(crossover [rad/s], phase margin [deg])`` of the loop, by a frequency sweep."""
    w = np.logspace(-1, 4, 20001)
    s = 1j * w
    loop = (gains.kp_Nm_rad + gains.kd_Nms_rad * s) / (
        s * (gains.inertia_kgm2 * s + gains.friction_Nms)
    )
    mag = np.abs(loop)
    i = int(np.argmax(mag < 1.0))
    wc = float(np.interp(0.0, -np.log(mag[i - 1 : i + 1]), w[i - 1 : i + 1]))
    lc = (gains.kp_Nm_rad + gains.kd_Nms_rad * 1j * wc) / (
        1j * wc * (gains.inertia_kgm2 * 1j * wc + gains.friction_Nms)
    )
    return wc, 180.0 + math.degrees(float(np.angle(lc)))


@dataclass(frozen=True)
class GroundStationDesign:
    """Gains and set-points of the ground-station controllers for one plant."""

    #: slide-drum position loop (designed on drum + slide, without the aircraft)
    slide: PDGains
    #: winch position loop (latched to the slide in mode 1)
    winch: PDGains
    #: slide travel commanded by the take-off step, from the rear end [m]
    takeoff_travel_m: float
    #: the brake supervisor keeps the slide's stopping point before this X [m]
    brake_limit_x_m: float
    #: tether tension held by the winch after lift-off [N]
    tension_ref_N: float
    #: proportional gain G of the tension feedback [-]
    tension_gain: float
    #: damping ratio of the tether-winch spring under tension feedback [-]
    tension_damping_ratio: float
    #: tether paid out beyond the taut length before the take-off [m]
    initial_slack_m: float


def design_ground_station(
    params: PlantParams,
    slide_crossover_rad_s: float = 25.0,
    winch_crossover_rad_s: float = 60.0,
    phase_margin_deg: float = 60.0,
    takeoff_travel_m: float | None = None,
    brake_margin_m: float = 0.15,
    tension_ref_N: float | None = None,
    tension_gain: float = 1.0,
    tension_damping_ratio: float = 0.7,
    initial_slack_m: float = 0.1,
    slide_design_mass_kg: float = 0.0,
) -> GroundStationDesign:
    """Loop-shaped gains and take-off set-points.

    Defaults: slide loop crossover 25 rad/s, winch 60 rad/s (faster: it must follow the slide
    with less lag than the initial slack), 60 deg phase margin; take-off travel to 0.5 m before
    the front end (4.5 m of Table 20.2's 5 m rails), brake limit 0.15 m before the front end;
    tension set-point 10 % of the aircraft's weight. ``slide_design_mass_kg``: mass on the
    slide the slide loop is designed with beside drum and slide (0: none, the presets').
    """
    gs = params.ground_station
    if takeoff_travel_m is None:
        takeoff_travel_m = max(gs.rails_length_m - 0.5, 0.5 * gs.rails_length_m)
    if not 0.0 < takeoff_travel_m <= gs.rails_length_m:
        raise SimulationParameterError(
            "takeoff_travel_m", takeoff_travel_m, f"within (0, {gs.rails_length_m}] m"
        )
    r2 = gs.drum_radius_m
    slide = pd_for_crossover(
        gs.drum_inertia_kgm2 + (gs.slide_mass_kg + slide_design_mass_kg) * r2 * r2,
        gs.drum_friction_Nms + gs.rails_friction_kg_s * r2 * r2,
        slide_crossover_rad_s,
        phase_margin_deg,
    )
    winch = pd_for_crossover(
        gs.winch_inertia_kgm2, gs.winch_friction_Nms, winch_crossover_rad_s, phase_margin_deg
    )
    if tension_ref_N is None:
        tension_ref_N = TENSION_REF_WEIGHTS * params.aircraft.mass_kg \
            * params.environment.gravity_m_s2
    return GroundStationDesign(
        slide=slide,
        winch=winch,
        takeoff_travel_m=takeoff_travel_m,
        brake_limit_x_m=gs.front_end_x_m - brake_margin_m,
        tension_ref_N=tension_ref_N,
        tension_gain=tension_gain,
        tension_damping_ratio=tension_damping_ratio,
        initial_slack_m=initial_slack_m,
    )
