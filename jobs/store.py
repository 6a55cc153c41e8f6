"""The persistent run store: SQLAlchemy 2.x Core over SQLite (default) or PostgreSQL.

Three tables (names prefixed ``jobs_``; on PostgreSQL optionally in their own schema):

- ``jobs_runs``: one row a run: kind, params (JSON), code version, master seed, status, progress
  (units done of units total), message, timestamps, error, summary metrics (JSON), partial flag,
  cancel request, the backend and owner that run it.
- ``jobs_chunks``: one row per (run_id, chunk_index), the primary key: state ``running`` (claimed),
  ``done``, ``partial`` (cancelled inside the chunk) or ``skipped`` (cancelled before it ran), the
  units it completed, its summary, the number of attempts (deliveries).
- ``jobs_tables``: one row per (run_id, chunk_index, table name): the chunk's table as Parquet
  bytes (zstd). A run's table is the concatenation of its chunks' tables in chunk order.
- ``jobs_counters``: one row per (counter name, labels): counts every process shares (the
  refused submissions of :mod:`jobs.metrics`).

The schema is versioned by Alembic migrations (:mod:`jobs.migrations`); a Store brings its store
to this release's revision when it opens it, or refuses (``AWE_DB_MIGRATE``).

Writes are idempotent: a chunk's results are stored by the one transaction that moves its row
from ``running`` to a final state; a chunk delivered twice is stored once. Finishing a run is a
conditional update from ``queued``/``running``, so it happens once however many workers try.
"""

from __future__ import annotations

import io
import json
import math
import os
import socket
import subprocess
import threading
import uuid
from collections.abc import Iterator
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import pandas as pd
from sqlalchemy import (
    JSON,
    BigInteger,
    Boolean,
    Column,
    DateTime,
    Float,
    Index,
    Integer,
    LargeBinary,
    MetaData,
    PrimaryKeyConstraint,
    String,
    Table,
    Text,
    case,
    create_engine,
    event,
    func,
    insert,
    select,
    update,
)
from sqlalchemy.engine import Engine
from sqlalchemy.exc import IntegrityError

__all__ = ["Store", "RunRecord", "STATES", "FINAL_STATES", "code_version", "database_url",
           "now"]

#: the states of a run
STATES = ("queued", "running", "succeeded", "failed", "cancelled")
FINAL_STATES = ("succeeded", "failed", "cancelled")
CHUNK_FINAL = ("done", "partial", "skipped")
#: the chunk index under which a run's own tables (made at its end) are stored
SUMMARY_CHUNK = -1
#: the indexed columns of ``jobs_runs``
RUN_INDEXES = ("kind", "status", "created_at", "submitter")


def now() -> datetime:
    """The current time, UTC, without tzinfo (what every column stores)."""
    return datetime.now(UTC).replace(tzinfo=None)


def database_url(data_dir: str | os.PathLike | None = None) -> str:
    """``DATABASE_URL`` if set, else a SQLite file ``runs.sqlite`` under ``AWE_DATA_DIR``."""
    url = os.environ.get("DATABASE_URL")
    if url:
        return url
    directory = Path(data_dir or os.environ.get("AWE_DATA_DIR", "./data"))
    return f"sqlite:///{(directory / 'runs.sqlite').resolve()}"


def _driver_url(url: str) -> str:
    """PostgreSQL URLs use psycopg 3 (the dependency we declare)."""
    for prefix in ("postgres://", "postgresql://"):
        if url.startswith(prefix):
            return "postgresql+psycopg://" + url[len(prefix):]
    return url


_VERSION: str | None = None


def code_version() -> str:
    """``AWE_CODE_VERSION`` when set (a container image has no git checkout; the Dockerfile
    records its build argument there), else ``git describe --always --dirty`` of the checkout,
    else the installed package version."""
    global _VERSION
    if _VERSION is None and os.environ.get("AWE_CODE_VERSION"):
        _VERSION = os.environ["AWE_CODE_VERSION"]
    if _VERSION is None:
        root = Path(__file__).resolve().parent.parent
        try:
            out = subprocess.run(["git", "describe", "--always", "--dirty", "--tags"], cwd=root,
                                 capture_output=True, text=True, timeout=5, check=True)
            _VERSION = out.stdout.strip()
        except (OSError, subprocess.SubprocessError):
            _VERSION = ""
        if not _VERSION:
            from importlib.metadata import PackageNotFoundError, version

            try:
                _VERSION = version("awe-ltol")
            except PackageNotFoundError:
                _VERSION = "unknown"
    return _VERSION


def _clean_json(value: Any) -> Any:
    """JSON-safe: NaN and infinities -> None, numpy scalars -> Python, tuples -> lists."""
    if isinstance(value, dict):
        return {str(k): _clean_json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean_json(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, str | bytes):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _to_parquet(frame: pd.DataFrame) -> bytes:
    buf = io.BytesIO()
    frame.to_parquet(buf, engine="pyarrow", compression="zstd", index=False)
    return buf.getvalue()


def _from_parquet(data: bytes) -> pd.DataFrame:
    return pd.read_parquet(io.BytesIO(data), engine="pyarrow")


@dataclass(frozen=True)
class RunRecord:
    """One run as stored."""

    id: str
    kind: str
    params: dict
    code_version: str
    seed: int | None
    status: str
    units_done: float
    units_total: int
    unit_name: str
    n_chunks: int
    message: str
    created_at: datetime
    started_at: datetime | None
    finished_at: datetime | None
    updated_at: datetime
    error: str | None
    summary: dict | None
    partial: bool
    cancel_requested: bool
    backend: str
    owner: str
    #: who submitted it: the user, ``token:<name>``, or "" (access control off)
    submitter: str = ""

    @property
    def progress(self) -> float:
        if self.status == "succeeded":
            return 1.0
        return min(1.0, self.units_done / self.units_total) if self.units_total else 0.0

    @property
    def finished(self) -> bool:
        return self.status in FINAL_STATES


def _owner() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


class Store:
    """The run store. ``url``: a SQLAlchemy URL (default :func:`database_url`); ``schema``: a
    PostgreSQL schema to keep the tables in (default ``AWE_DB_SCHEMA``, else the default schema);
    ``migrate``: ``upgrade`` the store to this release's schema, ``check`` that it is there
    (else :class:`~jobs.migrations.StoreSchemaError`) or ``none`` (default ``AWE_DB_MIGRATE``,
    else ``upgrade``).
    """

    def __init__(self, url: str | None = None, schema: str | None = None,
                 migrate: str | None = None):
        self.url = url or database_url()
        self.schema = schema if schema is not None else (os.environ.get("AWE_DB_SCHEMA") or None)
        driver = _driver_url(self.url)
        self.is_sqlite = driver.startswith("sqlite")
        if self.is_sqlite:
            path = driver.split("///", 1)[1] if "///" in driver else ""
            if path and path != ":memory:":
                Path(path).parent.mkdir(parents=True, exist_ok=True)
            self.schema = None
            self.engine = create_engine(driver, connect_args={"timeout": 60},
                                        json_serializer=_dumps)
            _sqlite_immediate(self.engine)
        else:
            self.engine = create_engine(driver, pool_pre_ping=True, json_serializer=_dumps,
                                        pool_size=5, max_overflow=10)
        self._lock = threading.Lock()
        meta = MetaData(schema=self.schema)
        self.runs = Table(
            "jobs_runs", meta,
            Column("id", String(32), primary_key=True),
            Column("kind", String(64), nullable=False),
            Column("params", JSON, nullable=False),
            Column("code_version", String(128), nullable=False),
            Column("seed", BigInteger),
            Column("status", String(16), nullable=False),
            Column("units_done", Float, nullable=False, default=0.0),
            Column("units_total", BigInteger, nullable=False),
            Column("unit_name", String(32), nullable=False),
            Column("n_chunks", Integer, nullable=False),
            Column("message", Text, nullable=False, default=""),
            Column("created_at", DateTime, nullable=False),
            Column("started_at", DateTime),
            Column("finished_at", DateTime),
            Column("updated_at", DateTime, nullable=False),
            Column("error", Text),
            Column("summary", JSON),
            Column("partial", Boolean, nullable=False, default=False),
            Column("cancel_requested", Boolean, nullable=False, default=False),
            Column("backend", String(32), nullable=False, default=""),
            Column("owner", String(255), nullable=False, default=""),
            Column("submitter", String(255), nullable=False, default=""),
            # named as migrations name them (SQLAlchemy's own names carry the schema)
            *(Index(f"ix_jobs_runs_{c}", c) for c in RUN_INDEXES),
        )
        self.chunks = Table(
            "jobs_chunks", meta,
            Column("run_id", String(32), nullable=False),
            Column("chunk_index", Integer, nullable=False),
            Column("state", String(16), nullable=False),
            Column("units", Float, nullable=False, default=0.0),
            Column("summary", JSON),
            Column("attempts", Integer, nullable=False, default=1),
            Column("worker", String(255), nullable=False, default=""),
            Column("started_at", DateTime),
            #: last sign of life of the worker running the chunk (claim, then every few s)
            Column("heartbeat_at", DateTime),
            Column("finished_at", DateTime),
            #: seconds from the claim of its last attempt to its results' commit
            Column("duration_s", Float),
            PrimaryKeyConstraint("run_id", "chunk_index"),
        )
        self.tables = Table(
            "jobs_tables", meta,
            Column("run_id", String(32), nullable=False),
            Column("chunk_index", Integer, nullable=False),
            Column("name", String(64), nullable=False),
            Column("rows", BigInteger, nullable=False),
            Column("data", LargeBinary, nullable=False),
            PrimaryKeyConstraint("run_id", "chunk_index", "name"),
        )
        self.counters = Table(
            "jobs_counters", meta,
            Column("name", String(64), nullable=False),
            #: ``key=value`` pairs, sorted, comma-separated
            Column("labels", String(255), nullable=False),
            Column("value", BigInteger, nullable=False),
            PrimaryKeyConstraint("name", "labels"),
        )
        self.metadata = meta
        from .migrations import ensure

        try:
            ensure(self, migrate or os.environ.get("AWE_DB_MIGRATE") or "upgrade")
        except BaseException:
            self.engine.dispose()
            raise

    # -- schema --------------------------------------------------------------------------------

    def drop(self) -> None:
        """Drop the tables (and the schema, when the store has its own). Tests use it."""
        from .migrations import VERSION_TABLE

        with self.engine.begin() as conn:
            self.metadata.drop_all(conn)
            Table(VERSION_TABLE, MetaData(schema=self.schema)).drop(conn, checkfirst=True)
            if self.schema:
                conn.exec_driver_sql(f'DROP SCHEMA IF EXISTS "{self.schema}" CASCADE')

    def dispose(self) -> None:
        self.engine.dispose()

    # -- runs ----------------------------------------------------------------------------------

    def create_run(self, kind: str, params: dict, *, seed: int | None, n_chunks: int,
                   units_total: int, unit_name: str, backend: str, submitter: str = "") -> str:
        run_id = uuid.uuid4().hex
        t = now()
        with self.engine.begin() as conn:
            conn.execute(insert(self.runs).values(
                id=run_id, kind=kind, params=_clean_json(params), code_version=code_version(),
                seed=seed, status="queued", units_done=0.0, units_total=units_total,
                unit_name=unit_name, n_chunks=n_chunks, message=f"0 / {units_total:,} "
                f"{unit_name}, queued", created_at=t, updated_at=t, partial=False,
                cancel_requested=False, backend=backend, owner=_owner(),
                submitter=submitter[:255]))
        return run_id

    def count_active(self, submitter: str | None = None) -> int:
        """Runs queued or running (of one submitter, when given)."""
        query = select(func.count()).select_from(self.runs).where(
            self.runs.c.status.in_(("queued", "running")))
        if submitter is not None:
            query = query.where(self.runs.c.submitter == submitter)
        with self.engine.connect() as conn:
            return int(conn.execute(query).scalar_one())

    def get_run(self, run_id: str) -> RunRecord | None:
        with self.engine.connect() as conn:
            row = conn.execute(select(self.runs).where(self.runs.c.id == run_id)).mappings() \
                .first()
        return RunRecord(**row) if row else None

    def list_runs(self, kind: str | None = None, status: str | None = None, limit: int = 50,
                  offset: int = 0) -> list[RunRecord]:
        """Runs, newest first, optionally of one kind and/or status."""
        query = select(self.runs)
        if kind:
            query = query.where(self.runs.c.kind == kind)
        if status:
            query = query.where(self.runs.c.status == status)
        query = query.order_by(self.runs.c.created_at.desc(), self.runs.c.id).limit(limit) \
            .offset(offset)
        with self.engine.connect() as conn:
            return [RunRecord(**row) for row in conn.execute(query).mappings()]

    def count_runs(self, kind: str | None = None, status: str | None = None) -> int:
        query = select(func.count()).select_from(self.runs)
        if kind:
            query = query.where(self.runs.c.kind == kind)
        if status:
            query = query.where(self.runs.c.status == status)
        with self.engine.connect() as conn:
            return int(conn.execute(query).scalar_one())

    def unfinished_runs(self, backend: str | None = None) -> list[RunRecord]:
        query = select(self.runs).where(self.runs.c.status.in_(("queued", "running")))
        if backend:
            query = query.where(self.runs.c.backend == backend)
        with self.engine.connect() as conn:
            return [RunRecord(**row) for row in conn.execute(query.order_by(
                self.runs.c.created_at)).mappings()]

    def set_owner(self, run_id: str, owner: str | None = None) -> None:
        with self.engine.begin() as conn:
            conn.execute(update(self.runs).where(self.runs.c.id == run_id).values(
                owner=owner or _owner()))

    def mark_running(self, run_id: str, message: str) -> None:
        """queued -> running (once; the first chunk to start does it)."""
        t = now()
        with self.engine.begin() as conn:
            conn.execute(update(self.runs).where(self.runs.c.id == run_id,
                                                 self.runs.c.status == "queued")
                         .values(status="running", started_at=t, updated_at=t,
                                 message=message))

    def set_progress(self, run_id: str, units_done: float | None, message: str) -> None:
        """The progress message, and units done when a one-chunk run reports them."""
        values = {"message": message, "updated_at": now()}
        if units_done is not None:
            values["units_done"] = units_done
        with self.engine.begin() as conn:
            conn.execute(update(self.runs).where(self.runs.c.id == run_id,
                                                 self.runs.c.status == "running")
                         .values(**values))

    def request_cancel(self, run_id: str) -> bool:
        """Flag the run for cancellation; False when it is unknown or already finished."""
        with self.engine.begin() as conn:
            res = conn.execute(update(self.runs).where(
                self.runs.c.id == run_id, self.runs.c.status.in_(("queued", "running")))
                .values(cancel_requested=True, updated_at=now()))
        return res.rowcount > 0

    def fail(self, run_id: str, error: str) -> bool:
        """Mark the run failed with ``error`` (once; False when it had already finished)."""
        t = now()
        with self.engine.begin() as conn:
            res = conn.execute(update(self.runs).where(
                self.runs.c.id == run_id, self.runs.c.status.in_(("queued", "running")))
                .values(status="failed", error=error[:4000], finished_at=t, updated_at=t,
                        message="failed"))
        return res.rowcount > 0

    def finish(self, run_id: str, status: str, summary: dict, partial: bool,
               message: str, units_done: float | None = None,
               tables: dict[str, pd.DataFrame] | None = None) -> bool:
        """Mark the run finished (succeeded or cancelled) with its summary, once; ``tables``
        (the run's own, made from its chunks' results) are stored in the same transaction under
        chunk index :data:`SUMMARY_CHUNK`."""
        blobs = {name: (len(frame), _to_parquet(frame)) for name, frame in (tables or {}).items()}
        t = now()
        extra = {} if units_done is None else {"units_done": units_done}
        with self.engine.begin() as conn:
            res = conn.execute(update(self.runs).where(
                self.runs.c.id == run_id, self.runs.c.status.in_(("queued", "running")))
                .values(status=status, summary=_clean_json(summary), partial=partial,
                        finished_at=t, updated_at=t, message=message,
                        started_at=func.coalesce(self.runs.c.started_at, t), **extra))
            if res.rowcount and blobs:
                conn.execute(insert(self.tables), [
                    {"run_id": run_id, "chunk_index": SUMMARY_CHUNK, "name": name,
                     "rows": rows, "data": data} for name, (rows, data) in blobs.items()])
        return res.rowcount > 0

    # -- chunks --------------------------------------------------------------------------------

    def claim_chunk(self, run_id: str, index: int, worker: str | None = None) -> bool:
        """Start (or restart, after a redelivery) a chunk; False when it is already final."""
        worker = worker or _owner()
        t = now()
        with self.engine.begin() as conn:
            res = conn.execute(update(self.chunks).where(
                self.chunks.c.run_id == run_id, self.chunks.c.chunk_index == index,
                self.chunks.c.state == "running").values(
                attempts=self.chunks.c.attempts + 1, worker=worker, started_at=t,
                heartbeat_at=t))
            if res.rowcount:
                return True
        try:
            with self.engine.begin() as conn:
                conn.execute(insert(self.chunks).values(
                    run_id=run_id, chunk_index=index, state="running", units=0.0, attempts=1,
                    worker=worker, started_at=t, heartbeat_at=t))
            return True
        except IntegrityError:  # it exists and is final (or a concurrent claim won the insert)
            state = self.chunk_state(run_id, index)
            return state == "running"

    def heartbeat(self, run_id: str, index: int) -> None:
        """The worker running this chunk is alive."""
        with self.engine.begin() as conn:
            conn.execute(update(self.chunks).where(
                self.chunks.c.run_id == run_id, self.chunks.c.chunk_index == index,
                self.chunks.c.state == "running").values(heartbeat_at=now()))

    def touch(self, run_id: str) -> None:
        with self.engine.begin() as conn:
            conn.execute(update(self.runs).where(self.runs.c.id == run_id).values(
                updated_at=now()))

    def chunk_state(self, run_id: str, index: int) -> str | None:
        with self.engine.connect() as conn:
            return conn.execute(select(self.chunks.c.state).where(
                self.chunks.c.run_id == run_id, self.chunks.c.chunk_index == index)) \
                .scalar_one_or_none()

    def complete_chunk(self, run_id: str, index: int, *, tables: dict[str, pd.DataFrame],
                       summary: dict, units: float, partial: bool) -> bool:
        """Store a chunk's results, once: True if this call stored them, False if they were
        already stored (a second delivery). The chunk must have been claimed."""
        blobs = {name: (len(frame), _to_parquet(frame)) for name, frame in tables.items()}
        state = "partial" if partial else "done"
        with self.engine.begin() as conn:
            started = conn.execute(select(self.chunks.c.started_at).where(
                self.chunks.c.run_id == run_id, self.chunks.c.chunk_index == index)) \
                .scalar_one_or_none()
            t = now()
            res = conn.execute(update(self.chunks).where(
                self.chunks.c.run_id == run_id, self.chunks.c.chunk_index == index,
                self.chunks.c.state == "running").values(
                state=state, units=units, summary=_clean_json(summary), finished_at=t,
                duration_s=None if started is None else (t - started).total_seconds()))
            if res.rowcount == 0:
                return False
            if blobs:
                conn.execute(insert(self.tables), [
                    {"run_id": run_id, "chunk_index": index, "name": name, "rows": rows,
                     "data": data} for name, (rows, data) in blobs.items()])
            # an atomic increment (a SUM here would lose concurrent chunks under READ COMMITTED)
            conn.execute(update(self.runs).where(self.runs.c.id == run_id).values(
                units_done=case((self.runs.c.n_chunks == 1, units),  # in-chunk progress
                                else_=self.runs.c.units_done + units), updated_at=now()))
        return True

    def units_done(self, run_id: str) -> float:
        """Units of the run's stored chunks (exact once every chunk is final)."""
        with self.engine.connect() as conn:
            return float(conn.execute(select(func.coalesce(func.sum(self.chunks.c.units), 0.0))
                                      .where(self.chunks.c.run_id == run_id,
                                             self.chunks.c.state.in_(("done", "partial"))))
                         .scalar_one())

    def skip_unstarted_chunks(self, run_id: str, n_chunks: int) -> int:
        """Mark every chunk without a row ``skipped`` (a cancel before they ran), in one
        statement; a chunk claimed meanwhile keeps its row and stops by itself."""
        if self.is_sqlite:
            from sqlalchemy.dialects.sqlite import insert as dialect_insert
        else:
            from sqlalchemy.dialects.postgresql import insert as dialect_insert
        with self.engine.begin() as conn:
            have = set(conn.execute(select(self.chunks.c.chunk_index).where(
                self.chunks.c.run_id == run_id)).scalars())
            missing = [i for i in range(n_chunks) if i not in have]
            if not missing:
                return 0
            t = now()
            conn.execute(dialect_insert(self.chunks).on_conflict_do_nothing(), [
                {"run_id": run_id, "chunk_index": i, "state": "skipped", "units": 0.0,
                 "attempts": 0, "worker": "", "finished_at": t} for i in missing])
        return len(missing)

    def skip_chunk(self, run_id: str, index: int) -> None:
        """A claimed chunk that did not run (its run was cancelled or failed meanwhile)."""
        with self.engine.begin() as conn:
            conn.execute(update(self.chunks).where(
                self.chunks.c.run_id == run_id, self.chunks.c.chunk_index == index,
                self.chunks.c.state == "running").values(state="skipped", finished_at=now()))

    def chunk_rows(self, run_id: str) -> list[dict]:
        with self.engine.connect() as conn:
            return [dict(r) for r in conn.execute(select(self.chunks).where(
                self.chunks.c.run_id == run_id).order_by(self.chunks.c.chunk_index)).mappings()]

    def chunks_by_index(self, run_id: str, indices: list[int]) -> dict[int, dict]:
        """The rows of chunks ``indices`` that exist, by index."""
        with self.engine.connect() as conn:
            rows = conn.execute(select(self.chunks).where(
                self.chunks.c.run_id == run_id, self.chunks.c.chunk_index.in_(indices)))
            return {int(r["chunk_index"]): dict(r) for r in rows.mappings()}

    def chunk_counts(self, run_id: str) -> dict[str, int]:
        with self.engine.connect() as conn:
            rows = conn.execute(select(self.chunks.c.state, func.count()).where(
                self.chunks.c.run_id == run_id).group_by(self.chunks.c.state)).all()
        return {state: int(n) for state, n in rows}

    # -- shared counters ------------------------------------------------------------------------

    def increment(self, name: str, labels: dict[str, str], by: int = 1) -> None:
        """Add ``by`` to counter ``name`` with ``labels`` (one atomic upsert: every process of
        a deployment counts into the same row)."""
        if self.is_sqlite:
            from sqlalchemy.dialects.sqlite import insert as dialect_insert
        else:
            from sqlalchemy.dialects.postgresql import insert as dialect_insert
        key = ",".join(f"{k}={labels[k]}" for k in sorted(labels))[:255]
        stmt = dialect_insert(self.counters).values(name=name, labels=key, value=by)
        with self.engine.begin() as conn:
            conn.execute(stmt.on_conflict_do_update(
                index_elements=["name", "labels"],
                set_={"value": self.counters.c.value + stmt.excluded.value}))

    def counter_values(self, name: str) -> list[tuple[dict[str, str], int]]:
        """``(labels, value)`` of every row of counter ``name``."""
        with self.engine.connect() as conn:
            rows = conn.execute(select(self.counters.c.labels, self.counters.c.value).where(
                self.counters.c.name == name).order_by(self.counters.c.labels)).all()
        return [(dict(p.split("=", 1) for p in labels.split(",") if "=" in p), int(value))
                for labels, value in rows]

    # -- results -------------------------------------------------------------------------------

    def table_names(self, run_id: str) -> list[str]:
        with self.engine.connect() as conn:
            return sorted(set(conn.execute(select(self.tables.c.name).where(
                self.tables.c.run_id == run_id)).scalars()))

    def iter_table(self, run_id: str, name: str) -> Iterator[pd.DataFrame]:
        """The chunks of one table, in chunk order, one DataFrame each (for streaming)."""
        with self.engine.connect() as conn:
            indices = list(conn.execute(select(self.tables.c.chunk_index).where(
                self.tables.c.run_id == run_id, self.tables.c.name == name)
                .order_by(self.tables.c.chunk_index)).scalars())
        for i in indices:
            with self.engine.connect() as conn:
                data = conn.execute(select(self.tables.c.data).where(
                    self.tables.c.run_id == run_id, self.tables.c.chunk_index == i,
                    self.tables.c.name == name)).scalar_one()
            yield _from_parquet(data)

    def load_table(self, run_id: str, name: str) -> pd.DataFrame:
        frames = [f for f in self.iter_table(run_id, name)]
        nonempty = [f for f in frames if len(f.columns)]
        if not nonempty:
            return frames[0] if frames else pd.DataFrame()
        return pd.concat(nonempty, ignore_index=True) if len(nonempty) > 1 else nonempty[0]

    def table_rows(self, run_id: str, name: str) -> int:
        with self.engine.connect() as conn:
            return int(conn.execute(select(func.coalesce(func.sum(self.tables.c.rows), 0)).where(
                self.tables.c.run_id == run_id, self.tables.c.name == name)).scalar_one())


def _dumps(value: Any) -> str:
    return json.dumps(_clean_json(value), allow_nan=False)


def _sqlite_immediate(engine: Engine) -> None:
    """SQLite: WAL, a busy timeout, and BEGIN IMMEDIATE so concurrent writers wait, not fail."""

    @event.listens_for(engine, "connect")
    def _connect(dbapi_conn, record):
        dbapi_conn.isolation_level = None
        cur = dbapi_conn.cursor()
        cur.execute("PRAGMA journal_mode=WAL")
        cur.execute("PRAGMA busy_timeout=60000")
        cur.execute("PRAGMA synchronous=NORMAL")
        cur.close()

    @event.listens_for(engine, "begin")
    def _begin(conn):
        conn.exec_driver_sql("BEGIN IMMEDIATE")
