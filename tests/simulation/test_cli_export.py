"""``python -m simulation export``: a preset or a sized design written as a JSBSim aircraft
folder that JSBSim loads, and one-line errors with exit status 2."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from simulation.__main__ import main
from sizing import SizingInputs, sweep

jsbsim = pytest.importorskip("jsbsim", minversion="1.2",
                             reason="loading the export needs the jsbsim package >= 1.2")


def _loads(folder) -> dict:
    jsbsim.FGJSBBase().debug_lvl = 0
    fdm = jsbsim.FGFDMExec(None)
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(str(folder.parent))
    assert fdm.load_model(folder.name)
    fdm["ic/h-sl-ft"] = 300.0
    fdm["ic/u-fps"] = 50.0
    fdm.run_ic()
    return {"mass_kg": fdm["inertia/mass-slugs"] * 14.593902937206364,
            "span_m": fdm["metrics/bw-ft"] * 0.3048}


def test_a_preset_is_written_as_a_folder_jsbsim_loads(tmp_path, capsys):
    folder = tmp_path / "awe_heavy"
    assert main(["export", "--aircraft", "heavy", "--format", "jsbsim", "-o", str(folder)]) == 0
    out = capsys.readouterr().out
    assert "awe_heavy" in out and len(out.strip().splitlines()) == 1
    assert sorted(p.name for p in folder.iterdir()) == ["README.md", "awe_heavy.xml",
                                                        "flat_planet.xml"]
    got = _loads(folder)
    assert got["mass_kg"] == pytest.approx(2.54, rel=1e-9)
    assert got["span_m"] == pytest.approx(1.68, rel=1e-12)


def test_the_sizing_s_json_pipes_into_an_export(tmp_path):
    sizing = subprocess.run([sys.executable, "-m", "sizing", "sweep", "--format", "json"],
                            capture_output=True, text=True, check=True)
    design = json.loads(sizing.stdout)[0]
    folder = tmp_path / "design10"
    out = subprocess.run([sys.executable, "-m", "simulation", "export", "--design", "-",
                          "--format", "jsbsim", "-o", str(folder)], input=sizing.stdout,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    got = _loads(folder)
    assert got["span_m"] == pytest.approx(design["wingspan_m"], rel=1e-12)
    assert got["mass_kg"] == pytest.approx(design["mass_kg"] + design["added_mass_kg"],
                                           rel=1e-9)
    assert "10 m span" in (folder / "README.md").read_text()


def _row(**inputs) -> dict:
    row = sweep(SizingInputs(**inputs)).iloc[0].to_dict()
    return {k: (bool(v) if k == "feasible" else float(v)) for k, v in row.items()}


@pytest.mark.parametrize(("args", "words"), [
    (["--aircraft", "heavy"], "required: -o/--output"),
    (["--aircraft", "medium", "-o", "{tmp}/x"], "argument --aircraft: invalid choice"),
    (["--aircraft", "heavy", "--format", "fmu", "-o", "{tmp}/x"], "argument --format"),
    (["--aircraft", "heavy", "-o", "{tmp}/a b"], "argument -o/--output: the folder's name"),
    (["--aircraft", "heavy", "-o", "{tmp}/file"], "argument -o/--output: cannot write"),
    (["--design", "{tmp}/d.json", "--aircraft", "light", "-o", "{tmp}/x"],
     "not allowed with --aircraft"),
    (["--design", "{tmp}/bad.json", "-o", "{tmp}/x"], "argument --design"),
    (["--design", "{tmp}/high_cl.json", "-o", "{tmp}/x"], "lift_coefficient"),
])
def test_bad_export_arguments_are_one_line_errors_with_exit_2(tmp_path, capsys, args, words):
    (tmp_path / "file").write_text("")
    (tmp_path / "d.json").write_text(json.dumps([_row()]))
    (tmp_path / "bad.json").write_text("[1, 2")
    (tmp_path / "high_cl.json").write_text(json.dumps([_row(lift_coefficient=1.58)]))
    code = main(["export", *(a.replace("{tmp}", str(tmp_path)) for a in args)])
    err = capsys.readouterr().err
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "x").exists()
