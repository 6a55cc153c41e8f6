"""The ``sensitivity`` kind: Morris screening of landings on both backends, the flights the
same as flown directly, the stated flight bound, and parameters checked naming the field."""

from __future__ import annotations

import pytest

from jobs import JobParamsError
from jobs.kinds import get

from .conftest import wait_finished

SMALL = {"aircraft": "heavy", "factors": ["mass", "wind"], "trajectories": 2, "flights": 1,
         "seed": 4, "chunk_points": 2}


def test_a_small_screening_job_matches_the_direct_flights(service):
    from jobs.kinds.sensitivity import screening_flights

    job = service.submit("sensitivity", SMALL)
    status = wait_finished(service, job, 240)
    assert status["status"] == "succeeded", status
    summary = status["summary"]
    assert summary["flights"] == summary["flights_planned"] == 2 * 3 * 1
    rows = {(r["output"], r["factor"]): r for r in summary["morris"]}
    assert set(rows) == {(o, f) for o in ("landed_share", "mean_x_m", "std_x_m", "std_y_m",
                                          "mean_speed_ms", "mean_sink_ms")
                         for f in ("mass", "wind")}
    assert all(rows[("landed_share", f)]["effects_used"] == 2 for f in ("mass", "wind"))
    params = get("sensitivity").validate(SMALL)
    direct, partial = screening_flights(params, 0, 6)
    stored = service.result(job).tables["flights"].sort_values(["point", "seed"])
    assert not partial
    assert stored["outcome"].tolist() == direct["outcome"].tolist()
    assert stored["touchdown_x_m"].tolist() == pytest.approx(direct["touchdown_x_m"].tolist(),
                                                             nan_ok=True)


def test_the_flight_bound_is_stated_up_front():
    params = get("sensitivity").validate({"trajectories": 4, "flights": 3})
    assert params["flights_total"] == 4 * (9 + 1) * 3
    assert sum(get("sensitivity").units(params, c) for c in get("sensitivity").plan(params)) \
        == params["flights_total"]
    with pytest.raises(JobParamsError, match="at most 2,000") as err:
        get("sensitivity").validate({"trajectories": 50, "flights": 10})
    assert err.value.field == "flights"


@pytest.mark.parametrize("params, field", [
    ({"factors": ["mass"]}, "factors"),
    ({"factors": ["mass", "warp_drive"]}, "factors"),
    ({"levels": 5}, "levels"),
    ({"ranges": {"mass": [1.2, 0.8]}}, "ranges"),
    ({"ranges": {"gust": [0.1, 2.0]}}, "ranges"),
    ({"ranges": {"lift_slope": [0.9, 1.1]}, "factors": ["mass", "wind"]}, "ranges"),
    ({"aircraft": "zeppelin"}, "aircraft"),
    ({"trajectories": 1}, "trajectories"),
])
def test_bad_parameters_name_the_field(params, field):
    with pytest.raises(JobParamsError) as err:
        get("sensitivity").validate(params)
    assert err.value.field == field


def test_a_sized_design_screens_winds_within_its_limit():
    params = get("sensitivity").validate({"design": {"wingspan": 5, "wing_loading": 6},
                                          "factors": ["mass", "wind"]})
    from jobs.kinds.simulation_params import design_setup

    limit = design_setup(params["design"])[1].max_wind_ms
    assert params["ranges"]["wind"][1] == pytest.approx(min(6.0, limit))
    with pytest.raises(JobParamsError, match="wind limit") as err:
        get("sensitivity").validate({"design": {"wingspan": 5, "wing_loading": 6},
                                     "ranges": {"wind": [0, limit + 1]}})
    assert err.value.field == "ranges"
