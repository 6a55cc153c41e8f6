"""The simulation package's own exception for bad parameters."""

from __future__ import annotations

__all__ = ["SimulationParameterError"]


class SimulationParameterError(ValueError):
    """A simulation parameter outside its allowed range; names the parameter, value and range."""

    def __init__(self, name: str, value: object, allowed: str):
        self.name, self.value, self.allowed = name, value, allowed
        super().__init__(f"{name}={value!r} is not allowed: must be {allowed}")
