"""Design sweeps: the full grid of some inputs, sized at once, as a tidy DataFrame."""

from __future__ import annotations

from dataclasses import fields, replace
from pathlib import Path

import numpy as np
import pandas as pd

from .inputs import GroundPowerForm, SizingInputError, SizingInputs
from .model import OUTPUT_NAMES, WH_TO_J, size

__all__ = ["MAX_DESIGNS", "grid", "sweep", "design_frame", "write_csv", "INPUT_NAMES",
           "BATTERY_COLUMNS"]

#: the largest sweep one call sizes (about 1 GB of result columns)
MAX_DESIGNS = 4_000_000
INPUT_NAMES = tuple(f.name for f in fields(SizingInputs))
#: the battery density is given in Wh/kg and used in J/kg (SI): a sweep carries both columns,
#: the input's unit first
BATTERY_COLUMNS = ("battery_energy_density_Wh_kg", "battery_energy_density_J_kg")


def grid(base: SizingInputs | None = None, **axes) -> SizingInputs:
    """The full grid of ``axes`` (input name -> 1-D values), other inputs from ``base``, flattened.

    The first axis varies slowest, like ``numpy.meshgrid(..., indexing="ij")``.
    """
    base = base or SizingInputs()
    for name, values in axes.items():
        if name not in INPUT_NAMES:
            raise SizingInputError(name, "?", "one of " + ", ".join(INPUT_NAMES))
        if np.size(values) == 0:
            raise SizingInputError(name, list(np.ravel(values)), "a non-empty list of values")
    n = int(np.prod([np.size(v) for v in axes.values()], dtype=np.int64)) if axes else 1
    if n > MAX_DESIGNS:
        raise SizingInputError("designs", n, f"at most {MAX_DESIGNS:,} designs in one sweep")
    meshes = np.meshgrid(*(np.ravel(np.asarray(v, dtype=float)) for v in axes.values()),
                         indexing="ij")
    flat = {name: m.reshape(-1) for name, m in zip(axes, meshes, strict=True)}
    return replace(base, **flat)


def sweep(base: SizingInputs | None = None, ground_power_form: GroundPowerForm = "expanded",
          **axes) -> pd.DataFrame:
    """Size every design of the grid of ``axes`` and return one row per design.

    Columns: every input (units in the names; the battery density in Wh/kg as given and in
    J/kg) then every output of ``size``.
    """
    return design_frame(grid(base, **axes), ground_power_form)


def design_frame(designs: SizingInputs, ground_power_form: GroundPowerForm = "expanded"
                 ) -> pd.DataFrame:
    """Size ``designs`` (inputs of any broadcast shape) and return one row per design, in
    ``sweep``'s columns."""
    n = int(np.prod(designs.shape)) if designs.shape else 1
    result = size(designs, ground_power_form).as_dict()
    columns = {}
    for name, values in designs.arrays().items():
        col = np.broadcast_to(np.broadcast_to(values, designs.shape).reshape(-1), (n,))
        columns[name] = col
        if name == BATTERY_COLUMNS[0]:
            columns[BATTERY_COLUMNS[1]] = col * WH_TO_J
    for name in OUTPUT_NAMES:
        columns[name] = np.broadcast_to(result[name], designs.shape).reshape(-1)
    return pd.DataFrame(columns)


def write_csv(frame: pd.DataFrame, path: str | Path) -> Path:
    """Write a sweep to CSV (infeasible outputs as empty cells) and return the path."""
    path = Path(path)
    frame.to_csv(path, index=False)
    return path
