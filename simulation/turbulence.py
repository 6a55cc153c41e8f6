"""Turbulence as a stated input: which random wind model, and how strong.

One frozen :class:`Turbulence` names the model and its intensity, is stored with every run (its
:meth:`Turbulence.as_params`) and builds the :mod:`simulation.plant.wind` disturbance:

* ``uniform``: the chapter's model (SPEC Sect. 5): a new uniform sample within
  ``+/- gust_amplitude`` x the nominal wind (``+/- 1 m/s`` at zero wind) on each axis every
  ``gust_period_s``, cosine-interpolated;
* ``dryden``: MIL-F-8785C low-altitude Dryden turbulence (:mod:`simulation.plant.dryden`) whose
  intensity is W20, the wind at 20 ft: given in m/s, or by the standard's level (light 15 kt,
  moderate 30 kt, severe 45 kt; MIL-F-8785C Sect. 3.7.2.3, Fig. 10), or, by default, following
  the nominal wind, ``W20 = max(wind, 3 m/s)``;
* ``none``: the constant nominal wind.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from simulation.errors import SimulationParameterError

__all__ = ["Turbulence", "MODELS", "LEVELS_W20_MS", "parse_intensity", "DEFAULT_W20_FLOOR_MS",
           "intensity_label"]

MODELS = ("none", "uniform", "dryden")
KNOT_MS = 0.514444
#: MIL-F-8785C low-altitude turbulence levels by the wind at 20 ft, W20 [m/s]
LEVELS_W20_MS = {"light": 15 * KNOT_MS, "moderate": 30 * KNOT_MS, "severe": 45 * KNOT_MS}
#: the default Dryden intensity: W20 follows the nominal wind, never below this [m/s]
DEFAULT_W20_FLOOR_MS = 3.0
#: largest W20 accepted: above MIL-F-8785C's severe level with margin [m/s]
MAX_W20_MS = 40.0
GUST_PERIOD_RANGE_S = (0.05, 60.0)
#: the uniform model's half-width, a fraction of the nominal wind (chapter: 0.3)
GUST_AMPLITUDE_RANGE = (0.0, 1.0)


def parse_intensity(value: object) -> float | None:
    """W20 [m/s] from a level name, a number (m/s) or ``None``/``"auto"`` (follow the wind).

    Raises :class:`SimulationParameterError` naming ``turbulence`` otherwise."""
    if value is None or (isinstance(value, str) and value.strip().lower() in ("", "auto")):
        return None
    if isinstance(value, str):
        text = value.strip().lower()
        if text in LEVELS_W20_MS:
            return LEVELS_W20_MS[text]
        try:
            value = float(text.removesuffix("m/s").strip())
        except ValueError:
            value = text
    if isinstance(value, bool) or not isinstance(value, int | float) or not (
            math.isfinite(value) and 0.0 <= value <= MAX_W20_MS):
        raise SimulationParameterError(
            "turbulence", value, "light, moderate, severe, auto, or W20 in m/s within "
            f"[0, {MAX_W20_MS:g}]")
    return float(value)


def intensity_label(w20_ms: float | None) -> str:
    """``light (W20 7.7 m/s)``, ``W20 5.0 m/s`` or ``W20 = max(wind, 3 m/s)``."""
    if w20_ms is None or (isinstance(w20_ms, float) and math.isnan(w20_ms)):
        return f"W20 = max(wind, {DEFAULT_W20_FLOOR_MS:g} m/s)"
    for name, w in LEVELS_W20_MS.items():
        if abs(w - w20_ms) < 1e-6:
            return f"{name} (W20 {w20_ms:.1f} m/s)"
    return f"W20 {w20_ms:.1f} m/s"


@dataclass(frozen=True)
class Turbulence:
    """The random wind of a flight: model and intensity (validated on construction)."""

    #: ``"uniform"`` (the chapter's), ``"dryden"`` (MIL-F-8785C) or ``"none"``
    model: str = "uniform"
    #: uniform model: time between samples [s]
    gust_period_s: float = 2.0
    #: uniform model: half-width of the samples as a fraction of the nominal wind [-]
    gust_amplitude: float = 0.3
    #: Dryden model: W20, the wind at 20 ft [m/s]; None follows the nominal wind
    w20_ms: float | None = None

    def __post_init__(self) -> None:
        if self.model not in MODELS:
            raise SimulationParameterError("disturbance", self.model, f"one of {MODELS}")
        lo, hi = GUST_PERIOD_RANGE_S
        if not (_number(self.gust_period_s) and lo <= self.gust_period_s <= hi):
            raise SimulationParameterError("gust_period_s", self.gust_period_s,
                                           f"within [{lo:g}, {hi:g}] s")
        lo, hi = GUST_AMPLITUDE_RANGE
        if not (_number(self.gust_amplitude) and lo <= self.gust_amplitude <= hi):
            raise SimulationParameterError("gust_amplitude", self.gust_amplitude,
                                           f"a fraction of the wind within [{lo:g}, {hi:g}]")
        if self.w20_ms is not None:
            object.__setattr__(self, "w20_ms", parse_intensity(self.w20_ms))

    def disturbance(self):
        """The :mod:`simulation.plant.wind` disturbance model (None for ``none``)."""
        from simulation.plant.dryden import DrydenTurbulence
        from simulation.plant.wind import UniformHoldDisturbance

        if self.model == "none":
            return None
        if self.model == "uniform":
            return UniformHoldDisturbance(fraction=float(self.gust_amplitude),
                                          period_s=float(self.gust_period_s))
        if self.w20_ms is None:
            return DrydenTurbulence(floor_ms=DEFAULT_W20_FLOOR_MS)
        return DrydenTurbulence(w20_factor=0.0, floor_ms=float(self.w20_ms))

    def w20_at(self, wind_ms: float) -> float:
        """The Dryden W20 this flight sees in ``wind_ms`` of nominal wind [m/s]."""
        if self.w20_ms is None:
            return max(abs(wind_ms), DEFAULT_W20_FLOOR_MS)
        return self.w20_ms

    def label(self) -> str:
        """How a report names it: ``Dryden, light (W20 7.7 m/s)``, ``uniform +/-30 %, 2 s``."""
        if self.model == "none":
            return "no turbulence"
        if self.model == "uniform":
            return (f"uniform +/-{100 * self.gust_amplitude:g} % (at least 1 m/s), new sample "
                    f"every {self.gust_period_s:g} s")
        return "Dryden, " + intensity_label(self.w20_ms)

    def as_params(self) -> dict:
        """The plain numbers stored with a run."""
        return {"disturbance": self.model, "gust_period_s": self.gust_period_s,
                "gust_amplitude": self.gust_amplitude, "w20_ms": self.w20_ms}


def _number(v: object) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
