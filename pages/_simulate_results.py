"""What the Simulate page shows of a finished run, as plain Python: the way points and the
cycle's geometry the figures draw, the comparison tables (Eq. 20.4, the chapter, a sized
design's own equations), the outcome's metrics in words, and the samples plotted. The form's
side (fields, parsing, links) is :mod:`pages._simulate_core`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from ._forms import launch_limits
from ._simulate_core import AIRCRAFT, BASES, _num

__all__ = [
    "waypoints_of", "waypoints_in_view", "comparison_frame", "SIZED_PLANT_ROWS",
    "sized_plant_rows", "design_comparison_frame", "TAKEOFF_WINDOW_S", "liftoff_time",
    "takeoff_summary", "eq20_4_inputs_text", "OUTCOME_METRICS", "landing_metrics",
    "onboard_power_note", "outcome_groups", "outcome_rows", "figure_text", "RESOLUTION",
    "turbulence_text", "launch_refused_text", "events_of",
    "where_flight_ended", "cycle_geometry", "timeseries_csv_name", "MAX_PLOT_POINTS", "thin",
]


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
               ("hold_release_tension_N", "winch hold released above", "kN", 1e-3),
               ("flight_tension_ref_N", "winch tension in flight (within the slide's hold)",
                "N", 1.0),
               ("catch_slide_slows_from_N", "catch: the slide slows above", "N", 1.0)],
    "pattern": [("pattern_altitude_m", "pattern altitude", "m", 1.0),
                ("glide_angle_deg", "glide angle", "deg", 1.0),
                ("final_distance_m", "final", "m", 1.0),
                ("length_scale", "landing length scale (vs heavy preset)", "–", 1.0),
                ("launch_gust_limit_ms", "launch gust limit (wind record's sigma)", "m/s",
                 1.0),
                ("far_corner_m", "circuit's far corner from the winch", "m", 1.0),
                ("far_corner_tether_drag_N", "tether drag there", "N", 1.0),
                ("thrust_left_N", "thrust left after own drag and winch pull", "N", 1.0),
                ("circuit_height_loss_m", "height the shortfall costs on the base leg", "m",
                 1.0),
                ("circuit_height_loss_limit_m", "... allowed (circuit_height_loss_altitudes)", "m",
                 1.0),
                ("airspeed_wind_limit_ms", "wind limit: max_wind_fraction of the airspeed", "m/s",
                 1.0),
                ("circuit_wind_limit_ms", "wind limit: the far corner's thrust in gusts", "m/s",
                 1.0),
                ("max_wind_ms", "strongest mean wind flown", "m/s", 1.0)],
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
    p_ob = _num(row.get("onboard_power_W"))
    for key, label in (("circuit_peak_onboard_power_W", "Peak on-board power of the full cycle"),
                       ("circuit_mean_onboard_power_W", "Mean on-board power of the full cycle")):
        value = _num(summary.get(key))
        if math.isfinite(value):
            rows.append((f"{label} against P_ob, Eq. (20.7)", "kW", p_ob / 1e3, value / 1e3,
                         value / p_ob if p_ob > 0 else nan))
    return pd.DataFrame(rows, columns=["quantity", "unit", "design", "simulated", "ratio"])


def onboard_power_note(summary: dict[str, Any]) -> str:
    """What a design's full cycle says of its sizing's P_ob: '' unless the circuit needed more
    than Eq. (20.7) gives."""
    p_ob = _num((summary.get("design") or {}).get("onboard_power_W"))
    peak = _num(summary.get("circuit_peak_onboard_power_W"))
    if not (p_ob > 0 and math.isfinite(peak) and peak > p_ob):
        return ""
    mean = _num(summary.get("circuit_mean_onboard_power_W"))
    return (f"The circuit needed a peak on-board power of {peak / 1e3:.3g} kW (mean "
            f"{mean / 1e3:.3g} kW), {peak / p_ob:.2g} times the sizing's P_ob of "
            f"{p_ob / 1e3:.3g} kW (Eq. 20.7, the steady climb at v_c): motors and batteries "
            "sized by Eq. 20.7 alone are too small for this flight.")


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
            out["eq20_4"] = takeoff_comparison(metrics, *_custom_plant(aircraft_params))
        else:
            out["eq20_4"] = takeoff_comparison(metrics, plant_preset(aircraft, ground_station))
    return out


def _custom_plant(aircraft_params: dict[str, Any]):
    """``(PlantParams, Airframe)`` of the custom aircraft a run flew (its stored, complete
    ``aircraft_params``), as the job built it."""
    from simulation.plant.presets import custom_plant

    return custom_plant(aircraft_params["base"], **{k: v for k, v in aircraft_params.items()
                                                    if k != "base"})


def eq20_4_inputs_text(summary: dict[str, Any]) -> str:
    """The values Eq. (20.4) was evaluated with, in words (empty when the run has none)."""
    eq = summary.get("eq20_4") or {}
    parts = [("M", "eq20_4_moving_mass_kg", "kg"), ("L", "eq20_4_travel_m", "m"),
             ("v*", "eq20_4_speed_ms", "m/s"), ("C_D", "eq20_4_drag_coefficient", ""),
             ("c_v", "eq20_4_viscous_friction_kg_s", "kg/s")]
    shown = [f"{sym} = {_num(eq[key]):.3g}" + (f" {unit}" if unit else "")
             for sym, key, unit in parts if key in eq and math.isfinite(_num(eq[key]))]
    return ("Eq. (20.4) evaluated with " + ", ".join(shown) + ".") if shown else ""


#: summary metrics shown under the outcome, by group: key -> (label, unit, scale); a count
#: has no unit. What a run reports beyond these is shown too, under "other"
OUTCOME_METRICS = {
    "take-off": {
        "liftoff_time_s": ("lift-off at", "s", 1.0),
        "liftoff_distance_m": ("ground travel to lift-off", "m", 1.0),
        "liftoff_speed_ms": ("lift-off speed", "m/s", 1.0),
        "takeoff_retries": ("take-off retries (aborted runs)", "", 1.0),
        "slide_travel_m": ("slide travel (acceleration and braking)", "m", 1.0),
        "peak_slide_power_accelerating_W": ("peak slide-motor power, accelerating", "kW", 1e-3),
        "peak_slide_power_W": ("peak slide-motor power", "kW", 1e-3),
        "peak_slide_torque_Nm": ("peak slide-motor torque", "N m", 1.0),
        "peak_winch_power_W": ("peak winch power (a transient, marked and explained in the "
                               "take-off figure; not P_g)", "kW", 1e-3),
        "peak_onboard_power_W": ("peak on-board power", "kW", 1e-3),
        "peak_thrust_N": ("peak thrust", "N", 1.0),
        "climb_rate_ms": ("climb rate", "m/s", 1.0),
        "final_altitude_m": ("height at the end", "m", 1.0),
        "final_airspeed_ms": ("airspeed at the end", "m/s", 1.0),
        "final_onboard_power_W": ("on-board power at the end", "kW", 1e-3),
        "max_lateral_deviation_m": ("largest lateral deviation", "m", 1.0),
    },
    "flight": {
        "flight_time_s": ("flight time", "s", 1.0),
        "turn_radius_m": ("turn radius of the circuit", "m", 1.0),
        "max_tether_paid_out_m": ("longest tether paid out", "m", 1.0),
        "peak_tension_N": ("peak tether tension", "N", 1.0),
        "max_tension_N": ("peak tether tension", "N", 1.0),
        "mean_tension_flight_N": ("mean tether tension in flight", "N", 1.0),
        "mean_tension_after_liftoff_N": ("mean tether tension after lift-off", "N", 1.0),
        "breaking_tension_N": ("tether breaking tension", "N", 1.0),
        "go_arounds": ("go-arounds", "", 1.0),
        "circuit_peak_onboard_power_W": ("peak on-board power in flight", "kW", 1e-3),
        "circuit_mean_onboard_power_W": ("mean on-board power in flight", "kW", 1e-3),
    },
    "landing": {
        "touchdown_x_m": ("touch-down X", "m", 1.0),
        "touchdown_y_m": ("touch-down Y", "m", 1.0),
        "landing_speed_ms": ("horizontal landing speed", "m/s", 1.0),
        "sink_rate_ms": ("sink rate at touch-down", "m/s", 1.0),
        "relative_speed_ms": ("speed relative to the slide at engagement", "m/s", 1.0),
        "catch_gap_m": ("catch gap (aircraft − cradle X at touch-down)", "m", 1.0),
        "slide_braking_m": ("slide travel while braking the aircraft", "m", 1.0),
        "slide_stop_x_m": ("slide at rest at X", "m", 1.0),
    },
}
#: summary entries that are no metric (tables, settings, comparisons shown elsewhere)
_NOT_METRICS = {"outcome", "invariants", "events", "settings", "eq20_4", "design",
                "sized_plant", "design_comparison"}
_SUFFIX_UNITS = (("_ms", "m/s"), ("_Nm", "N m"), ("_m", "m"), ("_s", "s"), ("_N", "N"),
                 ("_W", "W"), ("_J", "J"), ("_kg", "kg"))


def _event_of(events: list[dict[str, Any]] | None, kind: str) -> dict[str, Any] | None:
    found = [e for e in events or [] if e.get("kind") == kind]
    return found[-1] if found else None


def landing_metrics(summary: dict[str, Any], events: list[dict[str, Any]] | None,
                    ts: pd.DataFrame | None = None) -> dict[str, float]:
    """What the run's events add to its metrics: the speed relative to the slide at the
    engagement (aircraft minus slide along X) and the slide's travel while it brakes the
    aircraft (from its X at the touch-down to its stop)."""
    out: dict[str, float] = {}
    down = _event_of(events, "touchdown")
    if down is None:
        return out
    rel = _num(down.get("landing_speed_ms")) - _num(down.get("slide_speed_at_touchdown_ms"))
    if math.isfinite(rel):
        out["relative_speed_ms"] = rel
    stop = _num(summary.get("slide_stop_x_m"))
    if ts is not None and "slide_x_m" in ts and len(ts) and math.isfinite(stop):
        times = np.asarray(ts.index if ts.index.name == "t_s" else ts["t_s"], dtype=float)
        at = np.flatnonzero(times >= _num(down.get("t_s")))
        if at.size:
            out["slide_braking_m"] = stop - float(ts["slide_x_m"].iloc[at[0]])
    return out


#: the finest difference a metric's figure means, per unit shown: a millimetre, a millimetre
#: per second, a millisecond, a watt, ... (the simulation's own rounding is far finer: a
#: lateral deviation of 1e-11 m is no deviation)
RESOLUTION = {"m": 1e-3, "m/s": 1e-3, "s": 1e-3, "kW": 1e-3, "W": 1.0, "N": 1e-2,
              "N m": 1e-3, "J": 1.0, "kg": 1e-3}


def figure_text(value: float, unit: str = "", resolution: float | None = None) -> str:
    """A figure as it means: at most 4 significant digits, none finer than ``resolution``
    (RESOLUTION of the unit by default), whole numbers from 10,000 up (with separators);
    anything below half the resolution is ``0`` (``8.004e-12 m`` is ``0 m``)."""
    res = RESOLUTION.get(unit) if resolution is None else resolution
    if res:
        value = round(value, math.ceil(-math.log10(res) - 1e-9))
    value += 0.0  # no "-0"
    text = f"{value:,.0f}" if abs(value) >= 1e4 else f"{value:.4g}"
    return text + (f" {unit}" if unit else "")


def _value_text(value: float, unit: str, scale: float) -> str:
    if not unit and float(value).is_integer():
        return f"{int(value)}"
    return figure_text(value * scale, unit)


def outcome_groups(summary: dict[str, Any], events: list[dict[str, Any]] | None = None,
                   ts: pd.DataFrame | None = None) -> dict[str, list[tuple[str, str]]]:
    """Every metric the run reports, by group (take-off, flight, landing, other, checks):
    (label, value with unit); peak tension once, whichever name the run gives it."""
    values = {**summary, **landing_metrics(summary, events, ts)}
    out: dict[str, list[tuple[str, str]]] = {}
    seen: set[str] = set()
    # without a touch-down (a take-off, a flight that did not land) there is no landing: what
    # the landing group would show (the slide's rest after the launch) is the take-off's
    landed = math.isfinite(_num(values.get("touchdown_x_m")))
    for group, metrics in OUTCOME_METRICS.items():
        for key, (label, unit, scale) in metrics.items():
            value = _num(values.get(key))
            if math.isfinite(value) and label not in seen:
                shown = group if landed or group != "landing" else "take-off"
                out.setdefault(shown, []).append((label, _value_text(value, unit, scale)))
                seen.add(label)
    known = {k for metrics in OUTCOME_METRICS.values() for k in metrics} | _NOT_METRICS
    for key in sorted(set(summary) - known):
        value = summary[key]
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(
                value):
            continue
        suffix, unit = next(((f, u) for f, u in _SUFFIX_UNITS if key.endswith(f)), ("", ""))
        out.setdefault("other", []).append((key.removesuffix(suffix).replace("_", " "),
                                            _value_text(float(value), unit, 1.0)))
    inv = summary.get("invariants") or {}
    if "energy_balance_rel_error" in inv:
        out.setdefault("checks", []).append((
            "energy balance (relative error; tolerance "
            f"{_num(inv.get('energy_balance_tolerance')):.2g})",
            f"{_num(inv['energy_balance_rel_error']):.2g} "
            + ("passed" if inv.get("passed") else "FAILED")))
    return out


def outcome_rows(summary: dict[str, Any], events: list[dict[str, Any]] | None = None,
                 ts: pd.DataFrame | None = None) -> list[tuple[str, str]]:
    """(label, value with unit) for every metric the run reports, in a fixed order."""
    return [row for rows in outcome_groups(summary, events, ts).values() for row in rows]


def turbulence_text(params: dict[str, Any]) -> str:
    """A full cycle's turbulence in words (``simulation.turbulence.Turbulence.label``): a run
    stored before the choice flew the chapter's uniform model; Dryden's automatic W20 with
    the value this wind gives."""
    from simulation.turbulence import Turbulence

    w20 = params.get("turbulence")
    w20 = (w20[0] if w20 else None) if isinstance(w20, list) else w20
    try:
        turb = Turbulence(str(params.get("disturbance", "uniform")),
                          float(params.get("gust_period", 2.0)),
                          float(params.get("gust_amplitude", 0.3)), w20)
    except (TypeError, ValueError):
        return ""
    text = turb.label().replace("+/-", "±")
    if turb.model == "dryden" and turb.w20_ms is None:
        text += f" = {turb.w20_at(_num(params.get('wind', 0.0))):.3g} m/s"
    return text


def launch_refused_text(events: list[dict[str, Any]] | None) -> str:
    """A refused launch in words, with the gust sigma the ground station measured and the
    limit it was above (the flight's ``launch_refused`` event); empty when it launched."""
    refused = _event_of(events, "launch_refused")
    if refused is None:
        return ""
    sigma, limit = _num(refused.get("gust_sigma_ms")), _num(refused.get("limit_ms"))
    record = launch_limits()[2]
    return (f"Launch refused: the ground station's {record:g}-s wind record before the take-off "
            f"had a gust sigma of {sigma:.2f} m/s, above the launch gust limit of {limit:.3g} m/s, "
            "so the aircraft stayed on the rails (nothing flew; set a higher limit, or 0 to "
            "always launch).")


def events_of(frame: pd.DataFrame | None) -> list[dict[str, Any]]:
    """A run's stored events table (``t_s``, ``kind`` and one column per value) as the
    result's events (``Event.as_dict()``: each with its own values only)."""
    if frame is None or not len(frame) or "kind" not in frame:
        return []
    return [{k: v for k, v in row.items() if not (isinstance(v, float) and math.isnan(v))}
            for row in frame.to_dict("records")]


def _rails_distance(x: float, y: float, rails_m: tuple[float, float]) -> float:
    """Horizontal distance [m] from (x, y) to the rails' footprint (0 above it)."""
    half_l, half_w = rails_m[0] / 2, rails_m[1] / 2
    return math.hypot(max(abs(x) - half_l, 0.0), max(abs(y) - half_w, 0.0))


def where_flight_ended(ts: pd.DataFrame, summary: dict[str, Any],
                       rails_m: tuple[float, float]) -> str:
    """Where a full cycle that did not land was when it ended: the phase (the last one before
    'done'), the time simulated, the distance to the rails and the height."""
    if not len(ts) or not {"pX_m", "pY_m", "altitude_m"} <= set(ts):
        return ""
    times = np.asarray(ts.index if ts.index.name == "t_s" else ts["t_s"], dtype=float)
    phases = (summary.get("settings") or {}).get("phases") or []
    phase = next((str(p[1]) for p in reversed(phases)
                  if isinstance(p, list | tuple) and len(p) >= 3 and p[2] == "done"), None)
    if phase is None and "phase" in ts:
        phase = str(ts["phase"].iloc[-1])
    last = ts.iloc[-1]
    x, y, h = float(last["pX_m"]), float(last["pY_m"]), float(last["altitude_m"])
    phase = (phase or "flight").replace("_", " ")
    return (f"It ended in the {phase} phase after {times[-1]:.1f} s simulated, "
            f"{_rails_distance(x, y, rails_m):.0f} m from the rails (at X = {x:.0f} m, "
            f"Y = {y:.0f} m) and {h:.1f} m high.")


def cycle_geometry(params: dict[str, Any], summary: dict[str, Any]) -> dict[str, Any]:
    """What the landing figures draw of the cycle: the aim point (X, Y, Z; Z down) [m], the
    glide angle [rad], the pattern altitude [m], the final's length [m], the largest sink rate
    at touch-down [m/s] and the winch's tension set-points [N] (10 % of the weight in flight,
    ``approach_tension_fraction`` of it in the approach): a sized design's from its sized
    plant, else ``simulation.cycle.CycleSettings``'s."""
    from simulation.cycle import CycleSettings

    cycle = CycleSettings()
    settings = summary.get("settings") or {}
    pattern = (summary.get("sized_plant") or {}).get("pattern") or {}
    aim = settings.get("aim_m")
    try:
        aim = [float(v) for v in aim][:3] if aim is not None else None
    except (TypeError, ValueError):
        aim = None
    if not aim or len(aim) != 3:
        aim = [cycle.station.catch_x_m - cycle.glide.aim_lead_m, 0.0, 0.0]
    glide = math.radians(_num(pattern["glide_angle_deg"])) if "glide_angle_deg" in pattern \
        else _num(settings.get("glide_angle_rad", cycle.glide.glide_angle_rad))
    flare = settings.get("flare_m_rad")  # runs stored before the flare: a straight line
    try:
        flare = (float(flare[0]), float(flare[1])) if flare is not None else None
    except (TypeError, ValueError, IndexError):
        flare = None
    altitude = _num(pattern.get("pattern_altitude_m", cycle.circuit.pattern_altitude_m))
    waypoints = settings.get("waypoints")
    if waypoints:
        try:
            altitude = -float(np.asarray(waypoints, dtype=float)[-1, 2])
        except (TypeError, ValueError, IndexError):
            pass
    weight = _aircraft_mass(params, summary) * 9.81
    setpoints = {}
    if math.isfinite(weight):
        setpoints = {"flight set-point (10 % of the weight)": 0.1 * weight,
                     f"approach set-point ({100 * cycle.approach.tension_fraction:g} % of the "
                     "weight)": cycle.approach.tension_fraction * weight}
    return {"aim_m": aim, "glide_angle_rad": glide, "flare": flare,
            "pattern_altitude_m": altitude,
            "final_distance_m": _num(pattern.get("final_distance_m", cycle.final.distance_m)),
            "max_sink_rate_ms": cycle.max_sink_rate_ms, "tension_setpoints_N": setpoints}


def _aircraft_mass(params: dict[str, Any], summary: dict[str, Any]) -> float:
    """The flown aircraft's mass [kg]: the custom value, the sized design's, the preset's."""
    custom = params.get("aircraft_params")
    if params.get("aircraft") == "custom" and isinstance(custom, dict):
        return _num(custom.get("mass_kg"))
    sized = ((summary.get("sized_plant") or {}).get("aircraft") or {}).get("mass_kg")
    if params.get("aircraft") == "design":
        return _num(sized)
    if params.get("aircraft") in BASES:
        from simulation.plant.presets import plant_preset

        return plant_preset(str(params["aircraft"])).aircraft.mass_kg
    return math.nan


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
