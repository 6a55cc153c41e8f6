"""What the Simulate page shows, as plain Python: field texts in, job params or messages out;
a finished run in, figures and tables out.

Two modes: ``takeoff`` (take-off and climb-out, the ``takeoff`` job kind) and ``flight`` (the
full cycle, the ``flight`` kind, which needs ``simulation.cycle.run_flight``; until that exists the
page says so beside the Run button, from the job layer's own check).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from ._forms import as_text, parse_number
from ._jobs_ui import JobInputs

__all__ = [
    "MODES", "AIRCRAFT", "CONTROLLERS", "DEFAULTS", "FIELD_LABELS",
    "parse_inputs", "parse_query", "query_of", "waypoints_of", "comparison_frame",
    "outcome_rows", "timeseries_csv_name", "PAGE_KINDS", "thin", "texts_of_params",
    "eq20_4_inputs_text", "waypoints_in_view",
    "liftoff_time", "takeoff_summary", "TAKEOFF_WINDOW_S", "CUSTOM_FIELDS", "BASES",
    "preset_custom_texts", "custom_geometry_text", "aircraft_text", "DESIGN_PREFIX",
    "DESIGN_INPUTS", "design_link", "sized_plant_rows", "design_comparison_frame",
    "design_problem",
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
#: a custom aircraft's inputs: name (the job's aircraft_params key) -> (label with symbol
#: and unit, unit, lowest, highest, what it is). Ranges: simulation.plant.presets.CUSTOM_LIMITS
#: (the job layer checks them again, with the wing loading, and names the field)
CUSTOM_FIELDS = {
    "mass_kg": ("mass m [kg]", "kg", 0.5, 6.0,
                "total mass m, 0.5 to 6 kg; with the wing area S the wing loading m / S must "
                "be 2 to 15 kg/m² (the presets: 3.8 and 8)"),
    "wingspan_m": ("wingspan b [m]", "m", 1.0, 3.0,
                   "wingspan b, 1 to 3 m: the 1.68 m foam airframe scaled to it (aspect ratio "
                   "8.9 and its aerodynamic derivatives kept, wing area S = b²/8.9, inertias "
                   "by the presets' radii of gyration)"),
    "propeller_power_W": ("propeller power P_prop [W]", "W", 50.0, 3000.0,
                          "peak electrical power of the on-board propeller drive, 50 to 3000 W"),
    "peak_thrust_N": ("peak thrust F_T,max [N]", "N", 1.0, 60.0,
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
DEFAULTS = {"mode": "takeoff", "aircraft": "heavy", "wind": "0", "seed": "1", "duration": "20",
            "controller": "chapter", "base": "heavy", "ground_station": "table-20.2",
            **_PRESET_CUSTOM["heavy"], **_design_defaults()}
#: input -> (label with symbol and unit, allowed range in words)
FIELD_LABELS = {
    "wind": ("wind speed v_w [m/s]", "0 to 20 m/s, along the rails, against the take-off"),
    "seed": ("seed", "an integer from 0 to 2⁶³ − 1 (the random wind draws from it)"),
    "duration": ("simulated time [s]", "0.05 to 600 s for a take-off, up to 3600 s for a "
                 "full cycle (which needs a few hundred seconds to come back and land)"),
}
TEXT_FIELDS = ("wind", "seed", "duration")
CHOICE_FIELDS = {"mode": MODES, "aircraft": AIRCRAFT, "controller": CONTROLLERS,
                 "ground_station": GROUND_STATIONS}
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


def parse_inputs(values: dict[str, object]) -> JobInputs:
    """Check each input on its own (numbers, integer seed, known choices); the job layer's
    own validation (ranges, availability of the kind) is applied by the page on top."""
    texts = {k: as_text(values.get(k, DEFAULTS[k])) for k in DEFAULTS}
    errors: dict[str, str | None] = {k: None for k in DEFAULTS}
    for name, choices in CHOICE_FIELDS.items():
        if texts[name] not in choices:
            errors[name] = (f"{name}={texts[name]!r} is not allowed: must be one of "
                            + ", ".join(choices))
    numbers: dict[str, float] = {}
    for name in TEXT_FIELDS:
        label, allowed = FIELD_LABELS[name]
        try:
            numbers[name] = parse_number(texts[name])
        except ValueError as err:
            errors[name] = f"{label.split(' [')[0]} {err}" + (
                f": {texts[name]!r}" if texts[name] else "") + f"; allowed: {allowed}"
    if "seed" in numbers and not (numbers["seed"].is_integer() and numbers["seed"] >= 0):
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
    return out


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
    return field.split(".", 1)[1] if field.startswith("aircraft_params.") else field


def parse_query(query: dict[str, str]) -> tuple[dict[str, str], str | None, list[str]]:
    """Field texts from a link (defaults where it says nothing), the run id it names (or None),
    and notes about what was ignored."""
    texts = {k: str(query.get(k, v)) for k, v in DEFAULTS.items()}
    unknown = sorted(set(query) - set(DEFAULTS) - {"run"})
    notes = ["Ignored unknown parameters in the link: " + ", ".join(unknown)] if unknown else []
    return texts, query.get("run") or None, notes


def query_of(texts: dict[str, object], run_id: str | None) -> dict[str, str]:
    """The link's parameters: the inputs that differ from the defaults, then the run id (an
    input the texts do not hold at all, e.g. the newer ground station, is its default)."""
    shown = {k: as_text(texts[k]) if k in texts else DEFAULTS[k] for k in DEFAULTS}
    out = {k: v for k, v in shown.items() if v != DEFAULTS[k]}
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

    texts = dict(DEFAULTS, mode=kind if kind in MODES else "takeoff")
    for name in ("aircraft", "controller", "ground_station"):
        if isinstance(params.get(name), str):
            texts[name] = params[name]
    for name in TEXT_FIELDS:
        if isinstance(params.get(name), int | float):
            texts[name] = format_value(float(params[name]))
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


def waypoints_of(summary: dict[str, Any]) -> np.ndarray | None:
    """The run's way points (n, 3) [m], Z down: from its settings if it reports them, else the
    take-off's climb way points (``simulation.run.RunSettings.climb_waypoint_m``, and the second
    1000 m further along X, as ``simulation.run.simulate`` builds them)."""
    settings = summary.get("settings") or {}
    for key in ("waypoints_m", "waypoints"):
        points = settings.get(key)
        if points:
            try:
                arr = np.asarray(points, dtype=float)
            except (TypeError, ValueError):
                continue
            if arr.ndim == 2 and arr.shape[1] >= 3:
                return arr[:, :3]
    from simulation.run import RunSettings  # light: the module loads numba lazily

    x, z = RunSettings.climb_waypoint_m
    return np.array([[x, 0.0, z], [x + 1000.0, 0.0, z]])


def waypoints_in_view(ts: pd.DataFrame, waypoints: np.ndarray | None) -> np.ndarray | None:
    """The way points the flight reached and the next one (a far-off list would shrink the
    path to nothing in the 3-D view)."""
    if waypoints is None or not len(waypoints) or not {"pX_m", "pY_m", "pZ_m"} <= set(ts):
        return waypoints
    path = ts[["pX_m", "pY_m", "pZ_m"]].to_numpy(dtype=float)
    keep = []
    for wp in np.asarray(waypoints, dtype=float):
        keep.append(wp)
        if np.min(np.linalg.norm(path - wp, axis=1)) > 15.0:  # not reached: the next one
            break
    return np.array(keep)


def _num(value: object) -> float:
    try:
        out = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return math.nan
    return out


def comparison_frame(summary: dict[str, Any], aircraft: str) -> pd.DataFrame:
    """Analytic (Eq. 20.4 with the simulated lift-off) beside simulated, beside the chapter.

    One row per quantity; columns ``quantity``, ``unit``, ``analytic``, ``simulated``,
    ``chapter_analytic``, ``chapter_simulated`` (NaN where a source has no value)."""
    from simulation.reference import TAKEOFF_HEAVY

    eq = summary.get("eq20_4") or {}
    chapter = TAKEOFF_HEAVY if aircraft == "heavy" else {}
    nan = math.nan
    rows = [
        ("Peak ground (slide-motor) power P_g, Eq. (20.4) expanded", "kW",
         _num(eq.get("eq20_4_ground_power_W")) / 1e3,
         _num(summary.get("peak_slide_power_accelerating_W")) / 1e3,
         _num(chapter.get("analytic_ground_power_W", nan)) / 1e3,
         _num(chapter.get("peak_slide_power_W", nan)) / 1e3),
        ("Peak ground power P_g, Eq. (20.4) factored (v* F)", "kW",
         _num(eq.get("eq20_4_ground_power_factored_W")) / 1e3, nan, nan, nan),
        ("P_g, Eq. (20.4) with the aircraft's mass only (m + dm)", "kW",
         _num(eq.get("eq20_4_ground_power_aircraft_mass_only_W")) / 1e3, nan, nan, nan),
        ("Lift-off speed v*", "m/s", nan, _num(summary.get("liftoff_speed_ms")), nan,
         _num(chapter.get("liftoff_speed_ms", nan))),
        ("Ground travel to lift-off L", "m", nan, _num(summary.get("liftoff_distance_m")), nan,
         _num(chapter.get("liftoff_distance_m", nan))),
        ("Slide travel (acceleration and braking)", "m", nan, _num(summary.get("slide_travel_m")),
         nan, _num(chapter.get("slide_travel_m", nan))),
        ("Peak on-board (propeller) power P_ob", "kW", nan,
         _num(summary.get("peak_onboard_power_W")) / 1e3, nan,
         _num(chapter.get("peak_onboard_power_W", nan)) / 1e3),
    ]
    return pd.DataFrame(rows, columns=["quantity", "unit", "analytic", "simulated",
                                       "chapter_analytic", "chapter_simulated"])


#: the sized plant's groups and rows shown: group -> [(key, label, unit, scale)]
SIZED_PLANT_ROWS = {
    "aircraft": [("wingspan_m", "wingspan b", "m", 1.0), ("aspect_ratio", "aspect ratio", "–", 1),
                 ("wing_area_m2", "wing area S", "m²", 1.0),
                 ("mass_kg", "take-off mass m + dm", "kg", 1.0),
                 ("inertia_xx_kgm2", "roll inertia J_xx", "kg m²", 1.0),
                 ("inertia_yy_kgm2", "pitch inertia J_yy", "kg m²", 1.0),
                 ("inertia_zz_kgm2", "yaw inertia J_zz", "kg m²", 1.0),
                 ("lift_slope_per_rad", "lift slope C_L,α", "1/rad", 1.0),
                 ("takeoff_flaps_deg", "take-off flaps", "deg", 1.0),
                 ("slide_pitch_deg", "pitch on the slide", "deg", 1.0),
                 ("stall_speed_takeoff_flaps_ms", "stall speed (take-off flaps)", "m/s", 1.0),
                 ("pattern_airspeed_ms", "pattern airspeed (C_L 0.6)", "m/s", 1.0),
                 ("surface_rate_limit_rad_s", "aileron rate limit", "rad/s", 1.0)],
    "propulsion": [("propeller_diameter_m", "2 propellers of diameter c/2", "m", 1.0),
                   ("peak_thrust_N", "peak thrust", "N", 1.0),
                   ("peak_power_W", "peak electrical power", "kW", 1e-3),
                   ("thrust_to_weight", "thrust / weight", "–", 1.0),
                   ("peak_thrust_over_eq20_6", "peak thrust / Eq. (20.6) F_T", "–", 1.0),
                   ("peak_power_over_eq20_7", "peak power / Eq. (20.7) P_ob", "–", 1.0)],
    "ground_station": [("rails_length_m", "rails length", "m", 1.0),
                       ("rails_width_m", "rails width (landing target)", "m", 1.0),
                       ("slide_mass_kg", "slide mass", "kg", 1.0),
                       ("drum_radius_m", "slide drum radius", "m", 1.0),
                       ("slide_peak_force_N", "slide motor peak force", "N", 1.0),
                       ("slide_peak_torque_Nm", "slide motor peak torque", "N m", 1.0),
                       ("slide_motor_peak_power_W", "slide motor power at v*", "kW", 1e-3),
                       ("winch_inertia_kgm2", "winch inertia", "kg m²", 1.0),
                       ("winch_peak_torque_Nm", "winch peak torque", "N m", 1.0),
                       ("catch_x_m", "catch point X", "m", 1.0)],
    "tether": [("diameter_m", "diameter", "mm", 1e3),
               ("breaking_tension_N", "breaking tension", "kN", 1e-3),
               ("mass_per_length_kg_m", "mass per length", "kg/m", 1.0),
               ("hold_release_tension_N", "winch hold released above", "kN", 1e-3)],
    "pattern": [("pattern_altitude_m", "pattern altitude", "m", 1.0),
                ("glide_angle_deg", "glide angle", "deg", 1.0),
                ("final_distance_m", "final", "m", 1.0),
                ("length_scale", "landing length scale (vs heavy preset)", "–", 1.0)],
}


def sized_plant_rows(report: dict[str, Any] | None) -> list[tuple[str, str, str, float]]:
    """(group, quantity, unit, value) of a design's sized plant, for the page's table."""
    rows = []
    for group, items in SIZED_PLANT_ROWS.items():
        values = (report or {}).get(group) or {}
        for key, label, unit, scale in items:
            if key in values:
                rows.append((group.replace("_", " "), label, unit, _num(values[key]) * scale))
    return rows


def design_comparison_frame(summary: dict[str, Any]) -> pd.DataFrame:
    """The design's own equations beside the simulation: v* (20.3), L, P_g (20.4, as sized
    and both forms for the simulated plant), P_ob (20.7), F_T (20.6)."""
    row = summary.get("design") or {}
    eq = summary.get("eq20_4") or {}
    cmp = summary.get("design_comparison") or {}
    nan = math.nan
    rows = [
        ("Take-off speed v*, Eq. (20.3)", "m/s", _num(row.get("takeoff_speed_ms")),
         _num(summary.get("liftoff_speed_ms")), _num(cmp.get("liftoff_speed_over_design"))),
        ("Ground travel to lift-off L", "m", _num(row.get("rail_length_m")),
         _num(summary.get("liftoff_distance_m")), _num(cmp.get("liftoff_distance_over_design"))),
        ("Peak ground power P_g, Eq. (20.4) of the design", "kW",
         _num(row.get("ground_power_W")) / 1e3,
         _num(summary.get("peak_slide_power_accelerating_W")) / 1e3,
         _num(cmp.get("peak_slide_power_over_design"))),
        ("P_g, Eq. (20.4) factored, simulated plant (moving mass, frictions)", "kW",
         _num(eq.get("eq20_4_ground_power_factored_W")) / 1e3,
         _num(summary.get("peak_slide_power_accelerating_W")) / 1e3,
         _num(summary.get("peak_slide_power_accelerating_W"))
         / _num(eq.get("eq20_4_ground_power_factored_W"))
         if _num(eq.get("eq20_4_ground_power_factored_W")) > 0 else nan),
        ("P_g, Eq. (20.4) expanded, simulated plant", "kW",
         _num(eq.get("eq20_4_ground_power_W")) / 1e3,
         _num(summary.get("peak_slide_power_accelerating_W")) / 1e3,
         _num(summary.get("simulated_over_eq20_4", eq.get("simulated_over_eq20_4")))),
        ("Peak on-board power P_ob, Eq. (20.7)", "kW", _num(row.get("onboard_power_W")) / 1e3,
         _num(summary.get("peak_onboard_power_W")) / 1e3,
         _num(cmp.get("peak_onboard_power_over_design"))),
        ("Climb thrust F_T, Eq. (20.6)", "N", _num(row.get("thrust_N")),
         _num(summary.get("peak_thrust_N")), _num(cmp.get("peak_thrust_over_design"))),
    ]
    return pd.DataFrame(rows, columns=["quantity", "unit", "design", "simulated", "ratio"])


#: the take-off shown of a full cycle: this long after lift-off [s]
TAKEOFF_WINDOW_S = 15.0


def liftoff_time(ts: pd.DataFrame, summary: dict[str, Any]) -> float:
    """Lift-off time [s]: the run's own metric, else the end of the on-slide phase."""
    t = _num(summary.get("liftoff_time_s"))
    if math.isfinite(t):
        return t
    if "phase" not in ts or not len(ts):
        return math.nan
    times = np.asarray(ts.index if ts.index.name == "t_s" else ts["t_s"], dtype=float)
    off = np.flatnonzero(ts["phase"].astype(str).to_numpy() != "on_slide")
    return float(times[off[0]]) if off.size else math.nan


def takeoff_summary(ts: pd.DataFrame, summary: dict[str, Any], aircraft: str,
                    aircraft_params: dict[str, Any] | None = None,
                    ground_station: str = "table-20.2") -> dict[str, Any]:
    """A full cycle's summary completed with its take-off figures, so the comparison with
    Eq. (20.4) is the same as for a take-off run: lift-off time, peak slide-motor power while
    accelerating, peak on-board power in the climb, and ``eq20_4`` from
    ``simulation.analytic.takeoff_comparison`` (a run that already has them is returned as is).
    """
    if summary.get("eq20_4") or not {"power_M2_W", "power_onboard_W"} <= set(ts):
        return summary
    t_lo = liftoff_time(ts, summary)
    if not math.isfinite(t_lo):
        return summary
    times = np.asarray(ts.index if ts.index.name == "t_s" else ts["t_s"], dtype=float)
    slide = ts["power_M2_W"].to_numpy(dtype=float)[times <= t_lo + 1e-9]
    climb = ts["power_onboard_W"].to_numpy(dtype=float)[
        (times >= t_lo) & (times <= t_lo + TAKEOFF_WINDOW_S)]
    out = dict(summary, liftoff_time_s=t_lo)
    if slide.size:
        out["peak_slide_power_accelerating_W"] = float(np.max(slide))
    if climb.size:
        out.setdefault("peak_onboard_power_W", float(np.max(climb)))
    metrics = {"liftoff_speed_ms": _num(summary.get("liftoff_speed_ms")),
               "liftoff_distance_m": _num(summary.get("liftoff_distance_m")),
               "peak_slide_power_accelerating_W": out.get("peak_slide_power_accelerating_W",
                                                          math.nan)}
    if all(math.isfinite(v) for v in metrics.values()) and aircraft in AIRCRAFT:
        from simulation.analytic import takeoff_comparison
        from simulation.plant.presets import plant_preset

        if aircraft == "design":
            row = summary.get("design")
            if not isinstance(row, dict):
                return out
            from simulation.analytic import design_comparison
            from simulation.plant.scaling import plant_for_design

            sized = plant_for_design(row)
            climb_thrust = ts["thrust_N"].to_numpy(dtype=float)[
                (times >= t_lo) & (times <= t_lo + TAKEOFF_WINDOW_S)] if "thrust_N" in ts \
                else np.array([])
            metrics.update(peak_onboard_power_W=_num(out.get("peak_onboard_power_W")),
                           peak_thrust_N=float(np.max(climb_thrust)) if climb_thrust.size
                           else math.nan)
            out["eq20_4"] = takeoff_comparison(metrics, sized.plant, sized.airframe)
            out["design_comparison"] = design_comparison(metrics, sized.design)
            out.setdefault("peak_thrust_N", metrics["peak_thrust_N"])
            return out
        if aircraft == "custom":
            if not aircraft_params:
                return out
            from jobs.kinds import custom_setup  # the custom aircraft the job flew

            out["eq20_4"] = takeoff_comparison(metrics, *custom_setup(aircraft_params))
        else:
            out["eq20_4"] = takeoff_comparison(metrics, plant_preset(aircraft, ground_station))
    return out


def eq20_4_inputs_text(summary: dict[str, Any]) -> str:
    """The values Eq. (20.4) was evaluated with, in words (empty when the run has none)."""
    eq = summary.get("eq20_4") or {}
    parts = [("M", "eq20_4_moving_mass_kg", "kg"), ("L", "eq20_4_travel_m", "m"),
             ("v*", "eq20_4_speed_ms", "m/s"), ("C_D", "eq20_4_drag_coefficient", ""),
             ("c_v", "eq20_4_viscous_friction_kg_s", "kg/s")]
    shown = [f"{sym} = {_num(eq[key]):.3g}" + (f" {unit}" if unit else "")
             for sym, key, unit in parts if key in eq and math.isfinite(_num(eq[key]))]
    return ("Eq. (20.4) evaluated with " + ", ".join(shown) + ".") if shown else ""


#: summary metrics shown under the outcome: key -> (label, unit, scale)
OUTCOME_METRICS = {
    "liftoff_time_s": ("lift-off at", "s", 1.0),
    "liftoff_distance_m": ("lift-off after a ground travel of", "m", 1.0),
    "liftoff_speed_ms": ("lift-off speed", "m/s", 1.0),
    "climb_rate_ms": ("climb rate", "m/s", 1.0),
    "final_altitude_m": ("final height", "m", 1.0),
    "max_tension_N": ("peak tether tension", "N", 1.0),
    "breaking_tension_N": ("tether breaking tension", "N", 1.0),
    "touchdown_x_m": ("touch-down X", "m", 1.0),
    "touchdown_y_m": ("touch-down Y", "m", 1.0),
    "landing_speed_ms": ("horizontal landing speed", "m/s", 1.0),
}


def outcome_rows(summary: dict[str, Any]) -> list[tuple[str, str]]:
    """(label, value with unit) for the metrics the run reports, in a fixed order."""
    out = []
    for key, (label, unit, scale) in OUTCOME_METRICS.items():
        value = _num(summary.get(key))
        if math.isfinite(value):
            out.append((label, f"{value * scale:.4g} {unit}"))
    inv = summary.get("invariants") or {}
    if "energy_balance_rel_error" in inv:
        out.append(("energy balance (relative error; tolerance "
                    f"{_num(inv.get('energy_balance_tolerance')):.2g})",
                    f"{_num(inv['energy_balance_rel_error']):.2g} "
                    + ("passed" if inv.get("passed") else "FAILED")))
    return out


def timeseries_csv_name(kind: str, params: dict[str, Any], run_id: str) -> str:
    wind = params.get("wind", 0)
    return (f"{kind}_{params.get('aircraft', 'aircraft')}_wind{wind:g}ms_seed"
            f"{params.get('seed', 0)}_{run_id[:8]}.csv")


#: at most this many samples per trace in the figures (the CSV keeps every sample)
MAX_PLOT_POINTS = 4000


def thin(ts: pd.DataFrame, max_points: int = MAX_PLOT_POINTS) -> pd.DataFrame:
    """Every k-th row (and the last) so that a long run plots quickly."""
    if len(ts) <= max_points:
        return ts
    step = math.ceil(len(ts) / max_points)
    keep = np.r_[np.arange(0, len(ts), step), len(ts) - 1]
    return ts.iloc[np.unique(keep)]
