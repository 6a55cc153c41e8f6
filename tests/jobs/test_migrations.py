"""The run store's migrations (jobs.migrations) on SQLite and on the real PostgreSQL server.

``data/store-0002.sqlite`` is a store as the release before migrations wrote it (revision 0002,
made by ``data/make_store_fixture.py``): it must upgrade to this release's head with every run,
chunk and result as it was, on SQLite as a file and on PostgreSQL with its rows copied into a
schema that migrations brought to 0002.
"""

from __future__ import annotations

import secrets
import shutil
import sqlite3
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from sqlalchemy import MetaData, insert, text

from jobs import JobService
from jobs.backends import InlineBackend
from jobs.migrations import StoreSchemaError, current, head, revisions, upgrade
from jobs.store import Store

from .conftest import PG_URL, ROOT, SESSION, _pg_up, require

FIXTURE = Path(__file__).parent / "data" / "store-0002.sqlite"
TABLES = ("jobs_runs", "jobs_chunks", "jobs_tables")
KEYS = {"jobs_runs": ("id",), "jobs_chunks": ("run_id", "chunk_index"),
        "jobs_tables": ("run_id", "chunk_index", "name")}


def _raw_rows(path: Path) -> dict[str, list[dict]]:
    """The fixture's rows as sqlite3 reads them, untouched by this release's code."""
    with sqlite3.connect(path) as conn:
        conn.row_factory = sqlite3.Row
        return {t: [dict(r) for r in conn.execute(
            f"SELECT * FROM {t} ORDER BY {', '.join(KEYS[t])}")] for t in TABLES}


def _store_rows(store: Store) -> dict[str, list[dict]]:
    out = {}
    with store.engine.connect() as conn:
        for name in TABLES:
            table = getattr(store, {"jobs_runs": "runs", "jobs_chunks": "chunks",
                                    "jobs_tables": "tables"}[name])
            out[name] = [dict(r) for r in conn.execute(
                table.select().order_by(*(table.c[k] for k in KEYS[name]))).mappings()]
    return out


def _same_as_fixture(store: Store, raw: dict[str, list[dict]]) -> None:
    """Every fixture row is in the store, every column equal (as the store's types read it)."""
    import json
    from datetime import datetime

    have = _store_rows(store)
    for name in TABLES:
        assert len(have[name]) == len(raw[name]) > 0, name
        for old, new in zip(raw[name], have[name], strict=True):
            for column, value in old.items():
                got = new[column]
                if isinstance(got, datetime):
                    got = got.isoformat(sep=" ")
                elif isinstance(got, dict | list):
                    value = json.loads(value)
                elif isinstance(got, bool):
                    value = bool(value)
                assert got == value, (name, column, old, new)


def _durations_filled(store: Store) -> None:
    """Migration 0003 filled in each stored chunk's duration from its two timestamps."""
    rows = _store_rows(store)["jobs_chunks"]
    for row in rows:
        if row["state"] in ("done", "partial"):
            expected = (row["finished_at"] - row["started_at"]).total_seconds()
            assert row["duration_s"] == expected, row
            assert row["duration_s"] > 0
        else:
            assert row["duration_s"] is None, row


def _still_works(store: Store) -> None:
    """The upgraded store serves the old runs' results and takes new runs."""
    service = JobService(store, InlineBackend(store))
    runs = {r["kind"]: r for r in service.list_runs(status="succeeded")}
    sweep = service.result(runs["sweep"]["id"]).tables["designs"]
    assert len(sweep) == 94 and sweep["wingspan_m"].notna().all()
    campaign = service.result(runs["selftest_campaign"]["id"]).tables["flights"]
    assert list(campaign["flight_index"]) == list(range(6))
    new = service.submit("selftest_campaign", {"flights": 4, "chunk_flights": 2})
    assert service.status(new)["status"] == "succeeded"
    assert service.store.count_active("alice") == 1  # the fixture's queued run, by submitter


def _copy(tmp_path: Path) -> Path:
    path = tmp_path / "store.sqlite"
    shutil.copy(FIXTURE, path)
    return path


def test_revisions_are_one_line_and_the_head_is_the_last():
    revs = revisions()
    assert [r for r, _ in revs] == sorted(r for r, _ in revs)
    assert head() == revs[-1][0] and all(doc for _, doc in revs)


def test_the_previous_release_store_upgrades_on_sqlite_with_everything_intact(tmp_path):
    path = _copy(tmp_path)
    raw = _raw_rows(path)
    with sqlite3.connect(path) as conn:  # no version table: it is from before migrations
        assert not conn.execute("SELECT name FROM sqlite_master WHERE name = "
                                "'jobs_alembic_version'").fetchall()
    store = Store(f"sqlite:///{path}")  # as the embedded store opens at start
    try:
        with store.engine.connect() as conn:
            assert current(conn) == head()
        _same_as_fixture(store, raw)
        _durations_filled(store)
        _still_works(store)
    finally:
        store.dispose()


def _pg_store(tag: str) -> Store:
    require(_pg_up() is None, _pg_up() or "")
    return Store(PG_URL, schema=f"awe_test_{SESSION}_{tag}", migrate="none")


def _load_fixture_rows(store: Store, raw: dict[str, list[dict]]) -> None:
    """The fixture's rows into a store at 0002, through SQLAlchemy's types of that schema."""
    from datetime import datetime

    meta = MetaData(schema=store.schema)
    with store.engine.begin() as conn:
        meta.reflect(conn, only=list(TABLES))
        for name in TABLES:
            table = meta.tables[f"{store.schema}.{name}"]
            rows = []
            for row in raw[name]:
                row = dict(row)
                for column in table.c:
                    value = row.get(column.name)
                    if isinstance(value, str) and column.type.python_type is datetime:
                        row[column.name] = datetime.fromisoformat(value)
                    elif column.type.python_type is bool:
                        row[column.name] = bool(value)
                    elif column.type.python_type is dict and isinstance(value, str):
                        row[column.name] = __import__("json").loads(value)
                rows.append(row)
            conn.execute(insert(table), rows)


def test_the_previous_release_store_upgrades_on_postgresql_with_everything_intact():
    """The release before migrations made a PostgreSQL schema by create_all, which named the
    indexes after the schema too (``ix_<schema>_jobs_runs_kind``) and kept no version: the
    schema of 0002 made so, the fixture's rows in it, then opened as the app opens it."""
    store = _pg_store("upgrade")
    try:
        assert upgrade(store, "0002") == (None, "0002")
        raw = _raw_rows(FIXTURE)
        _load_fixture_rows(store, raw)
        with store.engine.begin() as conn:
            for column in ("kind", "status", "created_at", "submitter"):
                conn.exec_driver_sql(f'ALTER INDEX "{store.schema}".ix_jobs_runs_{column} '
                                     f"RENAME TO ix_{store.schema}_jobs_runs_{column}")
            conn.exec_driver_sql(f'DROP TABLE "{store.schema}".jobs_alembic_version')
            assert current(conn, store.schema) == "0002"  # what its tables show
        opened = Store(store.url, store.schema)
        try:
            with opened.engine.connect() as conn:
                assert current(conn, store.schema) == head()
            _same_as_fixture(opened, raw)
            _durations_filled(opened)
            assert _schema_diff(opened) == []  # the indexes renamed as migrations name them
            _still_works(opened)
        finally:
            opened.dispose()
    finally:
        store.drop()
        store.dispose()


def test_a_store_from_before_submitter_is_stamped_0001_and_upgraded(tmp_path):
    """What the store once did by hand (add ``submitter``) is migration 0002 now."""
    path = _copy(tmp_path)
    with sqlite3.connect(path) as conn:
        conn.execute("DROP INDEX ix_jobs_runs_submitter")
        conn.execute("ALTER TABLE jobs_runs DROP COLUMN submitter")
    raw = _raw_rows(path)
    store = Store(f"sqlite:///{path}")
    try:
        _same_as_fixture(store, raw)
        assert {r.submitter for r in store.list_runs()} == {""}
        with store.engine.connect() as conn:
            assert current(conn) == head()
            indexes = {r[0] for r in conn.execute(text(
                "SELECT name FROM sqlite_master WHERE type = 'index'"))}
        assert "ix_jobs_runs_submitter" in indexes
    finally:
        store.dispose()


def _schema_diff(store: Store) -> list:
    from alembic.autogenerate import compare_metadata
    from alembic.runtime.migration import MigrationContext

    with store.engine.connect() as conn:
        context = MigrationContext.configure(conn, opts={
            "include_schemas": bool(store.schema),
            "include_name": lambda name, kind, parent: kind != "schema" or name == store.schema})
        diff = compare_metadata(context, store.metadata)
    return [d for d in diff if "jobs_alembic_version" not in str(d)]


def test_migrations_make_the_schema_the_code_queries(any_store):
    """From an empty database to head: exactly the tables, columns, types and indexes of
    jobs.store's model (Alembic's own comparison)."""
    assert _schema_diff(any_store) == []


def test_an_upgraded_legacy_store_has_the_schema_of_a_fresh_one(tmp_path):
    store = Store(f"sqlite:///{_copy(tmp_path)}")
    try:
        assert _schema_diff(store) == []
    finally:
        store.dispose()


def test_a_failed_upgrade_leaves_the_store_as_it_was(tmp_path):
    """All migrations of one upgrade in one transaction: 0003 fails on a table in its way,
    and 0003's column is not left behind."""
    path = _copy(tmp_path)
    with sqlite3.connect(path) as conn:
        conn.execute("CREATE TABLE jobs_counters (x INTEGER)")
    raw = _raw_rows(path)
    with pytest.raises(Exception, match="jobs_counters"):
        Store(f"sqlite:///{path}")
    with sqlite3.connect(path) as conn:
        columns = {r[1] for r in conn.execute("PRAGMA table_info(jobs_chunks)")}
        stamped = conn.execute("SELECT name FROM sqlite_master WHERE name = "
                               "'jobs_alembic_version'").fetchall()
    assert "duration_s" not in columns and not stamped
    assert _raw_rows(path) == raw


def test_check_mode_refuses_a_store_behind_head_and_names_the_command(tmp_path):
    path = _copy(tmp_path)
    with pytest.raises(StoreSchemaError, match=r"revision 0002.*python -m jobs store upgrade"):
        Store(f"sqlite:///{path}", migrate="check")
    with pytest.raises(StoreSchemaError, match="has no tables"):
        Store(f"sqlite:///{tmp_path}/empty.sqlite", migrate="check")
    Store(f"sqlite:///{path}").dispose()  # upgraded: now check passes
    Store(f"sqlite:///{path}", migrate="check").dispose()
    with pytest.raises(ValueError, match="AWE_DB_MIGRATE='later' is not allowed"):
        Store(f"sqlite:///{path}", migrate="later")


def test_a_store_of_a_newer_release_is_refused_in_every_mode(tmp_path):
    path = _copy(tmp_path)
    Store(f"sqlite:///{path}").dispose()
    with sqlite3.connect(path) as conn:
        conn.execute("UPDATE jobs_alembic_version SET version_num = '9999'")
    for mode in ("upgrade", "check"):
        with pytest.raises(StoreSchemaError, match="revision 9999.*newer release"):
            Store(f"sqlite:///{path}", migrate=mode)


def _cli(capsys, *args: str) -> tuple[int, str, str]:
    """``python -m jobs store ARGS`` in this process (one test below runs the module)."""
    from jobs.cli import main

    code = main(["store", *args])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_the_command_line_current_upgrade_history(tmp_path, capsys, monkeypatch):
    url = f"sqlite:///{_copy(tmp_path)}"
    code, out, err = _cli(capsys, "--url", url, "current")
    assert code == 0 and "0002 (from before migrations" in out and "store upgrade" in out, err
    code, out, err = _cli(capsys, "--url", url, "upgrade")
    assert code == 0 and f"upgraded from 0002 to {head()}" in out, err
    code, out, _ = _cli(capsys, "--url", url, "upgrade")
    assert code == 0 and "nothing to do" in out
    assert _cli(capsys, "--url", url, "current")[1].strip().endswith(f"{head()} (head)")
    history = _cli(capsys, "history")[1].splitlines()
    assert [line.split()[0] for line in history] == [r for r, _ in revisions()]
    assert history[-1].endswith("(head)")
    # the app's default store (AWE_DATA_DIR) without --url
    monkeypatch.delenv("DATABASE_URL", raising=False)
    monkeypatch.setenv("AWE_DATA_DIR", str(tmp_path / "d"))
    code, out, _ = _cli(capsys, "upgrade")
    assert code == 0 and "upgraded from an empty store" in out
    assert (tmp_path / "d" / "runs.sqlite").exists()


def test_python_m_jobs_runs_the_command_line(tmp_path):
    import os

    env = {**os.environ, "PYTHONPATH": str(ROOT), "AWE_DATA_DIR": str(tmp_path)}
    env.pop("DATABASE_URL", None)
    out = subprocess.run([sys.executable, "-m", "jobs", "store", "current"], cwd=ROOT, env=env,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0 and "none (an empty store" in out.stdout, out.stderr
    out = subprocess.run([sys.executable, "-m", "jobs", "store", "upgrade", "--revision", "x"],
                         cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1, out.stderr


@pytest.mark.parametrize("args, message", [
    (["upgrade", "--revision", "7"], "--revision='7' is not allowed: head or one of 0001"),
    (["downgrade"], "invalid choice: 'downgrade'"),
    (["--url", "nodb://x", "current"], "--url is not allowed"),
    (["backup", "/no/such/folder/x.jsonl"], "FILE='/no/such/folder/x.jsonl' is not allowed"),
])
def test_the_command_line_refuses_bad_input_in_one_line(tmp_path, capsys, monkeypatch, args,
                                                        message):
    monkeypatch.delenv("DATABASE_URL", raising=False)
    monkeypatch.setenv("AWE_DATA_DIR", str(tmp_path))
    code, out, err = _cli(capsys, *args)
    assert code == 2 and message in err, err
    assert len(err.strip().splitlines()) == 1 and out == ""


def test_the_command_line_says_in_one_line_when_the_store_is_unreachable(capsys):
    code, _, err = _cli(capsys, "--url", "postgresql://postgres@127.0.0.1:1/none", "current")
    assert code == 1 and "OperationalError" in err
    assert len(err.strip().splitlines()) == 1


def test_processes_upgrading_one_fresh_sqlite_store_at_once(tmp_path):
    """The embedded backend's worker processes open the store the app just created."""
    import multiprocessing

    ctx = multiprocessing.get_context("spawn")
    url = f"sqlite:///{tmp_path}/race.sqlite"
    procs = [ctx.Process(target=_open_store, args=(url,)) for _ in range(3)]
    for p in procs:
        p.start()
    for p in procs:
        p.join(60)
    assert [p.exitcode for p in procs] == [0, 0, 0]
    store = Store(url, migrate="check")
    store.dispose()


def _open_store(url: str) -> None:
    Store(url).dispose()


def test_a_pg_schema_made_by_migrations_keeps_the_version_beside_its_tables():
    store = _pg_store(f"ver{secrets.token_hex(2)}")
    try:
        upgrade(store)
        with store.engine.connect() as conn:
            tables = set(conn.execute(text(
                "SELECT table_name FROM information_schema.tables WHERE table_schema = :s"),
                {"s": store.schema}).scalars())
        assert tables == {"jobs_runs", "jobs_chunks", "jobs_tables", "jobs_counters",
                          "jobs_alembic_version"}
        frame = pd.DataFrame({"x": [1.0]})
        run = store.create_run("selftest_campaign", {}, seed=None, n_chunks=1, units_total=1,
                               unit_name="flights", backend="inline")
        assert store.claim_chunk(run, 0)
        assert store.complete_chunk(run, 0, tables={"t": frame}, summary={}, units=1,
                                    partial=False)
        assert store.chunk_rows(run)[0]["duration_s"] >= 0
    finally:
        store.drop()
        store.dispose()
