"""Figures of simulated flights: built from a real take-off run and a campaign-shaped table."""

import numpy as np
import pandas as pd
import pytest

import flight_figures as ff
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
