"""Benchmark: a 1000 x 1000 grid (wing loading x wingspan) sized, dm fixed point included.

Prints one JSON line: designs; ``seconds``, the median of several runs of ``size`` on one core
(one numba thread, the process pinned to one CPU) and ``designs_per_second``; the same on two
numba threads (``two_thread_seconds``, ``speedup_two_over_one``); the ratio to a plain numpy
version (vectorised, not compiled: Newton on every unconverged design at once, until all have
converged or been proven infeasible, then the outputs by ``sizing.equations``) on the same
designs (``numpy_loop_seconds``, ``speedup_vs_numpy_loop``); and the speed-up against a plain
scalar Python loop over a sample.  Compilation is excluded (warm-up runs first); the machine's
one-minute load average is printed, as other work on the two cores slows the two-thread run.
Target (issue 14): under 0.1 s for 1e6 designs on one core (before: about 0.12-0.15 s).
"""

import json
import math
import os
import statistics
import sys
import time
from dataclasses import fields, replace
from pathlib import Path

import numba
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from sizing import SizingInputs, size  # noqa: E402
from sizing import equations as eq  # noqa: E402
from sizing.model import MAX_ITER, RTOL, WH_TO_J  # noqa: E402

N = 1000
RUNS = 9
NUMPY_RUNS = 3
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


def numpy_size(inputs: SizingInputs) -> dict[str, np.ndarray]:
    """Every design by plain numpy: the Newton fixed point of Eq. (20.8) on all unconverged
    designs at once (same start and stopping rule as ``size``), then Eqs. (20.1)-(20.7)."""
    x = {f.name: np.broadcast_to(np.asarray(getattr(inputs, f.name), dtype=float),
                                 inputs.shape).ravel() for f in fields(inputs)}
    d, ar, lift, drag = (x["wingspan_m"], x["aspect_ratio"], x["lift_coefficient"],
                         x["drag_coefficient"])
    rho, g, climb, eff = (x["air_density_kg_m3"], x["gravity_ms2"], x["climb_rate_ms"],
                          x["propeller_efficiency"])
    area, chord = eq.wing_area(d, ar), eq.chord(d, ar)
    disc = eq.propeller_disc_area(chord)
    mass = eq.aircraft_mass(x["wing_loading_kg_m2"], area)
    k = eq.equipment_mass_per_watt(x["target_height_m"], climb,
                                   x["battery_energy_density_Wh_kg"] * WH_TO_J,
                                   x["motor_power_density_W_kg"])
    two_q0, gg, cg = 2.0 * g / (rho * area * lift), g * drag / lift, g * climb
    ia, ie = 1.0 / (2.0 * rho * disc), 1.0 / eff

    def power(M, j):
        v = np.sqrt(two_q0[j] * M)
        thrust = M * (gg[j] + cg[j] / v)
        induced = np.sqrt(thrust * ia[j] + 0.25 * v * v)
        return v, thrust, induced, thrust * (induced + 0.5 * v) * ie[j]

    live = np.arange(mass.size)
    dm = k * power(mass, live)[3]
    solved = np.full(mass.size, np.nan)
    d_live = dm
    with np.errstate(all="ignore"):
        for _ in range(MAX_ITER):
            m_live = mass[live]
            M = m_live + d_live
            v, thrust, induced, p = power(M, live)
            resid = k[live] * p - d_live
            finite = np.isfinite(resid)
            done = finite & (np.abs(resid) <= RTOL * np.maximum(d_live, 1e-300))
            solved[live[done]] = d_live[done]
            d_thrust = gg[live] + 0.5 * cg[live] / v
            d_induced = (d_thrust * ia[live] + 0.25 * two_q0[live]) / (2.0 * induced)
            slope = k[live] * (d_thrust * (induced + 0.5 * v)
                               + thrust * (d_induced + 0.25 * v / M)) * ie[live] - 1.0
            step = ~done & finite & (slope < 0.0) & (d_live <= 1e6 * m_live)
            live, d_live = live[step], (d_live - resid / slope)[step]
            if live.size == 0:
                break
        total = mass + solved
        speed = eq.takeoff_speed(total, area, lift, rho, g)
        thrust = eq.climb_thrust(total, speed, lift, drag, climb, g)
        p_ob = eq.onboard_power(thrust, speed, disc, eff, rho)
        p_g = eq.ground_power(total, speed, area, drag, x["rail_length_m"],
                              x["viscous_friction_kg_s"], rho)
        p_m = eq.mechanical_power(area, lift, drag, x["wind_speed_ms"], rho)
        return dict(
            wing_area_m2=area, chord_m=chord, mass_kg=mass, added_mass_kg=solved,
            total_mass_kg=total, takeoff_speed_ms=speed,
            takeoff_speed_no_dm_ms=eq.takeoff_speed(mass, area, lift, rho, g),
            ground_power_W=p_g, onboard_power_W=p_ob, thrust_N=thrust,
            ground_area_m2=eq.ground_area(x["rail_length_m"], d), mech_power_W=p_m,
            ground_power_frac=p_g / p_m, onboard_power_frac=p_ob / p_m,
            feasible=np.isfinite(solved),
        )


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def main():
    cpus = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []
    two = min(2, numba.config.NUMBA_NUM_THREADS)

    def one_core():
        numba.set_num_threads(1)
        if cpus:
            os.sched_setaffinity(0, {cpus[0]})

    def two_threads():
        numba.set_num_threads(two)
        if cpus:
            os.sched_setaffinity(0, set(cpus))

    wl = np.linspace(2.0, 25.0, N)
    span = np.linspace(1.0, 30.0, N)
    inputs = replace(SizingInputs(), wing_loading_kg_m2=wl[:, None], wingspan_m=span[None, :])
    for setup in (one_core, two_threads):  # warm-up: both kernels compiled or loaded
        setup()
        size(inputs)
    times = {one_core: [], two_threads: []}
    for _ in range(RUNS):  # interleaved, so that both see the same background load
        for setup in (one_core, two_threads):
            setup()
            seconds, result = timed(lambda: size(inputs))
            times[setup].append(seconds)
    seconds, seconds2 = statistics.median(times[one_core]), statistics.median(times[two_threads])

    one_core()
    numpy_times = []
    for _ in range(NUMPY_RUNS):
        numpy_seconds, reference = timed(lambda: numpy_size(inputs))
        numpy_times.append(numpy_seconds)
    numpy_seconds = statistics.median(numpy_times)
    # the two must agree, or the comparison is meaningless
    assert np.array_equal(reference["feasible"], result.feasible.ravel())
    for name, values in reference.items():
        np.testing.assert_allclose(getattr(result, name).ravel(), values, rtol=1e-12)

    rng = np.random.default_rng(0)
    idx = rng.integers(0, N, size=(SAMPLE, 2))
    t0 = time.perf_counter()
    for i, j in idx:
        dm, _, _ = scalar_design(span[j], wl[i], SizingInputs())
    scalar_seconds_per_design = (time.perf_counter() - t0) / SAMPLE
    i, j = idx[-1]
    assert abs(dm - result.added_mass_kg[i, j]) <= 1e-8 * dm
    two_threads()

    designs = N * N
    print(json.dumps({
        "benchmark": "sizing_grid",
        "designs": designs,
        "seconds": round(seconds, 4),
        "designs_per_second": round(designs / seconds),
        "two_thread_seconds": round(seconds2, 4),
        "threads": two,
        "speedup_two_over_one": round(seconds / seconds2, 2),
        "numpy_loop_seconds": round(numpy_seconds, 3),
        "speedup_vs_numpy_loop": round(numpy_seconds / seconds, 1),
        "speedup_vs_numpy_loop_two_threads": round(numpy_seconds / seconds2, 1),
        "feasible_fraction": float(result.feasible.mean()),
        "scalar_loop_seconds_per_design": scalar_seconds_per_design,
        "speedup_vs_scalar_loop": round(scalar_seconds_per_design * designs / seconds, 1),
        "target_seconds": 0.1,
        "threading_layer": numba.threading_layer(),
        "load_average_1min": round(os.getloadavg()[0], 2),
    }))


if __name__ == "__main__":
    main()
