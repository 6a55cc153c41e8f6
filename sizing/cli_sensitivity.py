"""``python -m sizing sensitivity``: Sobol' indices and uncertainty bands on the command line.

``--vary NAME=LO:HI[:DISTRIBUTION],...`` names the uncertain inputs by their sweep options
without the dashes (``battery-energy-density=100:250``); ``NAME=30%`` is +/- 30 % of the
design's value. ``--report indices`` (one design), ``table201`` or ``fig204`` (the chapter's
table and figure with bands).
"""

from __future__ import annotations

import json
import math
from dataclasses import fields, replace

import numpy as np
import pandas as pd

from .cli_common import OPTION_OF_INPUT, CliError, text_table
from .inputs import SizingInputError, SizingInputs
from .sensitivity import (
    DEFAULT_SAMPLES,
    DEFAULT_UNCERTAIN,
    DISTRIBUTIONS,
    SENSITIVITY_OUTPUTS,
    SizingSensitivity,
    Uncertain,
    fig204_bands,
    relative,
    sizing_sensitivity,
    table201_bands,
)

__all__ = ["add_parser", "run", "parse_vary", "design_of", "int_option", "spelling",
           "indices_text_lines", "result_json", "inputs_json"]


def _options() -> dict[str, tuple[str, str]]:
    return OPTION_OF_INPUT


def _names() -> dict[str, str]:
    return {option[2:]: name for name, (option, _unit) in _options().items()}


def add_parser(sub, *, reports: bool = True, samples: int = DEFAULT_SAMPLES,
               what: str = "P_g, P_ob, dm, A_g and v*"):
    """The ``sensitivity`` subcommand's options (every sizing input as a single VALUE), and the
    parser; ``reports``: with ``--report`` (the sizing's own command), ``samples`` the default
    N, ``what`` the outputs its help names."""
    p = sub.add_parser(
        "sensitivity", help=f"Sobol' indices of {what} over uncertain inputs, and their "
        "5-50-95 %% bands",
        description="Global sensitivity (Eqs. 20.1-20.8 at every sample): Saltelli sampling and "
        "Sobol' first-order (S1) and total (ST) indices with 95 %% bootstrap intervals. "
        "Uncertain inputs: --vary NAME=LO:HI[:DISTRIBUTION] or NAME=P%% (+/- P %% of the "
        "design's value), NAME the sweep option without '--'; by default "
        + ", ".join(f"{_option_of(u.name)}={u.low:g}:{u.high:g}" for u in DEFAULT_UNCERTAIN)
        + ". Distributions: " + "; ".join(f"{k}: {v}" for k, v in DISTRIBUTIONS.items()) + ".")
    defaults = SizingInputs()
    for f in fields(SizingInputs):
        option, unit = _options()[f.name]
        p.add_argument(option, dest=f.name, metavar="VALUE",
                       help=f"[{unit}] default {getattr(defaults, f.name):g}")
    p.add_argument("--design", metavar="FILE", help="the design's inputs from a JSON file "
                   "(what `sweep --format json` prints for one design); options given too "
                   "override it")
    p.add_argument("--vary", metavar="NAME=LO:HI,...", help="the uncertain inputs")
    p.add_argument("--distribution", default="uniform", help="the distribution of every "
                   "--vary input that names none: " + ", ".join(DISTRIBUTIONS))
    p.add_argument("--samples", default=str(samples), metavar="N",
                   help=f"Saltelli rows N, a power of 2; default {samples}")
    p.add_argument("--seed", default="0", metavar="S", help="seed of the scrambled Sobol' "
                   "sequence and the bootstrap")
    if reports:
        p.add_argument("--report", choices=["indices", "table201", "fig204"],
                       default="indices", help="indices: one design's indices and bands; "
                       "table201 / fig204: the chapter's Table 20.1 / Fig. 20.4 with the "
                       "bands of the uncertain inputs")
        p.add_argument("--ground-power-form", choices=["expanded", "factored"],
                       default="expanded")
    p.add_argument("--format", choices=["text", "json", "csv"], default="text")
    p.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of stdout")
    return p


def _option_of(name: str) -> str:
    return _options()[name][0][2:]


def parse_vary(text: str | None, design: SizingInputs, distribution: str) -> list[Uncertain]:
    """``NAME=LO:HI[:DIST],NAME=P%`` -> the uncertain inputs (defaults when ``text`` is None)."""
    if distribution not in DISTRIBUTIONS:
        raise CliError(f"--distribution={distribution!r} is not allowed: must be one of "
                       + ", ".join(DISTRIBUTIONS))
    if text is None:
        reasons = [replace(u, distribution=distribution) for u in DEFAULT_UNCERTAIN]
        return reasons
    names, out = _names(), []
    default_reason = {u.name: u.reason for u in DEFAULT_UNCERTAIN}
    for item in (t.strip() for t in text.split(",")):
        key, sep, spec = item.partition("=")
        if not sep or not spec:
            raise CliError(f"--vary {item!r} is not allowed: must be NAME=LO:HI[:DISTRIBUTION] "
                           "or NAME=P%")
        if key not in names:
            raise CliError(f"--vary {key!r} is not allowed: must be one of "
                           + ", ".join(names))
        name = names[key]
        parts = spec.split(":")
        dist = distribution
        if parts[-1] and not _is_number(parts[-1]) and not parts[-1].endswith("%"):
            dist = parts.pop()
            if dist not in DISTRIBUTIONS:
                raise CliError(f"--vary {key}={spec} is not allowed: the distribution must be "
                               "one of " + ", ".join(DISTRIBUTIONS))
        reason = default_reason.get(name, "stated on the command line")
        if len(parts) == 1 and parts[0].endswith("%"):
            frac = _number(parts[0][:-1].lstrip("+-±"), f"--vary {key}={spec}")
            if not 0 < frac < 100:
                raise CliError(f"--vary {key}={spec} is not allowed: P% must be > 0 and < 100")
            u = relative(name, frac / 100.0, design, dist, f"+/- {frac:g} % of the design's "
                         "value")
        elif len(parts) == 2:
            lo, hi = (_number(x, f"--vary {key}={spec}") for x in parts)
            u = Uncertain(name, lo, hi, dist, reason)
        else:
            raise CliError(f"--vary {key}={spec} is not allowed: must be LO:HI[:DISTRIBUTION] "
                           "or P%")
        out.append(u)
    return out


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _number(text: str, where: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise CliError(f"{where} is not allowed: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise CliError(f"{where} is not allowed: the bounds must be finite")
    return value


def int_option(text: str, option: str, lo: int) -> int:
    try:
        value = int(text)
    except ValueError:
        raise CliError(f"{option}={text!r} is not allowed: must be an integer") from None
    if value < lo:
        raise CliError(f"{option}={value} is not allowed: must be >= {lo}")
    return value


def design_of(args) -> SizingInputs:
    values = {}
    if args.design:
        try:
            doc = json.loads(open(args.design).read() if args.design != "-" else "")
        except OSError as err:
            raise CliError(f"--design: cannot read {args.design!r}: {err.strerror}") from None
        except ValueError as err:
            raise CliError(f"--design: {args.design!r} is not JSON ({err})") from None
        if isinstance(doc, list) and len(doc) == 1:
            doc = doc[0]
        if not isinstance(doc, dict):
            raise CliError(f"--design: {args.design!r} must hold one design (a JSON object)")
        known = {f.name for f in fields(SizingInputs)}
        values = {k: float(v) for k, v in doc.items() if k in known and v is not None}
    for f in fields(SizingInputs):
        text = getattr(args, f.name)
        if text is not None:
            values[f.name] = _number(text, f"{_options()[f.name][0]}={text}")
    return SizingInputs(**values)


def _clean(value):
    if isinstance(value, float | np.floating):
        return None if not math.isfinite(value) else float(value)
    if isinstance(value, np.bool_ | bool):
        return bool(value)
    return value


def _indices_json(res: SizingSensitivity) -> dict:
    outputs = {name: result_json(r, *SENSITIVITY_OUTPUTS.get(name, ("feasible", "share")))
               for name, r in res.results.items()}
    return {"design": {k: float(np.asarray(v)) for k, v in res.design.arrays().items()},
            "samples": res.rows, "designs_sized": res.designs_sized, "seed": res.seed,
            "infeasible_share": res.infeasible_share,
            "inputs": inputs_json(res.uncertain),
            "outputs": outputs,
            "bands": [{k: _clean(v) for k, v in row.items()}
                      for row in res.bands.to_dict(orient="records")]}


def indices_text_lines(results: dict, symbols: dict[str, tuple[str, str]]) -> list[str]:
    """Per output, its inputs ranked by total index with the intervals (``symbols``: output ->
    (symbol, unit))."""
    lines = []
    for name, r in results.items():
        symbol, unit = symbols.get(name, ("feasible", "share"))
        lines.append("")
        head = f"{symbol} [{unit}] ({name})"
        if r.constant:
            lines.append(f"{head}: constant, no varied input moves it (every index 0)")
            continue
        if r.rows_used < r.rows_total:
            head += f", over the {r.rows_used} of {r.rows_total} rows with every design feasible"
        lines.append(head + ", ranked by ST:")
        for k in np.argsort(-np.nan_to_num(r.ST, nan=-1.0)):
            lines.append(f"  {_option_of(r.inputs[k]):<28} ST {r.ST[k]:6.3f} +/- "
                         f"{r.ST_conf[k]:.3f}   S1 {r.S1[k]:6.3f} +/- {r.S1_conf[k]:.3f}")
    return lines


def result_json(r, symbol: str, unit: str) -> dict:
    """One output's indices as the JSON lists them."""
    entry = {"symbol": symbol, "unit": unit, "rows_used": r.rows_used,
             "rows_total": r.rows_total, "constant": r.constant,
             "indices": {i: {"S1": _clean(r.S1[k]), "S1_conf": _clean(r.S1_conf[k]),
                             "ST": _clean(r.ST[k]), "ST_conf": _clean(r.ST_conf[k])}
                         for k, i in enumerate(r.inputs)}}
    if r.S2 is not None:
        entry["S2"] = {f"{r.inputs[j]}*{r.inputs[k]}": {
            "S2": _clean(r.S2[j, k]), "S2_conf": _clean(r.S2_conf[j, k])}
            for j in range(len(r.inputs)) for k in range(j + 1, len(r.inputs))}
    return entry


def inputs_json(uncertain) -> list[dict]:
    """The uncertain inputs as the JSON lists them."""
    return [{"name": u.name, "option": _option_of(u.name), "low": u.low, "high": u.high,
             "distribution": u.distribution, "reason": u.reason} for u in uncertain]


def _indices_text(res: SizingSensitivity) -> str:
    lines = [f"Sobol' indices of the sizing (Eqs. 20.1-20.8), Saltelli N = {res.rows} "
             f"({res.designs_sized:,} designs), seed {res.seed}; 95 % bootstrap intervals.",
             f"Infeasible samples (no dm fixed point): {res.infeasible_share:.1%}."]
    lines.append("Uncertain inputs: " + "; ".join(
        f"{_option_of(u.name)} {u.distribution} {u.low:g}:{u.high:g}" for u in res.uncertain))
    lines += indices_text_lines(res.results, SENSITIVITY_OUTPUTS)
    lines.append("")
    lines.append("Bands over the sample's A and B draws (feasible designs):")
    for b in res.bands.itertuples(index=False):
        symbol, unit = SENSITIVITY_OUTPUTS[b.output]
        lines.append(f"  {symbol:<5} [{unit}]  5 %: {b.p5:.4g}  50 %: {b.p50:.4g}  95 %: "
                     f"{b.p95:.4g}")
    return "\n".join(lines)


def _frame_text(frame: pd.DataFrame, note: str) -> str:
    return note + "\n\n" + text_table(frame)


def run(args) -> str:
    """The ``sensitivity`` subcommand's output text; a bad input is a one-line ``CliError``."""
    try:
        return _run(args)
    except SizingInputError as err:
        raise CliError(f"{spelling(err)} is not allowed: must be {err.allowed}") from None


def spelling(err: SizingInputError) -> str:
    """How the command line spells the input a :class:`SizingInputError` names, with its value."""
    value = f"{err.value:g}" if isinstance(err.value, float) else str(err.value)
    if err.name in _options():
        if isinstance(err.value, str):  # a --vary range or distribution
            return f"--vary {_option_of(err.name)}={value}"
        return f"{_options()[err.name][0]}={value}"
    if err.name == "samples":
        return f"--samples={value}"
    return f"--{err.name.replace('_', '-')}={value}"


def _run(args) -> str:
    design = design_of(args)
    uncertain = parse_vary(args.vary, design, args.distribution)
    rows = int_option(args.samples, "--samples", 8)
    seed = int_option(args.seed, "--seed", 0)
    form = args.ground_power_form
    if args.report == "indices":
        res = sizing_sensitivity(design, uncertain, rows, seed, ground_power_form=form)
        if args.format == "json":
            return json.dumps(_indices_json(res), indent=2)
        if args.format == "csv":
            return res.frame().to_csv(index=False)
        return _indices_text(res)
    if args.report == "table201":
        frame = table201_bands(uncertain, rows, seed, form)
        note = ("Table 20.1 with the 5-50-95 % bands of the uncertain inputs ("
                + ", ".join(f"{_option_of(u.name)} {u.low:g}:{u.high:g}" for u in uncertain)
                + f"; {rows} draws): is the chapter's printed value inside the band?")
    else:
        frame = fig204_bands(uncertain, draws=rows, seed=seed, ground_power_form=form)
        note = "Fig. 20.4 with the 5-50-95 % bands of the uncertain inputs"
    if args.format == "json":
        return frame.to_json(orient="records", double_precision=15)
    if args.format == "csv":
        return frame.to_csv(index=False)
    return _frame_text(frame, note)
