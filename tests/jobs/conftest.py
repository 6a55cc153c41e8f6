"""Fixtures of the job tests: real Redis, real PostgreSQL, real ``celery worker`` processes.

A test that needs a service skips with the reason when the service is unreachable, except under
``CI=true``, where that is a failure (:func:`require`). Every session uses its own Redis DB number
and key prefix, its own Celery queue, its own PostgreSQL schema and its own SQLite directory, and
removes them at the end.
"""

from __future__ import annotations

import os
import secrets
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from jobs import JobService, kinds
from jobs.backends import CeleryBackend, EmbeddedBackend, InlineBackend
from jobs.store import FINAL_STATES, Store

ROOT = Path(__file__).resolve().parents[2]
REDIS_HOST, REDIS_PORT = "127.0.0.1", 6379
PG_URL = os.environ.get("AWE_TEST_PG_URL", "postgresql://postgres@127.0.0.1:5432/test")
SESSION = secrets.token_hex(4)
#: a test campaign's chunk is redelivered this long after its worker died
VISIBILITY_TIMEOUT_S = 3

kinds.register_selftest_kinds()
os.environ["AWE_JOBS_SELFTEST"] = "1"


def require(ok: bool, reason: str) -> None:
    """Skip with ``reason`` unless the service is up; under CI=true a missing service fails."""
    if ok:
        return
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"CI=true and {reason}")
    print(f"skipping: {reason}")
    pytest.skip(reason)


def _redis_up() -> str | None:
    try:
        import redis

        redis.Redis(host=REDIS_HOST, port=REDIS_PORT, socket_connect_timeout=1).ping()
        return None
    except Exception as err:  # any failure to reach it is "down"
        return f"Redis at {REDIS_HOST}:{REDIS_PORT} is unreachable ({err})"


def _pg_up() -> str | None:
    try:
        import psycopg

        with psycopg.connect(PG_URL, connect_timeout=2) as conn:
            conn.execute("select 1")
        return None
    except Exception as err:
        return f"PostgreSQL at {PG_URL} is unreachable ({err})"


def wait_for(predicate, timeout: float, interval: float = 0.05, what: str = "condition"):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(interval)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def wait_finished(service: JobService, job_id: str, timeout: float = 60.0) -> dict:
    return wait_for(lambda: (s := service.status(job_id))["status"] in FINAL_STATES and s,
                    timeout, what=f"job {job_id} to finish")


@pytest.fixture(scope="session")
def redis_db():
    reason = _redis_up()
    require(reason is None, reason or "")
    import redis

    db = int(os.environ.get("AWE_TEST_REDIS_DB") or secrets.randbelow(15) + 1)
    prefix = f"awe-test-{SESSION}:"
    yield {"url": f"redis://{REDIS_HOST}:{REDIS_PORT}/{db}", "prefix": prefix}
    client = redis.Redis(host=REDIS_HOST, port=REDIS_PORT, db=db)
    keys = list(client.scan_iter(match=f"{prefix}*", count=1000))
    keys += list(client.scan_iter(match=f"*{SESSION}*", count=1000))
    if keys:
        client.delete(*set(keys))


@pytest.fixture(scope="session")
def pg_schema_factory():
    reason = _pg_up()
    require(reason is None, reason or "")
    made: list[Store] = []

    def make(tag: str) -> Store:
        store = Store(PG_URL, schema=f"awe_test_{SESSION}_{tag}")
        made.append(store)
        return store

    yield make
    for store in made:
        store.drop()
        store.dispose()


class CeleryCluster:
    """Real ``celery -A jobs.celery_app worker`` processes on this session's queue."""

    def __init__(self, store: Store, redis_db: dict, log_dir: Path):
        self.store = store
        self.queue = f"awe-test-{SESSION}"
        self.env = {
            **os.environ, "REDIS_URL": redis_db["url"], "JOBS_QUEUE": self.queue,
            "JOBS_REDIS_PREFIX": redis_db["prefix"], "JOBS_VISIBILITY_TIMEOUT":
            str(VISIBILITY_TIMEOUT_S), "DATABASE_URL": store.url,
            "AWE_DB_SCHEMA": store.schema or "", "AWE_JOBS_SELFTEST": "1",
            "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
            "JOBS_BACKEND": "celery",
        }
        self.log_dir = log_dir
        self.workers: dict[str, subprocess.Popen] = {}
        self.count = 0

    def start(self, pool: str = "solo") -> str:
        self.count += 1
        name = f"w{self.count}-{SESSION}"
        log = self.log_dir / f"{name}.log"
        concurrency = ["-c", "1"] if pool == "prefork" else []
        proc = subprocess.Popen(
            [sys.executable, "-m", "celery", "-A", "jobs.celery_app", "worker", f"--pool={pool}",
             *concurrency, "-Q", self.queue, "-n", f"{name}@%h", "--without-gossip",
             "--without-mingle", "--without-heartbeat", "-l", "info"],
            cwd=ROOT, env=self.env, stdout=log.open("w"), stderr=subprocess.STDOUT)
        self.workers[name] = proc
        wait_for(lambda: "ready." in log.read_text() or proc.poll() is not None, 60,
                 what=f"celery worker {name} to start")
        assert proc.poll() is None, log.read_text()[-3000:]
        return name

    def kill(self, name: str) -> None:
        proc = self.workers.pop(name)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(10)

    def stop_all(self) -> None:
        for name in list(self.workers):
            proc = self.workers.pop(name)
            proc.terminate()
            try:
                proc.wait(10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(5)

    def app(self):
        saved = {k: os.environ.get(k) for k in ("REDIS_URL", "JOBS_QUEUE", "JOBS_REDIS_PREFIX",
                                                "JOBS_VISIBILITY_TIMEOUT")}
        os.environ.update({k: self.env[k] for k in saved})
        try:
            from jobs.celery_app import make_app

            return make_app()
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v


@pytest.fixture(scope="session")
def celery_cluster(redis_db, pg_schema_factory, tmp_path_factory):
    store = pg_schema_factory("celery")
    cluster = CeleryCluster(store, redis_db, tmp_path_factory.mktemp("celery-logs"))
    cluster.start()
    cluster.start()
    yield cluster
    cluster.stop_all()


@pytest.fixture(scope="session")
def embedded_service(tmp_path_factory):
    store = Store(f"sqlite:///{tmp_path_factory.mktemp('embedded')}/runs.sqlite")
    service = JobService(store, EmbeddedBackend(store, workers=2))
    yield service
    service.close()


@pytest.fixture(scope="session")
def celery_service(celery_cluster):
    service = JobService(celery_cluster.store, CeleryBackend(celery_cluster.app()))
    yield service


@pytest.fixture(params=["embedded", "celery"])
def service(request) -> JobService:
    """The job suite runs once per backend."""
    return request.getfixturevalue(f"{request.param}_service")


@pytest.fixture
def inline_service(tmp_path):
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    service = JobService(store, InlineBackend(store))
    yield service
    service.close()


@pytest.fixture(params=["sqlite", "postgresql"])
def any_store(request, tmp_path, pg_schema_factory_lazy):
    if request.param == "sqlite":
        store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
        yield store
        store.dispose()
    else:
        yield pg_schema_factory_lazy(f"store{secrets.token_hex(3)}")


@pytest.fixture
def pg_schema_factory_lazy(request):
    def make(tag: str) -> Store:
        return request.getfixturevalue("pg_schema_factory")(tag)
    return make
