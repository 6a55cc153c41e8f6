"""The full cycle (issue 4): pattern, approach, landing on the rails, outcomes, the better
controllers, the touch-down event and a small campaign.

No number here is tuned to one seed: still-air cycles are deterministic and checked against
physical bounds; disturbed flights are checked over several seeds with loose bounds.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from simulation.campaign import campaign_tasks, flight_row, run_campaign
from simulation.control.pattern import pattern_geometry, turn_radius
from simulation.control.phases import Phase
from simulation.cycle import (
    CycleSettings,
    alignment_heading,
    classify_touchdown,
    cycle_design,
    glide_rise,
    go_around_reason,
    on_rails,
    run_flight,
)
from simulation.errors import SimulationParameterError
from simulation.plant import hybrid as H
from simulation.plant.airframe import FOAM_168, airframe_coefficients
from simulation.plant.presets import plant_preset


@pytest.fixture(scope="module")
def still_air_cycles():
    return {a: run_flight(a, 0.0, None, "chapter", "none") for a in ("light", "heavy")}


# ---- pattern ---------------------------------------------------------------------------------
def test_turn_radius_closed_form_and_heavier_turns_wider():
    assert turn_radius(10.0, math.radians(45.0), 9.81) == pytest.approx(100.0 / 9.81)
    light = cycle_design(plant_preset("light")).pattern
    heavy = cycle_design(plant_preset("heavy")).pattern
    assert heavy.turn_radius_m > 1.5 * light.turn_radius_m
    # wider and longer: the down-wind leg further out, the base further back
    assert heavy.corners[1].y_m > light.corners[1].y_m
    assert heavy.base_x_m < light.base_x_m


def test_pattern_is_a_rectangle_ending_on_the_rails_axis():
    g = pattern_geometry(20.0, altitude_m=25.0)
    (a, b, c, d) = g.corners
    assert a.y_m == 0.0 and d.y_m == 0.0 and a.x_m == b.x_m and c.x_m == d.x_m
    assert b.y_m == c.y_m == pytest.approx(80.0)
    assert all(w.radius_m == 20.0 and w.z_m == -25.0 for w in g.corners)
    assert d.x_m < g.aim_x_m - 25.0 / math.tan(math.radians(6.0))


# ---- full cycles in still air ----------------------------------------------------------------
@pytest.mark.parametrize("aircraft", ["light", "heavy"])
def test_still_air_cycle_lands_on_the_rails(still_air_cycles, aircraft):
    res = still_air_cycles[aircraft]
    plant = plant_preset(aircraft)
    m = res.metrics
    assert res.outcome.value == "landed"
    assert on_rails(plant, m["touchdown_x_m"], m["touchdown_y_m"])
    gs = plant.ground_station
    assert gs.rear_end_x_m <= m["slide_stop_x_m"] <= gs.front_end_x_m
    assert 0.0 < m["sink_rate_ms"] < CycleSettings().max_sink_rate_ms
    assert m["peak_tension_N"] < plant.tether.breaking_tension_N
    phases = [b for _, _, b, _ in res.settings["phases"]]
    assert phases == ["climb", "pattern", "approach", "final", "touchdown", "done"]
    # the energy balance closes over the whole cycle, capture included
    assert res.invariants.passed, res.invariants.as_dict()
    assert res.invariants.energy_balance_rel_error < 1e-4


def test_low_tension_flight_and_tether_follows_the_distance(still_air_cycles):
    for aircraft, res in still_air_cycles.items():
        df = res.timeseries
        flying = df[(df["phase"] == Phase.PATTERN.value)]
        weight = plant_preset(aircraft).aircraft.mass_kg * 9.81
        assert flying["tension_N"].median() < 0.25 * weight
        # taut most of the time; where slack (turning back towards the winch), little sag:
        # the paid-out length exceeds the straight line by under 2.5 %
        assert (flying["tension_N"] > 0).mean() > 0.9
        slack = flying["tether_paid_out_m"] - flying["tether_length_m"]
        assert (slack < 0.025 * flying["tether_length_m"]).all()
        dist = np.sqrt(flying["pX_m"] ** 2 + flying["pY_m"] ** 2 + flying["pZ_m"] ** 2)
        assert np.all(np.abs(flying["tether_paid_out_m"] - dist) < 0.1 * dist + 5.0)


def test_heavier_aircraft_flies_the_larger_pattern(still_air_cycles):
    lp = still_air_cycles["light"].metrics["max_tether_paid_out_m"]
    hp = still_air_cycles["heavy"].metrics["max_tether_paid_out_m"]
    assert hp > lp


# ---- outcomes ---------------------------------------------------------------------------------
def test_classification_of_constructed_touchdowns():
    plant, cs = plant_preset("light"), CycleSettings()
    assert classify_touchdown(plant, 0.0, 0.0, 0.5, cs) == "landed"
    assert classify_touchdown(plant, 2.49, -0.19, 0.5, cs) == "landed"
    assert classify_touchdown(plant, 2.6, 0.0, 0.5, cs) == "off_rails"
    assert classify_touchdown(plant, 0.0, 0.21, 0.5, cs) == "off_rails"
    assert classify_touchdown(plant, -3.0, 0.0, 0.5, cs) == "off_rails"
    assert classify_touchdown(plant, 0.0, 0.0, cs.max_sink_rate_ms + 0.1, cs) == "crash"


def test_timeout_is_an_outcome():
    res = run_flight("light", 0.0, None, "chapter", "none",
                     cycle=CycleSettings.from_flat(max_flight_s=20.0))
    assert res.outcome.value == "timeout"
    assert math.isnan(res.metrics["touchdown_x_m"])


def test_bad_arguments_name_the_argument():
    from simulation.errors import SimulationParameterError

    with pytest.raises(SimulationParameterError, match="controller"):
        run_flight("light", controller="pid")
    with pytest.raises(SimulationParameterError, match="disturbance"):
        run_flight("light", disturbance="gusty")


# ---- the touch-down event in the kernel -------------------------------------------------------
def _descending_state(p):
    x = np.zeros(H.NX)
    x[H.X_PX], x[H.X_PZ] = -1.0, -p[H.P_CG_H] - 0.05
    x[H.X_U], x[H.X_W] = 12.0, 0.0
    x[H.X_THETA] = -math.atan2(1.0, 12.0)  # 1 m/s down, body axis along the path
    x[H.X_U] = math.hypot(12.0, 1.0)
    x[H.X_TH2] = 0.3 / p[H.P_R2]
    return x


def test_touchdown_located_exactly_and_capture_conserves_momentum():
    plant = plant_preset("heavy")
    p = H.pack_plant(plant, 0.1, FOAM_168.slide_pitch_rad)
    coeffs = airframe_coefficients(FOAM_168)
    x = _descending_state(p)
    # tether slack and long enough that it plays no part
    x[H.X_TH1] = 50.0
    c = np.zeros(H.NC)
    c[H.C_TD_ARMED] = 1.0
    gain, xref, utrim, cs = np.zeros((4, 9)), np.zeros(9), np.zeros(4), np.zeros(H.NCS)
    wt, ww = np.array([0.0, 10.0]), np.zeros((2, 3))
    log = np.zeros((10, H.NLOG))
    t, mode, ev, _, steps = H.advance(x, 0.0, H.MODE_FREE, 1000, 2e-3, p, coeffs, c, gain, xref,
                                      utrim, cs, wt, ww, log, 0, 1000, 0)
    assert ev == H.EV_TOUCHDOWN and mode == H.MODE_FREE
    assert abs(H.touchdown_residual(x, p)) < 1e-9  # bisected to the cradle height
    assert 0.0 < t < 0.2
    vx = H.ground_velocity(x)[0]
    r1, r2 = p[H.P_R1], p[H.P_R2]
    m_s, m_w = p[H.P_MS] + p[H.P_J2] / r2**2, p[H.P_J1] / r1**2
    before = p[H.P_M] * vx + m_s * r2 * x[H.X_DTH2] + m_w * r1 * x[H.X_DTH1]
    e0 = H.mechanical_energy(x, p)
    de = H.capture_onto_slide(x, p)
    after = (p[H.P_M] + m_s + m_w) * r2 * x[H.X_DTH2]
    assert after == pytest.approx(before, rel=1e-12)
    assert de < 0.0 and x[H.X_WCAP] == pytest.approx(de)
    assert H.mechanical_energy(x, p) - e0 == pytest.approx(de)
    assert x[H.X_PX] == pytest.approx(H.slide_position(x, p) + p[H.P_CG_DX])
    assert H.tension_of(x, p) == 0.0


def test_touchdown_not_reported_unless_armed():
    plant = plant_preset("heavy")
    p = H.pack_plant(plant, 0.1, FOAM_168.slide_pitch_rad)
    coeffs = airframe_coefficients(FOAM_168)
    x = _descending_state(p)
    x[H.X_TH1] = 50.0
    c = np.zeros(H.NC)
    gain, xref, utrim, cs = np.zeros((4, 9)), np.zeros(9), np.zeros(4), np.zeros(H.NCS)
    wt, ww = np.array([0.0, 10.0]), np.zeros((2, 3))
    log = np.zeros((10, H.NLOG))
    *_, ev, _, _ = H.advance(x, 0.0, H.MODE_FREE, 1000, 2e-3, p, coeffs, c, gain, xref, utrim,
                             cs, wt, ww, log, 0, 1000, 0)
    assert ev == H.EV_GROUND  # it flew on to the ground


# ---- the better controllers -------------------------------------------------------------------
def test_scheduled_lqr_stable_at_every_design_point_and_continuous():
    d = cycle_design(plant_preset("heavy"), "scheduled")
    sch = d.schedule
    assert len(sch.airspeeds_ms) >= 5
    assert np.all(np.diff(sch.airspeeds_ms) > 0)
    assert np.all(sch.poles.real < 0.0)
    for v, k in zip(sch.airspeeds_ms, sch.gains, strict=True):
        np.testing.assert_allclose(sch.gain_at(v), k, rtol=1e-12, atol=1e-12)
    v = np.linspace(sch.airspeeds_ms[0] - 2, sch.airspeeds_ms[-1] + 2, 2001)
    ks = np.array([sch.gain_at(s) for s in v])
    jumps = np.abs(np.diff(ks, axis=0)).max()
    span = np.abs(ks).max()
    assert jumps < 0.01 * span  # no step anywhere on a 0.01 m/s grid
    np.testing.assert_allclose(sch.gain_at(0.0), sch.gains[0])
    np.testing.assert_allclose(sch.gain_at(1e3), sch.gains[-1])


@pytest.mark.parametrize("aircraft", ["light", "heavy"])
def test_chapter_lqr_is_its_cycle_weights_design_and_stable(aircraft):
    # one LQR for the whole cycle at the take-off run's trim, on the cycle's own weights
    # (tight heading and lateral velocity, a dearer rudder), rebuilt here from its parts
    from simulation.control.linearize import linearize
    from simulation.control.lqr import bryson_weights, lqr
    from simulation.run import RunSettings, design_controllers, lqr_input_scales

    plant = plant_preset(aircraft)
    cs = CycleSettings()
    d = cycle_design(plant, "chapter")
    takeoff = design_controllers(plant, RunSettings())
    np.testing.assert_allclose(d.setup.trim.input, takeoff.trim.input)
    assert d.setup.trim.airspeed_ms == takeoff.trim.airspeed_ms
    p = H.pack_plant(plant, takeoff.ground_station.initial_slack_m, FOAM_168.slide_pitch_rad)
    a, b = linearize(p, airframe_coefficients(FOAM_168), takeoff.trim)
    inputs = list(lqr_input_scales(plant))
    inputs[2] = cs.chapter.rudder_scale_rad
    expected = lqr(a, b, *bryson_weights(cs.chapter.state_scales, inputs))
    np.testing.assert_allclose(d.setup.lqr.gain, expected.gain, rtol=1e-10, atol=1e-12)
    assert np.all(d.setup.lqr.poles.real < 0.0)
    # the dearer rudder keeps the fastest oscillatory pole below 30 rad/s (with the take-off's
    # rudder weight the heavy aircraft's was at 37 rad/s and its yaw went into a rudder-
    # saturated limit cycle in fast gusts)
    oscillatory = d.setup.lqr.poles[np.abs(d.setup.lqr.poles.imag) > 1e-6]
    assert np.abs(oscillatory).max() < 30.0
    assert d.setup.guidance.max_heading_error_rad == cs.chapter.heading_error_rad
    loose = cycle_design(plant, "chapter", cycle=CycleSettings.from_flat(chapter_state_scales=None,
                                                               chapter_rudder_scale_rad=None))
    np.testing.assert_allclose(loose.setup.lqr.gain, takeoff.lqr.gain)


def test_better_controllers_do_not_depend_on_the_chapter_settings():
    plant = plant_preset("heavy")
    other = CycleSettings.from_flat(chapter_state_scales=None, chapter_heading_error_rad=None,
                          chapter_rudder_scale_rad=None, k_align=4.0, aim_lead_m=1.5)
    for controller in ("scheduled", "scheduled+go-around"):
        a, b = cycle_design(plant, controller), cycle_design(plant, controller, cycle=other)
        np.testing.assert_array_equal(a.setup.lqr.gain, b.setup.lqr.gain)
        assert a.setup.guidance == b.setup.guidance and a.pattern == b.pattern
        np.testing.assert_array_equal(a.schedule.gains, b.schedule.gains)
        np.testing.assert_array_equal(a.final_schedule.gains, b.final_schedule.gains)


def test_a_design_flies_only_the_controller_it_was_made_for():
    d = cycle_design(plant_preset("light"), "chapter")
    with pytest.raises(SimulationParameterError, match="design"):
        run_flight("light", 0.0, None, "scheduled", "none", design=d)
    with pytest.raises(SimulationParameterError, match="chapter_state_scales"):
        CycleSettings.from_flat(chapter_state_scales=(1.0, 0.2, 1.0))


def test_chapter_controller_lands_on_the_rails_over_fresh_seeds():
    # Table 20.3: the light aircraft always on the rails, the heavy one without failures at
    # 4 m/s (its rare misses are short landings, so off the rails is allowed there); seeds
    # from a master seed used nowhere else, in the campaign's gusts (2-s uniform samples)
    from simulation.campaign import derive_seeds

    plant = plant_preset("light")
    gs = plant.ground_station
    ys = []
    for wind in (0.0, 6.0):
        for seed in derive_seeds(8675309, 3):
            r = run_flight("light", wind, seed, "chapter")
            assert r.outcome.value == "landed", (wind, seed, r.outcome)
            assert gs.rear_end_x_m <= r.metrics["touchdown_x_m"] <= gs.front_end_x_m
            ys.append(r.metrics["touchdown_y_m"])
    assert np.std(ys) < 0.1 and np.all(np.abs(ys) <= 0.5 * gs.rails_width_m)
    for seed in derive_seeds(8675309, 3):
        r = run_flight("heavy", 4.0, seed, "chapter")
        assert r.outcome.value in ("landed", "off_rails"), (seed, r.outcome)
        assert abs(r.metrics["touchdown_y_m"]) <= 0.5 * gs.rails_width_m


def test_chapter_controller_has_no_schedule():
    assert cycle_design(plant_preset("light"), "chapter").schedule is None


def test_go_around_monitor_on_constructed_approaches():
    plant = plant_preset("light")
    cs = CycleSettings()
    d = cycle_design(plant, "scheduled+go-around")
    aim_x, aim_z = d.pattern.aim_x_m, d.pattern.aim_z_m
    x = np.zeros(H.NX)
    x[H.X_PX] = cs.station.catch_x_m - 0.5 * (cs.go_around.window_m + cs.go_around.last_m)
    x[H.X_PZ] = aim_z - glide_rise(cs, aim_x - x[H.X_PX])  # on the line (no flare given)
    x[H.X_U] = 14.0  # along X, level attitude

    def why(airspeed=14.0):
        return go_around_reason(x, plant, cs, d, airspeed, d.stall_alpha_rad, 0, 0, 0)

    assert why() == ""
    x[H.X_PY] = 0.9 * cs.go_around.y_m  # inside the lateral limit
    assert why() == ""
    x[H.X_PY] = 1.1 * cs.go_around.y_m  # beyond it
    assert "Y" in why()
    x[H.X_PY], x[H.X_PZ] = 0.0, x[H.X_PZ] - 0.5  # half a metre above the glide line
    assert "glide line" in why()
    x[H.X_PX] = cs.station.catch_x_m - 0.5 * cs.go_around.last_m  # past the decision point
    assert why() == ""
    assert "stall" in why(0.9 * d.stall_speed_ms)


def test_go_around_triggers_and_is_bounded():
    # a monitor that rejects every approach: the aircraft goes around the stated number of times
    # and then, told not to give up (the default aborts: test_protections.py), lands regardless
    cs = CycleSettings.from_flat(go_around_y_m=-1.0, max_go_arounds=1, abort_after_go_arounds=False)
    res = run_flight("light", 0.0, None, "scheduled+go-around", "none", cycle=cs)
    assert res.metrics["go_arounds"] == 1
    assert len(res.events_of("go_around")) == 1
    phases = [b for _, _, b, _ in res.settings["phases"]]
    assert "go_around" in phases and phases.index("go_around") < phases.index("done")
    assert res.outcome.value == "landed"
    assert res.invariants.passed


def test_alignment_law_converges_and_is_bounded():
    assert alignment_heading(-100.0, 0.0, 0.0, 0.0, 1.0, 20.0) == 0.0
    right = alignment_heading(-100.0, 2.0, 0.0, 0.0, 1.0, 20.0)
    assert right < 0.0  # right of the axis: steer left
    assert abs(alignment_heading(-0.1, 0.5, 0.0, 0.0, 1.0, 20.0)) < math.atan(1.0 / 20.0) + 1e-12


# ---- disturbed flights and a small campaign ---------------------------------------------------
def test_disturbed_flights_over_several_seeds():
    rows = [flight_row("light", 2.0, s, "scheduled") for s in range(4)]
    df = pd.DataFrame(rows)
    assert set(df["outcome"]) <= {"landed", "off_rails", "stall", "crash", "tether_break",
                                  "timeout"}
    assert (df["outcome"].isin(["landed", "off_rails"])).sum() >= 2
    down = df.dropna(subset=["touchdown_x_m"])
    assert np.all(np.abs(down["touchdown_y_m"]) < 3.0)
    assert np.all(down["landing_speed_ms"].between(3.0, 25.0))
    assert np.all(df["energy_balance_rel_error"] < 1e-4)  # campaigns: below 1e-5


def test_small_campaign_parallel_and_reproducible():
    tasks = campaign_tasks(["light", "heavy"], [0.0, 4.0], 4, master_seed=11, controller="chapter")
    a = run_campaign(tasks, workers=2)
    b = run_campaign(tasks, workers=2)
    pd.testing.assert_frame_equal(a.flights, b.flights)
    assert len(a.flights) == 16 and not a.partial
    assert list(a.summary["flights"]) == [4, 4, 4, 4]
    s = a.summary
    assert np.allclose(s.landed_pct + s.off_rails_pct + s.failure_pct, 100.0)
    assert np.all(a.flights["energy_balance_rel_error"] < 1e-4)


# ---- the final's lateral tracker and the approach tension --------------------------------------
def test_lateral_position_model_matches_the_ground_track_kinematics():
    from simulation.control.linearize import linearize
    from simulation.control.schedule import lateral_position_model

    d = cycle_design(plant_preset("light"), "scheduled")
    trim = d.setup.trim
    p = H.pack_plant(plant_preset("light"), d.setup.ground_station.initial_slack_m,
                     FOAM_168.slide_pitch_rad)
    a, b = linearize(p, airframe_coefficients(FOAM_168), trim)
    aa, bb = lateral_position_model(a, b, trim.state)
    # dY/dt of the full kinematics, by central differences in every one of the 9 states
    from simulation.control.linearize import AIRCRAFT_STATES

    for j, i in enumerate(AIRCRAFT_STATES):
        xp, xm = trim.state.copy(), trim.state.copy()
        xp[i] += 1e-6
        xm[i] -= 1e-6
        dydt = (H.ground_velocity(xp)[1] - H.ground_velocity(xm)[1]) / 2e-6
        assert aa[9, j] == pytest.approx(dydt, rel=1e-6, abs=1e-9), j
    assert aa[10, 9] == 1.0 and not bb[9:].any()
    np.testing.assert_array_equal(aa[:9, :9], a)


@pytest.mark.parametrize("aircraft", ["light", "heavy"])
def test_final_lqr_is_stable_and_returns_to_the_axis(aircraft):
    from scipy.linalg import expm

    from simulation.control.linearize import linearize
    from simulation.control.schedule import lateral_position_model

    plant = plant_preset(aircraft)
    d = cycle_design(plant, "scheduled+go-around")
    f = d.final_schedule
    assert f.position_gains.shape == (len(f.airspeeds_ms), 4, 2)
    assert np.all(f.poles.real < 0.0)
    # the closed loop at the trim: released 1 m off the axis, back within 1 cm after 10 s
    trim = d.setup.trim
    p = H.pack_plant(plant, d.setup.ground_station.initial_slack_m, FOAM_168.slide_pitch_rad)
    a, b = linearize(p, airframe_coefficients(FOAM_168), trim)
    aa, bb = lateral_position_model(a, b, trim.state)
    k = np.hstack([f.gain_at(trim.airspeed_ms), f.position_gain_at(trim.airspeed_ms)])
    x0 = np.zeros(11)
    x0[9] = 1.0
    xt = expm((aa - bb @ k) * 10.0) @ x0
    assert abs(xt[9]) < 0.01


class CrossWind:
    """A steady 1 m/s wind across the rails (towards +Y), all flight long."""

    def table(self, times_s, nominal_ms, rng):
        w = np.zeros((len(times_s), 3))
        w[:, 1] = 1.0
        return w


def test_chapter_lqr_on_the_ground_lateral_velocity_resists_a_cross_wind():
    # the chapter's LQR tracks the state's velocity, over the ground: a drift is an error it
    # corrects; on the sideslip alone the heading law drifted more than a metre off the axis
    on = run_flight("light", 0.0, 0, "chapter", CrossWind())
    off = run_flight("light", 0.0, 0, "chapter", CrossWind(),
                     cycle=CycleSettings.from_flat(chapter_ground_lateral_velocity=False))
    assert on.outcome.value == "landed"
    assert abs(on.metrics["touchdown_y_m"]) < 0.5 * abs(off.metrics["touchdown_y_m"])


def test_steady_cross_wind_final_crabs_and_holds_the_axis():
    res = run_flight("light", 0.0, 0, "scheduled+go-around", CrossWind())
    m = res.metrics
    assert res.outcome.value == "landed"
    assert abs(m["touchdown_y_m"]) < 0.05
    df = res.timeseries
    final = df[df["phase"] == Phase.FINAL.value]
    last = final.iloc[-20:]
    # crabbed into the wind: the nose points left of the track by about asin(1 / V)
    crab = -np.arcsin(1.0 / last["airspeed_ms"])
    psi = (last["psi_rad"] + np.pi) % (2 * np.pi) - np.pi
    assert np.all(np.abs(psi - crab) < math.radians(2.0))


def test_final_lqr_brings_a_large_offset_back_in_the_full_model():
    # a long final that starts metres off the axis (the aileron saturates at ~0.2 m of offset)
    res = run_flight("light", 0.0, None, "scheduled", "none",
                     cycle=CycleSettings.from_flat(final_distance_m=330.0))
    df = res.timeseries
    final = df[df["phase"] == Phase.FINAL.value]
    assert abs(final["pY_m"].iloc[0]) > 1.0
    assert res.outcome.value == "landed"
    assert abs(res.metrics["touchdown_y_m"]) < 0.02


def test_approach_tension_released_by_a_go_around_and_pattern_checked():
    # aborts the first final
    cs = CycleSettings.from_flat(go_around_stall_margin=3.0, max_go_arounds=1,
                                 abort_after_go_arounds=False)
    res = run_flight("heavy", 0.0, None, "scheduled+go-around", "none", cycle=cs)
    assert res.metrics["go_arounds"] == 1 and res.outcome.value == "landed"
    df = res.timeseries
    weight = plant_preset("heavy").aircraft.mass_kg * 9.81
    second = df[(df["phase"] == Phase.PATTERN.value)
                & (df.index > res.events_of("go_around")[0].t_s)]
    # the circuit flown again at the flight's tension (10 % of the weight), not the approach's
    assert second["tension_N"].median() == pytest.approx(0.1 * weight, rel=0.3)
    with pytest.raises(Exception, match="approach_range_fraction"):
        cycle_design(plant_preset("heavy"), "chapter", cycle=CycleSettings.from_flat(
            approach_range_fraction=0.99))


def test_approach_tension_is_low_and_the_glide_keeps_the_trim_speed():
    # the tether pulls the gliding aircraft towards the rails; at the flight's tension that
    # pull exceeded the drag left on the 4.5-deg glide and the aircraft sped up by 40 %
    cs = CycleSettings()
    for aircraft in ("light", "heavy"):
        plant = plant_preset(aircraft)
        res = run_flight(aircraft, 0.0, None, "scheduled+go-around", "none")
        d = cycle_design(plant, "scheduled+go-around")
        df = res.timeseries
        glide = df[df["phase"].isin([Phase.APPROACH.value, Phase.FINAL.value])]
        glide = glide[glide["tether_paid_out_m"] < d.approach_range_m]
        weight = plant.aircraft.mass_kg * plant.environment.gravity_m_s2
        assert glide["tension_N"].median() == pytest.approx(cs.approach.tension_fraction * weight,
                                                            rel=0.3)
        assert (glide["tension_N"] > 0).mean() > 0.9  # still taut
        v_trim = d.setup.trim.airspeed_ms
        assert glide["airspeed_ms"].max() < 1.15 * v_trim
        assert res.outcome.value == "landed"
        # the glide line is met from below: the approach never climbs above the circuit
        # (climbing to the line, the heavy aircraft rose 7 m and slowed to 12.5 m/s in its turn)
        approach = df[df["phase"].isin([Phase.APPROACH.value, Phase.FINAL.value])]
        assert approach["altitude_m"].max() < cs.circuit.pattern_altitude_m + 0.5
        assert approach["airspeed_ms"].min() > 0.9 * v_trim  # before: 0.85 (heavy)


def test_blown_backwards_the_approach_keeps_the_nose_at_the_rails():
    # a 9 m/s head wind (the light aircraft's airspeed is 10.2 m/s) pushes it backwards over
    # the ground: that is not flying away, and it must not turn its back on the rails (the
    # turn-back rule looked at the ground speed alone and turned it 274 deg away)
    r = run_flight("light", 9.0, 3, "scheduled+go-around", "dryden")
    df = r.timeseries
    gliding = df["phase"].isin([Phase.APPROACH.value, Phase.FINAL.value])
    heading = (df["psi_rad"] + math.pi) % (2 * math.pi) - math.pi
    # each approach from the end of its turn onto the rails' axis (in a tail wind the base
    # corner is switched early, and an approach may begin still turning off the down-wind leg)
    aligned = []
    for _, h in heading[gliding].groupby((~gliding).cumsum()[gliding]):
        aligned.append(h[(h.abs() < 0.3).cummax()])
    aligned = pd.concat(aligned)
    assert len(aligned) and aligned.abs().max() < 1.0


def test_best_controller_lands_on_the_rails_over_fresh_seeds():
    # seeds derived from a master seed used nowhere else; loose bounds, many seeds in the
    # campaign benchmark
    from simulation.campaign import derive_seeds

    for aircraft, wind in (("light", 6.0), ("heavy", 4.0)):
        for seed in derive_seeds(20261212, 3):
            r = run_flight(aircraft, wind, seed, "scheduled+go-around")
            assert r.outcome.value == "landed", (aircraft, wind, seed, r.outcome)
            assert abs(r.metrics["touchdown_y_m"]) < 0.1
            assert r.invariants.passed


def test_design_is_shared_between_flights_but_never_changed_by_one():
    # run_flight caches the design per process; a flight must not write into it
    from simulation.cycle.design import cached_design
    from simulation.settings import RunSettings

    plant = plant_preset("light")
    settings, cs = RunSettings(log_every=10), CycleSettings()
    d = cached_design(plant, "scheduled+go-around", settings, cs)
    before = d.setup.lqr.gain.copy()
    first = run_flight("light", 2.0, 3, "scheduled+go-around")
    assert cached_design(plant, "scheduled+go-around", settings, cs) is d
    np.testing.assert_array_equal(d.setup.lqr.gain, before)
    again = run_flight("light", 2.0, 3, "scheduled+go-around")
    pd.testing.assert_frame_equal(first.timeseries, again.timeseries)


def test_custom_aircraft_with_a_larger_wing_flies_its_own_airframe():
    from simulation.plant.presets import custom_plant

    plant, airframe = custom_plant("light", mass_kg=2.0, wingspan_m=2.1)
    res = run_flight("light", 0.0, None, "scheduled+go-around", "none", plant=plant,
                     airframe=airframe)
    assert res.outcome.value == "landed"
    d = cycle_design(plant, "scheduled+go-around", airframe=airframe)
    # its trim airspeed follows its own wing loading: sqrt(2 m g / (rho S C_L))
    v = math.sqrt(2 * 2.0 * 9.81 / (1.2 * airframe.area_m2 * 0.6))
    assert d.setup.trim.airspeed_ms == pytest.approx(v, rel=0.01)
    assert res.metrics["turn_radius_m"] == pytest.approx(d.pattern.turn_radius_m)


def test_alpha_protection_lowers_the_pitch_reference_only_near_the_stall():
    from simulation.cycle import alpha_protected_pitch

    stall, margin = math.radians(12.0), math.radians(4.0)
    # far from the stall: the reference is untouched
    assert alpha_protected_pitch(0.1, 0.05, math.radians(5.0), stall, margin) == 0.1
    # 2 deg into the margin: the reference drops 2 deg below the present pitch
    ref = alpha_protected_pitch(0.1, 0.05, math.radians(10.0), stall, margin)
    assert ref == pytest.approx(0.05 - math.radians(2.0))
    # a reference already lower stays
    assert alpha_protected_pitch(-0.2, 0.05, math.radians(10.0), stall, margin) == -0.2
