"""Figures of simulated flights and landing campaigns: pure functions, results in, figures out.

The sizing figures live in :mod:`figures.sizing`; these take the simulation package's result types:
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

from figures.common import (
    PLAN_VIEW,
    PLAN_VIEW_3D,
    Y_TITLE,
    empty_figure,
    legend_below,
    with_subtitle,
)

__all__ = [
    "flight_path_figure",
    "tension_figure",
    "takeoff_figure",
    "winch_peak",
    "winch_peak_text",
    "scene_box",
    "touchdown_figure",
    "approach_figure",
    "winch_figure",
    "catch_figure",
    "top_view_figure",
    "side_view_figure",
    "landing_window",
    "glide_height",
    "sink_rate",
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


#: the round factors a 3-D view's height may be drawn larger by
_HEIGHT_FACTORS = (1, 2, 3, 5, 10, 20, 30, 50, 100)


def _span(values) -> tuple[float, float]:
    return float(np.nanmin(values)), float(np.nanmax(values))


def scene_box(x, y, height, min_side: float = 0.3, min_height: float = 0.2):
    """Ranges and box of a 3-D view of the ground plane: X and Y to scale (the shorter of the
    two widened about its middle to at least ``min_side`` of the longer, so a straight climb
    does not draw the rails' width as long as the climb-out), the height drawn larger by a
    round factor until it is at least ``min_height`` of the longer side.

    Returns ``(ranges, aspect, factor)``: the (low, high) range of X, Y and height [m], the
    box's aspect ratio (the longer side 2) and the height's factor (1: to scale)."""
    x_lo, x_hi = _span(x)
    y_lo, y_hi = _span(y)
    pad = 0.03 * max(x_hi - x_lo, y_hi - y_lo, 1.0)
    x_lo, x_hi, y_lo, y_hi = x_lo - pad, x_hi + pad, y_lo - pad, y_hi + pad
    longer = max(x_hi - x_lo, y_hi - y_lo)
    if x_hi - x_lo < min_side * longer:
        mid = (x_lo + x_hi) / 2
        x_lo, x_hi = mid - min_side * longer / 2, mid + min_side * longer / 2
    if y_hi - y_lo < min_side * longer:
        mid = (y_lo + y_hi) / 2
        y_lo, y_hi = mid - min_side * longer / 2, mid + min_side * longer / 2
    z_hi = max(float(np.nanmax(height)), 0.1) * 1.05
    factor = next((f for f in _HEIGHT_FACTORS if f * z_hi >= min_height * longer),
                  _HEIGHT_FACTORS[-1])
    scale = 2.0 / longer
    aspect = dict(x=(x_hi - x_lo) * scale, y=(y_hi - y_lo) * scale, z=factor * z_hi * scale)
    return dict(x=(x_lo, x_hi), y=(y_lo, y_hi), z=(0.0, z_hi)), aspect, factor


def scene_ticks(lo: float, hi: float, length: float, gap: float = 0.15) -> list[float]:
    """Tick values of a 3-D axis from ``lo`` to ``hi`` drawn ``length`` of the box's longest
    side: the finest round step whose ticks are at least ``gap`` of that side apart, none
    within 8 % of either end (where two axes meet and their labels would overlap)."""
    span = hi - lo
    if not (span > 0 and length > 0):
        return []
    inner = (lo + 0.08 * span, hi - 0.08 * span)
    base = 10.0 ** np.floor(np.log10(span)) / 100
    for step in (m * base * 10 ** k for k in range(4) for m in (1, 2, 2.5, 5)):
        if step / span * length >= gap:
            break
    ticks = np.arange(np.ceil(inner[0] / step) * step, inner[1] + 1e-9 * span, step)
    return [float(np.round(v, 9)) + 0.0 for v in ticks]


def _scene_scale_text(factor: float) -> str:
    return ("X, Y and height to scale" if factor == 1 else
            f"X and Y to scale, height drawn {factor:g} times larger")


def flight_path_figure(ts: pd.DataFrame, waypoints: np.ndarray | None = None,
                       title: str = "Flight path",
                       rails_m: tuple[float, float] = (RAILS_LENGTH_M, RAILS_WIDTH_M)
                       ) -> go.Figure:
    """3-D flight path coloured by phase, with way points and the rails (Fig. 20.10a).

    ``waypoints``: array (n, 3) of inertial positions [m], Z down, or None; ``rails_m``: the
    rails' length and width [m] (Table 20.2's by default; a sized design's are its own).
    Drawn as every view of the ground (:data:`figures.common.PLAN_VIEW`): the Y axis flipped,
    so that seen from above the circuit turns as in the top view; X and Y to scale, the
    height drawn larger by a round factor the subtitle states (:func:`scene_box`); seen from
    above and behind the take-off.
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
    rx, ry = _rails_xy(rails_m)
    fig.add_trace(go.Scatter3d(
        x=rx, y=ry, z=[0, 0, 0, 0, 0], mode="lines", line=dict(width=6, color="black"),
        name="rails", hoverinfo="name",
    ))
    xs, ys, zs = [ts["pX_m"], [-half_l, half_l]], [ts["pY_m"], [-half_w, half_w]], \
        [-ts["pZ_m"], [0.0]]
    if waypoints is not None and len(waypoints):
        wp = np.asarray(waypoints, dtype=float)
        fig.add_trace(go.Scatter3d(
            x=wp[:, 0], y=wp[:, 1], z=-wp[:, 2], mode="markers+text",
            marker=dict(size=5, color="#e74c3c", symbol="diamond"),
            text=[f"WP{i + 1}" for i in range(len(wp))], name="way points",
            hovertemplate="X %{x:.0f} m<br>Y %{y:.0f} m<br>height %{z:.0f} m<extra>%{text}"
            "</extra>",
        ))
        xs, ys, zs = [*xs, wp[:, 0]], [*ys, wp[:, 1]], [*zs, -wp[:, 2]]
    ranges, aspect, factor = scene_box(np.concatenate([np.asarray(v, float) for v in xs]),
                                       np.concatenate([np.asarray(v, float) for v in ys]),
                                       np.concatenate([np.asarray(v, float) for v in zs]))
    longest = max(aspect.values())

    def axis(name, text):
        return dict(title_text=text, range=list(ranges[name]), autorange=False,
                    # the height's labels stack one line high: closer together
                    tickvals=scene_ticks(*ranges[name], aspect[name] / longest,
                                         0.08 if name == "z" else 0.15),
                    tickfont=dict(size=11))

    yaxis = axis("y", "Y (m)")  # its sign: the subtitle (a longer title meets the height's)
    yaxis["range"] = yaxis["range"][::-1]  # flipped: seen from above, as the top view
    fig.update_layout(
        title=with_subtitle(title, f"{PLAN_VIEW_3D};<br>{_scene_scale_text(factor)}"),
        margin=dict(l=0, r=0, t=90, b=0), legend=dict(orientation="h", y=-0.05),
        scene=dict(xaxis=axis("x", "X along the rails (m)"), yaxis=yaxis,
                   zaxis=axis("z", "height (m)"), aspectmode="manual", aspectratio=aspect,
                   # above and behind the take-off, to its right (the flipped Y axis puts
                   # the box's -y side at +Y): the circuit, flown to the right, in front
                   camera=dict(eye=dict(x=-1.75, y=-1.65, z=1.3), up=dict(x=0, y=0, z=1))),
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


def winch_peak(ts: pd.DataFrame) -> dict | None:
    """What the winch M1 does at its peak power (the largest |power_M1_W| of ``ts``), from the
    logged data: the time [s] and its distance to the lift-off (the first row off the slide),
    the power [W] (positive: the motor drives the drum; negative: it brakes it), the torque
    [N m], the reel speed [m/s] (positive paying out), the tension before and at the peak
    [N] (the lowest in the 0.1 s before it; the highest within 0.1 s of it), and for how long
    the power stays above half the peak [s]. None without the winch's power."""
    if "power_M1_W" not in ts or len(ts) < 2:
        return None
    t = _time(ts)
    power = ts["power_M1_W"].to_numpy(dtype=float)
    i = int(np.nanargmax(np.abs(power)))
    out = dict(t_s=float(t[i]), power_W=float(power[i]), liftoff_s=np.nan, reel_speed_ms=np.nan,
               torque_Nm=float(ts["torque_M1_Nm"].iloc[i]) if "torque_M1_Nm" in ts else np.nan,
               tension_before_N=np.nan, tension_N=np.nan)
    if "phase" in ts:
        off = np.flatnonzero(ts["phase"].astype(str).to_numpy() != "on_slide")
        out["liftoff_s"] = float(t[off[0]]) if off.size and off[0] > 0 else np.nan
    if "tether_paid_out_m" in ts:
        out["reel_speed_ms"] = float(np.gradient(ts["tether_paid_out_m"].to_numpy(dtype=float),
                                                 t)[i])
    if "tension_N" in ts:
        tension = ts["tension_N"].to_numpy(dtype=float)
        before = tension[(t >= t[i] - 0.1) & (t < t[i])]
        out["tension_before_N"] = float(before.min()) if before.size else float(tension[i])
        out["tension_N"] = float(tension[np.abs(t - t[i]) <= 0.1].max())
    # the stretch around the peak above half of it
    high = np.abs(power) >= 0.5 * abs(power[i])
    lo, hi = i, i
    while lo > 0 and high[lo - 1]:
        lo -= 1
    while hi < len(t) - 1 and high[hi + 1]:
        hi += 1
    out["above_half_s"] = float(t[hi] - t[lo]) + float(np.median(np.diff(t)))
    return out


def winch_peak_text(peak: dict | None) -> str:
    """The winch's peak power in words: when, what the tether and the winch do then."""
    if not peak or not peak["power_W"]:
        return ""
    when = f"{peak['t_s']:.2f} s"
    if np.isfinite(peak["liftoff_s"]):
        dt = peak["t_s"] - peak["liftoff_s"]
        when += (f", {dt:.2f} s after lift-off" if dt >= 0 else
                 f", on the slide {-dt:.2f} s before lift-off")
    what = []
    before, at = peak["tension_before_N"], peak["tension_N"]
    if np.isfinite(at) and at > 0 and before <= 0.05 * at:
        what.append(f"the slack tether goes taut (tension {before:,.0f} → {at:,.0f} N within "
                    "0.1 s)")
    drive = "drives" if peak["power_W"] > 0 else "brakes"
    reel = peak["reel_speed_ms"]
    how = (f"paying out at {reel:.1f} m/s" if reel > 0 else
           f"reeling in at {-reel:.1f} m/s" if reel < 0 else "at rest")
    torque = (f" with {abs(peak['torque_Nm']):,.0f} N m" if np.isfinite(peak["torque_Nm"])
              else "")
    what.append(f"the winch motor M1 {drive} its drum{torque}, {how}")
    return (f"Winch peak {abs(peak['power_W']) / 1e3:.3g} kW at {when}: " + " and ".join(what)
            + f"; above half this for {peak['above_half_s']:.2g} s. (P_g, Eq. 20.4, is the "
            "slide motor M2's power, not the winch's.)")


#: the take-off time series' traces: (row, column, name, scale, colour, dash, unit); each its
#: own colour (one legend for the three panels)
_TAKEOFF_TRACES = (
    (1, "pX_m", "aircraft X", 1.0, "#1f5fa8", "solid", "m"),
    (1, "slide_x_m", "slide X", 1.0, "#7f8c8d", "dash", "m"),
    (1, "altitude_m", "aircraft height", 1.0, "#2ca02c", "solid", "m"),
    (2, "torque_M1_Nm", "winch torque M1", 1.0, "#8e44ad", "solid", "N m"),
    (2, "torque_M2_Nm", "slide-motor torque M2", 1.0, "#d35400", "solid", "N m"),
    (2, "thrust_N", "propeller thrust", 1.0, "#17becf", "dash", "N"),
    (3, "power_M1_W", "winch M1", 1e-3, "#e377c2", "solid", "kW"),
    (3, "power_M2_W", "slide motor M2", 1e-3, "#8c564b", "solid", "kW"),
    (3, "power_onboard_W", "on board (propeller)", 1e-3, "#c0392b", "solid", "kW"),
)


def takeoff_figure(ts: pd.DataFrame, until_s: float | None = None,
                   title: str = "Take-off", max_points: int = 4000) -> go.Figure:
    """The take-off time series (Figs. 20.8, 20.9): positions and height; motor torques and
    thrust; powers of the winch, the slide motor and the propeller, the winch's peak marked
    and said in words (:func:`winch_peak_text`), found on every row before thinning to
    ``max_points``."""
    if until_s is not None:
        ts = ts[_time(ts) <= until_s]
    peak = winch_peak(ts)
    ts = _thin(ts, max_points)
    t = _time(ts)
    fig = make_subplots(rows=3, cols=1, shared_xaxes=True, vertical_spacing=0.06,
                        subplot_titles=("positions", "torques and thrust", "powers"))
    for row, column, name, scale, colour, dash, unit in _TAKEOFF_TRACES:
        if column not in ts:
            continue
        fig.add_trace(go.Scatter(
            x=t, y=ts[column] * scale, name=name, line=dict(color=colour, dash=dash),
            hovertemplate="%{y:.3g} " + unit + "<extra>" + name + "</extra>",
        ), row=row, col=1)
    if peak is not None and peak["power_W"]:
        # the words beside the peak, wrapped at the clause: they stand to its right (left
        # when it is in the last third of the window)
        words = winch_peak_text(peak).replace(": ", ":<br>", 1).replace(" and the winch",
                                                                        "<br>and the winch")
        words = words.replace("; above", ";<br>above").replace(" (P_g", "<br>(P_g")
        right = len(t) and peak["t_s"] > t[0] + 0.66 * (t[-1] - t[0])
        fig.add_annotation(x=peak["t_s"], y=peak["power_W"] / 1e3, xref="x3", yref="y3",
                           text=words, showarrow=True, arrowhead=2, arrowcolor="#2c3e50",
                           ax=-40 if right else 40, ay=12, xanchor="right" if right else "left",
                           yanchor="top", align="left", font=dict(size=10, color="#2c3e50"),
                           bgcolor="rgba(255,255,255,0.85)")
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
        # seen from above as every view of the ground: +Y (right of the take-off) down
        fig.update_yaxes(title_text="Y (m), + right of the take-off", autorange="reversed",
                         row=row, col=1)
    fig.update_xaxes(title_text=f"X along the rails (m); the rails: {rails_m[0]:.3g} m x "
                     f"{rails_m[1]:.3g} m", row=len(aircraft), col=1)
    fig.update_layout(title=with_subtitle(title, PLAN_VIEW + " (Y magnified)"),
                      height=260 * len(aircraft) + 120,
                      legend=dict(orientation="h", y=-0.2))
    return fig


# ------------------------------------------------------------------ the landing of a full cycle
#
# A full cycle's ``Result.timeseries`` has, besides the take-off's columns, the phase of each
# row (climb, pattern, approach, final, go_around, touchdown), the winch's paid-out length and
# the slide's position and speed; its events (``Event.as_dict()``: ``t_s``, ``kind`` and the
# values) mark the winch stop, the touch-down (the catch) and the slide's stop.  The glide line
# is the cycle's: through the aim point at the glide angle, capped at the pattern altitude.

#: the phases of the landing, in the order they are flown
LANDING_PHASES = ("approach", "final", "go_around", "touchdown")


def _thin(ts: pd.DataFrame, max_points: int) -> pd.DataFrame:
    """Every k-th row and the last: a long window plots quickly."""
    if len(ts) <= max_points:
        return ts
    step = int(np.ceil(len(ts) / max_points))
    return ts.iloc[np.unique(np.r_[np.arange(0, len(ts), step), len(ts) - 1])]


def _event(events, kind: str, last: bool = True) -> dict | None:
    """The last (or first) event of ``kind`` among ``events`` (dicts with ``t_s``, ``kind``)."""
    found = [e for e in events or [] if e.get("kind") == kind]
    return (found[-1] if last else found[0]) if found else None


def landing_window(ts: pd.DataFrame) -> pd.DataFrame:
    """The rows from the first approach on (go-arounds and their new approaches included);
    empty when the flight never reached the approach."""
    if "phase" not in ts or not len(ts):
        return ts.iloc[:0]
    on = np.flatnonzero(ts["phase"].astype(str).isin(LANDING_PHASES).to_numpy())
    return ts.iloc[on[0]:] if on.size else ts.iloc[:0]


def glide_height(x_m, aim_m, glide_angle_rad: float, cap_m: float | None = None,
                 flare: tuple[float, float] | None = None) -> np.ndarray:
    """Height [m] of the glide line above the ground at X = ``x_m``: through the aim point
    ``aim_m`` (X, Y, Z; Z down) at the glide angle, not above ``cap_m`` (the pattern altitude;
    the better controllers meet it from below), not below the ground. ``flare``: (distance
    [m], angle [rad]), the better controllers' shallower last metres before the aim point
    (``simulation.cycle.glide_rise``)."""
    x = np.asarray(x_m, dtype=float)
    to_go = float(aim_m[0]) - x
    if flare is not None and flare[0] > 0.0:
        d_f, t_f = float(flare[0]), np.tan(float(flare[1]))
        rise = np.where(to_go <= d_f, to_go * t_f,
                        d_f * t_f + (to_go - d_f) * np.tan(glide_angle_rad))
    else:
        rise = to_go * np.tan(glide_angle_rad)
    h = -float(aim_m[2]) + rise
    if cap_m is not None:
        h = np.minimum(h, cap_m)
    return np.maximum(h, 0.0)


def _glide_name(glide_angle_rad: float, flare: tuple[float, float] | None) -> str:
    name = f"glide line ({np.degrees(glide_angle_rad):.3g}°"
    if flare is not None and flare[0] > 0.0:
        name += f", {np.degrees(flare[1]):.3g}° over the last {flare[0]:g} m"
    return name + ")"


def inertial_velocity(ts: pd.DataFrame) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The aircraft's velocity over the ground along X, Y, Z [m/s] (Z down): its body
    velocity (u, v, w) turned by the Euler angles (ZYX). Not differences of positions: at the
    catch the aircraft is moved into the cradle (by ``catch_gap_m``) within one sample."""
    u, v, w, phi, theta, psi = (ts[c].to_numpy(dtype=float) for c in (
        "u_ms", "v_ms", "w_ms", "phi_rad", "theta_rad", "psi_rad"))
    cf, sf, ct, st, cp, sp = (np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta),
                              np.cos(psi), np.sin(psi))
    vx = u * ct * cp + v * (sf * st * cp - cf * sp) + w * (cf * st * cp + sf * sp)
    vy = u * ct * sp + v * (sf * st * sp + cf * cp) + w * (cf * st * sp - sf * cp)
    vz = -u * st + v * sf * ct + w * cf * ct
    return vx, vy, vz


def sink_rate(ts: pd.DataFrame) -> np.ndarray:
    """Sink rate [m/s], positive down: the aircraft's velocity along Z (Z down)."""
    return inertial_velocity(ts)[2]


def _heading_deg(ts: pd.DataFrame) -> np.ndarray:
    """Heading psi [deg] wrapped to [-180, 180): 0 is along +X, towards the rails' front."""
    psi = np.degrees(ts["psi_rad"].to_numpy(dtype=float))
    return (psi + 180.0) % 360.0 - 180.0


def _shade_phases(fig: go.Figure, ts: pd.DataFrame, phases=("final", "go_around")) -> None:
    """Bands behind every panel where the flight was in ``phases``, named once at the top."""
    if "phase" not in ts or not len(ts):
        return
    t = _time(ts)
    named = set()
    for phase, part in _segments_by(ts, "phase"):
        if phase not in phases or len(part) < 2:
            continue
        t0, t1 = float(_time(part)[0]), float(_time(part)[-1])
        fig.add_vrect(x0=t0, x1=t1, fillcolor=_PHASE_COLOURS.get(phase, "#999"), opacity=0.08,
                      line_width=0, layer="below", row="all", col=1)
        if phase not in named and t1 > t[0]:
            fig.add_annotation(x=t0, y=1.0, xref="x", yref="paper", yanchor="bottom",
                               xanchor="left", showarrow=False, text=phase.replace("_", " "),
                               font=dict(size=11, color=_PHASE_COLOURS.get(phase, "#999")))
            named.add(phase)


def approach_figure(ts: pd.DataFrame, aim_m, glide_angle_rad: float,
                    pattern_altitude_m: float | None = None,
                    rails_m: tuple[float, float] = (RAILS_LENGTH_M, RAILS_WIDTH_M),
                    max_sink_rate_ms: float | None = None, max_points: int = 3000,
                    title: str = "Approach and final",
                    flare: tuple[float, float] | None = None) -> go.Figure:
    """The approach and final against time: height beside the glide line, airspeed and ground
    speed, sink rate (with the touch-down limit), lateral offset Y from the rails' axis (the
    rails' half-width marked) and heading; the final and any go-around shaded."""
    part = _thin(landing_window(ts), max_points)
    if not len(part):
        return empty_figure("the flight did not reach the approach", 400)
    t = _time(part)
    x = part["pX_m"].to_numpy(dtype=float)
    to_go = float(aim_m[0]) - x
    fig = make_subplots(rows=5, cols=1, shared_xaxes=True, vertical_spacing=0.035)
    hover = "%{y:.2f} UNIT<br>%{customdata:.0f} m before the aim point<extra>NAME</extra>"

    def line(row, y, name, colour, unit, dash="solid"):
        fig.add_trace(go.Scatter(x=t, y=y, name=name, customdata=to_go, legendgroup=name,
                                 line=dict(color=colour, dash=dash, width=1.8),
                                 hovertemplate=hover.replace("UNIT", unit).replace("NAME", name)),
                      row=row, col=1)

    line(1, part["altitude_m"], "height", "#1f5fa8", "m")
    line(1, glide_height(x, aim_m, glide_angle_rad, pattern_altitude_m, flare),
         _glide_name(glide_angle_rad, flare), "#7f8c8d", "m", "dash")
    line(2, part["airspeed_ms"], "airspeed", "#16a085", "m/s")
    vx, vy, _vz = inertial_velocity(part)
    line(2, np.hypot(vx, vy), "ground speed", "#8c564b", "m/s", "dot")
    line(3, sink_rate(part), "sink rate", "#d35400", "m/s")
    if max_sink_rate_ms is not None:
        fig.add_hline(y=max_sink_rate_ms, line=dict(color="#c0392b", dash="dash", width=1),
                      annotation_text=f"touch-down limit {max_sink_rate_ms:g} m/s",
                      annotation_font_size=10, row=3, col=1)
    half_w = rails_m[1] / 2
    fig.add_hrect(y0=-half_w, y1=half_w, fillcolor="#2c3e50", opacity=0.12, line_width=0,
                  row=4, col=1)
    line(4, part["pY_m"], "lateral offset Y", "#8e44ad", "m")
    # Y on the final's scale (centimetres, against the rails' width): the turn onto the final
    # (tens of metres) runs off it; the plot's autoscale shows it whole
    final = part[part["phase"].astype(str).isin(("final", "touchdown")).to_numpy()] \
        if "phase" in part else part
    if len(final):
        y_max = max(1.5 * half_w, 1.3 * float(final["pY_m"].abs().max()))
        fig.update_yaxes(range=[-y_max, y_max], row=4, col=1)
    line(5, _heading_deg(part), "heading ψ", "#2c3e50", "deg")
    _shade_phases(fig, part)
    for row, text in enumerate(("height (m)", "speed (m/s)", "sink rate (m/s)",
                                f"Y (m), rails ±{half_w:.2g} m", "heading ψ (deg)"), start=1):
        fig.update_yaxes(title_text=text, row=row, col=1)
    fig.update_xaxes(title_text="time (s)", row=5, col=1)
    fig.update_layout(title=title, hovermode="x unified")
    legend_below(fig, 880)
    return fig


def winch_figure(ts: pd.DataFrame, events=None,
                 tension_setpoints_N: dict[str, float] | None = None,
                 max_points: int = 4000, title: str = "Winch") -> go.Figure:
    """The winch over the flight: paid-out length, reel speed (positive paying out, negative
    reeling in) and tether tension beside its set-points (``tension_setpoints_N``: name ->
    tension [N], drawn as levels: the time series does not log which one is in force); the
    winch's stop for the catch marked."""
    if not len(ts) or "tether_paid_out_m" not in ts:
        return empty_figure("no winch data in this run", 400)
    full_tension = ts["tension_N"].to_numpy(dtype=float)  # its peak, which thinning may skip
    t_peak = float(_time(ts)[int(np.argmax(full_tension))])
    ts = _thin(ts, max_points)
    t = _time(ts)
    paid = ts["tether_paid_out_m"].to_numpy(dtype=float)
    reel = np.gradient(paid, t) if len(t) > 1 else np.zeros(len(t))
    fig = make_subplots(rows=3, cols=1, shared_xaxes=True, vertical_spacing=0.05)
    fig.add_trace(go.Scatter(x=t, y=paid, name="paid-out length", line=dict(color="#1f5fa8"),
                             hovertemplate="%{y:.1f} m<extra>paid out</extra>"), row=1, col=1)
    fig.add_trace(go.Scatter(x=t, y=reel, name="reel speed (+ out, − in)",
                             line=dict(color="#8e44ad"),
                             hovertemplate="%{y:.2f} m/s<extra>reel speed</extra>"), row=2, col=1)
    fig.add_trace(go.Scatter(x=t, y=ts["tension_N"], name="tension",
                             line=dict(color="#c0392b"),
                             hovertemplate="%{y:.1f} N<extra>tension</extra>"), row=3, col=1)
    # the tension on the flight's scale: the take-off's peak (the slide's pull on the tether,
    # tens of newtons) would flatten the flight's few newtons; the peak is written on it
    tension = ts["tension_N"].to_numpy(dtype=float)
    later = tension[t > t[0] + 0.1 * (t[-1] - t[0])]
    levels = list((tension_setpoints_N or {}).values())
    top = 1.25 * max([float(np.max(later)) if later.size else 0.0, *levels, 0.1])
    if full_tension.max() > top:
        fig.update_yaxes(range=[0, top], row=3, col=1)
        fig.add_annotation(x=t_peak, y=top, xref="x3", yref="y3", xanchor="left",
                           yanchor="top", showarrow=False, font=dict(size=10, color="#c0392b"),
                           text=f"  peak {full_tension.max():.0f} N at {t_peak:.1f} s "
                           "(off the scale)")
    for k, (name, value) in enumerate((tension_setpoints_N or {}).items()):
        fig.add_trace(go.Scatter(x=[t[0], t[-1]], y=[value, value], mode="lines", name=name,
                                 line=dict(color=["#16a085", "#d35400", "#7f8c8d"][k % 3],
                                           dash="dash", width=1.5),
                                 hovertemplate=f"{value:.2f} N<extra>{name}</extra>"),
                      row=3, col=1)
    stop = _event(events, "winch_stop")
    if stop is not None:
        fig.add_vline(x=float(stop["t_s"]), line=dict(color="#2c3e50", dash="dot", width=1),
                      row="all", col=1)
        fig.add_annotation(x=float(stop["t_s"]), y=1.0, xref="x", yref="paper",
                           yanchor="bottom", showarrow=False, font=dict(size=11),
                           text=f"winch holds for the catch at {float(stop['paid_out_m']):.1f} m")
    fig.update_yaxes(title_text="paid out (m)", row=1, col=1)
    fig.update_yaxes(title_text="reel speed (m/s)", row=2, col=1)
    fig.update_yaxes(title_text="tension (N)", row=3, col=1)
    fig.update_xaxes(title_text="time (s)", row=3, col=1)
    fig.update_layout(title=title)
    legend_below(fig, 600, rows=3)
    return fig


def catch_figure(ts: pd.DataFrame, events=None,
                 rails_m: tuple[float, float] = (RAILS_LENGTH_M, RAILS_WIDTH_M),
                 before_s: float = 1.5, title: str = "The catch") -> go.Figure:
    """The slide's catch: slide and aircraft X, their speeds along X (the relative speed at
    engagement written on it), and the slide motor's torque while it brakes; from
    ``before_s`` before the winch stops (or the touch-down) to the end of the run."""
    t_all = _time(ts)
    down = _event(events, "touchdown")
    start = _event(events, "winch_stop") or down
    if start is None or not len(t_all):
        return empty_figure("no catch: the flight did not touch down", 400)
    part = ts[t_all >= float(start["t_s"]) - before_s]
    t = _time(part)
    fig = make_subplots(rows=3, cols=1, shared_xaxes=True, vertical_spacing=0.06)
    for row, y, name, colour, dash, unit in (
            (1, part["pX_m"], "aircraft X", "#1f5fa8", "solid", "m"),
            (1, part["slide_x_m"], "slide X", "#7f8c8d", "dash", "m"),
            (2, inertial_velocity(part)[0], "aircraft speed along X", "#17becf", "solid", "m/s"),
            (2, part["slide_speed_ms"], "slide speed", "#2c3e50", "dash", "m/s"),
            (3, part["torque_M2_Nm"], "slide-motor torque M2 (− brakes)", "#d35400", "solid",
             "N m")):
        fig.add_trace(go.Scatter(x=t, y=y, name=name, line=dict(color=colour, dash=dash),
                                 hovertemplate="%{y:.3g} " + unit + f"<extra>{name}</extra>"),
                      row=row, col=1)
    half_l = rails_m[0] / 2
    for end, label in ((-half_l, "rails' rear end"), (half_l, "rails' front end")):
        fig.add_hline(y=end, line=dict(color="#2c3e50", dash="dot", width=1), row=1, col=1,
                      annotation_text=label, annotation_font_size=10,
                      annotation_position="bottom left" if end < 0 else "top left")
    if down is not None:
        t_down = float(down["t_s"])
        fig.add_vline(x=t_down, line=dict(color="#8e44ad", width=1), row="all", col=1)
        v_a, v_s = float(down.get("landing_speed_ms", np.nan)), float(
            down.get("slide_speed_at_touchdown_ms", np.nan))
        fig.add_annotation(x=t_down, y=1.0, xref="x", yref="paper", yanchor="bottom",
                           showarrow=False, font=dict(size=11),
                           text=f"engaged at {t_down:.2f} s: relative speed {v_a - v_s:.2f} m/s "
                           f"(aircraft {v_a:.2f}, slide {v_s:.2f} m/s)")
    stop = _event(events, "slide_stop")
    if stop is not None and down is not None and float(stop["t_s"]) >= float(down["t_s"]):
        fig.add_vline(x=float(stop["t_s"]), line=dict(color="#2c3e50", dash="dot", width=1),
                      row="all", col=1)
        fig.add_annotation(x=float(stop["t_s"]), y=0.0, xref="x", yref="paper",
                           xanchor="left", yanchor="bottom", showarrow=False,
                           font=dict(size=10), text=f" slide at rest at X = "
                           f"{float(stop.get('x_m', np.nan)):.2f} m")
    fig.update_yaxes(title_text="X (m)", row=1, col=1)
    fig.update_yaxes(title_text="speed (m/s)", row=2, col=1)
    fig.update_yaxes(title_text="torque (N m)", row=3, col=1)
    fig.update_xaxes(title_text="time (s)", row=3, col=1)
    fig.update_layout(title=title)
    legend_below(fig, 600, rows=3)
    return fig


def _rails_xy(rails_m):
    half_l, half_w = rails_m[0] / 2, rails_m[1] / 2
    return [-half_l, half_l, half_l, -half_l, -half_l], [-half_w, -half_w, half_w, half_w, -half_w]


def top_view_figure(ts: pd.DataFrame, waypoints=None,
                    rails_m: tuple[float, float] = (RAILS_LENGTH_M, RAILS_WIDTH_M),
                    touchdown_xy: tuple[float, float] | None = None, final_m: float = 60.0,
                    max_points: int = 4000, title: str = "Top view") -> go.Figure:
    """The ground track seen from above, by phase: the whole circuit with its way points and
    the rails (to scale), and the last ``final_m`` before the rails with Y magnified."""
    ts = _thin(ts, max_points)
    fig = make_subplots(rows=1, cols=2, column_widths=[0.6, 0.4], horizontal_spacing=0.09,
                        subplot_titles=("circuit (to scale)",
                                        f"the last {final_m:g} m to the rails (Y magnified)"))
    rx, ry = _rails_xy(rails_m)
    # the close-up: the way in from the first approach (the take-off crosses the same X);
    # the axis ranges clip it to the last metres
    near = landing_window(ts)
    shown = set()
    for col, frame in ((1, ts), (2, near)):
        if "phase" in frame and len(frame):
            parts = list(_segments_by(frame, "phase"))
        else:
            parts = [("flight", frame)]
        for phase, part in parts:
            fig.add_trace(go.Scatter(
                x=part["pX_m"], y=part["pY_m"], mode="lines", name=phase.replace("_", " "),
                legendgroup=phase, showlegend=phase not in shown,
                line=dict(color=_PHASE_COLOURS.get(phase, "#34495e"), width=2),
                hovertemplate="X %{x:.1f} m<br>Y %{y:.2f} m<extra>" + phase + "</extra>"),
                row=1, col=col)
            shown.add(phase)
        fig.add_trace(go.Scatter(x=rx, y=ry, mode="lines", fill="toself", name="rails",
                                 legendgroup="rails", showlegend=col == 1,
                                 line=dict(color="black", width=2),
                                 fillcolor="rgba(0,0,0,0.15)", hoverinfo="name"), row=1, col=col)
    if waypoints is not None and len(waypoints):
        wp = np.asarray(waypoints, dtype=float)
        fig.add_trace(go.Scatter(x=wp[:, 0], y=wp[:, 1], mode="markers+text", name="way points",
                                 text=[f"WP{i + 1}" for i in range(len(wp))],
                                 textposition="top center",
                                 marker=dict(size=9, color="#e74c3c", symbol="diamond"),
                                 hovertemplate="X %{x:.0f} m<br>Y %{y:.0f} m<extra>%{text}"
                                 "</extra>"), row=1, col=1)
    if touchdown_xy is not None and all(np.isfinite(touchdown_xy)):
        fig.add_trace(go.Scatter(x=[touchdown_xy[0]], y=[touchdown_xy[1]], mode="markers",
                                 name="touch-down", marker=dict(size=10, color="#8e44ad",
                                                                symbol="x"),
                                 hovertemplate="X %{x:.2f} m<br>Y %{y:.3f} m<extra>touch-down"
                                 "</extra>"), row=1, col=2)
    # seen from above with X to the right, +Y (to the right of the take-off) points down
    fig.update_yaxes(autorange="reversed", title_text=Y_TITLE)
    fig.update_yaxes(scaleanchor="x", scaleratio=1, row=1, col=1)
    fig.update_xaxes(title_text="X along the rails (m)")
    x0 = -rails_m[0] / 2 - final_m
    fig.update_xaxes(range=[x0, rails_m[0] / 2 + 3], row=1, col=2)
    inside = near["pY_m"][near["pX_m"] >= x0].abs() if len(near) else pd.Series(dtype=float)
    y_max = min(max(1.5 * rails_m[1] / 2, 1.2 * float(inside.max()) if len(inside) else 0.0),
                max(10.0, rails_m[1]))
    fig.update_yaxes(range=[y_max, -y_max], autorange=False, row=1, col=2)
    fig.update_layout(title=with_subtitle(title, PLAN_VIEW))
    legend_below(fig, 510, top=95)
    return fig


def side_view_figure(ts: pd.DataFrame, aim_m, glide_angle_rad: float,
                     pattern_altitude_m: float | None = None,
                     rails_m: tuple[float, float] = (RAILS_LENGTH_M, RAILS_WIDTH_M),
                     final_m: float = 60.0, max_points: int = 4000,
                     title: str = "Side view of the approach",
                     flare: tuple[float, float] | None = None) -> go.Figure:
    """Height against X from the first approach on, beside the glide line: the whole approach,
    and the last ``final_m`` before the rails (the aim point and the rails marked)."""
    part = _thin(landing_window(ts), max_points)
    if not len(part):
        return empty_figure("the flight did not reach the approach", 400)
    fig = make_subplots(rows=1, cols=2, column_widths=[0.55, 0.45], horizontal_spacing=0.08,
                        subplot_titles=("approach", f"the last {final_m:g} m"))
    x_lo = min(float(part["pX_m"].min()), -final_m)
    x_line = np.linspace(x_lo, float(aim_m[0]), 200)
    h_line = glide_height(x_line, aim_m, glide_angle_rad, pattern_altitude_m, flare)
    half_l = rails_m[0] / 2
    shown = set()
    for col in (1, 2):
        for phase, seg in _segments_by(part, "phase"):
            fig.add_trace(go.Scatter(
                x=seg["pX_m"], y=seg["altitude_m"], mode="lines", name=phase.replace("_", " "),
                legendgroup=phase, showlegend=phase not in shown,
                line=dict(color=_PHASE_COLOURS.get(phase, "#34495e"), width=2),
                hovertemplate="X %{x:.1f} m<br>height %{y:.2f} m<extra>" + phase + "</extra>"),
                row=1, col=col)
            shown.add(phase)
        fig.add_trace(go.Scatter(x=x_line, y=h_line, mode="lines", legendgroup="glide",
                                 name=_glide_name(glide_angle_rad, flare),
                                 showlegend=col == 1, line=dict(color="#7f8c8d", dash="dash"),
                                 hovertemplate="X %{x:.1f} m<br>%{y:.2f} m<extra>glide line"
                                 "</extra>"), row=1, col=col)
        fig.add_trace(go.Scatter(x=[-half_l, half_l], y=[0, 0], mode="lines", name="rails",
                                 legendgroup="rails", showlegend=col == 1,
                                 line=dict(color="black", width=6), hoverinfo="name"),
                      row=1, col=col)
    fig.add_trace(go.Scatter(x=[aim_m[0]], y=[-aim_m[2]], mode="markers", name="aim point",
                             marker=dict(size=9, color="#e74c3c", symbol="cross"),
                             hovertemplate="X %{x:.2f} m<br>%{y:.2f} m<extra>aim point</extra>"),
                  row=1, col=2)
    near = part[part["pX_m"] >= -half_l - final_m]
    top = max(float(near["altitude_m"].max()) if len(near) else 0.0,
              float(glide_height(-half_l - final_m, aim_m, glide_angle_rad,
                                 pattern_altitude_m))) * 1.15 + 0.2
    fig.update_xaxes(title_text="X along the rails (m)")
    fig.update_xaxes(range=[-half_l - final_m, half_l + 1], row=1, col=2)
    fig.update_yaxes(title_text="height (m)", rangemode="tozero")
    fig.update_yaxes(range=[-0.2, top], row=1, col=2)
    fig.update_layout(title=title)
    legend_below(fig, 460, top=70)
    return fig
