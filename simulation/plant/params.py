"""Parameters of the hybrid plant, as frozen dataclasses with the unit of every field.

Values without a citation are defaults of this project, documented where they are set; the cited
values of Table 20.2 live in :mod:`simulation.plant.presets`.

Frames: inertial ``(X, Y, Z)`` with the origin in the middle of the rails, ``X`` along the rails
(take-off direction), ``Z`` down (SPEC Sect. 3). The rails' top is the plane ``Z = 0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

from simulation.errors import SimulationParameterError

__all__ = [
    "GroundStationParams",
    "TetherParams",
    "AircraftParams",
    "EnvironmentParams",
    "PlantParams",
]


def _check_positive(obj: object, *names: str, allow_zero: bool = False) -> None:
    for name in names:
        value = getattr(obj, name)
        ok = value >= 0.0 if allow_zero else value > 0.0
        if not (ok and math.isfinite(value)):
            allowed = "a finite number >= 0" if allow_zero else "a finite number > 0"
            raise SimulationParameterError(f"{type(obj).__name__}.{name}", value, allowed)


@dataclass(frozen=True)
class GroundStationParams:
    """Winch (motor M1), slide drum (motor M2), slide and rails (Table 20.2)."""

    #: winch drum radius r_1 [m]
    winch_radius_m: float = 0.1
    #: slide drum radius r_2 [m]
    drum_radius_m: float = 0.1
    #: winch moment of inertia J_1 (drum and motor) [kg m^2]
    winch_inertia_kgm2: float = 0.08
    #: slide drum moment of inertia J_2 (drum and motor) [kg m^2]
    drum_inertia_kgm2: float = 0.01
    #: winch viscous friction b_1 [N m s/rad = kg m^2/s]
    winch_friction_Nms: float = 0.04
    #: slide drum viscous friction b_2 [N m s/rad = kg m^2/s]
    drum_friction_Nms: float = 0.01
    #: slide mass m_s [kg]
    slide_mass_kg: float = 2.0
    #: viscous friction of the slide on the rails c_r [kg/s = N s/m]
    rails_friction_kg_s: float = 0.6
    #: peak (saturation) torque of the winch motor M1 [N m]
    winch_peak_torque_Nm: float = 220.0
    #: peak (saturation) torque of the slide drum motor M2 [N m]
    drum_peak_torque_Nm: float = 22.0
    #: length of the rails, centred on X = 0 [m]
    rails_length_m: float = 5.0
    #: width of the rails' footprint (landing area 0.4 m x 5 m) [m]
    rails_width_m: float = 0.4
    #: X of the winch, behind the rear end of the rails; the tether runs along the rails from the
    #: winch to the pulley on the slide [m]
    winch_x_m: float = -3.0
    #: height of the aircraft's centre of mass above the rails' top when it sits on the slide [m]
    cg_height_on_slide_m: float = 0.15
    #: X offset of the aircraft's centre of mass from the slide pulley when on the slide [m]
    cg_offset_on_slide_m: float = 0.0

    def __post_init__(self) -> None:
        _check_positive(
            self,
            "winch_radius_m",
            "drum_radius_m",
            "winch_inertia_kgm2",
            "drum_inertia_kgm2",
            "slide_mass_kg",
            "winch_peak_torque_Nm",
            "drum_peak_torque_Nm",
            "rails_length_m",
            "rails_width_m",
        )
        _check_positive(
            self,
            "winch_friction_Nms",
            "drum_friction_Nms",
            "rails_friction_kg_s",
            "cg_height_on_slide_m",
            allow_zero=True,
        )
        if self.winch_x_m > -0.5 * self.rails_length_m:
            raise SimulationParameterError(
                "GroundStationParams.winch_x_m", self.winch_x_m, "behind the rails' rear end"
            )

    @property
    def rear_end_x_m(self) -> float:
        """X of the rails' rear end, where the slide starts [m]."""
        return -0.5 * self.rails_length_m

    @property
    def front_end_x_m(self) -> float:
        """X of the rails' front end, which the slide must never pass [m]."""
        return 0.5 * self.rails_length_m


@dataclass(frozen=True)
class TetherParams:
    """Straight, elastic, tension-only tether from the slide pulley to the aircraft (Table 20.2).

    The straight-tether approximation lumps a share of the tether's aerodynamic drag and weight at
    the aircraft (see :mod:`simulation.plant.tether`).
    """

    #: Young modulus E of the tether (Dyneema) [Pa]
    youngs_modulus_Pa: float = 5.3e9
    #: tether diameter d_t [m]
    diameter_m: float = 0.002
    #: tether material density (Dyneema / UHMWPE, about 970) [kg/m^3]
    density_kg_m3: float = 970.0
    #: aerodynamic drag coefficient of the tether, on its diameter [-]
    drag_coefficient: float = 1.0
    #: elongation at break; a larger strain is a tether break [-]
    breaking_elongation: float = 0.02
    #: share of the drag of the whole free tether, at the aircraft's apparent wind, lumped at
    #: the aircraft; 1/4 gives the same moment about the ground end as the distributed drag of a
    #: straight tether rotating about that end [-]
    drag_share: float = 0.25
    #: share of the free tether's weight lumped at the aircraft (1/2: a straight uniform line
    #: supported at both ends) [-]
    weight_share: float = 0.5

    def __post_init__(self) -> None:
        _check_positive(self, "youngs_modulus_Pa", "diameter_m", "breaking_elongation")
        _check_positive(self, "density_kg_m3", "drag_coefficient", allow_zero=True)
        for name in ("drag_share", "weight_share"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise SimulationParameterError(f"TetherParams.{name}", value, "within [0, 1]")

    @property
    def axial_stiffness_N(self) -> float:
        """E A, the tension per unit strain [N]."""
        return self.youngs_modulus_Pa * math.pi * 0.25 * self.diameter_m**2

    @property
    def mass_per_length_kg_m(self) -> float:
        """Linear density of the tether [kg/m]."""
        return self.density_kg_m3 * math.pi * 0.25 * self.diameter_m**2

    @property
    def breaking_tension_N(self) -> float:
        """Tension at the breaking elongation, E A eps_break [N]."""
        return self.axial_stiffness_N * self.breaking_elongation


@dataclass(frozen=True)
class AircraftParams:
    """Mass, inertia and propulsion of one preset; the airframe (aerodynamics) is shared.

    The aerodynamic model is :data:`simulation.plant.airframe.FOAM_168`; only the fields here
    differ between the ``light`` and ``heavy`` presets.
    """

    #: preset name
    name: str
    #: total mass m, constant in flight [kg]
    mass_kg: float
    #: roll moment of inertia J_xx about the centre of mass, body axes [kg m^2]
    inertia_xx_kgm2: float
    #: pitch moment of inertia J_yy [kg m^2]
    inertia_yy_kgm2: float
    #: yaw moment of inertia J_zz [kg m^2]
    inertia_zz_kgm2: float
    #: product of inertia J_xz (x forward, z down) [kg m^2]
    inertia_xz_kgm2: float
    #: peak electrical power of the on-board propeller drive [W]
    propeller_power_W: float
    #: peak static thrust of the propeller [N]
    peak_thrust_N: float
    #: propeller efficiency eta of the momentum-theory power, Eq. (20.7) [-]
    propeller_efficiency: float = 0.7
    #: propeller diameter (one 10-inch propeller, usual on 1.6-1.8 m foam models) [m]
    propeller_diameter_m: float = 0.254
    #: number of propellers of that diameter sharing the thrust (a sized design: two of
    #: diameter c / 2, as Eq. 20.7 assumes) [-]
    propeller_count: int = 1
    #: where the inertias come from
    inertia_source: str = ""

    def __post_init__(self) -> None:
        _check_positive(
            self,
            "mass_kg",
            "inertia_xx_kgm2",
            "inertia_yy_kgm2",
            "inertia_zz_kgm2",
            "propeller_power_W",
            "peak_thrust_N",
            "propeller_diameter_m",
        )
        if not (isinstance(self.propeller_count, int) and self.propeller_count >= 1):
            raise SimulationParameterError(
                "AircraftParams.propeller_count", self.propeller_count, "an integer >= 1")
        if not 0.0 < self.propeller_efficiency <= 1.0:
            raise SimulationParameterError(
                "AircraftParams.propeller_efficiency", self.propeller_efficiency, "within (0, 1]"
            )
        if self.inertia_xz_kgm2**2 >= self.inertia_xx_kgm2 * self.inertia_zz_kgm2:
            raise SimulationParameterError(
                "AircraftParams.inertia_xz_kgm2", self.inertia_xz_kgm2, "J_xz^2 < J_xx J_zz"
            )

    @property
    def propeller_disc_area_m2(self) -> float:
        """Disc area of all propellers together [m^2] (momentum theory, Eq. 20.7)."""
        return self.propeller_count * math.pi * 0.25 * self.propeller_diameter_m**2


@dataclass(frozen=True)
class EnvironmentParams:
    """Air and gravity (SPEC Sect. 3)."""

    #: air density rho [kg/m^3]
    air_density_kg_m3: float = 1.2
    #: gravitational acceleration g [m/s^2]
    gravity_m_s2: float = 9.81

    def __post_init__(self) -> None:
        _check_positive(self, "gravity_m_s2")
        _check_positive(self, "air_density_kg_m3", allow_zero=True)


@dataclass(frozen=True)
class PlantParams:
    """Everything the plant needs: ground station, tether, aircraft, environment."""

    #: the aircraft preset (mass, inertia, propulsion)
    aircraft: AircraftParams
    #: winch, slide drum, slide and rails
    ground_station: GroundStationParams = field(default_factory=GroundStationParams)
    #: the tether
    tether: TetherParams = field(default_factory=TetherParams)
    #: air density and gravity
    environment: EnvironmentParams = field(default_factory=EnvironmentParams)

    def replace(self, **changes: object) -> PlantParams:
        """A copy with whole sub-structures replaced (``dataclasses.replace``)."""
        import dataclasses

        return dataclasses.replace(self, **changes)

    def describe(self) -> dict[str, dict[str, object]]:
        """All fields, by sub-structure, for reports."""
        out: dict[str, dict[str, object]] = {}
        for f in fields(self):
            sub = getattr(self, f.name)
            out[f.name] = {g.name: getattr(sub, g.name) for g in fields(sub)}
        return out
