"""What a page view weighs (issue 28, "Load": a page's HTML was 335-450 kB).

A page's HTML carries Dash's validation layout; it keeps every id and component type of every
page (the browser checks the callbacks against it) but none of the pages' contents.
"""

from __future__ import annotations

import json
import re


def _config(html: str) -> dict:
    found = re.search(r'<script id="_dash-config" type="application/json">(.*?)</script>',
                      html, re.S)
    return json.loads(found.group(1))


def _ids(node, out: set) -> set:
    if isinstance(node, list):
        for item in node:
            _ids(item, out)
    elif isinstance(node, dict):
        if "props" in node and isinstance(node["props"], dict):
            ident = node["props"].get("id")
            if ident is not None:
                out.add(json.dumps(ident, sort_keys=True) if isinstance(ident, dict) else ident)
            for value in node["props"].values():
                _ids(value, out)
    return out


def test_a_page_view_is_light_and_still_names_every_callback_id(tmp_path, monkeypatch):
    monkeypatch.setenv("AWE_DATA_DIR", str(tmp_path))
    from web.app import create_app

    app = create_app(None)
    client = app.server.test_client()
    for path in ("/", "/sizing", "/design-space", "/runs", "/simulate"):
        html = client.get(path).get_data(as_text=True)
        assert len(html) < 150_000, (path, len(html))
    ids = _ids(_config(html)["validation_layout"], set())
    wanted = set()
    for spec in app.callback_map.values():
        for item in [*spec["inputs"], *spec.get("state", [])]:
            if isinstance(item["id"], str) and not item["id"].startswith("{"):
                wanted.add(item["id"])
    # every plain id a callback reads is in the validation layout, with its component type
    assert wanted - ids == set()
    types = {n["props"]["id"]: n["type"] for n in _config(html)["validation_layout"]["props"][
        "children"] if isinstance(n["props"].get("id"), str)}
    assert types["sz-wingspan_m"] == "Input" and types["ds-map"] == "Graph"


def test_a_page_sends_each_clientside_script_once_however_many_apps_were_built(tmp_path,
                                                                                 monkeypatch):
    """Dash holds clientside scripts process-wide until an app's first page is served: a
    second app built in the process (unserved apps before it) sent every copy."""
    monkeypatch.setenv("AWE_DATA_DIR", str(tmp_path))
    from web.app import create_app

    create_app(None)  # built, never served: its scripts wait in Dash's process-wide list
    app = create_app(None)
    html = app.server.test_client().get("/").get_data(as_text=True)
    scripts = re.findall(r"<script>(.*?)</script>", html, re.S)
    assert scripts and len(scripts) == len(set(scripts))
    assert any("aweUrlSync" in s for s in scripts)  # the URL sync's script is still there
