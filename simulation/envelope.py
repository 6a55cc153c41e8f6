"""The landing envelope of a design: landing success and failure modes against turbulence.

A campaign flown over several Dryden intensities (``campaign_tasks(..., w20s_ms=[...])``, the
same seeds at every intensity) gives, per aircraft and intensity W20, the share landed on the
rails with its Wilson 95 % interval and the share of each other outcome; the envelope's edge is
the intensity where the landed share falls below a threshold, interpolated linearly between the
last intensity that meets it and the first that does not.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from vocabulary import OUTCOMES

__all__ = ["OUTCOMES", "envelope_table", "envelope_edges", "wilson_interval"]

#: outcomes of a full cycle in the order a report lists them
#: the confidence of the landed share's interval
CONFIDENCE = 0.95


def wilson_interval(successes: int, n: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The Wilson score interval of a share ``successes / n`` (``scipy.stats.binomtest``);
    ``(nan, nan)`` with no flight. The design studies report the same one."""
    if n <= 0:
        return math.nan, math.nan
    from scipy.stats import binomtest

    ci = binomtest(int(successes), int(n)).proportion_ci(confidence_level=confidence,
                                                         method="wilson")
    return float(ci.low), float(ci.high)


def _effective_w20(flights: pd.DataFrame) -> pd.Series:
    """W20 each flight flew: the stated one, or max(wind, 3 m/s) where it followed the wind."""
    from simulation.turbulence import DEFAULT_W20_FLOOR_MS

    stated = flights["w20_ms"] if "w20_ms" in flights else pd.Series(np.nan, flights.index)
    return stated.astype(float).fillna(np.maximum(flights["wind_ms"].astype(float),
                                                  DEFAULT_W20_FLOOR_MS))


def envelope_table(flights: pd.DataFrame) -> pd.DataFrame:
    """One row per (aircraft, W20): flights, landed share and its Wilson interval, each
    outcome's share, over all the winds flown."""
    frame = flights.assign(w20_ms=_effective_w20(flights))
    rows = []
    for (aircraft, w20), group in frame.groupby(["aircraft", "w20_ms"], sort=True):
        n = len(group)
        counts = group["outcome"].value_counts()
        landed = int(counts.get("landed", 0))
        lo, hi = wilson_interval(landed, n)
        rows.append({"aircraft": aircraft, "w20_ms": float(w20), "flights": n,
                     "landed_share": landed / n, "ci_low": lo, "ci_high": hi,
                     **{f"{o}_share": int(counts.get(o, 0)) / n for o in OUTCOMES[1:]}})
    columns = ["aircraft", "w20_ms", "flights", "landed_share", "ci_low", "ci_high",
               *(f"{o}_share" for o in OUTCOMES[1:])]
    return pd.DataFrame(rows, columns=columns)


def envelope_edges(table: pd.DataFrame, threshold: float = 0.98) -> dict[str, float | None]:
    """Per aircraft, the W20 [m/s] where the landed share falls below ``threshold``.

    Linear between the last intensity that meets it and the next one (that does not); the
    first intensity when already the lowest misses it; None when no intensity flown misses it
    (the edge lies beyond the largest)."""
    edges: dict[str, float | None] = {}
    for aircraft, group in table.groupby("aircraft", sort=False):
        g = group.sort_values("w20_ms")
        w, s = g["w20_ms"].to_numpy(float), g["landed_share"].to_numpy(float)
        below = np.flatnonzero(s < threshold)
        if below.size == 0:
            edges[aircraft] = None
            continue
        k = int(below[0])
        if k == 0:
            edges[aircraft] = float(w[0])
            continue
        # s[k-1] >= threshold > s[k]
        edges[aircraft] = float(w[k - 1] + (s[k - 1] - threshold) / (s[k - 1] - s[k])
                                * (w[k] - w[k - 1]))
    return edges
