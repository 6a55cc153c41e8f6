"""Budgets on the Design space page: boundaries, the shaded region, the solved curve, CSV."""

from __future__ import annotations

import io

import numpy as np
import pandas as pd
import pytest

from pages._design_space_core import control_query, design_space_view, parse_controls

# the power budgets are typed in kW, as the map shows the powers
VALUES = {"axes": "wl-d", "nx": "40", "ny": "30", "b_pg": "30", "b_pob": "10",
          "solve": "x-max"}


def test_each_budget_is_drawn_and_the_solved_curve_meets_them():
    view = design_space_view(VALUES)
    names = [t.name for t in view.map_figure.data]
    assert "P_g = 30 kW" in names and "P_ob = 10 kW" in names
    assert "breaks a budget" in names
    curve = next(t for t in view.map_figure.data if t.name.startswith("largest wing loading"))
    solved = view.solved
    assert len(solved) == 30 and list(curve.y) == list(solved["wingspan_m"])
    assert (solved["ground_power_W"] <= 30000).all() and (solved["onboard_power_W"] <= 1e4).all()
    assert set(solved["limited_by"]) <= {"P_g", "P_ob", "range", "feasibility"}
    # the boundary is where the map's designs cross the budget: a design just past the
    # solved wing loading breaks it
    from sizing import SizingInputs, size

    row = solved.iloc[10]
    beyond = size(SizingInputs(wingspan_m=row["wingspan_m"],
                               wing_loading_kg_m2=row["wing_loading_kg_m2"] * 1.001))
    assert beyond.ground_power_W > 30000 or beyond.onboard_power_W > 1e4


def test_the_link_keeps_the_budgets_and_a_bad_one_is_reported_beside_it():
    query = control_query({**VALUES, "b_ag": "150"})
    assert "b_pg=30" in query and "b_ag=150" in query and "b_pob=10" in query
    c = parse_controls({**VALUES, "b_ag": "-2"})
    assert "A_g budget" in c.errors["b_ag"] and "> 0" in c.errors["b_ag"]
    c = parse_controls({**VALUES, "b_v": "fast"})
    assert c.errors["b_v"] and "m/s" in c.errors["b_v"]
    assert parse_controls({**VALUES, "b_pg": ""}).budgets == {"max_onboard_power": 10000.0}
    c = parse_controls({**VALUES, "b_pg": "-1"})
    assert "P_g budget = -1 kW is not allowed" in c.errors["b_pg"]


def test_power_budgets_are_in_kw_like_the_map():
    """A P_g budget of 30 (kW) is 30,000 W to sizing.solve, and its line on a map coloured in
    kW is named in kW; the boundary lies where the map's values cross 30."""
    c = parse_controls(VALUES)
    assert c.budgets == {"max_ground_power": 30e3, "max_onboard_power": 10e3}
    view = design_space_view({**VALUES, "b_pob": ""})
    heat, line = view.map_figure.data[0], view.map_figure.data[1]
    assert "kW" in heat.colorbar.title.text and line.name == "P_g = 30 kW"
    assert line.contours.start == 30e3  # drawn on the SI column
    z = np.asarray(heat.z, dtype=float)  # log10 of kW
    assert np.nanmin(z) < np.log10(30) < np.nanmax(z)


def test_a_budget_keeps_the_map_axes_on_the_grid():
    """The axes span the grid's cells whatever a budget draws (it stretched y down to 0)."""
    for values in (VALUES, {**VALUES, "b_pg": "", "b_pob": ""}, {**VALUES, "kind": "contour"}):
        fig = design_space_view(values).map_figure
        x_range, y_range = list(fig.layout.xaxis.range), list(fig.layout.yaxis.range)
        step_x, step_y = 23 / 39, 19 / 29  # w_l 2-25 on 40 points, d 1-20 on 30
        cells = values.get("kind") != "contour"
        assert x_range == pytest.approx([2 - cells * step_x / 2, 25 + cells * step_x / 2])
        assert y_range == pytest.approx([1 - cells * step_y / 2, 20 + cells * step_y / 2])


def test_no_budget_no_overlay():
    view = design_space_view({"axes": "wl-d", "nx": "20", "ny": "20"})
    assert view.solved is None
    assert not any((t.name or "").startswith(("P_g =", "largest")) for t in view.map_figure.data)


def test_the_solved_curve_downloads_as_csv():
    from web import app as app_module

    app_module.create_app()
    import sys

    page = sys.modules["pages.design_space"]
    data, status = page.solved_payload({**VALUES, "axes": "L-d", "solve": "x-min",
                                        "b_ag": "300"})
    frame = pd.read_csv(io.StringIO(data["content"]))
    assert data["filename"] == "solved_rail_length_m_x-min_L-d.csv" and "30 points" in status
    ok = frame["rail_length_m"].notna()
    assert (frame.loc[ok, "ground_power_W"] <= 30000 * (1 + 1e-12)).all()
    assert np.all(frame.loc[ok, "ground_area_m2"] <= 300 * (1 + 1e-12))
    none, words = page.solved_payload({"axes": "wl-d"})
    assert none is None and "at least one budget" in words
