"""Speed of the take-off simulation: one JSON line.

``real_time_factor``: simulated seconds per wall second of ``run_takeoff`` (heavy aircraft,
take-off and 60 s of climb-out, controller design included), median of several runs in this
process after a warm-up call (compilation excluded), on one core.
``compile_seconds``: wall time of the first ``run_takeoff`` in a fresh process with numba's
on-disk cache in place (the usual case: ``cache=True`` kernels are compiled once per machine);
``compile_seconds_cold``: the same in a fresh process with an empty cache directory (a full
compile of every kernel).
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
    }))  # fmt: skip


if __name__ == "__main__":
    main()
