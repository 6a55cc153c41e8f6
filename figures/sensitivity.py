"""How sure a result is: Sobol' indices of the sizing, its bands (Table 20.1, Fig. 20.4), a map of
the dominant input, and the Morris mu*-sigma plot of landings."""

from __future__ import annotations

import numpy as np
import pandas as pd
import plotly.graph_objects as go
from plotly.subplots import make_subplots

__all__ = ["indices_figure", "fig204_bands_figure", "dominant_map_figure", "morris_figure",
           "INPUT_COLOURS"]

#: one colour per uncertain input, the same in every figure of the page
INPUT_COLOURS = ("#1f5fa8", "#c0392b", "#2e8b57", "#8e44ad", "#d35400", "#16a085", "#7f8c8d",
                 "#b7950b", "#2c3e50", "#e84393", "#6c5ce7", "#00a8ff", "#e1b12c", "#44bd32",
                 "#40739e")


def indices_figure(frame: pd.DataFrame, labels: dict[str, str], outputs: dict[str, str],
                   constant: set[str] = frozenset()) -> go.Figure:
    """S1 (solid) and ST (hatched) with their 95 % intervals, one panel per output.

    ``frame``: rows of ``SizingSensitivity.frame()``; ``labels`` input -> its name shown;
    ``outputs`` output -> title; ``constant``: outputs no varied input moves (said so)."""
    names = list(outputs)
    fig = make_subplots(rows=1, cols=len(names), shared_yaxes=True,
                        subplot_titles=[outputs[n] + (" (constant)" if n in constant else "")
                                        for n in names])
    inputs = list(dict.fromkeys(frame["input"]))
    for col, name in enumerate(names, start=1):
        part = frame[frame["output"] == name].set_index("input").reindex(inputs)
        x = [labels.get(i, i) for i in inputs]
        for index, pattern in (("S1", ""), ("ST", "/")):
            fig.add_trace(go.Bar(
                x=x, y=part[index], name="first order S1" if index == "S1" else "total ST",
                marker=dict(color=[INPUT_COLOURS[k % len(INPUT_COLOURS)]
                                   for k in range(len(inputs))],
                            pattern=dict(shape=pattern), opacity=1.0 if index == "ST" else 0.6),
                error_y=dict(type="data", array=part[f"{index}_conf"], visible=True,
                             thickness=1.2, width=3),
                legendgroup=index, showlegend=col == 1,
                hovertemplate="%{x}<br>" + index + " = %{y:.3f} ± %{error_y.array:.3f}"
                "<extra>" + outputs[name] + "</extra>"), row=1, col=col)
        fig.update_xaxes(tickangle=-40, row=1, col=col)
    fig.update_yaxes(title_text="Sobol' index (share of the output's variance) [-]", row=1,
                     col=1, rangemode="tozero")
    fig.update_layout(barmode="group", height=430, margin=dict(l=70, r=20, t=60, b=140),
                      legend=dict(orientation="h", yref="container", y=0.0, yanchor="bottom"),
                      title="Sobol' indices with 95 % bootstrap intervals (S1 pale, ST hatched)")
    return fig


def fig204_bands_figure(frame: pd.DataFrame) -> go.Figure:
    """Fig. 20.4 with its bands: P_g and P_ob against wing loading (kW), the design's inputs as
    lines and the 5-95 % bands of the uncertain inputs shaded, one panel per wingspan."""
    panels = list(dict.fromkeys(frame["panel"]))
    titles = [f"({p}) d = {frame[frame.panel == p]['wingspan_m'].iloc[0]:g} m" for p in panels]
    fig = make_subplots(rows=1, cols=len(panels), subplot_titles=titles)
    styles = {"ground_power_W": ("ground power P_g", "#1f5fa8", "solid"),
              "onboard_power_W": ("on-board power P_ob", "#c0392b", "dash")}
    for col, panel in enumerate(panels, start=1):
        for output, (name, colour, dash) in styles.items():
            part = frame[(frame.panel == panel) & (frame.output == output)]
            x = part["wing_loading_kg_m2"].to_numpy()
            r, g, b = (int(colour[i:i + 2], 16) for i in (1, 3, 5))
            fig.add_trace(go.Scatter(
                x=np.concatenate([x, x[::-1]]),
                y=np.concatenate([part["p95"].to_numpy(), part["p5"].to_numpy()[::-1]]) / 1e3,
                fill="toself", fillcolor=f"rgba({r},{g},{b},0.18)", line=dict(width=0),
                name=f"{name}: 5-95 % band", legendgroup=output + "band",
                showlegend=col == 1, hoverinfo="skip"), row=1, col=col)
            fig.add_trace(go.Scatter(
                x=x, y=part["nominal"] / 1e3, mode="lines", line=dict(color=colour, dash=dash),
                name=f"{name}: the design's inputs", legendgroup=output, showlegend=col == 1,
                customdata=np.stack([part["p5"] / 1e3, part["p50"] / 1e3, part["p95"] / 1e3],
                                    axis=-1),
                hovertemplate="w_l = %{x:.2f} kg/m²<br>%{y:.3g} kW (5 %: %{customdata[0]:.3g}, "
                "50 %: %{customdata[1]:.3g}, 95 %: %{customdata[2]:.3g})<extra>" + name
                + "</extra>"), row=1, col=col)
        fig.update_xaxes(title_text="wing loading w_l [kg/m²]", row=1, col=col)
        fig.update_yaxes(title_text="peak power [kW]", row=1, col=col)
    fig.update_layout(title="Fig. 20.4 with the bands of the uncertain inputs", height=420,
                      margin=dict(l=70, r=20, t=70, b=110),
                      legend=dict(orientation="h", yref="container", y=0.0, yanchor="bottom"))
    return fig


def dominant_map_figure(frame: pd.DataFrame, x: str, y: str, labels: dict[str, str],
                        output_title: str, axis_titles: tuple[str, str]) -> go.Figure:
    """Which uncertain input dominates an output where: per cell the input with the largest
    total index (its colour), hover with every ST; infeasible cells grey."""
    inputs = [c[3:] for c in frame.columns if c.startswith("ST_")]
    xs, ys = np.unique(frame[x]), np.unique(frame[y])
    code = np.full((ys.size, xs.size), np.nan)
    text = np.full((ys.size, xs.size), "", dtype=object)
    for row in frame.itertuples(index=False):
        i, j = np.searchsorted(ys, getattr(row, y)), np.searchsorted(xs, getattr(row, x))
        dom = row.dominant
        code[i, j] = inputs.index(dom) if dom in inputs else np.nan
        sts = ", ".join(f"{labels.get(n, n)} {getattr(row, 'ST_' + n):.2f}" for n in inputs
                        if np.isfinite(getattr(row, "ST_" + n)))
        text[i, j] = (f"dominant: {labels.get(dom, dom)}<br>ST: {sts}<br>infeasible samples "
                      f"{row.infeasible_share:.0%}")
    k = max(len(inputs), 1)
    scale = []
    for n in range(k):
        c = INPUT_COLOURS[n % len(INPUT_COLOURS)]
        scale += [[n / k, c], [(n + 1) / k, c]]
    fig = go.Figure(go.Heatmap(
        x=xs, y=ys, z=code, zmin=-0.5, zmax=k - 0.5, colorscale=scale, text=text,
        hovertemplate="%{x:.3g}, %{y:.3g}<br>%{text}<extra></extra>",
        colorbar=dict(title="dominant input", tickvals=list(range(k)),
                      ticktext=[labels.get(n, n) for n in inputs])))
    fig.update_layout(title=f"Which uncertain input dominates {output_title} (largest total "
                      "index ST)", height=440, margin=dict(l=70, r=20, t=60, b=60),
                      xaxis_title=axis_titles[0], yaxis_title=axis_titles[1],
                      plot_bgcolor="#d0d0d0")
    return fig


def morris_figure(table: pd.DataFrame, output: str, unit: str) -> go.Figure:
    """Morris screening: mu* (influence) against sigma (interactions, non-linearity) per factor
    for one output, mu* with its 95 % interval; factors near the origin do not matter."""
    part = table[table["output"] == output]
    fig = go.Figure()
    for k, row in enumerate(part.itertuples(index=False)):
        fig.add_trace(go.Scatter(
            x=[row.mu_star], y=[row.sigma], mode="markers+text", text=[row.label],
            textposition="top center", name=row.label,
            marker=dict(size=11, color=INPUT_COLOURS[k % len(INPUT_COLOURS)]),
            error_x=dict(type="data", array=[row.mu_star_conf], visible=True, thickness=1),
            hovertemplate=(f"{row.label} ({row.low:g} to {row.high:g} {row.unit})<br>"
                           "mu* = %{x:.3g} " + unit + ", sigma = %{y:.3g} " + unit
                           + f"<br>{row.effects_used} of {row.effects_total} effects"
                           "<extra></extra>")))
    top = float(np.nanmax(np.r_[part["mu_star"] + part["mu_star_conf"].fillna(0),
                                part["sigma"], 0.0])) * 1.15
    if not top > 0:  # no factor moved the output: a unit square, and say so
        top = 1.0
        fig.add_annotation(text="every elementary effect is 0: no factor moved this output",
                           x=0.5, y=0.5, xref="paper", yref="paper", showarrow=False)
    fig.add_trace(go.Scatter(x=[0, top], y=[0, top], mode="lines", name="sigma = mu*",
                             line=dict(color="#999", dash="dot"), hoverinfo="skip"))
    fig.update_layout(title=f"Morris screening of {output.replace('_', ' ')}: influence against "
                      "interaction", height=460, margin=dict(l=70, r=20, t=60, b=60),
                      xaxis=dict(title=f"mu*: mean |elementary effect| [{unit} per step]",
                                 range=[0, top]),
                      yaxis=dict(title=f"sigma: spread of the effects [{unit} per step]",
                                 range=[0, top]), showlegend=False)
    return fig
