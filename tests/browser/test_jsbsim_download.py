"""'Download as a JSBSim aircraft' in the browser: the Sizing page's button saves the design's
zip, and the Simulate page's the preset's."""

from __future__ import annotations

import time
import zipfile
from pathlib import Path

from .conftest import click, screenshot, severe_logs


def _downloaded(duo, name: str) -> Path:
    target = Path(duo.download_path) / name
    deadline = time.time() + 20
    while not target.exists() and time.time() < deadline:
        time.sleep(0.1)
    assert target.exists(), f"no download in {list(Path(duo.download_path).iterdir())}"
    return target


def test_the_jsbsim_buttons_download_the_aircraft_folder(app_duo):
    app_duo.wait_for_page(url=app_duo.server_url + "/sizing?wingspan_m=5")
    app_duo.wait_for_element("#sz-results-table")
    click(app_duo, "#sz-jsbsim-button")
    app_duo.wait_for_contains_text("#sz-jsbsim-note", "Downloaded awe_ltol_design_5m.zip",
                                   timeout=20)
    with zipfile.ZipFile(_downloaded(app_duo, "awe_ltol_design_5m.zip")) as zf:
        names = set(zf.namelist())
        xml = zf.read("awe_ltol_design_5m/awe_ltol_design_5m.xml").decode()
    assert names == {"awe_ltol_design_5m/awe_ltol_design_5m.xml",
                     "awe_ltol_design_5m/README.md", "awe_ltol_design_5m/flat_planet.xml"}
    assert '<fdm_config name="awe_ltol_design_5m"' in xml
    screenshot(app_duo, "sizing_jsbsim_download")

    app_duo.wait_for_page(url=app_duo.server_url + "/simulate?aircraft=light")
    app_duo.wait_for_element("#sim-jsbsim-button")
    click(app_duo, "#sim-jsbsim-button")
    app_duo.wait_for_contains_text("#sim-jsbsim-note", "Downloaded awe_ltol_light.zip",
                                   timeout=20)
    assert zipfile.is_zipfile(_downloaded(app_duo, "awe_ltol_light.zip"))
    screenshot(app_duo, "simulate_jsbsim_download")
    assert severe_logs(app_duo) == []
