"""Power quantities on the Design space page: rated power, annual energy, capacity factor,
P_g / P_rated and cut-in for the site typed, held to ``power.maps.annual_energy_map``."""

from __future__ import annotations

import io
from urllib.parse import parse_qsl

import numpy as np
import pandas as pd
import pytest
from dash import no_update

from figures import sizing as sizing_figures
from pages._design_space_core import (
    CONTROL_DEFAULTS,
    POWER_INLINE_MAX_DESIGNS,
    POWER_MODEL_WORDS,
    control_query,
    design_space_frame,
    design_space_view,
    parse_controls,
    parse_job_inputs,
    parse_query,
)
from power.maps import MAP_COLUMNS, annual_energy_map
from power.site import weibull_site

X, Y = "wing_loading_kg_m2", "wingspan_m"
# a small grid with a corner that makes no power (d = 1 m, w_l near 25 kg/m2)
SMALL = {"nx": "6", "ny": "5", "wl_min": "15", "wl_max": "25", "d_min": "1", "d_max": "9",
         "scale": "linear"}


def _expected_grid(values: dict, column: str, site=(8.5, 2.0)) -> np.ndarray:
    """``annual_energy_map``'s column on the map's (ny, nx) grid, in the map's unit."""
    frame = design_space_frame(parse_controls(values))
    extra = annual_energy_map(frame, weibull_site(*site))
    order = np.lexsort((frame[X].to_numpy(), frame[Y].to_numpy()))
    scale = sizing_figures.MAP_QUANTITIES[column][2]
    n_y, n_x = int(values["ny"]), int(values["nx"])
    return (extra[column].to_numpy(float)[order] * scale).reshape(n_y, n_x), \
        extra["rated_power_W"].to_numpy(float)[order].reshape(n_y, n_x)


def test_the_power_quantities_are_the_maps_columns():
    assert set(sizing_figures.POWER_QUANTITIES) == set(MAP_COLUMNS)
    assert set(sizing_figures.POWER_HOVER_OUTPUTS) == set(MAP_COLUMNS)
    assert set(MAP_COLUMNS) <= set(sizing_figures.MAP_QUANTITIES)
    assert POWER_INLINE_MAX_DESIGNS == 10_000 and CONTROL_DEFAULTS["site"] == "8.5,2"


@pytest.mark.parametrize("quantity", MAP_COLUMNS)
def test_each_power_quantity_is_annual_energy_map_on_the_grid(quantity):
    values = {**SMALL, "quantity": quantity}
    view = design_space_view(values)
    heat = view.map_figure.data[0]
    z = np.asarray(heat.z, dtype=float)
    expected, rated = _expected_grid(values, quantity)
    has_power = rated > 0
    assert has_power.sum() >= 20 and (~has_power).any()  # both kinds of design on this grid
    assert np.isfinite(z[has_power]).all() and np.isnan(z[~has_power]).all()
    # the map's colours travel as float32 (figures.sizing): 7 digits, not the frame's 16
    assert z[has_power] == pytest.approx(expected[has_power], rel=1e-6)
    # the designs without power are drawn dark and named, not left blank
    dark = next(t for t in view.map_figure.data if t.name == "no power")
    assert np.array_equal(np.isfinite(np.asarray(dark.z, dtype=float)), ~has_power)
    assert any((t.name or "").startswith("no power at this site (") for t in view.map_figure.data)
    unit = sizing_figures.MAP_QUANTITIES[quantity][1]
    assert f"({unit})" in heat.colorbar.title.text
    assert "Weibull A = 8.5 m/s, k = 2 (a good onshore site at 100 m)" in \
        view.map_figure.layout.title.text
    assert POWER_MODEL_WORDS in view.summary and "Weibull A = 8.5 m/s, k = 2" in view.summary
    assert "feasible designs without power there" in view.summary


def test_no_power_reads_as_zero_energy_and_the_hover_has_the_yield():
    values = {**SMALL, "quantity": "annual_energy_MWh", "scale": "log"}
    fig = design_space_view(values).map_figure
    heat = fig.data[0]
    names = [t.name for t in fig.data]
    assert "no power at this site (0 MWh/yr)" in names
    assert "MWh/yr, log scale" in heat.colorbar.title.text
    # the hover: the map's quantity, the main sizing outputs and the main yield figures
    hover = sizing_figures.hover_outputs("annual_energy_MWh", has_power=True)
    assert list(hover)[0] == "annual_energy_MWh"
    assert set(sizing_figures.POWER_HOVER_MAIN) | set(sizing_figures.HOVER_MAIN) <= set(hover)
    assert np.shape(heat.customdata)[-1] == len(hover)
    for label, unit, _, _ in hover.values():
        assert f"{label} = " in heat.hovertemplate and unit in heat.hovertemplate
    assert "click the design for all its outputs" in heat.hovertemplate
    dark = fig.data[names.index("no power")]
    assert "annual energy = " in dark.hovertemplate and "capacity factor" not in \
        dark.hovertemplate
    energy = np.asarray(dark.customdata, dtype=float)[..., list(hover).index("annual_energy_MWh")]
    on = np.isfinite(np.asarray(dark.z, dtype=float))
    assert np.all(energy[on] == 0.0)


def test_another_site_moves_the_year_and_is_named():
    low = {**SMALL, "quantity": "annual_energy_MWh", "site": "6, 2.2"}
    z_low = np.asarray(design_space_view(low).map_figure.data[0].z, dtype=float)
    z_def = np.asarray(design_space_view({**low, "site": "8.5,2"}).map_figure.data[0].z,
                       dtype=float)
    both = np.isfinite(z_low) & np.isfinite(z_def)
    assert both.any() and np.all(z_low[both] < z_def[both])
    expected, _ = _expected_grid(low, "annual_energy_MWh", site=(6.0, 2.2))
    assert z_low[both] == pytest.approx(expected[both], rel=1e-6)  # float32 colours
    view = design_space_view(low)
    assert "Weibull A = 6 m/s, k = 2.2 at 100 m" in view.map_figure.layout.title.text
    assert "onshore" not in view.summary


def test_sizing_maps_do_not_compute_power(monkeypatch):
    import power.maps

    def refuse(*_args, **_kwargs):
        raise AssertionError("a sizing map computed the power columns")

    monkeypatch.setattr(power.maps, "annual_energy_map", refuse)
    view = design_space_view({"nx": "30", "ny": "30", "site": "7,2"})
    assert view.map_figure is not None and "MWh" not in view.map_figure.data[0].hovertemplate
    assert POWER_MODEL_WORDS not in view.summary


@pytest.mark.parametrize(("text", "words"), [
    ("abc", "site 'abc' is not allowed: must be two numbers 'A,k'"),
    ("8.5", "site '8.5' is not allowed"),
    ("60,2", "Weibull scale A in (0, 50] m/s"),
    ("8,0.5", "Weibull shape k in [1, 10]"),
    ("", "site is empty"),
])
def test_a_bad_site_is_reported_beside_it(page, text, words):
    p = page("design_space")
    c = parse_controls({"site": text, "quantity": "annual_energy_MWh"})
    assert words in c.errors["site"] and [k for k, m in c.errors.items() if m] == ["site"]
    assert not c.map_valid and design_space_view(
        {"site": text, "quantity": "annual_energy_MWh"}).map_figure is None
    out = p.update_view({"site": text, "quantity": "annual_energy_MWh", "nx": "5"},
                        initial=True)
    assert out[p.MAP_TEXT.index("site")] is True
    assert words in out[len(p.MAP_TEXT) + p.MAP_FEEDBACK.index("site")]
    assert "fix the marked input(s) (site)" in str(out[-3])
    out = p.update_view({"site": text, "quantity": "annual_energy_MWh"}, initial=False)
    assert out[-4] is no_update and "last valid inputs" in str(out[-3])
    # a sizing quantity does not need the site: its map stays, the message is still shown
    c = parse_controls({"site": text})
    assert c.map_valid and words in c.errors["site"]
    assert design_space_view({"site": text, "nx": "5", "ny": "5"}).map_figure is not None


def test_a_power_grid_over_the_limit_says_so_and_starts_no_job(page, svc, monkeypatch):
    import power.maps

    p = page("design_space")
    monkeypatch.setattr(power.maps, "annual_energy_map", lambda *a, **k: pytest.fail("computed"))
    for nx, ny in (("101", "100"), ("300", "300")):  # over the power limit; over the sizing one
        values = {"quantity": "capacity_factor", "nx": nx, "ny": ny}
        view = design_space_view(values)
        assert view.map_figure is None
        assert ("power maps are computed in the page up to 10,000 designs (100 × 100); for "
                "more, the yield_map job: POST /api/jobs {kind: yield_map, ...}"
                ) in view.grid_message
        out = p.update_view(values, initial=False, svc=svc)
        grid_message, power_only, fig, notice, summary, run_disabled = (
            out[-6], out[-5], out[-4], out[-3], out[-2], out[-1])
        assert grid_message == view.grid_message and power_only is True
        assert "no power map" in fig.layout.annotations[0].text
        assert notice is None and summary == "" and run_disabled is True
        assert not parse_job_inputs(values).valid
        job_id, _ids, words, *_ = p.choose_job(svc, 1, {**values, "power-only": True}, [],
                                               None, None)
        assert job_id is no_update and "not mapped by a background sweep" in words
        data, status = p.download_payload(values, None, svc)
        assert data is None and "yield_map job" in status
    assert svc.list_runs() == []
    # the sizing quantities keep their background path on the same grid
    values = {"nx": "300", "ny": "300"}
    assert parse_job_inputs(values).valid
    out = p.update_view(values, initial=False, svc=svc)
    assert out[-6] == "" and out[-5] is False and out[-1] is False
    assert "Run in background" in out[-4].layout.annotations[0].text
    # the largest power grid computed at once
    assert not parse_controls({"quantity": "capacity_factor", "nx": "100",
                               "ny": "100"}).power_too_large


def test_the_link_carries_the_site():
    values = {**CONTROL_DEFAULTS, "site": "7.2,2.1", "quantity": "annual_energy_MWh"}
    query = control_query(values)
    assert dict(parse_qsl(query[1:])) == {"site": "7.2,2.1", "quantity": "annual_energy_MWh"}
    parsed, error, notes = parse_query(dict(parse_qsl(query[1:])))
    assert error is None and notes == [] and parsed["site"] == "7.2,2.1"
    assert control_query(parsed) == query and parse_controls(parsed).site == (7.2, 2.1)
    assert "site" not in control_query(CONTROL_DEFAULTS)
    parsed, _, _ = parse_query({"site": "windy"})
    assert parsed["site"] == "windy" and parse_controls(parsed).errors["site"]


def test_the_csv_of_a_power_map_has_its_columns(page):
    p = page("design_space")
    values = {**SMALL, "quantity": "rated_power_W"}
    data, status = p.download_payload(values)
    frame = pd.read_csv(io.StringIO(data["content"]))
    assert list(frame.columns[-len(MAP_COLUMNS):]) == list(MAP_COLUMNS) and len(frame) == 30
    expected = annual_energy_map(design_space_frame(parse_controls(values)),
                                 weibull_site(8.5, 2))
    assert frame["annual_energy_MWh"].to_numpy() == pytest.approx(
        expected["annual_energy_MWh"].to_numpy(), rel=1e-9)
    data, _ = p.download_payload({**SMALL})
    assert "annual_energy_MWh" not in pd.read_csv(io.StringIO(data["content"])).columns


def test_the_clicked_design_links_to_power_and_yield(page):
    from pages._forms import DEFAULT_TEXTS
    from pages._power_core import power_link

    p = page("design_space")
    values = {**DEFAULT_TEXTS, "battery_energy_density_Wh_kg": "150"}
    panel = p.clicked_design({"points": [{"x": 12, "y": 6}]}, "wl-d", values)
    buttons = {c.id: c.href for c in panel.children if getattr(c, "href", None)}
    texts = {**{n: values.get(n) for n in p.FIELD_NAMES}, X: "12", Y: "6"}
    assert buttons["ds-power-link"] == power_link(texts)
    assert buttons["ds-power-link"].startswith("/power?")
    assert "design.wingspan_m=6" in buttons["ds-power-link"]
    assert {"ds-simulate-takeoff", "ds-simulate-flight", "ds-simulate-campaign"} <= set(buttons)


def test_a_clicked_design_on_a_power_map_lists_its_year_too():
    """The hover of a power map has the main yield figures; the clicked design's panel every
    one, equal to ``annual_energy_map`` of the map's grid at that cell."""
    from pages._design_space_cell import cell_outputs, clicked_cell

    values = {**SMALL, "quantity": "capacity_factor", "site": "7,2"}
    c = parse_controls(values)
    frame = design_space_frame(c)
    full = frame.join(annual_energy_map(frame, weibull_site(7.0, 2.0)))
    row = full[full["rated_power_W"] > 0].iloc[3]
    click = {"points": [{"x": float(row[X]), "y": float(row[Y])}]}
    rows = cell_outputs(clicked_cell(click, values), values)
    assert rows == sizing_figures.design_rows(row.to_dict(), has_power=True)
    labels = [r[0] for r in rows]
    for label, unit, _, _ in sizing_figures.POWER_HOVER_OUTPUTS.values():
        assert label in labels and (label, unit) in [(r[0], r[2]) for r in rows]
    # a sizing map's click lists no yield
    assert len(cell_outputs(clicked_cell(click, SMALL), SMALL)) == \
        len(sizing_figures.HOVER_OUTPUTS)
