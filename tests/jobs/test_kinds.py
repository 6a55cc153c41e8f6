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
    monkeypatch.setattr(kinds, "SWEEP_CHUNK_DESIGNS", 70)
    monkeypatch.setattr(kinds, "SWEEP_BLOCK_DESIGNS", 30)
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
    monkeypatch.setattr(kinds, "SWEEP_BLOCK_DESIGNS", 10)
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
    """A stand-in ``simulation`` package with the interface of issues 3 and 4."""
    pkg = types.ModuleType("simulation")
    pkg.__path__ = []
    run = types.ModuleType("simulation.run")
    campaign = types.ModuleType("simulation.campaign")

    class Result:
        def __init__(self, wind_ms, seed):
            t = np.linspace(0, 1, 5)
            self.timeseries = pd.DataFrame({"t_s": t, "height_m": wind_ms * t})
            self.events = [{"t_s": 0.4, "event": "lift_off"}]
            self.outcome = "landed" if seed % 2 else "crashed"
            self.metrics = {"liftoff_distance_m": 3.0 + wind_ms, "seed_echo": seed}

    def run_takeoff(aircraft, wind_ms, duration_s, seed=0):
        if wind_ms > 25:
            raise ValueError("wind_ms=26 is not allowed: must be <= 25")
        return Result(wind_ms, seed)

    def run_flight(aircraft, wind_ms, duration_s, seed=0, controller=None):
        return Result(wind_ms, seed)

    run.run_takeoff, run.run_flight = run_takeoff, run_flight
    for name, mod in {"simulation": pkg, "simulation.run": run,
                      "simulation.campaign": campaign}.items():
        monkeypatch.setitem(sys.modules, name, mod)
    saved = dict(kinds.KINDS)
    yield kinds.register_simulation_kinds(force=True)
    kinds.KINDS.clear()
    kinds.KINDS.update(saved)


def test_simulation_kinds_run_against_the_interface(fake_simulation):
    assert fake_simulation == ["takeoff", "flight", "campaign"]
    params = _validate("takeoff", {"aircraft": "light", "wind": 5, "seed": 3})
    out = kinds.get("takeoff").run_chunk(params, 0, lambda d: None, lambda: False)
    assert isinstance(out, ChunkOutput) and out.summary["outcome"] == "landed"
    assert out.summary["liftoff_distance_m"] == 8.0 and len(out.tables["timeseries"]) == 5
    assert out.tables["events"]["event"].tolist() == ["lift_off"]
    with pytest.raises(kinds.JobFailed, match="must be <= 25"):
        bad = _validate("takeoff", {"wind": 26, "seed": 1})
        kinds.get("takeoff").run_chunk(bad, 0, lambda d: None, lambda: False)
    camp = _validate("campaign", {"aircraft": "heavy", "wind": "4,8", "flights": 3, "seed": 9,
                                  "chunk_flights": 2})
    plan = kinds.get("campaign").plan(camp)
    assert plan == [[0, 2], [2, 4], [4, 6]]
    rows = pd.concat([kinds.get("campaign").run_chunk(camp, c, lambda d: None,
                                                      lambda: False).tables["flights"]
                      for c in plan], ignore_index=True)
    assert rows["wind_ms"].tolist() == [4, 4, 4, 8, 8, 8]
    assert rows["seed_echo"].tolist() == kinds.derive_seeds(9, 6)


@pytest.mark.parametrize(("params", "field"), [
    ({"duration": 3601}, "duration"), ({"duration": 0}, "duration"),
    ({"aircraft": "medium"}, "aircraft"), ({"wind": -1}, "wind"), ({"seed": 1.5}, "seed"),
    ({"controller": 3}, "controller"), ({"rails": 1}, "rails")])
def test_simulation_params_name_the_field(fake_simulation, params, field):
    with pytest.raises(JobParamsError) as err:
        _validate("takeoff", params)
    assert err.value.field == field


def test_campaign_numbers_do_not_depend_on_the_chunking(inline_service):
    base = {"flights": 9, "wind": [3, 6], "seed": 77, "sleep_ms": 0}
    tables = []
    for chunk_flights in (1, 4, 18):
        job = inline_service.submit("selftest_campaign", {**base, "chunk_flights": chunk_flights})
        tables.append(inline_service.result(job).tables["flights"])
    pd.testing.assert_frame_equal(tables[0], tables[1])
    pd.testing.assert_frame_equal(tables[0], tables[2])
