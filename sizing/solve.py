"""Inverse sizing: the largest (or smallest) wing loading, wingspan or rail length that keeps
every budget, for every point of a grid over the other inputs (Eqs. 20.1-20.8).

**Monotonicity** (the other inputs fixed; tested in ``tests/sizing/test_solve.py``):

| budget | wing loading w_l | wingspan d (AR fixed) | rail length L |
|---|---|---|---|
| P_g (20.4) | increasing | increasing | decreasing |
| P_ob (20.7) | increasing | increasing (as d^2) | constant |
| A_g (20.5) | constant | increasing | increasing |
| dm (20.8) | increasing | increasing (as d^2) | constant |
| v* (20.3) | increasing | constant | constant |
| dm fixed point | below a largest w_l | for all d or none | for all L or none |

Why: for fixed geometry every output grows with the total mass M = m + dm, and M grows with w_l
along the physical branch of the fixed point. With AR fixed, every quantity per unit wing area
(M / A, dm / A, P_ob / A, v*) is independent of d: F_T / A_prop = (F_T / A) 8 AR / pi, so the
fixed point per unit area does not see d, and P_g = a A + c_v v*^2. L enters only P_g (through
F_g = M v*^2 / (2 L)) and A_g.

**How each is solved** (to a relative 1e-12 in the solved value, then moved by a few units in
the last place to the side where every budget holds in floating point):

- *wing loading*: in terms of M. For fixed geometry P_ob(M), v*(M) and P_g(M) are explicit, and
  w_l = (M - k P_ob(M)) / A. Each budget is one monotone root in M, found by a safeguarded
  Newton iteration (bisection whenever a step leaves the bracket) in one compiled pass over the
  grid. The fixed point's limit is the largest w_l on the rising branch of M - k P_ob(M), the
  root of 1 - k P_ob'(M).
- *wingspan*: closed forms from one sizing per point at d = 1 m: d = sqrt(AR B / (P_ob / A))
  and the like.
- *rail length*: closed forms: A_g gives an upper bound sqrt(4 B / pi - d^2), P_g a lower bound
  M v*^3 / (2 (B - v* (k F_D + c_v v*))).

The solved value is the tightest bound in the asked direction, inside a search range (the free
input's ``SEARCH_RANGES``; an answer at its end is "limited by range"). ``limited_by`` names the
binding budget. Where no value meets every budget the value is NaN and ``reason`` says which
budget cannot be met, or which two conflict.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import fields

import numpy as np
import pandas as pd
from numba import njit, prange

from . import equations as eq
from .inputs import GroundPowerForm, SizingInputs
from .model import WH_TO_J, size

__all__ = ["FREE_INPUTS", "BUDGETS", "SEARCH_RANGES", "solve", "SolveError", "MAX_POINTS"]

#: what can be solved for: name -> SizingInputs field
FREE_INPUTS = {"wing-loading": "wing_loading_kg_m2", "wingspan": "wingspan_m",
               "rail-length": "rail_length_m"}
#: budgets: name -> (sizing output, symbol, unit)
BUDGETS = {
    "max_ground_power": ("ground_power_W", "P_g", "W"),
    "max_onboard_power": ("onboard_power_W", "P_ob", "W"),
    "max_ground_area": ("ground_area_m2", "A_g", "m2"),
    "max_added_mass": ("added_mass_kg", "dm", "kg"),
    "max_takeoff_speed": ("takeoff_speed_ms", "v*", "m/s"),
}
#: the interval searched for each free input [its unit]: wider than any rigid-wing AWE design
#: of the chapter's kind (Table 20.1 spans 5-20 m at 15 kg/m2 on 12 m of rail); an answer at an
#: end is reported as "limited by range" (override with ``within``)
SEARCH_RANGES = {"wing_loading_kg_m2": (0.1, 100.0), "wingspan_m": (0.1, 100.0),
                 "rail_length_m": (0.1, 1000.0)}
#: at most this many grid points in one solve (the sizing sweep's limit)
MAX_POINTS = 4_000_000
_RTOL = 1e-12
_LABELS = ("range", "P_g", "P_ob", "A_g", "dm", "v*", "feasibility")
_NO_BUDGET = np.inf


class SolveError(ValueError):
    """A bad solve request; ``name`` is the argument, the message says what is allowed."""

    def __init__(self, name: str, message: str):
        self.name = name
        super().__init__(message)


# -- wing loading: roots in the total mass M (compiled) ------------------------------------------


@njit(cache=True)
def _power(M, two_q0, gg, cg, ia, ie):
    """v* (20.3), F_T (20.6) and P_ob (20.7) of total mass M for a fixed geometry."""
    v = math.sqrt(two_q0 * M)
    thrust = M * (gg + cg / v)
    induced = math.sqrt(thrust * ia + 0.25 * v * v)
    return v, thrust, thrust * (induced + 0.5 * v) * ie


@njit(cache=True)
def _dpower(M, two_q0, gg, cg, ia, ie):
    """dP_ob / dM (as sizing.model._newton's slope)."""
    v, thrust, _p = _power(M, two_q0, gg, cg, ia, ie)
    induced = math.sqrt(thrust * ia + 0.25 * v * v)
    d_thrust = gg + 0.5 * cg / v
    d_induced = (d_thrust * ia + 0.25 * two_q0) / (2.0 * induced)
    return (d_thrust * (induced + 0.5 * v) + thrust * (d_induced + 0.25 * v / M)) * ie


@njit(cache=True)
def _quantity(which, M, two_q0, gg, cg, ia, ie, k, area, rail, rho, cd, cv, drag_factor):
    """``(q, dq/dM)`` of budget quantity ``which`` (1 P_g, 2 P_ob, 4 dm, 5 v*) at total mass M
    for a fixed geometry: Eqs. (20.3), (20.4), (20.6)-(20.8) and their analytic slopes."""
    v = math.sqrt(two_q0 * M)
    dv = 0.5 * v / M
    if which == 5:
        return v, dv
    thrust = M * (gg + cg / v)
    induced = math.sqrt(thrust * ia + 0.25 * v * v)
    if which == 1:
        drag = drag_factor * 0.5 * rho * cd * area
        q = M * v ** 3 / (2.0 * rail) + drag * v ** 3 + cv * v * v
        dq = v ** 3 / (2.0 * rail) + (1.5 * M * v * v / rail + 3.0 * drag * v * v
                                      + 2.0 * cv * v) * dv
        return q, dq
    p = thrust * (induced + 0.5 * v) * ie
    d_thrust = gg + 0.5 * cg / v
    d_induced = (d_thrust * ia + 0.25 * two_q0) / (2.0 * induced)
    dp = (d_thrust * (induced + 0.5 * v) + thrust * (d_induced + 0.25 * v / M)) * ie
    if which == 4:
        return k * p, k * dp
    return p, dp


@njit(cache=True)
def _fixed_point_mass(m, two_q0, gg, cg, ia, ie, k):
    """M = m + dm of the physical fixed point (Newton as sizing.model._newton), NaN if none."""
    if k == 0.0:
        return m
    d = k * _power(m, two_q0, gg, cg, ia, ie)[2]
    for _ in range(200):
        M = m + d
        resid = k * _power(M, two_q0, gg, cg, ia, ie)[2] - d
        if not math.isfinite(resid):
            return math.nan
        if abs(resid) <= 1e-13 * max(d, 1e-300):
            return M
        slope = k * _dpower(M, two_q0, gg, cg, ia, ie) - 1.0
        if slope >= 0.0 or d > 1e6 * m:
            return math.nan
        d -= resid / slope
    return math.nan


@njit(cache=True)
def _budget_root(which, target, lo, hi, two_q0, gg, cg, ia, ie, k, area, rail, rho, cd, cv,
                 drag_factor):
    """M in [lo, hi] where the increasing quantity ``which`` equals ``target`` (q(lo) <=
    target < q(hi)): Newton with the analytic slope from the upper end (the quantities are
    convex there: it approaches from above), a bisection whenever a step leaves the bracket."""
    x = hi
    for _ in range(100):
        q, dq = _quantity(which, x, two_q0, gg, cg, ia, ie, k, area, rail, rho, cd, cv,
                          drag_factor)
        f = q - target
        if f > 0.0:
            hi = x
        else:
            lo = x
        step = x - f / dq if dq > 0.0 else math.nan
        if not lo < step < hi:
            step = 0.5 * (lo + hi)
        if abs(step - x) <= _RTOL * x or hi - lo <= _RTOL * hi:
            return step
        x = step
    return x


@njit(cache=True)
def _limit_root(lo, hi, two_q0, gg, cg, ia, ie, k):
    """The fixed point's limit: M in [lo, hi] where 1 - k dP_ob/dM crosses zero (positive at
    lo, negative at hi), by the Illinois variant of regula falsi."""
    f_lo = 1.0 - k * _dpower(lo, two_q0, gg, cg, ia, ie)
    f_hi = 1.0 - k * _dpower(hi, two_q0, gg, cg, ia, ie)
    side = 0
    x = lo
    for _ in range(200):
        x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        if not lo < x < hi:
            x = 0.5 * (lo + hi)
        f = 1.0 - k * _dpower(x, two_q0, gg, cg, ia, ie)
        if f > 0.0:
            lo, f_lo = x, f
            if side == 1:
                f_hi *= 0.5
            side = 1
        else:
            hi, f_hi = x, f
            if side == -1:
                f_lo *= 0.5
            side = -1
        if hi - lo <= _RTOL * hi:
            break
    return 0.5 * (lo + hi)


@njit(cache=True, parallel=True)
def _wing_loading_kernel(area, disc, k, two_q0, gg, cg, rho, cd, cv, rail, eta, wl_lo, wl_hi,
                         budgets, drag_factor, find_max, value, label, reason):
    """One pass over the grid: the largest (``find_max``) or smallest feasible wing loading
    under the budgets (P_g, P_ob, A_g, dm, v* in ``budgets``; A_g does not depend on w_l and is
    checked by the caller). ``reason``: 0 ok, 1 infeasible at the range's low end, 10 + b the
    budget b broken at the low end."""
    for i in prange(area.shape[0]):
        a, ia, ie, ki = area[i], 1.0 / (2.0 * rho[i] * disc[i]), 1.0 / eta[i], k[i]
        tq, g1, c1, r1, cd1, cv1, L1 = two_q0[i], gg[i], cg[i], rho[i], cd[i], cv[i], rail[i]
        m_lo = _fixed_point_mass(wl_lo * a, tq, g1, c1, ia, ie, ki)
        if not math.isfinite(m_lo):
            value[i], label[i], reason[i] = math.nan, 6, 1
            continue
        broken = -1
        for b in (1, 2, 4, 5):
            q = _quantity(b, m_lo, tq, g1, c1, ia, ie, ki, a, L1, r1, cd1, cv1, drag_factor)[0]
            if q > budgets[b - 1]:
                broken = b
                break
        if broken >= 0:
            value[i], label[i], reason[i] = math.nan, broken, 10 + broken
            continue
        reason[i] = 0
        if not find_max:
            value[i], label[i] = wl_lo, 0
            continue
        # the top of the range if it is feasible; each budget's root below it (or, past an
        # infeasible top, below the first mass where the budget is broken)
        m_top = _fixed_point_mass(wl_hi * a, tq, g1, c1, ia, ie, ki)
        best, lab = (m_top, 0) if math.isfinite(m_top) else (math.inf, 0)
        for b in (1, 2, 4, 5):
            target = budgets[b - 1]
            if not math.isfinite(target):
                continue
            hi = best if math.isfinite(best) else 2.0 * m_lo
            q_hi = _quantity(b, hi, tq, g1, c1, ia, ie, ki, a, L1, r1, cd1, cv1,
                             drag_factor)[0]
            if math.isfinite(best) and q_hi <= target:
                continue  # this budget is met up to the current bound
            while q_hi <= target and hi < 1e15 * m_lo:
                hi *= 2.0
                q_hi = _quantity(b, hi, tq, g1, c1, ia, ie, ki, a, L1, r1, cd1, cv1,
                                 drag_factor)[0]
            root = _budget_root(b, target, m_lo, hi, tq, g1, c1, ia, ie, ki, a, L1, r1, cd1,
                                cv1, drag_factor)
            if root < best:
                best, lab = root, b
        if not math.isfinite(m_top):
            # the top is infeasible: the fixed point's limit binds if it comes first
            slope_ok = math.isfinite(best) and 1.0 - ki * _dpower(best, tq, g1, c1, ia, ie) > 0.0
            if not slope_ok:
                hi = best if math.isfinite(best) else 2.0 * m_lo
                while 1.0 - ki * _dpower(hi, tq, g1, c1, ia, ie) > 0.0 and hi < 1e15 * m_lo:
                    hi *= 2.0
                best, lab = _limit_root(m_lo, hi, tq, g1, c1, ia, ie, ki), 6
        dm = ki * _power(best, tq, g1, c1, ia, ie)[2]
        value[i] = wl_hi if lab == 0 else min(wl_hi, (best - dm) / a)
        label[i] = lab


# -- the solve ----------------------------------------------------------------------------------


def _budget_array(budgets: Mapping[str, float | None]) -> np.ndarray:
    out = np.full(5, _NO_BUDGET)
    for j, name in enumerate(BUDGETS):
        value = budgets.get(name)
        if value is not None:
            out[j] = float(value)
    return out


def _reason_text(code: int, free: str, lo: float, budgets: np.ndarray) -> str:
    symbol = {1: "P_g", 2: "P_ob", 3: "A_g", 4: "dm", 5: "v*"}
    if code == 0:
        return ""
    if code == 1:
        return f"infeasible already at {free} = {lo:g} (the dm fixed point has no solution)"
    b = code - 10
    return (f"{symbol[b]} is over its budget {budgets[b - 1]:g} already at {free} = {lo:g}, "
            "and it only grows with it")


def _grid(base: SizingInputs, axes: Mapping[str, np.ndarray]) -> SizingInputs:
    from .sweep import grid

    return grid(base, **axes) if axes else base


def solve(base: SizingInputs | None = None, free: str = "wing-loading", direction: str = "max",
          budgets: Mapping[str, float | None] | None = None,
          within: tuple[float, float] | None = None,
          ground_power_form: GroundPowerForm = "expanded", table: bool = True,
          **axes) -> pd.DataFrame:
    """For every point of the grid of ``axes`` (SizingInputs fields -> values, other inputs
    from ``base``), the largest (``direction="max"``) or smallest value of ``free`` that keeps
    every budget (``budgets``: ``max_ground_power`` [W], ``max_onboard_power`` [W],
    ``max_ground_area`` [m2], ``max_added_mass`` [kg], ``max_takeoff_speed`` [m/s]) and a
    solution of the dm fixed point. One row a point: the point's inputs, the solved value (in
    ``free``'s column), ``limited_by``, ``reason`` (empty where solved) and every sizing output
    at the solved design. ``table=False`` returns only ``(values, limited-by codes)`` (the
    benchmark's "solve" without building the table; codes index ``_LABELS``)."""
    base = base or SizingInputs()
    if free not in FREE_INPUTS:
        raise SolveError("for", f"for={free!r} is not allowed: must be one of "
                         + ", ".join(FREE_INPUTS))
    if direction not in ("max", "min"):
        raise SolveError("direction", f"direction={direction!r} is not allowed: max or min")
    column = FREE_INPUTS[free]
    if column in axes:
        raise SolveError(column, f"{free} is what is solved for: it cannot also be a grid axis")
    budgets = dict(budgets or {})
    for name, value in budgets.items():
        if name not in BUDGETS:
            raise SolveError(name, f"unknown budget {name!r}: allowed are " + ", ".join(BUDGETS))
        if value is not None and not (isinstance(value, int | float) and math.isfinite(value)
                                      and value > 0):
            raise SolveError(name, f"{name}={value!r} is not allowed: must be a finite number "
                             "> 0")
    lo, hi = within or SEARCH_RANGES[column]
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise SolveError("within", f"within={lo:g}:{hi:g} is not allowed: 0 < LO < HI, finite")
    points = _grid(base, axes)
    n = int(np.prod(points.shape)) if points.shape else 1
    if n > MAX_POINTS:
        raise SolveError("grid", f"the grid has {n:,} points: at most {MAX_POINTS:,}")
    x = {f.name: np.broadcast_to(np.asarray(getattr(points, f.name), dtype=float),
                                 points.shape).reshape(n) for f in fields(points)}
    b = _budget_array(budgets)
    value = np.full(n, np.nan)
    label = np.zeros(n, dtype=np.int64)
    reason = np.full(n, "", dtype=object)
    drag_factor = 2.0 if ground_power_form == "expanded" else 1.0
    if column == "wing_loading_kg_m2":
        _solve_wing_loading(x, b, lo, hi, direction, drag_factor, value, label, reason, free)
    else:
        _solve_closed_form(x, column, b, lo, hi, direction, ground_power_form, value, label,
                           reason, free)
    sized = _inside(x, column, value, b, direction, ground_power_form)
    if not table:
        return value, label
    return _frame(x, column, value, label, reason, sized)


def _inside(x, column, value, b, direction, form) -> dict[str, np.ndarray]:
    """Move each solved value by units in the last place until every budget holds exactly
    (the root is accurate to 1e-12; the budget's own rounding may leave it 1 ulp over), and
    return the sizing at the solved values (flat arrays)."""
    step = -1.0 if direction == "max" else 1.0
    ok = np.isfinite(value)
    at = dict(x)
    at[column] = np.where(ok, value, SEARCH_RANGES[column][0])
    r = {k: np.asarray(v).reshape(-1) for k, v in size(SizingInputs(**at), form).as_dict().items()}
    rows = np.flatnonzero(ok)
    for it in range(60):
        over = np.zeros(rows.size, dtype=bool)
        for j, (output, _symbol, _unit) in enumerate(BUDGETS.values()):
            if np.isfinite(b[j]):
                over |= r[output][rows] > b[j]
        rows = rows[over]
        if not rows.size:
            break
        # steps that double: a few ulps first, at most the root's own 1e-12 after ~12 tries
        value[rows] *= 1.0 + step * 4.0 * np.finfo(float).eps * 2.0 ** it
        sub = {k: v[rows] for k, v in x.items()}
        sub[column] = value[rows]
        again = size(SizingInputs(**sub), form).as_dict()
        for k, v in again.items():
            r[k] = r[k].copy() if not r[k].flags.writeable else r[k]
            r[k][rows] = np.asarray(v).reshape(-1)
    return r


def _solve_wing_loading(x, b, lo, hi, direction, drag_factor, value, label, reason, free):
    area = eq.wing_area(x["wingspan_m"], x["aspect_ratio"])
    disc = eq.propeller_disc_area(eq.chord(x["wingspan_m"], x["aspect_ratio"]))
    k = eq.equipment_mass_per_watt(x["target_height_m"], x["climb_rate_ms"],
                                   x["battery_energy_density_Wh_kg"] * WH_TO_J,
                                   x["motor_power_density_W_kg"])
    rho, g, cl, cd = (x["air_density_kg_m3"], x["gravity_ms2"], x["lift_coefficient"],
                      x["drag_coefficient"])
    code = np.zeros(value.shape[0], dtype=np.int64)
    _wing_loading_kernel(area, disc, np.ascontiguousarray(k), 2.0 * g / (rho * area * cl),
                         g * cd / cl, g * x["climb_rate_ms"], np.ascontiguousarray(rho),
                         np.ascontiguousarray(cd), np.ascontiguousarray(x["viscous_friction_kg_s"]),
                         np.ascontiguousarray(x["rail_length_m"]),
                         np.ascontiguousarray(x["propeller_efficiency"]), float(lo), float(hi),
                         b[[0, 1, 2, 3, 4]], drag_factor, direction == "max", value, label, code)
    # A_g does not depend on w_l: a budget on it is met for every w_l or for none
    a_g = eq.ground_area(x["rail_length_m"], x["wingspan_m"])
    over = a_g > b[2]
    value[over], label[over] = np.nan, 3
    for c in np.unique(code[code > 0]):  # one text per kind of failure, not per point
        reason[code == c] = _reason_text(int(c), free, lo, b)
    reason[over] = (f"A_g is over its budget {b[2]:g} m2 for every wing loading (it depends on "
                    "L and d only)")


def _solve_closed_form(x, column, b, lo, hi, direction, form, value, label, reason, free):
    """Wingspan or rail length: per point, lower and upper bounds from each budget."""
    ref = dict(x)
    ref[column] = np.ones_like(x[column])  # d = 1 m or L = 1 m: the reference sizing
    r = size(SizingInputs(**ref), form)
    n = value.shape[0]
    lower = np.full(n, lo)
    upper = np.full(n, hi)
    low_label = np.zeros(n, dtype=np.int64)
    up_label = np.zeros(n, dtype=np.int64)
    never = np.zeros(n, dtype=np.int64)  # a budget no value of the free input can meet

    def tighten_upper(bound, which):
        bound = np.where(np.isnan(bound), -np.inf, bound)
        tighter = bound < upper
        upper[tighter], up_label[tighter] = bound[tighter], which

    def tighten_lower(bound, which):
        bound = np.where(np.isnan(bound), np.inf, bound)
        tighter = bound > lower
        lower[tighter], low_label[tighter] = bound[tighter], which

    feasible = r.feasible.astype(bool)
    never[~feasible] = 6
    v = r.takeoff_speed_ms
    k_drag = 2.0 if form == "expanded" else 1.0
    with np.errstate(invalid="ignore", divide="ignore"):
        if column == "wingspan_m":
            ar = x["aspect_ratio"]
            # per unit area, at d = 1 m the area is 1 / AR
            per_area = {2: r.onboard_power_W * ar, 4: r.added_mass_kg * ar}
            for which, q in per_area.items():
                if np.isfinite(b[which - 1]):
                    tighten_upper(np.sqrt(ar * b[which - 1] / q), which)
            if np.isfinite(b[0]):
                fixed = x["viscous_friction_kg_s"] * v * v  # c_v v*^2: does not scale with A
                slope = (r.ground_power_W - fixed) * ar     # P_g = slope A + fixed
                bound = np.sqrt(ar * (b[0] - fixed) / slope)
                never[(b[0] <= fixed) & (never == 0)] = 1
                tighten_upper(bound, 1)
            if np.isfinite(b[2]):
                rest = 4.0 * b[2] / np.pi - x["rail_length_m"] ** 2
                never[(rest <= 0) & (never == 0)] = 3
                tighten_upper(np.sqrt(rest), 3)
            if np.isfinite(b[4]):
                never[(v > b[4]) & (never == 0)] = 5
        else:  # rail length
            for which, q in ((2, r.onboard_power_W), (4, r.added_mass_kg), (5, v)):
                if np.isfinite(b[which - 1]):
                    never[(q > b[which - 1]) & (never == 0)] = which
            if np.isfinite(b[2]):
                rest = 4.0 * b[2] / np.pi - x["wingspan_m"] ** 2
                never[(rest <= 0) & (never == 0)] = 3
                tighten_upper(np.sqrt(rest), 3)
            if np.isfinite(b[0]):
                area = eq.wing_area(x["wingspan_m"], x["aspect_ratio"])
                drag = k_drag * 0.5 * x["air_density_kg_m3"] * x["drag_coefficient"] * area
                left = b[0] - v * (drag * v * v + x["viscous_friction_kg_s"] * v)
                never[(left <= 0) & (never == 0)] = 1
                tighten_lower(r.total_mass_kg * v ** 3 / (2.0 * left), 1)
    symbol = {1: "P_g", 2: "P_ob", 3: "A_g", 4: "dm", 5: "v*", 6: "feasibility"}
    conflict = (never == 0) & (lower > upper * (1 + 1e-12))
    solved = (never == 0) & ~conflict
    pick_upper = direction == "max"
    value[solved] = (upper if pick_upper else lower)[solved]
    label[solved] = (up_label if pick_upper else low_label)[solved]
    label[never > 0] = never[never > 0]
    label[conflict] = (up_label if pick_upper else low_label)[conflict]
    # the reasons, written only where there is no value (usually few points)
    for which in np.unique(never[never > 0]):  # one text per kind of failure
        reason[never == which] = ("the dm fixed point has no solution for any " + free
                                  if which == 6 else
                                  f"{symbol[int(which)]} is over its budget for every {free}")
    for i in np.flatnonzero(conflict):
        reason[i] = (f"the budgets conflict: {symbol.get(int(low_label[i]), 'the range')} "
                     f"needs {free} >= {lower[i]:.6g}, "
                     f"{symbol.get(int(up_label[i]), 'the range')} allows at most "
                     f"{upper[i]:.6g}")


def _frame(x, column, value, label, reason, sized) -> pd.DataFrame:
    """The solved designs: inputs, the solved value, what limits it, and the sizing there."""
    ok = np.isfinite(value)
    columns = {name: (value if name == column else v) for name, v in x.items()}
    for name, arr in sized.items():
        columns[name] = np.where(ok, arr, np.nan) if name != "feasible" else arr.astype(bool) & ok
    # a few distinct texts over a million rows: categorical columns (cheap to build and store)
    columns["limited_by"] = pd.Categorical.from_codes(label, categories=list(_LABELS))
    columns["reason"] = pd.Categorical(reason)
    return pd.DataFrame(columns)

