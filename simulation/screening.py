"""Which uncertain plant parameter makes landings fail: Morris screening of the full cycle.

Morris's elementary effects (Morris 1991; Campolongo et al. 2007's mu*), sampled by SALib
(``SALib.sample.morris``: ``trajectories`` one-at-a-time paths of k + 1 points on a grid of
``levels`` levels).  At every point the controllers are those designed for the **nominal**
plant (:func:`simulation.cycle.design.cached_design`) and the plant flown is the perturbed one:
a robustness screening, as a researcher doubting the model would ask it.

Each point flies ``flights`` full cycles with the **same** seeds (common random numbers: the
gusts differ between points only through the factors, so an elementary effect is not the noise
of two different gust draws).  Its outputs: the landed share, the mean and standard deviation of
the touch-down X, the standard deviation of Y, the mean landing speed and sink rate (over the
flights that touched down; NaN with fewer than two).

An elementary effect of factor i is the change of an output between two consecutive points of
a trajectory that differ in i alone, divided by the step in the unit cube (Delta = p / (2 (p -
1)) for p levels, as SALib's ``morris.analyze``): the change per Delta of the factor's range.
mu* is the mean of their absolute values (the factor's influence), sigma their standard
deviation (interactions or non-linearity), mu*_conf the half-width of a 95 % bootstrap interval
of mu*.  Effects with an end point at NaN are left out and counted.

The model has no sensor noise or delay (the controllers read the true state), so neither is a
factor; the factors and their ranges are :data:`MORRIS_FACTORS`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

__all__ = ["Factor", "MORRIS_FACTORS", "MORRIS_OUTPUTS", "morris_points", "factor_values",
           "perturbed",
           "point_outputs", "elementary_effects", "morris_indices", "ScreeningBase",
           "screening_base", "fly_point"]


@dataclass(frozen=True)
class Factor:
    """One uncertain parameter of the screening and its range."""

    label: str
    unit: str
    low: float
    high: float
    #: "scale": a multiplier of the nominal value; "value": the value itself
    kind: str
    reason: str


#: the factors a user would doubt, each with its range and why
MORRIS_FACTORS: dict[str, Factor] = {
    "mass": Factor("aircraft mass", "x nominal", 0.9, 1.1, "scale",
                   "+/- 10 %: payload, battery and wiring as built"),
    "inertia": Factor("moments of inertia (all)", "x nominal", 0.9, 1.1, "scale",
                      "+/- 10 %: the inertias are estimated from a mass layout, not swung"),
    "lift_slope": Factor("lift slope CL_alpha", "x nominal", 0.9, 1.1, "scale",
                         "+/- 10 %: a vortex-lattice estimate against wind-tunnel scatter"),
    "cm_alpha": Factor("pitch stiffness Cm_alpha", "x nominal", 0.8, 1.2, "scale",
                       "+/- 20 %: the static margin moves with the centre of mass"),
    "parasite_drag": Factor("parasite drag CD0", "x nominal", 0.8, 1.2, "scale",
                            "+/- 20 %: fuselage, tail and tether attachment are estimated"),
    "tether_modulus": Factor("tether Young's modulus", "x nominal", 0.7, 1.3, "scale",
                             "+/- 30 %: Dyneema's modulus depends on the braid and its age"),
    "tether_drag": Factor("tether drag coefficient", "x nominal", 0.7, 1.3, "scale",
                          "+/- 30 %: 1.0 for a smooth cylinder, more for a braided line"),
    "wind": Factor("mean wind", "m/s", 0.0, 6.0, "value",
                   "the chapter's campaign winds (a sized design: up to its wind limit)"),
    "gust": Factor("gust amplitude (uniform model)", "fraction of the wind", 0.1, 0.5,
                   "value", "the chapter's +/- 30 %, from a third of it to two thirds more "
                   "(the model's floor of +/- 1 m/s rules below 1 / amplitude m/s of wind)"),
}

#: each point's outputs, with their units
MORRIS_OUTPUTS = {
    "landed_share": "-", "mean_x_m": "m", "std_x_m": "m", "std_y_m": "m",
    "mean_speed_ms": "m/s", "mean_sink_ms": "m/s",
}


def morris_points(factors: Mapping[str, Factor], trajectories: int, levels: int = 4,
                  seed: int = 0) -> np.ndarray:
    """SALib's Morris sample in the unit cube: (trajectories (k + 1), k)."""
    from SALib.sample import morris

    problem = {"num_vars": len(factors), "names": list(factors),
               "bounds": [[0.0, 1.0]] * len(factors)}
    return morris.sample(problem, trajectories, num_levels=levels, seed=seed)


def factor_values(factors: Mapping[str, Factor], unit_point: Sequence[float]) -> dict:
    """The factors' values at one unit-cube point."""
    return {name: f.low + float(u) * (f.high - f.low)
            for (name, f), u in zip(factors.items(), unit_point, strict=True)}


@dataclass(frozen=True)
class ScreeningBase:
    """The nominal aircraft the screening perturbs, and what flies it."""

    aircraft: str
    plant: object
    airframe: object
    settings: object
    cycle: object
    controller: str
    #: a sized design's wind limit (None: a preset, no limit) [m/s]
    max_wind_ms: float | None = None


def screening_base(aircraft: str = "heavy", sized: object | None = None,
                   controller: str = "scheduled+go-around") -> ScreeningBase:
    """The preset ``aircraft``, or the sized design ``sized`` (a
    :class:`simulation.plant.scaling.SizedDesign`)."""
    from simulation.plant.airframe import FOAM_168
    from simulation.plant.presets import plant_preset
    from simulation.settings import CycleSettings, RunSettings

    if sized is None:
        return ScreeningBase(aircraft, plant_preset(aircraft), FOAM_168,
                             RunSettings(log_every=50), CycleSettings(), controller)
    return ScreeningBase("design", sized.plant, sized.airframe,
                         replace(sized.run_settings, log_every=50), sized.cycle_settings,
                         controller, sized.max_wind_ms)


def perturbed(base: ScreeningBase, values: Mapping[str, float]):
    """(plant, airframe, wind, gust amplitude) with the factors' ``values`` applied."""
    plant, airframe = base.plant, base.airframe
    a, tether = plant.aircraft, plant.tether
    scale = {k: values.get(k, 1.0) for k in ("mass", "inertia", "lift_slope", "cm_alpha",
                                             "parasite_drag", "tether_modulus", "tether_drag")}
    s = scale["inertia"]
    aircraft = replace(a, mass_kg=a.mass_kg * scale["mass"],
                       inertia_xx_kgm2=a.inertia_xx_kgm2 * s, inertia_yy_kgm2=a.inertia_yy_kgm2 * s,
                       inertia_zz_kgm2=a.inertia_zz_kgm2 * s, inertia_xz_kgm2=a.inertia_xz_kgm2 * s)
    tether = replace(tether, youngs_modulus_Pa=tether.youngs_modulus_Pa * scale["tether_modulus"],
                     drag_coefficient=tether.drag_coefficient * scale["tether_drag"])
    airframe = replace(airframe, CL_alpha=airframe.CL_alpha * scale["lift_slope"],
                       Cm_alpha=airframe.Cm_alpha * scale["cm_alpha"],
                       CD0=airframe.CD0 * scale["parasite_drag"])
    return (replace(plant, aircraft=aircraft, tether=tether), airframe,
            float(values.get("wind", 0.0)), float(values.get("gust", 0.3)))


def fly_point(base: ScreeningBase, values: Mapping[str, float], seeds: Sequence[int],
              should_cancel=lambda: False) -> list[dict]:
    """The flights of one point: the perturbed plant with the nominal plant's controllers."""
    from simulation.cycle import run_flight
    from simulation.cycle.design import cached_design

    design = cached_design(base.plant, base.controller, replace(base.settings, log_every=1),
                           replace(base.cycle, max_flight_s=1.0), base.airframe)
    plant, airframe, wind, gust = perturbed(base, values)
    rows = []
    for seed in seeds:
        if should_cancel():
            break
        res = run_flight(base.aircraft, wind, seed, base.controller, "uniform",
                         settings=base.settings, cycle=base.cycle, plant=plant, design=design,
                         airframe=airframe, gust_amplitude=gust)
        m = res.metrics
        rows.append({"seed": int(seed), "outcome": res.outcome.value,
                     "touchdown_x_m": m["touchdown_x_m"], "touchdown_y_m": m["touchdown_y_m"],
                     "landing_speed_ms": m["landing_speed_ms"], "sink_rate_ms": m["sink_rate_ms"]})
    return rows


def point_outputs(flights: pd.DataFrame) -> dict[str, float]:
    """One point's outputs (:data:`MORRIS_OUTPUTS`) from its flights."""
    from simulation.campaign import TOUCHED_DOWN

    n = len(flights)
    down = flights[flights["outcome"].isin(TOUCHED_DOWN)]

    def stat(col, fn):
        v = down[col].to_numpy(float)
        v = v[np.isfinite(v)]
        return float(fn(v)) if v.size >= 2 else math.nan

    return {"landed_share": float((flights["outcome"] == "landed").sum() / n) if n else math.nan,
            "mean_x_m": stat("touchdown_x_m", np.mean),
            "std_x_m": stat("touchdown_x_m", lambda v: np.std(v, ddof=1)),
            "std_y_m": stat("touchdown_y_m", lambda v: np.std(v, ddof=1)),
            "mean_speed_ms": stat("landing_speed_ms", np.mean),
            "mean_sink_ms": stat("sink_rate_ms", np.mean)}


def elementary_effects(unit_points: np.ndarray, outputs: np.ndarray, levels: int
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Per trajectory and factor, the elementary effect (NaN where an end is NaN): shape
    (trajectories, k); and the factor each step moved (for a check)."""
    k = unit_points.shape[1]
    r = unit_points.shape[0] // (k + 1)
    delta = levels / (2.0 * (levels - 1))
    X = unit_points.reshape(r, k + 1, k)
    Y = outputs.reshape(r, k + 1)
    dx = np.diff(X, axis=1)                                  # (r, k steps, k factors)
    moved = np.argmax(np.abs(dx), axis=2)                    # the factor of each step
    sign = np.sign(np.take_along_axis(dx, moved[..., None], axis=2)[..., 0])
    dy = np.diff(Y, axis=1)                                  # (r, k)
    ee = np.full((r, k), np.nan)
    rows = np.repeat(np.arange(r), k)
    ee[rows, moved.reshape(-1)] = (sign * dy / delta).reshape(-1)
    return ee, moved


def morris_indices(factors: Mapping[str, Factor], unit_points: np.ndarray,
                   outputs: Mapping[str, np.ndarray], levels: int, seed: int = 0,
                   resamples: int = 1000, confidence: float = 0.95) -> pd.DataFrame:
    """mu, mu*, sigma and mu*_conf per output and factor (one row each), with the effects used."""
    from scipy import stats

    rng = np.random.default_rng(seed)
    z = stats.norm.ppf(0.5 + confidence / 2.0)
    rows = []
    for out_name, y in outputs.items():
        ee, _ = elementary_effects(unit_points, np.asarray(y, float), levels)
        for j, (name, f) in enumerate(factors.items()):
            e = ee[:, j][np.isfinite(ee[:, j])]
            row = {"output": out_name, "factor": name, "label": f.label, "low": f.low,
                   "high": f.high, "unit": f.unit, "effects_used": int(e.size),
                   "effects_total": int(ee.shape[0])}
            if e.size:
                boot = np.abs(e[rng.integers(e.size, size=(resamples, e.size))]).mean(axis=1)
                row.update(mu=float(e.mean()), mu_star=float(np.abs(e).mean()),
                           sigma=float(e.std(ddof=1)) if e.size > 1 else math.nan,
                           mu_star_conf=float(z * boot.std(ddof=1)))
            else:
                row.update(mu=math.nan, mu_star=math.nan, sigma=math.nan, mu_star_conf=math.nan)
            rows.append(row)
    return pd.DataFrame(rows)
