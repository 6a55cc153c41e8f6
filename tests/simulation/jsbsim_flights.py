"""The free aircraft flown twice, in the project's plant and in JSBSim (for test_jsbsim.py).

The project's side integrates the pure right-hand side :func:`simulation.plant.hybrid.rhs_into`
in ``MODE_FREE`` with a fixed-step RK4; the tether is made irrelevant (no density, no drag, a
million metres of slack: zero tension and zero lumped loads). The JSBSim side is the product's
export (:mod:`simulation.export_jsbsim`, the folder ``python -m simulation export`` writes),
loaded as it is; everything else (rigid-body equations, Euler angles from the quaternion, air
data, the stability-to-body rotation of lift and drag, units) is JSBSim's own. Set for the
comparison, through the export's own switches:

* the export's flat, non-rotating planet (:func:`~simulation.export_jsbsim.flat_planet_xml`,
  loaded with ``load_planet``), its gravity the project's at the start altitude;
* the project's constant air density (``awe/air-density-kg_m3``; JSBSim's standard atmosphere
  changes the density by ~1e-4 per metre of altitude);
* the thrust: the trim thrust as ``fcs/throttle-cmd-norm`` (a share of the peak thrust, below
  the power limit at the trim speed), the elevator's trim as ``fcs/pitch-trim-cmd-norm``;
* the inputs: smooth doublets set on ``fcs/*-cmd-norm`` before each JSBSim step at the time
  that step computes its derivatives (JSBSim increments its clock first), the same functions
  of time as :func:`surface_doublets` on the project's side. The edges are half-cosine ramps
  of 0.1 s, not steps: JSBSim's integrators are explicit multistep (Adams-Bashforth), which
  turn a step in the right-hand side into an O(dt) error (a few 1e-3 of the pitch rate at
  dt = 1 ms), far above what the comparison must resolve; the actuators' rate limits are
  never reached (their fastest rate is 0.82 rad/s);
* the integrators: Adams-Bashforth 4 for all four of JSBSim's state integrations.

Centre of mass, aerodynamic reference point and the thrust's point of application coincide.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from simulation import export_jsbsim as ex
from simulation.export_jsbsim import FT_M, SLUG_KG, SLUGFT2_KGM2
from simulation.plant import hybrid as hy
from simulation.plant.airframe import airframe_coefficients, longitudinal_trim
from simulation.plant.params import PlantParams, TetherParams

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
    """One exported aircraft and its trim speed: what both models fly."""

    name: str
    model: ex.ExportedAircraft
    #: trim airspeed [m/s], flaps [rad]
    speed_ms: float
    flaps_rad: float = 0.0
    #: start altitude [m]
    altitude_m: float = 100.0

    @property
    def aircraft(self):
        return self.model.plant.aircraft

    @property
    def airframe(self):
        return self.model.airframe

    @property
    def rho(self) -> float:
        return self.model.air_density_kg_m3

    @property
    def g(self) -> float:
        return self.model.gravity_m_s2

    def trim(self):
        return longitudinal_trim(
            self.airframe, self.aircraft.mass_kg, self.speed_ms, self.rho, self.g, self.flaps_rad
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
def project_plant(case: FlightCase) -> tuple[np.ndarray, np.ndarray]:
    """Packed plant and coefficient arrays: the case's aircraft and air, a tether without
    weight or drag and slack by 1e6 m (zero tension throughout)."""
    params = PlantParams(
        aircraft=case.aircraft,
        tether=TetherParams(density_kg_m3=0.0, drag_coefficient=0.0),
        environment=case.model.plant.environment,
    )
    packed = hy.pack_plant(params, initial_slack_m=1.0e6, slide_pitch_rad=0.0)
    return packed, airframe_coefficients(case.airframe)


def fly_project(case: FlightCase, duration_s: float, dt: float,
                every: int = 1) -> dict[str, np.ndarray]:
    """The free flight in the project's model: fixed-step RK4 on ``hybrid.rhs_into``."""
    p, coeffs = project_plant(case)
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


# ---- the JSBSim flight ------------------------------------------------------------------------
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


def with_rate_lengths(xml: str, span_m: float, chord_m: float) -> str:
    """``xml`` (an exported aircraft file) with the rates made non-dimensional by other
    lengths, ``p span / (2 V)``, ``q chord / (2 V)`` (a model broken on purpose)."""
    lengths = {"p": span_m, "q": chord_m, "r": span_m}

    def sub(m: re.Match) -> str:
        return m.group(1) + repr(0.5 * lengths[m.group(2)] / FT_M)

    out, n = re.subn(r'(<function name="aero/awe/([pqr])n"><quotient><product><value>)[^<]+',
                     sub, xml)
    assert n == 3, n
    return out


def load_export(model: ex.ExportedAircraft, root: Path, dt: float, xml_edit=None,
                altitude_m=0.0):
    """JSBSim with the export of ``model`` loaded as it is from ``root``, on the export's flat
    planet with the gravity at ``altitude_m``, stepping ``dt`` (set before loading: JSBSim's
    actuators take their step at load); ``xml_edit``: a change of the aircraft file."""
    import jsbsim

    path = ex.write_folder(model, root / model.name)
    if xml_edit is not None:
        path.write_text(xml_edit(path.read_text()))
    planet = root / "planet.xml"
    planet.write_text(ex.flat_planet_xml(model.gravity_m_s2, altitude_m))
    jsbsim.FGJSBBase().debug_lvl = 0
    fdm = jsbsim.FGFDMExec(None)
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(str(root))
    fdm.load_planet(str(planet), False)
    fdm.set_dt(dt)
    if not fdm.load_model(model.name):
        raise RuntimeError(f"JSBSim could not load {path}")
    return fdm


def fly_jsbsim(case: FlightCase, root: Path, duration_s: float, dt: float, every: int = 1,
               model: ex.ExportedAircraft | None = None, xml_edit=None) -> dict[str, np.ndarray]:
    """The free flight in JSBSim of the export of ``model`` (default: the case's; another one
    or ``xml_edit`` break it on purpose), from the case's trim."""
    trim = case.trim()
    model = case.model if model is None else model
    fdm = load_export(model, root, dt, xml_edit, case.altitude_m)
    for prop in ("rate/rotational", "rate/translational", "position/rotational",
                 "position/translational"):
        fdm[f"simulation/integrator/{prop}"] = AB4
    a, ac = case.airframe, case.aircraft
    limits = {"aileron": a.aileron_max_rad, "elevator": a.elevator_max_rad,
              "rudder": a.rudder_max_rad}
    fdm[ex.DENSITY_PROPERTY] = case.rho
    fdm[ex.THROTTLE] = trim.thrust_N / ac.peak_thrust_N
    fdm["fcs/pitch-trim-cmd-norm"] = trim.elevator_rad / a.elevator_max_rad
    fdm["fcs/flap-cmd-norm"] = (case.flaps_rad - a.flaps_min_rad) / (a.flaps_max_rad
                                                                   - a.flaps_min_rad)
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
    commands = {s: pm.get_node(cmd) for s, cmd, _trim, _pos in ex.SURFACES}
    tnode = pm.get_node("simulation/sim-time-sec")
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
        "thrust_N": fdm[ex.THRUST] * ex.LBF_N,
        "elevator_rad": fdm["fcs/elevator-pos-rad"], "flaps_rad": fdm["fcs/flap-pos-rad"],
    }
    i = 0
    for k in range(n):
        # JSBSim's step k advances its clock to (k + 1) dt, then computes the inputs' effect
        d = surface_doublets((k + 1) * dt)
        for surface, node in commands.items():
            node.set_double_value(d[surface] / limits[surface])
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
