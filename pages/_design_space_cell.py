"""The clicked cell of the Design space map, as plain Python: where it is, the values the links
carry (rounded to the grid's step), and every output of its design.

The map's hover shows the main outputs only (``figures.sizing.hover_outputs``: the rest made a
100 x 100 map 1 MB of JSON); the clicked design's panel shows all of them (:func:`cell_outputs`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from figures import sizing as sizing_figures
from figures.sizing import grid_decimals
from sizing.sweep import design_frame

from ._design_space_core import AXES, SITE_HEIGHT_M, parse_controls, plot_indices
from ._forms import format_value

__all__ = ["grid_text", "ClickedCell", "clicked_cell", "cell_outputs"]


def grid_text(value: float, step: float | None) -> str:
    """A grid value as shown and carried: rounded to the grid's resolution
    (:func:`grid_decimals`; 15.0101 on a 0.23 step is 15, 4.0707 on a 0.19 step 4.1), or to
    4 significant digits without a grid step."""
    if not step or not math.isfinite(step) or step <= 0:
        return f"{value:.4g}"
    return format_value(round(value, grid_decimals(step)) + 0.0)  # + 0.0: no "-0"


@dataclass
class ClickedCell:
    """A clicked map cell: its axis variables (sizing columns), the cell's centre and size
    (the map's units) and its values as shown and carried, to the grid's resolution."""

    x_name: str
    y_name: str
    x: float
    y: float
    dx: float
    dy: float
    x_text: str
    y_text: str


def clicked_cell(click: dict | None, values: dict[str, object]) -> ClickedCell | None:
    """The cell of a map click (``clickData``) on the grid of these controls, or None (no
    point, or not a number). The drawn grid's step of each axis (a background sweep is drawn
    on at most PLOT_MAX_PER_AXIS points) gives its values' decimals, as the hover shows them;
    while the grid's controls are invalid (the map is the last valid one), 4 significant
    digits."""
    points = (click or {}).get("points") or []
    c = parse_controls(values)
    if not points or c.errors.get("axes"):
        return None
    try:
        x, y = float(points[0]["x"]), float(points[0]["y"])
    except (KeyError, TypeError, ValueError):
        return None
    if not (math.isfinite(x) and math.isfinite(y)):
        return None
    x_name, y_name = AXES[c.axes]
    steps = []
    for name, n_key in ((x_name, "nx"), (y_name, "ny")):
        lo_hi = c.ranges.get(name)
        n = getattr(c, n_key) if not c.errors.get(n_key) else None
        if n and c.background:  # drawn on at most PLOT_MAX_PER_AXIS of its points
            n = len(plot_indices(n))
        steps.append((lo_hi[1] - lo_hi[0]) / (n - 1) if lo_hi and n else None)
    sx, sy = steps
    return ClickedCell(x_name, y_name, x, y, sx or 0.0, sy or 0.0, grid_text(x, sx),
                       grid_text(y, sy))


def cell_outputs(cell: ClickedCell, values: dict[str, object]
                 ) -> list[tuple[str, str, str]] | None:
    """Every output of the clicked cell's design as ``(label, value, unit)``
    (``figures.sizing.design_rows``; the yield at the site too on a map of a power quantity),
    or None while the other inputs are invalid or the design is infeasible (its hover has no
    outputs either). Sized at the cell's own grid values, as its hover read them, not at the
    rounded values the links carry; ``values``: the page's controls and sizing fields."""
    c = parse_controls(values)
    if c.base is None or c.errors.get("form"):
        return None
    frame = design_frame(replace(c.base, **{cell.x_name: cell.x, cell.y_name: cell.y}), c.form)
    if not bool(frame["feasible"].iloc[0]):
        return None
    power = c.power and c.site is not None
    if power:
        from power.maps import annual_energy_map
        from power.site import weibull_site

        site = weibull_site(*c.site, reference_height_m=SITE_HEIGHT_M)
        frame = frame.join(annual_energy_map(frame, site))
    return sizing_figures.design_rows(frame.iloc[0].to_dict(), has_power=power)
