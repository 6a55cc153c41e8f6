"""``python -m power curve | yield | sensitivity | system``: a design's pumping-cycle power
curve, its year at a site, the Sobol' indices of that year over uncertain sizing inputs, and
the design as an awesIO system file.

Bad input prints one line naming it and exits 2.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import asdict, replace

import numpy as np

from power.errors import PowerInputError
from power.jsonsafe import json_safe

__all__ = ["main"]


class CliError(Exception):
    """A bad command line; its message is the one line shown."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):
        raise CliError(f"{self.prog}: {message}")


def _add_design(p: argparse.ArgumentParser) -> None:
    from sizing.cli import OPTION_OF_INPUT

    g = p.add_argument_group("the design (sized by Eqs. 20.1-20.8; defaults: Table 20.1's 10 m)")
    g.add_argument("--design", metavar="FILE",
                   help="a sized design: the JSON of `python -m sizing sweep --format json`")
    for name, (option, unit) in OPTION_OF_INPUT.items():
        g.add_argument(option, dest=f"in_{name}", type=float, metavar="X", help=f"[{unit}]")
    g.add_argument("--mass", type=float, metavar="KG",
                   help="mass in flight instead of the sized m + dm [kg]")


def _add_cycle(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("the cycle (defaults: the paper's 240-385 m at 25 deg)")
    g.add_argument("--elevation", type=float, metavar="DEG", help="traction elevation [deg]")
    g.add_argument("--tether-length", metavar="MIN:MAX", help="tether length range [m]")
    g.add_argument("--azimuth", type=float, metavar="DEG",
                   help="azimuth of the traction's representative state [deg] (10)")
    g.add_argument("--course", type=float, metavar="DEG",
                   help="course angle of the traction's representative state [deg] (110)")
    g.add_argument("--tether-diameter", type=float, metavar="M",
                   help="tether diameter [m] (default: the simulation's tether for the design)")
    g.add_argument("--tether-density", type=float, metavar="KG_M3", help="[kg/m3] (975)")
    g.add_argument("--tether-drag-coefficient", type=float, metavar="X", help="[-] (1.1)")
    g.add_argument("--retraction-lift-coefficient", type=float, metavar="X",
                   help="[-] (0.3: the wing pitched down)")
    g.add_argument("--retraction-drag-coefficient", type=float, metavar="X",
                   help="[-] (default: the parabolic polar through the traction point)")
    g.add_argument("--retraction-mode", choices=("glide", "paper"), default="glide",
                   help="glide: the rigid wing glides back along its tether line (default); "
                        "paper: the paper's reel-in at a ground tether force")
    g.add_argument("--fixed", action="store_true",
                   help="exactly the controls below instead of optimised ones")
    g.add_argument("--optimise-elevation", action="store_true",
                   help="optimised controls: the traction elevation too, within 15-45 deg "
                        "(a grid of 7 elevations and a search at each wind: about ten times "
                        "slower)")
    g.add_argument("--traction-reeling-factor", type=float, metavar="F", help="[-] (0.37)")
    g.add_argument("--traction-force", type=float, metavar="N",
                   help="traction by ground tether force instead of the reeling factor [N]")
    g.add_argument("--traction-reeling-speed", type=float, metavar="MS",
                   help="traction by reeling speed instead of the reeling factor [m/s]")
    g.add_argument("--retraction-force", type=float, metavar="N",
                   help="the paper's retraction ground tether force [N] (1500)")
    g.add_argument("--transition-reeling-speed", type=float, default=0.0, metavar="MS",
                   help="[m/s] (0)")
    w = p.add_argument_group("wind profile and limits")
    w.add_argument("--wind-profile", choices=("log", "power", "uniform"), default="log",
                   help="log (roughness 0.05 m, default), power (exponent 1/7) or uniform")
    w.add_argument("--reference-height", type=float, metavar="M",
                   help="height of the wind speeds [m] (100; a wind table's own if it has "
                        "one; an awesIO file's own, which this must then agree with)")
    w.add_argument("--roughness-length", type=float, metavar="M", help="[m] (0.05)")
    w.add_argument("--profile-exponent", type=float, metavar="X", help="[-] (1/7)")
    w.add_argument("--no-limits", action="store_true",
                   help="no tether force, reeling speed or generator limits")
    w.add_argument("--max-tether-force", type=float, metavar="N",
                   help="[N] (default: the tether's breaking load / 3)")
    w.add_argument("--min-tether-force", type=float, metavar="N",
                   help="[N] (default: 0.1 of the weight)")
    w.add_argument("--max-reel-out-speed", type=float, metavar="MS", help="[m/s] (10)")
    w.add_argument("--max-reel-in-speed", type=float, metavar="MS", help="[m/s] (30)")
    w.add_argument("--min-reel-out-speed", type=float, metavar="MS", help="[m/s] (0)")
    w.add_argument("--generator-rating", type=float, metavar="W",
                   help="[W] (default: the largest force x the largest reel-out speed)")
    w.add_argument("--nodes", type=int, default=40, metavar="N",
                   help="nodes per phase of the integration (40)")


def _build_parser() -> _Parser:
    parser = _Parser(prog="python -m power",
                     description="What a design yields: the pumping cycle's quasi-steady "
                                 "model (van der Vlugt et al. 2019), a site, annual energy.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    c = sub.add_parser("curve", help="the power curve of one design")
    _add_design(c)
    _add_cycle(c)
    c.add_argument("--wind", default="1:30:1", metavar="LIST|START:STOP:STEP",
                   help="winds at the reference height [m/s] (1:30:1)")
    c.add_argument("--format", choices=("text", "json", "csv", "awesio"), default="text")
    c.add_argument("-o", "--output", metavar="FILE")
    y = sub.add_parser("yield", help="the annual energy of one design at a site")
    _add_design(y)
    _add_cycle(y)
    site = y.add_argument_group("the site (one of)")
    site.add_argument("--weibull", metavar="A,K", help="Weibull scale [m/s] and shape [-]")
    site.add_argument("--wind-table", metavar="FILE",
                      help="CSV: wind_speed_ms (bin centre), frequency")
    site.add_argument("--awesio", metavar="FILE", help="an awesIO wind resource file")
    y.add_argument("--turbulence", default="auto",
                   help="per bin: auto (W20 = max(wind at 20 ft, 3 m/s)), light, moderate, "
                        "severe, a W20 in m/s, or ti:X (a turbulence intensity)")
    y.add_argument("--launch-gust-limit", type=float, metavar="MS",
                   help="the launch decision's gust sigma limit [m/s] (the design's: 0.122 "
                        "of its pattern airspeed; 0: always launch)")
    y.add_argument("--landing", metavar="WIND:SHARE,...",
                   help="landed shares measured at ground winds, e.g. 0:1,6:0.95 (default: "
                        "not simulated)")
    y.add_argument("--landing-from", metavar="FILE",
                   help="the landed shares of a campaign: the JSON of `python -m simulation "
                        "campaign --design d.json --format json` (its summary per wind)")
    y.add_argument("--cycle-from", metavar="FILE",
                   help="the energy of a take-off and landing from a simulated cycle: the CSV "
                        "of `python -m simulation run --design d.json --csv FILE` (default: "
                        "Eqs. 20.4 and 20.7 over the phases)")
    y.add_argument("--spell-hours", type=float, default=12.0, metavar="H",
                   help="mean flying spell: launches = hours in band / this [h] (12)")
    y.add_argument("--repair-days", type=float, default=7.0, metavar="D",
                   help="downtime after a failed landing [days] (7)")
    y.add_argument("--format", choices=("text", "json", "csv"), default="text")
    y.add_argument("-o", "--output", metavar="FILE")
    s = sub.add_parser("system", help="one design as an awesIO system file (system_schema.yml)",
                       description="One sized design as an awesIO 0.1.0 system file: the wing "
                       "(fixed_wing), the pumping cycle's tether and winch. What the format "
                       "cannot hold (the flight controller, the linear take-off system, the "
                       "generator's type) is left out and stated in the file's metadata.note "
                       "(docs/power.md, 'awesIO').")
    _add_design(s)
    _add_cycle(s)
    s.add_argument("--name", default=None, metavar="TEXT",
                   help="metadata.name (default: the span and wing loading)")
    s.add_argument("-o", "--output", metavar="FILE", help="the YAML file (default: stdout)")
    from power.sensitivity import DEFAULT_ENERGY_ROWS
    from sizing.cli_sensitivity import add_parser as add_sensitivity

    sens = add_sensitivity(sub, reports=False, samples=DEFAULT_ENERGY_ROWS,
                           what="the annual energy and the rated power")
    sens.add_argument("--weibull", metavar="A,K", default="8.5,2",
                      help="the site: Weibull scale [m/s] and shape [-] at 100 m (8.5,2)")
    return parser


def _design_row(args) -> dict:
    import sizing
    from sizing import SizingInputError

    given = {k[3:]: v for k, v in vars(args).items() if k.startswith("in_") and v is not None}
    base: dict = {}
    if args.design:
        base = _load_design(args.design)
    inputs = {k: v for k, v in base.items() if k in _sizing_fields()}
    inputs.update(given)
    try:
        frame = sizing.sweep(**{k: float(v) for k, v in inputs.items()})
    except SizingInputError as exc:
        raise CliError(str(exc)) from None
    row = frame.iloc[0].to_dict()
    if not row["feasible"]:
        raise CliError("design: infeasible (Eq. 20.8 has no fixed point: the take-off "
                       "equipment outweighs what it lifts); choose another design")
    if args.mass is not None:
        if not (math.isfinite(args.mass) and args.mass > 0):
            raise CliError(f"mass={args.mass!r} is not allowed: must be > 0 kg")
        row["total_mass_kg"] = float(args.mass)
    return row


def _sizing_fields() -> set[str]:
    from dataclasses import fields

    from sizing import SizingInputs

    return {f.name for f in fields(SizingInputs)}


def _load_design(path: str) -> dict:
    from simulation.design_file import DesignFileError, read_design_json

    try:
        return read_design_json(path)
    except DesignFileError as exc:
        raise CliError(f"design: {exc}") from None


def _winds(text: str) -> np.ndarray:
    from sizing.cli import CliError as SizingCliError
    from sizing.cli import parse_range

    try:
        if "," in text:
            return np.array([float(x) for x in text.split(",")])
        return parse_range(text, "wind")
    except ValueError:
        raise CliError(f"wind={text!r} is not allowed: must be a list or START:STOP:STEP")\
            from None
    except SizingCliError as exc:
        raise CliError(str(exc)) from None


def _system(args, row):
    from power.cycle import CycleGeometry, Tether, WindProfile
    from power.design import PowerRules, system_for_design

    rules = PowerRules()
    if args.retraction_lift_coefficient is not None:
        rules = replace(rules, retraction_lift_coefficient=args.retraction_lift_coefficient)
    geo = CycleGeometry()
    changes = {}
    if args.elevation is not None:
        changes["elevation_deg"] = args.elevation
    if args.azimuth is not None:
        changes["azimuth_deg"] = args.azimuth
    if args.course is not None:
        changes["course_deg"] = args.course
    if args.tether_length:
        parts = args.tether_length.split(":")
        try:
            lo, hi = (float(x) for x in parts)
        except ValueError:
            raise CliError(f"tether-length={args.tether_length!r} is not allowed: must be "
                           "MIN:MAX in m") from None
        changes.update(tether_length_min_m=lo, tether_length_max_m=hi)
    geo = replace(geo, **changes)
    tether = None
    if args.tether_diameter is not None or args.tether_density is not None or \
            args.tether_drag_coefficient is not None:
        from power.design import design_tether

        sized = design_tether(float(row["total_mass_kg"])).tether
        tether = Tether(
            diameter_m=args.tether_diameter if args.tether_diameter is not None
            else sized.diameter_m,
            density_kg_m3=args.tether_density if args.tether_density is not None
            else sized.density_kg_m3,
            drag_coefficient=args.tether_drag_coefficient
            if args.tether_drag_coefficient is not None else sized.drag_coefficient)
    height = 100.0 if args.reference_height is None else args.reference_height
    prof = {"kind": args.wind_profile, "reference_height_m": height}
    if args.roughness_length is not None:
        prof["roughness_length_m"] = args.roughness_length
    if args.profile_exponent is not None:
        prof["exponent"] = args.profile_exponent
    system = system_for_design(row, rules, tether=tether, geometry=geo,
                               wind_profile=WindProfile(**prof), nodes=args.nodes)
    lim = {}
    for opt, name in (("max_tether_force", "force_max_N"), ("min_tether_force", "force_min_N"),
                      ("max_reel_out_speed", "reel_out_speed_max_ms"),
                      ("max_reel_in_speed", "reel_in_speed_max_ms"),
                      ("min_reel_out_speed", "reel_out_speed_min_ms"),
                      ("generator_rating", "generator_rating_W")):
        if getattr(args, opt) is not None:
            lim[name] = getattr(args, opt)
    limits = replace(system.limits, **lim)
    if args.no_limits:
        limits = replace(limits, enabled=False)
    wing = system.wing
    if args.retraction_drag_coefficient is not None:
        wing = replace(wing, retraction_drag_coefficient=args.retraction_drag_coefficient)
    return system.with_(limits=limits, wing=wing), rules


def _controls(args):
    from power.cycle import CycleControls

    if not args.fixed:
        for opt in ("traction_reeling_factor", "traction_force", "traction_reeling_speed",
                    "retraction_force"):
            if getattr(args, opt) is not None:
                raise CliError(f"argument --{opt.replace('_', '-')}: only with --fixed "
                               "(the optimised controls choose it)")
        return None
    f = args.traction_reeling_factor
    given = [o for o in ("traction_reeling_factor", "traction_force", "traction_reeling_speed")
             if getattr(args, o) is not None]
    if len(given) > 1:
        raise CliError(f"argument --{given[1].replace('_', '-')}: not allowed with "
                       f"--{given[0].replace('_', '-')} (one traction control)")
    if not given:
        f = 0.37
    return CycleControls(traction_reeling_factor=f, traction_force_N=args.traction_force,
                         traction_reeling_speed_ms=args.traction_reeling_speed,
                         retraction_mode=args.retraction_mode,
                         retraction_force_N=1500.0 if args.retraction_force is None
                         else args.retraction_force,
                         transition_reeling_speed_ms=args.transition_reeling_speed)


def _summary(row, system, dp) -> dict:
    f = dp.features
    return {
        "wing_area_m2": system.wing.area_m2, "total_mass_kg": system.wing.mass_kg,
        "wingspan_m": float(row["wingspan_m"]),
        "wing_loading_kg_m2": float(row["wing_loading_kg_m2"]),
        "retraction_mode": dp.retraction_mode,
        "wing": asdict(system.wing), "tether": asdict(system.tether),
        "geometry": asdict(system.geometry),
        "limits": {k: (v if not (isinstance(v, float) and math.isinf(v)) else None)
                   for k, v in asdict(system.limits).items()},
        "wind_profile": system.wind_profile.describe(),
        "cut_in_wind_ms": f.cut_in_wind_ms, "rated_wind_ms": f.rated_wind_ms,
        "rated_power_W": f.rated_power_W, "cut_out_wind_ms": f.cut_out_wind_ms,
        "cut_out_reason": f.cut_out_reason, "rated_cycle_time_s": f.rated_cycle_time_s,
        "launch_gust_limit_ms": dp.launch_limit_ms,
    }


def _emit(text: str, path: str | None) -> None:
    if path:
        with open(path, "w") as fh:
            fh.write(text)
    else:
        sys.stdout.write(text)


def _curve_text(summary: dict, frame) -> str:
    lines = [
        f"design: {summary['wingspan_m']:g} m span, {summary['wing_loading_kg_m2']:g} kg/m2; "
        f"the cycle flew A = {summary['wing_area_m2']:.3g} m2, m + dm = "
        f"{summary['total_mass_kg']:.4g} kg; retraction: {summary['retraction_mode']}; "
        f"wind profile: {summary['wind_profile']}",
        f"cut-in {summary['cut_in_wind_ms']:.2f} m/s, rated {summary['rated_wind_ms']:.2f} m/s "
        f"at {summary['rated_power_W'] / 1e3:.2f} kW (cycle {summary['rated_cycle_time_s']:.1f}"
        f" s), cut-out {summary['cut_out_wind_ms']:.1f} m/s ({summary['cut_out_reason']})",
        f"{'wind':>6} {'P cycle':>10} {'cycle':>7} {'duty':>5} {'P trac':>10} {'P retr':>10} "
        f"{'F trac':>8} {'F retr':>8} {'v out':>6} {'v in':>6}  note",
        f"{'m/s':>6} {'W':>10} {'s':>7} {'-':>5} {'W':>10} {'W':>10} {'N':>8} {'N':>8} "
        f"{'m/s':>6} {'m/s':>6}",
    ]
    for r in frame.itertuples():
        lines.append(
            f"{r.wind_ms:6.2f} {r.mean_cycle_power_W:10.1f} {r.cycle_time_s:7.1f} "
            f"{r.duty_cycle:5.2f} {r.traction_power_W:10.1f} {r.retraction_power_W:10.1f} "
            f"{r.traction_force_N:8.0f} {r.retraction_force_N:8.0f} "
            f"{r.traction_reeling_speed_ms:6.2f} {r.retraction_reeling_speed_ms:6.2f}  "
            f"{'' if r.feasible else 'no cycle: ' + r.reason}")
    return "\n".join(lines) + "\n"


def _run_curve(args) -> None:
    from power.awesio import power_curves_document
    from power.evaluate import evaluate_design

    row = _design_row(args)
    system, rules = _system(args, row)
    controls = _controls(args)
    if controls is not None and args.optimise_elevation:
        raise CliError("argument --optimise-elevation: not allowed with --fixed")
    dp = evaluate_design(row, rules=rules, winds=_winds(args.wind), controls=controls,
                         retraction_mode=args.retraction_mode,
                         transition_reeling_speed_ms=args.transition_reeling_speed,
                         system=system, optimise_elevation=args.optimise_elevation)
    frame = dp.curve()
    summary = _summary(row, system, dp)
    summary["controls"] = "fixed" if controls is not None else "optimised"
    if args.format == "json":
        doc = dict(summary, curve=frame.to_dict(orient="records"))
        _emit(json.dumps(json_safe(doc), indent=1) + "\n", args.output)
    elif args.format == "csv":
        _emit(frame.to_csv(index=False), args.output)
    elif args.format == "awesio":
        import yaml

        meta = {"name": f"{summary['wingspan_m']:g} m, {summary['wing_loading_kg_m2']:g} kg/m2",
                "wing_area_m2": system.wing.area_m2, "total_mass_kg": system.wing.mass_kg,
                "reference_height_m": system.wind_profile.reference_height_m,
                "wind_profile": system.wind_profile.describe(),
                "retraction_mode": dp.retraction_mode,
                "generator_rating_W": system.limits.generator_rating_W}
        _emit(yaml.safe_dump(power_curves_document(frame, meta), sort_keys=False),
              args.output)
    else:
        _emit(_curve_text(summary, frame), args.output)


def _run_system(args) -> None:
    import yaml

    from power.awesio_system import system_document

    row = _design_row(args)
    system, _ = _system(args, row)
    name = args.name or (f"awe-ltol {row['wingspan_m']:g} m, {row['wing_loading_kg_m2']:g} "
                         "kg/m2")
    doc = system_document(row, name, system)
    _emit(yaml.safe_dump(doc, sort_keys=False), args.output)


def _site(args):
    from power.site import awesio_site, parse_weibull, table_site, weibull_site

    given = [x for x in (args.weibull, args.wind_table, args.awesio) if x]
    if len(given) != 1:
        raise CliError("site: give exactly one of --weibull A,K, --wind-table FILE, "
                       "--awesio FILE")
    if args.weibull:
        a, k = parse_weibull(args.weibull)
        return weibull_site(a, k, reference_height_m=100.0 if args.reference_height is None
                            else args.reference_height)
    if args.wind_table:
        return table_site(args.wind_table, reference_height_m=args.reference_height)
    site = awesio_site(args.awesio)
    if args.reference_height is not None and args.reference_height != site.reference_height_m:
        raise CliError(f"reference-height={args.reference_height:g} is not allowed with "
                       f"--awesio: the file's wind speeds are at {site.reference_height_m:g} m")
    return site


def _landing_record(args):
    if args.landing and args.landing_from:
        raise CliError("argument --landing-from: not allowed with --landing (one record)")
    return _landing(args.landing) if args.landing else _landing_from(args.landing_from)


def _landing(text: str | None):
    from power.annual import LandingRecord

    if not text:
        return None
    winds, shares = [], []
    for part in text.split(","):
        try:
            w, s = (float(x) for x in part.split(":"))
        except ValueError:
            raise CliError(f"landing={text!r} is not allowed: must be WIND:SHARE,... e.g. "
                           "0:1,6:0.95") from None
        winds.append(w)
        shares.append(s)
    if len(set(winds)) != len(winds):
        raise CliError(f"landing={text!r} is not allowed: each wind once")
    order = np.argsort(winds)
    return LandingRecord(tuple(np.array(winds)[order]), tuple(np.array(shares)[order]),
                         "given on the command line")


def _landing_from(path: str | None):
    """The landed shares per wind of a campaign's JSON report (one aircraft)."""
    from power.annual import LandingRecord

    if not path:
        return None
    try:
        doc = json.loads(open(path).read())
    except OSError as exc:
        raise CliError(f"landing-from: cannot read {path!r}: {exc.strerror}") from None
    except ValueError as exc:
        raise CliError(f"landing-from: {path!r} is not JSON ({exc})") from None
    rows = doc.get("summary") if isinstance(doc, dict) else None
    if not isinstance(rows, list) or not rows or not all(
            isinstance(r, dict) and "wind_ms" in r and "landed_pct" in r for r in rows):
        raise CliError(f"landing-from: {path!r} has no campaign summary (rows with wind_ms "
                       "and landed_pct): give the JSON of `python -m simulation campaign`")
    aircraft = sorted({str(r.get("aircraft")) for r in rows})
    if len(aircraft) != 1:
        raise CliError(f"landing-from: {path!r} holds {len(aircraft)} aircraft "
                       f"({', '.join(aircraft)}): give the campaign of one design")
    rows = sorted(rows, key=lambda r: float(r["wind_ms"]))
    flights = sum(int(r.get("flights", 0)) for r in rows)
    return LandingRecord(tuple(float(r["wind_ms"]) for r in rows),
                         tuple(float(r["landed_pct"]) / 100.0 for r in rows),
                         f"{path}: {flights} flights of {aircraft[0]}")


def _cycle_energy(path: str | None) -> float | None:
    import pandas as pd

    from power.annual import cycle_energy_J

    if not path:
        return None
    try:
        frame = pd.read_csv(path)
    except (OSError, ValueError) as exc:
        raise CliError(f"cycle-from: cannot read {path!r} as CSV: "
                       f"{str(exc).splitlines()[0]}") from None
    return cycle_energy_J(frame)


def _run_yield(args) -> None:
    from power.annual import OperatingPolicy, TurbulenceRule
    from power.evaluate import evaluate_design

    row = _design_row(args)
    system, rules = _system(args, row)
    site = _site(args)
    if site.reference_height_m != system.wind_profile.reference_height_m:
        system = system.with_(wind_profile=replace(
            system.wind_profile, reference_height_m=site.reference_height_m))
    if args.launch_gust_limit is not None and not (
            math.isfinite(args.launch_gust_limit) and args.launch_gust_limit >= 0):
        raise CliError(f"launch-gust-limit={args.launch_gust_limit!r} is not allowed: "
                       "must be >= 0 m/s")
    dp = evaluate_design(row, site, rules=rules, controls=_controls(args),
                         retraction_mode=args.retraction_mode,
                         transition_reeling_speed_ms=args.transition_reeling_speed,
                         turbulence=TurbulenceRule.parse(args.turbulence),
                         landing=_landing_record(args),
                         policy=OperatingPolicy(args.spell_hours, args.repair_days),
                         launch_limit_ms=args.launch_gust_limit, system=system,
                         cycle_energy_J=_cycle_energy(args.cycle_from),
                         cycle_source=args.cycle_from or "",
                         optimise_elevation=args.optimise_elevation and not args.fixed)
    a = dp.annual
    summary = _summary(row, system, dp)
    summary.update(site=site.describe() if hasattr(site, "describe") else site.name,
                   turbulence=TurbulenceRule.parse(args.turbulence).describe(),
                   **a.row())
    if args.format == "json":
        doc = dict(summary, bins=a.bins, curve=dp.curve().to_dict(orient="records"))
        _emit(json.dumps(json_safe(doc), indent=1) + "\n", args.output)
    elif args.format == "csv":
        import pandas as pd

        _emit(pd.DataFrame(a.bins).to_csv(index=False), args.output)
    else:
        lines = [
            f"site: {summary['site']}; turbulence: {summary['turbulence']}",
            f"design: {summary['wingspan_m']:g} m span, {summary['wing_loading_kg_m2']:g} kg/m2"
            f" ({summary['wing_area_m2']:.3g} m2, {summary['total_mass_kg']:.4g} kg in flight)",
            f"power curve: cut-in {dp.features.cut_in_wind_ms:.2f} m/s, rated "
            f"{dp.features.rated_wind_ms:.2f} m/s at {dp.features.rated_power_W / 1e3:.2f} kW,"
            f" cut-out {dp.features.cut_out_wind_ms:.1f} m/s",
            f"annual energy {a.annual_energy_MWh:.2f} MWh/yr, capacity factor "
            f"{a.capacity_factor:.3f}; {a.launches_per_year:.0f} launches a year "
            f"(launch gust limit {dp.launch_limit_ms:.2f} m/s), each take-off and landing's "
            f"energy by {a.overhead_source}",
            "landing success: " + ("not simulated" if not (args.landing or args.landing_from)
                                   else (args.landing or args.landing_from)) +
            f" ({a.hours_not_simulated_share:.1%} of the year's hours in band not simulated)",
            "the rated energy "
            f"{a.rated_power_W * 8766 / 1e6:.2f} MWh/yr: delivered {a.annual_energy_MWh:.2f}, "
            "lost to " + ", ".join(f"{k.replace('_', ' ')} {v:.2f}"
                                   for k, v in a.losses_MWh.items()),
        ]
        _emit("\n".join(lines) + "\n", args.output)


def _run_sensitivity(args) -> None:
    """Sobol' indices of the annual energy and rated power (``power.sensitivity``)."""
    import pandas as pd

    from power.sensitivity import ENERGY_OUTPUTS, energy_bands, energy_sensitivity
    from power.site import parse_weibull, weibull_site
    from sizing import SizingInputError
    from sizing.cli_common import CliError as SizingCliError
    from sizing.cli_sensitivity import (
        design_of,
        indices_text_lines,
        inputs_json,
        int_option,
        parse_vary,
        result_json,
        spelling,
    )

    try:
        design = design_of(args)
        uncertain = parse_vary(args.vary, design, args.distribution)
        rows = int_option(args.samples, "--samples", 8)
        seed = int_option(args.seed, "--seed", 0)
        site = weibull_site(*parse_weibull(args.weibull))
        results = energy_sensitivity(site, design, uncertain, rows, seed)
        bands = energy_bands(site, design, uncertain, draws=max(rows, 256), seed=seed)
    except SizingCliError as exc:
        raise CliError(str(exc)) from None
    except SizingInputError as exc:
        raise CliError(f"{spelling(exc)} is not allowed: must be {exc.allowed}") from None
    d = len(uncertain)
    if args.format == "json":
        text = json.dumps(json_safe({
            "site": site.describe(), "samples": rows, "designs_sized": rows * (d + 2),
            "seed": seed, "inputs": inputs_json(uncertain),
            "outputs": {n: result_json(r, *ENERGY_OUTPUTS[n]) for n, r in results.items()},
            "bands": {n: dict(zip(("p5", "p50", "p95"), b, strict=True))
                      for n, b in bands.items()}}), indent=2)
    elif args.format == "csv":
        text = pd.concat([r.frame() for r in results.values()]).to_csv(index=False)
    else:
        lines = [f"Sobol' indices of the year at {site.describe()}: Saltelli N = {rows} "
                 f"({rows * (d + 2):,} designs sized and flown through the pumping cycle's "
                 f"model), seed {seed}; first and total order, 95 % bootstrap intervals "
                 "(wide at small N: raise --samples).",
                 *indices_text_lines(results, ENERGY_OUTPUTS), "",
                 "Bands (feasible designs): " + "; ".join(
                     f"{ENERGY_OUTPUTS[n][0]} 5 %: {b[0]:.4g}, 50 %: {b[1]:.4g}, 95 %: "
                     f"{b[2]:.4g} {ENERGY_OUTPUTS[n][1]}" for n, b in bands.items())]
        text = "\n".join(lines)
    _emit(text if text.endswith("\n") else text + "\n", args.output)


def main(argv: list[str] | None = None) -> int:
    try:
        args = _build_parser().parse_args(argv)
        if args.command == "curve":
            _run_curve(args)
        elif args.command == "sensitivity":
            _run_sensitivity(args)
        elif args.command == "system":
            _run_system(args)
        else:
            _run_yield(args)
    except (CliError, PowerInputError) as exc:
        print(str(exc).splitlines()[0], file=sys.stderr)
        return 2
    return 0
