"""What the Power & yield page shows, as plain Python: the inputs' texts and a sized design's
field texts in, a ``PowerView`` out (a message per bad input, the design and its limits, the
cards, the three figures, the per-wind table).

The design travels in the link as the Sizing page's fields under ``design.<name>``, exactly as
:func:`pages._simulate_core.design_link` writes them (the fields the link leaves out keep the
sizing's defaults, Table 20.1's aircraft 2); :func:`power_link` writes the page's link from
the Sizing page's field texts. The page's own inputs: the site (``weibull=A,k``), the
retraction (``glide`` or ``paper``), the turbulence of each wind bin (``auto``, a MIL-F-8785C
level, a W20 or ``ti:X``) and the landed shares a campaign measured (``landing=WIND:SHARE,...``,
empty: not simulated). The design's curve and year come from :func:`power.evaluate.evaluate_design`
(about 0.15 s, so the page computes in its callback; the last few are cached for the CSV).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from typing import Any

import pandas as pd

from ._forms import (
    DEFAULT_TEXTS,
    FIELDS,
    as_text,
    encode_query,
    field_query,
    format_value,
    parse_field,
    parse_number,
)

__all__ = ["DESIGN_PREFIX", "DEFAULTS", "INPUTS", "TEXT_INPUTS", "RETRACTIONS",
           "DEFAULT_SITE_WORDS", "LANDING_GROUND_HEIGHT_M", "TABLE_COLUMNS", "PowerView",
           "parse_query", "parse_inputs", "parse_landing", "design_values", "power_view",
           "power_link", "power_button", "curve_download", "query_of"]

#: the design's keys in the link (as the Simulate and Landing campaign pages carry it)
DESIGN_PREFIX = "design."
#: the page's inputs and their defaults (what an empty link means)
DEFAULTS = {"weibull": "8.5,2", "retraction": "glide", "turbulence": "auto", "landing": ""}
#: the default site in words, as the page states it
DEFAULT_SITE_WORDS = "a good onshore site at 100 m"
#: each input's name in messages and labels
INPUTS = {"weibull": "Weibull A,k", "retraction": "retraction", "turbulence": "turbulence",
          "landing": "landing"}
#: the inputs typed as text (the retraction is a choice)
TEXT_INPUTS = ("weibull", "turbulence", "landing")
RETRACTIONS = {
    "glide": "glide back along the tether line (the rigid wing's; default)",
    "paper": "reel in at a ground tether force (van der Vlugt et al. 2019)",
}
#: the height of the ground wind the landed shares are given at (power.annual: 10 m) [m]
LANDING_GROUND_HEIGHT_M = 10.0
#: the largest ground wind a landed share may be given at [m/s]
LANDING_MAX_WIND_MS = 40.0
_LANDING_FORM = ("WIND:SHARE pairs separated by commas, e.g. 0:1,6:0.95 (the ground wind at "
                 f"{LANDING_GROUND_HEIGHT_M:g} m in m/s, the share landed within [0, 1])")

#: the per-wind table: column id -> (heading, number format, scale from the curve's SI column)
TABLE_COLUMNS: dict[str, tuple[str, str, float]] = {
    "wind_ms": ("wind [m/s]", ".1f", 1.0),
    "mean_cycle_power_W": ("mean cycle power [kW]", ".3g", 1e-3),
    "traction_power_W": ("traction [kW]", ".3g", 1e-3),
    "retraction_power_W": ("retraction [kW]", ".3g", 1e-3),
    "transition_power_W": ("transition [kW]", ".3g", 1e-3),
    "cycle_time_s": ("cycle time [s]", ".3g", 1.0),
    "duty_cycle": ("duty cycle [%]", ".3g", 100.0),
    "traction_force_N": ("traction force [N]", ".0f", 1.0),
    "traction_reeling_speed_ms": ("reel-out speed [m/s]", ".3g", 1.0),
    "retraction_reeling_speed_ms": ("reel-in speed [m/s]", ".3g", 1.0),
    "max_tether_force_N": ("largest tether force [N]", ".0f", 1.0),
    "reason": ("no steady cycle: why", "", 1.0),
}


@dataclass
class PowerView:
    """Everything the Power & yield page shows for one set of inputs."""

    errors: dict[str, str | None]             # input -> message beside it (None: valid)
    design_errors: list[str] = field(default_factory=list)  # the design's, one line each
    query: str = ""                            # the link's query string for these inputs
    sizing_link: str = "/sizing"               # the design on the Sizing page
    site_text: str = ""                        # the site and the turbulence in words
    design: list[tuple[str, str]] = field(default_factory=list)        # (quantity, value)
    limits: list[tuple[str, str, str]] = field(default_factory=list)   # (limit, value, rule)
    cards: dict[str, tuple[str, str, str]] = field(default_factory=dict)  # (label, value, note)
    landing_note: str | None = None            # where landing success is not simulated
    curve_figure: Any = None
    distribution_figure: Any = None
    budget_figure: Any = None
    table: list[dict] = field(default_factory=list)  # TABLE_COLUMNS rows, display units

    @property
    def valid(self) -> bool:
        return not self.design_errors and all(m is None for m in self.errors.values())


# ----------------------------------------------------------------------------- the link


def parse_query(query: dict[str, object]) -> tuple[dict[str, str], dict[str, str], list[str]]:
    """``(texts, design_texts, notes)`` of a link: the page's inputs (defaults where the link
    says nothing; a bad value kept as given, to be marked beside its input), the design's field
    texts from its ``design.<name>`` keys (the sizing's defaults elsewhere), and a note naming
    the parameters the page ignores."""
    texts = {k: as_text(query.get(k, v)) for k, v in DEFAULTS.items()}
    design = {k: as_text(query.get(DESIGN_PREFIX + k, v)) for k, v in DEFAULT_TEXTS.items()}
    unknown = sorted(k for k in query if k not in DEFAULTS
                     and not (k.startswith(DESIGN_PREFIX) and k[len(DESIGN_PREFIX):] in FIELDS))
    notes = ["Ignored unknown parameters in the link: " + ", ".join(unknown)] if unknown else []
    return texts, design, notes


def _design_texts(value: object) -> dict[str, str]:
    """The design's field texts, the sizing's defaults filled in (junk: the defaults)."""
    given = value if isinstance(value, dict) else {}
    return {k: as_text(given.get(k, v)) for k, v in DEFAULT_TEXTS.items()}


def query_of(texts: dict[str, object], design_texts: dict[str, object]) -> dict[str, str]:
    """The link's parameters: the inputs that differ from their defaults, then the design's
    fields that differ from the sizing's defaults (as ``design.<name>``)."""
    out = {k: as_text(texts.get(k)) for k, v in DEFAULTS.items() if as_text(texts.get(k)) != v}
    out.update({DESIGN_PREFIX + k: v for k, v in field_query(_design_texts(design_texts)).items()})
    return out


def power_link(texts: dict[str, object]) -> str:
    """The Power & yield page's link for a design given by the Sizing page's field texts (the
    fields that differ from the sizing's defaults, as ``design.<name>``; the page's own inputs
    at their defaults): 'Power & yield' beside 'Simulate this design'."""
    return "/power" + encode_query({DESIGN_PREFIX + k: v for k, v in field_query(
        {k: as_text(v) for k, v in texts.items()}).items()})


def power_button(texts: dict[str, object]) -> tuple[str, bool]:
    """The Sizing page's 'Power & yield' button for its field texts: ``(href, disabled)``,
    disabled while a field is invalid or the design infeasible."""
    values, bad = design_values(_design_texts(texts))
    if bad or not bool(_sized_row(tuple(sorted(values.items())))["feasible"]):
        return "/power", True
    return power_link(texts), False


# ---------------------------------------------------------------------------- the inputs


def parse_landing(text: object):
    """The landed shares typed: ``(None, None)`` when empty (not simulated), ``(record, None)``
    (a :class:`power.annual.LandingRecord`, winds ascending), or ``(None, message)``."""
    from power.annual import LandingRecord

    shown = as_text(text)
    if not shown:
        return None, None
    pairs: dict[float, float] = {}
    for part in shown.split(","):
        bits = part.split(":")
        try:
            if len(bits) != 2:
                raise ValueError
            wind, share = parse_number(bits[0]), parse_number(bits[1])
        except ValueError:
            return None, (f"landing: {part.strip()!r} is not WIND:SHARE; give {_LANDING_FORM}")
        if not (math.isfinite(wind) and 0.0 <= wind <= LANDING_MAX_WIND_MS):
            return None, (f"landing: the ground wind {bits[0].strip()} m/s is not allowed: must "
                          f"be within [0, {LANDING_MAX_WIND_MS:g}] m/s")
        if not 0.0 <= share <= 1.0:
            return None, (f"landing: the landed share {bits[1].strip()} at {wind:g} m/s is not "
                          "allowed: must be within [0, 1] (1: every flight landed)")
        if wind in pairs:
            return None, f"landing: the ground wind {wind:g} m/s is given twice"
        pairs[wind] = share
    winds = sorted(pairs)
    return LandingRecord(tuple(winds), tuple(pairs[w] for w in winds), "given on the page"), None


def _parse_weibull(text: object):
    from power.errors import PowerInputError
    from power.site import parse_weibull

    shown = as_text(text)
    if not shown:
        return None, "Weibull A,k is empty: give 'A,k', e.g. 8.5,2 (the default)"
    try:
        return parse_weibull(shown), None
    except PowerInputError as err:
        return None, f"Weibull A,k = {shown!r} is not allowed: must be {err.allowed}"


def _parse_turbulence(text: object):
    from power.annual import TurbulenceRule
    from power.errors import PowerInputError

    shown = as_text(text)
    try:
        return TurbulenceRule.parse(shown), None
    except PowerInputError as err:
        return None, f"turbulence = {shown!r} is not allowed: must be {err.allowed}"


def parse_inputs(texts: dict[str, object]) -> tuple[dict[str, Any], dict[str, str | None]]:
    """``(values, errors)``: each input parsed (the Weibull ``(A, k)``, the retraction mode, a
    :class:`power.annual.TurbulenceRule`, a landing record or None), and per input its
    one-line message naming it (None when valid)."""
    values, errors = {}, {}
    values["weibull"], errors["weibull"] = _parse_weibull(texts.get("weibull"))
    mode = as_text(texts.get("retraction"))
    if mode in RETRACTIONS:
        values["retraction"], errors["retraction"] = mode, None
    else:
        values["retraction"] = None
        errors["retraction"] = (f"retraction = {mode!r} is not allowed: must be "
                                + " or ".join(repr(m) for m in RETRACTIONS))
    values["turbulence"], errors["turbulence"] = _parse_turbulence(texts.get("turbulence"))
    values["landing"], errors["landing"] = parse_landing(texts.get("landing"))
    return values, errors


def design_values(design_texts: dict[str, object]) -> tuple[dict[str, float], list[str]]:
    """The design's sizing inputs (``SizingInputs`` field -> value) and a message for each
    field of the link that is not valid, naming its ``design.<name>`` key."""
    values, errors = {}, []
    for name in FIELDS:
        value, message = parse_field(name, design_texts.get(name, DEFAULT_TEXTS[name]))
        if message is None:
            values[name] = value
        else:
            errors.append(f"{DESIGN_PREFIX}{name} in the link: {message}")
    return values, errors


@lru_cache(maxsize=64)
def _sized_row(values: tuple[tuple[str, float], ...]) -> dict:
    import sizing

    return sizing.sweep(**dict(values)).iloc[0].to_dict()


@lru_cache(maxsize=16)
def _evaluate(values, weibull, retraction, turbulence, landing):
    """The design's curve and year (cached: the page's CSV asks again for what it shows)."""
    from power.evaluate import evaluate_design
    from power.site import weibull_site

    site = weibull_site(*weibull)
    dp = evaluate_design(_sized_row(values), site, retraction_mode=retraction,
                         turbulence=turbulence, landing=landing)
    return site, dp


def _evaluated(texts, design_texts):
    """``(row, site, dp, errors, design_errors)``; the first three None unless all is valid."""
    from power.errors import PowerInputError

    values, errors = parse_inputs(texts)
    design, design_errors = design_values(_design_texts(design_texts))
    if design_errors or any(errors.values()):
        return None, None, None, errors, design_errors
    key = tuple(sorted(design.items()))
    row = _sized_row(key)
    if not bool(row["feasible"]):
        return None, None, None, errors, [
            "The design is infeasible: no added mass dm satisfies Eq. (20.8) (the take-off "
            "equipment outweighs what it lifts); the Sizing page says why."]
    try:
        site, dp = _evaluate(key, values["weibull"], values["retraction"], values["turbulence"],
                             values["landing"])
    except PowerInputError as err:
        return None, None, None, errors, [f"The design has no pumping cycle: {err}"]
    return row, site, dp, errors, []


# ----------------------------------------------------------------------------- the view


def _num(value: float, fmt: str = ".3g", unit: str = "") -> str:
    """A number for the page: ``fmt``, but whole thousands rather than an exponent."""
    if not (isinstance(value, int | float) and math.isfinite(value)):
        return "–"
    text = f"{value:,.0f}" if fmt.endswith("g") and abs(value) >= 1000 else f"{value:{fmt}}"
    return text + (f" {unit}" if unit else "")


def _design_rows(row: dict, dp) -> list[tuple[str, str]]:
    from power.design import design_tether
    from simulation.plant.scaling import ScalingRules

    w, t, geo = dp.system.wing, dp.system.tether, dp.system.geometry
    sized = design_tether(w.mass_kg, dp.system.gravity_ms2)
    return [
        ("wingspan d", _num(row["wingspan_m"], ".4g", "m")),
        ("wing loading w_l", _num(row["wing_loading_kg_m2"], ".4g", "kg/m²")),
        ("wing area A", _num(w.area_m2, ".4g", "m²")),
        ("mass in flight m + dm", f"{_num(w.mass_kg, '.4g', 'kg')} (the aircraft "
         f"{_num(row['mass_kg'], '.4g', 'kg')} and its take-off equipment "
         f"{_num(row['added_mass_kg'], '.3g', 'kg')}, on board)"),
        ("traction C_L, C_D,eq", f"{w.lift_coefficient:.3g}, {w.drag_coefficient:.3g}"),
        ("retraction C_L, C_D", f"{w.retraction_lift_coefficient:.3g}, "
         f"{w.retraction_drag_coefficient:.3g} (the parabolic polar through the traction's)"),
        ("tether diameter", f"{t.diameter_m * 1e3:.3g} mm (the simulation's line for the "
         f"design: breaking at {ScalingRules().tether_break_weights:g} weights, "
         f"{sized.breaking_load_N / 1e3:.3g} kN)"),
        ("cycle", f"tether {geo.tether_length_min_m:g}-{geo.tether_length_max_m:g} m at "
         f"{geo.elevation_deg:g}° elevation"),
        ("wind profile", dp.system.wind_profile.describe()),
    ]


def _limit_rows(dp) -> list[tuple[str, str, str]]:
    from power.design import PowerRules
    from simulation.plant.scaling import ScalingRules

    rules, lim = PowerRules(), dp.system.limits
    return [
        ("largest working tether force", _num(lim.force_max_N / 1e3, ".3g", "kN"),
         f"the tether's breaking load over a safety factor of {rules.tether_safety_factor:g}"),
        ("least tether force", _num(lim.force_min_N, ".3g", "N"),
         f"{rules.force_min_weights:g} weights of the aircraft"),
        ("largest reel-out speed", _num(lim.reel_out_speed_max_ms, ".3g", "m/s"),
         "the winch"),
        ("largest reel-in speed", _num(lim.reel_in_speed_max_ms, ".3g", "m/s"),
         "the drum at low tension"),
        ("generator rating", _num(lim.generator_rating_W / 1e3, ".3g", "kW"),
         f"{rules.generator_rating_fraction:g} × the largest force × the largest reel-out "
         "speed"),
        ("cut-out at most", _num(rules.cut_out_wind_ms, ".3g", "m/s"),
         "a stated maximum (a wind turbine's usual)"),
        ("launch gust limit", _num(dp.launch_limit_ms, ".3g", "m/s"),
         f"{ScalingRules().launch_gust_fraction:.3g} of the pattern airspeed: the 300-s "
         "record's gust sigma above it refuses the launch"),
    ]


def _cards(dp) -> dict[str, tuple[str, str, str]]:
    a, f = dp.annual, dp.features
    rated_MWh = a.rated_power_W * 8766.0 / 1e6
    return {
        "energy": ("annual energy", _num(float(a.annual_energy_MWh), ".3g", "MWh/yr"),
                   f"of {_num(rated_MWh, '.3g', 'MWh/yr')} at rated power all year"),
        "capacity": ("capacity factor", _num(100 * float(a.capacity_factor), ".3g", "%"),
                     "annual energy over the rated energy"),
        "rated": ("rated power", _num(f.rated_power_W / 1e3, ".3g", "kW"),
                  f"mean cycle power, cycle time {_num(f.rated_cycle_time_s, '.3g', 's')}"),
        "winds": ("cut-in / rated / cut-out",
                  " / ".join(_num(x, ".1f") for x in (f.cut_in_wind_ms, f.rated_wind_ms,
                                                       f.cut_out_wind_ms)) + " m/s",
                  f"cut-out: {f.cut_out_reason.split(' (')[0]}"),
        "launches": ("launches per year", _num(float(a.launches_per_year), ".0f"),
                     "hours flying over a 12-h mean flying spell"),
        "launch_limit": ("launch gust limit", _num(dp.launch_limit_ms, ".3g", "m/s"),
                         "the launch decision's gust sigma limit"),
    }


def _landing_note(dp, landing) -> str | None:
    share = float(dp.annual.hours_not_simulated_share)
    if share <= 0.0:
        return None
    if landing is None:
        return (f"Landing success is not simulated: {share:.1%} of the year's hours are in the "
                "band (the design flies), and no failed landing is counted there. Give the "
                "landed shares a landing campaign measured (landing, WIND:SHARE) to count them.")
    return (f"Landing success is not simulated at {share:.1%} of the year's hours: a flight lands "
            "as the wind drops through the cut-in, and the cut-in's ground wind lies outside the "
            "landed shares given, so no failed landing is counted.")


def _table(curve: pd.DataFrame) -> list[dict]:
    rows = []
    for rec in curve.to_dict("records"):
        row = {}
        for col, (_heading, _fmt, scale) in TABLE_COLUMNS.items():
            if col == "reason":
                row[col] = "" if rec["feasible"] else rec["reason"]
            elif col == "wind_ms" or rec["feasible"]:
                row[col] = float(rec[col]) * scale
            else:
                row[col] = None
        rows.append(row)
    return rows


def power_view(texts: dict[str, object], design_texts: dict[str, object]) -> PowerView:
    """Validate the inputs and the design, compute the design's curve and year, explain them."""
    from figures import power as power_figures

    row, site, dp, errors, design_errors = _evaluated(texts, design_texts)
    design = _design_texts(design_texts)
    view = PowerView(errors=errors, design_errors=design_errors,
                     query=encode_query(query_of(texts, design)),
                     sizing_link="/sizing" + encode_query(field_query(design)))
    if dp is None:
        return view
    values, _ = parse_inputs(texts)
    view.site_text = (f"{site.describe()}. Turbulence per bin: {values['turbulence'].describe()}"
                      f". Retraction: {RETRACTIONS[dp.retraction_mode]}.")
    view.design, view.limits = _design_rows(row, dp), _limit_rows(dp)
    view.cards = _cards(dp)
    view.landing_note = _landing_note(dp, values["landing"])
    curve, a, height = dp.curve(), dp.annual, site.reference_height_m
    view.curve_figure = power_figures.power_curve_figure(curve, asdict(dp.features), height)
    view.distribution_figure = power_figures.site_distribution_figure(a.bins, height)
    view.budget_figure = power_figures.yield_budget_figure(
        float(a.annual_energy_MWh), {k: float(v) for k, v in a.losses_MWh.items()},
        a.rated_power_W)
    view.table = _table(curve)
    return view


def curve_download(texts: dict[str, object],
                   design_texts: dict[str, object]) -> tuple[pd.DataFrame | None, str]:
    """``(frame, file name)`` of the power curve shown (one row a wind, SI units in the column
    names), or ``(None, why)`` while an input is not valid."""
    row, _site, dp, errors, design_errors = _evaluated(texts, design_texts)
    if dp is None:
        bad = [m for m in errors.values() if m] + design_errors
        return None, "No curve to download: " + bad[0]
    name = (f"power_curve_d{format_value(float(row['wingspan_m']))}m_"
            f"wl{format_value(float(row['wing_loading_kg_m2']))}_{dp.retraction_mode}.csv")
    return dp.curve(), name
