"""Every view of the ground plane turns the same way (issue 29): a known turn to the right, drawn
in the top view, the 3-D flight path and the campaign's touch-down points, goes round clockwise
on the screen in each, as seen from above with the take-off direction to the right; the same for
a real full cycle on the Simulate page. And the take-off's 3-D view is to a stated scale, its
tick labels apart; each time-series trace has its own colour; the winch's peak is explained."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from figures import flight as ff

# ------------------------------------------------------------------ the orientation as drawn


def _reversed(axis) -> bool:
    """Whether an axis (2-D or a 3-D scene's) runs from right to left (top to bottom): plotly's
    ``autorange='reversed'``, or a range given high to low."""
    if axis.autorange == "reversed":
        return True
    return bool(axis.range is not None and axis.autorange in (False, None)
                and axis.range[0] > axis.range[1])


def _area(x, y) -> float:
    """The signed area of a polygon (positive: anticlockwise, x to the right and y up)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _drawn_2d(fig, traces) -> float:
    """The signed area of ``traces``' points as the screen shows them (x right, y up), from
    the axes' directions."""
    trace = traces[0]
    layout = fig.layout
    xaxis = layout["xaxis" + (trace.xaxis or "x")[1:]]
    yaxis = layout["yaxis" + (trace.yaxis or "y")[1:]]
    x = np.concatenate([np.asarray(t.x, dtype=float) for t in traces])
    y = np.concatenate([np.asarray(t.y, dtype=float) for t in traces])
    return _area(-x if _reversed(xaxis) else x, -y if _reversed(yaxis) else y)


def _drawn_3d_from_above(fig, traces) -> float:
    """The signed area of ``traces``' ground track as a camera above the ground sees it: the
    scene is right-handed (x, y, z), so from above (+z towards the viewer) x is to the right and
    y up; a flipped axis mirrors it, and so does a flipped height (above is then -z)."""
    scene = fig.layout.scene
    x = np.concatenate([np.asarray(t.x, dtype=float) for t in traces])
    y = np.concatenate([np.asarray(t.y, dtype=float) for t in traces])
    sign = -1.0 if _reversed(scene.zaxis) else 1.0
    return sign * _area(-x if _reversed(scene.xaxis) else x, -y if _reversed(scene.yaxis) else y)


def _right_turn(radius_m: float = 100.0, n: int = 200) -> pd.DataFrame:
    """A take-off heading +X that turns to its right (towards +Y) through 270 degrees at 20 m
    height: clockwise seen from above (Z down)."""
    s = np.linspace(0.0, 1.5 * np.pi, n)
    return pd.DataFrame({
        "t_s": np.linspace(0.0, 60.0, n), "pX_m": radius_m * np.sin(s),
        "pY_m": radius_m * (1.0 - np.cos(s)), "pZ_m": np.full(n, -20.0),
        "altitude_m": np.full(n, 20.0), "phase": ["pattern"] * n,
    }).set_index("t_s")


def _path_traces(fig):
    return [t for t in fig.data if t.name not in ("rails", "way points", "touch-down")]


def test_a_turn_to_the_right_is_clockwise_in_every_view_of_the_ground():
    ts = _right_turn()
    assert _area(ts["pX_m"], ts["pY_m"]) > 0  # anticlockwise with y up: right turn, Y to the right
    top = ff.top_view_figure(ts)
    circuit = [t for t in _path_traces(top) if (t.xaxis or "x") == "x"]
    path = ff.flight_path_figure(ts)
    # the height is drawn up: from above is from +z
    assert np.allclose(np.concatenate([t.z for t in _path_traces(path)]), 20.0)
    # the same turn's touch-down points, in its order (one wind, one aircraft: one trace), on
    # the rails' scale
    small = ts[["pX_m", "pY_m"]].iloc[::10] / 500.0
    flights = pd.DataFrame({"aircraft": "heavy", "wind_ms": 0.0, "outcome": "landed",
                            "touchdown_x_m": small["pX_m"].to_numpy(),
                            "touchdown_y_m": small["pY_m"].to_numpy()})
    down = ff.touchdown_figure(flights)
    drawn = {"top view": _drawn_2d(top, circuit),
             "3-D path from above": _drawn_3d_from_above(path, _path_traces(path)),
             "touch-down points": _drawn_2d(down, list(down.data))}
    assert all(area < 0 for area in drawn.values()), drawn  # clockwise on the screen
    # each says how it is drawn
    for fig in (top, path, down):
        assert "seen from above" in fig.layout.title.text
        assert "take-off direction (+X) to" in fig.layout.title.text


def test_the_runs_pages_shared_touchdown_ranges_keep_y_down(page):
    """The Runs page's comparison sets both figures' ranges: Y still points down."""
    runs = page("runs")
    flights = pd.DataFrame({"aircraft": ["heavy"] * 3, "wind_ms": [0.0] * 3,
                            "outcome": ["landed"] * 3, "touchdown_x_m": [0.0, 1.0, 1.0],
                            "touchdown_y_m": [0.0, 0.0, 0.1]})  # a right turn
    flights = runs.flights_frame(flights)
    campaign = runs._Campaign("abcdef12", "campaign", False, flights,
                              runs.summary_frame(flights), (5.0, 0.4))
    view = runs.side_view(campaign, "a", ranges=runs.shared_ranges([campaign]))
    fig = next(c for c in view.children if getattr(c, "figure", None) is not None).figure
    assert _drawn_2d(fig, list(fig.data)) < 0


def test_the_simulate_pages_top_view_and_3d_path_of_a_full_cycle_agree(default_svc, page):
    """A real full cycle (the heavy aircraft, the default circuit: to the right) through the
    page's callbacks: its circuit goes round the same way in the 3-D path as in the top view,
    clockwise; the camera is above and behind the take-off."""
    from pages import _jobs_ui as jui
    from pages import _simulate_core as sc

    sim = page("simulate")
    values = dict(sc.DEFAULTS, mode="flight", duration="900")
    run_id, *_ = sim.choose_job(default_svc, 1, values, [], None, False)
    done = jui.panel_state(default_svc, run_id, None)[-1]
    _outcome, path, *_ = sim.results_view(default_svc, done)
    _style, _md, _t, top, *_ = sim.landing_view(default_svc, done)
    circuit = [t for t in _path_traces(top) if (t.xaxis or "x") == "x"]
    assert _drawn_2d(top, circuit) < 0
    assert _drawn_3d_from_above(path, _path_traces(path)) < 0
    eye = path.layout.scene.camera.eye
    assert eye.x < 0 and eye.z > 0  # behind the take-off (it runs to +X), above the ground


@pytest.fixture
def default_svc(svc):
    import jobs

    jobs.set_default_service(svc)
    yield svc
    jobs.set_default_service(None)


# ------------------------------------------------------------------ the 3-D view's scale


def _design_takeoff_like(n: int = 400) -> pd.DataFrame:
    """A long, flat, straight climb-out (1,250 m to 30 m height) off 30 m x 2.4 m rails."""
    x = np.linspace(-15.0, 1250.0, n)
    h = np.clip((x + 3.0) * 0.025, 0.9, 30.0)
    return pd.DataFrame({"t_s": np.linspace(0.0, 60.0, n), "pX_m": x, "pY_m": np.zeros(n),
                         "pZ_m": -h, "altitude_m": h,
                         "phase": np.where(x < -3.0, "on_slide", "climb")}).set_index("t_s")


def test_the_takeoff_3d_view_is_to_a_stated_scale_and_its_ticks_apart():
    ts = _design_takeoff_like()
    rails = (29.6, 2.38)
    fig = ff.flight_path_figure(ts, rails_m=rails)
    scene = fig.layout.scene
    assert scene.aspectmode == "manual"
    box = {k: scene.aspectratio[k] for k in "xyz"}
    span = {k: abs(scene[k + "axis"].range[1] - scene[k + "axis"].range[0]) for k in "xyz"}
    metres_per_box = {k: span[k] / box[k] for k in "xyz"}
    # X and Y to scale: the rails' 2.38 m width is drawn 2.38 m of X long
    assert metres_per_box["y"] == pytest.approx(metres_per_box["x"], rel=1e-9)
    # the height's factor is the one the figure states
    factor = metres_per_box["x"] / metres_per_box["z"]
    text = fig.layout.title.text
    if factor == pytest.approx(1.0):
        assert "height to scale" in text
    else:
        assert f"height drawn {factor:.0f} times larger" in text
        assert factor == pytest.approx(round(factor))
    # the climb reads as a climb: drawn steeper than it is, but not steeper than 45 degrees
    drawn_slope = factor * 30.0 / 1250.0
    assert 30.0 / 1250.0 <= drawn_slope < 1.0
    # the Y axis is not stretched to the climb-out's length (what the automatic box did)
    assert box["y"] <= 0.5 * box["x"]
    # tick labels apart: neighbours at least 0.08 of the box's longest side, none at the ends
    longest = max(box.values())
    for k in "xyz":
        axis = scene[k + "axis"]
        ticks = np.asarray(axis.tickvals, dtype=float)
        assert ticks.size >= 1, k
        lo, hi = sorted(axis.range)
        assert np.all((ticks > lo + 0.05 * (hi - lo)) & (ticks < hi - 0.05 * (hi - lo))), k
        if ticks.size > 1:
            gap = np.min(np.diff(ticks)) / (hi - lo) * box[k] / longest
            assert gap >= 0.08 - 1e-12, (k, ticks)


def test_a_full_cycles_box_keeps_x_and_y_to_scale():
    ts = _right_turn(radius_m=300.0)
    scene = ff.flight_path_figure(ts).layout.scene
    span = {k: abs(scene[k + "axis"].range[1] - scene[k + "axis"].range[0]) for k in "xy"}
    assert span["x"] / scene.aspectratio.x == pytest.approx(span["y"] / scene.aspectratio.y)


# ------------------------------------------------------------------ colours, the winch's peak


@pytest.fixture(scope="module")
def takeoff():
    from simulation.run import run_takeoff

    return run_takeoff("heavy", duration_s=6.0)


def _legend_colours(fig) -> dict[str, str]:
    """Each legend entry's colour (line, else marker): one entry per legend group."""
    out = {}
    for trace in fig.data:
        key = trace.legendgroup or trace.name
        colour = (trace.line.color if getattr(trace, "line", None) is not None
                  and trace.line.color else trace.marker.color)
        out.setdefault(key, colour)
    return out


def test_each_time_series_trace_has_its_own_colour(takeoff):
    ts = takeoff.timeseries
    figures = {"take-off": ff.takeoff_figure(ts), "tension": ff.tension_figure(ts)}
    from simulation.cycle import run_flight

    cycle = run_flight("heavy", 0.0, 1, "chapter")
    events = [e.as_dict() for e in cycle.events]
    figures.update(
        approach=ff.approach_figure(cycle.timeseries, (0.5, 0.0, -0.13), np.radians(4.5)),
        winch=ff.winch_figure(cycle.timeseries, events, {"flight set-point": 0.5,
                                                         "approach set-point": 1.0}),
        catch=ff.catch_figure(cycle.timeseries, events))
    for name, fig in figures.items():
        colours = _legend_colours(fig)
        assert len(colours) >= 3, name
        assert len(set(colours.values())) == len(colours), (name, colours)


def _spike() -> pd.DataFrame:
    """A slide run, a lift-off at 1.0 s, a slack tether that goes taut at 1.5 s while the winch
    pays out at 10 m/s with 100 N m: 100 rad/s x 100 N m = 10 kW for 0.03 s."""
    t = np.round(np.arange(0.0, 3.0, 0.01), 10)
    taut = (t >= 1.5) & (t < 1.53)
    return pd.DataFrame({
        "t_s": t, "pX_m": 10 * t, "pY_m": 0.0, "pZ_m": -np.maximum(t - 1.0, 0.0),
        "altitude_m": np.maximum(t - 1.0, 0.0), "slide_x_m": np.minimum(10 * t, 10.0),
        "phase": np.where(t < 1.0, "on_slide", "climb"),
        "tension_N": np.where(t >= 1.5, 800.0, 0.0),
        "tether_paid_out_m": 10.0 * t, "torque_M1_Nm": np.where(taut, 100.0, 1.0),
        "power_M1_W": np.where(taut, 10_000.0, 100.0), "power_M2_W": np.where(t < 1, 2e3, 0.0),
    }).set_index("t_s")


def test_the_winch_peak_is_said_from_the_data_and_marked_in_the_plot():
    ts = _spike()
    peak = ff.winch_peak(ts)
    assert peak["t_s"] == pytest.approx(1.5) and peak["liftoff_s"] == pytest.approx(1.0)
    assert peak["power_W"] == 10_000.0 and peak["reel_speed_ms"] == pytest.approx(10.0)
    assert peak["above_half_s"] == pytest.approx(0.03)
    text = ff.winch_peak_text(peak)
    for words in ("Winch peak 10 kW at 1.50 s, 0.50 s after lift-off",
                  "the slack tether goes taut (tension 0 → 800 N", "drives its drum with 100 N m",
                  "paying out at 10.0 m/s", "above half this for 0.03 s",
                  "is the slide motor M2's power, not the winch's"):
        assert words in text, words
    fig = ff.takeoff_figure(ts)
    mark = [a for a in fig.layout.annotations if a.text and "Winch peak" in a.text]
    assert len(mark) == 1 and mark[0].showarrow
    assert (mark[0].x, mark[0].y, mark[0].yref) == (pytest.approx(1.5), pytest.approx(10.0),
                                                    "y3")  # on the powers panel, in kW


def test_the_winch_peak_of_a_real_takeoff_and_after_thinning(takeoff):
    """The heavy take-off's peak winch power is the one its summary reports, found on every row
    even when the figure draws fewer."""
    ts = takeoff.timeseries
    peak = ff.winch_peak(ts)
    assert abs(peak["power_W"]) == pytest.approx(takeoff.summary()["peak_winch_power_W"])
    fig = ff.takeoff_figure(ts, max_points=50)
    mark = next(a for a in fig.layout.annotations if a.text and "Winch peak" in a.text)
    assert mark.x == pytest.approx(peak["t_s"])
    assert f"{abs(peak['power_W']) / 1e3:.3g} kW" in mark.text


def test_the_simulate_pages_takeoff_keeps_the_figures_scale_and_flip(default_svc, page):
    """The page sizes the take-off's 3-D view but leaves its box, its flip and its words."""
    from pages import _jobs_ui as jui
    from pages import _simulate_core as sc

    sim = page("simulate")
    run_id, *_ = sim.choose_job(default_svc, 1, dict(sc.DEFAULTS, duration="3"), [], None,
                                False)
    done = jui.panel_state(default_svc, run_id, None)[-1]
    _outcome, path, *_ = sim.results_view(default_svc, done)
    scene = path.layout.scene
    assert scene.aspectmode == "manual" and _reversed(scene.yaxis)
    span = {k: abs(scene[k + "axis"].range[1] - scene[k + "axis"].range[0]) for k in "xy"}
    assert span["x"] / scene.aspectratio.x == pytest.approx(span["y"] / scene.aspectratio.y)
    assert "X and Y to scale" in path.layout.title.text
