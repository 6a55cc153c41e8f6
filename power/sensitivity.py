"""How sure a yield is: Sobol' indices of a design's annual energy (and rated power) over the
uncertain sizing inputs, at a site.

The same Saltelli sample and estimators as :mod:`sizing.sensitivity`; at every sample point the
design is sized (Eqs. 20.1-20.8) and its year computed as the Design space map computes it
(:func:`power.maps.annual_energy_map`: the pumping cycle's curve with the map's controls, the
site's bins, the launch decision's share, the take-offs' and landings' energy; no landing record).
That costs about 1.5 ms a design, so the default sample is small (N = 256 rows, first and total
indices only: N (D + 2) designs) and its intervals wide; they say so.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from sizing import SizingInputs
from sizing.sensitivity import (
    DEFAULT_UNCERTAIN,
    SobolResult,
    Uncertain,
    check_rows,
    check_uncertain,
    designs_at,
    sample,
    sobol_indices,
)
from sizing.sweep import design_frame

__all__ = ["ENERGY_OUTPUTS", "DEFAULT_ENERGY_ROWS", "energy_sensitivity"]

#: the yield outputs whose indices are computed, with their symbol and unit
ENERGY_OUTPUTS = {"annual_energy_MWh": ("E_year", "MWh/yr"), "rated_power_W": ("P_rated", "W")}
#: Saltelli rows by default: 256 x (D + 2) designs, a few seconds for five inputs
DEFAULT_ENERGY_ROWS = 256


def energy_sensitivity(site, design: SizingInputs | None = None,
                       uncertain: Sequence[Uncertain] = DEFAULT_UNCERTAIN,
                       rows: int = DEFAULT_ENERGY_ROWS, seed: int | None = 0,
                       resamples: int = 100) -> dict[str, SobolResult]:
    """Indices of the annual energy and the rated power of ``design`` at ``site`` over the
    uncertain inputs (first and total order)."""
    from power.maps import annual_energy_map

    design = design or SizingInputs()
    check_uncertain(uncertain)
    d = len(uncertain)
    check_rows(rows, d, False)
    s = sample(d, rows, seed, second_order=False)
    frame = design_frame(designs_at(design, uncertain, s.stacked()))
    year = annual_energy_map(frame, site)
    infeasible = 1.0 - float(frame["feasible"].mean())
    names = tuple(u.name for u in uncertain)
    out = {}
    for name in ENERGY_OUTPUTS:
        grid = year[name].to_numpy(float).reshape(rows, d + 2)
        out[name] = sobol_indices(name, names, grid[:, 0], grid[:, -1], grid[:, 1:d + 1].T,
                                  infeasible_share=infeasible, resamples=resamples, seed=seed)
    return out


def energy_bands(site, design: SizingInputs | None = None,
                 uncertain: Sequence[Uncertain] = DEFAULT_UNCERTAIN, draws: int = 512,
                 seed: int | None = 0) -> dict[str, tuple[float, float, float]]:
    """The 5-50-95 % values of the annual energy [MWh/yr] and the rated power [W] over
    ``draws`` quasi-random draws, over the feasible designs among them (an infeasible one has
    no year)."""
    from scipy.stats import qmc

    from power.maps import annual_energy_map

    design = design or SizingInputs()
    check_uncertain(uncertain)
    u = qmc.Sobol(d=len(uncertain), scramble=True, seed=seed).random(draws)
    year = annual_energy_map(design_frame(designs_at(design, uncertain, u)), site)
    return {name: tuple(float(q) for q in np.nanquantile(year[name].to_numpy(float),
                                                         [0.05, 0.5, 0.95]))
            for name in ENERGY_OUTPUTS}
