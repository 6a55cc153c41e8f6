"""The Design study page's site and energy objectives without a browser: the site field (its
messages, the link, a reopened study's Weibull or table site), the job's ``site``, and a
finished study's annual energy on the card, the Pareto plot, the maps and the table; never a
number the table does not have."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest

from figures import study as study_figures
from jobs import kinds
from pages import _design_study_core as core
from studies import design_study as ds

kinds.register_selftest_kinds()

FAKE = {"kind": "selftest_design_study", "wing_loading": "4:15:5.5", "wingspan": "3:5:2",
        "winds": "0,6", "flights": "10", "round_flights": "2"}
ENERGY = {**FAKE, "objective": "max_annual_energy"}
TABLE_SITE = {"table": {"wind_speeds_ms": [4.0, 8.0, 12.0, 16.0],
                        "frequency": [0.3, 0.4, 0.2, 0.1]}, "reference_height_m": 100.0}


def _feedback(study, out) -> dict:
    start = len(core.TEXT_INPUTS)
    return dict(zip(study.FEEDBACK, out[start:start + len(study.FEEDBACK)], strict=True))


def _site_text(study, out) -> str:
    return out[len(core.TEXT_INPUTS) + len(study.FEEDBACK) + 3]


def _finished(svc, values) -> tuple[str, dict]:
    inputs = core.parse_inputs(values)
    assert inputs.valid, inputs.errors
    job = svc.submit(inputs.kind, inputs.params)
    return job, {"id": job, "status": "succeeded", "has_result": True}


# -- the inputs -------------------------------------------------------------------------------

def test_the_page_offers_the_studys_objectives_in_words():
    assert set(core.OBJECTIVES) == set(ds.OBJECTIVES)
    assert set(core.ENERGY_OBJECTIVES) == set(ds.MAXIMISED)
    assert core.OBJECTIVES["max_annual_energy"] == "the most annual energy at the site"
    assert core.DEFAULTS["site"] == "8.5,2" and "a good onshore site at 100 m" in core.SITE_NOTE


def test_every_study_sends_the_site_and_an_energy_objective_needs_one():
    default = core.parse_inputs({})
    assert default.valid and default.params["site"] == {"weibull": [8.5, 2.0]}
    energy = core.parse_inputs({"objective": "max_annual_energy_per_ground_area",
                                "site": "7, 2.2"})
    assert energy.valid and energy.params["site"] == {"weibull": [7.0, 2.2]}
    stored = kinds.get("design_study").validate(energy.params)
    assert stored["site"] == {"weibull": [7.0, 2.2]}
    assert stored["objective"] == "max_annual_energy_per_ground_area"
    none = core.parse_inputs({"site": "None"})
    assert none.valid and "site" not in none.params
    needs = core.parse_inputs({"site": "none", "objective": "max_annual_energy"})
    assert needs.errors["site"] == ("site none is not allowed with the most annual energy at "
                                    "the site: give Weibull A,k, e.g. 8.5,2 (a good onshore "
                                    "site at 100 m)")
    high = core.parse_inputs({"site": "8.5,2 at 80 m"})
    assert high.params["site"] == {"weibull": [8.5, 2.0], "reference_height_m": 80.0}
    assert core.parse_inputs({"site": "8.5,2 at 100 m"}).params["site"] == {
        "weibull": [8.5, 2.0]}


@pytest.mark.parametrize("text, words", [
    ("", "site is empty: give Weibull A,k, e.g. 8.5,2"),
    ("8.5", "two numbers 'A,k'"),
    ("8.5;2", "two numbers 'A,k'"),
    ("60,2", "a Weibull scale A in (0, 50] m/s"),
    ("8.5,0.5", "a Weibull shape k in [1, 10]"),
    ("8.5,2 at -3 m", "the height H of 'A,k at H m' must be a number > 0 m"),
    ("a wind table", "kept only when the study is reopened"),
])
def test_a_bad_site_is_reported_in_one_line_beside_its_field(text, words, page):
    study = page("design_study")
    out = study.check_view({**core.DEFAULTS, "site": text}, None)
    message = _feedback(study, out)["site"]
    assert words in message and "\n" not in message, message
    assert out[core.TEXT_INPUTS.index("site")] is True and out[-3] is True  # Run disabled
    assert _site_text(study, out) == ""


def test_the_chosen_site_is_stated_in_words_and_carried_in_the_link(page):
    study = page("design_study")
    out = study.check_view(dict(core.DEFAULTS), None)
    assert _site_text(study, out).startswith("The site: Weibull A=8.5 m/s, k=2 at 100 m")
    assert _site_text(study, out) == ("The site: Weibull A=8.5 m/s, k=2 at 100 m, mean wind "
                                      "7.53 m/s.") and "site=" not in out[-2]
    out = study.check_view({**core.DEFAULTS, "site": "none"}, None)
    assert _site_text(study, out) == "No site: the study reports no annual energy."
    assert "site=none" in out[-2] and out[-3] is False
    out = study.check_view({**core.DEFAULTS, "site": "7,2", "objective": "max_annual_energy"},
                           None)
    assert "site=7%2C2" in out[-2] and "objective=max_annual_energy" in out[-2]
    texts, _, notes = core.parse_query({"site": "7,2", "objective": "max_annual_energy"})
    assert notes == [] and core.parse_inputs(texts).params["site"] == {"weibull": [7.0, 2.0]}
    assert "Site: Weibull A,k at 100 m" in str(study.layout())


def test_the_job_layers_site_error_lands_beside_the_site(page):
    study = page("design_study")
    bad = {"table": {"wind_speeds_ms": [4.0, 8.0], "frequency": [0.5, -0.5]}}
    out = study.check_view({**core.DEFAULTS, "site": "a wind table",
                            "site_stored": json.dumps(bad)}, None)
    assert "frequency" in _feedback(study, out)["site"] and out[-3] is True
    assert core.field_of_param("site.weibull.scale_ms") == "site"


# -- a finished study ------------------------------------------------------------------------

def test_selftest_studies_get_the_yield_columns_with_a_site(svc):
    job, _ = _finished(svc, ENERGY)
    table = svc.result(job, tables=["designs"]).tables["designs"]
    assert set(ds.YIELD_COLUMNS) <= set(table)
    assert table.loc[table["feasible"], "annual_energy_MWh"].notna().all()
    best = table[table["recommended"]].iloc[0]
    region = table[table["in_region"]]
    assert best["annual_energy_MWh"] == region["annual_energy_MWh"].max()


def test_an_energy_study_shows_its_annual_energy_on_card_plot_map_and_table(svc, page):
    study = page("design_study")
    job, done = _finished(svc, ENERGY)
    res = svc.result(job, tables=["designs"])
    best = res.summary["recommended"]
    head, card, table, designs_json, _ = study.results_view(svc, done)
    assert "the most annual energy =" in str(head) and "Site: Weibull A=8.5 m/s, k=2" in str(head)
    card_text = str(card)
    aep = best["annual_energy_MWh"]
    assert f"recommended for the most annual energy at the site: {aep:.3g} MWh/yr" in card_text
    assert f"annual energy {aep:.3g} MWh/yr" in card_text
    assert f"capacity factor {100 * best['capacity_factor']:.1f} %" in card_text
    assert f"rated power {best['rated_power_W']:,.0f} W" in card_text
    headers = [c["name"] for c in table.columns]
    assert {"AEP [MWh/yr]", "CF", "P_rated [W]", "AEP / P_g [MWh/yr/kW]"} <= set(headers)
    figs = study.maps_view(designs_json, "landed_share", None, "98", "max_annual_energy",
                           res.params)
    pareto, energy_map, energy_style = figs[2], figs[8], figs[9]
    assert pareto.layout.xaxis.title.text == "annual energy at the site [MWh/yr]"
    assert pareto.layout.xaxis.type == "linear"
    star = next(t for t in pareto.data if t.name == "recommended design")
    assert list(star.x) == [pytest.approx(aep)]
    assert energy_style == {} and energy_map.data[0].colorbar.title.text == "AEP [MWh/yr]"
    assert "recommended design" in [t.name for t in energy_map.data]
    cf = study.maps_view(designs_json, "capacity_factor", None, "98", "max_annual_energy",
                         res.params)[0]
    assert cf.data[0].colorbar.title.text == "capacity factor [%]"
    assert np.nanmax(np.asarray(cf.data[0].z, dtype=float)) == pytest.approx(
        100 * res.tables["designs"]["capacity_factor"].max())


@pytest.mark.parametrize("objective, column, title", [
    ("max_annual_energy_per_ground_power", "annual_energy_per_ground_power_MWh_kW",
     "annual energy per kW of P_g [MWh/yr/kW]"),
    ("max_annual_energy_per_ground_area", "annual_energy_per_ground_area_MWh_m2",
     "annual energy per m² of A_g [MWh/yr/m²]"),
])
def test_a_ratio_objective_is_stated_and_plotted(objective, column, title, svc, page):
    study = page("design_study")
    job, done = _finished(svc, {**FAKE, "objective": objective, "winds": "0",
                                "flights": "4"})
    res = svc.result(job)
    best = res.summary["recommended"]
    unit = ds.OBJECTIVES[objective][2].replace("m2", "m²")
    words = f"recommended for {core.OBJECTIVES[objective]}: {best[column]:.3g} {unit}"
    assert words in str(study.results_view(svc, done)[1])
    designs_json = study.results_view(svc, done)[3]
    figs = study.maps_view(designs_json, "landed_share", None, "98", objective, res.params)
    assert figs[2].layout.xaxis.title.text == title
    analytic = "A_g" if objective.endswith("area") else "P_g"
    assert analytic in figs[1].layout.title.text


def test_a_study_without_a_site_shows_no_annual_energy(svc, page):
    study = page("design_study")
    job, done = _finished(svc, {**FAKE, "site": "none"})
    res = svc.result(job)
    assert "site" not in res.params and "annual_energy_MWh" not in res.summary["recommended"]
    head, card, table, designs_json, _ = study.results_view(svc, done)
    assert "Site:" not in str(head)
    assert "annual energy" not in str(card) and "MWh" not in str(card)
    assert "recommended for the least ground power P_g:" in str(card)
    assert not any("AEP" in c["name"] for c in table.columns)
    figs = study.maps_view(designs_json, "annual_energy_MWh", None, "98", "ground_power",
                           res.params)
    assert "this study has no site" in figs[0].layout.annotations[0].text
    assert figs[9] == {"display": "none"}
    assert figs[2].layout.xaxis.title.text == "peak ground power P_g [W]"


def test_the_card_states_only_the_numbers_the_design_has():
    best = {"wingspan_m": 3.0, "wing_loading_kg_m2": 4.0, "rail_length_m": 12.0,
            "mass_kg": 5.0, "added_mass_kg": 0.5, "takeoff_speed_ms": 9.0,
            "ground_power_W": 160.0, "onboard_power_W": 40.0, "ground_area_m2": 120.0,
            "landed": 8, "flights_flown": 8, "landed_share": 1.0, "landed_ci_low": 0.7,
            "landed_ci_high": 1.0, "margins": {"landed_share_minus_threshold": 0.02}}
    params = {"threshold": 0.98, "objective": "max_annual_energy"}
    lines = core.recommended_lines(best, params)
    assert not any("annual energy" in line or "MWh" in line for line in lines)
    best |= {"annual_energy_MWh": 1234.5, "capacity_factor": None, "rated_power_W": 5000.0,
             "hours_not_simulated_share": 0.34}
    lines = core.recommended_lines(best, params)
    assert lines[0] == "recommended for the most annual energy at the site: 1,234 MWh/yr"
    assert "at the site: annual energy 1,234 MWh/yr, rated power 5,000 W" in lines
    assert not any("capacity factor" in line for line in lines)
    assert lines[-1].startswith("34 % of the year's hours are at winds the study did not fly")


# -- reopening ---------------------------------------------------------------------------------

def test_reopening_an_energy_study_restores_its_site_and_objective(svc):
    job, _ = _finished(svc, {**ENERGY, "site": "7.5,2.1 at 80 m"})
    status = svc.status(job)
    texts = core.texts_of_params(status["kind"], status["params"])
    assert (texts["site"], texts["objective"]) == ("7.5,2.1 at 80 m", "max_annual_energy")
    again = core.parse_inputs(texts)
    assert kinds.get(again.kind).validate(again.params) == status["params"]
    old = core.texts_of_params("design_study", {"wing_loading": 4.0, "wingspan": 3.0})
    assert old["site"] == "none" and core.parse_inputs(old).valid


def test_a_table_site_from_the_cli_shows_as_a_wind_table(svc, page):
    """A study submitted with a table site (``--wind-table``, ``--awesio``) reopens with
    "a wind table" in the field, the table kept beside it, and runs again as it was."""
    import jobs

    study = page("design_study")
    params = kinds.get("selftest_design_study").validate({
        "wing_loading": [4.0, 9.5], "wingspan": 3.0, "wind": [0], "flights": 2,
        "round_flights": 2, "objective": "max_annual_energy", "site": TABLE_SITE})
    job = svc.submit("selftest_design_study", params)
    status = svc.status(job)
    texts = core.texts_of_params(status["kind"], status["params"])
    assert texts["site"] == "a wind table" and json.loads(texts["site_stored"]) == TABLE_SITE
    again = core.parse_inputs(texts)
    assert again.valid, again.errors
    assert kinds.get(again.kind).validate(again.params) == status["params"]
    out = study.check_view(texts, job)
    assert _site_text(study, out) == "The site: wind table at 100 m, mean wind 8.4 m/s."
    assert "site=a+wind+table" in out[-2] and "site_stored" not in out[-2]
    head = str(study.results_view(svc, {"id": job, "status": "succeeded",
                                        "has_result": True})[0])
    assert "Site: wind table at 100 m" in head
    jobs.set_default_service(svc)  # the layout reads the run's table for a link naming it
    try:
        layout = study.layout(run=job, site="a wind table", kind="selftest_design_study")
    finally:
        jobs.set_default_service(None)
    assert json.loads(_component(layout, "study-site_stored").value) == TABLE_SITE


def _component(tree, component_id: str):
    """The component of the layout with this id (depth first)."""
    if getattr(tree, "id", None) == component_id:
        return tree
    children = getattr(tree, "children", None)
    for child in children if isinstance(children, list) else [children]:
        if child is not None and not isinstance(child, str | int | float):
            found = _component(child, component_id)
            if found is not None:
                return found
    return None


# -- the figures --------------------------------------------------------------------------------

def _table(**energy) -> pd.DataFrame:
    return pd.DataFrame({
        "design_index": [0, 1, 2, 3], "wingspan_m": [3.0, 5.0, 3.0, 5.0],
        "wing_loading_kg_m2": [4.0, 4.0, 9.0, 9.0], "rail_length_m": [12.0] * 4,
        "feasible": [True] * 4, "landed_share": [1.0, 0.9, 0.5, math.nan],
        "landed_ci_low": [0.8, 0.7, 0.3, math.nan], "landed_ci_high": [1.0, 1.0, 0.7, math.nan],
        "verdict": ["meets", "fails", "fails", "undecided"], "in_region": [True, False, False,
                                                                           False],
        "recommended": [True, False, False, False], "ground_power_W": [100.0, 300.0, 200.0,
                                                                       400.0],
        "ground_area_m2": [80.0, 120.0, 90.0, 130.0], **energy})


def test_the_energy_pareto_front_runs_from_the_most_energy():
    table = _table(annual_energy_MWh=[1.0, 3.0, 4.0, 6.0])
    fig = study_figures.pareto_figure(table, "max_annual_energy", 0.98)
    front = next(t for t in fig.data if t.name == "Pareto front")
    assert list(front.x) == [4.0, 3.0, 1.0] and list(front.y) == [50.0, 90.0, 100.0]
    designs = next(t for t in fig.data if t.name == "designs")
    assert len(designs.x) == 3  # design 3 was not flown
    assert "MWh/yr" in fig.layout.xaxis.title.text
    none = study_figures.pareto_figure(_table(), "max_annual_energy", 0.98)
    assert none.layout.annotations[0].text == "this study has no site: no annual energy"
    cheap = study_figures.pareto_figure(table, "ground_power", 0.98)
    assert list(next(t for t in cheap.data if t.name == "Pareto front").x) == [100.0]


def test_the_yield_maps_have_their_units():
    table = _table(annual_energy_MWh=[1.0, 3.0, 4.0, 6.0],
                   capacity_factor=[0.2, 0.3, 0.4, 0.5])
    aep = study_figures.study_map(table, "annual_energy_MWh")
    assert aep.data[0].colorbar.title.text == "AEP [MWh/yr]"
    assert aep.layout.xaxis.title.text == "wing loading w_l [kg/m²]"
    cf = study_figures.study_map(table, "capacity_factor")
    assert np.nanmax(np.asarray(cf.data[0].z, dtype=float)) == pytest.approx(50.0)
    assert cf.data[0].zmax is None and "50%" in np.asarray(cf.data[0].text).ravel()
    for value in study_figures.YIELD_VALUES:
        title, bar, _scale, _fmt = study_figures.MAP_VALUES[value]
        assert "[" in bar and "]" in bar, value


def test_its_power_and_yield_link_carries_a_weibull_site():
    from urllib.parse import parse_qs, urlparse

    best = {"design": {"wingspan": 5.0, "wing_loading": 4.0}}
    query = parse_qs(urlparse(core.power_page_link(best, {"weibull": [7.0, 2.2]})).query)
    assert query["weibull"] == ["7,2.2"] and query["design.wingspan_m"] == ["5"]
    for site in (None, {"weibull": [8.5, 2.0]}, TABLE_SITE,
                 {"weibull": [7.0, 2.0], "reference_height_m": 80.0}):
        assert "weibull" not in core.power_page_link(best, site)  # default, or not statable
