"""Faults: a worker killed with SIGKILL mid-campaign, an app restart with a campaign running."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from jobs import JobService
from jobs.backends import EmbeddedBackend
from jobs.store import Store, now

from .conftest import ROOT, VISIBILITY_TIMEOUT_S, wait_finished, wait_for

CAMPAIGN = {"flights": 60, "seed": 2024, "chunk_flights": 2, "sleep_ms": 40}


def _just_started(row: dict) -> bool:
    """A chunk claimed less than 0.1 s ago: a 0.3 s chunk is then surely still running."""
    return (now() - row["started_at"]).total_seconds() < 0.1


def _check_every_flight_once(service: JobService, job: str, n: int) -> None:
    status = service.status(job)
    assert status["status"] == "succeeded" and not status["partial"], status
    flights = service.result(job).tables["flights"]
    assert sorted(flights["flight_index"]) == list(range(n))
    rows = service.store.chunk_rows(job)
    assert [r["chunk_index"] for r in rows] == list(range(len(rows)))
    assert all(r["state"] == "done" for r in rows)


def test_celery_worker_killed_mid_campaign_loses_nothing(celery_cluster, celery_service):
    service = celery_service
    params = {**CAMPAIGN, "flights": 40, "sleep_ms": 150}  # 0.3 s chunks: easy to catch one
    job = service.submit("selftest_campaign", params)
    wait_for(lambda: service.status(job)["units_done"] >= 6, 60, what="campaign under way")
    pids = {str(p.pid): name for name, p in celery_cluster.workers.items()}

    def chunk_on_a_worker():
        return [(r["chunk_index"], pids[pid]) for r in service.store.chunk_rows(job)
                if r["state"] == "running" and _just_started(r)
                and (pid := r["worker"].rpartition(":")[2]) in pids]

    index, victim = wait_for(chunk_on_a_worker, 10, interval=0.01, what="a running chunk")[0]
    celery_cluster.kill(victim)  # SIGKILL mid-chunk: the chunk is neither acked nor stored
    celery_cluster.start()       # a replacement joins
    status = wait_finished(service, job, 60 + 4 * VISIBILITY_TIMEOUT_S)
    assert status["status"] == "succeeded", status
    _check_every_flight_once(service, job, 40)
    rows = service.store.chunk_rows(job)
    # the chunk the killed worker held was delivered again and stored once
    assert rows[index]["attempts"] >= 2 and rows[index]["state"] == "done"
    assert len({r["worker"] for r in rows}) >= 2  # fanned out over more than one worker


def _parent_pid(pid: str) -> str | None:
    try:
        status = open(f"/proc/{pid}/status").read()
    except OSError:
        return None
    return next((line.split()[1] for line in status.splitlines() if line.startswith("PPid:")),
                None)


def test_celery_prefork_child_killed_is_requeued(celery_cluster, celery_service):
    """A prefork worker's child dies mid-chunk: the task is rejected and requeued at once
    (task_reject_on_worker_lost), the worker starts a new child, the campaign completes."""
    service = celery_service
    name = celery_cluster.start(pool="prefork")
    main_pid = str(celery_cluster.workers[name].pid)
    try:
        job = service.submit("selftest_campaign", {**CAMPAIGN, "flights": 40, "sleep_ms": 150,
                                                   "seed": 99})

        def chunk_on_the_child():
            return [(r["chunk_index"], pid) for r in service.store.chunk_rows(job)
                    if r["state"] == "running" and _just_started(r)
                    and _parent_pid(pid := r["worker"].rpartition(":")[2]) == main_pid]

        index, child = wait_for(chunk_on_the_child, 30, interval=0.01, what="a prefork chunk")[0]
        os.kill(int(child), signal.SIGKILL)
        status = wait_finished(service, job, 60)
        assert status["status"] == "succeeded", status
        _check_every_flight_once(service, job, 40)
        assert service.store.chunk_rows(job)[index]["attempts"] >= 2
    finally:
        proc = celery_cluster.workers.pop(name)
        proc.terminate()
        proc.wait(20)


def test_embedded_worker_process_killed_mid_campaign(tmp_path):
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    backend = EmbeddedBackend(store, workers=2)
    service = JobService(store, backend)
    try:
        job = service.submit("selftest_campaign", CAMPAIGN)
        wait_for(lambda: service.status(job)["units_done"] >= 10, 60, what="campaign under way")
        running = wait_for(lambda: [r["worker"] for r in store.chunk_rows(job)
                                    if r["state"] == "running"], 10, what="a running chunk")
        pid = int(running[0].rpartition(":")[2])
        os.kill(pid, signal.SIGKILL)  # the pool breaks; the backend rebuilds it and resumes
        status = wait_finished(service, job, 60)
        assert status["status"] == "succeeded", status
        _check_every_flight_once(service, job, 60)
    finally:
        service.close()


def _spawned_children() -> set[int]:
    """This process's live worker processes (multiprocessing's spawned children; the resource
    tracker, which lives as long as this process, is left out)."""
    me, found = os.getpid(), set()
    for entry in os.scandir("/proc"):
        if not entry.name.isdigit():
            continue
        try:
            stat = open(f"/proc/{entry.name}/stat").read()
            cmdline = open(f"/proc/{entry.name}/cmdline", "rb").read()
        except OSError:
            continue
        state, ppid = stat[stat.rindex(")") + 2:].split()[:2]
        if int(ppid) == me and state != "Z" and b"spawn_main" in cmdline:
            found.add(int(entry.name))
    return found


def test_embedded_stop_ends_the_workers_at_once_and_leaves_the_run_resumable(tmp_path):
    """``JobService.stop`` (the app's Ctrl-C or SIGTERM): the worker processes end within
    seconds, mid-chunk; nothing is cancelled, the run stays unfinished and this process's, for
    the next app to resume (tests/deploy/test_make_run.py resumes it); nothing more is queued."""
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    backend = EmbeddedBackend(store, workers=2)
    service = JobService(store, backend)
    before = _spawned_children()
    try:
        job = service.submit("selftest_campaign", {**CAMPAIGN, "sleep_ms": 200})  # 12 s
        wait_for(lambda: service.status(job)["units_done"] >= 4, 60, what="campaign under way")
        workers = wait_for(lambda: len(_spawned_children() - before) >= 2 and
                           _spawned_children() - before, 30, what="the worker processes")
        started = time.monotonic()
        assert service.stop() == [job]
        assert time.monotonic() - started < 3.0
        assert not workers & _spawned_children()
        run = store.get_run(job)
        assert run.status == "running" and not run.cancel_requested
        assert run.owner == backend.owner and 4 <= run.units_done < 60
        states = [r["state"] for r in store.chunk_rows(job)]
        assert "skipped" not in states and len(states) < run.n_chunks
        with pytest.raises(RuntimeError, match="stopped"):
            backend.enqueue(job, [0])
    finally:
        service.close()


APP = textwrap.dedent("""
    import sys, time
    from jobs import JobService, kinds
    from jobs.backends import EmbeddedBackend
    from jobs.store import Store, now
    if __name__ == "__main__":
        kinds.register_selftest_kinds()
        store = Store(sys.argv[1])
        service = JobService(store, EmbeddedBackend(store, workers=2))
        print(service.submit("selftest_campaign", eval(sys.argv[2])), flush=True)
        time.sleep(600)
""")


def test_embedded_app_restart_resumes_the_campaign(tmp_path):
    """Kill the app (and its worker processes) mid-campaign; the next app finishes the run."""
    url = f"sqlite:///{tmp_path}/runs.sqlite"
    script = tmp_path / "app.py"
    script.write_text(APP)
    app = subprocess.Popen([sys.executable, str(script), url, repr(CAMPAIGN)], cwd=ROOT,
                           stdout=subprocess.PIPE, text=True, start_new_session=True,
                           env={**os.environ, "PYTHONPATH": str(ROOT)})
    job = app.stdout.readline().strip()
    store = Store(url)
    try:
        wait_for(lambda: store.get_run(job).units_done >= 10, 60, what="campaign under way")
        os.killpg(app.pid, signal.SIGKILL)  # every process of the app
        app.wait(10)
        time.sleep(0.2)
        assert store.get_run(job).status == "running"
        service = JobService(store, EmbeddedBackend(store, workers=2))  # the restarted app
        try:
            status = wait_finished(service, job, 60)
            assert status["status"] == "succeeded", status
            _check_every_flight_once(service, job, 60)
        finally:
            service.close()
    finally:
        if app.poll() is None:
            os.killpg(app.pid, signal.SIGKILL)
        store.dispose()


def test_celery_run_whose_messages_were_lost_is_resent(celery_cluster, redis_db):
    """Redis loses its data mid-campaign (restarted without persistence): every worker is gone
    and so are the messages. A status request on the stale run sends its lost chunks again."""
    import redis

    from jobs.backends import CeleryBackend

    service = JobService(celery_cluster.store, CeleryBackend(celery_cluster.app()),
                         stale_after_s=2.0)
    job = service.submit("selftest_campaign", {**CAMPAIGN, "flights": 30, "sleep_ms": 100,
                                               "seed": 5})
    wait_for(lambda: service.status(job)["units_done"] >= 4, 60, what="campaign under way")
    for name in list(celery_cluster.workers):
        celery_cluster.kill(name)
    client = redis.Redis.from_url(redis_db["url"])
    prefix = redis_db["prefix"]
    lost = [k for k in client.scan_iter(match=f"{prefix}*")
            if not k.decode().startswith(f"{prefix}_kombu.binding")]
    assert lost
    client.delete(*lost)  # the queue and the unacknowledged messages: gone
    celery_cluster.start()
    celery_cluster.start()
    done = service.store.get_run(job).units_done
    time.sleep(1.0)
    assert service.store.get_run(job).units_done == done  # nothing runs: the run is stuck
    status = wait_finished(service, job, 60)  # polling status reaps it after 2 s
    assert status["status"] == "succeeded", status
    _check_every_flight_once(service, job, 30)
