"""Typed, validated inputs of the take-off sizing model (Sect. 20.3).

Every field may be a scalar or a numpy array; arrays broadcast against each other, so a grid of
designs (wing loading x wingspan x rail length ...) is one ``SizingInputs``.
Defaults are the shared inputs of Table 20.1 (aircraft 2, the 10 m wing) plus the two assumed
equipment densities that the chapter does not print (``battery_energy_density_Wh_kg = 150``,
``motor_power_density_W_kg = 2800``); with them Eqs. (20.1)-(20.8) reproduce Table 20.1.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Literal

import numpy as np

__all__ = ["SizingInputs", "SizingInputError", "INPUT_RULES", "GroundPowerForm", "check_input"]

ArrayLike = float | np.ndarray
GroundPowerForm = Literal["expanded", "factored"]


class SizingInputError(ValueError):
    """A sizing input outside its allowed range; the message names input, value and range."""

    def __init__(self, name: str, value: object, allowed: str):
        self.name, self.value, self.allowed = name, value, allowed
        super().__init__(f"{name}={value!r} is not allowed: must be {allowed}")


@dataclass(frozen=True)
class SizingInputs:
    """Inputs of Eqs. (20.1)-(20.8). SI units unless the field name says otherwise."""

    #: wingspan d [m]
    wingspan_m: ArrayLike = 10.0
    #: aspect ratio AR = d^2 / A [-]
    aspect_ratio: ArrayLike = 10.0
    #: wing loading w_l = m / A, aircraft without take-off equipment [kg/m^2]
    wing_loading_kg_m2: ArrayLike = 15.0
    #: lift coefficient C_L at take-off and in crosswind flight [-]
    lift_coefficient: ArrayLike = 1.0
    #: equivalent drag coefficient C_D,eq, tether drag included [-]
    drag_coefficient: ArrayLike = 0.1
    #: climb rate v_c after take-off [m/s]
    climb_rate_ms: ArrayLike = 1.0
    #: propeller efficiency eta, in (0, 1] [-]
    propeller_efficiency: ArrayLike = 0.7
    #: ground travel L of the linear motion system to take-off speed [m]
    rail_length_m: ArrayLike = 12.0
    #: target height h of the powered climb [m]
    target_height_m: ArrayLike = 100.0
    #: viscous friction c_v of the linear motion system [kg/s]
    viscous_friction_kg_s: ArrayLike = 0.3
    #: battery energy density E_batt (an assumption; not printed in the chapter) [Wh/kg]
    battery_energy_density_Wh_kg: ArrayLike = 150.0
    #: motor power density E_mot (an assumption; not printed in the chapter) [W/kg]
    motor_power_density_W_kg: ArrayLike = 2800.0
    #: wind speed v_w at which the rated mechanical power P_m is taken [m/s]
    wind_speed_ms: ArrayLike = 15.0
    #: air density rho [kg/m^3]
    air_density_kg_m3: ArrayLike = 1.2
    #: gravitational acceleration g [m/s^2]
    gravity_ms2: ArrayLike = 9.81

    def __post_init__(self) -> None:
        for f in fields(self):
            _check(f.name, getattr(self, f.name))

    def arrays(self) -> dict[str, np.ndarray]:
        """All fields as float arrays broadcast to one common shape."""
        names = [f.name for f in fields(self)]
        values = np.broadcast_arrays(*(np.asarray(getattr(self, n), dtype=float) for n in names))
        return dict(zip(names, values, strict=True))

    @property
    def shape(self) -> tuple[int, ...]:
        return np.broadcast_shapes(*(np.shape(getattr(self, f.name)) for f in fields(self)))


# name -> (lower bound, lower bound included, upper bound, upper included, infinity allowed)
_POSITIVE = (0.0, False, np.inf, False, False)
_NON_NEGATIVE = (0.0, True, np.inf, False, False)
INPUT_RULES: dict[str, tuple[float, bool, float, bool, bool]] = {
    "wingspan_m": _POSITIVE,
    "aspect_ratio": _POSITIVE,
    "wing_loading_kg_m2": _POSITIVE,
    "lift_coefficient": _POSITIVE,
    "drag_coefficient": _POSITIVE,
    "climb_rate_ms": _POSITIVE,
    "propeller_efficiency": (0.0, False, 1.0, True, False),
    "rail_length_m": _POSITIVE,
    "target_height_m": _NON_NEGATIVE,
    "viscous_friction_kg_s": _NON_NEGATIVE,
    # infinite densities are allowed: weightless equipment, dm = 0 (the single-pass formulas)
    "battery_energy_density_Wh_kg": (0.0, False, np.inf, True, True),
    "motor_power_density_W_kg": (0.0, False, np.inf, True, True),
    "wind_speed_ms": _POSITIVE,
    "air_density_kg_m3": _POSITIVE,
    "gravity_ms2": _POSITIVE,
}


def allowed_range(name: str) -> str:
    """Human-readable allowed range of one input, e.g. 'a finite number > 0'."""
    lo, lo_in, hi, hi_in, inf_ok = INPUT_RULES[name]
    kind = "a number" if inf_ok else "a finite number"
    lower = f"{'>=' if lo_in else '>'} {lo:g}"
    if np.isinf(hi):
        return f"{kind} {lower}" + (" (inf allowed)" if inf_ok else "")
    return f"{kind} {lower} and {'<=' if hi_in else '<'} {hi:g}"


def check_input(name: str, value: object) -> None:
    """Raise :class:`SizingInputError` unless ``value`` is allowed for the input ``name``:
    the check ``SizingInputs`` makes of each of its fields, for one field (a form checks each
    field as it is typed without building whole inputs, 15 checks, per field)."""
    if name not in INPUT_RULES:
        raise KeyError(f"{name!r} is not a sizing input: must be one of {', '.join(INPUT_RULES)}")
    _check(name, value)


def _check(name: str, value: object) -> None:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise SizingInputError(name, value, allowed_range(name)) from None
    if arr.size == 0:
        raise SizingInputError(name, value, "a non-empty number or array")
    lo, lo_in, hi, hi_in, inf_ok = INPUT_RULES[name]
    bad = np.isnan(arr)
    if not inf_ok:
        bad |= np.isinf(arr)
    bad |= (arr < lo) if lo_in else (arr <= lo)
    bad |= (arr > hi) if hi_in else (arr >= hi) & np.isfinite(hi)
    if bad.any():
        first = arr[bad].flat[0] if arr.ndim else float(arr)
        raise SizingInputError(name, float(first), allowed_range(name))
