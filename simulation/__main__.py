"""Command line of the simulation.

* ``python -m simulation takeoff --aircraft heavy|light [--wind SPEED] [--duration S]
  [--format text|json] [--csv FILE]``: the take-off and climb-out;
* every command also takes ``--design FILE`` (a sized design: the JSON that
  ``python -m sizing sweep ... --format json`` prints for one design, ``-`` for stdin) instead
  of ``--aircraft``; ``takeoff`` and ``run`` take ``--ground-station
  table-20.2|chapter-calibrated`` for the presets;
* ``python -m simulation run --aircraft heavy|light [--wind SPEED] [--seed N]
  [--controller chapter|scheduled|scheduled+go-around] [--disturbance uniform|dryden|none]
  [--gust-period S] [--gust-amplitude F] [--turbulence LEVEL|W20] [--format text|json]
  [--csv FILE]``: one full cycle (take-off, pattern,
  landing);
* ``python -m simulation campaign --aircraft light,heavy --wind 0,2,4,6 --flights 50 --seed S
  [--workers N] [--controller ...] [--disturbance uniform|dryden|none] [--gust-period S]
  [--gust-amplitude F] [--turbulence LIST] [--threshold P] [--format text|json|csv]
  [-o FILE]``: the Monte Carlo landing campaign of Table 20.3, with a progress bar on stderr;
  several Dryden intensities (``--turbulence light,moderate,severe`` or W20 values in m/s)
  add the landing envelope: each outcome's share against W20 and where the landed share
  falls below ``--threshold``;
* ``python -m simulation export --aircraft heavy|light | --design FILE [--format jsbsim]
  -o DIR``: the aircraft as a JSBSim aircraft folder DIR (``DIR/<name of DIR>.xml``, a README.md
  of what is and is not modelled, the flat planet; :mod:`simulation.export_jsbsim`).

Bad arguments print one line on stderr naming the argument and what is allowed, exit status 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from typing import NoReturn

from simulation.design_file import DesignFileError, read_design_json
from simulation.errors import SimulationParameterError
from simulation.plant.scaling import ScalingRules
from vocabulary import AIRCRAFT, CONTROLLERS, DISTURBANCES

JSON_KEYS = (
    "liftoff_distance_m", "liftoff_speed_ms", "liftoff_time_s", "slide_travel_m",
    "peak_slide_power_W", "peak_slide_power_accelerating_W", "peak_slide_torque_Nm",
    "peak_onboard_power_W", "peak_thrust_N", "final_onboard_power_W",
    "peak_winch_power_W", "max_tension_N", "mean_tension_after_liftoff_N", "climb_rate_ms",
    "final_altitude_m", "final_airspeed_ms",
)


class UsageError(Exception):
    """A command-line argument the parser rejected."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, no usage dump, exit 2
        raise UsageError(message)


def _number_in(text: str, lo: float, hi: float, what: str, unit: str) -> float:
    """``text`` as a finite number within ``[lo, hi]`` (in ``unit``), else a one-line error."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}") from None
    if not (math.isfinite(v) and lo <= v <= hi):
        raise argparse.ArgumentTypeError(f"must be within [{lo:g}, {hi:g}] {unit}, got {text!r}")
    return v


def _share(text: str) -> float:
    return _number_in(text, 0.0, 1.0, "a share between 0 and 1", "")


def _speed(text: str) -> float:
    return _number_in(text, 0.0, 20.0, "a number in m/s", "m/s")


def _duration(text: str) -> float:
    return _number_in(text, 0.05, 600.0, "a number of seconds", "s")


def _gust_period(text: str) -> float:
    return _number_in(text, 0.05, 60.0, "a time in seconds", "s")


def _add_design_options(p: argparse.ArgumentParser, verb: str = "fly") -> None:
    """The options every command shares: a sized design, the presets' ground station."""
    from simulation.plant.presets import GROUND_STATIONS

    p.add_argument("--design", metavar="FILE",
                   help=f"{verb} a sized design instead of a preset: the JSON of one design from "
                   "'python -m sizing sweep --format json' ('-': stdin)")
    p.add_argument("--ground-station", choices=tuple(GROUND_STATIONS), default="table-20.2",
                   help="the presets' ground station: Table 20.2 as printed (default) or "
                   "calibrated to the chapter's take-off figures (3.5 kg slide, 6 m rails)")


def _launch_limit(text: str) -> float:
    from simulation.settings import MAX_LAUNCH_GUST_LIMIT_MS

    return _number_in(text, 0.0, MAX_LAUNCH_GUST_LIMIT_MS, "a gust sigma in m/s", "m/s")


def _gust_amplitude(text: str) -> float:
    return _number_in(text, 0.0, 1.0, "a fraction of the wind", "(a fraction of the wind)")


def _intensity(text: str) -> float | None:
    from simulation.turbulence import parse_intensity

    try:
        return parse_intensity(text)
    except SimulationParameterError as err:
        raise argparse.ArgumentTypeError(f"must be {err.allowed}, got {text!r}") from None


def _intensity_list(text: str) -> list[float | None]:
    parts = _items(text, "intensities")
    if not parts:
        raise argparse.ArgumentTypeError(f"must be a comma-separated list of intensities, "
                                         f"got {text!r}")
    return list(dict.fromkeys(_intensity(t) for t in parts))


def _add_cycle_options(p: argparse.ArgumentParser, intensity_list: bool = False) -> None:
    """The options ``run`` and ``campaign`` share: controller and random wind."""
    p.add_argument("--controller", choices=CONTROLLERS, default="chapter")
    p.add_argument("--disturbance", choices=DISTURBANCES, default="uniform",
                   help="random wind: the chapter's uniform samples, Dryden, or none")
    p.add_argument("--gust-period", type=_gust_period, default=2.0, metavar="S",
                   help="uniform wind: seconds between samples, 0.05-60 (default 2)")
    p.add_argument("--gust-amplitude", type=_gust_amplitude, default=0.3, metavar="F",
                   help="uniform wind: half-width of the samples, a fraction of the wind "
                   "(at least 1 m/s), 0-1 (default 0.3)")
    p.add_argument("--launch-gust-limit", type=_launch_limit, default=None, metavar="S",
                   help="best controllers: the launch decision, the largest gust sigma of the "
                   "ground station's wind record at which the aircraft takes off, m/s 0-10 "
                   "(0: always launch; default 1.8, a --design's "
                   f"{ScalingRules().launch_gust_fraction:.3g} of its pattern airspeed; "
                   "docs/simulation.md 'Turbulence')")
    p.add_argument("--turbulence", default=[None] if intensity_list else None,
                   type=_intensity_list if intensity_list else _intensity,
                   metavar="LIST" if intensity_list else "LEVEL",
                   help="Dryden wind: MIL-F-8785C level light, moderate or severe (W20 15, 30, "
                   "45 kt), or W20 in m/s 0-40, or auto = max(wind, 3 m/s) (default auto)"
                   + ("; a comma-separated list flies each: the landing envelope"
                      if intensity_list else ""))


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m simulation", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    tk = sub.add_parser("takeoff", help="simulate the linear take-off and the climb-out")
    tk.add_argument("--aircraft", choices=AIRCRAFT, default=None,
                    help="preset of Table 20.2 (default heavy)")
    tk.add_argument("--wind", type=_speed, default=0.0, metavar="SPEED",
                    help="wind along the rails against the take-off, m/s in [0, 20]")
    tk.add_argument("--duration", type=_duration, default=30.0, metavar="S",
                    help="simulated time, s in [0.05, 600] (default 30)")
    tk.add_argument("--format", choices=("text", "json"), default="text")
    tk.add_argument("--csv", metavar="FILE", help="write the time series to FILE")
    _add_design_options(tk)

    rn = sub.add_parser("run", help="simulate one full cycle: take-off, pattern, landing")
    rn.add_argument("--aircraft", choices=AIRCRAFT, default=None,
                    help="preset of Table 20.2 (default heavy)")
    rn.add_argument("--wind", type=_speed, default=0.0, metavar="SPEED",
                    help="nominal wind along the rails, m/s in [0, 20]")
    rn.add_argument("--seed", type=_seed, default=0, metavar="N",
                    help="seed of the random wind (default 0)")
    _add_cycle_options(rn)
    rn.add_argument("--format", choices=("text", "json"), default="text")
    rn.add_argument("--csv", metavar="FILE", help="write the time series to FILE")
    _add_design_options(rn)

    cp = sub.add_parser("campaign", help="Monte Carlo landing campaign (Table 20.3)")
    cp.add_argument("--aircraft", type=_aircraft_list, default=None,
                    metavar="LIST", help="comma-separated presets (default light,heavy)",
                    )
    cp.add_argument("--wind", type=_speed_list, default=[0.0, 2.0, 4.0, 6.0], metavar="LIST",
                    help="comma-separated nominal winds, m/s (default 0,2,4,6)")
    cp.add_argument("--flights", type=_flights, default=50, metavar="N",
                    help="flights per aircraft and wind, 1-10000 (default 50)")
    cp.add_argument("--seed", type=_seed, default=0, metavar="S", help="master seed")
    cp.add_argument("--workers", type=_workers, default=None, metavar="N",
                    help="processes (default: one per core)")
    cp.add_argument("--progress", choices=("auto", "always", "never"), default="auto",
                    help="the progress bar on stderr (default auto: when it is a terminal)")
    _add_cycle_options(cp, intensity_list=True)
    cp.add_argument("--threshold", type=_share, default=0.98, metavar="P",
                    help="with several --turbulence values: the landed share that marks the "
                    "envelope's edge, 0-1 (default 0.98)")
    cp.add_argument("--format", choices=("text", "json", "csv"), default="text")
    cp.add_argument("-o", "--output", metavar="FILE", help="write the report to FILE")
    _add_design_options(cp)

    ex = sub.add_parser("export", help="write the aircraft as a JSBSim aircraft folder")
    ex.add_argument("--aircraft", choices=AIRCRAFT, default=None,
                    help="preset of Table 20.2 (default heavy)")
    ex.add_argument("--format", choices=("jsbsim",), default="jsbsim",
                    help="the format: a JSBSim aircraft folder (default)")
    ex.add_argument("-o", "--output", metavar="DIR", required=True,
                    help="the aircraft folder to write; its name is the JSBSim model's "
                    "(DIR/<name>.xml)")
    _add_design_options(ex, "export")
    return parser


def load_design(path: str):
    """The sized design in the JSON file ``path`` (``-``: stdin): one object, or a list of
    exactly one (what ``python -m sizing sweep --format json`` prints for one design)."""
    from simulation.plant.scaling import DesignInputs

    return DesignInputs.from_mapping(read_design_json(path))


def _sized_from(args: argparse.Namespace):
    """The sized design of ``--design``, or None for a preset (``--aircraft`` then defaults
    to the command's presets)."""
    if not getattr(args, "design", None):
        if args.aircraft is None:
            args.aircraft = ["light", "heavy"] if args.command == "campaign" else "heavy"
        return None
    if args.aircraft is not None:
        raise UsageError("argument --design: not allowed with --aircraft (a sized design is "
                         "flown instead of a preset)")
    if args.ground_station != "table-20.2":
        raise UsageError("argument --ground-station: only for the presets (a sized design "
                         "flies the ground station sized for it)")
    from simulation.plant.scaling import plant_for_design

    return plant_for_design(load_design(args.design))


def _seed(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None
    if not 0 <= v < 2**63:
        raise argparse.ArgumentTypeError(f"must be within [0, 2^63), got {text!r}")
    return v


def _positive_int(text: str, hi: int, what: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer {what}, got {text!r}") from None
    if not 1 <= v <= hi:
        raise argparse.ArgumentTypeError(f"must be within [1, {hi}], got {text!r}")
    return v


def _flights(text: str) -> int:
    return _positive_int(text, 10000, "number of flights")


def _workers(text: str) -> int:
    return _positive_int(text, 256, "number of processes")


def _items(text: str, what: str) -> list[str]:
    """The items of a comma list; an empty item (``0,,6``) is an error, not skipped."""
    parts = [t.strip() for t in text.split(",")]
    if any(not p for p in parts):
        raise argparse.ArgumentTypeError(f"an empty item in the list of {what}: {text!r}")
    return parts


def _aircraft_list(text: str) -> list[str]:
    names = _items(text, "aircraft")
    bad = [n for n in names if n not in AIRCRAFT]
    if not names or bad:
        raise argparse.ArgumentTypeError(
            f"must be a comma-separated list of {', '.join(AIRCRAFT)}, got {text!r}"
        )
    return list(dict.fromkeys(names))


def _speed_list(text: str) -> list[float]:
    parts = _items(text, "speeds")
    if not parts:
        raise argparse.ArgumentTypeError(f"must be a comma-separated list of speeds, got {text!r}")
    return list(dict.fromkeys(_speed(t) for t in parts))


def _report(args: argparse.Namespace) -> dict:
    from simulation.analytic import design_comparison, takeoff_comparison
    from simulation.plant.presets import plant_preset
    from simulation.run import run_takeoff

    sized = _sized_from(args)
    if sized is not None:
        result = run_takeoff(wind_ms=args.wind, duration_s=args.duration, plant=sized.plant,
                             airframe=sized.airframe, settings=sized.run_settings)
        plant, airframe, name = sized.plant, sized.airframe, "design"
    else:
        plant = plant_preset(args.aircraft, args.ground_station)
        result = run_takeoff(args.aircraft, wind_ms=args.wind, duration_s=args.duration,
                             plant=plant)
        from simulation.plant.airframe import FOAM_168 as airframe
        name = args.aircraft
    if args.csv:
        result.timeseries.to_csv(args.csv)
    out = {"aircraft": name, "wind_ms": args.wind, "duration_s": args.duration}
    if sized is None:
        out["ground_station"] = args.ground_station
    out.update({k: result.metrics[k] for k in JSON_KEYS})
    out["outcome"] = result.outcome.value
    out.update(takeoff_comparison(result.metrics, plant, airframe))
    if sized is not None:
        out.update(design_comparison(result.metrics, sized.design))
        out["sized_plant"] = sized.report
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


RUN_KEYS = (
    "outcome", "touchdown_x_m", "touchdown_y_m", "landing_speed_ms", "sink_rate_ms",
    "slide_stop_x_m", "catch_gap_m", "peak_tension_N", "mean_tension_flight_N", "go_arounds",
    "takeoff_retries", "flight_time_s", "liftoff_distance_m", "liftoff_speed_ms",
    "turn_radius_m", "max_tether_paid_out_m",
)


def _turbulence(args: argparse.Namespace, w20_ms: float | None = None):
    """The stated random wind of ``run`` (or one intensity of ``campaign``)."""
    from simulation.turbulence import Turbulence

    w20 = args.turbulence if not isinstance(args.turbulence, list) else w20_ms
    return Turbulence(args.disturbance, args.gust_period, args.gust_amplitude, w20)


def _turbulence_kwargs(args: argparse.Namespace) -> dict:
    return {"gust_period_s": args.gust_period, "gust_amplitude": args.gust_amplitude,
            "w20_ms": args.turbulence}


def _launch_limit_of(args: argparse.Namespace, sized) -> float:
    """The launch decision flown: the option's, else the (sized design's) cycle's [m/s]."""
    from simulation.settings import with_launch_limit

    base = sized.cycle_settings if sized is not None else None
    return with_launch_limit(base, args.launch_gust_limit).gusts.launch_gust_limit_ms


def _run_report(args: argparse.Namespace) -> dict:
    from simulation.cycle import run_flight
    from simulation.plant.presets import plant_preset
    from simulation.settings import with_launch_limit

    sized = _sized_from(args)
    if sized is not None:
        sized.check_winds([args.wind], "--wind")
        # one log row per 20 ms, as the presets' cycles
        res = run_flight("design", args.wind, args.seed, args.controller, args.disturbance,
                         settings=dataclasses.replace(sized.run_settings, log_every=10),
                         cycle=with_launch_limit(sized.cycle_settings, args.launch_gust_limit),
                         plant=sized.plant, airframe=sized.airframe,
                         **_turbulence_kwargs(args))
    else:
        res = run_flight(args.aircraft, args.wind, args.seed, args.controller,
                         args.disturbance, **_turbulence_kwargs(args),
                         cycle=with_launch_limit(None, args.launch_gust_limit),
                         plant=plant_preset(args.aircraft, args.ground_station))
    if args.csv:
        res.timeseries.to_csv(args.csv)
    out = {"aircraft": "design" if sized else args.aircraft, "wind_ms": args.wind,
           "seed": args.seed,
           "controller": args.controller, **_turbulence(args).as_params(),
           "turbulence": _turbulence(args).label(),
           "launch_gust_limit_ms": _launch_limit_of(args, sized)}
    out["outcome"] = res.outcome.value
    out.update({k: res.metrics[k] for k in RUN_KEYS if k != "outcome"})
    out["invariants"] = res.invariants.as_dict()
    out["waypoints"] = [list(w) for w in res.settings["waypoints"]]
    out["events"] = [e.as_dict() for e in res.events if e.kind != "waypoint_reached"]
    if sized is not None:
        out["sized_plant"] = sized.report
    return out


class _Progress:
    """The campaign's progress bar on stderr (tqdm: rate and ETA), quiet when stderr is not a
    terminal unless ``--progress always``."""

    def __init__(self, mode: str = "auto") -> None:
        self.mode, self.bar = mode, None

    def __call__(self, done: int, total: int) -> None:
        if self.bar is None:
            from tqdm import tqdm

            disable = True if self.mode == "never" else None if self.mode == "auto" else False
            self.bar = tqdm(total=total, unit="flight", file=sys.stderr, disable=disable,
                            dynamic_ncols=True, desc="campaign")
        self.bar.update(done - self.bar.n)
        if done == total:
            self.bar.close()


def _campaign(args: argparse.Namespace) -> str:
    from simulation.campaign import campaign_tasks, intensity_axis, run_campaign
    from simulation.envelope import envelope_edges, envelope_table
    from simulation.turbulence import intensity_label

    sized = _sized_from(args)
    if sized is not None:
        sized.check_winds(args.wind, "--wind")
    if args.ground_station != "table-20.2":
        raise UsageError("argument --ground-station: campaigns fly Table 20.2's ground station "
                         "(use run or takeoff for the calibrated one)")
    if len(args.turbulence) > 1 and args.disturbance != "dryden":
        raise UsageError("argument --turbulence: several intensities need --disturbance dryden")
    aircraft = ["design"] if sized is not None else args.aircraft
    tasks = campaign_tasks(aircraft, args.wind, args.flights, args.seed, args.controller,
                           args.disturbance, args.gust_period,
                           sized.design if sized is not None else None,
                           gust_amplitude=args.gust_amplitude,
                           w20s_ms=args.turbulence,
                           launch_gust_limit_ms=args.launch_gust_limit)
    res = run_campaign(tasks, workers=args.workers, progress=_Progress(args.progress))
    envelope = None
    if intensity_axis(res.flights):
        table = envelope_table(res.flights)
        envelope = (table, envelope_edges(table, args.threshold))
    turbulence = [_turbulence(args, w).label() for w in args.turbulence]
    if args.format == "json":
        doc = {
            "controller": args.controller, "master_seed": args.seed,
            **_turbulence(args, args.turbulence[0]).as_params(),
            "turbulence": turbulence,
            "w20_ms": args.turbulence if len(args.turbulence) > 1 else args.turbulence[0],
            "launch_gust_limit_ms": _launch_limit_of(args, sized),
            "summary": res.summary.to_dict(orient="records"),
            "flights": res.flights.to_dict(orient="records"),
        }
        if envelope is not None:
            doc["envelope"] = envelope[0].to_dict(orient="records")
            doc["envelope_threshold"] = args.threshold
            doc["envelope_edge_w20_ms"] = envelope[1]
        if sized is not None:
            doc["sized_plant"] = sized.report
        return json.dumps(_clean(doc), indent=2)
    if args.format == "csv":
        return res.flights.to_csv(index=False)
    text = (f"controller {args.controller}, master seed {args.seed}, "
            f"{'; '.join(turbulence)}\n"
            + res.summary.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    if envelope is not None:
        table, edges = envelope
        text += ("\n\nlanding envelope (all winds): share of each outcome against W20 [m/s]\n"
                 + table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
        top = float(table["w20_ms"].max())
        for a, edge in edges.items():
            where = (f"at W20 = {edge:.1f} m/s ({intensity_label(edge)})" if edge is not None
                     else f"not within the intensities flown (up to {top:.1f} m/s)")
            text += f"\n{a}: the landed share falls below {args.threshold:.0%} {where}"
    return text


def _export(args: argparse.Namespace) -> str:
    """Write the export of ``--aircraft`` or ``--design`` to ``-o``; one line saying what."""
    from pathlib import Path

    from simulation import export_jsbsim as ex

    sized = _sized_from(args)
    model = (ex.design_export(sized) if sized is not None
             else ex.preset_export(args.aircraft, args.ground_station))
    folder = Path(args.output)
    try:
        ex.check_model_name(folder.resolve().name)
    except SimulationParameterError as err:
        raise UsageError(f"argument -o/--output: the folder's name {folder.resolve().name!r} "
                         f"names the JSBSim model: must be {err.allowed}") from None
    path = ex.write_folder(model, folder)
    return (f"wrote the JSBSim aircraft {path.stem!r} to {folder} ({path.name}, README.md, "
            f"flat_planet.xml): {model.title}")


def main(argv: list[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
        if args.command == "export":
            print(_export(args))
            return 0
        if args.command == "campaign":
            text = _campaign(args)
            if args.output:
                with open(args.output, "w") as fh:
                    fh.write(text + ("" if text.endswith("\n") else "\n"))
            else:
                print(text)
            return 0
        report = _clean(_run_report(args) if args.command == "run" else _report(args))
    except UsageError as exc:
        print(f"python -m simulation: error: {exc}", file=sys.stderr)
        return 2
    except DesignFileError as exc:
        print(f"python -m simulation: error: argument --design: {exc}", file=sys.stderr)
        return 2
    except SimulationParameterError as exc:
        print(f"python -m simulation: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        arg = "-o/--output" if getattr(args, "command", "") in ("campaign", "export") \
            else "--csv"
        print(f"python -m simulation: error: argument {arg}: cannot write: {exc}", file=sys.stderr)
        return 2
    if args.format == "json":
        print(json.dumps(report, indent=2))
    else:
        for k, v in report.items():
            if k == "sized_plant":
                for group, values in v.items():
                    for gk, gv in values.items():
                        print(f"sized {group}.{gk}: {gv:.4g}")
            elif k == "events":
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
