"""power.awesio: the wind resource checks, the power curves file written, checked and re-read."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import jsonschema
import numpy as np
import pandas as pd
import pytest
import yaml

from power import awesio
from power.errors import PowerInputError
from power.site import awesio_site

DATA = Path(__file__).parent / "data"
FIXTURE = DATA / "wind_resource_minimal.yml"

#: awesIO 0.1.0's two schemas, transcribed by hand as draft-07 JSON Schema (every required field,
#: type, range, constant and closed object) from awegroup/awesIO's
#: src/awesio/schemas/wind_resource_schema.yml (commit 6cd76ceb357c) and power_curves_schema.yml
#: (commit 120b7417bf38), so a second, independent validator checks what the project reads and
#: writes; the schema files are not vendored (their repository's licence could not be read).
#: The wind resource's profiles are ``clusters`` / ``n_clusters`` in that commit and
#: ``profiles`` / ``n_profiles`` in the draft power/awesio.py follows; the reader takes both, so
#: the transcription is given for either name.
_NUMBERS = {"type": "array", "items": {"type": "number"}}
_STRING = {"type": "string"}


def wind_resource_schema(profiles: str = "profiles") -> dict:
    count = "n_" + profiles
    bins = {"type": "object", "properties": {"bin_edges": _NUMBERS, "bin_centers": _NUMBERS},
            "additionalProperties": False}
    return {
        "$schema": "http://json-schema.org/draft-07/schema#",
        "type": "object", "additionalProperties": False,
        "required": ["metadata", "altitudes", profiles, "probability_matrix"],
        "properties": {
            "metadata": {"type": "object", "additionalProperties": True, "required": [
                "name", "description", "note", "awesIO_version", "schema", count,
                "reference_height", "data_source", "time_created"], "properties": {
                **{k: _STRING for k in ("name", "description", "note", "awesIO_version",
                                        "data_source", "time_created")},
                "schema": {"type": "string", "const": "wind_resource_schema.yml"},
                count: {"type": "integer", "minimum": 1},
                "n_wind_speed_bins": {"type": "integer", "minimum": 1},
                "n_wind_direction_bins": {"type": "integer", "minimum": 1},
                "wind_direction_bin_width": {"type": "number", "minimum": 0},
                "reference_height": {"type": "number", "minimum": 0},
                "total_samples": {"type": "integer", "minimum": 1},
                "wind_speed_range": {"type": "array", "minItems": 2, "maxItems": 2},
                "location": {"type": "object", "additionalProperties": False, "properties": {
                    "latitude": {"type": "number"}, "longitude": {"type": "number"}}},
                "altitude_range": {"type": "array"}}},
            "altitudes": _NUMBERS,
            "wind_speed_bins": bins, "wind_direction_bins": bins,
            profiles: {"type": "array", "items": {
                "type": "object", "additionalProperties": False,
                "required": ["id", "u_normalized", "v_normalized"], "properties": {
                    "id": {"type": "integer", "minimum": 1},
                    "n_samples": {"type": "integer", "minimum": 0},
                    "frequency": {"type": "number", "minimum": 0, "maximum": 1},
                    "u_ref_mean": {"type": "number", "minimum": 0},
                    "u_ref_std": {"type": "number", "minimum": 0},
                    "v_ref_mean": {"type": "number"},
                    "v_ref_std": {"type": "number", "minimum": 0},
                    **{k: _NUMBERS for k in ("u_normalized", "v_normalized",
                                             "wind_speed_distribution",
                                             "wind_direction_distribution")}}}},
            "probability_matrix": {"type": "object", "additionalProperties": False,
                                   "required": ["data"], "properties": {
                "description": _STRING, "dimensions": _STRING,
                "data": {"type": "array", "items": {"type": "array", "items": _NUMBERS}}}},
        },
    }


WIND_RESOURCE_REQUIRED = wind_resource_schema()
POWER_CURVES_REQUIRED = {
    "$schema": "http://json-schema.org/draft-07/schema#",
    "type": "object",
    "required": ["metadata", "altitudes", "reference_wind_speeds", "power_curves"],
    "properties": {
        "metadata": {"type": "object", "required": [
            "name", "description", "note", "awesIO_version", "schema", "time_created",
            "model_config"],
            "properties": {**{k: _STRING for k in ("name", "description", "note",
                                                   "awesIO_version", "time_created")},
                           "schema": {"type": "string", "const": "power_curves_schema.yml"},
                           "model_config": {"type": "object"},
                           "wind_resource": {"type": "object",
                                             "required": ["reference_height"], "properties": {
                               "n_clusters": {"type": "integer", "minimum": 1},
                               "reference_height": {"type": "number", "minimum": 0},
                               "location": {"type": "object", "additionalProperties": False,
                                            "properties": {"latitude": {"type": "number"},
                                                           "longitude": {"type": "number"}}},
                               "time_range": {"type": "object", "properties": {
                                   "start_date": _STRING, "end_date": _STRING}},
                               "data_source": _STRING}}}},
        "altitudes": _NUMBERS,
        "reference_wind_speeds": _NUMBERS,
        "power_curves": {"type": "array", "items": {
            "type": "object", "required": ["profile_id", "wind_profile", "wind_speed_data"],
            "properties": {
                "profile_id": {"type": "integer", "minimum": 1},
                "probability_weight": {"type": "number", "minimum": 0, "maximum": 1},
                "wind_profile": {"type": "object",
                                 "required": ["u_normalized", "v_normalized"],
                                 "properties": {"u_normalized": _NUMBERS,
                                                "v_normalized": _NUMBERS}},
                "wind_speed_data": {"type": "array", "items": {
                    "type": "object", "required": ["wind_speed", "performance"],
                    "properties": {
                        "wind_speed": {"type": "number", "minimum": 0},
                        "performance": {"type": "object", "properties": {
                            "power": {"type": "object", "properties": {
                                k: {"type": "number"} for k in (
                                    "average_cycle_power", "average_reel_out_power",
                                    "average_reel_in_power")}},
                            "timing": {"type": "object", "properties": {
                                k: {"type": "number", "minimum": 0} for k in (
                                    "reel_out_time", "reel_in_time", "cycle_time")}}}}}}}}}},
        "time_history": {"type": "object", "required": ["channels", "filename"],
                         "properties": {"channels": {"type": "array", "items": _STRING},
                                        "filename": _STRING}},
    },
}


def _one_line_naming(error: pytest.ExceptionInfo, field: str) -> None:
    message = str(error.value)
    assert "\n" not in message and "Traceback" not in message
    assert message.startswith(field + "="), message


def _fixture() -> dict:
    return yaml.safe_load(FIXTURE.read_text())


def _write(tmp_path: Path, doc: object, name: str = "wind.yml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


# --- wind resource ----------------------------------------------------------------------------

def test_fixture_is_valid_and_follows_the_required_structure():
    doc = awesio.read_wind_resource(FIXTURE)
    assert doc["metadata"]["time_created"] == "2026-01-01T00:00:00"
    jsonschema.validate(doc, WIND_RESOURCE_REQUIRED)
    edges, centres = awesio.wind_speed_bins(doc)
    assert edges.tolist() == [0, 5, 10, 15, 20] and centres.tolist() == [2.5, 7.5, 12.5, 17.5]
    cube = awesio.probability_fractions(doc)
    assert cube.shape == (2, 4, 2) and cube.sum() == pytest.approx(1.0)
    ids, heights, u, v = awesio.wind_profiles(doc)
    assert ids == (1, 2) and heights.tolist() == [50, 100, 150] and u.shape == v.shape == (2, 3)


def _drop(*keys):
    def change(doc):
        target = doc
        for key in keys[:-1]:
            target = target[key]
        del target[keys[-1]]
    return change


def _set(value, *keys):
    def change(doc):
        target = doc
        for key in keys[:-1]:
            target = target[key]
        target[keys[-1]] = value
    return change


def _scale_matrix(factor):
    def change(doc):
        data = doc["probability_matrix"]["data"]
        doc["probability_matrix"]["data"] = [[[factor * x for x in row] for row in layer]
                                             for layer in data]
    return change


BROKEN = {
    "missing metadata": (_drop("metadata"), "wind_resource.metadata"),
    "missing reference height": (_drop("metadata", "reference_height"),
                                 "wind_resource.metadata.reference_height"),
    "missing time_created": (_drop("metadata", "time_created"),
                             "wind_resource.metadata.time_created"),
    "missing profiles": (_drop("profiles"), "wind_resource.profiles"),
    "missing matrix": (_drop("probability_matrix"), "wind_resource.probability_matrix"),
    "missing matrix data": (_drop("probability_matrix", "data"),
                            "wind_resource.probability_matrix.data"),
    "missing u": (_drop("profiles", 1, "u_normalized"), "wind_resource.profiles[1].u_normalized"),
    "reference height text": (_set("high", "metadata", "reference_height"),
                              "wind_resource.metadata.reference_height"),
    "reference height negative": (_set(-5.0, "metadata", "reference_height"),
                                  "wind_resource.metadata.reference_height"),
    "n_profiles a bool": (_set(True, "metadata", "n_profiles"),
                          "wind_resource.metadata.n_profiles"),
    "n_profiles 1.5": (_set(1.5, "metadata", "n_profiles"), "wind_resource.metadata.n_profiles"),
    "n_profiles not the profiles": (_set(3, "metadata", "n_profiles"), "wind_resource.profiles"),
    "schema name": (_set("power_curves_schema.yml", "metadata", "schema"),
                    "wind_resource.metadata.schema"),
    "major version": (_set("1.0.0", "metadata", "awesIO_version"),
                      "wind_resource.metadata.awesIO_version"),
    "version text": (_set("latest", "metadata", "awesIO_version"),
                     "wind_resource.metadata.awesIO_version"),
    "name a number": (_set(3, "metadata", "name"), "wind_resource.metadata.name"),
    "latitude text": (_set("north", "metadata", "location", "latitude"),
                      "wind_resource.metadata.location.latitude"),
    "extra key in a profile": (_set("red", "profiles", 0, "colour"),
                               "wind_resource.profiles[0].colour"),
    "profile id 0": (_set(0, "profiles", 0, "id"), "wind_resource.profiles[0].id"),
    "profile ids twice": (_set(1, "profiles", 1, "id"), "wind_resource.profiles[1].id"),
    "u too short": (_set([0.9, 1.0], "profiles", 0, "u_normalized"),
                    "wind_resource.profiles[0].u_normalized"),
    "altitudes descending": (_set([150.0, 100.0, 50.0], "altitudes"),
                             "wind_resource.altitudes[1]"),
    "altitude text": (_set([50.0, "x", 150.0], "altitudes"), "wind_resource.altitudes[1]"),
    "frequency above 1": (_set(1.5, "profiles", 0, "frequency"),
                          "wind_resource.profiles[0].frequency"),
    "matrix one profile short": (_set([[[50.0, 50.0]] * 4], "probability_matrix", "data"),
                                 "wind_resource.probability_matrix.data"),
    "matrix one speed bin short": (_set([[1.0, 1.0]] * 3, "probability_matrix", "data", 1),
                                   "wind_resource.probability_matrix.data[1]"),
    "matrix one direction short": (_set([15.0], "probability_matrix", "data", 0, 1),
                                   "wind_resource.probability_matrix.data[0][1]"),
    "matrix negative": (_set(-5.0, "probability_matrix", "data", 1, 2, 0),
                        "wind_resource.probability_matrix.data[1][2][0]"),
    "matrix text": (_set("5", "probability_matrix", "data", 0, 0, 0),
                    "wind_resource.probability_matrix.data[0][0][0]"),
    "matrix nan": (_set(math.nan, "probability_matrix", "data", 0, 0, 0),
                   "wind_resource.probability_matrix.data[0][0][0]"),
    "matrix sum 50": (_scale_matrix(0.5), "wind_resource.probability_matrix.data"),
    "matrix extra key": (_set("x", "probability_matrix", "unit"),
                         "wind_resource.probability_matrix.unit"),
    "speed edges descending": (_set([0.0, 5.0, 4.0, 15.0, 20.0], "wind_speed_bins", "bin_edges"),
                               "wind_resource.wind_speed_bins.bin_edges[2]"),
    "speed edge negative": (_set([-1.0, 5.0, 10.0, 15.0, 20.0], "wind_speed_bins", "bin_edges"),
                            "wind_resource.wind_speed_bins.bin_edges[0]"),
    "centre outside its bin": (_set([6.0, 7.5, 12.5, 17.5], "wind_speed_bins", "bin_centers"),
                               "wind_resource.wind_speed_bins.bin_centers[0]"),
    "centres one too few": (_set([2.5, 7.5, 12.5], "wind_speed_bins", "bin_centers"),
                            "wind_resource.wind_speed_bins.bin_centers"),
    "n speed bins wrong": (_set(5, "metadata", "n_wind_speed_bins"),
                           "wind_resource.metadata.n_wind_speed_bins"),
    "direction above 360": (_set([0.0, 180.0, 400.0], "wind_direction_bins", "bin_edges"),
                            "wind_resource.wind_direction_bins.bin_edges[2]"),
    "both profiles and clusters": (lambda doc: doc.update(clusters=doc["profiles"]),
                                   "wind_resource.clusters"),
}


@pytest.mark.parametrize("case", list(BROKEN))
def test_broken_wind_resource_names_the_field(tmp_path, case):
    change, field = BROKEN[case]
    doc = _fixture()
    change(doc)
    with pytest.raises(PowerInputError) as error:
        awesio.read_wind_resource(_write(tmp_path, doc))
    _one_line_naming(error, field)
    with pytest.raises(PowerInputError):
        awesio_site(_write(tmp_path, doc))


#: the cases above that break a rule of the published schema itself (the others break this
#: project's checks beyond it: shapes, sums, orders, finiteness, versions, the metadata's counts)
SCHEMA_RULES = [
    "missing metadata", "missing reference height", "missing time_created", "missing profiles",
    "missing matrix", "missing matrix data", "missing u", "reference height text",
    "reference height negative", "n_profiles a bool", "n_profiles 1.5", "schema name",
    "name a number", "latitude text", "extra key in a profile", "profile id 0",
    "altitude text", "frequency above 1", "matrix text", "matrix extra key",
]


def test_the_schema_transcriptions_are_draft_07():
    for schema in (WIND_RESOURCE_REQUIRED, wind_resource_schema("clusters"),
                   POWER_CURVES_REQUIRED):
        jsonschema.Draft7Validator.check_schema(schema)


@pytest.mark.parametrize("case", SCHEMA_RULES)
def test_what_the_reader_refuses_the_schema_refuses(case):
    """Each schema rule the reader enforces is the published schema's (the transcription
    refuses the same document), so its one-line error is the schema's rule, named."""
    change, _ = BROKEN[case]
    doc = _fixture()
    change(doc)
    assert list(jsonschema.Draft7Validator(WIND_RESOURCE_REQUIRED).iter_errors(doc)), case


def test_the_clusters_form_follows_the_schema_of_its_commit(tmp_path):
    doc = _fixture()
    doc["clusters"] = doc.pop("profiles")
    doc["metadata"]["n_clusters"] = doc["metadata"].pop("n_profiles")
    jsonschema.validate(doc, wind_resource_schema("clusters"))
    awesio.read_wind_resource(_write(tmp_path, doc))


@pytest.mark.parametrize(("text", "field"), [
    ("- just\n- a list\n", "wind_resource"),
    ("metadata: [unclosed\n", "wind_resource file"),
])
def test_not_a_wind_resource(tmp_path, text, field):
    path = tmp_path / "bad.yml"
    path.write_text(text)
    with pytest.raises(PowerInputError) as error:
        awesio.read_wind_resource(path)
    _one_line_naming(error, field)


def test_missing_file(tmp_path):
    with pytest.raises(PowerInputError) as error:
        awesio.read_wind_resource(tmp_path / "absent.yml")
    _one_line_naming(error, "wind_resource file")


def test_earlier_draft_names_clusters_are_read(tmp_path):
    doc = _fixture()
    doc["clusters"] = doc.pop("profiles")
    doc["metadata"]["n_clusters"] = doc["metadata"].pop("n_profiles")
    site = awesio_site(_write(tmp_path, doc))
    np.testing.assert_allclose(site.probabilities, [0.20, 0.45, 0.25, 0.10])
    del doc["metadata"]["n_clusters"]
    with pytest.raises(PowerInputError) as error:
        awesio.read_wind_resource(_write(tmp_path, doc))
    _one_line_naming(error, "wind_resource.metadata.n_clusters")


def test_fractions_bins_from_range_timestamps_and_extra_blocks(tmp_path):
    doc = _fixture()
    _scale_matrix(0.01)(doc)                      # fractions instead of per cent
    del doc["wind_speed_bins"]                    # bins from the range and the count
    doc["metadata"]["wind_speed_range"] = [0.0, 20.0]
    doc["my_tool"] = {"anything": [1, 2]}         # a tool's own block is ignored
    path = _write(tmp_path, doc)
    path.write_text(path.read_text().replace("'2026-01-01T00:00:00'", "2026-01-01T00:00:00"))
    assert awesio.read_wind_resource(path)["metadata"]["time_created"] == "2026-01-01T00:00:00"
    site = awesio_site(path)
    np.testing.assert_allclose(site.wind_speeds_ms, [2.5, 7.5, 12.5, 17.5])
    np.testing.assert_allclose(site.probabilities, [0.20, 0.45, 0.25, 0.10])


def test_no_speed_bins_at_all(tmp_path):
    doc = _fixture()
    del doc["wind_speed_bins"]
    with pytest.raises(PowerInputError) as error:
        awesio_site(_write(tmp_path, doc))
    _one_line_naming(error, "wind_resource.wind_speed_bins.bin_edges")


def test_unknown_minor_version_warns(tmp_path):
    doc = _fixture()
    doc["metadata"]["awesIO_version"] = "0.3.0"
    with pytest.warns(UserWarning, match="awesIO_version='0.3.0'"):
        awesio.read_wind_resource(_write(tmp_path, doc))


# --- power curves -----------------------------------------------------------------------------

META = {"name": "rigid wing 20 m^2", "wing_area_m2": 20.0, "total_mass_kg": 95.0,
        "reference_height_m": 100.0, "wind_profile": "log z0=0.1 m", "retraction_mode": "glide",
        "generator_rating_W": 60e3}


def _curve() -> pd.DataFrame:
    wind = [3.0, 5.0, 7.0, 9.0, 11.0]
    feasible = [False, True, True, True, True]
    mean = [0.0, 2.1e3, 9.8e3, 21.5e3, 33.0e3]
    cycle = [0.0, 95.0, 88.5, 80.25, 74.0]
    duty = [0.0, 0.62, 0.66, 0.70, 0.72]
    frame = pd.DataFrame({
        "wind_ms": wind, "mean_cycle_power_W": mean, "cycle_time_s": cycle, "duty_cycle": duty,
        "traction_power_W": [0.0, 6.0e3, 17.0e3, 33.0e3, 48.0e3],
        "retraction_power_W": [0.0, -3.1e3, -3.6e3, -4.4e3, -5.2e3],
        "transition_power_W": [0.0, -0.2e3, -0.1e3, 0.3e3, 0.6e3],
        "traction_force_N": [0.0, 4e3, 7e3, 11e3, 15e3],
        "retraction_force_N": [0.0, 800.0, 900.0, 1e3, 1.1e3],
        "traction_reeling_speed_ms": [0.0, 1.5, 2.4, 3.0, 3.2],
        "retraction_reeling_speed_ms": [0.0, -6.0, -7.0, -8.0, -9.0],
        "feasible": feasible,
        "reason": ["traction: the aerodynamic force cannot carry the wing and the tether",
                   "", "", "", ""],
    })
    frame.loc[0, "cycle_time_s"] = math.nan         # an infeasible row has no numbers
    return frame


def test_written_power_curves_pass_the_checks_and_re_read(tmp_path):
    curve = _curve()
    path = awesio.write_power_curves(curve, META, tmp_path / "curve.yml",
                                     time_created="2026-02-03T04:05:06+00:00")
    doc = awesio.read_power_curves(path)
    jsonschema.validate(doc, POWER_CURVES_REQUIRED)
    meta = doc["metadata"]
    assert meta["awesIO_version"] == awesio.AWESIO_VERSION
    assert meta["time_created"] == "2026-02-03T04:05:06+00:00"
    assert meta["model_config"] == {"wing_area": 20.0, "total_mass": 95.0,
                                    "generator_rated_power": 60e3, "retraction_mode": "glide",
                                    "wind_profile": "log z0=0.1 m"}
    assert meta["wind_resource"]["reference_height"] == 100.0
    assert doc["reference_wind_speeds"] == curve["wind_ms"].tolist()
    back = awesio.power_curve_frame(doc)
    feasible = curve["feasible"].to_numpy()
    for column in ("wind_ms", "mean_cycle_power_W", "traction_power_W", "retraction_power_W"):
        np.testing.assert_array_equal(back[column], curve[column])
    np.testing.assert_array_equal(back["cycle_time_s"][feasible], curve["cycle_time_s"][feasible])
    np.testing.assert_allclose(back["duty_cycle"][feasible], curve["duty_cycle"][feasible],
                               rtol=1e-14)
    assert back.loc[0, ["cycle_time_s", "traction_time_s"]].isna().all()
    assert "timing" not in doc["power_curves"][0]["wind_speed_data"][0]["performance"]


def test_optional_phase_times_are_written(tmp_path):
    curve = _curve().iloc[1:].copy()
    curve["traction_time_s"] = curve["duty_cycle"] * curve["cycle_time_s"]
    curve["retraction_time_s"] = 0.8 * (curve["cycle_time_s"] - curve["traction_time_s"])
    curve["transition_time_s"] = 0.2 * (curve["cycle_time_s"] - curve["traction_time_s"])
    doc = awesio.read_power_curves(awesio.write_power_curves(curve, META, tmp_path / "c.yml"))
    back = awesio.power_curve_frame(doc)
    for column in ("traction_time_s", "retraction_time_s", "transition_time_s"):
        np.testing.assert_array_equal(back[column], curve[column])


def test_the_profile_written_is_the_wind_profile():
    doc = awesio.power_curves_document(_curve(), META)
    heights = np.asarray(doc["altitudes"])
    u = np.asarray(doc["power_curves"][0]["wind_profile"]["u_normalized"])
    assert 100.0 in heights and u[heights == 100.0] == pytest.approx(1.0)
    assert u[heights == 10.0] == pytest.approx(math.log(100) / math.log(1000))
    uniform = awesio.power_curves_document(_curve(), {**META, "wind_profile": "uniform"})
    assert set(uniform["power_curves"][0]["wind_profile"]["u_normalized"]) == {1.0}
    power = awesio.profile_shape("power alpha=0.14", 100.0, np.array([200.0]))
    assert power[0] == pytest.approx(2 ** 0.14)


@pytest.mark.parametrize(("text", "expected"), [
    ("log, roughness 0.05 m, reference 100 m", math.log(200 / 0.05) / math.log(100 / 0.05)),
    ("power law, exponent 0.143, reference 100 m", 2 ** 0.143),
    ("Log z0 = 0.05 m", math.log(200 / 0.05) / math.log(100 / 0.05)),
    ("uniform", 1.0),
])
def test_profile_shape_reads_the_cycle_s_descriptions(text, expected):
    assert awesio.profile_shape(text, 100.0, np.array([200.0]))[0] == pytest.approx(expected)


def _without(column):
    return lambda curve: curve.drop(columns=column)


def _cell(column, row, value):
    def change(curve):
        curve[column] = curve[column].astype(object) if isinstance(value, str) else curve[column]
        curve.loc[row, column] = value
        return curve
    return change


CURVE_ERRORS = {
    "no feasible column": (_without("feasible"), {}, "curve"),
    "not a frame": (lambda curve: curve.to_dict(), {}, "curve"),
    "no rows": (lambda curve: curve.iloc[:0], {}, "curve"),
    "nan power where feasible": (_cell("mean_cycle_power_W", 2, math.nan), {},
                                 "curve.mean_cycle_power_W[2]"),
    "nan cycle time where feasible": (_cell("cycle_time_s", 1, math.nan), {},
                                      "curve.cycle_time_s[1]"),
    "wind descending": (_cell("wind_ms", 2, 4.0), {}, "curve.wind_ms[2]"),
    "wind negative": (_cell("wind_ms", 0, -1.0), {}, "curve.wind_ms[0]"),
    "feasible not a bool": (_cell("feasible", 1, "yes"), {}, "curve.feasible[1]"),
    "meta without name": (None, {"name": None}, "meta.name"),
    "meta area 0": (None, {"wing_area_m2": 0.0}, "meta.wing_area_m2"),
    "meta mass text": (None, {"total_mass_kg": "95"}, "meta.total_mass_kg"),
    "meta rating nan": (None, {"generator_rating_W": math.nan}, "meta.generator_rating_W"),
    "meta retraction mode": (None, {"retraction_mode": "winch"}, "meta.retraction_mode"),
    "meta wind profile": (None, {"wind_profile": "gusty"}, "meta.wind_profile"),
    "meta z0 above the height": (None, {"wind_profile": "log z0=200 m"}, "meta.wind_profile"),
    "meta height": (None, {"reference_height_m": -1.0}, "meta.reference_height_m"),
}


@pytest.mark.parametrize("case", list(CURVE_ERRORS))
def test_power_curves_document_errors_name_the_input(case):
    change, meta_changes, field = CURVE_ERRORS[case]
    curve = change(_curve()) if change else _curve()
    meta = {**META, **meta_changes}
    meta = {k: v for k, v in meta.items() if v is not None}
    with pytest.raises(PowerInputError) as error:
        awesio.power_curves_document(curve, meta)
    _one_line_naming(error, field)


def _entry(doc):
    return doc["power_curves"][0]["wind_speed_data"][1]


PC_BROKEN = {
    "missing model_config": (_drop("metadata", "model_config"),
                             "power_curves.metadata.model_config"),
    "missing reference speeds": (_drop("reference_wind_speeds"),
                                 "power_curves.reference_wind_speeds"),
    "schema name": (_set("wind_resource_schema.yml", "metadata", "schema"),
                    "power_curves.metadata.schema"),
    "wind resource without height": (_drop("metadata", "wind_resource", "reference_height"),
                                     "power_curves.metadata.wind_resource.reference_height"),
    "profile id 0": (_set(0, "power_curves", 0, "profile_id"),
                     "power_curves.power_curves[0].profile_id"),
    "weight above 1": (_set(1.5, "power_curves", 0, "probability_weight"),
                       "power_curves.power_curves[0].probability_weight"),
    "u missing": (_drop("power_curves", 0, "wind_profile", "u_normalized"),
                  "power_curves.power_curves[0].wind_profile.u_normalized"),
    "u too short": (_set([1.0], "power_curves", 0, "wind_profile", "u_normalized"),
                    "power_curves.power_curves[0].wind_profile.u_normalized"),
    "performance missing": (_drop("power_curves", 0, "wind_speed_data", 1, "performance"),
                            "power_curves.power_curves[0].wind_speed_data[1].performance"),
    "negative cycle time": (_set(-1.0, "power_curves", 0, "wind_speed_data", 1, "performance",
                                 "timing", "cycle_time"),
                            "power_curves.power_curves[0].wind_speed_data[1].performance"
                            ".timing.cycle_time"),
    "power text": (_set("a lot", "power_curves", 0, "wind_speed_data", 1, "performance",
                        "power", "average_cycle_power"),
                   "power_curves.power_curves[0].wind_speed_data[1].performance.power"
                   ".average_cycle_power"),
    "unknown wind speed": (_set(6.0, "power_curves", 0, "wind_speed_data", 1, "wind_speed"),
                           "power_curves.power_curves[0].wind_speed_data[1].wind_speed"),
    "time history without file": (_set({"channels": ["time"]}, "time_history"),
                                  "power_curves.time_history.filename"),
}


#: the power curves cases that break a rule of the published schema itself
PC_SCHEMA_RULES = [
    "missing model_config", "missing reference speeds", "schema name",
    "wind resource without height", "profile id 0", "weight above 1", "u missing",
    "performance missing", "negative cycle time", "power text", "time history without file",
]


@pytest.mark.parametrize("case", PC_SCHEMA_RULES)
def test_what_the_power_curves_reader_refuses_the_schema_refuses(case):
    change, _ = PC_BROKEN[case]
    doc = copy.deepcopy(awesio.power_curves_document(_curve(), META))
    change(doc)
    assert list(jsonschema.Draft7Validator(POWER_CURVES_REQUIRED).iter_errors(doc)), case


@pytest.mark.parametrize("case", list(PC_BROKEN))
def test_broken_power_curves_name_the_field(tmp_path, case):
    change, field = PC_BROKEN[case]
    doc = copy.deepcopy(awesio.power_curves_document(_curve(), META))
    change(doc)
    with pytest.raises(PowerInputError) as error:
        awesio.check_power_curves(doc)
    _one_line_naming(error, field)
    with pytest.raises(PowerInputError):
        awesio.read_power_curves(_write(tmp_path, doc, "curves.yml"))


def test_power_curve_frame_of_an_unknown_profile():
    with pytest.raises(PowerInputError) as error:
        awesio.power_curve_frame(awesio.power_curves_document(_curve(), META), profile_id=4)
    _one_line_naming(error, "profile_id")
