"""An outside check of the free aircraft's rigid-body dynamics: the project's plant against the
JSBSim aircraft the product exports (:mod:`simulation.export_jsbsim`, ``python -m simulation
export``), loaded as it is.

Both fly the free aircraft (no tether, no wind) from the level trim of
:func:`simulation.plant.airframe.longitudinal_trim` through an elevator doublet at 1 s, an
aileron doublet at 4 s and a rudder doublet at 7 s, 10 s in all. The project's side is
``hybrid.rhs_into`` in ``MODE_FREE`` under a fixed-step RK4 (2 ms); JSBSim's is the exported
aircraft file, whose aerodynamics reproduce ``simulation/plant/airframe.py`` as JSBSim
functions, with JSBSim's own rigid-body equations, attitude quaternion, air data,
stability-to-body rotation and Adams-Bashforth 4 integration (1 ms), its surfaces driven through
the export's flight controls and its thrust through the export's propeller. How the two are made
to fly the same problem (the export's flat planet and constant density, smooth doublets) is in
:mod:`.jsbsim_flights`.

Compared, every 10 ms: roll, pitch, yaw, the body rates, airspeed, alpha, beta and altitude.
The measure of a channel is its largest difference divided by its largest excursion from the
trim value over the run; every channel must agree to ``TOLERANCE`` = 1e-4. Measured (JSBSim
1.3.3; ``pytest tests/simulation/test_jsbsim.py -k matches -s`` prints the table): about 1e-5
for the altitude (JSBSim's position rounding and the 1e9 m planet's curvature) and 1e-6 or less
for the other channels. The cases:

* ``heavy``, ``light``: Table 20.2's presets on ``FOAM_168``, 15 and 11 m/s, flaps up;
* ``design-10m``: Table 20.1's 10 m aircraft (the sizing's defaults), ``design-5m``: the same
  inputs at 5 m span, each made a plant by ``plant_for_design`` (scaled airframe, the sized
  inertias and propellers) and flown at its pattern airspeed, the 5 m one with take-off flaps;
* ``heavy-jxz-slow``: the heavy preset with a product of inertia J_xz = 0.1 sqrt(J_xx J_zz)
  (the Aerosonde's ratio, Beard & McLain app. E; the presets have J_xz = 0), at 12 m/s
  (alpha 6.5 deg, where the stall blend is no longer negligible).

The tolerance is shown to discriminate: exports of broken aircraft (a derivative's sign, an
inertia 1 % off, J_xz dropped or of the wrong sign) and an export whose rate terms are made
non-dimensional with the 1.68 m span and chord must miss by at least ``BROKEN_FACTOR`` times the
tolerance; they miss by 50 times (J_xx 1 % high) to divergence (a flipped damping sign).
"""

from __future__ import annotations

import dataclasses
import math
from functools import cache
from pathlib import Path

import pytest

from simulation import export_jsbsim as ex
from simulation.plant.airframe import FOAM_168
from simulation.plant.scaling import plant_for_design
from sizing import SizingInputs, sweep

from . import jsbsim_flights as jf

jsbsim = pytest.importorskip(
    "jsbsim", minversion="1.2",
    reason="the JSBSim comparison needs the jsbsim package >= 1.2 (pip install jsbsim)",
)

#: largest difference of a channel / its largest excursion from trim, in every channel
TOLERANCE = 1e-4
#: a broken JSBSim model must miss by at least this many tolerances in its worst channel
BROKEN_FACTOR = 20.0
DURATION_S = 10.0
#: RK4 step of the project's plant; JSBSim's step; both sampled every SAMPLE_S
DT_PROJECT_S = 2e-3
DT_JSBSIM_S = 1e-3
SAMPLE_S = 1e-2


def _sized(**inputs):
    """A sized design as ``python -m sizing sweep --format json`` prints it, made a plant."""
    row = sweep(SizingInputs(**inputs)).iloc[0].to_dict()
    return plant_for_design(row)


def _design_case(name: str, sized, flaps_rad: float = 0.0) -> jf.FlightCase:
    model = ex.design_export(sized)
    return jf.FlightCase(name, model, sized.report["aircraft"]["pattern_airspeed_ms"],
                         flaps_rad=flaps_rad)


_HEAVY = jf.FlightCase("heavy", ex.preset_export("heavy"), 15.0)
_HEAVY_J = _HEAVY.aircraft
_SIZED_5 = _sized(wingspan_m=5.0)

CASES = {
    "heavy": _HEAVY,
    "light": jf.FlightCase("light", ex.preset_export("light"), 11.0),
    "design-10m": _design_case("design-10m", _sized()),
    "design-5m": _design_case("design-5m", _SIZED_5, _SIZED_5.airframe.takeoff_flaps_rad),
    "heavy-jxz-slow": dataclasses.replace(
        _HEAVY, name="heavy-jxz-slow", speed_ms=12.0,
        model=dataclasses.replace(_HEAVY.model, plant=_HEAVY.model.plant.replace(
            aircraft=dataclasses.replace(_HEAVY_J, inertia_xz_kgm2=0.1 * math.sqrt(
                _HEAVY_J.inertia_xx_kgm2 * _HEAVY_J.inertia_zz_kgm2))))),
}

#: smallest excursion from trim a channel must show for its relative measure to mean much
MIN_EXCURSION = {
    "phi": 0.02, "theta": 0.02, "psi": 0.02, "p": 0.05, "q": 0.05, "r": 0.05,
    "airspeed": 0.1, "alpha": 0.01, "beta": 0.01, "altitude": 0.1,
}


def _with_aircraft(case: jf.FlightCase, **changes) -> ex.ExportedAircraft:
    m = case.model
    return dataclasses.replace(m, plant=m.plant.replace(
        aircraft=dataclasses.replace(m.plant.aircraft, **changes)))


def _broken(case: str, what: str) -> dict:
    """The keywords of :func:`jsbsim_flights.fly_jsbsim` that break the export."""
    c = CASES[case]
    a, ac = c.airframe, c.aircraft
    jxx, jyy, jzz, jxz = (ac.inertia_xx_kgm2, ac.inertia_yy_kgm2, ac.inertia_zz_kgm2,
                          ac.inertia_xz_kgm2)

    def airframe(**changes):
        return {"model": dataclasses.replace(c.model, airframe=dataclasses.replace(a, **changes))}

    def aircraft(**changes):
        return {"model": _with_aircraft(c, **changes)}

    return {
        "Cl_p sign flipped": lambda: airframe(Cl_p=-a.Cl_p),
        "Cn_r sign flipped": lambda: airframe(Cn_r=-a.Cn_r),
        "Cl_r sign flipped": lambda: airframe(Cl_r=-a.Cl_r),
        "J_xx 1 % high": lambda: aircraft(inertia_xx_kgm2=1.01 * jxx),
        "J_yy 2 % high": lambda: aircraft(inertia_yy_kgm2=1.02 * jyy),
        "J_xx and J_zz swapped": lambda: aircraft(inertia_xx_kgm2=jzz, inertia_zz_kgm2=jxx),
        "J_xz dropped": lambda: aircraft(inertia_xz_kgm2=0.0),
        "J_xz of the wrong sign": lambda: aircraft(inertia_xz_kgm2=-jxz),
        "rates non-dimensional with the 1.68 m span and chord": lambda: {
            "xml_edit": lambda xml: jf.with_rate_lengths(xml, FOAM_168.span_m,
                                                         FOAM_168.chord_m)},
    }[what]()


BROKEN = [
    ("heavy", "Cl_p sign flipped"),
    ("heavy", "Cn_r sign flipped"),
    ("heavy", "Cl_r sign flipped"),
    ("heavy", "J_xx 1 % high"),
    ("heavy", "J_yy 2 % high"),
    ("heavy", "J_xx and J_zz swapped"),
    ("heavy-jxz-slow", "J_xz dropped"),
    ("heavy-jxz-slow", "J_xz of the wrong sign"),
    ("design-5m", "Cn_r sign flipped"),
    ("design-5m", "rates non-dimensional with the 1.68 m span and chord"),
]


@cache
def _ours(case: str):
    every = int(round(SAMPLE_S / DT_PROJECT_S))
    return jf.fly_project(CASES[case], DURATION_S, DT_PROJECT_S, every=every)


def _theirs(case: str, root: Path, **variant):
    every = int(round(SAMPLE_S / DT_JSBSIM_S))
    return jf.fly_jsbsim(CASES[case], root, DURATION_S, DT_JSBSIM_S, every=every, **variant)


@pytest.fixture(scope="module")
def jsbsim_runs(tmp_path_factory):
    """The unbroken JSBSim run of every case, once per module."""
    return {name: _theirs(name, tmp_path_factory.mktemp(name)) for name in CASES}


def _table(diffs: dict) -> str:
    return "\n".join(
        f"  {k:9s} max |diff| {d['abs']:.2e} {jf.CHANNELS[k]:5s} excursion {d['scale']:.3g}"
        f"  relative {d['rel']:.2e}"
        for k, d in diffs.items()
    )


@pytest.mark.parametrize("case", list(CASES))
def test_the_export_has_the_case_s_mass_inertia_gravity_inputs_and_initial_state(case, jsbsim_runs):
    c = CASES[case]
    check = jsbsim_runs[case]["check"]
    trim = c.trim()
    ac = c.aircraft
    expected = {
        "mass_kg": ac.mass_kg, "jxx": ac.inertia_xx_kgm2, "jyy": ac.inertia_yy_kgm2,
        "jzz": ac.inertia_zz_kgm2, "g": c.g, "thrust_N": trim.thrust_N,
        "elevator_rad": trim.elevator_rad,
        "u": c.speed_ms * math.cos(trim.alpha_rad), "w": c.speed_ms * math.sin(trim.alpha_rad),
        "theta": trim.alpha_rad,
    }
    for key, value in expected.items():
        assert check[key] == pytest.approx(value, rel=1e-9), key
    assert check["jxz"] == pytest.approx(ac.inertia_xz_kgm2, rel=1e-9, abs=1e-15)
    assert check["flaps_rad"] == pytest.approx(c.flaps_rad, rel=1e-9, abs=1e-15)


@pytest.mark.parametrize("case", list(CASES))
def test_both_models_hold_the_project_s_trim_until_the_first_doublet(case, jsbsim_runs):
    # JSBSim's copy of the aerodynamics is in equilibrium at longitudinal_trim's point
    first = jf.DOUBLETS[0][1]
    for run in (_ours(case), jsbsim_runs[case]):
        before = run["t"] <= first
        assert max(abs(run["q"][before]).max(), abs(run["p"][before]).max()) < 1e-7
        assert abs(run["airspeed"][before] - CASES[case].speed_ms).max() < 1e-7
        assert abs(run["altitude"][before] - CASES[case].altitude_m).max() < 1e-5


@pytest.mark.parametrize("case", list(CASES))
def test_free_flight_matches_jsbsim(case, jsbsim_runs):
    ours, theirs = _ours(case), jsbsim_runs[case]
    assert float(ours["max_tension_N"]) == 0.0  # the tether never acts
    diffs = jf.differences(ours, theirs)
    print(f"\n{case}: project vs JSBSim (tolerance {TOLERANCE:g})\n{_table(diffs)}")
    for key, d in diffs.items():
        assert d["scale"] >= MIN_EXCURSION[key], (key, d["scale"])
    bad = {k: d["rel"] for k, d in diffs.items() if not d["rel"] <= TOLERANCE}
    assert not bad, f"{case}: channels beyond {TOLERANCE:g}: {bad}\n{_table(diffs)}"


@pytest.mark.parametrize(("case", "what"), BROKEN, ids=[f"{c}: {w}" for c, w in BROKEN])
def test_a_broken_export_fails_the_comparison(case, what, tmp_path):
    diffs = jf.differences(_ours(case), _theirs(case, tmp_path, **_broken(case, what)))
    key, rel = jf.worst(diffs)
    diverged = diffs[key]["diverged_s"]
    print(f"\n{case}, {what}: worst {key} {rel:.2e}"
          + (f" (JSBSim diverged at {diverged:.2f} s)" if diverged is not None else ""))
    assert rel >= BROKEN_FACTOR * TOLERANCE, f"{what}: caught only by {rel:.2e}\n{_table(diffs)}"
