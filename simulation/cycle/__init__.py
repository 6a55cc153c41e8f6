"""One full cycle: take-off, the low-tension pattern, approach, final and the landing on the rails.

High level in Python at ``high_level_hz`` around the compiled kernel, as in
:mod:`simulation.run`: a driver loop (:mod:`.flight`) over one handler per phase
(:mod:`.phases`), the chapter's or the precise guidance (:mod:`.guidance`, one interface), the
ground station's logic (:mod:`.station`) and the laws they use, each a pure function
(:mod:`.laws`); the controllers and the circuit are designed before (:mod:`.design`). The
phases are those of :class:`~simulation.control.phases.Phase`:
``ON_SLIDE -> CLIMB -> PATTERN -> APPROACH -> FINAL -> TOUCHDOWN``, with ``GO_AROUND`` back to
``PATTERN`` when the go-around is enabled.

Aircraft (its own measurements only):

* way points of the circuit from its turn radius (:mod:`simulation.control.pattern`), switched
  by proximity, Eqs. (20.17)-(20.19);
* approach and final towards the aim point on the rails' axis; the heading is the bearing to the
  aim point (20.19) plus the alignment term of Eqs. (20.20)-(20.21) with ``beta_y,ref = 0``
  (proportional plus the chapter's integral yaw-rate law, see :func:`alignment_heading`);
  the path-angle law (20.17) aims slightly below the cradle height, and once that is shallower
  at a point ``flare_time_s`` of ground speed ahead: the glide ends in an exponential flare;
* touch-down: the kernel locates the instant the centre of mass reaches the cradle height.

Ground station (motor angles, tether tension, paid-out length and the proximity switch only):

* after lift-off the slide brakes and stops, then returns slowly to its waiting position near
  the rails' rear end; the winch holds a low tension throughout (tension feedback);
* when the paid-out length, after having exceeded ``arm_length_m``, comes back down to the hold
  length, the winch stops (position hold) and the slide switches to tension control: it runs
  forward and takes in the rest of the tether. With the winch held at length ``L`` the pulley
  meets an aircraft coming in at rail height at ``X = x_winch + L``, the design catch point;
* the proximity switch reports the aircraft in the cradle: the slide brakes to rest with the
  aircraft on it and the winch pays out as it must (tension feedback).

Outcomes (:data:`OUTCOMES`): ``landed`` (touch-down point inside the rails' footprint),
``off_rails`` (touch-down at the cradle height outside it), ``stall`` (angle of attack beyond the
stall for longer than ``stall_time_s``, or airspeed below the stall speed in flight), ``crash``
(ground contact anywhere else, a sink rate above ``max_sink_rate_ms`` at touch-down, the slide
overrunning the rails with the aircraft, or a non-finite state), ``tether_break``, ``timeout``.
"""

from __future__ import annotations

from simulation.settings import MAX_LAUNCH_GUST_LIMIT_MS, CycleSettings, with_launch_limit
from vocabulary import CONTROLLERS, DISTURBANCES, OUTCOMES

from .design import CycleDesign, circuit, cycle_design
from .flight import run_flight
from .laws import (
    alignment_heading,
    alpha_protected_pitch,
    anticipated_corners,
    classify_touchdown,
    energy_pitch_cap,
    flare_angle,
    glide_rise,
    go_around_reason,
    on_rails,
)
from .phases import ABORT_HEIGHT_FRACTION

__all__ = [
    "ABORT_HEIGHT_FRACTION",
    "CONTROLLERS",
    "DISTURBANCES",
    "MAX_LAUNCH_GUST_LIMIT_MS",
    "OUTCOMES",
    "CycleDesign",
    "CycleSettings",
    "alignment_heading",
    "alpha_protected_pitch",
    "anticipated_corners",
    "circuit",
    "classify_touchdown",
    "cycle_design",
    "energy_pitch_cap",
    "flare_angle",
    "glide_rise",
    "go_around_reason",
    "on_rails",
    "run_flight",
    "with_launch_limit",
]
