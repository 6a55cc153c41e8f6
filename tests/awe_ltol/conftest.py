"""The notebook's run time, in the suite's closing summary (``tests/awe_ltol/test_notebook.py``
records it)."""

from __future__ import annotations

import pytest

#: the example notebooks run: (path, seconds)
NOTEBOOK_TIMES = pytest.StashKey[list]()


def pytest_configure(config):
    config.stash[NOTEBOOK_TIMES] = []


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    times = config.stash.get(NOTEBOOK_TIMES, [])
    if times:
        terminalreporter.section("example notebooks")
        for path, seconds in times:
            terminalreporter.write_line(f"{path}: executed in {seconds:.1f} s")
