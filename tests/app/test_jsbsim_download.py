"""'Download as a JSBSim aircraft' on the Simulate and Sizing pages: the callbacks' payloads are
the zip of the export's folder for the form's aircraft (preset, custom, sized design), or a note
beside the button saying why not."""

from __future__ import annotations

import base64
import io
import re
import zipfile

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pages import _jsbsim_export as jx
from pages._forms import DEFAULT_TEXTS
from pages._simulate_core import DEFAULTS
from simulation.export_jsbsim import FT_M, JSB_SLUGTOLB, SLUG_KG


def _files(payload: dict) -> dict[str, str]:
    assert payload["base64"] is True and payload["filename"].endswith(".zip")
    data = base64.b64decode(payload["content"])
    with zipfile.ZipFile(io.BytesIO(data)) as zf:
        return {n: zf.read(n).decode() for n in zf.namelist()}


def _number(xml: str, tag: str) -> float:
    return float(re.search(rf"<{tag} unit=\"[^\"]+\">([^<]+)</{tag}>", xml).group(1))


def _aircraft(payload: dict) -> tuple[str, dict[str, str], dict[str, float]]:
    """The model's name, its files, its mass [kg] and span [m] read back from the XML."""
    files = _files(payload)
    name = payload["filename"][:-4]
    assert set(files) == {f"{name}/{name}.xml", f"{name}/README.md", f"{name}/flat_planet.xml"}
    xml = files[f"{name}/{name}.xml"]
    return name, files, {"mass_kg": _number(xml, "emptywt") / JSB_SLUGTOLB * SLUG_KG,
                         "span_m": _number(xml, "wingspan") * FT_M}


def _simulate(**changes) -> dict[str, object]:
    return {**DEFAULTS, **changes}


@pytest.mark.parametrize(("aircraft", "mass"), [("heavy", 2.54), ("light", 1.2)])
def test_the_simulate_page_sends_the_preset_s_folder(page, aircraft, mass):
    sim = page("simulate")
    payload, note = sim.jsbsim_download(1, *(_simulate(aircraft=aircraft)[k]
                                             for k in sim.INPUTS))
    name, files, got = _aircraft(payload)
    assert name == f"awe_ltol_{aircraft}" and name in note
    assert got["mass_kg"] == pytest.approx(mass, rel=1e-9)
    assert got["span_m"] == pytest.approx(1.68, rel=1e-12)
    assert "**The tether**" in files[f"{name}/README.md"]


def test_a_custom_aircraft_is_built_from_its_custom_plant():
    payload, note = jx.simulate_download(_simulate(
        aircraft="custom", base="light", mass_kg="4", wingspan_m="2.5",
        propeller_power_W="900", peak_thrust_N="25"))
    name, files, got = _aircraft(payload)
    assert name == "awe_ltol_custom" and "custom aircraft from the light preset" in note
    assert got["mass_kg"] == pytest.approx(4.0, rel=1e-9)
    assert got["span_m"] == pytest.approx(2.5, rel=1e-12)
    assert "peak thrust 25 N" in files[f"{name}/README.md"]


def test_a_sized_design_on_the_simulate_page_is_sized_then_exported():
    payload, note = jx.simulate_download(_simulate(**{
        "aircraft": "design", "design.wingspan_m": "5"}))
    name, files, got = _aircraft(payload)
    assert name == "awe_ltol_design_5m" and "5 m span" in note
    assert got["span_m"] == pytest.approx(5.0, rel=1e-12)
    # the sizing's m + dm (5 m wing of Table 20.1's inputs: about 38.7 kg)
    assert 30.0 < got["mass_kg"] < 50.0
    assert "2 propellers" in files[f"{name}/README.md"]


def test_only_the_aircraft_s_inputs_count_for_the_download():
    payload, _ = jx.simulate_download(_simulate(wind="99", duration="-1"))
    assert _aircraft(payload)[0] == "awe_ltol_heavy"


@pytest.mark.parametrize(("changes", "words"), [
    ({"aircraft": "custom", "mass_kg": "heavy"}, "mass"),
    ({"aircraft": "custom", "mass_kg": "6", "wingspan_m": "1"}, "wing loading"),
    ({"aircraft": "design", "design.wingspan_m": "-3"}, "d = -3 is not allowed"),
    ({"aircraft": "design", "design.lift_coefficient": "1.58"}, "cannot be exported"),
])
def test_an_aircraft_that_cannot_be_exported_is_said_beside_the_button(changes, words):
    payload, note = jx.simulate_download(_simulate(**changes))
    assert payload is None and words in note, note


def test_the_sizing_page_sends_the_design_s_folder(page):
    sz = page("sizing")
    payload, note = sz.jsbsim_download(1, *(DEFAULT_TEXTS[n] for n in sz.FIELD_NAMES))
    name, _files_, got = _aircraft(payload)
    assert name == "awe_ltol_design_10m" and "10 m span" in note
    assert got["span_m"] == pytest.approx(10.0, rel=1e-12)
    assert got["mass_kg"] == pytest.approx(154.99, rel=1e-3)  # Table 20.1's 10 m: m + dm


@pytest.mark.parametrize(("changes", "words"), [
    ({"wingspan_m": "ten"}, "Fix the marked inputs"),
    ({"wing_loading_kg_m2": "60", "target_height_m": "3000"}, "infeasible"),
    ({"lift_coefficient": "1.58"}, "cannot be exported"),
])
def test_a_design_that_cannot_be_exported_is_said_beside_the_button(changes, words):
    payload, note = jx.sizing_download({**DEFAULT_TEXTS, **changes})
    assert payload is None and words in note, note


def test_both_pages_show_the_button_with_what_it_leaves_out(page):
    for name in ("simulate", "sizing"):
        text = str(page(name).layout())
        assert jx.BUTTON_TEXT in text and "not JSBSim's" in text


_junk = st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats() \
    | st.text(max_size=8) | st.lists(st.integers(), max_size=2)


@given(st.data())
@settings(max_examples=40, deadline=None, suppress_health_check=list(HealthCheck))
def test_junk_form_values_give_a_download_or_a_note_never_an_exception(data):
    from pages._simulate_core import CUSTOM_INPUTS, DESIGN_INPUTS

    keys = ("aircraft", "ground_station", *CUSTOM_INPUTS, *DESIGN_INPUTS)
    values = _simulate(**{k: data.draw(_junk) for k in data.draw(
        st.lists(st.sampled_from(keys), max_size=4, unique=True))})
    payload, note = jx.simulate_download(values)
    assert isinstance(note, str) and note
    assert payload is None or payload["filename"].endswith(".zip")
    texts = {**DEFAULT_TEXTS, **{k: data.draw(_junk) for k in data.draw(
        st.lists(st.sampled_from(sorted(DEFAULT_TEXTS)), max_size=3, unique=True))}}
    payload, note = jx.sizing_download(texts)
    assert isinstance(note, str) and note
    assert payload is None or payload["filename"].endswith(".zip")
