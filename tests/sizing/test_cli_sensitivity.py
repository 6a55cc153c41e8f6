"""``python -m sizing sensitivity``: its JSON, CSV and text, the --vary syntax, and one-line errors
with exit status 2."""

import io
import json

import pandas as pd
import pytest

from sizing.cli import main
from sizing.sensitivity import SENSITIVITY_OUTPUTS


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_lists_s1_st_and_intervals_per_output_and_input(capsys):
    code, out, err = run(capsys, "sensitivity", "--wingspan", "10", "--wing-loading", "15",
                         "--vary", "battery-energy-density=100:250,motor-power-density=1500:5000,"
                         "drag-coefficient=30%", "--samples", "512", "--seed", "3",
                         "--format", "json")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["samples"] == 512 and doc["designs_sized"] == 512 * 8 and doc["seed"] == 3
    assert [i["name"] for i in doc["inputs"]] == [
        "battery_energy_density_Wh_kg", "motor_power_density_W_kg", "drag_coefficient"]
    drag = doc["inputs"][2]
    assert drag["low"] == pytest.approx(0.07) and drag["high"] == pytest.approx(0.13)
    assert set(doc["outputs"]) == set(SENSITIVITY_OUTPUTS)
    for entry in doc["outputs"].values():
        for index in entry["indices"].values():
            assert set(index) == {"S1", "S1_conf", "ST", "ST_conf"}
    pg = doc["outputs"]["ground_power_W"]["indices"]
    # C_D,eq dominates P_g's spread of Table 20.1's 10 m wing over these ranges
    assert max(pg, key=lambda k: pg[k]["ST"]) == "drag_coefficient"
    assert doc["outputs"]["ground_area_m2"]["constant"] is True


def test_csv_has_a_row_per_output_and_input(capsys):
    code, out, _ = run(capsys, "sensitivity", "--samples", "256", "--format", "csv")
    frame = pd.read_csv(io.StringIO(out))
    assert code == 0 and len(frame) == 5 * 5
    assert list(frame.columns) == ["output", "input", "S1", "S1_conf", "ST", "ST_conf"]


def test_text_ranks_by_total_index_and_gives_the_bands(capsys):
    code, out, _ = run(capsys, "sensitivity", "--samples", "256")
    assert code == 0 and "ranked by ST" in out and "5 %:" in out and "Infeasible" in out


def test_design_file_gives_the_fixed_inputs(capsys, tmp_path):
    path = tmp_path / "d.json"
    code, out, _ = run(capsys, "sweep", "--wingspan", "5", "--viscous-friction", "0.1",
                       "--format", "json")
    path.write_text(out)
    code, out, err = run(capsys, "sensitivity", "--design", str(path), "--samples", "128",
                         "--format", "json")
    assert code == 0, err
    assert json.loads(out)["design"]["wingspan_m"] == 5.0


def test_table201_report_has_bands_beside_the_printed_values(capsys):
    code, out, _ = run(capsys, "sensitivity", "--report", "table201", "--samples", "256",
                       "--format", "json")
    rows = pd.DataFrame(json.loads(out))
    assert code == 0 and {"chapter", "p5", "p50", "p95", "chapter_inside_band"} <= set(rows)


@pytest.mark.parametrize("argv, fragment", [
    (["--vary", "drag-coefficient=0.2:0.1"], "--vary drag-coefficient=0.2:0.1 is not allowed"),
    (["--vary", "propeller-efficiency=0.5:1.2"], "--vary propeller-efficiency=0.5:1.2 is not"),
    (["--vary", "flux-capacitor=1:2"], "--vary 'flux-capacitor' is not allowed"),
    (["--vary", "drag-coefficient=0.05:0.1:lognormal"], "the distribution must be one of"),
    (["--vary", "drag-coefficient"], "must be NAME=LO:HI"),
    (["--distribution", "cauchy"], "--distribution='cauchy' is not allowed"),
    (["--samples", "1000"], "--samples=1000 is not allowed: must be a power of 2"),
    (["--samples", "many"], "--samples='many' is not allowed"),
    (["--wing-loading", "-2"], "--wing-loading=-2 is not allowed"),
    (["--design", "/no/such/file.json"], "--design: cannot read"),
])
def test_bad_input_is_one_line_with_exit_2(capsys, argv, fragment):
    code, out, err = run(capsys, "sensitivity", *argv)
    assert code == 2 and out == ""
    assert fragment in err and len(err.strip().splitlines()) == 1, err
