"""One vocabulary: every layer's names are those of :mod:`vocabulary`, the pages' labels keyed
by them."""

from __future__ import annotations

import vocabulary as V


def test_the_simulation_checks_against_the_vocabulary():
    from simulation import cycle
    from simulation.plant.presets import GROUND_STATIONS, PRESETS
    from simulation.result import Outcome

    assert cycle.CONTROLLERS is V.CONTROLLERS and cycle.DISTURBANCES is V.DISTURBANCES
    assert tuple(GROUND_STATIONS) == V.GROUND_STATIONS
    assert tuple(sorted(PRESETS)) == tuple(sorted(V.AIRCRAFT))
    assert set(V.OUTCOMES) <= {o.value for o in Outcome}
    assert set(V.PRECISE_CONTROLLERS) < set(V.CONTROLLERS) and V.BEST_CONTROLLER in V.CONTROLLERS


def test_the_job_kinds_are_the_vocabulary():
    from jobs import kinds

    kinds.register_selftest_kinds()
    assert set(V.JOB_KINDS) | set(V.SELFTEST_KINDS) == set(kinds.KINDS)


def test_every_page_label_dictionary_is_keyed_by_the_vocabulary():
    from pages import _campaign_core, _design_study_core, _simulate_core

    for core in (_simulate_core, _campaign_core, _design_study_core):
        assert set(core.CONTROLLERS) == set(V.CONTROLLERS), core.__name__
        assert set(core.DISTURBANCES) == set(V.DISTURBANCES), core.__name__
    assert set(_simulate_core.GROUND_STATIONS) == set(V.GROUND_STATIONS)
    # the pages add their own choices beside the presets, never drop one
    for core in (_simulate_core, _campaign_core):
        assert set(V.AIRCRAFT) <= set(core.AIRCRAFT), core.__name__
