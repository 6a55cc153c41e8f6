"""Reference data of the chapter's Sect. 20.3: Table 20.1 and the two sweeps of Fig. 20.4.

Fagiano, Nguyen Van, Schnez, "Linear Take-Off and Landing of a Rigid Aircraft for Airborne Wind
Energy Extraction", in Airborne Wind Energy (Springer, 2018), ch. 20, Table 20.1 and Fig. 20.4.
The chapter rounds to whole units; its take-off speed is computed with m alone (no dm).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .inputs import SizingInputs

__all__ = ["TABLE_20_1_INPUTS", "TABLE_20_1_PRINTED", "FIG_20_4_WINGS", "fig204_inputs"]

_SHARED = SizingInputs()  # the defaults are Table 20.1's shared inputs

#: the three aircraft of Table 20.1: wingspan and the viscous friction of their rails
TABLE_20_1_INPUTS = {
    "Aircraft 1": replace(_SHARED, wingspan_m=5.0, viscous_friction_kg_s=0.1),
    "Aircraft 2": replace(_SHARED, wingspan_m=10.0, viscous_friction_kg_s=0.3),
    "Aircraft 3": replace(_SHARED, wingspan_m=20.0, viscous_friction_kg_s=1.0),
}

#: the results printed in Table 20.1, in SI units (the chapter prints kW)
TABLE_20_1_PRINTED = {
    "Aircraft 1": dict(wing_area_m2=2.5, chord_m=0.5, mass_kg=37.5, mech_power_W=75e3,
                       takeoff_speed_no_dm_ms=15.7, ground_power_W=8e3, onboard_power_W=2e3,
                       added_mass_kg=2.0, ground_area_m2=132.0),
    "Aircraft 2": dict(wing_area_m2=10.0, chord_m=1.0, mass_kg=150.0, mech_power_W=300e3,
                       takeoff_speed_no_dm_ms=15.7, ground_power_W=31e3, onboard_power_W=9e3,
                       added_mass_kg=5.0, ground_area_m2=192.0),
    "Aircraft 3": dict(wing_area_m2=40.0, chord_m=2.0, mass_kg=600.0, mech_power_W=1200e3,
                       takeoff_speed_no_dm_ms=15.7, ground_power_W=124e3, onboard_power_W=37e3,
                       added_mass_kg=20.0, ground_area_m2=428.0),
}

#: Fig. 20.4: (a) the 1.6 m wing with c_v = 0.1 kg/s, (b) the 10 m wing of Table 20.1
FIG_20_4_WINGS = {
    "a": replace(_SHARED, wingspan_m=1.6, viscous_friction_kg_s=0.1),
    "b": replace(_SHARED, wingspan_m=10.0, viscous_friction_kg_s=0.3),
}
FIG_20_4_WING_LOADING = (2.0, 25.0)


def fig204_inputs(panel: str, points: int = 93) -> SizingInputs:
    """The designs of one panel of Fig. 20.4: wing loading from 2 to 25 kg/m^2."""
    lo, hi = FIG_20_4_WING_LOADING
    return replace(FIG_20_4_WINGS[panel], wing_loading_kg_m2=np.linspace(lo, hi, points))
