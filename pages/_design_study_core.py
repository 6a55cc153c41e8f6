"""What the Design study page shows, as plain Python: its inputs in, ``design_study`` job
parameters or messages (one per input) out; a finished study's table in, the summary, the
recommended design and its Simulate link out. The figures are in :mod:`figures.study`.

The Dryden intensity may be a comma list (the study's turbulence axis, as the Landing campaign
page reads it): every design flies every listed intensity with the same seeds, and lands
reliably (meets the threshold) only if it does at every one (:data:`INTENSITY_RULE`); the
table then shows the share landed at each and the envelope's edge W20.

The site (``site``: Weibull ``A,k`` at 100 m, ``A,k at H m`` at another height, ``none``, or
``a wind table``: a study's own table site, submitted from the CLI, kept as it was) goes to the
job's ``site`` whenever it is given, so every study reports each design's annual energy; the
energy objectives (:data:`ENERGY_OBJECTIVES`) need one. The table's yield columns are shown only
where the table has them.

A link with ``kind=selftest_design_study`` runs the job layer's test-only study of fake flights
(when that kind is registered, ``AWE_JOBS_SELFTEST=1``), for the browser tests.
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

from ._campaign_core import (
    TURBULENCE_DEFAULTS,
    TURBULENCE_TEXTS,
    parse_turbulence,
    turbulence_query,
    turbulence_texts_of_params,
    turbulence_words,
)
from ._design_study_card import (
    BUDGET_INPUTS,
    OBJECTIVES,
    campaign_flights,
    flights_to_clear,
    intensity_axis,
    margin_words,
    objective_words,
    recommended_lines,
    rule_words,
    summary_lines,
    verdict_message,
)
from ._forms import as_text, format_value, parse_number, parse_winds
from ._jobs_ui import JobInputs
from ._power_core import DEFAULT_SITE_WORDS

__all__ = ["DEFAULTS", "AXIS_INPUTS", "BASE_INPUTS", "BUDGET_INPUTS", "KINDS", "CONTROLLERS",
           "DISTURBANCES", "OBJECTIVES", "parse_inputs", "parse_query", "query_of",
           "texts_of_params", "design_extra_of_params", "simulate_link", "power_page_link",
           "recommended_lines", "summary_lines", "csv_name", "TABLE_COLUMNS", "EXTRA_PREFIX",
           "TURBULENCE_TEXTS", "turbulence_words", "INTENSITY_RULE", "table_columns",
           "intensity_axis", "ENERGY_OBJECTIVES", "SITE_TABLE_WORDS", "SITE_NOTE", "parse_site",
           "site_texts_of_params", "site_words", "objective_words", "rule_words",
           "margin_words", "flights_to_clear", "verdict_message", "campaign_flights",
           "FIELD_LABELS", "page_message", "grid_counts", "grid_message", "kind_errors",
           "KEY_COLUMNS", "shown_columns"]

#: the verdict over several intensities, as the page states it
INTENSITY_RULE = ("With several Dryden intensities every design flies its campaign at each, "
                  "with the same seeds, and lands reliably only if it meets the threshold at "
                  "every one; the recommended design is the cheapest of those.")

#: the other sizing inputs (no field on the page) travel in the link as ``design.<name>``
EXTRA_PREFIX = "design."

KINDS = ("design_study", "selftest_design_study")
#: the axes: page input -> (job parameter, label, unit)
AXIS_INPUTS = {"wing_loading": ("wing loading w_l", "kg/m²"), "wingspan": ("wingspan d", "m"),
               "rail_length": ("rail length L", "m")}
#: the other sizing inputs the page offers (job parameter -> label, unit); the rest keep the
#: sizing's defaults (Table 20.1's aircraft 2)
BASE_INPUTS = {"aspect_ratio": ("aspect ratio AR", "–"),
               "lift_coefficient": ("lift coefficient C_L", "–"),
               "drag_coefficient": ("drag coefficient C_D,eq", "–"),
               "target_height": ("target height h", "m")}
CONTROLLERS = {"scheduled+go-around": "gain-scheduled with go-around (the best)",
               "scheduled": "gain-scheduled", "chapter": "the chapter's controller"}
DISTURBANCES = {"uniform": "uniform (the chapter's)", "dryden": "Dryden (MIL-F-8785C)",
                "none": "none"}
#: the objectives maximised at the study's site (studies.design_study.MAXIMISED): they need one
ENERGY_OBJECTIVES = tuple(k for k in OBJECTIVES if k.startswith("max_"))
#: what the site field shows for a study's table site (it has no text of its own)
SITE_TABLE_WORDS = "a wind table"
#: the site field's default, in words
SITE_NOTE = (f"8.5,2 is {DEFAULT_SITE_WORDS}. With a site the study reports every design's "
             "annual energy, capacity factor and rated power there, its landings as the study "
             "flew them; none: no yield (not with the energy objectives).")
#: the issue's reference study
DEFAULTS: dict[str, str] = {
    "wing_loading": "4:16:3", "wingspan": "1.5:10:2.125", "rail_length": "12",
    "aspect_ratio": "10", "lift_coefficient": "1", "drag_coefficient": "0.1",
    "target_height": "100", "winds": "0,2,4,6", "flights": "25", "round_flights": "5",
    "controller": "scheduled+go-around", "disturbance": "uniform", **TURBULENCE_DEFAULTS,
    "seed": "1",
    "threshold": "98", "objective": "ground_power", **{k: "" for k in BUDGET_INPUTS},
    "site": "8.5,2", "sequential": "on", "kind": "design_study", "sleep_ms": "0",
}
TEXT_INPUTS = [*AXIS_INPUTS, *BASE_INPUTS, "winds", "flights", "round_flights", "seed",
               "threshold", *TURBULENCE_TEXTS, *BUDGET_INPUTS, "site"]
#: a job parameter's error shown at the page's input of that name
_FIELD_OF_PARAM = {"wind": "winds", **{f"design.{k}": k for k in BASE_INPUTS}}
#: every text input's label and unit as the form shows them (the job kind's messages name
#: the parameters by their code names: :func:`page_message` puts these in their place)
FIELD_LABELS: dict[str, tuple[str, str | None]] = {
    **AXIS_INPUTS, **BASE_INPUTS, **BUDGET_INPUTS,
    "winds": ("winds v_w", "m/s"), "flights": ("flights per wind (at most)", None),
    "round_flights": ("flights per wind per round", None), "seed": ("master seed", None),
    "threshold": ("landing-success threshold", "%"),
    "gust_amplitude": ("gust amplitude", "% of v_w"), "gust_period": ("gust period", "s"),
    "turbulence": ("Dryden intensity W20", None),
    "site": ("site", None),
}


def _integer(texts, errors, name: str, label: str, lo: int, hi: int) -> int | None:
    try:
        x = parse_number(texts[name])
    except ValueError as err:
        errors[name] = f"{label} {err}" + (f": {texts[name]!r}" if texts[name] else "")
        return None
    if not (x.is_integer() and lo <= x <= hi):
        errors[name] = f"{label} = {texts[name]} is not allowed: an integer from {lo} to {hi}"
        return None
    return int(x)


def _number(texts, errors, name: str, label: str, unit: str, lo: float, hi: float,
            lo_open: bool = False) -> float | None:
    try:
        x = parse_number(texts[name])
    except ValueError as err:
        errors[name] = f"{label} {err}" + (f": {texts[name]!r}" if texts[name] else "")
        return None
    below = x <= lo if lo_open else x < lo
    if not math.isfinite(x) or below or x > hi:
        low = f"> {lo:g}" if lo_open else f"≥ {lo:g}"
        errors[name] = (f"{label} = {texts[name]} {unit} is not allowed: must be {low}"
                        + (f" and ≤ {hi:g}" if math.isfinite(hi) else "")).replace(" – ", " ")
        return None
    return x


#: ``A,k at H m``: a Weibull site at another height than 100 m (a study from the CLI)
_AT_HEIGHT = re.compile(r"^(?P<weibull>.*?)\s+at\s+(?P<height>\S+?)\s*m$", re.IGNORECASE)


def _stored_table_site(stored: object) -> dict | None:
    """A study's table site kept beside the field (a JSON text or the object), else None."""
    if isinstance(stored, str) and stored.strip():
        try:
            stored = json.loads(stored)
        except ValueError:
            return None
    return stored if isinstance(stored, dict) and "table" in stored else None


def parse_site(text: object, stored: object = None,
               objective: str = "ground_power") -> tuple[dict | None, str | None]:
    """``(site, message)``: the job's ``site`` of the site field (``{"weibull": [A, k]}``, with
    ``reference_height_m`` for ``A,k at H m`` when H is not 100; the kept table site for
    :data:`SITE_TABLE_WORDS`; None for ``none``), or a one-line message (None when fine).
    The Weibull pair is read by :func:`power.site.parse_weibull`."""
    from power.errors import PowerInputError
    from power.site import parse_weibull

    shown = as_text(text)
    example = f"give Weibull A,k, e.g. 8.5,2 ({DEFAULT_SITE_WORDS})"
    if not shown:
        return None, f"site is empty: {example}, or none for no annual energy"
    if shown.lower() == "none":
        if objective in ENERGY_OBJECTIVES:
            return None, f"site none is not allowed with {OBJECTIVES[objective]}: {example}"
        return None, None
    if shown.lower() == SITE_TABLE_WORDS:
        table = _stored_table_site(stored)
        if table is None:
            return None, (f"site {SITE_TABLE_WORDS!r} is a study's own table (from the CLI), "
                          f"kept only when the study is reopened: {example}")
        return table, None
    match = _AT_HEIGHT.match(shown)
    pair = match["weibull"] if match else shown
    try:
        scale, shape = parse_weibull(pair)
    except PowerInputError as err:
        return None, f"site = {shown!r} is not allowed: must be {err.allowed}"
    site: dict[str, Any] = {"weibull": [scale, shape]}
    if match:
        try:
            height = parse_number(match["height"])
        except ValueError:
            height = math.nan
        if not (math.isfinite(height) and height > 0):
            return None, (f"site = {shown!r} is not allowed: the height H of 'A,k at H m' "
                          "must be a number > 0 m")
        if height != 100.0:
            site["reference_height_m"] = height
    return site, None


def site_texts_of_params(site: object) -> tuple[str, str]:
    """The site field's text and the kept table site (JSON, "" for none) of a study's
    ``site`` parameter: ``A,k`` (``A,k at H m`` off 100 m), :data:`SITE_TABLE_WORDS`, none."""
    if site is None:
        return "none", ""
    if not isinstance(site, dict):
        return "", ""
    if "table" in site:
        return SITE_TABLE_WORDS, json.dumps(site)
    pair, height = site.get("weibull"), site.get("reference_height_m", 100.0)
    if not (isinstance(pair, list | tuple) and len(pair) == 2
            and all(isinstance(v, int | float) for v in (*pair, height))):
        return "", ""
    text = f"{format_value(float(pair[0]))},{format_value(float(pair[1]))}"
    return text + ("" if float(height) == 100.0 else f" at {format_value(float(height))} m"), ""


def site_words(site: dict | None) -> str:
    """The site in a few words (its name, height and mean wind, :mod:`power.site`), "" when
    it is none or bad."""
    from power.errors import PowerInputError
    from power.site import site_from_params

    if site is None:
        return ""
    try:
        found = site_from_params(site)
    except (PowerInputError, TypeError, ValueError):
        return ""
    return (f"{found.name} at {found.reference_height_m:g} m, mean wind "
            f"{found.mean_wind_ms():.3g} m/s")


def parse_inputs(values: dict[str, object]) -> JobInputs:
    """Check each input where it is typed; the job kind's own checks (ranges, grid size,
    feasibility) run on top, their message placed beside the input they name."""
    texts: dict[str, Any] = {k: as_text(values.get(k, v)) for k, v in DEFAULTS.items()}
    texts["design_extra"] = values.get("design_extra") or {}
    if isinstance(values.get("sequential"), list):  # the checklist's value
        texts["sequential"] = "on" if "on" in values["sequential"] else "off"
    errors: dict[str, str | None] = {k: None for k in DEFAULTS}
    params: dict[str, Any] = {}
    for name, (label, unit) in AXIS_INPUTS.items():
        text = texts[name]
        if not text:
            errors[name] = f"{label}: give a value or START:STOP:STEP"
            continue
        if "," in text:  # a list of values (what a run submitted with a list shows)
            try:
                params[name] = [parse_number(p) for p in text.split(",")]
            except ValueError:
                errors[name] = (f"{label} = {text!r} is not allowed: a list of numbers in {unit}"
                                " separated by commas")
            continue
        parts = text.split(":")
        try:
            [parse_number(p) for p in parts]
        except ValueError:
            errors[name] = (f"{label} = {text!r} is not allowed: a number in {unit}, a range "
                            "START:STOP:STEP (e.g. 4:16:3) or a comma list")
            continue
        if len(parts) not in (1, 3):
            errors[name] = f"{label} = {text!r} is not allowed: VALUE or START:STOP:STEP"
            continue
        params[name] = text if len(parts) == 3 else parse_number(text)
    design = {}
    for name, (label, unit) in BASE_INPUTS.items():
        x = _number(texts, errors, name, label, unit, 0.0, math.inf, lo_open=True)
        if x is not None:
            design[name] = x
    extra = values.get("design_extra")
    if isinstance(extra, dict):  # the other sizing inputs of a reopened run, kept as they were
        design.update({k: float(v) for k, v in extra.items() if k not in design
                       and k not in AXIS_INPUTS and isinstance(v, int | float)
                       and not isinstance(v, bool)})
    params["design"] = design
    params["wind"], errors["winds"] = parse_winds(texts["winds"])
    for name, label, lo, hi in (("flights", "flights per wind", 1, 200),
                                ("round_flights", "flights per wind in a round", 1, 200),
                                ("sleep_ms", "sleep", 0, 10_000)):
        x = _integer(texts, errors, name, label, lo, hi)
        if x is not None:
            params[name] = x
    seed = texts["seed"].replace(",", "").replace("_", "")
    if seed.isascii() and seed.isdigit() and int(seed) <= 2**63 - 1:  # exact, ASCII digits only
        params["seed"] = int(seed)
    else:
        errors["seed"] = (f"seed = {texts['seed']} is not allowed: an integer from 0 to "
                          f"{2**63 - 1:,}")
    threshold = _number(texts, errors, "threshold", "landing-success threshold", "%", 0.0,
                        100.0, lo_open=True)
    if threshold is not None:
        params["threshold"] = threshold / 100.0
    for name, (label, unit) in BUDGET_INPUTS.items():
        if texts[name]:
            x = _number(texts, errors, name, label, unit, 0.0, math.inf, lo_open=True)
            if x is not None:
                params[name] = x
    # the stated turbulence, one Dryden intensity or several (the study's turbulence axis), as
    # the Landing campaign page reads it; a list of one is that one
    turbulence = parse_turbulence(texts, errors, many=True)
    if isinstance(turbulence.get("turbulence"), list) and len(turbulence["turbulence"]) == 1:
        turbulence["turbulence"] = turbulence["turbulence"][0]
    params.update(turbulence)
    for name, allowed in (("controller", CONTROLLERS), ("objective", OBJECTIVES),
                          ("kind", KINDS)):
        if texts[name] not in allowed:
            errors[name] = (f"{name} = {texts[name]!r} is not allowed: one of "
                            + ", ".join(allowed))
        elif name != "kind":
            params[name] = texts[name]
    texts["site_stored"] = as_text(values.get("site_stored"))
    site, errors["site"] = parse_site(texts["site"], texts["site_stored"], texts["objective"])
    if site is not None:
        params["site"] = site
    params["sequential"] = texts["sequential"] != "off"
    kind = texts["kind"] if texts["kind"] in KINDS else "design_study"
    if kind == "design_study":
        params.pop("sleep_ms", None)
    return JobInputs(texts=texts, errors=errors, kind=kind, params=params)


#: ``name=value`` at the head of a job kind's message (jobs.kinds.base's helpers' form)
_CODE_VALUE = re.compile(r"^(?P<code>[A-Za-z_][\w.]*)=(?P<value>'[^']*'|\"[^\"]*\"|\S+) ")
#: a parameter's code name with an underscore or a dot, anywhere in a message
_CODE_NAME = re.compile(r"\b[a-z]+(?:[_.][a-z]+)+\b")


def _label_of(code: str) -> str | None:
    field = field_of_param(code)  # the label without its note: "flights per wind"
    return FIELD_LABELS[field][0].split(" (")[0] if field in FIELD_LABELS else None


def page_message(field: str, message: str, params: dict[str, Any] | None = None) -> str:
    """A job kind's message as the page shows it beside ``field``: the parameters' code names
    (``wing_loading=0``, ``design.aspect_ratio``) put as the form labels them (``wing loading
    w_l = 0 kg/m²``), a grid too large with its count of designs (:func:`grid_message`). The
    command line's messages (``python -m studies``) keep their option names."""
    if "grid is too large" in message and params is not None:
        counted = grid_message(params)
        if counted:
            return counted
    head = _CODE_VALUE.match(message)
    if head and _label_of(head["code"]):
        value = head["value"].strip("'\"")
        unit = FIELD_LABELS[field_of_param(head["code"])][1]
        unit = f" {unit}" if unit and unit != "–" else ""
        message = f"{_label_of(head['code'])} = {value}{unit} " + message[head.end():]
    elif message.split(" ", 1)[0] in FIELD_LABELS or _label_of(message.split(" ", 1)[0]):
        code, _, rest = message.partition(" ")
        message = f"{_label_of(code)} {rest}"
    message = _CODE_NAME.sub(lambda m: _label_of(m[0]) or m[0], message)
    return message.replace(" x ", " × ")


def grid_counts(params: dict[str, Any]) -> dict[str, int]:
    """The values of each design axis the study's parameters give (an axis that does not
    parse is left out)."""
    from jobs.kinds import JobParamsError
    from jobs.kinds.sweep import sweep_axis
    from studies import DESIGN_OPTIONS

    counts = {}
    for name in AXIS_INPUTS:
        if params.get(name) is None:
            continue
        try:
            counts[name] = int(sweep_axis(name, DESIGN_OPTIONS[name], params[name])[1].size)
        except JobParamsError:
            continue
    return counts


def grid_message(params: dict[str, Any]) -> str | None:
    """The message of a grid larger than a study takes, with its count of designs and each
    axis' values; None when it is not too large (or an axis does not parse)."""
    from jobs.kinds.study import MAX_STUDY_DESIGNS

    counts = grid_counts(params)
    total = math.prod(counts.values()) if counts else 0
    if total <= MAX_STUDY_DESIGNS:
        return None
    parts = " × ".join(f"{n:,} values of {AXIS_INPUTS[k][0]}" for k, n in counts.items()
                       if n > 1)
    return (f"the grid has {total:,} designs ({parts}): at most {MAX_STUDY_DESIGNS:,}; widen a "
            "STEP or narrow a range")


def kind_errors(kind: str, params: dict[str, Any],
                errors: dict[str, str | None]) -> dict[str, str]:
    """Every problem the job kind's own checks find, at the input each names, in the form's
    words (:func:`page_message`): the kind reports one at a time, so each parameter it
    names is set back to its default (left out) and the checks run again. Inputs that have
    a message of their own (``errors``) keep it; a parameter with no input of its own goes
    to ``kind``."""
    from ._jobs_ui import kind_problem

    found: dict[str, str] = {}
    trial = {k: (dict(v) if isinstance(v, dict) else v) for k, v in params.items()}
    for _ in range(len(TEXT_INPUTS) + 1):
        bad, message = kind_problem(kind, trial)
        if bad is None:
            break
        field = field_of_param(bad)
        field = field if field in errors and field != "kind" else "kind"
        if not errors.get(field) and field not in found:
            found[field] = page_message(field, str(message), trial)
        top, _, inner = bad.partition(".")
        if inner and isinstance(trial.get(top), dict) and inner in trial[top]:
            del trial[top][inner]
        elif top in trial and field != "kind":
            del trial[top]
        else:  # nothing left to set back: the rest cannot be checked
            break
    return found


def field_of_param(field: str) -> str:
    """The page input where a job parameter's error belongs (``site.weibull.*``: the site)."""
    if field == "site" or field.startswith("site."):
        return "site"
    return _FIELD_OF_PARAM.get(field, field)


def _extra_names() -> set[str]:
    from studies import DESIGN_OPTIONS

    return set(DESIGN_OPTIONS) - set(AXIS_INPUTS) - set(BASE_INPUTS)


def parse_query(query: dict[str, str]) -> tuple[dict[str, Any], str | None, list[str]]:
    """The page's texts of a link, with ``design_extra`` (the other sizing inputs given as
    ``design.<name>``; a value that is not a number is reported)."""
    texts: dict[str, Any] = {k: str(query.get(k, v)) for k, v in DEFAULTS.items()}
    extra, notes = {}, []
    for key, value in query.items():
        name = key[len(EXTRA_PREFIX):] if key.startswith(EXTRA_PREFIX) else None
        if name in _extra_names():
            try:
                extra[name] = parse_number(value)
            except ValueError:
                notes.append(f"Ignored {key}={value!r} in the link: not a number")
    texts["design_extra"] = extra
    unknown = sorted(k for k in set(query) - set(DEFAULTS) - {"run"}
                     if not (k.startswith(EXTRA_PREFIX)
                             and k[len(EXTRA_PREFIX):] in _extra_names()))
    if unknown:
        notes.append("Ignored unknown parameters in the link: " + ", ".join(unknown))
    return texts, query.get("run") or None, notes


def query_of(texts: dict[str, Any], run_id: str | None) -> dict[str, str]:
    """The link's parameters: the inputs that differ from the defaults (of the turbulence,
    the chosen model's own only), the other sizing inputs, then the run id."""
    out = {k: as_text(texts.get(k)) for k, v in DEFAULTS.items()
           if as_text(texts.get(k, v)) != v and k not in ("disturbance", *TURBULENCE_TEXTS)}
    out.update(turbulence_query(texts))
    extra = texts.get("design_extra")
    if isinstance(extra, dict):
        out.update({EXTRA_PREFIX + k: format_value(float(v)) for k, v in sorted(extra.items())
                    if isinstance(v, int | float)})
    if run_id:
        out["run"] = run_id
    return out


def _range_text(value: object) -> str:
    if isinstance(value, list):
        return ",".join(format_value(float(v)) for v in value)
    if isinstance(value, int | float):
        return format_value(float(value))
    return as_text(value)


def design_extra_of_params(params: dict[str, Any]) -> dict[str, float]:
    """The sizing inputs of a run that the page has no field for (kept in a store, so the run
    reopened and run again is the same study)."""
    from sizing.inputs import SizingInputs
    from studies import DESIGN_OPTIONS

    defaults = SizingInputs()
    design = params.get("design") or {}
    return {k: float(v) for k, v in design.items() if k not in BASE_INPUTS
            and k not in AXIS_INPUTS and isinstance(v, int | float) and not isinstance(v, bool)
            and k in DESIGN_OPTIONS and float(v) != getattr(defaults, DESIGN_OPTIONS[k])}


def texts_of_params(kind: str, params: dict[str, Any]) -> dict[str, str]:
    """The inputs that reproduce a study's parameters (reopening it by its id)."""
    texts = dict(DEFAULTS, kind=kind if kind in KINDS else "design_study")
    from sizing.inputs import SizingInputs
    from studies import DESIGN_OPTIONS

    defaults = SizingInputs()
    design = params.get("design") or {}
    for name in AXIS_INPUTS:
        value = params.get(name, design.get(name))
        texts[name] = _range_text(value) if value is not None else format_value(
            float(getattr(defaults, DESIGN_OPTIONS[name])))
    for name in BASE_INPUTS:
        if isinstance(design.get(name), int | float):
            texts[name] = format_value(float(design[name]))
    if isinstance(params.get("wind"), list):
        texts["winds"] = ",".join(format_value(float(w)) for w in params["wind"])
    for name in ("flights", "round_flights", "seed", "sleep_ms"):
        if isinstance(params.get(name), int):
            texts[name] = str(params[name])
    if isinstance(params.get("threshold"), int | float):
        texts["threshold"] = format_value(100.0 * params["threshold"])
    for name in BUDGET_INPUTS:
        if isinstance(params.get(name), int | float):
            texts[name] = format_value(float(params[name]))
    for name in ("controller", "objective"):
        if isinstance(params.get(name), str):
            texts[name] = params[name]
    texts.update(turbulence_texts_of_params(params))
    texts["site"], texts["site_stored"] = site_texts_of_params(params.get("site"))
    texts["sequential"] = "off" if params.get("sequential") is False else "on"
    return texts


def simulate_link(recommended: dict[str, Any], mode: str = "flight") -> str:
    """The Simulate page's link for the recommended design (its sizing inputs)."""
    from studies import DESIGN_OPTIONS

    from ._forms import DEFAULT_TEXTS
    from ._simulate_core import design_link

    texts = dict(DEFAULT_TEXTS)
    for name, value in (recommended.get("design") or {}).items():
        if name in DESIGN_OPTIONS:
            texts[DESIGN_OPTIONS[name]] = format_value(float(value))
    return design_link(texts, mode)


def power_page_link(recommended: dict[str, Any], site: object = None) -> str:
    """The Power & yield page's link for the recommended design (its sizing inputs), at the
    study's site when the page can state it (a Weibull site at 100 m: ``weibull=A,k``)."""
    from urllib.parse import urlencode

    from studies import DESIGN_OPTIONS

    from ._forms import DEFAULT_TEXTS
    from ._power_core import DEFAULTS as POWER_DEFAULTS
    from ._power_core import power_link

    texts = dict(DEFAULT_TEXTS)
    for name, value in (recommended.get("design") or {}).items():
        if name in DESIGN_OPTIONS:
            texts[DESIGN_OPTIONS[name]] = format_value(float(value))
    link = power_link(texts)
    weibull, _stored = site_texts_of_params(site)
    if site is not None and weibull and " at " not in weibull \
            and weibull != POWER_DEFAULTS["weibull"] and weibull != SITE_TABLE_WORDS:
        link += ("&" if "?" in link else "?") + urlencode({"weibull": weibull})
    return link


#: the per-design table's columns on the page: column -> (header, format)
TABLE_COLUMNS = {
    "design_index": ("#", "d"), "wingspan_m": ("d [m]", ".3g"),
    "wing_loading_kg_m2": ("w_l [kg/m²]", ".3g"), "rail_length_m": ("L [m]", ".3g"),
    "ground_power_W": ("P_g [W]", ",.0f"), "ground_area_m2": ("A_g [m²]", ",.0f"),
    # a study with a site only (the table shows the columns the study has)
    "annual_energy_MWh": ("AEP [MWh/yr]", ".3g"), "capacity_factor": ("CF", ".1%"),
    "rated_power_W": ("P_rated [W]", ",.0f"),
    "annual_energy_per_ground_power_MWh_kW": ("AEP / P_g [MWh/yr/kW]", ".3g"),
    "annual_energy_per_ground_area_MWh_m2": ("AEP / A_g [MWh/yr/m²]", ".3g"),
    "liftoff_speed_over_v_star": ("v/v*", ".3f"),
    "slide_power_over_eq20_4": ("P_slide / P_g", ".2f"),
    "slide_power_over_eq20_4_factored_plant": ("P_slide / Eq.20.4 fact.", ".2f"),
    "onboard_power_over_eq20_7": ("P_ob,sim / P_ob", ".2f"),
    # the circuits' own on-board power (the take-off's is the column before)
    "circuit_peak_onboard_power_W": ("circuit peak P_ob [W]", ",.0f"),
    "circuit_mean_onboard_power_W": ("circuit mean P_ob [W]", ",.0f"),
    "circuit_peak_onboard_over_eq20_7": ("circuit peak / P_ob", ".2f"),
    "flights_flown": ("flown", "d"), "landed_share": ("landed", ".1%"),
    "landed_ci_low": ("CI low", ".1%"), "landed_ci_high": ("CI high", ".1%"),
    "verdict": ("verdict", ""), "limited_by": ("over budget", ""),
}


#: the table's columns shown at first (the rest behind its column chooser, all in the CSV):
#: the design, its costs, its annual energy, how it landed and its verdict
KEY_COLUMNS = ("design_index", "wingspan_m", "wing_loading_kg_m2", "rail_length_m",
               "ground_power_W", "ground_area_m2", "annual_energy_MWh", "flights_flown",
               "landed_share", "landed_ci_low", "landed_ci_high", "envelope_edge_w20_ms",
               "verdict", "limited_by")


def shown_columns(columns: list[str], params: dict[str, Any]) -> list[str]:
    """Of the table's ``columns``, those shown at first: :data:`KEY_COLUMNS` and the column
    the study's objective ranks by (the energy per kW of P_g, say)."""
    from studies.design_study import OBJECTIVES as RANKED

    objective = (params or {}).get("objective", "ground_power")
    ranked = RANKED[objective][0] if objective in RANKED else None
    return [c for c in columns if c in KEY_COLUMNS or c == ranked]


def table_columns(params: dict[str, Any]) -> dict[str, tuple[str, str]]:
    """The table's columns for a study: :data:`TABLE_COLUMNS`, and with several intensities
    the share landed and verdict at each and the envelope's edge, before the verdict."""
    axis = intensity_axis(params)
    if not axis:
        return dict(TABLE_COLUMNS)
    out: dict[str, tuple[str, str]] = {}
    for name, value in TABLE_COLUMNS.items():
        if name == "verdict":
            for a in axis:
                tag = a["label"] if a["w20_ms"] is None or a["label"].isalpha() else \
                    f"{a['w20_ms']:g} m/s"
                out[a["share"]] = (f"landed at W20 {tag}", ".1%")
                out[a["verdict"]] = (f"verdict at {tag}", "")
            out["envelope_edge_w20_ms"] = ("edge W20 [m/s]", ".1f")
            value = ("verdict (every W20)", "")
        out[name] = value
    return out


def csv_name(run_id: str) -> str:
    return f"design-study-{run_id[:8]}.csv"
