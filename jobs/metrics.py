"""Prometheus metrics of the job layer (``GET /metrics``, mounted by ``web/app.py``).

Every number is read from the run store at each scrape, none is kept in the process: with
several gunicorn workers and Celery workers on other hosts, whichever web process answers a
scrape gives the same figures (no multiprocess mode is needed). What is where:

- runs by kind and state: ``jobs_runs`` (``awe_jobs_active`` queued/running now,
  ``awe_jobs_finished_total`` succeeded/failed/cancelled so far);
- chunk durations and the units stored (flights, designs, points): ``jobs_chunks``, its
  ``duration_s`` (migration 0003) and ``units`` (``awe_chunk_duration_seconds``,
  ``awe_job_units_stored_total``; flights per second is the rate of the latter);
- refused submissions: ``jobs_counters``, counted by :meth:`jobs.api.JobService.submit` and the
  HTTP layer in the store, so every web process adds to one count
  (``awe_job_submissions_refused_total``);
- the oldest heartbeat of a running chunk (a worker lost with its chunk), the queue bound and
  whether the store answered (``awe_store_up``: 0 and nothing else from the store when it did
  not).

docs/jobs.md, "Metrics", lists them with the PromQL a team alerts on.
"""

from __future__ import annotations

import logging

from prometheus_client import CONTENT_TYPE_LATEST, CollectorRegistry, generate_latest
from prometheus_client.core import CounterMetricFamily, GaugeMetricFamily, HistogramMetricFamily
from sqlalchemy import case, func, select
from sqlalchemy.exc import SQLAlchemyError

import jobs.kinds as kinds_module

from .store import FINAL_STATES, now

__all__ = ["StoreCollector", "render", "BUCKETS", "CONTENT_TYPE_LATEST", "REFUSED"]

log = logging.getLogger("jobs.metrics")

#: the chunk-duration histogram's upper bounds [s]: a test chunk takes milliseconds, a
#: campaign's chunk of flights tens of seconds, a study's chunk minutes
BUCKETS = (0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 30.0, 60.0, 120.0, 300.0, 600.0, 1800.0, 3600.0)
#: the store counter of refused submissions (labels: reason, kind)
REFUSED = "submissions_refused"
ACTIVE_STATES = ("queued", "running")


class StoreCollector:
    """A prometheus_client collector over one :class:`~jobs.api.JobService`'s store."""

    def __init__(self, service):
        self.service = service

    def collect(self):
        try:
            families = self._families()
            up = 1.0
        except SQLAlchemyError as err:  # the scrape answers; awe_store_up says what is wrong
            log.warning("metrics: the run store did not answer: %s", str(err).splitlines()[0])
            families, up = [], 0.0
        yield GaugeMetricFamily("awe_store_up", "1 when the run store answered this scrape, "
                                "else 0 (and no other store figure)", value=up)
        limit = getattr(self.service, "max_active", 0)
        if limit:
            yield GaugeMetricFamily("awe_jobs_active_limit", "MAX_ACTIVE_JOBS: queued and "
                                    "running jobs beyond it are refused (429)", value=limit)
        yield from families

    def _families(self) -> list:
        store = self.service.store
        runs, chunks = store.runs, store.chunks
        known = set(kinds_module.names())
        with store.engine.connect() as conn:
            by_state = conn.execute(select(runs.c.kind, runs.c.status, func.count())
                                    .group_by(runs.c.kind, runs.c.status)).all()
            # per run first (the chunks' primary key order), then per kind: half the time
            # of joining every chunk to its run
            timed = chunks.c.duration_s.is_not(None)
            per_run = select(
                chunks.c.run_id.label("run_id"), func.sum(chunks.c.units).label("units"),
                func.sum(case((timed, 1), else_=0)).label("n"),
                func.sum(func.coalesce(chunks.c.duration_s, 0.0)).label("seconds"),
                *(func.sum(case((chunks.c.duration_s <= b, 1), else_=0)).label(f"b{i}")
                  for i, b in enumerate(BUCKETS))).where(
                chunks.c.state.in_(("done", "partial"))).group_by(chunks.c.run_id).subquery()
            per_kind = conn.execute(select(
                runs.c.kind, runs.c.unit_name, func.sum(per_run.c.units),
                func.sum(per_run.c.n), func.sum(per_run.c.seconds),
                *(func.sum(per_run.c[f"b{i}"]) for i in range(len(BUCKETS))))
                .select_from(per_run.join(runs, runs.c.id == per_run.c.run_id))
                .group_by(runs.c.kind, runs.c.unit_name)).all()
            oldest = conn.execute(select(func.min(func.coalesce(
                chunks.c.heartbeat_at, chunks.c.started_at))).where(
                chunks.c.state == "running")).scalar_one_or_none()
        refused = store.counter_values(REFUSED)

        active = GaugeMetricFamily("awe_jobs_active", "jobs queued or running now, by kind "
                                   "and state", labels=["kind", "state"])
        finished = CounterMetricFamily("awe_jobs_finished", "jobs finished so far, by kind "
                                       "and final state", labels=["kind", "state"])
        counts = {(k, s): int(n) for k, s, n in by_state}
        for kind in sorted(known | {k for k, _ in counts}):
            for state in ACTIVE_STATES:
                active.add_metric([kind, state], counts.get((kind, state), 0))
            for state in FINAL_STATES:
                finished.add_metric([kind, state], counts.get((kind, state), 0))

        units = CounterMetricFamily("awe_job_units_stored", "units of work stored (flights, "
                                    "designs, points: the kind's unit), by kind",
                                    labels=["kind", "unit"])
        durations = HistogramMetricFamily("awe_chunk_duration_seconds", "seconds from a "
                                          "chunk's claim to its results' commit, by kind",
                                          labels=["kind"])
        per = {}
        for kind, unit, total, n, seconds, *cumulative in per_kind:
            units.add_metric([kind, unit], float(total or 0.0))
            n0, s0, c0 = per.get(kind, (0, 0.0, [0] * len(BUCKETS)))
            per[kind] = (n0 + int(n or 0), s0 + float(seconds or 0.0),
                         [a + int(b or 0) for a, b in zip(c0, cumulative, strict=True)])
        for kind in sorted(per):  # the kinds that have stored a chunk
            n, seconds, cumulative = per[kind]
            durations.add_metric([kind], [(_le(b), c) for b, c in zip(BUCKETS, cumulative,
                                                                       strict=True)]
                                 + [("+Inf", n)], sum_value=seconds)

        refusals = CounterMetricFamily("awe_job_submissions_refused", "job submissions "
                                       "refused, by reason (queue_full: 429; bad_params, "
                                       "bad_request: 400 or 413; backend_unavailable: 503) "
                                       "and kind", labels=["reason", "kind"])
        for labels, value in refused:
            refusals.add_metric([labels.get("reason", ""), labels.get("kind", "")], value)

        age = 0.0 if oldest is None else max(0.0, (now() - oldest).total_seconds())
        heartbeat = GaugeMetricFamily("awe_chunk_heartbeat_age_max_seconds", "seconds since "
                                      "the oldest heartbeat of a running chunk (0: none "
                                      "running); a worker beats every 5 s", value=age)
        return [active, finished, units, durations, refusals, heartbeat]


def _le(bound: float) -> str:
    return repr(float(bound))


def render(service) -> tuple[bytes, str]:
    """The exposition text of ``service``'s metrics and its content type."""
    registry = CollectorRegistry(auto_describe=False)
    registry.register(StoreCollector(service))
    return generate_latest(registry), CONTENT_TYPE_LATEST
