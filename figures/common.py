"""What the figure modules share: a placeholder figure, a legend laid out under the plot, and the
one way every view of the ground plane is drawn."""

from __future__ import annotations

import plotly.graph_objects as go

__all__ = ["empty_figure", "legend_below", "PLAN_VIEW", "PLAN_VIEW_3D", "Y_TITLE",
           "with_subtitle"]

#: every view of the ground plane (the top view, the 3-D paths, the touch-down points) is seen
#: from above with the take-off direction (+X) to the right; +Y, to the right of the take-off,
#: then points down the page, and the circuit flown to the right reads clockwise. A 2-D view
#: reverses its Y axis; a 3-D view flips its Y axis too, so that seen from above it is the top
#: view and seen from behind the take-off +Y is on the right (both are the same handedness)
PLAN_VIEW = "seen from above: take-off direction (+X) to the right, +Y (right of the take-off) down"
PLAN_VIEW_3D = ("Y axis flipped as in the top view: seen from above, take-off direction (+X) to"
                "<br>the right, +Y (right of the take-off) down")
#: the title of a Y axis on the ground
Y_TITLE = "Y (m), + to the right of the take-off"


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


def with_subtitle(title: str, subtitle: str) -> str:
    """A figure title with a smaller line under it (the sizing maps' ``<sup>`` line)."""
    return f"{title}<br><sup>{subtitle}</sup>" if subtitle else title
