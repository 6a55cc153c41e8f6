"""``python -m sizing solve`` and the small things of issue 14 (units, plain figures, an
offline figure file)."""

from __future__ import annotations

import io
import json
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[2]


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "sizing", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)


def test_solve_the_heaviest_design_under_budgets_as_csv_and_json(tmp_path):
    args = ["solve", "--for", "wing-loading", "--max", "--max-ground-power", "30000",
            "--max-onboard-power", "10000", "--wingspan", "5:20:5"]
    out = _run(*args)
    assert out.returncode == 0, out.stderr
    frame = pd.read_csv(io.StringIO(out.stdout))
    assert list(frame["wingspan_m"]) == [5, 10, 15, 20]
    assert list(frame["limited_by"]) == ["P_g", "P_g", "P_ob", "P_ob"]
    assert (frame["ground_power_W"] <= 30000).all() and (frame["onboard_power_W"] <= 10000).all()
    js = _run(*args, "--format", "json", "-o", str(tmp_path / "s.json"))
    assert js.returncode == 0 and js.stdout == ""
    rows = json.loads((tmp_path / "s.json").read_text())
    assert [r["wing_loading_kg_m2"] for r in rows] == pytest.approx(
        list(frame["wing_loading_kg_m2"]), rel=1e-12)


def test_solve_reports_what_cannot_be_met():
    out = _run("solve", "--for", "rail-length", "--min", "--max-ground-power", "30000",
               "--max-ground-area", "200", "--wingspan", "5:10:5")
    frame = pd.read_csv(io.StringIO(out.stdout))
    assert out.returncode == 0
    assert frame["rail_length_m"].notna().tolist() == [True, False]
    assert "conflict" in frame["reason"].iat[1]


@pytest.mark.parametrize("args, words", [
    (["solve", "--for", "wingspan", "--max", "--wingspan", "3"], "--wingspan is not allowed"),
    (["solve", "--for", "wingspan"], "one of the arguments --max --min is required"),
    (["solve", "--for", "chord", "--max"], "invalid choice: 'chord'"),
    (["solve", "--for", "wingspan", "--max", "--max-ground-power", "-1"],
     "--max-ground-power='-1' is not allowed"),
    (["solve", "--for", "wingspan", "--max", "--within", "5:1"], "LO must be < HI"),
    (["solve", "--for", "wingspan", "--max", "--wing-loading", "1:x:1"], "--wing-loading"),
    (["solve", "--for", "wingspan", "--max", "--aspect-ratio", "-3"], "--aspect-ratio=-3"),
])
def test_bad_solve_input_is_one_line_and_exit_2(args, words):
    out = _run(*args)
    assert out.returncode == 2, out.stdout
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in out.stderr and words in lines[0], lines


def test_the_sweep_speaks_the_inputs_unit():
    out = _run("sweep", "--battery-energy-density", "200", "--format", "json")
    row = json.loads(out.stdout)[0]
    assert row["battery_energy_density_Wh_kg"] == 200.0
    assert row["battery_energy_density_J_kg"] == 200.0 * 3600


def test_the_table_prints_plain_figures_and_the_wingspan():
    text = _run("table").stdout
    assert "e+0" not in text and "-0.0%" not in text
    assert "1,200" in text  # P_m of aircraft 3 [kW]
    wingspan = next(line for line in text.splitlines() if line.startswith("wingspan d"))
    assert "5.00" in wingspan and "10.0" in wingspan and "20.0" in wingspan
    assert "e+0" not in _run("table", "--format", "markdown").stdout


def test_the_figure_file_works_offline(tmp_path):
    target = tmp_path / "fig.html"
    out = _run("fig204", "--plot", str(target), "--points", "5")
    assert out.returncode == 0, out.stderr
    html = target.read_text()
    assert not re.search(r"<script[^>]*\bsrc=", html)  # nothing loaded from the internet
    assert "Plotly.newPlot" in html and len(html) > 1_000_000  # plotly.js inside
