"""Budgets on the Design space page: boundaries, the shaded region, the solved curve, CSV."""

from __future__ import annotations

import io

import numpy as np
import pandas as pd

from pages._design_space_core import control_query, design_space_view, parse_controls

VALUES = {"axes": "wl-d", "nx": "40", "ny": "30", "b_pg": "30000", "b_pob": "10000",
          "solve": "x-max"}


def test_each_budget_is_drawn_and_the_solved_curve_meets_them():
    view = design_space_view(VALUES)
    names = [t.name for t in view.map_figure.data]
    assert "P_g = 30000 W" in names and "P_ob = 10000 W" in names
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
    assert "b_pg=30000" in query and "b_ag=150" in query and "b_pob=10000" in query
    c = parse_controls({**VALUES, "b_ag": "-2"})
    assert "A_g budget" in c.errors["b_ag"] and "> 0" in c.errors["b_ag"]
    c = parse_controls({**VALUES, "b_v": "fast"})
    assert c.errors["b_v"] and "m/s" in c.errors["b_v"]
    assert parse_controls({**VALUES, "b_pg": ""}).budgets == {"max_onboard_power": 10000.0}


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
