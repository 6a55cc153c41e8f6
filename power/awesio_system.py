"""A sized design as an awesIO system file (IEA Wind Task 48), where the format can hold it.

This module follows **awesIO 0.1.0** (:data:`power.awesio.AWESIO_VERSION`), the system schema
of ``awegroup/awesIO``: ``src/awesio/schemas/system_schema.yml`` at commit ``2e1be41``
(:data:`SYSTEM_SCHEMA_SOURCE`), draft-07 JSON Schema. As for the wind resource and the power
curves (:mod:`power.awesio`), the checks are this project's own, written from what that schema
requires; the schema file is neither loaded nor needed.

**What the schema requires.** Top level: ``metadata`` (``name``, ``description``, ``note``,
``awesIO_version``, ``schema`` = ``system_schema.yml``, no other key), ``assembly``
(``connectivity matrix``: pairs of joint ids), ``components`` (``kites``, ``tethers``,
``ground_station``, no other key), no other key. A kite: ``name``, ``type`` (``soft_kite_kcu``
or ``fixed_wing_GC``), ``version`` (string or number), ``joints`` (each a mapping with one
string ``id``), ``wing``; optional ``bridle`` and ``control_system``. A ``fixed_wing`` wing's
``structure``: ``projected_surface_area`` [m^2] and ``mass`` [kg] required, ``wing_area``,
``span``, ``aspect_ratio``, ``chord`` >= 0 optional. A tether: ``name``, ``type``
(``non_conductive_tether`` or ``conductive_tether``), ``version``, ``joints``, ``structure``
(``length`` required; ``diameter``, ``density``, ``max_tether_force`` >= 0, ``conductive`` a
boolean, ``material`` a mapping; no other key). The ground station: ``name``, ``type``
(``pumping_ground_gen_station``, ``rotary_ground_gen_station``, ``fly_gen_station``),
``version``, ``joints``, ``structure`` (``mass`` >= 0 required, ``height`` >= 0, no other key),
``drums``, ``generators``, ``gearboxes``, ``storages``, no other key; a drum of a pumping
station: ``type`` = ``electric_winch`` and optional ``name``, ``min_tether_speed``,
``max_tether_speed``, ``max_tether_force``, ``max_winch_acceleration``, ``drum_diameter``,
``drum_width`` (>= 0 but the first), no other key. Units SI (awesIO's conventions).

**What is written** (:func:`system_document`), from one sized row of :func:`sizing.sweep` and
the pumping cycle :func:`power.design.system_for_design` makes of it:

- one kite, ``type: fixed_wing_GC`` (the schema's one fixed-wing kite), its wing ``type:
  fixed_wing`` with ``projected_surface_area`` = ``wing_area`` = the sized area A (a flat wing),
  ``span``, ``aspect_ratio``, ``chord`` and ``mass`` = the mass in flight m + dm (the take-off
  equipment stays on board; all mass lumped in the wing, as awesIO's own fixed-wing example
  does);
- one tether, ``non_conductive_tether``: ``length`` = the cycle's longest tether
  (``CycleGeometry.tether_length_max_m``), ``diameter`` and ``density`` of the tether the
  simulation sizes for the design, ``max_tether_force`` = the cycle's largest working force
  (its breaking load over ``PowerRules.tether_safety_factor``), ``material``: braided UHMWPE,
  the simulation's Young's modulus [Pa] and ``min_breaking_strength``, the breaking load [N]
  (the line's area at ``ScalingRules.tether_strength_Pa``);
- the ground station, ``pumping_ground_gen_station``, with one drum, ``electric_winch``:
  ``max_tether_speed`` = the largest reel-out speed, ``min_tether_speed`` = minus the largest
  reel-in speed (awesIO counts reel-out positive), ``max_tether_force`` as the tether's.

**What the format cannot hold yet** (left out; docs/power.md, "awesIO"):

- the rigid wing's own flight controller: ``control_system.type`` allows only
  ``kite_control_unit`` (a soft kite's steering pod), so no control system is written; and
  ``fixed_wing_GC`` is, in awesIO's example, "a fixed wing controlled at the ground", while this
  wing flies under its on-board autopilot (``metadata.note`` says so);
- the linear take-off system: the rails, the slide and its drum motor, the on-board propellers,
  motors and battery of Eqs. 20.4-20.8 (``ground_station`` and the kite take no other fields);
  their mass is in the wing's ``mass``, their figures in the sizing row;
- the generator: a generator entry requires its machine ``type`` (permanent magnet, induction,
  dc), which the design does not fix; its rating is the power curves file's
  ``metadata.model_config.generator_rated_power``;
- the ground station's mass, which the design does not size: ``structure.mass`` is required,
  so it is written 0 (as awesIO's own fixed-wing example writes it), and ``metadata.note`` says
  it is not sized;
- aerodynamics: the schema has no place for them (awesIO keeps them tool-dependent).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

import yaml

from power.awesio import (
    AWESIO_VERSION,
    Checker,
    _array,
    _const,
    _fail,
    _load_yaml,
    _number,
    _object,
    _plain,
    _string,
    _version,
)
from power.cycle import CycleSystem

__all__ = ["SYSTEM_SCHEMA_SOURCE", "KITE_TYPES", "system_document", "check_system",
           "write_system", "read_system"]

#: the schema this module follows: repository, path, commit
SYSTEM_SCHEMA_SOURCE = ("awegroup/awesIO", "src/awesio/schemas/system_schema.yml",
                        "2e1be41af39925511535b1af32a5347afdb732b4")
#: the kite types the schema allows
KITE_TYPES = ("soft_kite_kcu", "fixed_wing_GC")


# --- the schema's checks ----------------------------------------------------------------------

def _enum(*allowed: str) -> Checker:
    def check(value: object, name: str) -> None:
        if value not in allowed:
            _fail(name, value, "one of " + ", ".join(allowed))
    return check


def _boolean(value: object, name: str) -> None:
    if not isinstance(value, bool):
        _fail(name, value, "true or false")


def _version_field(value: object, name: str) -> None:
    """A component's ``version``: a string or a number."""
    if isinstance(value, str):
        return
    _number()(value, name)


def _joints(value: object, name: str) -> None:
    if not isinstance(value, dict):
        _fail(name, value, "a mapping of joint names to {id: <string>}")
    for key, joint in value.items():
        _object({"id": _string}, ("id",), extra=False)(joint, f"{name}.{key}")


def _pair(value: object, name: str) -> None:
    _array(_string, size=2)(value, name)


def _structure(optional: tuple[str, ...], required: tuple[str, ...], extra: bool,
               more: Mapping[str, Checker] | None = None) -> Checker:
    properties = {key: _number(0) for key in (*required, *optional)}
    properties.update(more or {})
    return _object(properties, required, extra=extra)


def _wing(value: object, name: str) -> None:
    """A wing; a ``fixed_wing`` one's structure checked by the schema's ``if fixed_wing``."""
    _object({"name": _string, "type": _enum("LEI_soft_kite", "ram_air_soft_kite", "fixed_wing"),
             "version": _version_field, "structure": _object({})},
            ("name", "type", "version", "structure"), extra=False)(value, name)
    numbers = {key: _number() for key in ("taper_ratio", "dihedral_angle", "sweep_angle")}
    numbers.update(wing_sections=_object({}), material=_object({}))
    if value["type"] == "fixed_wing":
        _structure(("wing_area", "span", "aspect_ratio", "chord"),
                   ("projected_surface_area", "mass"), True, numbers)(value["structure"],
                                                                       f"{name}.structure")


def _kite(value: object, name: str) -> None:
    mass = _object({"mass": _number(0)}, ("mass",))
    part = _object({"name": _string, "type": _string, "version": _version_field,
                    "structure": mass}, ("name", "type", "version", "structure"))
    control = _object({"name": _string, "type": _enum("kite_control_unit"),
                       "version": _version_field, "structure": mass,
                       "actuators": _object({})},
                      ("name", "type", "version", "structure"), extra=False)
    _object({"name": _string, "type": _enum(*KITE_TYPES), "version": _version_field,
             "joints": _joints, "wing": _wing, "bridle": part, "control_system": control},
            ("name", "type", "version", "joints", "wing"), extra=False)(value, name)


def _tether(value: object, name: str) -> None:
    material = _object({"type": _string, **{key: _number() for key in (
        "youngs_modulus", "breaking_strength", "min_breaking_strength", "shear_modulus",
        "breaking_strain", "poisson_ratio")}})
    # the schema's two type-dependent branches test ``object:``, no JSON Schema keyword, so
    # both apply to every tether: the structure below, closed
    structure = _structure(("diameter", "density", "max_tether_force"), ("length",), False,
                           {"conductive": _boolean, "material": material})
    _object({"name": _string, "type": _enum("non_conductive_tether", "conductive_tether"),
             "version": _version_field, "joints": _joints, "structure": structure},
            ("name", "type", "version", "joints", "structure"), extra=False)(value, name)


def _drum(value: object, name: str) -> None:
    properties = {key: _number(0) for key in ("max_tether_speed", "max_tether_force",
                                              "max_winch_acceleration", "drum_diameter",
                                              "drum_width")}
    properties.update(name=_string, type=_const("electric_winch"), min_tether_speed=_number())
    _object(properties, ("type",), extra=False)(value, name)


def _ground_station(value: object, name: str) -> None:
    station_types = ("pumping_ground_gen_station", "rotary_ground_gen_station",
                     "fly_gen_station")
    _object({"name": _string, "type": _enum(*station_types), "version": _version_field,
             "joints": _joints, "structure": _structure(("height",), ("mass",), False),
             "drums": _array(), "generators": _array(), "gearboxes": _array(),
             "storages": _array()},
            ("name", "type", "version", "joints", "structure"), extra=False)(value, name)
    if value["type"] == "pumping_ground_gen_station" and "drums" in value:
        _array(_drum)(value["drums"], f"{name}.drums")


def _system_schema() -> Checker:
    metadata = _object({"name": _string, "description": _string, "note": _string,
                        "awesIO_version": _version, "schema": _const("system_schema.yml")},
                       ("name", "description", "note", "awesIO_version", "schema"), extra=False)
    assembly = _object({"connectivity matrix": _array(_pair)}, ("connectivity matrix",),
                       extra=False)
    components = _object({"kites": _array(_kite), "tethers": _array(_tether),
                          "ground_station": _ground_station},
                         ("kites", "tethers", "ground_station"), extra=False)
    return _object({"metadata": metadata, "assembly": assembly, "components": components},
                   ("metadata", "assembly", "components"), extra=False)


def _check_joints(doc: dict) -> None:
    """Beyond the schema: each joint id once, and each pair of the matrix two known joints."""
    components = doc["components"]
    where: dict[str, str] = {}
    groups = [("kites", k) for k in components["kites"]] + \
        [("tethers", t) for t in components["tethers"]] + \
        [("ground_station", components["ground_station"])]
    for kind, component in groups:
        for key, joint in component["joints"].items():
            field = f"system.components.{kind}.{component['name']}.joints.{key}.id"
            if joint["id"] in where:
                _fail(field, joint["id"], f"an id no other joint has ({where[joint['id']]})")
            where[joint["id"]] = field
    for i, pair in enumerate(doc["assembly"]["connectivity matrix"]):
        for j, joint in enumerate(pair):
            if joint not in where:
                _fail(f"system.assembly.connectivity matrix[{i}][{j}]", joint,
                      f"the id of a component's joint ({', '.join(where)})")


def check_system(doc: object) -> None:
    """Check a system document against awesIO 0.1.0's system_schema.yml.

    Raises
    ------
    PowerInputError
        On the first field that does not follow the schema (or names an unknown joint),
        named from the document's root, e.g. ``system.components.tethers[0].structure.length``.
    """
    if not isinstance(doc, dict):
        _fail("system", doc, "a YAML mapping (an awesIO system document)")
    _system_schema()(doc, "system")
    _check_joints(doc)


def read_system(path: str | Path) -> dict:
    """Read and check an awesIO system YAML file."""
    doc = _load_yaml(path, "system")
    check_system(doc)
    return doc


# --- a sized design as a system ---------------------------------------------------------------

def _note(name: str) -> str:
    return (f"{name}: a rigid wing with linear take-off and landing, sized by Eqs. 20.1-20.8 "
            "(awe-ltol). Written as fixed_wing_GC, the schema's one fixed-wing kite, though the "
            "wing flies under its own on-board autopilot: awesIO 0.1.0 has no control system "
            "for it (kite_control_unit only) and no place for the linear take-off system "
            "(rails, slide, on-board propellers and battery: their mass is in the wing's). "
            "Not sized, so not given: the generator's machine type (its rating is in the power "
            "curves file) and the ground station's mass (written 0, required by the schema).")


def system_document(row: Mapping, name: str = "awe-ltol design",
                    system: CycleSystem | None = None) -> dict:
    """The awesIO system document of one sized design.

    Parameters
    ----------
    row : Mapping
        One feasible row of :func:`sizing.sweep` (``wingspan_m``, ``aspect_ratio``,
        ``wing_area_m2``, ``chord_m``, ``total_mass_kg``, ``lift_coefficient``,
        ``drag_coefficient``, ...).
    name : str
        ``metadata.name`` and the components' names.
    system : power.cycle.CycleSystem, optional
        The design's pumping cycle: its tether, tether lengths and limits (default:
        :func:`power.design.system_for_design` of ``row`` with the default rules).

    Returns
    -------
    dict
        A document that passes :func:`check_system`; see the module docstring for what goes
        where and what the format cannot hold.
    """
    from power.design import system_for_design
    from simulation.plant.scaling import ScalingRules

    system = system or system_for_design(row)
    limits, tether, strength = system.limits, system.tether, ScalingRules().tether_strength_Pa
    wing = {"projected_surface_area": system.wing.area_m2, "wing_area": system.wing.area_m2,
            "span": float(row["wingspan_m"]), "aspect_ratio": float(row["aspect_ratio"]),
            "chord": float(row["chord_m"]), "mass": system.wing.mass_kg}
    doc = {
        "metadata": {
            "name": name,
            "description": (f"{name}: wingspan {float(row['wingspan_m']):g} m, wing area "
                            f"{system.wing.area_m2:.4g} m^2, mass in flight "
                            f"{system.wing.mass_kg:.4g} kg, pumping ground generation"),
            "note": _note(name),
            "awesIO_version": AWESIO_VERSION,
            "schema": "system_schema.yml",
        },
        "assembly": {"connectivity matrix": [["K1", "T1"], ["T2", "G1"]]},
        "components": {
            "kites": [{
                "name": name, "type": "fixed_wing_GC", "version": 1,
                "joints": {"tether_joint": {"id": "K1"}},
                "wing": {"name": f"{name} wing", "type": "fixed_wing", "version": 1,
                         "structure": wing},
            }],
            "tethers": [{
                "name": f"{name} tether", "type": "non_conductive_tether", "version": 1,
                "joints": {"upper_tether_joint": {"id": "T1"},
                           "lower_tether_joint": {"id": "T2"}},
                "structure": {
                    "length": system.geometry.tether_length_max_m,
                    "diameter": tether.diameter_m, "density": tether.density_kg_m3,
                    "max_tether_force": limits.force_max_N, "conductive": False,
                    "material": {"type": "braided UHMWPE",
                                 "youngs_modulus": ScalingRules().tether_modulus_Pa,
                                 "min_breaking_strength":
                                     strength * math.pi * tether.diameter_m ** 2 / 4.0},
                },
            }],
            "ground_station": {
                "name": f"{name} ground station", "type": "pumping_ground_gen_station",
                "version": 1, "joints": {"drum_joint": {"id": "G1"}},
                "structure": {"mass": 0.0},
                "drums": [{"name": "winch", "type": "electric_winch",
                           "min_tether_speed": -limits.reel_in_speed_max_ms,
                           "max_tether_speed": limits.reel_out_speed_max_ms,
                           "max_tether_force": limits.force_max_N}],
            },
        },
    }
    doc = _plain(doc)
    check_system(doc)
    return doc


def write_system(row: Mapping, path: str | Path, name: str = "awe-ltol design",
                 system: CycleSystem | None = None) -> Path:
    """Write :func:`system_document` as YAML to ``path``; returns the path."""
    doc = system_document(row, name, system)
    path = Path(path)
    path.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
    return path
