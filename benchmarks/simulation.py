"""Speed of the take-off simulation: one JSON line.

``real_time_factor``: simulated seconds per wall second of ``run_takeoff`` (heavy aircraft,
take-off and 60 s of climb-out, controller design included), median of several runs in this
process after a warm-up call (compilation excluded), on one core.
``compile_seconds``: wall time of the first ``run_takeoff`` in a fresh process with numba's
on-disk cache in place (the usual case: ``cache=True`` kernels are compiled once per machine);
``compile_seconds_cold``: the same in a fresh process with an empty cache directory (a full
compile of every kernel).
``cycle``: per preset (light, heavy), the full cycle as a campaign flies it
(:func:`simulation.campaign.flight_row`: best controller ``scheduled+go-around``, 4 m/s, uniform
gusts, seed ``CYCLE_SEED``, the design cached, one log row per 100 ms):
``real_time_factor`` (simulated flight time / wall time, median of ``CYCLE_RUNS`` runs after a
warm-up), ``kernel_share`` (the fraction of the wall time spent in the compiled kernel
``advance``, the rest is the 25 Hz high level in Python and the run's set-up and result) and
``kernel_real_time_factor`` (the flight time over the kernel's time alone, the bound a free
high level would give), on one core.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

# this file is named like the package: keep its own folder off the import path
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]
_ROOT = os.path.dirname(_HERE)

DURATION_S = 60.0
RUNS = 7
CYCLE_RUNS = 7
CYCLE_SEED = 0
CYCLE_WIND_MS = 4.0

# one core for the in-process runs too (set before numba is imported)
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("NUMBA_NUM_THREADS", "1")

_FIRST_CALL = (
    "import time; t0 = time.perf_counter(); "
    "from simulation.run import run_takeoff; run_takeoff('heavy', duration_s=1.0); "
    "print(time.perf_counter() - t0)"
)


def _fresh_process(env: dict[str, str]) -> float:
    out = subprocess.run(
        [sys.executable, "-c", _FIRST_CALL], env=env, capture_output=True, text=True, check=True,
        cwd=_ROOT,
    )
    return float(out.stdout.strip().splitlines()[-1])


def _cycle_speed(aircraft: str) -> dict:
    """Real-time factor of a preset's full cycle and the compiled kernel's share of it."""
    from simulation.campaign import flight_row
    from simulation.plant import hybrid as H

    kernel = H.advance
    spent = [0.0]

    def timed_kernel(*args):
        t0 = time.perf_counter()
        out = kernel(*args)
        spent[0] += time.perf_counter() - t0
        return out

    def fly() -> dict:
        return flight_row(aircraft, CYCLE_WIND_MS, CYCLE_SEED, "scheduled+go-around")

    def wall_of_flight() -> tuple[float, dict]:
        t0 = time.perf_counter()
        row = fly()
        return time.perf_counter() - t0, row

    fly()  # compilation and the cycle's design, once per process
    ratios, shares, kernel_ratios = [], [], []
    for _ in range(CYCLE_RUNS):
        wall, row = wall_of_flight()
        ratios.append(row["flight_time_s"] / wall)
        # the kernel's share from a second, timed flight (the timer's own cost kept out of
        # the real-time factor); KernelRun calls the kernel through the module
        spent[0] = 0.0
        H.advance = timed_kernel
        try:
            wall, _ = wall_of_flight()
        finally:
            H.advance = kernel
        shares.append(spent[0] / wall)
        kernel_ratios.append(row["flight_time_s"] / spent[0])
    return {"flight_time_s": round(row["flight_time_s"], 2), "outcome": row["outcome"],
            "real_time_factor": round(statistics.median(ratios), 1),
            "kernel_share": round(statistics.median(shares), 3),
            "kernel_real_time_factor": round(statistics.median(kernel_ratios), 1)}


def main() -> None:
    env = dict(os.environ, OMP_NUM_THREADS="1", NUMBA_NUM_THREADS="1")
    with tempfile.TemporaryDirectory() as cache:
        cold = _fresh_process(dict(env, NUMBA_CACHE_DIR=cache))
    warm = _fresh_process(env)  # populates / reads the default cache
    warm = _fresh_process(env)

    from simulation.run import run_takeoff

    run_takeoff("heavy", duration_s=1.0)
    walls = []
    for _ in range(RUNS):
        t0 = time.perf_counter()
        result = run_takeoff("heavy", duration_s=DURATION_S)
        walls.append(time.perf_counter() - t0)
    wall = statistics.median(walls)
    cycle = {name: _cycle_speed(name) for name in ("light", "heavy")}
    print(json.dumps({
        "benchmark": "simulation.takeoff_climbout",
        "aircraft": "heavy",
        "simulated_s": DURATION_S,
        "dt_s": result.settings["dt_s"],
        "runs": RUNS,
        "median_wall_s": round(wall, 4),
        "real_time_factor": round(DURATION_S / wall, 1),
        "compile_seconds": round(warm, 3),
        "compile_seconds_cold": round(cold, 3),
        "outcome": result.outcome.value,
        "cycle": {"controller": "scheduled+go-around", "wind_ms": CYCLE_WIND_MS,
                  "seed": CYCLE_SEED, "runs": CYCLE_RUNS, **cycle},
    }))


if __name__ == "__main__":
    main()
