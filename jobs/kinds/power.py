"""What a design yields, over HTTP and as a job (the :mod:`power` package).

- ``POST /api/power-curve`` (:func:`power_curve_request`): one design's optimised (or fixed)
  power curve, its landmarks and, with a ``site``, its year; answered at once (about 0.2 s).
- the ``yield_map`` job kind: the annual energy, capacity factor, rated power and cut-in of
  every design of a grid at one site (:func:`power.maps.annual_energy_map`), in chunks of
  :data:`YIELD_CHUNK_DESIGNS`.

Bad input raises :class:`jobs.kinds.base.JobParamsError` naming the field.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from power.jsonsafe import json_safe

from .base import ChunkOutput, JobKind, JobParamsError, check_keys
from .sweep import sizing_options, sweep_axis, sweep_designs, sweep_schema, sweep_size

__all__ = ["power_curve_request", "POWER_CURVE_KEYS", "YIELD_MAP", "YIELD_CHUNK_DESIGNS",
           "MAX_YIELD_DESIGNS", "power_curve_schema"]

#: the keys of a power-curve request
POWER_CURVE_KEYS = ("design", "wind", "retraction_mode", "fixed", "site", "turbulence")
#: designs per chunk of a yield map, and the most a map takes
YIELD_CHUNK_DESIGNS, MAX_YIELD_DESIGNS = 500, 250_000
#: the most winds a power-curve request takes
MAX_CURVE_WINDS = 200


def _design_row(design: object) -> dict:
    import sizing
    from studies.design_flight import DesignParamError, design_inputs_from_params

    try:
        inputs = design_inputs_from_params({} if design is None else design)
    except DesignParamError as err:
        raise JobParamsError(err.field, str(err)) from None
    fields = sizing_options()
    row = sizing.sweep(**{fields[k]: float(v) for k, v in inputs.items()}).iloc[0].to_dict()
    if not row["feasible"]:
        raise JobParamsError("design", "design is not allowed: infeasible (Eq. 20.8 has no "
                             "fixed point: the take-off equipment outweighs what it lifts)")
    return row


def _winds(value: object) -> np.ndarray:
    if value is None:
        return np.arange(1.0, 30.5, 1.0)
    if isinstance(value, str):
        from sizing.cli import CliError, parse_range

        try:
            winds = parse_range(value.strip(), "wind")
        except CliError as err:
            raise JobParamsError("wind", str(err)) from None
    elif isinstance(value, list) and value and all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in value):
        winds = np.asarray(value, dtype=float)
    else:
        raise JobParamsError("wind", f"wind={value!r} is not allowed: a list of speeds or "
                             "'START:STOP:STEP' [m/s]")
    if winds.size > MAX_CURVE_WINDS or not np.all((winds > 0) & (winds <= 60)):
        raise JobParamsError("wind", f"wind is not allowed: 1 to {MAX_CURVE_WINDS} speeds "
                             "within (0, 60] m/s")
    return winds


def _fixed_controls(value: object, mode: str):
    from power.cycle import CycleControls
    from power.errors import PowerInputError

    if value is None:
        return None
    allowed = {"traction_reeling_factor", "traction_force_N", "traction_reeling_speed_ms",
               "retraction_force_N", "transition_reeling_speed_ms"}
    if not isinstance(value, dict) or set(value) - allowed:
        raise JobParamsError("fixed", "fixed is not allowed: an object of "
                             + ", ".join(sorted(allowed)))
    for key, v in value.items():
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise JobParamsError(f"fixed.{key}", f"fixed.{key}={v!r} is not allowed: must be "
                                 "a number")
    given = {k: float(v) for k, v in value.items()}
    if "traction_reeling_factor" not in given:
        given["traction_reeling_factor"] = (
            None if {"traction_force_N", "traction_reeling_speed_ms"} & set(given) else 0.37)
    try:
        return CycleControls(retraction_mode=mode, **given)
    except PowerInputError as err:
        raise JobParamsError(f"fixed.{err.name}", str(err)) from None


def power_curve_request(body: object) -> dict:
    """The power curve of one design for a JSON body (:data:`POWER_CURVE_KEYS`): ``design``
    (sizing inputs by the sizing CLI's names), ``wind`` (a list or ``START:STOP:STEP``,
    default 1:30:1 m/s at 100 m), ``retraction_mode`` (glide | paper), ``fixed`` (controls;
    omitted: optimised), ``site`` (as a study's; adds the year), ``turbulence`` (auto, a
    level, W20 or ti:X)."""
    from power.annual import TurbulenceRule
    from power.errors import PowerInputError
    from power.evaluate import evaluate_design
    from power.site import site_from_params

    if not isinstance(body, dict):
        raise JobParamsError("body", 'the body must be a JSON object {"design": {...}, ...}')
    check_keys(body, list(POWER_CURVE_KEYS))
    row = _design_row(body.get("design"))
    winds = _winds(body.get("wind"))
    mode = body.get("retraction_mode", "glide")
    if mode not in ("glide", "paper"):
        raise JobParamsError("retraction_mode", f"retraction_mode={mode!r} is not allowed: "
                             "glide or paper")
    controls = _fixed_controls(body.get("fixed"), mode)
    try:
        site = site_from_params(body["site"]) if body.get("site") is not None else None
        rule = TurbulenceRule.parse(body.get("turbulence", "auto"))
    except PowerInputError as err:
        raise JobParamsError(err.name, str(err)) from None
    dp = evaluate_design(row, site, winds=winds, controls=controls, retraction_mode=mode,
                         turbulence=rule)
    f = dp.features
    out: dict[str, Any] = {
        "wing_area_m2": dp.system.wing.area_m2, "total_mass_kg": dp.system.wing.mass_kg,
        "tether_diameter_m": dp.system.tether.diameter_m, "retraction_mode": mode,
        "controls": "fixed" if controls is not None else "optimised",
        "wind_profile": dp.system.wind_profile.describe(),
        "cut_in_wind_ms": f.cut_in_wind_ms, "rated_wind_ms": f.rated_wind_ms,
        "rated_power_W": f.rated_power_W, "cut_out_wind_ms": f.cut_out_wind_ms,
        "cut_out_reason": f.cut_out_reason, "launch_gust_limit_ms": dp.launch_limit_ms,
        "curve": dp.curve().to_dict(orient="records"),
    }
    if dp.annual is not None:
        out["site"] = site.describe()
        out["annual"] = dp.annual.row()
    return json_safe(out)


def power_curve_schema() -> dict:
    """The request body's JSON schema (OpenAPI)."""
    return {"type": "object", "additionalProperties": False, "properties": {
        "design": {"type": "object", "description": "sizing inputs by the sizing CLI's names "
                   "(defaults: Table 20.1's aircraft 2)"},
        "wind": {"description": "winds at 100 m [m/s]: a list or 'START:STOP:STEP'",
                 "oneOf": [{"type": "string"}, {"type": "array", "items": {"type": "number"}}]},
        "retraction_mode": {"type": "string", "enum": ["glide", "paper"]},
        "fixed": {"type": "object", "description": "fixed controls (omitted: optimised)"},
        "site": {"type": "object", "description": '{"weibull": [A, k]} or {"table": {...}}'},
        "turbulence": {"type": "string"}}}


# -- the yield_map job kind --------------------------------------------------------------------

def _yield_validate(params: Mapping[str, Any]) -> dict:
    from power.annual import TurbulenceRule
    from power.errors import PowerInputError
    from power.site import site_from_params

    options = sizing_options()
    check_keys(params, [*options, "site", "turbulence"])
    out: dict[str, Any] = {}
    n = 1
    for param, field_name in options.items():
        if params.get(param) is not None:
            out[param], values = sweep_axis(param, field_name, params[param])
            n *= values.size
            if n > MAX_YIELD_DESIGNS:
                raise JobParamsError(param, f"the grid is too large with {param}: more than "
                                     f"{MAX_YIELD_DESIGNS:,} designs")
    if params.get("site") is None:
        raise JobParamsError("site", 'site is required: {"weibull": [A, k]} or {"table": '
                             '{"wind_speeds_ms": [...], "frequency": [...]}}')
    try:
        site_from_params(params["site"])
        TurbulenceRule.parse(params.get("turbulence", "auto"))
    except PowerInputError as err:
        raise JobParamsError(err.name, str(err)) from None
    out["site"] = params["site"]
    out["turbulence"] = str(params.get("turbulence", "auto"))
    out["ground_power_form"] = "expanded"
    return out


def _yield_plan(params: dict) -> list:
    n = sweep_size(params)
    return [[s, min(s + YIELD_CHUNK_DESIGNS, n)] for s in range(0, n, YIELD_CHUNK_DESIGNS)]


def _yield_run_chunk(params, chunk, progress, should_cancel) -> ChunkOutput:
    from power.annual import TurbulenceRule
    from power.maps import annual_energy_map
    from power.site import site_from_params

    start, stop = chunk
    designs = sweep_designs(params, start, stop)
    if should_cancel():
        return ChunkOutput(tables={}, summary={"designs": 0}, units=0, partial=True)
    table = pd.concat([designs, annual_energy_map(
        designs, site_from_params(params["site"]),
        turbulence=TurbulenceRule.parse(params["turbulence"]))], axis=1)
    progress(len(table))
    best = table["annual_energy_MWh"].astype(float)
    summary: dict[str, Any] = {"designs": len(table),
                               "with_power": int((best > 0).sum())}
    if (best > 0).any():
        i = int(np.nanargmax(best.to_numpy()))
        summary["best"] = {"design_index": start + i, "annual_energy_MWh": float(best.iat[i]),
                           "wingspan_m": float(table["wingspan_m"].iat[i]),
                           "wing_loading_kg_m2": float(table["wing_loading_kg_m2"].iat[i])}
    return ChunkOutput(tables={"designs": table}, summary=summary, units=len(table))


def _yield_summarize(params, summaries, load_table) -> dict:
    from power.site import site_from_params

    bests = [s["best"] for s in summaries if s.get("best")]
    out: dict[str, Any] = {"designs": sum(s["designs"] for s in summaries),
                           "with_power": sum(s.get("with_power", 0) for s in summaries),
                           "site": site_from_params(params["site"]).describe()}
    out["best"] = max(bests, key=lambda b: b["annual_energy_MWh"]) if bests else None
    return out


def _yield_schema() -> dict:
    schema = sweep_schema()
    schema["properties"].pop("ground_power_form", None)
    schema["properties"]["site"] = {"type": "object", "description": 'the site: {"weibull": '
                                    '[A, k]} or {"table": {"wind_speeds_ms": [...], '
                                    '"frequency": [...]}}, optional reference_height_m'}
    schema["properties"]["turbulence"] = {"type": "string", "description": "per wind bin: "
                                          "auto, light, moderate, severe, W20 or ti:X"}
    schema["required"] = ["site"]
    return schema


YIELD_MAP = JobKind(
    name="yield_map", description="annual energy, capacity factor, rated power and cut-in of "
    "every design of a sizing grid at one site (power.maps)",
    validate=_yield_validate, plan=_yield_plan, run_chunk=_yield_run_chunk,
    summarize=_yield_summarize, units=lambda params, chunk: chunk[1] - chunk[0],
    unit_name="designs", primary_table="designs", params_schema=_yield_schema())
