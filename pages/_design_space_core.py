"""What the Design space page shows, as plain Python: control values in, a view out.

The controls' values (as the page or a link gives them, strings or numbers) are validated one by
one; each bad one gets a message for beside its input. ``design_space_view`` sizes the grid,
builds the map and the Fig. 20.4 lines; ``design_space_frame`` is the sweep behind the CSV.
A power quantity (``figures.sizing.POWER_QUANTITIES``: rated power, annual energy, capacity
factor, P_g / P_rated, cut-in) adds ``power.maps.annual_energy_map``'s columns for the site chosen
(``power_columns``), on grids of up to POWER_INLINE_MAX_DESIGNS designs.
"""

from __future__ import annotations

import functools
import math
import threading
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd
import plotly.graph_objects as go

from figures import sizing as sizing_figures
from figures.sizing import grid_decimals
from sizing import SizingInputs, sweep

from ._forms import (
    DEFAULT_TEXTS,
    DEFAULTS,
    FIELDS,
    as_text,
    encode_query,
    field_query,
    format_value,
    parse_field,
    parse_number,
)
from ._power_core import DEFAULT_SITE_WORDS
from ._power_core import DEFAULTS as POWER_DEFAULTS

__all__ = ["AXES", "RANGE_KEYS", "CONTROL_DEFAULTS", "CONTROL_LABELS", "GRID_LIMITS",
           "MAX_SPANS", "DesignSpaceView", "parse_controls", "design_space_view", "lines_figure",
           "design_space_frame", "control_query", "parse_query", "INLINE_MAX_DESIGNS",
           "PLOT_MAX_PER_AXIS", "JOB_INPUTS", "SweepJobInputs", "parse_job_inputs",
           "sweep_job_params", "texts_of_sweep_params", "job_matches", "job_plot_frame",
           "plot_indices", "BUDGET_CONTROLS", "solved_curve", "POWER_INLINE_MAX_DESIGNS",
           "POWER_INLINE_GRID", "SITE_HEIGHT_M", "site_words", "power_columns",
           "power_grid_message", "grid_decimals", "range_rows_view", "sized_grid"]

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
GRID_LIMITS = (2, 2000)  # points per axis
#: grids of at most this many designs are sized in the callback (200 x 200); larger ones run as
#: a background ``sweep`` job (jobs.kinds), up to GRID_LIMITS[1] squared = 4,000,000 designs
INLINE_MAX_DESIGNS = 40_000
#: grids of at most this many designs get the power quantities in the callback (100 x 100):
#: ``power.maps.annual_energy_map`` takes about 0.55 ms a design on this machine's two cores,
#: so about 5 s; a larger grid's yield is the ``yield_map`` job's (jobs.kinds.power)
POWER_INLINE_MAX_DESIGNS = 10_000
#: the square grid of that many designs, in words
POWER_INLINE_GRID = "{0} × {0}".format(math.isqrt(POWER_INLINE_MAX_DESIGNS))
#: the height of the site's Weibull wind speeds (the Power & yield page's) [m]
SITE_HEIGHT_M = 100.0
#: a background sweep is shown on at most this many points per axis (the CSV has them all)
PLOT_MAX_PER_AXIS = 400
#: the job parameter of each axis variable (the sizing CLI's option names)
JOB_PARAM = {"wing_loading_kg_m2": "wing_loading", "wingspan_m": "wingspan",
             "rail_length_m": "rail_length"}
MAX_SPANS = 4           # wingspans in the Fig. 20.4 lines
FIG204_POINTS = 120

#: every control but the sizing fields, with its default (as text, like a link carries it)
CONTROL_DEFAULTS: dict[str, str] = {
    "axes": "wl-d", "quantity": "ground_power_W", "kind": "heatmap", "scale": "log",
    "form": "expanded",
    "wl_min": "2", "wl_max": "25", "d_min": "1", "d_max": "20", "L_min": "2", "L_max": "30",
    "nx": "100", "ny": "100", "spans": "1.6, 10", "lines": "absolute",
    "b_pg": "", "b_pob": "", "b_ag": "", "b_dm": "", "b_v": "", "solve": "x-max",
    "site": POWER_DEFAULTS["weibull"],
}
CHOICES = {
    "axes": tuple(AXES), "quantity": tuple(sizing_figures.MAP_QUANTITIES),
    "kind": ("heatmap", "contour"), "scale": ("log", "linear"), "form": ("expanded", "factored"),
    "lines": ("absolute", "fraction"), "solve": ("x-max", "x-min", "y-max", "y-min"),
}
#: the budget controls: control -> (sizing.solve budget, sizing column, symbol, unit typed,
#: SI per unit typed); the powers in kW, as the map shows them
BUDGET_CONTROLS = {
    "b_pg": ("max_ground_power", "ground_power_W", "P_g", "kW", 1e3),
    "b_pob": ("max_onboard_power", "onboard_power_W", "P_ob", "kW", 1e3),
    "b_ag": ("max_ground_area", "ground_area_m2", "A_g", "m²", 1.0),
    "b_dm": ("max_added_mass", "added_mass_kg", "Δm", "kg", 1.0),
    "b_v": ("max_takeoff_speed", "takeoff_speed_ms", "v*", "m/s", 1.0),
}
#: sizing.solve's name of each axis variable
SOLVE_FOR = {"wing_loading_kg_m2": "wing-loading", "wingspan_m": "wingspan",
             "rail_length_m": "rail-length"}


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
    solve: str = "x-max"
    #: the budgets given: sizing.solve budget name -> limit (SI units)
    budgets: dict[str, float] = field(default_factory=dict)
    #: the site of the power quantities: Weibull scale A [m/s] and shape k at SITE_HEIGHT_M
    site: tuple[float, float] | None = None

    @property
    def power(self) -> bool:
        """The map shows a power quantity: the power columns are computed (for the site)."""
        return self.quantity in sizing_figures.POWER_QUANTITIES

    @property
    def power_too_large(self) -> bool:
        """A power quantity on more designs than are computed in the callback: no map."""
        return self.power and self.designs > POWER_INLINE_MAX_DESIGNS

    @property
    def valid(self) -> bool:
        return not any(self.errors.values())

    @property
    def designs(self) -> int:
        """Designs on the map's grid."""
        return self.nx * self.ny

    @property
    def background(self) -> bool:
        """The grid is too large to size in the callback: it runs as a ``sweep`` job."""
        return self.designs > INLINE_MAX_DESIGNS

    @property
    def map_valid(self) -> bool:
        """Everything the map needs is valid (the Fig. 20.4 controls are not needed, nor the
        site unless the quantity is a power one)."""
        unused = ("spans", "lines") + (() if self.power else ("site",))
        return not any(m for k, m in self.errors.items() if k not in unused)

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
    "b_pg": "P_g budget", "b_pob": "P_ob budget", "b_ag": "A_g budget", "b_dm": "Δm budget",
    "b_v": "v* budget", "solve": "solved curve", "site": "site",
}


def _parse_budget(key: str, text) -> tuple[float | None, str | None]:
    """An empty budget is none; else a finite number > 0 in the budget's unit (as typed: the
    caller converts it to SI)."""
    text = as_text(text)
    if not text:
        return None, None
    unit = BUDGET_CONTROLS[key][3]
    try:
        value = parse_number(text)
    except ValueError as err:
        return None, f"{CONTROL_LABELS[key]} {err}: {text!r}; a number in {unit}, or empty"
    if not (math.isfinite(value) and value > 0):
        return None, f"{CONTROL_LABELS[key]} = {text} {unit} is not allowed: must be > 0"
    return value, None


def _parse_site(text) -> tuple[tuple[float, float] | None, str | None]:
    """The site's Weibull ``A,k`` (power.site.parse_weibull), or the message for beside it."""
    from power.errors import PowerInputError
    from power.site import parse_weibull

    shown = as_text(text)
    if not shown:
        return None, (f"site is empty: give the Weibull A,k at {SITE_HEIGHT_M:g} m, e.g. "
                      f"{CONTROL_DEFAULTS['site']} (the default)")
    try:
        return parse_weibull(shown), None
    except PowerInputError as err:
        return None, f"site {shown!r} is not allowed: must be {err.allowed}"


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
    for key, (name, _column, _symbol, _unit, to_si) in BUDGET_CONTROLS.items():
        value, c.errors[key] = _parse_budget(key, get[key])
        if value is not None:
            c.budgets[name] = value * to_si
    c.site, c.errors["site"] = _parse_site(get["site"])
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


#: the 'Other inputs' card that holds each axis variable when it is not on the map's axes
_HELD_IN = {"wing_loading_kg_m2": "Wing", "wingspan_m": "Wing",
            "rail_length_m": "Linear motion system"}


def range_rows_view(axes: object, values: dict[str, object]) -> dict[str, tuple[bool, str]]:
    """Per axis variable (sizing column): whether its range row is offered, and the words
    under it. A variable off the map's axes is held at its 'Other inputs' value: its range
    would change nothing, so the row is hidden and the words say where its value comes from;
    the wing-loading range stays (the Fig. 20.4 lines span it) and says so."""
    on_axes = AXES.get(as_text(axes), ())
    out = {}
    for column in RANGE_KEYS:
        if column in on_axes:
            out[column] = (True, "")
            continue
        spec = FIELDS[column]
        text = as_text(values.get(column)) or DEFAULT_TEXTS[column]
        where = f"set under 'Other inputs' › {_HELD_IN[column]}"
        if column == "wing_loading_kg_m2":
            out[column] = (True, f"On these axes w_l = {text} {spec.unit} ({where}); this "
                           "range spans the Fig. 20.4 lines below.")
        else:
            out[column] = (False, f"{spec.label} {spec.symbol} = {text} {spec.unit}: held "
                           f"fixed on these axes ({where}).")
    return out


def design_space_frame(c: Controls) -> pd.DataFrame:
    """The sweep shown on the map: every input and output per design (``sizing.sweep``);
    shared with the last few callers of the same grid (:func:`sized_grid`): not to be changed."""
    x, y = AXES[c.axes]
    return sized_grid(c.base, c.form, x, c.ranges[x], c.nx, y, c.ranges[y], c.ny)


@functools.lru_cache(maxsize=4)
def sized_grid(base: SizingInputs, form: str, x: str, x_range: tuple[float, float], nx: int,
               y: str, y_range: tuple[float, float], ny: int) -> pd.DataFrame:
    """``sizing.sweep`` of a map's grid, kept for the last 4 grids (at most 4 x 40,000 rows,
    about 40 MB): a new colour scale, map kind, quantity or budget, and the CSV of the map
    shown, do not size the grid again."""
    return sweep(base, form, **{y: np.linspace(*y_range, ny), x: np.linspace(*x_range, nx)})


def fig204_frame_for(c: Controls) -> pd.DataFrame:
    """Fig. 20.4 data for the chosen wingspans over the wing-loading range of the controls."""
    wl = np.linspace(*c.ranges["wing_loading_kg_m2"], FIG204_POINTS)
    frames = []
    for i, span in enumerate(c.spans):
        frame = sweep(replace(c.base, wingspan_m=span), c.form, wing_loading_kg_m2=wl)
        frames.append(frame.assign(panel=chr(ord("a") + i)))
    return pd.concat(frames, ignore_index=True)


def control_query(values: dict[str, object], run_id: str | None = None) -> str:
    """The link's query for these control values: whatever differs from the defaults, then
    the background sweep's run id (large grids only)."""
    link = {k: as_text(values[k]) for k in CONTROL_DEFAULTS
            if k in values and as_text(values[k]) != CONTROL_DEFAULTS[k]}
    link.update(field_query({n: values.get(n, DEFAULT_TEXTS[n]) for n in FIELDS}))
    if run_id:
        link["run"] = run_id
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
    unknown = sorted(set(query) - set(CONTROL_DEFAULTS) - set(FIELDS) - {"preset", "run"})
    notes = ["Ignored unknown parameters in the link: " + ", ".join(unknown)] if unknown else []
    return values, preset_error, notes


@dataclass
class DesignSpaceView:
    controls: Controls
    map_figure: go.Figure | None = None
    summary: str = ""
    #: the solved curve (sizing.solve) when budgets are given
    solved: pd.DataFrame | None = None
    #: for beside the grid points: why there is no map (a power quantity on too many designs)
    grid_message: str = ""


def site_words(site: tuple[float, float]) -> str:
    """The site in words: ``Weibull A = 8.5 m/s, k = 2 (a good onshore site at 100 m)`` for
    the default, ``Weibull A = 6 m/s, k = 2 at 100 m`` for another."""
    a, k = site
    words = f"Weibull A = {a:g} m/s, k = {k:g}"
    if tuple(site) == _parse_site(CONTROL_DEFAULTS["site"])[0]:
        return f"{words} ({DEFAULT_SITE_WORDS})"
    return f"{words} at {SITE_HEIGHT_M:g} m"


#: how the power quantities' year is computed (power.maps), for the summary
POWER_MODEL_WORDS = ("the pumping cycle's quasi-steady model, optimised per wind, glide "
                     "retraction; landing success not simulated")


def power_grid_message(c: Controls) -> str:
    """Why a power quantity on this grid has no map, for beside the grid points."""
    return (f"{c.nx} × {c.ny} = {c.designs:,} designs: power maps are computed in the page up "
            f"to {POWER_INLINE_MAX_DESIGNS:,} designs ({POWER_INLINE_GRID}); for more, the "
            "yield_map job: POST /api/jobs {kind: yield_map, ...}")


_POWER_CACHE: dict[tuple, pd.DataFrame] = {}
_POWER_CACHE_SIZE = 4
_POWER_CACHE_LOCK = threading.Lock()


def power_columns(c: Controls, frame: pd.DataFrame) -> pd.DataFrame:
    """``power.maps.annual_energy_map`` of the map's designs (``frame``:
    :func:`design_space_frame` of ``c``) at the site of ``c``: the columns MAP_COLUMNS on the
    frame's index. The last few grids' columns are kept (a new colour scale, map kind, budget
    or power quantity of the same grid and site does not compute them again)."""
    from power.maps import annual_energy_map
    from power.site import weibull_site

    x, y = AXES[c.axes]
    key = (c.base, c.form, c.axes, c.ranges[x], c.ranges[y], c.nx, c.ny, c.site)
    with _POWER_CACHE_LOCK:
        if key in _POWER_CACHE:
            return _POWER_CACHE[key]
    out = annual_energy_map(frame, weibull_site(*c.site, reference_height_m=SITE_HEIGHT_M))
    with _POWER_CACHE_LOCK:
        while len(_POWER_CACHE) >= _POWER_CACHE_SIZE:
            _POWER_CACHE.pop(next(iter(_POWER_CACHE)))
        _POWER_CACHE[key] = out
    return out


def solved_curve(c: Controls) -> tuple[pd.DataFrame, str, str]:
    """``(frame, free column, words)``: the largest (or smallest) value of one map axis
    within the budgets for each value of the other (``sizing.solve``), over the map's ranges."""
    from sizing.solve import solve

    x, y = AXES[c.axes]
    free, other = (x, y) if c.solve.startswith("x") else (y, x)
    n = c.ny if other == y else c.nx
    direction = c.solve.split("-")[1]
    frame = solve(c.base, SOLVE_FOR[free], direction, c.budgets, c.ranges[free], c.form,
                  **{other: np.linspace(*c.ranges[other], n)})
    (label, unit) = sizing_figures.AXIS_VARIABLES[free]
    words = (f"{'largest' if direction == 'max' else 'smallest'} {label} within the budgets "
             f"for each {sizing_figures.AXIS_VARIABLES[other][0]}")
    return frame, free, words


def _map_texts(c: Controls) -> tuple[str, str, str]:
    """The fixed axis variable(s) in words, the map's title, and the 'other inputs' words."""
    x, y = AXES[c.axes]
    fixed = [n for n in ("wing_loading_kg_m2", "wingspan_m", "rail_length_m") if n not in (x, y)]
    fixed_text = ", ".join(f"{FIELDS[n].symbol} = {float(getattr(c.base, n)):g} {FIELDS[n].unit}"
                           for n in fixed)
    label = sizing_figures.MAP_QUANTITIES[c.quantity][0]
    form_text = f" · Eq. (20.4) in its {c.form} form" if c.quantity.startswith("ground_power") \
        else ""
    if c.power:
        label = f"{label.split(',')[0]} · {site_words(c.site)}"
    changed = [n for n in FIELDS if n not in (x, y) and n not in fixed
               and float(getattr(c.base, n)) != float(getattr(DEFAULTS, n))]
    other = "; other inputs as Table 20.1, aircraft 2" + (
        " except " + ", ".join(f"{FIELDS[n].symbol} = {float(getattr(c.base, n)):g} "
                               f"{FIELDS[n].unit}" for n in changed) if changed else "")
    return fixed_text, f"{label} · {fixed_text} fixed{form_text}", other


def design_space_view(values: dict[str, object],
                      job_frame: pd.DataFrame | None = None,
                      job_summary: dict | None = None,
                      job_partial: bool = False,
                      controls: Controls | None = None) -> DesignSpaceView:
    """Validate, size the grid, build the map (the Fig. 20.4 lines: ``lines_figure``).

    A grid larger than INLINE_MAX_DESIGNS is not sized here: the map comes from a finished
    background sweep, ``job_frame`` (its designs thinned by :func:`job_plot_frame`) with
    ``job_summary`` (the job's own counts, over every design it sized); without one the view
    has no map (``map_figure`` None). ``job_partial``: the sweep was cancelled and sized only
    ``job_summary["designs"]`` of the grid's designs; the map and the summary say so.
    ``controls``: ``parse_controls(values)`` when the caller has it already."""
    c = controls or parse_controls(values)
    view = DesignSpaceView(controls=c)
    if not c.map_valid:
        return view
    if c.power_too_large:
        view.grid_message = power_grid_message(c)
        return view
    x, y = AXES[c.axes]
    if c.background:
        if job_frame is None:
            return view
        frame = job_frame
    else:
        frame = design_space_frame(c)
        if c.power:
            frame = frame.join(power_columns(c, frame))
    fixed_text, title, other = _map_texts(c)
    sized = int((job_summary or {}).get("designs", c.designs)) if c.background else None
    partial = bool(c.background and job_partial)
    total = c.designs if partial else sized
    view.map_figure = sizing_figures.design_space_figure(
        frame, x, y, c.quantity, c.kind, log_colour=c.scale == "log", title=title,
        of_designs=total, sized_designs=sized if partial else None)
    if c.budgets:
        limits = {column: (c.budgets[name], symbol, unit, 1.0 / to_si)
                  for name, column, symbol, unit, to_si in BUDGET_CONTROLS.values()
                  if name in c.budgets}
        sizing_figures.add_budgets(view.map_figure, frame, x, y, limits)
        view.solved, free, words = solved_curve(c)
        sizing_figures.add_solved_curve(view.map_figure, view.solved, x, y, free, words)
    if c.background:
        n_bad = int((job_summary or {}).get("infeasible_designs", 0))
        nx_shown, ny_shown = frame[x].nunique(), frame[y].nunique()
        shown = "" if (nx_shown, ny_shown) == (c.nx, c.ny) else (
            f" (shown on {nx_shown} × {ny_shown} of them; the CSV holds every design"
            + (" sized)" if partial else ")"))
        what = (f"{sized:,} of {total:,} designs ({c.nx} × {c.ny}) sized in the background "
                "before the run was cancelled, blank on the map where it had not got to"
                if partial else f"{total:,} designs ({c.nx} × {c.ny}, sized in the background)")
        them = " of those sized" if partial else ""
        view.summary = (f"{what}{shown}; {fixed_text}{other}; "
                        + (f"{n_bad:,}{them} infeasible (grey)." if n_bad
                           else f"all{them} feasible."))
        return view
    n_bad = int((~frame["feasible"]).sum())
    view.summary = (f"{len(frame):,} designs ({c.nx} × {c.ny}); {fixed_text}{other}; "
                    + (f"{n_bad:,} infeasible (grey)." if n_bad else "all feasible."))
    if c.power:
        n_none = int((frame["feasible"] & (frame["rated_power_W"] <= 0)).sum())
        view.summary += (f" The year at the site, {site_words(c.site)}: {POWER_MODEL_WORDS}"
                         + (f"; {n_none:,} feasible designs without power there (dark)."
                            if n_none else "."))
    return view


def lines_figure(values: dict[str, object]) -> tuple[Controls, go.Figure | None]:
    """The Fig. 20.4 lines for the chosen wingspans, or None while their inputs are invalid."""
    c = parse_controls(values)
    if not c.lines_valid:
        return c, None
    return c, sizing_figures.fig204_lines(fig204_frame_for(c), c.lines == "fraction")


# ---------------------------------------------------------------------------------------------
# large grids: the background sweep job (jobs.kinds "sweep")

#: the controls a sweep job's parameters determine (restored when a run is reopened)
JOB_INPUTS = ["axes", "wl_min", "wl_max", "d_min", "d_max", "L_min", "L_max", "nx", "ny",
              "form", *FIELDS]


def sweep_job_params(c: Controls) -> dict:
    """The ``sweep`` job's parameters for valid controls: each axis a list of its grid values,
    every other input a number (``"inf"`` for an infinite equipment density: JSON has none)."""
    from jobs.kinds import sizing_job_param

    axes = _axis_values(c)
    params: dict = {}
    for name in FIELDS:
        param = sizing_job_param(name)
        if name in axes:
            params[param] = [float(v) for v in axes[name]]
        else:
            value = float(getattr(c.base, name))
            params[param] = value if math.isfinite(value) else "inf"
    params["ground_power_form"] = c.form
    return params


@dataclass
class SweepJobInputs:
    """The page's inputs for ``jui.choose_job``: the job kind and params, or not valid."""

    controls: Controls
    kind: str = "sweep"
    params: dict = field(default_factory=dict)

    @property
    def valid(self) -> bool:
        """A sizing map too large for the callback: a power quantity never starts a sweep."""
        c = self.controls
        return c.map_valid and c.background and not c.power


def parse_job_inputs(values: dict[str, object]) -> SweepJobInputs:
    c = parse_controls(values)
    out = SweepJobInputs(controls=c)
    if out.valid:
        out.params = sweep_job_params(c)
    return out


def texts_of_sweep_params(kind: str, params: dict) -> dict[str, str]:
    """The control texts that reproduce a sweep job's grid (reopening it from the Runs page):
    the two list-valued axis variables give the axes, their ranges and point counts."""
    from jobs.kinds import sizing_job_param

    texts = {k: CONTROL_DEFAULTS[k] for k in JOB_INPUTS if k in CONTROL_DEFAULTS}
    texts.update({n: DEFAULT_TEXTS[n] for n in FIELDS})
    lists = {}
    for name in FIELDS:
        value = params.get(sizing_job_param(name))
        if isinstance(value, list) and len(value) > 1:
            lists[name] = value
        elif isinstance(value, list) and value:
            texts[name] = format_value(float(value[0]))
        elif isinstance(value, int | float | str) and value != "":
            texts[name] = format_value(float(value))
    for key, (x, y) in AXES.items():
        if set(lists) == {x, y}:
            texts["axes"] = key
            for column, n_key in ((x, "nx"), (y, "ny")):
                kmin, kmax = RANGE_KEYS[column]
                texts[kmin] = format_value(float(lists[column][0]))
                texts[kmax] = format_value(float(lists[column][-1]))
                texts[n_key] = str(len(lists[column]))
            break
    if params.get("ground_power_form") in CHOICES["form"]:
        texts["form"] = params["ground_power_form"]
    return texts


def job_matches(status: dict | None, c: Controls) -> bool:
    """The finished sweep ``status`` is the grid of these controls (same parameters)."""
    if not status or status.get("kind") != "sweep" or not (c.map_valid and c.background):
        return False
    from jobs.kinds import get

    return status.get("params") == get("sweep").validate(sweep_job_params(c))


def plot_indices(n: int, most: int = PLOT_MAX_PER_AXIS) -> np.ndarray:
    """At most ``most`` evenly spread indices of ``range(n)``, both ends included."""
    if n <= most:
        return np.arange(n)
    return np.unique(np.round(np.linspace(0, n - 1, most)).astype(np.int64))


_PLOT_CACHE: dict[str, pd.DataFrame] = {}
_PLOT_CACHE_SIZE = 2
_PLOT_CACHE_LOCK = threading.Lock()  # the server answers callbacks from several threads


def _grid_axes(params: dict) -> dict[str, np.ndarray]:
    """The sweep's axes: sizing column -> its grid values, for each input given as a list of
    more than one value (as the page submits them)."""
    from jobs.kinds import sizing_job_param

    out = {}
    for name in FIELDS:
        value = params.get(sizing_job_param(name))
        if isinstance(value, list) and len(value) > 1:
            out[name] = np.asarray(value, dtype=float)
    return out


def job_plot_frame(store, run_id: str, params: dict) -> pd.DataFrame:
    """The designs of a finished (or cancelled) sweep run on at most PLOT_MAX_PER_AXIS points
    per axis.

    Reads the run's ``designs`` table chunk by chunk and keeps the rows at every k-th grid
    value of each axis, found by value (a cancelled run's chunks stop at different rows, so
    a row's place in the table does not give its grid point). When designs are missing (a
    cancelled run) the frame is padded to the full thinned grid: the missing designs have
    NaN outputs, ``feasible`` False and ``sized`` False (the map leaves them blank). The last
    few runs' frames are kept in memory (a finished or cancelled run never changes)."""
    with _PLOT_CACHE_LOCK:
        if run_id in _PLOT_CACHE:
            return _PLOT_CACHE[run_id]
    kept = {name: values[plot_indices(values.size)]
            for name, values in _grid_axes(params).items()}
    parts = []
    for frame in store.iter_table(run_id, "designs"):
        if not len(frame):
            continue
        sel = np.ones(len(frame), dtype=bool)
        for name, values in kept.items():
            sel &= np.isin(frame[name].to_numpy(), values)
        parts.append(frame.loc[sel])
    out = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()
    if kept and len(out) < math.prod(v.size for v in kept.values()):
        out = _pad_to_grid(out, kept)
    with _PLOT_CACHE_LOCK:
        while len(_PLOT_CACHE) >= _PLOT_CACHE_SIZE:
            _PLOT_CACHE.pop(next(iter(_PLOT_CACHE)))
        _PLOT_CACHE[run_id] = out
    return out


def _pad_to_grid(frame: pd.DataFrame, axes: dict[str, np.ndarray]) -> pd.DataFrame:
    """``frame`` on the full grid of ``axes``: rows it lacks added with NaN outputs,
    ``feasible`` False and ``sized`` False (``sized`` True on its own rows)."""
    names = list(axes)
    full = pd.MultiIndex.from_product(list(axes.values()), names=names)
    have = frame.set_index(names) if len(frame) else pd.DataFrame(
        index=pd.MultiIndex.from_arrays([[]] * len(names), names=names),
        columns=["feasible"])
    sized = full.isin(have.index)
    out = have.reindex(full).reset_index()
    out["feasible"] = np.where(sized, out["feasible"].to_numpy(), False).astype(bool)
    out["sized"] = sized
    return out
