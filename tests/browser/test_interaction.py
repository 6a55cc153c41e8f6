"""Inputs change what is shown, links round-trip, bad values are reported, CSV arrives."""

from __future__ import annotations

import csv
import time
from pathlib import Path
from urllib.parse import parse_qs, urlparse

import pytest
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.keys import Keys

from pages._forms import DEFAULT_TEXTS
from pages._sizing_core import sizing_view
from sizing.model import OUTPUT_NAMES
from sizing.sweep import INPUT_NAMES

from .conftest import click, screenshot, severe_logs


def type_into(duo, selector, text):
    elem = duo.find_element(selector)
    elem.send_keys(Keys.CONTROL, "a")
    elem.send_keys(Keys.DELETE)
    elem.send_keys(text, Keys.ENTER)


def search_params(duo):
    return {k: v[0] for k, v in parse_qs(urlparse(duo.driver.current_url).query).items()}


def ground_power_text(texts):
    return f"{sizing_view(texts).outputs['ground_power_W'] / 1e3:.4g}"


def test_sizing_input_changes_results_and_link(app_duo):
    app_duo.wait_for_page(url=app_duo.server_url + "/sizing")
    app_duo.wait_for_contains_text("#sz-results-table", ground_power_text(DEFAULT_TEXTS))
    type_into(app_duo, "#sz-wingspan_m", "20")
    expected = ground_power_text({**DEFAULT_TEXTS, "wingspan_m": "20"})
    app_duo.wait_for_contains_text("#sz-results-table", expected, timeout=10)
    app_duo.wait_for_text_to_equal("#sz-link", "/sizing?wingspan_m=20")
    assert search_params(app_duo) == {"wingspan_m": "20"}
    # a bad value: message beside the field, the last results stay with a notice
    type_into(app_duo, "#sz-aspect_ratio", "-3")
    app_duo.wait_for_contains_text("#sz-aspect_ratio-feedback", "AR = -3 is not allowed")
    assert "is-invalid" in app_duo.find_element("#sz-aspect_ratio").get_attribute("class")
    app_duo.wait_for_contains_text("#sz-notice", "last valid inputs")
    assert expected in app_duo.find_element("#sz-results-table").text
    screenshot(app_duo, "sizing_invalid_input")
    type_into(app_duo, "#sz-aspect_ratio", "10")
    app_duo.wait_for_text_to_equal("#sz-notice", "")
    assert severe_logs(app_duo) == []


def test_sizing_preset_fills_every_field_and_tooltips_name_symbol_and_equation(app_duo):
    app_duo.wait_for_page(url=app_duo.server_url + "/sizing")
    app_duo.wait_for_element("#sz-results-table")
    label = app_duo.find_element("#sz-label-viscous_friction_kg_s")
    ActionChains(app_duo.driver).move_to_element(label).perform()
    app_duo.wait_for_contains_text(".tooltip", "c_v: viscous friction of the linear motion "
                                   "system [kg/s]. Enters F_v = c_v v*, Eq. (20.4).")
    app_duo.select_dcc_dropdown("#sz-preset", value="Table 20.2, heavy aircraft (8 kg/m²)")
    app_duo.wait_for_contains_text("#sz-preset-status", "heavy aircraft", timeout=10)
    assert app_duo.find_element("#sz-wing_loading_kg_m2").get_attribute("value") == "8"
    assert app_duo.find_element("#sz-wingspan_m").get_attribute("value") == "1.68"
    assert app_duo.find_element("#sz-viscous_friction_kg_s").get_attribute("value") == "0.6"
    assert severe_logs(app_duo) == []


def test_sizing_link_round_trips_and_infeasible_is_explained(app_duo):
    url = app_duo.server_url + "/sizing?battery_energy_density_Wh_kg=2&form=factored"
    app_duo.wait_for_page(url=url)
    app_duo.wait_for_contains_text("#sz-infeasible", "no added mass dm satisfies Eq. (20.8)")
    table = app_duo.find_element("#sz-results-table").text
    assert "infeasible" in table and "nan" not in table.lower()
    checked = app_duo.find_element("#sz-form input[value='factored']")
    assert checked.is_selected()
    screenshot(app_duo, "sizing_infeasible")
    type_into(app_duo, "#sz-target_height_m", "50")
    app_duo.wait_for_contains_text("#sz-link", "target_height_m=50")
    assert search_params(app_duo) == {"battery_energy_density_Wh_kg": "2",
                                      "target_height_m": "50", "form": "factored"}
    app_duo.driver.refresh()  # the address bar alone restores the design
    app_duo.wait_for_element("#sz-results-table")
    assert app_duo.find_element("#sz-target_height_m").get_attribute("value") == "50"
    assert app_duo.find_element("#sz-form input[value='factored']").is_selected()
    assert severe_logs(app_duo) == []


def test_bad_link_values_are_reported_beside_their_inputs(app_duo):
    app_duo.wait_for_page(url=app_duo.server_url + "/sizing?wingspan_m=abc&zoom=1&form=half")
    app_duo.wait_for_contains_text("#sz-wingspan_m-feedback", "d is not a number: 'abc'")
    app_duo.wait_for_contains_text("#sz-form-feedback", "form='half' in the link is not")
    app_duo.wait_for_contains_text("#sz-notice", "No results yet")
    assert "zoom" in app_duo.find_element("#sz-link-notes").text
    assert app_duo.find_element("#sz-table201-table")  # the rest of the page is there
    screenshot(app_duo, "sizing_bad_link")
    app_duo.wait_for_page(
        url=app_duo.server_url + "/design-space?nx=abc&spans=1,x&axes=wl-L&preset=big")
    app_duo.wait_for_contains_text("#ds-nx-feedback", "grid points along x is not a number")
    app_duo.wait_for_contains_text("#ds-spans-feedback", "d is not a number")
    app_duo.wait_for_contains_text("#ds-notice", "No map yet")
    assert "is-invalid" in app_duo.find_element("#ds-nx").get_attribute("class")
    app_duo.wait_for_contains_text("#ds-preset-feedback", "preset='big' in the link is not")
    assert app_duo.find_element("#ds-preset-feedback").is_displayed()
    screenshot(app_duo, "design_space_bad_link")
    assert severe_logs(app_duo) == []


def test_design_space_link_round_trip_and_input_changes_the_map(app_duo):
    url = app_duo.server_url + ("/design-space?axes=wl-L&nx=30&ny=20&quantity=added_mass_kg"
                                "&battery_energy_density_Wh_kg=3")
    app_duo.wait_for_page(url=url)
    app_duo.wait_for_contains_text("#ds-summary", "600 designs (30 × 20); d = 10 m")
    app_duo.wait_for_contains_text("#ds-summary", "infeasible (grey)")
    app_duo.wait_for_element("#ds-map .hm, #ds-map .heatmaplayer")
    assert "Added on-board mass" in app_duo.find_element("#ds-map .gtitle").text
    # the link changed one of the 'Other inputs', so they are open and it is in view
    assert app_duo.find_element("#ds-battery_energy_density_Wh_kg").is_displayed()
    screenshot(app_duo, "design_space_infeasible")
    type_into(app_duo, "#ds-ny", "25")
    app_duo.wait_for_contains_text("#ds-summary", "750 designs (30 × 25)")
    assert search_params(app_duo) == {"axes": "wl-L", "nx": "30", "ny": "25",
                                      "quantity": "added_mass_kg",
                                      "battery_energy_density_Wh_kg": "3"}
    app_duo.driver.refresh()
    app_duo.wait_for_contains_text("#ds-summary", "750 designs (30 × 25)")
    assert app_duo.find_element("#ds-ny").get_attribute("value") == "25"
    # following the navbar link to this very page keeps page and address bar in step
    app_duo.find_element("#nav-design_space").click()
    time.sleep(0.5)
    assert search_params(app_duo)["ny"] == "25"
    assert app_duo.find_element("#ds-ny").get_attribute("value") == "25"
    assert severe_logs(app_duo) == []


@pytest.mark.parametrize("kind", ["heatmap", "contour"])
def test_design_space_hover_shows_the_main_outputs_and_a_click_every_one(app_duo, kind):
    app_duo.wait_for_page(url=app_duo.server_url + f"/design-space?nx=20&ny=20&kind={kind}")
    app_duo.wait_for_contains_text("#ds-summary", "400 designs")
    plot = app_duo.find_element("#ds-map .nsewdrag")
    ActionChains(app_duo.driver).move_to_element(plot).perform()
    app_duo.wait_for_element("#ds-map .hoverlayer .hovertext", timeout=10)
    text = app_duo.find_element("#ds-map .hoverlayer").text
    for words in ("added mass dm", "ground power P_g", "on-board power P_ob", "ground area A_g",
                  "v* (m + dm)", "kW", "m²", "click the design for all its outputs"):
        assert words in text
    assert "climb thrust F_T" not in text  # one click away
    ActionChains(app_duo.driver).move_to_element(plot).click().perform()
    app_duo.wait_for_element("#ds-clicked-outputs", timeout=15)
    listed = app_duo.find_element("#ds-clicked-outputs").text
    for words in ("P_g / P_m = ", "climb thrust F_T = ", "wing area A = ", "chord c = ",
                  "v* (m alone) = ", " N", " kg", " %"):
        assert words in listed
    assert severe_logs(app_duo) == []


def test_design_space_csv_download_has_the_sweep_columns(app_duo):
    app_duo.wait_for_page(url=app_duo.server_url + "/design-space?nx=12&ny=8&axes=L-d")
    app_duo.wait_for_contains_text("#ds-summary", "96 designs")
    assert not app_duo.find_element("#ds-battery_energy_density_Wh_kg").is_displayed()
    click(app_duo, "#ds-download-button")  # below the first screen since the job panel
    target = Path(app_duo.download_path) / "design_space_L-d_12x8.csv"
    deadline = time.time() + 15
    while not target.exists() and time.time() < deadline:
        time.sleep(0.1)
    assert target.exists(), f"no download in {list(Path(app_duo.download_path).iterdir())}"
    with target.open() as f:
        rows = list(csv.DictReader(f))
    expected = [c for n in INPUT_NAMES for c in ([n, "battery_energy_density_J_kg"]
                                                 if n == "battery_energy_density_Wh_kg" else [n])
                ] + list(OUTPUT_NAMES)
    assert list(rows[0]) == expected and len(rows) == 96
    assert len({r["rail_length_m"] for r in rows}) == 12
    app_duo.wait_for_contains_text("#ds-download-status", "96 designs")
    assert severe_logs(app_duo) == []


def test_navigation_between_pages(app_duo):
    app_duo.wait_for_page(url=app_duo.server_url + "/")
    app_duo.find_element("#nav-design_space").click()
    app_duo.wait_for_contains_text("#ds-summary", "designs", timeout=15)
    app_duo.find_element("#nav-sizing").click()
    app_duo.wait_for_element("#sz-results-table")
    assert urlparse(app_duo.driver.current_url).path == "/sizing"
    assert severe_logs(app_duo) == []
