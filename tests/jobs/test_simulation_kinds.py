"""The simulation kinds with the real simulation package, on both backends.

Skipped while ``simulation`` or its full cycle (``simulation.campaign.flight_row``,
``run_flight``) is not part of the checkout; the interface itself is tested in test_kinds.py.
"""

from __future__ import annotations

import importlib
import importlib.util

import pandas as pd
import pytest

from jobs import kinds

from .conftest import wait_finished


def _has(module: str, attr: str | None = None) -> bool:
    try:
        if importlib.util.find_spec(module) is None:
            return False
        return attr is None or hasattr(importlib.import_module(module), attr)
    except ImportError:
        return False


pytestmark = pytest.mark.skipif(not _has("simulation.run"), reason="simulation/ not here yet")


def test_takeoff_job_matches_a_direct_run(service):
    from simulation.run import run_takeoff

    assert "takeoff" in kinds.KINDS
    job = service.submit("takeoff", {"aircraft": "heavy", "wind": 2, "duration": 3})
    status = wait_finished(service, job, 120)
    assert status["status"] == "succeeded", status
    direct = run_takeoff("heavy", wind_ms=2.0, duration_s=3.0)
    summary = status["summary"]
    assert summary["outcome"] == direct.outcome.value
    assert summary["liftoff_distance_m"] == pytest.approx(direct.metrics["liftoff_distance_m"])
    assert summary["invariants"]["passed"] is True
    from simulation.analytic import takeoff_comparison
    from simulation.plant.presets import plant_preset

    expected = takeoff_comparison(direct.metrics, plant_preset("heavy"))
    assert summary["eq20_4"] == pytest.approx({k: float(v) for k, v in expected.items()})
    result = service.result(job)
    series = result.tables["timeseries"]
    pd.testing.assert_series_equal(series["altitude_m"], direct.timeseries["altitude_m"]
                                   .reset_index(drop=True), check_names=False)
    assert result.tables["events"]["kind"].tolist() == [e.kind for e in direct.events]


def test_takeoff_params_use_the_simulation_cli_checks(inline_service):
    from jobs import JobParamsError

    with pytest.raises(JobParamsError, match=r"\[0, 20\] m/s") as err:
        inline_service.submit("takeoff", {"wind": 25})
    assert err.value.field == "wind"
    with pytest.raises(JobParamsError) as err:
        inline_service.submit("takeoff", {"duration": 4000})
    assert err.value.field == "duration"


@pytest.mark.skipif(not _has("simulation.campaign", "flight_row"),
                    reason="simulation.campaign.flight_row (issue 4) not here yet")
def test_small_campaign_job(service):
    from simulation.campaign import campaign_tasks, run_campaign

    params = {"aircraft": "light", "wind": [2], "flights": 2, "seed": 5, "chunk_flights": 1}
    job = service.submit("campaign", params)
    status = wait_finished(service, job, 600)
    assert status["status"] == "succeeded", status
    flights = service.result(job).tables["flights"]
    direct = run_campaign(campaign_tasks(["light"], [2.0], 2, 5, "chapter"), workers=1).flights
    pd.testing.assert_frame_equal(flights, direct, check_dtype=False)
    assert status["summary"]["table_20_3"][0]["flights"] == 2


@pytest.mark.skipif(not _has("simulation.campaign", "flight_row"),
                    reason="simulation.campaign.flight_row (issue 4) not here yet")
def test_campaign_job_flies_the_chosen_turbulence(inline_service):
    from jobs import JobParamsError
    from simulation.campaign import campaign_tasks, run_campaign

    params = {"aircraft": "light", "wind": [2], "flights": 1, "seed": 5,
              "controller": "scheduled+go-around", "disturbance": "dryden"}
    job = inline_service.submit("campaign", params)
    status = wait_finished(inline_service, job, 600)
    assert status["status"] == "succeeded", status
    flights = inline_service.result(job).tables["flights"]
    assert list(flights["disturbance"]) == ["dryden"]
    direct = run_campaign(campaign_tasks(["light"], [2.0], 1, 5, "scheduled+go-around",
                                         "dryden"), workers=1).flights
    pd.testing.assert_frame_equal(flights, direct, check_dtype=False)
    with pytest.raises(JobParamsError) as err:
        inline_service.submit("campaign", {**params, "disturbance": "storm"})
    assert err.value.field == "disturbance"


# --------------------------------------------------------------- custom aircraft (issue 6)


def test_custom_aircraft_builder_reproduces_the_presets_and_scales_sanely():
    import dataclasses
    import math

    from simulation.errors import SimulationParameterError
    from simulation.plant.airframe import FOAM_168
    from simulation.plant.presets import HEAVY, LIGHT, custom_aircraft

    physical = [f.name for f in dataclasses.fields(HEAVY) if f.name not in ("name",
                                                                          "inertia_source")]
    assert custom_aircraft("heavy") == (HEAVY, FOAM_168)
    for preset in (HEAVY, LIGHT):  # the preset's own values give the preset back
        a, frame = custom_aircraft(preset.name, mass_kg=preset.mass_kg, wingspan_m=1.68,
                                   propeller_power_W=preset.propeller_power_W,
                                   peak_thrust_N=preset.peak_thrust_N)
        assert a.name == "custom" and frame == FOAM_168
        assert {n: getattr(a, n) for n in physical} == {n: getattr(preset, n) for n in physical}
    a, frame = custom_aircraft("light", mass_kg=2.0, wingspan_m=2.1, peak_thrust_N=12.0)
    assert (a.mass_kg, frame.span_m, a.peak_thrust_N) == (2.0, 2.1, 12.0)
    assert a.propeller_power_W == LIGHT.propeller_power_W  # not given: the base's
    assert frame.aspect_ratio == FOAM_168.aspect_ratio
    assert frame.area_m2 == pytest.approx(2.1**2 / 8.9)
    assert frame.CL_alpha == FOAM_168.CL_alpha and frame.Cm_q == FOAM_168.Cm_q  # derivatives kept

    def j(**kw):
        craft = custom_aircraft("heavy", **kw)[0]
        return [craft.inertia_xx_kgm2, craft.inertia_yy_kgm2, craft.inertia_zz_kgm2]

    assert all(v > 0 for v in j(mass_kg=0.5, wingspan_m=1.0))
    # more mass, or the same mass spread over a larger airframe: larger inertias
    assert all(lo < hi for lo, hi in zip(j(mass_kg=2.0), j(mass_kg=3.0), strict=True))
    assert all(lo < hi for lo, hi in zip(j(mass_kg=2.54, wingspan_m=1.68),
                                         j(mass_kg=2.54, wingspan_m=2.5), strict=True))
    # lighter than the bare 1.2 kg airframe: all airframe, Roskam's radii (Rx = 0.25) alone
    assert math.isclose(j(mass_kg=1.0)[0], 1.0 * (0.25 * 1.68 / 2) ** 2)
    # twice the span at 8 kg/m2: 4 times the area and mass, radii twice: J 16 times
    small, big = j(mass_kg=8.0 * 1.2**2 / 8.9, wingspan_m=1.2), j(mass_kg=8.0 * 2.4**2 / 8.9,
                                                                 wingspan_m=2.4)
    assert all(math.isclose(b / s, 16.0) for s, b in zip(small, big, strict=True))
    for kwargs, name in (({"mass_kg": 7.0}, "mass_kg"), ({"wingspan_m": 0.5}, "wingspan_m"),
                         ({"mass_kg": 5.9}, "mass_kg"),  # 18.6 kg/m2 on the 1.68 m wing
                         ({"peak_thrust_N": float("nan")}, "peak_thrust_N")):
        with pytest.raises(SimulationParameterError) as err:
            custom_aircraft("heavy", **kwargs)
        assert err.value.name == name


def test_custom_limits_of_the_schema_are_the_builders():
    from simulation.plant.presets import CUSTOM_LIMITS

    assert kinds.CUSTOM_AIRCRAFT_LIMITS == CUSTOM_LIMITS
    schema = kinds.get("takeoff").params_schema["properties"]
    assert "custom" in schema["aircraft"]["enum"]
    assert schema["aircraft_params"]["properties"]["mass_kg"]["maximum"] == 6.0
    assert "custom" not in str(kinds.get("campaign").params_schema["properties"]["aircraft"]) \
        if "campaign" in kinds.KINDS else True


GOOD = {"aircraft": "custom", "aircraft_params": {"base": "light", "mass_kg": 1.5}}


@pytest.mark.parametrize(("kind", "params", "field", "words"), [
    ("takeoff", {"aircraft": "custom"}, "aircraft_params", "needs aircraft_params"),
    ("takeoff", {"aircraft": "heavy", "aircraft_params": {"mass_kg": 2}}, "aircraft_params",
     "only for aircraft='custom'"),
    ("takeoff", {"aircraft": "custom", "aircraft_params": {"mass_kg": 0.1}},
     "aircraft_params.mass_kg", "from 0.5 to 6 kg"),
    ("takeoff", {"aircraft": "custom", "aircraft_params": {"mass_kg": True}},
     "aircraft_params.mass_kg", "must be a number"),
    ("takeoff", {"aircraft": "custom", "aircraft_params": {"wingspan_m": 3.5}},
     "aircraft_params.wingspan_m", "from 1 to 3 m"),
    ("takeoff", {"aircraft": "custom", "aircraft_params": {"propeller_power_W": 1e5}},
     "aircraft_params.propeller_power_W", "from 50 to 3000 W"),
    ("takeoff", {"aircraft": "custom", "aircraft_params": {"peak_thrust_N": "16"}},
     "aircraft_params.peak_thrust_N", "from 1 to 60 N"),
    ("takeoff", {"aircraft": "custom", "aircraft_params": {"mass_kg": 5.0, "wingspan_m": 1.2}},
     "aircraft_params.mass_kg", "wing loading"),
    ("takeoff", {"aircraft": "custom", "aircraft_params": {"base": "medium"}},
     "aircraft_params.base", "one of heavy, light"),
    ("takeoff", {"aircraft": "custom", "aircraft_params": {"span": 2}},
     "aircraft_params.span", "not a parameter of a custom aircraft"),
    ("takeoff", {"aircraft": "custom", "aircraft_params": [1.5]}, "aircraft_params",
     "needs aircraft_params"),
    ("flight", {"aircraft": "custom", "aircraft_params": {"wingspan_m": 3.5}},
     "aircraft_params.wingspan_m", "from 1 to 3 m"),
])
def test_custom_aircraft_params_are_checked_naming_the_field(inline_service, kind, params,
                                                             field, words):
    from jobs import JobParamsError

    if kind == "flight" and not _has("simulation.cycle", "run_flight"):
        pytest.skip("simulation.cycle.run_flight not here")
    with pytest.raises(JobParamsError) as err:
        inline_service.submit(kind, params)
    assert err.value.field == field and words in str(err.value)
    assert "\n" not in str(err.value) and str(err.value).startswith(field.split(".")[0])


def test_custom_params_are_completed_from_the_base_preset():
    out = kinds.get("takeoff").validate({**GOOD, "duration": 1, "seed": 1})
    assert out["aircraft_params"] == {"base": "light", "mass_kg": 1.5, "wingspan_m": 1.68,
                                      "propeller_power_W": 320.0, "peak_thrust_N": 8.0}
    if _has("simulation.cycle", "run_flight"):
        flight = kinds.get("flight").validate({**GOOD, "seed": 1})
        assert flight["aircraft_params"] == out["aircraft_params"]


def test_custom_takeoff_job_matches_a_direct_run(inline_service):
    """The job flies the custom aircraft (its airframe too) and Eq. (20.4) uses the same."""
    from simulation.analytic import takeoff_comparison
    from simulation.plant.presets import custom_plant
    from simulation.plant.wind import WindField
    from simulation.run import RunSettings, simulate

    custom = {"base": "heavy", "mass_kg": 2.0, "wingspan_m": 2.0, "propeller_power_W": 700,
              "peak_thrust_N": 18}
    job = inline_service.submit("takeoff", {"aircraft": "custom", "aircraft_params": custom,
                                            "duration": 3, "seed": 2})
    status = inline_service.status(job)
    assert status["status"] == "succeeded", status
    plant, airframe = custom_plant(**custom)
    direct = simulate(plant, WindField(speed_ms=0.0), 3.0, RunSettings(), seed=2,
                      airframe=airframe)
    summary = status["summary"]
    assert summary["outcome"] == direct.outcome.value == "ok"
    assert summary["liftoff_speed_ms"] == pytest.approx(direct.metrics["liftoff_speed_ms"])
    # a lighter load on a larger wing lifts off slower than the heavy preset (13.0 m/s)
    assert summary["liftoff_speed_ms"] < 11.0
    expected = takeoff_comparison(direct.metrics, plant, airframe)
    assert summary["eq20_4"] == pytest.approx({k: float(v) for k, v in expected.items()})
    assert summary["eq20_4"]["eq20_4_moving_mass_kg"] == pytest.approx(2.0 + 2.0 + 1.0)


@pytest.mark.skipif(not _has("simulation.cycle", "run_flight"),
                    reason="simulation.cycle.run_flight (issue 4) not here yet")
def test_custom_flight_flies_the_custom_plant():
    """The flight kind passes the custom plant to run_flight: the preset's own values fly the
    preset's cycle exactly, a lighter aircraft lifts off slower."""
    flight = kinds.get("flight")

    def takeoff(params):
        normal = flight.validate({**params, "duration": 20, "seed": 1})
        out = flight.run_chunk(normal, 0, lambda done: None, lambda: False)
        return out.summary["settings"]["aircraft"], out.summary["liftoff_speed_ms"]

    name, preset = takeoff({"aircraft": "heavy"})
    same = takeoff({"aircraft": "custom", "aircraft_params": {"base": "heavy"}})
    lighter = takeoff({"aircraft": "custom", "aircraft_params": {"base": "heavy",
                                                                  "mass_kg": 2.0}})
    assert name == "heavy" and same == ("custom", preset)
    assert lighter[0] == "custom" and lighter[1] < preset - 0.5
    # the same mass on a larger wing: the full cycle flies the custom airframe (lower loading)
    larger = takeoff({"aircraft": "custom", "aircraft_params": {"base": "heavy",
                                                                 "wingspan_m": 2.1}})
    assert larger[1] < preset - 0.5


@pytest.mark.skipif(not _has("simulation.envelope"), reason="simulation.envelope not here yet")
def test_campaign_over_intensities_stores_them_and_its_envelope(inline_service):
    from jobs import JobParamsError
    from simulation.campaign import campaign_tasks, run_campaign
    from simulation.turbulence import LEVELS_W20_MS

    params = {"aircraft": "light", "wind": [0], "flights": 1, "seed": 8,
              "controller": "scheduled+go-around", "disturbance": "dryden",
              "turbulence": "light,4"}
    job = inline_service.submit("campaign", params)
    status = wait_finished(inline_service, job, 600)
    assert status["status"] == "succeeded", status
    assert status["params"]["turbulence"] == [LEVELS_W20_MS["light"], 4.0]
    flights = inline_service.result(job).tables["flights"]
    direct = run_campaign(campaign_tasks(["light"], [0.0], 1, 8, "scheduled+go-around",
                                         "dryden", w20s_ms=[LEVELS_W20_MS["light"], 4.0]),
                          workers=1).flights
    pd.testing.assert_frame_equal(flights, direct, check_dtype=False)
    envelope = status["summary"]["envelope"]
    assert [row["w20_ms"] for row in envelope] == [4.0, LEVELS_W20_MS["light"]]
    assert set(status["summary"]["envelope_edge_w20_ms"]) == {"light"}
    for bad, field in [({"turbulence": "gale"}, "turbulence"),
                       ({"disturbance": "uniform", "turbulence": [2, 4]}, "turbulence"),
                       ({"gust_amplitude": 2}, "gust_amplitude"),
                       ({"gust_period": 0}, "gust_period")]:
        with pytest.raises(JobParamsError) as err:
            inline_service.submit("campaign", {**params, **bad})
        assert err.value.field == field


def test_flight_job_flies_the_stated_turbulence(inline_service):
    from simulation.cycle import run_flight

    params = {"aircraft": "light", "wind": 2, "seed": 3, "controller": "scheduled+go-around",
              "disturbance": "uniform", "gust_period": 0.5, "gust_amplitude": 0.5,
              "duration": 900}
    job = inline_service.submit("flight", params)
    status = wait_finished(inline_service, job, 600)
    assert status["status"] == "succeeded", status
    direct = run_flight("light", 2.0, 3, "scheduled+go-around", "uniform", gust_period_s=0.5,
                        gust_amplitude=0.5)
    assert status["summary"]["outcome"] == direct.outcome.value
    series = inline_service.result(job).tables["timeseries"]
    assert series["altitude_m"].to_numpy() == pytest.approx(
        direct.timeseries["altitude_m"].to_numpy())


def test_campaign_job_takes_the_launch_limit(inline_service):
    from jobs import JobParamsError

    params = {"aircraft": "light", "wind": [0], "flights": 1, "seed": 3,
              "controller": "scheduled+go-around", "disturbance": "dryden",
              "turbulence": "moderate"}
    refused = wait_finished(inline_service, inline_service.submit("campaign", params), 600)
    flown = wait_finished(inline_service, inline_service.submit(
        "campaign", {**params, "launch_gust_limit": 10}), 600)
    assert flown["params"]["launch_gust_limit"] == 10.0
    assert "launch_gust_limit" not in refused["params"]
    assert refused["summary"]["outcomes"] == {"aborted": 1}
    assert "aborted" not in flown["summary"]["outcomes"]
    with pytest.raises(JobParamsError) as err:
        inline_service.submit("campaign", {**params, "launch_gust_limit": 11})
    assert err.value.field == "launch_gust_limit"


def test_a_sized_design_is_refused_a_wind_above_its_limit(inline_service):
    from jobs import JobParamsError

    light = {"wingspan": 10, "wing_loading": 2}
    for kind, params in (("flight", {"design": light, "wind": 6}),
                         ("campaign", {"design": light, "wind": [0, 6], "flights": 1})):
        with pytest.raises(JobParamsError,
                           match=r"must be at most [0-9.]+ m/s for this design") as err:
            inline_service.submit(kind, params)
        assert err.value.field == "wind", kind
    job = inline_service.submit("campaign", {"design": light, "wind": [4], "flights": 1})
    assert job
