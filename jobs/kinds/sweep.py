"""The ``sweep`` kind: a large grid of sizing inputs (Eqs. 20.1-20.8), one row a design, in
chunks of :data:`SWEEP_CHUNK_DESIGNS`; and the grid helpers the yield map and ``POST /solve``
share (:func:`sizing_options`, :func:`sweep_axis`, :func:`sweep_designs`)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from .base import ChunkOutput, JobKind, JobParamsError, check_keys, choice

__all__ = ["SWEEP", "MAX_DESIGNS", "SWEEP_CHUNK_DESIGNS", "SWEEP_BLOCK_DESIGNS",
           "sizing_options", "sizing_job_param", "sweep_grid_shape", "sweep_axis", "sweep_size",
           "sweep_designs", "sweep_schema"]

#: at most this many designs in one sweep job (the sizing package's own limit)
MAX_DESIGNS = 4_000_000
#: designs sized per sweep chunk (and per cancel check inside a chunk)
SWEEP_CHUNK_DESIGNS = 200_000
SWEEP_BLOCK_DESIGNS = 50_000


def sizing_options() -> dict[str, str]:
    """Job parameter name -> SizingInputs field: the CLI option without '--', '-' -> '_'."""
    from sizing.cli import OPTION_OF_INPUT

    return {option.lstrip("-").replace("-", "_"): name
            for name, (option, _unit) in OPTION_OF_INPUT.items()}


def sizing_job_param(field_name: str) -> str:
    """The sweep job's parameter for a ``SizingInputs`` field (``wingspan_m`` -> ``wingspan``)."""
    return {v: k for k, v in sizing_options().items()}[field_name]


def sweep_grid_shape(params: dict) -> tuple[int, ...]:
    """Points per given parameter, in the grid's order (first slowest): the designs table's
    row ``i`` is ``numpy.unravel_index(i, shape)`` of the normalised ``params``."""
    return tuple(v.size for v in _sweep_axes(params).values())


def sweep_axis(param: str, field_name: str, value: object) -> tuple[object, np.ndarray]:
    """One sweep parameter -> (normalised JSON value, values)."""
    from sizing import SizingInputError, SizingInputs
    from sizing.cli import CliError, parse_range

    if isinstance(value, str):
        try:
            values = parse_range(value.strip(), param)
        except CliError as err:
            raise JobParamsError(param, str(err)) from None
        normal: object = value.strip()
    elif isinstance(value, list):
        if not value or len(value) > 100_000:
            raise JobParamsError(param, f"{param} is not allowed: a list must hold 1 to "
                                 "100,000 numbers")
        for v in value:
            if isinstance(v, bool) or not isinstance(v, int | float):
                raise JobParamsError(param, f"{param}={v!r} is not allowed: list items must "
                                     "be numbers")
        values = np.asarray(value, dtype=float)
        normal = [float(v) for v in value]
    elif isinstance(value, int | float) and not isinstance(value, bool):
        values = np.asarray([float(value)])
        normal = float(value)
    else:
        raise JobParamsError(param, f"{param}={value!r} is not allowed: must be a number, a "
                             "'START:STOP:STEP' string or a list of numbers")
    try:
        SizingInputs(**{field_name: values})
    except SizingInputError as err:
        shown = f"{err.value:g}" if isinstance(err.value, float) else repr(err.value)
        raise JobParamsError(param, f"{param}={shown} is not allowed: must be {err.allowed}") \
            from None
    return normal, values


def _sweep_validate(params: Mapping[str, Any]) -> dict:
    options = sizing_options()
    check_keys(params, [*options, "ground_power_form"])
    out: dict[str, Any] = {}
    n = 1
    for param, field_name in options.items():
        if param in params and params[param] is not None:
            out[param], values = sweep_axis(param, field_name, params[param])
            n *= values.size
            if n > MAX_DESIGNS:
                raise JobParamsError(param, f"the sweep grid is too large with {param}: more "
                                     f"than {MAX_DESIGNS:,} designs")
    out["ground_power_form"] = choice("ground_power_form",
                                      params.get("ground_power_form", "expanded"),
                                      ["expanded", "factored"])
    return out


def _sweep_axes(params: dict) -> dict[str, np.ndarray]:
    options = sizing_options()
    axes = {}
    for param, field_name in options.items():
        if param in params:
            _, axes[field_name] = sweep_axis(param, field_name, params[param])
    return axes


def sweep_size(params: dict) -> int:
    return int(np.prod([v.size for v in _sweep_axes(params).values()], dtype=np.int64))


def _sweep_plan(params: dict) -> list:
    n = sweep_size(params)
    return [[s, min(s + SWEEP_CHUNK_DESIGNS, n)] for s in range(0, n, SWEEP_CHUNK_DESIGNS)]


def sweep_designs(params: dict, start: int, stop: int) -> pd.DataFrame:
    """Rows ``start:stop`` of the full grid of ``params`` (first axis slowest), as ``sweep``."""
    from sizing import SizingInputs, sweep

    axes = _sweep_axes(params)
    shape = tuple(v.size for v in axes.values())
    index = np.unravel_index(np.arange(start, stop), shape) if axes else ()
    designs = {name: values[i] for (name, values), i in zip(axes.items(), index, strict=True)}
    return sweep(SizingInputs(**designs), params["ground_power_form"])


_SWEEP_SUMMARY = ("ground_power_W", "onboard_power_W", "added_mass_kg", "takeoff_speed_ms",
                  "ground_area_m2")


def _sweep_run_chunk(params, chunk, progress, should_cancel) -> ChunkOutput:
    start, stop = chunk
    frames = []
    done = 0
    for s in range(start, stop, SWEEP_BLOCK_DESIGNS):
        if should_cancel():
            break
        frame = sweep_designs(params, s, min(s + SWEEP_BLOCK_DESIGNS, stop))
        frames.append(frame)
        done += len(frame)
        progress(done)
    designs = pd.concat(frames, ignore_index=True) if frames else sweep_designs(
        params, start, start + 1).iloc[:0]
    feasible = designs[designs["feasible"]]
    summary: dict[str, Any] = {"designs": len(designs), "feasible_designs": len(feasible)}
    for col in _SWEEP_SUMMARY:
        summary[f"{col}_min"] = float(feasible[col].min()) if len(feasible) else None
        summary[f"{col}_max"] = float(feasible[col].max()) if len(feasible) else None
    return ChunkOutput(tables={"designs": designs}, summary=summary, units=len(designs),
                       partial=done < stop - start)


def _sweep_summarize(params, summaries, load_table) -> dict:
    out: dict[str, Any] = {"designs": sum(s["designs"] for s in summaries),
                           "feasible_designs": sum(s["feasible_designs"] for s in summaries)}
    out["infeasible_designs"] = out["designs"] - out["feasible_designs"]
    for col in _SWEEP_SUMMARY:
        lows = [s[f"{col}_min"] for s in summaries if s.get(f"{col}_min") is not None]
        highs = [s[f"{col}_max"] for s in summaries if s.get(f"{col}_max") is not None]
        out[f"{col}_min"] = min(lows) if lows else None
        out[f"{col}_max"] = max(highs) if highs else None
    return out


def sweep_schema() -> dict:
    from sizing.cli import OPTION_OF_INPUT
    from sizing.inputs import INPUT_RULES

    props = {}
    for name, (option, unit) in OPTION_OF_INPUT.items():
        lo, lo_in, hi, hi_in, _inf_ok = INPUT_RULES[name]
        number: dict[str, Any] = {"type": "number", ("minimum" if lo_in else "exclusiveMinimum"):
                                  lo}
        if math.isfinite(hi):
            number["maximum" if hi_in else "exclusiveMaximum"] = hi
        props[option.lstrip("-").replace("-", "_")] = {
            "oneOf": [number, {"type": "string", "pattern": r"^\s*[^:]+(:[^:]+:[^:]+)?\s*$"},
                      {"type": "array", "items": number, "minItems": 1}],
            "description": f"[{unit}] VALUE, 'START:STOP:STEP' (STOP included on the grid) "
                           "or a list of values"}
    props["ground_power_form"] = {"type": "string", "enum": ["expanded", "factored"]}
    return {"type": "object", "properties": props, "additionalProperties": False}


SWEEP = JobKind(
    name="sweep", description="full grid of sizing inputs, Eqs. (20.1)-(20.8); one row a design",
    validate=_sweep_validate, plan=_sweep_plan, run_chunk=_sweep_run_chunk,
    summarize=_sweep_summarize, units=lambda params, chunk: chunk[1] - chunk[0],
    unit_name="designs", primary_table="designs", params_schema=sweep_schema())
