"""Speed of a sized design's simulation, and how many random designs take off: one JSON line.

* ``takeoff_real_time_factor``: simulated seconds per wall second of the take-off and 60 s of
  climb-out of Table 20.1's aircraft 2 (10 m, 15 kg/m2, L = 12 m), plant sizing and controller
  design included, median of several runs after a warm-up (compilation excluded), one core.
* ``cycle_real_time_factor``: the same for its full cycle (best controller, 4 m/s, uniform
  gusts), the cycle's design cached and one log row per 100 ms, as in a campaign.
* ``cli_seconds``: wall time of ``python -m simulation takeoff --design FILE`` in a fresh
  process with numba's cache in place (import, sizing, plant, design, 30 s flown, JSON out).
* ``random_designs``: take-offs (8 s) of designs drawn uniformly from span 1-20 m, wing
  loading 3-20 kg/m2 and L 6-18 m (infeasible sizings redrawn), with a fresh seed each run;
  ``takeoff_ok`` counts those that lift off at v* (3 %) after L (5 %).
"""

from __future__ import annotations

import dataclasses
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]
_ROOT = os.path.dirname(_HERE)
sys.path.insert(0, _ROOT)

RUNS = 5
RANDOM_DESIGNS = 40


def _row(**inputs):
    from sizing import SizingInputs, sweep

    return sweep(SizingInputs(**inputs)).iloc[0].to_dict()


def main() -> None:
    import numpy as np

    from simulation.cycle import run_flight
    from simulation.plant.scaling import plant_for_design
    from simulation.run import run_takeoff

    row = _row(wingspan_m=10.0, viscous_friction_kg_s=0.3)

    def takeoff(duration):
        sized = plant_for_design(row)
        return run_takeoff(plant=sized.plant, airframe=sized.airframe,
                           settings=sized.run_settings, duration_s=duration)

    takeoff(1.0)
    walls = []
    for _ in range(RUNS):
        t0 = time.perf_counter()
        res = takeoff(60.0)
        walls.append(time.perf_counter() - t0)
    takeoff_rtf = 60.0 / statistics.median(walls)

    sized = plant_for_design(row)
    logged = dataclasses.replace(sized.run_settings, log_every=50)

    def cycle(seed):
        return run_flight("design", 4.0, seed, "scheduled+go-around", plant=sized.plant,
                          airframe=sized.airframe, settings=logged, cycle=sized.cycle_settings)

    cycle(0)
    ratios, outcomes = [], []
    for seed in range(1, RUNS + 1):
        t0 = time.perf_counter()
        r = cycle(seed)
        ratios.append(r.metrics["flight_time_s"] / (time.perf_counter() - t0))
        outcomes.append(r.outcome.value)

    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as fh:
        json.dump([row], fh)
    env = dict(os.environ, OMP_NUM_THREADS="1", NUMBA_NUM_THREADS="1")
    cli = [sys.executable, "-m", "simulation", "takeoff", "--design", fh.name, "--format",
           "json"]
    subprocess.run(cli, env=env, cwd=_ROOT, capture_output=True, check=True)  # cache in place
    cli_walls = []
    for _ in range(3):
        t0 = time.perf_counter()
        subprocess.run(cli, env=env, cwd=_ROOT, capture_output=True, check=True)
        cli_walls.append(time.perf_counter() - t0)
    os.unlink(fh.name)

    rng = np.random.default_rng()
    ok, flown, failures = 0, 0, []
    while flown < RANDOM_DESIGNS:
        r = _row(wingspan_m=rng.uniform(1, 20), wing_loading_kg_m2=rng.uniform(3, 20),
                 rail_length_m=rng.uniform(6, 18))
        if not r["feasible"]:
            continue
        s = plant_for_design(r)
        t = run_takeoff(plant=s.plant, airframe=s.airframe, settings=s.run_settings,
                        duration_s=8.0)
        m = t.metrics
        good = (t.outcome.value == "ok"
                and abs(m["liftoff_speed_ms"] / r["takeoff_speed_ms"] - 1) <= 0.03
                and abs(m["liftoff_distance_m"] / r["rail_length_m"] - 1) <= 0.05)
        ok += int(good)
        flown += 1
        if not good:
            failures.append({k: round(float(r[k]), 3) for k in ("wingspan_m", "wing_loading_kg_m2",
                                                         "rail_length_m")})
    print(json.dumps({
        "benchmark": "simulation.designs",
        "design": "Table 20.1 aircraft 2 (10 m, 15 kg/m2, L 12 m)",
        "takeoff_real_time_factor": round(takeoff_rtf, 1),
        "takeoff_outcome": res.outcome.value,
        "cycle_real_time_factor": round(statistics.median(ratios), 1),
        "cycle_outcomes": outcomes,
        "cli_seconds": round(statistics.median(cli_walls), 2),
        "random_designs": flown, "takeoff_ok": ok, "failures": failures,
    }))


if __name__ == "__main__":
    main()
