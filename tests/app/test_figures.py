"""figures.sizing: pure builders, units on every axis, infeasible designs masked, hover complete;
every module of figures/ pure, the plotly template set once by the package."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from figures import sizing as sizing_figures
from figures.common import empty_figure
from sizing import SizingInputs, sweep
from sizing.compare import QUANTITY_UNITS, fig204_frame, table201_comparison


def grid(base=None, nx=6, ny=5):
    return sweep(base, "expanded", wingspan_m=np.linspace(1, 20, ny),
                 wing_loading_kg_m2=np.linspace(2, 25, nx))


def test_hover_shows_the_main_outputs_with_their_units_and_a_click_every_one():
    frame = grid()
    fig = sizing_figures.design_space_figure(frame, "wing_loading_kg_m2", "wingspan_m",
                                             "added_mass_frac")
    trace = fig.data[0]
    hover = sizing_figures.hover_outputs("added_mass_frac", has_power=False)
    # the map's quantity first, then the budgets' quantities; no more (each is a grid to send)
    assert list(hover) == ["added_mass_frac", *sizing_figures.HOVER_MAIN]
    assert np.shape(trace.customdata) == (5, 6, len(hover))
    assert np.asarray(trace.customdata).dtype == np.float32
    for i, (label, unit, _, _) in enumerate(hover.values()):
        assert f"{label} = %{{customdata[{i}]" in trace.hovertemplate
        assert unit in trace.hovertemplate
    assert "click the design for all its outputs" in trace.hovertemplate
    # the rest is in a clicked design's rows: every output, with its unit, to the hover's digits
    rows = sizing_figures.design_rows(frame.iloc[7].to_dict())
    assert [r[0] for r in rows] == [v[0] for v in sizing_figures.HOVER_OUTPUTS.values()]
    assert [r[2] for r in rows] == [v[1] for v in sizing_figures.HOVER_OUTPUTS.values()]
    by_label = {label: value for label, value, _ in rows}
    assert by_label["on-board power P_ob"] == f"{frame.iloc[7].onboard_power_W / 1e3:#.3g}"
    assert by_label["dm / m"] == \
        f"{100 * frame.iloc[7].added_mass_kg / frame.iloc[7].mass_kg:#.3g}".rstrip(".")


def test_hover_values_are_the_sweeps_outputs_in_display_units():
    frame = grid()
    fig = sizing_figures.design_space_figure(frame, "wing_loading_kg_m2", "wingspan_m",
                                             "onboard_power_W")
    custom = np.asarray(fig.data[0].customdata)
    i = list(sizing_figures.hover_outputs("onboard_power_W", False)).index("onboard_power_W")
    row = frame[(frame.wingspan_m == frame.wingspan_m.max())
                & (frame.wing_loading_kg_m2 == frame.wing_loading_kg_m2.min())].iloc[0]
    assert custom[-1, 0, i] == pytest.approx(row.onboard_power_W / 1e3, rel=1e-6)


def test_rows_in_any_order_give_the_same_map():
    frame = grid()
    a = sizing_figures.design_space_figure(frame, "wing_loading_kg_m2", "wingspan_m",
                                           "added_mass_kg")
    b = sizing_figures.design_space_figure(frame.sample(frac=1, random_state=1),
                                           "wing_loading_kg_m2", "wingspan_m", "added_mass_kg")
    assert np.array_equal(np.asarray(a.data[0].z), np.asarray(b.data[0].z))


def test_not_a_grid_or_bad_choice_raises():
    frame = grid()
    with pytest.raises(ValueError, match="not a full grid"):
        sizing_figures.design_space_figure(frame.iloc[:-1], "wing_loading_kg_m2", "wingspan_m",
                                           "ground_power_W")
    with pytest.raises(ValueError, match="quantity"):
        sizing_figures.design_space_figure(frame, "wing_loading_kg_m2", "wingspan_m", "x")
    with pytest.raises(ValueError, match="kind"):
        sizing_figures.design_space_figure(frame, "wing_loading_kg_m2", "wingspan_m",
                                           "ground_power_W", kind="3d")


def test_all_feasible_has_no_mask_and_says_so():
    fig = sizing_figures.design_space_figure(grid(), "wing_loading_kg_m2", "wingspan_m",
                                             "ground_area_m2")
    assert len(fig.data) == 1 and "all feasible" in fig.layout.title.text
    assert fig.data[0].colorbar.title.text.endswith("(m²)")


def test_log_colours_label_the_bar_in_units():
    fig = sizing_figures.design_space_figure(grid(), "wing_loading_kg_m2", "wingspan_m",
                                             "ground_power_W", log_colour=True)
    bar = fig.data[0].colorbar
    assert "log scale" in bar.title.text and "kW" in bar.title.text
    assert np.allclose(np.asarray(bar.tickvals), np.log10([float(t) for t in bar.ticktext]))


def test_fig204_lines_reproduce_the_chapters_panels_and_note_infeasible_stretches():
    fig = sizing_figures.fig204_lines(fig204_frame(points=20))
    assert len(fig.data) == 4 and "kW" in fig.layout.yaxis.title.text
    weak = sweep(SizingInputs(battery_energy_density_Wh_kg=3.0), "expanded",
                 wing_loading_kg_m2=np.linspace(2, 25, 30)).assign(panel="a")
    assert (~weak.feasible).any() and weak.feasible.any()
    fig = sizing_figures.fig204_lines(weak, as_fraction=True)
    assert any("infeasible for w_l" in a.text for a in fig.layout.annotations)
    assert "% of P_m" in fig.layout.yaxis.title.text


def test_table201_rows_and_figure():
    comparison = table201_comparison()
    rows = sizing_figures.table201_rows(comparison, QUANTITY_UNITS)
    assert len(rows) == len(QUANTITY_UNITS)
    by_quantity = {r["quantity"]: r for r in rows}
    power = by_quantity["peak ground power P_g (kW)"]
    assert (power["Aircraft 3|ours"], power["Aircraft 3|chapter"]) == ("124", "124")
    assert by_quantity["P_m at 15 m/s (kW)"]["Aircraft 3|ours"] == "1200"
    assert by_quantity["v* (with m + dm) (m/s)"]["Aircraft 1|chapter"] == "–"
    assert all("nan" not in str(v).lower() for r in rows for v in r.values())
    fig = sizing_figures.table201_figure(comparison, QUANTITY_UNITS)
    assert len(fig.data) == 3 and "%" in fig.layout.xaxis.title.text


def test_breakdown_and_empty_figures():
    fig = sizing_figures.ground_power_breakdown_figure({"a": 1000.0, "b": 500.0}, "expanded")
    assert list(fig.data[0].x) == [1.0, 0.5] and fig.layout.xaxis.title.text == "power (kW)"
    assert empty_figure("hello").layout.annotations[0].text == "hello"


def test_figure_modules_are_pure():
    modules = sorted(Path(sizing_figures.__file__).parent.glob("*.py"))
    assert len(modules) >= 7, modules  # __init__, common, sizing, flight, envelope, study, power
    for path in modules:
        source = path.read_text()
        assert "import dash" not in source and "open(" not in source, path.name


def test_the_package_sets_the_template_once():
    """Importing any figure module sets the app's plotly_white default (figures/__init__.py);
    no module sets or passes the template itself."""
    import plotly.io as pio

    assert pio.templates.default == "plotly_white"
    package = Path(sizing_figures.__file__).parent
    assert "pio.templates.default" in (package / "__init__.py").read_text()
    for path in package.glob("*.py"):
        if path.name != "__init__.py":
            assert "template" not in path.read_text().replace("hovertemplate", "").replace(
                "texttemplate", ""), path.name


def test_added_mass_fraction_map():
    frame = grid()
    fig = sizing_figures.design_space_figure(frame, "wing_loading_kg_m2", "wingspan_m",
                                             "added_mass_frac")
    z = np.asarray(fig.data[0].z, dtype=float)
    expected = (frame.added_mass_kg / frame.mass_kg * 100).to_numpy()
    assert np.nanmax(z) == pytest.approx(expected.max(), rel=1e-6)  # float32 colours
    assert isinstance(frame, pd.DataFrame)


def test_rounding_of_printed_values():
    assert sizing_figures._rounding(15.7) == pytest.approx(0.05)
    assert sizing_figures._rounding(124.0) == 0.5
    assert sizing_figures._rounding(0.5) == pytest.approx(0.05)
