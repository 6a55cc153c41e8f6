"""Running one chunk of a run, the same code under every backend.

:func:`execute_chunk` is what an embedded worker process and a Celery task both call. It is safe
to call twice for the same chunk (a redelivery): a final chunk is not run again, and the store keeps
the first result. After each chunk it tries to finish the run (:func:`try_finish`), which only
succeeds once every chunk is final, and only once.
"""

from __future__ import annotations

import contextlib
import logging
import os
import socket
import threading
import time
import traceback

from sqlalchemy.exc import OperationalError

import jobs.kinds as kinds_module

from .kinds import ChunkOutput, JobFailed
from .logsetup import event
from .store import CHUNK_FINAL, FINAL_STATES, Store, now

__all__ = ["execute_chunk", "try_finish", "store_for", "fail_run", "await_dependencies",
           "lower_priority", "WORKER_NICE"]

log = logging.getLogger("jobs.worker")

#: seconds between two looks at the cancel flag in the store, between progress writes, and
#: between two heartbeats of a running chunk
CANCEL_POLL_S = 0.2
PROGRESS_WRITE_S = 0.5
HEARTBEAT_S = 5.0
#: a chunk waited on whose worker has not beaten for this long is run by the waiting worker
#: (its worker died, or its message sits behind the waiting chunk in the queue); six missed
#: heartbeats, so a busy but live worker is never second-guessed
DEPENDENCY_STALE_S = 6 * HEARTBEAT_S
DEPENDENCY_POLL_S = 0.1

_STORES: dict[tuple[str, str | None], Store] = {}

#: the CPU priority (niceness, 0-19) of a worker process: ``JOBS_WORKER_NICE``, default 10. The
#: flights then take the cores only when nothing else wants them: a web process on the same
#: machine (``make run``'s, or gunicorn beside Celery workers) keeps about nine tenths of a
#: core while both cores fly (the kernel's weights: 1024 at nice 0, 110 at nice 10). The
#: flights are the same, only scheduled later.
WORKER_NICE = 10


def lower_priority() -> int:
    """Lower this process's CPU priority to ``JOBS_WORKER_NICE`` (never raise it: a worker
    started at a higher niceness keeps it); returns the niceness now in force. Called once in
    each worker process before it runs a chunk (the threads it starts later inherit it)."""
    text = os.environ.get("JOBS_WORKER_NICE", "").strip()
    try:
        wanted = int(text) if text else WORKER_NICE
    except ValueError:
        log.warning("JOBS_WORKER_NICE=%r is not a whole number from 0 to 19; using %d", text,
                    WORKER_NICE)
        wanted = WORKER_NICE
    wanted = max(0, min(19, wanted))
    current = os.getpriority(os.PRIO_PROCESS, 0)
    if wanted > current:
        os.setpriority(os.PRIO_PROCESS, 0, wanted)
    return os.getpriority(os.PRIO_PROCESS, 0)


def store_for(url: str | None = None, schema: str | None = None) -> Store:
    """One Store per (url, schema) per process."""
    store = Store(url, schema) if (url, schema) not in _STORES else _STORES[(url, schema)]
    _STORES[(url, schema)] = store
    return store


def _worker_name() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


def _message(done: float, total: int, unit: str, suffix: str = "") -> str:
    text = f"{int(done):,} / {total:,} {unit}"
    return f"{text}, {suffix}" if suffix else text


def fail_run(store: Store, run_id: str, kind: str, error: str) -> None:
    """Mark the run failed and, the first time, log its ``job_finished`` event like a run that
    succeeded or was cancelled (the failure's chunk event says why)."""
    if store.fail(run_id, error):
        event(log, "job_finished", logging.WARNING, run=run_id, kind=kind, status="failed",
              error=error[:200])


def execute_chunk(store: Store, run_id: str, index: int) -> str:
    """Run chunk ``index`` of run ``run_id`` and store its results; returns what happened."""
    run = store.get_run(run_id)
    if run is None:
        return "unknown run"
    if run.status in FINAL_STATES:
        return f"run {run.status}"
    if run.cancel_requested:
        store.skip_unstarted_chunks(run_id, run.n_chunks)
        store.skip_chunk(run_id, index)  # a redelivered chunk whose worker died
        try_finish(store, run_id)
        return "cancelled before start"
    if not store.claim_chunk(run_id, index, _worker_name()):
        try_finish(store, run_id)
        return "already final"
    try:
        kind = kinds_module.get(run.kind)
        chunk = kind.plan(run.params)[index]
    except Exception as err:  # a kind this worker does not know, or a stale plan
        fail_run(store, run_id, run.kind,
              f"cannot run chunk {index} of a {run.kind!r} run here: {err}")
        store.skip_chunk(run_id, index)
        return "failed"
    store.mark_running(run_id, _message(run.units_done, run.units_total, run.unit_name))
    started = time.monotonic()
    event(log, "chunk_started", run=run_id, chunk=index, kind=run.kind, worker=_worker_name())

    last_check = [0.0, False]
    last_beat = [time.monotonic()]

    def should_cancel() -> bool:
        t = time.monotonic()
        if t - last_beat[0] >= HEARTBEAT_S:
            last_beat[0] = t
            store.heartbeat(run_id, index)
        if t - last_check[0] >= CANCEL_POLL_S:
            last_check[0] = t
            current = store.get_run(run_id)
            last_check[1] = current is None or current.cancel_requested or current.finished
        return last_check[1]

    last_progress = [0.0]

    def progress(done: float) -> None:
        # one-chunk runs report progress inside the chunk; many-chunk runs count whole chunks
        if run.n_chunks != 1:
            return
        t = time.monotonic()
        if t - last_progress[0] >= PROGRESS_WRITE_S:
            last_progress[0] = t
            store.set_progress(run_id, float(done), _message(done, run.units_total,
                                                             run.unit_name))

    try:
        if kind.depends_on is None:
            output = kind.run_chunk(run.params, chunk, progress, should_cancel)
        else:
            with _beating(store, run_id, index):  # its own heartbeat while it runs others
                results = await_dependencies(store, run_id,
                                             kind.depends_on(run.params, index), should_cancel)
            if results is None:  # cancelled (or a dependency skipped) while waiting
                store.skip_chunk(run_id, index)
                try_finish(store, run_id)
                return "cancelled while waiting"
            output = kind.run_chunk(run.params, chunk, progress, should_cancel, results)
    except OperationalError:
        # the store did not answer (restarting, a full disk) while the chunk ran: not the
        # run's failure; the backend runs the chunk again (stored once) once it answers
        raise
    except JobFailed as err:
        event(log, "chunk_failed", logging.WARNING, run=run_id, chunk=index, error=str(err))
        fail_run(store, run_id, run.kind, str(err))
        store.skip_chunk(run_id, index)
        return "failed"
    except Exception as err:
        log.error("run %s chunk %d raised:\n%s", run_id, index, traceback.format_exc(),
                  extra={"event": "chunk_failed", "run": run_id, "chunk": index})
        fail_run(store, run_id, run.kind, f"chunk {index}: {type(err).__name__}: {err}")
        store.skip_chunk(run_id, index)
        return "failed"
    if not isinstance(output, ChunkOutput):
        fail_run(store, run_id, run.kind,
              f"chunk {index}: the {run.kind!r} runner returned {type(output)!r}")
        store.skip_chunk(run_id, index)
        return "failed"
    stored = store.complete_chunk(run_id, index, tables=output.tables, summary=output.summary,
                                  units=output.units, partial=output.partial)
    event(log, "chunk_finished", run=run_id, chunk=index, stored=stored,
          state="partial" if output.partial else "done", units=output.units,
          seconds=round(time.monotonic() - started, 3))
    try_finish(store, run_id)
    return "stored" if stored else "duplicate"


def await_dependencies(store: Store, run_id: str, indices: list[int],
                       should_cancel) -> dict[int, dict] | None:
    """The summaries of chunks ``indices`` once every one is stored, or None when the run is
    cancelled meanwhile or one of them was skipped.

    A chunk waited on that no live worker holds (never claimed, or its heartbeat older than
    :data:`DEPENDENCY_STALE_S`) is run here: the waiting worker never waits on a dead one, and
    a chunk queued behind it cannot deadlock it. Running it twice is harmless (stored once)."""
    wanted = sorted(set(int(i) for i in indices))
    while True:
        run = store.get_run(run_id)
        if run is None or run.finished or run.cancel_requested:
            return None  # failed, cancelled or gone: nothing more to wait for
        rows = store.chunks_by_index(run_id, wanted)
        pending = [i for i in wanted if rows.get(i, {}).get("state") not in CHUNK_FINAL]
        if not pending:
            # a skipped or partial dependency: the run was cancelled, or failed
            if any(rows[i]["state"] != "done" for i in wanted):
                return None
            return {i: rows[i]["summary"] or {} for i in wanted}
        t = now()
        for i in pending:
            row = rows.get(i)
            beat = row and (row["heartbeat_at"] or row["started_at"])
            if row is None or beat is None or (t - beat).total_seconds() > DEPENDENCY_STALE_S:
                execute_chunk(store, run_id, i)
                break
        else:
            if should_cancel():
                return None
            time.sleep(DEPENDENCY_POLL_S)


@contextlib.contextmanager
def _beating(store: Store, run_id: str, index: int):
    """Beat chunk ``index``'s heartbeat every HEARTBEAT_S from a thread while the body runs
    (a chunk waiting on, or running, its dependencies is alive)."""
    stop = threading.Event()

    def beat() -> None:
        while not stop.wait(HEARTBEAT_S):
            try:
                store.heartbeat(run_id, index)
            except Exception:  # a missed beat is not fatal; the next one may pass
                log.debug("heartbeat of run %s chunk %d failed", run_id, index, exc_info=True)

    thread = threading.Thread(target=beat, daemon=True, name=f"beat-{run_id[:8]}-{index}")
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join(HEARTBEAT_S + 1.0)


def try_finish(store: Store, run_id: str) -> str | None:
    """Finish the run if every chunk is final: succeeded, or cancelled (partial when some units
    were done). Returns the new status, or None when the run is not ready or already finished."""
    run = store.get_run(run_id)
    if run is None or run.finished:
        return None
    counts = store.chunk_counts(run_id)
    final = sum(counts.get(s, 0) for s in ("done", "partial", "skipped"))
    if final < run.n_chunks:
        if run.n_chunks > 1:  # many-chunk progress: whole chunks
            done = store.units_done(run_id)
            store.set_progress(run_id, None, _message(done, run.units_total, run.unit_name))
        return None
    kind = kinds_module.get(run.kind)
    rows = store.chunk_rows(run_id)
    summaries = [r["summary"] or {} for r in rows if r["state"] in ("done", "partial")]
    complete = counts.get("done", 0) == run.n_chunks
    units_done = store.units_done(run_id)
    try:
        summary = kind.summarize(run.params, summaries,
                                 lambda name: store.load_table(run_id, name))
        tables = {}
        if isinstance(summary, ChunkOutput):  # a kind whose summary is a table too
            summary, tables = summary.summary, summary.tables
    except Exception as err:
        log.error("run %s summary raised:\n%s", run_id, traceback.format_exc())
        fail_run(store, run_id, run.kind, f"summary: {type(err).__name__}: {err}")
        return "failed"
    if complete:
        status, partial = "succeeded", False
        message = _message(run.units_total, run.units_total, run.unit_name)
    else:
        status, partial = "cancelled", units_done > 0
        message = _message(units_done, run.units_total, run.unit_name,
                           "cancelled" + (", partial results kept" if partial else ""))
    if store.finish(run_id, status, summary, partial, message, units_done, tables=tables):
        event(log, "job_finished", run=run_id, kind=run.kind, status=status, partial=partial,
              units=units_done)
        return status
    return None
