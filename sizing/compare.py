"""Our Eqs. (20.1)-(20.8) beside the chapter's printed Table 20.1 and the Fig. 20.4 sweeps."""

from __future__ import annotations

import pandas as pd

from .inputs import GroundPowerForm
from .model import size
from .reference import TABLE_20_1_INPUTS, TABLE_20_1_PRINTED, fig204_inputs
from .sweep import sweep

__all__ = ["table201", "table201_comparison", "fig204_frame", "QUANTITY_UNITS"]

#: the quantities of Table 20.1 in print order, with the unit and scale the chapter prints them in
QUANTITY_UNITS = {
    "wingspan_m": ("wingspan d", "m", 1.0),
    "chord_m": ("chord", "m", 1.0),
    "wing_area_m2": ("area A", "m2", 1.0),
    "mass_kg": ("mass m", "kg", 1.0),
    "mech_power_W": ("P_m at 15 m/s", "kW", 1e-3),
    "takeoff_speed_no_dm_ms": ("v* (with m)", "m/s", 1.0),
    "takeoff_speed_ms": ("v* (with m + dm)", "m/s", 1.0),
    "ground_power_W": ("peak ground power P_g", "kW", 1e-3),
    "onboard_power_W": ("peak on-board power P_ob", "kW", 1e-3),
    "added_mass_kg": ("added on-board mass dm", "kg", 1.0),
    "ground_area_m2": ("ground area A_g", "m2", 1.0),
}


def table201(ground_power_form: GroundPowerForm = "expanded") -> pd.DataFrame:
    """Our outputs for the three aircraft of Table 20.1, one row each (with ``wingspan_m``)."""
    rows = []
    for name, inputs in TABLE_20_1_INPUTS.items():
        out = {k: v.item() for k, v in size(inputs, ground_power_form).as_dict().items()}
        rows.append({"aircraft": name, "wingspan_m": float(inputs.wingspan_m), **out})
    return pd.DataFrame(rows)


def table201_comparison(ground_power_form: GroundPowerForm = "expanded") -> pd.DataFrame:
    """Long table: aircraft, quantity, ours, the chapter's printed value, relative difference.

    The relative difference is (ours - chapter) / chapter; the chapter rounds to whole units,
    so differences of a few percent on small numbers are rounding, not disagreement.
    """
    ours = table201(ground_power_form).set_index("aircraft")
    rows = []
    for aircraft, printed in TABLE_20_1_PRINTED.items():
        for quantity in QUANTITY_UNITS:
            value = float(ours.loc[aircraft, quantity])
            chapter = printed.get(quantity)
            rows.append({
                "aircraft": aircraft, "quantity": quantity, "ours": value, "chapter": chapter,
                "relative_difference": None if chapter is None else (value - chapter) / chapter,
            })
    return pd.DataFrame(rows)


def fig204_frame(points: int = 93, ground_power_form: GroundPowerForm = "expanded"):
    """Both panels of Fig. 20.4 as one tidy frame, with a ``panel`` column ("a" or "b")."""
    frames = []
    for panel in ("a", "b"):
        inputs = fig204_inputs(panel, points)
        frame = sweep(inputs, ground_power_form, wing_loading_kg_m2=inputs.wing_loading_kg_m2)
        frames.append(frame.assign(panel=panel))
    frame = pd.concat(frames, ignore_index=True)
    return frame[["panel"] + [c for c in frame.columns if c != "panel"]]
