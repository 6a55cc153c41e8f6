"""One sized design made a simulated plant: the sizing (Eqs. 20.1-20.8) of one set of inputs,
then :func:`simulation.plant.scaling.plant_for_design` on its plain numbers.

The inputs are named as the sizing CLI's options without the dashes (``wing_loading`` for
``--wing-loading``), in the CLI's units (the battery energy density in Wh/kg), as the job API
takes them: ``{"design": {"wingspan": 10, "wing_loading": 15, "rail_length": 12}}``. What is not
given keeps the sizing's default (Table 20.1's aircraft 2).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

__all__ = ["DESIGN_OPTIONS", "DesignParamError", "design_inputs_from_params", "size_design",
           "sized_plant"]


def _options() -> dict[str, str]:
    from sizing.cli import OPTION_OF_INPUT

    return {option.lstrip("-").replace("-", "_"): name
            for name, (option, _unit) in OPTION_OF_INPUT.items()}


#: design parameter (the sizing CLI's option, ``-`` as ``_``) -> SizingInputs field
DESIGN_OPTIONS: dict[str, str] = _options()


class DesignParamError(ValueError):
    """A design parameter that is not allowed; ``field`` names it (``design.wingspan``)."""

    def __init__(self, field: str, message: str):
        self.field = field
        super().__init__(message)


def design_inputs_from_params(design: object) -> dict[str, float]:
    """The design's sizing inputs, by their option names, checked one by one (single numbers
    within the sizing's ranges), with every default filled in: what a stored run names."""
    from sizing import SizingInputError, SizingInputs

    if not isinstance(design, Mapping):
        raise DesignParamError("design", f"design={design!r} is not allowed: must be an object "
                               "of sizing inputs by the sizing CLI's names, e.g. "
                               '{"wingspan": 10, "wing_loading": 15}')
    for key in design:
        if key not in DESIGN_OPTIONS:
            raise DesignParamError(f"design.{key}", f"design.{key!s} is not a sizing input: "
                                   "allowed are " + ", ".join(DESIGN_OPTIONS))
    defaults = SizingInputs()
    out: dict[str, float] = {}
    for param, field_name in DESIGN_OPTIONS.items():
        value = design.get(param, getattr(defaults, field_name))
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise DesignParamError(f"design.{param}", f"design.{param}={value!r} is not "
                                   "allowed: must be one number")
        try:
            SizingInputs(**{field_name: float(value)})
        except SizingInputError as err:
            raise DesignParamError(f"design.{param}", f"design.{param}={value!r} is not "
                                   f"allowed: must be {err.allowed}") from None
        out[param] = float(value)
    return out


def size_design(inputs: Mapping[str, float]) -> dict[str, Any]:
    """The sizing row of one design (inputs by option name, as
    :func:`design_inputs_from_params` returns them): every input and output of
    ``python -m sizing sweep --format json``. An infeasible design (the added-mass fixed point
    has no solution) raises :class:`DesignParamError` saying so."""
    import numpy as np

    from sizing import SizingInputs, sweep

    # one-element arrays: numpy's arithmetic (inf, NaN) rather than Python's exceptions for
    # extreme but allowed inputs, which the finite check below then refuses
    try:
        with np.errstate(all="ignore"):
            row = sweep(SizingInputs(**{DESIGN_OPTIONS[k]: np.array([v])
                                        for k, v in inputs.items()})).iloc[0]
    except ArithmeticError:  # the sizing's shared scalars overflow in Python's arithmetic
        raise DesignParamError("design", "design is not allowed: its sizing overflows (an "
                               "input far outside any aircraft's range)") from None
    out = {k: (bool(v) if k == "feasible" else float(v)) for k, v in row.items()}
    if not out["feasible"]:
        raise DesignParamError("design", "design is not allowed: its sizing is infeasible (the "
                               "added-mass fixed point of Eqs. 20.3-20.8 has no solution: each "
                               "kilogram of batteries and motors needs more than a kilogram "
                               "more); lower the wing loading or the target height")
    if not all(math.isfinite(v) for k, v in out.items() if k != "feasible"):
        raise DesignParamError("design", "design is not allowed: its sizing has no finite value")
    return out


def sized_plant(inputs: Mapping[str, float]):
    """``(sizing row, SizedDesign)`` of one design: sized, then made a plant (the
    ``SimulationParameterError`` of a design that cannot be flown is passed on as a
    :class:`DesignParamError` on ``design``)."""
    from simulation.errors import SimulationParameterError
    from simulation.plant.scaling import plant_for_design

    row = size_design(inputs)
    try:
        return row, plant_for_design(row)
    except ArithmeticError:
        raise DesignParamError("design", "design cannot be flown: its numbers are outside "
                               "what the simulation can size a plant for") from None
    except SimulationParameterError as err:
        # a sizing input the plant names (design.lift_coefficient) is the field to fix
        field_of = {name: option for option, name in DESIGN_OPTIONS.items()}
        name = err.name.split(".", 1)[1] if err.name.startswith("design.") else ""
        field = f"design.{field_of[name]}" if name in field_of else "design"
        raise DesignParamError(field, f"design cannot be flown: {err}") from None
