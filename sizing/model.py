"""The sizing model: Eqs. (20.1)-(20.8) with the added-mass fixed point, for whole arrays.

The added on-board mass ``dm`` appears on both sides: v* (20.3), F_T (20.6) and P_ob (20.7)
depend on ``M = m + dm`` and dm = k P_ob(M) (20.8).  The residual g(dm) = k P_ob(m + dm) - dm is
convex and positive at dm = 0 (P_ob grows faster than linearly in M), so it has either a smallest
root, the physical design, or none: each added kilogram then needs more than a kilogram of
equipment and the design is infeasible.  Newton's method started left of the root climbs to it
monotonically; meeting a point with g > 0 and g' >= 0 proves that no root lies ahead.

``size`` is one compiled pass (numba) over every design: geometry, m (20.2), k (20.8), the Newton
fixed point, then every output (20.1)-(20.7), written straight into preallocated arrays.  The
inputs are not broadcast to the grid first: each stays its own small array and the kernel reads it
through offsets (see ``_layout``).  Large grids run on all numba threads (``prange``), small ones
on the calling thread.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numba
import numpy as np
from numba import njit, prange

from .inputs import GroundPowerForm, SizingInputError, SizingInputs

__all__ = ["SizingResult", "size", "solve_added_mass", "OUTPUT_NAMES", "DM_DEPENDENT"]

WH_TO_J = 3600.0
#: outputs that depend on the added mass: NaN where the design is infeasible
DM_DEPENDENT = (
    "added_mass_kg", "total_mass_kg", "takeoff_speed_ms", "ground_power_W", "onboard_power_W",
    "thrust_N", "ground_power_frac", "onboard_power_frac",
)


@dataclass(frozen=True)
class SizingResult:
    """Outputs of the sizing model, each an array of the inputs' broadcast shape."""

    #: wing area A [m^2]
    wing_area_m2: np.ndarray
    #: mean chord c [m]
    chord_m: np.ndarray
    #: aircraft mass m without take-off equipment, Eq. (20.2) [kg]
    mass_kg: np.ndarray
    #: added on-board mass dm, fixed point of Eq. (20.8) [kg]
    added_mass_kg: np.ndarray
    #: m + dm [kg]
    total_mass_kg: np.ndarray
    #: take-off speed with m + dm, Eq. (20.3) [m/s]
    takeoff_speed_ms: np.ndarray
    #: take-off speed with m alone, as Table 20.1 prints it, Eq. (20.3) [m/s]
    takeoff_speed_no_dm_ms: np.ndarray
    #: peak ground power P_g, Eq. (20.4) [W]
    ground_power_W: np.ndarray
    #: on-board propeller power P_ob, Eq. (20.7) [W]
    onboard_power_W: np.ndarray
    #: climb thrust F_T, Eq. (20.6) [N]
    thrust_N: np.ndarray
    #: ground area A_g, Eq. (20.5) [m^2]
    ground_area_m2: np.ndarray
    #: rated mechanical power P_m, Eq. (20.1) [W]
    mech_power_W: np.ndarray
    #: P_g / P_m [-]
    ground_power_frac: np.ndarray
    #: P_ob / P_m [-]
    onboard_power_frac: np.ndarray
    #: True where the fixed point of Eq. (20.8) exists and was found
    feasible: np.ndarray

    def as_dict(self) -> dict[str, np.ndarray]:
        return {f.name: getattr(self, f.name) for f in fields(self)}


OUTPUT_NAMES = tuple(f.name for f in fields(SizingResult))


#: the Newton stopping rule: |g(dm)| <= RTOL dm at the dm returned, and its iteration budget
RTOL, MAX_ITER = 1e-9, 100
#: designs from which ``size`` runs the ``prange`` kernel (when numba has more than one thread);
#: below it waking the other threads costs more than it saves (milliseconds when another
#: process holds their cores; about 20k designs would pay on an idle machine)
PARALLEL_MIN_DESIGNS = 250_000
#: runs of consecutive designs per thread in the ``prange`` kernel
BLOCKS_PER_THREAD = 16
#: the input fields in the kernel's argument order
_INPUTS = tuple(f.name for f in fields(SizingInputs))
#: the float outputs in the rows of the kernel's output block (``feasible`` is separate)
_FLOAT_OUTPUTS = tuple(name for name in OUTPUT_NAMES if name != "feasible")
#: designs solved together (SIMD lanes and a few cache lines of each input and output)
BLOCK = 64


@njit(cache=True, error_model="numpy")
def _newton_block(m, k, two_q0, glide_g, climb_g, inv_2rho_ap, inv_eff, nb, rtol, max_iter, dm,
                  state):
    """Newton's method on g(dm) = k P_ob(m + dm) - dm, Eq. (20.8), for designs 0..nb-1 in step.

    With q0 = g / (rho A C_L): v* = sqrt(2 q0 M) (20.3), F_T = M (g C_D/C_L + g v_c / v*)
    (20.6), P_ob = F_T / eta (sqrt(F_T / (2 rho A_prop) + v*^2 / 4) + v*/2) (20.7); the slope
    uses dv/dM = v / (2M), v dv/dM = q0 and d(M/v)/dM = 1/(2v).  Each design starts from the
    single pass dm = k P_ob(m) (left of the root) and stops at the first iterate with
    |g| <= rtol dm (``state`` 1, dm that iterate); a non-finite g, or a point with g > 0 and
    g' >= 0 (convex: no root ahead), or dm > 1e6 m, or ``max_iter`` steps make it infeasible
    (``state`` 2, dm NaN).  The designs go through the rounds together, without branches (so
    the loop runs on SIMD lanes), a finished design's dm frozen: each design sees exactly the
    operations of the one-design loop, in the same order.
    """
    for j in range(nb):  # the single pass
        M = m[j]
        v = math.sqrt(two_q0[j] * M)
        thrust = M * (glide_g[j] + climb_g[j] / v)
        induced = math.sqrt(thrust * inv_2rho_ap[j] + 0.25 * v * v)
        dm[j] = k[j] * (thrust * (induced + 0.5 * v) * inv_eff[j])
        state[j] = 0
    for _ in range(max_iter):
        active = 0
        for j in range(nb):
            d, mj, q, gg, cg, ia = dm[j], m[j], two_q0[j], glide_g[j], climb_g[j], inv_2rho_ap[j]
            M = mj + d
            v = math.sqrt(q * M)
            thrust = M * (gg + cg / v)
            induced = math.sqrt(thrust * ia + 0.25 * v * v)
            resid = k[j] * (thrust * (induced + 0.5 * v) * inv_eff[j]) - d
            d_thrust = gg + 0.5 * cg / v
            d_induced = (d_thrust * ia + 0.25 * q) / (2.0 * induced)
            slope = k[j] * (d_thrust * (induced + 0.5 * v) + thrust * (d_induced + 0.25 * v / M)) \
                * inv_eff[j] - 1.0
            running = state[j] == 0
            finite = abs(resid) < math.inf
            done = running & finite & (abs(resid) <= rtol * max(d, 1e-300))
            stuck = running & ~done & (~finite | (slope >= 0.0) | (d > 1e6 * mj))
            step = running & ~done & ~stuck
            dm[j] = d - resid / slope if step else d
            state[j] = 1 if done else (2 if stuck else state[j])
            active += step
        if active == 0:
            break
    for j in range(nb):
        if state[j] != 1:
            state[j] = 2
            dm[j] = math.nan


@njit(cache=True, error_model="numpy")
def _newton(mass, k, q0, glide_g, climb_g, inv_2rho_ap, inv_eff, rtol, max_iter, dm, feasible):
    """``_newton_block`` over arrays of designs (scalars come in broadcast, zero-stride)."""
    block = np.empty((7, BLOCK))
    d = np.empty(BLOCK)
    state = np.empty(BLOCK, dtype=np.int64)
    for start in range(0, mass.shape[0], BLOCK):
        nb = min(BLOCK, mass.shape[0] - start)
        for j in range(nb):
            i = start + j
            block[0, j], block[1, j], block[2, j] = mass[i], k[i], 2.0 * q0[i]
            block[3, j], block[4, j] = glide_g[i], climb_g[i]
            block[5, j], block[6, j] = inv_2rho_ap[i], inv_eff[i]
        _newton_block(block[0], block[1], block[2], block[3], block[4], block[5], block[6], nb,
                      rtol, max_iter, d, state)
        for j in range(nb):
            dm[start + j] = d[j]
            feasible[start + j] = state[j] == 1


def solve_added_mass(mass, k, area, disc_area, lift, drag, climb, eff, rho, g,
                     rtol=RTOL, max_iter=MAX_ITER):
    """Solve dm = k P_ob(m + dm), Eq. (20.8), for many designs at once.

    ``mass`` is a 1-D array of designs; every other argument is either an array of the same
    length or a scalar shared by all designs.  Returns ``(dm, feasible)``; dm is NaN where no
    fixed point exists.  Converged designs satisfy |dm - k P_ob(m + dm)| <= rtol * dm, checked
    at the dm returned.  The same iteration as inside ``size``.
    """
    n = mass.shape[0]

    def per_design(a):
        return np.broadcast_to(np.asarray(a, dtype=float), (n,))

    dm = np.full(n, np.nan)
    feasible = np.zeros(n, dtype=bool)
    _newton(per_design(mass), per_design(k), per_design(g / (rho * area * lift)),
            per_design(g * drag / lift), per_design(g * climb),
            per_design(1.0 / (2.0 * rho * disc_area)), per_design(1.0 / eff),
            float(rtol), int(max_iter), dm, feasible)
    return dm, feasible


@njit(cache=True, error_model="numpy")
def _gather(dst, src, start, stride, nb):
    """dst[:nb] = src[start], or src[start:start + nb] (``stride`` 0 or 1)."""
    if stride == 0:
        value = src[start]
        for j in range(nb):
            dst[j] = value
    else:
        for j in range(nb):
            dst[j] = src[start + j]


@njit(cache=True, error_model="numpy")
def _size_range(lo, hi, ncol, rows, cols, span, ar, w_l, cl, cd, v_c, eta, rail, h, c_v,
                e_batt, e_mot, v_w, rho, g, drag_factor, rtol, max_iter, out, feasible):
    """Size designs ``lo`` to ``hi - 1`` (flat C order) into ``out`` and ``feasible``.

    Input j of design i = (r, c) = divmod(i, ncol) is ``x_j[rows[j, r] + c * cols[j]]``
    (``_layout``).  Per block of ``BLOCK`` designs: gather the inputs; A = d^2 / AR, c = d / AR,
    A_prop = 2 pi (c/4)^2 (two propellers of diameter c/2), m = w_l A (20.2),
    k = h / (v_c E_batt) + 1 / E_mot (20.8); dm by ``_newton_block`` (20.8); then v* with and
    without dm (20.3), F_T (20.6), P_ob (20.7), P_g (20.4, its drag term times ``drag_factor``:
    2 expanded, 1 factored), A_g (20.5), P_m (20.1) and the two fractions, NaN through dm where
    infeasible.  The operations are those of ``sizing.equations``, in the same order, so the
    results are theirs to rounding.  Rows of ``out``: ``_FLOAT_OUTPUTS``.
    """
    x = np.empty((15, BLOCK))      # the block's inputs, in ``_INPUTS`` order
    pre = np.empty((11, BLOCK))    # Newton's inputs, then A, c, A_prop, rho A C_L
    res = np.empty((14, BLOCK))    # the block's outputs, in ``_FLOAT_OUTPUTS`` order
    dm = np.empty(BLOCK)
    state = np.empty(BLOCK, dtype=np.int64)
    r = lo // ncol
    c = lo - r * ncol
    for start in range(lo, hi, BLOCK):
        nb = min(BLOCK, hi - start)
        if c + nb <= ncol:  # inside one row: each input a constant or a contiguous run
            _gather(x[0], span, rows[0, r] + c * cols[0], cols[0], nb)
            _gather(x[1], ar, rows[1, r] + c * cols[1], cols[1], nb)
            _gather(x[2], w_l, rows[2, r] + c * cols[2], cols[2], nb)
            _gather(x[3], cl, rows[3, r] + c * cols[3], cols[3], nb)
            _gather(x[4], cd, rows[4, r] + c * cols[4], cols[4], nb)
            _gather(x[5], v_c, rows[5, r] + c * cols[5], cols[5], nb)
            _gather(x[6], eta, rows[6, r] + c * cols[6], cols[6], nb)
            _gather(x[7], rail, rows[7, r] + c * cols[7], cols[7], nb)
            _gather(x[8], h, rows[8, r] + c * cols[8], cols[8], nb)
            _gather(x[9], c_v, rows[9, r] + c * cols[9], cols[9], nb)
            _gather(x[10], e_batt, rows[10, r] + c * cols[10], cols[10], nb)
            _gather(x[11], e_mot, rows[11, r] + c * cols[11], cols[11], nb)
            _gather(x[12], v_w, rows[12, r] + c * cols[12], cols[12], nb)
            _gather(x[13], rho, rows[13, r] + c * cols[13], cols[13], nb)
            _gather(x[14], g, rows[14, r] + c * cols[14], cols[14], nb)
            c += nb
            if c == ncol:
                c = 0
                r += 1
        else:
            for j in range(nb):
                x[0, j] = span[rows[0, r] + c * cols[0]]
                x[1, j] = ar[rows[1, r] + c * cols[1]]
                x[2, j] = w_l[rows[2, r] + c * cols[2]]
                x[3, j] = cl[rows[3, r] + c * cols[3]]
                x[4, j] = cd[rows[4, r] + c * cols[4]]
                x[5, j] = v_c[rows[5, r] + c * cols[5]]
                x[6, j] = eta[rows[6, r] + c * cols[6]]
                x[7, j] = rail[rows[7, r] + c * cols[7]]
                x[8, j] = h[rows[8, r] + c * cols[8]]
                x[9, j] = c_v[rows[9, r] + c * cols[9]]
                x[10, j] = e_batt[rows[10, r] + c * cols[10]]
                x[11, j] = e_mot[rows[11, r] + c * cols[11]]
                x[12, j] = v_w[rows[12, r] + c * cols[12]]
                x[13, j] = rho[rows[13, r] + c * cols[13]]
                x[14, j] = g[rows[14, r] + c * cols[14]]
                c += 1
                if c == ncol:
                    c = 0
                    r += 1
        for j in range(nb):
            d, aspect, lift, dens, grav = x[0, j], x[1, j], x[3, j], x[13, j], x[14, j]
            area = d * d / aspect
            chord = d / aspect
            quarter = chord / 4.0
            disc = 2.0 * math.pi * (quarter * quarter)
            lift_area = dens * area * lift
            pre[0, j] = x[2, j] * area                                           # m (20.2)
            pre[1, j] = x[8, j] / (x[5, j] * (x[10, j] * WH_TO_J)) + 1.0 / x[11, j]  # k (20.8)
            pre[2, j] = 2.0 * (grav / lift_area)
            pre[3, j] = grav * x[4, j] / lift
            pre[4, j] = grav * x[5, j]
            pre[5, j] = 1.0 / (2.0 * dens * disc)
            pre[6, j] = 1.0 / x[6, j]
            pre[7, j], pre[8, j], pre[9, j], pre[10, j] = area, chord, disc, lift_area
        _newton_block(pre[0], pre[1], pre[2], pre[3], pre[4], pre[5], pre[6], nb, rtol,
                      max_iter, dm, state)
        for j in range(nb):
            d, lift, drag, climb, eff = x[0, j], x[3, j], x[4, j], x[5, j], x[6, j]
            length, friction, wind, dens, grav = x[7, j], x[9, j], x[12, j], x[13, j], x[14, j]
            mass, area, disc, lift_area = pre[0, j], pre[7, j], pre[9, j], pre[10, j]
            added = dm[j]  # NaN where infeasible: every output through it is NaN too
            total = mass + added
            speed = math.sqrt(2.0 * total * grav / lift_area)                     # (20.3)
            v2 = speed * speed
            thrust = total * grav * (drag / lift + climb / speed)                 # (20.6)
            induced = math.sqrt(thrust / (2.0 * dens * disc) + v2 / 4.0)
            p_ob = thrust / eff * (induced + speed / 2.0)                         # (20.7)
            p_g = speed * (total * v2 / (2.0 * length)                             # (20.4)
                           + drag_factor * (0.5 * dens * drag * area * v2) + friction * speed)
            p_m = 2.0 / 27.0 * dens * area * lift ** 3 / drag ** 2 * wind ** 3   # (20.1)
            res[0, j] = area
            res[1, j] = pre[8, j]
            res[2, j] = mass
            res[3, j] = added
            res[4, j] = total
            res[5, j] = speed
            res[6, j] = math.sqrt(2.0 * mass * grav / lift_area)                  # (20.3)
            res[7, j] = p_g
            res[8, j] = p_ob
            res[9, j] = thrust
            res[10, j] = math.pi * (length * length) / 4.0 + math.pi * (d * d) / 4.0   # (20.5)
            res[11, j] = p_m
            res[12, j] = p_g / p_m
            res[13, j] = p_ob / p_m
        for row in range(14):
            for j in range(nb):
                out[row, start + j] = res[row, j]
        for j in range(nb):
            feasible[start + j] = state[j] == 1


@njit(cache=True, error_model="numpy")
def _size_serial(n, ncol, rows, cols, span, ar, w_l, cl, cd, v_c, eta, rail, h, c_v, e_batt,
                 e_mot, v_w, rho, g, drag_factor, rtol, max_iter, out, feasible):
    """Every design on the calling thread."""
    _size_range(0, n, ncol, rows, cols, span, ar, w_l, cl, cd, v_c, eta, rail, h, c_v, e_batt,
                e_mot, v_w, rho, g, drag_factor, rtol, max_iter, out, feasible)


@njit(cache=True, parallel=True, error_model="numpy")
def _size_parallel(n, ncol, rows, cols, span, ar, w_l, cl, cd, v_c, eta, rail, h, c_v, e_batt,
                   e_mot, v_w, rho, g, drag_factor, rtol, max_iter, out, feasible, blocks):
    """Every design, in ``blocks`` runs of consecutive designs spread over the numba threads."""
    step = (n + blocks - 1) // blocks
    for b in prange(blocks):
        lo = b * step
        hi = min(n, lo + step)
        if lo < hi:
            _size_range(lo, hi, ncol, rows, cols, span, ar, w_l, cl, cd, v_c, eta, rail, h,
                        c_v, e_batt, e_mot, v_w, rho, g, drag_factor, rtol, max_iter, out,
                        feasible)


def _layout(values, shape):
    """How the kernel reads each input without broadcasting it to ``shape``.

    The flat (C-order) designs are split as i = r * ncol + c, where the trailing block of ``ncol``
    designs is the longest run of trailing axes along which every input is either constant or
    complete.  Input j is its own contiguous array x_j (its own size, never the grid's) read at
    ``rows[j, r] + c * cols[j]``: ``rows`` the offset of each leading-axes position (0 where the
    input does not vary along them), ``cols[j]`` 1 where it varies along the block, else 0.
    Returns ``(buffers, ncol, rows, cols)``.
    """
    nd = len(shape)
    arrays = [np.ascontiguousarray(v, dtype=np.float64) for v in values]
    padded = [(1,) * (nd - a.ndim) + a.shape for a in arrays]
    split = nd  # the smallest axis from which every input is constant or complete
    while split > 0 and all(p[split - 1:] == shape[split - 1:]
                            or all(e == 1 for e in p[split - 1:]) for p in padded):
        split -= 1
    ncol = math.prod(shape[split:])
    nrow = math.prod(shape[:split])
    rows = np.zeros((len(arrays), nrow), dtype=np.int64)
    cols = np.zeros(len(arrays), dtype=np.int64)
    for j, p in enumerate(padded):
        cols[j] = 1 if math.prod(p[split:]) > 1 else 0
        offset = np.zeros(shape[:split], dtype=np.int64)
        for axis in range(split):
            if p[axis] > 1:
                stride = math.prod(p[axis + 1:])
                offset = offset + (np.arange(shape[axis], dtype=np.int64) * stride).reshape(
                    (-1,) + (1,) * (split - axis - 1))
        rows[j] = offset.reshape(-1)
    return [a.reshape(-1) for a in arrays], ncol, rows, cols


def _python_overflow(inputs: SizingInputs) -> None:
    """Raise OverflowError where a shared C_L^3 or C_D^2 of Eq. (20.1) overflows a float.

    The vectorised model computed a single-valued C_L and C_D as Python floats, whose power
    raises instead of giving inf; callers (the CLI's one-line error) rely on it.
    """
    for name, power in (("lift_coefficient", 3), ("drag_coefficient", 2)):
        value = getattr(inputs, name)
        if np.size(value) == 1:
            float(np.asarray(value, dtype=float).item()) ** power


def size(inputs: SizingInputs, ground_power_form: GroundPowerForm = "expanded") -> SizingResult:
    """Size the take-off of every design in ``inputs`` (any broadcast shape), Eqs. (20.1)-(20.8).

    ``ground_power_form`` picks the printed form of Eq. (20.4): "expanded" (default, as Table 20.1)
    or "factored" (drag term half as large).  One compiled pass over the designs (``_size_range``);
    from ``PARALLEL_MIN_DESIGNS`` designs on all numba threads (``numba.set_num_threads``).
    """
    if ground_power_form not in ("expanded", "factored"):
        raise SizingInputError("ground_power_form", ground_power_form, "'expanded' or 'factored'")
    _python_overflow(inputs)
    shape = inputs.shape
    n = math.prod(shape)
    buffers, ncol, rows, cols = _layout([getattr(inputs, name) for name in _INPUTS], shape)
    out = np.empty((len(_FLOAT_OUTPUTS), n))
    feasible = np.empty(n, dtype=np.bool_)
    args = (n, ncol, rows, cols, *buffers, 2.0 if ground_power_form == "expanded" else 1.0,
            RTOL, MAX_ITER, out, feasible)
    threads = numba.get_num_threads()
    if n >= PARALLEL_MIN_DESIGNS and threads > 1:
        _size_parallel(*args, BLOCKS_PER_THREAD * threads)
    else:
        _size_serial(*args)
    result = {name: out[j].reshape(shape) for j, name in enumerate(_FLOAT_OUTPUTS)}
    return SizingResult(**result, feasible=feasible.reshape(shape))
