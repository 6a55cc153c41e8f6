"""The job kinds' contract, their registry and the parameter checks every kind shares.

A kind is a :class:`JobKind`:

- ``validate(params) -> params``: the same checks as the command line (it reuses the packages'
  own validation), returning normalised, JSON-serialisable parameters; a bad value raises
  :class:`JobParamsError` naming the parameter. Job size limits are enforced here.
- ``plan(params) -> list``: the chunks (JSON-serialisable specs), a pure function of the
  parameters, so every worker recomputes the same plan. A backend runs chunks anywhere, in any
  order, possibly twice; the store keeps each chunk once.
- ``run_chunk(params, chunk, progress, should_cancel) -> ChunkOutput``: the work. ``progress(done)``
  reports units done in this chunk; ``should_cancel()`` is polled between units (flights, blocks of
  designs); a cancelled chunk returns what it finished with ``partial=True``.
- ``summarize(params, chunk_summaries, load_table) -> dict``: the run's summary metrics.

Kinds that are one piece of work (``takeoff``, ``flight``) are built with :func:`single_chunk`
from a plain ``run(params, progress, should_cancel) -> ChunkOutput``.

This module imports nothing of the project: the kind modules beside it build on it, and
:mod:`jobs.kinds` registers them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

__all__ = [
    "JobKind", "ChunkOutput", "JobParamsError", "JobFailed", "KINDS", "get", "register",
    "names", "single_chunk", "MAX_FLIGHTS", "MAX_FLIGHT_DURATION_S", "MAX_SEED",
    "check_keys", "number", "integer", "choice", "seed", "derive_seeds",
]

#: at most this many flights in one campaign job
MAX_FLIGHTS = 2_000
#: at most this many simulated seconds per flight (take-off or full cycle)
MAX_FLIGHT_DURATION_S = 3_600.0
#: the largest master seed (seeds are stored as signed 64-bit integers)
MAX_SEED = 2**63 - 1

Progress = Callable[[float], None]
ShouldCancel = Callable[[], bool]
TableLoader = Callable[[str], pd.DataFrame]


class JobParamsError(ValueError):
    """Bad job parameters; names the parameter (``field``), the value and what is allowed."""

    def __init__(self, field: str, message: str):
        self.field = field
        super().__init__(message)


class JobFailed(Exception):
    """A job that cannot complete; its message is shown to the user as the run's error."""


@dataclass
class ChunkOutput:
    """What one chunk produced: tables (stored as Parquet), a summary, units of work done."""

    tables: dict[str, pd.DataFrame] = field(default_factory=dict)
    summary: dict[str, Any] = field(default_factory=dict)
    units: int = 0
    partial: bool = False


@dataclass(frozen=True)
class JobKind:
    """One kind of job; see the module docstring for the contract of each function."""

    name: str
    description: str
    validate: Callable[[Mapping[str, Any]], dict]
    plan: Callable[[dict], list]
    run_chunk: Callable[[dict, Any, Progress, ShouldCancel], ChunkOutput]
    summarize: Callable[[dict, list[dict], TableLoader], dict]
    #: units of work of one chunk spec, ``units(params, chunk)`` (designs, flights, runs)
    units: Callable[[dict, Any], int]
    unit_name: str
    #: the table that result.csv returns by default
    primary_table: str
    #: JSON schema of ``params`` (used in the OpenAPI document)
    params_schema: dict = field(default_factory=dict)
    #: the master seed of normalised params, or None for deterministic kinds
    seed_of: Callable[[dict], int | None] = lambda params: None
    #: ``depends_on(params, index) -> [chunk indices]`` whose results chunk ``index`` needs;
    #: a kind that sets it gets ``run_chunk(params, chunk, progress, should_cancel, results)``
    #: with ``results`` their summaries by index (the worker waits for them, or runs them)
    depends_on: Callable[[dict, int], list[int]] | None = None


#: the registry: kind name -> JobKind
KINDS: dict[str, JobKind] = {}


def register(kind: JobKind) -> JobKind:
    """Add (or replace) a kind in the registry."""
    KINDS[kind.name] = kind
    return kind


def names() -> list[str]:
    return sorted(KINDS)


def get(name: object) -> JobKind:
    """The kind called ``name``; an unknown name raises JobParamsError on ``kind``."""
    if not isinstance(name, str) or name not in KINDS:
        raise JobParamsError("kind", f"kind={name!r} is not allowed: must be one of "
                             + ", ".join(names()))
    return KINDS[name]


def single_chunk(name: str, description: str, validate, run, summarize=None, *, units,
                 unit_name: str, primary_table: str, params_schema=None, seed_of=None) -> JobKind:
    """A kind that is one chunk: ``run(params, progress, should_cancel) -> ChunkOutput``."""

    def run_chunk(params, chunk, progress, should_cancel):
        return run(params, progress, should_cancel)

    def default_summary(params, summaries, load_table):
        return dict(summaries[0]) if summaries else {}

    return JobKind(name=name, description=description, validate=validate,
                   plan=lambda params: [0], run_chunk=run_chunk,
                   summarize=summarize or default_summary,
                   units=lambda params, chunk, _u=units: _u, unit_name=unit_name,
                   primary_table=primary_table, params_schema=params_schema or {},
                   seed_of=seed_of or (lambda params: None))


# ---------------------------------------------------------------------------------------------
# parameter helpers shared by the kinds


def check_keys(params: Mapping[str, Any], allowed: Sequence[str]) -> None:
    if not isinstance(params, Mapping):
        raise JobParamsError("params", "params must be a JSON object")
    for key in params:
        if key not in allowed:
            raise JobParamsError(str(key), f"unknown parameter {key!r}: allowed are "
                                 + ", ".join(allowed))


def number(name: str, value: object, *, lo: float | None = None, hi: float | None = None,
           lo_open: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise JobParamsError(name, f"{name}={value!r} is not allowed: must be a number")
    x = float(value)
    bad = not math.isfinite(x) or (lo is not None and (x <= lo if lo_open else x < lo)) or (
        hi is not None and x > hi)
    if bad:
        rng = []
        if lo is not None:
            rng.append(f"{'>' if lo_open else '>='} {lo:g}")
        if hi is not None:
            rng.append(f"<= {hi:g}")
        raise JobParamsError(name, f"{name}={value!r} is not allowed: must be a finite number "
                             + " and ".join(rng))
    return x


def integer(name: str, value: object, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | float) or (
            isinstance(value, float) and not value.is_integer()) or not lo <= value <= hi:
        raise JobParamsError(name, f"{name}={value!r} is not allowed: must be an integer "
                             f"from {lo:,} to {hi:,}")
    return int(value)


def choice(name: str, value: object, allowed: Sequence[str]) -> str:
    if value not in allowed:
        raise JobParamsError(name, f"{name}={value!r} is not allowed: must be one of "
                             + ", ".join(map(str, allowed)))
    return str(value)


def seed(params: Mapping[str, Any]) -> int:
    """The master seed; a missing one is drawn once and stored, so the run can be repeated."""
    if params.get("seed") is None:
        return int(np.random.SeedSequence().entropy % (MAX_SEED + 1))
    return integer("seed", params["seed"], 0, MAX_SEED)


def derive_seeds(master_seed: int, n: int) -> list[int]:
    """The per-flight seeds of a campaign: flight i always gets the same seed for one master."""
    state = np.random.SeedSequence(master_seed).generate_state(2 * n, dtype=np.uint32)
    pairs = state.reshape(n, 2).astype(np.uint64)
    return [int((hi << np.uint64(31)) ^ lo) for hi, lo in pairs]
