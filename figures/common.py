"""What the figure modules share: a placeholder figure and a legend laid out under the plot."""

from __future__ import annotations

import plotly.graph_objects as go

__all__ = ["empty_figure", "legend_below"]


def empty_figure(message: str, height: int = 300) -> go.Figure:
    """A blank figure carrying one message (used before the first valid input)."""
    fig = go.Figure()
    fig.add_annotation(text=message, showarrow=False, x=0.5, y=0.5, xref="paper",
                       yref="paper", font=dict(size=14))
    fig.update_layout(xaxis_visible=False, yaxis_visible=False, height=height)
    return fig


def legend_below(fig: go.Figure, height: int, rows: int = 1, top: int = 60) -> None:
    """Height and margins of a landing figure with its legend under the x axis' title: the
    legend sits at the figure's bottom edge (``yref="container"``), in a margin that holds
    the title and ``rows`` rows of legend. (Below the plot area in its fractions, it came out
    over the axis' title when Dash replaced a placeholder figure by it: plotly.js placed it
    before the margins had grown.)"""
    fig.update_layout(height=height, margin=dict(l=70, r=20, t=top, b=60 + 22 * rows),
                      legend=dict(orientation="h", yref="container", yanchor="bottom", y=0.0,
                                  x=0))
