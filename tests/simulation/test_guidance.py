"""High-level laws (Eqs. 20.15-20.21), way points and the phase machine."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simulation.control.guidance import (
    Guidance,
    GuidanceGains,
    Waypoint,
    WaypointList,
    alignment_yaw_rate,
    ground_path_angle,
    heading_reference,
    path_angle,
    path_angle_reference,
    pitch_rate_reference,
)
from simulation.control.phases import ALLOWED, Phase, PhaseError, PhaseMachine
from simulation.errors import SimulationParameterError
from simulation.plant import hybrid as H


def test_path_angles_chapter_sign():
    # climbing at 5 deg with alpha 2 deg: theta = 7 deg, gamma = alpha - theta = -5 deg
    u, w = math.cos(math.radians(2)), math.sin(math.radians(2))
    assert path_angle(u, w, math.radians(7)) == pytest.approx(math.radians(-5))
    assert ground_path_angle(10.0, 0.0, -1.0, 5.0) == pytest.approx(math.atan2(-1.0, 10.0))
    assert ground_path_angle(1.0, 0.0, -1.0, 5.0) == pytest.approx(math.atan2(-1.0, 5.0))
    # the way point 30 m up (Z down) and 250 m ahead asks for a climb
    assert path_angle_reference(-30.0, 0.0, 250.0) == pytest.approx(math.atan(-30 / 250))
    # below the reference path (gamma_ref < gamma): pitch up
    assert pitch_rate_reference(1.0, -0.1, 0.0) == pytest.approx(0.1)


def test_ground_path_angle_equals_eq_20_16_wings_level():
    x = np.zeros(H.NX)
    x[H.X_THETA], x[H.X_U], x[H.X_W] = 0.2, 14.0, 0.5
    vx, vy, vz = H.ground_velocity(x)
    assert ground_path_angle(vx, vy, vz, 5.0) == pytest.approx(path_angle(14.0, 0.5, 0.2))


def test_heading_and_alignment():
    assert heading_reference(0.0, 10.0, 0.0, 0.0) == pytest.approx(math.pi / 2)
    assert heading_reference(-10.0, 0.0, 0.0, 0.0) == pytest.approx(math.pi)
    # right of the rails' axis (Y > 0) on the approach: yaw left
    assert alignment_yaw_rate(1.0, 100.0, 5.0) == pytest.approx(-math.atan(0.05))
    assert alignment_yaw_rate(1.0, -100.0, 5.0) == pytest.approx(math.atan(0.05))


def test_heading_reference_is_filtered_and_limited():
    g = Guidance(GuidanceGains(heading_filter_s=1.0, max_heading_error_rad=0.5))
    x = np.zeros(H.NX)
    x[H.X_U] = 14.0
    g.reset(0.0, 0.0)
    out = g.update(x, Waypoint(0.0, 100.0, 0.0), 0.04)  # way point 90 deg to the right
    assert 0.0 < out.psi_ref < 0.1  # filtered: one tick moves it by dt / (tau + dt)
    for _ in range(200):
        out = g.update(x, Waypoint(0.0, 100.0, 0.0), 0.04)
    assert out.psi_ref == pytest.approx(0.5)  # limited error about the measured heading


def test_pitch_reference_anti_windup():
    g = Guidance(GuidanceGains(max_pitch_lead_rad=0.15))
    x = np.zeros(H.NX)
    x[H.X_U] = 14.0
    g.reset(0.0, 0.0)
    for _ in range(500):
        out = g.update(x, Waypoint(100.0, 0.0, -100.0), 0.04)
    assert out.theta_ref == pytest.approx(0.15)


def test_waypoints_switch_by_proximity():
    wps = WaypointList([Waypoint(10.0, 0.0, 0.0, 2.0), Waypoint(20.0, 0.0, 0.0, 2.0)])
    assert not wps.update(5.0, 0.0, 0.0)
    assert wps.update(9.0, 0.5, 0.5) and wps.active.x_m == 20.0
    assert wps.update(19.0, 0.0, 0.0) and wps.finished
    with pytest.raises(SimulationParameterError):
        WaypointList([])


def test_phase_machine():
    m = PhaseMachine()
    m.go(0.3, Phase.CLIMB, "lift-off")
    m.go(17.0, Phase.PATTERN, "way point")
    with pytest.raises(PhaseError):
        m.go(18.0, Phase.TOUCHDOWN, "skip the approach")
    assert [h[2] for h in m.history] == [Phase.CLIMB, Phase.PATTERN]
    # every phase can end the run, and the landing has its go-around
    assert all(Phase.DONE in ALLOWED[p] for p in Phase if p is not Phase.DONE)
    assert Phase.GO_AROUND in ALLOWED[Phase.FINAL] and Phase.PATTERN in ALLOWED[Phase.GO_AROUND]
