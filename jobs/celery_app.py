"""The Celery app of the distributed backend: ``celery -A jobs.celery_app worker ...``.

Configured from the environment (the web app and every worker must agree):

- ``REDIS_URL`` (default ``redis://127.0.0.1:6379/0``): broker and result backend.
- ``JOBS_QUEUE`` (default ``awe-jobs``): the one queue chunks go to.
- ``JOBS_VISIBILITY_TIMEOUT`` (seconds, default 120): a chunk taken by a worker that dies is
  given to another worker this long after it was taken. Keep it well above the longest chunk
  (a chunk still running when it expires is delivered a second time: harmless, since results are
  stored once, but wasted work), and short enough that a lost worker costs little.
- ``JOBS_REDIS_PREFIX`` (default empty): a prefix for every Redis key (shared Redis servers,
  tests).
- ``DATABASE_URL`` / ``AWE_DB_SCHEMA`` / ``AWE_DATA_DIR``: the run store (:mod:`jobs.store`);
  with workers on several machines it must be PostgreSQL.
- ``WORKER_CONCURRENCY`` (default: the number of cores): worker processes of one
  ``celery worker`` (its ``--concurrency`` option, when given, wins).
- ``JOBS_WORKER_NICE`` (0-19, default 10): the worker processes' CPU priority
  (:func:`jobs.worker.lower_priority`).
- ``LOG_LEVEL`` / ``LOG_FORMAT``: the worker logs structured lines on stdout
  (:mod:`jobs.logsetup`); ``LOG_LEVEL`` wins over ``-l``.

Tasks acknowledge late (after the chunk is stored), are rejected and requeued when their worker
process is lost, and each worker process reserves one task at a time (prefetch multiplier 1).
"""

from __future__ import annotations

import logging
import os

from celery import Celery, Task
from celery.signals import setup_logging, worker_init, worker_process_init
from sqlalchemy.exc import OperationalError

import jobs.kinds  # noqa: F401  (registers the kinds; AWE_JOBS_SELFTEST=1 adds the test ones)

from .logsetup import configure as configure_logging
from .worker import execute_chunk, fail_run, lower_priority, store_for

__all__ = ["app", "run_chunk", "make_app"]


def make_app() -> Celery:
    redis_url = os.environ.get("REDIS_URL", "redis://127.0.0.1:6379/0")
    queue = os.environ.get("JOBS_QUEUE", "awe-jobs")
    visibility = float(os.environ.get("JOBS_VISIBILITY_TIMEOUT", "120"))
    prefix = os.environ.get("JOBS_REDIS_PREFIX", "")
    transport = {
        "visibility_timeout": visibility,
        # look for abandoned (unacknowledged, expired) tasks every few seconds, not every 100 s
        "unacked_restore_interval": max(1, min(10, int(visibility // 4))),
        "unacked_restore_throttle": 1,
    }
    if prefix:
        transport["global_keyprefix"] = prefix
    celery = Celery("jobs")
    celery.conf.update(
        broker_url=redis_url,
        result_backend=redis_url,
        result_expires=3600,
        # results live in the run store; the result backend only holds task states
        task_ignore_result=True,
        broker_transport_options=transport,
        result_backend_transport_options={"global_keyprefix": prefix} if prefix else {},
        task_default_queue=queue,
        task_acks_late=True,
        task_reject_on_worker_lost=True,
        worker_prefetch_multiplier=1,
        task_serializer="json",
        result_serializer="json",
        accept_content=["json"],
        broker_connection_retry_on_startup=True,
        worker_hijack_root_logger=False,
        worker_send_task_events=False,
    )
    if os.environ.get("WORKER_CONCURRENCY"):
        celery.conf.worker_concurrency = int(os.environ["WORKER_CONCURRENCY"])
    return celery


@setup_logging.connect
def _structured_logging(loglevel=None, **_):
    """The worker logs through :mod:`jobs.logsetup` (stdout, key=value or JSON lines)."""
    configure_logging(os.environ.get("LOG_LEVEL") or loglevel)


@worker_init.connect
@worker_process_init.connect
def _lower_priority(**_):
    """A worker (its main process, and each prefork child) flies at ``JOBS_WORKER_NICE``
    (:func:`jobs.worker.lower_priority`): a web process on the same machine keeps its share."""
    lower_priority()


app = make_app()
log = logging.getLogger("jobs.celery")


class _ChunkTask(Task):
    def on_failure(self, exc, task_id, args, kwargs, einfo):
        """Out of retries (the store kept failing): fail the run rather than leave it running."""
        try:
            run = store_for().get_run(args[0])
            fail_run(store_for(), args[0], run.kind if run else "?",
                     f"chunk {args[1]}: {type(exc).__name__}: {exc}")
        except Exception:  # the store is still down: nothing more to do here
            log.exception("could not mark run %s failed", args[0])


#: a chunk whose store did not answer (PostgreSQL restarting) runs again after up to 1, 2, 4 ...
#: 60 s: 20 tries (about 15 minutes) ride out
#: a restart or an outage of several minutes before its run is failed
STORE_RETRIES = 20


@app.task(name="jobs.run_chunk", bind=True, base=_ChunkTask, autoretry_for=(OperationalError,),
          retry_backoff=True, retry_backoff_max=60, retry_jitter=False,
          max_retries=STORE_RETRIES)
def run_chunk(self, run_id: str, index: int) -> str:
    """Run one chunk of a run and store it (idempotent: a redelivered chunk is stored once)."""
    return execute_chunk(store_for(), run_id, index)
