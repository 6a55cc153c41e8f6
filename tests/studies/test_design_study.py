"""The statistics of a design study: the Wilson interval, the sequential rule, the grid."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from studies.design_study import (
    budget_checks,
    design_seeds,
    grid_designs,
    recommend,
    replay_sequential,
    rounds,
    sequential_verdict,
    wilson_interval,
)


def _wilson_closed_form(k: int, n: int, z: float) -> tuple[float, float]:
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return centre - half, centre + half


@given(st.integers(1, 400).flatmap(lambda n: st.tuples(st.integers(0, n), st.just(n))))
@settings(max_examples=60, deadline=None)
def test_wilson_interval_is_the_closed_form(kn):
    k, n = kn
    lo, hi = wilson_interval(k, n, 0.95)
    want_lo, want_hi = _wilson_closed_form(k, n, 1.959963984540054)
    assert lo == pytest.approx(max(0.0, want_lo), abs=1e-9)
    assert hi == pytest.approx(min(1.0, want_hi), abs=1e-9)
    assert lo <= k / n <= hi


def test_wilson_interval_of_no_flight_is_nan():
    assert all(math.isnan(v) for v in wilson_interval(0, 0))


@given(st.integers(1, 200), st.floats(0.5, 0.999), st.data())
@settings(max_examples=200, deadline=None)
def test_a_certain_verdict_is_the_full_campaigns(full, threshold, data):
    """Rules 1, 2 and 4 decide exactly as the full campaign would, whatever the flights left."""
    flown = data.draw(st.integers(1, full))
    landed = data.draw(st.integers(0, flown))
    verdict, rule = sequential_verdict(landed, flown, full, threshold)
    # the remaining flights all landed, and all failed: the extremes of the full campaign
    best = (landed + full - flown) >= threshold * full - 1e-9
    worst = landed >= threshold * full - 1e-9
    if rule == "curtailed":
        assert (verdict == "fails" and not best) or (verdict == "meets" and worst)
    if rule == "full campaign":
        assert flown == full and verdict == ("meets" if worst else "fails")
    if verdict is None:
        assert flown < full and best and not worst


def _beta_binomial_cdf(k: int, n: int, a: float, b: float) -> float:
    """The beta-binomial CDF from its definition (Beta functions by lgamma)."""
    def lbeta(x, y):
        return math.lgamma(x) + math.lgamma(y) - math.lgamma(x + y)
    return sum(math.exp(math.lgamma(n + 1) - math.lgamma(j + 1) - math.lgamma(n - j + 1)
                        + lbeta(j + a, n - j + b) - lbeta(a, b)) for j in range(k + 1))


@given(st.integers(2, 150).flatmap(lambda n: st.tuples(st.just(n), st.integers(1, n - 1))),
       st.floats(0.8, 0.999), st.data())
@settings(max_examples=80, deadline=None)
def test_the_predicted_probability_is_the_beta_binomials(nn, threshold, data):
    from studies.design_study import full_campaign_meets_probability

    full, flown = nn
    failures = data.draw(st.integers(0, flown))
    allowed = math.floor((1 - threshold) * full + 1e-9)
    p = full_campaign_meets_probability(failures, flown, full, threshold)
    if failures > allowed:
        assert p == 0.0
    elif failures + full - flown <= allowed:
        assert p == 1.0
    else:
        want = _beta_binomial_cdf(allowed - failures, full - flown, failures + 0.5,
                                  flown - failures + 0.5)
        assert p == pytest.approx(want, rel=1e-9, abs=1e-12)
    # more failures so far never make the full campaign likelier to meet the threshold
    if failures < flown:
        assert full_campaign_meets_probability(failures + 1, flown, full, threshold) <= p + 1e-12


def test_the_rule_on_the_reference_campaign():
    # 100 flights (4 winds x 25), threshold 98 %: at most 2 failures
    assert sequential_verdict(20, 20, 100, 0.98) == (None, "")            # P_meet 0.74
    assert sequential_verdict(40, 40, 100, 0.98) == (None, "")            # 0.91
    assert sequential_verdict(60, 60, 100, 0.98) == ("meets", "predicted")  # 0.977
    assert sequential_verdict(18, 20, 100, 0.98) == ("fails", "predicted")  # 0.017
    assert sequential_verdict(19, 20, 100, 0.98) == (None, "")
    assert sequential_verdict(17, 20, 100, 0.98) == ("fails", "curtailed")
    assert sequential_verdict(98, 100, 100, 0.98) == ("meets", "full campaign")
    assert sequential_verdict(97, 100, 100, 0.98) == ("fails", "curtailed")
    # a low threshold that the remaining flights can no longer miss
    assert sequential_verdict(20, 20, 40, 0.5) == ("meets", "curtailed")


def test_rounds_cover_the_campaign_once():
    assert rounds(25, 5) == [(0, 5), (5, 10), (10, 15), (15, 20), (20, 25)]
    assert rounds(7, 3) == [(0, 3), (3, 6), (6, 7)]


def test_seeds_depend_only_on_the_design_and_the_flight():
    a = design_seeds(7, 3, 4, 25)
    assert a.shape == (4, 25) and len(set(a.ravel())) == 100
    assert np.array_equal(a, design_seeds(7, 3, 4, 25))
    assert np.array_equal(a[:, :10], design_seeds(7, 3, 4, 10))  # a prefix of a longer one
    assert not set(a.ravel()) & set(design_seeds(7, 4, 4, 25).ravel())
    assert not set(a.ravel()) & set(design_seeds(8, 3, 4, 25).ravel())


def test_grid_designs_are_the_sizing_sweeps_rows():
    from sizing import SizingInputs, size

    frame = grid_designs({"wing_loading": np.array([4.0, 10.0]),
                          "wingspan": np.array([2.0, 5.0, 8.0])}, {"rail_length": 10.0})
    assert len(frame) == 6 and list(frame["design_index"]) == list(range(6))
    # first axis slowest
    assert list(frame["wing_loading_kg_m2"]) == [4, 4, 4, 10, 10, 10]
    assert list(frame["wingspan_m"]) == [2, 5, 8] * 2
    one = size(SizingInputs(wing_loading_kg_m2=10.0, wingspan_m=5.0, rail_length_m=10.0))
    assert frame["ground_power_W"].iat[4] == pytest.approx(float(one.ground_power_W))
    assert frame["inputs"].iat[4] == {"rail_length": 10.0, "wing_loading": 10.0,
                                      "wingspan": 5.0}


def test_budgets_and_the_recommended_design():
    table = pd.DataFrame({"design_index": [0, 1, 2, 3], "feasible": [True] * 4,
                          "ground_power_W": [500.0, 300.0, 200.0, 100.0],
                          "onboard_power_W": [50.0, 50.0, 900.0, 50.0],
                          "ground_area_m2": [10.0, 20.0, 30.0, 40.0],
                          "added_mass_kg": [1.0] * 4,
                          "landed_share": [1.0, 1.0, 1.0, 0.5]})
    checked = budget_checks(table, {"max_onboard_power": 100.0, "max_ground_power": None})
    assert list(checked["meets_budgets"]) == [True, True, False, True]
    assert list(checked["limited_by"]) == ["", "", "P_ob", ""]
    checked["in_region"] = checked["meets_budgets"] & (checked["landed_share"] >= 0.98)
    assert recommend(checked, "ground_power") == 1  # 2 breaks P_ob, 3 does not land
    assert recommend(checked, "ground_area") == 0
    checked["in_region"] = False
    assert recommend(checked) is None


def test_replay_gives_the_flights_the_rule_saves():
    rng = np.random.default_rng(3)
    rows = []
    for d, p in enumerate([1.0, 0.0, 0.9]):
        for w in range(4):
            for j in range(25):
                rows.append({"design_index": d, "wind_index": w, "flight": j,
                             "outcome": "landed" if rng.random() < p else "crash"})
    replay = replay_sequential(pd.DataFrame(rows), [0, 2, 4, 6], 25, 5, 0.98).set_index(
        "design_index")
    assert replay.loc[0, "flights_sequential"] == 60  # no failure in 60: P_meet 0.977
    assert replay.loc[0, "verdict_sequential"] == replay.loc[0, "verdict_full"] == "meets"
    assert replay.loc[1, "flights_sequential"] == 20  # one round: curtailed
    assert replay.loc[1, "verdict_sequential"] == replay.loc[1, "verdict_full"] == "fails"
    assert replay.loc[2, "verdict_full"] == "fails"


# -- the turbulence axis: several Dryden intensities ------------------------------------------

def test_a_design_meets_the_threshold_only_at_every_intensity():
    from studies.design_study import combined_verdict

    assert combined_verdict(["meets", "meets"]) == "meets"
    assert combined_verdict(["meets", "fails"]) == "fails"
    assert combined_verdict(["undecided", "fails"]) == "fails"  # one failure decides it
    assert combined_verdict(["meets", "undecided"]) == "undecided"
    assert combined_verdict([]) == "undecided"


def test_the_intensity_columns_are_tagged_by_level_or_value():
    from simulation.turbulence import LEVELS_W20_MS
    from studies.design_study import intensity_columns

    cols = intensity_columns({"turbulence": [None, 5.0, 2.5, LEVELS_W20_MS["light"]]})
    assert [c["label"] for c in cols] == ["auto", "5", "2p5", "light"]
    assert cols[2]["share"] == "landed_share_w20_2p5" and cols[3]["verdict"] == \
        "verdict_w20_light"
    assert intensity_columns({"turbulence": 5.0}) == []  # one intensity: no axis
    assert intensity_columns({"turbulence": [5.0]}) == []


def _synthetic_flights(shares: dict[tuple[int, int], float], flights: int) -> pd.DataFrame:
    """Flights of designs x intensities (W20 5 and 10 m/s), one wind: the first
    ``share * flights`` of each landed."""
    rows = []
    for (d, k), share in shares.items():
        for j in range(flights):
            rows.append({"design_index": d, "wind_index": 0, "wind_ms": 0.0,
                         "intensity_index": k, "w20_ms": [5.0, 10.0][k], "flight": j,
                         "outcome": "landed" if j < share * flights else "crash"})
    return pd.DataFrame(rows)


def test_the_study_table_over_intensities_gives_shares_verdicts_and_the_edge():
    from studies.design_study import study_table

    designs = grid_designs({"wing_loading": np.array([4.0, 8.0, 12.0])},
                           {"wingspan": 3.0, "rail_length": 12.0})
    params = {"flights": 4, "round_flights": 4, "wind": [0.0], "threshold": 0.98,
              "disturbance": "dryden", "turbulence": [5.0, 10.0]}
    # design 0 lands every flight at both; 1 at W20 5 only (half at 10); 2 at neither
    flights = _synthetic_flights({(0, 0): 1, (0, 1): 1, (1, 0): 1, (1, 1): 0.5, (2, 0): 0.5,
                                  (2, 1): 0}, 4)
    table = study_table(designs, pd.DataFrame(), flights, params).set_index("design_index")
    assert list(table["landed_share_w20_5"]) == [1.0, 1.0, 0.5]
    assert list(table["landed_share_w20_10"]) == [1.0, 0.5, 0.0]
    assert list(table["verdict_w20_5"]) == ["meets", "meets", "fails"]
    assert list(table["verdict"]) == ["meets", "fails", "fails"]
    assert list(table["meets_threshold"]) == [True, False, False]
    assert list(table["flights_flown"]) == [8, 8, 8]  # pooled over the intensities
    assert table.loc[1, "landed_share"] == 0.75
    # the edge: linear between 5 (share 1) and 10 (0.5) at 0.98; the lowest already below: 5
    assert math.isnan(table.loc[0, "envelope_edge_w20_ms"])  # beyond the largest
    assert table.loc[1, "envelope_edge_w20_ms"] == pytest.approx(5 + 0.02 / 0.5 * 5)
    assert table.loc[2, "envelope_edge_w20_ms"] == 5.0
    assert bool(table.loc[0, "recommended"]) and table["recommended"].sum() == 1
    # one intensity: the table as before, no intensity columns
    one = study_table(designs, pd.DataFrame(), flights[flights["intensity_index"] == 1]
                      .drop(columns=["intensity_index", "w20_ms"]),
                      {**params, "turbulence": 10.0})
    assert "envelope_edge_w20_ms" not in one and not any("_w20_" in c for c in one)
    assert list(one["verdict"]) == ["meets", "fails", "fails"]


@pytest.fixture
def study_service(tmp_path):
    from jobs import JobService, kinds
    from jobs.backends import InlineBackend
    from jobs.store import Store

    kinds.register_selftest_kinds()
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    service = JobService(store, InlineBackend(store))
    yield service
    service.close()


#: the fake study (jobs.kinds.selftest._selftest_flight): lands with probability
#: 1.5 - wing loading / 10 - W20 / 50
FAKE = {"wing_loading": "4:10:6", "wingspan": 3, "wind": [0], "flights": 4, "round_flights": 2,
        "seed": 5, "disturbance": "dryden"}


def test_two_intensities_fly_as_two_studies_of_one_with_the_same_seeds(study_service):
    from jobs import kinds
    from jobs.kinds.study import study_plan
    from studies.design_study import combined_verdict

    kind = kinds.get("selftest_design_study")
    params = kind.validate({**FAKE, "turbulence": "5,severe"})
    assert params["turbulence"] == [5.0, pytest.approx(23.15, abs=0.01)]
    assert kind.validate(params) == params
    plan = study_plan(params)
    assert len(plan) == 2 + 2 * 2 * 2  # take-offs; rounds x designs x intensities
    assert {c["k"] for c in plan[2:]} == {0, 1}
    for i, chunk in enumerate(plan):  # the sequential rule per (design, intensity)
        deps = kind.depends_on(params, i)
        assert all(plan[j]["k"] == chunk.get("k") and plan[j]["d"] == chunk["d"] for j in deps)
    two = study_service.result(study_service.submit("selftest_design_study", params))
    designs, flights = two.tables["designs"].set_index("design_index"), two.tables["flights"]
    keys = ["design_index", "wind_index", "flight"]
    verdicts = []
    for k, w20 in enumerate(["5", "severe"]):
        one_params = kind.validate({**FAKE, "turbulence": w20})
        assert all("k" not in c for c in study_plan(one_params))  # one intensity: as before
        one = study_service.result(study_service.submit("selftest_design_study", one_params))
        alone = one.tables["designs"].set_index("design_index")
        at = flights[flights["intensity_index"] == k].sort_values(keys).reset_index(drop=True)
        ref = one.tables["flights"].sort_values(keys).reset_index(drop=True)
        assert list(at["seed"]) == list(ref["seed"]) and list(at["outcome"]) == \
            list(ref["outcome"])
        label = "5" if k == 0 else "severe"
        assert list(designs[f"landed_share_w20_{label}"]) == list(alone["landed_share"])
        assert list(designs[f"flights_w20_{label}"]) == list(alone["flights_flown"])
        assert list(designs[f"verdict_w20_{label}"]) == list(alone["verdict"])
        verdicts.append(list(alone["verdict"]))
    # the same seeds at each intensity (common random numbers)
    by_k = [flights[flights["intensity_index"] == k].set_index(keys)["seed"] for k in (0, 1)]
    common = by_k[0].index.intersection(by_k[1].index)
    assert len(common) and (by_k[0][common] == by_k[1][common]).all()
    assert list(designs["verdict"]) == [combined_verdict(v) for v in zip(*verdicts,
                                                                          strict=True)]
    assert two.summary["flights_full_campaign"] == 2 * 4 * 2
    assert [a["label"] for a in two.summary["intensities"]] == ["5", "severe"]


@pytest.mark.parametrize("turbulence, disturbance, words", [
    ([], "dryden", "a list of levels"),
    (["light", "gale"], "dryden", "'gale' is not allowed"),
    ("5,x", "dryden", "'x' is not allowed"),
    ([[5]], "dryden", "is not allowed"),
    ([5, 10], "uniform", "several turbulence intensities need disturbance='dryden'"),
])
def test_bad_intensity_lists_name_turbulence(turbulence, disturbance, words):
    from jobs import JobParamsError, kinds

    with pytest.raises(JobParamsError) as err:
        kinds.get("design_study").validate({"wingspan": 3, "disturbance": disturbance,
                                            "turbulence": turbulence})
    assert err.value.field == "turbulence" and words in str(err.value)


def test_the_study_size_counts_the_intensities():
    from jobs import JobParamsError, kinds
    from jobs.kinds.study import MAX_STUDY_FLIGHTS, study_designs

    params = {"wingspan": "2:8:1", "wing_loading": "4:10:2", "wind": [0, 2, 4, 6],
              "disturbance": "dryden"}
    normal = kinds.get("design_study").validate({**params, "flights": 1})
    designs = int(study_designs(normal)["feasible"].sum())
    flights = MAX_STUDY_FLIGHTS // (designs * 4 * 2) + 1  # fits with one, not with two
    assert flights * designs * 4 <= MAX_STUDY_FLIGHTS and flights <= 200
    kinds.get("design_study").validate({**params, "flights": flights, "turbulence": 5})
    with pytest.raises(JobParamsError) as err:
        kinds.get("design_study").validate({**params, "flights": flights,
                                            "turbulence": [5, 10]})
    assert err.value.field == "flights" and "x 2 intensities" in str(err.value)


def test_the_study_table_sets_the_circuits_on_board_power_beside_eq20_7():
    import pandas as pd

    from studies.design_study import circuit_onboard_power

    table = pd.DataFrame({"design_index": [0, 1, 2], "onboard_power_W": [100.0, 100.0, 50.0]})
    flights = pd.DataFrame({"design_index": [0, 0, 1, 1],
                            "circuit_peak_onboard_power_W": [80.0, 120.0, 90.0, 95.0],
                            "circuit_mean_onboard_power_W": [40.0, 60.0, 30.0, 50.0]})
    out = circuit_onboard_power(table, flights).set_index("design_index")
    assert out.loc[0, "circuit_peak_onboard_power_W"] == 120.0  # the highest peak
    assert out.loc[0, "circuit_mean_onboard_power_W"] == 50.0  # the mean of the means
    assert out.loc[0, "circuit_peak_onboard_over_eq20_7"] == pytest.approx(1.2)
    assert bool(out.loc[0, "onboard_power_below_circuit"])
    assert not bool(out.loc[1, "onboard_power_below_circuit"])
    # a design not flown (or an older store without the columns): NaN, never a number
    assert math.isnan(out.loc[2, "circuit_peak_onboard_power_W"])
    assert not bool(out.loc[2, "onboard_power_below_circuit"])
    old = circuit_onboard_power(table, flights.drop(columns=["circuit_peak_onboard_power_W",
                                                             "circuit_mean_onboard_power_W"]))
    assert old["circuit_peak_onboard_power_W"].isna().all()


def test_a_design_too_slow_for_the_studys_wind_cannot_fly_there():
    from studies.study_flights import study_flight, study_takeoff

    light = {"wingspan": 10.0, "wing_loading": 2.0}
    row = study_takeoff(light, duration_s=0.5, winds_ms=[0.0, 6.0])
    assert row["simulation_error"].startswith("design cannot be flown in this wind")
    assert "at most" in row["simulation_error"]
    assert study_flight(light, 6.0, 1, "scheduled+go-around") is None
    assert study_takeoff(light, duration_s=0.5, winds_ms=[0.0, 4.0])["simulation_error"] == ""
