"""A sized design made a plant (simulation.plant.scaling): the rules, the take-off they give,
the landing, and the errors of a design that cannot be flown.

The designs come as the sizing's rows (``sizing.sweep``), as ``python -m sizing sweep --format
json`` prints them; the tests size them here (the simulation package itself never imports
sizing).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from simulation.analytic import design_comparison, takeoff_comparison
from simulation.control.linearize import linearize
from simulation.control.schedule import steady_turn_bank
from simulation.cycle import cycle_design, run_flight
from simulation.errors import SimulationParameterError
from simulation.plant import hybrid as H
from simulation.plant.airframe import FOAM_168, airframe_coefficients, cl_max, lift_coefficient
from simulation.plant.presets import plant_preset
from simulation.plant.scaling import (
    DesignError,
    DesignInputs,
    ScalingRules,
    _travel_to_speed,
    plant_for_design,
    scaled_airframe,
)
from simulation.run import design_controllers, run_takeoff
from sizing import SizingInputs, sweep

#: Table 20.1: span -> c_v [kg/s] (w_l 15 kg/m2, L 12 m, the other inputs the defaults)
TABLE_20_1 = {5.0: 0.1, 10.0: 0.3, 20.0: 1.0}


def sized_row(**inputs) -> dict:
    return sweep(SizingInputs(**inputs)).iloc[0].to_dict()


def table_row(span: float) -> dict:
    return sized_row(wingspan_m=span, viscous_friction_kg_s=TABLE_20_1[span])


@pytest.fixture(scope="module")
def table_designs():
    return {span: plant_for_design(table_row(span)) for span in TABLE_20_1}


def test_the_scaling_of_the_reference_airframe_is_the_identity():
    assert scaled_airframe(FOAM_168.span_m, FOAM_168.aspect_ratio) == FOAM_168


def test_scaled_airframe_lift_slope_follows_the_aspect_ratio_and_keeps_the_static_margin():
    a = scaled_airframe(10.0, 10.0)
    helm = [2 * math.pi * ar / (2 + math.sqrt(ar * ar + 4)) for ar in (10.0, 8.9)]
    assert a.CL_alpha == pytest.approx(FOAM_168.CL_alpha * helm[0] / helm[1], rel=1e-12)
    assert a.static_margin == pytest.approx(FOAM_168.static_margin, rel=1e-12)
    assert a.area_m2 == pytest.approx(10.0)
    # surface rates in the aircraft's own (Froude) time
    assert a.aileron_rate_max_rad_s == pytest.approx(
        FOAM_168.aileron_rate_max_rad_s * math.sqrt(1.68 / 10.0))


def test_travel_closed_form_matches_the_integrated_motion():
    m, f, c, k = 200.0, 2500.0, 0.4, 0.57
    sol = solve_ivp(lambda t, y: [y[1], (f - c * y[1] - k * y[1] ** 2) / m], (0, 10),
                    [0.0, 0.0], rtol=1e-11, atol=1e-12, events=lambda t, y: y[1] - 15.0)
    assert _travel_to_speed(f, 15.0, m, c, k) == pytest.approx(sol.y_events[0][0][0], rel=1e-8)
    assert _travel_to_speed(f, 15.0, m, c, 0.0) == pytest.approx(
        _travel_to_speed(f, 15.0, m, c, 1e-12), rel=1e-6)
    assert _travel_to_speed(f, 15.0, m, 0.0, 0.0) == pytest.approx(m * 15.0**2 / (2 * f))
    assert _travel_to_speed(10.0, 15.0, m, c, k) == math.inf


def test_the_design_sits_on_the_slide_at_its_own_lift_coefficient(table_designs):
    for span, sd in table_designs.items():
        a = sd.airframe
        cl = lift_coefficient(a.slide_pitch_rad, a.takeoff_flaps_rad, 0.0,
                              airframe_coefficients(a))
        assert cl == pytest.approx(sd.design.lift_coefficient, abs=1e-9)
        clmax, _ = cl_max(a, a.takeoff_flaps_rad)
        assert cl * sd.rules.stall_margin**2 <= clmax
        assert sd.plant.aircraft.mass_kg == pytest.approx(sd.design.total_mass_kg)
        assert sd.plant.aircraft.propeller_count == 2
        assert sd.plant.aircraft.propeller_diameter_m == pytest.approx(0.5 * span / 10.0)


def test_ground_station_rules(table_designs):
    for span, sd in table_designs.items():
        gs, d = sd.plant.ground_station, sd.design
        assert gs.rails_length_m > d.rail_length_m
        assert gs.rails_width_m == pytest.approx(0.4 * span / 1.68)
        assert gs.drum_radius_m == pytest.approx(d.takeoff_speed_ms / 130.0)
        assert gs.rails_friction_kg_s + gs.drum_friction_Nms / gs.drum_radius_m**2 == \
            pytest.approx(d.viscous_friction_kg_s)
        # the tether breaks above every tension limit of the cycle
        weight = sd.plant.aircraft.mass_kg * 9.81
        assert sd.plant.tether.breaking_tension_N == pytest.approx(10.0 * weight)
        assert sd.cycle_settings.station.hold_max_tension_weights * weight \
            < sd.plant.tether.breaking_tension_N
        assert sd.plant.tether.breaking_elongation == pytest.approx(0.02)


@pytest.mark.parametrize("span", sorted(TABLE_20_1))
def test_table_20_1_aircraft_take_off_as_sized(span, table_designs):
    """Reference results: lift-off at v* (3 %) after L (5 %), the peak slide power within 15 %
    of Eq. (20.4) factored for the simulated plant, the energy balance closed."""
    sd = table_designs[span]
    res = run_takeoff(plant=sd.plant, airframe=sd.airframe, settings=sd.run_settings,
                      duration_s=20.0)
    m = res.metrics
    assert res.outcome.value == "ok"
    assert m["liftoff_speed_ms"] == pytest.approx(sd.design.takeoff_speed_ms, rel=0.03)
    assert m["liftoff_distance_m"] == pytest.approx(sd.design.rail_length_m, rel=0.05)
    eq = takeoff_comparison(m, sd.plant, sd.airframe)
    assert m["peak_slide_power_accelerating_W"] == pytest.approx(
        eq["eq20_4_ground_power_factored_W"], rel=0.15)
    cmp = design_comparison(m, sd.design)
    # the climb the guidance flies needs several times Eq. (20.6)-(20.7)'s steady climb
    assert cmp["peak_thrust_over_design"] > 1.5 and cmp["peak_onboard_power_over_design"] > 2
    assert res.invariants.passed
    assert m["final_altitude_m"] > 15.0
    assert m["max_tension_N"] < 0.5 * sd.plant.tether.breaking_tension_N


def test_designs_the_tests_do_not_name_take_off():
    """Feasible designs drawn at random over the sizing's ranges (span 1-20 m, wing loading
    3-20 kg/m2, L 6-18 m) lift off at their v* after their L (a fixed seed keeps CI
    repeatable; benchmarks/designs.py flies many more)."""
    rng = np.random.default_rng(20261217)
    flown = 0
    while flown < 3:
        row = sized_row(wingspan_m=rng.uniform(1, 20), wing_loading_kg_m2=rng.uniform(3, 20),
                        rail_length_m=rng.uniform(6, 18))
        if not row["feasible"]:
            continue
        sd = plant_for_design(row)
        res = run_takeoff(plant=sd.plant, airframe=sd.airframe, settings=sd.run_settings,
                          duration_s=8.0)
        what = {k: round(row[k], 3) for k in ("wingspan_m", "wing_loading_kg_m2",
                                               "rail_length_m")}
        assert res.outcome.value == "ok", what
        assert res.metrics["liftoff_speed_ms"] == pytest.approx(row["takeoff_speed_ms"],
                                                                rel=0.03), what
        assert res.metrics["liftoff_distance_m"] == pytest.approx(row["rail_length_m"],
                                                                  rel=0.05), what
        flown += 1


def test_take_off_figures_do_not_depend_on_the_step(table_designs):
    sd = table_designs[10.0]
    figures = []
    for dt in (2e-3, 1e-3):
        res = run_takeoff(plant=sd.plant, airframe=sd.airframe, duration_s=3.0,
                          settings=dataclasses.replace(sd.run_settings, dt_s=dt))
        figures.append(res.metrics)
    for key in ("liftoff_distance_m", "liftoff_speed_ms", "peak_slide_power_accelerating_W"):
        assert figures[0][key] == pytest.approx(figures[1][key], rel=1e-6), key


@pytest.mark.parametrize("span, wind, seed", [(10.0, 0.0, 31337), (10.0, 6.0, 4711),
                                              (20.0, 4.0, 271828)])
def test_table_20_1_aircraft_land_on_their_rails(span, wind, seed, table_designs):
    sd = table_designs[span]
    res = run_flight("design", wind, seed, "scheduled+go-around", plant=sd.plant,
                     airframe=sd.airframe, settings=sd.run_settings, cycle=sd.cycle_settings)
    assert res.outcome.value == "landed", [e.kind for e in res.events][-6:]
    gs = sd.plant.ground_station
    assert abs(res.metrics["touchdown_y_m"]) <= 0.5 * gs.rails_width_m
    assert res.metrics["sink_rate_ms"] < sd.cycle_settings.max_sink_rate_ms
    assert res.metrics["peak_tension_N"] < sd.plant.tether.breaking_tension_N
    assert res.invariants.energy_balance_rel_error < 1e-4


def test_the_turns_bank_as_the_heading_limit_was_derived_for(table_designs):
    """A 20 m design's LQR banks 1.04 rad per rad of heading error (the heavy preset's 1.73):
    its limit is raised so that its steady turn banks ``turn_bank_rad``, which the flown
    pattern shows."""
    sd = table_designs[20.0]
    design = cycle_design(sd.plant, "scheduled+go-around", sd.run_settings, sd.cycle_settings,
                          sd.airframe)
    p = H.pack_plant(sd.plant, 0.1, sd.airframe.slide_pitch_rad)
    a, b = linearize(p, airframe_coefficients(sd.airframe), design.setup.trim)
    gain = design.schedule.gain_at(design.setup.trim.airspeed_ms)
    assert steady_turn_bank(a, b, gain) * design.precise_heading_error_rad == pytest.approx(
        sd.cycle_settings.schedule.turn_bank_rad, rel=1e-9)
    res = run_flight("design", 0.0, None, "scheduled+go-around", "none", plant=sd.plant,
                     airframe=sd.airframe, settings=sd.run_settings, cycle=sd.cycle_settings)
    pattern = res.timeseries[res.timeseries["phase"] == "pattern"]
    assert pattern["phi_rad"].abs().max() == pytest.approx(sd.cycle_settings.schedule.turn_bank_rad,
                                                          rel=0.25)


def test_presets_keep_their_heading_limits():
    """Without ``turn_bank_rad`` (the presets) the limits are the settings' own."""
    design = cycle_design(plant_preset("heavy"), "scheduled+go-around")
    assert design.precise_heading_error_rad == 0.2


def test_a_lift_coefficient_beyond_the_airframe_is_an_error_naming_it():
    with pytest.raises(DesignError, match="lift_coefficient.*C_Lmax"):
        plant_for_design(sized_row(lift_coefficient=1.55))


def test_an_infeasible_sizing_is_an_error():
    row = sized_row(wing_loading_kg_m2=60.0, target_height_m=3000.0)
    assert not row["feasible"]
    with pytest.raises(DesignError, match="infeasible"):
        plant_for_design(row)


def test_inconsistent_or_missing_design_numbers_are_errors():
    row = table_row(10.0)
    with pytest.raises(DesignError, match="mass_kg"):
        plant_for_design({**row, "mass_kg": 100.0})
    with pytest.raises(DesignError, match="takeoff_speed_ms"):
        plant_for_design({k: v for k, v in row.items() if k != "takeoff_speed_ms"})
    with pytest.raises(DesignError, match="finite"):
        plant_for_design({**row, "ground_power_W": float("nan")})
    with pytest.raises(DesignError, match="wingspan_m"):
        plant_for_design({**row, "wingspan_m": 100.0, "wing_area_m2": 1000.0,
                          "mass_kg": 15000.0})


def test_overrides_replace_a_sized_value_and_name_unknown_fields():
    row = table_row(10.0)
    sd = plant_for_design(row, overrides={"ground_station": {"slide_mass_kg": 20.0},
                                          "cycle": {"pattern_altitude_m": 40.0}})
    assert sd.plant.ground_station.slide_mass_kg == 20.0
    assert sd.cycle_settings.circuit.pattern_altitude_m == 40.0
    with pytest.raises(SimulationParameterError, match="overrides.tether"):
        plant_for_design(row, overrides={"tether": {"colour": 1}})
    with pytest.raises(SimulationParameterError, match="overrides"):
        plant_for_design(row, overrides={"winch": {}})
    with pytest.raises(SimulationParameterError, match="rules.thrust_margin"):
        ScalingRules(thrust_margin=0.0)


def test_design_inputs_from_a_sizing_row_ignore_other_columns():
    row = table_row(5.0)
    d = DesignInputs.from_mapping(row)
    assert d.total_mass_kg == pytest.approx(row["total_mass_kg"])
    assert d.chord_m == pytest.approx(0.5)


def test_presets_keep_their_take_off_figures():
    """Table 20.2's presets do not go through the scaling: their figures are those of issue 3
    (docs/simulation.md: 2.28 m, 12.99 m/s, 3.44 m, 2.82 kW, 0.47 kW heavy), measured before
    the scaling existed, to 1e-6."""
    expected = {"heavy": (2.283216, 12.99013, 3.440192, 2818.053, 471.2462),
                "light": (0.7979339, 8.928677, 1.393165, 1929.965, 108.2225)}
    for name, figures in expected.items():
        m = run_takeoff(name).metrics
        got = (m["liftoff_distance_m"], m["liftoff_speed_ms"], m["slide_travel_m"],
               m["peak_slide_power_W"], m["peak_onboard_power_W"])
        assert got == pytest.approx(figures, rel=1e-6), name


def test_the_chapter_calibrated_ground_station_matches_the_chapter_s_take_off():
    heavy = run_takeoff(plant=plant_preset("heavy", "chapter-calibrated")).metrics
    light = run_takeoff("light", plant=plant_preset("light", "chapter-calibrated")).metrics
    assert heavy["liftoff_distance_m"] == pytest.approx(2.9, abs=0.02)  # the chapter: 2.9 m
    assert light["liftoff_distance_m"] == pytest.approx(1.1, abs=0.03)  # the chapter: 1.1 m
    assert heavy["slide_travel_m"] == pytest.approx(4.6, abs=0.1)       # "about 5 m"
    assert heavy["peak_slide_power_W"] == pytest.approx(2860, rel=0.02)  # about 3 kW


def test_a_slide_motor_that_cannot_reach_v_star_on_the_rails_is_an_error():
    row = table_row(10.0)
    sized = plant_for_design(row)
    weak = 0.3 * sized.plant.ground_station.drum_peak_torque_Nm
    with pytest.raises(DesignError, match="drum_peak_torque_Nm.*reaches v"):
        plant_for_design(row, overrides={"ground_station": {"drum_peak_torque_Nm": weak}})
    with pytest.raises(DesignError, match="rails"):
        plant_for_design(row, overrides={"ground_station": {"rails_length_m": 10.0}})
    # longer rails for the same motor are fine, and the take-off step follows them
    longer = plant_for_design(row, overrides={"ground_station": {"rails_length_m": 40.0}})
    assert longer.run_settings.takeoff_travel_m > sized.run_settings.takeoff_travel_m


def test_a_friction_the_slide_cannot_beat_is_an_error_naming_it():
    for friction in (30.0, 1e4, 1e9):
        with pytest.raises(DesignError, match="viscous_friction_kg_s"):
            plant_for_design(sized_row(wingspan_m=1.0, wing_loading_kg_m2=5.0,
                                       viscous_friction_kg_s=friction))


def test_a_design_that_lifts_off_faster_than_its_climb_flies_no_speed_ramp():
    """C_L 0.5 on the slide: in still air it leaves the slide faster than the C_L 0.6 climb
    trim, so the ramp ends at once on the climb trim (its table rises from the cradle latch's
    speed, an updraft's earliest lift-off, to the trim: it never runs backwards)."""
    sd = plant_for_design(sized_row(lift_coefficient=0.5))
    setup = design_controllers(sd.plant, sd.run_settings, sd.airframe)
    speeds = setup.ramp.airspeeds_ms
    assert all(b > a for a, b in zip(speeds, speeds[1:], strict=False))
    assert speeds[-1] == setup.trim.airspeed_ms < sd.design.takeoff_speed_ms
    xref, utrim = np.zeros(9), np.zeros(4)
    assert setup.ramp.apply(sd.design.takeoff_speed_ms, 0.04, xref, utrim) == math.inf
    assert xref[0] == pytest.approx(setup.trim.aircraft_state[0])
    res = run_takeoff(plant=sd.plant, airframe=sd.airframe, settings=sd.run_settings,
                      duration_s=25.0)
    assert res.outcome.value == "ok"
    assert res.metrics["final_airspeed_ms"] == pytest.approx(setup.trim.airspeed_ms, rel=0.05)


def test_design_numbers_must_be_the_design_s_own():
    row = table_row(10.0)
    for name in ("takeoff_speed_ms", "thrust_N", "onboard_power_W"):
        with pytest.raises(DesignError, match=name):
            plant_for_design({**row, name: 1.5 * row[name]})
    with pytest.raises(DesignError, match="air_density"):
        plant_for_design({**row, "air_density_kg_m3": 1e-6})
    with pytest.raises(DesignError, match="finite"):
        plant_for_design({**row, "mass_kg": 10**400})
    with pytest.raises(DesignError, match="one design"):
        plant_for_design([row, row])


def test_the_launch_gust_limit_scales_with_the_pattern_airspeed(table_designs):
    """``ScalingRules.launch_gust_fraction``: the presets' limit at the heavy preset's pattern
    airspeed, each design's in proportion to its own; shown in the report; overridable."""
    from simulation.plant.scaling import _REF_AIRSPEED_MS
    from simulation.settings import CycleSettings

    presets_limit = CycleSettings().gusts.launch_gust_limit_ms
    assert ScalingRules().launch_gust_fraction * _REF_AIRSPEED_MS == pytest.approx(presets_limit)
    for sd in table_designs.values():
        v = sd.report["aircraft"]["pattern_airspeed_ms"]
        limit = sd.cycle_settings.gusts.launch_gust_limit_ms
        assert limit == pytest.approx(sd.rules.launch_gust_fraction * v)
        assert sd.report["pattern"]["launch_gust_limit_ms"] == limit
        assert limit > presets_limit  # Table 20.1's designs fly faster than the heavy preset
    # half the wing loading: the airspeed, and the limit, fall by sqrt(2)
    loose = plant_for_design(sized_row(wingspan_m=10.0, wing_loading_kg_m2=7.5,
                                       viscous_friction_kg_s=0.3))
    ratio = loose.report["aircraft"]["pattern_airspeed_ms"] / table_designs[10.0].report[
        "aircraft"]["pattern_airspeed_ms"]
    assert ratio < 0.8
    assert loose.cycle_settings.gusts.launch_gust_limit_ms == pytest.approx(
        ratio * table_designs[10.0].cycle_settings.gusts.launch_gust_limit_ms)
    row = table_row(10.0)
    v10 = table_designs[10.0].report["aircraft"]["pattern_airspeed_ms"]
    assert plant_for_design(row, ScalingRules(launch_gust_fraction=0.2)).cycle_settings \
        .gusts.launch_gust_limit_ms == pytest.approx(0.2 * v10)
    assert plant_for_design(row, overrides={"cycle": {"launch_gust_limit_ms": 0.0}}) \
        .cycle_settings.gusts.launch_gust_limit_ms == 0.0
    with pytest.raises(SimulationParameterError, match="rules.launch_gust_fraction"):
        ScalingRules(launch_gust_fraction=-0.1)


def test_a_sized_design_launches_up_to_its_own_gust_limit(table_designs):
    """The launch decision of a sized design reads its own limit: a wind record whose sigma
    lies between the presets' limit and the design's launches the design and keeps the heavy
    preset on the rails; above the design's, both stay."""
    from simulation.control.gusts import record_sigma
    from simulation.plant.wind import WindField
    from simulation.settings import CycleSettings
    from simulation.turbulence import Turbulence

    sd = table_designs[5.0]
    presets_limit = CycleSettings().gusts.launch_gust_limit_ms
    limit = sd.cycle_settings.gusts.launch_gust_limit_ms
    wind = WindField(0.0, Turbulence("dryden", w20_ms="moderate").disturbance())
    sigmas = {seed: record_sigma(*wind.table(CycleSettings().gusts.gust_record_s,
                                              np.random.default_rng([seed, 0x6775])))
              for seed in range(60)}
    between = next(s for s, sigma in sigmas.items() if presets_limit < sigma < limit)
    above = next(s for s, sigma in sigmas.items() if sigma > limit)
    short = dataclasses.replace(sd.cycle_settings, max_flight_s=3.0)
    for seed, launches in ((between, True), (above, False)):
        res = run_flight("design", 0.0, seed, "scheduled+go-around", "dryden",
                         w20_ms="moderate", plant=sd.plant, airframe=sd.airframe,
                         settings=sd.run_settings, cycle=short)
        kinds = [e.kind for e in res.events]
        assert ("launch_refused" not in kinds) is launches, (seed, sigmas[seed], kinds[:3])
        heavy = run_flight("heavy", 0.0, seed, "scheduled+go-around", "dryden",
                           w20_ms="moderate", cycle=CycleSettings.from_flat(max_flight_s=3.0))
        assert heavy.events[0].kind == "launch_refused"


def _small_wing(loading: float) -> dict:
    """Fig. 20.4(a)'s 1.6 m wing at a wing loading, sized (L 12 m)."""
    from studies.design_flight import size_design

    return size_design({"wingspan": 1.6, "wing_loading": loading, "rail_length": 12.0,
                        "viscous_friction": 0.1})


def test_the_circuit_budget_is_reported_and_holds_for_a_flyable_design():
    sd = plant_for_design(_small_wing(8.0))
    pattern = sd.report["pattern"]
    altitudes = ScalingRules().circuit_height_loss_altitudes
    assert pattern["circuit_height_loss_limit_m"] == altitudes * pattern["pattern_altitude_m"]
    assert 0.0 < pattern["circuit_height_loss_m"] <= pattern["circuit_height_loss_limit_m"]
    # the budget's parts, from the plant itself: the tether across the flight at the far corner
    te, env = sd.plant.tether, sd.plant.environment
    v = sd.report["aircraft"]["pattern_airspeed_ms"]
    drag = 0.25 * 0.5 * env.air_density_kg_m3 * te.drag_coefficient * te.diameter_m \
        * pattern["far_corner_m"] * v * v
    assert pattern["far_corner_tether_drag_N"] == pytest.approx(drag, rel=1e-12)
    weight = sd.plant.aircraft.mass_kg * env.gravity_m_s2
    assert pattern["circuit_height_loss_m"] == pytest.approx(
        (drag - pattern["thrust_left_N"]) / weight * pattern["base_leg_m"], rel=1e-12)
    # the base leg is the circuit's width, four turn radii (simulation.control.pattern)
    assert pattern["base_leg_m"] == pytest.approx(
        4.0 * v * v / (env.gravity_m_s2 * math.tan(math.radians(30.0))), rel=1e-9)
    assert pattern["thrust_left_N"] < sd.plant.aircraft.peak_thrust_N


def test_a_small_heavy_wing_is_refused_with_the_thrust_that_would_fly_it():
    row = _small_wing(22.0)
    with pytest.raises(DesignError) as err:
        plant_for_design(row)
    text = str(err.value)
    assert err.value.name == "design.peak_thrust_N" and "to fly the circuit" in text
    assert "far corner" in text and "circuit_height_loss_altitudes" in text
    need = float(text.split("must be at least ")[1].split(" N")[0])
    # the stated fix is honest: that much peak thrust (an override) meets the budget
    sd = plant_for_design(row, overrides={"aircraft": {"peak_thrust_N": 1.01 * need}})
    pattern = sd.report["pattern"]
    assert pattern["circuit_height_loss_m"] <= pattern["circuit_height_loss_limit_m"]
    with pytest.raises(DesignError):
        plant_for_design(row, overrides={"aircraft": {"peak_thrust_N": 0.98 * need}})
    # the rule is a stated number: 0 turns the budget off (the design is flown as sized)
    assert plant_for_design(row, ScalingRules(circuit_height_loss_altitudes=0.0)).plant
    with pytest.raises(SimulationParameterError, match="circuit_height_loss_altitudes"):
        ScalingRules(circuit_height_loss_altitudes=-1.0)


def test_a_refused_design_is_a_one_line_reason_where_designs_are_submitted():
    from studies.design_flight import DesignParamError, sized_plant

    with pytest.raises(DesignParamError) as err:
        sized_plant({"wingspan": 1.6, "wing_loading": 22.0, "rail_length": 12.0,
                     "viscous_friction": 0.1})
    assert str(err.value).startswith("design cannot be flown: ") and "\n" not in str(err.value)


def test_a_design_is_flown_only_in_winds_its_airspeed_can_hold():
    from studies.design_flight import size_design

    row = size_design({"wingspan": 10.0, "wing_loading": 2.0})
    sd = plant_for_design(row)
    v = sd.report["aircraft"]["pattern_airspeed_ms"]
    assert sd.max_wind_ms == pytest.approx(ScalingRules().max_wind_fraction * v)
    assert sd.report["pattern"]["max_wind_ms"] == sd.max_wind_ms
    sd.check_winds([0.0, 0.99 * sd.max_wind_ms])
    with pytest.raises(DesignError, match=r"wind=6.0 is not allowed: must be at most") as err:
        sd.check_winds([0.0, 6.0])
    assert "pattern airspeed" in str(err.value) and "max_wind_fraction" in str(err.value)
    # Table 20.1's designs fly the chapter's 0-6 m/s
    plant_for_design(table_row(10.0)).check_winds([0.0, 2.0, 4.0, 6.0])
