"""The full cycle's parts, each alone: the ground station's states, the two guidances, the
settings' flat names (simulation.cycle.station, .guidance; simulation.settings)."""

from __future__ import annotations

import math

import pytest

from simulation.control.phases import Phase
from simulation.cycle.guidance import ChapterGuidance, PreciseGuidance
from simulation.cycle.station import StationState
from simulation.errors import SimulationParameterError
from simulation.plant import hybrid as H
from simulation.plant.presets import plant_preset
from simulation.settings import FLAT_NAMES, CycleSettings

from .station_flights import preset_flight, sense


def test_the_ground_station_brakes_returns_and_waits_after_lift_off():
    flight = preset_flight()
    station = flight.station
    assert station.state is StationState.TAKEOFF
    station.lifted_off()
    assert station.state is StationState.BRAKING
    # the slide still moving: it keeps braking
    assert not station.step(flight, sense(flight, Phase.CLIMB, dth2=1.0))
    assert station.state is StationState.BRAKING
    # at rest: it returns on a position reference, then waits at home
    flight.x[H.X_TH2] = 1.0 / station.r2  # 1 m along the rails
    station.step(flight, sense(flight, Phase.CLIMB))
    assert station.state is StationState.RETURNING
    assert flight.c[H.C_SLIDE_MODE] == H.SLIDE_POSITION
    for _ in range(2000):
        station.step(flight, sense(flight, Phase.PATTERN))
        if station.state is StationState.WAITING:
            break
    assert station.state is StationState.WAITING
    home = station.rear + flight.cycle.station.slide_wait_m
    assert flight.c[H.C_SLIDE_REF] == pytest.approx(home)


def test_the_winch_holds_at_the_hold_length_once_armed():
    flight = preset_flight()
    station, design = flight.station, flight.design
    station.state = StationState.WAITING

    def paid_out(length_m: float) -> None:
        flight.x[H.X_TH1] = (length_m - station.l0_init) / station.r1

    paid_out(design.hold_length_m + 1.0)  # not yet armed: no hold
    station.step(flight, sense(flight, Phase.PATTERN))
    assert station.state is StationState.WAITING and not station.armed_length
    paid_out(flight.cycle.station.arm_length_m + 10.0)  # out beyond the arm length: armed
    station.step(flight, sense(flight, Phase.PATTERN))
    assert station.armed_length
    paid_out(design.hold_length_m - 0.01)  # back in to the hold length: the catch
    station.step(flight, sense(flight, Phase.FINAL))
    assert station.state is StationState.CATCH
    assert flight.c[H.C_WINCH_MODE] == H.WINCH_HOLD
    assert [e.kind for e in flight.events][-1] == "winch_stop"


def test_the_chapter_guidance_integrates_only_near_the_axis_the_precise_always():
    chapter, precise = preset_flight("chapter").guidance, preset_flight().guidance
    assert type(chapter) is ChapterGuidance and type(precise) is PreciseGuidance
    window = CycleSettings().align.align_integral_window_rad
    assert chapter.integrates(0.5 * window) and not chapter.integrates(2.0 * window)
    assert precise.integrates(1.0)


def test_the_precise_circuit_heading_is_limited_the_chapters_passed_on():
    chapter, precise = preset_flight("chapter").guidance, preset_flight().guidance
    limit = precise.precise_limit
    assert precise.circuit_heading(1.0, 0.0) == pytest.approx(limit)
    assert precise.circuit_heading(-1.0, 0.0) == pytest.approx(-limit)
    # the wrap: a reference just across +/-pi is a small turn, not a full one
    assert precise.circuit_heading(math.pi - 0.01, -math.pi + 0.01) == pytest.approx(
        -math.pi + 0.01 - 0.02)
    assert chapter.circuit_heading(1.0, 0.0) == 1.0


def test_the_precise_guidance_refuses_a_launch_past_its_gust_limit():

    from simulation.cycle import run_flight

    # still air: the record's sigma is 0, below any limit
    flight = preset_flight(cycle=CycleSettings.from_flat(launch_gust_limit_ms=1e-3))
    assert flight.outcome is None
    res = run_flight("light", 6.0, 3, "scheduled+go-around", "uniform",
                     cycle=CycleSettings.from_flat(launch_gust_limit_ms=1e-3))
    assert res.outcome.value == "aborted" and res.events[0].kind == "launch_refused"


def test_every_flat_name_reads_and_writes_its_nested_field():
    defaults = CycleSettings()
    flat = defaults.flat()
    assert set(flat) == set(FLAT_NAMES) and len(flat) == 81
    for name, (group, key) in FLAT_NAMES.items():
        nested = getattr(defaults, key) if group is None else getattr(getattr(defaults, group), key)
        assert flat[name] == nested
    changed = defaults.replace_flat(go_around_dh_m=0.1, max_go_arounds=3, max_flight_s=5.0)
    assert (changed.go_around.dh_m, changed.go_around.max_go_arounds, changed.max_flight_s) == (
        0.1, 3, 5.0)
    assert CycleSettings.from_flat(go_around_dh_m=0.1) == defaults.replace_flat(go_around_dh_m=0.1)
    with pytest.raises(SimulationParameterError, match="go_around_dz_m"):
        defaults.replace_flat(go_around_dz_m=0.1)
    # a bad value is named by its flat name, whichever group holds it
    with pytest.raises(SimulationParameterError, match="energy_fade_fraction"):
        CycleSettings.from_flat(energy_fade_fraction=2.0)


def test_a_cycle_reports_the_on_board_power_its_circuit_needed():
    from simulation.campaign import flight_row
    from simulation.cycle import run_flight

    res = run_flight("heavy", 4.0, 0, "scheduled+go-around", "uniform")
    m, ts = res.metrics, res.timeseries
    peak, mean = m["circuit_peak_onboard_power_W"], m["circuit_mean_onboard_power_W"]
    limit = plant_preset("heavy").aircraft.propeller_power_W
    assert 0.0 < mean < peak <= limit * (1.0 + 1e-9)  # the propellers' power limit (Eq. 20.7)
    free = ts[ts["mode"] == H.MODE_FREE]
    assert mean == pytest.approx(free["power_onboard_W"].mean(), rel=0.05)  # energy / time
    row = flight_row("heavy", 4.0, 0, "scheduled+go-around")
    assert row["circuit_peak_onboard_power_W"] > 0.0 and row["circuit_mean_onboard_power_W"] > 0.0
