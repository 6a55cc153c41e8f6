"""Budgets on the Design space page in headless Chromium: the link's budgets are drawn."""

from __future__ import annotations

from .conftest import screenshot, severe_logs, text_of
from .test_jobs_pages import wait_until


def test_budgets_from_the_link_draw_their_boundaries_and_the_solved_curve(app_duo):
    duo = app_duo
    duo.wait_for_page(duo.server_url + "/design-space?b_pg=30000&b_pob=10000&nx=60&ny=60")
    def legend() -> str:
        return text_of(duo, "#ds-map")

    wait_until(lambda: "largest wing loading" in legend() and "P_ob = 10000 W" in legend()
               and "P_g = 30000 W" in legend(), 30, "the budgets and the solved curve")
    assert duo.find_element("#ds-b_pg").get_attribute("value") == "30000"
    screenshot(duo, "design-space-budgets")
    assert severe_logs(duo) == []
