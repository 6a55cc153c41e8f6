"""Figures of simulated flights and landing campaigns: pure functions, results in, figures out.

The sizing figures live in ``figures.py``; these take the simulation package's result types:
``Result.timeseries`` (a DataFrame indexed by ``t_s`` with SI units in its column names, Z down)
and campaign flight tables (one row a flight).  They reproduce the chapter's Figs. 20.8 and 20.9
(take-off time series), 20.10 (flight path; tension and tether length) and 20.11 (touch-down
points on the rails).  No Dash, no I/O; every axis carries its unit.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import plotly.graph_objects as go
from plotly.subplots import make_subplots

__all__ = [
    "flight_path_figure",
    "tension_figure",
    "takeoff_figure",
    "touchdown_figure",
    "RAILS_LENGTH_M",
    "RAILS_WIDTH_M",
]

#: the landing area: the rails' footprint, centred on the origin (Table 20.2 / SPEC Sect. 3)
RAILS_LENGTH_M = 5.0
RAILS_WIDTH_M = 0.4

_PHASE_COLOURS = {
    "on_slide": "#7f8c8d", "climb": "#1f5fa8", "pattern": "#16a085", "approach": "#d35400",
    "final": "#c0392b", "touchdown": "#8e44ad", "go_around": "#f39c12", "done": "#2c3e50",
}
_WIND_COLOURS = ["#1f5fa8", "#16a085", "#d35400", "#c0392b", "#8e44ad", "#7f8c8d"]


def _time(ts: pd.DataFrame) -> np.ndarray:
    return np.asarray(ts.index if ts.index.name == "t_s" else ts["t_s"], dtype=float)


def _segments_by(ts: pd.DataFrame, column: str):
    """Consecutive runs of equal ``column`` values, each one row longer so lines join up."""
    values = ts[column].astype(str).to_numpy()
    starts = np.flatnonzero(np.r_[True, values[1:] != values[:-1]])
    ends = np.r_[starts[1:], len(values)]
    for start, end in zip(starts, ends, strict=True):
        yield values[start], ts.iloc[start:min(end + 1, len(values))]


def flight_path_figure(ts: pd.DataFrame, waypoints: np.ndarray | None = None,
                       title: str = "Flight path",
                       rails_m: tuple[float, float] = (RAILS_LENGTH_M, RAILS_WIDTH_M)
                       ) -> go.Figure:
    """3-D flight path coloured by phase, with way points and the rails (Fig. 20.10a).

    ``waypoints``: array (n, 3) of inertial positions [m], Z down, or None; ``rails_m``: the
    rails' length and width [m] (Table 20.2's by default; a sized design's are its own).
    """
    fig = go.Figure()
    shown = set()
    for phase, part in _segments_by(ts, "phase") if "phase" in ts else [("flight", ts)]:
        fig.add_trace(go.Scatter3d(
            x=part["pX_m"], y=part["pY_m"], z=-part["pZ_m"], mode="lines",
            line=dict(width=4, color=_PHASE_COLOURS.get(phase, "#34495e")),
            name=phase.replace("_", " "), legendgroup=phase, showlegend=phase not in shown,
            hovertemplate="X %{x:.1f} m<br>Y %{y:.1f} m<br>height %{z:.1f} m<extra>" + phase
            + "</extra>",
        ))
        shown.add(phase)
    half_l, half_w = rails_m[0] / 2, rails_m[1] / 2
    fig.add_trace(go.Scatter3d(
        x=[-half_l, half_l, half_l, -half_l, -half_l], y=[-half_w, -half_w, half_w, half_w,
                                                           -half_w],
        z=[0, 0, 0, 0, 0], mode="lines", line=dict(width=6, color="black"), name="rails",
        hoverinfo="name",
    ))
    if waypoints is not None and len(waypoints):
        wp = np.asarray(waypoints, dtype=float)
        fig.add_trace(go.Scatter3d(
            x=wp[:, 0], y=wp[:, 1], z=-wp[:, 2], mode="markers+text",
            marker=dict(size=5, color="#e74c3c", symbol="diamond"),
            text=[f"WP{i + 1}" for i in range(len(wp))], name="way points",
            hovertemplate="X %{x:.0f} m<br>Y %{y:.0f} m<br>height %{z:.0f} m<extra>%{text}"
            "</extra>",
        ))
    fig.update_layout(
        title=title, margin=dict(l=0, r=0, t=40, b=0), legend=dict(orientation="h", y=-0.05),
        scene=dict(xaxis_title="X along the rails (m)", yaxis_title="Y (m)",
                   zaxis_title="height (m)", aspectmode="data"),
    )
    return fig


def tension_figure(ts: pd.DataFrame, title: str = "Tether tension and length") -> go.Figure:
    """Tension against time; tether length beside the aircraft's distance from the origin
    (Fig. 20.10b)."""
    t = _time(ts)
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, vertical_spacing=0.08)
    fig.add_trace(go.Scatter(x=t, y=ts["tension_N"], name="tension", line=dict(color="#c0392b"),
                             hovertemplate="%{y:.1f} N<extra>tension</extra>"), row=1, col=1)
    distance = np.sqrt(ts["pX_m"] ** 2 + ts["pY_m"] ** 2 + ts["pZ_m"] ** 2)
    fig.add_trace(go.Scatter(x=t, y=ts["tether_length_m"], name="tether length",
                             line=dict(color="#1f5fa8"),
                             hovertemplate="%{y:.1f} m<extra>tether length</extra>"), row=2, col=1)
    fig.add_trace(go.Scatter(x=t, y=distance, name="distance of the aircraft from the origin",
                             line=dict(color="#7f8c8d", dash="dash"),
                             hovertemplate="%{y:.1f} m<extra>distance</extra>"), row=2, col=1)
    fig.update_yaxes(title_text="tension (N)", row=1, col=1)
    fig.update_yaxes(title_text="length (m)", row=2, col=1)
    fig.update_xaxes(title_text="time (s)", row=2, col=1)
    fig.update_layout(title=title, legend=dict(orientation="h", y=-0.15), height=520)
    return fig


def takeoff_figure(ts: pd.DataFrame, until_s: float | None = None,
                   title: str = "Take-off") -> go.Figure:
    """The take-off time series (Figs. 20.8, 20.9): positions and height; motor torques and
    thrust; powers of the winch, the slide motor and the propeller."""
    if until_s is not None:
        ts = ts[_time(ts) <= until_s]
    t = _time(ts)
    fig = make_subplots(rows=3, cols=1, shared_xaxes=True, vertical_spacing=0.06,
                        subplot_titles=("positions", "torques and thrust", "powers"))
    rows = [
        (1, "pX_m", "aircraft X", 1.0, "#1f5fa8", "solid", "m"),
        (1, "slide_x_m", "slide X", 1.0, "#7f8c8d", "dash", "m"),
        (1, "altitude_m", "aircraft height", 1.0, "#16a085", "solid", "m"),
        (2, "torque_M1_Nm", "winch torque M1", 1.0, "#8e44ad", "solid", "N m"),
        (2, "torque_M2_Nm", "slide-motor torque M2", 1.0, "#d35400", "solid", "N m"),
        (2, "thrust_N", "propeller thrust", 1.0, "#16a085", "dash", "N"),
        (3, "power_M1_W", "winch M1", 1e-3, "#8e44ad", "solid", "kW"),
        (3, "power_M2_W", "slide motor M2", 1e-3, "#d35400", "solid", "kW"),
        (3, "power_onboard_W", "on board (propeller)", 1e-3, "#16a085", "solid", "kW"),
    ]
    for row, column, name, scale, colour, dash, unit in rows:
        if column not in ts:
            continue
        fig.add_trace(go.Scatter(
            x=t, y=ts[column] * scale, name=name, line=dict(color=colour, dash=dash),
            hovertemplate="%{y:.3g} " + unit + "<extra>" + name + "</extra>",
        ), row=row, col=1)
    fig.update_yaxes(title_text="position (m)", row=1, col=1)
    fig.update_yaxes(title_text="torque (N m), thrust (N)", row=2, col=1)
    fig.update_yaxes(title_text="power (kW)", row=3, col=1)
    fig.update_xaxes(title_text="time (s)", row=3, col=1)
    fig.update_layout(title=title, height=720, legend=dict(orientation="h", y=-0.08))
    return fig


def touchdown_figure(flights: pd.DataFrame, title: str = "Touch-down points",
                     rails_m: tuple[float, float] = (RAILS_LENGTH_M, RAILS_WIDTH_M)) -> go.Figure:
    """Touch-down points on the rails' rectangle, one colour per nominal wind and one panel per
    aircraft (Fig. 20.11).  ``flights``: campaign rows with aircraft, wind_ms, outcome,
    touchdown_x_m, touchdown_y_m; ``rails_m``: the rails' length and width [m] (Table 20.2's by
    default)."""
    down = flights.dropna(subset=["touchdown_x_m", "touchdown_y_m"])
    aircraft = list(dict.fromkeys(flights["aircraft"])) if len(flights) else ["-"]
    fig = make_subplots(rows=len(aircraft), cols=1, shared_xaxes=True,
                        subplot_titles=[f"{a} aircraft" for a in aircraft],
                        vertical_spacing=0.12)
    winds = sorted(set(flights["wind_ms"])) if len(flights) else []
    half_l, half_w = rails_m[0] / 2, rails_m[1] / 2
    for row, name in enumerate(aircraft, start=1):
        fig.add_shape(type="rect", x0=-half_l, x1=half_l, y0=-half_w, y1=half_w,
                      line=dict(color="black"), fillcolor="rgba(0,0,0,0.05)", row=row, col=1)
        for k, wind in enumerate(winds):
            part = down[(down["aircraft"] == name) & (down["wind_ms"] == wind)]
            fig.add_trace(go.Scatter(
                x=part["touchdown_x_m"], y=part["touchdown_y_m"], mode="markers",
                marker=dict(size=7, color=_WIND_COLOURS[k % len(_WIND_COLOURS)],
                            symbol=["circle" if o == "landed" else "x" for o in part["outcome"]]),
                name=f"{wind:g} m/s wind", legendgroup=f"w{wind}", showlegend=row == 1,
                customdata=np.c_[part["outcome"]],
                hovertemplate="X %{x:.2f} m<br>Y %{y:.3f} m<br>%{customdata[0]}<extra>"
                + f"{wind:g} m/s</extra>",
            ), row=row, col=1)
        fig.update_yaxes(title_text="Y (m)", row=row, col=1)
    fig.update_xaxes(title_text=f"X along the rails (m); the rails: {rails_m[0]:.3g} m x "
                     f"{rails_m[1]:.3g} m", row=len(aircraft), col=1)
    fig.update_layout(title=title, height=260 * len(aircraft) + 120,
                      legend=dict(orientation="h", y=-0.2))
    return fig
