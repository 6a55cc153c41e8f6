"""The Sensitivity page's logic without a browser: inputs checked naming the field, the results
of a computation (indices, bands, Table 20.1, Fig. 20.4, the map), the link round trip, the
screening's stated flights and the reopened run's inputs."""

from __future__ import annotations

import io
from urllib.parse import parse_qsl, urlparse

import pandas as pd
import pytest

from pages import _sensitivity_core as core
from pages._forms import DEFAULT_TEXTS, encode_query


def _page():
    from web import app as app_module

    app_module.create_app()
    import pages.sensitivity as page

    return page


def test_bad_inputs_get_a_message_beside_their_field():
    view = core.parse_sizing({**DEFAULT_TEXTS, "wingspan_m": "-3"}, core.SIZING_DEFAULTS)
    assert view.errors["wingspan_m"] and "d = -3 is not allowed" in view.errors["wingspan_m"]
    view = core.parse_sizing(DEFAULT_TEXTS, {**core.SIZING_DEFAULTS,
                                             "vary": "propeller-efficiency=0.5:1.3"})
    assert view.errors["vary"].startswith("propeller-efficiency=0.5:1.3 is not allowed")
    view = core.parse_sizing(DEFAULT_TEXTS, {**core.SIZING_DEFAULTS, "vary": "warp=1:2"})
    assert "'warp' is not allowed" in view.errors["vary"]
    view = core.parse_sizing(DEFAULT_TEXTS, {**core.SIZING_DEFAULTS, "samples": "1000",
                                             "sseed": "x"})
    assert view.errors["samples"] and view.errors["sseed"] and not view.valid


def test_a_computation_gives_every_result_and_the_csv_round_trips():
    page = _page()
    out = page.sizing_results(dict(DEFAULT_TEXTS), {**core.SIZING_DEFAULTS, "samples": "1024"})
    headline, fig, ranking, bands, t201, fig204, the_map, store, note = out
    assert note == "" and "12,288 designs sized" in str(headline)
    assert len(fig.data) == 2 * 5          # S1 and ST in five panels
    assert "P_g [W]" in str(ranking) and "constant" in str(ranking)   # A_g: constant
    assert fig204.layout.xaxis.title.text == "wing loading w_l [kg/m²]"
    assert the_map.data[0].z.shape == (10, 12)
    data, status = page.download_payload("table201", store)
    assert data["filename"] == "table201_bands.csv" and "rows" in status
    frame = pd.read_csv(io.StringIO(data["content"]))
    assert {"aircraft", "chapter", "p5", "p50", "p95", "chapter_inside_band"} <= set(frame)
    assert page.download_payload("indices", None)[1].startswith("Nothing computed")


def test_a_map_is_not_drawn_when_an_axis_is_uncertain():
    view = core.parse_sizing(DEFAULT_TEXTS, {**core.SIZING_DEFAULTS, "samples": "1024",
                                             "vary": "wingspan=8:12,drag-coefficient=20%"})
    assert view.valid
    assert core.compute_sizing(view)["map"] is None


def test_the_link_carries_every_input_and_comes_back():
    design = {**DEFAULT_TEXTS, "wingspan_m": "5"}
    texts = {**core.SIZING_DEFAULTS, **core.SCREEN_DEFAULTS, "vary": "drag-coefficient=30%",
             "samples": "16384", "trajectories": "6", "factors": ["mass", "wind"]}
    query = encode_query(core.query_of(design, texts, "abcdef0123"))
    back_design, back, run, notes = core.parse_query(dict(parse_qsl(urlparse(query).query)))
    assert back_design["wingspan_m"] == "5" and back["vary"] == "drag-coefficient=30%"
    assert back["samples"] == "16384" and back["trajectories"] == "6"
    assert back["factors"] == ["mass", "wind"] and run == "abcdef0123" and notes == []
    assert core.parse_query({"bogus": "1"})[3]


def test_the_screening_states_its_flights_and_names_bad_fields():
    page = _page()
    ok = page.check_screening({"aircraft": "heavy", "factors": ["mass", "wind", "gust"],
                               "trajectories": "5", "flights": "2", "mseed": "3"}, {})
    assert "5 trajectories x (3 factors + 1) = 20 points x 2 flights = 40 flights" in ok[-2]
    assert ok[-1] is False
    bad = core.parse_screening({"aircraft": "heavy", "factors": ["mass"], "trajectories": "1",
                                "flights": "0", "mseed": "1"}, {})
    assert bad.errors["factors"] and bad.errors["trajectories"] and bad.errors["flights"]
    big = core.parse_screening({"aircraft": "heavy", "trajectories": "100", "flights": "50",
                                "mseed": "1"}, {})
    assert "at most 2,000" in big.errors["flights"]


def test_a_design_screening_takes_the_fields_on_the_left():
    inputs = core.parse_screening({"aircraft": "design", "factors": ["mass", "wind"],
                                   "trajectories": "2", "flights": "1", "mseed": "1"},
                                  {**DEFAULT_TEXTS, "wingspan_m": "5", "wing_loading_kg_m2": "6"})
    assert inputs.valid, inputs.errors
    assert inputs.params["design"]["wingspan"] == 5.0
    bad = core.parse_screening({"aircraft": "design", "trajectories": "2", "flights": "1",
                                "mseed": "1"}, {**DEFAULT_TEXTS, "wingspan_m": "zero"})
    assert "not valid" in bad.errors["aircraft"]


@pytest.mark.parametrize("params", [{"aircraft": "light", "factors": ["mass", "cm_alpha"],
                                     "trajectories": 3, "flights": 2, "seed": 9}])
def test_a_reopened_run_fills_the_inputs_it_was_run_with(params):
    texts = core.screening_texts_of_params("sensitivity", params)
    again = core.parse_screening(texts, {})
    assert again.valid and {k: again.params[k] for k in params if k != "aircraft"} == {
        k: v for k, v in params.items() if k != "aircraft"}
    assert again.params["aircraft"] == "light"


def test_the_page_renders_with_a_bad_link():
    page = _page()
    text = str(page.layout(vary="nonsense", samples="7", bogus="1"))
    assert "nonsense" in text and "bogus" in text


def test_the_annual_energy_joins_the_indices_when_a_site_is_given():
    page = _page()
    out = page.sizing_results(dict(DEFAULT_TEXTS), {**core.SIZING_DEFAULTS, "samples": "1024",
                                                    "site": "8.5,2"})
    headline, fig, ranking = out[:3]
    assert len(fig.data) == 2 * 7 and "E_year [MWh/yr]" in str(ranking)
    assert "Weibull A=8.5 m/s" in str(headline)
    bad = core.parse_sizing(DEFAULT_TEXTS, {**core.SIZING_DEFAULTS, "site": "8.5"})
    assert bad.errors["site"].startswith("site = 8.5 is not allowed")
