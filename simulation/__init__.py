"""Hybrid plant model, controllers and runs of the linear take-off (chapter 20, Sect. 20.4-20.5).

Public entry points: :func:`simulation.run.run_takeoff` and the :class:`simulation.result.Result`
it returns; ``python -m simulation takeoff --help`` is the command line.
"""

from simulation.errors import SimulationParameterError

__all__ = ["SimulationParameterError"]
