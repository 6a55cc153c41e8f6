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
import math
import sys
import time

import numpy as np


def _range(text: str) -> list[float]:
    if ":" in text:
        lo, hi, step = (float(v) for v in text.split(":"))
        return [float(v) for v in np.arange(lo, hi + 1e-9, step)]
    return [float(v) for v in text.split(",")]


def _designs(args):
    """The designs flown: the grid of spans and wing loadings, or random ones."""
    if not args.random:
        for span in args.spans:
            for wl in args.wing_loadings:
                yield {"wingspan": span, "wing_loading": wl, "rail_length": args.rail_length,
                       "aspect_ratio": args.aspect_ratio,
                       "viscous_friction": args.viscous_friction}
        return
    rng = np.random.default_rng(args.design_seed)
    for _ in range(args.random):
        yield {"wingspan": round(float(rng.uniform(1.0, 20.0)), 2),
               "wing_loading": round(float(rng.uniform(2.0, 25.0)), 2),
               "rail_length": round(float(rng.uniform(6.0, 18.0)), 2),
               "aspect_ratio": round(float(rng.uniform(6.0, 14.0)), 2),
               "viscous_friction": round(float(rng.uniform(0.1, 1.0)), 3)}


def _extra(inputs: dict, args) -> str:
    if not args.random:
        return ""
    return (f" L {inputs['rail_length']:5.2f} m AR {inputs['aspect_ratio']:5.2f} "
            f"c_v {inputs['viscous_friction']:.3f}")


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
    ap.add_argument("--random", type=int, default=0, metavar="N",
                    help="N random designs instead of the grid: span 1-20 m, wing loading "
                         "2-25 kg/m2, L 6-18 m, aspect ratio 6-14, c_v 0.1-1 kg/s (uniform)")
    ap.add_argument("--design-seed", type=int, default=1, help="the random designs' seed")
    ap.add_argument("--no-budget", action="store_true",
                    help="fly the designs the circuit's budget or the wind limit refuses too "
                         "(ScalingRules.circuit_height_loss_altitudes = 0, max_wind_fraction "
                         "= 10)")
    ap.add_argument("--within-limit", action="store_true",
                    help="fly a design the wind limit refuses a wind at its limit instead "
                         "(rounded down to 0.1 m/s; listed), rather than refusing it whole")
    args = ap.parse_args()

    from simulation.campaign import campaign_tasks, run_campaign
    from simulation.errors import SimulationParameterError
    from simulation.plant.scaling import DesignInputs, ScalingRules, plant_for_design
    from studies.design_flight import DesignParamError, size_design

    for inputs in _designs(args):
        name = f"{inputs['wingspan']:5.2f} m {inputs['wing_loading']:5.1f} kg/m2" \
            + _extra(inputs, args)
        try:
            row = size_design(inputs)
        except DesignParamError as err:
            print(f"{name}  infeasible: {err}", flush=True)
            continue
        design = DesignInputs.from_mapping(row)
        winds = args.winds
        try:
            sized = plant_for_design(design)
            if args.within_limit:
                at_limit = math.floor(10.0 * sized.max_wind_ms) / 10.0
                winds = sorted({w if w <= sized.max_wind_ms else at_limit for w in args.winds})
                if winds != sorted(args.winds):
                    print(f"{name}  flown at {winds} m/s: the wind limit is "
                          f"{sized.max_wind_ms:.3g} m/s", flush=True)
            sized.check_winds(winds)
        except (SimulationParameterError, ArithmeticError) as err:
            print(f"{name}  refused: {err}", flush=True)
            if not args.no_budget:
                continue
            design = (design, ScalingRules(circuit_height_loss_altitudes=0.0,
                                           max_wind_fraction=10.0))
        t0 = time.perf_counter()
        tasks = campaign_tasks(["design"], winds, args.flights, args.seed,
                               "scheduled+go-around", "uniform", design=design)
        flights = run_campaign(tasks, workers=args.workers).flights
        counts = collections.Counter(flights["outcome"])
        share = counts["landed"] / len(flights)
        print(f"{name}  landed {counts['landed']:3d}/{len(flights)} ({100 * share:5.1f} %)  "
              f"{dict(counts)}  [{time.perf_counter() - t0:.0f} s]", flush=True)

if __name__ == "__main__":
    sys.exit(main())
