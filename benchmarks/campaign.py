"""Speed of the Monte Carlo landing campaign of Table 20.3: one JSON line.

The full campaign, 2 aircraft x 4 winds (0, 2, 4, 6 m/s) x 50 flights = 400 full cycles
(take-off, pattern, landing) in the chapter's uniform random wind, on ``WORKERS`` processes
(the project's machine has two cores; target under 120 s).

``flights_per_second``, ``total_seconds`` (the campaign's wall time, process start-up
included); ``single_flight_real_time_factor``: simulated seconds per wall second of one full
cycle of the heavy aircraft in this process (median of 5 after a warm-up, one core);
``outcomes``: the counts, so a speed figure is never read without knowing what was flown.
"""

from __future__ import annotations

import json
import os
import statistics
import sys
import time

# this file is named like the package: keep its own folder off the import path
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]

WORKERS = int(os.environ.get("CAMPAIGN_WORKERS", "2"))
CONTROLLER = os.environ.get("CAMPAIGN_CONTROLLER", "chapter")
MASTER_SEED = int(os.environ.get("CAMPAIGN_SEED", "2024"))


def _single_flight_rtf() -> float:
    from simulation.cycle import run_flight
    from simulation.settings import RunSettings

    settings = RunSettings(log_every=50)
    run_flight("heavy", 4.0, 1, CONTROLLER, settings=settings)  # warm-up (numba cache load)
    rtfs = []
    for seed in range(5):
        t0 = time.perf_counter()
        res = run_flight("heavy", 4.0, seed, CONTROLLER, settings=settings)
        rtfs.append(res.metrics["flight_time_s"] / (time.perf_counter() - t0))
    return statistics.median(rtfs)


def main() -> None:
    from simulation.campaign import campaign_tasks, run_campaign

    rtf = _single_flight_rtf()
    tasks = campaign_tasks(["light", "heavy"], [0.0, 2.0, 4.0, 6.0], 50, MASTER_SEED, CONTROLLER)
    t0 = time.perf_counter()
    res = run_campaign(tasks, workers=WORKERS)
    total = time.perf_counter() - t0
    print(json.dumps({
        "flights": len(res.flights),
        "workers": WORKERS,
        "controller": CONTROLLER,
        "total_seconds": round(total, 2),
        "flights_per_second": round(len(res.flights) / total, 2),
        "single_flight_real_time_factor": round(rtf, 1),
        "simulated_seconds": round(float(res.flights["flight_time_s"].sum()), 1),
        "outcomes": {k: int(v) for k, v in res.flights["outcome"].value_counts().items()},
    }))


if __name__ == "__main__":
    main()
