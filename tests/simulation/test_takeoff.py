"""The take-off against the chapter's reference (SPEC Sect. 5) and the run's invariants."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from simulation.analytic import ground_power_eq_20_4, takeoff_comparison
from simulation.control.phases import Phase
from simulation.plant import hybrid as H
from simulation.plant.airframe import FOAM_168, airframe_coefficients
from simulation.plant.params import GroundStationParams, TetherParams
from simulation.plant.presets import plant_preset
from simulation.plant.wind import WindField
from simulation.result import Outcome
from simulation.run import RunSettings, controller_arrays, design_controllers, simulate

COEFFS = airframe_coefficients(FOAM_168)


# ---- the bar: heavy aircraft, no wind ------------------------------------------------------------
def test_heavy_liftoff_speed(heavy_run):
    assert heavy_run.outcome is Outcome.OK
    assert heavy_run.metrics["liftoff_speed_ms"] == pytest.approx(13.0, abs=1.0)


def test_heavy_liftoff_distance_matches_the_closed_form(heavy_run):
    """Lift-off travel = integral of m_eq v dv / (F - c v - k v^2) up to the lift-off speed.

    F = 22 N m / 0.1 m, m_eq = aircraft + slide + drum inertia / r^2, c = rails + drum friction,
    k = 1/2 rho S C_D at the cradle attitude with take-off flaps: the slide at its torque limit
    all the way (2.28 m; 2.13 m without losses)."""
    from scipy.integrate import quad

    from simulation.plant.airframe import FOAM_168, airframe_coefficients, drag_coefficient
    from simulation.plant.presets import plant_preset

    plant = plant_preset("heavy")
    gs = plant.ground_station
    force = 22.0 / gs.drum_radius_m
    m_eq = plant.aircraft.mass_kg + gs.slide_mass_kg + gs.drum_inertia_kgm2 / gs.drum_radius_m**2
    c = gs.rails_friction_kg_s + gs.drum_friction_Nms / gs.drum_radius_m**2
    cd = drag_coefficient(FOAM_168.slide_pitch_rad, FOAM_168.takeoff_flaps_rad,
                          airframe_coefficients(FOAM_168))
    k = 0.5 * plant.environment.air_density_kg_m3 * FOAM_168.area_m2 * cd
    v_lo = heavy_run.metrics["liftoff_speed_ms"]
    travel, _ = quad(lambda v: m_eq * v / (force - c * v - k * v * v), 0.0, v_lo)
    assert heavy_run.metrics["liftoff_distance_m"] == pytest.approx(travel, rel=0.01)


@pytest.mark.xfail(strict=True, reason="chapter's 2.9 +/- 0.4 m needs ~43 N more constant load "
                   "or ~1.5 kg more moving mass on the slide than Table 20.2 gives; see "
                   "docs/simulation.md")
def test_heavy_liftoff_distance_chapter_band(heavy_run):
    assert heavy_run.metrics["liftoff_distance_m"] == pytest.approx(2.9, abs=0.4)


def test_heavy_slide_within_rails_and_torque_at_limit(heavy_run):
    m, df = heavy_run.metrics, heavy_run.timeseries
    assert m["slide_travel_m"] < 5.0
    assert df["slide_x_m"].max() < 2.5
    assert not heavy_run.events_of("slide_overrun")
    t_lo = m["liftoff_time_s"]
    accel = df[(df.index > 0.01) & (df.index < t_lo)]
    assert np.all(accel["torque_M2_Nm"] == 22.0)  # full torque while accelerating
    assert df["torque_M2_Nm"].min() == -22.0  # and braking
    assert heavy_run.events_of("slide_stop")
    assert abs(df["slide_speed_ms"].iloc[-1]) < 1e-3


def test_heavy_powers(heavy_run):
    m = heavy_run.metrics
    assert m["peak_slide_power_W"] == pytest.approx(3000.0, abs=500.0)
    assert m["peak_onboard_power_W"] == pytest.approx(500.0, abs=150.0)
    # the propeller starts only after lift-off
    df = heavy_run.timeseries
    assert np.all(df.loc[df.index < m["liftoff_time_s"], "thrust_N"] == 0.0)


def test_heavy_tension_low_tether_intact(heavy_run):
    m = heavy_run.metrics
    assert not heavy_run.events_of("tether_break")
    assert m["max_tension_N"] < 0.2 * m["breaking_tension_N"]
    assert m["mean_tension_after_liftoff_N"] < 5.0


def test_heavy_steady_climb_to_first_waypoint(heavy_run):
    assert heavy_run.events_of("waypoint_reached")
    df = heavy_run.timeseries
    climb = df[(df["phase"] == Phase.CLIMB.value) & (df.index > 2.0)]
    rate = np.gradient(climb["altitude_m"].to_numpy(), climb.index.to_numpy())
    assert np.all(rate > 1.0) and np.all(rate < 3.0)
    assert heavy_run.metrics["climb_rate_ms"] == pytest.approx(1.75, abs=0.5)


def test_light_figures(light_run):
    m = light_run.metrics
    assert light_run.outcome is Outcome.OK
    assert m["liftoff_speed_ms"] == pytest.approx(8.93, abs=0.05)
    assert m["liftoff_distance_m"] == pytest.approx(0.80, abs=0.02)
    assert m["peak_slide_power_W"] == pytest.approx(1930.0, rel=0.02)
    assert m["peak_onboard_power_W"] < 320.0 / 2
    assert light_run.events_of("waypoint_reached")


def test_eq_20_4_close_to_the_simulated_peak(heavy_run, light_run):
    for run, name in ((heavy_run, "heavy"), (light_run, "light")):
        cmp_ = takeoff_comparison(run.metrics, plant_preset(name))
        assert cmp_["simulated_over_eq20_4"] == pytest.approx(1.0, abs=0.1)
    # expanded vs factored drag term: rho C A v^3 vs half of it
    full = ground_power_eq_20_4(1.0, 10.0, 1.0, 0.1, 1.0, 0.0)
    half = ground_power_eq_20_4(1.0, 10.0, 1.0, 0.1, 1.0, 0.0, form="factored")
    assert full - half == pytest.approx(0.5 * 1.2 * 0.1 * 1000.0)


# ---- invariants ----------------------------------------------------------------------------------
def test_invariants_reported_on_every_run(heavy_run, light_run):
    for run in (heavy_run, light_run):
        inv = run.invariants
        assert inv.passed
        assert inv.trim_residual < 1e-8
        assert inv.energy_balance_rel_error < 1e-3


def test_energy_balance_damping_free():
    """No friction anywhere, no aerodynamics (rho = 0 holds it on the slide): motor work only."""
    base = plant_preset("heavy")
    gs = GroundStationParams(winch_friction_Nms=0.0, drum_friction_Nms=0.0,
                             rails_friction_kg_s=0.0)
    te = TetherParams(drag_coefficient=0.0)
    plant = dataclasses.replace(base, ground_station=gs, tether=te)
    setup = design_controllers(plant, RunSettings())
    env = dataclasses.replace(plant.environment, air_density_kg_m3=0.0)
    run = simulate(dataclasses.replace(plant, environment=env), WindField(), 0.25, setup=setup)
    inv = run.invariants
    works = run.timeseries.iloc[-1][["work_friction_J", "work_aero_J"]]
    assert np.all(works == 0.0)
    assert inv.energy_change_J > 500.0
    assert inv.energy_balance_rel_error < 0.01
    assert inv.energy_balance_rel_error < 1e-5
    # and in free flight with the tether: the damping-free run of the default take-off
    run2 = simulate(plant, WindField(), 10.0, setup=setup)
    assert run2.invariants.energy_balance_rel_error < 1e-4


def test_symmetric_inputs_in_symmetric_wind_no_lateral_motion():
    run = simulate(plant_preset("heavy"), WindField(speed_ms=3.0), 20.0)
    df = run.timeseries
    for col in ("pY_m", "v_ms", "phi_rad", "psi_rad", "p_rad_s", "r_rad_s", "aileron_rad",
                "rudder_rad"):
        assert np.abs(df[col]).max() < 1e-9, col
    assert run.outcome is Outcome.OK


def test_head_wind_shortens_the_liftoff(heavy_run):
    run = simulate(plant_preset("heavy"), WindField(speed_ms=4.0), 3.0)
    assert run.metrics["liftoff_distance_m"] < heavy_run.metrics["liftoff_distance_m"]
    assert run.metrics["liftoff_speed_ms"] == pytest.approx(13.0 - 4.0, abs=0.3)


def test_step_halving_changes_figures_below_1_percent(heavy_fine_runs):
    coarse, fine = heavy_fine_runs
    for key in ("liftoff_distance_m", "liftoff_speed_ms", "peak_slide_power_W",
                "peak_onboard_power_W", "peak_winch_power_W"):
        assert coarse.metrics[key] == pytest.approx(fine.metrics[key], rel=0.01), key


# ---- the hybrid switch and the safety events -----------------------------------------------------
def _takeoff_arrays(name="heavy"):
    plant = plant_preset(name)
    setup = design_controllers(plant, RunSettings())
    p = H.pack_plant(plant, setup.ground_station.initial_slack_m, FOAM_168.slide_pitch_rad)
    c, cs, gain, xref, utrim = controller_arrays(plant, setup)
    wt, ww = WindField().table(10.0)
    return p, c, cs, gain, xref, utrim, wt, ww


def test_liftoff_located_inside_the_step():
    p, c, cs, gain, xref, utrim, wt, ww = _takeoff_arrays()
    x = H.initial_state(p)
    log = np.zeros((10, H.NLOG))
    t, mode, ev, _, _ = H.advance(x, 0.0, H.MODE_ON_SLIDE, 10_000, 2e-3, p, COEFFS, c, gain,
                                  xref, utrim, cs, wt, ww, log, 0, 1000, 0)
    assert ev == H.EV_LIFTOFF and mode == H.MODE_FREE
    u = np.zeros(H.NU)
    u[H.U_FLP] = FOAM_168.takeoff_flaps_rad
    lmw = H.lift_minus_weight(x, u, 0.0, 0.0, 0.0, p, COEFFS)
    assert 0.0 <= lmw < 1e-6  # one fixed step would overshoot by ~0.7 N
    assert t % 2e-3 > 1e-9  # the event is between two grid points


def test_slide_overrun_detected_without_the_brake_supervisor():
    p, c, cs, gain, xref, utrim, wt, ww = _takeoff_arrays()
    c[H.C_BRAKE_ON] = 0.0
    c[H.C_SLIDE_REF] = 10.0  # past the front end
    p[H.P_RHO] = 0.0  # never lifts off
    x = H.initial_state(p)
    log = np.zeros((10, H.NLOG))
    _, _, ev, _, _ = H.advance(x, 0.0, H.MODE_ON_SLIDE, 5000, 2e-3, p, COEFFS, c, gain, xref,
                               utrim, cs, wt, ww, log, 0, 1000, 0)
    assert ev == H.EV_SLIDE_OVERRUN


def test_brake_supervisor_keeps_the_slide_on_the_rails():
    p, c, cs, gain, xref, utrim, wt, ww = _takeoff_arrays()
    c[H.C_SLIDE_REF] = 10.0  # a reference past the front end: only the supervisor stops it
    p[H.P_RHO] = 0.0
    x = H.initial_state(p)
    log = np.zeros((10, H.NLOG))
    _, _, ev, _, _ = H.advance(x, 0.0, H.MODE_ON_SLIDE, 2000, 2e-3, p, COEFFS, c, gain, xref,
                               utrim, cs, wt, ww, log, 0, 1000, 0)
    assert ev == H.EV_NONE
    assert H.slide_position(x, p) < p[H.P_X_FRONT]


def test_tether_break_detected():
    p, c, cs, gain, xref, utrim, wt, ww = _takeoff_arrays()
    c[H.C_WINCH_MODE] = H.WINCH_OFF
    p[H.P_J1] = 100.0  # a winch that cannot follow the slide: the tether is stretched
    x = H.initial_state(p)
    log = np.zeros((10, H.NLOG))
    _, _, ev, _, _ = H.advance(x, 0.0, H.MODE_ON_SLIDE, 5000, 2e-3, p, COEFFS, c, gain, xref,
                               utrim, cs, wt, ww, log, 0, 1000, 0)
    assert ev == H.EV_TETHER_BREAK


def test_rhs_is_pure():
    p, *_ = _takeoff_arrays()
    x = H.initial_state(p)
    x[H.X_DTH2] = 50.0
    x[H.X_U] = 5.0
    x0 = x.copy()
    u = np.zeros(H.NU)
    a = H.rhs(0.1, x, u, np.zeros(3), p, COEFFS, mode=H.MODE_ON_SLIDE)
    b = H.rhs(0.1, x, u, np.zeros(3), p, COEFFS, mode=H.MODE_ON_SLIDE)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(x, x0)


def test_result_timeseries_columns(heavy_run):
    df = heavy_run.timeseries
    for col in ("tension_N", "tether_paid_out_m", "power_M1_W", "power_M2_W", "power_onboard_W",
                "phase", "pX_m", "thrust_N", "elevator_rad"):
        assert col in df.columns
    assert set(df["phase"].unique()) >= {"on_slide", "climb"}
    assert (df.loc[df["phase"] == "on_slide", "mode"] == H.MODE_ON_SLIDE).all()
    assert (df.loc[df["phase"] != "on_slide", "mode"] == H.MODE_FREE).all()
    kinds = [e.kind for e in heavy_run.events]
    assert kinds[:2] == ["liftoff", "propeller_start"] and "slide_stop" in kinds
    import json

    summary = json.loads(heavy_run.to_json())
    assert summary["outcome"] == "ok" and summary["invariants"]["passed"] is True
    assert summary["settings"]["phases"][0][1:3] == ["on_slide", "climb"]


def test_no_liftoff_is_reported_and_the_slide_stays_on_the_rails():
    """Thin air (rho = 0.3): no lift-off within the rails; the take-off is aborted safely."""
    base = plant_preset("heavy")
    env = dataclasses.replace(base.environment, air_density_kg_m3=0.3)
    setup = design_controllers(base, RunSettings())
    run = simulate(dataclasses.replace(base, environment=env), WindField(), 5.0, setup=setup)
    assert run.outcome is Outcome.NO_LIFTOFF
    assert run.events_of("takeoff_aborted")
    assert run.timeseries["slide_x_m"].max() < 2.5


def test_disturbed_runs_are_reproducible_by_seed():
    from simulation.errors import SimulationParameterError
    from simulation.plant.wind import UniformHoldDisturbance
    from simulation.run import run_takeoff

    dist = UniformHoldDisturbance()
    a = run_takeoff("light", wind_ms=2.0, duration_s=4.0, seed=11, disturbance=dist)
    b = run_takeoff("light", wind_ms=2.0, duration_s=4.0, seed=11, disturbance=dist)
    c = run_takeoff("light", wind_ms=2.0, duration_s=4.0, seed=12, disturbance=dist)
    assert a.metrics == b.metrics
    assert a.metrics["liftoff_distance_m"] != c.metrics["liftoff_distance_m"]
    assert a.invariants.energy_balance_rel_error < 1e-3
    with pytest.raises(SimulationParameterError, match="seed"):
        run_takeoff("light", duration_s=1.0, disturbance=dist)


def test_cradle_latch_holds_the_aircraft_until_the_release_speed():
    """6 m/s head wind: the light aircraft would float off at 2.9 m/s; the latch holds it."""
    from simulation.run import run_takeoff

    latched = run_takeoff("light", wind_ms=6.0, duration_s=2.0)
    free = run_takeoff("light", wind_ms=6.0, duration_s=2.0,
                       settings=RunSettings(release_speed_fraction=0.0))
    setup = design_controllers(plant_preset("light"), RunSettings())
    assert latched.metrics["liftoff_speed_ms"] == pytest.approx(setup.release_speed_ms, abs=1e-6)
    assert setup.release_speed_ms == pytest.approx(0.6 * 8.93, abs=0.02)
    assert free.metrics["liftoff_speed_ms"] == pytest.approx(13.0 * 8.93 / 13.0 - 6.0, abs=0.05)
    # still air: the latch opens before lift = weight, so the chapter's condition decides
    heavy = run_takeoff("heavy", duration_s=1.0)
    unlatched = run_takeoff("heavy", duration_s=1.0, settings=RunSettings(release_speed_fraction=0))
    assert heavy.metrics["liftoff_distance_m"] == unlatched.metrics["liftoff_distance_m"]


def test_aborted_takeoff_is_retried_on_the_rails():
    from simulation.plant.wind import UniformHoldDisturbance
    from simulation.run import run_takeoff

    dist = UniformHoldDisturbance()
    run = run_takeoff("heavy", duration_s=30.0, seed=3, disturbance=dist)  # a downdraft seed
    assert len(run.events_of("takeoff_aborted")) == len(run.events_of("takeoff_retry")) >= 1
    assert run.outcome is Outcome.OK and run.events_of("liftoff")
    x = run.timeseries["slide_x_m"]
    assert x.min() >= -2.5 - 1e-9 and x.max() < 2.5
    assert run.invariants.energy_balance_rel_error < 1e-4
    never = run_takeoff("heavy", duration_s=5.0, seed=3, disturbance=dist,
                        settings=RunSettings(takeoff_retries=0))
    assert never.outcome is Outcome.NO_LIFTOFF


@pytest.mark.parametrize("name,wind", [("heavy", 0.0), ("light", 6.0)])
def test_takeoff_survives_the_campaign_gusts(name, wind):
    """The hardest cases of the chapter's disturbance (+/-1 m/s at zero wind for the heavy
    aircraft, +/-1.8 m/s on 6 m/s for the light one), five seeds each."""
    from simulation.plant.wind import UniformHoldDisturbance
    from simulation.run import run_takeoff

    for seed in range(5):
        run = run_takeoff(name, wind_ms=wind, duration_s=30.0, seed=seed,
                          disturbance=UniformHoldDisturbance())
        assert run.outcome is Outcome.OK, seed
        assert run.metrics["max_tension_N"] < 0.5 * run.metrics["breaking_tension_N"]
        assert run.invariants.passed


@settings(max_examples=12, deadline=None)
@given(wind=st.floats(min_value=0.0, max_value=8.0), name=st.sampled_from(["light", "heavy"]))
def test_property_steady_head_wind_takeoffs(wind, name):
    """Any steady head wind up to 8 m/s: lift-off at the same airspeed, no lateral motion,
    the slide on the rails, the tether intact, the invariants within tolerance."""
    from simulation.run import run_takeoff

    run = run_takeoff(name, wind_ms=wind, duration_s=8.0)
    m = run.metrics
    assert run.outcome is Outcome.OK
    v_still = 12.99 if name == "heavy" else 8.929
    release = 0.6 * v_still
    assert m["liftoff_speed_ms"] == pytest.approx(max(v_still - wind, release), abs=0.05)
    assert run.timeseries["slide_x_m"].max() < 2.5
    assert m["max_lateral_deviation_m"] < 1e-9
    assert m["max_tension_N"] < 0.5 * m["breaking_tension_N"]
    assert run.invariants.passed
