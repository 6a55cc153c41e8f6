"""Fixtures of the app tests: an inline job service on a fresh SQLite store, and the pages."""

from __future__ import annotations

import sys

import pytest

from jobs import JobService
from jobs.backends import InlineBackend
from jobs.store import Store
from web import app as app_module


@pytest.fixture
def svc(tmp_path):
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    service = JobService(store, InlineBackend(store))
    yield service
    service.close()


@pytest.fixture(scope="module")
def page():
    app_module.create_app()
    return lambda name: sys.modules[f"pages.{name}"]
