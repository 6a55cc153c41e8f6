"""The load benchmark, in small (issue 28, "Load"): ``benchmarks/load.py`` against ``make run``
with 3 users for 5 s over fake flights. It checks the answers, not the speeds (those are the
benchmark's, run on a quiet machine): no 5xx, every accepted job finished with every flight
stored once, and the JSON line carries every figure the benchmark reports."""

from __future__ import annotations

import json
import subprocess
import sys

from .conftest import ROOT


def test_the_load_benchmark_runs_and_reports_every_figure():
    out = subprocess.run([sys.executable, "benchmarks/load.py", "--users", "3", "--duration",
                          "6", "--fake-flights", "--settle", "240"], cwd=ROOT,
                         capture_output=True, text=True, timeout=600)
    lines = [line for line in out.stdout.splitlines() if line.startswith("{")]
    assert lines, out.stdout[-2000:] + out.stderr[-3000:]
    result = json.loads(lines[-1])
    assert result["count_5xx"] == 0, result
    assert result["every_flight_stored_once"] is True, result
    assert result["studies"] >= 1 and result["succeeded"] == result["jobs"], result
    for key in ("rps", "requests", "share_429", "refused_429", "submitted", "other_failures",
                "targets_met", "load1_before", "load1_after"):
        assert key in result, key
    assert result["refused_below_bound"] == 0, result  # a 429 only at the queue bound
    kinds = result["requests_by_kind"]
    assert {"page", "callback sizing", "callback design-space"} <= set(kinds), kinds
    for figures in kinds.values():
        assert {"count", "p50_ms", "p95_ms", "p99_ms"} <= set(figures)
        assert figures["failures"] == 0, kinds
    assert out.returncode == 0, out.stderr[-3000:]
