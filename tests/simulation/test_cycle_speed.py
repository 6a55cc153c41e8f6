"""The cheap 25 Hz high level gives the same flights, step for step.

The cycle's per-tick work calls compiled helpers (:func:`simulation.plant.hybrid.measure`,
:func:`simulation.control.schedule.interpolate_gain` and ``position_trim``) where it called
the small kernels and numpy one by one. Each helper is checked bitwise against the plain
computation it replaces on random inputs, and whole cycles are flown twice, once with the
helpers compiled and once with their plain-Python bodies (``py_func``, every call of it the
separate compiled pieces and numpy arithmetic of the reference), and must agree in every
logged row, event, outcome and metric.
"""

from __future__ import annotations

import math
from bisect import bisect_right

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from simulation.control import schedule as S
from simulation.cycle import run_flight
from simulation.plant import hybrid as H
from simulation.plant.wind import UniformHoldDisturbance, WindField, wind_at

finite = st.floats(-50.0, 50.0, allow_nan=False, allow_infinity=False)
angle = st.floats(-3.5, 3.5, allow_nan=False, allow_infinity=False)


def _same(a, b) -> bool:
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list | tuple):
        return len(a) == len(b) and all(_same(u, v) for u, v in zip(a, b, strict=True))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a):
        return math.isnan(b)
    return a == b


@pytest.fixture(scope="module")
def wind_table():
    wind = WindField(speed_ms=4.0, disturbance=UniformHoldDisturbance())
    return wind.table(60.0, np.random.default_rng(3))


@settings(max_examples=300, deadline=None)
@given(state=st.lists(finite, min_size=6, max_size=6), att=st.lists(angle, min_size=3,
                                                                    max_size=3),
       t=st.floats(-1.0, 62.0, allow_nan=False))
def test_measure_is_the_wind_and_velocities_it_replaces(state, att, t, wind_table):
    x = np.zeros(H.NX)
    x[H.X_U:H.X_W + 1] = state[:3]
    x[H.X_PX:H.X_PZ + 1] = state[3:]
    x[H.X_PHI:H.X_PSI + 1] = att
    wt, ww = wind_table
    wind = wind_at(t, wt, ww)
    expected = (*wind, *H.air_velocity_body(x, *wind), *H.ground_velocity(x))
    assert H.measure(x, t, wt, ww) == expected


def _gain_reference(speeds, gains, v):
    """The schedule's interpolation as it was: weights on a tuple, then numpy on the slices."""
    s_ = tuple(float(a) for a in speeds)
    s = min(max(float(v), s_[0]), s_[-1])
    k = min(max(bisect_right(s_, s) - 1, 0), len(s_) - 2)
    a = (s - s_[k]) / (s_[k + 1] - s_[k])
    out = np.empty(gains.shape[1:])
    np.multiply(gains[k], 1.0 - a, out=out)
    out += a * gains[k + 1]
    return out, (1.0 - a) * gains[k] + a * gains[k + 1]


@settings(max_examples=300, deadline=None)
@given(n=st.integers(2, 8), seed=st.integers(0, 2**32 - 1),
       v=st.floats(-5.0, 60.0, allow_nan=False))
def test_interpolated_gains_are_bitwise_those_of_numpy(n, seed, v):
    rng = np.random.default_rng(seed)
    speeds = np.cumsum(rng.uniform(0.5, 5.0, n)) + 5.0
    gains = rng.normal(size=(n, 4, 9)) * 10.0 ** rng.uniform(-3, 3, size=(n, 4, 9))
    into, fresh = _gain_reference(speeds, gains, v)
    out = S.interpolate_gain(speeds, gains, v, np.empty((4, 9)))
    assert out.tobytes() == into.tobytes() == fresh.tobytes()
    assert S.interpolate_gain.py_func(speeds, gains, v, np.empty((4, 9))).tobytes() == \
        out.tobytes()

    pos = rng.normal(size=(n, 4, 2))
    utrim0 = rng.normal(size=4)
    y, yi = rng.normal(), rng.normal()
    _, kpos = _gain_reference(speeds, pos, v)
    expected = utrim0 - kpos[:, 0] * y - kpos[:, 1] * yi
    got = S.position_trim(speeds, pos, v, utrim0, y, yi, np.empty(4))
    assert got.tobytes() == expected.tobytes()


@pytest.fixture
def plain_helpers(monkeypatch):
    """The per-tick helpers as plain Python (their ``py_func``) for one flight."""
    def use():
        monkeypatch.setattr(H, "measure", H.measure.py_func)
        monkeypatch.setattr(S, "interpolate_gain", S.interpolate_gain.py_func)
        monkeypatch.setattr(S, "position_trim", S.position_trim.py_func)
    return use


def _flight(**kw):
    res = run_flight(**kw)
    return res.timeseries, [(e.t_s, e.kind, e.data) for e in res.events], res.outcome, \
        res.metrics, res.invariants, res.settings["phases"]


@pytest.mark.parametrize("kw", [
    dict(aircraft="heavy", wind_ms=4.0, seed=0, controller="scheduled+go-around"),
    dict(aircraft="light", wind_ms=6.0, seed=2, controller="chapter", disturbance="dryden"),
], ids=["heavy-best-uniform", "light-chapter-dryden"])
def test_cycle_is_identical_with_the_plain_helpers(kw, plain_helpers):
    fast = _flight(**kw)
    plain_helpers()
    plain = _flight(**kw)
    ts_fast, ts_plain = fast[0], plain[0]
    assert ts_fast.columns.equals(ts_plain.columns)
    assert ts_fast.index.values.tobytes() == ts_plain.index.values.tobytes()
    for col in ts_fast.columns:
        assert ts_fast[col].equals(ts_plain[col]), col
    for got, want in zip(fast[1:], plain[1:], strict=True):
        assert _same(got, want)


def test_rows_are_labelled_with_the_phase_they_were_flown_in():
    """The rows' phases are filled in per phase (not per kernel call): each row carries the
    last transition at or before its time."""
    res = run_flight("heavy", 4.0, 0, "scheduled+go-around")
    history = [(t, to) for t, _, to, _ in res.settings["phases"] if to != "done"]
    times = np.array([t for t, _ in history])
    names = ["on_slide"] + [to for _, to in history]
    want = [names[k] for k in np.searchsorted(times, res.timeseries.index.values,
                                              side="right")]
    assert list(res.timeseries["phase"].astype(str)) == want
    assert {"climb", "pattern", "approach", "final", "touchdown"} <= set(want)
