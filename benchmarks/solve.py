"""Inverse sizing at scale (``sizing.solve``): one JSON line.

For each free input (wing loading, wingspan, rail length): a 1000 x 1000 grid of the two
others (1e6 points) under three budgets (P_g <= 30 kW, P_ob <= 10 kW, A_g <= 500 m2), solved for
the largest value (the smallest rail length), median wall seconds of several runs after a
warm-up (compilation excluded). ``solve_*``: the solved values and what limits them (the roots,
and the sizing at the solved designs that checks every budget holds); ``with_table_*``: the
whole call returning the DataFrame of every input and sizing output at the solved designs
(``sizing solve``'s CSV). ``one_thread``/``two_threads``: numba's threads (the wing-loading
kernel and the sizing run in parallel; the closed forms are numpy). Target (issue 14): the
solve of 1e6 points under 1 s.
"""

import json
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import numba  # noqa: E402

from sizing.solve import solve  # noqa: E402

RUNS = 5
BUDGETS = {"max_ground_power": 3e4, "max_onboard_power": 1e4, "max_ground_area": 500.0}
GRIDS = {
    "wing-loading": ("max", {"wingspan_m": np.linspace(1, 30, 1000),
                             "rail_length_m": np.linspace(3, 40, 1000)}),
    "wingspan": ("max", {"wing_loading_kg_m2": np.linspace(2, 25, 1000),
                         "rail_length_m": np.linspace(3, 40, 1000)}),
    "rail-length": ("min", {"wingspan_m": np.linspace(1, 30, 1000),
                            "wing_loading_kg_m2": np.linspace(2, 25, 1000)}),
}


def _median(free: str, table: bool) -> tuple[float, dict]:
    direction, axes = GRIDS[free]
    solve(None, free, direction, BUDGETS, **{k: v[:3] for k, v in axes.items()})  # warm-up
    walls, out = [], None
    for _ in range(RUNS):
        t0 = time.perf_counter()
        out = solve(None, free, direction, BUDGETS, table=table, **axes)
        walls.append(time.perf_counter() - t0)
    if not table:
        return statistics.median(walls), {}
    counts = {str(k): int(v) for k, v in out["limited_by"].value_counts().items() if v}
    return statistics.median(walls), counts


def main() -> None:
    out = {"benchmark": "sizing.solve", "points": 1_000_000, "budgets": BUDGETS,
           "cores": os.cpu_count()}
    threads = numba.config.NUMBA_NUM_THREADS
    for free in GRIDS:
        numba.set_num_threads(1)
        one, _ = _median(free, table=False)
        one_table, counts = _median(free, table=True)
        numba.set_num_threads(min(2, threads))
        two, _ = _median(free, table=False)
        two_table, _ = _median(free, table=True)
        out[free] = {"solve_one_thread_s": round(one, 3), "solve_two_threads_s": round(two, 3),
                     "with_table_one_thread_s": round(one_table, 3),
                     "with_table_two_threads_s": round(two_table, 3),
                     "speed_up": round(one / two, 2), "limited_by": counts}
    print(json.dumps(out))


if __name__ == "__main__":
    main()
