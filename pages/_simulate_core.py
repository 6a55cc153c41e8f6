"""What the Simulate page asks, as plain Python: field texts in, job params or messages out;
a run's params back to field texts and links (:mod:`pages._simulate_results` shows a finished
run: its figures' inputs, tables and metrics).

Two modes: ``takeoff`` (take-off and climb-out, the ``takeoff`` job kind) and ``flight`` (the
full cycle, the ``flight`` kind, ``simulation.cycle.run_flight``).
"""

from __future__ import annotations

import math
from typing import Any

from ._campaign_core import parse_turbulence
from ._forms import (
    LAUNCH_CONTROLLERS,
    LAUNCH_LIMIT,
    as_text,
    parse_launch_limit,
    parse_number,
)
from ._jobs_ui import JobInputs

__all__ = [
    "MODES", "AIRCRAFT", "CONTROLLERS", "DEFAULTS", "FIELD_LABELS",
    "parse_inputs", "parse_query", "query_of", "PAGE_KINDS", "texts_of_params",
    "CUSTOM_FIELDS", "BASES", "preset_custom_texts", "custom_geometry_text", "aircraft_text",
    "DESIGN_PREFIX", "DESIGN_INPUTS", "design_link", "design_power_link", "design_problem",
    "DURATION_DEFAULTS", "default_duration", "duration_for_mode", "DISTURBANCES",
    "TURBULENCE_TEXTS", "job_message", "wing_loading_messages",
]

MODES = {"takeoff": "take-off and climb-out", "flight": "full cycle (take-off, pattern, landing)"}
AIRCRAFT = {"heavy": "heavy aircraft (8 kg/m², Table 20.2)",
            "light": "light aircraft (3.8 kg/m², Table 20.2)",
            "custom": "custom aircraft (a variation of a preset)",
            "design": "a sized design (the sizing inputs below; ground station sized for it)"}
#: the presets a custom aircraft varies
BASES = {"heavy": "heavy (2.54 kg, 600 W, 16.6 N)", "light": "light (1.2 kg, 320 W, 8 N)"}
CONTROLLERS = {"chapter": "the chapter's controller", "scheduled": "gain-scheduled",
               "scheduled+go-around": "gain-scheduled with go-around"}
#: the presets' ground stations (simulation.plant.presets.GROUND_STATIONS)
GROUND_STATIONS = {"table-20.2": "Table 20.2 as printed",
                   "chapter-calibrated": "calibrated to the chapter's take-off (3.5 kg slide, "
                   "6 m rails)"}
#: the job kinds this page shows (a Runs link to either opens here)
PAGE_KINDS = ("takeoff", "flight")
#: a custom aircraft's inputs: name (the job's aircraft_params key) -> (label with symbol, its
#: unit (shown beside the field), lowest, highest, what it is). Ranges:
#: simulation.plant.presets.CUSTOM_LIMITS (the job layer checks them again, with the wing
#: loading, and names the field)
CUSTOM_FIELDS = {
    "mass_kg": ("mass m", "kg", 0.5, 6.0,
                "total mass m, 0.5 to 6 kg; with the wing area S the wing loading m / S must "
                "be 2 to 15 kg/m² (the presets: 3.8 and 8)"),
    "wingspan_m": ("wingspan b", "m", 1.0, 3.0,
                   "wingspan b, 1 to 3 m: the 1.68 m foam airframe scaled to it (aspect ratio "
                   "8.9 and its aerodynamic derivatives kept, wing area S = b²/8.9, inertias "
                   "by the presets' radii of gyration)"),
    "propeller_power_W": ("propeller power P_prop", "W", 50.0, 3000.0,
                          "peak electrical power of the on-board propeller drive, 50 to 3000 W"),
    "peak_thrust_N": ("peak thrust F_T,max", "N", 1.0, 60.0,
                      "peak static thrust of the propeller, 1 to 60 N (Eq. 20.7 limits it "
                      "further by the power)"),
}
#: the presets' values of the custom fields (Table 20.2; the wingspan of both is 1.68 m)
_PRESET_CUSTOM = {"heavy": {"mass_kg": "2.54", "wingspan_m": "1.68", "propeller_power_W": "600",
                            "peak_thrust_N": "16.6"},
                  "light": {"mass_kg": "1.2", "wingspan_m": "1.68", "propeller_power_W": "320",
                            "peak_thrust_N": "8"}}
#: a sized design's inputs travel as ``design.<SizingInputs field>`` (the Sizing page's names,
#: prefixed: the custom aircraft has a ``wingspan_m`` of its own)
DESIGN_PREFIX = "design."


def _design_defaults() -> dict[str, str]:
    from ._forms import DEFAULT_TEXTS

    return {DESIGN_PREFIX + name: text for name, text in DEFAULT_TEXTS.items()}


#: the design inputs (prefixed names), in the Sizing page's order
DESIGN_INPUTS = tuple(_design_defaults())
#: the simulated time of each mode [s]: a take-off's 20 s show the climb-out; a full cycle ends
#: by itself when it lands, and its duration is the time-out, the cycle's own
#: (``simulation.cycle.CycleSettings.max_flight_s`` and the flight job's default: 900 s)
DURATION_DEFAULTS = {"takeoff": "20", "flight": "900"}
#: the simulated time allowed per mode [s]: the take-off CLI's and the flight job's limits
DURATION_LIMITS = {"takeoff": (0.05, 600.0), "flight": (0.0, 3600.0)}
#: the turbulence models of a full cycle (the flight job's ``disturbance``, the CLI's
#: ``--disturbance``)
DISTURBANCES = {"uniform": "uniform (the chapter's)", "dryden": "Dryden (MIL-F-8785C)",
                "none": "none (constant wind)"}
DEFAULTS = {"mode": "takeoff", "aircraft": "heavy", "wind": "0", "seed": "1",
            "duration": DURATION_DEFAULTS["takeoff"],
            "controller": "chapter", "base": "heavy", "ground_station": "table-20.2",
            **_PRESET_CUSTOM["heavy"], **_design_defaults(),
            "disturbance": "uniform", "turbulence": "auto", "gust_amplitude": "30",
            "gust_period": "2",
            # empty: the launch decision's default (a full cycle's better controllers only)
            LAUNCH_LIMIT: ""}
#: input -> (label, allowed range in words); the unit is shown beside the field, not in the
#: label. The wind here is the flight's own mean wind, not the Sizing page's v_w (the wind of
#: the rated power), so it has no symbol
FIELD_LABELS = {
    "wind": ("mean wind at the simulated site", "0 to 20 m/s, the mean (nominal) wind the "
             "flight meets, along the rails, against the take-off (not the Sizing page's v_w, "
             "the wind of the rated power)"),
    "seed": ("seed", "an integer from 0 to 2⁶³ − 1 (the random wind draws from it)"),
    "duration": ("simulated time", "0.05 to 600 s for a take-off (default 20 s), up to "
                 "3600 s for a full cycle, which ends by itself when it lands: there it is the "
                 "time limit (default 900 s, the cycle's own)"),
    "turbulence": ("Dryden intensity W20", "auto (W20 = max(mean wind, 3 m/s)), light (15 kt = "
                   "7.7 m/s), moderate (30 kt = 15.4 m/s), severe (45 kt = 23.2 m/s), or W20, "
                   "the wind at 20 ft, in m/s from 0 to 40"),
    "gust_amplitude": ("gust amplitude", "0 to 100 % of the mean wind: the "
                       "half-width of the uniform random wind (at least 1 m/s); the chapter's "
                       "30 % is the default"),
    "gust_period": ("gust period", "0.05 to 60 s between the uniform model's samples "
                    "(cosine-interpolated); the chapter's 2 s is the default"),
    # its own words, range and default: pages._forms.launch_limit_field
    LAUNCH_LIMIT: ("launch gust limit", "the gain-scheduled controllers' launch "
                   "decision (0: always launch; empty: the default)"),
}
TEXT_FIELDS = ("wind", "seed", "duration")
#: the turbulence inputs (a full cycle's only)
TURBULENCE_TEXTS = ("turbulence", "gust_amplitude", "gust_period")
CHOICE_FIELDS = {"mode": MODES, "aircraft": AIRCRAFT, "controller": CONTROLLERS,
                 "ground_station": GROUND_STATIONS, "disturbance": DISTURBANCES}


def default_duration(mode: object) -> str:
    """The simulated time [s] a mode starts with (a take-off's for an unknown mode)."""
    return DURATION_DEFAULTS.get(as_text(mode), DURATION_DEFAULTS["takeoff"])


def duration_for_mode(mode: object, duration: object,
                      run: dict[str, Any] | None = None) -> str | None:
    """The duration once the mode has changed: the mode's default, or None (keep the field)
    when the field holds the duration of the open run ``run`` (a status dict) of that mode, as
    when the run is reopened and its inputs are written back (mode and duration at once)."""
    mode = as_text(mode)
    if run and run.get("kind") == mode and as_text(duration) == texts_of_params(
            mode, run.get("params") or {})["duration"]:
        return None
    return default_duration(mode)
#: the inputs only a custom aircraft uses (left out of the link otherwise)
CUSTOM_INPUTS = ("base", *CUSTOM_FIELDS)


def preset_custom_texts(base: str) -> dict[str, str]:
    """The custom fields' texts of a preset (the 'copy the preset's values' button)."""
    return dict(_PRESET_CUSTOM.get(base, _PRESET_CUSTOM["heavy"]))


#: aspect ratio of the airframe (simulation.plant.airframe.FOAM_168), for the wing area shown
_ASPECT_RATIO = 8.9


def custom_geometry_text(params: dict[str, Any] | None) -> str:
    """``S = 0.449 m², w_l = 4.45 kg/m²`` for a custom aircraft's params (empty otherwise)."""
    if not params:
        return ""
    try:
        span, mass = float(params["wingspan_m"]), float(params["mass_kg"])
    except (KeyError, TypeError, ValueError):
        return ""
    area = span**2 / _ASPECT_RATIO
    return f"wing area S = b²/8.9 = {area:.3g} m², wing loading w_l = m/S = {mass / area:.3g} kg/m²"


def design_link(texts: dict[str, object], mode: str = "takeoff") -> str:
    """The Simulate page's link for a design given by the Sizing page's field texts (the
    fields that differ from the sizing's defaults): 'Simulate this design'. A full cycle is
    flown by the best controller (the one validated on sized designs, docs/simulation.md) for
    up to the cycle's 900 s."""
    from ._forms import encode_query, field_query

    query = {"mode": mode, "aircraft": "design",
             **({"controller": "scheduled+go-around", "duration": "900"}
                if mode == "flight" else {}),
             **{DESIGN_PREFIX + k: v for k, v in field_query(
                 {k: as_text(v) for k, v in texts.items()}).items()}}
    if mode == "takeoff":
        query.pop("mode")
    return "/simulate" + encode_query(query)


def design_problem(texts: dict[str, object]) -> str | None:
    """Why the job layer would refuse to fly the design of these sizing field texts (an
    unflyable design: a C_L beyond the airframe, a friction the slide cannot beat, ...), or
    None; the texts are assumed valid and feasible (checked by the sizing view)."""
    from ._forms import design_job_params
    from ._jobs_ui import kind_problem

    design, bad = design_job_params(texts)
    if bad:
        return next(iter(bad.values()))
    return kind_problem("takeoff", {"design": design})[1]


def _design_text(design: dict[str, Any]) -> str:
    keys = (("wingspan", "d", "m"), ("wing_loading", "w_l", "kg/m²"), ("rail_length", "L", "m"),
            ("aspect_ratio", "AR", ""), ("lift_coefficient", "C_L", ""))
    return ", ".join(f"{sym} = {_num(design.get(k)):g}" + (f" {unit}" if unit else "")
                     for k, sym, unit in keys if k in design)


def aircraft_text(params: dict[str, Any]) -> str:
    """The aircraft of a run in words: the preset's name, or the custom values."""
    if params.get("ground_station") in GROUND_STATIONS and params.get("aircraft") in BASES:
        return (f"{params.get('aircraft')} aircraft on the "
                f"{params['ground_station']} ground station")
    if params.get("aircraft") == "design" and isinstance(params.get("design"), dict):
        return f"sized design ({_design_text(params['design'])})"
    custom = params.get("aircraft_params")
    if params.get("aircraft") != "custom" or not isinstance(custom, dict):
        return f"{params.get('aircraft')} aircraft"
    parts = [f"m = {_num(custom.get('mass_kg')):g} kg", f"b = {_num(custom.get('wingspan_m')):g} m",
             f"P_prop = {_num(custom.get('propeller_power_W')):g} W",
             f"F_T,max = {_num(custom.get('peak_thrust_N')):g} N"]
    return f"custom aircraft from the {custom.get('base')} preset ({', '.join(parts)})"


def _word(name: str) -> str:
    """A field's name in messages: its label without any unit (``mean wind at the
    simulated site``)."""
    if name in CUSTOM_FIELDS:
        return CUSTOM_FIELDS[name][0].split(" [")[0]
    return FIELD_LABELS[name][0].split(" [")[0] if name in FIELD_LABELS else name


def _number_message(name: str, text: str, err: ValueError) -> str:
    return (f"{_word(name)} {err}" + (f": {text!r}" if text else "")
            + f"; allowed: {FIELD_LABELS[name][1]}")


def wing_loading_messages(mass_kg: float, span_m: float) -> dict[str, str]:
    """A custom aircraft whose wing loading m / S the simulation refuses
    (``simulation.plant.presets.CUSTOM_WING_LOADING_LIMITS``): one message for each of the two
    fields that set it, naming the values of that field that would do; empty when allowed."""
    from simulation.plant.presets import CUSTOM_WING_LOADING_LIMITS

    lo, hi = CUSTOM_WING_LOADING_LIMITS
    area = span_m**2 / _ASPECT_RATIO
    loading = mass_kg / area
    if lo <= loading <= hi:
        return {}
    said = (f"wing loading m/S = {loading:.3g} kg/m² (S = b²/8.9 = {area:.3g} m²) is not "
            f"allowed: must be {lo:g} to {hi:g} kg/m²")

    def within(name: str, a: float, b: float) -> str:
        _label, unit, f_lo, f_hi, _what = CUSTOM_FIELDS[name]
        a, b = max(a, f_lo), min(b, f_hi)
        return (f"a {_word(name)} from {a:.3g} to {b:.3g} {unit} would do" if a <= b else
                f"no {_word(name)} within {f_lo:g} to {f_hi:g} {unit} does")

    return {"mass_kg": f"{said}; with b = {span_m:g} m, "
                       + within("mass_kg", lo * area, hi * area),
            "wingspan_m": f"{said}; with m = {mass_kg:g} kg, " + within(
                "wingspan_m", math.sqrt(_ASPECT_RATIO * mass_kg / hi),
                math.sqrt(_ASPECT_RATIO * mass_kg / lo))}


def parse_inputs(values: dict[str, object]) -> JobInputs:
    """Check each input: numbers and their ranges (wind, simulated time for the mode, seed,
    the custom aircraft's values and wing loading, a full cycle's turbulence), known choices;
    messages name the input as its label does. The job layer's own validation (and the kind's
    availability) is applied by the page on top."""
    texts = {k: as_text(values.get(k, DEFAULTS[k])) for k in DEFAULTS}
    if "duration" not in values and "mode" in values:
        texts["duration"] = default_duration(texts["mode"])
    errors: dict[str, str | None] = {k: None for k in DEFAULTS}
    flight = texts["mode"] == "flight"
    for name, choices in CHOICE_FIELDS.items():
        if name == "disturbance" and not flight:
            continue  # a take-off flies the chapter's wind; the choice is hidden
        if texts[name] not in choices:
            errors[name] = (f"{name}={texts[name]!r} is not allowed: must be one of "
                            + ", ".join(choices))
    numbers: dict[str, float] = {}
    for name in TEXT_FIELDS:
        try:
            numbers[name] = parse_number(texts[name])
        except ValueError as err:
            errors[name] = _number_message(name, texts[name], err)
    if "wind" in numbers and not (math.isfinite(numbers["wind"])
                                  and 0.0 <= numbers["wind"] <= 20.0):
        errors["wind"] = (f"{_word('wind')} = {texts['wind']} is not allowed: must be within "
                          "[0, 20] m/s (along the rails, against the take-off)")
    lo, hi = DURATION_LIMITS.get(texts["mode"], DURATION_LIMITS["takeoff"])
    if "duration" in numbers and not (math.isfinite(numbers["duration"]) and (
            lo <= numbers["duration"] <= hi if lo > 0 else 0 < numbers["duration"] <= hi)):
        errors["duration"] = (
            f"{_word('duration')} = {texts['duration']} s is not allowed: must be "
            + (f"within [{lo:g}, {hi:g}] s for a take-off" if not flight else
               f"above 0 and at most {hi:g} s for a full cycle (it ends when it lands; "
               f"{DURATION_DEFAULTS['flight']} s is the cycle's own limit)"))
    # exact: a float loses the last digits of a large seed; ASCII digits only ("²" is a digit)
    if texts["seed"].isascii() and texts["seed"].isdigit():
        numbers["seed"] = int(texts["seed"])
    if "seed" in numbers and not (float(numbers["seed"]).is_integer()
                                  and 0 <= numbers["seed"] <= 2**63 - 1):
        errors["seed"] = f"seed = {texts['seed']} is not allowed: must be {FIELD_LABELS['seed'][1]}"
    custom = texts["aircraft"] == "custom"
    if custom:
        if texts["base"] not in BASES:
            errors["base"] = (f"base={texts['base']!r} is not allowed: must be one of "
                              + ", ".join(BASES))
        for name, (label, unit, lo, hi, _what) in CUSTOM_FIELDS.items():
            word = label.split(" [")[0]
            try:
                value = parse_number(texts[name])
            except ValueError as err:
                errors[name] = f"{word} {err}" + (f": {texts[name]!r}" if texts[name] else "") \
                    + f"; allowed: {lo:g} to {hi:g} {unit}"
                continue
            if not (math.isfinite(value) and lo <= value <= hi):
                errors[name] = (f"{word} = {texts[name]} is not allowed: must be {lo:g} to "
                                f"{hi:g} {unit}")
            numbers[name] = value
        if not (errors["mass_kg"] or errors["wingspan_m"]):
            # m / S is set by both fields: said beside each, with the values that would do
            errors.update(wing_loading_messages(numbers["mass_kg"], numbers["wingspan_m"]))
    turbulence = {}
    if flight and errors["disturbance"] is None:  # the Landing campaign page's parser
        turbulence = parse_turbulence(texts, errors, many=False)
    # the launch decision: a full cycle's gain-scheduled controllers only (hidden otherwise)
    launch_limit = None
    if flight and texts["controller"] in LAUNCH_CONTROLLERS:
        launch_limit, errors[LAUNCH_LIMIT] = parse_launch_limit(texts[LAUNCH_LIMIT])
    design: dict[str, float] = {}
    errors["design"] = None
    if texts["aircraft"] == "design":
        from ._forms import design_job_params

        design, bad = design_job_params({k[len(DESIGN_PREFIX):]: texts[k] for k in DESIGN_INPUTS})
        errors.update({DESIGN_PREFIX + name: message for name, message in bad.items()})
    out = JobInputs(texts=texts, errors=errors,
                    kind=texts["mode"] if errors["mode"] is None else "takeoff")
    if out.valid:
        out.params = {"aircraft": texts["aircraft"], "wind": numbers["wind"],
                      "duration": numbers["duration"], "seed": int(numbers["seed"])}
        if design:
            out.params["design"] = design
        if texts["aircraft"] in ("heavy", "light") and texts["ground_station"] != DEFAULTS[
                "ground_station"]:
            out.params["ground_station"] = texts["ground_station"]
        if custom:
            out.params["aircraft_params"] = {"base": texts["base"], **{
                name: numbers[name] for name in CUSTOM_FIELDS}}
        if out.kind == "flight":
            out.params["controller"] = texts["controller"]
            out.params.update(turbulence)
            if launch_limit is not None:
                out.params[LAUNCH_LIMIT] = launch_limit
    return out


def job_message(field: str, text: object, message: str) -> str:
    """A job-layer message (``wind=25.0 is not allowed: must be within [0, 20] m/s, got
    '25.0'``) as the page's fields phrase theirs: the input's label, the text as typed, what
    is allowed (any other message as it is)."""
    import re

    found = re.match(r"^[\w.]+=.*? is not allowed: (must be .*?)(?:, got '.*')?$", message)
    if not found:
        return message
    return f"{_word(field)} = {as_text(text)} is not allowed: {found.group(1)}"


def input_of_field(field: str | None) -> str | None:
    """The page input a job-layer field names (``aircraft_params.mass_kg`` -> ``mass_kg``)."""
    if field is None:
        return None
    if field == "aircraft_params":
        return "aircraft"
    if field.startswith("design."):
        from studies import DESIGN_OPTIONS

        name = DESIGN_OPTIONS.get(field.split(".", 1)[1])
        return DESIGN_PREFIX + name if name else "design"
    if field == "gust_period_s":
        return "gust_period"
    return field.split(".", 1)[1] if field.startswith("aircraft_params.") else field


def parse_query(query: dict[str, str]) -> tuple[dict[str, str], str | None, list[str]]:
    """Field texts from a link (defaults where it says nothing: the simulated time is the
    mode's), the run id it names (or None), and notes about what was ignored."""
    texts = {k: str(query.get(k, v)) for k, v in DEFAULTS.items()}
    if "duration" not in query:
        texts["duration"] = default_duration(texts["mode"])
    unknown = sorted(set(query) - set(DEFAULTS) - {"run"})
    notes = ["Ignored unknown parameters in the link: " + ", ".join(unknown)] if unknown else []
    return texts, query.get("run") or None, notes


def query_of(texts: dict[str, object], run_id: str | None) -> dict[str, str]:
    """The link's parameters: the inputs that differ from the defaults, then the run id (an
    input the texts do not hold at all, e.g. the newer ground station, is its default)."""
    shown = {k: as_text(texts[k]) if k in texts else DEFAULTS[k] for k in DEFAULTS}
    defaults = dict(DEFAULTS, duration=default_duration(shown["mode"]))
    out = {k: v for k, v in shown.items() if v != defaults[k]}
    # the turbulence of a full cycle, only the chosen model's own inputs
    model = shown["disturbance"] if shown["mode"] == "flight" else None
    for name in ("disturbance", *TURBULENCE_TEXTS):
        used = model is not None and (name == "disturbance" or name == "turbulence" and (
            model == "dryden") or name.startswith("gust_") and model == "uniform")
        if not used:
            out.pop(name, None)
    if not (shown["mode"] == "flight" and shown["controller"] in LAUNCH_CONTROLLERS):
        out.pop(LAUNCH_LIMIT, None)  # no launch decision: the field is hidden
    if as_text(texts.get("aircraft")) != "custom":
        out = {k: v for k, v in out.items() if k not in CUSTOM_INPUTS}
    if as_text(texts.get("aircraft")) != "design":
        out = {k: v for k, v in out.items() if k not in DESIGN_INPUTS}
    if as_text(texts.get("aircraft")) not in ("heavy", "light"):
        out.pop("ground_station", None)
    if run_id:
        out["run"] = run_id
    return out


def texts_of_params(kind: str, params: dict[str, Any]) -> dict[str, str]:
    """The field texts that reproduce a run's parameters (reopening a run)."""
    from ._forms import format_value

    mode = kind if kind in MODES else "takeoff"
    texts = dict(DEFAULTS, mode=mode, duration=default_duration(mode))
    for name in ("aircraft", "controller", "ground_station", "disturbance"):
        if isinstance(params.get(name), str):
            texts[name] = params[name]
    for name in TEXT_FIELDS:
        if isinstance(params.get(name), int | float):
            texts[name] = format_value(float(params[name]))
    # the turbulence inputs as the Landing campaign page writes them back (one W20 here: the
    # first, as a campaign stores a list)
    from ._campaign_core import turbulence_texts_of_params

    w20 = params.get("turbulence")
    if isinstance(w20, list):
        w20 = w20[0] if w20 else None
    texts.update(turbulence_texts_of_params({**params, "turbulence": w20}))
    limit = params.get(LAUNCH_LIMIT)
    if isinstance(limit, int | float) and not isinstance(limit, bool):
        texts[LAUNCH_LIMIT] = format_value(float(limit))
    design = params.get("design")
    if isinstance(design, dict):
        from studies import DESIGN_OPTIONS

        for option, value in design.items():
            if option in DESIGN_OPTIONS and isinstance(value, int | float):
                texts[DESIGN_PREFIX + DESIGN_OPTIONS[option]] = format_value(float(value))
    custom = params.get("aircraft_params")
    if isinstance(custom, dict):
        if custom.get("base") in BASES:
            texts["base"] = custom["base"]
        for name in CUSTOM_FIELDS:
            if isinstance(custom.get(name), int | float):
                texts[name] = format_value(float(custom[name]))
    return texts


def _num(value: object) -> float:
    try:
        out = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return math.nan
    return out


def design_power_link(params: dict[str, Any] | None) -> str | None:
    """The Power & yield page's link of a flown design (a job's ``design`` params, by the
    sizing CLI's names), or None for a preset or a custom aircraft."""
    from studies.design_flight import DESIGN_OPTIONS

    from ._power_core import power_link

    design = (params or {}).get("design")
    if (params or {}).get("aircraft") != "design" or not isinstance(design, dict):
        return None
    texts = {DESIGN_OPTIONS[k]: v for k, v in design.items() if k in DESIGN_OPTIONS}
    return power_link(texts)
