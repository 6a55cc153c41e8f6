"""awe_ltol.api: the public API returns frames and dataclasses (never raw dicts), agrees with the
chapter's Table 20.1 and with the command lines it wraps, and names bad input."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import sizing
from awe_ltol import api
from simulation.errors import SimulationParameterError
from sizing.reference import TABLE_20_1_PRINTED

ROOT = Path(__file__).resolve().parents[2]
#: what a public result may hold: frames, series, plain scalars (and the packages' raw object)
ALLOWED = (pd.DataFrame, pd.Series, str, bool, int, float, type(None), tuple)


def _no_dicts(obj) -> None:
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if f.name in ("raw", "_tables"):
            continue
        assert isinstance(value, ALLOWED), (f.name, type(value))


@pytest.fixture(scope="module")
def design() -> api.Design:
    return api.size(api.TABLE_20_1["Aircraft 2"])


def test_size_gives_table_20_1_s_10_m_aircraft(design):
    printed = TABLE_20_1_PRINTED["Aircraft 2"]
    assert isinstance(design, api.Design) and design.feasible
    assert design.wingspan_m == 10.0
    assert design.wing_area_m2 == pytest.approx(printed["wing_area_m2"])
    # the chapter rounds to whole kg and kW
    assert abs(design.row["mass_kg"] - printed["mass_kg"]) <= 0.5
    assert abs(design.row["added_mass_kg"] - printed["added_mass_kg"]) <= 0.5
    assert abs(design.ground_power_W - printed["ground_power_W"]) <= 500
    assert abs(design.onboard_power_W - printed["onboard_power_W"]) <= 500
    table = design.table()
    assert list(table.columns) == ["quantity", "value"]
    assert set(table["quantity"]) >= {"total_mass_kg", "ground_power_W", "feasible"}


def test_size_by_field_names_and_one_design_only():
    small = api.size(wingspan_m=5.0, viscous_friction_kg_s=0.1)
    assert small.wing_area_m2 == pytest.approx(2.5)
    with pytest.raises(sizing.SizingInputError, match=r"^wingspan_m=.*one number"):
        api.size(wingspan_m=[5.0, 10.0])
    with pytest.raises(sizing.SizingInputError, match="wingspan_m"):
        api.size(wingspan_m=-1.0)


def test_sweep_and_fig_20_4():
    grid = api.sweep(wingspan_m=np.array([5.0, 10.0]), wing_loading_kg_m2=np.array([10.0, 15.0]))
    assert isinstance(grid, pd.DataFrame) and len(grid) == 4
    fig = api.fig_20_4(points=11)
    assert isinstance(fig, pd.DataFrame) and len(fig) == 22
    assert set(fig["panel"]) == {"a", "b"}
    b = fig[fig["panel"] == "b"]
    assert b["wing_loading_kg_m2"].min() == 2.0 and b["wing_loading_kg_m2"].max() == 25.0
    assert (b["wingspan_m"] == 10.0).all()


def test_solve_keeps_the_budget():
    frame = api.solve(free="wing-loading", budgets={"max_ground_power": 25e3},
                      wingspan_m=np.array([8.0, 10.0]))
    assert isinstance(frame, pd.DataFrame) and len(frame) == 2
    assert (frame["ground_power_W"] <= 25e3 * (1 + 1e-9)).all()


def test_table_20_1_is_a_frame():
    table = api.table_20_1()
    assert isinstance(table, pd.DataFrame)
    assert {"aircraft", "quantity", "ours", "chapter"} <= set(table.columns)


def test_sized_plant_is_a_long_frame(design):
    plant = api.sized_plant(design)
    assert list(plant.columns) == ["group", "quantity", "value"]
    rails = plant.set_index("quantity")["value"]
    # the sized wing is the design's; the rails at least the design's rail length
    assert rails["wingspan_m"] == pytest.approx(design.wingspan_m)
    assert rails["rails_length_m"] >= design.row["rail_length_m"]


def test_takeoff_of_the_design(design):
    flight = api.takeoff(design, duration_s=5.0)
    _no_dicts(flight)
    assert flight.aircraft == "design" and flight.timeseries.index.name == "t_s"
    assert "liftoff" in set(flight.events["kind"])
    assert 0 < flight.metrics["liftoff_time_s"] < 5.0
    assert bool(flight.invariants["passed"])


def test_fly_is_what_python_m_simulation_run_flies(design, tmp_path):
    flight = api.fly(design, wind_ms=2.0, seed=3)
    _no_dicts(flight)
    path = tmp_path / "d.json"
    path.write_text(json.dumps(design.row.to_dict(), default=float))
    done = subprocess.run([sys.executable, "-m", "simulation", "run", "--design", str(path),
                           "--wind", "2", "--seed", "3", "--format", "json"], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    cli = json.loads(done.stdout)
    assert flight.outcome == cli["outcome"]
    for key in ("touchdown_x_m", "flight_time_s", "peak_tension_N"):
        assert flight.metrics[key] == pytest.approx(cli[key], rel=1e-12), key


def test_fly_names_a_bad_aircraft_and_a_wind_too_strong(design):
    with pytest.raises(SimulationParameterError, match="aircraft"):
        api.fly("medium")
    with pytest.raises(SimulationParameterError, match=r"^wind_ms=.*at most"):
        api.fly(design, wind_ms=19.0)


def test_campaign_of_the_design_is_reproducible(design):
    first = api.campaign(design, winds_ms=[0.0], flights=2, seed=5)
    again = api.campaign(design, winds_ms=[0.0], flights=2, seed=5)
    _no_dicts(first)
    assert len(first.flights) == 2 and int(first.summary["flights"].sum()) == 2
    pd.testing.assert_frame_equal(first.flights, again.flights)
    assert set(first.flights["outcome"]) <= {"landed", "off_rails", "crash", "stall",
                                             "tether_break", "timeout", "aborted",
                                             "slide_overrun", "no_liftoff"}


def test_study_on_the_embedded_backend_then_read_back(tmp_path):
    url = f"sqlite:///{tmp_path}/runs.sqlite"
    seen = []
    run = api.study(wingspan=[5, 10], wind=[0], flights=2, round_flights=2, store_url=url,
                    workers=2, progress=lambda done, total: seen.append((done, total)))
    _no_dicts(run)
    assert run.kind == "design_study" and run.status == "succeeded" and not run.partial
    designs = run.table("designs")
    assert list(designs["wingspan_m"]) == [5.0, 10.0]
    assert run.summary["designs"] == 2 and run.params["flights"] == 2
    assert seen and seen[-1][0] == seen[-1][1]
    again = api.read_run(run.id, store_url=url)
    pd.testing.assert_frame_equal(again.table("designs"), designs)
    with pytest.raises(KeyError, match="no table 'nope'"):
        again.table("nope")
    runs = api.list_runs(store_url=url)
    assert isinstance(runs, pd.DataFrame) and list(runs["id"]) == [run.id]


def test_study_names_a_bad_parameter(tmp_path):
    from jobs import JobParamsError

    with pytest.raises(JobParamsError, match="flights"):
        api.study(wingspan=[5, 10], flights=0, store_url=f"sqlite:///{tmp_path}/r.sqlite",
                  workers=1)
