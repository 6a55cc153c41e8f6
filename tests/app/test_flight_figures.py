"""Figures of simulated flights: built from a real take-off run and a campaign-shaped table."""

import numpy as np
import pandas as pd
import pytest

from figures import flight as ff
from simulation.run import run_takeoff


@pytest.fixture(scope="module")
def takeoff():
    return run_takeoff("heavy", duration_s=6.0)


def _titles(fig):
    layout = fig.to_plotly_json()["layout"]
    return [v["title"]["text"] for k, v in layout.items() if "axis" in k and "title" in v]


def test_flight_path_has_every_phase_the_rails_and_way_points(takeoff):
    ts = takeoff.timeseries
    wps = np.array([[250.0, 0.0, -30.0], [300.0, 80.0, -30.0]])
    fig = ff.flight_path_figure(ts, wps)
    names = [t.name for t in fig.data]
    assert {"on slide", "climb", "rails", "way points"} <= set(names)
    heights = np.concatenate([t.z for t in fig.data if t.name == "climb"])
    assert heights.max() == pytest.approx(ts["altitude_m"].max(), rel=1e-9)
    scene = fig.layout.scene
    assert "(m)" in scene.xaxis.title.text and "(m)" in scene.zaxis.title.text


def test_tension_figure_shows_length_beside_distance(takeoff):
    fig = ff.tension_figure(takeoff.timeseries)
    assert [t.name for t in fig.data][:2] == ["tension", "tether length"]
    assert fig.data[0].y.max() == pytest.approx(takeoff.timeseries["tension_N"].max())
    assert any("(N)" in t for t in _titles(fig)) and any("(s)" in t for t in _titles(fig))


def test_takeoff_figure_powers_in_kW(takeoff):
    fig = ff.takeoff_figure(takeoff.timeseries, until_s=2.0)
    m2 = next(t for t in fig.data if t.name == "slide motor M2")
    assert max(m2.y) == pytest.approx(takeoff.timeseries["power_M2_W"].max() / 1e3, rel=1e-9)
    assert max(m2.x) <= 2.0
    assert "power (kW)" in _titles(fig)


def test_touchdown_figure_plots_only_touch_downs_per_wind():
    flights = pd.DataFrame({
        "aircraft": ["light"] * 4 + ["heavy"] * 3,
        "wind_ms": [0, 0, 6, 6, 0, 6, 6],
        "outcome": ["landed", "off_rails", "landed", "landed", "landed", "stall", "landed"],
        "touchdown_x_m": [0.1, 2.9, -0.2, 0.0, -0.5, np.nan, -1.0],
        "touchdown_y_m": [0.0, 0.3, 0.01, -0.02, 0.0, np.nan, 0.1],
    })
    fig = ff.touchdown_figure(flights)
    points = sum(len(t.x) for t in fig.data)
    assert points == 6  # the stalled flight never touched down
    assert len(fig.layout.shapes) == 2  # the rails' rectangle on both panels
    assert fig.layout.shapes[0].x1 - fig.layout.shapes[0].x0 == pytest.approx(5.0)


# ------------------------------------------------------------------ a full cycle's landing


@pytest.fixture(scope="module")
def cycle():
    """A full cycle of the heavy aircraft in calm air (lands in about 110 s)."""
    from simulation.cycle import run_flight

    res = run_flight("heavy", 0.0, 1, "chapter")
    assert res.outcome.value == "landed"
    return res


@pytest.fixture(scope="module")
def geometry(cycle):
    from pages import _simulate_results as sr

    return sr.cycle_geometry({"aircraft": "heavy"}, cycle.summary())


def _events(res):
    return [e.as_dict() for e in res.events]


def _axis_titles_have_units(fig):
    """Every axis that shows data is titled, with its unit in brackets (a shared time axis
    is shown, and titled, under the last panel only)."""
    layout = fig.to_plotly_json()["layout"]
    axes = {k: v for k, v in layout.items() if k.startswith(("xaxis", "yaxis"))}
    shown = set()
    for trace in fig.data:
        shown |= {"xaxis" + trace.xaxis[1:] if trace.xaxis else "xaxis",
                  "yaxis" + trace.yaxis[1:] if trace.yaxis else "yaxis"}
    assert shown
    for name in shown:
        if axes.get(name, {}).get("showticklabels") is False:
            continue
        title = (axes.get(name, {}).get("title") or {}).get("text", "")
        assert "(" in title and ")" in title, f"{name}: {title!r}"


def test_glide_line_and_velocities_follow_the_geometry(cycle):
    aim = (0.5, 0.0, -0.13)
    h = ff.glide_height([0.5, 0.5 - 100.0, -1000.0, 10.0], aim, np.radians(4.5), cap_m=25.0)
    assert h[0] == pytest.approx(0.13) and h[1] == pytest.approx(0.13 + 100 * np.tan(
        np.radians(4.5)))
    assert h[2] == 25.0 and h[3] == 0.0  # capped at the pattern, never below the ground
    # the body velocity turned to the ground's axes is the time derivative of the position
    ts = cycle.timeseries
    flying = ts[ts["phase"].isin(["climb", "pattern", "approach"])]
    t = flying.index.to_numpy()
    for v, column in zip(ff.inertial_velocity(flying), ("pX_m", "pY_m", "pZ_m"), strict=True):
        assert np.median(np.abs(v - np.gradient(flying[column].to_numpy(), t))) < 1e-3
    assert ff.landing_window(ts).iloc[0]["phase"] == "approach"


def test_approach_figure_has_height_glide_line_speeds_sink_offset_heading(cycle, geometry):
    ts = cycle.timeseries
    fig = ff.approach_figure(ts, geometry["aim_m"], geometry["glide_angle_rad"],
                             geometry["pattern_altitude_m"], max_sink_rate_ms=2.0)
    names = [t.name for t in fig.data]
    assert names == ["height", "glide line (4.5°)", "airspeed", "ground speed", "sink rate",
                     "lateral offset Y", "heading ψ"]
    height = fig.data[0]
    assert min(height.x) >= ff.landing_window(ts).index[0] - 1e-9
    # the sink rate at the touch-down is the run's metric
    down = next(e for e in cycle.events if e.kind == "touchdown")
    sink = fig.data[names.index("sink rate")]
    i = np.searchsorted(sink.x, down.t_s) - 1
    assert sink.y[i] == pytest.approx(cycle.metrics["sink_rate_ms"], abs=0.1)
    # heading near 0 deg on the final (along +X), not 360
    heading = np.asarray(fig.data[-1].y)
    assert abs(heading[-1]) < 5.0 and heading.min() >= -180 and heading.max() < 180
    # the final shaded, the rails' half-width marked on Y, the touch-down limit on the sink
    assert any(s.type == "rect" and s.xref == "x" for s in fig.layout.shapes)
    assert any("touch-down limit 2 m/s" in (a.text or "") for a in fig.layout.annotations)
    _axis_titles_have_units(fig)


def test_winch_figure_reels_in_on_the_approach_and_marks_the_hold(cycle, geometry):
    fig = ff.winch_figure(cycle.timeseries, _events(cycle), geometry["tension_setpoints_N"])
    paid, reel, tension = fig.data[:3]
    assert max(paid.y) == pytest.approx(cycle.metrics["max_tether_paid_out_m"], rel=1e-3)
    approach = (np.asarray(reel.x) > 90) & (np.asarray(reel.x) < 105)
    assert np.median(np.asarray(reel.y)[approach]) < -5.0  # reeling in while it comes home
    levels = {t.name: t.y[0] for t in fig.data[3:]}
    weight = 2.54 * 9.81
    assert levels["flight set-point (10 % of the weight)"] == pytest.approx(0.1 * weight)
    assert levels["approach set-point (2 % of the weight)"] == pytest.approx(0.02 * weight)
    assert any("winch holds for the catch" in (a.text or "") for a in fig.layout.annotations)
    # the take-off's peak is off the flight's scale, and written on it
    assert fig.layout.yaxis3.range[1] < max(tension.y)
    assert any("peak 40 N at 0." in (a.text or "") for a in fig.layout.annotations)
    _axis_titles_have_units(fig)


def test_catch_figure_shows_slide_and_aircraft_and_the_relative_speed(cycle):
    events = _events(cycle)
    fig = ff.catch_figure(cycle.timeseries, events)
    names = [t.name for t in fig.data]
    assert names[:4] == ["aircraft X", "slide X", "aircraft speed along X", "slide speed"]
    down = next(e for e in events if e["kind"] == "touchdown")
    relative = down["landing_speed_ms"] - down["slide_speed_at_touchdown_ms"]
    text = next(a.text for a in fig.layout.annotations if "relative speed" in (a.text or ""))
    assert f"relative speed {relative:.2f} m/s" in text
    # the aircraft's speed over the ground, not the jump into the cradle
    assert max(fig.data[2].y) < 1.1 * cycle.metrics["landing_speed_ms"] + 1.0
    assert any("slide at rest" in (a.text or "") for a in fig.layout.annotations)
    _axis_titles_have_units(fig)


def test_top_and_side_views_show_the_circuit_the_rails_and_the_glide(cycle, geometry):
    from pages import _simulate_results as sr

    summary = cycle.summary()
    waypoints = sr.waypoints_of(summary)
    down = (cycle.metrics["touchdown_x_m"], cycle.metrics["touchdown_y_m"])
    top = ff.top_view_figure(cycle.timeseries, waypoints, touchdown_xy=down)
    names = [t.name for t in top.data]
    assert {"climb", "pattern", "approach", "final", "rails", "way points", "touch-down"} <= \
        set(names)
    assert list(top.data[names.index("way points")].text) == ["WP1", "WP2", "WP3", "WP4"]
    assert top.layout.yaxis.autorange == "reversed"  # seen from above: +Y to the right
    assert top.layout.yaxis.scaleanchor == "x"  # the circuit to scale
    lo, hi = top.layout.yaxis2.range
    assert lo > 0 > hi and lo >= 0.2  # the close-up holds the rails' width
    _axis_titles_have_units(top)
    side = ff.side_view_figure(cycle.timeseries, geometry["aim_m"], geometry["glide_angle_rad"],
                               geometry["pattern_altitude_m"])
    glide = next(t for t in side.data if (t.name or "").startswith("glide line"))
    assert glide.x[-1] == pytest.approx(geometry["aim_m"][0])
    assert glide.y[-1] == pytest.approx(-geometry["aim_m"][2])
    assert max(glide.y) == pytest.approx(25.0)  # capped at the pattern altitude
    assert "aim point" in [t.name for t in side.data]
    _axis_titles_have_units(side)


def test_landing_figures_of_a_flight_that_never_reached_the_approach(takeoff):
    ts = takeoff.timeseries
    for fig in (ff.approach_figure(ts, (0.5, 0, -0.13), 0.08),
                ff.side_view_figure(ts, (0.5, 0, -0.13), 0.08),
                ff.catch_figure(ts, [])):
        assert not fig.data and fig.layout.annotations[0].text.startswith(
            ("the flight did not", "no catch"))


def test_glide_height_follows_the_flare_the_cycle_flies():
    import math

    from figures.flight import glide_height
    from simulation.cycle import CycleSettings, flare_angle, glide_rise

    cycle = CycleSettings()
    aim = (1.0, 0.0, -0.2)
    x = np.linspace(-300.0, 1.0, 301)
    flare = (cycle.glide.flare_distance_m, flare_angle(cycle, 15.0))
    expected = [0.2 + glide_rise(cycle, 1.0 - xi, flare[1]) for xi in x]
    np.testing.assert_allclose(glide_height(x, aim, cycle.glide.glide_angle_rad, None, flare),
                               expected, rtol=1e-12)
    straight = glide_height(x, aim, cycle.glide.glide_angle_rad)
    np.testing.assert_allclose(straight, 0.2 + (1.0 - x) * math.tan(cycle.glide.glide_angle_rad))
