"""The SQLite store (the embedded default) on a full disk (issue 28, "Faults").

The store lives on an 8 MB tmpfs mounted for the test (``mount -t tmpfs -o size=8m``: needs
root, as the tests have here and in CI; elsewhere the test skips with the reason). A campaign is
stored; a second one is under way when the disk is filled to the last byte. Then:

- the chunks that cannot be stored are not lost and do not fail their run: one log line each
  (``event=chunk_store_failed ... database or disk is full``), and they run again, 1, 2, 4 ... s
  later;
- a new job is refused with a clear error: 503 from the API, one sentence on the page (the job
  panel's message beside Run), one log line; never a traceback;
- once space is freed the running campaign completes with every flight stored once, and the
  stored campaign is intact (same flights, ``PRAGMA integrity_check`` ok).
"""

from __future__ import annotations

import logging
import os
import sqlite3
import subprocess
from pathlib import Path

import pytest

from jobs import JobService
from jobs.backends import EmbeddedBackend
from jobs.store import Store

from .conftest import wait_finished, wait_for

FIRST = {"flights": 12, "seed": 5, "chunk_flights": 3, "sleep_ms": 5}
SECOND = {"flights": 24, "seed": 6, "chunk_flights": 2, "sleep_ms": 150}


@pytest.fixture
def small_disk(tmp_path):
    disk = tmp_path / "disk"
    disk.mkdir()
    if os.geteuid() != 0:
        pytest.skip("mounting an 8 MB tmpfs for the full disk needs root")
    out = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=8m", "tmpfs", str(disk)],
                         capture_output=True, text=True)
    if out.returncode != 0:
        pytest.skip(f"cannot mount an 8 MB tmpfs here: {out.stderr.strip()}")
    try:
        yield disk
    finally:
        subprocess.run(["umount", "-l", str(disk)], check=False)


def _fill(disk: Path) -> Path:
    """Write a file until the disk has no byte left (unbuffered: nothing left to flush)."""
    filler = disk / "filler"
    fd = os.open(filler, os.O_WRONLY | os.O_CREAT, 0o600)
    try:
        for size in (1 << 16, 4096, 1):
            try:
                while os.write(fd, b"\0" * size):
                    pass
            except OSError:
                pass
    finally:
        os.close(fd)
    return filler


def _flights(service: JobService, job: str) -> list[int]:
    return sorted(service.result(job).tables["flights"]["flight_index"])


def test_a_full_disk_keeps_what_is_stored_says_so_and_resumes(small_disk, caplog):
    from web.app import create_app

    caplog.set_level(logging.INFO)
    path = small_disk / "runs.sqlite"
    store = Store(f"sqlite:///{path}")
    service = JobService(store, EmbeddedBackend(store, workers=1))
    try:
        first = service.submit("selftest_campaign", FIRST)
        assert wait_finished(service, first, 120)["status"] == "succeeded"
        stored_before = _flights(service, first)
        assert stored_before == list(range(FIRST["flights"]))

        second = service.submit("selftest_campaign", SECOND)
        wait_for(lambda: service.status(second)["units_done"] >= 4, 60, what="second under way")
        filler = _fill(small_disk)
        wait_for(lambda: "database or disk is full" in caplog.text
                 and "event=chunk_store_failed" in caplog.text, 60,
                 what="a chunk refused by the full disk")

        # a new job: refused, with the reason, by the API and on the page
        client = create_app(service).server.test_client()
        r = client.post("/api/jobs", json={"kind": "selftest_campaign",
                                           "params": {"flights": 2}})
        assert r.status_code == 503, r.get_data(as_text=True)
        assert "disk is full" in r.get_json()["error"]
        assert "Traceback" not in caplog.text
        from pages import _jobs_ui as jui

        class Inputs:
            valid, kind, params = True, "selftest_campaign", {"flights": 2}

        out = jui.choose_job(service, 1, {}, [], None, False, parse_inputs=lambda v: Inputs,
                             texts_of_params=lambda k, p: {}, kinds=["selftest_campaign"],
                             inputs=[], noun="campaign")
        assert out[2].startswith("The job could not be started. The run store's disk is full")
        assert "runs already stored are kept" in out[2]
        assert "event=store_unavailable" in caplog.text
        # what is stored reads as before, and the running campaign is not failed
        assert _flights(service, first) == stored_before
        assert service.status(second)["status"] == "running"

        filler.unlink()  # space again: the refused chunks go through
        status = wait_finished(service, second, 180)
        assert status["status"] == "succeeded", status
        assert _flights(service, second) == list(range(SECOND["flights"]))
        rows = store.chunk_rows(second)
        assert all(r["state"] == "done" for r in rows) and len(rows) == 12
        assert _flights(service, first) == stored_before
    finally:
        service.close()
    with sqlite3.connect(path) as conn:
        assert conn.execute("PRAGMA integrity_check").fetchone() == ("ok",)
