"""Flight phases as an explicit state machine (Sect. 20.4.3; room for the next issue).

``ON_SLIDE -> CLIMB -> PATTERN -> APPROACH -> FINAL -> TOUCHDOWN -> DONE``, with ``GO_AROUND``
from ``APPROACH``/``FINAL`` back to ``PATTERN``. This issue flies ``ON_SLIDE -> CLIMB ->
PATTERN``; the transitions of the landing are declared so the next issue only adds their guards.
Both the ground station and the aircraft know whether the aircraft is on the slide (a proximity
switch); apart from that the ground station sees only its motors and the tether tension.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

__all__ = ["Phase", "ALLOWED", "PhaseMachine", "PhaseError"]


class Phase(Enum):
    """Phases of one cycle."""

    ON_SLIDE = "on_slide"  #: on the slide, accelerated along the rails; propeller off
    CLIMB = "climb"  #: after lift-off, propeller on, climbing to the first way point
    PATTERN = "pattern"  #: low-tension flight along the way points
    APPROACH = "approach"  #: descending towards the rails
    FINAL = "final"  #: aligned with the rails (Eqs. 20.20-20.21), winch reels in
    TOUCHDOWN = "touchdown"  #: engaged by the slide, which brakes with the aircraft on it
    GO_AROUND = "go_around"  #: approach aborted, climbing back to the pattern
    DONE = "done"  #: the run is over (any outcome)


#: permitted transitions
ALLOWED: dict[Phase, frozenset[Phase]] = {
    Phase.ON_SLIDE: frozenset({Phase.CLIMB, Phase.DONE}),
    Phase.CLIMB: frozenset({Phase.PATTERN, Phase.DONE}),
    Phase.PATTERN: frozenset({Phase.APPROACH, Phase.DONE}),
    Phase.APPROACH: frozenset({Phase.FINAL, Phase.GO_AROUND, Phase.DONE}),
    Phase.FINAL: frozenset({Phase.TOUCHDOWN, Phase.GO_AROUND, Phase.DONE}),
    Phase.TOUCHDOWN: frozenset({Phase.DONE}),
    Phase.GO_AROUND: frozenset({Phase.PATTERN, Phase.DONE}),
    Phase.DONE: frozenset(),
}


class PhaseError(RuntimeError):
    """A transition the machine does not allow (a programming error, not bad input)."""


@dataclass
class PhaseMachine:
    """The current phase and the history of transitions ``(t, from, to, reason)``."""

    phase: Phase = Phase.ON_SLIDE
    history: list[tuple[float, Phase, Phase, str]] = field(default_factory=list)

    def go(self, t: float, new: Phase, reason: str) -> None:
        """Move to ``new`` at time ``t``; raises :class:`PhaseError` if not allowed."""
        if new not in ALLOWED[self.phase]:
            raise PhaseError(f"{self.phase.name} -> {new.name} is not a permitted transition")
        self.history.append((t, self.phase, new, reason))
        self.phase = new
