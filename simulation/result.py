"""The result of one simulated run: time series, events, outcome, metrics, invariant checks."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

import pandas as pd

__all__ = ["Outcome", "Event", "InvariantReport", "Result"]


class Outcome(Enum):
    """How a run ended (take-off runs: the first six; full cycles: see ``simulation.cycle``)."""

    OK = "ok"  #: ran to its end (take-off: climbing, nothing broke)
    TETHER_BREAK = "tether_break"  #: strain above the breaking elongation
    STALL = "stall"  #: angle of attack past the stall for longer than the stated time
    CRASH = "crash"  #: ground contact in free flight, or a non-finite state
    SLIDE_OVERRUN = "slide_overrun"  #: the slide passed the rails' front end
    #: no lift-off: every take-off attempt was aborted, or the run ended on the slide
    NO_LIFTOFF = "no_liftoff"
    #: full cycle: touched down inside the rails' footprint, caught, the slide at rest
    LANDED = "landed"
    #: full cycle: touched down (at the cradle height) outside the rails' footprint
    OFF_RAILS = "off_rails"
    #: full cycle: not landed within the longest flight time
    TIMEOUT = "timeout"
    #: full cycle: given up safely, neither a success nor a failure: the take-off retries
    #: all stopped on the rails, or the landing was abandoned after the allowed go-arounds
    #: and the aircraft climbed back to the pattern altitude (a hold)
    ABORTED = "aborted"


@dataclass(frozen=True)
class Event:
    """Something that happened at time ``t_s``: ``kind`` and the values that describe it."""

    t_s: float
    kind: str
    data: dict[str, float] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        return {"t_s": self.t_s, "kind": self.kind, **self.data}


@dataclass(frozen=True)
class InvariantReport:
    """Physics checks run on every simulation (the awebox habit)."""

    #: change of kinetic + potential + elastic energy over the run [J]
    energy_change_J: float
    #: work of motors, propeller, frictions, aerodynamics and tether loads over the run [J]
    work_J: float
    #: |energy change - work| / (sum of |work terms| + |energy change|) [-]
    energy_balance_rel_error: float
    #: tolerance on the relative error [-]
    energy_balance_tolerance: float
    #: max |dx/dt| at the trim the LQR was designed on [SI]
    trim_residual: float
    #: tolerance on the trim residual
    trim_residual_tolerance: float = 1e-8

    @property
    def passed(self) -> bool:
        return (
            self.energy_balance_rel_error <= self.energy_balance_tolerance
            and self.trim_residual <= self.trim_residual_tolerance
        )

    def as_dict(self) -> dict[str, Any]:
        return {
            "energy_change_J": self.energy_change_J,
            "work_J": self.work_J,
            "energy_balance_rel_error": self.energy_balance_rel_error,
            "energy_balance_tolerance": self.energy_balance_tolerance,
            "trim_residual": self.trim_residual,
            "trim_residual_tolerance": self.trim_residual_tolerance,
            "passed": self.passed,
        }


@dataclass
class Result:
    """One run: ``timeseries`` (DataFrame indexed by ``t_s``), ``events``, ``outcome``,
    ``metrics`` (scalars, SI units in their names) and ``invariants``."""

    timeseries: pd.DataFrame
    events: list[Event]
    outcome: Outcome
    metrics: dict[str, float]
    invariants: InvariantReport
    settings: dict[str, Any] = field(default_factory=dict)

    def events_of(self, kind: str) -> list[Event]:
        """The events of one kind."""
        return [e for e in self.events if e.kind == kind]

    def summary(self) -> dict[str, Any]:
        """Metrics, outcome, invariants and events as one JSON-ready dict."""

        def clean(v: Any) -> Any:
            if isinstance(v, float) and not math.isfinite(v):
                return None
            return v

        return {
            **{k: clean(v) for k, v in self.metrics.items()},
            "outcome": self.outcome.value,
            "invariants": self.invariants.as_dict(),
            "events": [e.as_dict() for e in self.events],
            "settings": self.settings,
        }

    def to_json(self) -> str:
        return json.dumps(self.summary(), indent=2, default=str)
