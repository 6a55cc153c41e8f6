"""Command line of the sizing model: ``python -m sizing table | fig204 | sweep | solve |
sensitivity``.

Bad input never shows a traceback: one line on stderr naming the input, then exit status 2.
"""

from __future__ import annotations

import json
import math
import sys
from dataclasses import fields
from pathlib import Path

import numpy as np
import pandas as pd

from .cli_common import OPTION_OF_INPUT, CliError
from .cli_common import Parser as _Parser
from .cli_common import cell as _cell
from .cli_common import text_table as _text_table
from .cli_sensitivity import add_parser as add_sensitivity
from .cli_sensitivity import run as run_sensitivity
from .compare import QUANTITY_UNITS, fig204_frame, table201, table201_comparison
from .inputs import SizingInputError, SizingInputs
from .solve import BUDGETS, FREE_INPUTS, SEARCH_RANGES, SolveError, solve
from .sweep import sweep

__all__ = ["main", "parse_range", "OPTION_OF_INPUT"]

def parse_range(text: str, name: str) -> np.ndarray:
    """``VALUE`` or ``START:STOP:STEP`` (STOP included when it falls on the grid) -> values."""
    parts = text.split(":")
    try:
        numbers = [float(p) for p in parts]
    except ValueError:
        raise CliError(f"{name}={text!r} is not allowed: must be a number VALUE or a range "
                       "START:STOP:STEP") from None
    if len(numbers) == 1:
        values = np.array(numbers)
    elif len(numbers) == 3:
        start, stop, step = numbers
        if not all(math.isfinite(v) for v in numbers):
            raise CliError(f"{name}={text!r} is not allowed: range bounds must be finite")
        if step <= 0:
            raise CliError(f"{name}={text!r} is not allowed: STEP must be > 0")
        if stop < start:
            raise CliError(f"{name}={text!r} is not allowed: the range is reversed "
                           "(STOP must be >= START)")
        count = (stop - start) / step
        if count > 4e6:
            raise CliError(f"{name}={text!r} is not allowed: more than 4,000,000 values")
        n = int(math.floor(count + 1e-9)) + 1
        values = start + step * np.arange(n)
    else:
        raise CliError(f"{name}={text!r} is not allowed: must be VALUE or START:STOP:STEP")
    return values


def _build_parser() -> _Parser:
    parser = _Parser(prog="python -m sizing", description="Take-off sizing, Eqs. (20.1)-(20.8).")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    form_help = ("printed form of Eq. (20.4): 'expanded' (default; Table 20.1 follows it) or "
                 "'factored' (drag term v* F_D, half as large)")

    table = sub.add_parser("table", help="Table 20.1: ours beside the chapter's printed values")
    table.add_argument("--format", choices=["text", "csv", "json", "markdown"], default="text")
    table.add_argument("--ground-power-form", choices=["expanded", "factored"],
                       default="expanded", help=form_help)

    fig = sub.add_parser("fig204", help="Fig. 20.4: P_g and P_ob against wing loading")
    fig.add_argument("--format", choices=["text", "csv", "json", "markdown"], default="text")
    fig.add_argument("--plot", metavar="FILE.html", help="also write the figure as HTML")
    fig.add_argument("--points", type=int, default=24, help="wing loadings per panel (2 to 25)")
    fig.add_argument("--ground-power-form", choices=["expanded", "factored"],
                     default="expanded", help=form_help)

    sw = sub.add_parser("sweep", help="the full grid of the given inputs",
                        description="Every input takes VALUE or START:STOP:STEP (STOP included "
                        "when it falls on the grid); the sweep is the full grid of all ranges.")
    _grid_options(sw, form_help)

    so = sub.add_parser("solve", help="the largest or smallest wing loading, wingspan or rail "
                        "length within budgets, for every point of a grid of the other inputs",
                        description="For every point of the grid of the other inputs (each "
                        "VALUE or START:STOP:STEP), the largest (--max) or smallest (--min) "
                        "value of the --for input that keeps every budget and a solution of "
                        "the dm fixed point (Eqs. 20.1-20.8).")
    so.add_argument("--for", dest="free", required=True, choices=list(FREE_INPUTS),
                    help="the input solved for")
    way = so.add_mutually_exclusive_group(required=True)
    way.add_argument("--max", dest="direction", action="store_const", const="max")
    way.add_argument("--min", dest="direction", action="store_const", const="min")
    for name, (_column, symbol, unit) in BUDGETS.items():
        so.add_argument("--" + name.replace("_", "-"), dest=name, metavar=unit.upper(),
                        help=f"[{unit}] budget: {symbol} at most this")
    so.add_argument("--within", metavar="LO:HI", help="the interval searched for the solved "
                    "input (default: " + ", ".join(
                        f"{k} {SEARCH_RANGES[v][0]:g}:{SEARCH_RANGES[v][1]:g}"
                        for k, v in FREE_INPUTS.items()) + ")")
    _grid_options(so, form_help)
    add_sensitivity(sub)
    return parser


def _grid_options(parser, form_help: str) -> None:
    """Every sizing input as a RANGE option, the Eq. (20.4) form, the format and the output
    (``sweep`` and ``solve`` share them)."""
    defaults = SizingInputs()
    for f in fields(SizingInputs):
        option, unit = OPTION_OF_INPUT[f.name]
        parser.add_argument(option, dest=f.name, metavar="RANGE",
                            help=f"[{unit}] default {getattr(defaults, f.name):g}")
    parser.add_argument("--ground-power-form", choices=["expanded", "factored"],
                        default="expanded", help=form_help)
    parser.add_argument("--format", choices=["csv", "json"], default="csv")
    parser.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of stdout")


def _json_records(frame: pd.DataFrame) -> str:
    return frame.to_json(orient="records", double_precision=15)


def _markdown(frame: pd.DataFrame) -> str:
    cols = [str(c) for c in frame.columns]
    lines = ["| " + " | ".join(cols) + " |", "|" + "|".join("---" for _ in cols) + "|"]
    for row in frame.itertuples(index=False):
        lines.append("| " + " | ".join(_cell(v) for v in row) + " |")
    return "\n".join(lines)


def _table_display(form: str) -> pd.DataFrame:
    """Table 20.1 in the chapter's units: a row per quantity; ours, chapter, diff per aircraft."""
    long = table201_comparison(form)
    rows = []
    for quantity, (label, unit, scale) in QUANTITY_UNITS.items():
        row = {"quantity": f"{label} ({unit})"}
        for aircraft, part in long[long["quantity"] == quantity].groupby("aircraft", sort=False):
            r = part.iloc[0]
            row[f"{aircraft} ours"] = _plain(r["ours"] * scale)
            row[f"{aircraft} chapter"] = "" if r["chapter"] is None or pd.isna(r["chapter"]) \
                else _plain(r["chapter"] * scale)
            diff = r["relative_difference"]
            row[f"{aircraft} diff"] = "" if diff is None or pd.isna(diff) else (
                "0.0%" if abs(diff) < 0.0005 else f"{diff:+.1%}")
        rows.append(row)
    return pd.DataFrame(rows)


def _plain(value: float) -> str:
    """A figure as a reader writes it: three significant digits, never an exponent
    (1200, 31.0, 0.0123)."""
    if value == 0 or not math.isfinite(value):
        return f"{value:g}"
    digits = max(0, 2 - int(math.floor(math.log10(abs(value)))))
    return f"{round(value, digits):,.{digits}f}"


def _cmd_table(args) -> str:
    if args.format == "json":
        ours = table201(args.ground_power_form)
        long = table201_comparison(args.ground_power_form)
        records = []
        for rec in json.loads(_json_records(ours)):
            part = long[long["aircraft"] == rec["aircraft"]]
            rec["chapter"] = {q: c for q, c in zip(part["quantity"], part["chapter"], strict=True)
                              if c is not None and not pd.isna(c)}
            rec["relative_difference"] = {
                q: d for q, d in zip(part["quantity"], part["relative_difference"], strict=True)
                if d is not None and not pd.isna(d)}
            records.append(rec)
        return json.dumps(records, indent=2)
    if args.format == "csv":
        return table201_comparison(args.ground_power_form).to_csv(index=False)
    display = _table_display(args.ground_power_form)
    if args.format == "markdown":
        return _markdown(display)
    note = ("Table 20.1, Eqs. (20.1)-(20.8); E_batt = 150 Wh/kg and E_mot = 2.8 kW/kg are "
            f"assumptions; Eq. (20.4) in its {args.ground_power_form} form.\n"
            "The chapter rounds to whole units; its v* is computed with m alone.\n\n")
    return note + _text_table(display)


def _cmd_fig204(args) -> str:
    if not 2 <= args.points <= 100_000:
        raise CliError(f"--points={args.points} is not allowed: must be 2 to 100000")
    frame = fig204_frame(args.points, args.ground_power_form)
    if args.plot:
        from .plots import fig204_figure

        # plotly.js inside the file: the page works offline
        fig204_figure(frame).write_html(args.plot, include_plotlyjs=True)
    cols = ["panel", "wingspan_m", "wing_loading_kg_m2", "mech_power_W", "ground_power_W",
            "onboard_power_W", "ground_power_frac", "onboard_power_frac", "added_mass_kg",
            "feasible"]
    frame = frame[cols]
    return {"csv": lambda: frame.to_csv(index=False), "json": lambda: _json_records(frame),
            "markdown": lambda: _markdown(frame), "text": lambda: _text_table(frame)}[
        args.format]()


def _cmd_sweep(args) -> str:
    axes = {}
    for f in fields(SizingInputs):
        text = getattr(args, f.name)
        if text is not None:
            axes[f.name] = parse_range(text, OPTION_OF_INPUT[f.name][0])
    frame = sweep(None, args.ground_power_form, **axes)
    text = frame.to_csv(index=False) if args.format == "csv" else _json_records(frame)
    if args.output:
        Path(args.output).write_text(text)
        return ""
    return text


def _positive(option: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise CliError(f"{option}={text!r} is not allowed: must be a number") from None
    if not (math.isfinite(value) and value > 0):
        raise CliError(f"{option}={text!r} is not allowed: must be a finite number > 0")
    return value


def _cmd_solve(args) -> str:
    column = FREE_INPUTS[args.free]
    if getattr(args, column) is not None:
        raise CliError(f"{OPTION_OF_INPUT[column][0]} is not allowed with --for {args.free}: "
                       "it is the input solved for (give its search interval as --within)")
    budgets = {name: _positive("--" + name.replace("_", "-"), getattr(args, name))
               for name in BUDGETS if getattr(args, name) is not None}
    within = None
    if args.within is not None:
        parts = args.within.split(":")
        if len(parts) != 2:
            raise CliError(f"--within={args.within!r} is not allowed: must be LO:HI")
        within = (_positive("--within", parts[0]), _positive("--within", parts[1]))
        if within[0] >= within[1]:
            raise CliError(f"--within={args.within!r} is not allowed: LO must be < HI")
    axes = {}
    for f in fields(SizingInputs):
        text = getattr(args, f.name)
        if text is not None:
            axes[f.name] = parse_range(text, OPTION_OF_INPUT[f.name][0])
    try:
        frame = solve(None, args.free, args.direction, budgets, within, args.ground_power_form,
                      **axes)
    except SolveError as err:
        raise CliError(str(err)) from None
    text = frame.to_csv(index=False) if args.format == "csv" else _json_records(frame)
    if args.output:
        Path(args.output).write_text(text)
        return ""
    return text


def main(argv: list[str] | None = None) -> int:
    try:
        args = _build_parser().parse_args(argv)
        text = {"table": _cmd_table, "fig204": _cmd_fig204, "sweep": _cmd_sweep,
                "solve": _cmd_solve, "sensitivity": run_sensitivity}[args.command](args)
    except CliError as err:
        message = str(err)
        prefix = "python -m sizing"
        print(message if message.startswith(prefix) else f"{prefix}: {message}", file=sys.stderr)
        return 2
    except SizingInputError as err:
        option = OPTION_OF_INPUT.get(err.name, (err.name,))[0]
        value = f"{err.value:g}" if isinstance(err.value, float) else err.value
        print(f"python -m sizing: {option}={value} is not allowed: must be "
              f"{err.allowed}", file=sys.stderr)
        return 2
    except OSError as err:
        print(f"python -m sizing: cannot write {err.filename}: {err.strerror}", file=sys.stderr)
        return 2
    except ArithmeticError:  # a single design's scalars overflow in Python's arithmetic
        print("python -m sizing: the inputs overflow the sizing (a value far outside any "
              "aircraft's range, e.g. 1e300); give values of a real design", file=sys.stderr)
        return 2
    if text:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
    return 0

