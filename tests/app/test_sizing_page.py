"""The Sizing page's logic: validation, results, infeasible designs in words, the link."""

from __future__ import annotations

import math

import pytest
from dash import no_update

from pages._forms import DEFAULT_TEXTS, preset_texts
from pages._sizing_core import RESULT_ROWS, ground_power_terms, sizing_view
from sizing import size
from sizing.reference import TABLE_20_1_INPUTS

INFEASIBLE = {**DEFAULT_TEXTS, "battery_energy_density_Wh_kg": "2"}


def sizing_page():
    """The page module as Dash loads it (it registers itself, so an app must exist)."""
    import sys

    from web.app import create_app

    create_app()
    return sys.modules["pages.sizing"]


def test_defaults_are_table_201_aircraft_2():
    view = sizing_view(DEFAULT_TEXTS)
    assert view.valid and view.feasible
    assert view.outputs["ground_power_W"] == pytest.approx(31e3, rel=0.02)
    assert view.outputs["added_mass_kg"] == pytest.approx(5.0, rel=0.02)
    assert view.preset == "table201-2"
    assert view.query == ""


@pytest.mark.parametrize("form", ["expanded", "factored"])
def test_ground_power_terms_add_up_to_eq_20_4(form):
    view = sizing_view(DEFAULT_TEXTS, form)
    terms = ground_power_terms(view.outputs, view.inputs, form)
    assert sum(terms.values()) == pytest.approx(view.outputs["ground_power_W"], rel=1e-12)
    assert any("½" in k for k in terms) == (form == "factored")


def test_factored_form_is_in_the_link_and_lowers_ground_power():
    expanded, factored = sizing_view(DEFAULT_TEXTS), sizing_view(DEFAULT_TEXTS, "factored")
    assert factored.outputs["ground_power_W"] < expanded.outputs["ground_power_W"]
    assert factored.query == "?form=factored"
    assert sizing_view({**DEFAULT_TEXTS, "wingspan_m": "20"}).query == "?wingspan_m=20"


def test_invalid_field_is_named_and_blocks_the_results():
    view = sizing_view({**DEFAULT_TEXTS, "wingspan_m": "-3"})
    assert not view.valid
    assert view.errors["wingspan_m"].startswith("d = -3 is not allowed")
    assert all(m is None for n, m in view.errors.items() if n != "wingspan_m")
    assert view.query == "?wingspan_m=-3"  # the link keeps what was typed


def test_infeasible_design_is_explained_in_words():
    view = sizing_view(INFEASIBLE)
    assert view.valid and not view.feasible
    assert "no added mass dm satisfies Eq. (20.8)" in view.explanation
    assert "nan" not in view.explanation.lower()
    assert "2 Wh/kg" in view.explanation


def test_results_table_never_shows_nan():
    page = sizing_page()
    for texts in (DEFAULT_TEXTS, INFEASIBLE):
        shown = str(page.results_table(sizing_view(texts))).lower()
        assert "nan" not in shown
    infeasible = str(page.results_table(sizing_view(INFEASIBLE)))
    assert infeasible.count("infeasible") >= 8 and "Infeasible design." in infeasible
    assert len(RESULT_ROWS) == 14


def test_callback_body_outputs():
    page = sizing_page()
    invalid, feedback, results, terms, notice, query, link, status = page.update_view(
        preset_texts("table201-1"), "expanded", initial=True)
    assert not any(invalid) and not any(feedback) and notice is None
    assert "aircraft 1" in status and link == "/sizing?wingspan_m=5&viscous_friction_kg_s=0.1"
    # a bad value while typing: message beside the field, the last results stay, a notice
    bad = {**DEFAULT_TEXTS, "aspect_ratio": "x"}
    invalid, feedback, results, terms, notice, *_ = page.update_view(bad, "expanded", False)
    i = page.FIELD_NAMES.index("aspect_ratio")
    assert invalid[i] and "AR is not a number" in feedback[i]
    assert results is no_update and terms is no_update
    assert "last valid inputs" in str(notice)
    # the same value from a link on first load: no results yet, said so
    _, _, results, _, notice, *_ = page.update_view(bad, "expanded", True)
    assert "No results" in str(results) and "fix the marked input" in str(notice)


def test_table201_component_has_the_chapters_values_beside_ours():
    page = sizing_page()
    from sizing.compare import table201_comparison

    text = str(page.table201_component(table201_comparison()))
    for printed in ("124", "428", "1200", "15.7", "37.5"):
        assert f"'{printed}'" in text
    assert "nan" not in text.lower()


def test_every_preset_is_feasible_and_sized_like_the_model():
    for preset in ("table201-1", "table201-3", "table202-light", "table202-heavy"):
        view = sizing_view(preset_texts(preset))
        assert view.feasible and view.preset == preset
    ref = size(TABLE_20_1_INPUTS["Aircraft 3"])
    view = sizing_view(preset_texts("table201-3"))
    assert math.isclose(view.outputs["onboard_power_W"], float(ref.onboard_power_W))


def test_table_201_differences_never_read_minus_zero():
    """A difference that rounds to zero is 0.0 %, not -0.0 %; the others keep their sign."""
    from dash import html

    from sizing.compare import table201_comparison

    page = sizing_page()
    table = page.table201_component(table201_comparison())
    cells = []

    def walk(node):
        if isinstance(node, html.Td):
            cells.append(str(node.children))
        for child in getattr(node, "children", None) or []:
            if not isinstance(child, str):
                walk(child)

    walk(table)
    diffs = [c for c in cells if c.endswith("%")]
    assert diffs and "0.0 %" in diffs
    assert not [c for c in diffs if c.startswith("-0.0")]
    assert all(c == "0.0 %" or c[0] in "+-" for c in diffs)


def test_the_results_panel_shows_a_spinner_until_the_design_is_sized():
    from dash import dcc

    page = sizing_page()
    layout = page.layout()
    found = []

    def walk(node, inside=False):
        if getattr(node, "id", None) == "sz-results":
            found.append((inside, node.children))
        children = getattr(node, "children", None)
        for child in children if isinstance(children, list) else [children]:
            if child is not None and not isinstance(child, str | int | float):
                walk(child, inside or isinstance(node, dcc.Loading))

    walk(layout)
    (inside, pending), = found
    assert inside  # a dcc.Loading spins while the callback sizes it
    assert "Sizing the design" in str(pending)
