"""Budgets on the Design space page in headless Chromium: the link's budgets are drawn, typed
in kW as the map shows the powers, and the map's axes stay on the grid."""

from __future__ import annotations

from .conftest import screenshot, severe_logs, text_of
from .test_jobs_pages import wait_until

Y_RANGE = "return document.querySelector('#ds-map .js-plotly-plot')._fullLayout.yaxis.range"


def test_budgets_from_the_link_draw_their_boundaries_and_the_solved_curve(app_duo):
    duo = app_duo
    duo.wait_for_page(duo.server_url + "/design-space?b_pg=30&b_pob=10&nx=60&ny=60")
    def legend() -> str:
        return text_of(duo, "#ds-map")

    wait_until(lambda: "largest wing loading" in legend() and "P_ob = 10 kW" in legend()
               and "P_g = 30 kW" in legend(), 30, "the budgets and the solved curve")
    assert duo.find_element("#ds-b_pg").get_attribute("value") == "30"
    unit = duo.find_element("#ds-b_pg").find_element("xpath", "..").text
    assert "kW" in unit
    # the wingspan axis holds the grid (1 to 20 m on 60 points), not 0
    low, high = duo.driver.execute_script(Y_RANGE)
    step = 19 / 59
    assert abs(low - (1 - step / 2)) < 1e-6 and abs(high - (20 + step / 2)) < 1e-6
    screenshot(duo, "design-space-budgets")
    assert severe_logs(duo) == []
