"""'Download as a JSBSim aircraft' on the Simulate and Sizing pages: the zip of the folder that
``python -m simulation export`` writes (:mod:`simulation.export_jsbsim`), for the aircraft of
the page's form. Plain Python (the pages' callbacks are one line each); tests call it."""

from __future__ import annotations

from typing import Any

import dash_bootstrap_components as dbc
from dash import dcc, html

__all__ = ["BUTTON_TEXT", "controls", "export_of_params", "simulate_download",
           "sizing_download"]

BUTTON_TEXT = "Download as a JSBSim aircraft"
#: beside the button before it is pressed
HINT = ("A zip of a JSBSim aircraft folder (mass, inertias, aerodynamics, propellers, the "
        "slide's cradle); its README says what is and is not modelled: the tether, the slide "
        "and the ground station are not JSBSim's.")


def controls(prefix: str) -> html.Div:
    """The button, its note and the download of a page with the id prefix ``prefix``."""
    return html.Div([
        dbc.Button(BUTTON_TEXT, id=f"{prefix}-jsbsim-button", color="outline-primary",
                   size="sm"),
        html.Div(HINT, id=f"{prefix}-jsbsim-note", className="small text-muted mt-1"),
        dcc.Download(id=f"{prefix}-jsbsim-download"),
    ], className="mt-2", id=f"{prefix}-jsbsim")


def _payload(model) -> dict:
    from simulation.export_jsbsim import zip_bytes

    return dcc.send_bytes(zip_bytes(model), f"{model.name}.zip")


def _sized_export(design: dict[str, float]):
    """The export of a sized design given by the job API's design parameters (raises the
    studies' ``DesignParamError`` naming the field when it cannot be sized or flown)."""
    from simulation.export_jsbsim import design_export
    from studies.design_flight import sized_plant

    return design_export(sized_plant(design)[1])


def export_of_params(params: dict[str, Any]):
    """The export of the Simulate form's aircraft (its valid job parameters): a preset on its
    ground station, a custom aircraft built from its custom plant, or a sized design."""
    from simulation import export_jsbsim as ex

    aircraft = params["aircraft"]
    if aircraft == "design":
        return _sized_export(params["design"])
    if aircraft == "custom":
        from simulation.plant.presets import custom_plant

        custom = dict(params["aircraft_params"])
        base = custom.pop("base")
        plant, airframe = custom_plant(base, **custom)
        ac = plant.aircraft
        return ex.plant_export(
            plant, airframe, "awe_ltol_custom",
            f"a custom aircraft from the {base} preset ({ac.mass_kg:g} kg, "
            f"{airframe.span_m:g} m span)",
            (f"the {base} preset of Table 20.2 varied: mass {ac.mass_kg:g} kg, span "
             f"{airframe.span_m:g} m, peak propeller power {ac.propeller_power_W:g} W, peak "
             f"thrust {ac.peak_thrust_N:g} N (simulation/plant/presets.py, custom_aircraft)",
             f"inertias: {ac.inertia_source}"))
    return ex.preset_export(aircraft, params.get("ground_station", "table-20.2"))


def _done(model) -> tuple[dict, str]:
    return _payload(model), (f"Downloaded {model.name}.zip: {model.title}. Unzip it into "
                             "JSBSim's aircraft folder; its README.md says how to fly it.")


def simulate_download(values: dict[str, object]) -> tuple[dict | None, str]:
    """The Simulate page's button: ``(download or None, the note beside the button)``. Only
    the aircraft's inputs count (preset, ground station, custom values, design); the flight's
    (wind, time, controller, ...) do not make an aircraft."""
    from studies.design_flight import DesignParamError

    from ._simulate_core import CUSTOM_INPUTS, DESIGN_INPUTS, parse_inputs

    keys = ("aircraft", "ground_station", *CUSTOM_INPUTS, *DESIGN_INPUTS)
    inputs = parse_inputs({k: values[k] for k in keys if k in values})
    if not inputs.valid:
        first = next(m for m in inputs.errors.values() if m)
        return None, f"Fix the marked aircraft inputs to download it as a JSBSim aircraft: {first}"
    try:
        return _done(export_of_params(inputs.params))
    except DesignParamError as err:
        return None, f"This design cannot be exported: {err}"


def sizing_download(texts: dict[str, object]) -> tuple[dict | None, str]:
    """The Sizing page's button for the design of its fields: ``(download or None, note)``."""
    from studies.design_flight import DesignParamError

    from ._forms import design_job_params
    from ._sizing_core import sizing_view

    view = sizing_view(texts)
    if not view.valid:
        return None, "Fix the marked inputs to download this design as a JSBSim aircraft."
    if not view.feasible:
        return None, "An infeasible design cannot be exported (it has no added mass that closes)."
    design, bad = design_job_params(texts)
    if bad:
        return None, f"This design cannot be exported: {next(iter(bad.values()))}"
    try:
        return _done(_sized_export(design))
    except DesignParamError as err:
        return None, f"This design cannot be exported: {err}"
