"""Analytical sizing of the linear take-off of a rigid AWE aircraft, Eqs. (20.1)-(20.8)."""

from .inputs import SizingInputError, SizingInputs
from .model import OUTPUT_NAMES, SizingResult, size
from .sweep import MAX_DESIGNS, grid, sweep, write_csv

__all__ = [
    "SizingInputs", "SizingInputError", "SizingResult", "size", "sweep", "grid", "write_csv",
    "OUTPUT_NAMES", "MAX_DESIGNS",
]
