"""The landing envelope as a figure (pure: ``simulation.envelope.envelope_table`` in, plotly out).

Landing success and the failure modes against the Dryden intensity W20, one panel per aircraft:
the landed share with its Wilson 95 % interval as a line with error bars, every other outcome
as stacked bars (landed and the bars add up to 100 %), the MIL-F-8785C levels as dotted
vertical lines, the threshold as a dotted horizontal line and the envelope's edge (where the
landed share falls below it, ``simulation.envelope.envelope_edges``) as a dashed red line.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import plotly.graph_objects as go
from plotly.subplots import make_subplots

__all__ = ["envelope_figure", "OUTCOME_STYLE", "X_TITLE", "Y_TITLE"]

X_TITLE = "turbulence intensity W20, the wind at 20 ft [m/s]"
Y_TITLE = "share of flights [%]"
#: the outcomes other than landed: envelope_table column -> (legend name, colour)
OUTCOME_STYLE = {
    "off_rails_share": ("off the rails", "#f0ad4e"),
    "aborted_share": ("aborted (given up safely)", "#9fb7cf"),
    "stall_share": ("stall", "#c0392b"),
    "crash_share": ("crash", "#7b241c"),
    "tether_break_share": ("tether break", "#8e44ad"),
    "timeout_share": ("timeout", "#7f8c8d"),
}
_LANDED_COLOUR = "#1e7b34"
_EDGE_COLOUR = "#d62728"


def _bar_width(w20s: np.ndarray) -> float:
    """Bars as wide as 40 % of the closest spacing of the intensities (at most 2.5 m/s)."""
    gaps = np.diff(np.unique(w20s))
    return float(min(0.4 * gaps.min(), 2.5)) if gaps.size else 1.0


def envelope_figure(table: pd.DataFrame, edges: dict[str, float | None], threshold: float,
                    title: str = "Landing envelope: landing success against turbulence"
                    ) -> go.Figure:
    """``table``: rows of ``envelope_table`` (aircraft, w20_ms, flights, landed_share, ci_low,
    ci_high, <outcome>_share); ``edges``: aircraft -> W20 of the edge [m/s] or None (beyond
    the largest flown); ``threshold``: the landed share that marks the edge [-]."""
    from simulation.turbulence import LEVELS_W20_MS

    aircraft = list(dict.fromkeys(table["aircraft"])) if len(table) else ["-"]
    fig = make_subplots(rows=len(aircraft), cols=1, shared_xaxes=True,
                        subplot_titles=[f"{a} aircraft" for a in aircraft],
                        vertical_spacing=0.14 if len(aircraft) > 1 else 0.0)
    # panel titles to the left: the levels' names stand above the plot at their lines
    fig.update_annotations(x=0.0, xanchor="left")
    w_all = table["w20_ms"].to_numpy(float) if len(table) else np.array([0.0])
    width = _bar_width(w_all)
    x_hi = float(w_all.max()) + max(width, 0.06 * max(float(w_all.max()), 1.0))
    x_lo = min(0.0, float(w_all.min())) - 0.6 * width
    for row, name in enumerate(aircraft, start=1):
        g = table[table["aircraft"] == name].sort_values("w20_ms")
        w = g["w20_ms"].to_numpy(float)
        for col, (label, colour) in OUTCOME_STYLE.items():
            share = 100.0 * g[col].to_numpy(float) if col in g else np.zeros(len(g))
            if not np.any(share > 0):
                continue  # an outcome no flight had would only crowd the legend
            fig.add_trace(go.Bar(
                x=w, y=share, width=width, name=label, marker_color=colour, opacity=0.85,
                legendgroup=col, showlegend=col not in {t.legendgroup for t in fig.data},
                customdata=np.c_[g["flights"]],
                hovertemplate=f"{label}: %{{y:.1f}} %<br>W20 %{{x:.3g}} m/s<br>"
                "%{customdata[0]} flights<extra>" + f"{name}</extra>",
            ), row=row, col=1)
        landed = 100.0 * g["landed_share"].to_numpy(float)
        lo, hi = 100.0 * g["ci_low"].to_numpy(float), 100.0 * g["ci_high"].to_numpy(float)
        fig.add_trace(go.Scatter(
            x=w, y=landed, mode="lines+markers", name="landed on the rails (Wilson 95 % "
            "interval)", line=dict(color=_LANDED_COLOUR, width=2.5),
            marker=dict(size=8, color=_LANDED_COLOUR),
            error_y=dict(type="data", symmetric=False, array=hi - landed,
                         arrayminus=landed - lo, color=_LANDED_COLOUR, thickness=1.5, width=6),
            legendgroup="landed", showlegend=row == 1,
            customdata=np.c_[lo, hi, g["flights"]],
            hovertemplate="landed %{y:.1f} % (95 % interval %{customdata[0]:.0f} to "
            "%{customdata[1]:.0f} %)<br>W20 %{x:.3g} m/s, %{customdata[2]} flights<extra>"
            f"{name}</extra>",
        ), row=row, col=1)
        axis = "" if row == 1 else str(row)
        fig.add_hline(y=100.0 * threshold, line=dict(color=_EDGE_COLOUR, width=1, dash="dot"),
                      row=row, col=1)
        fig.add_annotation(x=x_hi, y=100.0 * threshold, xref=f"x{axis}", yref=f"y{axis}",
                           text=f"threshold {100 * threshold:g} %", showarrow=False,
                           xanchor="right", yanchor="top", bgcolor="rgba(255,255,255,0.75)",
                           font=dict(size=11, color=_EDGE_COLOUR))
        for level, w20 in LEVELS_W20_MS.items():
            if w20 > x_hi:
                continue
            fig.add_vline(x=w20, line=dict(color="#555", width=1, dash="dot"), row=row, col=1)
            fig.add_annotation(x=w20, y=1.0, xref=f"x{axis}", yref=f"y{axis} domain",
                               text=level, showarrow=False, yanchor="bottom",
                               font=dict(size=11, color="#555"))
        edge = edges.get(name)
        if edge is not None and math.isfinite(edge):
            fig.add_vline(x=edge, line=dict(color=_EDGE_COLOUR, width=2, dash="dash"),
                          row=row, col=1)
            fig.add_annotation(x=edge, y=0.55, xref=f"x{axis}", yref=f"y{axis} domain",
                               text=f"edge W20 = {edge:.3g} m/s", showarrow=False,
                               xanchor="left", xshift=4, bgcolor="rgba(255,255,255,0.85)",
                               font=dict(size=12, color=_EDGE_COLOUR))
        elif len(g):
            fig.add_annotation(x=1.0, y=0.55, xref=f"x{axis} domain", yref=f"y{axis} domain",
                               text=f"landed ≥ {100 * threshold:g} % at every W20 flown: "
                               "the edge lies beyond", showarrow=False, xanchor="right",
                               bgcolor="rgba(255,255,255,0.85)",
                               font=dict(size=12, color=_LANDED_COLOUR))
        fig.update_yaxes(title_text=Y_TITLE, range=[0, 104], row=row, col=1)
    fig.update_xaxes(range=[x_lo, x_hi])
    fig.update_xaxes(title_text=X_TITLE, row=len(aircraft), col=1)
    height = 330 * len(aircraft) + 150
    fig.update_layout(title=title, barmode="stack", height=height, bargap=0,
                      margin=dict(l=70, r=20, t=80, b=110),
                      legend=dict(orientation="h", yanchor="top", y=-70 / (height - 190), x=0))
    return fig
