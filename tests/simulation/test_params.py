"""Parameters and presets: Table 20.2, derived quantities, validation."""

from __future__ import annotations

import math

import pytest

from simulation.errors import SimulationParameterError
from simulation.plant.airframe import FOAM_168
from simulation.plant.params import AircraftParams, GroundStationParams, TetherParams
from simulation.plant.presets import HEAVY, LIGHT, aircraft_preset, plant_preset


def test_table_20_2_aircraft():
    assert (LIGHT.mass_kg, LIGHT.propeller_power_W, LIGHT.peak_thrust_N) == (1.2, 320.0, 8.0)
    assert (HEAVY.mass_kg, HEAVY.propeller_power_W, HEAVY.peak_thrust_N) == (2.54, 600.0, 16.6)
    assert LIGHT.mass_kg / FOAM_168.area_m2 == pytest.approx(3.8, abs=0.05)
    assert HEAVY.mass_kg / FOAM_168.area_m2 == pytest.approx(8.0, abs=0.05)


def test_table_20_2_ground_station_and_tether():
    gs, te = GroundStationParams(), TetherParams()
    assert (gs.winch_radius_m, gs.drum_radius_m) == (0.1, 0.1)
    assert (gs.winch_inertia_kgm2, gs.drum_inertia_kgm2) == (0.08, 0.01)
    assert (gs.winch_friction_Nms, gs.drum_friction_Nms) == (0.04, 0.01)
    assert (gs.slide_mass_kg, gs.rails_friction_kg_s) == (2.0, 0.6)
    assert (gs.winch_peak_torque_Nm, gs.drum_peak_torque_Nm) == (220.0, 22.0)
    assert (gs.rear_end_x_m, gs.front_end_x_m) == (-2.5, 2.5)
    assert te.youngs_modulus_Pa == 5.3e9 and te.diameter_m == 0.002
    assert te.breaking_elongation == 0.02 and te.drag_coefficient == 1.0
    assert te.axial_stiffness_N == pytest.approx(5.3e9 * math.pi * 1e-6)
    assert te.mass_per_length_kg_m == pytest.approx(970 * math.pi * 1e-6)


def test_inertias_are_derived_and_heavier_is_larger():
    for name in ("inertia_xx_kgm2", "inertia_yy_kgm2", "inertia_zz_kgm2"):
        assert 0.01 < getattr(LIGHT, name) < getattr(HEAVY, name) < 0.2
    # triangle inequality of a physical body
    j = HEAVY
    assert j.inertia_xx_kgm2 + j.inertia_yy_kgm2 >= j.inertia_zz_kgm2


def test_presets_by_name():
    assert aircraft_preset("heavy") is HEAVY
    assert plant_preset("light").aircraft is LIGHT
    with pytest.raises(SimulationParameterError, match="aircraft"):
        aircraft_preset("medium")


@pytest.mark.parametrize(
    "factory",
    [
        lambda: GroundStationParams(slide_mass_kg=-1.0),
        lambda: GroundStationParams(winch_x_m=0.0),
        lambda: TetherParams(breaking_elongation=0.0),
        lambda: TetherParams(drag_share=1.5),
        lambda: AircraftParams("x", 1.0, 0.1, 0.1, 0.1, 0.0, 100.0, 5.0, propeller_efficiency=1.2),
        lambda: AircraftParams("x", 1.0, 0.1, 0.1, 0.1, 0.2, 100.0, 5.0),
    ],
)
def test_bad_parameters_raise_our_error(factory):
    with pytest.raises(SimulationParameterError) as info:
        factory()
    assert isinstance(info.value, ValueError)
    assert "must be" in str(info.value)
