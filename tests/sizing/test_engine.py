"""The fused sizing kernel against the vectorised equations it replaced (issue 14).

The reference below is the former ``size``: every output by ``sizing.equations`` (numpy), the dm
fixed point by the former one-design Newton loop, here in plain Python floats (same IEEE
operations as the compiled loop).  The kernel does the same operations in the same order, so the
added mass and the feasibility agree exactly (the iteration is the same: no design changes
verdict) and every other output to 1e-12 relative (in practice to an ulp or two: numpy's and
numba's x**3 round differently).
"""

from __future__ import annotations

import math
from dataclasses import fields, replace

import numba
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sizing import SizingInputs, model, size
from sizing import equations as eq
from sizing.model import DM_DEPENDENT, OUTPUT_NAMES, WH_TO_J, solve_added_mass

RTOL = 1e-12
NAMES = tuple(f.name for f in fields(SizingInputs))
#: value ranges for the random designs: wide, and through the feasibility boundary (E_batt)
RANGES = {
    "wingspan_m": (0.3, 60.0), "aspect_ratio": (4.0, 25.0), "wing_loading_kg_m2": (1.0, 60.0),
    "lift_coefficient": (0.3, 2.0), "drag_coefficient": (0.02, 0.4), "climb_rate_ms": (0.2, 5.0),
    "propeller_efficiency": (0.2, 1.0), "rail_length_m": (1.0, 100.0),
    "target_height_m": (0.0, 500.0), "viscous_friction_kg_s": (0.0, 2.0),
    "battery_energy_density_Wh_kg": (1.0, 400.0), "motor_power_density_W_kg": (300.0, 1e4),
    "wind_speed_ms": (3.0, 25.0), "air_density_kg_m3": (0.5, 1.4), "gravity_ms2": (1.6, 25.0),
}


def _newton_one(m, k, two_q0, gg, cg, ia, ie, rtol=1e-9, max_iter=100):
    """The former compiled one-design Newton loop, verbatim in Python floats."""
    d = 0.0
    for it in range(max_iter + 1):
        M = m + d
        v = math.sqrt(two_q0 * M)
        thrust = M * (gg + cg / v)
        induced = math.sqrt(thrust * ia + 0.25 * v * v)
        power = thrust * (induced + 0.5 * v) * ie
        if it == 0:
            d = k * power
            continue
        resid = k * power - d
        if not math.isfinite(resid):
            break
        if abs(resid) <= rtol * max(d, 1e-300):
            return d, True
        d_thrust = gg + 0.5 * cg / v
        d_induced = (d_thrust * ia + 0.25 * two_q0) / (2.0 * induced)
        slope = k * (d_thrust * (induced + 0.5 * v) + thrust * (d_induced + 0.25 * v / M)) \
            * ie - 1.0
        if slope >= 0.0 or d > 1e6 * m:
            break
        d -= resid / slope
    return math.nan, False


def _reference_added_mass(mass, k, area, disc, lift, drag, climb, eff, rho, g):
    n = mass.shape[0]

    def per_design(a):
        return np.broadcast_to(np.asarray(a, dtype=float), (n,))

    args = (mass, k, 2.0 * per_design(g / (rho * area * lift)), g * drag / lift, g * climb,
            1.0 / (2.0 * rho * disc), 1.0 / eff)
    columns = [per_design(a) for a in args]
    solved = [_newton_one(*(float(col[i]) for col in columns)) for i in range(n)]
    return (np.array([s[0] for s in solved], dtype=float),
            np.array([s[1] for s in solved], dtype=bool))


def reference_size(inputs: SizingInputs, ground_power_form="expanded") -> dict:
    """The former ``sizing.model.size``: the equations of ``sizing.equations`` on arrays."""
    shape = inputs.shape
    n = int(np.prod(shape))
    x = {f.name: np.asarray(getattr(inputs, f.name), dtype=float) for f in fields(inputs)}

    def per_design(a):
        a = np.asarray(a, dtype=float)
        return a.item() if a.size == 1 else np.broadcast_to(a, shape).reshape(n)

    d, ar = x["wingspan_m"], x["aspect_ratio"]
    lift, drag = per_design(x["lift_coefficient"]), per_design(x["drag_coefficient"])
    rho, g = per_design(x["air_density_kg_m3"]), per_design(x["gravity_ms2"])
    climb, eff = per_design(x["climb_rate_ms"]), per_design(x["propeller_efficiency"])
    area = per_design(eq.wing_area(d, ar))
    chord = per_design(eq.chord(d, ar))
    disc = eq.propeller_disc_area(chord)
    mass = np.broadcast_to(eq.aircraft_mass(x["wing_loading_kg_m2"], eq.wing_area(d, ar)),
                           shape).reshape(n)
    k = per_design(eq.equipment_mass_per_watt(
        x["target_height_m"], x["climb_rate_ms"], x["battery_energy_density_Wh_kg"] * WH_TO_J,
        x["motor_power_density_W_kg"]))
    rail, friction = per_design(x["rail_length_m"]), per_design(x["viscous_friction_kg_s"])
    dm, feasible = _reference_added_mass(mass, k, area, disc, lift, drag, climb, eff, rho, g)
    total = mass + dm
    speed = eq.takeoff_speed(total, area, lift, rho, g)
    thrust = eq.climb_thrust(total, speed, lift, drag, climb, g)
    p_ob = eq.onboard_power(thrust, speed, disc, eff, rho)
    p_g = eq.ground_power(total, speed, area, drag, rail, friction, rho, form=ground_power_form)
    p_m = eq.mechanical_power(area, lift, drag, per_design(x["wind_speed_ms"]), rho)
    out = dict(
        wing_area_m2=area, chord_m=chord, mass_kg=mass, added_mass_kg=dm, total_mass_kg=total,
        takeoff_speed_ms=speed, takeoff_speed_no_dm_ms=eq.takeoff_speed(mass, area, lift, rho, g),
        ground_power_W=p_g, onboard_power_W=p_ob, thrust_N=thrust,
        ground_area_m2=eq.ground_area(rail, per_design(d)), mech_power_W=p_m,
        ground_power_frac=p_g / p_m, onboard_power_frac=p_ob / p_m, feasible=feasible,
    )
    return {name: np.broadcast_to(a, (n,)).reshape(shape) for name, a in out.items()}


def assert_matches_reference(inputs, form="expanded"):
    with np.errstate(all="ignore"):
        ref = reference_size(inputs, form)
    ours = size(inputs, form).as_dict()
    assert tuple(ours) == OUTPUT_NAMES
    for name in OUTPUT_NAMES:
        got, want = ours[name], ref[name]
        assert got.shape == inputs.shape == want.shape, name
        assert got.dtype == (np.bool_ if name == "feasible" else np.float64), name
        if name in ("feasible", "added_mass_kg"):  # the same iteration: the same numbers
            np.testing.assert_array_equal(got, want, err_msg=name)
        else:
            np.testing.assert_allclose(got, want, rtol=RTOL, atol=0, err_msg=name)
    infeasible = ~ours["feasible"]
    for name in DM_DEPENDENT:
        assert np.isnan(ours[name][infeasible]).all(), name
    return ours


@st.composite
def grids(draw):
    """Random designs: a broadcast shape of up to 3 axes, each input a scalar, a 0-d array or an
    array spanning some of the axes (with fewer leading axes, or size-1 ones), sometimes
    non-contiguous or of integer dtype."""
    shape = tuple(draw(st.lists(st.integers(1, 7), max_size=3)))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    values = {}
    for name in NAMES:
        lo, hi = RANGES[name]
        kind = draw(st.sampled_from(["default", "scalar", "0d", "array", "array", "strided"]))
        if kind == "default":
            continue
        if kind in ("scalar", "0d"):
            v = rng.uniform(lo, hi)
            values[name] = float(v) if kind == "scalar" else np.array(v)
            continue
        lead = draw(st.integers(0, len(shape)))
        sub = tuple(s if draw(st.booleans()) else 1 for s in shape[lead:])
        a = rng.uniform(lo, hi, size=sub)
        if kind == "strided" and a.ndim:
            a = np.repeat(a, 2, axis=-1)[..., ::2]  # a non-contiguous view
        values[name] = a
    if draw(st.booleans()):  # weightless equipment: dm = 0 (the single-pass formulas)
        values["battery_energy_density_Wh_kg"] = math.inf
        values["motor_power_density_W_kg"] = draw(st.sampled_from([math.inf, 2800.0]))
    return SizingInputs(**values)


@settings(max_examples=150, deadline=None)
@given(inputs=grids(), form=st.sampled_from(["expanded", "factored"]))
def test_random_grids_match_the_vectorised_equations(inputs, form):
    assert_matches_reference(inputs, form)


@pytest.mark.parametrize("form", ["expanded", "factored"])
def test_a_single_design_is_0d(form):
    inputs = SizingInputs()
    ours = assert_matches_reference(inputs, form)
    assert all(np.ndim(v) == 0 for v in ours.values())
    assert ours["feasible"].item() is True


@pytest.mark.parametrize("form", ["expanded", "factored"])
def test_a_grid_through_the_feasibility_boundary(form):
    # battery densities x wing loading x wingspan, many designs on each side of the boundary
    densities = np.linspace(1.0, 12.0, 89)[:, None, None]
    inputs = replace(SizingInputs(), battery_energy_density_Wh_kg=densities,
                     wing_loading_kg_m2=np.linspace(2.0, 40.0, 9)[None, :, None],
                     wingspan_m=np.array([1.0, 4.0, 12.0, 30.0]))
    ours = assert_matches_reference(inputs, form)
    assert 0.1 < ours["feasible"].mean() < 0.9


def test_scalar_and_array_inputs_give_the_same_designs():
    spans = np.linspace(1.0, 30.0, 11)
    grid = size(replace(SizingInputs(), wingspan_m=spans[:, None],
                        wing_loading_kg_m2=np.array([5.0, 15.0])))
    for i, d in enumerate(spans):
        for j, wl in enumerate([5.0, 15.0]):
            one = size(SizingInputs(wingspan_m=d, wing_loading_kg_m2=wl))
            for name in OUTPUT_NAMES:
                np.testing.assert_array_equal(getattr(one, name), getattr(grid, name)[i, j])
    # every input as a full array gives what the shared scalars give
    full = {n: np.full((11, 2), float(np.asarray(getattr(SizingInputs(), n)))) for n in NAMES}
    full["wingspan_m"] = np.repeat(spans[:, None], 2, axis=1)
    full["wing_loading_kg_m2"] = np.tile([5.0, 15.0], (11, 1))
    arrays = size(SizingInputs(**full))
    for name in OUTPUT_NAMES:
        np.testing.assert_array_equal(getattr(arrays, name), getattr(grid, name))


def test_the_parallel_kernel_gives_the_serial_numbers(monkeypatch):
    inputs = replace(SizingInputs(), wingspan_m=np.linspace(1.0, 30.0, 300)[:, None],
                     battery_energy_density_Wh_kg=np.linspace(2.0, 200.0, 201))
    serial = size(inputs)
    assert not serial.feasible.all() and serial.feasible.any()
    monkeypatch.setattr(model, "PARALLEL_MIN_DESIGNS", 1)
    monkeypatch.setattr(model, "BLOCKS_PER_THREAD", 7)  # blocks that end mid-row and mid-block
    calls = []
    original = model._size_parallel
    monkeypatch.setattr(model, "_size_parallel", lambda *a: calls.append(1) or original(*a))
    parallel = size(inputs)
    assert calls == ([1] if numba.get_num_threads() > 1 else [])
    for name in OUTPUT_NAMES:
        np.testing.assert_array_equal(getattr(parallel, name), getattr(serial, name))


@pytest.mark.parametrize("with_last_axis_only, ncol", [(False, 20), (True, 5)])
def test_layout_reads_each_input_in_place(with_last_axis_only, ncol):
    shape = (3, 4, 5)
    values = [np.arange(3.0)[:, None, None],      # the leading axis only
              np.arange(20.0).reshape(4, 5),      # the two trailing axes, fewer dims
              np.array(7.0)]                      # 0-d
    if with_last_axis_only:  # the trailing block shrinks to the last axis
        values.append(np.arange(5.0))
    bufs, got_ncol, rows, cols = model._layout(values, shape)
    assert got_ncol == ncol and rows.shape == (len(values), 60 // ncol)
    assert [buf.size for buf in bufs] == [v.size for v in values]  # nothing broadcast
    for j, (value, buf) in enumerate(zip(values, bufs, strict=True)):
        full = np.broadcast_to(value, shape).reshape(60 // ncol, ncol)
        got = buf[rows[j][:, None] + np.arange(ncol)[None, :] * cols[j]]
        np.testing.assert_array_equal(got, full)


def test_solve_added_mass_is_the_former_loop():
    rng = np.random.default_rng(3)
    n = 500
    mass, area = rng.uniform(1.0, 500.0, n), rng.uniform(0.5, 60.0, n)
    k = rng.uniform(1e-5, 3e-3, n)  # through the feasibility boundary
    disc = rng.uniform(0.01, 2.0, n)
    args = (mass, k, area, disc, 1.0, 0.1, rng.uniform(0.5, 3.0, n), 0.7, 1.2, 9.81)
    dm, feasible = solve_added_mass(*args)
    ref_dm, ref_feasible = _reference_added_mass(*args)
    assert feasible.any() and not feasible.all()
    np.testing.assert_array_equal(feasible, ref_feasible)
    np.testing.assert_array_equal(dm, ref_dm)


def test_a_shared_coefficient_that_overflows_raises_as_before():
    with pytest.raises(OverflowError):
        size(SizingInputs(drag_coefficient=1e300))
    with pytest.raises(OverflowError):
        size(SizingInputs(lift_coefficient=1e200, wingspan_m=np.array([1.0, 2.0])))
