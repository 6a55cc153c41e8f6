"""Faults of the team topology mid-study: Redis restarted, PostgreSQL restarted, the web process
killed (-9) and started again (issue 28, "Faults"). The SQLite store on a full disk is
tests/jobs/test_full_disk.py.

The topology is tests/deploy/test_topology.py's (gunicorn with compose's command, two Celery
workers, a login), but on a Redis server and a PostgreSQL cluster of its own, started here on
free ports in temporary directories (``redis-server``, ``initdb`` + ``pg_ctl``), so that
restarting them never touches the machine's shared services. Redis keeps its queue in an
append-only file (as compose's Redis does), so a restart loses no queued chunk.

Each test runs a ``selftest_design_study`` (the design study's plan, rule and summary over fake
flights of 60 ms: about 25 s on the two workers), makes its fault once the study is under way,
reads the run's progress from the API and the Runs page throughout (never a 500 or a
traceback; while the broker or the store is down, a 503 that says which), and checks at the end
that the study succeeded with every flight stored once. Without redis-server, initdb and
pg_ctl the module skips with the reason, except under CI=true.
"""

from __future__ import annotations

import os
import pwd
import shutil
import signal
import socket
import subprocess
import tempfile
import time
from pathlib import Path

import pytest
import requests

from tests.jobs.conftest import require, wait_for

from . import test_topology as topology_module
from .conftest import ROOT

STUDY = {"wing_loading": "4:15:5.5", "wingspan": "3:5:2", "wind": [0, 2, 4, 6], "flights": 10,
         "round_flights": 5, "seed": 11, "sequential": False, "sleep_ms": 60}
FINAL = ("succeeded", "failed", "cancelled")
#: how long a service stays down: long enough for the workers and the web to notice
DOWN_S = 4.0


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _pg_bin(name: str) -> str | None:
    found = shutil.which(name)
    if found:
        return found
    for directory in sorted(Path("/usr/lib/postgresql").glob("*/bin"), reverse=True):
        if (directory / name).exists():
            return str(directory / name)
    return None


class RedisServer:
    """A redis-server of this module's own, keeping its data in an append-only file."""

    def __init__(self, work: Path):
        self.port, self.dir = _free_port(), work / "redis"
        self.dir.mkdir()
        self.proc: subprocess.Popen | None = None
        self.url = f"redis://127.0.0.1:{self.port}/0"

    def start(self) -> None:
        log = (self.dir / "redis.log").open("a")
        self.proc = subprocess.Popen(
            ["redis-server", "--port", str(self.port), "--bind", "127.0.0.1", "--save", "",
             "--appendonly", "yes", "--dir", str(self.dir)], stdout=log,
            stderr=subprocess.STDOUT)
        wait_for(self._up, 20, interval=0.1, what="the test's redis-server")

    def _up(self) -> bool:
        import redis

        try:
            return redis.Redis(port=self.port, socket_connect_timeout=0.5).ping()
        except redis.RedisError:
            assert self.proc.poll() is None, (self.dir / "redis.log").read_text()[-2000:]
            return False

    def stop(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()  # SIGTERM: redis writes its append-only file and exits
            self.proc.wait(20)


class PostgresCluster:
    """A PostgreSQL cluster of this module's own (initdb in a temporary directory, trust
    authentication, loopback on a free port); run as the postgres user when the tests are root
    (initdb refuses root)."""

    def __init__(self):
        # in a directory of its own under /tmp: pytest's are closed to the postgres user
        self.work = Path(tempfile.mkdtemp(prefix="awe-faults-pg-"))
        self.port, self.dir = _free_port(), self.work / "pgdata"
        self.socket_dir = self.work / "pgsock"
        self.socket_dir.mkdir()
        self.user = None
        if os.geteuid() == 0:
            self.user = pwd.getpwnam("postgres")
            os.chown(self.work, self.user.pw_uid, self.user.pw_gid)
            os.chown(self.socket_dir, self.user.pw_uid, self.user.pw_gid)
        self.url = f"postgresql://postgres@127.0.0.1:{self.port}/postgres"

    def _run(self, *argv: str, timeout: float = 120) -> None:
        def demote():
            if self.user is not None:
                os.setgid(self.user.pw_gid)
                os.setuid(self.user.pw_uid)

        out = subprocess.run(list(argv), capture_output=True, text=True, timeout=timeout,
                             preexec_fn=demote, cwd="/")
        assert out.returncode == 0, f"{argv}: {out.stdout[-1500:]}{out.stderr[-1500:]}"

    def init(self) -> None:
        self._run(_pg_bin("initdb"), "-D", str(self.dir), "-U", "postgres", "--auth=trust",
                  "--no-sync", "-E", "UTF8")

    def start(self) -> None:
        self._run(_pg_bin("pg_ctl"), "-D", str(self.dir), "-l", str(self.dir / "server.log"),
                  "-w", "-t", "60", "-o",
                  f"-p {self.port} -k {self.socket_dir} -c listen_addresses=127.0.0.1 "
                  "-c fsync=off", "start")

    def stop(self) -> None:
        if (self.dir / "postmaster.pid").exists():
            self._run(_pg_bin("pg_ctl"), "-D", str(self.dir), "-w", "-m", "fast", "stop")

    def remove(self) -> None:
        self.stop()
        shutil.rmtree(self.work, ignore_errors=True)


def _missing_programs() -> str | None:
    for name in ("redis-server",):
        if shutil.which(name) is None:
            return f"{name} is not installed"
    for name in ("initdb", "pg_ctl"):
        if _pg_bin(name) is None:
            return f"PostgreSQL's {name} is not installed"
    if os.geteuid() == 0:
        try:
            pwd.getpwnam("postgres")
        except KeyError:
            return "running as root without a postgres user for initdb"
    return None


class FaultTopology(topology_module.Topology):
    """The team topology on the module's own Redis and PostgreSQL, fake flights allowed."""

    def __init__(self, compose: dict, log_dir: Path, redis_url: str, pg_url: str):
        super().__init__(compose, log_dir)
        self.env.update({"REDIS_URL": redis_url, "DATABASE_URL": pg_url, "AWE_DB_SCHEMA": "",
                         "AWE_JOBS_SELFTEST": "1", "JOBS_VISIBILITY_TIMEOUT": "20"})
        self.web_argv = topology_module._resolve(compose["services"]["web"]["command"])
        self.restarts = 0

    def start_web(self) -> None:
        self.restarts += 1
        self.web = topology_module.Proc("web", self.web_argv, self.env,
                                        self.log_dir / f"web-{self.restarts}.log")
        self.procs.append(self.web)
        wait_for(self._healthy, 90, interval=0.2, what="gunicorn /healthz")

    def cleanup_services(self) -> None:
        pass  # the module's own servers go with their directories


@pytest.fixture(scope="module")
def services(tmp_path_factory):
    reason = _missing_programs()
    require(reason is None, reason or "")
    work = tmp_path_factory.mktemp("fault-services")
    redis_server, postgres = RedisServer(work), PostgresCluster()
    postgres.init()
    postgres.start()
    redis_server.start()
    try:
        yield redis_server, postgres
    finally:
        redis_server.stop()
        postgres.remove()


@pytest.fixture(scope="module")
def topology(compose, services, tmp_path_factory):
    redis_server, postgres = services
    topo = FaultTopology(compose, tmp_path_factory.mktemp("fault-logs"), redis_server.url,
                         postgres.url)
    try:
        topo.start()
        yield topo
    finally:
        topo.stop()
        for proc in topo.procs:
            print(f"--- {proc.name} (last lines)\n" + "\n".join(proc.text().splitlines()[-15:]))


class Watcher:
    """Reads a run as a user would, over and over: its status from the API, the runs list and
    the Runs page. Every answer must be a 200, or a 503 that names what is down; never a 500
    nor a traceback."""

    def __init__(self, topo: FaultTopology, job: str):
        self.topo, self.job = topo, job
        self.seen: list[tuple[str, int, str]] = []
        self.progress: list[float] = []

    def look(self) -> dict | None:
        status = None
        for path in (f"/api/jobs/{self.job}", "/api/runs?limit=5", "/runs"):
            try:
                r = self.topo.http.get(self.topo.base + path, timeout=15)
            except requests.RequestException as err:
                self.seen.append((path, 0, str(err)[:200]))
                continue
            self.seen.append((path, r.status_code, r.text[:300]))
            assert r.status_code in (200, 503), (path, r.status_code, r.text[:1000])
            assert "Traceback" not in r.text, (path, r.text[:2000])
            if r.status_code == 503:
                assert r.json()["error"], r.text
            elif path.startswith("/api/jobs/"):
                status = r.json()
                self.progress.append(status["units_done"])
        page = self.runs_page()
        if page is not None and status is not None:
            # the Runs page lists the run (its progress, or "done") or says what is down
            assert self.job[:8] in page or "run store" in page, page[:1000]
        return status

    def runs_page(self) -> str | None:
        """The Runs page's list, as its callback sends it to the browser."""
        body = {"output": "..runs-list.children...runs-a.options...runs-b.options..."
                          "runs-signature.data..",
                "outputs": [{"id": "runs-list", "property": "children"},
                            {"id": "runs-a", "property": "options"},
                            {"id": "runs-b", "property": "options"},
                            {"id": "runs-signature", "property": "data"}],
                "inputs": [{"id": "runs-kind", "property": "value", "value": None},
                           {"id": "runs-status", "property": "value", "value": None},
                           {"id": "runs-refresh", "property": "n_intervals", "value": 1}],
                "state": [{"id": "runs-signature", "property": "data", "value": None},
                          {"id": "runs-a", "property": "value", "value": None},
                          {"id": "runs-b", "property": "value", "value": None}],
                "changedPropIds": ["runs-refresh.n_intervals"]}
        try:
            r = self.topo.http.post(self.topo.base + "/_dash-update-component", json=body,
                                    timeout=15)
        except requests.RequestException as err:
            self.seen.append(("runs page", 0, str(err)[:200]))
            return None
        self.seen.append(("runs page", r.status_code, r.text[:300]))
        assert r.status_code == 200, ("runs page", r.status_code, r.text[:1000])
        assert "Traceback" not in r.text
        return r.text

    def until_final(self, timeout_s: float) -> dict:
        return wait_for(lambda: (s := self.look()) and s["status"] in FINAL and s, timeout_s,
                        interval=0.5, what=f"study {self.job} to finish")

    def for_seconds(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.look()
            time.sleep(0.3)


def _submit_study(topo: FaultTopology) -> str:
    r = topo.http.post(topo.base + "/api/jobs", json={"kind": "selftest_design_study",
                                                      "params": STUDY}, timeout=30)
    assert r.status_code == 202, r.text
    return r.json()["id"]


def _under_way(watcher: Watcher, units: float = 40) -> None:
    wait_for(lambda: (s := watcher.look()) and s["units_done"] >= units, 90, interval=0.3,
             what="the study to be under way")


def _every_flight_once(topo: FaultTopology, job: str, status: dict) -> int:
    assert status["status"] == "succeeded", status
    tables = topo.http.get(f"{topo.base}/api/jobs/{job}/result.json", timeout=60).json()["tables"]
    flights = tables["flights"]
    keys = [(f["design_index"], f["wind_index"], f["flight"]) for f in flights]
    assert len(keys) == len(set(keys)), "a flight was stored twice"
    flown = sum(int(d["flights_flown"]) for d in tables["designs"])
    assert len(flights) == flown > 0, (len(flights), flown)
    assert status["units_done"] == status["units_total"]
    return len(flights)


def test_redis_restarted_mid_study(topology, services):
    redis_server, _ = services
    job = _submit_study(topology)
    watcher = Watcher(topology, job)
    _under_way(watcher)
    redis_server.stop()
    down_from = len(watcher.seen)
    watcher.for_seconds(DOWN_S)
    # meanwhile: progress still read from the store; health and a new job say the broker is down
    health = requests.get(topology.base + "/healthz", timeout=15)
    assert health.status_code == 503 and health.json()["broker"] != "ok", health.text
    refused = topology.http.post(topology.base + "/api/jobs", json={
        "kind": "selftest_campaign", "params": {"flights": 2}}, timeout=30)
    assert refused.status_code == 503 and "the broker (Redis) is unreachable" in refused.text, \
        refused.text
    assert all(code == 200 for path, code, _ in watcher.seen[down_from:]
               if path.startswith("/api/jobs/")), watcher.seen[down_from:]
    redis_server.start()
    status = watcher.until_final(180)
    n = _every_flight_once(topology, job, status)
    wait_for(lambda: requests.get(topology.base + "/healthz", timeout=15).status_code == 200,
             30, interval=0.5, what="/healthz to see the broker again")
    # the web process reconnected: a new job goes through and completes
    again = _submit_study(topology)
    assert Watcher(topology, again).until_final(180)["status"] == "succeeded"
    assert all("Traceback" not in p.text() for p in topology.procs if p is topology.web)
    print(f"Redis down {DOWN_S} s mid-study: the study completed, {n} flights stored once")


def test_postgresql_restarted_mid_study(topology, services):
    _, postgres = services
    job = _submit_study(topology)
    watcher = Watcher(topology, job)
    _under_way(watcher)
    postgres.stop()
    down_from = len(watcher.seen)
    watcher.for_seconds(DOWN_S)
    down = [(path, code, text) for path, code, text in watcher.seen[down_from:]]
    assert any(code == 503 and "store" in text for _, code, text in down), down
    postgres.start()
    status = watcher.until_final(240)
    n = _every_flight_once(topology, job, status)
    # the chunks whose commit failed were retried (Celery's autoretry) and stored once
    retried = [line for p, _ in topology.workers for line in p.text().splitlines()
               if "Retry in" in line and "OperationalError" in line]
    assert retried, "no chunk met the store down: the fault came too late"
    assert topology.http.get(topology.base + "/healthz", timeout=15).status_code == 200
    assert not any("Traceback" in p.text() for p in topology.procs if p is topology.web)
    print(f"PostgreSQL down {DOWN_S} s mid-study: the study completed, {n} flights stored once;"
          f" {len(retried)} chunks retried by Celery, e.g. {retried[0][-200:]}")


def test_web_process_killed_and_restarted_mid_study(topology):
    job = _submit_study(topology)
    watcher = Watcher(topology, job)
    _under_way(watcher)
    os.killpg(topology.web.popen.pid, signal.SIGKILL)  # gunicorn's master and its workers
    topology.web.popen.wait(10)
    before = watcher.progress[-1]
    topology.start_web()
    status = watcher.until_final(180)
    assert max(watcher.progress) > before
    _every_flight_once(topology, job, status)
    runs = topology.http.get(topology.base + "/api/runs?limit=20", timeout=30).json()
    listed = {r["id"]: r for r in runs["runs"]}
    assert listed[job]["status"] == "succeeded", listed.get(job)
    page = topology.http.get(topology.base + "/runs", timeout=30)
    assert page.status_code == 200


def test_the_test_servers_are_not_the_shared_ones(services):
    redis_server, postgres = services
    assert redis_server.port != 6379 and postgres.port != 5432
    assert str(ROOT) not in str(redis_server.dir)
