"""A preset or a sized design as a JSBSim aircraft folder (``python -m simulation export``).

The folder JSBSim loads as it is (``<name>/<name>.xml``, with a README.md saying what is and
is not modelled, and ``flat_planet.xml``, the project's flat, non-rotating world):

* ``<metrics>``: wing area, span and chord of the :class:`~simulation.plant.airframe.Airframe`;
  the aerodynamic reference point, the eye point and the visual reference point at the centre
  of mass (the project's moments are about the centre of mass);
* ``<mass_balance>``: the mass and the inertias of the
  :class:`~simulation.plant.params.AircraftParams` (a sized design's: the presets' recipe at
  its size), ``J_xz`` in the project's sign (``negated_crossproduct_inertia="false"``);
* ``<flight_control>``: JSBSim's normalised commands (``fcs/elevator-cmd-norm`` plus
  ``fcs/pitch-trim-cmd-norm``, and so on) scaled to the airframe's deflection limits, through
  actuators with its rate limits, to ``fcs/*-pos-rad``; the thrust (below); the air density;
* ``<aerodynamics>``: :mod:`simulation.plant.airframe` term by term as JSBSim functions of
  the same coefficients (lift, drag with its parabolic polar and the stall blend into the
  flat plate, side force, roll, pitch and yaw), lift and drag in JSBSim's stability frame,
  which rotates them by alpha into body axes as the project does;
* ``<external_reactions>``: the propellers as one thrust along body x through the centre of
  mass, ``min(throttle x peak thrust, the Eq. (20.7) power limit)`` at the axial airspeed,
  as :func:`simulation.plant.aircraft.thrust_limit` (closed form: Cardano on the
  momentum-theory cubic, where the project bisects);
* ``<ground_reactions>``: the slide's cradle as three contact points that hold the aircraft
  at the cradle's height and pitch on level ground (static: the slide's motion is the ground
  station's, not JSBSim's).

Units. JSBSim works in slug, ft, s and lbf; its XML unit conversions are rounded
(``SLUG*FT2 -> KG*M2`` is 9e-5 off), so every number is written already in JSBSim's units with
exact factors, the mass as the weight ``m [slug] * 32.174049`` that JSBSim divides by its own
``slugtolb``.

Air. The property ``awe/air-density-kg_m3`` (declared 0) picks the density of the
aerodynamics and the propeller: 0 is JSBSim's atmosphere, a positive value a constant density
(the project's air: :attr:`ExportedAircraft.air_density_kg_m3`). The flat planet is a sphere
of radius 1e9 m without rotation whose gravity is the project's at sea level; loaded with
``FGFDMExec.load_planet`` it is the project's inertial frame (over a 10 s flight the local
vertical turns by ~1e-7 rad). tests/simulation/test_jsbsim.py flies the export against the
project's free flight with both.
"""

from __future__ import annotations

import dataclasses
import io
import math
import re
import zipfile
from dataclasses import dataclass
from pathlib import Path

from simulation.errors import SimulationParameterError
from simulation.plant.airframe import FOAM_168, Airframe
from simulation.plant.params import PlantParams

__all__ = ["ExportedAircraft", "preset_export", "design_export", "plant_export",
           "aircraft_xml", "flat_planet_xml", "readme_text", "folder_files", "write_folder",
           "zip_bytes", "check_model_name", "FT_M", "SLUG_KG", "LBF_N", "SLUGFT2_KGM2",
           "SLUGFT3_KGM3", "JSB_SLUGTOLB", "PLANET_RADIUS_M", "DENSITY_PROPERTY"]

# ---- exact unit factors (JSBSim: slug, ft, s, lbf) ---------------------------------------------
FT_M = 0.3048  #: m per ft (exact)
IN_M = 0.0254  #: m per inch (exact)
LB_KG = 0.45359237  #: kg per lb (exact)
G0 = 9.80665  #: standard gravity, defines the lbf [m/s^2]
SLUG_KG = LB_KG * G0 / FT_M  #: kg per slug (1 slug = 1 lbf s^2 / ft)
LBF_N = SLUG_KG * FT_M  #: N per lbf
SLUGFT2_KGM2 = SLUG_KG * FT_M**2  #: kg m^2 per slug ft^2
SLUGFT3_KGM3 = SLUG_KG / FT_M**3  #: kg/m^3 per slug/ft^3
JSB_SLUGTOLB = 32.174049  #: FGJSBBase::slugtolb: JSBSim's mass is emptywt [lb] / this

#: radius of the flat planet [m]
PLANET_RADIUS_M = 1.0e9
#: the property that picks the air density [kg/m^3]: 0 JSBSim's atmosphere, > 0 constant
DENSITY_PROPERTY = "awe/air-density-kg_m3"
#: the natural frequency of the aircraft on the cradle's springs [rad/s]: low enough for
#: JSBSim's default 120 Hz step (omega dt = 0.17), which sets the static compression g / omega^2
_CRADLE_FREQUENCY_RAD_S = 20.0
#: the cradle's supports: half their spacing along x and across y, shares of the span [-]
_CRADLE_HALF_LENGTH, _CRADLE_HALF_WIDTH = 0.15, 0.05
#: damping ratio of the cradle's supports [-]
_CRADLE_DAMPING = 0.7


@dataclass(frozen=True)
class ExportedAircraft:
    """What the export writes: the aircraft, its airframe, its air and its slide's cradle."""

    #: the model's name: the folder's and the aircraft file's (letters, digits, ``_ - .``)
    name: str
    #: one line: which aircraft this is
    title: str
    #: the plant: aircraft (mass, inertias, propulsion), ground station (the cradle), air
    plant: PlantParams
    #: the aerodynamic model
    airframe: Airframe
    #: the lines of the README's "Where the numbers come from"
    source: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        check_model_name(self.name)

    @property
    def air_density_kg_m3(self) -> float:
        """The project's constant air density [kg/m^3]."""
        return self.plant.environment.air_density_kg_m3

    @property
    def gravity_m_s2(self) -> float:
        """The project's gravity [m/s^2]."""
        return self.plant.environment.gravity_m_s2

    def renamed(self, name: str) -> ExportedAircraft:
        """The same aircraft under the model name ``name``."""
        return dataclasses.replace(self, name=name)


def check_model_name(name: str) -> str:
    """``name`` if it can name a JSBSim model folder and file, else a one-line error."""
    if not (isinstance(name, str) and re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}", name)):
        raise SimulationParameterError(
            "model name", name, "1-64 letters, digits, '_', '-' or '.', starting with a letter "
            "or digit (JSBSim loads <name>/<name>.xml)")
    return name


def plant_export(plant: PlantParams, airframe: Airframe, name: str, title: str,
                 source: tuple[str, ...] = ()) -> ExportedAircraft:
    """Any plant and airframe (a custom aircraft too) as an export."""
    return ExportedAircraft(name, title, plant, airframe, tuple(source))


def preset_export(name: str, ground_station: str = "table-20.2") -> ExportedAircraft:
    """The preset ``name`` of Table 20.2 (``heavy`` or ``light``) on ``FOAM_168``."""
    from simulation.plant.presets import plant_preset

    plant = plant_preset(name, ground_station)
    ac = plant.aircraft
    return plant_export(
        plant, FOAM_168, f"awe_ltol_{name}",
        f"the {name} preset of Table 20.2 ({ac.mass_kg:g} kg, {FOAM_168.span_m:g} m span)",
        (f"Table 20.2 of Fagiano et al. (2018), chapter 20: mass {ac.mass_kg:g} kg, peak "
         f"propeller power {ac.propeller_power_W:g} W, peak thrust {ac.peak_thrust_N:g} N; "
         f"the {ground_station} ground station's cradle",
         f"inertias: {ac.inertia_source}",
         "aerodynamics: simulation/plant/airframe.py, FOAM_168 (the 1.68 m foam airframe)"))


def design_export(sized) -> ExportedAircraft:
    """A sized design (:class:`~simulation.plant.scaling.SizedDesign`, from
    :func:`~simulation.plant.scaling.plant_for_design`) as an export."""
    d, ac, af = sized.design, sized.plant.aircraft, sized.airframe
    span = f"{d.wingspan_m:g}".replace(".", "p")
    return plant_export(
        sized.plant, af, f"awe_ltol_design_{span}m",
        f"a sized design: {d.wingspan_m:g} m span, aspect ratio {d.aspect_ratio:g}, "
        f"{ac.mass_kg:.4g} kg",
        (f"the sizing (Eqs. 20.1-20.8): span {d.wingspan_m:g} m, aspect ratio "
         f"{d.aspect_ratio:g}, wing loading {d.wing_loading_kg_m2:g} kg/m^2, C_L "
         f"{d.lift_coefficient:g}, mass m + dm = {ac.mass_kg:.4g} kg",
         "made a plant by simulation/plant/scaling.py (plant_for_design; docs/simulation.md, "
         "'Sized designs')",
         f"inertias: {ac.inertia_source}",
         f"propulsion: {ac.propeller_count} propellers of {ac.propeller_diameter_m:.3g} m, "
         f"peak thrust {ac.peak_thrust_N:.4g} N, peak power {ac.propeller_power_W:.4g} W"))


# ---- XML pieces --------------------------------------------------------------------------------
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


def _fn(name: str, body: str, description: str = "") -> str:
    desc = f"<description>{description}</description>" if description else ""
    return f'  <function name="{name}">{desc}{body}</function>\n'


def _linear(terms: list[tuple[float, str]], constant: float | None = None) -> str:
    parts = [_v(constant)] if constant is not None else []
    parts += [_prod(_v(k), _p(prop)) for k, prop in terms]
    return _sum(*parts) if len(parts) > 1 else parts[0]


def _xyz(x: float, y: float, z: float) -> str:
    """A location in JSBSim's structural frame (x aft, y right, z up) from metres."""
    return f"<x>{_n(x / IN_M)}</x><y>{_n(y / IN_M)}</y><z>{_n(z / IN_M)}</z>"


A = "aero/awe/"
F = "fcs/awe/"
#: the surfaces: (project name, JSBSim command, trim command, position property)
SURFACES = (
    ("aileron", "fcs/aileron-cmd-norm", "fcs/roll-trim-cmd-norm", "fcs/left-aileron-pos-rad"),
    ("elevator", "fcs/elevator-cmd-norm", "fcs/pitch-trim-cmd-norm", "fcs/elevator-pos-rad"),
    ("rudder", "fcs/rudder-cmd-norm", "fcs/yaw-trim-cmd-norm", "fcs/rudder-pos-rad"),
)
FLAPS = ("flaps", "fcs/flap-cmd-norm", None, "fcs/flap-pos-rad")
THROTTLE = "fcs/throttle-cmd-norm"
THRUST = F + "thrust-lbs"


def _flight_control(model: ExportedAircraft) -> str:
    """Commands to surfaces (limits, rate limits), the air density, the thrust."""
    a, ac = model.airframe, model.plant.aircraft
    limits = {"aileron": (a.aileron_max_rad, a.aileron_rate_max_rad_s),
              "elevator": (a.elevator_max_rad, a.elevator_rate_max_rad_s),
              "rudder": (a.rudder_max_rad, a.rudder_rate_max_rad_s)}
    out = [f'<flight_control name="{model.name}">',
           f'  <property value="0.0">{DENSITY_PROPERTY}</property>',
           f'  <property value="0.0">{THROTTLE}</property>']
    for surface, cmd, trim, pos in SURFACES:
        lim, rate = limits[surface]
        out += [f'  <channel name="{surface}">',
                f'    <summer name="{F}{surface}-cmd-sum"><input>{cmd}</input>'
                f'<input>{trim}</input><clipto><min>-1</min><max>1</max></clipto></summer>',
                f'    <pure_gain name="{F}{surface}-cmd-rad"><input>{F}{surface}-cmd-sum'
                f'</input><gain>{_n(lim)}</gain></pure_gain>',
                f'    <actuator name="{F}{surface}-actuator"><input>{F}{surface}-cmd-rad</input>'
                f'<rate_limit>{_n(rate)}</rate_limit><clipto><min>{_n(-lim)}</min>'
                f'<max>{_n(lim)}</max></clipto><output>{pos}</output></actuator>',
                "  </channel>"]
    span = a.flaps_max_rad - a.flaps_min_rad
    out += ['  <channel name="flaps">',
            f'    <fcs_function name="{F}flaps-cmd-rad"><function>{_sum(_v(a.flaps_min_rad), _prod(_v(span), _op("min", _v(1.0), _op("max", _v(0.0), _p(FLAPS[1])))))}'  # noqa: E501
            '</function></fcs_function>',
            f'    <actuator name="{F}flaps-actuator"><input>{F}flaps-cmd-rad</input>'
            f'<rate_limit>{_n(a.flaps_rate_max_rad_s)}</rate_limit><clipto>'
            f'<min>{_n(a.flaps_min_rad)}</min><max>{_n(a.flaps_max_rad)}</max></clipto>'
            f'<output>{FLAPS[3]}</output></actuator>',
            "  </channel>"]
    # the density [slug/ft^3]: constant when DENSITY_PROPERTY > 0, else JSBSim's atmosphere
    rho = _op("ifthen", _op("gt", _p(DENSITY_PROPERTY), _v(0.0)),
              _prod(_v(1.0 / SLUGFT3_KGM3), _p(DENSITY_PROPERTY)),
              _p("atmosphere/rho-slugs_ft3"))
    # the thrust limit of Eq. (20.7) at the axial airspeed V >= 0: with w = V + v_i the speed
    # through the discs, eta P = T w and T = 2 rho A (w - V) w, so w^3 - V w^2 - K = 0 with
    # K = eta P / (2 rho A); its one real root w = V/3 + c + V^2 / (9 c) with
    # c = cbrt(V^3/27 + K/2 + sqrt(K V^3/27 + K^2/4)) (Cardano, all terms positive)
    eta_p = ac.propeller_efficiency * ac.propeller_power_W / LBF_N / FT_M  # [lbf ft/s]
    area = ac.propeller_disc_area_m2 / FT_M**2
    vax, k = F + "axial-speed-fps", F + "power-k"
    c = F + "cardano-c"
    out += ['  <channel name="air and thrust">',
            f'    <fcs_function name="{F}rho-slugs_ft3"><function>{rho}</function>'
            '</fcs_function>',
            f'    <fcs_function name="{vax}"><function>'
            f'{_op("max", _v(0.0), _p("velocities/u-aero-fps"))}</function></fcs_function>',
            f'    <fcs_function name="{k}"><function>{_op("quotient", _v(eta_p), _prod(_v(2.0 * area), _p(F + "rho-slugs_ft3")))}'  # noqa: E501
            '</function></fcs_function>',
            f'    <fcs_function name="{c}"><function>{_op("pow", _sum(_prod(_v(1.0 / 27.0), _p(vax), _p(vax), _p(vax)), _prod(_v(0.5), _p(k)), _op("sqrt", _sum(_prod(_v(1.0 / 27.0), _p(k), _p(vax), _p(vax), _p(vax)), _prod(_v(0.25), _p(k), _p(k))))), _v(1.0 / 3.0))}'  # noqa: E501
            '</function></fcs_function>',
            f'    <fcs_function name="{F}disc-speed-fps"><function>{_sum(_prod(_v(1.0 / 3.0), _p(vax)), _p(c), _op("quotient", _prod(_p(vax), _p(vax)), _prod(_v(9.0), _p(c))))}'  # noqa: E501
            '</function></fcs_function>',
            f'    <fcs_function name="{F}thrust-limit-lbs"><function>{_op("min", _v(ac.peak_thrust_N / LBF_N), _op("quotient", _v(eta_p), _p(F + "disc-speed-fps")))}'  # noqa: E501
            '</function></fcs_function>',
            f'    <fcs_function name="{THRUST}"><function>{_op("min", _p(F + "thrust-limit-lbs"), _prod(_v(ac.peak_thrust_N / LBF_N), _op("min", _v(1.0), _op("max", _v(0.0), _p(THROTTLE)))))}'  # noqa: E501
            '</function></fcs_function>',
            "  </channel>",
            "</flight_control>"]
    return "\n".join(out) + "\n"


def _aerodynamics(model: ExportedAircraft) -> str:
    """:mod:`simulation.plant.airframe` as JSBSim functions."""
    a = model.airframe
    s_ft2, b_ft, c_ft = a.area_m2 / FT_M**2, a.span_m / FT_M, a.chord_m / FT_M
    alpha, beta, vt = "aero/alpha-rad", "aero/beta-rad", "velocities/vt-fps"
    pos = {s[0]: s[3] for s in (*SURFACES, FLAPS)}
    pre = ""
    for surface in ("aileron", "elevator", "rudder", "flaps"):
        pre += _fn(A + "abs-" + surface, _op("abs", _p(pos[surface])))
    pre += _fn(A + "qbar-psf", _prod(_v(0.5), _p(F + "rho-slugs_ft3"), _p(vt), _p(vt)),
               "dynamic pressure rho V^2 / 2 at the density of " + DENSITY_PROPERTY)
    # the rates non-dimensional (not aero/bi2vel and ci2vel: FGAerodynamics updates them after
    # its pre-functions)
    for rate, length in (("p", b_ft), ("q", c_ft), ("r", b_ft)):
        pre += _fn(f"{A}{rate}n", _op("quotient", _prod(
            _v(0.5 * length), _p(f"velocities/{rate}-rad_sec")), _op("max", _v(1e-6), _p(vt))))
    # stall blend sigma = (1 + e1 + e2) / ((1 + e1)(1 + e2))
    m, a0 = a.stall_rate, a.stall_alpha0_rad
    pre += _fn(A + "e1", _op("exp", _op("min", _v(300.0), _prod(
        _v(-m), _op("difference", _p(alpha), _v(a0))))))
    pre += _fn(A + "e2", _op("exp", _op("min", _v(300.0), _prod(
        _v(m), _sum(_p(alpha), _v(a0))))))
    pre += _fn(A + "sigma", _op("quotient", _sum(_v(1.0), _p(A + "e1"), _p(A + "e2")), _prod(
        _sum(_v(1.0), _p(A + "e1")), _sum(_v(1.0), _p(A + "e2")))),
        "stall blend: 0 attached, 1 stalled")
    pre += _fn(A + "one-minus-sigma", _op("difference", _v(1.0), _p(A + "sigma")))
    sin_a = _op("sin", _p(alpha))
    fl, ail, ele, rud = pos["flaps"], pos["aileron"], pos["elevator"], pos["rudder"]
    pre += _fn(A + "cl-lin", _linear([(a.CL_alpha, alpha), (a.CL_flap, fl)], a.CL0))
    pre += _fn(A + "CL", _sum(
        _prod(_p(A + "one-minus-sigma"), _p(A + "cl-lin")),
        _prod(_p(A + "sigma"), _v(2.0), _op("sign", _p(alpha)), sin_a, sin_a,
              _op("cos", _p(alpha))),
        _prod(_v(a.CL_de), _p(ele)),
        _prod(_v(a.CL_q), _p(A + "qn")),
    ), "lift coefficient")
    pre += _fn(A + "CD", _sum(
        _prod(_p(A + "one-minus-sigma"), _sum(
            _v(a.CD0), _prod(_v(a.induced_drag_factor), _p(A + "cl-lin"), _p(A + "cl-lin")))),
        _prod(_p(A + "sigma"), _sum(_v(a.CD0), _prod(_v(2.0), sin_a, sin_a))),
        _linear([(a.CD_flap, A + "abs-flaps"), (a.CD_q, A + "qn"),
                 (a.CD_da, A + "abs-aileron"), (a.CD_de, A + "abs-elevator"),
                 (a.CD_dr, A + "abs-rudder")]),
    ), "drag coefficient")
    pre += _fn(A + "CY", _linear([
        (a.CY_beta, beta), (a.CY_p, A + "pn"), (a.CY_r, A + "rn"),
        (a.CY_da, ail), (a.CY_dr, rud)]), "side force coefficient")
    pre += _fn(A + "Cl", _linear([
        (a.Cl_beta, beta), (a.Cl_p, A + "pn"), (a.Cl_r, A + "rn"),
        (a.Cl_da, ail), (a.Cl_dr, rud)]), "rolling moment coefficient")
    pre += _fn(A + "Cm", _linear([
        (a.Cm_alpha, alpha), (a.Cm_q, A + "qn"), (a.Cm_de, ele), (a.Cm_flap, fl)], a.Cm0),
        "pitching moment coefficient")
    pre += _fn(A + "Cn", _linear([
        (a.Cn_beta, beta), (a.Cn_p, A + "pn"), (a.Cn_r, A + "rn"),
        (a.Cn_da, ail), (a.Cn_dr, rud)]), "yawing moment coefficient")

    def axis(name: str, frame: str, coef: str, length_ft: float | None) -> str:
        k = s_ft2 if length_ft is None else s_ft2 * length_ft
        body = _prod(_p(A + "qbar-psf"), _v(k), _p(A + coef))
        return (f'<axis name="{name}" frame="{frame}">\n'
                + _fn(f"{A}{name.lower()}-{coef}", body) + "</axis>\n")

    # the stability frame: X holds the drag, Z the lift (both positive; JSBSim negates them and
    # rotates them by alpha into body axes), Y the side force; moments about body axes
    axes = (axis("X", "STABILITY", "CD", None) + axis("Y", "STABILITY", "CY", None)
            + axis("Z", "STABILITY", "CL", None) + axis("ROLL", "BODY", "Cl", b_ft)
            + axis("PITCH", "BODY", "Cm", c_ft) + axis("YAW", "BODY", "Cn", b_ft))
    return f"<aerodynamics>\n{pre}{axes}</aerodynamics>\n"


def _cradle(model: ExportedAircraft) -> str:
    """The slide's cradle: three supports (one ahead of the centre of mass, two behind) whose
    tips lie on level ground when the aircraft sits at the cradle's height and pitch; springs
    for the natural frequency ``_CRADLE_FREQUENCY_RAD_S`` under their share of the weight (about
    1/2 ahead, 1/4 each behind), placed lower by their static compression ``g / omega^2``."""
    a, gs = model.airframe, model.plant.ground_station
    h, pitch = gs.cg_height_on_slide_m, a.slide_pitch_rad
    weight = model.plant.aircraft.mass_kg * model.gravity_m_s2
    dx, dy = _CRADLE_HALF_LENGTH * a.span_m, _CRADLE_HALF_WIDTH * a.span_m
    sink = model.gravity_m_s2 / _CRADLE_FREQUENCY_RAD_S**2
    supports = (("cradle front", dx, 0.0), ("cradle rear left", -dx, -dy),
                ("cradle rear right", -dx, dy))
    # below the centre of mass in body axes, so that the tip is ``sink`` under level ground
    below = [(h + x_fwd * math.sin(pitch) + sink) / math.cos(pitch) for _, x_fwd, _ in supports]
    # the loads that hold the weight without a pitching moment about the centre of mass, from
    # the tips' horizontal distances ahead of it
    ahead = [x_fwd * math.cos(pitch) + z * math.sin(pitch)
             for (_, x_fwd, _), z in zip(supports, below, strict=True)]
    front = weight * -ahead[1] / (ahead[0] - ahead[1])
    loads = (front, 0.5 * (weight - front), 0.5 * (weight - front))
    out = ["<ground_reactions>"]
    for (name, x_fwd, y), z, load in zip(supports, below, loads, strict=True):
        k = load / sink  # [N/m]
        mass = load / model.gravity_m_s2
        c = 2.0 * _CRADLE_DAMPING * math.sqrt(k * mass)  # [N s/m]
        lbs_ft = LBF_N / FT_M
        out.append(
            f'  <contact type="BOGEY" name="{name}"><location unit="IN">'
            f"{_xyz(-x_fwd, y, -z)}</location>"
            "<static_friction>0.8</static_friction><dynamic_friction>0.5</dynamic_friction>"
            "<rolling_friction>0.0</rolling_friction>"
            f'<spring_coeff unit="LBS/FT">{_n(k / lbs_ft)}</spring_coeff>'
            f'<damping_coeff unit="LBS/FT/SEC">{_n(c / lbs_ft)}</damping_coeff>'
            '<max_steer unit="DEG">0</max_steer><brake_group>NONE</brake_group>'
            "<retractable>0</retractable></contact>")
    out.append("</ground_reactions>")
    return "\n".join(out) + "\n"


def aircraft_xml(model: ExportedAircraft) -> str:
    """The JSBSim aircraft file ``<name>.xml`` of ``model``."""
    a, ac = model.airframe, model.plant.aircraft
    zero = _xyz(0.0, 0.0, 0.0)
    return f"""<?xml version="1.0"?>
<fdm_config name="{model.name}" version="2.0" release="BETA">
<fileheader>
  <author>awe-ltol (python -m simulation export)</author>
  <description>{_escape(model.title)}; README.md says what is and is not modelled</description>
</fileheader>
<metrics>
  <wingarea unit="FT2">{_n(a.area_m2 / FT_M**2)}</wingarea>
  <wingspan unit="FT">{_n(a.span_m / FT_M)}</wingspan>
  <chord unit="FT">{_n(a.chord_m / FT_M)}</chord>
  <location name="AERORP" unit="IN">{zero}</location>
  <location name="EYEPOINT" unit="IN">{zero}</location>
  <location name="VRP" unit="IN">{zero}</location>
</metrics>
<mass_balance negated_crossproduct_inertia="false">
  <ixx unit="SLUG*FT2">{_n(ac.inertia_xx_kgm2 / SLUGFT2_KGM2)}</ixx>
  <iyy unit="SLUG*FT2">{_n(ac.inertia_yy_kgm2 / SLUGFT2_KGM2)}</iyy>
  <izz unit="SLUG*FT2">{_n(ac.inertia_zz_kgm2 / SLUGFT2_KGM2)}</izz>
  <ixy unit="SLUG*FT2">0.0</ixy>
  <ixz unit="SLUG*FT2">{_n(ac.inertia_xz_kgm2 / SLUGFT2_KGM2)}</ixz>
  <iyz unit="SLUG*FT2">0.0</iyz>
  <emptywt unit="LBS">{_n(ac.mass_kg / SLUG_KG * JSB_SLUGTOLB)}</emptywt>
  <location name="CG" unit="IN">{zero}</location>
</mass_balance>
{_cradle(model)}<external_reactions>
  <force name="thrust" frame="BODY">
    <function>{_p(THRUST)}</function>
    <location unit="IN">{zero}</location>
    <direction><x>1</x><y>0</y><z>0</z></direction>
  </force>
</external_reactions>
{_flight_control(model)}{_aerodynamics(model)}</fdm_config>
"""


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def flat_planet_xml(gravity_m_s2: float, altitude_m: float = 0.0) -> str:
    """A flat, non-rotating planet for ``FGFDMExec.load_planet``: a sphere of radius
    :data:`PLANET_RADIUS_M` with the gravity ``gravity_m_s2`` at ``altitude_m`` above its sea
    level (it falls by 2e-7 per 100 m)."""
    r0_ft = (PLANET_RADIUS_M + altitude_m) / FT_M
    gm = gravity_m_s2 / FT_M * r0_ft**2
    radius = _n(PLANET_RADIUS_M / FT_M)
    return f"""<?xml version="1.0"?>
<planet name="flat">
  <equatorial_radius unit="FT">{radius}</equatorial_radius>
  <polar_radius unit="FT">{radius}</polar_radius>
  <rotation_rate unit="RAD/SEC">0.0</rotation_rate>
  <GM unit="FT3/SEC2">{_n(gm)}</GM>
  <J2>0.0</J2>
</planet>
"""


def readme_text(model: ExportedAircraft) -> str:
    """The folder's README.md: what the aircraft is, what is and is not modelled, how to fly
    it."""
    a, ac, gs = model.airframe, model.plant.aircraft, model.plant.ground_station
    deg = math.degrees
    src = "\n".join(f"- {line}" for line in model.source) or "- (not stated)"
    return f"""# {model.name}: {model.title}

A JSBSim aircraft written by awe-ltol (`python -m simulation export`), the linear take-off and
landing tool for rigid-wing airborne-wind-energy aircraft. Load it as it is:

```python
import jsbsim
fdm = jsbsim.FGFDMExec(None)
fdm.set_aircraft_path("PARENT")      # the folder that holds {model.name}/
fdm.set_dt(1 / 120)                  # before load_model: the actuators take their step then
fdm.load_model("{model.name}")
```

(the JSBSim program: `--aircraft={model.name}` with this folder under `ROOT/aircraft/`,
and an initialisation file of yours).

## Where the numbers come from

{src}

## What is modelled

- **metrics**: wing area {a.area_m2:.4g} m^2, span {a.span_m:.4g} m, chord {a.chord_m:.4g} m;
  the aerodynamic reference point at the centre of mass.
- **mass_balance**: mass {ac.mass_kg:.4g} kg; J_xx {ac.inertia_xx_kgm2:.4g}, J_yy
  {ac.inertia_yy_kgm2:.4g}, J_zz {ac.inertia_zz_kgm2:.4g}, J_xz {ac.inertia_xz_kgm2:.4g} kg m^2
  about the centre of mass.
- **aerodynamics**: the project's airframe model term by term (simulation/plant/airframe.py):
  lift, side force and moments linear in alpha, beta, the non-dimensional rates and the
  surfaces; the parabolic drag polar; the sigmoid stall blend into flat-plate lift and drag
  (Beard & McLain ch. 4).
- **flight_control**: `fcs/aileron-cmd-norm`, `fcs/elevator-cmd-norm`, `fcs/rudder-cmd-norm`
  (plus their `fcs/*-trim-cmd-norm`) in [-1, 1] times the limits
  +/-{deg(a.aileron_max_rad):.3g}, +/-{deg(a.elevator_max_rad):.3g},
  +/-{deg(a.rudder_max_rad):.3g} deg; `fcs/flap-cmd-norm` in [0, 1] to
  {deg(a.flaps_min_rad):.3g}-{deg(a.flaps_max_rad):.3g} deg; actuators at the rate limits
  {a.aileron_rate_max_rad_s:.3g}, {a.elevator_rate_max_rad_s:.3g},
  {a.rudder_rate_max_rad_s:.3g} and {a.flaps_rate_max_rad_s:.3g} rad/s.
- **external_reactions**: the {ac.propeller_count} propeller(s) of
  {ac.propeller_diameter_m:.3g} m as one thrust along body x through the centre of mass
  (`{THRUST}`): `{THROTTLE}` in [0, 1] times the peak thrust {ac.peak_thrust_N:.4g} N, at
  most what the peak power {ac.propeller_power_W:.4g} W gives by momentum theory, Eq. (20.7),
  efficiency {ac.propeller_efficiency:g}, at the axial airspeed.
- **ground_reactions**: the slide's cradle as three contact points that hold the aircraft at
  the cradle's height, {gs.cg_height_on_slide_m:.3g} m of the centre of mass above the rails'
  top, and its pitch, {deg(a.slide_pitch_rad):.3g} deg, on level ground; no rolling friction.

Signs are the project's (Beard & McLain), which are JSBSim's: positive aileron rolls right wing
down, positive elevator is trailing edge down (nose down), positive rudder is trailing edge left
(nose left), flaps positive down.

Air: `{DENSITY_PROPERTY}` = 0 (as written) uses JSBSim's atmosphere; set it to
{model.air_density_kg_m3:g} for the project's constant-density air. `flat_planet.xml` is the
project's world (flat, non-rotating, g = {model.gravity_m_s2:g} m/s^2):
`fdm.load_planet("{model.name}/flat_planet.xml", True)` before `load_model`.

## What is not modelled

- **The tether**: its tension, its drag and weight lumped at the aircraft, the winch that pays it
  out and reels it in. A JSBSim flight is the free aircraft.
- **The slide and the ground station**: the slide's motor and its drive line, the rails'
  viscous friction, the cradle's latch, the winch, the catch at touch-down. The cradle's
  contact points are static ground: the aircraft does not ride a moving slide; pushed along
  the ground by its propellers alone it is not the project's take-off (the slide's motor
  accelerates it to lift-off there).
- **The flight controllers**: the LQR, the way-point guidance, the phase machine of take-off,
  pattern and landing. JSBSim receives the surfaces and the throttle.
- **Propeller details**: torque, slipstream, gyroscopic moments, the propellers' positions (the
  project applies the thrust through the centre of mass), the motors and the battery.
- **Contacts other than the cradle**: no wing-tip, tail or fuselage contact points (the
  project ends a flight at ground contact away from the slide).
- **The project's wind models** (uniform samples, Dryden): use JSBSim's winds instead.

## Agreement

tests/simulation/test_jsbsim.py flies exports like this one in JSBSim against the project's
free flight (from the same level trim, the same elevator, aileron and rudder doublets, 10 s) with
the constant density and the flat planet: every compared state (attitude, body rates,
airspeed, alpha, beta, altitude) agrees to 1e-4 of its excursion.
"""


def folder_files(model: ExportedAircraft) -> dict[str, str]:
    """The folder's files by name: the aircraft, the README, the flat planet."""
    return {f"{model.name}.xml": aircraft_xml(model), "README.md": readme_text(model),
            "flat_planet.xml": flat_planet_xml(model.gravity_m_s2)}


def write_folder(model: ExportedAircraft, directory: str | Path) -> Path:
    """Write the folder ``directory`` (created if needed; its name becomes the model's name);
    returns the aircraft file's path."""
    directory = Path(directory)
    model = model.renamed(check_model_name(directory.resolve().name))
    directory.mkdir(parents=True, exist_ok=True)
    for name, text in folder_files(model).items():
        (directory / name).write_text(text)
    return directory / f"{model.name}.xml"


def zip_bytes(model: ExportedAircraft) -> bytes:
    """The folder as a zip (``<name>/...``), for a download."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        for name, text in folder_files(model).items():
            zf.writestr(f"{model.name}/{name}", text)
    return buf.getvalue()
