"""The Design study page in headless Chromium: a study runs in the background (the job layer's
fake study, then a tiny real one), its recommendation, maps, Pareto plot and CSV appear, and the
Runs page lists it."""

from __future__ import annotations

import pytest

from .conftest import click, screenshot, severe_logs, text_of
from .test_jobs_pages import wait_download, wait_until

FAKE = ("/study?kind=selftest_design_study&wing_loading=4:15:5.5&wingspan=3:5:2"
        "&winds=0,6&flights=10&round_flights=2&sleep_ms=20")


def test_a_study_runs_and_shows_its_recommended_design(app_duo):
    duo = app_duo
    duo.wait_for_page(duo.server_url + FAKE)
    duo.wait_for_element("#study-run")
    wait_until(lambda: duo.find_element("#study-run").is_enabled(), 20, "Run enabled")
    click(duo, "#study-run")
    duo.wait_for_element("#study-recommended-card", timeout=90)
    assert "Recommended design" in duo.find_element("#study-recommended-card").text
    assert "wingspan d = 3 m" in duo.find_element("#study-recommended-card").text
    summary = duo.find_element("#study-summary").text
    assert "flights flown" in summary and "saved" in summary
    wait_until(lambda: "Landing success" in text_of(duo, "#study-map"), 20,
               "the landing-success map")
    wait_until(lambda: "Pareto" in text_of(duo, "#study-pareto")
               and "P_g" in text_of(duo, "#study-analytic-map"), 20, "the other figures")
    href = duo.find_element("#study-simulate-link").get_attribute("href")
    assert "/simulate?" in href and "design.wingspan_m=3" in href
    assert "run=" in duo.driver.current_url
    screenshot(duo, "design-study")
    click(duo, "#study-download-button")
    status = wait_until(lambda: (t := duo.find_element("#study-download-status").text)
                        and ".csv" in t and t, 20, "the download's status line")
    rows = wait_download(duo, status.split(":")[0])
    assert len(rows) == 6 and "landed_ci_low" in rows[0]
    assert severe_logs(duo) == []
    duo.wait_for_page(duo.server_url + "/runs")
    wait_until(lambda: "selftest_design_study" in duo.find_element("body").text, 20,
               "the study on the Runs page")


def test_a_bad_range_is_reported_beside_its_field(app_duo):
    duo = app_duo
    duo.wait_for_page(duo.server_url + "/study?wingspan=5:1:1")
    wait_until(lambda: "reversed" in duo.find_element("#study-wingspan-feedback").text, 20,
               "the wingspan's message")
    assert not duo.find_element("#study-run").is_enabled()


def test_a_tiny_real_study_flies(app_duo):
    from pages._jobs_ui import kind_problem

    field, message = kind_problem("design_study", {"wingspan": 3, "flights": 1, "wind": [4]})
    if field is not None:
        pytest.fail(message)
    duo = app_duo
    duo.wait_for_page(duo.server_url + "/study?wing_loading=6&wingspan=3:5:2&winds=4&flights=1"
                      "&round_flights=1&threshold=50")
    wait_until(lambda: duo.find_element("#study-run").is_enabled(), 20, "Run enabled")
    click(duo, "#study-run")
    duo.wait_for_element("#study-summary", timeout=180)
    wait_until(lambda: "Landing success" in text_of(duo, "#study-map"), 20,
               "the landing-success map")
    assert "2 designs, 2 feasible" in text_of(duo, "#study-summary")
    screenshot(duo, "design-study-real")


def test_a_study_over_two_intensities_shows_its_envelope(app_duo):
    duo = app_duo
    duo.wait_for_page(duo.server_url + FAKE.replace("winds=0,6", "winds=0").replace(
        "flights=10", "flights=4") + "&disturbance=dryden&turbulence=5,severe")
    wait_until(lambda: duo.find_element("#study-run").is_enabled(), 20, "Run enabled")
    click(duo, "#study-run")
    duo.wait_for_element("#study-summary", timeout=90)
    wait_until(lambda: "Landing envelope" in text_of(duo, "#study-envelope"), 20,
               "the landing envelope")
    assert "Dryden intensity W20 [m/s]" in text_of(duo, "#study-envelope")
    assert "at every one" in duo.find_element("#study-summary").text
    assert "edge W20 [m/s]" in duo.find_element("#study-table").text
    screenshot(duo, "design-study-envelope")
    assert severe_logs(duo) == []


SMALL = FAKE.replace("flights=10&round_flights=2", "flights=5&round_flights=5")

FIELD_FITS = """
const input = document.getElementById(arguments[0]);
return {value: input.value, scroll: input.scrollWidth, client: input.clientWidth};
"""
TABLE_FITS = """
const box = document.querySelector('#study-table .dash-spreadsheet-container');
const heads = [...document.querySelectorAll('#study-table th.dash-header')]
  .filter(h => h.offsetParent !== null).map(h => h.innerText.trim());
return {scroll: box.scrollWidth, client: box.clientWidth, heads: heads};
"""
TICKS = ("return [...document.querySelectorAll('#study-pareto .xtick text')]"
         ".map(t => t.textContent);")


def test_the_study_card_states_a_small_samples_verdict_without_an_unsupported_margin(app_duo):
    # 5 flights x 2 winds: 10 of 10 landed, a 95 % interval of 72-100 %, below the 98 %
    duo = app_duo
    duo.wait_for_page(duo.server_url + SMALL)
    wait_until(lambda: duo.find_element("#study-run").is_enabled(), 20, "Run enabled")
    click(duo, "#study-run")
    duo.wait_for_element("#study-recommended-card", timeout=90)
    card = duo.find_element("#study-recommended-card").text
    assert "landed on the rails in 10 of 10 flights: 100 % (95 % interval 72.2 % to 100 %)" \
        in card
    assert "verdict: meets the 98 % landing threshold, decided by the full campaign" in card
    assert "margin to the threshold: not supported" in card and "margin +" not in card
    assert "land 98 %" not in duo.find_element("#study-summary").text
    # the table's key columns fit the results column: no sideways scrolling
    duo.wait_for_element("#study-designs-table", timeout=20)
    table = duo.driver.execute_script(TABLE_FITS)
    assert table["scroll"] <= table["client"], table
    assert {"#", "P_g [W]", "landed", "CI low", "CI high", "verdict"} <= set(table["heads"])
    assert "v/v*" not in table["heads"]  # behind the column chooser
    # the Pareto plot's log axis: whole values, not the first digit of each minor step
    ticks = wait_until(lambda: duo.driver.execute_script(TICKS), 20, "the Pareto ticks")
    assert "1,000" in ticks and not any(len(t) == 1 for t in ticks), ticks
    screenshot(duo, "design-study-small-sample")
    assert severe_logs(duo) == []


def test_range_fields_are_readable_and_every_fields_error_shows_at_once(app_duo):
    duo = app_duo
    duo.wait_for_page(duo.server_url + "/study")
    duo.wait_for_element("#study-wingspan")
    field = duo.driver.execute_script(FIELD_FITS, "study-wingspan")
    assert field["value"] == "1.5:10:2.125" and field["scroll"] <= field["client"], field
    duo.wait_for_page(duo.server_url + "/study?flights=&wing_loading=0:16:3&rail_length=-1")
    wait_until(lambda: "is empty" in text_of(duo, "#study-flights-feedback"), 20,
               "the flights' message")
    wait_until(lambda: "wing loading w_l = 0 kg/m² is not allowed" in text_of(
        duo, "#study-wing_loading-feedback"), 20, "the wing loading's message beside it")
    assert "rail length L = -1 m is not allowed" in text_of(duo, "#study-rail_length-feedback")
    assert not duo.find_element("#study-run").is_enabled()
    duo.wait_for_page(duo.server_url + "/study?wingspan=1:20:0.5&wing_loading=2:20:1")
    wait_until(lambda: "the grid has 741 designs" in text_of(duo, "#study-wingspan-feedback"),
               20, "the grid's count")
    screenshot(duo, "design-study-errors")
