"""Fingerprints of the tool's behaviour, to check a refactoring changes none of it.

Prints one line per case: ``name  sha256`` of the case's outputs (a flight's outcome, metrics,
events and logged time series; a take-off's; the sizing table, a sweep, an inverse solve and a
small design study's JSON). Run it before and after a change and ``diff`` the two outputs:
every line must match byte for byte. ``--quick`` flies one seed per case.

    .venv/bin/python scripts/behaviour_digest.py > before.txt
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys

_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, _ROOT)


def _sha(payload: bytes) -> str:
    return hashlib.sha256(payload).hexdigest()[:16]


def _result_digest(res) -> str:
    parts = [res.outcome.value, json.dumps(res.metrics, sort_keys=True, default=repr),
             json.dumps([(e.t_s, e.kind, e.data) for e in res.events], default=repr),
             res.timeseries.to_csv(float_format="%.17g")]
    return _sha("\n".join(parts).encode())


def _what(res) -> str:
    return f"{res.outcome.value}/{res.metrics['go_arounds']}ga"


def _flights(seeds):
    from simulation.cycle import run_flight
    from simulation.plant.presets import plant_preset

    for aircraft in ("heavy", "light"):
        for controller in ("chapter", "scheduled", "scheduled+go-around"):
            for wind in (0.0, 6.0):
                for disturbance in ("uniform", "dryden"):
                    for seed in seeds:
                        res = run_flight(aircraft, wind, seed, controller, disturbance)
                        yield (f"flight {aircraft} {controller} {wind:g} {disturbance} {seed}",
                               _result_digest(res))
    for controller in ("chapter", "scheduled+go-around"):
        for seed in seeds:
            res = run_flight("heavy", 6.0, seed, controller, "uniform",
                             plant=plant_preset("heavy", "chapter-calibrated"))
            yield f"flight heavy calibrated {controller} 6 {seed}", _result_digest(res)


def _harsh_flights(seeds):
    """Go-arounds, aborts, stalls and the gust margin: 0.5-s gusts, moderate turbulence."""
    from simulation.cycle import CycleSettings, run_flight

    margin = CycleSettings.from_flat(gust_margin_sigmas=2.5)
    picky = CycleSettings.from_flat(go_around_dh_m=0.05, max_go_arounds=1)  # go-arounds, aborts
    always = CycleSettings.from_flat(launch_gust_limit_ms=0.0)  # flies into moderate turbulence
    for aircraft in ("heavy", "light"):
        for seed in range(6 * len(seeds)):
            for controller in ("scheduled", "scheduled+go-around"):
                res = run_flight(aircraft, 6.0, seed, controller, "uniform", gust_period_s=0.5)
                yield (f"harsh {aircraft} {controller} 0.5s {seed} {_what(res)}",
                       _result_digest(res))
            res = run_flight(aircraft, 6.0, seed, "scheduled+go-around", "dryden",
                             w20_ms="moderate", cycle=always)
            yield f"harsh {aircraft} moderate {seed} {_what(res)}", _result_digest(res)
        for seed in range(3):
            res = run_flight(aircraft, 6.0, seed, "scheduled+go-around", "uniform",
                             gust_period_s=0.5, cycle=picky)
            yield f"picky {aircraft} {seed} {_what(res)}", _result_digest(res)
        res = run_flight(aircraft, 4.0, 3, "scheduled+go-around", "dryden", cycle=margin)
        yield f"margin {aircraft} {res.outcome.value}", _result_digest(res)


def _design_flights(seeds):
    from simulation.cycle import run_flight
    from studies.study_flights import sized_design_of

    _row, sized = sized_design_of({"wingspan": 10.0})
    for controller in ("chapter", "scheduled", "scheduled+go-around"):
        for wind in (0.0, 6.0):
            for disturbance in ("uniform", "dryden"):
                for seed in seeds[:1]:
                    res = run_flight("design", wind, seed, controller, disturbance,
                                     settings=sized.run_settings, cycle=sized.cycle_settings,
                                     plant=sized.plant, airframe=sized.airframe)
                    yield (f"design10 {controller} {wind:g} {disturbance} {seed}",
                           _result_digest(res))


def _flat(settings) -> dict:
    """A settings object by its flat field names (the names the CLIs and stored runs use)."""
    import dataclasses

    return settings.flat() if hasattr(settings, "flat") else dataclasses.asdict(settings)


def _sized_plants():
    """The plant, settings and report sized for designs across the space."""
    from studies.study_flights import sized_design_of

    for span, loading in ((1.6, 10.0), (5.0, 15.0), (10.0, 15.0), (20.0, 24.0), (10.0, 4.0)):
        _row, sized = sized_design_of({"wingspan": span, "wing_loading": loading})
        parts = [repr(sized.plant), repr(sized.airframe),
                 repr(sorted(_flat(sized.run_settings).items())),
                 repr(sorted(_flat(sized.cycle_settings).items())),
                 json.dumps(sized.report, sort_keys=True, default=repr)]
        yield f"sized {span:g} m {loading:g} kg/m2", _sha("\n".join(parts).encode())


def _takeoffs():
    from simulation.run import run_takeoff

    for aircraft in ("heavy", "light"):
        yield f"takeoff {aircraft}", _result_digest(run_takeoff(aircraft, 0.0, 30.0))


def _cli(name, *args):
    out = subprocess.run([sys.executable, "-m", *args], capture_output=True, cwd=_ROOT,
                         check=True)
    return name, _sha(out.stdout)


def _commands():
    yield _cli("sizing table", "sizing", "table")
    yield _cli("sizing sweep", "sizing", "sweep", "--wingspan", "2:20:7",
               "--wing-loading", "4:24:5", "--format", "csv")
    yield _cli("sizing solve", "sizing", "solve", "--for", "wing-loading", "--max",
               "--wingspan", "2:20:2", "--max-ground-power", "20000", "--format", "csv")
    yield _cli("studies study", "studies", "study", "--wingspan", "3", "--wing-loading",
               "6:8:2", "--wind", "4", "--flights", "2", "--round-flights", "1", "--seed", "9",
               "--backend", "inline", "--format", "csv", "-o", "/dev/stdout")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="one seed per case")
    seeds = (1,) if ap.parse_args().quick else (1, 7)
    for gen in (_commands(), _sized_plants(), _takeoffs(), _flights(seeds), _harsh_flights(seeds),
                _design_flights(seeds)):
        for name, digest in gen:
            print(f"{name:55s} {digest}", flush=True)


if __name__ == "__main__":
    main()
