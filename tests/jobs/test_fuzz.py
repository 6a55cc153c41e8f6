"""Schema fuzzing of the HTTP API from its own OpenAPI document (schemathesis, in-process).

The app's backend only records the chunks it is given (submitted jobs stay queued), so the fuzzer
exercises validation, the store and every endpoint without running the sweeps it generates.
The schema is loaded at import (schemathesis' lazy fixture loader does not work with pytest 9).
"""

from __future__ import annotations

import shutil
import tempfile

import flask
import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis.checks import not_a_server_error

from jobs import JobService
from jobs.backends import InlineBackend
from jobs.http import create_blueprint
from jobs.store import Store

_DIR = tempfile.mkdtemp(prefix="awe-jobs-fuzz-")
_STORE = Store(f"sqlite:///{_DIR}/runs.sqlite")
_APP = flask.Flask("jobs-fuzz")
_APP.register_blueprint(create_blueprint(JobService(_STORE, InlineBackend(_STORE, run=False))))
schema = schemathesis.openapi.from_wsgi("/api/openapi.json", _APP)


@pytest.fixture(scope="module", autouse=True)
def _cleanup():
    yield
    _STORE.dispose()
    shutil.rmtree(_DIR, ignore_errors=True)


@schema.parametrize()
@settings(max_examples=40, deadline=None, suppress_health_check=list(HealthCheck))
def test_no_server_errors(case):
    case.call_and_validate(checks=[not_a_server_error])
