"""``python -m simulation takeoff``: output formats and one-line errors with exit status 2."""

from __future__ import annotations

import json
import subprocess
import sys

import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from simulation.__main__ import main

REQUIRED = ("liftoff_distance_m", "liftoff_speed_ms", "slide_travel_m", "peak_slide_power_W",
            "peak_onboard_power_W", "peak_winch_power_W", "max_tension_N", "outcome")


def test_json_output_has_the_required_keys(capsys, tmp_path):
    csv = tmp_path / "ts.csv"
    code = main(["takeoff", "--aircraft", "light", "--duration", "3", "--format", "json",
                 "--csv", str(csv)])
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    for key in REQUIRED:
        assert key in out
    assert out["outcome"] == "ok"
    assert out["invariants"]["passed"] is True
    df = pd.read_csv(csv)
    assert {"t_s", "tension_N", "power_M2_W", "phase"} <= set(df.columns)


def test_text_output(capsys):
    assert main(["takeoff", "--duration", "1", "--wind", "2"]) == 0
    out = capsys.readouterr().out
    assert "liftoff_distance_m:" in out and "outcome: ok" in out


@pytest.mark.parametrize(
    "argv, names",
    [
        (["takeoff", "--aircraft", "medium"], "--aircraft"),
        (["takeoff", "--wind", "-3"], "--wind"),
        (["takeoff", "--wind", "fast"], "--wind"),
        (["takeoff", "--duration", "0"], "--duration"),
        (["takeoff", "--format", "xml"], "--format"),
        (["fly"], "command"),
        ([], "command"),
        (["takeoff", "--bogus"], "--bogus"),
    ],
)
def test_bad_arguments_one_line_exit_2(capsys, argv, names):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and names in err
    assert "Traceback" not in err


@settings(max_examples=40, deadline=None)
@given(st.one_of(st.floats(max_value=-1e-9), st.floats(min_value=20.0001),
                 st.just(float("nan")), st.just(float("inf"))))
def test_any_out_of_range_wind_is_rejected(value):
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stderr(buf):
        assert main(["takeoff", "--wind", repr(value)]) == 2
    assert buf.getvalue().count("\n") == 1 and "--wind" in buf.getvalue()


def test_subprocess_bad_argument_has_no_traceback():
    proc = subprocess.run([sys.executable, "-m", "simulation", "takeoff", "--aircraft", "x"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "--aircraft" in proc.stderr
    assert "heavy" in proc.stderr and "light" in proc.stderr
