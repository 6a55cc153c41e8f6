"""Figures of a design study (pure: the per-design table in, a plotly figure out).

The maps are drawn over the grid's first two axes that vary (wing loading, wingspan, rail
length, in that order); a third varying axis is shown one value at a time (``slice_value``).
A study of several Dryden intensities adds the envelope's edge as a map value and
:func:`envelope_figure` (each design's share landed against W20). A study with a site adds
each design's year there (annual energy, capacity factor, rated power, the energy per kW of
P_g and per m² of A_g: :data:`YIELD_VALUES`) as map values, and the Pareto plot of an energy
objective draws the annual energy (or the ratio) against landing success, most to the right.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import plotly.graph_objects as go

from figures.common import legend_below

__all__ = ["AXIS_COLUMNS", "MAP_VALUES", "YIELD_VALUES", "PARETO_AXES", "varying_axes",
           "study_map", "pareto_figure", "envelope_figure", "log_ticks"]

#: the grid's axes: sizing column -> axis title
AXIS_COLUMNS = {"wing_loading_kg_m2": "wing loading w_l [kg/m²]",
                "wingspan_m": "wingspan d [m]", "rail_length_m": "rail length L [m]"}
#: what a map can show: column -> (title, colour-bar title, colour scale, format)
MAP_VALUES = {
    "landed_share": ("Landing success: share of flights on the rails", "landed [%]", "RdYlGn",
                     ".0%"),
    "slide_power_over_eq20_4": ("Peak slide-motor power / Eq. 20.4 (the design's P_g)",
                                "simulated / P_g", "RdBu_r", ".2f"),
    "slide_power_over_eq20_4_factored_plant": (
        "Peak slide-motor power / Eq. 20.4 factored, on the simulated plant",
        "simulated / Eq. 20.4", "RdBu_r", ".2f"),
    "slide_power_over_eq20_4_expanded_plant": (
        "Peak slide-motor power / Eq. 20.4 expanded, on the simulated plant",
        "simulated / Eq. 20.4", "RdBu_r", ".2f"),
    "liftoff_speed_over_v_star": ("Lift-off speed / v* (Eq. 20.3)", "simulated / v*", "RdBu_r",
                                  ".3f"),
    "travel_over_rail_length": ("Ground travel to lift-off / L", "simulated / L", "RdBu_r",
                                ".3f"),
    "onboard_power_over_eq20_7": ("Peak on-board power / Eq. 20.7 (P_ob)", "simulated / P_ob",
                                  "Viridis", ".2f"),
    "circuit_peak_onboard_over_eq20_7": (
        "Peak on-board power of the full cycles / Eq. 20.7 (P_ob)", "simulated / P_ob",
        "Viridis", ".2f"),
    "circuit_mean_onboard_over_eq20_7": (
        "Mean on-board power of the full cycles / Eq. 20.7 (P_ob)", "simulated / P_ob",
        "Viridis", ".2f"),
    "ground_power_W": ("Analytic peak ground power P_g (Eq. 20.4)", "P_g [W]", "Viridis",
                       ",.0f"),
    "ground_area_m2": ("Analytic ground area A_g (Eq. 20.5)", "A_g [m²]", "Viridis", ",.0f"),
    "envelope_edge_w20_ms": ("Landing envelope: the W20 where the share landed falls below the "
                             "threshold", "edge W20 [m/s]", "RdYlGn", ".1f"),
    "annual_energy_MWh": ("Annual energy at the site (landings flown at the cut-in's ground "
                          "wind: failures counted where the study flew it)", "AEP [MWh/yr]",
                          "Viridis", ".3g"),
    "capacity_factor": ("Capacity factor at the site", "capacity factor [%]", "Viridis", ".0%"),
    "rated_power_W": ("Rated power of the power curve", "P_rated [W]", "Viridis", ",.0f"),
    "annual_energy_per_ground_power_MWh_kW": (
        "Annual energy per kW of ground power P_g", "AEP / P_g [MWh/yr/kW]", "Viridis", ".3g"),
    "annual_energy_per_ground_area_MWh_m2": (
        "Annual energy per m² of ground area A_g", "AEP / A_g [MWh/yr/m²]", "Viridis", ".3g"),
}
#: the map values a study has only with a site (the study table's yield columns)
YIELD_VALUES = ("annual_energy_MWh", "capacity_factor", "rated_power_W",
                "annual_energy_per_ground_power_MWh_kW", "annual_energy_per_ground_area_MWh_m2")
#: shares, drawn in per cent
_SHARES = ("landed_share", "capacity_factor")
#: simulated / analytic ratios drawn in diverging colours: centred at 1, where the two agree
_RATIOS = tuple(k for k, v in MAP_VALUES.items() if v[2] == "RdBu_r")
#: the recommended design's cell: outlined (a black edge under a gold one), its value readable
_RECOMMENDED_EDGE = (("black", 5), ("gold", 3))

#: the Pareto plot's x axis per objective: (column, axis title, title, hover format, maximised)
PARETO_AXES = {
    "ground_power": ("ground_power_W", "peak ground power P_g [W]", "Peak ground power P_g",
                     ",.0f", False),
    "ground_area": ("ground_area_m2", "ground area A_g [m²]", "Ground area A_g", ",.0f", False),
    "max_annual_energy": ("annual_energy_MWh", "annual energy at the site [MWh/yr]",
                          "Annual energy", ".3g", True),
    "max_annual_energy_per_ground_power": (
        "annual_energy_per_ground_power_MWh_kW", "annual energy per kW of P_g [MWh/yr/kW]",
        "Annual energy per kW of P_g", ".3g", True),
    "max_annual_energy_per_ground_area": (
        "annual_energy_per_ground_area_MWh_m2", "annual energy per m² of A_g [MWh/yr/m²]",
        "Annual energy per m² of A_g", ".3g", True),
}


def varying_axes(table: pd.DataFrame) -> list[str]:
    """The grid's axes with more than one value, in the grid's order (at least one)."""
    out = [c for c in AXIS_COLUMNS if c in table and table[c].nunique() > 1]
    return out or ["wingspan_m"]


def _slice(table: pd.DataFrame, slice_value: float | None) -> tuple[pd.DataFrame, str]:
    axes = varying_axes(table)
    if len(axes) < 3:
        return table, ""
    third = axes[2]
    values = np.sort(table[third].unique())
    value = values[0] if slice_value is None else values[np.argmin(np.abs(values - slice_value))]
    return table[np.isclose(table[third], value)], f" ({AXIS_COLUMNS[third]} = {value:g})"


def _cell_edges(centres: np.ndarray, k: int) -> tuple[float, float]:
    """The edges of heat-map cell ``k`` along an axis of cell centres, as plotly draws them
    (half-way to each neighbour; the end cells as wide as their neighbour's gap)."""
    if len(centres) < 2:
        return k - 0.5, k + 0.5
    gaps = np.diff(centres)
    left = gaps[k - 1] if k > 0 else gaps[0]
    right = gaps[k] if k < len(gaps) else gaps[-1]
    return float(centres[k] - left / 2), float(centres[k] + right / 2)


def study_map(table: pd.DataFrame, value: str, slice_value: float | None = None,
              height: int = 420) -> go.Figure:
    """A heat map of ``value`` over the grid; the designs that meet the threshold and the
    budgets (the region) ringed, the recommended one's cell outlined (its value readable, and
    named in its hover), infeasible cells left blank; a simulated / analytic ratio in
    diverging colours centred at 1."""
    title, bar, scale, fmt = MAP_VALUES[value]
    frame, where = _slice(table, slice_value)
    axes = varying_axes(table)
    x = axes[0]
    y = axes[1] if len(axes) > 1 else None
    xs = np.sort(frame[x].unique())
    ys = np.sort(frame[y].unique()) if y else np.array([0.0])
    z = np.full((len(ys), len(xs)), np.nan)
    text = np.full(z.shape, "", dtype=object)
    for _, row in frame.iterrows():
        i = int(np.argmin(np.abs(ys - row[y]))) if y else 0
        j = int(np.argmin(np.abs(xs - row[x])))
        v = row.get(value)
        if isinstance(v, int | float) and math.isfinite(v):
            z[i, j] = v
            text[i, j] = format(v, fmt)
        elif value == "envelope_edge_w20_ms" and value in row and row.get("flights_flown", 0):
            text[i, j] = "beyond"  # flown, and not below the threshold at any intensity
        else:
            text[i, j] = "infeasible" if not row.get("feasible", True) else str(
                row.get("verdict", ""))
    best = frame[frame.get("recommended", pd.Series(False, index=frame.index)).astype(bool)]
    note = np.full(z.shape, "", dtype=object)
    cells = [(int(np.argmin(np.abs(ys - row[y]))) if y else 0,
              int(np.argmin(np.abs(xs - row[x])))) for _, row in best.iterrows()]
    for i, j in cells:
        note[i, j] = "<br>the recommended design"
    pct, landed = value in _SHARES, value == "landed_share"
    fig = go.Figure(go.Heatmap(
        x=xs, y=ys if y else ["all"], z=z * (100 if pct else 1), text=text,
        texttemplate="%{text}", colorscale=scale, zmin=0 if landed else None,
        zmax=100 if landed else None, zmid=1.0 if value in _RATIOS else None,
        colorbar={"title": {"text": bar}}, customdata=note,
        hovertemplate=f"{AXIS_COLUMNS[x]} %{{x}}<br>" + (f"{AXIS_COLUMNS[y]} %{{y}}<br>" if y
                                                           else "") + f"{bar} %{{text}}"
        "%{customdata}<extra></extra>"))
    region = frame[frame.get("in_region", pd.Series(False, index=frame.index)).astype(bool)]
    if len(region):
        fig.add_trace(go.Scatter(
            x=region[x], y=region[y] if y else ["all"] * len(region), mode="markers",
            name="meets threshold and budgets", marker={"symbol": "square-open", "size": 34,
                                                        "color": "black", "line": {"width": 2}},
            hoverinfo="skip"))
    if cells:  # the cell outlined, its value left readable; the legend's entry alone
        fig.add_trace(go.Scatter(
            x=[None], y=[None], mode="markers", name="recommended design",
            marker={"symbol": "square-open", "size": 14, "color": "gold",
                    "line": {"width": 3}}))
    for i, j in cells:
        x0, x1 = _cell_edges(xs, j)
        y0, y1 = _cell_edges(ys, i) if y else (-0.5, 0.5)
        for colour, width in _RECOMMENDED_EDGE:
            fig.add_shape(type="rect", x0=x0, x1=x1, y0=y0, y1=y1, xref="x", yref="y",
                          line={"color": colour, "width": width}, layer="above",
                          name="recommended design")
    fig.update_layout(title={"text": title + where, "font": {"size": 14}}, height=height,
                      margin={"l": 70, "r": 20, "t": 50, "b": 60},
                      legend={"orientation": "h", "y": -0.22},
                      xaxis={"title": AXIS_COLUMNS[x], "tickvals": list(xs)},
                      yaxis={"title": AXIS_COLUMNS[y] if y else "",
                             **({"tickvals": list(ys)} if y else {})})
    return fig


#: a log axis' ticks per decade, fewest first: the first that gives three ticks is used
_LOG_MANTISSAS = ((1.0,), (1.0, 2.0, 5.0), (1.0, 1.5, 2.0, 3.0, 5.0, 7.0),
                  (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0))


def log_ticks(values: pd.Series | np.ndarray) -> list[float]:
    """Tick values of a log axis over ``values``: whole decades, or 1-2-5 (or finer) steps
    when the data span less, three ticks at least where the data allow; [] without a
    positive value. Plotly's own log ticks label the minor steps with their first digit
    alone ('3 4 ... 1000 2 3')."""
    v = np.asarray(pd.to_numeric(pd.Series(values), errors="coerce"), dtype=float)
    v = v[np.isfinite(v) & (v > 0)]
    if not v.size:
        return []
    lo, hi = v.min() / 1.15, v.max() * 1.15  # the axis' own padding, about
    decades = range(math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1)
    for mantissas in _LOG_MANTISSAS:
        ticks = [m * 10.0**d for d in decades for m in mantissas if lo <= m * 10.0**d <= hi]
        if len(ticks) >= 3:
            return ticks
    # less than a factor of two: evenly spaced round steps (1, 2 or 5 times a power of ten)
    unit = 10.0 ** math.floor(math.log10((hi - lo) / 3))
    step = next(m * unit for m in (1.0, 2.0, 5.0, 10.0) if (hi - lo) / (m * unit) <= 5)
    return [float(k * step) for k in range(math.ceil(lo / step), math.floor(hi / step) + 1)]


def _tick_text(x: float) -> str:
    """A tick's label: whole numbers with thousands separators, else three figures."""
    return f"{x:,.0f}" if x >= 1 and float(x).is_integer() else f"{x:.3g}"


def pareto_figure(table: pd.DataFrame, objective: str, threshold: float,
                  height: int = 420) -> go.Figure:
    """The objective against landing success, one point a design coloured by span; the Pareto
    front drawn through: no design both cheaper (P_g, A_g) or yielding more (an energy
    objective: the annual energy or its ratio, :data:`PARETO_AXES`) and landing more often."""
    column, label, title, fmt, most = PARETO_AXES[objective]
    flown = np.isfinite(table["landed_share"].astype(float))
    has = column in table
    if has:
        flown &= np.isfinite(pd.to_numeric(table[column], errors="coerce"))
    frame = table[flown].copy()
    fig = go.Figure()
    if not has:
        fig.add_annotation(text="this study has no site: no annual energy", showarrow=False,
                           x=0.5, y=0.5, xref="paper", yref="paper")
    elif not len(frame):
        fig.add_annotation(text="no design was flown", showarrow=False, x=0.5, y=0.5,
                           xref="paper", yref="paper")
    else:
        fig.add_trace(go.Scatter(
            x=frame[column], y=100 * frame["landed_share"], mode="markers", name="designs",
            marker={"size": 11, "color": frame["wingspan_m"], "colorscale": "Viridis",
                    "colorbar": {"title": {"text": "d [m]"}},
                    "line": {"width": 1, "color": "black"}},
            customdata=np.stack([frame["wingspan_m"], frame["wing_loading_kg_m2"],
                                 frame["rail_length_m"], 100 * frame["landed_ci_low"],
                                 100 * frame["landed_ci_high"]], axis=1),
            hovertemplate="d %{customdata[0]:g} m, w_l %{customdata[1]:g} kg/m², L "
            "%{customdata[2]:g} m<br>" + label + f" %{{x:{fmt}}}<br>landed %{{y:.1f}} % "
            "(%{customdata[3]:.1f} to %{customdata[4]:.1f})<extra></extra>",
            error_y={"type": "data", "symmetric": False,
                     "array": 100 * (frame["landed_ci_high"] - frame["landed_share"]),
                     "arrayminus": 100 * (frame["landed_share"] - frame["landed_ci_low"]),
                     "thickness": 1, "width": 0, "color": "rgba(0,0,0,0.3)"}))
        order = frame.sort_values([column, "landed_share"], ascending=[not most, False])
        front, best = [], -1.0
        for _, row in order.iterrows():
            if row["landed_share"] > best:
                front.append(row)
                best = row["landed_share"]
        front = pd.DataFrame(front)  # cheapest (or most energy) first
        fig.add_trace(go.Scatter(x=front[column], y=100 * front["landed_share"],
                                 mode="lines", line={"shape": "hv", "dash": "dot",
                                                     "color": "grey"},
                                 name="Pareto front", hoverinfo="skip"))
        rec = frame[frame["recommended"].astype(bool)]
        if len(rec):
            fig.add_trace(go.Scatter(x=rec[column], y=100 * rec["landed_share"],
                                     mode="markers", name="recommended design",
                                     marker={"symbol": "star", "size": 20, "color": "gold",
                                             "line": {"width": 1.5, "color": "black"}}))
    fig.add_hline(y=100 * threshold, line={"dash": "dash", "color": "firebrick"},
                  annotation_text=f"threshold {100 * threshold:g} %",
                  annotation_position="bottom right")
    ticks = [] if most or not has else log_ticks(frame[column])
    fig.update_layout(title={"text": f"{title} against landing success (Pareto plot)",
                             "font": {"size": 14}}, height=height,
                      xaxis={"title": label, "type": "linear" if most else "log",
                             **({"tickvals": ticks, "ticktext": [_tick_text(t) for t in ticks]}
                                if ticks else {})},
                      yaxis={"title": "landed on the rails [%]", "range": [-3, 103]},
                      margin={"l": 70, "r": 20, "t": 50, "b": 60},
                      legend={"orientation": "h", "y": -0.22})
    return fig


def _design_name(row: pd.Series) -> str:
    return (f"#{int(row['design_index'])}: d {row['wingspan_m']:g} m, w_l "
            f"{row['wing_loading_kg_m2']:g} kg/m², L {row['rail_length_m']:g} m")


def envelope_figure(table: pd.DataFrame, axis: list[dict], threshold: float,
                    height: int = 420) -> go.Figure:
    """Each flown design's share landed against the Dryden intensity W20 (the study's
    turbulence axis: ``axis`` as :func:`studies.design_study.intensity_columns` gives it; an
    auto intensity, whose W20 follows the wind, is left out), the threshold, and each design's
    envelope edge (``envelope_edge_w20_ms``) on it; the recommended design drawn bold."""
    stated = sorted((a for a in axis if a["w20_ms"] is not None), key=lambda a: a["w20_ms"])
    fig = go.Figure()
    flown = table[table.get("flights_flown", pd.Series(0, index=table.index)).fillna(0) > 0] \
        if len(table) else table
    if not stated or not len(flown):
        fig.add_annotation(text="no design was flown at a stated intensity" if stated else
                           "no stated intensity (auto follows the wind)", showarrow=False,
                           x=0.5, y=0.5, xref="paper", yref="paper")
    x = [a["w20_ms"] for a in stated]
    legend = len(flown) <= 12
    for _, row in flown.iterrows():
        best = bool(row.get("recommended", False))
        y = [100 * float(row[a["share"]]) if a["share"] in row and pd.notna(row[a["share"]])
             else None for a in stated]
        fig.add_trace(go.Scatter(
            x=x, y=y, mode="lines+markers", name=_design_name(row), showlegend=legend or best,
            line={"width": 3.5 if best else 1.5, **({"color": "gold"} if best else {})},
            hovertemplate=_design_name(row) + "<br>W20 %{x:.1f} m/s: landed %{y:.1f} %"
            "<extra></extra>"))
    edges = flown[np.isfinite(flown["envelope_edge_w20_ms"].astype(float))] \
        if "envelope_edge_w20_ms" in flown else flown.iloc[0:0]
    if len(edges):
        fig.add_trace(go.Scatter(
            x=edges["envelope_edge_w20_ms"], y=[100 * threshold] * len(edges), mode="markers",
            name="envelope edge", marker={"symbol": "x", "size": 11, "color": "firebrick"},
            text=[_design_name(r) for _, r in edges.iterrows()],
            hovertemplate="%{text}<br>edge W20 %{x:.1f} m/s<extra></extra>"))
    fig.add_hline(y=100 * threshold, line={"dash": "dash", "color": "firebrick"},
                  annotation_text=f"threshold {100 * threshold:g} %",
                  annotation_position="bottom left")
    left_out = " (auto, which follows the wind, not drawn)" if len(stated) < len(axis) else ""
    fig.update_layout(title={"text": "Landing envelope: share landed against the Dryden "
                             f"intensity, per design{left_out}", "font": {"size": 14}},
                      xaxis={"title": "Dryden intensity W20 [m/s]"},
                      yaxis={"title": "landed on the rails [%]", "range": [-3, 103]})
    # the legend under the axis' title, in a margin grown for its rows (about four entries
    # a row): placed at y = -0.22 of the plot, several rows of designs covered the title
    entries = sum(1 for trace in fig.data if trace.showlegend is not False)
    rows = max(1, math.ceil(entries / 4))
    legend_below(fig, height + 22 * (rows - 1), rows=rows, top=50)
    return fig
