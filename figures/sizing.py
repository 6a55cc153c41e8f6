"""Figures and table data of the sizing results: pure functions, results in, plotly figures out.

No Dash and no I/O here. Inputs are the sizing package's result types: ``sizing.sweep`` frames
(one row a design, SI units in the column names), ``sizing.compare.table201_comparison()`` and
``sizing.compare.fig204_frame``-shaped frames. Every axis and colour bar carries its unit.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pandas as pd
import plotly.graph_objects as go

from sizing.plots import fig204_figure

__all__ = [
    "MAP_QUANTITIES", "POWER_QUANTITIES", "AXIS_VARIABLES", "HOVER_OUTPUTS",
    "POWER_HOVER_OUTPUTS", "HOVER_MAIN", "POWER_HOVER_MAIN", "hover_outputs", "design_rows",
    "design_space_figure", "mark_cell",
    "fig204_lines", "table201_rows", "table201_figure", "ground_power_breakdown_figure",
    "INFEASIBLE_TEXT",
]

#: quantities a design-space map can show: column -> (label, unit shown, scale from SI)
MAP_QUANTITIES: dict[str, tuple[str, str, float]] = {
    "ground_power_W": ("Peak ground power P_g, Eq. (20.4)", "kW", 1e-3),
    "onboard_power_W": ("Peak on-board power P_ob, Eq. (20.7)", "kW", 1e-3),
    "added_mass_kg": ("Added on-board mass dm, Eq. (20.8)", "kg", 1.0),
    "ground_area_m2": ("Ground area A_g, Eq. (20.5)", "m²", 1.0),
    "takeoff_speed_ms": ("Take-off speed v* (with m + dm), Eq. (20.3)", "m/s", 1.0),
    "ground_power_frac": ("Ground power as a fraction of the rated power, P_g / P_m", "%",
                          100.0),
    "onboard_power_frac": ("On-board power as a fraction of the rated power, P_ob / P_m", "%",
                           100.0),
    "added_mass_frac": ("Added mass as a fraction of the aircraft mass, dm / m", "%", 100.0),
    # what the design yields at a site (power.maps.annual_energy_map's columns, not sizing's)
    "rated_power_W": ("Rated power P_rated, the pumping cycle's most mean power", "kW", 1e-3),
    "annual_energy_MWh": ("Annual energy at the site, the pumping cycle's year", "MWh/yr", 1.0),
    "capacity_factor": ("Capacity factor at the site, annual energy / (P_rated × 1 year)", "%",
                        100.0),
    "ground_power_over_rated_power": ("P_g / P_rated, the take-off's peak ground power over "
                                      "the cycle's rated power", "%", 100.0),
    "cut_in_wind_ms": ("Cut-in wind, the least wind with cycle power (1 m/s steps)", "m/s",
                       1.0),
}
#: the map quantities of a design's yield at a site: not in a sizing frame, the page adds them
#: (power.maps.MAP_COLUMNS; the figures do not import power)
POWER_QUANTITIES = ("rated_power_W", "cut_in_wind_ms", "annual_energy_MWh", "capacity_factor",
                    "ground_power_over_rated_power")

#: the inputs a design-space map can put on an axis: column -> (label, unit)
AXIS_VARIABLES: dict[str, tuple[str, str]] = {
    "wing_loading_kg_m2": ("wing loading w_l", "kg/m²"),
    "wingspan_m": ("wingspan d", "m"),
    "rail_length_m": ("ground travel L", "m"),
}

#: every output of a design, as its hover or the page's clicked-design panel shows it:
#: column -> (label, unit, scale, format)
HOVER_OUTPUTS: dict[str, tuple[str, str, float, str]] = {
    "wing_area_m2": ("wing area A", "m²", 1.0, ".3g"),
    "chord_m": ("chord c", "m", 1.0, ".3g"),
    "mass_kg": ("mass m", "kg", 1.0, ".4g"),
    "added_mass_kg": ("added mass dm", "kg", 1.0, ".3g"),
    "total_mass_kg": ("m + dm", "kg", 1.0, ".4g"),
    "takeoff_speed_ms": ("v* (m + dm)", "m/s", 1.0, ".3g"),
    "takeoff_speed_no_dm_ms": ("v* (m alone)", "m/s", 1.0, ".3g"),
    "mech_power_W": ("rated power P_m", "kW", 1e-3, ".4g"),
    "ground_power_W": ("ground power P_g", "kW", 1e-3, ".3g"),
    "ground_power_frac": ("P_g / P_m", "%", 100.0, ".3g"),
    "onboard_power_W": ("on-board power P_ob", "kW", 1e-3, ".3g"),
    "onboard_power_frac": ("P_ob / P_m", "%", 100.0, ".3g"),
    "thrust_N": ("climb thrust F_T", "N", 1.0, ".3g"),
    "ground_area_m2": ("ground area A_g", "m²", 1.0, ".4g"),
    "added_mass_frac": ("dm / m", "%", 100.0, ".3g"),
}
#: the yield shown too when the frame has the POWER_QUANTITIES: column -> as HOVER_OUTPUTS
POWER_HOVER_OUTPUTS: dict[str, tuple[str, str, float, str]] = {
    "rated_power_W": ("pumping cycle's rated power P_rated", "kW", 1e-3, ".4g"),
    "cut_in_wind_ms": ("cut-in wind", "m/s", 1.0, ".3g"),
    "annual_energy_MWh": ("annual energy", "MWh/yr", 1.0, ".4g"),
    "capacity_factor": ("capacity factor", "%", 100.0, ".3g"),
    "ground_power_over_rated_power": ("P_g / P_rated", "%", 100.0, ".3g"),
}

#: what a map's hover shows of each design besides the map's own quantity: the budgets'
#: quantities (what a design is sized against). The rest of HOVER_OUTPUTS is one click away
#: (the clicked design's panel): every column in the hover is 10,000 float32 values more per
#: 100 x 100 map to build, encode and send (15 columns were 1 MB of JSON)
HOVER_MAIN = ("ground_power_W", "onboard_power_W", "added_mass_kg", "takeoff_speed_ms",
              "ground_area_m2")
#: and of the yield at a site, when the frame has it
POWER_HOVER_MAIN = ("rated_power_W", "annual_energy_MWh", "capacity_factor")
#: the hover's last line: where the rest is
HOVER_MORE_TEXT = "<i>click the design for all its outputs</i>"

INFEASIBLE_TEXT = "infeasible: no added mass dm satisfies Eq. (20.8)"
_INFEASIBLE_COLOUR = "rgb(150, 150, 150)"
#: a feasible design with no power at the site: off the colour scale (a log scale has no 0)
NO_POWER_TEXT = "no power at this site: no wind up to the cut-out gives the cycle net power"
_NO_POWER_COLOUR = "rgb(40, 40, 40)"


def _column(frame: pd.DataFrame, name: str) -> np.ndarray:
    if name == "added_mass_frac":
        return frame["added_mass_kg"].to_numpy() / frame["mass_kg"].to_numpy()
    return frame[name].to_numpy(dtype=float)


def _grid(frame: pd.DataFrame, x: str, y: str):
    """The frame's rows as a (ny, nx) grid, y varying slowest; raises ValueError otherwise."""
    xs = np.unique(frame[x].to_numpy())
    ys = np.unique(frame[y].to_numpy())
    if xs.size * ys.size != len(frame):
        raise ValueError(f"the frame is not a full grid of {x} x {y}: {len(frame)} rows, "
                         f"{xs.size} x {ys.size} values")
    order = np.lexsort((frame[x].to_numpy(), frame[y].to_numpy()))
    return xs, ys, order


def _log_ticks(lo: float, hi: float) -> list[float]:
    """1-2-5 ticks covering [lo, hi] (both > 0), at most about a dozen."""
    ticks = []
    for e in range(math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1):
        ticks += [m * 10.0**e for m in (1, 2, 5)]
    inside = [t for t in ticks if lo <= t <= hi]
    if len(inside) > 12:
        inside = [t for t in inside if f"{t:g}"[0] == "1"]
    return inside or [lo, hi]


def hover_outputs(quantity: str, has_power: bool) -> dict[str, tuple[str, str, float, str]]:
    """What a map of ``quantity`` shows in each design's hover, in order: the quantity, then
    HOVER_MAIN (and POWER_HOVER_MAIN when the frame has the yield); as HOVER_OUTPUTS."""
    every = {**HOVER_OUTPUTS, **(POWER_HOVER_OUTPUTS if has_power else {})}
    main = HOVER_MAIN + (POWER_HOVER_MAIN if has_power else ())
    return {c: every[c] for c in dict.fromkeys((quantity, *main)) if c in every}


def design_rows(row: dict[str, float], has_power: bool = False) -> list[tuple[str, str, str]]:
    """Every output of one design (``row``: a sweep frame's row, SI units; with the yield's
    columns when ``has_power``) as ``(label, value, unit)``, in HOVER_OUTPUTS' order, to the
    hover's digits, as d3 writes them (41.0 and 1.68e+3 to 3 digits, not 41 and 1.68e+03); an
    output with no value (NaN: e.g. the cut-in without power) reads "none"."""
    every = {**HOVER_OUTPUTS, **(POWER_HOVER_OUTPUTS if has_power else {})}
    out = []
    for column, (label, unit, scale, fmt) in every.items():
        value = (float(row["added_mass_kg"]) / float(row["mass_kg"])
                 if column == "added_mass_frac" else float(row[column]))
        text = "none" if not math.isfinite(value) else re.sub(
            r"e([+-])0*(\d)", r"e\1\2", f"{value * scale:#{fmt}}".rstrip("."))
        out.append((label, text, unit))
    return out


def design_space_figure(frame: pd.DataFrame, x: str, y: str, quantity: str,
                        kind: str = "heatmap", title: str | None = None,
                        log_colour: bool = False,
                        of_designs: int | None = None,
                        sized_designs: int | None = None) -> go.Figure:
    """A map of ``quantity`` over the grid ``x`` x ``y`` of a ``sizing.sweep`` frame.

    Infeasible designs (``feasible`` False) are masked in grey, labelled on the map and in the
    legend; hovering any design shows the quantity and the main outputs (:func:`hover_outputs`)
    with their units, and says that a click shows the rest (:func:`design_rows`, the page's
    clicked-design panel). The grids travel as float32 (colours and 3-4 digit hover values
    need no more; the axes' values stay exact: a click reads them back).
    ``kind`` is "heatmap" or "contour"; ``log_colour`` spaces the colours logarithmically (the
    colour bar is labelled in the quantity's unit). ``of_designs``: the frame is a thinned
    grid of this many designs (a large background sweep); the subtitle says so.
    ``sized_designs``: a cancelled sweep sized only this many of the ``of_designs``; the
    frame's ``sized`` column is False where it did not reach (left blank, neither coloured
    nor grey), and the subtitle says how many were sized.

    A quantity of POWER_QUANTITIES needs the frame to carry those columns (the page adds
    ``power.maps.annual_energy_map``'s); the hover then shows the yield too (POWER_HOVER_MAIN),
    and a feasible design with no power at the site (rated power 0), or a value the colour
    scale cannot hold (none, or 0 on a log scale), is drawn dark and named in the legend:
    neither blank nor grey.
    """
    if quantity not in MAP_QUANTITIES:
        raise ValueError(f"quantity={quantity!r} is not allowed: must be one of "
                         + ", ".join(MAP_QUANTITIES))
    has_power = all(c in frame for c in POWER_QUANTITIES)
    if quantity in POWER_QUANTITIES and not has_power:
        raise ValueError(f"quantity={quantity!r} needs the frame's power columns: "
                         + ", ".join(c for c in POWER_QUANTITIES if c not in frame)
                         + " (power.maps.annual_energy_map)")
    if kind not in ("heatmap", "contour"):
        raise ValueError(f"kind={kind!r} is not allowed: must be 'heatmap' or 'contour'")
    xs, ys, order = _grid(frame, x, y)
    shape = (ys.size, xs.size)
    label, unit, scale = MAP_QUANTITIES[quantity]
    feasible = frame["feasible"].to_numpy()[order].reshape(shape).astype(bool)
    sized = (frame["sized"].to_numpy()[order].reshape(shape).astype(bool)
             if "sized" in frame else np.ones(shape, dtype=bool))
    infeasible = sized & ~feasible  # grey; a design not sized is blank
    z = (_column(frame, quantity)[order] * scale).reshape(shape).astype(np.float32)
    z = np.where(feasible, z, np.nan)
    no_power = np.zeros(shape, dtype=bool)
    if quantity in POWER_QUANTITIES:
        rated = frame["rated_power_W"].to_numpy(dtype=float)[order].reshape(shape)
        no_power = sized & feasible & ((rated <= 0) | ~np.isfinite(z)
                                       | (log_colour & (z <= 0)))
        z = np.where(no_power, np.nan, z)
    colorbar = dict(title=dict(text=f"{label.split(',')[0]}<br>({unit})", side="right"))
    positive = z[np.isfinite(z) & (z > 0)]
    if log_colour and positive.size:
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.where(z > 0, np.log10(z), np.nan)
        ticks = _log_ticks(float(positive.min()), float(positive.max()))
        colorbar = dict(title=dict(text=f"{label.split(',')[0]}<br>({unit}, log scale)",
                                   side="right"),
                        tickvals=np.log10(ticks).tolist(), ticktext=[f"{t:g}" for t in ticks])
    hover = hover_outputs(quantity, has_power)
    hover_cols = list(hover)
    custom = np.stack([_column(frame, c)[order].reshape(shape) * hover[c][2]
                       for c in hover_cols], axis=-1).astype(np.float32)
    (xl, xu), (yl, yu) = AXIS_VARIABLES[x], AXIS_VARIABLES[y]
    fx, fy = _grid_format(xs), _grid_format(ys)
    axes_lines = [f"{xl} = %{{x:{fx}}} {xu}", f"{yl} = %{{y:{fy}}} {yu}"]
    outputs = {c: f"{hover[c][0]} = %{{customdata[{i}]:{hover[c][3]}}} {hover[c][1]}"
               for i, c in enumerate(hover_cols)}
    lines = [*axes_lines, "<b>feasible design</b>", *outputs.values(), HOVER_MORE_TEXT]
    common = dict(
        x=xs, y=ys, z=z, customdata=custom, colorscale="Viridis", colorbar=colorbar,
        hovertemplate="<br>".join(lines) + "<extra></extra>", name=label,
    )
    n_bad = int(infeasible.sum())
    subtitle = _map_subtitle(int(sized.sum()), n_bad, of_designs, sized_designs)
    # the layout given whole to the figure: plotly's update_layout / update_xaxes on a built
    # figure took two thirds of this function's time. The axes hold the grid (a heatmap's
    # cells to their edges) whatever is drawn on it later: a budget's contour or a legend
    # entry would otherwise stretch them (down to 0)
    layout = dict(
        title=dict(text=f"{title or label}<br><sup>{subtitle}</sup>"),
        margin=dict(l=70, r=20, t=80, b=60),
        legend=dict(orientation="h", x=0, y=-0.18), height=560,
        xaxis=dict(title=dict(text=f"{xl} ({xu})"), range=_grid_range(xs, kind == "heatmap")),
        yaxis=dict(title=dict(text=f"{yl} ({yu})"), range=_grid_range(ys, kind == "heatmap")),
    )
    if kind == "heatmap":
        fig = go.Figure(go.Heatmap(**common, hoverongaps=False), layout=layout)
    else:
        # contour labels would show log10 values on a log colour scale: the bar says it all
        fig = go.Figure(go.Contour(**common, connectgaps=False, ncontours=15,
                                   contours=dict(showlabels=not log_colour,
                                                 labelfont=dict(size=11, color="white"))),
                        layout=layout)
    if n_bad:
        _add_infeasible(fig, xs, ys, infeasible, axes_lines)
    if no_power.any():
        # undefined without power: the cut-in, the capacity factor, P_g / P_rated
        shown = [line for c, line in outputs.items()
                 if c not in ("cut_in_wind_ms", "capacity_factor", "ground_power_over_rated_power")]
        zero = (f"0 {unit}" if quantity in ("rated_power_W", "annual_energy_MWh",
                                            "capacity_factor") else "none")
        _add_no_power(fig, xs, ys, no_power, custom,
                      [*axes_lines, f"<b>{NO_POWER_TEXT}</b>", *shown, HOVER_MORE_TEXT], zero)
    return fig


def grid_decimals(step: float) -> int:
    """The decimals that tell grid values ``step`` apart, no more: the fewest ``d`` with
    10^-d <= step (0.23 -> 1, 0.019 -> 2, 5 -> 0, 50 -> -1: tens)."""
    return math.ceil(-math.log10(step) - 1e-9)


def _grid_format(values: np.ndarray) -> str:
    """The hover's d3 format of a map axis' grid values: to the grid's resolution
    (:func:`grid_decimals` of its smallest step, trailing zeros trimmed), as the clicked
    design reads; 4 significant digits for a single value."""
    steps = np.diff(np.asarray(values, dtype=float))
    steps = steps[steps > 0]
    if not steps.size:
        return ".4g"
    return f".{max(grid_decimals(float(steps.min())), 0)}~f"


def _grid_range(values: np.ndarray, cells: bool) -> list[float]:
    """An axis range over a map's grid values: to the outer cells' edges (``cells``, half a
    step beyond the ends) or from the first value to the last."""
    lo, hi = float(values[0]), float(values[-1])
    if not cells or values.size < 2:
        return [lo, hi] if hi > lo else [lo - 0.5, hi + 0.5]
    return [lo - (float(values[1]) - lo) / 2, hi + (hi - float(values[-2])) / 2]


def mark_cell(x: float, y: float, dx: float, dy: float, text: str) -> list[dict]:
    """Layout shapes that mark the grid cell centred on (``x``, ``y``) of size ``dx`` x
    ``dy`` (a clicked design): the cell outlined, and a ring of fixed size round it (a cell
    of a fine grid is a few pixels), black round white so that they read on every colour;
    ``text`` is the shapes' name (what the design is)."""
    cell = dict(type="rect", xref="x", yref="y", x0=x - dx / 2, x1=x + dx / 2,
                y0=y - dy / 2, y1=y + dy / 2, layer="above", name=text,
                line={"color": "black", "width": 1.5})
    ring = dict(type="circle", xref="x", yref="y", xsizemode="pixel", ysizemode="pixel",
                xanchor=x, yanchor=y, x0=-11, x1=11, y0=-11, y1=11, layer="above", name=text)
    return [cell, {**ring, "line": {"color": "black", "width": 4}},
            {**ring, "line": {"color": "white", "width": 1.5}}]


def _add_infeasible(fig: go.Figure, xs, ys, infeasible: np.ndarray,
                    axes_lines: list[str]) -> None:
    """The grey mask of the infeasible designs (``axes_lines``: the hover's lines of the two
    axis values), its legend entry and a label at the middle of the infeasible cells."""
    mask = np.where(infeasible, 1.0, np.nan).astype(np.float32)
    fig.add_trace(go.Heatmap(
        x=xs, y=ys, z=mask, colorscale=[[0, _INFEASIBLE_COLOUR], [1, _INFEASIBLE_COLOUR]],
        showscale=False, hoverongaps=False, name="infeasible",
        hovertemplate="<br>".join(axes_lines) + "<br>"
        f"<b>{INFEASIBLE_TEXT}</b><br>(each added kilogram needs more than a kilogram of "
        "batteries and motors)<extra></extra>",
    ))
    # legend entry for the mask, and a label at the middle of the infeasible cells
    fig.add_trace(go.Scatter(x=[None], y=[None], mode="markers", name="infeasible region",
                             marker=dict(symbol="square", size=14,
                                         color=_INFEASIBLE_COLOUR)))
    iy, ix = np.nonzero(infeasible)
    cx, cy = xs[int(np.median(ix))], ys[int(np.median(iy))]
    fig.add_annotation(x=cx, y=cy, text="infeasible<br>(no fixed point of Eq. 20.8)",
                       showarrow=False, bgcolor="rgba(255,255,255,0.85)",
                       bordercolor=_INFEASIBLE_COLOUR, font=dict(size=12))


def _add_no_power(fig: go.Figure, xs, ys, no_power: np.ndarray, custom: np.ndarray,
                  hover_lines: list[str], zero: str) -> None:
    """The dark cells of the feasible designs without power at the site (``hover_lines`` their
    hover) and their legend entry, naming the map's value there (``zero``)."""
    fig.add_trace(go.Heatmap(
        x=xs, y=ys, z=np.where(no_power, 1.0, np.nan).astype(np.float32), customdata=custom,
        colorscale=[[0, _NO_POWER_COLOUR], [1, _NO_POWER_COLOUR]], showscale=False,
        hoverongaps=False, name="no power",
        hovertemplate="<br>".join(hover_lines) + "<extra></extra>"))
    fig.add_trace(go.Scatter(x=[None], y=[None], mode="markers",
                             name=f"no power at this site ({zero})", showlegend=True,
                             marker=dict(symbol="square", size=14, color=_NO_POWER_COLOUR)))


def _map_subtitle(n_drawn: int, n_bad: int, of_designs: int | None,
                  sized_designs: int | None) -> str:
    """How many designs a map draws, of how many, and the share of them infeasible."""
    share = 100.0 * n_bad / max(n_drawn, 1)
    subtitle = (f"{n_drawn:,} designs, {share:.1f} % infeasible" if n_bad
                else f"{n_drawn:,} designs, all feasible")
    if of_designs and of_designs != n_drawn:
        subtitle = (f"{n_drawn:,} of {of_designs:,} designs drawn, "
                    + (f"{share:.1f} % of them infeasible" if n_bad else "all feasible"))
    if of_designs and sized_designs is not None:
        subtitle = (f"cancelled run: {sized_designs:,} of {of_designs:,} designs sized, "
                    f"{n_drawn:,} of them drawn (blank: not sized), "
                    + (f"{share:.1f} % infeasible" if n_bad else "all feasible"))
    return subtitle


_BUDGET_COLOURS = ("#d62728", "#ff7f0e", "#1f77b4", "#9467bd", "#8c564b")


def add_budgets(fig: go.Figure, frame: pd.DataFrame, x: str, y: str,
                limits: dict[str, tuple]) -> go.Figure:
    """Each budget's boundary (the contour where the quantity equals its limit) on a design
    map, and the designs that break any budget shaded. ``limits``: sizing column ->
    (limit in the column's SI unit, symbol, unit shown[, shown per SI unit: 1e-3 for kW])."""
    xs, ys, order = _grid(frame, x, y)
    shape = (ys.size, xs.size)
    feasible = frame["feasible"].to_numpy()[order].reshape(shape).astype(bool)
    broken = np.zeros(shape, dtype=bool)
    for i, (column, (limit, symbol, unit, *scale)) in enumerate(limits.items()):
        z = frame[column].to_numpy(dtype=float)[order].reshape(shape)
        broken |= feasible & (z > limit)
        colour = _BUDGET_COLOURS[i % len(_BUDGET_COLOURS)]
        fig.add_trace(go.Contour(
            x=xs, y=ys, z=np.where(feasible, z, np.nan).astype(np.float32), showscale=False,
            hoverinfo="skip",
            contours=dict(start=limit, end=limit, size=1.0, coloring="none", showlabels=False),
            line=dict(color=colour, width=3),
            name=f"{symbol} = {limit * (scale[0] if scale else 1.0):g} {unit}",
            showlegend=True))
    if broken.any():
        fig.add_trace(go.Heatmap(
            x=xs, y=ys, z=np.where(broken, 1.0, np.nan).astype(np.float32), showscale=False,
            hoverongaps=False,
            colorscale=[[0, "rgba(255,255,255,0.6)"], [1, "rgba(255,255,255,0.6)"]],
            name="breaks a budget", hovertemplate="breaks a budget<extra></extra>"))
        fig.add_trace(go.Scatter(x=[None], y=[None], mode="markers", name="breaks a budget "
                                 "(paler)", marker=dict(symbol="square", size=14,
                                                        color="rgba(200,200,200,0.8)")))
    return fig


def add_solved_curve(fig: go.Figure, solved: pd.DataFrame, x: str, y: str, free: str,
                     words: str) -> go.Figure:
    """The solved curve of ``sizing.solve`` (one value of ``free`` for each value of the other
    axis) on a design map, with what limits it in the hover."""
    other = y if free == x else x
    ok = solved[free].notna()
    fig.add_trace(go.Scatter(
        x=solved.loc[ok, x], y=solved.loc[ok, y], mode="lines", name=words,
        line=dict(color="black", width=3, dash="dash"),
        customdata=np.stack([solved.loc[ok, "limited_by"]], axis=-1),
        hovertemplate=f"{AXIS_VARIABLES[other][0]} = %{{{'y' if other == y else 'x'}:.4g}}"
        f"<br>{AXIS_VARIABLES[free][0]} = %{{{'x' if free == x else 'y'}:.4g}} "
        f"{AXIS_VARIABLES[free][1]}<br>limited by %{{customdata[0]}}<extra></extra>"))
    return fig


def fig204_lines(frame: pd.DataFrame, as_fraction: bool = False) -> go.Figure:
    """Fig. 20.4 for any wingspans: P_g (solid) and P_ob (dashed) against wing loading.

    ``frame`` has a ``panel`` column (one panel per wingspan), as ``sizing.compare.fig204_frame``;
    stretches of infeasible wing loadings are named in a note under the panel.
    """
    fig = fig204_figure(frame, as_fraction)
    panels = list(dict.fromkeys(frame["panel"]))
    for col, panel in enumerate(panels, start=1):
        part = frame[frame["panel"] == panel]
        bad = part.loc[~part["feasible"].astype(bool), "wing_loading_kg_m2"]
        if len(bad):
            xref = "x domain" if col == 1 else f"x{col} domain"
            yref = "y domain" if col == 1 else f"y{col} domain"
            fig.add_annotation(
                x=0.98, y=0.98, xref=xref, yref=yref, xanchor="right", yanchor="top",
                showarrow=False, bgcolor="rgba(255,255,255,0.85)",
                text=f"infeasible for w_l ≥ {bad.min():.3g} kg/m²<br>(no fixed point of "
                "Eq. 20.8)" if bad.max() >= part["wing_loading_kg_m2"].max()
                else f"infeasible for w_l in {bad.min():.3g}-{bad.max():.3g} kg/m²")
    fig.update_layout(height=420, margin=dict(l=70, r=20, t=90, b=40))
    return fig


def _fmt(value: float | None, scale: float) -> str:
    """Three significant digits, never in exponent notation (1200, not 1.2e+03)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    v = value * scale
    return f"{v:.0f}" if abs(v) >= 1000 else f"{v:.3g}"


def _unit(unit: str) -> str:
    return unit.replace("m2", "m²")


def table201_rows(comparison: pd.DataFrame, units: dict) -> list[dict]:
    """Table 20.1 for display: one row per quantity; ours, the chapter's and the difference.

    ``comparison`` is ``sizing.compare.table201_comparison()``; ``units`` is
    ``sizing.compare.QUANTITY_UNITS`` (quantity -> (label, unit, scale)).
    """
    rows = []
    for quantity, (label, unit, scale) in units.items():
        row = {"quantity": f"{label} ({_unit(unit)})"}
        part = comparison[comparison["quantity"] == quantity]
        for r in part.itertuples(index=False):
            chapter = None if r.chapter is None or pd.isna(r.chapter) else float(r.chapter)
            row[f"{r.aircraft}|ours"] = _fmt(float(r.ours), scale)
            row[f"{r.aircraft}|chapter"] = "–" if chapter is None else _fmt(chapter, scale)
            diff = r.relative_difference
            row[f"{r.aircraft}|diff"] = "" if diff is None or pd.isna(diff) else \
                _percent_difference(float(diff))
        rows.append(row)
    return rows


def _percent_difference(diff: float) -> str:
    """A relative difference in % to one decimal, signed (``+1.2 %``, ``-3.4 %``); one that
    rounds to zero is ``0.0 %``, never ``-0.0 %``."""
    shown = round(100.0 * diff, 1)
    return "0.0 %" if shown == 0 else f"{shown:+.1f} %"


def _rounding(printed: float) -> float:
    """Half a unit of the last digit of a printed value (15.7 -> 0.05, 124 -> 0.5)."""
    text = f"{printed:g}"
    decimals = len(text.split(".")[1]) if "." in text else 0
    return 0.5 * 10.0**-decimals


def table201_figure(comparison: pd.DataFrame, units: dict) -> go.Figure:
    """Relative difference of our Table 20.1 values from the chapter's, per quantity.

    The hover names the chapter's rounding (half a unit of the last printed digit, relative to
    the printed value): a difference within it is rounding, not disagreement.
    """
    fig = go.Figure()
    known = comparison.dropna(subset=["chapter"])
    labels = {q: f"{lab} ({_unit(u)})" for q, (lab, u, _) in units.items()}
    for aircraft, part in known.groupby("aircraft", sort=False):
        scale = part["quantity"].map(lambda q: units[q][2])
        printed = part["chapter"].astype(float) * scale
        rounding = [100 * _rounding(p) / abs(p) for p in printed]
        fig.add_trace(go.Bar(
            y=part["quantity"].map(labels), x=100 * part["relative_difference"].astype(float),
            orientation="h", name=aircraft,
            customdata=np.stack([part["ours"] * scale, printed, rounding], axis=-1),
            hovertemplate="%{y}<br>ours %{customdata[0]:.3g}, chapter %{customdata[1]:g}"
            "<br>difference %{x:+.1f} % (the chapter's rounding: ±%{customdata[2]:.2g} %)"
            "<extra>" + aircraft + "</extra>",
        ))
    fig.update_layout(
        barmode="group", height=420,
        title="Our values against the chapter's printed Table 20.1",
        xaxis_title="(ours − chapter) / chapter (%)", yaxis=dict(autorange="reversed"),
        margin=dict(l=220, r=20, t=60, b=50), legend=dict(orientation="h", y=-0.15),
    )
    fig.add_vline(x=0, line_color="black", line_width=1)
    return fig


def ground_power_breakdown_figure(parts_W: dict[str, float], form: str) -> go.Figure:
    """The three terms of Eq. (20.4) for one design: inertia, drag, viscous friction (kW)."""
    names = list(parts_W)
    values = [parts_W[n] / 1e3 for n in names]
    # the layout given whole: update_layout on the built figure took half the Sizing page's
    # callback (the page redraws this on every input typed)
    return go.Figure(
        go.Bar(x=values, y=names, orientation="h", marker_color="#1f5fa8",
               text=[f"{v:.3g} kW" for v in values], textposition="auto",
               hovertemplate="%{y}: %{x:.4g} kW<extra></extra>"),
        layout=dict(
            height=220, margin=dict(l=200, r=20, t=50, b=45),
            title=dict(text=f"Terms of the peak ground power P_g, Eq. (20.4), {form} form",
                       font=dict(size=13)),
            xaxis=dict(title=dict(text="power (kW)")), yaxis=dict(autorange="reversed"),
        ))
