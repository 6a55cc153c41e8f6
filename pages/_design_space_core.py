"""What the Design space page shows, as plain Python: control values in, a view out.

The controls' values (as the page or a link gives them, strings or numbers) are validated one by
one; each bad one gets a message for beside its input. ``design_space_view`` sizes the grid,
builds the map and the Fig. 20.4 lines; ``design_space_frame`` is the sweep behind the CSV.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd
import plotly.graph_objects as go

import figures
from sizing import SizingInputs, sweep

from ._forms import (
    DEFAULT_TEXTS,
    DEFAULTS,
    FIELDS,
    as_text,
    encode_query,
    field_query,
    parse_field,
    parse_number,
)

__all__ = ["AXES", "RANGE_KEYS", "CONTROL_DEFAULTS", "CONTROL_LABELS", "GRID_LIMITS",
           "MAX_SPANS", "DesignSpaceView", "parse_controls", "design_space_view", "lines_figure",
           "design_space_frame", "control_query", "parse_query"]

#: choices of the map's axes: key -> (x column, y column)
AXES = {
    "wl-d": ("wing_loading_kg_m2", "wingspan_m"),
    "wl-L": ("wing_loading_kg_m2", "rail_length_m"),
    "L-d": ("rail_length_m", "wingspan_m"),
}
AXES_LABELS = {
    "wl-d": "wing loading × wingspan",
    "wl-L": "wing loading × ground travel L",
    "L-d": "ground travel L × wingspan",
}
#: the range controls of each axis variable: column -> (min key, max key)
RANGE_KEYS = {
    "wing_loading_kg_m2": ("wl_min", "wl_max"),
    "wingspan_m": ("d_min", "d_max"),
    "rail_length_m": ("L_min", "L_max"),
}
GRID_LIMITS = (2, 200)  # points per axis
MAX_SPANS = 4           # wingspans in the Fig. 20.4 lines
FIG204_POINTS = 120

#: every control but the sizing fields, with its default (as text, like a link carries it)
CONTROL_DEFAULTS: dict[str, str] = {
    "axes": "wl-d", "quantity": "ground_power_W", "kind": "heatmap", "scale": "log",
    "form": "expanded",
    "wl_min": "2", "wl_max": "25", "d_min": "1", "d_max": "20", "L_min": "2", "L_max": "30",
    "nx": "100", "ny": "100", "spans": "1.6, 10", "lines": "absolute",
}
CHOICES = {
    "axes": tuple(AXES), "quantity": tuple(figures.MAP_QUANTITIES),
    "kind": ("heatmap", "contour"), "scale": ("log", "linear"), "form": ("expanded", "factored"),
    "lines": ("absolute", "fraction"),
}


@dataclass
class Controls:
    """The validated controls (None where invalid) and the messages."""

    errors: dict[str, str | None]
    axes: str = "wl-d"
    quantity: str = "ground_power_W"
    kind: str = "heatmap"
    scale: str = "log"
    form: str = "expanded"
    ranges: dict[str, tuple[float, float]] = field(default_factory=dict)
    nx: int = 100
    ny: int = 100
    spans: list[float] = field(default_factory=list)
    lines: str = "absolute"
    base: SizingInputs | None = None

    @property
    def valid(self) -> bool:
        return not any(self.errors.values())

    @property
    def map_valid(self) -> bool:
        """Everything the map needs is valid (the Fig. 20.4 controls are not needed)."""
        return not any(m for k, m in self.errors.items() if k not in ("spans", "lines"))

    @property
    def lines_valid(self) -> bool:
        """Everything the Fig. 20.4 lines need is valid: their controls, w_l range, inputs."""
        keys = ("spans", "lines", "wl_min", "wl_max", "form", *FIELDS)
        return not any(self.errors.get(k) for k in keys)


#: words for each control in messages
CONTROL_LABELS = {
    "axes": "axes", "quantity": "quantity", "kind": "map kind", "scale": "colour scale",
    "form": "Eq. (20.4) form", "lines": "Fig. 20.4 units", "spans": "wingspans",
    "nx": "grid points along x", "ny": "grid points along y",
    "wl_min": "minimum w_l", "wl_max": "maximum w_l", "d_min": "minimum d",
    "d_max": "maximum d", "L_min": "minimum L", "L_max": "maximum L",
}


def _parse_grid(key: str, text) -> tuple[int | None, str | None]:
    lo, hi = GRID_LIMITS
    name = CONTROL_LABELS[key]
    allowed = f"must be a whole number from {lo} to {hi}"
    try:
        value = parse_number(text)
    except ValueError as err:
        return None, f"{name} {err}" + (f": {str(text).strip()!r}; {allowed}"
                                        if str(text or "").strip() else f"; {allowed}")
    if not math.isfinite(value) or value != int(value) or not lo <= value <= hi:
        return None, f"{name} = {str(text).strip()} is not allowed: {allowed}"
    return int(value), None


def _parse_spans(text) -> tuple[list[float] | None, str | None]:
    parts = [p for p in str(text or "").replace(";", ",").split(",") if p.strip()]
    if not parts:
        return None, "give 1 to 4 wingspans in m, separated by commas"
    if len(parts) > MAX_SPANS:
        return None, f"at most {MAX_SPANS} wingspans (got {len(parts)})"
    spans = []
    for p in parts:
        value, message = parse_field("wingspan_m", p)
        if message:
            return None, message
        spans.append(value)
    return spans, None


def parse_controls(values: dict[str, object]) -> Controls:
    """Validate every control; a missing control takes its default."""
    get = {**CONTROL_DEFAULTS, **DEFAULT_TEXTS, **{k: v for k, v in values.items()
                                                   if v is not None}}
    c = Controls(errors={})
    for key, allowed in CHOICES.items():
        if get[key] in allowed:
            setattr(c, key, get[key])
            c.errors[key] = None
        else:
            c.errors[key] = f"{CONTROL_LABELS[key]} {get[key]!r} is not allowed: must be one of " \
                + ", ".join(allowed)
    on_axes = AXES[c.axes]
    for column, (kmin, kmax) in RANGE_KEYS.items():
        lo, e_lo = parse_field(column, get[kmin])
        hi, e_hi = parse_field(column, get[kmax])
        # a range off the axes is unused and not checked, so it cannot block the map; the
        # wing-loading range is always used (by the Fig. 20.4 lines)
        if column not in on_axes and column != "wing_loading_kg_m2":
            c.errors[kmin] = c.errors[kmax] = None
            continue
        c.errors[kmin] = e_lo and f"minimum: {e_lo}"
        c.errors[kmax] = e_hi and f"maximum: {e_hi}"
        if lo is not None and hi is not None:
            if not hi > lo:
                c.errors[kmax] = (f"maximum {get[kmax]} must be greater than the minimum "
                                  f"{get[kmin]}")
            else:
                c.ranges[column] = (lo, hi)
    for key in ("nx", "ny"):
        value, c.errors[key] = _parse_grid(key, get[key])
        if value is not None:
            setattr(c, key, value)
    spans, c.errors["spans"] = _parse_spans(get["spans"])
    c.spans = spans or []
    field_values = {}
    for name in FIELDS:
        value, c.errors[name] = parse_field(name, get[name])
        if value is not None:
            field_values[name] = value
    if len(field_values) == len(FIELDS):
        c.base = replace(DEFAULTS, **field_values)
    return c


def _axis_values(c: Controls) -> dict[str, np.ndarray]:
    x, y = AXES[c.axes]
    return {y: np.linspace(*c.ranges[y], c.ny), x: np.linspace(*c.ranges[x], c.nx)}


def design_space_frame(c: Controls) -> pd.DataFrame:
    """The sweep shown on the map: every input and output per design (``sizing.sweep``)."""
    return sweep(c.base, c.form, **_axis_values(c))


def fig204_frame_for(c: Controls) -> pd.DataFrame:
    """Fig. 20.4 data for the chosen wingspans over the wing-loading range of the controls."""
    wl = np.linspace(*c.ranges["wing_loading_kg_m2"], FIG204_POINTS)
    frames = []
    for i, span in enumerate(c.spans):
        frame = sweep(replace(c.base, wingspan_m=span), c.form, wing_loading_kg_m2=wl)
        frames.append(frame.assign(panel=chr(ord("a") + i)))
    return pd.concat(frames, ignore_index=True)


def control_query(values: dict[str, object]) -> str:
    """The link's query for these control values: whatever differs from the defaults."""
    link = {k: as_text(values[k]) for k in CONTROL_DEFAULTS
            if k in values and as_text(values[k]) != CONTROL_DEFAULTS[k]}
    link.update(field_query({n: values.get(n, DEFAULT_TEXTS[n]) for n in FIELDS}))
    return encode_query(link)


def parse_query(query: dict[str, str]) -> tuple[dict[str, str], str | None, list[str]]:
    """Control texts for a link's query (defaults for the rest), and what could not be used.

    Returns ``(values, preset_error, notes)``: bad values stay in ``values`` as given (the
    page marks them beside their inputs); ``preset_error`` is for beside the preset menu;
    ``notes`` name parameters the page does not know.
    """
    from ._forms import parse_query_fields

    texts, preset_error = parse_query_fields(query)
    values = {**CONTROL_DEFAULTS, **texts}
    for key in CONTROL_DEFAULTS:
        if key in query:
            values[key] = str(query[key])
    unknown = sorted(set(query) - set(CONTROL_DEFAULTS) - set(FIELDS) - {"preset"})
    notes = ["Ignored unknown parameters in the link: " + ", ".join(unknown)] if unknown else []
    return values, preset_error, notes


@dataclass
class DesignSpaceView:
    controls: Controls
    map_figure: go.Figure | None = None
    summary: str = ""


def design_space_view(values: dict[str, object]) -> DesignSpaceView:
    """Validate, sweep the grid, build the map (the Fig. 20.4 lines: ``lines_figure``)."""
    c = parse_controls(values)
    view = DesignSpaceView(controls=c)
    if not c.map_valid:
        return view
    x, y = AXES[c.axes]
    frame = design_space_frame(c)
    fixed = [n for n in ("wing_loading_kg_m2", "wingspan_m", "rail_length_m") if n not in (x, y)]
    fixed_text = ", ".join(f"{FIELDS[n].symbol} = {float(getattr(c.base, n)):g} {FIELDS[n].unit}"
                           for n in fixed)
    label = figures.MAP_QUANTITIES[c.quantity][0]
    form_text = f" · Eq. (20.4) in its {c.form} form" if c.quantity.startswith("ground_power") \
        else ""
    view.map_figure = figures.design_space_figure(
        frame, x, y, c.quantity, c.kind, log_colour=c.scale == "log",
        title=f"{label} · {fixed_text} fixed{form_text}")
    n_bad = int((~frame["feasible"]).sum())
    changed = [n for n in FIELDS if n not in (x, y) and n not in fixed
               and float(getattr(c.base, n)) != float(getattr(DEFAULTS, n))]
    other = "; other inputs as Table 20.1, aircraft 2" + (
        " except " + ", ".join(f"{FIELDS[n].symbol} = {float(getattr(c.base, n)):g} "
                               f"{FIELDS[n].unit}" for n in changed) if changed else "")
    view.summary = (f"{len(frame):,} designs ({c.nx} × {c.ny}); {fixed_text}{other}; "
                    + (f"{n_bad:,} infeasible (grey)." if n_bad else "all feasible."))
    return view


def lines_figure(values: dict[str, object]) -> tuple[Controls, go.Figure | None]:
    """The Fig. 20.4 lines for the chosen wingspans, or None while their inputs are invalid."""
    c = parse_controls(values)
    if not c.lines_valid:
        return c, None
    return c, figures.fig204_lines(fig204_frame_for(c), c.lines == "fraction")
