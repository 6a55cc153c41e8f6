"""``python -m studies study``: bad input is one line and exit 2; a small study's outputs."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[2]


def _run(args: list[str], tmp_path: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "AWE_DATA_DIR": str(tmp_path), "PYTHONPATH": str(ROOT)}
    env.pop("DATABASE_URL", None)
    return subprocess.run([sys.executable, "-m", "studies", "study", *args], cwd=ROOT,
                          env=env, capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("args, words", [
    (["--wind", "0,,6"], "--wind='0,,6' is not allowed: an empty item"),
    (["--wingspan", "5:1:1"], "--wingspan='5:1:1' is not allowed: the range is reversed"),
    (["--wing-loading", "abc"], "--wing-loading='abc' is not allowed"),
    (["--threshold", "1.5"], "--threshold=1.5 is not allowed"),
    (["--flights", "2.5"], "--flights='2.5' is not allowed: must be an integer"),
    (["--max-ground-area", "0"], "--max-ground-area=0.0 is not allowed"),
    (["--aspect-ratio", "x"], "--aspect-ratio='x' is not allowed"),
    (["--wing-loading", "20:25:5", "--target-height", "5000"], "none of the study's 2 designs"),
    (["--controller", "pid"], "--controller='pid' is not allowed"),
    (["--bogus"], "unrecognized arguments: --bogus"),
    (["--disturbance", "dryden", "--turbulence", "light,,severe"],
     "--turbulence='light,,severe' is not allowed: an empty item in the list; each must be "
     "light, moderate, severe, auto or W20 in m/s"),
    (["--turbulence", "5,10"], "--turbulence='5,10' is not allowed with --disturbance uniform: "
     "several intensities need --disturbance dryden"),
    (["--disturbance", "dryden", "--turbulence", "5,gale"], "--turbulence='gale' is not "
     "allowed: must be light, moderate, severe, auto, or W20 in m/s"),
])
def test_bad_input_is_one_line_and_exit_2(args, words, tmp_path):
    out = _run(args, tmp_path)
    assert out.returncode == 2, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in out.stderr, out.stderr
    assert lines[0].startswith("python -m studies study: ") and words in lines[0], lines[0]


def test_a_small_study_in_json_and_csv(tmp_path):
    args = ["--wingspan", "3", "--wing-loading", "6:8:2", "--wind", "4", "--flights", "2",
            "--round-flights", "1", "--seed", "9", "--backend", "inline"]
    out = _run([*args, "--format", "json"], tmp_path)
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert doc["status"] == "succeeded" and len(doc["designs"]) == 2
    assert doc["summary"]["flights_flown"] + doc["summary"]["flights_saved"] == 4
    assert doc["params"]["seed"] == 9 and doc["params"]["threshold"] == 0.98
    csv = _run([*args, "--format", "csv", "-o", str(tmp_path / "d.csv")], tmp_path)
    assert csv.returncode == 0, csv.stderr
    table = pd.read_csv(tmp_path / "d.csv")
    # the same seeds: the same flights and verdicts as the JSON run
    assert list(table["landed"]) == [d["landed"] for d in doc["designs"]]
    assert list(table["verdict"]) == [d["verdict"] for d in doc["designs"]]
    assert "liftoff_speed_over_v_star" in table and "landed_ci_low" in table
    text = _run(args, tmp_path)
    assert text.returncode == 0 and "flights flown" in text.stdout and "verdict" in text.stdout
    assert "study:" not in text.stderr  # no progress bar when stderr is not a terminal


def test_a_study_over_two_intensities_reports_each_and_the_edge(tmp_path):
    args = ["--wingspan", "3", "--wing-loading", "6", "--wind", "4", "--flights", "1",
            "--round-flights", "1", "--seed", "9", "--backend", "inline", "--disturbance",
            "dryden", "--turbulence", "2,light"]
    out = _run([*args, "--format", "json"], tmp_path)
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert doc["params"]["turbulence"] == [2.0, pytest.approx(7.7167, abs=1e-3)]
    assert [a["label"] for a in doc["summary"]["intensities"]] == ["2", "light"]
    (design,) = doc["designs"]
    assert design["flights_w20_2"] == design["flights_w20_light"] == 1
    assert design["flights_flown"] == 2 and doc["summary"]["flights_full_campaign"] == 2
    both = [design["verdict_w20_2"], design["verdict_w20_light"]]
    assert design["verdict"] == ("meets" if both == ["meets"] * 2 else "fails"
                                 if "fails" in both else "undecided")
    assert "envelope_edge_w20_ms" in design
    # the text report of the same study (one flown study: its report built in process)
    from studies.cli import text_report

    text = text_report(doc["summary"], pd.DataFrame(doc["designs"]))
    header = next(line for line in text.splitlines() if line.lstrip().startswith("#"))
    assert "W20 2" in header and "W20 light" in header and "edge m/s" in header
    assert "a design meets the threshold only if it does at every intensity" in text
    end = header.index("edge m/s") + len("edge m/s")  # right-aligned under its header
    cell = text.splitlines()[-1][:end].split()[-1]
    assert cell == ("beyond" if design["envelope_edge_w20_ms"] is None
                    else f"{design['envelope_edge_w20_ms']:.1f}")
