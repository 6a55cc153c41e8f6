"""Reference results of the chapter's simulations (Sect. 20.5), as cited data.

Fagiano, Nguyen Van, Schnez, "Linear Take-Off and Landing of a Rigid Aircraft for Airborne Wind
Energy Extraction", Airborne Wind Energy (Springer, 2018), ch. 20: the take-off figures of the
heavy aircraft and Table 20.3 (landing precision over 50 flights per wind).
"""

from __future__ import annotations

import pandas as pd

__all__ = ["TAKEOFF_HEAVY", "TABLE_20_3", "table_20_3"]

#: take-off of the heavy aircraft (8 kg/m2), no wind
TAKEOFF_HEAVY = {
    "liftoff_distance_m": 2.9,
    "liftoff_speed_ms": 13.0,
    "slide_travel_m": 5.0,
    "peak_slide_power_W": 3000.0,
    "peak_onboard_power_W": 500.0,
    "analytic_ground_power_W": 3100.0,
}

_COLUMNS = ["aircraft", "wind_ms", "mean_x_m", "std_x_m", "mean_y_m", "std_y_m",
            "mean_speed_ms", "std_speed_ms", "failure_pct"]
#: Table 20.3: touch-down point X, Y [m] and horizontal landing speed V [m/s]
TABLE_20_3 = [
    ("light", 0.0, 0.18, 0.03, -0.002, 0.03, 16.2, 2.3, 0.0),
    ("light", 2.0, -0.07, 0.07, -0.004, 0.013, 15.0, 2.2, 0.0),
    ("light", 4.0, -0.06, 0.1, 0.005, 0.026, 12.9, 1.9, 0.0),
    ("light", 6.0, -0.02, 0.16, -0.003, 0.034, 10.6, 1.7, 0.0),
    ("heavy", 0.0, -0.46, 0.14, -0.05, 0.035, 17.1, 2.5, 0.0),
    ("heavy", 2.0, -0.45, 0.17, -0.007, 0.017, 15.0, 2.18, 0.0),
    ("heavy", 4.0, -0.54, 0.54, 0.015, 0.046, 12.5, 2.14, 4.0),
    ("heavy", 6.0, -1.01, 1.65, -0.11, 0.31, 10.6, 2.4, 4.0),
]
#: at 6 m/s the heavy aircraft stalls in 4 % of the flights and misses the rails in 14 %
HEAVY_6MS_OFF_RAILS_PCT = 14.0


def table_20_3() -> pd.DataFrame:
    """Table 20.3 as a DataFrame with the column names of :func:`simulation.campaign.summarise`."""
    return pd.DataFrame(TABLE_20_3, columns=_COLUMNS)
