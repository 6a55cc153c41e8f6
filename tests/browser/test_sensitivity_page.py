"""The Sensitivity page in headless Chromium: the sizing's indices, bands and map are drawn on
opening; a bad range is marked beside its field; a small Morris screening runs as a job and
draws its mu*-sigma plot; the link carries the inputs."""

from __future__ import annotations

from urllib.parse import parse_qs, urlparse

from selenium.webdriver.common.keys import Keys

from .conftest import click, screenshot, severe_logs, text_of, wait_until


def _traces(duo, graph: str) -> int:
    return duo.driver.execute_script(
        "const gd = document.querySelector(arguments[0]);"
        "return gd && gd.data ? gd.data.length : 0;", f"#{graph} .js-plotly-plot")


def test_the_page_computes_on_opening_and_marks_a_bad_range(app_duo):
    app_duo.wait_for_page(url=app_duo.server_url + "/sensitivity?samples=1024")
    wait_until(lambda: "designs sized" in text_of(app_duo, "#sen-headline"), 60, "indices")
    assert "12,288 designs sized" in text_of(app_duo, "#sen-headline")
    assert _traces(app_duo, "sen-indices") == 10
    assert _traces(app_duo, "sen-fig204") == 8
    wait_until(lambda: _traces(app_duo, "sen-map") == 1, 30, "the map")
    table = text_of(app_duo, "#sen-t201-table")
    assert "added on-board mass dm [kg]" in table and "chapter inside the band" in table
    area = app_duo.find_element("#sen-vary")
    area.send_keys(Keys.CONTROL, "a")
    area.send_keys(Keys.DELETE)
    area.send_keys("drag-coefficient=0.2:0.1")
    app_duo.find_element("#sen-sseed").click()          # leave the area: its text is sent
    wait_until(lambda: "is not allowed" in text_of(app_duo, "#sen-vary-feedback"), 20,
                "the message beside the range")
    assert "reversed" in text_of(app_duo, "#sen-vary-feedback")
    query = parse_qs(urlparse(app_duo.driver.current_url).query)
    assert query["vary"] == ["drag-coefficient=0.2:0.1"] and query["samples"] == ["1024"]
    screenshot(app_duo, "sensitivity")
    assert not severe_logs(app_duo)


def test_a_small_screening_runs_and_draws_its_plot(app_duo):
    app_duo.wait_for_page(url=app_duo.server_url + "/sensitivity?samples=1024&factors=mass,wind"
                          "&trajectories=2&flights=1")
    wait_until(lambda: "= 6 points x 1 flights = 6 flights" in text_of(app_duo,
                                                                        "#scr-availability"),
                30, "the stated flights")
    click(app_duo, "#scr-run")
    wait_until(lambda: "6 of 6 flights" in text_of(app_duo, "#scr-outcome"), 240,
                "the screening")
    assert _traces(app_duo, "scr-figure") == 3         # two factors and the sigma = mu* line
    assert "aircraft mass" in text_of(app_duo, "#scr-morris-table")
    assert "run" in parse_qs(urlparse(app_duo.driver.current_url).query)
    screenshot(app_duo, "sensitivity_screening")
