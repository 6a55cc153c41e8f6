"""Job kinds: the same validation as the CLI, limits, chunking, seeds, the simulation adapters."""

from __future__ import annotations

import contextlib
import io
import sys
import types

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sizing
from jobs import JobParamsError, kinds
from jobs.kinds import ChunkOutput
from sizing.cli import main as sizing_cli


def _validate(kind, params):
    return kinds.get(kind).validate(params)


@settings(max_examples=60, deadline=None)
@given(text=st.one_of(
    st.text(alphabet="0123456789.:-e ", max_size=12),
    st.tuples(st.floats(-5, 30), st.floats(-5, 30), st.floats(-1, 5)).map(
        lambda t: f"{t[0]:g}:{t[1]:g}:{t[2]:g}")))
def test_sweep_accepts_what_the_cli_accepts(text):
    """A wing-loading value is accepted by the job exactly when `python -m sizing sweep` is."""
    try:
        _validate("sweep", {"wing_loading": text})
        job_ok = True
    except JobParamsError as err:
        assert err.field == "wing_loading"
        job_ok = False
    with contextlib.redirect_stderr(io.StringIO()):
        cli_ok = sizing_cli(["sweep", "--wing-loading", text, "-o", "/dev/null"]) == 0
    assert job_ok == cli_ok


def test_sweep_chunks_reassemble_the_full_grid(monkeypatch):
    monkeypatch.setattr(kinds.sweep, "SWEEP_CHUNK_DESIGNS", 70)
    monkeypatch.setattr(kinds.sweep, "SWEEP_BLOCK_DESIGNS", 30)
    params = _validate("sweep", {"wingspan": "1:10:1", "wing_loading": [3, 8, 15],
                                 "rail_length": "6:18:6"})
    plan = kinds.SWEEP.plan(params)
    assert len(plan) == 2 and plan[-1][1] == 90
    parts = [kinds.SWEEP.run_chunk(params, c, lambda d: None, lambda: False) for c in plan]
    frame = pd.concat([p.tables["designs"] for p in parts], ignore_index=True)
    expected = sizing.sweep(wingspan_m=np.arange(1, 10.5), wing_loading_kg_m2=np.array([3., 8, 15]),
                            rail_length_m=np.array([6., 12, 18]))
    pd.testing.assert_frame_equal(frame, expected)
    summary = kinds.SWEEP.summarize(params, [p.summary for p in parts], None)
    assert summary["designs"] == 90
    assert summary["ground_power_W_max"] == pytest.approx(expected["ground_power_W"].max())


def test_sweep_chunk_stops_when_cancelled(monkeypatch):
    monkeypatch.setattr(kinds.sweep, "SWEEP_BLOCK_DESIGNS", 10)
    params = _validate("sweep", {"wingspan": "1:50:1"})
    calls = iter([False, False, True])
    out = kinds.SWEEP.run_chunk(params, [0, 50], lambda d: None, lambda: next(calls))
    assert out.partial and out.units == 20 and len(out.tables["designs"]) == 20


def test_limits_at_submission():
    with pytest.raises(JobParamsError, match="2,000") as err:
        _validate("selftest_campaign", {"flights": 1001, "wind": [3, 6]})
    assert err.value.field == "flights"
    assert _validate("selftest_campaign", {"flights": 1000, "wind": [3, 6]})["flights"] == 1000
    with pytest.raises(JobParamsError) as err:
        _validate("sweep", {"wingspan": "1:2000:1", "wing_loading": "1:2001:1"})
    assert err.value.field == "wing_loading"
    assert _validate("sweep", {"wingspan": "1:2000:1", "wing_loading": "1:2000:1"})


def test_seeds_are_derived_from_the_master_seed():
    a, b = kinds.derive_seeds(42, 100), kinds.derive_seeds(42, 100)
    assert a == b and len(set(a)) == 100 and kinds.derive_seeds(43, 100) != a
    assert kinds.derive_seeds(42, 10) == a[:10]  # flight i's seed does not depend on the count
    drawn = _validate("selftest_campaign", {"flights": 3})["seed"]  # no seed: drawn, stored
    assert isinstance(drawn, int) and 0 <= drawn < 2**63


@pytest.fixture
def fake_simulation(monkeypatch):
    """A stand-in ``simulation`` package with the interface of simulation/ on main."""
    from simulation.__main__ import _duration, _speed  # the CLI's own checks, kept

    pkg = types.ModuleType("simulation")
    pkg.__path__ = []
    run = types.ModuleType("simulation.run")
    cycle = types.ModuleType("simulation.cycle")
    campaign = types.ModuleType("simulation.campaign")
    cli = types.ModuleType("simulation.__main__")
    cli._speed, cli._duration = _speed, _duration

    class Event:
        def __init__(self, t_s, kind):
            self.t_s, self.kind = t_s, kind

        def as_dict(self):
            return {"t_s": self.t_s, "kind": self.kind}

    class Result:
        def __init__(self, wind_ms, seed):
            t = pd.Index(np.linspace(0, 1, 5), name="t_s")
            self.timeseries = pd.DataFrame({"altitude_m": wind_ms * t}, index=t)
            self.events = [Event(0.4, "liftoff")]
            self.outcome = types.SimpleNamespace(value="ok")
            self.metrics = {"liftoff_distance_m": 3.0 + wind_ms, "seed_echo": seed}

        def summary(self):
            return {**self.metrics, "outcome": "ok", "events": [e.as_dict() for e in self.events]}

    def run_takeoff(aircraft="heavy", wind_ms=0.0, duration_s=30.0, seed=None):
        if duration_s > 100:
            raise ValueError("duration_s=101 is not allowed: must be <= 100")
        return Result(wind_ms, seed or 0)

    def run_flight(aircraft, wind_ms, duration_s, seed=None, controller="chapter"):
        return Result(wind_ms, seed)

    def flight_row(aircraft, wind_ms, seed, controller):
        return {"outcome": "landed" if seed % 2 else "off_rails", "touchdown_x_m": seed % 7}

    def campaign_tasks(aircraft, winds_ms, flights, master_seed, controller="chapter",
                       disturbance="uniform", gust_period_s=2.0, design=None,
                       gust_amplitude=0.3, w20s_ms=(None,)):
        combos = [(a, float(w)) for a in aircraft for w in winds_ms]
        seeds = kinds.derive_seeds(master_seed, len(combos) * flights)
        return [types.SimpleNamespace(index=i, aircraft=a, wind_ms=w, seed=seeds[i],
                                      controller=controller)
                for i, (a, w) in enumerate(c for c in combos for _ in range(flights))]

    def run_campaign(tasks, workers=None, progress=None, should_cancel=None):
        rows = [{**vars(t), **flight_row(t.aircraft, t.wind_ms, t.seed, t.controller)}
                for t in tasks]
        return types.SimpleNamespace(flights=pd.DataFrame(rows), partial=False)

    def summarise(flights):
        return flights.groupby(["aircraft", "wind_ms"], sort=False).size().rename(
            "flights").reset_index()

    run.run_takeoff = run_takeoff
    cycle.run_flight, campaign.flight_row = run_flight, flight_row
    campaign.campaign_tasks, campaign.run_campaign = campaign_tasks, run_campaign
    campaign.summarise = summarise
    for name, mod in {"simulation": pkg, "simulation.run": run, "simulation.cycle": cycle,
                      "simulation.campaign": campaign, "simulation.__main__": cli}.items():
        monkeypatch.setitem(sys.modules, name, mod)
    # None in sys.modules makes the import fail: the fake has no Eq. (20.4) comparison
    monkeypatch.setitem(sys.modules, "simulation.analytic", None)
    saved = dict(kinds.KINDS)
    yield kinds.register_simulation_kinds()
    kinds.KINDS.clear()
    kinds.KINDS.update(saved)


def test_simulation_kinds_run_against_the_interface(fake_simulation):
    assert fake_simulation == ["takeoff", "flight", "campaign"]
    params = _validate("takeoff", {"aircraft": "light", "wind": 5, "seed": 3})
    out = kinds.get("takeoff").run_chunk(params, 0, lambda d: None, lambda: False)
    assert isinstance(out, ChunkOutput) and out.summary["outcome"] == "ok"
    assert out.summary["liftoff_distance_m"] == 8.0 and "events" not in out.summary
    assert list(out.tables["timeseries"].columns) == ["t_s", "altitude_m"]
    assert out.tables["events"]["kind"].tolist() == ["liftoff"]
    with pytest.raises(kinds.JobFailed, match="must be <= 100"):
        bad = _validate("takeoff", {"duration": 101, "seed": 1})
        kinds.get("takeoff").run_chunk(bad, 0, lambda d: None, lambda: False)
    flight = _validate("flight", {"wind": 2, "seed": 4, "controller": "scheduled"})
    assert kinds.get("flight").run_chunk(flight, 0, lambda d: None,
                                         lambda: False).summary["seed_echo"] == 4
    camp = _validate("campaign", {"aircraft": "heavy,light", "wind": [4, 8], "flights": 3,
                                  "seed": 9, "chunk_flights": 5})
    plan = kinds.get("campaign").plan(camp)
    assert plan == [[0, 5], [5, 10], [10, 12]]
    rows = pd.concat([kinds.get("campaign").run_chunk(camp, c, lambda d: None,
                                                      lambda: False).tables["flights"]
                      for c in plan], ignore_index=True)
    assert rows["index"].tolist() == list(range(12))
    assert rows["aircraft"].tolist() == ["heavy"] * 6 + ["light"] * 6
    summary = kinds.get("campaign").summarize(camp, [], lambda name: rows)
    assert summary["flights"] == 12 and len(summary["table_20_3"]) == 4


@pytest.mark.parametrize(("kind", "params", "field"), [
    ("takeoff", {"duration": 3601}, "duration"), ("takeoff", {"duration": 0}, "duration"),
    ("takeoff", {"aircraft": "medium"}, "aircraft"), ("takeoff", {"wind": -1}, "wind"),
    ("takeoff", {"seed": 1.5}, "seed"), ("takeoff", {"controller": "chapter"}, "controller"),
    ("flight", {"controller": "pid"}, "controller"), ("flight", {"rails": 1}, "rails"),
    ("campaign", {"aircraft": ["heavy", "big"]}, "aircraft"),
    ("campaign", {"flights": 501, "wind": [0, 2, 4, 6]}, "flights"),
    ("campaign", {"flights": 1000, "aircraft": "heavy,light", "wind": [0, 2]}, "flights")])
def test_simulation_params_name_the_field(fake_simulation, kind, params, field):
    with pytest.raises(JobParamsError) as err:
        _validate(kind, params)
    assert err.value.field == field


def test_campaign_numbers_do_not_depend_on_the_chunking(inline_service):
    base = {"flights": 9, "wind": [3, 6], "seed": 77, "sleep_ms": 0}
    tables = []
    for chunk_flights in (1, 4, 18):
        job = inline_service.submit("selftest_campaign", {**base, "chunk_flights": chunk_flights})
        tables.append(inline_service.result(job).tables["flights"])
    pd.testing.assert_frame_equal(tables[0], tables[1])
    pd.testing.assert_frame_equal(tables[0], tables[2])
