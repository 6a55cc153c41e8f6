"""One sized design's power curve and year at a site: the pieces of :mod:`power` in one call.

The design's launch decision is the simulation's for a sized design: a gust sigma limit of
``ScalingRules.launch_gust_fraction`` of its pattern airspeed (the climb's lift coefficient at
its mass in flight), at most ``MAX_LAUNCH_GUST_LIMIT_MS``; computed here from the same rules
without building the plant.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np

from power.annual import (
    AnnualYield,
    LandingRecord,
    OperatingPolicy,
    TurbulenceRule,
    annual_yield,
    cycle_overhead_J,
)
from power.curve import CurveFeatures, curve_features, curve_frame, power_curve
from power.cycle import CycleControls, CycleResult, CycleSystem
from power.design import PowerRules, system_for_design

__all__ = ["CURVE_WINDS_MS", "DesignPower", "design_launch_limit_ms", "evaluate_design"]

#: the winds of the curve a year is integrated over: 1-30 m/s by 1 m/s [m/s]
CURVE_WINDS_MS = np.arange(1.0, 30.5, 1.0)


def design_launch_limit_ms(row: Mapping):
    """The sized design's launch gust limit [m/s] (module docstring): of one design (a row: a
    float) or of every row of a table (an array)."""
    from simulation.plant.scaling import ScalingRules
    from simulation.settings import MAX_LAUNCH_GUST_LIMIT_MS, RunSettings

    mass = np.asarray(row["total_mass_kg"], dtype=float)
    area = np.asarray(row["wing_area_m2"], dtype=float)
    g = np.asarray(row.get("gravity_ms2", 9.81), dtype=float)
    rho = np.asarray(row.get("air_density_kg_m3", 1.2), dtype=float)
    v_pattern = np.sqrt(2.0 * mass * g / (rho * area * RunSettings().climb_lift_coefficient))
    limit = np.minimum(MAX_LAUNCH_GUST_LIMIT_MS, ScalingRules().launch_gust_fraction * v_pattern)
    return float(limit) if limit.ndim == 0 else limit


@dataclass(frozen=True)
class DesignPower:
    """What a design yields: its cycle system, power curve, landmarks and year (if a site)."""

    system: CycleSystem
    results: list[CycleResult]
    features: CurveFeatures
    launch_limit_ms: float
    retraction_mode: str
    annual: AnnualYield | None

    def curve(self):
        return curve_frame(self.results)


def evaluate_design(row: Mapping, site=None, *, rules: PowerRules | None = None,
                    winds=CURVE_WINDS_MS, controls: CycleControls | None = None,
                    retraction_mode: str = "glide", transition_reeling_speed_ms: float = 0.0,
                    turbulence: TurbulenceRule | None = None,
                    landing: LandingRecord | None = None,
                    policy: OperatingPolicy | None = None, launch_limit_ms: float | None = None,
                    system: CycleSystem | None = None, refine_cut_in: bool = True,
                    nodes: int = 20, optimise_elevation: bool = False,
                    cycle_energy_J: float | None = None,
                    cycle_source: str = "") -> DesignPower:
    """The design's curve (optimised unless ``controls``), its landmarks and, with a site,
    its year. ``system`` replaces the design's cycle system (:func:`system_for_design`);
    ``cycle_energy_J`` the Eq. (20.4)/(20.7) estimate of one take-off and landing's energy (a
    simulated cycle's, :func:`power.annual.cycle_energy_J`)."""
    rules = rules or PowerRules()
    system = system or system_for_design(row, rules, nodes=nodes)
    if site is not None and site.reference_height_m != system.wind_profile.reference_height_m:
        # the curve's winds are the site's: at its reference height
        system = system.with_(wind_profile=replace(system.wind_profile,
                                                   reference_height_m=site.reference_height_m))
    mode = controls.retraction_mode if controls is not None else retraction_mode
    results = power_curve(system, winds, controls=controls, retraction_mode=mode,
                          transition_reeling_speed_ms=transition_reeling_speed_ms,
                          optimise_elevation=optimise_elevation)
    features = curve_features(system, results, cut_out_max_ms=rules.cut_out_wind_ms,
                              retraction_mode=mode,
                              transition_reeling_speed_ms=transition_reeling_speed_ms,
                              refine_cut_in=refine_cut_in and controls is None,
                              optimise_elevation=optimise_elevation)
    limit = design_launch_limit_ms(row) if launch_limit_ms is None else float(launch_limit_ms)
    annual = None
    if site is not None:
        annual = annual_yield(
            site, [r.wind_ms for r in results],
            [r.mean_cycle_power_W if r.feasible else 0.0 for r in results], features,
            system.wind_profile, launch_limit_ms=limit, turbulence=turbulence,
            landing=landing,
            overhead_J=cycle_overhead_J(row) if cycle_energy_J is None else cycle_energy_J,
            overhead_source="Eqs. (20.4), (20.7)" if cycle_energy_J is None
            else f"the simulated cycle {cycle_source}".strip(), policy=policy)
    return DesignPower(system, results, features, limit, mode, annual)
