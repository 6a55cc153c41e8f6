"""The compose topology, run natively (no Docker engine here): web + two workers + Redis + PG.

The commands are docker-compose.yml's own (``gunicorn --config gunicorn.conf.py app:server``,
``celery -A jobs.celery_app --quiet worker ...``) with the production settings (the Celery
backend, structured logs; ``DASH_DEBUG=1`` in the environment, which must change nothing under
gunicorn), against the machine's Redis (127.0.0.1:6379, a spare DB number and key prefix) and
PostgreSQL (127.0.0.1:5432, a schema of its own, dropped at the end). A campaign goes in through
the HTTP API; one worker is stopped (SIGTERM: Celery's warm shutdown) after it stored its first
chunk; the run must complete on the other and be in PostgreSQL. The compose healthchecks run
too. Without Redis or PostgreSQL the module skips with the reason, except under CI=true.
"""

from __future__ import annotations

import json
import os
import re
import secrets
import signal
import socket
import subprocess
import time
from pathlib import Path

import pytest
import requests
import yaml

from tests.jobs.conftest import PG_URL, REDIS_HOST, REDIS_PORT, _pg_up, _redis_up, require, wait_for

from .conftest import BIN, COMPOSE_FILE, ROOT, env_example, interpolate

TOKEN = secrets.token_hex(4)
SCHEMA = f"awe_deploy_{TOKEN}"
#: the team deployment: published beyond loopback (WEB_BIND), so with a login
USER, PASSWORD = "team", f"pw-{TOKEN}-{secrets.token_hex(8)}"
API_TOKEN = secrets.token_urlsafe(32)
CAMPAIGN = {"aircraft": "light", "wind": [0, 2], "flights": 20, "seed": 11, "chunk_flights": 2}
N_CHUNKS, N_FLIGHTS = 20, 40


class Proc:
    def __init__(self, name: str, argv: list[str], env: dict, log: Path):
        self.name, self.log = name, log
        self.popen = subprocess.Popen(argv, cwd=ROOT, env=env, stdout=log.open("w"),
                                      stderr=subprocess.STDOUT, start_new_session=True)

    def text(self) -> str:
        return self.log.read_text(errors="replace")

    def alive(self) -> bool:
        return self.popen.poll() is None

    def stop(self) -> None:
        """The whole process group: SIGTERM, then SIGKILL after 20 s."""
        if self.popen.poll() is not None:
            return
        try:
            os.killpg(self.popen.pid, signal.SIGTERM)
            self.popen.wait(20)
        except subprocess.TimeoutExpired:
            os.killpg(self.popen.pid, signal.SIGKILL)
            self.popen.wait(10)
        except ProcessLookupError:
            pass


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _resolve(command: list[str]) -> list[str]:
    """A compose command with its program taken from this virtualenv."""
    return [str(BIN / command[0])] + command[1:]


class Topology:
    def __init__(self, compose: dict, log_dir: Path):
        self.compose = compose
        self.port = _free_port()
        self.base = f"http://127.0.0.1:{self.port}"
        self.redis_db = int(os.environ.get("AWE_TEST_REDIS_DB") or secrets.randbelow(15) + 1)
        self.prefix = f"awe-deploy-{TOKEN}:"
        env = {k: v for k, v in os.environ.items()
               if k not in ("DATABASE_URL", "AWE_DATA_DIR", "AWE_JOBS_SELFTEST")}
        env.update({
            "JOBS_BACKEND": "celery",
            "REDIS_URL": f"redis://{REDIS_HOST}:{REDIS_PORT}/{self.redis_db}",
            "DATABASE_URL": PG_URL, "AWE_DB_SCHEMA": SCHEMA,
            "JOBS_QUEUE": f"awe-deploy-{TOKEN}", "JOBS_REDIS_PREFIX": self.prefix,
            "JOBS_VISIBILITY_TIMEOUT": "60", "JOBS_STALE_AFTER": "600",
            "HOST": "127.0.0.1", "PORT": str(self.port),
            "LOG_LEVEL": "info", "LOG_FORMAT": "kv", "DASH_DEBUG": "1", "AWE_DB_MIGRATE": "check",
            "PYTHONPATH": str(ROOT), "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}",
        })
        import hashlib

        import bcrypt

        users, tokens = log_dir / "users", log_dir / "tokens"
        users.write_text(f"{USER}:" + bcrypt.hashpw(PASSWORD.encode(), bcrypt.gensalt(4))
                         .decode() + "\n")
        tokens.write_text(f"ci:sha256:{hashlib.sha256(API_TOKEN.encode()).hexdigest()}\n")
        env.update({"WEB_BIND": "0.0.0.0", "AUTH_USERS_FILE": str(users),
                    "API_TOKENS_FILE": str(tokens)})
        # the sizes and bounds a deployment from .env.example gets (the load benchmark's
        # --target team measures these)
        example = yaml.safe_load(interpolate(COMPOSE_FILE.read_text(), env_example()))
        web_env = example["services"]["web"]["environment"]
        env.update({k: str(web_env[k]) for k in ("WEB_CONCURRENCY", "WEB_THREADS",
                                                 "MAX_ACTIVE_JOBS", "MAX_ACTIVE_JOBS_PER_USER")})
        env["WORKER_CONCURRENCY"] = str(example["services"]["worker"]["environment"][
            "WORKER_CONCURRENCY"])
        self.env = env
        #: requests as the team's user (every route but /healthz needs a login)
        self.http = requests.Session()
        self.http.auth = (USER, PASSWORD)
        self.log_dir = log_dir
        self.procs: list[Proc] = []
        self.web: Proc | None = None
        self.workers: list[tuple[Proc, str]] = []

    def start(self) -> None:
        services = self.compose["services"]
        for name in ("web", "worker", "migrate"):  # the test sets every variable compose sets
            missing = set(services[name]["environment"]) - set(self.env)
            assert not missing, f"{name}: compose sets {missing}, the test does not"
        # compose's one-off first: web and workers refuse a store it has not upgraded
        migrate = subprocess.run(_resolve(services["migrate"]["command"]), cwd=ROOT,
                                 env=self.env, capture_output=True, text=True, timeout=300)
        assert migrate.returncode == 0, migrate.stdout + migrate.stderr
        self.web = Proc("web", _resolve(services["web"]["command"]), self.env,
                        self.log_dir / "web.log")
        self.procs.append(self.web)
        for i in (1, 2):
            host = f"w{i}-{TOKEN}"  # compose: the container's hostname; here one each
            proc = Proc(host, _resolve(services["worker"]["command"]) + ["-n", f"celery@{host}"],
                        self.env, self.log_dir / f"{host}.log")
            self.procs.append(proc)
            self.workers.append((proc, host))
        for proc, _ in self.workers:
            wait_for(lambda p=proc: "ready." in p.text() or not p.alive(), 90,
                     interval=0.2, what=f"worker {proc.name} to start")
            assert proc.alive(), proc.text()[-3000:]
        wait_for(self._healthy, 90, interval=0.2, what="gunicorn /healthz")

    def _healthy(self) -> bool:
        assert self.web.alive(), self.web.text()[-3000:]
        try:
            return requests.get(self.base + "/healthz", timeout=5).status_code == 200
        except requests.RequestException:
            return False

    def stop(self) -> None:
        for proc in reversed(self.procs):
            proc.stop()

    def cleanup_services(self) -> None:
        import psycopg
        import redis

        client = redis.Redis(host=REDIS_HOST, port=REDIS_PORT, db=self.redis_db)
        keys = set(client.scan_iter(match=f"{self.prefix}*", count=1000))
        keys |= set(client.scan_iter(match=f"*{TOKEN}*", count=1000))
        if keys:
            client.delete(*keys)
        with psycopg.connect(PG_URL, autocommit=True) as conn:
            conn.execute(f'DROP SCHEMA IF EXISTS "{SCHEMA}" CASCADE')


@pytest.fixture(scope="module")
def topology(compose, tmp_path_factory):
    for reason in (_redis_up(), _pg_up()):
        require(reason is None, reason or "")
    topo = Topology(compose, tmp_path_factory.mktemp("topology-logs"))
    try:
        topo.start()
        yield topo
    finally:
        topo.stop()
        topo.cleanup_services()
        for proc in topo.procs:  # the logs, for a failing run (pytest -rA shows them)
            print(f"--- {proc.name} (last lines)\n" + "\n".join(proc.text().splitlines()[-15:]))


def _status(topo: Topology, job: str) -> dict:
    r = topo.http.get(f"{topo.base}/api/jobs/{job}", timeout=10)
    assert r.status_code == 200, r.text
    return r.json()


def test_healthz_reports_broker_and_store(topology):
    r = requests.get(topology.base + "/healthz", timeout=10)
    assert r.status_code == 200
    assert r.json() == {"ok": True, "store": "ok", "broker": "ok", "backend": "celery"}


def test_compose_healthchecks_pass_natively(topology):
    services = topology.compose["services"]
    web = services["web"]["healthcheck"]["test"]
    assert web[0] == "CMD"
    out = subprocess.run(_resolve(web[1:]), cwd=ROOT, env=topology.env, capture_output=True,
                         text=True, timeout=30)
    assert out.returncode == 0, out.stdout + out.stderr
    assert json.loads(out.stdout)["broker"] == "ok"
    kind, shell = services["worker"]["healthcheck"]["test"]
    assert kind == "CMD-SHELL"
    for _, host in topology.workers:  # compose turns $$ into $; the shell expands HOSTNAME
        out = subprocess.run(["sh", "-c", shell.replace("$$", "$")], cwd=ROOT,
                             env={**topology.env, "HOSTNAME": host}, capture_output=True,
                             text=True, timeout=60)
        assert out.returncode == 0, out.stdout + out.stderr
    out = subprocess.run(["sh", "-c", shell.replace("$$", "$")], cwd=ROOT,
                         env={**topology.env, "HOSTNAME": f"nobody-{TOKEN}"},
                         capture_output=True, text=True, timeout=60)
    assert out.returncode != 0, "the worker healthcheck must fail for a worker that is not there"


def test_limits_through_gunicorn(topology):
    url = topology.base + "/api/jobs"
    login = (USER, PASSWORD)  # fresh connections: a refused body closes its connection
    big = json.dumps({"kind": "sweep", "params": {"pad": "x" * 1_100_000}}).encode()
    r = requests.post(url, data=big, headers={"Content-Type": "application/json"},
                      auth=login, timeout=30)
    assert r.status_code == 413 and r.json()["field"] == "body"

    def chunks():  # no Content-Length: Transfer-Encoding chunked
        for i in range(0, len(big), 65536):
            yield big[i:i + 65536]

    r = requests.post(url, data=chunks(), headers={"Content-Type": "application/json"},
                      auth=login, timeout=30)
    assert r.status_code == 413, r.text[:300]
    r = requests.post(url, json={"kind": "campaign", "params": {"flights": 2001}},
                      auth=login, timeout=30)
    assert r.status_code == 400 and r.json()["field"] == "flights"
    r = requests.get(topology.base + "/" + "a" * 5000, auth=login, timeout=30)  # > 4094
    assert r.status_code == 414


def test_the_team_deployment_needs_a_login_and_records_the_submitter(topology):
    base = topology.base
    for path in ("/", "/runs", "/api/runs", "/api/openapi.json"):
        r = requests.get(base + path, timeout=30)
        assert r.status_code == 401 and "WWW-Authenticate" in r.headers, path
        assert "run" not in r.text.lower() or path.startswith("/api"), path
    assert requests.get(base + "/", auth=(USER, "wrong"), timeout=30).status_code == 401
    assert requests.get(base + "/healthz", timeout=30).status_code == 200  # open
    bearer = {"Authorization": f"Bearer {API_TOKEN}"}
    r = requests.post(base + "/api/jobs", json={"kind": "sweep", "params": {"wingspan": 5}},
                      headers=bearer, timeout=30)
    assert r.status_code == 202, r.text
    status = requests.get(f"{base}/api/jobs/{r.json()['id']}", headers=bearer, timeout=30)
    assert status.json()["submitter"] == "token:ci"
    web_log = topology.web.text()
    assert f"event=job_submitted run={r.json()['id']}" in web_log
    assert "submitter=token:ci" in web_log
    junk = topology.http.post(base + "/_dash-update-component", json={"output": "nope"},
                              timeout=30)
    assert junk.status_code == 400 and "Traceback" not in topology.web.text()


def test_gunicorn_refuses_a_public_bind_without_a_login(topology, tmp_path):
    """compose's web command, WEB_BIND beyond loopback and no AUTH_USERS_FILE: one line and
    exit 2 before it serves anything; a broken users file the same."""
    web = _resolve(topology.compose["services"]["web"]["command"])
    env = {**topology.env, "PORT": "0", "AUTH_USERS_FILE": "", "API_TOKENS_FILE": ""}
    out = subprocess.run(web, cwd=ROOT, env=env, capture_output=True, text=True, timeout=60)
    assert out.returncode != 0
    lines = [x for x in out.stderr.splitlines() if x.startswith("gunicorn.conf.py:")]
    assert len(lines) == 1 and "WEB_BIND=0.0.0.0" in lines[0], out.stderr[-2000:]
    bad = tmp_path / "users"
    bad.write_text("team:not-a-hash\n")
    out = subprocess.run(web, cwd=ROOT, env={**env, "AUTH_USERS_FILE": str(bad)},
                         capture_output=True, text=True, timeout=60)
    assert out.returncode != 0 and "is not bcrypt" in out.stderr


def test_debug_is_off_under_gunicorn_even_with_dash_debug_set(topology):
    assert topology.env["DASH_DEBUG"] == "1"
    page = topology.http.get(topology.base + "/", timeout=30).text
    assert '"ui":false' in page and '"props_check":false' in page


def test_campaign_survives_scaling_down_to_one_worker_and_is_stored_in_postgresql(topology):
    import psycopg

    t0 = time.monotonic()
    r = topology.http.post(topology.base + "/api/jobs",
                           json={"kind": "campaign", "params": CAMPAIGN}, timeout=30)
    assert r.status_code == 202, r.text
    job = r.json()["id"]
    (w1, _), (w2, _) = topology.workers
    stored = re.compile(rf"event=chunk_finished run={job} chunk=\d+ stored=true")

    # scale down: stop worker 1 once it has stored a chunk of this run, while the run goes on
    wait_for(lambda: stored.search(w1.text()) or not w1.alive(), 90, interval=0.1,
             what="worker 1 to store its first chunk")
    before = _status(topology, job)
    assert before["status"] in ("queued", "running"), before
    assert before["units_done"] < N_FLIGHTS
    w1.popen.send_signal(signal.SIGTERM)  # the main process: Celery's warm shutdown
    assert w1.popen.wait(90) == 0, w1.text()[-3000:]
    assert "warm shutdown" in w1.text().lower()

    final = wait_for(lambda: (s := _status(topology, job))["status"] in (
        "succeeded", "failed", "cancelled") and s, 120, interval=0.2, what="the campaign")
    elapsed = time.monotonic() - t0
    assert final["status"] == "succeeded", final
    assert final["units_done"] == N_FLIGHTS and final["summary"]["flights"] == N_FLIGHTS

    # every chunk stored exactly once, by the two workers, the rest by worker 2 alone
    n1, n2 = (len(stored.findall(w.text())) for w in (w1, w2))
    assert n1 >= 1 and n2 >= 1 and n1 + n2 == N_CHUNKS, (n1, n2)
    assert f"event=job_finished run={job}" in w1.text() + w2.text()

    with psycopg.connect(PG_URL) as conn:
        run = conn.execute(f'SELECT status, units_done, n_chunks, backend FROM "{SCHEMA}".jobs_runs'
                           " WHERE id = %s", (job,)).fetchone()
        chunks = conn.execute(f'SELECT state, worker FROM "{SCHEMA}".jobs_chunks'
                              " WHERE run_id = %s", (job,)).fetchall()
        rows = conn.execute(f'SELECT count(*), sum("rows") FROM "{SCHEMA}".jobs_tables'
                            " WHERE run_id = %s AND name = 'flights'", (job,)).fetchone()
    assert run == ("succeeded", float(N_FLIGHTS), N_CHUNKS, "celery")
    assert len(chunks) == N_CHUNKS and {state for state, _ in chunks} == {"done"}
    assert len({worker for _, worker in chunks}) == 2  # one process of each worker
    assert tuple(rows) == (N_CHUNKS, N_FLIGHTS)

    result = topology.http.get(f"{topology.base}/api/jobs/{job}/result.json?table=flights",
                          timeout=60).json()
    assert len(result["tables"]["flights"]) == N_FLIGHTS

    # the web app's log lines, greppable
    web_log = topology.web.text()
    assert re.search(rf"event=job_submitted run={job} kind=campaign chunks={N_CHUNKS} ", web_log)
    assert "event=http_request method=POST path=/api/jobs status=202" in web_log
    assert "/healthz" in web_log

    r = requests.get(topology.base + "/healthz", timeout=10)  # one worker left: still healthy
    assert r.status_code == 200 and r.json()["broker"] == "ok"
    print(f"campaign of {N_FLIGHTS} flights in {N_CHUNKS} chunks: {elapsed:.1f} s; worker 1 "
          f"stored {n1} chunks, worker 2 {n2}")
