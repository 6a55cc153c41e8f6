"""Command line of the design studies: ``python -m studies study ...``.

The study runs as a ``design_study`` job on the job backend (the embedded worker pool by
default: one process per core), is stored with the app's runs (``AWE_DATA_DIR`` or
``DATABASE_URL``, so the Runs page lists it), and shows a progress bar on stderr. Ctrl-C cancels
it and prints what had finished. Bad input prints one line naming the option and exits 2.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from typing import NoReturn

__all__ = ["main"]

#: the study's own options (everything else is a sizing input, as in ``sizing sweep``)
_AXIS_HELP = "VALUE or START:STOP:STEP (as sizing sweep)"


class UsageError(Exception):
    """A command-line argument the parser rejected."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, no usage dump, exit 2
        raise UsageError(message)


def _parser() -> _Parser:
    from sizing.cli import OPTION_OF_INPUT
    from studies.design_study import AXES, BUDGETS, OBJECTIVES

    parser = _Parser(prog="python -m studies", description="Design studies: the sizing "
                     "checked by simulation across a grid of designs.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    st = sub.add_parser("study", help="a grid of sized designs: take-off ratios, landing "
                        "campaigns, the recommended design")
    axes = st.add_argument_group("design axes (up to three)")
    for param in AXES:
        option, unit = OPTION_OF_INPUT[AXES[param]]
        axes.add_argument(option, dest=param, metavar="RANGE", help=f"[{unit}] {_AXIS_HELP}")
    other = st.add_argument_group("the other sizing inputs (one number each; defaults: "
                                  "Table 20.1's aircraft 2)")
    for option, unit in OPTION_OF_INPUT.values():
        param = option.lstrip("-").replace("-", "_")
        if param not in AXES:
            other.add_argument(option, dest=f"design.{param}", metavar="X", help=f"[{unit}]")
    st.add_argument("--wind", default="0,2,4,6", help="[m/s] nominal winds, a comma list "
                    "(default 0,2,4,6)")
    st.add_argument("--flights", default="25", help="the full campaign's flights per wind and "
                    "design (default 25)")
    st.add_argument("--round-flights", default="5", help="flights per wind in one round of "
                    "the sequential test (default 5)")
    st.add_argument("--controller", default="scheduled+go-around",
                    help="chapter | scheduled | scheduled+go-around (default, the best)")
    st.add_argument("--disturbance", default="uniform", help="uniform (default) | dryden | "
                    "none")
    st.add_argument("--turbulence", help="dryden: light | moderate | severe (MIL-F-8785C, "
                    "W20 15, 30, 45 kt), W20 in m/s or auto (default: max(wind, 3 m/s)); a "
                    "comma list flies every design at each, the same seeds at every one, and a "
                    "design meets the threshold only if it does at each (the table adds the "
                    "share landed at each and the envelope's edge W20)")
    st.add_argument("--gust-amplitude", help="uniform: half-width of the samples, a fraction "
                    "of the wind (default 0.3)")
    st.add_argument("--gust-period", help="uniform: seconds between samples (default 2)")
    st.add_argument("--seed", help="master seed (default: drawn and stored with the run)")
    st.add_argument("--threshold", default="0.98", help="landing-success threshold, the "
                    "share on the rails in (0, 1] (default 0.98)")
    st.add_argument("--confidence", default="0.95", help="confidence of the reported Wilson "
                    "interval and of the sequential rule's predicted verdicts (default 0.95)")
    for name, (_column, unit, symbol) in BUDGETS.items():
        st.add_argument("--" + name.replace("_", "-"), dest=name, metavar=unit.upper(),
                        help=f"[{unit}] budget on {symbol}")
    st.add_argument("--objective", default="ground_power", choices=list(OBJECTIVES),
                    help="what the recommended design minimises (ground_power, the default; "
                    "ground_area) or maximises (max_annual_energy, "
                    "max_annual_energy_per_ground_power, max_annual_energy_per_ground_area: "
                    "the power package's annual energy at the site, the landing success "
                    "measured by the study)")
    st.add_argument("--weibull", metavar="A,K", help="the site: Weibull scale [m/s] and shape "
                    "at --reference-height (the table gains each design's annual energy)")
    st.add_argument("--wind-table", metavar="FILE", help="the site: a CSV of wind_speed_ms "
                    "and frequency")
    st.add_argument("--awesio", metavar="FILE", help="the site: an awesIO wind resource file")
    st.add_argument("--reference-height", metavar="M",
                    help="height of the site's wind speeds [m] (100; a wind table's own if it "
                    "has one; an awesIO file's own, which this must then agree with)")
    st.add_argument("--no-sequential", action="store_true", help="fly every design's full "
                    "campaign (no early stop)")
    st.add_argument("--backend", choices=["embedded", "inline", "celery"], default="embedded",
                    help="where the flights run (default embedded: one process per core)")
    st.add_argument("--workers", type=int, help="embedded worker processes (default: cores)")
    st.add_argument("--format", choices=["text", "json", "csv"], default="text")
    st.add_argument("-o", "--output", metavar="FILE", help="write there instead of stdout")
    st.add_argument("--progress", choices=["auto", "always", "never"], default="auto",
                    help="the progress bar on stderr (default auto: when it is a terminal)")
    return parser


def _number_text(option: str, text: str, integer: bool = False) -> float | int:
    try:
        value = int(text) if integer else float(text)
    except ValueError:
        what = "an integer" if integer else "a number"
        raise UsageError(f"{option}={text!r} is not allowed: must be {what}") from None
    if not integer and not math.isfinite(value):
        raise UsageError(f"{option}={text!r} is not allowed: must be a finite number")
    return value


def _winds(text: str) -> list[float]:
    items = text.split(",")
    if any(not item.strip() for item in items):
        raise UsageError(f"--wind={text!r} is not allowed: an empty item in the list")
    return [_number_text("--wind", item.strip()) for item in items]


_INTENSITIES = "light, moderate, severe, auto or W20 in m/s within [0, 40]"


def _intensities(text: str, disturbance: str) -> str | list[str]:
    """``--turbulence``: one intensity as typed, or a comma list of several (Dryden only)."""
    items = [item.strip() for item in text.split(",")]
    if any(not item for item in items):
        raise UsageError(f"--turbulence={text!r} is not allowed: an empty item in the list; "
                         f"each must be {_INTENSITIES}")
    if len(items) == 1:
        return items[0]
    if disturbance != "dryden":
        raise UsageError(f"--turbulence={text!r} is not allowed with --disturbance "
                         f"{disturbance}: several intensities need --disturbance dryden")
    return items


def study_params(args: argparse.Namespace) -> dict:
    """The ``design_study`` job parameters of the parsed command line."""
    from studies.design_study import AXES, BUDGETS

    params: dict = {name: getattr(args, name) for name in AXES
                    if getattr(args, name) is not None}
    design = {key.split(".", 1)[1]: _number_text("--" + key.split(".", 1)[1].replace("_", "-"),
                                                 value)
              for key, value in vars(args).items() if key.startswith("design.")
              and value is not None}
    if design:
        params["design"] = design
    params["wind"] = _winds(args.wind)
    params["flights"] = _number_text("--flights", args.flights, integer=True)
    params["round_flights"] = _number_text("--round-flights", args.round_flights, integer=True)
    params["controller"] = args.controller
    params["disturbance"] = args.disturbance
    if args.turbulence is not None:
        params["turbulence"] = _intensities(args.turbulence, args.disturbance)
    for name in ("gust_amplitude", "gust_period"):
        if getattr(args, name) is not None:
            params[name] = _number_text("--" + name.replace("_", "-"), getattr(args, name))
    if args.seed is not None:
        params["seed"] = _number_text("--seed", args.seed, integer=True)
    params["threshold"] = _number_text("--threshold", args.threshold)
    params["confidence"] = _number_text("--confidence", args.confidence)
    for name in BUDGETS:
        if getattr(args, name) is not None:
            params[name] = _number_text("--" + name.replace("_", "-"), getattr(args, name))
    params["objective"] = args.objective
    site = _site_params(args)
    if site is not None:
        params["site"] = site
    params["sequential"] = not args.no_sequential
    return params


def _site_params(args: argparse.Namespace) -> dict | None:
    """The job's ``site`` of ``--weibull``, ``--wind-table`` or ``--awesio`` (files are read
    here and sent as their bins), or None."""
    from power.errors import PowerInputError
    from power.site import awesio_site, parse_weibull, site_params, table_site

    given = [o for o in ("weibull", "wind_table", "awesio") if getattr(args, o)]
    if len(given) > 1:
        raise UsageError("--" + given[1].replace("_", "-") + ": not allowed with --"
                         + given[0].replace("_", "-") + " (one site)")
    if not given:
        return None
    try:
        height = (None if args.reference_height is None
                  else _number_text("--reference-height", args.reference_height))
        if args.weibull:
            a, k = parse_weibull(args.weibull)
            return {"weibull": [a, k], "reference_height_m": 100.0 if height is None else height}
        if args.wind_table:
            site = table_site(args.wind_table, reference_height_m=height)
        else:
            site = awesio_site(args.awesio)
            if height is not None and height != site.reference_height_m:
                raise UsageError(f"--reference-height={height:g} is not allowed with --awesio: "
                                 f"the file's wind speeds are at {site.reference_height_m:g} m")
    except PowerInputError as err:
        raise UsageError(str(err)) from None
    return site_params(site)


def _option_of(field: str) -> str:
    if field == "site" or field.startswith("site."):
        return "--weibull | --wind-table | --awesio"
    name = field.split(".", 1)[1] if field.startswith("design.") else field
    return "--" + name.replace("_", "-")


def _service(args):
    from jobs import JobService
    from jobs.backends import CeleryBackend, EmbeddedBackend, InlineBackend
    from jobs.store import Store

    store = Store()
    backend = {"embedded": lambda: EmbeddedBackend(store, workers=args.workers),
               "inline": lambda: InlineBackend(store),
               "celery": lambda: CeleryBackend()}[args.backend]()
    return JobService(store, backend)


def _wait(service, job: str, quiet: str) -> dict:
    """Poll the study until it ends, with a progress bar (tqdm) on stderr; Ctrl-C cancels."""
    from tqdm import tqdm

    status = service.status(job)
    # quiet when stderr is not a terminal (a log, a pipe) unless --progress asks for it
    disable = True if quiet == "never" else None if quiet == "auto" else False
    bar = tqdm(total=status["units_total"], unit="run", disable=disable, file=sys.stderr,
               desc="study", dynamic_ncols=True)
    try:
        while status["status"] not in ("succeeded", "failed", "cancelled"):
            time.sleep(0.5)
            status = service.status(job)
            bar.update(int(status["units_done"]) - bar.n)
    except KeyboardInterrupt:
        service.cancel(job)
        while (status := service.status(job))["status"] not in ("failed", "cancelled",
                                                                "succeeded"):
            time.sleep(0.2)
    finally:
        bar.update(int(status["units_done"]) - bar.n)
        bar.close()
    return status


_TEXT_COLUMNS = [
    ("design_index", "#", "{:d}"), ("wingspan_m", "span m", "{:.3g}"),
    ("wing_loading_kg_m2", "W/S kg/m2", "{:.3g}"), ("rail_length_m", "L m", "{:.3g}"),
    ("ground_power_W", "P_g W", "{:,.0f}"), ("ground_area_m2", "A_g m2", "{:,.0f}"),
    ("liftoff_speed_over_v_star", "v/v*", "{:.3f}"),
    ("slide_power_over_eq20_4", "P/P_g", "{:.2f}"),
    ("slide_power_over_eq20_4_factored_plant", "P/fact", "{:.2f}"),
    ("onboard_power_over_eq20_7", "P/P_ob", "{:.2f}"),
    ("circuit_peak_onboard_over_eq20_7", "Pc/P_ob", "{:.2f}"),
    ("flights_flown", "flown", "{:d}"), ("landed_share", "landed", "{:.1%}"),
    ("landed_ci_low", "CI low", "{:.1%}"), ("verdict", "verdict", "{}"),
]


def _cell(value, fmt: str) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    try:
        return fmt.format(int(value) if fmt == "{:d}" else value)
    except (ValueError, TypeError):
        return str(value)


def _text_columns(summary: dict) -> list[tuple[str, str, str]]:
    """The report's columns; a study of several intensities adds the share landed at each
    (``W20 light``, ``W20 5``) and the envelope's edge before the verdict."""
    axis = summary.get("intensities") or []
    columns = _TEXT_COLUMNS
    if summary.get("site") is not None:  # the power package's year at the study's site
        columns = columns[:-1] + [("annual_energy_MWh", "AEP MWh", "{:,.1f}"),
                                  ("capacity_factor", "CF", "{:.3f}"),
                                  ("rated_power_W", "P_rated W", "{:,.0f}"),
                                  ("cut_in_wind_ms", "cut-in", "{:.1f}")] + columns[-1:]
    if not axis:
        return columns

    def head(a: dict) -> str:  # a level's name, auto, or the number in m/s
        w20 = a["w20_ms"]
        return "W20 " + (a["label"] if w20 is None or a["label"].isalpha() else f"{w20:g}")

    added = [(a["landed_share_column"], head(a), "{:.1%}") for a in axis] + [
        ("envelope_edge_w20_ms", "edge m/s", "{:.1f}")]
    return columns[:-1] + added + columns[-1:]


def _intensity_lines(summary: dict) -> list[str]:
    from simulation.turbulence import intensity_label

    axis = summary.get("intensities") or []
    if not axis:
        return []
    threshold = summary.get("envelope_threshold", 0.98)
    return [
        "turbulence: Dryden at " + ", ".join(intensity_label(a["w20_ms"]) for a in axis)
        + "; a design meets the threshold only if it does at every intensity ("
        + ", ".join(f"{a['meets_threshold']} at {a['label']}" for a in axis) + ")",
        f"edge m/s: the W20 where the share landed falls below {100 * threshold:g} % (linear "
        "between the intensities flown); beyond: not below it at any",
    ]


def text_report(summary: dict, designs) -> str:
    """The study as text: its summary lines and one row a design (with several intensities,
    the share landed at each and the envelope's edge)."""
    lines = [summary.get("message", ""),
             f"designs {summary['designs']}, feasible {summary['feasible']}, meeting the "
             f"threshold {summary['meets_threshold']}, in the region {summary['in_region']}",
             f"flights flown {summary['flights_flown']:,}, saved by the sequential rule "
             f"{summary['flights_saved']:,} of {summary['flights_full_campaign']:,}",
             *_intensity_lines(summary), ""]
    columns = _text_columns(summary)
    names = [c for c, _h, _f in columns]
    header = [h for _c, h, _f in columns] + [""]
    rows = []
    for _i, row in designs.iterrows():
        cells = [_cell(row.get(c), f) for c, _h, f in columns]
        if "envelope_edge_w20_ms" in names and (row.get("flights_flown") or 0) > 0:
            edge = names.index("envelope_edge_w20_ms")  # flown, never below the threshold
            cells[edge] = "beyond" if cells[edge] == "-" else cells[edge]
        marks = ("recommended" if row.get("recommended") else
                 "in region" if row.get("in_region") else
                 ("over " + row["limited_by"]) if row.get("limited_by") else "")
        rows.append(cells + [marks])
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]
    for r in [header, *rows]:
        lines.append("  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)).rstrip())
    return "\n".join(lines) + "\n"


def _write(text: str, path: str | None) -> None:
    if path:
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


def main(argv: list[str] | None = None) -> int:
    from jobs import JobParamsError

    try:
        args = _parser().parse_args(argv)
        params = study_params(args)
        if args.workers is not None and args.workers < 1:
            raise UsageError(f"--workers={args.workers} is not allowed: must be >= 1")
    except UsageError as err:
        print(f"python -m studies study: {err}", file=sys.stderr)
        return 2
    service = _service(args)
    try:
        try:
            job = service.submit("design_study", params)
        except JobParamsError as err:
            message = str(err).replace(err.field, _option_of(err.field), 1)
            print(f"python -m studies study: {message}", file=sys.stderr)
            return 2
        status = _wait(service, job, args.progress)
        if status["status"] == "failed":
            print(f"python -m studies study: the study failed: {status['error']}",
                  file=sys.stderr)
            return 1
        res = service.result(job)
        designs = res.tables.get("designs")
        if args.format == "csv":
            _write(designs.to_csv(index=False), args.output)
        elif args.format == "json":
            _write(json.dumps({"id": job, "status": status["status"], "params": res.params,
                               "summary": res.summary,
                               "designs": json.loads(designs.to_json(orient="records"))},
                              indent=1) + "\n", args.output)
        else:
            _write(f"study {job} ({status['status']})\n" + text_report(res.summary, designs),
                   args.output)
        return 0 if status["status"] == "succeeded" else 1
    finally:
        service.close()
