"""Command line: ``python -m simulation takeoff --aircraft heavy|light [--wind SPEED]
[--duration S] [--format text|json] [--csv FILE]``.

Bad arguments print one line on stderr naming the argument and what is allowed, exit status 2.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import NoReturn

from simulation.errors import SimulationParameterError

AIRCRAFT = ("heavy", "light")
JSON_KEYS = (
    "liftoff_distance_m", "liftoff_speed_ms", "liftoff_time_s", "slide_travel_m",
    "peak_slide_power_W", "peak_slide_power_accelerating_W", "peak_slide_torque_Nm",
    "peak_onboard_power_W", "final_onboard_power_W",
    "peak_winch_power_W", "max_tension_N", "mean_tension_after_liftoff_N", "climb_rate_ms",
    "final_altitude_m", "final_airspeed_ms",
)  # fmt: skip


class UsageError(Exception):
    """A command-line argument the parser rejected."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, no usage dump, exit 2
        raise UsageError(message)


def _speed(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number in m/s, got {text!r}") from None
    if not (math.isfinite(v) and 0.0 <= v <= 20.0):
        raise argparse.ArgumentTypeError(f"must be within [0, 20] m/s, got {text!r}")
    return v


def _duration(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number of seconds, got {text!r}") from None
    if not (math.isfinite(v) and 0.05 <= v <= 600.0):
        raise argparse.ArgumentTypeError(f"must be within [0.05, 600] s, got {text!r}")
    return v


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m simulation", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    tk = sub.add_parser("takeoff", help="simulate the linear take-off and the climb-out")
    tk.add_argument("--aircraft", choices=AIRCRAFT, default="heavy",
                    help="preset of Table 20.2 (default heavy)")  # fmt: skip
    tk.add_argument("--wind", type=_speed, default=0.0, metavar="SPEED",
                    help="wind along the rails against the take-off, m/s in [0, 20]")  # fmt: skip
    tk.add_argument("--duration", type=_duration, default=30.0, metavar="S",
                    help="simulated time, s in [0.05, 600] (default 30)")  # fmt: skip
    tk.add_argument("--format", choices=("text", "json"), default="text")
    tk.add_argument("--csv", metavar="FILE", help="write the time series to FILE")
    return parser


def _report(args: argparse.Namespace) -> dict:
    from simulation.analytic import takeoff_comparison
    from simulation.plant.presets import plant_preset
    from simulation.run import run_takeoff

    result = run_takeoff(args.aircraft, wind_ms=args.wind, duration_s=args.duration)
    if args.csv:
        result.timeseries.to_csv(args.csv)
    out = {"aircraft": args.aircraft, "wind_ms": args.wind, "duration_s": args.duration}
    out.update({k: result.metrics[k] for k in JSON_KEYS})
    out["outcome"] = result.outcome.value
    out.update(takeoff_comparison(result.metrics, plant_preset(args.aircraft)))
    out["invariants"] = result.invariants.as_dict()
    out["events"] = [e.as_dict() for e in result.events]
    return out


def _clean(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_clean(x) for x in v]
    if hasattr(v, "item"):
        return _clean(v.item())
    return v


def main(argv: list[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
        report = _clean(_report(args))
    except UsageError as exc:
        print(f"python -m simulation: error: {exc}", file=sys.stderr)
        return 2
    except SimulationParameterError as exc:
        print(f"python -m simulation: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"python -m simulation: error: argument --csv: cannot write: {exc}", file=sys.stderr)
        return 2
    if args.format == "json":
        print(json.dumps(report, indent=2))
    else:
        for k, v in report.items():
            if k == "events":
                for e in v:
                    print(f"event {e['kind']} at {e['t_s']:.4f} s")
            elif k == "invariants":
                for ik, iv in v.items():
                    print(f"invariant {ik}: {iv}")
            else:
                print(f"{k}: {v:.4g}" if isinstance(v, float) else f"{k}: {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
