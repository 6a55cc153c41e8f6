"""The Power & yield page in headless Chromium: a design's link opens it with numbers in the
cards and the three figures drawn; a bad input is marked beside its field; the Sizing page
links here."""

from __future__ import annotations

import re
import shutil
from urllib.parse import parse_qs, urlparse

from selenium.webdriver.common.keys import Keys

from pages._forms import preset_texts
from pages._power_core import power_link

from .conftest import click, screenshot, severe_logs, text_of, wait_until

CARDS = ("energy", "capacity", "rated", "winds", "launches", "launch_limit")


def _type_into(duo, selector, text):
    elem = duo.find_element(selector)
    elem.send_keys(Keys.CONTROL, "a")
    elem.send_keys(Keys.DELETE)
    elem.send_keys(text, Keys.ENTER)


def _search_params(duo):
    return {k: v[0] for k, v in parse_qs(urlparse(duo.driver.current_url).query).items()}


def _drawn(duo, graph: str) -> int:
    """The number of traces plotly drew in the graph (0 before its figure arrives)."""
    return duo.driver.execute_script(
        "const gd = document.querySelector(arguments[0]);"
        "return gd && gd.data ? gd.data.length : 0;", f"#pw-{graph} .js-plotly-plot")


def _wait_for_cards(duo):
    for key in CARDS:
        duo.wait_for_element(f"#pw-card-{key}", timeout=30)
    return {key: text_of(duo, f"#pw-card-{key}") for key in CARDS}


def test_a_design_link_opens_the_page_with_numbers_and_figures(app_duo):
    link = power_link(preset_texts("table201-3"))      # the 20 m wing
    app_duo.wait_for_page(url=app_duo.server_url + link)
    cards = _wait_for_cards(app_duo)
    for key, text in cards.items():
        assert re.search(r"\d", text), (key, text)
    assert "MWh/yr" in cards["energy"] and "%" in cards["capacity"]
    assert "kW" in cards["rated"] and cards["winds"].count(" / ") == 2
    for graph, traces in (("curve", 5), ("distribution", 3), ("budget", 7)):
        assert wait_until(lambda g=graph: _drawn(app_duo, g), 20, graph) == traces
        assert app_duo.find_elements(f"#pw-{graph} .xtitle"), graph
    assert "20 m" in text_of(app_duo, "#pw-design-table")
    app_duo.wait_for_contains_text("#pw-not-simulated", "not simulated")
    app_duo.wait_for_element("#pw-curve-table", timeout=10)
    assert _search_params(app_duo)["design.wingspan_m"] == "20"
    shutil.copy(screenshot(app_duo, "power"), "/tmp/power_page.png")
    assert severe_logs(app_duo) == []


def test_a_bad_input_is_marked_beside_its_field_and_the_results_stay(app_duo):
    app_duo.wait_for_page(url=app_duo.server_url + "/power")
    energy = _wait_for_cards(app_duo)["energy"]
    _type_into(app_duo, "#pw-weibull", "0,2")
    app_duo.wait_for_contains_text("#pw-weibull-feedback", "Weibull A,k", timeout=10)
    assert "is-invalid" in app_duo.find_element("#pw-weibull").get_attribute("class")
    app_duo.wait_for_contains_text("#pw-notice", "last valid inputs")
    assert text_of(app_duo, "#pw-card-energy") == energy
    _type_into(app_duo, "#pw-weibull", "7,2")
    app_duo.wait_for_text_to_equal("#pw-notice", "", timeout=10)
    assert _search_params(app_duo) == {"weibull": "7,2"}
    assert text_of(app_duo, "#pw-card-energy") != energy
    click(app_duo, "#pw-download-button")
    app_duo.wait_for_contains_text("#pw-download-status", "30 winds", timeout=10)
    assert severe_logs(app_duo) == []


def test_the_sizing_page_links_its_design_here(app_duo):
    app_duo.wait_for_page(url=app_duo.server_url + "/sizing?wingspan_m=5")
    app_duo.wait_for_element("#sz-results-table", timeout=20)
    button = app_duo.find_element("#sz-power")
    wait_until(lambda: "design.wingspan_m=5" in (button.get_attribute("href") or ""), 10,
                "the design in the link")
    click(app_duo, "#sz-power")
    _wait_for_cards(app_duo)
    assert _search_params(app_duo) == {"design.wingspan_m": "5"}
    assert "5 m" in text_of(app_duo, "#pw-design-table")
