"""How sure a sizing is: Sobol' indices and uncertainty bands of Eqs. (20.1)-(20.8).

Several inputs of the sizing are guesses (the chapter prints no battery or motor density; C_D,eq,
c_v and the propeller efficiency are estimates).  Each uncertain input is a stated distribution
(:class:`Uncertain`); every other input stays at the design's value.

- **Sampling** (Saltelli's scheme, as SALib's ``sobol.sample``): a scrambled Sobol' sequence of
  ``2 D`` dimensions gives the matrices A and B (N x D); AB_i is A with column i from B, BA_i is B
  with column i from A (for the second-order indices).  N (2 D + 2) designs, or N (D + 2)
  without second order, each sized by :func:`sizing.model.size` in one pass.
- **Estimators** (SALib's, so its ``sobol.analyze`` gives the same indices on the same sample,
  ``tests/sizing/test_sensitivity.py``): first order S_i = mean(f_B (f_ABi - f_A)) / V
  (Saltelli 2010), total ST_i = mean((f_A - f_ABi)^2) / (2 V) (Jansen 1999), second order
  S_ij = mean(f_BAi f_ABj - f_A f_B) / V - S_i - S_j (Saltelli 2002), V the variance of f over A
  and B; outputs standardised first.  Confidence intervals: the half-width of the 95 % interval
  from ``resamples`` bootstrap resamples of the N rows (z times their standard deviation).
  Written here in numpy, vectorised over inputs, resamples and designs, because SALib's own
  loop takes about 6 s per output at N = 2^14 over 10 inputs.
- **Infeasible samples** (no fixed point of Eq. 20.8, outputs NaN): counted; the indices of the
  outputs are then estimated over the rows of N whose 2 D + 2 designs are all feasible (the
  estimator needs whole rows), and the share of feasibility itself gets indices (which input
  makes designs infeasible).  Never dropped silently: :attr:`SobolResult.infeasible_share` and
  :attr:`SobolResult.rows_used` say it.
- **Bands**: the 5, 50 and 95 % quantiles of each output over the sample's A and B designs
  (independent draws of the inputs' distributions), over its feasible designs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd
from scipy import stats
from scipy.stats import qmc

from .inputs import INPUT_RULES, SizingInputError, SizingInputs, allowed_range
from .model import size

__all__ = [
    "DISTRIBUTIONS", "DEFAULT_UNCERTAIN", "SENSITIVITY_OUTPUTS", "Uncertain", "SobolResult",
    "sample", "sobol_indices", "sizing_sensitivity", "uncertainty_bands", "table201_bands",
    "fig204_bands", "sensitivity_map", "relative", "DEFAULT_SAMPLES", "MAX_SAMPLE_DESIGNS",
    "designs_at",
    "check_rows", "check_uncertain",
]

#: the distributions an uncertain input may take; LO:HI is read as the text says
DISTRIBUTIONS = {
    "uniform": "uniform over LO:HI",
    "triangular": "triangular over LO:HI, its mode at the design's value (the middle when "
                  "the value lies outside)",
    "normal": "normal with mean (LO + HI) / 2 and standard deviation (HI - LO) / 4 (LO:HI the "
              "mean +/- 2 sd, 95.4 %), truncated to the input's allowed range",
}

#: the sizing outputs whose indices are computed, with the chapter's symbol and the unit shown
SENSITIVITY_OUTPUTS = {
    "ground_power_W": ("P_g", "W"),
    "onboard_power_W": ("P_ob", "W"),
    "added_mass_kg": ("dm", "kg"),
    "ground_area_m2": ("A_g", "m^2"),
    "takeoff_speed_ms": ("v*", "m/s"),
}

#: rows N of the Saltelli sample by default (a power of 2, as the Sobol' sequence wants)
DEFAULT_SAMPLES = 4096
#: the largest Saltelli sample one call sizes (N (2 D + 2) designs)
MAX_SAMPLE_DESIGNS = 4_000_000
#: bootstrap resamples and confidence level of the intervals (SALib's defaults)
RESAMPLES, CONFIDENCE = 100, 0.95


@dataclass(frozen=True)
class Uncertain:
    """One uncertain sizing input: its distribution over ``low``:``high`` and why that range."""

    #: the :class:`sizing.inputs.SizingInputs` field
    name: str
    low: float
    high: float
    #: one of :data:`DISTRIBUTIONS`
    distribution: str = "uniform"
    #: why this range (shown to the user beside it)
    reason: str = ""

    def check(self) -> None:
        """Raise :class:`SizingInputError` naming the input if the range or distribution is bad."""
        if self.name not in INPUT_RULES:
            raise SizingInputError(self.name, "?", "one of " + ", ".join(INPUT_RULES))
        if self.distribution not in DISTRIBUTIONS:
            raise SizingInputError(self.name, self.distribution,
                                   "a distribution among " + ", ".join(DISTRIBUTIONS))
        if not (math.isfinite(self.low) and math.isfinite(self.high)):
            raise SizingInputError(self.name, f"{self.low:g}:{self.high:g}",
                                   "a range of finite numbers LO:HI")
        if not self.low < self.high:
            raise SizingInputError(self.name, f"{self.low:g}:{self.high:g}",
                                   "a range LO:HI with LO < HI (this one is reversed or empty)")
        for end in (self.low, self.high):
            try:
                SizingInputs(**{self.name: end})
            except SizingInputError:
                allowed = f"a range within the input's allowed values ({allowed_range(self.name)})"
                raise SizingInputError(self.name, f"{self.low:g}:{self.high:g}", allowed) from None

    def values(self, u: np.ndarray, design_value: float) -> np.ndarray:
        """The input's values at the unit-cube points ``u`` (inverse of its CDF)."""
        lo, hi = self.low, self.high
        if self.distribution == "uniform":
            return lo + u * (hi - lo)
        if self.distribution == "triangular":
            mode = design_value if lo < design_value < hi else 0.5 * (lo + hi)
            return stats.triang.ppf(u, (mode - lo) / (hi - lo), loc=lo, scale=hi - lo)
        mean, sd = 0.5 * (lo + hi), 0.25 * (hi - lo)
        a_lo, a_lo_in, a_hi, _, _ = INPUT_RULES[self.name]
        # truncated to the allowed range; an excluded bound is kept out by a hair
        lower = a_lo if a_lo_in else np.nextafter(a_lo, np.inf)
        return stats.truncnorm.ppf(u, (lower - mean) / sd, (a_hi - mean) / sd, loc=mean, scale=sd)


def relative(name: str, fraction: float, design: SizingInputs, distribution: str = "uniform",
             reason: str = "") -> Uncertain:
    """The input ``name`` within +/- ``fraction`` of its value in ``design``."""
    value = float(np.asarray(getattr(design, name), dtype=float))
    return Uncertain(name, value * (1.0 - fraction), value * (1.0 + fraction), distribution,
                     reason)


#: the uncertain inputs by default, with their reasons (issue 26's ranges)
DEFAULT_UNCERTAIN = (
    Uncertain("battery_energy_density_Wh_kg", 100.0, 250.0, reason="the chapter prints none; "
              "Li-ion packs of small aircraft, cells to integrated packs"),
    Uncertain("motor_power_density_W_kg", 1500.0, 5000.0, reason="the chapter prints none; "
              "outrunner motors with their controllers, hobby to aerospace grade"),
    Uncertain("drag_coefficient", 0.07, 0.13, reason="C_D,eq with the tether's drag, an "
              "estimate: +/- 30 % of the chapter's 0.1"),
    Uncertain("viscous_friction_kg_s", 0.1, 1.0, reason="c_v of the rails, an estimate: the "
              "chapter's three aircraft use 0.1 to 1"),
    Uncertain("propeller_efficiency", 0.5, 0.8, reason="a round number in the chapter (0.7); "
              "fixed-pitch propellers in climb"),
)


def check_uncertain(uncertain: Sequence[Uncertain]) -> None:
    if not uncertain:
        raise SizingInputError("vary", "", "at least one uncertain input")
    seen = set()
    for u in uncertain:
        u.check()
        if u.name in seen:
            raise SizingInputError(u.name, "twice", "each input varied once")
        seen.add(u.name)


@dataclass(frozen=True)
class SaltelliSample:
    """The unit-cube matrices of Saltelli's scheme: A, B (N x D), AB and BA (D x N x D)."""

    A: np.ndarray
    B: np.ndarray
    AB: np.ndarray
    BA: np.ndarray | None

    @property
    def rows(self) -> int:
        return self.A.shape[0]

    def stacked(self) -> np.ndarray:
        """Every point in SALib's order: per row A, AB_1..AB_D, (BA_1..BA_D,) B."""
        parts = [self.A[None], self.AB] + ([self.BA] if self.BA is not None else []) \
            + [self.B[None]]
        return np.concatenate(parts, axis=0).transpose(1, 0, 2).reshape(-1, self.A.shape[1])


def sample(dimensions: int, rows: int, seed: int | None = 0,
           second_order: bool = True) -> SaltelliSample:
    """Saltelli's sample of ``rows`` rows in ``dimensions`` inputs (unit cube); ``rows`` a power
    of 2 keeps the Sobol' sequence balanced."""
    base = qmc.Sobol(d=2 * dimensions, scramble=True, seed=seed).random(rows)
    A, B = base[:, :dimensions], base[:, dimensions:]
    AB = np.repeat(A[None], dimensions, axis=0)
    BA = np.repeat(B[None], dimensions, axis=0) if second_order else None
    for i in range(dimensions):
        AB[i, :, i] = B[:, i]
        if BA is not None:
            BA[i, :, i] = A[:, i]
    return SaltelliSample(A, B, AB, BA)


def _first(fA, fAB, fB, var):
    """S_i along the rows axis (-1); fAB has the inputs on axis 0."""
    return np.mean(fB * (fAB - fA), axis=-1) / var


def _total(fA, fAB, var):
    return 0.5 * np.mean((fA - fAB) ** 2, axis=-1) / var


@dataclass(frozen=True)
class SobolResult:
    """Sobol' indices of one output over the uncertain inputs."""

    output: str
    inputs: tuple[str, ...]
    S1: np.ndarray
    S1_conf: np.ndarray
    ST: np.ndarray
    ST_conf: np.ndarray
    #: second-order indices (D x D, upper triangle; NaN elsewhere), None without them
    S2: np.ndarray | None
    S2_conf: np.ndarray | None
    #: rows of N used (whole rows of feasible designs) and in all
    rows_used: int
    rows_total: int
    #: share of the sample's designs with no fixed point of Eq. (20.8)
    infeasible_share: float
    #: True when no varied input moves the output (its variance is 0: every index is 0)
    constant: bool = False

    def frame(self) -> pd.DataFrame:
        """One row per input: S1, S1_conf, ST, ST_conf."""
        return pd.DataFrame({"output": self.output, "input": list(self.inputs), "S1": self.S1,
                             "S1_conf": self.S1_conf, "ST": self.ST, "ST_conf": self.ST_conf})


def sobol_indices(output: str, inputs: Sequence[str], fA: np.ndarray, fB: np.ndarray,
                  fAB: np.ndarray, fBA: np.ndarray | None = None, *, infeasible_share: float = 0.0,
                  resamples: int = RESAMPLES, confidence: float = CONFIDENCE,
                  seed: int | None = 0) -> SobolResult:
    """Indices of one output from its values on A, B (N), AB and BA (D x N): NaN rows dropped
    whole (see the module's note)."""
    d, n = fAB.shape
    stack = [fA[None], fB[None], fAB] + ([fBA] if fBA is not None else [])
    good = np.all(np.isfinite(np.concatenate(stack, axis=0)), axis=0)
    fA, fB, fAB = fA[good], fB[good], fAB[:, good]
    fBA = fBA[:, good] if fBA is not None else None
    used = int(good.sum())
    nan_d = np.full(d, np.nan)
    if used < 2:
        return SobolResult(output, tuple(inputs), nan_d, nan_d, nan_d, nan_d, None, None, used,
                           n, infeasible_share)
    every = np.concatenate([fA, fB, fAB.reshape(-1)]
                           + ([fBA.reshape(-1)] if fBA is not None else []))
    mean, sd = every.mean(), every.std()
    if not sd > 1e-12 * max(abs(mean), 1e-300):
        zero = np.zeros(d)
        s2 = np.where(np.triu(np.ones((d, d)), 1) > 0, 0.0, np.nan) if fBA is not None else None
        return SobolResult(output, tuple(inputs), zero, zero, zero, zero, s2, s2, used, n,
                           infeasible_share, constant=True)
    # standardised over every value of the sample, as SALib does before its estimators
    fA, fB, fAB = (fA - mean) / sd, (fB - mean) / sd, (fAB - mean) / sd
    fBA = (fBA - mean) / sd if fBA is not None else None
    var = np.var(np.concatenate([fA, fB]))
    S1 = _first(fA, fAB, fB, var)
    ST = _total(fA, fAB, var)
    if resamples < 2:  # point estimates only (the maps)
        return SobolResult(output, tuple(inputs), S1, nan_d, ST, nan_d, None, None, used, n,
                           infeasible_share)
    # a bootstrap resample's mean of any per-row term is counts @ term / n: one matrix product
    # per term instead of gathering R x n copies (the same resamples, the same estimates)
    rng = np.random.default_rng(seed)
    r = rng.integers(used, size=(resamples, used))
    counts = np.zeros((resamples, used))
    np.add.at(counts, (np.repeat(np.arange(resamples), used), r.reshape(-1)), 1.0)
    counts /= used
    first_mean = 0.5 * (counts @ (fA + fB))
    rvar = 0.5 * (counts @ (fA * fA + fB * fB)) - first_mean ** 2
    rS1 = (counts @ (fB * (fAB - fA)).T) / rvar[:, None]             # (R, D)
    rST = 0.5 * (counts @ ((fA - fAB) ** 2).T) / rvar[:, None]
    z = stats.norm.ppf(0.5 + confidence / 2.0)
    S1_conf = z * np.std(rS1, axis=0, ddof=1)
    ST_conf = z * np.std(rST, axis=0, ddof=1)
    S2 = S2_conf = None
    if fBA is not None:
        S2, S2_conf = np.full((d, d), np.nan), np.full((d, d), np.nan)
        j, k = np.triu_indices(d, 1)
        terms = fBA[j] * fAB[k] - fA * fB                                # (pairs, n)
        S2[j, k] = np.mean(terms, axis=-1) / var - S1[j] - S1[k]
        rv = (counts @ terms.T) / rvar[:, None] - rS1[:, j] - rS1[:, k]
        S2_conf[j, k] = z * np.std(rv, axis=0, ddof=1)
    return SobolResult(output, tuple(inputs), S1, S1_conf, ST, ST_conf, S2, S2_conf, used, n,
                       infeasible_share)


def designs_at(design: SizingInputs, uncertain: Sequence[Uncertain], points: np.ndarray
             ) -> SizingInputs:
    """The designs at the unit-cube ``points`` (..., D): the uncertain inputs from their
    distributions, the rest from ``design`` (broadcast)."""
    values = {}
    for j, u in enumerate(uncertain):
        base = float(np.mean(np.asarray(getattr(design, u.name), dtype=float)))
        values[u.name] = u.values(points[..., j], base)
    return replace(design, **values)


@dataclass(frozen=True)
class SizingSensitivity:
    """Indices of every output for one design, and the sample's bands."""

    design: SizingInputs
    uncertain: tuple[Uncertain, ...]
    rows: int
    designs_sized: int
    seed: int | None
    results: dict[str, SobolResult]
    #: the 5-50-95 % quantiles per output (rows: outputs)
    bands: pd.DataFrame
    infeasible_share: float

    def frame(self) -> pd.DataFrame:
        """One row per output and input: S1, S1_conf, ST, ST_conf (the CSV's rows)."""
        return pd.concat([r.frame() for r in self.results.values()], ignore_index=True)


def check_rows(rows: int, dimensions: int, second_order: bool) -> None:
    if not isinstance(rows, int | np.integer) or rows < 8:
        raise SizingInputError("samples", rows, "an integer >= 8 (a power of 2)")
    if rows & (rows - 1):
        raise SizingInputError("samples", rows, "a power of 2 (the Sobol' sequence's balance)")
    total = rows * (2 * dimensions + 2 if second_order else dimensions + 2)
    if total > MAX_SAMPLE_DESIGNS:
        raise SizingInputError("samples", rows, f"at most {MAX_SAMPLE_DESIGNS:,} designs in "
                               f"one sample: N (2 D + 2) = {total:,} here")


def _quantiles(values: Mapping[str, np.ndarray], feasible: np.ndarray) -> pd.DataFrame:
    rows = []
    for name, v in values.items():
        ok = v[feasible]
        q = np.quantile(ok, [0.05, 0.5, 0.95]) if ok.size else [np.nan] * 3
        rows.append({"output": name, "p5": q[0], "p50": q[1], "p95": q[2],
                     "feasible_designs": int(ok.size)})
    return pd.DataFrame(rows)


def uncertainty_bands(design: SizingInputs, uncertain: Sequence[Uncertain] = DEFAULT_UNCERTAIN,
                      draws: int = 4096, seed: int | None = 0, ground_power_form="expanded",
                      outputs: Sequence[str] = tuple(SENSITIVITY_OUTPUTS)) -> pd.DataFrame:
    """The 5-50-95 % quantiles of ``outputs`` for ``design`` (any broadcast shape: one band per
    design) over ``draws`` quasi-random draws of the uncertain inputs; with the infeasible share.
    Columns: the design's index ``design``, output, p5, p50, p95, infeasible_share."""
    check_uncertain(uncertain)
    d = len(uncertain)
    u = qmc.Sobol(d=d, scramble=True, seed=seed).random(draws)        # (draws, D)
    shape = design.shape
    count = math.prod(shape)
    flat = replace(design, **{f: np.broadcast_to(np.asarray(getattr(design, f), float),
                                                 shape).reshape(-1, 1)
                              for f in design.arrays()}) if count > 1 else design
    values = {}
    for j, unc in enumerate(uncertain):
        base = np.broadcast_to(np.asarray(getattr(design, unc.name), float), shape).reshape(-1, 1)
        values[unc.name] = np.stack([unc.values(u[:, j], float(b)) for b in base[:, 0]])
    sized = size(replace(flat, **values), ground_power_form).as_dict()
    rows = []
    for i in range(count):
        feasible = np.asarray(sized["feasible"]).reshape(count, -1)[i]
        per = {o: np.asarray(sized[o]).reshape(count, -1)[i] for o in outputs}
        q = _quantiles(per, feasible)
        q.insert(0, "design", i)
        q["infeasible_share"] = 1.0 - feasible.mean()
        rows.append(q)
    return pd.concat(rows, ignore_index=True)


def sizing_sensitivity(design: SizingInputs | None = None,
                       uncertain: Sequence[Uncertain] = DEFAULT_UNCERTAIN,
                       rows: int = DEFAULT_SAMPLES, seed: int | None = 0,
                       second_order: bool = True, ground_power_form="expanded",
                       outputs: Sequence[str] = tuple(SENSITIVITY_OUTPUTS),
                       resamples: int = RESAMPLES) -> SizingSensitivity:
    """Sobol' indices of ``outputs`` of one design (scalar inputs) over ``uncertain``, from a
    Saltelli sample of ``rows`` rows, Eqs. (20.1)-(20.8) at every sample point."""
    design = design or SizingInputs()
    if math.prod(design.shape) != 1:
        raise SizingInputError("design", f"{math.prod(design.shape)} designs",
                               "one design (scalar inputs)")
    check_uncertain(uncertain)
    for o in outputs:
        if o not in SENSITIVITY_OUTPUTS:
            raise SizingInputError("outputs", o, "among " + ", ".join(SENSITIVITY_OUTPUTS))
    d = len(uncertain)
    check_rows(rows, d, second_order)
    s = sample(d, rows, seed, second_order)
    stack = s.stacked()
    sized = size(designs_at(design, uncertain, stack), ground_power_form).as_dict()
    feasible = np.asarray(sized["feasible"]).reshape(-1)
    width = 2 * d + 2 if second_order else d + 2
    infeasible = 1.0 - float(feasible.mean())
    names = tuple(u.name for u in uncertain)

    def split(values):
        grid = np.asarray(values, dtype=float).reshape(rows, width)
        fA, fB, fAB = grid[:, 0], grid[:, -1], grid[:, 1:d + 1].T
        fBA = grid[:, d + 1:2 * d + 1].T if second_order else None
        return fA, fB, fAB, fBA

    results = {o: sobol_indices(o, names, *split(sized[o]), infeasible_share=infeasible,
                                resamples=resamples, seed=seed) for o in outputs}
    if infeasible > 0:
        results["feasible"] = sobol_indices("feasible", names, *split(feasible.astype(float)),
                                            infeasible_share=infeasible, resamples=resamples,
                                            seed=seed)
    draws = np.concatenate([np.arange(rows) * width, np.arange(rows) * width + width - 1])
    bands = _quantiles({o: np.asarray(sized[o]).reshape(-1)[draws] for o in outputs},
                       feasible[draws])
    bands["infeasible_share"] = 1.0 - feasible[draws].mean()
    return SizingSensitivity(design, tuple(uncertain), rows, int(stack.shape[0]), seed, results,
                             bands, infeasible)


def printed_resolution(quantity: str, value: float) -> float:
    """The step of the last digit the chapter prints of a Table 20.1 value, in SI units: it
    prints whole units or tenths (8 kW, 15.7 m/s, 132 m^2), so 8e3 W is 8000 +/- 500 W."""
    from .compare import QUANTITY_UNITS

    scale = QUANTITY_UNITS[quantity][2]
    shown = abs(value) * scale
    for decimals in range(0, 4):
        if abs(round(shown, decimals) - shown) <= 1e-9 * max(1.0, shown):
            return 10.0 ** -decimals / scale
    return 1e-3 / scale


def table201_bands(uncertain: Sequence[Uncertain] = DEFAULT_UNCERTAIN, draws: int = 4096,
                   seed: int | None = 0, ground_power_form="expanded") -> pd.DataFrame:
    """Table 20.1 with bands: per aircraft and quantity, the chapter's printed value, ours at the
    design's inputs and the 5-50-95 % quantiles over the uncertain inputs, and whether the
    printed value lies inside the 5-95 % band."""
    from .reference import TABLE_20_1_INPUTS, TABLE_20_1_PRINTED

    quantities = ("added_mass_kg", "ground_power_W", "onboard_power_W", "takeoff_speed_no_dm_ms",
                  "takeoff_speed_ms", "ground_area_m2", "mass_kg", "mech_power_W")
    rows = []
    for aircraft, inputs in TABLE_20_1_INPUTS.items():
        # an input varied relative to the design keeps its own range for every aircraft
        nominal = size(inputs, ground_power_form).as_dict()
        bands = uncertainty_bands(inputs, uncertain, draws, seed, ground_power_form, quantities)
        printed = TABLE_20_1_PRINTED[aircraft]
        for b in bands.itertuples(index=False):
            value = printed.get(b.output)
            half = None if value is None else 0.5 * printed_resolution(b.output, value)
            inside = None if value is None else bool(b.p5 - half <= value <= b.p95 + half)
            rows.append({"aircraft": aircraft, "quantity": b.output, "chapter": value,
                         "ours": float(np.asarray(nominal[b.output])), "p5": b.p5, "p50": b.p50,
                         "p95": b.p95, "printed_resolution": None if half is None else 2 * half,
                         "chapter_inside_band": inside,
                         "infeasible_share": b.infeasible_share})
    return pd.DataFrame(rows)


def fig204_bands(uncertain: Sequence[Uncertain] = DEFAULT_UNCERTAIN, points: int = 24,
                 draws: int = 2048, seed: int | None = 0,
                 ground_power_form="expanded") -> pd.DataFrame:
    """Fig. 20.4 with bands: per panel and wing loading, P_g, P_ob and dm at the design's inputs
    and their 5-50-95 % quantiles over the uncertain inputs."""
    from .reference import fig204_inputs

    frames = []
    for panel in ("a", "b"):
        inputs = fig204_inputs(panel, points)
        nominal = size(inputs, ground_power_form).as_dict()
        bands = uncertainty_bands(inputs, uncertain, draws, seed, ground_power_form,
                                  ("ground_power_W", "onboard_power_W", "added_mass_kg"))
        loading = np.asarray(inputs.wing_loading_kg_m2)
        bands.insert(0, "panel", panel)
        bands.insert(1, "wingspan_m", float(inputs.wingspan_m))
        bands.insert(2, "wing_loading_kg_m2", loading[bands["design"].to_numpy()])
        bands.insert(4, "nominal", [float(np.asarray(nominal[o])[i]) for i, o in
                                    zip(bands["design"], bands["output"], strict=True)])
        frames.append(bands.drop(columns="design"))
    return pd.concat(frames, ignore_index=True)


def sensitivity_map(base: SizingInputs, axes: Mapping[str, Sequence[float]], output: str,
                    uncertain: Sequence[Uncertain] = DEFAULT_UNCERTAIN, rows: int = 512,
                    seed: int | None = 0, ground_power_form="expanded") -> pd.DataFrame:
    """Total indices of one output over a grid of two inputs: per cell, ST of every uncertain
    input, the dominant input (largest ST) and the cell's infeasible share.  Point estimates
    (no bootstrap) from ``rows`` Saltelli rows without second order, the same sample in every
    cell."""
    if output not in SENSITIVITY_OUTPUTS:
        raise SizingInputError("output", output, "one of " + ", ".join(SENSITIVITY_OUTPUTS))
    if len(axes) != 2:
        raise SizingInputError("axes", list(axes), "two inputs")
    check_uncertain(uncertain)
    for name in axes:
        if name in {u.name for u in uncertain}:
            raise SizingInputError(name, "an axis", "an axis or an uncertain input, not both")
    d = len(uncertain)
    check_rows(rows, d, False)
    (xname, xs), (yname, ys) = ((k, np.asarray(v, float)) for k, v in axes.items())
    cells = xs.size * ys.size
    if cells * rows * (d + 2) > MAX_SAMPLE_DESIGNS:
        raise SizingInputError("designs", cells * rows * (d + 2),
                               f"at most {MAX_SAMPLE_DESIGNS:,} designs in one map")
    s = sample(d, rows, seed, second_order=False)
    stack = s.stacked()                                          # (rows (D + 2), D)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    cell_base = replace(base, **{xname: X.reshape(-1, 1), yname: Y.reshape(-1, 1)})
    values = {}
    for j, u in enumerate(uncertain):
        b = np.broadcast_to(np.asarray(getattr(cell_base, u.name), float), (cells, 1))
        values[u.name] = np.stack([u.values(stack[:, j], float(v)) for v in b[:, 0]]) \
            if u.distribution == "triangular" else u.values(stack[:, j], 0.0)[None, :]
    sized = size(replace(cell_base, **values), ground_power_form).as_dict()
    out = np.asarray(sized[output], float).reshape(cells, rows, d + 2)
    feasible = np.asarray(sized["feasible"]).reshape(cells, -1)
    records = []
    for c in range(cells):
        res = sobol_indices(output, [u.name for u in uncertain], out[c, :, 0], out[c, :, -1],
                            out[c, :, 1:d + 1].T, resamples=0, seed=seed,
                            infeasible_share=1.0 - feasible[c].mean())
        rec = {xname: X.reshape(-1)[c], yname: Y.reshape(-1)[c],
               "infeasible_share": res.infeasible_share, "rows_used": res.rows_used}
        rec.update({f"ST_{n}": v for n, v in zip(res.inputs, res.ST, strict=True)})
        finite = np.isfinite(res.ST)
        rec["dominant"] = res.inputs[int(np.nanargmax(res.ST))] if finite.any() \
            and not res.constant else "none"
        records.append(rec)
    return pd.DataFrame(records)
