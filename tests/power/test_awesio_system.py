"""power.awesio_system: a sized design as an awesIO system file, checked against the schema.

The schema below is awesIO 0.1.0's ``system_schema.yml`` (awegroup/awesIO,
``src/awesio/schemas/system_schema.yml`` at commit 2e1be41af39925511535b1af32a5347afdb732b4),
transcribed by hand as draft-07 JSON Schema: every required field, type, enum, minimum and
closed object of the parts a design writes (kites, wing, tethers, ground station, drums), so a
second, independent validator (jsonschema) checks what the product writes. The schema file
itself is not vendored: its repository's licence file was not available to read. Where the
schema's two tether branches test ``object:`` (no JSON Schema keyword, so the ``if`` always
holds), both ``then`` parts apply to every tether, as here.
"""

from __future__ import annotations

import copy
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest
import yaml

import sizing
from power.awesio_system import check_system, read_system, system_document, write_system
from power.errors import PowerInputError
from sizing.reference import TABLE_20_1_INPUTS

ROOT = Path(__file__).resolve().parents[2]
_STRING = {"type": "string"}
_VERSION = {"type": ["string", "number"]}
_NUMBER0 = {"type": "number", "minimum": 0}
_JOINTS = {"type": "object", "additionalProperties": {
    "type": "object", "required": ["id"], "properties": {"id": _STRING},
    "additionalProperties": False}}
_FIXED_WING_STRUCTURE = {
    "type": "object", "required": ["projected_surface_area", "mass"],
    "properties": {**{k: _NUMBER0 for k in ("projected_surface_area", "wing_area", "span",
                                            "aspect_ratio", "mass", "chord")},
                   "taper_ratio": {"type": "number"}, "dihedral_angle": {"type": "number"},
                   "sweep_angle": {"type": "number"}, "wing_sections": {"type": "object"},
                   "material": {"type": "object"}},
    "additionalProperties": True}
_TETHER_STRUCTURE = {
    "type": "object", "required": ["length"],
    "properties": {**{k: _NUMBER0 for k in ("length", "diameter", "density",
                                            "max_tether_force")},
                   "conductive": {"type": "boolean"},
                   "material": {"type": "object", "properties": {
                       "type": _STRING, **{k: {"type": "number"} for k in (
                           "youngs_modulus", "breaking_strength", "min_breaking_strength",
                           "shear_modulus", "breaking_strain", "poisson_ratio")}},
                       "additionalProperties": True}},
    "additionalProperties": False}
_DRUM = {"type": "object", "required": ["type"], "properties": {
    "name": _STRING, "type": {"type": "string", "const": "electric_winch"},
    "min_tether_speed": {"type": "number"},
    **{k: _NUMBER0 for k in ("max_tether_speed", "max_tether_force", "max_winch_acceleration",
                             "drum_diameter", "drum_width")}},
    "additionalProperties": False}
_MASS_STRUCTURE = {"type": "object", "required": ["mass"], "properties": {"mass": _NUMBER0}}
SYSTEM_SCHEMA = {
    "$schema": "http://json-schema.org/draft-07/schema#",
    "type": "object", "required": ["metadata", "assembly", "components"],
    "additionalProperties": False,
    "properties": {
        "metadata": {"type": "object", "required": [
            "name", "description", "note", "awesIO_version", "schema"],
            "properties": {"name": _STRING, "description": _STRING, "note": _STRING,
                           "awesIO_version": _STRING,
                           "schema": {"type": "string", "enum": ["system_schema.yml"]}},
            "additionalProperties": False},
        "assembly": {"type": "object", "required": ["connectivity matrix"], "properties": {
            "connectivity matrix": {"type": "array", "items": {
                "type": "array", "items": _STRING, "minItems": 2, "maxItems": 2}}},
            "additionalProperties": False},
        "components": {"type": "object", "required": ["kites", "tethers", "ground_station"],
                       "additionalProperties": False, "properties": {
            "kites": {"type": "array", "items": {"$ref": "#/definitions/kite"}},
            "tethers": {"type": "array", "items": {"$ref": "#/definitions/tether"}},
            "ground_station": {"$ref": "#/definitions/ground_station"}}},
    },
    "definitions": {
        "kite": {"type": "object", "required": ["name", "type", "version", "joints", "wing"],
                 "additionalProperties": False, "properties": {
            "name": _STRING, "type": {"type": "string", "enum": ["soft_kite_kcu",
                                                                 "fixed_wing_GC"]},
            "version": _VERSION, "joints": _JOINTS, "wing": {"$ref": "#/definitions/wing"},
            "bridle": {"type": "object"},
            "control_system": {"type": "object", "required": [
                "name", "type", "version", "structure"], "properties": {
                "type": {"type": "string", "enum": ["kite_control_unit"]},
                "structure": _MASS_STRUCTURE}}}},
        "wing": {"type": "object", "required": ["name", "type", "version", "structure"],
                 "additionalProperties": False, "properties": {
            "name": _STRING, "type": {"type": "string", "enum": [
                "LEI_soft_kite", "ram_air_soft_kite", "fixed_wing"]},
            "version": _VERSION, "structure": {"type": "object"}},
            "allOf": [{"if": {"properties": {"type": {"const": "fixed_wing"}}},
                       "then": {"properties": {"structure": _FIXED_WING_STRUCTURE}}}]},
        "tether": {"type": "object", "required": ["name", "type", "version", "joints",
                                                  "structure"],
                   "additionalProperties": False, "properties": {
            "name": _STRING, "type": {"type": "string", "enum": [
                "non_conductive_tether", "conductive_tether"]},
            "version": _VERSION, "joints": _JOINTS, "structure": _TETHER_STRUCTURE}},
        "ground_station": {"type": "object", "required": [
            "name", "type", "version", "joints", "structure"],
            "additionalProperties": False, "properties": {
            "name": _STRING, "type": {"type": "string", "enum": [
                "pumping_ground_gen_station", "rotary_ground_gen_station", "fly_gen_station"]},
            "version": _VERSION, "joints": _JOINTS,
            "structure": {"type": "object", "required": ["mass"],
                          "properties": {"mass": _NUMBER0, "height": _NUMBER0},
                          "additionalProperties": False},
            "drums": {"type": "array"}, "generators": {"type": "array"},
            "gearboxes": {"type": "array"}, "storages": {"type": "array"}},
            "allOf": [{"if": {"properties": {"type": {"const": "pumping_ground_gen_station"}}},
                       "then": {"properties": {"drums": {"type": "array",
                                                         "items": _DRUM}}}}]},
    },
}
VALIDATOR = jsonschema.Draft7Validator(SYSTEM_SCHEMA)


@pytest.fixture(scope="module")
def row_10m() -> dict:
    """Table 20.1's 10 m aircraft, sized."""
    return sizing.sweep(TABLE_20_1_INPUTS["Aircraft 2"]).iloc[0].to_dict()


@pytest.fixture(scope="module")
def doc_10m(row_10m) -> dict:
    return system_document(row_10m, "Table 20.1, aircraft 2")


def test_the_schema_transcription_is_itself_valid_draft_07():
    jsonschema.Draft7Validator.check_schema(SYSTEM_SCHEMA)


def test_the_10_m_design_validates_against_the_schema(doc_10m, row_10m):
    assert list(VALIDATOR.iter_errors(doc_10m)) == []
    kite = doc_10m["components"]["kites"][0]
    wing = kite["wing"]["structure"]
    assert kite["type"] == "fixed_wing_GC" and kite["wing"]["type"] == "fixed_wing"
    assert "control_system" not in kite
    # the sizing's own numbers: A = d^2 / AR, the mass in flight m + dm
    assert wing["projected_surface_area"] == pytest.approx(10.0 ** 2 / 10.0)
    assert wing["mass"] == pytest.approx(row_10m["mass_kg"] + row_10m["added_mass_kg"])
    tether = doc_10m["components"]["tethers"][0]["structure"]
    # the working force is the breaking load over the rules' safety factor 3
    assert tether["max_tether_force"] == pytest.approx(
        tether["material"]["min_breaking_strength"] / 3.0)
    drum = doc_10m["components"]["ground_station"]["drums"][0]
    assert drum["type"] == "electric_winch" and drum["min_tether_speed"] < 0
    assert doc_10m["metadata"]["awesIO_version"] == "0.1.0"


def test_the_written_file_re_reads_and_validates(tmp_path, row_10m):
    path = write_system(row_10m, tmp_path / "system.yml")
    doc = yaml.safe_load(path.read_text())
    assert list(VALIDATOR.iter_errors(doc)) == []
    assert read_system(path) == doc


def _drop(doc, *path):
    target = doc
    for key in path[:-1]:
        target = target[key]
    del target[path[-1]]


def _set(value):
    def change(doc, *path):
        target = doc
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value
    return change


#: (what to do, the path it acts on, the field our checks must name)
CASES = [
    (_drop, ("metadata", "awesIO_version"), "system.metadata.awesIO_version"),
    (_set("x"), ("metadata", "time_created"), "system.metadata.time_created"),
    (_set("kite_control"), ("metadata", "schema"), "system.metadata.schema"),
    (_drop, ("assembly", "connectivity matrix"), "system.assembly.connectivity matrix"),
    (_set([["K1"]]), ("assembly", "connectivity matrix"),
     "system.assembly.connectivity matrix[0]"),
    (_drop, ("components", "tethers"), "system.components.tethers"),
    (_set("rigid_wing"), ("components", "kites", 0, "type"),
     "system.components.kites[0].type"),
    (_set("rigid"), ("components", "kites", 0, "wing", "type"),
     "system.components.kites[0].wing.type"),
    (_drop, ("components", "kites", 0, "wing", "structure", "mass"),
     "system.components.kites[0].wing.structure.mass"),
    (_set(-1.0), ("components", "kites", 0, "wing", "structure", "span"),
     "system.components.kites[0].wing.structure.span"),
    (_set({"name": "fc", "type": "flight_controller", "version": 1,
           "structure": {"mass": 1.0}}), ("components", "kites", 0, "control_system"),
     "system.components.kites[0].control_system.type"),
    (_set({"id": 1}), ("components", "kites", 0, "joints", "tether_joint"),
     "system.components.kites[0].joints.tether_joint.id"),
    (_drop, ("components", "tethers", 0, "structure", "length"),
     "system.components.tethers[0].structure.length"),
    (_set(0.2), ("components", "tethers", 0, "structure", "breaking_load"),
     "system.components.tethers[0].structure.breaking_load"),
    (_set("no"), ("components", "tethers", 0, "structure", "conductive"),
     "system.components.tethers[0].structure.conductive"),
    (_set({"length_m": 12.0}), ("components", "ground_station", "rails"),
     "system.components.ground_station.rails"),
    (_drop, ("components", "ground_station", "structure", "mass"),
     "system.components.ground_station.structure.mass"),
    (_set("hydraulic_winch"), ("components", "ground_station", "drums", 0, "type"),
     "system.components.ground_station.drums[0].type"),
    (_set(-10.0), ("components", "ground_station", "drums", 0, "max_tether_speed"),
     "system.components.ground_station.drums[0].max_tether_speed"),
    (_set(12.0), ("components", "ground_station", "drums", 0, "slide_speed"),
     "system.components.ground_station.drums[0].slide_speed"),
]


@pytest.mark.parametrize(("change", "path", "field"), CASES,
                         ids=[c[2].removeprefix("system.") for c in CASES])
def test_a_file_off_the_schema_names_the_field(tmp_path, doc_10m, change, path, field):
    doc = copy.deepcopy(doc_10m)
    change(doc, *path)
    assert list(VALIDATOR.iter_errors(doc)), "the case must break the schema itself"
    file = tmp_path / "system.yml"
    file.write_text(yaml.safe_dump(doc, sort_keys=False))
    with pytest.raises(PowerInputError) as error:
        read_system(file)
    message = str(error.value)
    assert "\n" not in message and message.startswith(field + "="), message


def test_a_pair_naming_no_joint_is_refused(doc_10m):
    """Beyond the schema: the connectivity matrix joins joints the components have."""
    doc = copy.deepcopy(doc_10m)
    doc["assembly"]["connectivity matrix"][1] = ["T2", "G7"]
    assert list(VALIDATOR.iter_errors(doc)) == []
    with pytest.raises(PowerInputError, match=r"^system.assembly.connectivity matrix\[1\]\[1\]"):
        check_system(doc)


def test_the_command_writes_a_valid_file(tmp_path):
    design = tmp_path / "d.json"
    design.write_text(subprocess.run(
        [sys.executable, "-m", "sizing", "sweep", "--wingspan", "10", "--format", "json"],
        cwd=ROOT, check=True, capture_output=True, text=True).stdout)
    out = tmp_path / "system.yml"
    done = subprocess.run([sys.executable, "-m", "power", "system", "--design", str(design),
                           "--tether-length", "200:300", "-o", str(out)],
                          cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    doc = yaml.safe_load(out.read_text())
    assert list(VALIDATOR.iter_errors(doc)) == []
    assert doc["components"]["tethers"][0]["structure"]["length"] == 300.0


def test_the_command_refuses_an_infeasible_design_in_one_line(tmp_path):
    done = subprocess.run([sys.executable, "-m", "power", "system", "--battery-energy-density",
                           "5", "--climb-rate", "10", "--target-height", "1000", "-o",
                           str(tmp_path / "system.yml")], cwd=ROOT, capture_output=True,
                          text=True)
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert "infeasible" in done.stderr and not (tmp_path / "system.yml").exists()
