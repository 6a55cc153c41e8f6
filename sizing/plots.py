"""Plotly figures of the sizing results (pure: data in, figure out; no I/O)."""

from __future__ import annotations

import pandas as pd
import plotly.graph_objects as go
from plotly.subplots import make_subplots

__all__ = ["fig204_figure"]


def fig204_figure(frame: pd.DataFrame, as_fraction: bool = False) -> go.Figure:
    """Fig. 20.4: P_g (solid) and P_ob (dashed) against wing loading, one panel per wingspan.

    ``frame`` is ``sizing.compare.fig204_frame()`` or any sweep with a ``panel`` column;
    ``as_fraction`` plots P_g / P_m and P_ob / P_m instead of kW.
    """
    panels = list(dict.fromkeys(frame["panel"]))
    titles = []
    for panel in panels:
        part = frame[frame["panel"] == panel]
        titles.append(f"({panel}) d = {part['wingspan_m'].iloc[0]:g} m, "
                      f"P_m = {part['mech_power_W'].iloc[0] / 1e3:.3g} kW")
    fig = make_subplots(rows=1, cols=len(panels), subplot_titles=titles)
    for col, panel in enumerate(panels, start=1):
        part = frame[frame["panel"] == panel]
        x = part["wing_loading_kg_m2"]
        if as_fraction:
            ys = (part["ground_power_frac"] * 100, part["onboard_power_frac"] * 100)
            unit = "% of P_m"
        else:
            ys = (part["ground_power_W"] / 1e3, part["onboard_power_W"] / 1e3)
            unit = "kW"
        for y, name, dash in zip(ys, ("ground power P_g", "on-board power P_ob"),
                                 ("solid", "dash"), strict=True):
            fig.add_trace(go.Scatter(
                x=x, y=y, name=name, mode="lines", line=dict(dash=dash, color="#1f5fa8" if dash
                == "solid" else "#c0392b"), legendgroup=name, showlegend=col == 1,
                hovertemplate="w_l = %{x:.2f} kg/m²<br>%{y:.3g} " + unit + "<extra>" + name
                + "</extra>",
            ), row=1, col=col)
        fig.update_xaxes(title_text="wing loading w_l (kg/m²)", row=1, col=col)
        fig.update_yaxes(title_text=f"peak power ({unit})", row=1, col=col)
    fig.update_layout(title="Fig. 20.4: take-off power against wing loading",
                      template="plotly_white", legend=dict(orientation="h", y=-0.2))
    return fig
