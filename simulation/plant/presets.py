"""The two aircraft of the chapter's simulations, as a cited data module (Table 20.2).

Source: L. Fagiano, E. Nguyen Van, F. Schnez, "Linear Take-Off and Landing of a Rigid Aircraft for
Airborne Wind Energy Extraction", in *Airborne Wind Energy* (Springer, 2018), chapter 20,
Table 20.2: wingspan 1.68 m, aspect ratio 8.9, wing loading 3.8 or 8 kg/m^2, mass 1.2 or 2.54 kg,
propeller power 320 or 600 W, peak motor thrust 8 or 16.6 N; ground station and tether as in
:class:`~simulation.plant.params.GroundStationParams` and
:class:`~simulation.plant.params.TetherParams`.

The chapter prints no inertias. They are derived here, reproducibly, for a 1.68 m foam model:

* The **light** aircraft (1.2 kg) is the bare airframe. Its inertias follow Roskam's
  non-dimensional radii of gyration for single-engine propeller aircraft (J. Roskam, *Airplane
  Design* Part V, 1985; Airplane Flight Dynamics, Table 4.1): ``Rx = 0.25``, ``Ry = 0.38``,
  ``Rz = 0.39`` with ``J_xx = m (Rx b / 2)^2``, ``J_yy = m (Ry L / 2)^2``,
  ``J_zz = m (Rz (b + L) / 4)^2``, span ``b = 1.68 m`` and an assumed fuselage length
  ``L = 1.15 m``.
* The **heavy** aircraft (2.54 kg) is the same airframe plus 1.34 kg of batteries, bigger motor
  and ballast, packed at the centre of mass as a 0.15 m x 0.08 m x 0.06 m box.
* ``J_xz = 0``: body axes taken as principal axes (symmetric foam airframe, no data).

Cross-check: ROSflight's Skyhunter 1800 mm (2.28 kg, 1.795 m span; rosflight/rosflight_ros_pkgs,
``rosflight_sim/params/skyhunter_dynamics.yaml``) lists ``J = 0.141, 0.208, 0.293`` kg m^2, about
2-4 times our heavy values; its authors flag those numbers as unchecked, and the Aerosonde of
Beard & McLain (appendix E), scaled by ``m b^2``, gives 0.052, 0.072, 0.111 kg m^2, close to ours.
"""

from __future__ import annotations

import dataclasses
import math

from simulation.errors import SimulationParameterError
from simulation.plant.airframe import FOAM_168, Airframe
from simulation.plant.params import AircraftParams, GroundStationParams, PlantParams

__all__ = ["PRESETS", "aircraft_preset", "plant_preset", "LIGHT", "HEAVY", "CUSTOM_LIMITS",
           "CUSTOM_WING_LOADING_LIMITS", "custom_aircraft", "custom_plant", "scaled_inertias",
           "GROUND_STATIONS", "ground_station_preset"]

_SPAN_M = 1.68
_FUSELAGE_LENGTH_M = 1.15
_RX, _RY, _RZ = 0.25, 0.38, 0.39
_AIRFRAME_MASS_KG = 1.2
_BOX_M = (0.15, 0.08, 0.06)


def scaled_inertias(mass_kg: float, scale: float = 1.0) -> tuple[float, float, float]:
    """J_xx, J_yy, J_zz [kg m^2]: Roskam radii for the 1.2 kg airframe, plus a box at the CG.

    ``scale``: the airframe's size against the 1.68 m one (a custom aircraft, see
    :func:`custom_aircraft`): span, fuselage and box lengths scale by it, the bare airframe's
    mass by its square (the same foam per wing area); a total mass below that is all airframe.
    """
    m0 = min(_AIRFRAME_MASS_KG * scale**2, mass_kg)
    span, length = _SPAN_M * scale, _FUSELAGE_LENGTH_M * scale
    jxx = m0 * (_RX * span / 2.0) ** 2
    jyy = m0 * (_RY * length / 2.0) ** 2
    jzz = m0 * (_RZ * (span + length) / 4.0) ** 2
    extra = mass_kg - m0
    a, b, c = (scale * d for d in _BOX_M)
    jxx += extra * (b * b + c * c) / 12.0
    jyy += extra * (a * a + c * c) / 12.0
    jzz += extra * (a * a + b * b) / 12.0
    return jxx, jyy, jzz


def _preset(name: str, mass_kg: float, power_W: float, thrust_N: float) -> AircraftParams:
    jxx, jyy, jzz = scaled_inertias(mass_kg)
    return AircraftParams(
        name=name,
        mass_kg=mass_kg,
        inertia_xx_kgm2=jxx,
        inertia_yy_kgm2=jyy,
        inertia_zz_kgm2=jzz,
        inertia_xz_kgm2=0.0,
        propeller_power_W=power_W,
        peak_thrust_N=thrust_N,
        inertia_source="Roskam radii of gyration (1.2 kg airframe) + CG box; see presets.py",
    )


#: Table 20.2, 3.8 kg/m^2: 1.2 kg, 320 W, 8 N
LIGHT = _preset("light", 1.2, 320.0, 8.0)
#: Table 20.2, 8 kg/m^2: 2.54 kg, 600 W, 16.6 N
HEAVY = _preset("heavy", 2.54, 600.0, 16.6)

#: the presets by name; wing loading = mass / 0.317 m^2 (3.8 and 8.0 kg/m^2)
PRESETS: dict[str, AircraftParams] = {"light": LIGHT, "heavy": HEAVY}


def aircraft_preset(name: str) -> AircraftParams:
    """The aircraft preset ``name`` (``"light"`` or ``"heavy"``)."""
    try:
        return PRESETS[name]
    except KeyError:
        raise SimulationParameterError("aircraft", name, "one of " + ", ".join(PRESETS)) from None


#: the ground stations a preset can fly from. ``table-20.2``: Table 20.2 as printed (the
#: default). ``chapter-calibrated``: 1.5 kg more moving mass on the slide (3.5 kg) on 6 m rails
#: (the brake supervisor must be able to stop the heavier loaded slide from the abort speed),
#: winch 0.5 m behind them as in Table 20.2. The inference (SPEC Sect. 5): with Table 20.2 as
#: printed the heavy aircraft lifts off after 2.28 m and the light one after 0.80 m, the chapter
#: reports 2.9 m and 1.1 m; this one change matches all its take-off figures at once (measured:
#: 2.90 m and 1.08 m, heavy slide travel 4.58 m against "about 5 m", peak slide power 2.86 kW
#: against about 3 kW). The chapter does not say where that mass is
GROUND_STATIONS: dict[str, GroundStationParams] = {
    "table-20.2": GroundStationParams(),
    "chapter-calibrated": GroundStationParams(slide_mass_kg=3.5, rails_length_m=6.0,
                                              winch_x_m=-3.5),
}


def ground_station_preset(name: str) -> GroundStationParams:
    """The ground station ``name`` of :data:`GROUND_STATIONS`."""
    try:
        return GROUND_STATIONS[name]
    except KeyError:
        raise SimulationParameterError("ground_station", name,
                                       "one of " + ", ".join(GROUND_STATIONS)) from None


def plant_preset(name: str, ground_station: str = "table-20.2") -> PlantParams:
    """Plant parameters of Table 20.2 with the aircraft preset ``name`` on the ground station
    ``ground_station`` (:data:`GROUND_STATIONS`)."""
    return PlantParams(aircraft=aircraft_preset(name),
                       ground_station=ground_station_preset(ground_station))


# ---------------------------------------------------------------------------------------------
# a custom aircraft: a variation of a preset

#: what a custom aircraft may change: parameter -> (lowest, highest, unit, words). Wide enough
#: for the chapter's two aircraft and a range of foam models around them; the ground station
#: (Table 20.2) stays, so a heavy, small wing may not reach its lift-off speed on the 5 m rails
#: (a simulated outcome, not an input error).
CUSTOM_LIMITS: dict[str, tuple[float, float, str, str]] = {
    "mass_kg": (0.5, 6.0, "kg", "total mass m"),
    "wingspan_m": (1.0, 3.0, "m", "wingspan b (aspect ratio 8.9 kept: wing area S = b^2 / 8.9)"),
    "propeller_power_W": (50.0, 3000.0, "W", "peak on-board propeller power P_prop"),
    "peak_thrust_N": (1.0, 60.0, "N", "peak static thrust F_T,max"),
}
#: the custom aircraft's wing loading m / S must lie here (the presets: 3.8 and 8) [kg/m^2]
CUSTOM_WING_LOADING_LIMITS = (2.0, 15.0)


def custom_aircraft(base: str = "heavy", *, mass_kg: float | None = None,
                    wingspan_m: float | None = None, propeller_power_W: float | None = None,
                    peak_thrust_N: float | None = None) -> tuple[AircraftParams, Airframe]:
    """A custom aircraft as a variation of the preset ``base``, and its airframe.

    What is not given keeps the preset's value (wingspan: the 1.68 m airframe). The airframe
    is the 1.68 m foam model scaled geometrically to ``wingspan_m``: aspect ratio 8.9 and every
    non-dimensional aerodynamic derivative unchanged (as :mod:`simulation.plant.airframe`
    carries them over from the Skyhunter), so the wing area is ``S = b^2 / 8.9``. The inertias
    follow the presets' recipe (:func:`scaled_inertias`) at that size: Roskam's radii of gyration
    over the span and the fuselage (scaled with the span) for the bare airframe, whose mass
    scales with the wing area, and the rest of the mass as a box at the centre of mass. With
    the preset's own values this returns the preset (and ``FOAM_168``).
    """
    ref = aircraft_preset(base)
    if mass_kg is None and wingspan_m is None and propeller_power_W is None \
            and peak_thrust_N is None:
        return ref, FOAM_168
    given = {"mass_kg": mass_kg, "wingspan_m": wingspan_m,
             "propeller_power_W": propeller_power_W, "peak_thrust_N": peak_thrust_N}
    for name, value in given.items():
        if value is None:
            continue
        lo, hi, unit, _words = CUSTOM_LIMITS[name]
        if not (isinstance(value, int | float) and math.isfinite(value) and lo <= value <= hi):
            raise SimulationParameterError(name, value, f"within [{lo:g}, {hi:g}] {unit}")
    mass = ref.mass_kg if mass_kg is None else float(mass_kg)
    span = FOAM_168.span_m if wingspan_m is None else float(wingspan_m)
    airframe = FOAM_168 if span == FOAM_168.span_m else dataclasses.replace(FOAM_168,
                                                                          span_m=span)
    loading = mass / airframe.area_m2
    lo, hi = CUSTOM_WING_LOADING_LIMITS
    if not lo <= loading <= hi:
        raise SimulationParameterError(
            "mass_kg", mass, f"a wing loading m / S within [{lo:g}, {hi:g}] kg/m^2 (here "
            f"{loading:.3g} kg/m^2 with S = {airframe.area_m2:.3g} m^2)")
    jxx, jyy, jzz = scaled_inertias(mass, span / _SPAN_M)
    aircraft = dataclasses.replace(
        ref, name="custom",
        mass_kg=mass, inertia_xx_kgm2=jxx, inertia_yy_kgm2=jyy, inertia_zz_kgm2=jzz,
        propeller_power_W=ref.propeller_power_W if propeller_power_W is None
        else float(propeller_power_W),
        peak_thrust_N=ref.peak_thrust_N if peak_thrust_N is None else float(peak_thrust_N),
        inertia_source=f"custom variation of the {base} preset: Roskam radii of gyration at "
        f"span {span:g} m (airframe mass scaled with the wing area) + CG box; see presets.py")
    return aircraft, airframe


def custom_plant(base: str = "heavy", **changes: float | None) -> tuple[PlantParams, Airframe]:
    """Plant parameters of Table 20.2 with :func:`custom_aircraft` (``base``, ``changes``)."""
    aircraft, airframe = custom_aircraft(base, **changes)
    return PlantParams(aircraft=aircraft), airframe
