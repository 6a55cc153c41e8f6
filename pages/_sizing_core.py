"""What the Sizing page shows, as plain Python: texts of the fields in, a ``SizingView`` out.

The page's callback is a thin wrapper around ``sizing_view``; tests and the benchmark call it
directly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from sizing import SizingInputs, size

from ._forms import DEFAULTS, FIELDS, PRESETS, encode_query, field_query, parse_field

__all__ = ["SizingView", "sizing_view", "RESULT_ROWS", "GROUND_POWER_FORMS",
           "infeasible_explanation", "ground_power_terms", "matching_preset"]

GROUND_POWER_FORMS = {
    "expanded": "expanded (as Table 20.1; drag term ρ C_D,eq A v*³)",
    "factored": "factored (v* F_D; drag term ½ ρ C_D,eq A v*³, half as large)",
}

#: outputs shown on the Sizing page: column -> (label, symbol, unit, scale, equation)
RESULT_ROWS: dict[str, tuple[str, str, str, float, str]] = {
    "wing_area_m2": ("Wing area", "A", "m²", 1.0, "A = d²/AR"),
    "chord_m": ("Chord", "c", "m", 1.0, "c = d/AR"),
    "mass_kg": ("Aircraft mass without take-off equipment", "m", "kg", 1.0, "Eq. (20.2)"),
    "added_mass_kg": ("Added on-board mass (batteries, motors)", "dm", "kg", 1.0,
                      "Eq. (20.8), fixed point"),
    "total_mass_kg": ("Take-off mass", "m + dm", "kg", 1.0, ""),
    "takeoff_speed_ms": ("Take-off speed with m + dm", "v*", "m/s", 1.0, "Eq. (20.3)"),
    "takeoff_speed_no_dm_ms": ("Take-off speed with m alone (as Table 20.1 prints)", "v*(m)",
                               "m/s", 1.0, "Eq. (20.3)"),
    "mech_power_W": ("Rated mechanical power (crosswind pumping)", "P_m", "kW", 1e-3,
                     "Eq. (20.1)"),
    "ground_power_W": ("Peak ground power", "P_g", "kW", 1e-3, "Eq. (20.4)"),
    "ground_power_frac": ("Ground power / rated power", "P_g / P_m", "%", 100.0, ""),
    "onboard_power_W": ("Peak on-board power", "P_ob", "kW", 1e-3, "Eq. (20.7)"),
    "onboard_power_frac": ("On-board power / rated power", "P_ob / P_m", "%", 100.0, ""),
    "thrust_N": ("Climb thrust (zero wind)", "F_T", "N", 1.0, "Eq. (20.6)"),
    "ground_area_m2": ("Ground area (rails in any direction)", "A_g", "m²", 1.0, "Eq. (20.5)"),
}


@dataclass
class SizingView:
    """Everything the Sizing page shows for one set of field texts."""

    errors: dict[str, str | None]            # field -> message beside it (None: valid)
    inputs: SizingInputs | None = None       # None while any field is invalid
    outputs: dict[str, float] = field(default_factory=dict)  # SI values, NaN where infeasible
    feasible: bool = True
    explanation: str = ""                    # words for an infeasible design
    ground_power_terms_W: dict[str, float] = field(default_factory=dict)
    query: str = ""                          # the link's query string for these texts
    preset: str | None = None                # the preset these inputs equal, if any

    @property
    def valid(self) -> bool:
        return self.inputs is not None


def ground_power_terms(outputs: dict[str, float], inputs: SizingInputs,
                       form: str) -> dict[str, float]:
    """The three terms of Eq. (20.4) at the take-off speed [W]."""
    v, mass = outputs["takeoff_speed_ms"], outputs["total_mass_kg"]
    area = outputs["wing_area_m2"]
    drag_factor = 2.0 if form == "expanded" else 1.0
    return {
        "inertia (m + dm) v*³ / (2L)": mass * v**3 / (2.0 * float(inputs.rail_length_m)),
        ("drag ρ C_D,eq A v*³" if form == "expanded" else "drag ½ ρ C_D,eq A v*³"):
            drag_factor * 0.5 * float(inputs.air_density_kg_m3)
            * float(inputs.drag_coefficient) * area * v**3,
        "viscous friction c_v v*²": float(inputs.viscous_friction_kg_s) * v**2,
    }


def infeasible_explanation(inputs: SizingInputs) -> str:
    """Why no added mass satisfies Eq. (20.8) for this design, in words and numbers."""
    weightless = replace(inputs, battery_energy_density_Wh_kg=math.inf,
                         motor_power_density_W_kg=math.inf)
    p0 = float(size(weightless).onboard_power_W)  # P_ob with m alone (dm = 0)
    h, vc = float(inputs.target_height_m), float(inputs.climb_rate_ms)
    e_batt = float(inputs.battery_energy_density_Wh_kg)
    e_mot = float(inputs.motor_power_density_W_kg)
    k = h / (vc * e_batt * 3600.0) + 1.0 / e_mot  # kg per W, Eq. (20.8)
    m = float(inputs.wing_loading_kg_m2) * float(inputs.wingspan_m) ** 2 \
        / float(inputs.aspect_ratio)
    return (
        f"This design cannot take off under its own on-board power: no added mass dm satisfies "
        f"Eq. (20.8). Without any take-off equipment the climb already needs P_ob = "
        f"{p0 / 1e3:.3g} kW on board (Eq. 20.7), which takes {k * p0:.3g} kg of batteries and "
        f"motors ({k * 1e3:.3g} kg per kW: a {h:g} m climb at {vc:g} m/s on "
        f"{e_batt:g} Wh/kg batteries, plus {e_mot:g} W/kg motors) for an aircraft of "
        f"{m:.3g} kg. Each kilogram added to carry this raises the power needed by more than "
        f"its own kilogram's worth, so the iteration runs away. Lower the target height h or "
        f"the wing loading, or raise the battery and motor densities."
        + _drag_words(float(inputs.drag_coefficient), float(inputs.lift_coefficient))
    )


#: C_D,eq / C_L above this (twice Table 20.1's 0.1) is named as the cause: the climb thrust
#: of Eq. (20.6) is then mostly drag
HIGH_DRAG_RATIO = 0.2


def _drag_words(cd: float, cl: float) -> str:
    """What drag has to do with an infeasible design (Eq. 20.6: F_T = M g (C_D,eq / C_L + c_r))."""
    if cd / cl > HIGH_DRAG_RATIO:
        return (f" The equivalent drag coefficient C_D,eq = {cd:g} is high: drag sets the climb "
                f"thrust (Eq. 20.6, F_T grows with C_D,eq / C_L = {cd / cl:.3g}), so a lower "
                "C_D,eq or a higher C_L helps most.")
    return f" Drag is not the cause here (C_D,eq / C_L = {cd / cl:.3g})."


def matching_preset(values: dict[str, float]) -> str | None:
    """The preset whose inputs equal these values, if any."""
    for key, (_, inputs) in PRESETS.items():
        if all(math.isclose(values[n], float(getattr(inputs, n)), rel_tol=1e-12)
               for n in FIELDS):
            return key
    return None


def sizing_view(texts: dict[str, object], form: str = "expanded") -> SizingView:
    """Validate the field texts, size the design, explain it (Eqs. 20.1-20.8)."""
    if form not in GROUND_POWER_FORMS:
        form = "expanded"
    errors, values = {}, {}
    for name in FIELDS:
        value, message = parse_field(name, texts.get(name))
        errors[name] = message
        if message is None:
            values[name] = value
    link = field_query(texts)
    if form != "expanded":
        link["form"] = form
    view = SizingView(errors=errors, query=encode_query(link))
    if len(values) < len(FIELDS):
        return view
    inputs = replace(DEFAULTS, **values)
    result = size(inputs, form)
    outputs = {k: float(np.asarray(v)) for k, v in result.as_dict().items() if k != "feasible"}
    view.inputs, view.outputs = inputs, outputs
    view.feasible = bool(result.feasible)
    view.preset = matching_preset(values)
    if view.feasible:
        view.ground_power_terms_W = ground_power_terms(outputs, inputs, form)
    else:
        view.explanation = infeasible_explanation(inputs)
    return view
