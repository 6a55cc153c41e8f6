"""The JSBSim export beyond the free flight (test_jsbsim.py flies it): the folder loads as it is on
JSBSim's own Earth and atmosphere, the propeller's thrust limit is the project's, the flight
controls hold the airframe's limits, the cradle holds the aircraft at the slide's height and
pitch, the zip and the README."""

from __future__ import annotations

import io
import math
import zipfile
from functools import cache

import numpy as np
import pytest

from simulation import export_jsbsim as ex
from simulation.errors import SimulationParameterError
from simulation.plant.aircraft import thrust_limit
from simulation.plant.scaling import plant_for_design
from sizing import SizingInputs, sweep

jsbsim = pytest.importorskip(
    "jsbsim", minversion="1.2",
    reason="the JSBSim export's tests need the jsbsim package >= 1.2 (pip install jsbsim)",
)

FT = ex.FT_M


@cache
def _models() -> dict[str, ex.ExportedAircraft]:
    row = sweep(SizingInputs()).iloc[0].to_dict()  # Table 20.1's 10 m aircraft
    return {"heavy": ex.preset_export("heavy"), "light": ex.preset_export("light"),
            "design-10m": ex.design_export(plant_for_design(row))}


def _load(model: ex.ExportedAircraft, tmp_path, dt: float | None = None):
    """JSBSim with the folder as the export writes it, nothing else: Earth, standard air."""
    ex.write_folder(model, tmp_path / model.name)
    jsbsim.FGJSBBase().debug_lvl = 0
    fdm = jsbsim.FGFDMExec(None)
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(str(tmp_path))
    if dt is not None:
        fdm.set_dt(dt)  # before loading: JSBSim's actuators take their step at load
    assert fdm.load_model(model.name)
    return fdm


def _init(fdm, **ic) -> None:
    for key, value in ic.items():
        fdm[f"ic/{key}"] = value
    fdm.run_ic()


@pytest.mark.parametrize("name", ["heavy", "light", "design-10m"])
def test_the_folder_loads_as_it_is_and_flies_in_jsbsim_s_own_air(name, tmp_path):
    model = _models()[name]
    fdm = _load(model, tmp_path)
    assert fdm[ex.DENSITY_PROPERTY] == 0.0  # as written: JSBSim's atmosphere
    _init(fdm, **{"h-sl-ft": 300.0, "u-fps": 15.0 / FT, "w-fps": 1.0 / FT})
    for _ in range(60):
        fdm.run()
    # the export's dynamic pressure is JSBSim's own there
    assert fdm["aero/awe/qbar-psf"] == pytest.approx(fdm["aero/qbar-psf"], rel=1e-12)
    assert fdm["inertia/mass-slugs"] * ex.SLUG_KG == pytest.approx(
        model.plant.aircraft.mass_kg, rel=1e-9)
    assert fdm["metrics/bw-ft"] * FT == pytest.approx(model.airframe.span_m, rel=1e-12)
    assert fdm["metrics/Sw-sqft"] * FT**2 == pytest.approx(model.airframe.area_m2, rel=1e-12)
    # a constant density when asked: the project's
    fdm[ex.DENSITY_PROPERTY] = model.air_density_kg_m3
    fdm.run()
    vt = fdm["velocities/vt-fps"]
    assert fdm["aero/awe/qbar-psf"] == pytest.approx(
        0.5 * model.air_density_kg_m3 / ex.SLUGFT3_KGM3 * vt * vt, rel=1e-12)


@pytest.mark.parametrize("name", ["heavy", "design-10m"])
def test_the_thrust_is_the_project_s_peak_thrust_and_power_limit(name, tmp_path):
    model = _models()[name]
    ac, rho = model.plant.aircraft, model.air_density_kg_m3
    fdm = _load(model, tmp_path)
    fdm[ex.DENSITY_PROPERTY] = rho
    limited = 0
    for speed in np.linspace(0.0, 60.0, 13):
        for throttle in (0.0, 0.3, 1.0, 1.5):
            fdm[ex.THROTTLE] = throttle
            _init(fdm, **{"h-sl-ft": 300.0, "u-fps": speed / FT})
            expected = min(min(throttle, 1.0) * ac.peak_thrust_N, thrust_limit(
                speed, rho, ac.propeller_disc_area_m2, ac.propeller_efficiency,
                ac.peak_thrust_N, ac.propeller_power_W))
            got = fdm[ex.THRUST] * ex.LBF_N
            assert got == pytest.approx(expected, rel=1e-9, abs=1e-9), (speed, throttle)
            limited += expected < min(throttle, 1.0) * ac.peak_thrust_N
    assert limited >= 4  # the power limit binds at the higher speeds


def test_the_surfaces_hold_the_airframe_s_deflection_and_rate_limits(tmp_path):
    model = _models()["design-10m"]
    a = model.airframe
    dt = 1e-3
    fdm = _load(model, tmp_path, dt)
    _init(fdm, **{"h-sl-ft": 300.0, "u-fps": 20.0 / FT})
    fdm["fcs/elevator-cmd-norm"] = 0.5
    fdm["fcs/pitch-trim-cmd-norm"] = 0.9  # the sum clips at full deflection
    fdm["fcs/aileron-cmd-norm"] = -1.0
    fdm["fcs/flap-cmd-norm"] = 0.5
    fdm.run()
    # one step: each moves at its rate limit
    assert fdm["fcs/elevator-pos-rad"] == pytest.approx(a.elevator_rate_max_rad_s * dt)
    assert fdm["fcs/left-aileron-pos-rad"] == pytest.approx(-a.aileron_rate_max_rad_s * dt)
    assert fdm["fcs/flap-pos-rad"] == pytest.approx(a.flaps_rate_max_rad_s * dt)
    for _ in range(2000):
        fdm.run()
    assert fdm["fcs/elevator-pos-rad"] == pytest.approx(a.elevator_max_rad, rel=1e-12)
    assert fdm["fcs/left-aileron-pos-rad"] == pytest.approx(-a.aileron_max_rad, rel=1e-12)
    assert fdm["fcs/flap-pos-rad"] == pytest.approx(
        a.flaps_min_rad + 0.5 * (a.flaps_max_rad - a.flaps_min_rad), rel=1e-12)


@pytest.mark.parametrize("name", ["heavy", "light", "design-10m"])
def test_the_cradle_holds_the_aircraft_at_the_slide_s_height_and_pitch(name, tmp_path):
    model = _models()[name]
    h = model.plant.ground_station.cg_height_on_slide_m
    pitch = model.airframe.slide_pitch_rad
    fdm = _load(model, tmp_path)  # JSBSim's default step (120 Hz) and integrators
    # dropped from 2 cm above its rest, at rest, on JSBSim's Earth
    _init(fdm, **{"terrain-elevation-ft": 0.0, "h-agl-ft": (h + 0.02) / FT,
                  "theta-rad": pitch, "u-fps": 0.0})
    for _ in range(600):  # 5 s
        fdm.run()
    assert fdm["gear/num-units"] == 3
    print(f"\n{name}: CG {fdm['position/h-agl-ft'] * FT:.5f} m (cradle {h:.5f}), pitch "
          f"{fdm['attitude/theta-rad']:.6f} rad (slide {pitch:.6f})")
    assert fdm["position/h-agl-ft"] * FT == pytest.approx(h, abs=2e-3 * max(h, 0.1))
    assert fdm["attitude/theta-rad"] == pytest.approx(pitch, abs=1e-3)
    assert abs(fdm["attitude/phi-rad"]) < 1e-4  # (the Earth turns under it)
    assert abs(fdm["velocities/q-rad_sec"]) < 1e-4
    assert abs(fdm["velocities/u-fps"]) * FT < 1e-3


def test_the_zip_holds_the_folder_and_the_readme_says_what_is_left_out():
    model = _models()["design-10m"]
    with zipfile.ZipFile(io.BytesIO(ex.zip_bytes(model))) as zf:
        files = {n: zf.read(n).decode() for n in zf.namelist()}
    name = model.name
    assert set(files) == {f"{name}/{name}.xml", f"{name}/README.md", f"{name}/flat_planet.xml"}
    assert files[f"{name}/{name}.xml"] == ex.aircraft_xml(model)
    readme = files[f"{name}/README.md"]
    for words in ("**The tether**", "**The slide and the ground station**",
                  "**The flight controllers**", "## What is modelled", ex.DENSITY_PROPERTY):
        assert words in readme, words
    assert f"{model.plant.aircraft.mass_kg:.4g} kg" in readme


def test_write_folder_names_the_model_after_the_folder(tmp_path):
    path = ex.write_folder(_models()["heavy"], tmp_path / "my-awe")
    assert path == tmp_path / "my-awe" / "my-awe.xml"
    assert '<fdm_config name="my-awe"' in path.read_text()
    assert sorted(p.name for p in path.parent.iterdir()) == [
        "README.md", "flat_planet.xml", "my-awe.xml"]


@pytest.mark.parametrize("bad", ["", "a b", "../x", "-x", "x" * 65, "é"])
def test_a_bad_model_name_is_refused_naming_what_is_allowed(bad):
    with pytest.raises(SimulationParameterError, match="letters, digits"):
        ex.preset_export("heavy").renamed(bad)


def test_the_flat_planet_has_the_project_s_gravity_at_its_altitude(tmp_path):
    model = _models()["light"]
    planet = tmp_path / "planet.xml"
    planet.write_text(ex.flat_planet_xml(9.81, 100.0))
    ex.write_folder(model, tmp_path / model.name)
    jsbsim.FGJSBBase().debug_lvl = 0
    fdm = jsbsim.FGFDMExec(None)
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(str(tmp_path))
    fdm.load_planet(str(planet), False)
    assert fdm.load_model(model.name)
    _init(fdm, **{"h-sl-ft": 100.0 / FT, "u-fps": 12.0 / FT})
    assert fdm["accelerations/gravity-ft_sec2"] * FT == pytest.approx(9.81, rel=1e-12)
    assert math.isclose(fdm["metrics/bw-ft"] * FT, model.airframe.span_m, rel_tol=1e-12)
