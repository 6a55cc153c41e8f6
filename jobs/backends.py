"""Where chunks run: the embedded process pool, Celery, or inline (tests and scripts).

A backend has a ``name`` and ``enqueue(run_id, chunk_indices)``; chunks are handed over in
submission order, and each backend runs them first in, first out:

- **embedded** (``JOBS_BACKEND=embedded``, the default): a ``ProcessPoolExecutor`` with the spawn
  start method and at most one process per core (``JOBS_WORKERS`` caps it lower). Chunks are
  queued in the app process; a run interrupted by an app restart (its owner process is gone) is
  resumed by the next app's backend (:meth:`EmbeddedBackend.recover`), and a pool broken by a
  killed worker process is rebuilt and its runs' unfinished chunks queued again.
- **celery** (``JOBS_BACKEND=celery``): one Celery task per chunk on one Redis queue
  (:mod:`jobs.celery_app`); any number of workers on any machines share the run store.
- **inline**: runs each chunk in the calling thread at submission (``run=True``), or only records
  it (``run=False``; :meth:`InlineBackend.drain` runs what was recorded).
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import socket
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool

from sqlalchemy.exc import OperationalError

from .store import CHUNK_FINAL, Store
from .worker import execute_chunk, fail_run, lower_priority, store_for

__all__ = ["EmbeddedBackend", "CeleryBackend", "InlineBackend", "backend_from_env"]

log = logging.getLogger("jobs.backends")
#: how often a chunk the store refused is run again before its run is failed (1 + 2 + 4 ...
#: up to 60 s apart: about 10 minutes in all)
STORE_RETRIES = 14


def _init_embedded_worker(kind_names: list[str]) -> None:
    import signal

    import jobs.kinds as kinds

    # Ctrl-C in the terminal reaches the whole process group: the app (or the CLI) cancels
    # its jobs; a worker that died of it mid-chunk would leave the chunk claimed for ever
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # the web process beside it stays responsive while every core flies
    lower_priority()

    if "selftest_campaign" in kind_names:
        kinds.register_selftest_kinds()


def _embedded_chunk(url: str, schema: str | None, run_id: str, index: int) -> str:
    return execute_chunk(store_for(url, schema), run_id, index)


def _owner_alive(owner: str) -> bool:
    host, _, pid = owner.rpartition(":")
    if host != socket.gethostname() or not (pid.isascii() and pid.isdigit()):
        return True  # another machine's process: not ours to judge
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class EmbeddedBackend:
    """Worker processes the app starts itself: at most one per core."""

    name = "embedded"

    def __init__(self, store: Store, workers: int | None = None, recover: bool = True):
        cores = os.cpu_count() or 1
        wanted = workers or int(os.environ.get("JOBS_WORKERS") or cores)
        self.workers = max(1, min(wanted, cores))
        self.store = store
        self.owner = f"{socket.gethostname()}:{os.getpid()}"
        self._pool: ProcessPoolExecutor | None = None
        self._lock = threading.Lock()
        self._closed = False
        #: (run, chunk) -> the tries that failed on the store (:meth:`_retry_later`)
        self._store_tries: dict[tuple[str, int], int] = {}
        if recover:
            self.recover()

    def _get_pool(self) -> ProcessPoolExecutor:
        with self._lock:
            if self._closed:
                raise RuntimeError("the embedded job backend has stopped (the app is ending)")
            if self._pool is None:
                import jobs.kinds as kinds

                self._pool = ProcessPoolExecutor(
                    max_workers=self.workers, mp_context=multiprocessing.get_context("spawn"),
                    initializer=_init_embedded_worker, initargs=(sorted(kinds.KINDS),))
            return self._pool

    def enqueue(self, run_id: str, indices) -> None:
        pool = self._get_pool()
        for i in indices:
            try:
                future = pool.submit(_embedded_chunk, self.store.url, self.store.schema,
                                     run_id, int(i))
            except BrokenProcessPool:
                self._rebuild(pool)
                return
            future.add_done_callback(
                lambda f, p=pool, r=run_id, c=int(i): self._done(f, p, r, c))

    def _done(self, future, pool, run_id: str = "", index: int = -1) -> None:
        if future.cancelled():
            return
        err = future.exception()
        if isinstance(err, BrokenProcessPool):
            threading.Thread(target=self._rebuild, args=(pool,), daemon=True).start()
        elif isinstance(err, OperationalError):
            self._retry_later(run_id, index, err)
        elif err is not None:
            log.error("embedded chunk raised: %r", err)

    def _retry_later(self, run_id: str, index: int, err: Exception) -> None:
        """The store did not answer for a chunk (locked, restarting, its disk full): one log
        line, and the chunk runs again after 1, 2, 4 ... 60 s (what Celery's autoretry does
        for the other backend); stored once whenever it gets through. After
        :data:`STORE_RETRIES` tries the run is failed with the store's error, if the store
        takes that."""
        key = (run_id, index)
        tries = self._store_tries.get(key, 0) + 1
        self._store_tries[key] = tries
        reason = str(getattr(err, "orig", None) or err).strip().splitlines()[0][:200]
        if tries > STORE_RETRIES:
            log.error("event=chunk_store_failed run=%s chunk=%d tries=%d error=%r: giving up",
                      run_id, index, tries - 1, reason)
            try:
                fail_run(self.store, run_id, "?", f"chunk {index}: the run store could not be "
                         f"written ({reason})")
            except OperationalError:
                log.error("event=chunk_store_failed run=%s: the run could not be marked failed "
                          "either; the next app start resumes it", run_id)
            return
        delay = min(60.0, 2.0 ** (tries - 1))
        log.error("event=chunk_store_failed run=%s chunk=%d try=%d error=%r: again in %.0f s",
                  run_id, index, tries, reason, delay)

        def again():
            if not self._closed:
                self.enqueue(run_id, [index])

        timer = threading.Timer(delay, again)
        timer.daemon = True
        timer.start()

    def _rebuild(self, broken: ProcessPoolExecutor) -> None:
        """A worker process died: start a new pool and queue again every unfinished chunk."""
        with self._lock:
            if self._closed or self._pool is not broken:
                return
            self._pool = None
        log.warning("embedded worker pool broken (a worker process died); rebuilding")
        broken.shutdown(wait=False, cancel_futures=True)
        self.recover(own=True)

    def recover(self, own: bool = False) -> list[str]:
        """Queue again the unfinished chunks of embedded runs whose owner process is gone (an
        app restart) or, with ``own``, of this process's runs. Returns the runs resumed."""
        resumed = []
        for run in self.store.unfinished_runs("embedded"):
            if own and run.owner != self.owner:
                continue
            if not own and (run.owner == self.owner or _owner_alive(run.owner)):
                continue
            self.store.set_owner(run.id, self.owner)
            final = {r["chunk_index"] for r in self.store.chunk_rows(run.id)
                     if r["state"] in CHUNK_FINAL}
            missing = [i for i in range(run.n_chunks) if i not in final]
            log.info("resuming run %s: %d chunks", run.id, len(missing))
            self.enqueue(run.id, missing)
            resumed.append(run.id)
        return resumed

    def shutdown(self, wait: bool = True) -> None:
        with self._lock:
            self._closed = True
            pool, self._pool = self._pool, None
        if pool is not None:
            pool.shutdown(wait=wait, cancel_futures=True)

    def stop(self, grace_s: float = 2.0) -> list[str]:
        """End the worker processes now (the app is stopping: Ctrl-C, SIGTERM) rather than
        wait for their chunks, which can take minutes. Nothing is cancelled: queued chunks are
        dropped from the pool, a running chunk is left claimed, and the run keeps this
        process as its owner, so the next app on this machine resumes every unfinished chunk
        (:meth:`recover`). A worker still alive ``grace_s`` after SIGTERM is killed. Returns
        the unfinished runs this process owned."""
        with self._lock:
            self._closed = True
            pool, self._pool = self._pool, None
        if pool is not None:
            processes = list((getattr(pool, "_processes", None) or {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            for process in processes:
                process.terminate()
            deadline = time.monotonic() + grace_s
            for process in processes:
                process.join(max(0.0, deadline - time.monotonic()))
            for process in processes:
                if process.is_alive():
                    process.kill()
                    process.join(grace_s)
        return [r.id for r in self.store.unfinished_runs("embedded") if r.owner == self.owner]


class CeleryBackend:
    """One Celery task per chunk, on the queue of :mod:`jobs.celery_app`."""

    name = "celery"

    def __init__(self, app=None):
        if app is None:
            from .celery_app import app
        self.app = app

    def enqueue(self, run_id: str, indices) -> None:
        queue = self.app.conf.task_default_queue
        with self.app.producer_or_acquire() as producer:
            for i in indices:
                self.app.send_task("jobs.run_chunk", args=(run_id, int(i)), queue=queue,
                                   producer=producer, ignore_result=True)

    def queue_length(self) -> int | None:
        """Messages waiting in the queue (not the ones workers hold), or None if unknown."""
        try:
            with self.app.connection_for_read() as conn:
                # not passive: kombu's passive check misses queues under a global key prefix;
                # declaring the queue the workers consume is harmless
                return int(conn.default_channel.queue_declare(
                    queue=self.app.conf.task_default_queue, durable=True,
                    auto_delete=False).message_count)
        except Exception:  # the broker is down or does not say
            return None

    def shutdown(self, wait: bool = True) -> None:
        pass


class InlineBackend:
    """Runs chunks in the calling thread (``run=True``) or only records them (``run=False``)."""

    name = "inline"

    def __init__(self, store: Store, run: bool = True):
        self.store, self.run = store, run
        self.pending: list[tuple[str, int]] = []

    def enqueue(self, run_id: str, indices) -> None:
        for i in indices:
            if self.run:
                execute_chunk(self.store, run_id, int(i))
            else:
                self.pending.append((run_id, int(i)))

    def drain(self) -> int:
        done = 0
        while self.pending:
            run_id, i = self.pending.pop(0)
            execute_chunk(self.store, run_id, i)
            done += 1
        return done

    def shutdown(self, wait: bool = True) -> None:
        pass


def backend_from_env(store: Store):
    """The backend ``JOBS_BACKEND`` names: ``embedded`` (default), ``celery`` or ``inline``."""
    name = (os.environ.get("JOBS_BACKEND") or "embedded").strip().lower()
    if name == "embedded":
        return EmbeddedBackend(store)
    if name == "celery":
        return CeleryBackend()
    if name == "inline":
        return InlineBackend(store)
    raise ValueError(f"JOBS_BACKEND={name!r} is not allowed: must be embedded, celery or inline")
