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

from simulation.errors import SimulationParameterError
from simulation.plant.params import AircraftParams, PlantParams

__all__ = ["PRESETS", "aircraft_preset", "plant_preset", "LIGHT", "HEAVY"]

_SPAN_M = 1.68
_FUSELAGE_LENGTH_M = 1.15
_RX, _RY, _RZ = 0.25, 0.38, 0.39
_AIRFRAME_MASS_KG = 1.2
_BOX_M = (0.15, 0.08, 0.06)


def _inertias(mass_kg: float) -> tuple[float, float, float]:
    """J_xx, J_yy, J_zz [kg m^2]: Roskam radii for the 1.2 kg airframe, plus a box at the CG."""
    m0 = _AIRFRAME_MASS_KG
    jxx = m0 * (_RX * _SPAN_M / 2.0) ** 2
    jyy = m0 * (_RY * _FUSELAGE_LENGTH_M / 2.0) ** 2
    jzz = m0 * (_RZ * (_SPAN_M + _FUSELAGE_LENGTH_M) / 4.0) ** 2
    extra = mass_kg - m0
    a, b, c = _BOX_M
    jxx += extra * (b * b + c * c) / 12.0
    jyy += extra * (a * a + c * c) / 12.0
    jzz += extra * (a * a + b * b) / 12.0
    return jxx, jyy, jzz


def _preset(name: str, mass_kg: float, power_W: float, thrust_N: float) -> AircraftParams:
    jxx, jyy, jzz = _inertias(mass_kg)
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


def plant_preset(name: str) -> PlantParams:
    """Plant parameters of Table 20.2 with the aircraft preset ``name``."""
    return PlantParams(aircraft=aircraft_preset(name))
