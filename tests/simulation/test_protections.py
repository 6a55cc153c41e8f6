"""The better controllers' protections beyond the envelope (issue 17): the latch, the flare,
the gust margin, and the safe give-ups that end a flight ``aborted``."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simulation.control.gusts import GustMonitor, record_sigma
from simulation.cycle import CycleSettings, cycle_design, flare_angle, glide_rise, run_flight
from simulation.errors import SimulationParameterError
from simulation.plant.presets import plant_preset
from simulation.plant.wind import UniformHoldDisturbance, WindField
from simulation.result import Outcome
from simulation.settings import RunSettings

BEST = "scheduled+go-around"


def test_glide_path_is_continuous_and_shallow_over_the_flare():
    cycle = CycleSettings()
    flare = flare_angle(cycle, 15.0)
    # the flare sinks flare_sink_rate_ms at the ground speed, never steeper than the glide
    assert 15.0 * math.tan(flare) == pytest.approx(cycle.glide.flare_sink_rate_ms)
    assert flare_angle(cycle, 2.0) == cycle.glide.glide_angle_rad
    d_f, t_f = cycle.glide.flare_distance_m, math.tan(flare)
    t_g = math.tan(cycle.glide.glide_angle_rad)
    assert glide_rise(cycle, 0.0, flare) == 0.0
    assert glide_rise(cycle, 0.5 * d_f, flare) == pytest.approx(0.5 * d_f * t_f)
    below, above = glide_rise(cycle, d_f - 1e-9, flare), glide_rise(cycle, d_f + 1e-9, flare)
    assert above == pytest.approx(below, abs=1e-8)
    assert glide_rise(cycle, d_f + 30.0, flare) - glide_rise(cycle, d_f, flare) == \
        pytest.approx(30.0 * t_g)
    assert glide_rise(cycle, 40.0) == pytest.approx(40.0 * t_g)  # no flare: one line


def test_gust_monitor_converges_to_the_turbulence_intensity():
    wind = WindField(6.0, UniformHoldDisturbance(fraction=0.3, period_s=0.5))
    t, w = wind.table(3000.0, np.random.default_rng(4))
    # uniform samples within +/-1.8 m/s: sigma of the knots sqrt(3) / 3 x 1.8, a little less
    # between them (the cosine blend of two independent samples)
    sigma = record_sigma(t, w)
    assert 0.75 < sigma / (1.8 / math.sqrt(3.0)) < 1.0
    monitor = GustMonitor()
    monitor.start(-6.0, 0.0, 0.0)
    estimates = [monitor.update(wx, wy, 0.04) for wx, wy in w[::1, :2][:60_000]]
    assert np.mean(estimates[10_000:]) == pytest.approx(sigma, rel=0.15)
    assert record_sigma(t, np.tile([-6.0, 0.0, 0.0], (len(t), 1))) == 0.0


def test_latch_holds_the_aircraft_until_most_of_its_lift_off_airspeed():
    plant = plant_preset("light")
    settings = RunSettings(log_every=1)
    design = cycle_design(plant, BEST, settings, CycleSettings.from_flat(max_flight_s=1.0))
    v_lo = design.setup.release_speed_ms / settings.release_speed_fraction
    latch = CycleSettings().protection.release_airspeed_fraction * v_lo
    lifts = []
    for seed in range(4):
        res = run_flight("light", 0.0, seed, BEST, "dryden", w20_ms="light", settings=settings,
                         cycle=CycleSettings.from_flat(max_flight_s=30.0))
        t_lift = next(e for e in res.events if e.kind == "liftoff").t_s
        ts = res.timeseries
        # the airspeed (its along-rails part is what the latch reads) when the latch opened
        lifts.append(float(ts.loc[ts.index >= t_lift - 1e-9, "airspeed_ms"].iloc[0]))
    assert min(lifts) >= latch - 0.05, (lifts, latch)


def test_flare_lowers_the_sink_rate_at_touch_down():
    flare = run_flight("heavy", 0.0, 1, BEST, "none")
    straight = run_flight("heavy", 0.0, 1, BEST, "none",
                          cycle=CycleSettings.from_flat(flare_distance_m=0.0))
    assert flare.outcome is Outcome.LANDED and straight.outcome is Outcome.LANDED
    v = flare.metrics["landing_speed_ms"]
    # the sink rate follows the line flown at the last metres: the flare's sink rate
    assert flare.metrics["sink_rate_ms"] == pytest.approx(CycleSettings().glide.flare_sink_rate_ms,
                                                          rel=0.35)
    v = straight.metrics["landing_speed_ms"]
    assert straight.metrics["sink_rate_ms"] == pytest.approx(
        v * math.tan(math.radians(4.5)), rel=0.35)
    assert flare.metrics["sink_rate_ms"] < 0.7 * straight.metrics["sink_rate_ms"]


def test_gust_margin_raises_the_airspeed_with_the_measured_turbulence():
    # an option, off by default (CycleSettings.gust_margin_sigmas says why)
    assert CycleSettings().gusts.gust_margin_sigmas == 0.0
    on = CycleSettings.from_flat(max_flight_s=60.0, gust_margin_sigmas=2.5)
    calm = run_flight("light", 6.0, 3, BEST, "none", cycle=on)
    gusty = run_flight("light", 6.0, 3, BEST, "uniform", gust_period_s=0.5, cycle=on)
    none = run_flight("light", 6.0, 3, BEST, "uniform", gust_period_s=0.5,
                      cycle=CycleSettings.from_flat(max_flight_s=60.0))

    def pattern_speed(res):
        ts = res.timeseries
        return ts.loc[ts["phase"] == "pattern", "airspeed_ms"].mean()

    cap = CycleSettings().gusts.gust_margin_max_factor
    assert pattern_speed(gusty) > pattern_speed(none) + 0.4
    assert pattern_speed(gusty) < cap * pattern_speed(calm) + 0.5


def test_go_arounds_past_the_allowed_end_the_flight_aborted_at_the_pattern():
    # every final is off its glide line by more than 0 m: each approach goes around
    picky = CycleSettings.from_flat(go_around_dh_m=0.0, max_go_arounds=1)
    res = run_flight("heavy", 2.0, 5, BEST, "uniform", cycle=picky)
    assert res.outcome is Outcome.ABORTED
    kinds = [e.kind for e in res.events]
    assert kinds.count("go_around") == 2 and kinds[-1] == "aborted"
    assert res.events_of("aborted")[0].data["altitude_m"] >= 0.8 * picky.circuit.pattern_altitude_m
    assert res.metrics["go_arounds"] == 2
    # without the give-up the last approach lands regardless (the earlier behaviour)
    regardless = run_flight("heavy", 2.0, 5, BEST, "uniform",
                            cycle=CycleSettings.from_flat(go_around_dh_m=0.0, max_go_arounds=1,
                                                abort_after_go_arounds=False))
    assert regardless.outcome is not Outcome.ABORTED
    assert [e.kind for e in regardless.events].count("go_around") == 1


def test_a_take_off_given_up_on_the_rails_is_aborted_not_a_crash():
    # a latch that never opens: every run stops on the rails
    res = run_flight("light", 0.0, 2, BEST, "none",
                     cycle=CycleSettings.from_flat(release_airspeed_fraction=3.0,
                                                   takeoff_retries=1))
    assert res.outcome is Outcome.ABORTED
    assert res.metrics["takeoff_retries"] == 1
    assert [e.kind for e in res.events][-1] == "no_liftoff"


def test_launch_is_refused_beyond_the_turbulence_limit_only():
    from simulation.turbulence import Turbulence

    limit = CycleSettings().gusts.launch_gust_limit_ms
    refused = run_flight("heavy", 0.0, 11, BEST, "dryden", w20_ms="moderate")
    assert refused.outcome is Outcome.ABORTED
    event = refused.events[0]
    assert event.kind == "launch_refused" and event.data["gust_sigma_ms"] > limit
    assert len(refused.events) == 1 and refused.metrics["flight_time_s"] == 0.0
    # the record the decision reads is an independent one of the same turbulence: light
    # turbulence's stays below the limit (the limit lies between the levels' records)
    light = WindField(0.0, Turbulence("dryden", w20_ms="light").disturbance())
    moderate = WindField(0.0, Turbulence("dryden", w20_ms="moderate").disturbance())
    record = CycleSettings().gusts.gust_record_s
    for seed in range(40):
        rng = [seed, 0x6775]
        assert record_sigma(*light.table(record, np.random.default_rng(rng))) < limit
        assert record_sigma(*moderate.table(record, np.random.default_rng(rng))) > limit
    # the limit off: it launches
    flown = run_flight("heavy", 0.0, 11, BEST, "dryden", w20_ms="moderate",
                       cycle=CycleSettings.from_flat(launch_gust_limit_ms=0.0, max_flight_s=20.0))
    assert "launch_refused" not in [e.kind for e in flown.events]
    # the chapter controller has no launch decision
    chapter = run_flight("heavy", 0.0, 11, "chapter", "dryden", w20_ms="moderate",
                         cycle=CycleSettings.from_flat(max_flight_s=20.0))
    assert chapter.events[0].kind != "launch_refused"


def test_the_launch_limit_can_be_overridden_from_a_campaign_and_is_checked():
    from simulation.campaign import campaign_tasks, flight_row, run_campaign
    from simulation.settings import with_launch_limit
    from simulation.turbulence import LEVELS_W20_MS

    tasks = campaign_tasks(["light"], [0.0], 1, 3, BEST, "dryden",
                           w20s_ms=[LEVELS_W20_MS["moderate"]], launch_gust_limit_ms=10.0)
    assert tasks[0].launch_gust_limit_ms == 10.0
    row = run_campaign(tasks, workers=1).flights.iloc[0]
    assert "launch_gust_limit_ms" not in row  # the campaign's, not each row's
    default = flight_row("light", 0.0, tasks[0].seed, BEST, "dryden", w20_ms=tasks[0].w20_ms)
    assert default["outcome"] == "aborted" and row["outcome"] != "aborted"
    assert with_launch_limit(None, None) == CycleSettings()
    with pytest.raises(SimulationParameterError, match="launch_gust_limit_ms"):
        CycleSettings.from_flat(launch_gust_limit_ms=-1.0)


def test_energy_protection_trades_height_for_speed_in_the_far_turn():
    # still air: the tether's drag across the base leg saturates the light aircraft's thrust;
    # holding its height it slowed to 7.8 m/s (stall 6.3 m/s); with the protection it dips
    # less and descends instead, never below 0.8 of the circuit's altitude while it applies
    def circuit_of(cycle):
        res = run_flight("light", 0.0, None, BEST, "none", cycle=cycle)
        ts = res.timeseries
        high = ts[ts["phase"].isin(["pattern", "approach"]) & (ts["altitude_m"] > 20.0)]
        return res, high["airspeed_ms"].min()

    on, v_on = circuit_of(CycleSettings())
    off, v_off = circuit_of(CycleSettings.from_flat(energy_speed_fraction=0.0))
    assert on.outcome is Outcome.LANDED and off.outcome is Outcome.LANDED
    assert v_on > v_off + 0.4
    pattern = on.timeseries[on.timeseries["phase"] == "pattern"]
    assert pattern["altitude_m"].iloc[len(pattern) // 4:].min() > 0.8 * 25.0 - 0.5


def test_energy_protection_never_climbs_short_of_speed_and_fades_its_dive_at_the_floor():
    """``energy_pitch_cap``: no ceiling at speed; short of it, the level trim's pitch at and
    below the floor (no climb: the glide law once pitched the light aircraft up at 1.4 rad/s
    there to regain its line, and it stalled), the full dive above the fade band, and in
    between a ceiling continuous in height (no pitch step when the floor is crossed)."""
    from simulation.cycle import energy_pitch_cap

    cycle = CycleSettings()
    trim, v_e = 0.05, 9.0
    floor, band = cycle.energy.floor_fraction, cycle.energy.fade_fraction
    assert energy_pitch_cap(cycle, 9.5, v_e, 1.0, trim) == math.inf
    for airspeed in (8.9, 8.0, 6.0):
        dive = min(cycle.energy.pitch_gain * (v_e - airspeed), cycle.energy.max_pitch_rad)
        assert energy_pitch_cap(cycle, airspeed, v_e, 1.0, trim) == pytest.approx(trim - dive)
        for h in (0.0, 0.3, floor):
            assert energy_pitch_cap(cycle, airspeed, v_e, h, trim) == pytest.approx(trim)
        heights = np.linspace(floor - 0.05, floor + band + 0.05, 401)
        caps = np.array([energy_pitch_cap(cycle, airspeed, v_e, h, trim) for h in heights])
        assert np.all(np.diff(caps) <= 1e-12)  # falls with height, from trim to trim - dive
        assert np.max(np.abs(np.diff(caps))) <= dive / band * (heights[1] - heights[0]) + 1e-12
    # a band of 0: the dive stops at the floor itself
    sharp = CycleSettings.from_flat(energy_fade_fraction=0.0)
    assert energy_pitch_cap(sharp, 8.0, v_e, floor + 1e-6, trim) < trim
    assert energy_pitch_cap(sharp, 8.0, v_e, floor, trim) == trim
    for bad in (-0.1, math.nan, 1.5):
        with pytest.raises(SimulationParameterError, match="energy_fade_fraction"):
            CycleSettings.from_flat(energy_fade_fraction=bad)


def _final_height_error(cycle, aircraft, seed):
    """RMS height off the glide line (with its flare) over the final, down to 15 m before the
    aim point, in 0.5-s gusts at zero wind (+/-1 m/s in each direction) [m]."""
    res = run_flight(aircraft, 0.0, seed, BEST, "uniform", gust_period_s=0.5, cycle=cycle)
    d = cycle_design(plant_preset(aircraft), BEST)
    flare = flare_angle(cycle, d.setup.trim.airspeed_ms)
    ts = res.timeseries
    fin = ts[(ts["phase"] == "final") & (ts["pX_m"] < d.pattern.aim_x_m - 15.0)]
    line = np.array([d.pattern.aim_z_m - glide_rise(cycle, d.pattern.aim_x_m - px, flare)
                     for px in fin["pX_m"]])
    return float(np.sqrt(np.mean((fin["pZ_m"].to_numpy() - line) ** 2)))


@pytest.mark.parametrize("aircraft", ["light", "heavy"])
def test_vertical_gust_feedforward_holds_the_glide_line(aircraft):
    # pitching with the measured vertical gust (w / V) keeps the angle of attack, so the lift
    # and the path over the ground: the height error in the final shrinks
    seeds = (11, 12, 13)
    on = np.mean([_final_height_error(CycleSettings(), aircraft, s) for s in seeds])
    no_ff = CycleSettings.from_flat(vertical_gust_feedforward=0.0)
    off = np.mean([_final_height_error(no_ff, aircraft, s) for s in seeds])
    assert on < 0.85 * off, (on, off)


def test_feedforward_phases_are_checked():
    with pytest.raises(SimulationParameterError, match="vertical_gust_feedforward_phases"):
        CycleSettings.from_flat(vertical_gust_feedforward_phases=("finale",))


def test_vertical_gust_feedforward_keeps_the_take_off_off_the_ground():
    # just off the rails a down-gust took the light aircraft's angle of attack below zero
    # while its LQR pitched up slowly, and it sank back: pitching with w / V in the climb
    from simulation.campaign import derive_seeds

    def crashes(cycle):
        return sum(run_flight("light", 6.0, s, BEST, "uniform", gust_period_s=0.5,
                              settings=RunSettings(log_every=100), cycle=cycle).outcome
                   is Outcome.CRASH for s in derive_seeds(24680, 40))

    short = CycleSettings.from_flat(max_flight_s=4.0)
    without = crashes(CycleSettings.from_flat(max_flight_s=4.0, vertical_gust_feedforward_phases=(
        "pattern", "approach", "final", "go_around")))
    assert crashes(short) == 0 and without >= 1
