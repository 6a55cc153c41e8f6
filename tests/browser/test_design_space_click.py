"""A clicked Design space cell in headless Chromium (issue 29): outlined on the map, its
values rounded to the grid's step, every output of the cell listed (the hover has the main
ones), the rounded values carried into the Simulate form and its outcome; a redrawn map
forgets the click."""

from __future__ import annotations

import re
from urllib.parse import parse_qs, urlparse

from selenium.webdriver.common.action_chains import ActionChains

from .conftest import click, screenshot, severe_logs, text_of
from .test_interaction import type_into
from .test_jobs_pages import wait_until

SHAPES = ("return (document.querySelector('#ds-map .js-plotly-plot').layout.shapes || [])"
          ".length")
CLICKED = re.compile(r"w_l = ([0-9.]+) kg/m², d = ([0-9.]+) m")


def click_cell(duo, dx: int, dy: int) -> tuple[str, str]:
    """Click the map this many pixels from its plot area's centre; the values it reads."""
    plot = duo.find_element("#ds-map .nsewdrag")
    ActionChains(duo.driver).move_to_element_with_offset(plot, dx, dy).click().perform()
    found = wait_until(lambda: CLICKED.search(text_of(duo, "#ds-clicked")), 20,
                       "the clicked design's values")
    return found.group(1), found.group(2)


def test_clicked_values_are_rounded_to_the_grid_marked_and_carried_into_simulate(app_duo):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/design-space")
    duo.wait_for_contains_text("#ds-summary", "10,000 designs (100 × 100)", timeout=30)
    # the default axes are w_l x d: L is held at its 'Other inputs' value, its range not offered
    assert not duo.find_element("#ds-range-L").is_displayed()
    assert "L = 12 m: held fixed on these axes" in text_of(duo, "#ds-range-L-note")
    w_l, d = click_cell(duo, 40, -30)
    # steps of 0.23 kg/m² and 0.19 m on the 100 x 100 grid: one decimal at most, no float tail
    for value in (w_l, d):
        assert re.fullmatch(r"\d+(\.\d)?", value), value
    wait_until(lambda: duo.driver.execute_script(SHAPES) == 3, 10, "the clicked cell's outline")
    # the hover has the main outputs; the panel every one, with its unit
    outputs = text_of(duo, "#ds-clicked-outputs")
    assert re.search(r"climb thrust F_T = [0-9.]+ N", outputs), outputs
    assert "v* (m alone) = " in outputs and "wing area A = " in outputs
    screenshot(duo, "design_space_clicked")
    # a redrawn map (another grid) has no outline and the hint is back
    type_into(duo, "#ds-nx", "60")
    duo.wait_for_contains_text("#ds-summary", "6,000 designs (60 × 100)", timeout=30)
    wait_until(lambda: "Click a design" in text_of(duo, "#ds-clicked"), 20, "the hint again")
    assert duo.driver.execute_script(SHAPES) == 0
    w_l, d = click_cell(duo, 40, -30)
    href = duo.find_element("#ds-simulate-takeoff").get_attribute("href")
    query = {k: v[0] for k, v in parse_qs(urlparse(href).query).items()}
    assert query["design.wing_loading_kg_m2"] == w_l and query["design.wingspan_m"] == d
    # into the Simulate form as they were shown, and flown with them
    duo.wait_for_page(url=href)
    duo.wait_for_element("#sim-design-wing_loading_kg_m2", timeout=20)
    assert duo.find_element("#sim-design-wing_loading_kg_m2").get_attribute("value") == w_l
    assert duo.find_element("#sim-design-wingspan_m").get_attribute("value") == d
    type_into(duo, "#sim-duration", "1")
    wait_until(lambda: duo.find_element("#sim-run").get_attribute("disabled") is None, 20,
               "Run enabled")
    click(duo, "#sim-run")
    duo.wait_for_contains_text("#sim-outcome-alert", "Outcome:", timeout=90)
    outcome = text_of(duo, "#sim-outcome-alert")
    assert f"d = {d} m" in outcome and f"w_l = {w_l} kg/m²" in outcome, outcome
    assert severe_logs(duo) == []
