"""Figures of what a design yields (pure: the power package's results in, plotly figures out).

Three figures of the Power & yield page: the pumping cycle's power curve (mean cycle power and
each phase's mean power against the wind at the site's reference height, its cut-in, rated and
cut-out winds marked, the winds without a steady cycle left as gaps with their reason in the
hover), the site's wind distribution (hours a year per bin, the bins the design flies in
coloured apart, the energy of each bin on a second axis) and the yield budget (the rated
energy split into what is delivered and what each cause loses, ``power.annual.LOSS_CAUSES``).
Inputs are plain data: :meth:`power.evaluate.DesignPower.curve`'s frame, the landmarks of
:class:`power.curve.CurveFeatures` as a mapping, :attr:`power.annual.AnnualYield.bins`. No Dash,
no I/O; every axis carries its unit; no two traces of a figure share a colour.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
import plotly.graph_objects as go

from figures.common import empty_figure, legend_below

__all__ = ["power_curve_figure", "site_distribution_figure", "yield_budget_figure",
           "PHASE_STYLE", "LOSS_LABELS", "BUDGET_COLOURS", "wind_axis_title"]

#: the curve's power columns: column -> (legend name, colour)
PHASE_STYLE = {
    "mean_cycle_power_W": ("mean cycle power", "#1f3b73"),
    "traction_power_W": ("traction (reel-out) mean power", "#2ca02c"),
    "retraction_power_W": ("retraction (reel-in) mean power", "#d62728"),
    "transition_power_W": ("transition mean power", "#ff7f0e"),
}
_NO_CYCLE_COLOUR = "#8c8c8c"
_LANDMARK_COLOUR = "#555555"

#: the yield budget's causes in words (``power.annual.LOSS_CAUSES``)
LOSS_LABELS = {
    "below_cut_in": "wind below cut-in",
    "above_cut_out": "wind above cut-out",
    "part_load": "part load (below rated power)",
    "launch_refused": "launches refused (gusts)",
    "landing_failed": "landings failed (repair downtime)",
    "takeoff_landing_energy": "take-off and landing energy",
}
#: the budget's colours: delivered, then each cause
BUDGET_COLOURS = {
    "delivered": "#2e7d32", "below_cut_in": "#90a4ae", "above_cut_out": "#3949ab",
    "part_load": "#f9a825", "launch_refused": "#e57373", "landing_failed": "#8e24aa",
    "takeoff_landing_energy": "#6d4c41",
}
_IN_BAND_COLOUR = "#1f77b4"
_OUT_OF_BAND_COLOUR = "#c7c7c7"
_ENERGY_COLOUR = "#e6550d"


def wind_axis_title(reference_height_m: float) -> str:
    """The wind axis of the curve and the distribution: the site's reference height's wind."""
    return f"wind speed at {reference_height_m:g} m (the site's reference height) [m/s]"


def _short(x: float) -> str:
    """Three significant digits, whole thousands rather than an exponent."""
    return f"{x:,.0f}" if abs(x) >= 1000 else f"{x:.3g}"


def _finite(x: object) -> bool:
    return isinstance(x, int | float) and math.isfinite(x)


def _landmarks(fig: go.Figure, features: Mapping) -> None:
    """Cut-in, rated and cut-out as dotted vertical lines, labelled at staggered heights."""
    marks = [("cut_in_wind_ms", "cut-in {:.1f} m/s"), ("rated_wind_ms", "rated {:.1f} m/s"),
             ("cut_out_wind_ms", "cut-out {:.1f} m/s")]
    for i, (key, words) in enumerate(marks):
        x = features.get(key)
        if not _finite(x):
            continue
        text = words.format(x)
        if key == "rated_wind_ms" and _finite(features.get("rated_power_W")):
            text += f", {_short(features['rated_power_W'] / 1e3)} kW"
        fig.add_vline(x=x, line=dict(color=_LANDMARK_COLOUR, dash="dot", width=1.5))
        fig.add_annotation(x=x, y=1.0 - 0.08 * i, xref="x", yref="paper", text=text,
                           showarrow=False, xanchor="left", yanchor="top", xshift=3,
                           font=dict(size=11, color=_LANDMARK_COLOUR),
                           bgcolor="rgba(255,255,255,0.8)")


def power_curve_figure(curve: pd.DataFrame, features: Mapping, reference_height_m: float = 100.0,
                       title: str = "Power curve of the pumping cycle (quasi-steady model)"
                       ) -> go.Figure:
    """``curve``: one row a wind (``wind_ms``, ``feasible``, ``reason`` and the power columns
    of :data:`PHASE_STYLE` in W); ``features``: ``cut_in_wind_ms``, ``rated_wind_ms``,
    ``rated_power_W``, ``cut_out_wind_ms`` (NaN where the curve has none)."""
    wind = curve["wind_ms"].to_numpy(dtype=float)
    feasible = curve["feasible"].to_numpy(dtype=bool)
    fig = go.Figure()
    for column, (name, colour) in PHASE_STYLE.items():
        kw = np.where(feasible, curve[column].to_numpy(dtype=float) / 1e3, np.nan)
        main = column == "mean_cycle_power_W"
        fig.add_trace(go.Scatter(
            x=wind, y=kw, name=name, mode="lines+markers", connectgaps=False,
            line=dict(color=colour, width=3 if main else 1.8, dash=None if main else "dash"),
            marker=dict(size=5 if main else 3),
            hovertemplate="%{x:.1f} m/s: %{y:.2f} kW<extra>" + name + "</extra>"))
    if not feasible.all():
        reasons = curve["reason"].astype(str).to_numpy()[~feasible]
        fig.add_trace(go.Scatter(
            x=wind[~feasible], y=np.zeros(int((~feasible).sum())), mode="markers",
            name="no steady cycle (hover: why)", customdata=reasons,
            marker=dict(symbol="x-thin", size=8, line=dict(width=1.5, color=_NO_CYCLE_COLOUR),
                        color=_NO_CYCLE_COLOUR),
            hovertemplate="%{x:.1f} m/s: no cycle<br>%{customdata}<extra></extra>"))
    _landmarks(fig, features)
    fig.add_hline(y=0.0, line=dict(color="#bbbbbb", width=1))
    fig.update_layout(title=title, hovermode="closest",
                      xaxis_title=wind_axis_title(reference_height_m),
                      yaxis_title="mean power at the ground station [kW]")
    legend_below(fig, 460, rows=2)
    return fig


def _bar_width(winds: np.ndarray) -> float:
    gaps = np.diff(np.unique(winds))
    return float(0.9 * gaps.min()) if gaps.size else 0.5


def site_distribution_figure(bins: Sequence[Mapping], reference_height_m: float = 100.0,
                             title: str = "The site's year: hours and energy per wind bin"
                             ) -> go.Figure:
    """``bins``: one mapping a bin (``wind_ms``, ``hours``, ``in_band``, ``energy_MWh``,
    ``launch_allowed``), as :attr:`power.annual.AnnualYield.bins`."""
    frame = pd.DataFrame(list(bins))
    if frame.empty:
        return empty_figure("no wind bins")
    wind = frame["wind_ms"].to_numpy(dtype=float)
    in_band = frame["in_band"].to_numpy(dtype=bool)
    width = _bar_width(wind)
    fig = go.Figure()
    fig.add_trace(go.Bar(
        x=wind[in_band], y=frame["hours"][in_band], width=width, name="hours in the band "
        "(cut-in to cut-out)", marker_color=_IN_BAND_COLOUR,
        customdata=frame["launch_allowed"][in_band].fillna(1.0),
        hovertemplate="%{x:.2f} m/s: %{y:.0f} h/yr, launch allowed %{customdata:.1%} of "
                      "them<extra>in the band</extra>"))
    fig.add_trace(go.Bar(
        x=wind[~in_band], y=frame["hours"][~in_band], width=width,
        name="hours outside the band", marker_color=_OUT_OF_BAND_COLOUR,
        hovertemplate="%{x:.2f} m/s: %{y:.0f} h/yr<extra>outside the band</extra>"))
    fig.add_trace(go.Scatter(
        x=wind[in_band], y=frame["energy_MWh"][in_band], yaxis="y2", mode="lines+markers",
        name="energy delivered per bin", line=dict(color=_ENERGY_COLOUR, width=2),
        marker=dict(size=5),
        hovertemplate="%{x:.2f} m/s: %{y:.2f} MWh/yr<extra>energy</extra>"))
    fig.update_layout(
        title=title, barmode="overlay", bargap=0, hovermode="closest",
        xaxis_title=wind_axis_title(reference_height_m),
        yaxis=dict(title="hours per year [h/yr]", rangemode="tozero"),
        yaxis2=dict(title="energy per bin [MWh/yr]", overlaying="y", side="right",
                    rangemode="tozero", showgrid=False, tickmode="auto"))
    legend_below(fig, 420)
    fig.update_layout(margin_r=70)
    return fig


def yield_budget_figure(delivered_MWh: float, losses_MWh: Mapping[str, float],
                        rated_power_W: float, hours_per_year: float = 8766.0) -> go.Figure:
    """One stacked horizontal bar: the rated energy ``rated_power_W x hours_per_year`` split
    into the energy delivered and each cause's loss (keys of :data:`LOSS_LABELS`), each with
    its number in the legend, its bar (when wide enough) and the hover."""
    rated_MWh = rated_power_W * hours_per_year / 1e6
    if not (_finite(rated_MWh) and rated_MWh > 0):
        return empty_figure("no rated power: the curve has no wind with a cycle", height=260)
    parts = [("delivered", "energy delivered", float(delivered_MWh))]
    parts += [(k, LOSS_LABELS.get(k, k.replace("_", " ")), float(v))
              for k, v in losses_MWh.items()]
    fig = go.Figure()
    for key, label, value in parts:
        share = value / rated_MWh
        name = f"{label}: {_short(value)} MWh/yr ({share:.1%})"
        fig.add_trace(go.Bar(
            x=[value], y=["rated energy"], orientation="h", name=name,
            marker_color=BUDGET_COLOURS.get(key, "#999999"),
            text=[f"{_short(value)}<br>{share:.0%}" if share >= 0.06 else ""],
            textposition="inside", insidetextanchor="middle",
            hovertemplate=f"{label}<br>{_short(value)} MWh/yr ({share:.1%} of the rated energy)"
                          "<extra></extra>"))
    fig.update_layout(
        barmode="stack", showlegend=True,
        title=(f"Yield budget: the rated energy {_short(rated_MWh)} MWh/yr "
               f"({_short(rated_power_W / 1e3)} kW × {hours_per_year:g} h), delivered and lost"),
        xaxis=dict(title="energy per year [MWh/yr]", range=[0, rated_MWh * 1.001]),
        yaxis=dict(visible=False))
    legend_below(fig, 300, rows=4)
    fig.update_layout(legend_traceorder="normal")   # delivered first, as the bar
    return fig
