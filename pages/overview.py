"""Overview page: what the system is, its three phases, and where to go next."""

from __future__ import annotations

import dash
import dash_bootstrap_components as dbc
from dash import dcc, html

dash.register_page(__name__, path="/", name="Overview", order=0,
                   title="Overview · AWE take-off",
                   description="Linear take-off and landing of a rigid AWE aircraft")

PHASES = [
    ("Take-off", "The aircraft sits on the slide. The slide motor M2 accelerates the slide along "
     "the rails to the take-off speed v* (Eq. 20.3) and brakes it to rest within the rails; the "
     "aircraft lifts off when its lift equals its weight, starts its propeller and climbs. The "
     "winch M1 pays out tether so that it stays slack but not loose."),
    ("Low-tension flight", "The aircraft flies a roughly rectangular pattern without generating "
     "power; the winch keeps the tether tension low but never zero, so the tether neither sags "
     "much nor tangles."),
    ("Landing", "The winch reels in to guide the aircraft back to the rails, aligned with them. "
     "Close to the station the winch stops and the slide accelerates, reeling in the rest of "
     "the tether and engaging the aircraft again; the slide then brakes with the aircraft held "
     "on it by the tether."),
]


def _page_card(title, href, text):
    return dbc.Card(dbc.CardBody([
        html.H5(dcc.Link(title, href=href)),
        html.P(text, className="small mb-0"),
    ]), class_name="h-100")


def layout(**_query):
    return dbc.Container([
        html.H2("Linear take-off and landing of a rigid AWE aircraft"),
        html.P(
            "A ground station holds a winch (motor M1) storing the tether and a linear motion "
            "system: a slide on rails, pulled forward and back by two auxiliary lines on a "
            "slide drum (motor M2). The tether runs from the winch over pulleys to the slide and "
            "on to a rigid aircraft with an on-board electric propeller. This tool sizes the "
            "take-off analytically (Sect. 20.3 of the chapter), maps its design space, and "
            "simulates take-offs and landing campaigns in the background (Sects. 20.4, 20.5).",
            className="lead-sm"),
        html.Img(src=dash.get_asset_url("system_sketch.svg"), id="system-sketch",
                 alt="Sketch: ground station with winch and slide drum, slide on rails, "
                     "tether, aircraft; the three phases", className="sketch mb-3"),
        html.H4("Three phases"),
        dbc.Row([dbc.Col(dbc.Card(dbc.CardBody([
            html.H6(f"{i}. {name}", className="fw-semibold"), html.P(text, className="small mb-0"),
        ]), class_name="h-100"), md=4) for i, (name, text) in enumerate(PHASES, start=1)],
            class_name="g-2 mb-3"),
        html.H4("Pages"),
        dbc.Row([
            dbc.Col(_page_card(
                "Sizing", "/sizing",
                "One design through Eqs. (20.1)-(20.8): every input editable, presets for the "
                "chapter's three Table 20.1 aircraft and the two Table 20.2 aircraft, results "
                "live, Table 20.1 reproduced beside the chapter's values."), md=6),
            dbc.Col(_page_card(
                "Design space", "/design-space",
                "Maps over wing loading, wingspan and rail length of ground power, on-board "
                "power, added mass, ground area and take-off speed, with the infeasible region "
                "masked; budgets with their boundaries and the solved curve (the largest "
                "design they allow); Fig. 20.4 for any wingspans; the sweep as CSV."), md=6),
        ], class_name="g-2 mb-3"),
        dbc.Row([
            dbc.Col(_page_card(
                "Simulate", "/simulate",
                "One take-off and climb-out, or one full cycle (take-off, pattern, landing "
                "on the rails), of a Table 20.2 aircraft, a custom one or a sized design, in "
                "the background: the 3-D path, the time series, tension and tether length, "
                "Eq. (20.4) beside the simulation; CSV."), md=4),
            dbc.Col(_page_card(
                "Landing campaign", "/campaign",
                "Monte Carlo landings per aircraft and wind, summarised as Table 20.3 beside "
                "the chapter's values, with the touch-down points of Fig. 20.11; CSV."), md=4),
            dbc.Col(_page_card(
                "Design study", "/study",
                "A grid of sized designs simulated: take-off against Eqs. 20.3-20.7, landing "
                "campaigns with a sequential test, the region that lands reliably within the "
                "budgets and the recommended design; CSV."), md=4),
        ], class_name="g-2 mb-3"),
        dbc.Row([
            dbc.Col(_page_card(
                "Sensitivity", "/sensitivity",
                "How sure a result is: Sobol' indices of P_g, P_ob, dm and v* over the "
                "uncertain inputs (battery and motor densities, C_D,eq, c_v, propeller "
                "efficiency), Table 20.1 and Fig. 20.4 with their bands, and a Morris "
                "screening of which plant parameter makes landings fail; CSV."), md=4),
            dbc.Col(_page_card(
                "Runs", "/runs",
                "Every past simulation, campaign, sweep and study: reopen it in its page, "
                "download it, or compare two campaigns side by side."), md=4),
        ], class_name="g-2 mb-3"),
    ], fluid=True, class_name="py-3")
