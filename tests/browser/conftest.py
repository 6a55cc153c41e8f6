"""Browser tests: dash[testing]'s ``dash_duo`` driving Debian's Chromium headless.

Without chromium and chromedriver the tests skip with the reason printed (``-ra``); under
``CI=true`` a missing browser is a failure instead, so CI cannot pass without running them.
Screenshots of each page go to ``artifacts/screenshots/`` (git-ignored).
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from selenium.webdriver.chrome.options import Options

CHROMIUM = next((p for p in map(shutil.which, ("chromium", "chromium-browser", "google-chrome"))
                 if p), None)
CHROMEDRIVER = shutil.which("chromedriver")
SCREENSHOTS = Path(__file__).resolve().parents[2] / "artifacts" / "screenshots"

# the machine has no network: without the background-networking flags Chromium floods
# refused connections (and logs them)
CHROME_FLAGS = (
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--no-first-run", "--disable-extensions", "--disable-default-apps",
    "--window-size=1400,1000", "--lang=en-GB",
)


def pytest_setup_options():
    """Chrome options for dash_duo (dash.testing's hook; called before the driver starts)."""
    options = Options()
    for flag in CHROME_FLAGS:
        options.add_argument(flag)
    if CHROMIUM:
        options.binary_location = CHROMIUM
    return options


@pytest.fixture(autouse=True)
def _require_browser():
    """Skip (or, with CI=true, fail) when Chromium or ChromeDriver is missing."""
    if CHROMIUM and CHROMEDRIVER:
        return
    missing = " and ".join(n for n, p in (("chromium", CHROMIUM), ("chromedriver", CHROMEDRIVER))
                           if not p)
    reason = (f"browser tests need {missing} (apt-get install chromium chromium-driver); "
              "not found on PATH")
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"CI=true: {reason}", pytrace=False)
    pytest.skip(reason)


@pytest.fixture(scope="session")
def job_service(tmp_path_factory):
    """The job service of the browser tests: the embedded backend (two worker processes, as
    the app runs it) over a SQLite run store in a temporary directory; the test-only
    ``selftest_campaign`` kind registered. Two tiny take-offs warm the workers up (numba's
    compiled step loads from its cache, or is compiled, once per process)."""
    from jobs import JobService, kinds, set_default_service
    from jobs.backends import EmbeddedBackend
    from jobs.store import Store

    kinds.register_selftest_kinds()
    store = Store(f"sqlite:///{tmp_path_factory.mktemp('browser-jobs')}/runs.sqlite")
    service = JobService(store, EmbeddedBackend(store, workers=2))
    set_default_service(service)
    for seed in (1, 2):
        service.submit("takeoff", {"aircraft": "heavy", "duration": 0.1, "seed": seed})
    yield service
    set_default_service(None)
    service.close()


@pytest.fixture
def app_duo(dash_duo, job_service):
    """``dash_duo`` serving a fresh app with the session's job service; downloads go to
    ``dash_duo.download_path``."""
    from web.app import create_app

    dash_duo.start_server(create_app(job_backend=job_service))
    dash_duo.driver.execute_cdp_cmd(
        "Page.setDownloadBehavior", {"behavior": "allow", "downloadPath": dash_duo.download_path})
    return dash_duo


def screenshot(duo, name: str) -> Path:
    """Save the whole page (the window grown to the page's height) as a PNG."""
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    driver = duo.driver
    height = driver.execute_script(
        "return Math.max(document.body.scrollHeight, document.documentElement.scrollHeight)")
    size = driver.get_window_size()
    driver.set_window_size(size["width"], min(int(height) + 120, 6000))
    path = SCREENSHOTS / f"{name}.png"
    driver.save_screenshot(str(path))
    driver.set_window_size(size["width"], size["height"])
    return path


def severe_logs(duo) -> list[dict]:
    """Browser console entries at SEVERE level, minus known benign ones."""
    return [e for e in duo.get_logs() or [] if "favicon.ico" not in e.get("message", "")]


def click(duo, selector: str) -> None:
    """Click an element wherever it is on the page: this Chromium's own scroll-before-click
    misses elements below the first screen ('element click intercepted'), so the click is
    dispatched by script (the element's own click handlers run as for a user's click)."""
    elem = duo.find_element(selector)
    duo.driver.execute_script("arguments[0].scrollIntoView({block: 'center'}); "
                              "arguments[0].click();", elem)


def wait_until(predicate, timeout: float, what: str):
    """``predicate()``'s first true value, polled every 0.1 s; an AssertionError naming
    ``what`` after ``timeout`` seconds."""
    import time

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def text_of(duo, selector: str) -> str:
    """An element's text, or "" while it is being replaced (a graph or a table re-rendering
    makes the element found a moment ago stale)."""
    from selenium.common.exceptions import NoSuchElementException, StaleElementReferenceException

    try:
        return duo.find_element(selector).text
    except (StaleElementReferenceException, NoSuchElementException):
        return ""


def visible(duo, selector: str) -> bool:
    """Whether an element is displayed (shown, not hidden by its style)."""
    return duo.find_element(selector).is_displayed()
