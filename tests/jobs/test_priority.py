"""The worker processes fly at a lower CPU priority than the web process (issue 28, "Load"):
niceness 10 by default (``JOBS_WORKER_NICE``), under the embedded backend and under Celery."""

from __future__ import annotations

import os
import time

from jobs import JobService
from jobs.backends import EmbeddedBackend
from jobs.store import Store
from jobs.worker import WORKER_NICE, lower_priority

from .conftest import wait_finished


def _nice(pid: int) -> int:
    return os.getpriority(os.PRIO_PROCESS, pid)


def test_embedded_workers_run_at_the_worker_niceness(tmp_path, monkeypatch):
    for wanted in (None, "15"):
        if wanted is None:
            monkeypatch.delenv("JOBS_WORKER_NICE", raising=False)
        else:
            monkeypatch.setenv("JOBS_WORKER_NICE", wanted)
        store = Store(f"sqlite:///{tmp_path}/runs-{wanted}.sqlite")
        backend = EmbeddedBackend(store, workers=2)
        service = JobService(store, backend)
        try:
            job = service.submit("selftest_campaign", {"flights": 4, "chunk_flights": 1,
                                                       "sleep_ms": 50})
            assert wait_finished(service, job, 60)["status"] == "succeeded"
            expected = max(_nice(0), int(wanted or WORKER_NICE))
            # a worker the pool has just started may not have run its initialiser yet: each
            # reaches the worker niceness once it has (within a few seconds)
            deadline = time.monotonic() + 15.0
            while True:
                pids = [p.pid for p in backend._pool._processes.values()]
                if (pids and all(_nice(pid) == expected for pid in pids)) \
                        or time.monotonic() > deadline:
                    break
                time.sleep(0.1)
            assert pids and all(_nice(pid) == expected for pid in pids), \
                [(pid, _nice(pid)) for pid in pids]
            assert _nice(0) < expected  # the web (here: the test) process keeps its priority
        finally:
            service.close()


def test_celery_workers_run_at_the_worker_niceness(celery_cluster):
    for proc in celery_cluster.workers.values():
        assert _nice(proc.pid) == max(WORKER_NICE, _nice(0)), proc.pid


def test_lower_priority_never_raises_it_and_reads_bad_values_as_the_default(monkeypatch):
    """In a child process, so that the test process keeps its own priority."""
    import multiprocessing

    ctx = multiprocessing.get_context("fork")
    for value, wanted in (("abc", WORKER_NICE), ("-5", max(0, _nice(0))), ("40", 19)):
        monkeypatch.setenv("JOBS_WORKER_NICE", value)
        queue = ctx.Queue()
        child = ctx.Process(target=lambda q: q.put(lower_priority()), args=(queue,))
        child.start()
        got = queue.get(timeout=30)
        child.join(10)
        assert got == max(wanted, _nice(0)), (value, got)
