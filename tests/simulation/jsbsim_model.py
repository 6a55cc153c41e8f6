"""The free aircraft flown twice, in the project's plant and in JSBSim (for test_jsbsim.py).

The project's side integrates the pure right-hand side :func:`simulation.plant.hybrid.rhs_into`
in ``MODE_FREE`` with a fixed-step RK4; the tether is made irrelevant (no density, no drag, a
million metres of slack: zero tension and zero lumped loads). The JSBSim side is an aircraft
file written here (:func:`aircraft_xml`) whose ``<aerodynamics>`` reproduces
:mod:`simulation.plant.airframe` term by term as JSBSim ``<function>`` elements; everything else
(rigid-body equations, Euler angles from the quaternion, air data, the stability-to-body
rotation of lift and drag, units) is JSBSim's own. The aircraft file sets:

* units: JSBSim works in slug, ft, s and lbf = slug ft / s^2. Its XML unit conversions are
  rounded (``SLUG*FT2 -> KG*M2`` = 1.35594 is 9e-5 off, ``N -> LBS`` = 0.22482 5e-5 off), so
  every number is written here already in JSBSim's units with exact factors, and the mass as
  the weight ``m [slug] * 32.174049`` that JSBSim divides by its own ``slugtolb``;
* a flat, non-rotating planet: a sphere of radius 1e9 m with ``rotation_rate`` 0 and ``GM``
  giving ``g`` at the start altitude (JSBSim >= 1.2 reads a ``<planet>`` element in the aircraft
  file). Over the 10 s flight the gravity changes by ~1e-8 and the local vertical turns by
  ~1e-7 rad: a flat earth as the project's inertial frame, to far below the tolerances;
* a constant air density: the aerodynamic functions use their own dynamic pressure
  ``rho V^2 / 2`` with the project's ``rho`` instead of ``aero/qbar-psf`` (JSBSim's standard
  atmosphere changes the density by ~1e-4 per metre of altitude);
* the thrust: a constant external force along body x through the centre of mass, equal to the
  trim thrust (no propulsion section);
* the inputs: smooth doublets computed inside JSBSim from ``simulation/sim-time-sec`` (aero
  pre-functions), the same functions of time as :func:`surface_doublets` on the project's side.
  The edges are half-cosine ramps of 0.1 s, not steps: JSBSim's integrators are explicit
  multistep (Adams-Bashforth), which turn a step in the right-hand side into an O(dt) error
  (a few 1e-3 of the pitch rate at dt = 1 ms), far above what the comparison must resolve;
* the integrators: Adams-Bashforth 4 for all four of JSBSim's state integrations.

Centre of mass, aerodynamic reference point and the thrust's point of application coincide.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from simulation.plant import hybrid as hy
from simulation.plant.airframe import Airframe, airframe_coefficients, longitudinal_trim
from simulation.plant.params import (
    AircraftParams,
    EnvironmentParams,
    PlantParams,
    TetherParams,
)

# ---- exact unit factors (JSBSim: slug, ft, s, lbf) ---------------------------------------------
FT_M = 0.3048  #: m per ft (exact)
LB_KG = 0.45359237  #: kg per lb (exact)
G0 = 9.80665  #: standard gravity, defines the lbf [m/s^2]
SLUG_KG = LB_KG * G0 / FT_M  #: kg per slug (1 slug = 1 lbf s^2 / ft)
LBF_N = SLUG_KG * FT_M  #: N per lbf
SLUGFT2_KGM2 = SLUG_KG * FT_M**2  #: kg m^2 per slug ft^2
SLUGFT3_KGM3 = SLUG_KG / FT_M**3  #: kg/m^3 per slug/ft^3
JSB_SLUGTOLB = 32.174049  #: FGJSBBase::slugtolb: JSBSim's mass is emptywt [lb] / this

#: radius of the (flat) planet of the JSBSim model [m]
PLANET_RADIUS_M = 1.0e9

#: the doublets: (surface, start [s], amplitude [rad]); each is +amplitude for 0.5 s, then
#: -amplitude for 0.5 s, with half-cosine edges of EDGE_S
DOUBLETS = (
    ("elevator", 1.0, math.radians(2.0)),
    ("aileron", 4.0, math.radians(3.0)),
    ("rudder", 7.0, math.radians(3.0)),
)
HALF_S = 0.5
EDGE_S = 0.1

#: the channels compared: name -> unit (for the report)
CHANNELS = {
    "phi": "rad", "theta": "rad", "psi": "rad",
    "p": "rad/s", "q": "rad/s", "r": "rad/s",
    "airspeed": "m/s", "alpha": "rad", "beta": "rad", "altitude": "m",
}


@dataclass(frozen=True)
class FlightCase:
    """One aircraft and its trim speed: what both models fly."""

    name: str
    airframe: Airframe
    #: mass [kg] and inertias about the centre of mass, body axes [kg m^2] (J_xz = int x z dm)
    mass_kg: float
    jxx: float
    jyy: float
    jzz: float
    jxz: float
    #: trim airspeed [m/s], flaps [rad]
    speed_ms: float
    flaps_rad: float = 0.0
    #: start altitude [m]
    altitude_m: float = 100.0
    #: air density [kg/m^3] and gravity [m/s^2], in both models
    rho: float = 1.2
    g: float = 9.81

    @classmethod
    def from_aircraft(cls, name: str, aircraft: AircraftParams, airframe: Airframe,
                      speed_ms: float, **kw: float) -> FlightCase:
        return cls(
            name=name, airframe=airframe, mass_kg=aircraft.mass_kg,
            jxx=aircraft.inertia_xx_kgm2, jyy=aircraft.inertia_yy_kgm2,
            jzz=aircraft.inertia_zz_kgm2, jxz=aircraft.inertia_xz_kgm2,
            speed_ms=speed_ms, **kw,
        )

    def trim(self):
        return longitudinal_trim(
            self.airframe, self.mass_kg, self.speed_ms, self.rho, self.g, self.flaps_rad
        )


# ---- the inputs -------------------------------------------------------------------------------
def _edge(s: float) -> float:
    s = min(max(s, 0.0), 1.0)
    return 0.5 - 0.5 * math.cos(math.pi * s)


def doublet(t: float, t0: float, amplitude: float) -> float:
    """A doublet from ``t0``: +amplitude, then -amplitude, HALF_S each, smooth edges [rad]."""
    return amplitude * (
        _edge((t - t0) / EDGE_S)
        - 2.0 * _edge((t - t0 - HALF_S) / EDGE_S)
        + _edge((t - t0 - 2.0 * HALF_S) / EDGE_S)
    )


def surface_doublets(t: float) -> dict[str, float]:
    """Deflections added to the trim [rad], by surface."""
    out = {"aileron": 0.0, "elevator": 0.0, "rudder": 0.0}
    for surface, t0, amplitude in DOUBLETS:
        out[surface] += doublet(t, t0, amplitude)
    return out


# ---- the project's model ----------------------------------------------------------------------
def project_plant(case: FlightCase, base: AircraftParams) -> tuple[np.ndarray, np.ndarray]:
    """Packed plant and coefficient arrays: ``base`` with the case's mass and inertias, a tether
    without weight or drag and slack by 1e6 m (zero tension throughout)."""
    aircraft = dataclasses.replace(
        base, mass_kg=case.mass_kg, inertia_xx_kgm2=case.jxx, inertia_yy_kgm2=case.jyy,
        inertia_zz_kgm2=case.jzz, inertia_xz_kgm2=case.jxz,
    )
    params = PlantParams(
        aircraft=aircraft,
        tether=TetherParams(density_kg_m3=0.0, drag_coefficient=0.0),
        environment=EnvironmentParams(air_density_kg_m3=case.rho, gravity_m_s2=case.g),
    )
    packed = hy.pack_plant(params, initial_slack_m=1.0e6, slide_pitch_rad=0.0)
    return packed, airframe_coefficients(case.airframe)


def fly_project(case: FlightCase, base: AircraftParams, duration_s: float, dt: float,
                every: int = 1) -> dict[str, np.ndarray]:
    """The free flight in the project's model: fixed-step RK4 on ``hybrid.rhs_into``."""
    p, coeffs = project_plant(case, base)
    trim = case.trim()
    x = np.zeros(hy.NX)
    x[hy.X_PZ] = -case.altitude_m
    x[hy.X_U] = case.speed_ms * math.cos(trim.alpha_rad)
    x[hy.X_W] = case.speed_ms * math.sin(trim.alpha_rad)
    x[hy.X_THETA] = trim.alpha_rad
    u = np.zeros(hy.NU)
    u[hy.U_FLP] = case.flaps_rad
    u[hy.U_THR] = trim.thrust_N
    k1, k2, k3, k4 = (np.empty(hy.NX) for _ in range(4))
    rhs_into = hy.rhs_into
    mode = hy.MODE_FREE

    def f(t, xs, out):
        d = surface_doublets(t)
        u[hy.U_AIL] = d["aileron"]
        u[hy.U_ELE] = trim.elevator_rad + d["elevator"]
        u[hy.U_RUD] = d["rudder"]
        rhs_into(t, xs, u, mode, 0.0, 0.0, 0.0, p, coeffs, out)

    n = int(round(duration_s / dt))
    rows = [np.concatenate(([0.0], x))]
    max_tension = 0.0
    for k in range(n):
        t = k * dt
        f(t, x, k1)
        f(t + 0.5 * dt, x + 0.5 * dt * k1, k2)
        f(t + 0.5 * dt, x + 0.5 * dt * k2, k3)
        f(t + dt, x + dt * k3, k4)
        x = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if (k + 1) % every == 0:
            rows.append(np.concatenate(([(k + 1) * dt], x)))
            max_tension = max(max_tension, hy.tension_of(x, p))
    log = np.array(rows)
    xs = log[:, 1:]
    ub, vb, wb = xs[:, hy.X_U], xs[:, hy.X_V], xs[:, hy.X_W]
    return {
        "t": log[:, 0],
        "phi": xs[:, hy.X_PHI], "theta": xs[:, hy.X_THETA], "psi": xs[:, hy.X_PSI],
        "p": xs[:, hy.X_P], "q": xs[:, hy.X_Q], "r": xs[:, hy.X_R],
        "airspeed": np.sqrt(ub**2 + vb**2 + wb**2),
        "alpha": np.arctan2(wb, ub),
        "beta": np.arctan2(vb, np.sqrt(ub**2 + wb**2)),
        "altitude": -xs[:, hy.X_PZ],
        "max_tension_N": np.array(max_tension),
    }


# ---- the JSBSim model -------------------------------------------------------------------------
def _n(x: float) -> str:
    return repr(float(x))


def _v(x: float) -> str:
    return f"<value>{_n(x)}</value>"


def _p(name: str) -> str:
    return f"<property>{name}</property>"


def _op(op: str, *args: str) -> str:
    return f"<{op}>" + "".join(args) + f"</{op}>"


def _prod(*args: str) -> str:
    return _op("product", *args)


def _sum(*args: str) -> str:
    return _op("sum", *args)


def _fn(name: str, body: str) -> str:
    return f'<function name="{name}">{body}</function>\n'


T = "simulation/sim-time-sec"
A = "aero/awe/"


def _edge_xml(t_start: float) -> str:
    """0.5 - 0.5 cos(pi clip((t - t_start) / EDGE_S, 0, 1))."""
    s = _op("min", _v(1.0), _op("max", _v(0.0), _prod(
        _v(1.0 / EDGE_S), _op("difference", _p(T), _v(t_start)))))
    return _op("difference", _v(0.5), _prod(_v(0.5), _op("cos", _prod(_v(math.pi), s))))


def _doublet_xml(t0: float, amplitude: float) -> str:
    return _prod(_v(amplitude), _sum(
        _edge_xml(t0), _prod(_v(-2.0), _edge_xml(t0 + HALF_S)), _edge_xml(t0 + 2.0 * HALF_S)))


def _linear(terms: list[tuple[float, str]], constant: float | None = None) -> str:
    parts = [_v(constant)] if constant is not None else []
    parts += [_prod(_v(k), _p(prop)) for k, prop in terms]
    return _sum(*parts) if len(parts) > 1 else parts[0]


def aircraft_xml(case: FlightCase, *, thrust_N: float, elevator_trim_rad: float,
                 airframe: Airframe | None = None, jxx: float | None = None,
                 jyy: float | None = None, jzz: float | None = None,
                 jxz: float | None = None, negated_crossproduct: bool = False,
                 rate_span_m: float | None = None,
                 rate_chord_m: float | None = None) -> str:
    """The JSBSim aircraft file of ``case`` at the trim ``thrust_N``, ``elevator_trim_rad``.

    The other keywords break the model on purpose (what the comparison must detect): another
    airframe or inertias than the case's; ``negated_crossproduct``: J_xz declared in JSBSim's
    other sign convention (``ixz = -int x z dm``), i.e. J_xz with the wrong sign;
    ``rate_span_m`` / ``rate_chord_m``: the lengths in the rates' non-dimensionalisation
    ``p b / (2 V)``, ``q c / (2 V)`` (a scaled airframe with the 1.68 m one's span and chord).
    """
    a = case.airframe if airframe is None else airframe
    jxx = case.jxx if jxx is None else jxx
    jyy = case.jyy if jyy is None else jyy
    jzz = case.jzz if jzz is None else jzz
    jxz = case.jxz if jxz is None else jxz
    s_ft2 = a.area_m2 / FT_M**2
    b_ft = a.span_m / FT_M
    c_ft = a.chord_m / FT_M
    rate_b_ft = (a.span_m if rate_span_m is None else rate_span_m) / FT_M
    rate_c_ft = (a.chord_m if rate_chord_m is None else rate_chord_m) / FT_M
    rho = case.rho / SLUGFT3_KGM3
    weight_lb = case.mass_kg / SLUG_KG * JSB_SLUGTOLB
    r0_ft = (PLANET_RADIUS_M + case.altitude_m) / FT_M
    gm = case.g / FT_M * r0_ft**2
    k_induced = 1.0 / (math.pi * a.oswald * a.aspect_ratio)
    alpha, beta = "aero/alpha-rad", "aero/beta-rad"

    pre = ""
    # surfaces [rad]: trim + doublets (functions of the simulation time)
    doublets = {surface: [] for surface in ("aileron", "elevator", "rudder")}
    for surface, t0, amplitude in DOUBLETS:
        doublets[surface].append(_doublet_xml(t0, amplitude))
    trims = {"aileron": 0.0, "elevator": elevator_trim_rad, "rudder": 0.0}
    for surface, parts in doublets.items():
        pre += _fn(A + surface, _sum(_v(trims[surface]), *parts))
    pre += _fn(A + "flaps", _v(case.flaps_rad))
    for surface in ("aileron", "elevator", "rudder", "flaps"):
        pre += _fn(A + "abs-" + surface, _op("abs", _p(A + surface)))
    # dynamic pressure at the constant density [psf]; rates non-dimensional
    vt = "velocities/vt-fps"
    pre += _fn(A + "qbar", _prod(_v(0.5 * rho), _p(vt), _p(vt)))
    # (not aero/bi2vel and ci2vel: FGAerodynamics updates them after its pre-functions)
    for rate, length in (("p", rate_b_ft), ("q", rate_c_ft), ("r", rate_b_ft)):
        pre += _fn(f"{A}{rate}n", _op("quotient", _prod(
            _v(0.5 * length), _p(f"velocities/{rate}-rad_sec")), _p(vt)))
    # stall blend sigma = (1 + e1 + e2) / ((1 + e1)(1 + e2))
    m, a0 = a.stall_rate, a.stall_alpha0_rad
    pre += _fn(A + "e1", _op("exp", _op("min", _v(300.0), _prod(
        _v(-m), _op("difference", _p(alpha), _v(a0))))))
    pre += _fn(A + "e2", _op("exp", _op("min", _v(300.0), _prod(
        _v(m), _sum(_p(alpha), _v(a0))))))
    pre += _fn(A + "sigma", _op("quotient", _sum(_v(1.0), _p(A + "e1"), _p(A + "e2")), _prod(
        _sum(_v(1.0), _p(A + "e1")), _sum(_v(1.0), _p(A + "e2")))))
    pre += _fn(A + "one-minus-sigma", _op("difference", _v(1.0), _p(A + "sigma")))
    sin_a = _op("sin", _p(alpha))
    pre += _fn(A + "cl-lin", _linear([(a.CL_alpha, alpha), (a.CL_flap, A + "flaps")], a.CL0))
    pre += _fn(A + "CL", _sum(
        _prod(_p(A + "one-minus-sigma"), _p(A + "cl-lin")),
        _prod(_p(A + "sigma"), _v(2.0), _op("sign", _p(alpha)), sin_a, sin_a,
              _op("cos", _p(alpha))),
        _prod(_v(a.CL_de), _p(A + "elevator")),
        _prod(_v(a.CL_q), _p(A + "qn")),
    ))
    pre += _fn(A + "CD", _sum(
        _prod(_p(A + "one-minus-sigma"), _sum(
            _v(a.CD0), _prod(_v(k_induced), _p(A + "cl-lin"), _p(A + "cl-lin")))),
        _prod(_p(A + "sigma"), _sum(_v(a.CD0), _prod(_v(2.0), sin_a, sin_a))),
        _linear([(a.CD_flap, A + "abs-flaps"), (a.CD_q, A + "qn"),
                 (a.CD_da, A + "abs-aileron"), (a.CD_de, A + "abs-elevator"),
                 (a.CD_dr, A + "abs-rudder")]),
    ))
    pre += _fn(A + "CY", _linear([
        (a.CY_beta, beta), (a.CY_p, A + "pn"), (a.CY_r, A + "rn"),
        (a.CY_da, A + "aileron"), (a.CY_dr, A + "rudder")]))
    pre += _fn(A + "Cl", _linear([
        (a.Cl_beta, beta), (a.Cl_p, A + "pn"), (a.Cl_r, A + "rn"),
        (a.Cl_da, A + "aileron"), (a.Cl_dr, A + "rudder")]))
    pre += _fn(A + "Cm", _linear([
        (a.Cm_alpha, alpha), (a.Cm_q, A + "qn"), (a.Cm_de, A + "elevator"),
        (a.Cm_flap, A + "flaps")], a.Cm0))
    pre += _fn(A + "Cn", _linear([
        (a.Cn_beta, beta), (a.Cn_p, A + "pn"), (a.Cn_r, A + "rn"),
        (a.Cn_da, A + "aileron"), (a.Cn_dr, A + "rudder")]))

    def axis(name: str, frame: str, coef: str, length_ft: float | None) -> str:
        k = s_ft2 if length_ft is None else s_ft2 * length_ft
        body = _prod(_p(A + "qbar"), _v(k), _p(A + coef))
        return (f'<axis name="{name}" frame="{frame}">\n'
                + _fn(f"{A}{name.lower()}-{coef}", body) + "</axis>\n")

    # JSBSim's stability frame: X holds the drag, Z the lift (both positive; it negates them and
    # rotates by alpha into body axes), Y the side force; moments about body axes
    axes = (axis("X", "STABILITY", "CD", None) + axis("Y", "STABILITY", "CY", None)
            + axis("Z", "STABILITY", "CL", None) + axis("ROLL", "BODY", "Cl", b_ft)
            + axis("PITCH", "BODY", "Cm", c_ft) + axis("YAW", "BODY", "Cn", b_ft))
    zero = "<x>0</x><y>0</y><z>0</z>"
    neg = "true" if negated_crossproduct else "false"
    return f"""<?xml version="1.0"?>
<fdm_config name="awe" version="2.0" release="BETA">
<fileheader><author>tests/simulation/jsbsim_model.py</author>
<description>{case.name}: the project's free aircraft, for comparison</description></fileheader>
<planet name="flat">
  <equatorial_radius unit="FT">{_n(PLANET_RADIUS_M / FT_M)}</equatorial_radius>
  <polar_radius unit="FT">{_n(PLANET_RADIUS_M / FT_M)}</polar_radius>
  <rotation_rate unit="RAD/SEC">0.0</rotation_rate>
  <GM unit="FT3/SEC2">{_n(gm)}</GM>
  <J2>0.0</J2>
</planet>
<metrics>
  <wingarea unit="FT2">{_n(s_ft2)}</wingarea>
  <wingspan unit="FT">{_n(b_ft)}</wingspan>
  <chord unit="FT">{_n(c_ft)}</chord>
  <location name="AERORP" unit="IN">{zero}</location>
  <location name="EYEPOINT" unit="IN">{zero}</location>
  <location name="VRP" unit="IN">{zero}</location>
</metrics>
<mass_balance negated_crossproduct_inertia="{neg}">
  <ixx unit="SLUG*FT2">{_n(jxx / SLUGFT2_KGM2)}</ixx>
  <iyy unit="SLUG*FT2">{_n(jyy / SLUGFT2_KGM2)}</iyy>
  <izz unit="SLUG*FT2">{_n(jzz / SLUGFT2_KGM2)}</izz>
  <ixy unit="SLUG*FT2">0.0</ixy>
  <ixz unit="SLUG*FT2">{_n(jxz / SLUGFT2_KGM2)}</ixz>
  <iyz unit="SLUG*FT2">0.0</iyz>
  <emptywt unit="LBS">{_n(weight_lb)}</emptywt>
  <location name="CG" unit="IN">{zero}</location>
</mass_balance>
<ground_reactions/>
<external_reactions>
  <force name="thrust" frame="BODY">
    <function><value>{_n(thrust_N / LBF_N)}</value></function>
    <location unit="IN">{zero}</location>
    <direction><x>1</x><y>0</y><z>0</z></direction>
  </force>
</external_reactions>
<aerodynamics>
{pre}{axes}</aerodynamics>
</fdm_config>
"""


#: JSBSim's properties of the compared channels, with their factor to SI
_JSB_CHANNELS = {
    "phi": ("attitude/phi-rad", 1.0), "theta": ("attitude/theta-rad", 1.0),
    "psi": ("attitude/psi-rad", 1.0),
    "p": ("velocities/p-rad_sec", 1.0), "q": ("velocities/q-rad_sec", 1.0),
    "r": ("velocities/r-rad_sec", 1.0),
    "airspeed": ("velocities/vt-fps", FT_M), "alpha": ("aero/alpha-rad", 1.0),
    "beta": ("aero/beta-rad", 1.0), "altitude": ("position/h-sl-ft", FT_M),
}
#: Adams-Bashforth 4 (FGPropagate's eAdamsBashforth4)
AB4 = 5


def fly_jsbsim(case: FlightCase, root: Path, duration_s: float, dt: float, every: int = 1,
               **variant) -> dict[str, np.ndarray]:
    """The free flight in JSBSim; ``variant``: keywords of :func:`aircraft_xml`."""
    import jsbsim

    trim = case.trim()
    name = "awe"
    folder = root / "aircraft" / name
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{name}.xml").write_text(aircraft_xml(
        case, thrust_N=trim.thrust_N, elevator_trim_rad=trim.elevator_rad, **variant))
    jsbsim.FGJSBBase().debug_lvl = 0
    fdm = jsbsim.FGFDMExec(str(root), None)
    fdm.set_debug_level(0)
    if not fdm.load_model(name):
        raise RuntimeError(f"JSBSim could not load {folder / name}.xml")
    fdm.set_dt(dt)
    for prop in ("rate/rotational", "rate/translational", "position/rotational",
                 "position/translational"):
        fdm[f"simulation/integrator/{prop}"] = AB4
    v = case.speed_ms / FT_M
    ic = {
        "ic/lat-geod-rad": 0.0, "ic/long-gc-rad": 0.0, "ic/h-sl-ft": case.altitude_m / FT_M,
        "ic/phi-rad": 0.0, "ic/theta-rad": trim.alpha_rad, "ic/psi-true-rad": 0.0,
        "ic/u-fps": v * math.cos(trim.alpha_rad), "ic/v-fps": 0.0,
        "ic/w-fps": v * math.sin(trim.alpha_rad),
        "ic/p-rad_sec": 0.0, "ic/q-rad_sec": 0.0, "ic/r-rad_sec": 0.0,
    }
    for key, value in ic.items():
        fdm[key] = value
    fdm.run_ic()
    pm = fdm.get_property_manager()
    nodes = {k: (pm.get_node(prop), f) for k, (prop, f) in _JSB_CHANNELS.items()}
    tnode = pm.get_node(T)
    n = int(round(duration_s / dt))
    rows = np.empty((n // every + 1, len(nodes) + 1))

    def sample(i):
        rows[i, 0] = tnode.get_double_value()
        for j, (node, f) in enumerate(nodes.values()):
            rows[i, j + 1] = node.get_double_value() * f

    sample(0)
    check = {
        "mass_kg": fdm["inertia/mass-slugs"] * SLUG_KG,
        "jxx": fdm["inertia/ixx-slugs_ft2"] * SLUGFT2_KGM2,
        "jyy": fdm["inertia/iyy-slugs_ft2"] * SLUGFT2_KGM2,
        "jzz": fdm["inertia/izz-slugs_ft2"] * SLUGFT2_KGM2,
        # the inertia tensor element J(1,3) = -J_xz (FGMassBalance::GetIxz)
        "jxz": -fdm["inertia/ixz-slugs_ft2"] * SLUGFT2_KGM2,
        "g": fdm["accelerations/gravity-ft_sec2"] * FT_M,
        "u": fdm["velocities/u-fps"] * FT_M, "w": fdm["velocities/w-fps"] * FT_M,
        "theta": fdm["attitude/theta-rad"],
    }
    i = 0
    for k in range(n):
        fdm.run()
        if (k + 1) % every == 0:
            i += 1
            sample(i)
    out = {"t": rows[: i + 1, 0]}
    for j, key in enumerate(nodes):
        out[key] = rows[: i + 1, j + 1]
    out["psi"] = (out["psi"] + math.pi) % (2.0 * math.pi) - math.pi
    out["check"] = check
    return out


def differences(ours: dict[str, np.ndarray], theirs: dict[str, np.ndarray]) -> dict[str, dict]:
    """Per channel: the largest |ours - theirs| [SI], the channel's largest excursion from its
    start value in our run, and their ratio ``rel`` (what the tolerance bounds). A JSBSim run
    that diverged (a non-finite sample) has ``rel`` = inf and ``diverged_s`` its first time."""
    assert np.array_equal(ours["t"].shape, theirs["t"].shape)
    assert np.allclose(ours["t"], theirs["t"], rtol=0.0, atol=1e-9)
    bad = ~np.all(np.isfinite(np.array([theirs[key] for key in CHANNELS])), axis=0)
    diverged_s = float(theirs["t"][np.argmax(bad)]) if bad.any() else None
    out = {}
    for key in CHANNELS:
        a, b = ours[key], theirs[key]
        scale = float(np.max(np.abs(a - a[0])))
        diff = math.inf if diverged_s is not None else float(np.max(np.abs(a - b)))
        out[key] = {"abs": diff, "scale": scale, "rel": diff / scale, "diverged_s": diverged_s}
    return out


def worst(diffs: dict[str, dict]) -> tuple[str, float]:
    """The channel with the largest relative difference, and that difference."""
    key = max(diffs, key=lambda k: diffs[k]["rel"])
    return key, diffs[key]["rel"]
