"""The job kinds: what each kind accepts, how it is split into chunks, how a chunk runs.

:mod:`jobs.kinds.base` holds the contract (:class:`JobKind`, :class:`ChunkOutput`,
:class:`JobParamsError`), the registry and the parameter checks every kind shares; one module per
kind builds on it:

- :mod:`~jobs.kinds.sweep`: ``sweep``, a large sizing grid;
- :mod:`~jobs.kinds.takeoff`, :mod:`~jobs.kinds.flight`, :mod:`~jobs.kinds.campaign`: the
  simulation kinds (their shared parameters in :mod:`~jobs.kinds.simulation_params`);
- :mod:`~jobs.kinds.study`: ``design_study``, simulation across a grid of sized designs;
- :mod:`~jobs.kinds.power`: ``yield_map`` (and ``POST /api/power-curve``'s request);
- :mod:`~jobs.kinds.sensitivity`: ``sensitivity``, Morris screening of landings;
- :mod:`~jobs.kinds.selftest`: the test-only ``selftest_campaign`` and
  ``selftest_design_study`` (fake flights), registered by :func:`register_selftest_kinds`, or at
  import when ``AWE_JOBS_SELFTEST=1``.

Every kind is registered here, at import, from the lists below (their names are
:data:`vocabulary.JOB_KINDS` and :data:`vocabulary.SELFTEST_KINDS`). The kind modules import the
simulation, the studies and the power model lazily, inside the functions that run them, so that
importing this package does not load numba's compiled models into the web process.
"""

from __future__ import annotations

import os

from . import campaign, flight, power, selftest, sensitivity, study, sweep, takeoff
from .base import (
    KINDS,
    MAX_FLIGHT_DURATION_S,
    MAX_FLIGHTS,
    MAX_SEED,
    ChunkOutput,
    JobFailed,
    JobKind,
    JobParamsError,
    derive_seeds,
    get,
    names,
    register,
    single_chunk,
)
from .campaign import ENVELOPE_THRESHOLD
from .selftest import SELFTEST_CAMPAIGN, campaign_flights
from .simulation_params import (
    CUSTOM_AIRCRAFT_LIMITS,
    LAUNCH_LIMIT_SCHEMA,
    TURBULENCE_KEYS,
    TURBULENCE_SCHEMA,
    launch_limit_param,
    turbulence_kwargs,
    turbulence_params,
)
from .sweep import (
    MAX_DESIGNS,
    SWEEP,
    SWEEP_BLOCK_DESIGNS,
    SWEEP_CHUNK_DESIGNS,
    sizing_job_param,
    sweep_designs,
    sweep_grid_shape,
)

__all__ = [
    "JobKind", "ChunkOutput", "JobParamsError", "JobFailed", "KINDS", "get", "register",
    "names", "single_chunk", "MAX_FLIGHTS", "MAX_FLIGHT_DURATION_S", "MAX_DESIGNS", "MAX_SEED",
    "SWEEP_CHUNK_DESIGNS", "SWEEP_BLOCK_DESIGNS", "SWEEP", "SELFTEST_CAMPAIGN", "derive_seeds",
    "campaign_flights", "sizing_job_param", "sweep_designs", "sweep_grid_shape",
    "CUSTOM_AIRCRAFT_LIMITS", "ENVELOPE_THRESHOLD", "LAUNCH_LIMIT_SCHEMA", "TURBULENCE_KEYS",
    "TURBULENCE_SCHEMA", "launch_limit_param", "turbulence_kwargs", "turbulence_params",
    "SIMULATION_KINDS", "SUBMITTED_KINDS", "SELFTEST_KINDS", "register_simulation_kinds",
    "register_selftest_kinds",
]

#: the kinds that fly the simulation
SIMULATION_KINDS: tuple[JobKind, ...] = (takeoff.TAKEOFF, flight.FLIGHT, campaign.CAMPAIGN)
#: every kind a user submits, in the registry's order (vocabulary.JOB_KINDS)
SUBMITTED_KINDS: tuple[JobKind, ...] = (
    sweep.SWEEP, *SIMULATION_KINDS, study.DESIGN_STUDY, power.YIELD_MAP,
    sensitivity.SENSITIVITY)
#: the kinds of the tests: fake flights, no simulation (vocabulary.SELFTEST_KINDS)
SELFTEST_KINDS: tuple[JobKind, ...] = (selftest.SELFTEST_CAMPAIGN,
                                       selftest.SELFTEST_DESIGN_STUDY)


def _register_all(kinds: tuple[JobKind, ...]) -> list[str]:
    return [register(kind).name for kind in kinds]


def register_simulation_kinds() -> list[str]:
    """(Re-)register ``takeoff``, ``flight`` and ``campaign``; their names."""
    return _register_all(SIMULATION_KINDS)


def register_selftest_kinds() -> None:
    """Register the test-only kinds (:mod:`jobs.kinds.selftest`)."""
    _register_all(SELFTEST_KINDS)


_register_all(SUBMITTED_KINDS)
if os.environ.get("AWE_JOBS_SELFTEST") == "1":
    register_selftest_kinds()
