"""Dryden turbulence: intensities and autocorrelation against the MIL-F-8785C closed forms."""

import numpy as np
import pytest

from simulation.plant.dryden import DrydenTurbulence, dryden_autocorrelation, dryden_scales


def test_scales_follow_the_low_altitude_formulas():
    scales, sigmas = dryden_scales(30.0, 6.0)
    h = 30.0 / 0.3048
    base = 0.177 + 0.000823 * h
    assert scales[2] == pytest.approx(30.0)
    assert scales[0] == pytest.approx(h / base**1.2 * 0.3048)
    assert sigmas[2] == pytest.approx(0.6)
    assert sigmas[0] == pytest.approx(0.6 / base**0.4) and sigmas[0] > sigmas[2]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_generated_turbulence_has_the_dryden_autocorrelation(seed):
    model = DrydenTurbulence(altitude_m=20.0, airspeed_ms=15.0)
    dt, n = 0.05, 400_000
    w = model.table(np.arange(n) * dt, 6.0, np.random.default_rng(seed))
    scales, sigmas = dryden_scales(20.0, 6.0)
    for axis in range(3):
        x = w[:, axis]
        T = scales[axis] / 15.0
        # the record holds n dt / T ~ 10^4 correlation times: a few % statistical error
        assert x.std() == pytest.approx(sigmas[axis], rel=0.06)
        for lag_s in (0.5 * T, T, 2 * T):
            k = int(round(lag_s / dt))
            sample = np.mean(x[:-k] * x[k:])
            expected = dryden_autocorrelation(k * dt, scales[axis], sigmas[axis], 15.0, axis == 0)
            assert sample == pytest.approx(expected, abs=0.06 * sigmas[axis] ** 2)


def test_same_seed_same_table_and_zero_wind_uses_the_floor():
    model = DrydenTurbulence()
    t = np.arange(200) * 0.05
    a = model.table(t, 0.0, np.random.default_rng(7))
    b = model.table(t, 0.0, np.random.default_rng(7))
    assert np.array_equal(a, b) and np.isfinite(a).all() and a.std() > 0
    assert model.intensities(0.0)[2] == pytest.approx(0.1 * model.floor_ms)


def test_bad_parameters_are_named():
    from simulation.errors import SimulationParameterError

    with pytest.raises(SimulationParameterError, match="altitude_m"):
        DrydenTurbulence(altitude_m=-1.0)
