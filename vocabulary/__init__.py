"""The tool's names, defined once: the bottom layer, importing nothing of the project (nor numba).

Every layer above checks its inputs against these tuples and the pages keep only their labels,
keyed by them (``tests/test_vocabulary.py`` holds the keys equal). Adding a controller is one
edit here, then its laws in :mod:`simulation.cycle` and its labels on the pages.
"""

from __future__ import annotations

__all__ = [
    "AIRCRAFT",
    "BEST_CONTROLLER",
    "CONTROLLERS",
    "DISTURBANCES",
    "GROUND_STATIONS",
    "JOB_KINDS",
    "OUTCOMES",
    "PRECISE_CONTROLLERS",
    "SELFTEST_KINDS",
]

#: the chapter's aircraft presets (Table 20.2)
AIRCRAFT = ("heavy", "light")

#: the full cycle's controllers: the chapter's (one LQR, no go-around), the LQR gain-scheduled
#: on airspeed, and the same with the go-around monitor (the best)
CONTROLLERS = ("chapter", "scheduled", "scheduled+go-around")
#: the controllers that fly the precise guidance (the glide line, the course over the ground)
PRECISE_CONTROLLERS = ("scheduled", "scheduled+go-around")
BEST_CONTROLLER = "scheduled+go-around"

#: the random wind models: the chapter's uniform gusts, MIL-F-8785C Dryden, still mean wind
DISTURBANCES = ("uniform", "dryden", "none")

#: how a full cycle ends, best first (``landed``: caught on the rails; ``aborted``: a safe
#: give-up, on the rails or back in the circuit)
OUTCOMES = ("landed", "off_rails", "aborted", "stall", "crash", "tether_break", "timeout")

#: the presets' ground stations: Table 20.2 as printed, and calibrated to the chapter's runs
GROUND_STATIONS = ("table-20.2", "chapter-calibrated")

#: the job kinds a user submits (``jobs.kinds`` registers one of each)
JOB_KINDS = ("sweep", "takeoff", "flight", "campaign", "design_study", "yield_map",
             "sensitivity")
#: the job kinds of the tests: fake flights, no simulation
SELFTEST_KINDS = ("selftest_campaign", "selftest_design_study")
