"""A full cycle's flight object before its first tick, and the high level's measurements, for
the unit tests of the ground station's states (test_cycle_parts.py, test_catch.py)."""

from __future__ import annotations

from types import SimpleNamespace

from simulation.control.phases import Phase
from simulation.cycle.design import cached_design
from simulation.cycle.flight import CycleFlight
from simulation.plant import hybrid as H
from simulation.plant.presets import plant_preset
from simulation.plant.wind import WindField
from simulation.settings import CycleSettings, RunSettings


def preset_flight(controller: str = "scheduled+go-around", cycle: CycleSettings | None = None):
    """The light preset's flight in still air, its controllers designed, not yet flown."""
    plant, settings = plant_preset("light"), RunSettings(log_every=10)
    cycle = cycle or CycleSettings()
    design = cached_design(plant, controller, RunSettings(log_every=1),
                           cycle.replace_flat(max_flight_s=1.0))
    return CycleFlight(plant, WindField(), 0, controller, settings, cycle, design)


def sense(flight, ph: Phase, free: bool = True, dth2: float = 0.0) -> SimpleNamespace:
    """What the ground station reads at a tick: the phase, the slide's speed, the winch."""
    return SimpleNamespace(t=10.0, ph=ph, free=free, dth2=dth2, th1=float(flight.x[H.X_TH1]))
