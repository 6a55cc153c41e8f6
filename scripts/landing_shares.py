"""Landing shares of sized designs: each design's full cycles at the given winds, as a campaign.

    .venv/bin/python scripts/landing_shares.py --spans 1.6 --wing-loadings 2:24:2 \\
        --viscous-friction 0.1 --winds 0,6 --flights 10 --seed 2024

Prints one line per design: span, wing loading, the share landed and each outcome's count, or
the reason a design cannot be flown (refused before a flight). Runs in any checkout (the
design is sized by ``studies.design_flight.size_design`` and flown by
``simulation.campaign``), so two checkouts can be compared on the same seeds.
"""

from __future__ import annotations

import argparse
import collections
import sys
import time

import numpy as np


def _range(text: str) -> list[float]:
    if ":" in text:
        lo, hi, step = (float(v) for v in text.split(":"))
        return [float(v) for v in np.arange(lo, hi + 1e-9, step)]
    return [float(v) for v in text.split(",")]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spans", type=_range, default=[1.6])
    ap.add_argument("--wing-loadings", type=_range, default=_range("2:24:2"))
    ap.add_argument("--viscous-friction", type=float, default=0.1)
    ap.add_argument("--rail-length", type=float, default=12.0)
    ap.add_argument("--aspect-ratio", type=float, default=10.0)
    ap.add_argument("--winds", type=_range, default=[0.0, 6.0])
    ap.add_argument("--flights", type=int, default=10)
    ap.add_argument("--seed", type=int, default=2024)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()

    from simulation.campaign import campaign_tasks, run_campaign
    from simulation.errors import SimulationParameterError
    from simulation.plant.scaling import DesignInputs, plant_for_design
    from studies.design_flight import DesignParamError, size_design

    for span in args.spans:
        for wl in args.wing_loadings:
            inputs = {"wingspan": span, "wing_loading": wl, "rail_length": args.rail_length,
                      "aspect_ratio": args.aspect_ratio,
                      "viscous_friction": args.viscous_friction}
            try:
                row = size_design(inputs)
            except DesignParamError as err:
                print(f"{span:5.2f} m {wl:5.1f} kg/m2  infeasible: {err}", flush=True)
                continue
            design = DesignInputs.from_mapping(row)
            try:
                plant_for_design(design)
            except (SimulationParameterError, ArithmeticError) as err:
                print(f"{span:5.2f} m {wl:5.1f} kg/m2  refused: {err}", flush=True)
                continue
            t0 = time.perf_counter()
            tasks = campaign_tasks(["design"], args.winds, args.flights, args.seed,
                                   "scheduled+go-around", "uniform", design=design)
            flights = run_campaign(tasks, workers=args.workers).flights
            counts = collections.Counter(flights["outcome"])
            share = counts["landed"] / len(flights)
            print(f"{span:5.2f} m {wl:5.1f} kg/m2  landed {counts['landed']:3d}/{len(flights)} "
                  f"({100 * share:5.1f} %)  {dict(counts)}  [{time.perf_counter() - t0:.0f} s]",
                  flush=True)


if __name__ == "__main__":
    sys.exit(main())
