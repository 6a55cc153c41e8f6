"""Benchmark: Sobol' indices of the sizing, Saltelli's sample with N = 2^14 rows over 10
uncertain inputs (second order included: N (2 D + 2) = 360,448 designs) and the indices of the
five outputs (P_g, P_ob, dm, A_g, v*) with their 100-resample bootstrap intervals.

Prints one JSON line: designs, ``seconds`` (median of 5 runs of the whole
``sizing_sensitivity`` call: sampling, sizing and estimators; the first, compiling, run
excluded), its parts on the last run, and SALib's own ``sobol.analyze`` on one output of the
same sample for comparison. Target (issue 26): under 2 s on this machine.
"""

import json
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from sizing import SizingInputs, size  # noqa: E402
from sizing.sensitivity import (  # noqa: E402
    DEFAULT_UNCERTAIN,
    Uncertain,
    designs_at,
    sample,
    sizing_sensitivity,
)

ROWS = 2 ** 14
UNCERTAIN = (*DEFAULT_UNCERTAIN,
             Uncertain("lift_coefficient", 0.8, 1.2), Uncertain("climb_rate_ms", 0.5, 1.5),
             Uncertain("air_density_kg_m3", 1.1, 1.25), Uncertain("rail_length_m", 10.0, 14.0),
             Uncertain("target_height_m", 50.0, 150.0))


def main() -> None:
    sizing_sensitivity(SizingInputs(), UNCERTAIN, rows=64)          # compile and warm up
    times = []
    for _ in range(5):
        start = time.perf_counter()
        res = sizing_sensitivity(SizingInputs(), UNCERTAIN, rows=ROWS, seed=1)
        times.append(time.perf_counter() - start)
    start = time.perf_counter()
    s = sample(len(UNCERTAIN), ROWS, 1, True)
    points = s.stacked()
    sampled = time.perf_counter() - start
    start = time.perf_counter()
    values = size(designs_at(SizingInputs(), UNCERTAIN, points)).as_dict()
    sized = time.perf_counter() - start
    from SALib.analyze import sobol

    problem = {"num_vars": len(UNCERTAIN), "names": [u.name for u in UNCERTAIN],
               "bounds": [[0, 1]] * len(UNCERTAIN)}
    start = time.perf_counter()
    sobol.analyze(problem, np.asarray(values["ground_power_W"]).reshape(-1), seed=1)
    salib = time.perf_counter() - start
    print(json.dumps({
        "benchmark": "sizing_sensitivity", "inputs": len(UNCERTAIN), "rows": ROWS,
        "designs": res.designs_sized, "outputs": len(res.results),
        "seconds": round(statistics.median(times), 3),
        "seconds_all_runs": [round(t, 3) for t in times],
        "sample_seconds": round(sampled, 3), "size_seconds": round(sized, 3),
        "salib_analyze_one_output_seconds": round(salib, 2),
        "target_seconds": 2.0, "load_average_1min": round(os.getloadavg()[0], 2),
    }))


if __name__ == "__main__":
    main()
