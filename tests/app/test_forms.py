"""Field specs, presets, parsing of typed text and of links (no browser, no app)."""

from __future__ import annotations

import math
from dataclasses import fields

import pytest
from hypothesis import given
from hypothesis import strategies as st

from pages._forms import (
    DEFAULT_TEXTS,
    FIELDS,
    PRESETS,
    encode_query,
    field_group_cards,
    field_query,
    parse_field,
    parse_number,
    parse_query_fields,
    preset_texts,
)
from sizing import SizingInputs
from sizing.reference import TABLE_20_1_INPUTS


def test_every_sizing_input_has_a_field_with_unit_symbol_and_equation():
    assert list(FIELDS) == [n for n in FIELDS]  # ordered
    assert set(FIELDS) == {f.name for f in fields(SizingInputs)}
    for spec in FIELDS.values():
        assert spec.unit and spec.symbol and spec.label
        assert "Eq" in spec.equations or "=" in spec.equations


def test_group_cards_show_every_field_once_with_tooltip():
    text = str(field_group_cards("t", DEFAULT_TEXTS))
    for name, spec in FIELDS.items():
        assert text.count(f"'t-{name}'") >= 1
        assert f"{spec.symbol}: {spec.label.lower()} [{spec.unit}]" in text


@pytest.mark.parametrize(("name", "text", "value"), [
    ("wingspan_m", "10", 10.0), ("wingspan_m", " 1.68 ", 1.68), ("wingspan_m", 5, 5.0),
    ("target_height_m", "0", 0.0), ("battery_energy_density_Wh_kg", "inf", math.inf),
    ("propeller_efficiency", "1", 1.0), ("wing_loading_kg_m2", "1e1", 10.0),
])
def test_valid_text_parses(name, text, value):
    assert parse_field(name, text) == (value, None)


@pytest.mark.parametrize(("name", "text", "words"), [
    ("wingspan_m", "", "d is empty"),
    ("wingspan_m", None, "d is empty"),
    ("wingspan_m", "abc", "d is not a number: 'abc'"),
    ("wingspan_m", "1,5", "use a dot"),
    ("wingspan_m", "-1", "d = -1 is not allowed: must be a finite number > 0"),
    ("wingspan_m", "0", "must be a finite number > 0"),
    ("wingspan_m", "inf", "must be a finite number > 0"),
    ("wingspan_m", "nan", "not allowed"),
    ("propeller_efficiency", "1.5", "η = 1.5 is not allowed: must be a finite number > 0 and <= 1"),
    ("target_height_m", "-5", ">= 0"),
])
def test_invalid_text_gives_a_message_naming_symbol_value_and_range(name, text, words):
    value, message = parse_field(name, text)
    assert value is None
    assert words in message


@given(st.text(max_size=20) | st.floats(allow_nan=True) | st.none() | st.integers())
def test_parsing_never_raises(text):
    value, message = parse_field("wingspan_m", text)
    assert (value is None) != (message is None)
    if value is not None:
        assert math.isfinite(value) and value > 0


def test_parse_number_rejects_booleans():
    with pytest.raises(ValueError):
        parse_number(True)


@pytest.mark.parametrize("preset", list(PRESETS))
def test_preset_texts_round_trip_to_the_preset_inputs(preset):
    texts = preset_texts(preset)
    values = {n: parse_field(n, t)[0] for n, t in texts.items()}
    assert SizingInputs(**values) == PRESETS[preset][1]


def test_presets_are_the_chapters_aircraft():
    assert PRESETS["table201-1"][1] == TABLE_20_1_INPUTS["Aircraft 1"]
    assert PRESETS["table201-3"][1] == TABLE_20_1_INPUTS["Aircraft 3"]
    light, heavy = PRESETS["table202-light"][1], PRESETS["table202-heavy"][1]
    for p, wl, mass in ((light, 3.8, 1.2), (heavy, 8.0, 2.54)):
        assert (p.wingspan_m, p.aspect_ratio, p.wing_loading_kg_m2) == (1.68, 8.9, wl)
        assert p.viscous_friction_kg_s == 0.6  # Table 20.2, rails viscous friction
        area = p.wingspan_m**2 / p.aspect_ratio
        assert p.wing_loading_kg_m2 * area == pytest.approx(mass, abs=0.01)  # Table 20.2 mass


def test_link_fields_preset_then_overrides_and_unknown_preset_noted():
    texts, error = parse_query_fields({"preset": "table201-1", "wingspan_m": "7"})
    assert texts["wingspan_m"] == "7" and texts["viscous_friction_kg_s"] == "0.1"
    assert error is None
    texts, error = parse_query_fields({"preset": "nope", "aspect_ratio": "abc"})
    assert texts["aspect_ratio"] == "abc"  # kept as given, shown marked beside its input
    assert "nope" in error


def test_query_holds_only_what_differs_from_the_defaults():
    assert field_query(DEFAULT_TEXTS) == {}
    assert field_query({**DEFAULT_TEXTS, "wingspan_m": " 20 "}) == {"wingspan_m": "20"}
    assert field_query({**DEFAULT_TEXTS, "wingspan_m": None}) == {"wingspan_m": ""}
    assert encode_query({}) == ""
    assert encode_query({"a": "1 2", "b": None}) == "?a=1+2"
