"""Benchmark: a 1000 x 1000 grid (wing loading x wingspan) sized, dm fixed point included.

Prints one JSON line: designs, seconds (median of several runs), designs_per_second, and the
speed-up against a plain scalar Python loop (math module, same Newton iteration) over a sample of
the same designs.  Pinned to one core.  Target (issue 2): under 0.3 s.
"""

import json
import math
import os
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from sizing import SizingInputs, size  # noqa: E402

N = 1000
RUNS = 7
SAMPLE = 2000


def scalar_design(d, wl, x):
    """One design by Eqs. (20.1)-(20.8) in plain Python: the loop the vector code replaces."""
    area, c = d * d / x.aspect_ratio, d / x.aspect_ratio
    m = wl * area
    a_prop = 2 * math.pi * (c / 4) ** 2
    k = x.target_height_m / (x.climb_rate_ms * x.battery_energy_density_Wh_kg * 3600) \
        + 1 / x.motor_power_density_W_kg
    rho, g, cl, cd, vc, eta = (x.air_density_kg_m3, x.gravity_ms2, x.lift_coefficient,
                               x.drag_coefficient, x.climb_rate_ms, x.propeller_efficiency)

    def power(M):
        v = math.sqrt(2 * M * g / (rho * area * cl))
        f = M * g * (cd / cl + vc / v)
        return v, f, f / eta * (math.sqrt(f / (2 * rho * a_prop) + v * v / 4) + v / 2)

    dm = k * power(m)[2]
    for _ in range(100):
        M = m + dm
        v, f, p = power(M)
        df = g * (cd / cl + 0.5 * vc / v)
        s = math.sqrt(f / (2 * rho * a_prop) + v * v / 4)
        dv = v / (2 * M)
        dp = (df * (s + v / 2) + f * ((df / (2 * rho * a_prop) + v * dv / 2) / (2 * s) + dv / 2))
        resid, slope = k * p - dm, k * dp / eta - 1
        if abs(resid) <= 1e-9 * dm or slope >= 0:
            break
        dm -= resid / slope
    v, f, p = power(m + dm)
    p_g = v * ((m + dm) * v * v / (2 * x.rail_length_m) + rho * cd * area * v * v
               + x.viscous_friction_kg_s * v)
    return dm, p_g, p


def main():
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    wl = np.linspace(2.0, 25.0, N)
    span = np.linspace(1.0, 30.0, N)
    inputs = replace(SizingInputs(), wing_loading_kg_m2=wl[:, None], wingspan_m=span[None, :])
    size(inputs)  # warm-up
    times = []
    for _ in range(RUNS):
        t0 = time.perf_counter()
        result = size(inputs)
        times.append(time.perf_counter() - t0)
    seconds = statistics.median(times)

    rng = np.random.default_rng(0)
    idx = rng.integers(0, N, size=(SAMPLE, 2))
    t0 = time.perf_counter()
    for i, j in idx:
        dm, _, _ = scalar_design(span[j], wl[i], SizingInputs())
    scalar_seconds_per_design = (time.perf_counter() - t0) / SAMPLE
    # the two must agree, or the comparison is meaningless
    i, j = idx[-1]
    assert abs(dm - result.added_mass_kg[i, j]) <= 1e-8 * dm

    designs = N * N
    print(json.dumps({
        "benchmark": "sizing_grid",
        "designs": designs,
        "seconds": round(seconds, 4),
        "designs_per_second": round(designs / seconds),
        "feasible_fraction": float(result.feasible.mean()),
        "scalar_loop_seconds_per_design": scalar_seconds_per_design,
        "speedup_vs_scalar_loop": round(scalar_seconds_per_design * designs / seconds, 1),
        "target_seconds": 0.3,
    }))


if __name__ == "__main__":
    main()
