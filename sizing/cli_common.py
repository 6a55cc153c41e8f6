"""What the sizing's command lines share: each input's option, the one-line error, the parser
that raises it, and the plain text table."""

from __future__ import annotations

import argparse
import math

import pandas as pd

__all__ = ["OPTION_OF_INPUT", "CliError", "Parser", "text_table", "cell"]

#: command-line option of each sizing input, with the unit shown in --help
OPTION_OF_INPUT = {
    "wingspan_m": ("--wingspan", "m"),
    "aspect_ratio": ("--aspect-ratio", "-"),
    "wing_loading_kg_m2": ("--wing-loading", "kg/m2"),
    "lift_coefficient": ("--lift-coefficient", "-"),
    "drag_coefficient": ("--drag-coefficient", "-, tether drag included"),
    "climb_rate_ms": ("--climb-rate", "m/s"),
    "propeller_efficiency": ("--propeller-efficiency", "-, in (0, 1]"),
    "rail_length_m": ("--rail-length", "m"),
    "target_height_m": ("--target-height", "m"),
    "viscous_friction_kg_s": ("--viscous-friction", "kg/s"),
    "battery_energy_density_Wh_kg": ("--battery-energy-density", "Wh/kg, an assumption"),
    "motor_power_density_W_kg": ("--motor-power-density", "W/kg, an assumption"),
    "wind_speed_ms": ("--wind-speed", "m/s, for the rated power P_m"),
    "air_density_kg_m3": ("--air-density", "kg/m3"),
    "gravity_ms2": ("--gravity", "m/s2"),
}


class CliError(Exception):
    """A bad command line; its message is the one line shown to the user."""


class Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line and exit 2 instead of usage + message
        raise CliError(f"{self.prog}: {message}")


def cell(value) -> str:
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.4g}"
    return str(value)


def text_table(frame: pd.DataFrame) -> str:
    cells = [[str(c) for c in frame.columns]] + [[cell(v) for v in row]
                                                 for row in frame.itertuples(index=False)]
    widths = [max(len(r[i]) for r in cells) for i in range(len(cells[0]))]
    return "\n".join("  ".join(c.rjust(w) if j else c.ljust(w) for j, (c, w) in
                               enumerate(zip(r, widths, strict=True))) for r in cells)


