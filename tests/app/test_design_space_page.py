"""The Design space page's logic: controls, links, the map, Fig. 20.4 lines, the CSV."""

from __future__ import annotations

import base64
import io
import sys
from urllib.parse import parse_qsl

import numpy as np
import pandas as pd
import pytest
from dash import no_update
from hypothesis import given
from hypothesis import strategies as st

from figures import sizing as sizing_figures
from pages._design_space_core import (
    CONTROL_DEFAULTS,
    control_query,
    design_space_frame,
    design_space_view,
    lines_figure,
    parse_controls,
    parse_query,
)
from sizing.model import OUTPUT_NAMES
from sizing.sweep import INPUT_NAMES


def page():
    from web.app import create_app

    create_app()
    return sys.modules["pages.design_space"]


def test_defaults_are_valid_and_give_a_map():
    c = parse_controls({})
    assert c.valid and (c.nx, c.ny) == (100, 100)
    view = design_space_view({})
    assert view.map_figure is not None and control_query({}) == ""
    heat = view.map_figure.data[0]
    assert np.shape(heat.z) == (100, 100)
    assert "10,000 designs" in view.summary and "all feasible" in view.summary


@pytest.mark.parametrize(("key", "text", "words"), [
    ("nx", "abc", "grid points along x is not a number: 'abc'; must be a whole number from 2"),
    ("nx", "1", "grid points along x = 1 is not allowed: must be a whole number from 2 to 2000"),
    ("ny", "2001", "whole number from 2 to 2000"),
    ("ny", "2.5", "whole number"),
    ("wl_min", "-1", "minimum: w_l = -1 is not allowed"),
    ("d_max", "0.5", "must be greater than the minimum 1"),
    ("axes", "x-y", "axes 'x-y' is not allowed"),
    ("quantity", "speed", "must be one of"),
    ("spans", "1, 2, 3, 4, 5", "at most 4 wingspans"),
    ("spans", "1, -2", "d = -2 is not allowed"),
    ("spans", "", "give 1 to 4 wingspans"),
    ("wingspan_m", "abc", "d is not a number"),
])
def test_bad_control_is_reported_beside_it(key, text, words):
    c = parse_controls({key: text})
    assert words in c.errors[key]
    assert [k for k, m in c.errors.items() if m] == [key]


def test_ranges_off_the_axes_are_not_checked_but_wing_loading_always_is():
    assert parse_controls({"L_min": "abc"}).valid  # L not on the default axes
    assert not parse_controls({"axes": "wl-L", "L_min": "abc"}).valid
    assert not parse_controls({"axes": "L-d", "wl_max": "1"}).valid  # used by Fig. 20.4


def test_spans_error_blocks_the_lines_not_the_map():
    c = parse_controls({"spans": "x"})
    assert c.map_valid and not c.lines_valid
    assert design_space_view({"spans": "x"}).map_figure is not None
    assert lines_figure({"spans": "x"})[1] is None


def test_link_round_trips():
    values = {**CONTROL_DEFAULTS, "axes": "wl-L", "nx": "30", "quantity": "added_mass_kg",
              "battery_energy_density_Wh_kg": "100"}
    query = control_query(values)
    assert dict(parse_qsl(query[1:])) == {"axes": "wl-L", "nx": "30",
                                          "quantity": "added_mass_kg",
                                          "battery_energy_density_Wh_kg": "100"}
    parsed, error, notes = parse_query(dict(parse_qsl(query[1:])))
    assert error is None and notes == [] and control_query(parsed) == query
    parsed, error, notes = parse_query({"nx": "abc", "zoom": "3", "preset": "x"})
    assert parsed["nx"] == "abc" and "zoom" in notes[0] and "preset='x'" in error


@pytest.mark.parametrize("axes", ["wl-d", "wl-L", "L-d"])
def test_map_axes_carry_units_and_the_fixed_input_is_named(axes):
    view = design_space_view({"axes": axes, "nx": "7", "ny": "5"})
    fig = view.map_figure
    assert np.shape(fig.data[0].z) == (5, 7)
    assert "(" in fig.layout.xaxis.title.text and "(" in fig.layout.yaxis.title.text
    assert "kW" in fig.data[0].colorbar.title.text
    fixed = {"wl-d": "L = 12 m", "wl-L": "d = 10 m", "L-d": "w_l = 15 kg/m²"}[axes]
    assert fixed in fig.layout.title.text and fixed in view.summary


def test_infeasible_region_masked_and_labelled():
    view = design_space_view({"battery_energy_density_Wh_kg": "3", "nx": "40", "ny": "30",
                              "quantity": "onboard_power_W"})
    fig = view.map_figure
    main, mask = fig.data[0], fig.data[1]
    z, m = np.asarray(main.z, dtype=float), np.asarray(mask.z, dtype=float)
    assert np.isnan(z).any() and np.isfinite(z).any()
    assert np.array_equal(np.isnan(z), np.isfinite(m))  # grey exactly where the map is blank
    assert "infeasible" in mask.hovertemplate
    assert any("infeasible" in a.text for a in fig.layout.annotations)
    assert any(t.name == "infeasible region" for t in fig.data)
    assert "infeasible (grey)" in view.summary


def test_callback_bodies():
    p = page()
    out = p.update_view({"nx": "abc"}, initial=False)
    assert out[p.MAP_TEXT.index("nx")] is True
    fig, notice, run_disabled = out[-4], out[-3], out[-1]
    assert fig is no_update and "last valid inputs" in str(notice) and run_disabled
    out = p.update_view({"nx": "abc"}, initial=True)
    assert "No map yet" in str(out[-3]) and out[-4] is not no_update
    assert p.link_view({"nx": "30", "spans": "5"}) == ("?nx=30&spans=5",
                                                       "/design-space?nx=30&spans=5")
    fig, invalid, message, _ = p.update_lines_view({"spans": "1.6, 10, 20"}, True)
    assert not invalid and len([a for a in fig.layout.annotations if "d =" in a.text]) == 3


def test_download_is_the_sweep_as_shown():
    p = page()
    data, status = p.download_payload({"axes": "wl-L", "nx": "6", "ny": "4"})
    assert data["filename"] == "design_space_wl-L_6x4.csv"
    content = data["content"] if not data.get("base64") else base64.b64decode(data["content"])
    frame = pd.read_csv(io.StringIO(content if isinstance(content, str) else content.decode()))
    assert len(frame) == 24 and "24 designs" in status
    expected = [c for n in INPUT_NAMES for c in ([n, "battery_energy_density_J_kg"]
                                                 if n == "battery_energy_density_Wh_kg" else [n])
                ] + list(OUTPUT_NAMES)
    assert list(frame.columns) == expected
    assert sorted(frame["rail_length_m"].unique()) == pytest.approx(np.linspace(2, 30, 4))
    c = parse_controls({"axes": "wl-L", "nx": "6", "ny": "4"})
    assert len(design_space_frame(c)) == 24
    data, status = p.download_payload({"nx": "0"})
    assert data is None and "Fix the marked inputs" in status


def test_every_quantity_maps():
    for quantity in sizing_figures.MAP_QUANTITIES:
        for scale in ("log", "linear"):
            view = design_space_view({"quantity": quantity, "scale": scale, "nx": "4",
                                      "ny": "3", "kind": "contour"})
            assert view.map_figure.data[0].type == "contour"


_number = st.floats(min_value=0.01, max_value=1e4, allow_nan=False).map(lambda v: f"{v:.6g}")


@given(st.fixed_dictionaries({}, optional={
    "axes": st.sampled_from(["wl-d", "wl-L", "L-d"]),
    "quantity": st.sampled_from(list(sizing_figures.MAP_QUANTITIES)),
    "kind": st.sampled_from(["heatmap", "contour"]),
    "nx": st.integers(-5, 300).map(str), "ny": st.text(max_size=4),
    "wl_min": _number, "d_max": _number, "spans": st.text(max_size=12),
    "wingspan_m": _number | st.text(max_size=5), "target_height_m": _number,
}))
def test_any_link_round_trips_and_never_raises(values):
    query = control_query(values)
    parsed, error, notes = parse_query(dict(parse_qsl(query[1:], keep_blank_values=True)))
    assert error is None and notes == []
    assert control_query(parsed) == query
    c = parse_controls(parsed)
    assert all(isinstance(m, str) for m in c.errors.values() if m)


# ------------------------------------------------------------ a cancelled background sweep


def _cancelled_sweep(svc, values):
    """A sweep of ``values``'s grid cancelled after part of chunk 0 (its first block of
    designs) and all of chunk 1: the finished designs are not the table's first rows."""
    from jobs import kinds
    from pages._design_space_core import sweep_job_params

    kind = kinds.get("sweep")
    params = kind.validate(sweep_job_params(parse_controls(values)))
    plan = kind.plan(params)
    run_id = svc.store.create_run("sweep", params, seed=None, n_chunks=len(plan),
                                  units_total=int(plan[-1][1]), unit_name="designs",
                                  backend="inline")
    calls = iter([False] + [True] * 10)  # one block of chunk 0, then the cancel
    for index, stop_early in ((1, False), (0, True)):
        assert svc.store.claim_chunk(run_id, index)
        out = kind.run_chunk(params, plan[index], lambda _done: None,
                             (lambda: next(calls)) if stop_early else (lambda: False))
        svc.store.complete_chunk(run_id, index, tables=out.tables, summary=out.summary,
                                 units=out.units, partial=out.partial)
    svc.cancel(run_id)
    return run_id


def test_a_cancelled_sweep_maps_the_designs_it_finished(svc):
    from jobs.kinds import SWEEP_BLOCK_DESIGNS, SWEEP_CHUNK_DESIGNS
    from pages import _jobs_ui as jui

    p = page()
    values = {"nx": "450", "ny": "500", "scale": "linear"}  # 225,000 designs: two chunks
    run_id = _cancelled_sweep(svc, values)
    status = svc.status(run_id)
    sized = SWEEP_BLOCK_DESIGNS + (225_000 - SWEEP_CHUNK_DESIGNS)
    assert status["status"] == "cancelled" and status["partial"]
    assert status["summary"]["designs"] == sized == 75_000
    done = jui.panel_state(svc, run_id, None)[-1]
    assert done == {"id": run_id, "status": "cancelled", "has_result": True}
    out = p.update_view(values, initial=False, done=done, svc=svc)
    fig, notice, summary = out[-4], out[-3], out[-2]
    heat = fig.data[0]
    z = np.asarray(heat.z, dtype=float)
    assert z.shape == (400, 400)  # the whole grid's extent, thinned as a finished run's
    assert heat.y[0] == 1.0 and heat.y[-1] == 20.0 and heat.x[-1] == 25.0
    assert "75,000 of 225,000 designs sized" in fig.layout.title.text
    assert "cancelled after 75,000 / 225,000 designs" in str(notice)
    assert summary.startswith("75,000 of 225,000 designs (450 × 500) sized in the background "
                              "before the run was cancelled")
    assert "the CSV holds every design sized" in summary
    assert "infeasible" not in [t.name for t in fig.data]  # the missing designs are not grey
    # each drawn cell holds the run's own value; the cells it had not reached are blank
    finished = svc.result(run_id, tables=["designs"]).tables["designs"]
    xs, ys = np.meshgrid(np.asarray(heat.x, dtype=float), np.asarray(heat.y, dtype=float))
    drawn = pd.DataFrame({"wing_loading_kg_m2": xs.ravel(), "wingspan_m": ys.ravel(),
                          "z": z.ravel()})
    merged = drawn.merge(finished, on=["wing_loading_kg_m2", "wingspan_m"], how="left")
    has = merged["ground_power_W"].notna()
    assert 0 < has.sum() < len(merged)
    assert np.allclose(merged.loc[has, "z"], merged.loc[has, "ground_power_W"] / 1e3)
    assert merged.loc[~has, "z"].isna().all()
    # the rows of chunk 1 (the wingspans near 20 m) are drawn: they are no table prefix
    assert np.isfinite(z[-1]).all() and np.isnan(z[200]).all()
    # reopened by its id (the link's run, no done yet): the same map
    again = p.update_view(values, initial=True, done=None, svc=svc, run_id=run_id)
    assert "75,000 of 225,000 designs sized" in again[-4].layout.title.text
    # the CSV link serves the designs it finished
    data, link = p.download_payload(values, done, svc)
    assert data is None and f"/api/jobs/{run_id}/result.csv?table=designs" in str(link)
    assert "75,000 of 225,000 designs sized before the cancel" in str(link)


def test_a_sweep_cancelled_before_any_design_has_no_map(svc):
    from jobs import kinds
    from pages import _jobs_ui as jui
    from pages._design_space_core import sweep_job_params

    p = page()
    values = {"nx": "450", "ny": "500"}
    params = kinds.get("sweep").validate(sweep_job_params(parse_controls(values)))
    run_id = svc.store.create_run("sweep", params, seed=None, n_chunks=2, units_total=225_000,
                                  unit_name="designs", backend="inline")
    svc.cancel(run_id)
    done = jui.panel_state(svc, run_id, None)[-1]
    assert done["has_result"] is False
    out = p.update_view(values, initial=False, done=done, svc=svc)
    assert "cancelled before it had finished any design" in str(out[-3])
    assert "press 'Run in background'" in out[-4].layout.annotations[0].text


def test_partial_map_figure_leaves_designs_not_sized_blank_not_grey():
    from pages._design_space_core import _pad_to_grid

    c = parse_controls({"nx": "6", "ny": "4", "battery_energy_density_Wh_kg": "3"})
    full = design_space_frame(c)
    part = _pad_to_grid(full.iloc[:10], {"wing_loading_kg_m2": np.linspace(2, 25, 6),
                                         "wingspan_m": np.linspace(1, 20, 4)})
    assert len(part) == 24 and part["sized"].sum() == 10
    assert not part.loc[~part["sized"], "feasible"].any()
    fig = sizing_figures.design_space_figure(part, "wing_loading_kg_m2", "wingspan_m",
                                             "ground_power_W", of_designs=24, sized_designs=10)
    z = np.asarray(fig.data[0].z, dtype=float)
    grey = [t for t in fig.data if t.name == "infeasible"]
    mask = np.isfinite(np.asarray(grey[0].z, dtype=float)) if grey else np.zeros_like(z, bool)
    sized = part.sort_values(["wingspan_m", "wing_loading_kg_m2"])["sized"].to_numpy()
    assert not mask.ravel()[~sized].any() and np.isnan(z.ravel()[~sized]).all()
    assert "10 of 24 designs sized" in fig.layout.title.text


# --------------------------------------------------------------------------- clicked cell

#: a default-grid cell as Plotly reports a click on it: w_l 2-25 and d 1-20 on 100 points
CELL = {"points": [{"x": 2 + 23 * 57 / 99, "y": 1 + 19 * 48 / 99}]}  # 15.2424..., 10.2121...


def test_a_clicked_cell_is_rounded_to_the_grid_step_shown_and_carried():
    from pages._forms import DEFAULT_TEXTS

    ds = page()
    out = ds.clicked_design(CELL, "wl-d", dict(DEFAULT_TEXTS))
    text = str(out)
    # steps 0.23 kg/m² and 0.19 m: one decimal tells neighbouring cells apart
    assert "w_l = 15.2 kg/m²" in text and "d = 10.2 m" in text
    assert "15.24" not in text and "10.21" not in text
    href = next(c.href for c in out.children if getattr(c, "id", None) == "ds-simulate-takeoff")
    query = dict(parse_qsl(href.split("?", 1)[1]))
    assert query["design.wing_loading_kg_m2"] == "15.2" and query["design.wingspan_m"] == "10.2"


@pytest.mark.parametrize(("lo", "hi", "n", "value", "text"), [
    ("2", "25", "100", 15.01010101, "15"),      # step 0.232: 1 decimal (15.0)
    ("1", "20", "100", 4.070707, "4.1"),        # step 0.192
    ("1", "20", "1000", 4.0707, "4.07"),        # step 0.019: 2 decimals
    ("2", "30", "29", 17.0, "17"),              # step 1: whole numbers
    ("100", "5000", "50", 1200.0, "1200"),      # step 100: to hundreds
])
def test_the_grid_step_sets_the_clicked_digits(lo, hi, n, value, text):
    from pages._design_space_cell import clicked_cell

    neighbours = (float(hi) - float(lo)) / (int(n) - 1)
    values = {"axes": "wl-d", "d_min": lo, "d_max": hi, "ny": n, "nx": "20"}  # sized inline
    cell = clicked_cell({"points": [{"x": 10.0, "y": value}]}, values)
    assert cell.y_text == text and cell.dy == pytest.approx(neighbours)
    # the neighbouring cells read differently
    above = clicked_cell({"points": [{"x": 10.0, "y": value + neighbours}]}, values)
    assert above.y_text != cell.y_text


def test_a_click_outlines_its_cell_and_a_redraw_clears_it():
    from pages._forms import DEFAULT_TEXTS

    ds = page()
    panel, patch = ds.clicked_view(CELL, "wl-d", dict(DEFAULT_TEXTS))
    shapes = next(op for op in patch.to_plotly_json()["operations"]
                  if op["location"] == ["layout", "shapes"])["params"]["value"]
    x, y = CELL["points"][0]["x"], CELL["points"][0]["y"]
    assert shapes[0]["type"] == "rect"  # the cell, and a ring round it of fixed size
    assert {(s["xanchor"], s["yanchor"]) for s in shapes[1:]} == {(x, y)}
    assert shapes[0]["x0"] == pytest.approx(x - 23 / 99 / 2)
    assert shapes[0]["x1"] == pytest.approx(x + 23 / 99 / 2)
    assert shapes[0]["y0"] == pytest.approx(y - 19 / 99 / 2)
    assert "outlined on the map" in str(panel)
    hint, figure = ds.clicked_view(CELL, "wl-d", dict(DEFAULT_TEXTS), redrawn=True)
    assert "Click a design" in str(hint) and figure is no_update


def test_the_range_of_an_input_off_the_axes_is_not_offered():
    """On w_l x d, L is held at its 'Other inputs' value: its range row is hidden and the
    words say where L comes from; w_l's range stays for Fig. 20.4, saying so."""
    from pages._design_space_core import range_rows_view

    rows = range_rows_view("wl-d", {"rail_length_m": "8"})
    assert rows["wing_loading_kg_m2"] == (True, "") and rows["wingspan_m"] == (True, "")
    shown, words = rows["rail_length_m"]
    assert not shown and "L = 8 m" in words and "Other inputs" in words
    rows = range_rows_view("L-d", {})
    assert rows["rail_length_m"] == (True, "")
    shown, words = rows["wing_loading_kg_m2"]
    assert shown and "w_l = 15 kg/m²" in words and "Fig. 20.4" in words
    assert not range_rows_view("wl-L", {})["wingspan_m"][0]
    ds = page()
    assert ds.range_rows("wl-d", "15", "10", "12")[2] == {"display": "none"}


def test_the_hover_reads_the_axis_values_as_the_clicked_design_does():
    """The hover shows a cell's w_l and d to the grid's step, as the click panel does (not
    14.55 beside a clicked 14.5)."""
    view = design_space_view({"wl_min": "2", "wl_max": "25", "nx": "40",
                              "d_min": "1", "d_max": "20", "ny": "1000"})
    template = view.map_figure.data[0].hovertemplate
    assert "%{x:.1~f} kg/m²" in template and "%{y:.2~f} m" in template
    coarse = design_space_view({"L_min": "2", "L_max": "30", "nx": "29", "axes": "L-d"})
    assert "%{x:.0~f} m" in coarse.map_figure.data[0].hovertemplate


def test_a_background_grid_clicked_reads_to_the_step_drawn():
    """A 2000-point axis is drawn on 400 of its points: a click reads to that step."""
    from pages._design_space_cell import clicked_cell

    cell = clicked_cell({"points": [{"x": 10.0, "y": 4.0707}]},
                        {"axes": "wl-d", "nx": "2000", "ny": "2000"})
    assert cell.y_text == "4.07" and cell.dy == pytest.approx(19 / 399)


def test_a_clicked_cell_lists_every_output_its_hover_left_out():
    """The hover shows the main outputs (the map's 1 MB of JSON was mostly the rest); the
    clicked design's panel lists every output with its unit, at the cell's grid values: the
    values the full hover showed."""
    from pages._design_space_cell import cell_outputs, clicked_cell
    from pages._forms import DEFAULT_TEXTS

    ds = page()
    values = {**DEFAULT_TEXTS, "form": "factored"}
    panel = ds.clicked_design(CELL, "wl-d", values)
    listed = next(c for c in panel.children if getattr(c, "id", None) == "ds-clicked-outputs")
    items = [li.children for li in listed.children[1].children]
    assert len(items) == len(sizing_figures.HOVER_OUTPUTS)
    for (label, unit, _, _), item in zip(sizing_figures.HOVER_OUTPUTS.values(), items,
                                         strict=True):
        assert item.startswith(f"{label} = ") and item.endswith(f" {unit}")
    # the cell's own row of the map's sweep (not the rounded design the links carry), in the
    # form chosen
    c = parse_controls(values)
    frame = design_space_frame(c)
    x, y = CELL["points"][0]["x"], CELL["points"][0]["y"]
    row = frame.loc[np.isclose(frame.wing_loading_kg_m2, x) & np.isclose(frame.wingspan_m, y)]
    assert len(row) == 1
    expected = sizing_figures.design_rows(row.iloc[0].to_dict())
    assert cell_outputs(clicked_cell(CELL, {**values, "axes": "wl-d"}), values) == expected
    assert f"ground power P_g = {row.iloc[0].ground_power_W / 1e3:#.3g} kW" in items
    expanded = cell_outputs(clicked_cell(CELL, {"axes": "wl-d"}), dict(DEFAULT_TEXTS))
    assert expanded != expected  # Eq. (20.4)'s form changes P_g
    # an infeasible cell has no outputs (nor had its hover)
    bad = {**values, "target_height_m": "3000"}
    assert cell_outputs(clicked_cell({"points": [{"x": 60.0, "y": 10.0}]}, bad), bad) is None


def test_the_map_callback_sends_a_few_hundred_kilobytes_and_sizes_a_grid_once():
    """The default 100 x 100 map was 1 MB of JSON (15 hover values a design, float64 colours):
    now the main hover values in float32; and a grid is sized once for its map, its CSV and
    another colour scale."""
    from dash._utils import to_json

    from pages._design_space_core import sized_grid

    ds = page()
    sized_grid.cache_clear()
    out = ds.update_view({}, initial=True)
    assert len(to_json(out)) < 450_000
    ds.update_view({"scale": "linear", "kind": "contour"}, initial=False)
    ds.download_payload({})
    info = sized_grid.cache_info()
    assert (info.misses, info.hits) == (1, 2)
    assert design_space_frame(parse_controls({})) is design_space_frame(parse_controls({}))
