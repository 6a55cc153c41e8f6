"""Studies that size a design and fly it: the floor above ``sizing`` and ``simulation``.

``simulation`` imports nothing of ``sizing``; code that does both lives here
(``jobs -> studies -> {sizing, simulation}``).
"""

from studies.design_flight import (
    DESIGN_OPTIONS,
    DesignParamError,
    design_inputs_from_params,
    size_design,
    sized_plant,
)

__all__ = ["DESIGN_OPTIONS", "DesignParamError", "design_inputs_from_params", "size_design",
           "sized_plant"]
