"""The catch of a sized design: the slide that slows on a taut tether, the hold lengthened by
the slide's speed-up, the hold checked against the glide line, and the flight tension capped by
what the waiting slide can hold (simulation.plant.hybrid, simulation.cycle.station,
simulation.plant.scaling)."""

from __future__ import annotations

import math
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from simulation.control.ground_station import TENSION_REF_WEIGHTS
from simulation.control.phases import Phase
from simulation.cycle import run_flight
from simulation.cycle.station import StationState
from simulation.errors import SimulationParameterError
from simulation.plant import hybrid as H
from simulation.plant.airframe import FOAM_168, airframe_coefficients
from simulation.plant.presets import plant_preset
from simulation.plant.scaling import DesignInputs, plant_for_design
from simulation.settings import CycleSettings, StationSettings
from studies.design_flight import size_design

from .station_flights import preset_flight, sense

COEFFS = airframe_coefficients(FOAM_168)


def _sized(span: float, wing_loading: float, **inputs: float):
    row = size_design({"wingspan": span, "wing_loading": wing_loading, "rail_length": 12.0,
                       "aspect_ratio": 10.0, "viscous_friction": 0.1, **inputs})
    return plant_for_design(DesignInputs.from_mapping(row))


def _slide_torque(tension_soft_N: float, tension_scale: float, ahead: bool = False
                  ) -> tuple[float, float, float]:
    """The slide's torque in the catch's speed loop with the tether stretched to
    ``tension_scale`` times ``tension_soft_N`` (0: the speed loop alone) towards an aircraft
    behind the pulley (or ``ahead`` of it), and the loop's gain and drum radius."""
    p = H.pack_plant(plant_preset("light"), 0.1, FOAM_168.slide_pitch_rad)
    x = H.initial_state(p)
    # the tether stretched, to an aircraft behind the pulley (or ahead of it)
    x[H.X_PX], x[H.X_PZ] = p[H.P_X_REAR] + (1.0 if ahead else -1.0), -1.0
    x[H.X_DTH2] = 0.5 / p[H.P_R2]  # the slide at 0.5 m/s
    tension = H.tension_of(x, p)
    assert tension > 0.0
    c = np.zeros(H.NC)
    c[H.C_SLIDE_MODE], c[H.C_SLIDE_REF], c[H.C_SLIDE_KD] = H.SLIDE_SPEED, 1.0, 0.05
    c[H.C_WINCH_MODE] = H.WINCH_OFF
    c[H.C_SLIDE_T_SOFT] = tension / tension_scale if tension_scale else 0.0
    u, cs = np.zeros(H.NU), np.zeros(H.NCS)
    gain, xref, utrim = np.zeros((4, 9)), np.zeros(9), np.zeros(4)
    H.controllers(0.0, x, H.MODE_FREE, 2e-3, p, COEFFS, c, gain, xref, utrim, cs, 0.0, 0.0,
                  0.0, u)
    return u[H.U_M2], c[H.C_SLIDE_KD], p[H.P_R2]


def test_the_catch_slide_slows_linearly_between_the_soft_tension_and_twice_it():
    torque, kd, r2 = _slide_torque(0.0, 0.0)  # off: the reference speed at any tension
    assert torque == pytest.approx(kd * (1.0 / r2 - 0.5 / r2))
    # at 1.5 times the soft tension the reference is halved, from twice it the slide stops
    torque, kd, r2 = _slide_torque(1.0, 1.5)
    assert torque == pytest.approx(kd * (0.5 / r2 - 0.5 / r2))
    torque, kd, r2 = _slide_torque(1.0, 3.0)
    assert torque == pytest.approx(kd * (0.0 - 0.5 / r2))
    torque, kd, r2 = _slide_torque(1.0, 0.8)  # below it: the reference
    assert torque == pytest.approx(kd * (1.0 / r2 - 0.5 / r2))
    # an aircraft ahead of the pulley pulls it forward: the slide keeps its speed
    torque, kd, r2 = _slide_torque(1.0, 3.0, ahead=True)
    assert torque == pytest.approx(kd * (1.0 / r2 - 0.5 / r2))


def test_a_negative_soft_tension_is_refused():
    with pytest.raises(SimulationParameterError, match="catch_soft_tension_weights"):
        StationSettings(catch_soft_tension_weights=-0.1)


def _flight(**station: object):
    """The light preset's flight waiting for the catch, armed, with ``station`` settings."""
    flight = preset_flight(cycle=CycleSettings().replace_flat(**station))
    flight.station.state, flight.station.armed_length = StationState.WAITING, True
    return flight


def _sense(flight, ph: Phase = Phase.FINAL) -> SimpleNamespace:
    return sense(flight, ph)


def _place(flight, behind_m: float, height_m: float, paid_out_m: float,
           reel_in_ms: float = 0.0) -> None:
    """The aircraft ``behind_m`` behind the pulley at ``height_m``, the winch at a paid-out
    length, reeling in."""
    station = flight.station
    x_slide = station.rear + station.r2 * flight.x[H.X_TH2]
    flight.x[H.X_PX], flight.x[H.X_PY], flight.x[H.X_PZ] = x_slide - behind_m, 0.0, -height_m
    flight.x[H.X_TH1] = (paid_out_m - station.l0_init) / station.r1
    flight.x[H.X_DTH1] = -reel_in_ms / station.r1


def _glide_height(flight, behind_m: float) -> float:
    station = flight.station
    x_slide = station.rear + station.r2 * flight.x[H.X_TH2]
    return station.aim_h + math.tan(flight.cycle.glide.glide_angle_rad) * (
        station.aim_x - (x_slide - behind_m))


def test_the_winch_holds_only_for_an_aircraft_on_the_glide_line():
    hold = None
    for dh_above_line, holds in ((0.0, True), (0.9, True), (1.1, False), (10.0, False)):
        flight = _flight(hold_glide_check=True)
        hold, dh = flight.design.hold_length_m, flight.cycle.go_around.dh_m
        behind = hold - (flight.station.rear - flight.plant.ground_station.winch_x_m)
        _place(flight, behind, _glide_height(flight, behind) + dh_above_line * dh, hold - 0.01)
        flight.station.step(flight, _sense(flight))
        assert (flight.station.state is StationState.CATCH) is holds, dh_above_line
    # without the check the paid-out length alone decides, as before
    flight = _flight()
    _place(flight, 20.0, 30.0, hold - 0.01)
    flight.station.step(flight, _sense(flight))
    assert flight.station.state is StationState.CATCH


def test_a_held_winch_lets_go_of_an_aircraft_climbing_above_the_glide_line():
    flight = _flight(hold_glide_check=True)
    hold = flight.design.hold_length_m
    # a slack tether (no tension to release the hold): a metre short of the held length
    behind = hold - (flight.station.rear - flight.plant.ground_station.winch_x_m) - 1.0
    _place(flight, behind, _glide_height(flight, behind), hold - 0.01)
    flight.station.step(flight, _sense(flight))
    assert flight.station.state is StationState.CATCH
    # a go-around: the go-around monitor's height limit above the line is the hold's limit
    dh = flight.cycle.go_around.dh_m
    _place(flight, behind, _glide_height(flight, behind) + 0.5 * dh, hold - 0.01)
    assert H.tension_of(flight.x, flight.p) == 0.0
    flight.station.step(flight, _sense(flight))
    assert flight.station.state is StationState.CATCH
    # on the line, a taut tether (the slide outrunning the aircraft) does not let go
    _place(flight, behind + 3.0, _glide_height(flight, behind + 3.0), hold - 0.01)
    assert H.tension_of(flight.x, flight.p) > flight.station.hold_max_N
    flight.station.step(flight, _sense(flight))
    assert flight.station.state is StationState.CATCH
    _place(flight, behind, _glide_height(flight, behind) + 1.5 * dh, hold - 0.01)
    flight.station.step(flight, _sense(flight))
    assert flight.station.state is StationState.RETURNING
    assert flight.events[-1].kind == "catch_aborted"
    assert flight.c[H.C_WINCH_MODE] == H.WINCH_TENSION


def test_the_slide_lag_is_the_speed_loops_integral_error():
    """The lag of the slide's speed loop from rest, in closed form, against the loop
    integrated in small steps (J dw/dt = sat(K_d (w_ref - w)), started one period late)."""
    station = _flight().station
    r2, inertia, kd = station.r2, station.slide_inertia, station.slide_kd
    for speed in (0.5, 4.0, 12.0):
        omega_ref, omega, lag, dt = speed / r2, 0.0, speed * station.tick_s, 1e-5
        for _ in range(int(2.0 / dt)):
            torque = max(-station.slide_torque, min(station.slide_torque,
                                                     kd * (omega_ref - omega)))
            lag += r2 * (omega_ref - omega) * dt
            omega += torque / inertia * dt
        assert station.slide_lag_m(speed) == pytest.approx(lag, rel=2e-3)


@pytest.mark.parametrize("reel_in", [4.0, 12.0, 30.0])
def test_the_catch_lag_holds_the_tether_longer_by_what_the_slide_loses(reel_in):
    for compensate in (False, True):
        flight = _flight(catch_slide_lag=compensate)
        station = flight.station
        stopping = 1.5 * reel_in**2 / (2.0 * station.winch_accel)
        extra = max(2.0 * station.slide_lag_m(0.5 * reel_in) - stopping, 0.0) \
            if compensate else 0.0
        hold = flight.design.hold_length_m
        # just short of the trigger: still waiting; just inside it: the hold, longer by the lag
        _place(flight, 30.0, 1.0, hold + extra + stopping + 0.01, reel_in)
        station.step(flight, _sense(flight))
        assert station.state is StationState.WAITING
        _place(flight, 30.0, 1.0, hold + extra + stopping - 0.01, reel_in)
        station.step(flight, _sense(flight))
        assert station.state is StationState.CATCH
        assert flight.c[H.C_WINCH_REF] == pytest.approx((hold + extra - station.l0_init)
                                                        / station.r1)
    assert extra > 0.0 or reel_in < 30.0  # a fast reel-in does lengthen the hold


def test_a_light_wings_flight_tension_is_capped_by_the_slides_hold():
    light = _sized(18.28, 2.06, rail_length=15.53, aspect_ratio=6.2, viscous_friction=0.25)
    gs, weight = light.plant.ground_station, light.plant.aircraft.mass_kg * 9.81
    slide_force = gs.drum_peak_torque_Nm / gs.drum_radius_m
    cap = light.rules.slide_hold_tension_fraction * slide_force
    assert cap < TENSION_REF_WEIGHTS * weight  # the rule binds for this wing
    assert light.run_settings.tension_ref_N == pytest.approx(cap)
    assert light.report["tether"]["flight_tension_ref_N"] == pytest.approx(cap)
    # a wing whose slide holds both runs of the presets' tension keeps it, untouched
    table = _sized(10.0, 15.0, viscous_friction=0.3)
    assert table.run_settings.tension_ref_N is None
    tw = table.plant.aircraft.mass_kg * 9.81
    assert table.report["tether"]["flight_tension_ref_N"] == pytest.approx(
        TENSION_REF_WEIGHTS * tw)


def test_a_light_wings_waiting_slide_stays_on_the_rails_in_the_approach():
    """The 18.3 m wing at 2.06 kg/m^2: at 10 % of its weight both runs pulled its slide past
    the rails' rear end in 3 of 20 approaches (seed 77's campaign)."""
    light = _sized(18.28, 2.06, rail_length=15.53, aspect_ratio=6.2, viscous_friction=0.25)
    gs = light.plant.ground_station
    for seed in (3920204242672862643, 1, 2):
        res = run_flight("design", 0.0, seed, "scheduled+go-around", "uniform",
                         settings=replace(light.run_settings, log_every=20),
                         cycle=light.cycle_settings, plant=light.plant,
                         airframe=light.airframe)
        assert res.outcome.value == "landed", seed
        assert res.timeseries["slide_x_m"].min() >= gs.rear_end_x_m - 1e-6


def test_a_small_fast_wing_is_caught_at_its_catch_point():
    """1 m at 12 kg/m^2: the slide took 4 m to reach half the reel-in speed, so the slack
    pulley met the aircraft 4 m early, still above its cradle, and the aircraft overran the
    held tether (a tether break in 3 of 10 flights at 0 m/s)."""
    small = _sized(1.0, 12.0)
    gaps = []
    for seed in (3163663483315803465, 7417701358254835180, 5):
        res = run_flight("design", 0.0, seed, "scheduled+go-around", "uniform",
                         settings=replace(small.run_settings, log_every=50),
                         cycle=small.cycle_settings, plant=small.plant,
                         airframe=small.airframe)
        assert res.outcome.value == "landed", seed
        gaps.append(res.metrics["catch_gap_m"])
    # the pulley met the aircraft where it touched down (the cradle moved it centimetres)
    assert max(abs(g) for g in gaps) < 0.5, gaps


def test_a_wind_whose_gusts_the_circuit_cannot_carry_is_refused_naming_the_thrust():
    small = _sized(1.0, 12.0)
    rules, pattern = small.rules, small.report["pattern"]
    mass = small.plant.aircraft.mass_kg
    spare = pattern["thrust_left_N"] - rules.circuit_gust_thrust_ratio * pattern[
        "far_corner_tether_drag_N"]
    limit = spare / (mass * rules.circuit_gust_fraction / rules.circuit_gust_period_s)
    assert pattern["circuit_wind_limit_ms"] == pytest.approx(limit)
    assert small.max_wind_ms == pytest.approx(min(limit, pattern["airspeed_wind_limit_ms"]))
    assert small.max_wind_ms < 6.0
    small.check_winds([0.0, 0.9 * small.max_wind_ms])
    with pytest.raises(SimulationParameterError, match="circuit_gust_thrust_ratio") as err:
        small.check_winds([6.0])
    need = float(str(err.value).split("a peak thrust of at least ")[1].split(" N")[0])
    # the thrust it names flies that wind
    stronger = plant_for_design(small.design,
                                overrides={"aircraft": {"peak_thrust_N": need * 1.001}})
    stronger.check_winds([6.0])
