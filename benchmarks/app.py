"""Benchmark: server time of the sizing pages' callbacks on a 200 x 200 design-space grid.

Calls the plain functions behind the callbacks (the same ones the Dash callbacks wrap) and
includes the JSON encoding of their figures, as Dash sends them. Prints one JSON line: the
median and worst of several runs per callback, in milliseconds. Target (issue 6): 150 ms each.
Pinned to one core, like the sizing benchmark.
"""

import json
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import plotly.io as pio  # noqa: E402

from pages._design_space_core import design_space_frame, lines_figure, parse_controls  # noqa: E402
from pages._forms import DEFAULT_TEXTS  # noqa: E402

RUNS = 9
TARGET_MS = 150.0
GRID = {"nx": "200", "ny": "200"}


def timed(fn):
    fn()  # warm-up
    times = []
    for _ in range(RUNS):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return {"median_ms": round(statistics.median(times), 1), "max_ms": round(max(times), 1)}


def main():
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    # the callbacks' bodies, without Dash's registration (page modules register themselves)
    from web.app import create_app

    create_app()
    design_space = sys.modules["pages.design_space"]
    sizing = sys.modules["pages.sizing"]

    def map_callback(values):
        out = design_space.update_view(values, initial=False)
        return [pio.to_json(o) if hasattr(o, "to_plotly_json") else o for o in out]

    def lines_callback(values):
        fig = design_space.update_lines_view(values, initial=False)[0]
        return pio.to_json(fig)

    def sizing_callback():
        out = sizing.update_view(DEFAULT_TEXTS, "expanded", initial=False)
        return pio.to_json(out[3])

    infeasible = {**GRID, "battery_energy_density_Wh_kg": "3"}
    results = {
        "design_space_map_200x200": timed(lambda: map_callback(GRID)),
        "design_space_map_200x200_contour": timed(lambda: map_callback({**GRID,
                                                                       "kind": "contour"})),
        "design_space_map_200x200_infeasible": timed(lambda: map_callback(infeasible)),
        "design_space_fig204_lines": timed(lambda: lines_callback(GRID)),
        "design_space_csv_200x200": timed(
            lambda: design_space_frame(parse_controls(GRID)).to_csv(index=False)),
        "design_space_link": timed(lambda: design_space.link_view(GRID)),
        "sizing_results": timed(sizing_callback),
        "sizing_table201": timed(lambda: [pio.to_json(o) if hasattr(o, "to_plotly_json") else o
                                          for o in sizing.update_table201("expanded")]),
    }
    lines = lines_figure(GRID)[1]
    assert lines is not None
    worst = max(r["median_ms"] for k, r in results.items() if not k.endswith("csv_200x200"))
    print(json.dumps({
        "benchmark": "app_callbacks", "runs": RUNS, "callbacks": results,
        "worst_median_ms": worst, "target_ms": TARGET_MS, "within_target": worst <= TARGET_MS,
    }))


if __name__ == "__main__":
    main()
