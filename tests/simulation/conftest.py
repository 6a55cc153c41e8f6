"""Shared fixtures of the simulation tests: reference runs computed once per session."""

from __future__ import annotations

import pytest

from simulation.run import RunSettings, run_takeoff


@pytest.fixture(scope="session")
def heavy_run():
    """Heavy aircraft, no wind, 30 s: take-off and climb-out (SPEC Sect. 5)."""
    return run_takeoff("heavy", wind_ms=0.0, duration_s=30.0)


@pytest.fixture(scope="session")
def light_run():
    """Light aircraft, no wind, 30 s."""
    return run_takeoff("light", wind_ms=0.0, duration_s=30.0)


@pytest.fixture(scope="session")
def heavy_fine_runs():
    """Heavy aircraft, 5 s, at the default step and at half of it (step-halving check)."""
    base = RunSettings()
    coarse = run_takeoff("heavy", duration_s=5.0, settings=base)
    fine = run_takeoff(
        "heavy",
        duration_s=5.0,
        settings=RunSettings(dt_s=base.dt_s / 2, log_every=2 * base.log_every),
    )
    return coarse, fine
