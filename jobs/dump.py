"""A portable dump of the run store: ``python -m jobs store backup FILE`` / ``restore FILE``.

The file is JSON lines (UTF-8; gzip-compressed when its name ends in ``.gz``)::

    {"format": "awe-ltol-store", "version": 1, "revision": "0003", "dialect": "sqlite", ...}
    {"run": {...}}                      one run's row (datetimes ISO 8601, JSON columns as JSON)
    {"chunk": {...}}                    each of its chunks
    {"table": {..., "data": "<base64>"}}  each of its result tables: the stored Parquet bytes
    ...                                 the next run, its chunks, its tables
    {"end": {"runs": N, "chunks": N, "tables": N}}

Results keep their stored bytes, so a dump moved from SQLite to PostgreSQL and back gives the
same tables bit for bit. The counters of :mod:`jobs.metrics` are not dumped (they are not runs).

Restoring merges: a run whose id the store already has is kept as stored, and the dump's rows of
that run are skipped (counted and said); the others are added, each run with its chunks and
tables in one transaction. Restoring the same dump twice changes nothing; nothing stored is ever
overwritten. The whole file is read and checked before anything is written: a bad file (not a
dump, a line that is not JSON, truncated, a revision this release does not know) raises
:class:`DumpError` naming the line, and the store is not touched.
"""

from __future__ import annotations

import base64
import binascii
import gzip
import io
import json
import os
from collections.abc import Iterator
from datetime import UTC, datetime
from pathlib import Path
from typing import IO, Any

from sqlalchemy import DateTime, LargeBinary, MetaData, Table, insert, select

from .store import Store, code_version

__all__ = ["DumpError", "backup", "restore", "FORMAT", "VERSION"]

FORMAT, VERSION = "awe-ltol-store", 1
#: the dump's record kinds and the store's table of each
TABLES = {"run": "jobs_runs", "chunk": "jobs_chunks", "table": "jobs_tables"}


class DumpError(ValueError):
    """A file that is not a dump this release can restore; the message names the line."""


def _open(path: str | os.PathLike, mode: str, gz: bool | None = None) -> IO[str]:
    if str(path).endswith(".gz") if gz is None else gz:
        return io.TextIOWrapper(gzip.open(path, mode + "b"), encoding="utf-8")
    return open(path, mode, encoding="utf-8")


def _encode(value: Any) -> Any:
    if isinstance(value, datetime):
        return value.isoformat()
    if isinstance(value, bytes | memoryview):
        return base64.b64encode(bytes(value)).decode("ascii")
    return value


def _reflect(store: Store, conn) -> dict[str, Table]:
    """The store's tables as they are (a store at any revision can be dumped)."""
    meta = MetaData(schema=store.schema)
    meta.reflect(conn, only=list(TABLES.values()))
    return {kind: meta.tables[f"{store.schema}.{name}" if store.schema else name]
            for kind, name in TABLES.items()}


def backup(store: Store, path: str | os.PathLike) -> dict[str, int]:
    """Write every run, chunk and result table of ``store`` to ``path`` (one consistent
    snapshot; written beside it first, then renamed); returns the counts."""
    from .migrations import current

    counts = {"runs": 0, "chunks": 0, "tables": 0}
    target = Path(path)
    partial = target.with_name(target.name + ".partial")
    conn = store.engine.connect()
    if not store.is_sqlite:  # one snapshot for the whole dump (SQLite's transaction is one)
        conn = conn.execution_options(isolation_level="REPEATABLE READ")
    try:
        with conn.begin(), _open(partial, "w", gz=target.name.endswith(".gz")) as out:
            tables = _reflect(store, conn)
            runs, chunks, results = tables["run"], tables["chunk"], tables["table"]
            head = {"format": FORMAT, "version": VERSION,
                    "revision": current(conn, store.schema), "dialect": conn.dialect.name,
                    "code_version": code_version(),
                    "created_at": datetime.now(UTC).isoformat(timespec="seconds")}
            out.write(json.dumps(head) + "\n")

            def write(kind: str, row) -> None:
                out.write(json.dumps({kind: {k: _encode(v) for k, v in row.items()}},
                                     allow_nan=False, separators=(",", ":")) + "\n")

            ids = list(conn.execute(select(runs.c.id).order_by(runs.c.created_at, runs.c.id))
                       .scalars())
            for run_id in ids:
                write("run", conn.execute(select(runs).where(runs.c.id == run_id))
                      .mappings().one())
                counts["runs"] += 1
                for row in conn.execute(select(chunks).where(chunks.c.run_id == run_id)
                                        .order_by(chunks.c.chunk_index)).mappings():
                    write("chunk", row)
                    counts["chunks"] += 1
                for row in conn.execute(select(results).where(results.c.run_id == run_id)
                                        .order_by(results.c.chunk_index, results.c.name))\
                        .mappings():
                    write("table", row)
                    counts["tables"] += 1
            out.write(json.dumps({"end": counts}) + "\n")
    except BaseException:
        partial.unlink(missing_ok=True)
        raise
    finally:
        conn.close()
    partial.replace(target)
    return counts


def _records(path: str | os.PathLike) -> Iterator[tuple[int, dict]]:
    """``(line number, record)`` of every line; DumpError for a line that is not a record."""
    try:
        with _open(path, "r") as lines:
            for n, line in enumerate(lines, 1):
                try:
                    record = json.loads(line)
                except ValueError as err:
                    raise DumpError(f"line {n} is not JSON ({err})") from None
                if not isinstance(record, dict) or not record:
                    raise DumpError(f"line {n} is not a JSON object")
                yield n, record
    except (OSError, EOFError, UnicodeDecodeError, gzip.BadGzipFile) as err:
        raise DumpError(f"cannot read it ({getattr(err, 'strerror', None) or err})") from None


def _decode(kind: str, row: Any, table: Table, n: int) -> dict:
    """A dumped row as the store's column values; DumpError naming what is wrong."""
    if not isinstance(row, dict):
        raise DumpError(f"line {n}: the {kind} is not a JSON object")
    unknown = set(row) - set(table.c.keys())
    if unknown:
        raise DumpError(f"line {n}: the {kind} has {', '.join(sorted(unknown))}, which this "
                        f"release's {table.name} does not (a dump of a newer release?)")
    out = {}
    for column in table.c:
        if column.name not in row:  # a dump of an older revision: the column's default
            if column.primary_key or (not column.nullable and column.default is None):
                raise DumpError(f"line {n}: the {kind} has no {column.name}")
            out[column.name] = column.default.arg if column.default is not None else None
            continue
        value = row[column.name]
        try:
            if value is not None and isinstance(column.type, DateTime):
                value = datetime.fromisoformat(value)
            elif value is not None and isinstance(column.type, LargeBinary):
                value = base64.b64decode(value, validate=True)
        except (TypeError, ValueError, binascii.Error):
            raise DumpError(f"line {n}: the {kind}'s {column.name} is not "
                            + ("an ISO 8601 time" if isinstance(column.type, DateTime)
                               else "base64")) from None
        if value is None and not column.nullable:
            raise DumpError(f"line {n}: the {kind}'s {column.name} is null")
        out[column.name] = value
    return out


def _fill_duration(chunk: dict) -> None:
    """A chunk of a dump made before revision 0003: its duration as that migration fills it."""
    if chunk.get("duration_s") is None and chunk["state"] in ("done", "partial") and \
            chunk.get("started_at") and chunk.get("finished_at"):
        chunk["duration_s"] = (chunk["finished_at"] - chunk["started_at"]).total_seconds()


def _runs(store: Store, path) -> Iterator[tuple[dict, list[dict], list[dict]]]:
    """Each run of the dump with its chunks and tables, checked (DumpError naming the line)."""
    from .migrations import revisions

    tables = {"run": store.runs, "chunk": store.chunks, "table": store.tables}
    records = _records(path)
    first = next(records, None)
    if first is None:
        raise DumpError("it is empty")
    head = first[1]
    if head.get("format") != FORMAT:
        raise DumpError(f"line 1 is not the head of a run store dump (format {FORMAT!r})")
    if head.get("version") != VERSION:
        raise DumpError(f"line 1: dump version {head.get('version')!r}, this release reads "
                        f"{VERSION}")
    known = [r for r, _ in revisions()]
    if head.get("revision") not in known:
        raise DumpError(f"line 1: the dump is of store revision {head.get('revision')!r}, "
                        f"which this release (revisions {', '.join(known)}) does not know")
    run, chunks, results = None, [], []
    counts = {"runs": 0, "chunks": 0, "tables": 0}
    for n, record in records:
        if "end" in record:
            if record["end"] != counts:
                raise DumpError(f"line {n}: the end says {record['end']}, the file holds "
                                f"{counts}")
            if next(records, None) is not None:
                raise DumpError(f"line {n + 1}: lines after the end")
            if run is not None:
                yield run, chunks, results
            return
        if len(record) != 1 or next(iter(record)) not in tables:
            raise DumpError(f"line {n}: not a run, chunk, table or end record")
        kind, row = next(iter(record.items()))
        row = _decode(kind, row, tables[kind], n)
        if kind == "run":
            if run is not None:
                yield run, chunks, results
            run, chunks, results = row, [], []
            counts["runs"] += 1
            continue
        if run is None or row["run_id"] != run["id"]:
            raise DumpError(f"line {n}: a {kind} of run {row['run_id']} outside that run")
        if kind == "chunk":
            if head["revision"] < "0003":
                _fill_duration(row)
            chunks.append(row)
            counts["chunks"] += 1
        else:
            results.append(row)
            counts["tables"] += 1
    raise DumpError("it ends without its end line (truncated?)")


def restore(store: Store, path: str | os.PathLike) -> dict[str, int]:
    """Add the dump's runs that ``store`` does not have (never overwriting one it has);
    returns ``{"runs", "chunks", "tables", "kept"}``: what was added, and the runs already
    stored that were kept as they were."""
    for _ in _runs(store, path):  # the whole file checked before anything is written
        pass
    out = {"runs": 0, "chunks": 0, "tables": 0, "kept": 0}
    for run, chunks, results in _runs(store, path):
        with store.engine.begin() as conn:
            if conn.execute(select(store.runs.c.id).where(store.runs.c.id == run["id"])) \
                    .first() is not None:
                out["kept"] += 1
                continue
            conn.execute(insert(store.runs).values(**run))
            if chunks:
                conn.execute(insert(store.chunks), chunks)
            if results:
                conn.execute(insert(store.tables), results)
        out["runs"] += 1
        out["chunks"] += len(chunks)
        out["tables"] += len(results)
    return out
