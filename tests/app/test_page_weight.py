"""What a page view and a map redraw weigh (issue 28, "Load": a page's HTML was 335-450 kB).

A page's HTML carries Dash's validation layout; it keeps every id and component type of every
page (the browser checks the callbacks against it) but none of the pages' contents. The design
space map sends its hover values to 6 significant digits (its hover shows at most 4), not as
float32 numbers written out with 17 digits.
"""

from __future__ import annotations

import json
import re

import numpy as np
import plotly

from figures.sizing import HOVER_OUTPUTS, significant
from pages._design_space_core import design_space_frame, design_space_view, parse_controls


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


def test_the_map_sends_its_hover_to_six_significant_digits():
    view = design_space_view({})
    heat = view.map_figure.data[0]
    sent = json.dumps(heat.customdata, cls=plotly.utils.PlotlyJSONEncoder)
    # 10,000 cells x 15 outputs: under 20 characters a value written out
    assert len(sent) < 10_000 * len(HOVER_OUTPUTS) * 12, len(sent)
    frame = design_space_frame(parse_controls({}))
    exact = frame["mass_kg"].to_numpy()
    column = list(HOVER_OUTPUTS).index("mass_kg")
    shown = np.asarray(heat.customdata)[..., column].ravel()
    np.testing.assert_allclose(np.sort(shown), np.sort(exact), rtol=5e-6)


def test_significant_rounds_and_keeps_what_is_not_a_number():
    values = significant([123456.789, 0.000123456789, 0.0, np.nan, -np.inf, -9.87654321])
    assert values[0] == 123457.0 and values[1] == 0.000123457 and values[2] == 0.0
    assert np.isnan(values[3]) and values[4] == -np.inf and values[5] == -9.87654
    assert json.dumps(values[:2].tolist()) == "[123457.0, 0.000123457]"
