"""``--design FILE`` on the simulation CLI: the sizing's JSON piped in, and one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from simulation.__main__ import main
from sizing import SizingInputs, sweep


def _design_file(tmp_path, rows) -> str:
    path = tmp_path / "design.json"
    path.write_text(json.dumps(rows))
    return str(path)


def _row(**inputs) -> dict:
    row = sweep(SizingInputs(**inputs)).iloc[0].to_dict()
    return {k: (bool(v) if k == "feasible" else float(v)) for k, v in row.items()}


def test_the_sizing_sweep_pipes_into_a_design_take_off():
    sizing = subprocess.run([sys.executable, "-m", "sizing", "sweep", "--wingspan", "5",
                             "--viscous-friction", "0.1", "--format", "json"],
                            capture_output=True, text=True, check=True)
    out = subprocess.run([sys.executable, "-m", "simulation", "takeoff", "--design", "-",
                          "--duration", "4", "--format", "json"], input=sizing.stdout,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["aircraft"] == "design" and report["outcome"] == "ok"
    assert report["liftoff_speed_over_design"] == pytest.approx(1.0, abs=0.03)
    assert report["liftoff_distance_over_design"] == pytest.approx(1.0, abs=0.05)
    assert set(report["sized_plant"]) == {"aircraft", "propulsion", "ground_station", "tether",
                                          "pattern"}


def test_a_design_flies_a_full_cycle_from_the_cli(tmp_path, capsys):
    path = _design_file(tmp_path, [_row(wingspan_m=5.0, viscous_friction_kg_s=0.1)])
    assert main(["run", "--design", path, "--controller", "scheduled+go-around", "--seed", "12",
                 "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["outcome"] == "landed" and report["sized_plant"]["tether"]["diameter_m"] > 0


@pytest.mark.parametrize(("rows", "args", "words"), [
    ("[1, 2", [], "not JSON"),
    ([], [], "0 designs"),
    ("two", [], "2 designs"),
    ([{"wingspan_m": 5.0}], [], "present"),
    ("infeasible", [], "infeasible"),
    ("high_cl", [], "lift_coefficient"),
    ("ok", ["--aircraft", "light"], "not allowed with --aircraft"),
    ("ok", ["--ground-station", "chapter-calibrated"], "only for the presets"),
])
def test_bad_designs_are_one_line_errors_with_exit_2(tmp_path, capsys, rows, args, words):
    ok = _row(wingspan_m=10.0)
    rows = {"two": [ok, ok], "ok": [ok],
            "infeasible": [_row(wing_loading_kg_m2=60.0, target_height_m=3000.0)],
            "high_cl": [_row(lift_coefficient=1.58)]}.get(rows, rows) \
        if isinstance(rows, str) and rows != "[1, 2" else rows
    path = tmp_path / "design.json"
    path.write_text(rows if isinstance(rows, str) else json.dumps(rows))
    code = main(["takeoff", "--design", str(path), "--duration", "1", *args])
    err = capsys.readouterr().err
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1, err


def test_a_missing_design_file_is_an_error(capsys):
    assert main(["run", "--design", "/nonexistent/design.json"]) == 2
    assert "cannot read" in capsys.readouterr().err
