"""No 5xx on junk: Dash's callback route and the page routes answer 400 or 200, never 500."""

from __future__ import annotations

import json

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from web import app as app_module

_APP = app_module.create_app(None, auth=None)
_CLIENT = _APP.server.test_client()
_CLIENT.get("/")  # Dash fills its callback map on the first request
OUTPUTS = sorted(_APP.callback_map)

json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**12, 10**12) | st.floats(allow_nan=False)
    | st.text(max_size=20),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner,
                                                                max_size=4),
    max_leaves=12)


@given(json_values)
@settings(max_examples=80, deadline=None, suppress_health_check=list(HealthCheck))
def test_junk_callback_bodies_are_400(body):
    res = _CLIENT.post("/_dash-update-component", data=json.dumps(body),
                       content_type="application/json")
    assert res.status_code in (200, 204, 400), (res.status_code, body)


@given(st.sampled_from(OUTPUTS), st.data())
@settings(max_examples=120, deadline=None, suppress_health_check=list(HealthCheck))
def test_a_known_callback_with_junk_values_is_not_a_500(output, data):
    spec = _APP.callback_map[output]
    inputs = [{**i, "value": data.draw(json_values)} if isinstance(i, dict) else i
              for i in spec["inputs"]]
    state = [{**i, "value": data.draw(json_values)} if isinstance(i, dict) else i
             for i in spec.get("state") or []]
    parts = output.strip(".").split("...") if output.startswith("..") else [output]
    outputs = [{"id": p.rsplit(".", 1)[0], "property": p.rsplit(".", 1)[1]} for p in parts]
    body = {"output": output, "outputs": outputs if output.startswith("..") else outputs[0],
            "inputs": inputs, "state": state,
            "changedPropIds": [f"{inputs[0]['id']}.{inputs[0]['property']}"] if inputs and
            isinstance(inputs[0], dict) else []}
    res = _CLIENT.post("/_dash-update-component", json=body)
    assert res.status_code in (200, 204, 400), (res.status_code, output)


@pytest.mark.parametrize("path", ["/", "/sizing", "/design-space", "/simulate", "/campaign",
                                  "/study", "/power", "/sensitivity", "/runs"])
@given(st.dictionaries(st.text(min_size=1, max_size=12), st.text(max_size=30), max_size=5))
@settings(max_examples=15, deadline=None, suppress_health_check=list(HealthCheck))
def test_page_routes_with_junk_queries_are_not_a_500(path, query):
    res = _CLIENT.get(path, query_string=query)
    assert res.status_code < 500, (path, query)


def test_a_junk_body_is_a_one_line_json_error():
    res = _CLIENT.post("/_dash-update-component", data="{", content_type="application/json")
    assert res.status_code == 400 and res.get_json()["field"] == "body"
