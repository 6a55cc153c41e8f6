"""Monte Carlo landing campaigns (Sect. 20.5, Table 20.3).

A campaign flies N full cycles per (aircraft, nominal wind) with independent seeds derived from
one master seed, in parallel over processes, and summarises the touch-downs in the layout of
Table 20.3.  The flight itself is a function ``flight(task) -> dict`` (one row of metrics); the
default is :func:`flight_row`, and tests or other layers may pass their own, so the
bookkeeping here (seeds, order, parallelism, cancellation, summary) is independent of the plant.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import asdict, dataclass, replace
from functools import lru_cache

import numpy as np
import pandas as pd

__all__ = [
    "FlightTask",
    "campaign_tasks",
    "run_campaign",
    "summarise",
    "CampaignResult",
    "TOUCHED_DOWN",
    "FAILURES",
    "flight_row",
]

#: outcomes of a flight that touched the ground at a known point
TOUCHED_DOWN = ("landed", "off_rails")
#: outcomes counted as failures in Table 20.3
FAILURES = ("stall", "crash", "tether_break", "timeout")


@dataclass(frozen=True)
class FlightTask:
    """One flight of a campaign: everything needed to run it in another process."""

    #: position of the flight in the campaign (rows come back in this order)
    index: int
    #: aircraft preset name ("light" or "heavy")
    aircraft: str
    #: nominal wind speed along the rails [m/s]
    wind_ms: float
    #: seed of this flight's random wind, derived from the master seed
    seed: int
    #: controller variant ("chapter", "scheduled", "scheduled+go-around")
    controller: str
    #: random wind model ("uniform": the chapter's; "dryden"; "none")
    disturbance: str = "uniform"
    #: the uniform model's time between samples [s]
    gust_period_s: float = 2.0
    #: a sized design flown instead of the preset (its plain numbers,
    #: :class:`simulation.plant.scaling.DesignInputs`); ``aircraft`` is then its label
    design: object | None = None
    #: the uniform model's half-width, a fraction of the nominal wind [-]
    gust_amplitude: float = 0.3
    #: the Dryden model's W20 [m/s] (None: max(wind, 3 m/s)); NaN in tables when None
    w20_ms: float | None = None
    #: the best controllers' launch decision, another than the default (None: the default,
    #: ``CycleSettings.launch_gust_limit_ms``, a sized design's own) [m/s]; a campaign's, not
    #: in its rows
    launch_gust_limit_ms: float | None = None


def derive_seeds(master_seed: int, count: int) -> list[int]:
    """``count`` independent 63-bit seeds from one master seed (numpy SeedSequence spawning)."""
    children = np.random.SeedSequence(master_seed).spawn(count)
    return [int(c.generate_state(1, dtype=np.uint64)[0] >> np.uint64(1)) for c in children]


def campaign_tasks(aircraft: Sequence[str], winds_ms: Sequence[float], flights: int,
                   master_seed: int, controller: str = "chapter",
                   disturbance: str = "uniform", gust_period_s: float = 2.0,
                   design: object | None = None, gust_amplitude: float = 0.3,
                   w20s_ms: Sequence[float | None] = (None,),
                   launch_gust_limit_ms: float | None = None) -> list[FlightTask]:
    """The flights of a campaign, aircraft-major, then turbulence intensity, then wind, then
    flight, each with its own seed.

    Seeds depend only on the master seed and the flight's (aircraft, wind, flight) position, so
    a campaign re-run with the same arguments flies exactly the same winds, in any number of
    processes, and every intensity of ``w20s_ms`` (the Dryden W20 axis of a landing envelope)
    flies the same random sequences scaled (common random numbers: the envelope's steps are
    the intensity's, not the seeds'). ``design``: a sized design
    (:class:`simulation.plant.scaling.DesignInputs`) flown by every task, with ``aircraft``
    its label.
    """
    winds = [float(w) for w in winds_ms]
    seeds = derive_seeds(master_seed, len(aircraft) * len(winds) * flights)
    tasks = []
    for ia, a in enumerate(aircraft):
        for w20 in w20s_ms:
            for iw, w in enumerate(winds):
                for k in range(flights):
                    seed = seeds[(ia * len(winds) + iw) * flights + k]
                    tasks.append(FlightTask(len(tasks), a, w, seed, controller, disturbance,
                                            float(gust_period_s), design,
                                            float(gust_amplitude),
                                            None if w20 is None else float(w20),
                                            launch_gust_limit_ms))
    return tasks


def _default_flight(task: FlightTask) -> dict:
    return flight_row(task.aircraft, task.wind_ms, task.seed, task.controller, task.disturbance,
                      task.gust_period_s, design=task.design,
                      gust_amplitude=task.gust_amplitude, w20_ms=task.w20_ms,
                      launch_gust_limit_ms=task.launch_gust_limit_ms)


def _run_one(flight: Callable[[FlightTask], dict], task: FlightTask) -> dict:
    row = flight(task)
    fields = asdict(task)
    # the design's numbers and the launch decision stay with the campaign, not every row
    fields.pop("design")
    fields.pop("launch_gust_limit_ms")
    return {**fields, **row}


@dataclass
class CampaignResult:
    """Per-flight rows (one per flight, in task order) and the Table 20.3-style summary."""

    flights: pd.DataFrame
    summary: pd.DataFrame
    #: True when the campaign was cancelled before every flight was flown
    partial: bool = False


def run_campaign(
    tasks: Iterable[FlightTask],
    workers: int | None = None,
    flight: Callable[[FlightTask], dict] | None = None,
    progress: Callable[[int, int], None] | None = None,
    should_cancel: Callable[[], bool] | None = None,
) -> CampaignResult:
    """Fly every task, in parallel over ``workers`` processes (default: one per core).

    ``progress(done, total)`` is called after each flight; ``should_cancel()`` is checked between
    flights, and when it says yes no new flight starts, the running ones finish, and the result
    holds the flights done so far with ``partial=True``.
    """
    tasks = list(tasks)
    flight = flight or _default_flight
    workers = max(1, min(workers or os.cpu_count() or 1, len(tasks) or 1))
    rows: list[dict] = []
    cancelled = False
    if workers == 1:
        for task in tasks:
            if should_cancel and should_cancel():
                cancelled = True
                break
            rows.append(_run_one(flight, task))
            if progress:
                progress(len(rows), len(tasks))
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            queue = iter(tasks)
            running = set()
            # keep at most two flights per worker in flight, so a cancel stops quickly
            for task in queue:
                running.add(pool.submit(_run_one, flight, task))
                if len(running) >= 2 * workers:
                    break
            while running:
                finished, running = wait(running, return_when=FIRST_COMPLETED)
                for future in finished:
                    rows.append(future.result())
                    if progress:
                        progress(len(rows), len(tasks))
                if should_cancel and should_cancel():
                    cancelled = True
                    continue
                for task in queue:
                    running.add(pool.submit(_run_one, flight, task))
                    if len(running) >= 2 * workers:
                        break
    frame = pd.DataFrame(rows)
    if len(frame):
        frame = frame.sort_values("index", kind="stable").reset_index(drop=True)
    return CampaignResult(frame, summarise(frame), partial=cancelled and len(rows) < len(tasks))


def _stat(values: pd.Series, fn: str) -> float:
    values = values.dropna()
    if len(values) == 0:
        return math.nan
    return float(values.mean() if fn == "mean" else values.std(ddof=1) if len(values) > 1 else 0.0)


def intensity_axis(flights: pd.DataFrame) -> bool:
    """Whether the flights span several turbulence intensities (a landing envelope)."""
    return "w20_ms" in flights and flights["w20_ms"].nunique(dropna=False) > 1


def summarise(flights: pd.DataFrame) -> pd.DataFrame:
    """Table 20.3 layout, one row per (aircraft, nominal wind), and per Dryden intensity
    ``w20_ms`` when the campaign flew several.

    Mean and standard deviation of the touch-down point X, Y and the horizontal landing speed V
    over the flights that touched down (on or off the rails); % landed on the rails; % off the
    rails; % failures (stall, crash, tether break, timeout); % aborted (given up safely: the
    aircraft climbed away to a hold, see :mod:`simulation.cycle`; neither a success nor a
    failure).
    """
    keys = ["aircraft", "w20_ms", "wind_ms"] if intensity_axis(flights) else ["aircraft",
                                                                              "wind_ms"]
    columns = [*keys, "flights", "landed_pct", "off_rails_pct", "failure_pct", "aborted_pct",
               "mean_x_m", "std_x_m", "mean_y_m", "std_y_m", "mean_speed_ms", "std_speed_ms"]
    if len(flights) == 0:
        return pd.DataFrame(columns=columns)
    rows = []
    for key, group in flights.groupby(keys, sort=False, dropna=False):
        n = len(group)
        down = group[group["outcome"].isin(TOUCHED_DOWN)]
        rows.append({
            **{k: (float(v) if k != "aircraft" else v) for k, v in zip(keys, key, strict=True)},
            "flights": n,
            "landed_pct": 100.0 * float((group["outcome"] == "landed").sum()) / n,
            "off_rails_pct": 100.0 * float((group["outcome"] == "off_rails").sum()) / n,
            "failure_pct": 100.0 * float(group["outcome"].isin(FAILURES).sum()) / n,
            "aborted_pct": 100.0 * float((group["outcome"] == "aborted").sum()) / n,
            "mean_x_m": _stat(down["touchdown_x_m"], "mean"),
            "std_x_m": _stat(down["touchdown_x_m"], "std"),
            "mean_y_m": _stat(down["touchdown_y_m"], "mean"),
            "std_y_m": _stat(down["touchdown_y_m"], "std"),
            "mean_speed_ms": _stat(down["landing_speed_ms"], "mean"),
            "std_speed_ms": _stat(down["landing_speed_ms"], "std"),
        })
    return pd.DataFrame(rows, columns=columns)


@lru_cache(maxsize=8)
def _sized(design):
    """A campaign's sized design, once per process (``design``: a ``DesignInputs``, or a
    ``(DesignInputs, ScalingRules)`` pair to size it by other rules)."""
    from simulation.plant.scaling import plant_for_design

    return plant_for_design(*design) if isinstance(design, tuple) else plant_for_design(design)


def flight_row(aircraft: str, wind_ms: float, seed: int, controller: str = "chapter",
               disturbance: str = "uniform", gust_period_s: float = 2.0,
               design: object | None = None, gust_amplitude: float = 0.3,
               w20_ms: float | None = None,
               launch_gust_limit_ms: float | None = None) -> dict:
    """One campaign row: outcome and touch-down metrics of one full cycle (of the preset
    ``aircraft``, or of the sized ``design``, :class:`simulation.plant.scaling.DesignInputs`).
    ``launch_gust_limit_ms``: another launch decision than
    ``CycleSettings.launch_gust_limit_ms`` (None: that one, a sized design's own)."""
    from simulation.cycle import run_flight
    from simulation.settings import RunSettings, with_launch_limit

    settings, sized_plant = RunSettings(log_every=50), {}
    if design is not None:
        sized = _sized(design)
        settings = replace(sized.run_settings, log_every=50)
        sized_plant = {"cycle": sized.cycle_settings, "plant": sized.plant,
                       "airframe": sized.airframe}
    if launch_gust_limit_ms is not None:
        sized_plant["cycle"] = with_launch_limit(sized_plant.get("cycle"), launch_gust_limit_ms)
    res = run_flight(aircraft, wind_ms, seed, controller, disturbance, settings=settings,
                     gust_period_s=gust_period_s, gust_amplitude=gust_amplitude, w20_ms=w20_ms,
                     **sized_plant)
    m = res.metrics
    keys = ("touchdown_x_m", "touchdown_y_m", "landing_speed_ms", "sink_rate_ms",
            "slide_stop_x_m", "peak_tension_N", "go_arounds", "flight_time_s", "catch_gap_m",
            "takeoff_retries", "circuit_peak_onboard_power_W", "circuit_mean_onboard_power_W")
    row = {"outcome": res.outcome.value, **{k: m[k] for k in keys}}
    row["energy_balance_rel_error"] = res.invariants.energy_balance_rel_error
    return row

