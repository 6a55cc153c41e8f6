"""What the Sensitivity page shows, as plain Python: the sizing's Sobol' indices and bands from
its inputs (computed at once: the engine sizes 1e5 designs in a blink), and the Morris screening
of landings as a background job (``sensitivity`` kind).

The uncertain inputs are typed as the command line takes them
(``battery-energy-density=100:250,drag-coefficient=30%``; :func:`sizing.cli_sensitivity.
parse_vary`), so a page's link and ``python -m sizing sensitivity --vary`` say the same.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import pandas as pd

from sizing import SizingInputs
from sizing.sensitivity import (
    DEFAULT_UNCERTAIN,
    DISTRIBUTIONS,
    SENSITIVITY_OUTPUTS,
    Uncertain,
    fig204_bands,
    sensitivity_map,
    sizing_sensitivity,
    table201_bands,
)

from ._forms import (
    DEFAULT_TEXTS,
    FIELDS,
    as_text,
    field_query,
    parse_field,
    parse_number,
)
from ._jobs_ui import JobInputs

__all__ = [
    "SIZING_DEFAULTS", "SCREEN_DEFAULTS", "SAMPLES", "MAP_OUTPUTS", "MAP_GRID",
    "SizingView", "parse_sizing", "compute_sizing", "input_labels", "uncertain_rows",
    "parse_screening", "screening_texts_of_params", "parse_query", "query_of",
    "flight_statement", "morris_frame", "MORRIS_OUTPUT_UNITS", "AIRCRAFT", "vary_text",
    "fmt", "table201_view", "ENERGY_ROWS",
]

#: the Saltelli rows N a user picks from (N (2 D + 2) designs are sized)
SAMPLES = ("1024", "4096", "16384")
#: the map's grid: wing loading 2-25 kg/m2 x wingspan 1-20 m, and its Saltelli rows (point
#: estimates: the map shows which input dominates, not its interval)
MAP_GRID = {"wing_loading_kg_m2": [2.0 + 23.0 * k / 11 for k in range(12)],
            "wingspan_m": [1.0 + 19.0 * k / 9 for k in range(10)]}
MAP_ROWS = 256
#: the outputs a map may show
MAP_OUTPUTS = {k: f"{s} [{u}]" for k, (s, u) in SENSITIVITY_OUTPUTS.items()
               if k != "ground_area_m2"}


def vary_text(uncertain) -> str:
    """The ``--vary`` text of uncertain inputs."""
    from sizing.cli_common import OPTION_OF_INPUT

    return ",".join(f"{OPTION_OF_INPUT[u.name][0][2:]}={u.low:g}:{u.high:g}"
                    + ("" if u.distribution == "uniform" else f":{u.distribution}")
                    for u in uncertain)


SIZING_DEFAULTS = {"vary": vary_text(DEFAULT_UNCERTAIN), "distribution": "uniform",
                   "samples": "4096", "sseed": "0", "map_output": "ground_power_W",
                   "site": ""}
#: Saltelli rows of the annual energy's indices (each design flies the pumping cycle's model:
#: about 1.5 ms a design, so N (D + 2) designs take a few seconds)
ENERGY_ROWS = 256
AIRCRAFT = {"heavy": "heavy preset (Table 20.2, 8 kg/m²)",
            "light": "light preset (Table 20.2, 3.8 kg/m²)",
            "design": "the design of the fields on the left (sized for the simulation)"}
SCREEN_DEFAULTS = {"aircraft": "heavy", "trajectories": "4", "flights": "3", "mseed": "1"}
#: the screening's outputs and their units
MORRIS_OUTPUT_UNITS = {"landed_share": "-", "mean_x_m": "m", "std_x_m": "m", "std_y_m": "m",
                       "mean_speed_ms": "m/s", "mean_sink_ms": "m/s"}


def input_labels() -> dict[str, str]:
    """Sizing input -> 'symbol (unit)' as the page's figures name it."""
    return {n: f"{s.symbol} [{s.unit}]" for n, s in FIELDS.items()}


@dataclass
class SizingView:
    """The sizing part's inputs checked: the design, the uncertain inputs, N and the seed, or
    the messages (input -> message, None where fine)."""

    texts: dict[str, Any]
    errors: dict[str, str | None] = field(default_factory=dict)
    design: SizingInputs | None = None
    uncertain: list[Uncertain] = field(default_factory=list)
    samples: int = 4096
    seed: int = 0
    #: the site of the annual energy's indices (None: not asked)
    site: Any = None

    @property
    def valid(self) -> bool:
        return not any(self.errors.values())


def _int_text(text: str, lo: int, hi: int, what: str) -> tuple[int | None, str | None]:
    try:
        value = parse_number(text)
    except ValueError as err:
        return None, f"{what} {err}"
    if not (value == int(value) and lo <= value <= hi):
        return None, f"{what} = {text} is not allowed: must be a whole number from {lo} to {hi}"
    return int(value), None


def parse_sizing(design_texts: dict[str, object], texts: dict[str, object]) -> SizingView:
    """Check the design's fields and the sensitivity's own inputs."""
    from sizing.cli_common import CliError
    from sizing.cli_sensitivity import parse_vary
    from sizing.inputs import SizingInputError

    t = {k: as_text(texts.get(k, v)) for k, v in SIZING_DEFAULTS.items()}
    view = SizingView(texts=t)
    errors: dict[str, str | None] = {k: None for k in SIZING_DEFAULTS}
    values = {}
    for name in FIELDS:
        value, message = parse_field(name, design_texts.get(name, DEFAULT_TEXTS[name]))
        errors[name] = message
        if message is None:
            values[name] = value
    if t["distribution"] not in DISTRIBUTIONS:
        errors["distribution"] = (f"distribution {t['distribution']!r} is not allowed: one of "
                                  + ", ".join(DISTRIBUTIONS))
    if t["samples"] not in SAMPLES:
        errors["samples"] = f"N = {t['samples']} is not allowed: one of " + ", ".join(SAMPLES)
    view.seed, errors["sseed"] = _int_text(t["sseed"], 0, 2 ** 32 - 1, "seed")
    view.site = None
    if t["site"]:
        from power.errors import PowerInputError
        from power.site import parse_weibull, weibull_site

        try:
            view.site = weibull_site(*parse_weibull(t["site"]))
        except PowerInputError as err:
            errors["site"] = f"site = {t['site']} is not allowed: must be {err.allowed}"
    if t["map_output"] not in MAP_OUTPUTS:
        errors["map_output"] = "map output: one of " + ", ".join(MAP_OUTPUTS)
    if not any(errors[n] for n in FIELDS):
        view.design = SizingInputs(**values)
        if errors["distribution"] is None:
            try:
                view.uncertain = parse_vary(t["vary"] or None, view.design, t["distribution"])
                for u in view.uncertain:
                    u.check()
                if not view.uncertain:
                    errors["vary"] = "name at least one uncertain input"
            except CliError as err:
                errors["vary"] = str(err).removeprefix("--vary ")
            except SizingInputError as err:
                from sizing.cli_sensitivity import _option_of

                errors["vary"] = (f"{_option_of(err.name)}={err.value} is not allowed: must be "
                                  f"{err.allowed}" if err.name in FIELDS else str(err))
    if errors["samples"] is None:
        view.samples = int(t["samples"])
    view.errors = errors
    return view


def uncertain_rows(uncertain) -> pd.DataFrame:
    """The uncertain inputs as the page lists them: input, distribution, range, why."""
    labels = input_labels()
    return pd.DataFrame([{"input": f"{FIELDS[u.name].label} {labels[u.name]}",
                          "distribution": u.distribution, "low": f"{u.low:g}",
                          "high": f"{u.high:g}", "why this range": u.reason or "stated"}
                         for u in uncertain])


def compute_sizing(view: SizingView) -> dict[str, Any]:
    """Every result of the sizing part: the design's indices and bands, Table 20.1 and Fig.
    20.4 with bands, the dominant-input map, and how long each took [s]."""
    times = {}
    start = time.perf_counter()
    res = sizing_sensitivity(view.design, view.uncertain, view.samples, view.seed)
    times["indices"] = time.perf_counter() - start
    draws = min(view.samples, 4096)
    start = time.perf_counter()
    table = table201_bands(view.uncertain, draws, view.seed)
    figure = fig204_bands(view.uncertain, points=24, draws=min(draws, 2048), seed=view.seed)
    times["bands"] = time.perf_counter() - start
    start = time.perf_counter()
    axes = {k: v for k, v in MAP_GRID.items() if k not in {u.name for u in view.uncertain}}
    the_map = None
    if len(axes) == 2:
        the_map = sensitivity_map(view.design, axes, view.texts["map_output"], view.uncertain,
                                  MAP_ROWS, view.seed)
    times["map"] = time.perf_counter() - start
    energy = None
    if view.site is not None:
        from power.sensitivity import energy_sensitivity

        start = time.perf_counter()
        energy = energy_sensitivity(view.site, view.design, view.uncertain, ENERGY_ROWS,
                                    view.seed)
        times["energy"] = time.perf_counter() - start
    return {"result": res, "indices": res.frame(), "table201": table, "fig204": figure,
            "map": the_map, "energy": energy, "times": times}


# ---------------------------------------------------------------------------- the screening


def flight_statement(trajectories: int, factors: int, flights: int) -> str:
    """The flights a screening will take, stated before it runs."""
    points = trajectories * (factors + 1)
    total = points * flights
    return (f"{trajectories} trajectories x ({factors} factors + 1) = {points} points x "
            f"{flights} flights = {total:,} flights (about {max(1, round(total * 0.4 / 60))} "
            "min on one worker at 0.4 s a flight)")


def parse_screening(values: dict[str, object], design_texts: dict[str, object]) -> JobInputs:
    """The screening job's inputs checked: aircraft (or the design), factors, trajectories,
    flights per point, seed; the job layer's own checks on top (``kind_problem``)."""
    from simulation.screening import MORRIS_FACTORS

    texts: dict[str, Any] = {k: as_text(values.get(k, v)) for k, v in SCREEN_DEFAULTS.items()}
    factors = values.get("factors")
    factors = list(MORRIS_FACTORS) if factors is None else [f for f in factors
                                                           if f in MORRIS_FACTORS]
    texts["factors"] = factors
    errors: dict[str, str | None] = {k: None for k in [*SCREEN_DEFAULTS, "factors"]}
    params: dict[str, Any] = {"factors": factors}
    if texts["aircraft"] not in AIRCRAFT:
        errors["aircraft"] = "aircraft: heavy, light or the design"
    elif texts["aircraft"] == "design":
        from ._forms import design_job_params

        design, bad = design_job_params({k: design_texts.get(k, DEFAULT_TEXTS[k])
                                         for k in FIELDS})
        if bad:
            errors["aircraft"] = "the design's fields on the left are not valid: " + "; ".join(
                bad.values())
        params["design"] = design
    else:
        params["aircraft"] = texts["aircraft"]
    if len(factors) < 2:
        errors["factors"] = "choose at least two factors"
    params["trajectories"], errors["trajectories"] = _int_text(
        texts["trajectories"], 2, 100, "trajectories r")
    params["flights"], errors["flights"] = _int_text(texts["flights"], 1, 50,
                                                     "flights per point")
    params["seed"], errors["mseed"] = _int_text(texts["mseed"], 0, 2 ** 32 - 1, "seed")
    inputs = JobInputs(texts=texts, errors=errors, kind="sensitivity", params=params)
    if inputs.valid:
        from ._jobs_ui import kind_problem

        bad_field, message = kind_problem("sensitivity", params)
        if bad_field is not None:
            key = {"seed": "mseed", "design": "aircraft", "ranges": "factors"}.get(bad_field,
                                                                                  bad_field)
            errors[key if key in errors else "flights"] = message
    return inputs


def screening_texts_of_params(kind: str, params: dict[str, Any]) -> dict[str, Any]:
    """The inputs that reproduce a screening's parameters (reopening it)."""
    texts: dict[str, Any] = dict(SCREEN_DEFAULTS)
    texts["aircraft"] = "design" if params.get("design") else str(params.get("aircraft",
                                                                              "heavy"))
    for key, name in (("trajectories", "trajectories"), ("flights", "flights"),
                      ("seed", "mseed")):
        if isinstance(params.get(key), int):
            texts[name] = str(params[key])
    from simulation.screening import MORRIS_FACTORS

    texts["factors"] = list(params.get("factors") or MORRIS_FACTORS)
    return texts


def morris_frame(summary: dict[str, Any]) -> pd.DataFrame | None:
    """A finished screening's Morris table (None while it has none)."""
    rows = (summary or {}).get("morris")
    if not rows:
        return None
    frame = pd.DataFrame(rows)
    return frame.astype({c: float for c in ("mu", "mu_star", "sigma", "mu_star_conf")})


# ---------------------------------------------------------------------------- the link


def parse_query(query: dict[str, str]) -> tuple[dict[str, str], dict[str, Any], str | None,
                                                list[str]]:
    """``(design texts, page texts, run id, notes)`` of a link."""
    design = dict(DEFAULT_TEXTS)
    design.update({k: str(v) for k, v in query.items() if k in FIELDS})
    texts: dict[str, Any] = {k: str(query.get(k, v)) for k, v in
                             {**SIZING_DEFAULTS, **SCREEN_DEFAULTS}.items()}
    texts["factors"] = (str(query["factors"]).split(",") if "factors" in query else None)
    known = set(FIELDS) | set(SIZING_DEFAULTS) | set(SCREEN_DEFAULTS) | {"factors", "run"}
    unknown = sorted(set(query) - known)
    notes = ["Ignored unknown parameters in the link: " + ", ".join(unknown)] if unknown else []
    return design, texts, query.get("run") or None, notes


def query_of(design_texts: dict[str, object], texts: dict[str, Any], run_id: str | None
             ) -> dict[str, str]:
    """The link's parameters: what differs from the defaults, then the run id."""
    out = dict(field_query({k: as_text(v) for k, v in design_texts.items()}))
    for k, v in {**SIZING_DEFAULTS, **SCREEN_DEFAULTS}.items():
        if as_text(texts.get(k, v)) != v:
            out[k] = as_text(texts.get(k, v))
    from simulation.screening import MORRIS_FACTORS

    factors = texts.get("factors")
    if factors is not None and list(factors) != list(MORRIS_FACTORS):
        out["factors"] = ",".join(factors)
    if run_id:
        out["run"] = run_id
    return out


def fmt(value: float | None, digits: int = 3) -> str:
    """A figure to ``digits`` significant digits, written out (29,080, 15.7, 0.0123), never
    with an exponent."""
    if value is None or not math.isfinite(value):
        return "–"
    if value == 0:
        return "0"
    decimals = max(0, digits - 1 - int(math.floor(math.log10(abs(value)))))
    return f"{round(value, decimals):,.{decimals}f}"


def table201_view(frame: pd.DataFrame) -> pd.DataFrame:
    """Table 20.1 with bands as the page shows it: the chapter's quantities and units (kW)."""
    from sizing.compare import QUANTITY_UNITS

    rows = []
    for r in frame.itertuples(index=False):
        label, unit, scale = QUANTITY_UNITS[r.quantity]
        inside = r.chapter_inside_band

        def shown(v, scale=scale):
            return "–" if v is None or (isinstance(v, float) and math.isnan(v)) \
                else fmt(v * scale, 4)

        rows.append({"aircraft": r.aircraft, "quantity": f"{label} [{unit}]",
                     "chapter": shown(r.chapter), "ours": shown(r.ours), "5 %": shown(r.p5),
                     "50 %": shown(r.p50), "95 %": shown(r.p95),
                     "chapter inside the band": "–" if inside is None else
                     ("yes" if inside else "no")})
    return pd.DataFrame(rows)
