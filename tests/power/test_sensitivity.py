"""Sobol' indices of the year: the same estimators as the sizing's on the yield map's annual
energy (SALib's analysis agrees on the same sample), a single input owning the variance, the
command line's JSON and one-line errors."""

from __future__ import annotations

import json

import numpy as np
import pytest
from SALib.analyze import sobol as salib_sobol

from power.cli import main
from power.maps import annual_energy_map
from power.sensitivity import energy_bands, energy_sensitivity
from power.site import weibull_site
from sizing import SizingInputs
from sizing.sensitivity import DEFAULT_UNCERTAIN, Uncertain, designs_at, sample
from sizing.sweep import design_frame

SITE = weibull_site(8.5, 2.0)


def test_the_energy_indices_are_salibs_on_the_same_sample():
    uncertain = DEFAULT_UNCERTAIN[2:]                     # C_D,eq, c_v, propeller efficiency
    res = energy_sensitivity(SITE, SizingInputs(), uncertain, rows=64, seed=3)
    s = sample(len(uncertain), 64, 3, second_order=False)
    year = annual_energy_map(design_frame(designs_at(SizingInputs(), uncertain, s.stacked())),
                             SITE)
    problem = {"num_vars": 3, "names": [u.name for u in uncertain], "bounds": [[0, 1]] * 3}
    theirs = salib_sobol.analyze(problem, year["annual_energy_MWh"].to_numpy(float),
                                 calc_second_order=False, seed=1)
    ours = res["annual_energy_MWh"]
    np.testing.assert_allclose(ours.S1, theirs["S1"], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(ours.ST, theirs["ST"], rtol=1e-9, atol=1e-12)


def test_one_uncertain_input_owns_the_variance_and_the_band_follows_it():
    one = (Uncertain("drag_coefficient", 0.08, 0.12),)
    res = energy_sensitivity(SITE, SizingInputs(), one, rows=64)["annual_energy_MWh"]
    assert res.ST[0] == pytest.approx(1.0, abs=0.05)
    bands = energy_bands(SITE, SizingInputs(), one, draws=256)
    lo, mid, hi = bands["annual_energy_MWh"]
    assert lo < mid < hi
    # more drag, less energy: the 5 % band is the high-drag end
    ends = annual_energy_map(design_frame(SizingInputs(drag_coefficient=np.array([0.118, 0.082]))),
                             SITE)["annual_energy_MWh"].to_numpy()
    assert ends[0] == pytest.approx(lo, rel=0.03) and ends[1] == pytest.approx(hi, rel=0.03)


def test_the_command_prints_indices_and_bands(capsys):
    code = main(["sensitivity", "--vary", "drag-coefficient=20%,propeller-efficiency=0.6:0.8",
                 "--samples", "32", "--format", "json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    doc = json.loads(out)
    assert doc["designs_sized"] == 32 * 4 and set(doc["outputs"]) == {"annual_energy_MWh",
                                                                       "rated_power_W"}
    energy = doc["outputs"]["annual_energy_MWh"]["indices"]
    assert set(energy["drag_coefficient"]) == {"S1", "S1_conf", "ST", "ST_conf"}
    assert doc["bands"]["annual_energy_MWh"]["p5"] < doc["bands"]["annual_energy_MWh"]["p95"]


@pytest.mark.parametrize("argv, fragment", [
    (["--weibull", "8.5"], "weibull='8.5' is not allowed"),
    (["--vary", "drag-coefficient=0.2:0.1"], "--vary drag-coefficient=0.2:0.1 is not allowed"),
    (["--samples", "100"], "--samples=100 is not allowed"),
])
def test_bad_input_is_one_line_with_exit_2(capsys, argv, fragment):
    code = main(["sensitivity", *argv])
    out, err = capsys.readouterr()
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1
