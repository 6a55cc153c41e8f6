"""The run store's schema, versioned by Alembic migrations (``versions/``, one file a revision).

``python -m jobs store upgrade|current|history`` (:mod:`jobs.cli`) runs them; every
:class:`~jobs.store.Store` checks its store at start (:func:`ensure`): with
``AWE_DB_MIGRATE=upgrade`` (the default, and what the embedded SQLite store of ``make run``
uses) it upgrades the store to this release's head, with ``AWE_DB_MIGRATE=check`` (the compose
deployment's web and workers, whose one-off ``migrate`` service upgrades first) it refuses to
start on a store not at head, naming the command.

The revision is kept in ``jobs_alembic_version`` beside the tables (in their PostgreSQL schema,
when the store has one). A store made before migrations has no such table: it is stamped with
the revision its tables show (0001 without ``jobs_runs.submitter``, 0002 with it), then
upgraded. Every migration of one upgrade runs in one transaction (PostgreSQL and SQLite both
roll DDL back): an upgrade that fails leaves the store as it was.
"""

from __future__ import annotations

import logging
from pathlib import Path

from sqlalchemy import inspect
from sqlalchemy.engine import Connection

from ..logsetup import event

__all__ = ["VERSION_TABLE", "MODES", "StoreSchemaError", "head", "revisions", "current",
           "ensure", "upgrade"]

#: the table that holds the store's revision
VERSION_TABLE = "jobs_alembic_version"
#: what a Store does at start with a store behind this release (AWE_DB_MIGRATE)
MODES = ("upgrade", "check", "none")
_DIR = Path(__file__).resolve().parent
#: the advisory lock taken while a PostgreSQL store is created or upgraded (processes that
#: start together on a fresh database wait for the first one)
PG_LOCK = 7305481


log = logging.getLogger("jobs.migrations")
# Alembic's own lines (its plugins, the dialect, one per migration) at every start are noise
# in the app's and the workers' logs: an upgrade logs one store_upgraded event instead
logging.getLogger("alembic").setLevel(logging.WARNING)


class StoreSchemaError(RuntimeError):
    """The store is not at this release's revision and may not be upgraded here."""


def _config(connection: Connection | None = None, schema: str | None = None):
    from alembic.config import Config

    cfg = Config()
    cfg.set_main_option("script_location", str(_DIR))
    cfg.set_main_option("path_separator", "os")
    cfg.attributes["connection"] = connection
    cfg.attributes["schema"] = schema
    return cfg


_SCRIPT = None


def _script():
    global _SCRIPT
    if _SCRIPT is None:
        from alembic.script import ScriptDirectory

        _SCRIPT = ScriptDirectory.from_config(_config())
    return _SCRIPT


def head() -> str:
    """This release's revision."""
    return _script().get_current_head()


def revisions() -> list[tuple[str, str]]:
    """``(revision, the first paragraph of its description)``, oldest first."""
    out = [(s.revision, " ".join((s.doc or "").strip().split("\n\n")[0].split()))
           for s in _script().walk_revisions()]
    return out[::-1]


def current(connection: Connection, schema: str | None = None) -> str | None:
    """The store's revision: its version table's, else (a store made before migrations) the
    one its tables show, else None (an empty database)."""
    from alembic.runtime.migration import MigrationContext

    context = MigrationContext.configure(connection, opts={
        "version_table": VERSION_TABLE, "version_table_schema": schema})
    revision = context.get_current_revision()
    return revision if revision is not None else _legacy_revision(connection, schema)


def _legacy_revision(connection: Connection, schema: str | None) -> str | None:
    inspector = inspect(connection)
    if not inspector.has_table("jobs_runs", schema=schema):
        return None
    columns = {c["name"] for c in inspector.get_columns("jobs_runs", schema=schema)}
    return "0002" if "submitter" in columns else "0001"


def _stamp_legacy(connection: Connection, schema: str | None, revision: str) -> None:
    """A store made before migrations: its indexes named as migrations name them, then the
    revision its tables show recorded. Before migrations, SQLAlchemy named an index after the
    schema too (``ix_<schema>_jobs_runs_kind`` in a PostgreSQL schema: renamed), and the store
    added ``submitter`` without its index (created)."""
    from alembic import command

    have = {i["name"] for i in inspect(connection).get_indexes("jobs_runs", schema=schema)}
    table = f'"{schema}".jobs_runs' if schema else "jobs_runs"
    columns = ("kind", "status", "created_at") + (("submitter",) if revision == "0002" else ())
    for column in columns:
        name, old = f"ix_jobs_runs_{column}", f"ix_{schema}_jobs_runs_{column}"
        if name in have:
            continue
        if schema and old in have:
            connection.exec_driver_sql(f'ALTER INDEX "{schema}"."{old}" RENAME TO "{name}"')
        else:
            connection.exec_driver_sql(f'CREATE INDEX "{name}" ON {table} ({column})')
    command.stamp(_config(connection, schema), revision)


def _is_stamped(connection: Connection, schema: str | None) -> bool:
    return inspect(connection).has_table(VERSION_TABLE, schema=schema)


def upgrade(store, revision: str = "head") -> tuple[str | None, str]:
    """Upgrade ``store`` (a :class:`~jobs.store.Store`) to ``revision``, in one transaction;
    returns ``(revision before, revision after)``."""
    from alembic import command
    from sqlalchemy.schema import CreateSchema

    with store.engine.begin() as conn:
        if not store.is_sqlite:
            conn.exec_driver_sql(f"SELECT pg_advisory_xact_lock({PG_LOCK})")
            if store.schema:
                conn.execute(CreateSchema(store.schema, if_not_exists=True))
        before = current(conn, store.schema)
        if before is not None and before not in {r for r, _ in revisions()}:
            raise StoreSchemaError(_newer(store, before))
        if before is not None and not _is_stamped(conn, store.schema):
            _stamp_legacy(conn, store.schema, before)
        command.upgrade(_config(conn, store.schema), revision)
        after = current(conn, store.schema)
    if after != before:
        event(log, "store_upgraded", store=location(store), before=before or "empty",
              after=after)
    return before, after


def location(store) -> str:
    from sqlalchemy.engine import make_url

    url = make_url(store.url).render_as_string(hide_password=True)
    return url + (f" (schema {store.schema})" if store.schema else "")


def _newer(store, revision: str) -> str:
    return (f"the run store {location(store)} is at revision {revision}, which this release "
            f"(head {head()}) does not know: a newer release migrated it; run that release")


def ensure(store, mode: str = "upgrade") -> None:
    """Bring ``store`` to this release's head at start (``upgrade``), or refuse to go on with a
    store not at head (``check``: raises :class:`StoreSchemaError` naming the command), or do
    nothing (``none``: the command line, which reads any revision)."""
    if mode not in MODES:
        raise ValueError(f"AWE_DB_MIGRATE={mode!r} is not allowed: one of " + ", ".join(MODES))
    if mode == "none":
        return
    target = head()
    with store.engine.connect() as conn:  # the common case: at head, nothing to lock
        revision = current(conn, store.schema)
        stamped = _is_stamped(conn, store.schema)
    if revision == target and stamped:
        return
    if revision is not None and revision not in {r for r, _ in revisions()}:
        raise StoreSchemaError(_newer(store, revision))
    if mode == "check":
        state = "has no tables" if revision is None else f"is at revision {revision}"
        raise StoreSchemaError(f"the run store {location(store)} {state}, this release needs "
                               f"{target}: run `python -m jobs store upgrade` first (compose: "
                               "the migrate service)")
    upgrade(store)
