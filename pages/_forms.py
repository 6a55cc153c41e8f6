"""Input fields of the sizing pages: labels, symbols, units, equations, presets, parsing, URLs.

No Dash here except the small component builders at the end; the parsing and URL functions are
plain Python so that tests and benchmarks call them without a browser or a running app.
A field's value travels as the text the user typed (or the link carried); ``parse_field`` turns
it into a float or a message naming the input, the text and the allowed range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from urllib.parse import urlencode

import dash_bootstrap_components as dbc
from dash import html

from sizing import SizingInputError, SizingInputs
from sizing.inputs import check_input
from sizing.reference import TABLE_20_1_INPUTS
from vocabulary import PRECISE_CONTROLLERS

__all__ = [
    "FieldSpec", "FIELDS", "FIELD_GROUPS", "PRESETS", "PRESET_NOTES", "DEFAULTS",
    "format_value", "parse_number", "parse_field", "preset_texts", "parse_query_fields",
    "design_job_params",
    "encode_query", "field_query", "as_text", "DEFAULT_TEXTS", "field_row", "field_group_cards",
    "text_row", "parse_winds", "LAUNCH_LIMIT", "LAUNCH_CONTROLLERS", "launch_limits",
    "parse_launch_limit", "launch_limit_styles", "launch_limit_field", "launch_limit_words",
    "launch_gust_fraction", "design_launch_limit",
]


@dataclass(frozen=True)
class FieldSpec:
    """One sizing input as the interface shows it."""

    name: str      # SizingInputs field name
    label: str     # words
    symbol: str    # the chapter's symbol
    unit: str      # unit shown beside the input ("–" for dimensionless)
    equations: str  # where it enters, e.g. "Eqs. (20.1), (20.3)"
    note: str = ""  # extra tooltip text


FIELDS: dict[str, FieldSpec] = {f.name: f for f in (
    FieldSpec("wingspan_m", "Wingspan", "d", "m", "A = d²/AR and c = d/AR; Eqs. (20.1)-(20.5)"),
    FieldSpec("aspect_ratio", "Aspect ratio", "AR", "–", "A = d²/AR, c = d/AR"),
    FieldSpec("wing_loading_kg_m2", "Wing loading", "w_l", "kg/m²", "m = w_l A, Eq. (20.2)",
              "aircraft without take-off equipment"),
    FieldSpec("lift_coefficient", "Lift coefficient", "C_L", "–", "Eqs. (20.1), (20.3), (20.6)"),
    FieldSpec("drag_coefficient", "Equivalent drag coefficient", "C_D,eq", "–",
              "Eqs. (20.1), (20.4), (20.6)", "tether drag included"),
    FieldSpec("rail_length_m", "Ground travel to take-off speed", "L", "m",
              "Eqs. (20.4), (20.5)", "length of the rails used to accelerate"),
    FieldSpec("viscous_friction_kg_s", "Viscous friction of the linear motion system", "c_v",
              "kg/s", "F_v = c_v v*, Eq. (20.4)"),
    FieldSpec("climb_rate_ms", "Climb rate", "v_c", "m/s", "Eqs. (20.6), (20.8)"),
    FieldSpec("target_height_m", "Target height of the powered climb", "h", "m", "Eq. (20.8)",
              "the batteries power a climb of duration h / v_c"),
    FieldSpec("propeller_efficiency", "Propeller efficiency", "η", "–", "Eq. (20.7)",
              "in (0, 1]"),
    FieldSpec("battery_energy_density_Wh_kg", "Battery energy density (assumption)", "E_batt",
              "Wh/kg", "Eq. (20.8)",
              "not printed in the chapter; 150 Wh/kg (a lithium-polymer pack) reproduces "
              "Table 20.1; inf = weightless batteries"),
    FieldSpec("motor_power_density_W_kg", "Motor power density (assumption)", "E_mot", "W/kg",
              "Eq. (20.8)", "not printed in the chapter; 2800 W/kg reproduces Table 20.1; "
              "inf = weightless motors"),
    FieldSpec("wind_speed_ms", "Wind speed for the rated power", "v_w", "m/s", "Eq. (20.1)"),
    FieldSpec("air_density_kg_m3", "Air density", "ρ", "kg/m³",
              "Eqs. (20.1), (20.3), (20.4), (20.7)"),
    FieldSpec("gravity_ms2", "Gravitational acceleration", "g", "m/s²",
              "Eqs. (20.3), (20.4), (20.6)"),
)}
assert set(FIELDS) == {f.name for f in fields(SizingInputs)}, "a sizing input has no field"

FIELD_GROUPS: dict[str, tuple[str, ...]] = {
    "Wing": ("wingspan_m", "aspect_ratio", "wing_loading_kg_m2", "lift_coefficient",
             "drag_coefficient"),
    "Linear motion system": ("rail_length_m", "viscous_friction_kg_s"),
    "Climb": ("climb_rate_ms", "target_height_m", "propeller_efficiency"),
    "Take-off equipment (assumed densities)": ("battery_energy_density_Wh_kg",
                                               "motor_power_density_W_kg"),
    "Environment": ("wind_speed_ms", "air_density_kg_m3", "gravity_ms2"),
}

DEFAULTS = SizingInputs()

_SHARED = TABLE_20_1_INPUTS["Aircraft 2"]
#: sizing-input presets: the three aircraft of Table 20.1 and the two of Table 20.2
PRESETS: dict[str, tuple[str, SizingInputs]] = {
    "table201-1": ("Table 20.1, aircraft 1 (d = 5 m)", TABLE_20_1_INPUTS["Aircraft 1"]),
    "table201-2": ("Table 20.1, aircraft 2 (d = 10 m)", TABLE_20_1_INPUTS["Aircraft 2"]),
    "table201-3": ("Table 20.1, aircraft 3 (d = 20 m)", TABLE_20_1_INPUTS["Aircraft 3"]),
    # Table 20.2: span 1.68 m, AR 8.9, rails viscous friction 0.6 kg/s; the rest as Table 20.1
    "table202-light": ("Table 20.2, light aircraft (3.8 kg/m²)", replace(
        _SHARED, wingspan_m=1.68, aspect_ratio=8.9, wing_loading_kg_m2=3.8,
        viscous_friction_kg_s=0.6)),
    "table202-heavy": ("Table 20.2, heavy aircraft (8 kg/m²)", replace(
        _SHARED, wingspan_m=1.68, aspect_ratio=8.9, wing_loading_kg_m2=8.0,
        viscous_friction_kg_s=0.6)),
}
PRESET_NOTES = {
    "table202-light": "Table 20.2 gives the span (1.68 m), aspect ratio (8.9), wing loading and "
    "the rails' viscous friction (0.6 kg/s); every other input is the shared value of Table "
    "20.1 (C_L = 1, C_D,eq = 0.1, L = 12 m, h = 100 m, ...). The simulated aircraft, on Table "
    "20.2's ground station, lifts off after 2.28 m of rail at 12.99 m/s (heavy) or 0.80 m at "
    "8.93 m/s (light), at C_L ≈ 0.77 (docs/simulation.md): set L and C_L to compare.",
}
PRESET_NOTES["table202-heavy"] = PRESET_NOTES["table202-light"]


def format_value(value: float) -> str:
    """The text a field shows for a number: short, exact enough to round-trip (``%.10g``)."""
    if math.isinf(value):
        return "inf"
    return f"{value:.10g}"


def preset_texts(preset: str) -> dict[str, str]:
    """Field name -> text for one preset."""
    inputs = PRESETS[preset][1]
    return {name: format_value(float(getattr(inputs, name))) for name in FIELDS}


DEFAULT_TEXTS = {name: format_value(float(getattr(DEFAULTS, name))) for name in FIELDS}


def parse_number(text: object) -> float:
    """A float from what a field holds; raises ValueError with a short reason."""
    if text is None or (isinstance(text, str) and not text.strip()):
        raise ValueError("is empty")
    if isinstance(text, bool):
        raise ValueError("is not a number")
    if isinstance(text, int | float):
        return float(text)
    s = str(text).strip()
    if "," in s and "." not in s:
        raise ValueError("is not a number (use a dot as the decimal separator)")
    try:
        return float(s)
    except ValueError:
        raise ValueError("is not a number") from None


def parse_field(name: str, text: object) -> tuple[float | None, str | None]:
    """``(value, None)`` for a valid input, ``(None, message)`` otherwise.

    The message names the input by its symbol, repeats what was given and states the range
    the sizing model allows (``sizing.SizingInputError.allowed``).
    """
    spec = FIELDS[name]
    shown = "" if text is None else str(text).strip()
    try:
        value = parse_number(text)
    except ValueError as err:
        return None, f"{spec.symbol} {err}" + ("" if not shown else f": {shown!r}")
    try:
        check_input(name, value)
    except SizingInputError as err:
        return None, f"{spec.symbol} = {shown} is not allowed: must be {err.allowed}"
    return value, None


def design_job_params(texts: dict[str, object]) -> tuple[dict[str, float], dict[str, str]]:
    """A sized design's field texts (SizingInputs field -> text) checked one by one:
    ``(params, errors)``, the values by the job API's names (``wingspan``, the sizing CLI's
    options) and the messages of the fields that are not valid (empty when all are)."""
    from jobs.kinds import sizing_job_param

    params, errors = {}, {}
    for name in FIELDS:
        value, message = parse_field(name, texts.get(name))
        if message is None:
            params[sizing_job_param(name)] = value
        else:
            errors[name] = message
    return params, errors


def parse_query_fields(query: dict[str, str]) -> tuple[dict[str, str], str | None]:
    """Field texts from a link's query (``preset`` first, then field names).

    Returns ``(texts, preset_error)``: the text of every field (defaults where the link says
    nothing; a bad value is kept as given, so the page shows it marked beside its input), and
    a message for beside the preset menu when the link names an unknown preset (else None).
    """
    texts = dict(DEFAULT_TEXTS)
    preset, preset_error = query.get("preset"), None
    if preset:
        if preset in PRESETS:
            texts = preset_texts(preset)
        else:
            preset_error = (f"preset={preset!r} in the link is not a known preset (known: "
                            + ", ".join(PRESETS) + "); the defaults are used")
    for name in FIELDS:
        if name in query:
            texts[name] = str(query[name])
    return texts, preset_error


def encode_query(params: dict[str, object]) -> str:
    """``?a=1&b=2`` from the parameters that are set (empty string when none)."""
    items = {k: v for k, v in params.items() if v is not None and v != ""}
    return "?" + urlencode(items) if items else ""


def field_query(texts: dict[str, str], base_texts: dict[str, str] | None = None) -> dict:
    """The fields whose text differs from ``base_texts`` (the defaults), for the link."""
    base_texts = base_texts or DEFAULT_TEXTS
    shown = {name: as_text(texts.get(name)) for name in FIELDS}
    return {name: text for name, text in shown.items() if text != base_texts[name]}


def as_text(value: object) -> str:
    """What a field holds, as the text a link carries (None, an emptied field, is "")."""
    return "" if value is None else str(value).strip()


# ----------------------------------------------------------------------------- components


def field_row(prefix: str, name: str, text: str):
    """Label (with tooltip naming the symbol and equations), text input, unit, feedback."""
    spec = FIELDS[name]
    label_id = f"{prefix}-label-{name}"
    tip = f"{spec.symbol}: {spec.label.lower()} [{spec.unit}]. Enters {spec.equations}."
    if spec.note:
        tip += f" {spec.note[0].upper()}{spec.note[1:]}."
    return dbc.Row([
        dbc.Label([spec.label, " ", html.Span(spec.symbol, className="symbol")],
                  id=label_id, html_for=f"{prefix}-{name}", width=6,
                  class_name="field-label"),
        dbc.Col([
            dbc.InputGroup([
                dbc.Input(id=f"{prefix}-{name}", value=text, type="text", inputmode="decimal",
                          debounce=0.4, size="sm", autocomplete="off"),
                dbc.InputGroupText(spec.unit, class_name="unit"),
                dbc.FormFeedback(id=f"{prefix}-{name}-feedback", type="invalid"),
            ], size="sm", class_name="has-validation"),
        ], width=6),
        dbc.Tooltip(tip, target=label_id, placement="top"),
    ], class_name="mb-1 g-1 align-items-center")


def text_row(prefix: str, name: str, value: str, label: str, unit: str | None, tip: str,
             label_width: int = 5, placeholder: str | None = None):
    """A job page's labelled text input: label with tooltip, input, unit, feedback line;
    ``placeholder``: what the empty input shows (its default)."""
    return dbc.Row([
        dbc.Label(label, id=f"{prefix}-label-{name}", html_for=f"{prefix}-{name}",
                  width=label_width, class_name="field-label"),
        dbc.Col(dbc.InputGroup([
            dbc.Input(id=f"{prefix}-{name}", value=value, type="text", debounce=0.4, size="sm",
                      autocomplete="off", placeholder=placeholder),
            *([dbc.InputGroupText(unit, class_name="unit")] if unit and unit != "–" else []),
            dbc.FormFeedback(id=f"{prefix}-{name}-feedback", type="invalid"),
        ], size="sm", class_name="has-validation"), width=12 - label_width),
        dbc.Tooltip(tip, target=f"{prefix}-label-{name}", placement="top"),
    ], class_name="mb-1 g-1 align-items-center")


def wide_text_row(prefix: str, name: str, value: str, label: str, unit: str, tip: str):
    """:func:`text_row` with the input under its label at the column's full width: a list of
    intensities (0,light,moderate,severe) does not fit beside its label."""
    return html.Div([
        dbc.Label(label, id=f"{prefix}-label-{name}", html_for=f"{prefix}-{name}",
                  class_name="field-label mb-0"),
        dbc.InputGroup([
            dbc.Input(id=f"{prefix}-{name}", value=value, type="text", debounce=0.4, size="sm",
                      autocomplete="off"),
            dbc.InputGroupText(unit, class_name="unit"),
            dbc.FormFeedback(id=f"{prefix}-{name}-feedback", type="invalid"),
        ], size="sm", class_name="has-validation"),
        dbc.Tooltip(tip, target=f"{prefix}-label-{name}", placement="top"),
    ], className="mb-1")


#: a page block shown, and hidden
SHOWN, HIDDEN_STYLE = {}, {"display": "none"}


#: the uniform model's inputs as labelled on the campaign and study pages: (label, unit, tip)
UNIFORM_GUST_LABELS = {
    "gust_amplitude": ("gust amplitude", "% of v_w", "Uniform model: each axis' random wind "
                       "within ± this share of the nominal wind, at least ± 1 m/s (the "
                       "chapter's 30 %)."),
    "gust_period": ("gust period", "s", "Uniform model: time between its samples, "
                    "cosine-interpolated (the chapter's 2 s); 0.05 to 60 s."),
}


def turbulence_styles(model: str) -> tuple[dict, dict]:
    """The styles of the uniform model's and the Dryden model's input blocks: the chosen
    model's shown only."""
    return (SHOWN if model == "uniform" else HIDDEN_STYLE,
            SHOWN if model == "dryden" else HIDDEN_STYLE)


def turbulence_fields(prefix: str, texts: dict, row, wide_row) -> list:
    """The inputs of the stated turbulence below its model's dropdown: the uniform model's
    amplitude and period, the Dryden intensity (``wide_row``), the chosen model's only, and
    the line that says it in words (ids ``{prefix}-uniform``, ``-dryden``,
    ``-turbulence-text``)."""
    uniform, dryden = turbulence_styles(texts["disturbance"])
    return [
        html.Div([row("gust_amplitude", texts["gust_amplitude"]),
                  row("gust_period", texts["gust_period"])], id=f"{prefix}-uniform",
                 style=uniform),
        html.Div([wide_row("turbulence", texts["turbulence"])], id=f"{prefix}-dryden",
                 style=dryden),
        html.Div(id=f"{prefix}-turbulence-text", className="small text-muted"),
    ]


# ------------------------------------------------------------------ the launch decision

#: the launch decision's input: its name, the flight and campaign jobs' param
#: (``jobs.kinds.launch_limit_param``)
LAUNCH_LIMIT = "launch_gust_limit"
#: the controllers with a launch decision (``simulation.cycle.run_flight``: every controller
#: but the chapter's, which always launches)
LAUNCH_CONTROLLERS = PRECISE_CONTROLLERS
#: what the input says for the chapter's controller, in its place
NO_LAUNCH_DECISION = ("The chapter's controller has no launch decision: it always launches "
                      "(the gain-scheduled ones have a launch gust limit).")


def launch_limits() -> tuple[float, float, float]:
    """The launch decision's default gust limit and the largest allowed [m/s], and the length
    of the ground station's wind record it reads [s]
    (``simulation.cycle.CycleSettings.launch_gust_limit_ms``, ``MAX_LAUNCH_GUST_LIMIT_MS``,
    ``CycleSettings.gust_record_s``)."""
    from simulation.cycle import MAX_LAUNCH_GUST_LIMIT_MS, CycleSettings

    cycle = CycleSettings()
    return cycle.gusts.launch_gust_limit_ms, MAX_LAUNCH_GUST_LIMIT_MS, cycle.gusts.gust_record_s


def launch_gust_fraction() -> float:
    """A sized design's default launch gust limit over its pattern airspeed
    (``simulation.plant.scaling.ScalingRules.launch_gust_fraction``) [-]."""
    from simulation.plant.scaling import ScalingRules

    return ScalingRules().launch_gust_fraction


def design_launch_limit(summary: dict | None) -> float | None:
    """The launch gust limit a sized design was sized with (its sized plant's report in a
    run's summary) [m/s], or None (a preset, or a run stored before the rule)."""
    pattern = ((summary or {}).get("sized_plant") or {}).get("pattern") or {}
    value = pattern.get("launch_gust_limit_ms")
    if isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value):
        return float(value)
    return None


def _launch_limit_help() -> str:
    default, _top, record = launch_limits()
    return (f"Empty: the default, {default:g} m/s (a sized design: {launch_gust_fraction():.3g}"
            " of its pattern airspeed, stated with the run's results). 0: always launch; the "
            "flight stays on the "
            f"rails when the ground station's {record:g}-s wind record has a gust sigma above "
            "this.")


def parse_launch_limit(text: object) -> tuple[float | None, str | None]:
    """The launch gust limit typed: ``(None, None)`` when empty (the default), ``(limit, None)``
    in m/s, or ``(None, message)`` naming the input, the text and the allowed range."""
    shown = as_text(text)
    if not shown:
        return None, None
    _default, top, _record = launch_limits()
    allowed = f"within [0, {top:g}] m/s (0: always launch; empty: the default)"
    try:
        value = parse_number(shown.removesuffix("m/s").strip())
    except ValueError as err:
        return None, f"launch gust limit {err}: {shown!r}; must be a number {allowed}"
    if not (math.isfinite(value) and 0.0 <= value <= top):
        return None, (f"launch gust limit = {shown} m/s is not allowed: must be {allowed}")
    return value, None


def launch_limit_styles(controller: object) -> tuple[dict, dict]:
    """The styles of the launch gust limit's block and of the note that replaces it: the
    input for the controllers with a launch decision, the note for the chapter's."""
    shown = as_text(controller) in LAUNCH_CONTROLLERS
    return (SHOWN if shown else HIDDEN_STYLE,
            HIDDEN_STYLE if shown or as_text(controller) != "chapter" else SHOWN)


def launch_limit_field(prefix: str, text: str, controller: object, label_width: int = 5):
    """The launch gust limit's input (id ``{prefix}-launch_gust_limit``, its feedback
    ``-feedback``), empty for the default (its placeholder), with its meaning beneath, in a
    block ``{prefix}-launch`` shown for the controllers with a launch decision; for the
    chapter's, the note ``{prefix}-launch-note`` in its place."""
    default, top, record = launch_limits()
    block, note = launch_limit_styles(controller)
    tip = ("The launch decision of the gain-scheduled controllers: before the take-off the "
           f"ground station records {record:g} s of wind; when the record's horizontal gust "
           "intensity sigma is above this limit the aircraft stays on the rails and the "
           f"flight ends 'aborted' (launch refused). Default {default:g} m/s (between the "
           "sigma of MIL-F-8785C light and moderate turbulence; a sized design's scales with "
           "its pattern airspeed), 0: always launch, at most "
           f"{top:g} m/s.")
    return html.Div([
        html.Div([
            text_row(prefix, LAUNCH_LIMIT, text, "launch gust limit [m/s]", "m/s", tip,
                     label_width=label_width, placeholder="default"),
            html.Div(_launch_limit_help(), id=f"{prefix}-launch-help",
                     className="small text-muted"),
        ], id=f"{prefix}-launch", style=block),
        html.Div(NO_LAUNCH_DECISION, id=f"{prefix}-launch-note", className="small text-muted",
                 style=note),
    ], className="mt-1")


def launch_limit_words(controller: object, limit: object,
                       summary: dict | None = None) -> str:
    """The launch decision a run flew with, in words (``limit``: its ``launch_gust_limit``
    param, None for the default; ``summary``: the run's, whose sized plant, for a sized
    design, holds the design's own default)."""
    if as_text(controller) not in LAUNCH_CONTROLLERS:
        return "no launch decision (the chapter's controller always launches)"
    if not isinstance(limit, int | float) or isinstance(limit, bool):
        sized = design_launch_limit(summary)
        if sized is not None:
            return (f"launch gust limit {sized:.3g} m/s (the sized design's default: "
                    f"{launch_gust_fraction():.3g} of its pattern airspeed)")
        return f"launch gust limit {launch_limits()[0]:g} m/s (the default)"
    if float(limit) == 0.0:
        return "launch gust limit 0 (always launch)"
    return f"launch gust limit {float(limit):g} m/s"


def parse_winds(text: str, hi: float = 20.0) -> tuple[list[float], str | None]:
    """A comma list of wind speeds in m/s within [0, hi]: ``(winds, None)`` or ``([], message)``."""
    winds = []
    for part in text.split(","):
        try:
            w = parse_number(part)
        except ValueError as err:
            return [], (f"v_w {err}" + (f": {part.strip()!r}" if part.strip() else "")
                        + "; give wind speeds in m/s separated by commas, e.g. 0,2,4,6")
        if not (math.isfinite(w) and 0.0 <= w <= hi):
            return [], f"v_w = {part.strip()} m/s is not allowed: must be within [0, {hi:g}]"
        winds.append(w)
    return winds, None


def field_group_cards(prefix: str, texts: dict[str, str], groups=None):
    """One small card per group of ``FIELD_GROUPS`` (or the given groups)."""
    groups = groups or FIELD_GROUPS
    return [
        dbc.Card([
            dbc.CardHeader(title, class_name="py-1 small fw-semibold"),
            dbc.CardBody([field_row(prefix, n, texts[n]) for n in names], class_name="py-2"),
        ], class_name="mb-2")
        for title, names in groups.items()
    ]
