"""A sized design on the pages: 'Simulate this design' links, the Simulate page's design inputs
and its sized-plant result, and the Landing campaign page with a design (no browser)."""

from __future__ import annotations

from urllib.parse import parse_qs, urlparse

import pytest

from pages import _campaign_core as cc
from pages import _jobs_ui as jui
from pages import _simulate_core as sc
from pages import _simulate_results as sr
from pages._forms import DEFAULT_TEXTS, preset_texts


def _query(link: str) -> dict[str, str]:
    return {k: v[0] for k, v in parse_qs(urlparse(link).query).items()}


def test_sizing_page_links_a_design_to_the_simulate_and_campaign_pages(page):
    sizing = page("sizing")
    texts = preset_texts("table201-3")  # the 20 m wing
    take, flight, camp, *disabled, note = sizing.simulate_links(texts)
    assert disabled == [False, False, False] and "sized for it" in note
    q = _query(take)
    assert q["aircraft"] == "design" and q["design.wingspan_m"] == "20"
    assert _query(flight)["mode"] == "flight"
    assert _query(camp)["design.viscous_friction_kg_s"] == "1"
    # the Simulate page opened by that link has the design in its inputs
    texts_back, run, notes = sc.parse_query(q)
    assert texts_back["design.wingspan_m"] == "20" and not notes and run is None
    bad = sizing.simulate_links({**texts, "wingspan_m": "-1"})
    assert bad[3:6] == [True, True, True] and "Fix the marked" in bad[-1]
    infeasible = sizing.simulate_links({**texts, "wing_loading_kg_m2": "60",
                                        "target_height_m": "3000"})
    assert infeasible[3] is True and "infeasible" in infeasible[-1]


def test_simulate_page_design_inputs_become_job_params():
    texts = {"aircraft": "design", "design.wingspan_m": "5", "design.rail_length_m": "10"}
    ok = sc.parse_inputs(texts)
    assert ok.valid and ok.params["aircraft"] == "design"
    assert ok.params["design"]["wingspan"] == 5.0 and ok.params["design"]["rail_length"] == 10
    assert set(ok.params["design"]) == set(__import__("studies").DESIGN_OPTIONS)
    bad = sc.parse_inputs({**texts, "design.wingspan_m": "abc"})
    assert not bad.valid and "'abc'" in bad.errors["design.wingspan_m"]
    # the link keeps the design only for a design
    assert "design.wingspan_m" in sc.query_of(ok.texts, None)
    assert "design.wingspan_m" not in sc.query_of({**ok.texts, "aircraft": "heavy"}, None)


def test_simulate_page_says_beside_the_design_why_it_cannot_fly(page):
    sim = page("simulate")
    values = {"aircraft": "design", "design.wing_loading_kg_m2": "60",
              "design.target_height_m": "3000"}
    out = sim.check_view(values, None)
    n = len(sim.TEXTS)
    design_feedback = out[2 * n + len(sim.CHOICES)]
    assert "infeasible" in design_feedback and out[-5] is True  # Run disabled
    assert out[2 * n + len(sim.CHOICES) + 1] == {}  # the design's inputs are shown


def test_simulate_page_flies_a_design_and_shows_its_sized_plant(svc, page):
    sim = page("simulate")
    values = {**sc.DEFAULTS, "aircraft": "design", "duration": "4",
              **{sc.DESIGN_PREFIX + k: v for k, v in DEFAULT_TEXTS.items()}}
    run_id, ids, message, *_ = sim.choose_job(svc, 1, values, [], None, False)
    assert message == ""
    done = jui.panel_state(svc, run_id, None)[-1]
    assert done["has_result"]
    outcome, _path, _tension, comparison, _takeoff, _disabled, _style = sim.results_view(svc,
                                                                                         done)
    assert "sized design (d = 10 m" in str(outcome)
    text = str(comparison)
    assert "Take-off speed v*, Eq. (20.3)" in text and "Sized plant" in text
    assert "rails length" in text and "breaking tension" in text
    summary = svc.status(run_id)["summary"]
    # the design's own launch decision, scaled with its pattern airspeed, is shown
    limit = summary["sized_plant"]["pattern"]["launch_gust_limit_ms"]
    assert "launch gust limit (wind record" in text
    rows = {label: value for _group, label, _unit, value in sr.sized_plant_rows(
        summary["sized_plant"])}
    assert rows["launch gust limit (wind record's sigma)"] == limit
    assert limit == pytest.approx(0.122 * summary["sized_plant"]["aircraft"][
        "pattern_airspeed_ms"], rel=2e-3)
    assert summary["design_comparison"]["liftoff_speed_over_design"] == pytest.approx(1, abs=0.03)
    frame = sr.design_comparison_frame(summary)
    assert frame["ratio"].iloc[0] == pytest.approx(1.0, abs=0.03)
    # reopened from its id, the design's inputs come back
    restored = sim.choose_job(svc, None, {}, [], run_id, True)
    filled = dict(zip(sim.INPUTS, restored[3:], strict=True))
    assert filled["aircraft"] == "design" and filled["design.wingspan_m"] == "10"


def test_campaign_page_flies_a_sized_design():
    texts, _run, notes = cc.parse_query({"aircraft": "design", "design.wingspan_m": "5",
                                         "controller": "scheduled+go-around"})
    assert not notes and texts["design"]["wingspan_m"] == "5"
    ok = cc.parse_inputs({**texts, "flights": "1", "winds": "0"})
    assert ok.valid and ok.params["design"]["wingspan"] == 5.0
    assert ok.params["aircraft"] == ["design"]
    assert cc.query_of(ok.texts, None)["design.wingspan_m"] == "5"
    both = cc.parse_inputs({**texts, "aircraft": ["design", "heavy"]})
    assert "alone" in both.errors["aircraft"]
    assert jui.kind_problem("campaign", ok.params) == (None, None)
    reopened = cc.texts_of_params("campaign", ok.params)
    assert reopened["design"]["wingspan_m"] == "5"


def test_a_clicked_design_space_cell_links_its_design(page):
    ds = page("design_space")
    values = dict(DEFAULT_TEXTS)
    out = ds.clicked_design({"points": [{"x": 12.0, "y": 7.5}]}, "wl-d", values)
    text = str(out)
    assert "w_l = 12 kg/m²" in text and "d = 7.5 m" in text
    links = [c.href for c in out.children if hasattr(c, "href")]
    q = _query(links[0])
    assert q["design.wing_loading_kg_m2"] == "12" and q["design.wingspan_m"] == "7.5"
    assert _query(links[1])["controller"] == "scheduled+go-around"
    infeasible = ds.clicked_design({"points": [{"x": 60.0, "y": 10}]}, "wl-d",
                                   {**values, "target_height_m": "3000"})
    assert "infeasible" in str(infeasible)
    assert "Click a design" in str(ds.clicked_design(None, "wl-d", values))


def test_simulate_page_flies_a_preset_from_the_chapter_calibrated_ground_station(svc, page):
    sim = page("simulate")
    values = {**sc.DEFAULTS, "duration": "3", "ground_station": "chapter-calibrated"}
    checked = sc.parse_inputs(values)
    assert checked.params["ground_station"] == "chapter-calibrated"
    assert "ground_station" not in sc.parse_inputs({**values, "aircraft": "design"}).params
    assert sc.query_of(checked.texts, None)["ground_station"] == "chapter-calibrated"
    run_id, _ids, message, *_ = sim.choose_job(svc, 1, values, [], None, False)
    assert message == ""
    done = jui.panel_state(svc, run_id, None)[-1]
    outcome, *_ = sim.results_view(svc, done)
    assert "chapter-calibrated ground station" in str(outcome)
    summary = svc.status(run_id)["summary"]
    # the chapter's 2.9 m of lift-off travel, and Eq. (20.4) with the 3.5 kg slide
    assert summary["liftoff_distance_m"] == pytest.approx(2.90, abs=0.02)
    assert summary["eq20_4"]["eq20_4_moving_mass_kg"] == pytest.approx(2.54 + 3.5 + 1.0)


def test_links_are_disabled_for_a_feasible_design_the_simulation_refuses(page):
    sizing = page("sizing")
    out = sizing.simulate_links({**DEFAULT_TEXTS, "lift_coefficient": "1.58"})
    assert out[3:6] == [True, True, True] and "cannot be simulated" in out[-1]
    assert "lift_coefficient" in out[-1]


def test_the_runs_page_names_a_design_by_what_differs_from_the_defaults():
    from pages._runs_core import params_text
    from studies import design_inputs_from_params

    text = params_text({"aircraft": "design", "wind": 0.0,
                        "design": design_inputs_from_params({"wingspan": 20,
                                                             "viscous_friction": 1})})
    assert "sized design: d = 20 m, w_l = 15 kg/m², L = 12 m, c_v = 1 kg/s" in text
    assert "gravity" not in text and "aircraft = design" not in text


def test_figures_draw_the_rails_the_run_flew_on():
    import pandas as pd

    from figures import flight as flight_figures

    sized = {"sized_plant": {"ground_station": {"rails_length_m": 29.6, "rails_width_m": 2.38}}}
    assert jui.rails_of_run({"aircraft": "design"}, sized) == (29.6, 2.38)
    assert jui.rails_of_run({"aircraft": "heavy", "ground_station": "chapter-calibrated"},
                            {}) == (6.0, 0.4)
    assert jui.rails_of_run({"aircraft": "heavy"}, {}) == (5.0, 0.4)
    flights = pd.DataFrame({"aircraft": ["design"], "wind_ms": [0.0], "outcome": ["landed"],
                            "touchdown_x_m": [3.1], "touchdown_y_m": [0.1]})
    fig = flight_figures.touchdown_figure(flights, rails_m=(29.6, 2.38))
    assert fig.layout.shapes[0].x1 == pytest.approx(14.8)
    assert "29.6 m x 2.38 m" in fig.layout.xaxis.title.text
    ts = pd.DataFrame({"pX_m": [0.0, 1.0], "pY_m": [0.0, 0.0], "pZ_m": [0.0, -1.0]})
    path = flight_figures.flight_path_figure(ts, rails_m=(29.6, 2.38))
    rails = next(t for t in path.data if t.name == "rails")
    assert max(rails.x) == pytest.approx(14.8) and max(rails.y) == pytest.approx(1.19)


def test_a_design_campaign_reopened_by_its_id_shows_and_reflies_its_design(svc, page, monkeypatch):
    camp = page("campaign")
    monkeypatch.setattr(jui, "service", lambda: svc)
    params = {"aircraft": ["design"], "design": {"wingspan": 5.0}, "wind": [0.0], "flights": 1,
              "controller": "scheduled+go-around"}
    run_id = svc.submit("campaign", params)
    layout = str(camp.layout(run=run_id))
    assert "d = 5 m" in layout
    assert camp._run_design_texts(run_id)["wingspan_m"] == "5"
    assert camp._run_design_texts("0" * 32) is None
