"""The public Python API: size, sweep, solve, fly, run a campaign or a study, read a run.

One module for a notebook or a script (docs/api.md). Every function returns a pandas frame or a
frozen dataclass of frames, series and plain numbers, never a raw dict; the packages below keep
their own richer objects (each dataclass here holds it as ``raw`` where there is one).

    from awe_ltol import api

    design = api.size(api.TABLE_20_1["Aircraft 2"])     # Table 20.1's 10 m aircraft
    fig = api.fig_20_4()                                # both panels of Fig. 20.4
    flight = api.fly(design, wind_ms=4.0, seed=1)       # one full cycle
    runs = api.campaign(design, winds_ms=[0, 4], flights=4, seed=0)

Bad input raises the packages' own ``ValueError`` subclasses, each naming the input and what is
allowed (:class:`sizing.SizingInputError`, :class:`simulation.errors.SimulationParameterError`,
:class:`jobs.JobParamsError`).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

import sizing
from sizing.reference import TABLE_20_1_INPUTS, fig204_inputs

__all__ = ["TABLE_20_1", "Design", "Flight", "Campaign", "Run", "size", "sweep", "solve",
           "table_20_1", "fig_20_4", "sized_plant", "takeoff", "fly", "campaign", "study",
           "read_run", "list_runs"]

#: Table 20.1's three aircraft, as sizing inputs ("Aircraft 1" 5 m, "Aircraft 2" 10 m,
#: "Aircraft 3" 20 m)
TABLE_20_1 = TABLE_20_1_INPUTS
#: the presets of Table 20.2 that :func:`fly` and :func:`campaign` take by name
PRESETS = ("light", "heavy")


# --- sizing -----------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Design:
    """One sized design: its inputs and every output of Eqs. 20.1-20.8.

    ``row`` is one row of :func:`sweep` (SI units in the names: ``wingspan_m``,
    ``total_mass_kg``, ``ground_power_W``, ...); the properties name the ones most read.
    """

    row: pd.Series

    @property
    def feasible(self) -> bool:
        """Whether the added-mass fixed point of Eq. (20.8) has a solution."""
        return bool(self.row["feasible"])

    @property
    def wingspan_m(self) -> float:
        return float(self.row["wingspan_m"])

    @property
    def wing_area_m2(self) -> float:
        return float(self.row["wing_area_m2"])

    @property
    def total_mass_kg(self) -> float:
        """Mass in flight m + dm [kg]."""
        return float(self.row["total_mass_kg"])

    @property
    def ground_power_W(self) -> float:
        """Peak ground power, Eq. (20.4) [W]."""
        return float(self.row["ground_power_W"])

    @property
    def onboard_power_W(self) -> float:
        """Peak on-board power, Eq. (20.7) [W]."""
        return float(self.row["onboard_power_W"])

    @property
    def takeoff_speed_ms(self) -> float:
        return float(self.row["takeoff_speed_ms"])

    def table(self) -> pd.DataFrame:
        """The design as a two-column frame: ``quantity``, ``value``."""
        return self.row.rename_axis("quantity").reset_index(name="value")

    def mapping(self) -> Mapping[str, Any]:
        """The row as the read-only mapping the simulation and power layers take."""
        return self.row.to_dict()


def size(inputs: sizing.SizingInputs | None = None, **fields: float) -> Design:
    """Size one design (Eqs. 20.1-20.8).

    ``inputs``: a :class:`sizing.SizingInputs` (default: Table 20.1's shared inputs, the 10 m
    wing), e.g. ``TABLE_20_1["Aircraft 2"]``; ``fields``: inputs by their field names
    (``wingspan_m=5``, ``wing_loading_kg_m2=12``), one number each. For a grid use
    :func:`sweep`.
    """
    for name, value in fields.items():
        if np.ndim(value) != 0:
            raise sizing.SizingInputError(name, value, "one number (for a grid, use sweep)")
    frame = sizing.sweep(inputs, **fields)
    if len(frame) != 1:
        raise sizing.SizingInputError("inputs", f"{len(frame)} designs",
                                      "one design (for a grid, use sweep)")
    return Design(frame.iloc[0])


def sweep(inputs: sizing.SizingInputs | None = None, **axes) -> pd.DataFrame:
    """Size the full grid of ``axes`` (field name -> values), the other inputs from
    ``inputs``: one row per design, every input and output (:func:`sizing.sweep`)."""
    return sizing.sweep(inputs, **axes)


def solve(inputs: sizing.SizingInputs | None = None, free: str = "wing-loading",
          direction: str = "max", budgets: Mapping[str, float] | None = None,
          **axes) -> pd.DataFrame:
    """Inverse sizing: per grid point, the largest (``max``) or smallest value of ``free``
    (``wing-loading``, ``wingspan``, ``rail-length``) within ``budgets``
    (``max_ground_power`` [W], ``max_onboard_power`` [W], ``max_ground_area`` [m2],
    ``max_added_mass`` [kg], ``max_takeoff_speed`` [m/s]); :func:`sizing.solve.solve`."""
    from sizing.solve import solve as _solve

    return _solve(inputs, free=free, direction=direction, budgets=budgets, **axes)


def table_20_1() -> pd.DataFrame:
    """Ours beside the chapter's printed Table 20.1: aircraft, quantity, ours, chapter,
    relative difference."""
    from sizing.compare import table201_comparison

    return table201_comparison()


def fig_20_4(points: int = 93) -> pd.DataFrame:
    """Both panels of Fig. 20.4 (wing loading 2-25 kg/m^2; ``panel`` "a": the 1.6 m wing,
    "b": Table 20.1's 10 m wing), one row per design."""
    frames = []
    for panel in ("a", "b"):
        inputs = fig204_inputs(panel, points)
        frames.append(sizing.sweep(inputs, wing_loading_kg_m2=inputs.wing_loading_kg_m2)
                      .assign(panel=panel))
    frame = pd.concat(frames, ignore_index=True)
    return frame[["panel", *(c for c in frame.columns if c != "panel")]]


# --- simulation -------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Flight:
    """One simulated take-off or full cycle.

    ``timeseries`` is indexed by ``t_s`` (states, inputs, phase; SI units in the names);
    ``events`` one row per event (``t_s``, ``kind``, its values); ``metrics`` the run's scalars;
    ``invariants`` the energy balance and trim checks (``passed``); ``raw`` the simulation's
    :class:`simulation.result.Result`.
    """

    aircraft: str
    outcome: str
    metrics: pd.Series
    timeseries: pd.DataFrame
    events: pd.DataFrame
    invariants: pd.Series
    raw: Any = field(repr=False)


def _flight(aircraft: str, result) -> Flight:
    events = pd.DataFrame([e.as_dict() for e in result.events],
                          columns=None if result.events else ["t_s", "kind"])
    metrics = pd.Series({k: v for k, v in result.metrics.items()
                         if isinstance(v, int | float | str | bool | np.number)}, dtype=object)
    return Flight(aircraft, result.outcome.value, metrics, result.timeseries, events,
                  pd.Series(result.invariants.as_dict(), dtype=object), result)


def _sized(design: Design):
    from simulation.plant.scaling import plant_for_design

    return plant_for_design(design.mapping())


def _aircraft(aircraft: Design | str):
    """``(label, sized plant or None)`` of a design or a preset name."""
    if isinstance(aircraft, Design):
        return "design", _sized(aircraft)
    if aircraft not in PRESETS:
        from simulation.errors import SimulationParameterError

        raise SimulationParameterError("aircraft", aircraft,
                                       f"a Design or a preset, one of {', '.join(PRESETS)}")
    return aircraft, None


def sized_plant(design: Design) -> pd.DataFrame:
    """What the simulation makes of a sized design (:func:`simulation.plant.scaling.
    plant_for_design`): one row per sized quantity, ``group`` (aircraft, propulsion,
    ground_station, tether, pattern), ``quantity`` (SI units in the names), ``value``. Raises
    :class:`simulation.plant.scaling.DesignError` naming why a design cannot be flown."""
    report = _sized(design).report
    return pd.DataFrame([(group, name, float(value)) for group, values in report.items()
                         for name, value in values.items()],
                        columns=["group", "quantity", "value"])


def takeoff(aircraft: Design | str = "heavy", wind_ms: float = 0.0,
            duration_s: float = 30.0) -> Flight:
    """The linear take-off and climb-out of a sized design or a preset (``light``,
    ``heavy``) against ``wind_ms`` of head wind [m/s], for ``duration_s`` [s]."""
    from simulation.run import run_takeoff

    label, sized = _aircraft(aircraft)
    if sized is None:
        return _flight(label, run_takeoff(label, wind_ms=wind_ms, duration_s=duration_s))
    return _flight(label, run_takeoff(wind_ms=wind_ms, duration_s=duration_s, plant=sized.plant,
                                      airframe=sized.airframe, settings=sized.run_settings))


def fly(aircraft: Design | str = "heavy", wind_ms: float = 0.0, seed: int = 0,
        controller: str = "chapter", disturbance: str = "uniform",
        w20_ms: float | str | None = None, log_every: int = 10) -> Flight:
    """One full cycle (take-off, pattern, approach, landing) of a sized design or a preset.

    ``controller``: ``chapter``, ``scheduled`` or ``scheduled+go-around``; ``disturbance``:
    ``uniform`` (the chapter's), ``dryden`` (with ``w20_ms``) or ``none``; ``seed`` of the
    random wind; one log row every ``log_every`` steps of 2 ms. As ``python -m simulation
    run``; a sized design is refused in a wind above its limit (named in the error).
    """
    from simulation.cycle import run_flight
    from simulation.settings import RunSettings

    label, sized = _aircraft(aircraft)
    if sized is None:
        return _flight(label, run_flight(label, wind_ms, seed, controller, disturbance,
                                         settings=RunSettings(log_every=log_every),
                                         w20_ms=w20_ms))
    sized.check_winds([wind_ms], "wind_ms")
    result = run_flight(label, wind_ms, seed, controller, disturbance,
                        settings=dataclasses.replace(sized.run_settings, log_every=log_every),
                        cycle=sized.cycle_settings, plant=sized.plant, airframe=sized.airframe,
                        w20_ms=w20_ms)
    return _flight(label, result)


@dataclass(frozen=True, eq=False)
class Campaign:
    """A Monte Carlo landing campaign: ``flights`` one row per flight (outcome, touch-down
    point and speeds), ``summary`` Table 20.3's per aircraft and wind (shares in per cent)."""

    flights: pd.DataFrame
    summary: pd.DataFrame
    partial: bool = False


def campaign(aircraft: Design | str | Sequence[str] = ("light", "heavy"),
             winds_ms: Sequence[float] = (0.0, 2.0, 4.0, 6.0), flights: int = 10,
             seed: int = 0, controller: str = "chapter", disturbance: str = "uniform",
             workers: int | None = 1,
             progress: Callable[[int, int], None] | None = None) -> Campaign:
    """Fly ``flights`` full cycles per aircraft and wind, the random winds seeded from
    ``seed`` (the same arguments fly the same winds); ``aircraft``: a sized design, a preset
    or a list of presets. ``workers``: processes (1: in this one, the default; None: one per
    core). ``progress(done, total)`` after each flight. As ``python -m simulation campaign``.
    """
    from simulation.campaign import campaign_tasks, run_campaign

    design = None
    if isinstance(aircraft, Design):
        sized = _sized(aircraft)
        sized.check_winds(winds_ms, "winds_ms")
        names, design = ["design"], sized.design
    else:
        names = [aircraft] if isinstance(aircraft, str) else list(aircraft)
        for name in names:
            _aircraft(name)
    tasks = campaign_tasks(names, [float(w) for w in winds_ms], int(flights), int(seed),
                           controller, disturbance, design=design)
    res = run_campaign(tasks, workers=workers, progress=progress)
    return Campaign(res.flights, res.summary, res.partial)


# --- jobs: studies and stored runs ------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Run:
    """A stored run of the job backend.

    ``params`` and ``summary`` are flattened into series (nested keys joined by dots:
    ``design.wingspan``); :meth:`table` reads one of its tables (:attr:`table_names`), e.g. a
    study's ``designs``.
    """

    id: str
    kind: str
    status: str
    partial: bool
    seed: int | None
    code_version: str
    params: pd.Series
    summary: pd.Series
    table_names: tuple[str, ...]
    _tables: Mapping[str, pd.DataFrame] = field(repr=False)

    def table(self, name: str) -> pd.DataFrame:
        """One of the run's tables."""
        if name not in self._tables:
            raise KeyError(f"run {self.id} has no table {name!r}: it has "
                           f"{', '.join(self.table_names) or 'none'}")
        return self._tables[name]


#: the states a run ends in
_ENDED = ("succeeded", "failed", "cancelled")


def _flat(value: Mapping | None) -> pd.Series:
    if not value:
        return pd.Series(dtype=object)
    return pd.json_normalize(dict(value), sep=".").iloc[0].rename(None)


def _run(result) -> Run:
    return Run(result.id, result.kind, result.status, bool(result.partial), result.seed,
               result.code_version, _flat(result.params), _flat(result.summary),
               tuple(result.tables), dict(result.tables))


def _service(store_url: str | None, workers: int | None = None, backend: str = "embedded"):
    from jobs import JobService
    from jobs.backends import EmbeddedBackend, InlineBackend
    from jobs.store import Store

    store = Store(store_url)
    if backend == "inline":
        return JobService(store, InlineBackend(store))
    return JobService(store, EmbeddedBackend(store, workers=workers))


def study(params: Mapping[str, Any] | None = None, *, store_url: str | None = None,
          workers: int | None = None, timeout_s: float | None = None,
          progress: Callable[[int, int], None] | None = None, **fields: Any) -> Run:
    """Run a design study (the ``design_study`` job) on the embedded backend and wait for it.

    ``params`` and ``fields``: the job's parameters as ``python -m studies study`` sends
    them (docs/studies.md): ``wingspan="5,10"`` or ``[5, 10]``, ``wind=[0, 4]``,
    ``flights=10``, ``round_flights=5``, ``controller``, ``seed``, budgets, ...
    ``store_url``: the run store (default: ``DATABASE_URL``, else ``AWE_DATA_DIR``'s
    ``runs.sqlite``); ``workers``: the backend's processes (default: one per core);
    ``progress(done, total)`` while it runs. Raises :class:`jobs.JobParamsError` naming a bad
    parameter; a failed study raises ``RuntimeError`` with its error. A study still running
    after ``timeout_s`` is cancelled: the run returned then has ``status`` ``cancelled``,
    ``partial`` True and the work finished before the cancel.
    """
    merged = {**dict(params or {}), **fields}
    service = _service(store_url, workers)
    try:
        job = service.submit("design_study", merged)
        start = time.monotonic()
        while (status := service.status(job))["status"] not in _ENDED:
            if progress is not None:
                progress(int(status["units_done"]), int(status["units_total"]))
            if timeout_s is not None and time.monotonic() - start > timeout_s:
                service.cancel(job)
                while (status := service.status(job))["status"] not in _ENDED:
                    time.sleep(0.1)
                break
            time.sleep(0.25)
        if progress is not None:
            progress(int(status["units_done"]), int(status["units_total"]))
        if status["status"] == "failed":
            raise RuntimeError(f"study {job} failed: {status['error']}")
        return _run(service.result(job))
    finally:
        service.close()


def read_run(job_id: str, store_url: str | None = None,
             tables: Sequence[str] | None = None) -> Run:
    """A stored run by its id (from :func:`study`, the Runs page or ``GET /api/jobs``), with
    its tables (all, or ``tables``). Raises :class:`jobs.JobNotFound`, or
    :class:`jobs.ResultNotReady` for a run not finished."""
    from jobs import JobService
    from jobs.backends import InlineBackend
    from jobs.store import Store

    store = Store(store_url)
    service = JobService(store, InlineBackend(store, run=False))
    try:
        return _run(service.result(job_id, None if tables is None else list(tables)))
    finally:
        service.close()


def list_runs(kind: str | None = None, status: str | None = None, limit: int = 50,
              store_url: str | None = None) -> pd.DataFrame:
    """The stored runs, newest first: one row each (``id``, ``kind``, ``status``,
    ``progress``, ``created_at``, ``finished_at``, ``error``, ...)."""
    from jobs import JobService
    from jobs.backends import InlineBackend
    from jobs.store import Store

    store = Store(store_url)
    service = JobService(store, InlineBackend(store, run=False))
    try:
        runs = service.list_runs(kind=kind, status=status, limit=limit)
    finally:
        service.close()
    columns = ["id", "kind", "status", "progress", "units_done", "units_total", "created_at",
               "finished_at", "error", "partial", "submitter"]
    return pd.DataFrame([{c: r.get(c) for c in columns} for r in runs], columns=columns)
