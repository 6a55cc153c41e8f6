"""Every view of the ground as the browser draws it (issue 29): the Simulate page's top view and
3-D path of a full cycle, and the Landing campaign's touch-down points, all seen from above with
+Y (to the right of the take-off) down the screen; the take-off's time series marks the winch's
peak."""

from __future__ import annotations

from .conftest import click, screenshot, severe_logs
from .test_jobs_pages import SELFTEST, finish, query, wait_until

#: (value, height on the screen) of each Y tick label of a 2-D figure's subplot, from the SVG
#: plotly.js drew (its minus sign is U+2212); arguments: the graph, the subplot, its y axis
Y_TICKS = """
const gd = document.querySelector(arguments[0] + ' .js-plotly-plot');
return Array.from(gd.querySelectorAll('.subplot.' + arguments[1] + ' .yaxislayer-above .'
                                      + arguments[2] + 'tick'))
  .map(g => [parseFloat(g.textContent.replace('\\u2212', '-')),
             g.getBoundingClientRect().top]);
"""

#: the 3-D scene as rendered: the bounds WebGL draws (low corner, high corner; a flipped axis
#: runs high to low), the camera's eye
SCENE = """
const gd = document.querySelector(arguments[0] + ' .js-plotly-plot');
const scene = gd._fullLayout.scene._scene;
return {bounds: scene.glplot.bounds, eye: gd._fullLayout.scene.camera.eye,
        title: gd._fullLayout.title.text};
"""


def _y_down(ticks) -> bool:
    """A larger Y is lower on the screen, for every pair of tick labels."""
    ticks = sorted(ticks)
    return len(ticks) >= 2 and all(a[1] < b[1] for a, b in zip(ticks, ticks[1:], strict=False))


def test_the_top_view_and_the_3d_path_of_a_full_cycle_agree(app_duo, job_service):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + "/simulate?mode=flight")
    wait_until(lambda: duo.find_element("#sim-run").get_attribute("disabled") is None, 15,
               "Run enabled")
    click(duo, "#sim-run")
    run_id = wait_until(lambda: query(duo).get("run"), 10, "the run id in the link")
    assert finish(job_service, run_id, timeout=120)["status"] == "succeeded"
    duo.wait_for_contains_text("#sim-topview .gtitle", "Top view", timeout=30)
    duo.wait_for_element("#sim-path .gl-container, #sim-path canvas", timeout=20)
    # the top view: +Y down in the circuit and in the close-up, and it says so
    for subplot, yaxis in (("xy", "y"), ("x2y2", "y2")):
        ticks = duo.driver.execute_script(Y_TICKS, "#sim-topview", subplot, yaxis)
        assert _y_down(ticks), (subplot, ticks)
    # the 3-D path: Y flipped as rendered (X and the height not), so that from above it is the
    # top view; seen from behind the take-off (-X) and above
    scene = wait_until(lambda: duo.driver.execute_script(SCENE, "#sim-path"), 10, "the scene")
    low, high = scene["bounds"]
    assert low[0] < high[0] and low[1] > high[1] and low[2] < high[2], scene["bounds"]
    assert scene["eye"]["x"] < 0 and scene["eye"]["z"] > 0
    # and each says how it is drawn
    assert "seen from above" in duo.find_element("#sim-topview .gtitle").text
    assert "Y axis flipped as in the top view" in scene["title"]
    assert "X and Y to scale" in scene["title"]
    # the take-off's time series marks the winch's peak and says what the winch does
    wait_until(lambda: duo.driver.execute_script(
        "return Array.from(document.querySelectorAll('#sim-takeoff .annotation-text'))"
        ".some(e => e.textContent.startsWith('Winch peak'))"), 10, "the winch's peak marked")
    screenshot(duo, "simulate_cycle_plan_views")
    assert severe_logs(duo) == []


def test_the_campaigns_touchdown_points_have_y_down(app_duo):
    duo = app_duo
    duo.wait_for_page(url=duo.server_url + SELFTEST + "&flights=6&sleep_ms=5")
    click(duo, "#cmp-run")
    duo.wait_for_contains_text("#cmp-job-status", "Finished", timeout=30)
    duo.wait_for_contains_text("#cmp-touchdown .gtitle", "Fig. 20.11", timeout=10)
    ticks = duo.driver.execute_script(Y_TICKS, "#cmp-touchdown", "xy", "y")
    assert _y_down(ticks), ticks
    assert "seen from above" in duo.find_element("#cmp-touchdown .gtitle").text
    assert severe_logs(duo) == []
