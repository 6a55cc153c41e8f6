"""Stopping ``make run``: Ctrl-C and SIGTERM end make, the app and every process the app started
(the embedded backend's worker processes, multiprocessing's resource tracker) within seconds,
and the job they interrupt is left unfinished in the run store, for the next ``make run`` to
resume (docs/jobs.md: "a run whose app process is gone is resumed by the next app").

``make run`` is started as the README says, in a process group of its own (a terminal's
foreground job) and on a free port; ``-o`` and ``VENV`` point it at the environment running the
tests, so it installs nothing. The processes are found by walking /proc before the signal; a
zombie (an orphan whose new parent has not reaped it yet) counts as ended. Takes about 90 s.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from .conftest import ROOT

MAKE = shutil.which("make")
VENV = Path(sys.prefix)
pytestmark = pytest.mark.skipif(MAKE is None or not (VENV / "bin" / "python").exists(),
                                reason="needs make and the tests' environment at sys.prefix")

#: 10 chunks of 4 fake flights of 0.5 s: 10 s on the two workers, so a stop 2-3 s in
#: interrupts it with chunks done, chunks running and chunks queued
CAMPAIGN = {"wind": 0, "flights": 40, "chunk_flights": 4, "sleep_ms": 500, "seed": 7}
#: what "within a few seconds" means here (on a machine shared with other test runs)
STOP_WITHIN_S = 5.0


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _clean_env() -> dict[str, str]:
    """The environment without the make variables of a ``make test`` around the tests."""
    return {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL")}


def _stat(pid: int) -> tuple[str, int, int] | None:
    """``(state, parent pid, process group)`` of a process, None when it is gone."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return None
    fields = text[text.rindex(")") + 2:].split()
    return fields[0], int(fields[1]), int(fields[2])


def _live(pid: int) -> bool:
    stat = _stat(pid)
    return stat is not None and stat[0] not in ("Z", "X")


def _descendants(root: int) -> set[int]:
    """Every live process below ``root`` (children, theirs, ...)."""
    parents = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit() and (stat := _stat(int(entry.name))) and stat[0] != "Z":
            parents[int(entry.name)] = stat[1]
    found, frontier = set(), {root}
    while frontier:
        frontier = {pid for pid, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


def _in_group(pgid: int) -> set[int]:
    return {int(e.name) for e in Path("/proc").iterdir()
            if e.name.isdigit() and (s := _stat(int(e.name))) and s[2] == pgid and
            s[0] not in ("Z", "X")}


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _sigint_disposition(pid: int):
    """SIG_IGN when the process ignores SIGINT (its SigIgn mask in /proc), else SIG_DFL."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("SigIgn:"):
            ignored = int(line.split()[1], 16) & (1 << (signal.SIGINT - 1))
            return signal.SIG_IGN if ignored else signal.SIG_DFL
    raise AssertionError(f"no SigIgn line for process {pid}")


def _http(port: int, path: str, body: dict | None = None) -> dict:
    data = None if body is None else json.dumps(body).encode()
    request = urllib.request.Request(f"http://127.0.0.1:{port}{path}", data=data,
                                     headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(request, timeout=10) as answer:
        return json.load(answer)


def _wait(check, timeout_s: float, what: str):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = check()
        if value:
            return value
        time.sleep(0.2)
    raise AssertionError(f"timed out after {timeout_s} s waiting for {what}")


class MakeRun:
    """``make run`` in a process group of its own, with its output in a file."""

    def __init__(self, tmp_path: Path, name: str, ignore_sigint: bool = False):
        self.port = _free_port()
        self.log = tmp_path / f"{name}.log"
        env = _clean_env()
        env.update(PORT=str(self.port), HOST="127.0.0.1", AWE_DATA_DIR=str(tmp_path / "data"),
                   AWE_JOBS_SELFTEST="1", JOBS_WORKERS="2", PYTHONUNBUFFERED="1")
        env.pop("DATABASE_URL", None)
        env.pop("JOBS_BACKEND", None)
        argv = [MAKE, "-o", f"{VENV}/.installed", f"VENV={VENV}", "run"]
        with self.log.open("w") as out:
            self.make = subprocess.Popen(argv, cwd=ROOT, env=env, stdout=out,
                                         stderr=subprocess.STDOUT, start_new_session=True,
                                         preexec_fn=_ignore_sigint if ignore_sigint else None)
        self.pgid = self.make.pid

    def output(self) -> str:
        return self.log.read_text()

    def wait_up(self) -> None:
        def healthy():
            if self.make.poll() is not None:
                raise AssertionError(f"make run ended: {self.output()[-2000:]}")
            try:
                return _http(self.port, "/healthz")["ok"]
            except OSError:
                return False

        _wait(healthy, 90, "/healthz")

    def stop(self, sig: signal.Signals) -> float:
        """Ctrl-C as a terminal sends it (to the whole foreground group), SIGTERM as ``kill``
        does (to make alone); the seconds until every process of the run has ended."""
        recorded = {self.make.pid} | _descendants(self.make.pid)
        started = time.monotonic()
        if sig == signal.SIGINT:
            os.killpg(self.pgid, sig)
        else:
            os.kill(self.make.pid, sig)
        deadline = started + STOP_WITHIN_S
        while time.monotonic() < deadline:
            self.make.poll()
            if not any(_live(p) for p in recorded) and not _in_group(self.pgid):
                break
            time.sleep(0.05)
        seconds = time.monotonic() - started
        self.make.poll()
        left = {p: Path(f"/proc/{p}/cmdline").read_bytes().replace(b"\0", b" ")[:120]
                for p in recorded | _in_group(self.pgid) if _live(p)}
        assert not left, (f"{sig.name}: still running after {seconds:.1f} s: {left}\n"
                          f"{self.output()[-2000:]}")
        return seconds

    def kill(self) -> None:
        """The end of a failed test: nothing of this run may outlive it."""
        if _in_group(self.pgid):
            os.killpg(self.pgid, signal.SIGKILL)
        self.make.wait(10)


def test_a_fresh_clone_is_told_what_the_quiet_install_is_doing(tmp_path):
    """The install runs with ``pip -q`` for about two minutes on a fresh clone: before it,
    ``make run`` says what it is doing; the app's own line (the address) follows it."""
    venv = tmp_path / "venv"  # no environment yet: what a fresh clone has
    plan = subprocess.run([MAKE, "-n", f"VENV={venv}", "run"], cwd=ROOT, env=_clean_env(),
                          capture_output=True, text=True, check=True).stdout.splitlines()
    installs = [i for i, line in enumerate(plan) if "pip install" in line]
    said = [i for i, line in enumerate(plan) if line.startswith("echo ") and
            f"installing dependencies into {venv}" in line and "2 minutes" in line]
    assert installs and said and said[0] < installs[0], plan
    assert plan[-1] == f"{venv}/bin/python app.py", plan


def _under_way(run: MakeRun) -> str:
    """Submit the campaign; return its id once both workers, the resource tracker and a
    stored chunk exist."""
    run.wait_up()
    job = _http(run.port, "/api/jobs", {"kind": "selftest_campaign", "params": CAMPAIGN})["id"]
    app = _wait(lambda: [p for p in _descendants(run.make.pid) if _stat(p)[1] == run.make.pid],
                30, "the app process")[0]
    _wait(lambda: len(_descendants(app)) >= 3, 60, "two workers and the resource tracker")
    _wait(lambda: _http(run.port, f"/api/jobs/{job}")["units_done"] >= 4, 60, "the first chunk")
    return job


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["ctrl-c", "sigterm"])
def test_stopping_make_run_ends_every_process_and_the_next_run_resumes_the_job(tmp_path, sig):
    first = MakeRun(tmp_path, "first")
    try:
        job = _under_way(first)
        assert f"open http://127.0.0.1:{first.port}/ in a browser" in first.output()
        first.stop(sig)
    finally:
        first.kill()
    output = first.output()
    assert "The app has stopped. 1 unfinished job" in output and job in output, output[-2000:]

    # left unfinished, not cancelled: the next make run finishes every flight, each once
    second = MakeRun(tmp_path, "second")
    try:
        second.wait_up()
        status = _wait(lambda: (s := _http(second.port, f"/api/jobs/{job}"))["status"] in (
            "succeeded", "failed", "cancelled") and s, 60, "the resumed job")
        assert status["status"] == "succeeded", status
        assert status["units_done"] == CAMPAIGN["flights"], status
        flights = _http(second.port, f"/api/jobs/{job}/result.json")["tables"]["flights"]
        assert sorted(f["flight_index"] for f in flights) == list(range(CAMPAIGN["flights"]))
        second.stop(sig)
    finally:
        second.kill()
    assert "The app has stopped." in second.output()
    assert "unfinished" not in second.output()


def test_ctrl_c_stops_make_run_started_in_the_background_of_a_script(tmp_path):
    """``make run &`` in a script: the shell starts it with SIGINT ignored (so make ignores
    it, and Python would too); Ctrl-C to the group still stops the app and its workers."""
    run = MakeRun(tmp_path, "background", ignore_sigint=True)
    try:
        assert signal.SIG_IGN == _sigint_disposition(run.make.pid)
        _under_way(run)
        run.stop(signal.SIGINT)
    finally:
        run.kill()
    assert "The app has stopped. 1 unfinished job" in run.output()
