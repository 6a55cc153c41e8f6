"""The sizing command line: formats, ranges, and one-line errors with exit status 2."""

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from sizing.cli import main, parse_range
from sizing.model import OUTPUT_NAMES


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_table_json_lists_three_aircraft_with_every_output(capsys):
    code, out, _ = run(capsys, "table", "--format", "json")
    rows = json.loads(out)
    assert code == 0 and [r["wingspan_m"] for r in rows] == [5.0, 10.0, 20.0]
    for row in rows:
        assert set(OUTPUT_NAMES) <= set(row)
    assert round(rows[1]["ground_power_W"] / 1e3) == rows[1]["chapter"]["ground_power_W"] / 1e3


@pytest.mark.parametrize("fmt", ["text", "markdown", "csv"])
def test_table_formats_show_ours_and_the_chapter(capsys, fmt):
    code, out, _ = run(capsys, "table", "--format", fmt)
    assert code == 0 and "124" in out and ("chapter" in out)


def test_fig204_data_and_plot(capsys, tmp_path):
    plot = tmp_path / "fig.html"
    code, out, _ = run(capsys, "fig204", "--format", "json", "--points", "24", "--plot", str(plot))
    rows = pd.DataFrame(json.loads(out))
    assert code == 0 and set(rows.panel) == {"a", "b"} and len(rows) == 48
    assert rows.wing_loading_kg_m2.min() == 2.0 and rows.wing_loading_kg_m2.max() == 25.0
    a = rows[rows.panel == "a"]
    assert a.mech_power_W.iloc[0] == pytest.approx(7680, rel=1e-9)  # "about 7.7 kW"
    assert plot.read_text().count("wing loading") >= 1


def test_sweep_is_the_full_grid(capsys, tmp_path):
    out_file = tmp_path / "s.csv"
    code, out, _ = run(capsys, "sweep", "--wing-loading", "2:10:2", "--wingspan", "1:3:1",
                       "--rail-length", "5:10:5", "-o", str(out_file))
    frame = pd.read_csv(out_file)
    assert code == 0 and out == "" and len(frame) == 5 * 3 * 2
    assert sorted(set(frame.wing_loading_kg_m2)) == [2, 4, 6, 8, 10]
    assert {"ground_power_W", "feasible", "battery_energy_density_J_kg"} <= set(frame.columns)


def test_sweep_json(capsys):
    code, out, _ = run(capsys, "sweep", "--wingspan", "2", "--battery-energy-density", "1:151:150",
                       "--format", "json")
    rows = json.loads(out)
    assert code == 0 and [r["feasible"] for r in rows] == [False, True]
    assert rows[0]["ground_power_W"] is None  # infeasible: null, never a number


def test_range_includes_stop_on_grid_and_not_off_it():
    assert np.allclose(parse_range("0.1:0.3:0.1", "--x"), [0.1, 0.2, 0.3])
    assert np.allclose(parse_range("1:2.5:1", "--x"), [1, 2])
    assert np.allclose(parse_range("3", "--x"), [3])


@pytest.mark.parametrize("argv, fragment", [
    (["sweep", "--wingspan", "-1"], "--wingspan=-1"),
    (["sweep", "--wingspan", "0"], "--wingspan=0"),
    (["sweep", "--aspect-ratio", "0"], "--aspect-ratio"),
    (["sweep", "--wing-loading", "nan"], "--wing-loading=nan"),
    (["sweep", "--lift-coefficient", "inf"], "--lift-coefficient=inf"),
    (["sweep", "--propeller-efficiency", "1.2"], "<= 1"),
    (["sweep", "--wingspan", "5:1:1"], "reversed"),
    (["sweep", "--wingspan", "1:5:0"], "STEP"),
    (["sweep", "--wingspan", "1:5"], "START:STOP:STEP"),
    (["sweep", "--wingspan", "abc"], "--wingspan"),
    (["sweep", "--wingspan", "1:2500:1", "--wing-loading", "1:2000:1"], "4,000,000"),
    (["sweep", "--colour", "red"], "unrecognized"),
    (["table", "--format", "xml"], "--format"),
    (["fig204", "--points", "1"], "--points"),
    ([], "command"),
])
def test_bad_input_is_one_line_and_exit_2(capsys, argv, fragment):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and fragment in err


def test_no_traceback_from_a_real_process():
    proc = subprocess.run([sys.executable, "-m", "sizing", "sweep", "--wingspan", "-3"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.strip() == ("python -m sizing: --wingspan=-3 is not allowed: must be a "
                                   "finite number > 0")


def test_help_lists_every_input_with_unit(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["sweep", "--help"])
    out = capsys.readouterr().out
    assert exc.value.code == 0
    for option in ("--battery-energy-density", "--motor-power-density", "--viscous-friction",
                   "--air-density", "--target-height", "--climb-rate"):
        assert option in out
    assert "Wh/kg" in out and "kg/m2" in out


def test_an_overflowing_input_is_a_one_line_error(capsys):
    from sizing.cli import main

    assert main(["sweep", "--drag-coefficient", "1e300", "--format", "json"]) == 2
    err = capsys.readouterr().err
    assert "overflow" in err and len(err.strip().splitlines()) == 1
