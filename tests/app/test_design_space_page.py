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

import figures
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
    from app import create_app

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
    for quantity in figures.MAP_QUANTITIES:
        for scale in ("log", "linear"):
            view = design_space_view({"quantity": quantity, "scale": scale, "nx": "4",
                                      "ny": "3", "kind": "contour"})
            assert view.map_figure.data[0].type == "contour"


_number = st.floats(min_value=0.01, max_value=1e4, allow_nan=False).map(lambda v: f"{v:.6g}")


@given(st.fixed_dictionaries({}, optional={
    "axes": st.sampled_from(["wl-d", "wl-L", "L-d"]),
    "quantity": st.sampled_from(list(figures.MAP_QUANTITIES)),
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
