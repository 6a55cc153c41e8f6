"""``python -m jobs store backup`` / ``restore`` (jobs.dump): SQLite -> dump -> PostgreSQL ->
dump -> SQLite keeps every run, chunk and result; a restore merges without overwriting; a bad
file is refused in one line with the store untouched."""

from __future__ import annotations

import gzip
import json
import secrets
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from jobs import JobService
from jobs.backends import InlineBackend
from jobs.cli import main
from jobs.store import Store

from .conftest import PG_URL, SESSION, _pg_up, require
from .test_migrations import FIXTURE, TABLES, _raw_rows, _store_rows


def _rich_store(path: Path) -> Store:
    """The previous release's fixture, upgraded, and runs of this release beside it."""
    shutil.copy(FIXTURE, path)
    store = Store(f"sqlite:///{path}")
    service = JobService(store, InlineBackend(store))
    service.submit("selftest_campaign", {"flights": 5, "chunk_flights": 2, "seed": 9})
    run = store.create_run("selftest_campaign", {"note": "ünïcödé ✈", "wind": [0.5, 1e-300]},
                           seed=2**40, n_chunks=1, units_total=1, unit_name="flights",
                           backend="celery", submitter="token:ci")
    store.claim_chunk(run, 0, "host:1")
    store.complete_chunk(run, 0, tables={"odd": pd.DataFrame({
        "x": [np.nan, -0.0, 1e308], "s": ["a", None, "ç"], "b": [True, False, True]})},
        summary={"nan": float("nan")}, units=1, partial=True)
    store.finish(run, "cancelled", {"flights": 1}, True, "stopped")
    return store


def _pg(tag: str) -> Store:
    require(_pg_up() is None, _pg_up() or "")
    return Store(PG_URL, schema=f"awe_test_{SESSION}_{tag}{secrets.token_hex(2)}")


def _equal(a: dict, b: dict) -> None:
    for name in TABLES:
        assert len(a[name]) == len(b[name]) > 0, name
        for x, y in zip(a[name], b[name], strict=True):
            assert x == y, (name, x, y)


def _cli(capsys, url: str, schema: str | None, *args: str) -> tuple[int, str, str]:
    code = main(["store", "--url", url, *(["--schema", schema] if schema else []), *args])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_sqlite_to_postgresql_and_back_keeps_every_run_chunk_and_result(tmp_path, capsys):
    source = _rich_store(tmp_path / "source.sqlite")
    pg = _pg("dump")
    back = None
    try:
        first, second = tmp_path / "one.jsonl", tmp_path / "two.jsonl.gz"
        code, out, err = _cli(capsys, source.url, None, "backup", str(first))
        assert code == 0 and "7 runs" in out, err
        code, out, err = _cli(capsys, pg.url, pg.schema, "restore", str(first))
        assert code == 0 and "restored 7 runs" in out, err
        code, out, err = _cli(capsys, pg.url, pg.schema, "backup", str(second))
        assert code == 0, err
        back_url = f"sqlite:///{tmp_path}/back.sqlite"
        code, out, err = _cli(capsys, back_url, None, "restore", str(second))
        assert code == 0, err
        back = Store(back_url)
        rows = _store_rows(source)
        _equal(rows, _store_rows(pg))
        _equal(rows, _store_rows(back))
        # the dumps themselves: equal line for line but the head (dialect, time)
        one = first.read_text().splitlines()
        two = gzip.decompress(second.read_bytes()).decode().splitlines()
        assert one[1:] == two[1:]
        assert json.loads(two[0])["dialect"] == "postgresql"
        # and the results read back as they were written
        odd = [r for r in rows["jobs_runs"] if r["submitter"] == "token:ci"][0]["id"]
        pd.testing.assert_frame_equal(back.load_table(odd, "odd"), source.load_table(odd, "odd"))
    finally:
        for store in (source, back):
            if store is not None:
                store.dispose()
        pg.drop()
        pg.dispose()


def test_a_dump_of_the_previous_release_store_restores_into_this_one(tmp_path, capsys):
    """A store backed up before its upgrade (revision 0002) restores into a store at head,
    with the chunk durations filled in as migration 0003 fills them."""
    old = tmp_path / "old.sqlite"
    shutil.copy(FIXTURE, old)
    raw = _raw_rows(old)
    dump = tmp_path / "old.jsonl"
    code, _, err = _cli(capsys, f"sqlite:///{old}", None, "backup", str(dump))
    assert code == 0, err
    assert json.loads(dump.read_text().splitlines()[0])["revision"] == "0002"
    assert _raw_rows(old) == raw  # the backup did not upgrade it
    new_url = f"sqlite:///{tmp_path}/new.sqlite"
    assert _cli(capsys, new_url, None, "restore", str(dump))[0] == 0
    upgraded = Store(f"sqlite:///{old}")  # the same store, upgraded by its migrations
    restored = Store(new_url)
    try:
        _equal(_store_rows(upgraded), _store_rows(restored))
    finally:
        upgraded.dispose()
        restored.dispose()


def test_restore_into_a_store_with_runs_merges_and_never_overwrites(tmp_path, capsys):
    source = _rich_store(tmp_path / "source.sqlite")
    small, full = tmp_path / "small.jsonl", tmp_path / "full.jsonl"
    assert _cli(capsys, source.url, None, "backup", str(small))[0] == 0
    old_runs = _store_rows(source)["jobs_runs"]
    old_ids = [r["id"] for r in old_runs]
    queued = next(r["id"] for r in old_runs if r["status"] == "queued")
    added = source.create_run("selftest_campaign", {}, seed=None, n_chunks=1, units_total=1,
                              unit_name="flights", backend="inline")
    assert _cli(capsys, source.url, None, "backup", str(full))[0] == 0
    source.dispose()
    target = Store(f"sqlite:///{tmp_path}/target.sqlite")
    try:
        mine = target.create_run("selftest_campaign", {}, seed=None, n_chunks=1, units_total=1,
                                 unit_name="flights", backend="inline")
        assert _cli(capsys, target.url, None, "restore", str(small))[0] == 0
        assert target.fail(queued, "changed here after the first restore")
        before = _store_rows(target)
        code, out, err = _cli(capsys, target.url, None, "restore", str(full))
        assert code == 0, err
        assert "restored 1 runs" in out, out
        assert f"{len(old_ids)} runs the store already had were kept as stored" in out
        after = _store_rows(target)
        by_id = {r["id"]: r for r in after["jobs_runs"]}
        assert set(by_id) == {mine, added, *old_ids}
        for name in TABLES:  # everything stored before is still there, unchanged
            assert all(row in after[name] for row in before[name]), name
        assert by_id[queued]["error"] == "changed here after the first restore"
        # a second restore of the same dump changes nothing
        code, out, _ = _cli(capsys, target.url, None, "restore", str(full))
        assert code == 0 and "restored 0 runs" in out
        assert _store_rows(target) == after
    finally:
        target.dispose()


def _lines(tmp_path: Path) -> list[str]:
    store = _rich_store(tmp_path / "s.sqlite")
    dump = tmp_path / "d.jsonl"
    from jobs.dump import backup

    backup(store, dump)
    store.dispose()
    return dump.read_text().splitlines()


def _broken(lines: list[str]) -> dict[str, tuple[str, str]]:
    """name -> (file text, what the one-line message must say)."""
    head = json.loads(lines[0])
    run = json.loads(lines[1])
    return {
        "not json": ("\n".join(lines[:3] + ["{oops"] + lines[3:]), "line 4 is not JSON"),
        "truncated": ("\n".join(lines[:-1]), "without its end line"),
        "cut mid-line": ("\n".join(lines)[:-20], "is not JSON"),
        "not a dump": ('{"hello": 1}\n', "line 1 is not the head of a run store dump"),
        "empty": ("", "it is empty"),
        "newer revision": ("\n".join([json.dumps({**head, "revision": "9999"})] + lines[1:]),
                           "revision '9999', which this release"),
        "unknown column": ("\n".join([lines[0], json.dumps({"run": {**run["run"],
                                                                    "colour": "red"}})]
                                     + lines[2:]), "line 2: the run has colour"),
        "bad time": ("\n".join([lines[0], json.dumps({"run": {**run["run"],
                                                              "created_at": "yesterday"}})]
                               + lines[2:]), "created_at is not an ISO 8601 time"),
        "counts": ("\n".join(lines[:-1] + ['{"end": {"runs": 1, "chunks": 0, "tables": 0}}']),
                   "the end says"),
    }


def test_a_bad_dump_is_refused_in_one_line_and_the_store_is_untouched(tmp_path, capsys):
    lines = _lines(tmp_path)
    target = Store(f"sqlite:///{tmp_path}/target.sqlite")
    try:
        for name, (content, message) in _broken(lines).items():
            path = tmp_path / f"{name.replace(' ', '-')}.jsonl"
            path.write_text(content)
            code, out, err = _cli(capsys, target.url, None, "restore", str(path))
            assert code == 2, (name, out, err)
            assert message in err and len(err.strip().splitlines()) == 1, (name, err)
            assert target.count_runs() == 0, name  # nothing of it written
        code, _, err = _cli(capsys, target.url, None, "restore", str(tmp_path / "none.jsonl"))
        assert code == 2 and "cannot read it" in err
        (tmp_path / "fake.jsonl.gz").write_text("\n".join(lines))
        code, _, err = _cli(capsys, target.url, None, "restore", str(tmp_path / "fake.jsonl.gz"))
        assert code == 2 and "cannot read it" in err
    finally:
        target.dispose()


@pytest.mark.parametrize("suffix", [".jsonl", ".jsonl.gz"])
def test_a_backup_that_fails_leaves_no_file_that_looks_complete(tmp_path, suffix, monkeypatch):
    store = _rich_store(tmp_path / "s.sqlite")
    from jobs import dump as dump_module

    calls = []

    def failing(value):
        calls.append(1)
        if len(calls) > 5:
            raise RuntimeError("disk full")
        return value if not isinstance(value, bytes | memoryview) else "x"

    monkeypatch.setattr(dump_module, "_encode", failing)
    target = tmp_path / f"d{suffix}"
    try:
        with pytest.raises(RuntimeError, match="disk full"):
            dump_module.backup(store, target)
    finally:
        store.dispose()
    assert not target.exists() and list(tmp_path.glob("d*")) == []
