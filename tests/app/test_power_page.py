"""The Power & yield page without a browser: its core (inputs, messages, the design's link, the
view), its figures (units, colours) and its callbacks' bodies."""

from __future__ import annotations

import math
import re
from urllib.parse import parse_qs, urlparse

import pytest
from dash import no_update

from figures import power as power_figures
from pages import _power_core as core
from pages._forms import DEFAULT_TEXTS, FIELDS, preset_texts
from pages._simulate_core import design_link
from power.annual import LOSS_CAUSES


def _query(link: str) -> dict[str, str]:
    return {k: v[0] for k, v in parse_qs(urlparse(link).query).items()}


@pytest.fixture(scope="module")
def default_view():
    return core.power_view(core.DEFAULTS, {})


def test_defaults_compute_with_finite_numbers(default_view):
    view = default_view
    assert view.valid and view.query == ""
    assert set(view.cards) == {"energy", "capacity", "rated", "winds", "launches",
                               "launch_limit"}
    for _label, value, _note in view.cards.values():
        numbers = re.findall(r"-?\d+(?:\.\d+)?", value)
        assert numbers and all(math.isfinite(float(n)) for n in numbers), value
    energy = float(view.cards["energy"][1].split()[0])
    assert 1.0 < energy < 200.0   # Table 20.1's 10 m wing at 8.5,2: about 36 MWh/yr
    assert "8.5" in view.site_text and "auto" in view.site_text
    assert "not simulated" in view.landing_note and "%" in view.landing_note
    shown = dict(view.design)
    assert shown["wingspan d"] == "10 m" and shown["wing area A"] == "10 m²"
    assert "mm" in shown["tether diameter"] and "kg" in shown["mass in flight m + dm"]
    assert {row[0] for row in view.limits} >= {"largest working tether force",
                                               "generator rating", "launch gust limit"}
    assert all(rule for _k, _v, rule in view.limits)
    assert len(view.table) == 30 and set(view.table[0]) == set(core.TABLE_COLUMNS)
    feasible = [r for r in view.table if not r["reason"]]
    assert feasible and all(math.isfinite(r["mean_cycle_power_W"]) for r in feasible)
    assert all(r["mean_cycle_power_W"] is None for r in view.table if r["reason"])


def test_the_default_site_is_stated_on_the_page(page):
    text = str(page("power").layout())
    assert "8.5,2" in text and core.DEFAULT_SITE_WORDS in text


BAD_INPUTS = [
    ("weibull", "0,2", "Weibull A,k"), ("weibull", "8.5", "Weibull A,k"),
    ("weibull", "", "Weibull A,k"), ("weibull", "8.5,0.5", "shape k"),
    ("retraction", "reel", "retraction"), ("retraction", None, "retraction"),
    ("turbulence", "stormy", "turbulence"), ("turbulence", "ti:3", "turbulence"),
    ("turbulence", "", "turbulence"), ("turbulence", "50", "turbulence"),
    ("landing", "6", "landing"), ("landing", "6:1.5", "landing"),
    ("landing", "60:1", "landing"), ("landing", "6:1,6:0.9", "landing"),
    ("landing", "a:b", "landing"),
]


@pytest.mark.parametrize(("name", "text", "words"), BAD_INPUTS)
def test_each_bad_input_has_its_message_naming_it(name, text, words):
    view = core.power_view({**core.DEFAULTS, name: text}, {})
    message = view.errors[name]
    assert message and words in message and "\n" not in message
    assert all(m is None for k, m in view.errors.items() if k != name)
    assert not view.valid and view.curve_figure is None and view.cards == {}


@pytest.mark.parametrize(("design", "words"), [
    ({"wingspan_m": "abc"}, "design.wingspan_m"),
    ({"aspect_ratio": "-1"}, "design.aspect_ratio"),
    ({"wing_loading_kg_m2": "60", "target_height_m": "3000"}, "infeasible"),
])
def test_a_bad_design_in_the_link_is_named(design, words):
    view = core.power_view(core.DEFAULTS, design)
    assert not view.valid and any(words in m for m in view.design_errors)
    assert all(m is None for m in view.errors.values())


def test_the_page_marks_a_bad_input_beside_it_and_keeps_the_last_results(page):
    power = page("power")
    first = power.update_view({**core.DEFAULTS, "turbulence": "stormy"}, {}, initial=True)
    n_text = len(core.TEXT_INPUTS)
    invalid, feedback = first[:n_text], first[n_text:n_text + len(core.INPUTS)]
    assert invalid == [False, True, False]
    assert "turbulence" in feedback[2] and feedback[0] == feedback[1] == feedback[3] == ""
    assert first[-1] is True                         # no CSV for nothing
    later = power.update_view({**core.DEFAULTS, "landing": "6"}, {}, initial=False)
    assert later[n_text - 1] is True and no_update in later
    good = power.update_view(core.DEFAULTS, {}, initial=True)
    assert good[-1] is False and all(f == "" for f in good[n_text:n_text + 4])


def test_landing_shares_that_cover_the_band_count_failed_landings():
    texts = {**core.DEFAULTS, "landing": "15:0.9,0:1"}   # unordered on purpose
    values, errors = core.parse_inputs(texts)
    assert not any(errors.values()) and values["landing"].winds_ms == (0.0, 15.0)
    view = core.power_view(texts, {})
    assert view.valid and view.landing_note is None
    assert "landing=15%3A0.9%2C0%3A1" in view.query


def test_the_link_round_trips_the_design():
    texts = preset_texts("table201-3")                 # the 20 m wing, every field shown
    link = core.power_link(texts)
    assert link.startswith("/power?") and _query(link)["design.wingspan_m"] == "20"
    page_texts, design, notes = core.parse_query(_query(link))
    assert design == texts and page_texts == core.DEFAULTS and not notes
    # the Simulate page's link carries the design the same way
    assert core.parse_query(_query(design_link(texts)))[1] == texts
    # the page's own link keeps its inputs and the design
    chosen = {**core.DEFAULTS, "weibull": "7,2.2", "retraction": "paper"}
    back = core.parse_query(_query("/power" + core.encode_query(core.query_of(chosen,
                                                                              design))))
    assert back[0] == chosen and back[1] == texts
    assert core.power_link(DEFAULT_TEXTS) == "/power"


def test_a_bad_link_is_reported_not_broken(page):
    texts, design, notes = core.parse_query({"weibull": "x", "zoom": "2",
                                             "design.nope": "1", "design.wingspan_m": "12"})
    assert texts["weibull"] == "x" and design["wingspan_m"] == "12"
    assert notes and "zoom" in notes[0] and "design.nope" in notes[0]
    text = str(page("power").layout(weibull="x", zoom="2"))
    assert "'x'" in text and "zoom" in text


def test_the_sizing_and_study_pages_link_here(page):
    texts = preset_texts("table201-1")
    href, disabled = core.power_button(texts)
    assert not disabled and _query(href)["design.wingspan_m"] == "5"
    assert core.power_button({**texts, "wingspan_m": "-1"}) == ("/power", True)
    assert core.power_button({**texts, "wing_loading_kg_m2": "60",
                              "target_height_m": "3000"})[1] is True
    assert page("sizing").power_link_callback(*[texts[n] for n in FIELDS])[0] == href
    from pages._design_study_core import power_page_link

    link = power_page_link({"design": {"wingspan": 12.0, "wing_loading": 8.0}})
    q = _query(link)
    assert q["design.wingspan_m"] == "12" and q["design.wing_loading_kg_m2"] == "8"


def test_the_csv_is_the_curve_shown(page):
    frame, name = core.curve_download(core.DEFAULTS, {})
    assert name.endswith("_glide.csv") and len(frame) == 30
    assert {"wind_ms", "mean_cycle_power_W", "reason"} <= set(frame.columns)
    data, status = page("power").download_payload(core.DEFAULTS, {})
    assert data["filename"] == name and "30 winds" in status
    none, why = core.curve_download({**core.DEFAULTS, "weibull": "0,2"}, {})
    assert none is None and "Weibull A,k" in why


# ------------------------------------------------------------------------------- figures


def _colour(trace) -> str | None:
    marker = getattr(trace, "marker", None)
    line = getattr(trace, "line", None)
    colour = getattr(line, "color", None) if getattr(trace, "mode", None) and "lines" in \
        trace.mode else None
    return colour or getattr(marker, "color", None)


def _axes(fig):
    layout = fig.layout.to_plotly_json()
    return {k: v for k, v in layout.items() if re.fullmatch(r"[xy]axis\d*", k)
            and v.get("visible", True)}


def _figures(view):
    return {"curve": view.curve_figure, "distribution": view.distribution_figure,
            "budget": view.budget_figure}


@pytest.mark.parametrize("texts", [core.DEFAULTS, {**core.DEFAULTS, "retraction": "paper",
                                                   "weibull": "6,1.8"}],
                         ids=["defaults", "paper"])
def test_figures_have_units_on_every_axis_and_distinct_colours(texts):
    view = core.power_view(texts, {"wingspan_m": "5"} if texts is not core.DEFAULTS else {})
    for name, fig in _figures(view).items():
        axes = _axes(fig)
        assert axes, name
        for key, axis in axes.items():
            title = (axis.get("title") or {}).get("text") or ""
            assert re.search(r"\[[^\]]+\]$", title), (name, key, title)
        colours = [_colour(t) for t in fig.data]
        assert all(colours) and len(colours) == len(set(colours)), (name, colours)
        assert fig.layout.legend.yref == "container"     # under the axis titles, not on them


def test_the_power_curve_marks_its_landmarks_and_leaves_gaps(default_view):
    fig = default_view.curve_figure
    texts = " ".join(a.text for a in fig.layout.annotations)
    assert "cut-in" in texts and "rated" in texts and "kW" in texts and "cut-out" in texts
    mean = next(t for t in fig.data if t.name == "mean cycle power")
    assert any(y is None or (isinstance(y, float) and math.isnan(y)) for y in mean.y)
    no_cycle = next(t for t in fig.data if t.name.startswith("no steady cycle"))
    assert len(no_cycle.x) > 0 and all(no_cycle.customdata)


def test_the_budget_adds_up_to_the_rated_energy(default_view):
    fig = default_view.budget_figure
    assert len(fig.data) == 1 + len(LOSS_CAUSES)
    total = sum(t.x[0] for t in fig.data)
    rated = float(default_view.cards["energy"][2].split()[1])
    assert total == pytest.approx(rated, rel=0.01)
    assert all("MWh/yr" in t.name for t in fig.data)
    assert {power_figures.LOSS_LABELS[c] for c in LOSS_CAUSES} == {
        t.name.split(":")[0] for t in fig.data[1:]}


def test_the_distribution_colours_the_band_apart(default_view):
    fig = default_view.distribution_figure
    band, outside, energy = fig.data
    assert band.marker.color != outside.marker.color and energy.yaxis == "y2"
    assert sum(band.y) + sum(outside.y) == pytest.approx(8766.0, rel=1e-6)


def test_a_design_without_a_cycle_gives_an_empty_budget():
    fig = power_figures.yield_budget_figure(0.0, dict.fromkeys(LOSS_CAUSES, 0.0), 0.0)
    assert not fig.data and "no rated power" in fig.layout.annotations[0].text
