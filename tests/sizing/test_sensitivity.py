"""Sobol' indices of the sizing: the estimators against closed forms (Ishigami, a linear model),
SALib's own analysis of the same sample, and a brute-force variance decomposition of a sizing
output; infeasible and constant outputs; the distributions; Table 20.1's bands."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from SALib.analyze import sobol as salib_sobol

from sizing import SizingInputError, SizingInputs, size
from sizing.sensitivity import (
    DEFAULT_UNCERTAIN,
    Uncertain,
    designs_at,
    printed_resolution,
    sample,
    sensitivity_map,
    sizing_sensitivity,
    sobol_indices,
    table201_bands,
    uncertainty_bands,
)


def _indices(f, dims, rows, seed=3, second_order=True):
    s = sample(dims, rows, seed, second_order)
    fA, fB = f(s.A), f(s.B)
    fAB = np.stack([f(s.AB[i]) for i in range(dims)])
    fBA = np.stack([f(s.BA[i]) for i in range(dims)]) if second_order else None
    return sobol_indices("y", [f"x{i}" for i in range(dims)], fA, fB, fAB, fBA, seed=seed)


def _ishigami(u, a=7.0, b=0.1):
    x = -math.pi + 2 * math.pi * u
    return np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0])


def test_ishigami_indices_match_the_closed_form():
    a, b, pi = 7.0, 0.1, math.pi
    v1 = 0.5 * (1 + b * pi ** 4 / 5) ** 2
    v2 = a ** 2 / 8
    v13 = b ** 2 * pi ** 8 * (1 / 18 - 1 / 50)
    var = v1 + v2 + v13
    exact_s1 = np.array([v1, v2, 0.0]) / var
    exact_st = np.array([v1 + v13, v2, v13]) / var
    r = _indices(_ishigami, 3, 2 ** 14)
    for est, conf, exact in ((r.S1, r.S1_conf, exact_s1), (r.ST, r.ST_conf, exact_st)):
        assert np.all(np.abs(est - exact) <= 3 * conf + 0.005), (est, conf, exact)
    assert abs(r.S2[0, 2] - v13 / var) <= 3 * r.S2_conf[0, 2] + 0.01
    assert abs(r.S2[0, 1]) <= 3 * r.S2_conf[0, 1] + 0.01


def test_linear_model_indices_are_the_variance_shares():
    coef = np.array([1.0, 2.0, 0.5, 3.0])
    r = _indices(lambda u: u @ coef, 4, 2 ** 13)
    share = coef ** 2 / np.sum(coef ** 2)           # uniform inputs: equal variances
    assert np.allclose(r.S1, share, atol=3 * r.S1_conf.max() + 0.003)
    assert np.allclose(r.ST, share, atol=3 * r.ST_conf.max() + 0.003)
    upper = np.triu_indices(4, 1)
    assert np.all(np.abs(r.S2[upper]) <= 3 * r.S2_conf[upper] + 0.005)


def test_same_indices_as_salib_on_the_same_sample():
    design = SizingInputs(wingspan_m=5.0, viscous_friction_kg_s=0.1)
    res = sizing_sensitivity(design, DEFAULT_UNCERTAIN, rows=1024, seed=5)
    s = sample(len(DEFAULT_UNCERTAIN), 1024, 5, True)
    values = size(designs_at(design, DEFAULT_UNCERTAIN, s.stacked())).as_dict()
    problem = {"num_vars": len(DEFAULT_UNCERTAIN), "bounds": [[0, 1]] * len(DEFAULT_UNCERTAIN),
               "names": [u.name for u in DEFAULT_UNCERTAIN]}
    for output in ("ground_power_W", "onboard_power_W", "added_mass_kg"):
        theirs = salib_sobol.analyze(problem, values[output].reshape(-1), seed=1)
        ours = res.results[output]
        np.testing.assert_allclose(ours.S1, theirs["S1"], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(ours.ST, theirs["ST"], rtol=1e-9, atol=1e-12)
        upper = np.triu_indices(len(DEFAULT_UNCERTAIN), 1)
        np.testing.assert_allclose(ours.S2[upper], theirs["S2"][upper], rtol=1e-6, atol=1e-9)
        # the intervals come from other bootstrap draws: the same size, not the same numbers
        big = theirs["ST_conf"] > 1e-3
        assert np.all(np.abs(np.log(ours.ST_conf[big] / theirs["ST_conf"][big])) < math.log(2))


def test_indices_match_a_brute_force_variance_decomposition():
    """P_ob of Table 20.1's 10 m wing over C_D,eq and the propeller efficiency on a 60 x 60
    Gauss-Legendre grid: V, Var(E[f | x_i]) and E[Var(f | x_~i)] by quadrature."""
    cd, eta = Uncertain("drag_coefficient", 0.07, 0.13), Uncertain("propeller_efficiency", 0.5, 0.8)
    nodes, weights = np.polynomial.legendre.leggauss(60)
    u, w = 0.5 * (nodes + 1.0), 0.5 * weights
    U1, U2 = np.meshgrid(u, u, indexing="ij")
    grid = np.stack([U1.reshape(-1), U2.reshape(-1)], axis=-1)
    f = size(designs_at(SizingInputs(), (cd, eta), grid)).onboard_power_W.reshape(60, 60)
    W = np.outer(w, w)
    mean = np.sum(W * f)
    var = np.sum(W * (f - mean) ** 2)
    cond1, cond2 = f @ w, w @ f                        # E[f | x1], E[f | x2]
    s1 = np.array([np.sum(w * (cond1 - mean) ** 2), np.sum(w * (cond2 - mean) ** 2)]) / var
    # ST_i = E[Var(f | x_~i)] / V: the spread left when every other input is held
    st = np.array([np.sum(W * (f - cond2[None, :]) ** 2),
                   np.sum(W * (f - cond1[:, None]) ** 2)]) / var
    res = sizing_sensitivity(SizingInputs(), (cd, eta), rows=2 ** 13, seed=11,
                             outputs=("onboard_power_W",)).results["onboard_power_W"]
    assert np.all(np.abs(res.S1 - s1) <= 3 * res.S1_conf + 0.003), (res.S1, s1)
    assert np.all(np.abs(res.ST - st) <= 3 * res.ST_conf + 0.003), (res.ST, st)
    assert s1.sum() < st.sum()          # an interaction (P_ob ~ C_D / eta) exists


def test_infeasible_samples_are_counted_and_the_indices_use_whole_feasible_rows():
    heavy = SizingInputs(wingspan_m=1.6, wing_loading_kg_m2=25.0, viscous_friction_kg_s=0.1)
    motor = Uncertain("motor_power_density_W_kg", 100.0, 3000.0)
    battery = Uncertain("battery_energy_density_Wh_kg", 20.0, 250.0)
    res = sizing_sensitivity(heavy, (motor, battery), rows=1024, seed=2)
    s = sample(2, 1024, 2, True)
    feasible = size(designs_at(heavy, (motor, battery), s.stacked())).feasible.reshape(1024, 6)
    assert res.infeasible_share == pytest.approx(1.0 - feasible.mean())
    assert 0.0 < res.infeasible_share < 1.0
    pg = res.results["ground_power_W"]
    assert pg.rows_used == int(feasible.all(axis=1).sum()) < pg.rows_total == 1024
    assert np.all(np.isfinite(pg.ST))
    # which input makes designs infeasible: the feasibility share has indices of its own
    assert "feasible" in res.results
    assert res.results["feasible"].ST.sum() > 0
    assert res.bands["feasible_designs"].iloc[0] < 2048


def test_an_output_no_varied_input_moves_is_constant_not_nan():
    res = sizing_sensitivity(SizingInputs(), DEFAULT_UNCERTAIN[:2], rows=256)
    area = res.results["ground_area_m2"]
    assert area.constant and np.all(area.ST == 0) and np.all(area.S1 == 0)
    assert not res.results["ground_power_W"].constant


@pytest.mark.parametrize("bad, fragment", [
    (Uncertain("drag_coefficient", 0.2, 0.1), "reversed"),
    (Uncertain("propeller_efficiency", 0.5, 1.2), "allowed values"),
    (Uncertain("propeller_efficiency", 0.5, 1.2, "normal"), "allowed values"),
    (Uncertain("drag_coefficient", 0.05, 0.1, "lognormal"), "distribution"),
    (Uncertain("no_such_input", 1.0, 2.0), "one of"),
])
def test_a_bad_uncertain_input_is_refused_naming_it(bad, fragment):
    with pytest.raises(SizingInputError, match=fragment) as err:
        sizing_sensitivity(SizingInputs(), (bad,), rows=64)
    assert err.value.name == bad.name


def test_the_distributions_are_what_they_say():
    u = (np.arange(20000) + 0.5) / 20000
    tri = Uncertain("drag_coefficient", 0.07, 0.13, "triangular").values(u, 0.1)
    assert np.mean(tri) == pytest.approx((0.07 + 0.13 + 0.1) / 3, rel=1e-3)
    assert tri.min() >= 0.07 and tri.max() <= 0.13
    normal = Uncertain("propeller_efficiency", 0.5, 0.8, "normal").values(u, 0.7)
    assert np.mean(normal) == pytest.approx(0.65, abs=1e-3)
    assert np.mean((normal > 0.5) & (normal < 0.8)) == pytest.approx(0.9545, abs=2e-3)
    wide = Uncertain("propeller_efficiency", 0.6, 1.0, "normal").values(u, 0.7)
    assert wide.max() <= 1.0          # truncated to the allowed (0, 1]


def test_table201_bands_say_whether_the_printed_value_is_inside():
    frame = table201_bands(draws=1024)
    assert set(frame["aircraft"]) == {"Aircraft 1", "Aircraft 2", "Aircraft 3"}
    for row in frame.itertuples():
        assert row.p5 <= row.p50 <= row.p95
        if row.chapter is None or (isinstance(row.chapter, float) and math.isnan(row.chapter)):
            assert row.chapter_inside_band is None
            continue
        half = 0.5 * row.printed_resolution
        assert row.chapter_inside_band == (row.p5 - half <= row.chapter <= row.p95 + half)
    assert printed_resolution("ground_power_W", 8e3) == pytest.approx(1e3)
    assert printed_resolution("takeoff_speed_no_dm_ms", 15.7) == pytest.approx(0.1)


def test_bands_come_from_the_distributions():
    one = Uncertain("drag_coefficient", 0.07, 0.13)
    bands = uncertainty_bands(SizingInputs(), (one,), draws=2048, outputs=("onboard_power_W",))
    lo = float(size(replace(SizingInputs(), drag_coefficient=0.07 + 0.05 * 0.06))
               .onboard_power_W)
    hi = float(size(replace(SizingInputs(), drag_coefficient=0.07 + 0.95 * 0.06))
               .onboard_power_W)
    # P_ob grows with C_D: its quantiles are P_ob at C_D's quantiles
    assert bands["p5"].iloc[0] == pytest.approx(lo, rel=2e-3)
    assert bands["p95"].iloc[0] == pytest.approx(hi, rel=2e-3)


def test_a_map_cell_has_the_indices_of_that_design():
    axes = {"wing_loading_kg_m2": [5.0, 20.0], "wingspan_m": [2.0, 10.0]}
    frame = sensitivity_map(SizingInputs(), axes, "ground_power_W", rows=256, seed=4)
    assert len(frame) == 4
    cell = frame[(frame.wing_loading_kg_m2 == 20.0) & (frame.wingspan_m == 2.0)].iloc[0]
    one = sizing_sensitivity(SizingInputs(wing_loading_kg_m2=20.0, wingspan_m=2.0), rows=256,
                             seed=4, second_order=False).results["ground_power_W"]
    for name, st in zip(one.inputs, one.ST, strict=True):
        assert cell[f"ST_{name}"] == pytest.approx(st, rel=1e-9)
    assert cell["dominant"] == one.inputs[int(np.argmax(one.ST))]
