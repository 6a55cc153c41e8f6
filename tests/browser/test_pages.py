"""Every page loads in headless Chromium without console errors; screenshots of each."""

from __future__ import annotations

import pytest

from .conftest import screenshot, severe_logs

PAGES = [
    ("/", "#system-sketch", "overview"),
    ("/sizing", "#sz-results-table", "sizing"),
    ("/design-space", "#ds-map .heatmap, #ds-map .hm", "design_space"),
    ("/design-space?kind=contour&quantity=ground_power_frac&battery_energy_density_Wh_kg=3.5"
     "&spans=1.6,5,10", "#ds-map .contour", "design_space_contour"),
]


@pytest.mark.parametrize(("path", "ready", "name"), PAGES, ids=[p[2] for p in PAGES])
def test_page_loads_without_console_errors(app_duo, path, ready, name):
    app_duo.wait_for_page(url=app_duo.server_url + path)
    app_duo.wait_for_element(ready, timeout=20)
    app_duo.wait_for_no_elements("._dash-loading", timeout=20)
    screenshot(app_duo, name)
    assert severe_logs(app_duo) == []
    if name.startswith("design_space"):
        app_duo.wait_for_contains_text("#ds-summary", "designs")
    nav = app_duo.find_elements(".navbar .nav-link")
    assert [n.text for n in nav] == ["Overview", "Sizing", "Design space", "Simulate",
                                    "Landing campaign", "Design study", "Power & yield",
                                    "Sensitivity", "Runs"]
