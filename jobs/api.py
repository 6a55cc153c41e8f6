"""The job API: submit, status, cancel, result, list_runs.

:class:`JobService` binds a :class:`~jobs.store.Store` and a backend. The module-level functions
use one service built from the environment on first use (``DATABASE_URL`` / ``AWE_DATA_DIR`` for
the store, ``JOBS_BACKEND`` for the backend).

States: ``queued`` -> ``running`` -> ``succeeded`` | ``failed`` | ``cancelled``. A cancelled run
keeps the work finished before the cancel took effect and is then marked ``partial``.
"""

from __future__ import annotations

import logging
import os
import threading
from collections.abc import Mapping
from dataclasses import dataclass, field
from datetime import datetime
from typing import Any

import pandas as pd

import jobs.kinds as kinds_module

from .kinds import JobParamsError
from .logsetup import event
from .store import STATES, RunRecord, Store, now
from .worker import try_finish

__all__ = ["JobService", "JobNotFound", "ResultNotReady", "BackendUnavailable", "QueueFull",
           "RunResult",
           "JobParamsError", "submit", "status", "cancel", "result", "list_runs", "default_service",
           "set_default_service", "compact", "evenly_spaced"]


log = logging.getLogger("jobs.api")


class JobNotFound(LookupError):
    """No run has this id."""

    def __init__(self, job_id: object):
        self.job_id = job_id
        super().__init__(f"no job with id {job_id!r}")


class BackendUnavailable(RuntimeError):
    """The job could not be handed to the backend (e.g. the broker is down); it is failed."""


class QueueFull(RuntimeError):
    """Too many jobs queued or running (all of them, or of this submitter): try later."""

    def __init__(self, active: int, limit: int, whose: str = ""):
        self.active, self.limit, self.retry_after_s = active, limit, 30
        who = f" for {whose}" if whose else ""
        super().__init__(f"the queue is full ({active} jobs waiting or running{who}, at most "
                         f"{limit}): try again when one has finished")


class ResultNotReady(Exception):
    """The run has no result (yet): it is queued, running, or failed."""

    def __init__(self, run: RunRecord):
        self.status, self.error = run.status, run.error
        text = f"job {run.id} is {run.status}"
        super().__init__(text + (f": {run.error}" if run.error else ""))


@dataclass
class RunResult:
    """A finished run: its summary metrics and its tables (one DataFrame each)."""

    id: str
    kind: str
    status: str
    partial: bool
    summary: dict
    params: dict
    seed: int | None
    code_version: str
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)


def _iso(t: datetime | None) -> str | None:
    return None if t is None else t.isoformat(timespec="milliseconds") + "Z"


def run_status(run: RunRecord) -> dict[str, Any]:
    """A run as a JSON-serialisable dict (what ``GET /api/jobs/<id>`` returns)."""
    return {
        "id": run.id, "kind": run.kind, "status": run.status,
        "progress": round(run.progress, 6), "message": run.message,
        "units_done": run.units_done, "units_total": run.units_total, "unit": run.unit_name,
        "params": run.params, "seed": run.seed, "code_version": run.code_version,
        "created_at": _iso(run.created_at), "started_at": _iso(run.started_at),
        "finished_at": _iso(run.finished_at), "updated_at": _iso(run.updated_at),
        "error": run.error, "partial": bool(run.partial),
        "cancel_requested": bool(run.cancel_requested), "summary": run.summary,
        "backend": run.backend, "submitter": run.submitter,
    }


#: lists longer than this are described, not listed, by :func:`compact`
COMPACT_LIST = 8


def evenly_spaced(values: list) -> tuple[float, float, float] | None:
    """``(start, stop, step)`` of a list of three or more numbers on one grid (within float
    tolerance: a ``numpy.linspace`` written out as JSON qualifies), else None."""
    if len(values) < 3 or not all(isinstance(v, int | float) and not isinstance(v, bool)
                                  for v in values):
        return None
    start, stop = float(values[0]), float(values[-1])
    step = (stop - start) / (len(values) - 1)
    scale = max(abs(start), abs(stop))
    if not step or not scale < float("inf"):
        return None
    tolerance = 1e-6 * abs(step) + 1e-12 * scale
    if any(abs(float(v) - (start + i * step)) > tolerance for i, v in enumerate(values)):
        return None
    return start, stop, step


def compact(value: Any) -> Any:
    """``value`` with every list over :data:`COMPACT_LIST` items replaced by a description:
    ``{"start", "stop", "step", "n"}`` for an evenly spaced range of numbers, else
    ``{"n", "first", "last"}`` (nested dicts and lists too). What ``GET /api/runs`` lists: a
    sweep's axes of 2,000 grid values each stay on the run's own status."""
    if isinstance(value, dict):
        return {k: compact(v) for k, v in value.items()}
    if not isinstance(value, list):
        return value
    if len(value) <= COMPACT_LIST:
        return [compact(v) for v in value]
    grid = evenly_spaced(value)
    if grid:
        return {"start": grid[0], "stop": grid[1], "step": grid[2], "n": len(value)}
    return {"n": len(value), "first": compact(value[0]), "last": compact(value[-1])}


class JobService:
    """The job API over one store and one backend."""

    def __init__(self, store: Store | None = None, backend=None,
                 stale_after_s: float | None = None, max_active: int | None = None,
                 max_active_per_user: int | None = None):
        self.store = store or Store()
        #: a Celery run with no sign of life for this long has its lost chunks sent again
        self.stale_after_s = float(stale_after_s if stale_after_s is not None else
                                   os.environ.get("JOBS_STALE_AFTER", "600"))
        if backend is None:
            from .backends import backend_from_env

            backend = backend_from_env(self.store)
        self.backend = backend
        # MAX_ACTIVE_JOBS / MAX_ACTIVE_JOBS_PER_USER unless given (0: no limit)
        env_active, env_per_user = _limits(backend)
        self.max_active = env_active if max_active is None else int(max_active)
        self.max_active_per_user = (env_per_user if max_active_per_user is None
                                    else int(max_active_per_user))
        # creation and hand-over under one lock: the backend's queue order is creation order
        self._submit_lock = threading.Lock()

    def validate(self, kind: str, params: Mapping[str, Any] | None) -> tuple[Any, dict]:
        """The kind and the normalised params; raises JobParamsError naming the field."""
        job_kind = kinds_module.get(kind)
        if params is None:
            params = {}
        if not isinstance(params, Mapping):
            raise JobParamsError("params", "params must be a JSON object")
        return job_kind, job_kind.validate(params)

    def submit(self, kind: str, params: Mapping[str, Any] | None = None,
               submitter: str = "") -> str:
        """Validate, store a queued run, hand its chunks to the backend; returns the job id.
        Raises :class:`QueueFull` (nothing stored) when MAX_ACTIVE_JOBS jobs, or
        MAX_ACTIVE_JOBS_PER_USER of this submitter's, are queued or running. A refusal is
        counted in the store (:meth:`refused`)."""
        try:
            return self._submit(kind, params, submitter)
        except JobParamsError:
            self.refused("bad_params", kind)
            raise
        except QueueFull:
            self.refused("queue_full", kind)
            raise
        except BackendUnavailable:
            self.refused("backend_unavailable", kind)
            raise

    def refused(self, reason: str, kind: object = None) -> None:
        """Count a refused submission in the store, where every process of a deployment
        counts (:mod:`jobs.metrics`); a store that does not answer loses the count, never the
        refusal's own answer."""
        label = kind if isinstance(kind, str) and kind in kinds_module.KINDS else "unknown"
        try:
            self.store.increment("submissions_refused", {"reason": reason, "kind": label})
        except Exception as err:
            log.warning("could not count a refused submission (%s): %s", reason,
                        str(err).splitlines()[0] if str(err) else type(err).__name__)

    def _submit(self, kind: str, params: Mapping[str, Any] | None, submitter: str) -> str:
        job_kind, normal = self.validate(kind, params)
        plan = job_kind.plan(normal)
        units = int(sum(job_kind.units(normal, c) for c in plan))
        with self._submit_lock:
            self._check_limits(submitter)
            run_id = self.store.create_run(
                job_kind.name, normal, seed=job_kind.seed_of(normal), n_chunks=len(plan),
                units_total=units, unit_name=job_kind.unit_name, backend=self.backend.name,
                submitter=submitter)
            try:
                self.backend.enqueue(run_id, range(len(plan)))
            except Exception as err:  # a broker that is down must not leave a queued ghost
                where = ("the broker (Redis) is unreachable"
                         if self.backend.name == "celery" else "the job backend refused it")
                message = (f"could not queue the job: {where} ({type(err).__name__}: {err}); "
                           "try again in a minute")
                self.store.fail(run_id, message)
                event(log, "job_not_queued", logging.ERROR, run=run_id, kind=job_kind.name,
                      error=message)
                raise BackendUnavailable(message) from err
        event(log, "job_submitted", run=run_id, kind=job_kind.name, chunks=len(plan),
              units=units, backend=self.backend.name, submitter=submitter or "-")
        return run_id

    def _check_limits(self, submitter: str) -> None:
        if self.max_active:
            active = self.store.count_active()
            if active >= self.max_active:
                raise QueueFull(active, self.max_active)
        if self.max_active_per_user and submitter:
            mine = self.store.count_active(submitter)
            if mine >= self.max_active_per_user:
                raise QueueFull(mine, self.max_active_per_user, submitter)

    def _run(self, job_id: str) -> RunRecord:
        run = self.store.get_run(job_id) if isinstance(job_id, str) and job_id else None
        if run is None:
            raise JobNotFound(job_id)
        return run

    def status(self, job_id: str) -> dict[str, Any]:
        run = self._run(job_id)
        if not run.finished and self._stale(run):
            try:
                if self.reap(job_id):
                    run = self._run(job_id)
            except Exception:  # a status request must answer even when the broker does not
                log.exception("reaping run %s failed", job_id)
        return run_status(run)

    def _stale(self, run: RunRecord) -> bool:
        return (run.backend == "celery" == self.backend.name
                and (now() - run.updated_at).total_seconds() > self.stale_after_s)

    def reap(self, job_id: str) -> list[int]:
        """Send again the chunks of a stale Celery run that no worker holds any more.

        A run is stale when nothing happened to it for ``stale_after_s``. Its chunks sent
        again are the claimed ones whose worker stopped beating for that long (their message
        was lost, e.g. Redis restarted without persistence) and, when the queue is empty, the
        ones never started (their messages are gone: nothing is waiting). A chunk sent twice is
        harmless: the store keeps one result. Returns the chunk indices sent."""
        run = self._run(job_id)
        if run.finished or not self._stale(run):
            return []
        rows = {r["chunk_index"]: r for r in self.store.chunk_rows(job_id)}
        stale = [i for i, r in rows.items() if r["state"] == "running" and (
            now() - (r["heartbeat_at"] or r["started_at"] or run.created_at)).total_seconds()
            > self.stale_after_s]
        missing = [i for i in range(run.n_chunks) if i not in rows]
        if missing and getattr(self.backend, "queue_length", lambda: None)() != 0:
            missing = []  # messages are waiting (or the broker cannot say): they will come
        todo = sorted(stale + missing)
        self.store.touch(job_id)
        if todo:
            log.warning("run %s stale: sending chunks %s again", job_id, todo)
            self.backend.enqueue(job_id, todo)
        return todo

    def cancel(self, job_id: str) -> dict[str, Any]:
        """Ask the run to stop; chunks not started are skipped at once, running ones stop at
        their next check (between flights or blocks of designs). Idempotent."""
        run = self._run(job_id)
        if self.store.request_cancel(job_id):
            self.store.skip_unstarted_chunks(job_id, run.n_chunks)
            try_finish(self.store, job_id)
        return self.status(job_id)

    def result(self, job_id: str, tables: list[str] | None = None) -> RunResult:
        """The result of a finished (succeeded or cancelled) run, with all or some tables."""
        run = self._run(job_id)
        if run.status not in ("succeeded", "cancelled"):
            raise ResultNotReady(run)
        names = self.store.table_names(job_id) if tables is None else tables
        return RunResult(id=run.id, kind=run.kind, status=run.status, partial=bool(run.partial),
                         summary=run.summary or {}, params=run.params, seed=run.seed,
                         code_version=run.code_version,
                         tables={n: self.store.load_table(job_id, n) for n in names})

    def list_runs(self, kind: str | None = None, status: str | None = None, limit: int = 50,
                  offset: int = 0) -> list[dict[str, Any]]:
        """Runs, newest first, as status dicts."""
        if status is not None and status not in STATES:
            raise JobParamsError("status", f"status={status!r} is not allowed: must be one of "
                                 + ", ".join(STATES))
        return [run_status(r) for r in self.store.list_runs(kind, status, limit, offset)]

    def health(self) -> dict[str, Any]:
        """``{"ok": bool, "store": "ok" | error, "broker": "ok" | error | None}`` for /healthz."""
        out: dict[str, Any] = {"backend": self.backend.name, "broker": None}
        try:
            self.store.count_runs()
            out["store"] = "ok"
        except Exception as err:  # a health check reports, it does not raise
            out["store"] = f"{type(err).__name__}: {err}"
        app = getattr(self.backend, "app", None)
        if app is not None:
            try:
                with app.connection_for_write() as conn:
                    conn.ensure_connection(max_retries=1, timeout=2)
                out["broker"] = "ok"
            except Exception as err:
                out["broker"] = f"{type(err).__name__}: {err}"
        out["ok"] = out["store"] == "ok" and out["broker"] in (None, "ok")
        return out

    def close(self) -> None:
        shutdown = getattr(self.backend, "shutdown", None)
        if shutdown:
            shutdown()
        self.store.dispose()

    def stop(self) -> list[str]:
        """Stop at once, the process is ending (the app's Ctrl-C or SIGTERM): the embedded
        backend ends its worker processes and leaves its unfinished runs to the next app on
        this machine, which resumes them (:meth:`EmbeddedBackend.stop`); other backends only
        stop queueing. Returns the ids of the runs left unfinished here."""
        stop = getattr(self.backend, "stop", None)
        if stop is None:
            left = []
            shutdown = getattr(self.backend, "shutdown", None)
            if shutdown:
                shutdown(wait=False)
        else:
            left = stop()
        self.store.dispose()
        return left


#: MAX_ACTIVE_JOBS' default per process of the embedded backend: a queue a few jobs deep per
#: worker keeps every worker busy, and one visitor cannot queue hours of work
JOBS_PER_EMBEDDED_WORKER = 4
#: MAX_ACTIVE_JOBS' default with Celery, whose workers the web app cannot count: 4 jobs for
#: each of up to 4 worker processes. Measured on one 2-core machine with two workers
#: (docs/jobs.md, "Measured under load"): 20 users' 2-flight campaigns beside a design study
#: were refused 0-3 % of the time and every latency target was met at this bound, with both
#: cores busy besides: a lower one would refuse more and was not needed
CELERY_MAX_ACTIVE_JOBS = 16


def _limits(backend) -> tuple[int, int]:
    """``(MAX_ACTIVE_JOBS, MAX_ACTIVE_JOBS_PER_USER)`` from the environment; 0 is no limit,
    unset or empty the default: JOBS_PER_EMBEDDED_WORKER per embedded worker,
    CELERY_MAX_ACTIVE_JOBS for Celery, none inline (tests, scripts); the per-user limit is off
    unless set."""
    def number(name: str, text: str, default: int) -> int:
        text = text.strip()
        if not text:
            return default
        try:
            value = int(text)
        except ValueError:
            raise ValueError(f"{name}={text!r} is not allowed: a whole number >= 0") from None
        if value < 0:
            raise ValueError(f"{name}={text!r} is not allowed: a whole number >= 0")
        return value

    name = getattr(backend, "name", "")
    default = JOBS_PER_EMBEDDED_WORKER * int(getattr(backend, "workers", 1)) \
        if name == "embedded" else (CELERY_MAX_ACTIVE_JOBS if name == "celery" else 0)
    return (number("MAX_ACTIVE_JOBS", os.environ.get("MAX_ACTIVE_JOBS", ""), default),
            number("MAX_ACTIVE_JOBS_PER_USER", os.environ.get("MAX_ACTIVE_JOBS_PER_USER", ""),
                   0))


_DEFAULT: JobService | None = None
_DEFAULT_LOCK = threading.Lock()


def default_service() -> JobService:
    """The service of this process, built from the environment on first use."""
    global _DEFAULT
    with _DEFAULT_LOCK:
        if _DEFAULT is None:
            _DEFAULT = JobService()
        return _DEFAULT


def set_default_service(service: JobService | None) -> None:
    global _DEFAULT
    with _DEFAULT_LOCK:
        _DEFAULT = service


def submit(kind: str, params: Mapping[str, Any] | None = None, submitter: str = "") -> str:
    return default_service().submit(kind, params, submitter)


def status(job_id: str) -> dict[str, Any]:
    return default_service().status(job_id)


def cancel(job_id: str) -> dict[str, Any]:
    return default_service().cancel(job_id)


def result(job_id: str, tables: list[str] | None = None) -> RunResult:
    return default_service().result(job_id, tables)


def list_runs(kind: str | None = None, status: str | None = None, limit: int = 50,
              offset: int = 0) -> list[dict[str, Any]]:
    return default_service().list_runs(kind, status, limit, offset)
