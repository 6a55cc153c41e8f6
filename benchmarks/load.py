"""A shared deployment under load, measured with locust: one JSON line.

    python benchmarks/load.py                      # make run (waitress + the embedded backend)
    python benchmarks/load.py --target team        # the native team topology (gunicorn with
                                                   # compose's command, two Celery workers,
                                                   # Redis, PostgreSQL, a login)
    python benchmarks/load.py --users 3 --duration 5 --fake-flights  # a smoke run (the test)

The script starts the target itself on a free port (the team topology as
tests/deploy/test_topology.py starts it, on this machine's Redis and PostgreSQL, in a spare
Redis DB and a PostgreSQL schema of its own, removed at the end), submits one design study
(real flights: 3 x 3 designs, winds 0 and 4 m/s; another when it finishes before the load does,
so one always runs), then runs ``--users`` simulated users (default 20) for ``--duration``
seconds (default 180). Each user, with 1-3 s between actions, as a browser would:

- opens a page (``GET /``, ``/sizing``, ``/design-space``, ``/runs``): ``page``;
- moves a sizing input (the sizing page's main callback, ``POST /_dash-update-component`` with
  the body the browser sends, one input changed): ``callback sizing``; the design-space inputs
  the same way (its map's callback): ``callback design-space``;
- solves a small inverse-sizing grid (``POST /api/solve``, wingspan 2:20:2, 10 points):
  ``api solve``; reads the runs list (``GET /api/runs``): ``api runs``;
- submits a 2-flight campaign (``POST /api/jobs``): ``api submit``, then polls it
  (``GET /api/jobs/<id>``): ``api poll``.

The bodies of the callbacks are built the way the browser builds them: from
``/_dash-dependencies`` and the page's layout (the pages router callback), with the layout's
values. After the load, every accepted job is waited for (at most ``--settle`` s) and checked:
succeeded, and its flights table holds every flight once.

Printed: requests per second; p50/p95/p99 (ms) and the count of each kind of request; the
share of submissions answered 429 (the queue bound) and how many of those named fewer active
jobs than the bound (must be 0); the count of 5xx (must be 0) and of other failures; whether
every job finished with every flight stored once; the targets (p95 of the solve and of the
callbacks under 500 ms, of a page under 1 s) met or not; the 1-minute load average of the
machine before and after. Run it on a quiet machine: the load generator, the web
process and the workers share its cores.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import gevent
from locust import HttpUser, between, task
from locust.env import Environment

_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]
ROOT = Path(_HERE).parent
sys.path.insert(0, str(ROOT))

#: the study that runs throughout (real flights); "small" for a smoke run
STUDIES = {
    "full": {"wing_loading": "4:16:6", "wingspan": "1.5:10:4.25", "rail_length": 12,
             "wind": [0, 4], "flights": 10, "round_flights": 5, "seed": 7},
    "small": {"wing_loading": "4:8:4", "wingspan": "3:5:2", "rail_length": 12, "wind": [0],
              "flights": 2, "round_flights": 2, "seed": 7},
}
CAMPAIGN = {"aircraft": "light", "wind": [0], "flights": 2, "chunk_flights": 2}
#: --fake-flights: the self-test kinds (the same plans, rules and tables over fake flights of
#: 30 ms), for a smoke run that checks the answers, not the speeds
FAKE_STUDY = {"wing_loading": "4:15:5.5", "wingspan": "3:5:2", "wind": [0, 2], "flights": 5,
              "round_flights": 5, "seed": 7, "sleep_ms": 30}
FAKE_CAMPAIGN = {"wind": 0, "flights": 2, "chunk_flights": 2, "sleep_ms": 30}
KINDS = {"study": "design_study", "campaign": "campaign"}
SOLVE = {"for": "wing-loading", "direction": "max", "max_ground_power": 30000,
         "wingspan": "2:20:2"}
PAGES = ["/", "/sizing", "/design-space", "/runs"]
#: the callbacks moved: the page, a piece of the output key naming it, the inputs to move
CALLBACKS = {
    "sizing": ("/sizing", "sz-wingspan_m.invalid", {"sz-wingspan_m": (3.0, 8.0),
                                                    "sz-rail_length_m": (8.0, 16.0)}),
    "design-space": ("/design-space", "ds-wl_min.invalid", {"ds-wl_max": (12.0, 20.0),
                                                             "ds-d_max": (8.0, 12.0)}),
}
TARGETS_MS = {"api solve": 500, "callback sizing": 500, "callback design-space": 500,
              "page": 1000}
FINAL = ("succeeded", "failed", "cancelled")
#: a 429's words (jobs.api.QueueFull): the jobs active when it was refused, and the bound
QUEUE_FULL = re.compile(r"\((\d+) jobs waiting or running[^)]*, at most (\d+)\)")


def _load1() -> float:
    return round(os.getloadavg()[0], 2)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# -- the targets ----------------------------------------------------------------------------------

class MakeRun:
    """``make run`` (the app served by waitress with the embedded backend) on a free port."""

    auth = None

    def __init__(self, work: Path, fake: bool = False):
        self.port = _free_port()
        self.base = f"http://127.0.0.1:{self.port}"
        self.log = work / "make-run.log"
        env = {k: v for k, v in os.environ.items()
               if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL", "DATABASE_URL", "JOBS_BACKEND",
                            "AWE_JOBS_SELFTEST")}
        env.update(PORT=str(self.port), HOST="127.0.0.1", AWE_DATA_DIR=str(work / "data"),
                   PYTHONUNBUFFERED="1")
        if fake:
            env["AWE_JOBS_SELFTEST"] = "1"
        venv = Path(sys.prefix)
        make = shutil.which("make")
        argv = ([make, "-o", f"{venv}/.installed", f"VENV={venv}", "run"] if make else
                [sys.executable, "app.py"])
        self.proc = subprocess.Popen(argv, cwd=ROOT, env=env, stdout=self.log.open("w"),
                                     stderr=subprocess.STDOUT, start_new_session=True)

    def start(self, http) -> None:
        _wait(lambda: _healthy(http, self.base, self.proc), 120, "make run's /healthz")

    def stop(self) -> None:
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGTERM)
            try:
                self.proc.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait(10)


class Team:
    """The native team topology of tests/deploy/test_topology.py."""

    def __init__(self, work: Path, fake: bool = False):
        import yaml

        from tests.deploy import test_topology as topology

        compose = yaml.safe_load((ROOT / "docker-compose.yml").read_text())
        self.topo = topology.Topology(compose, work)
        if fake:
            self.topo.env["AWE_JOBS_SELFTEST"] = "1"
        self.base = self.topo.base
        self.auth = (topology.USER, topology.PASSWORD)

    def start(self, http) -> None:
        from tests.jobs.conftest import _pg_up, _redis_up

        for reason in (_redis_up(), _pg_up()):
            if reason:
                raise SystemExit(f"load.py --target team: {reason}")
        self.topo.start()

    def stop(self) -> None:
        self.topo.stop()
        self.topo.cleanup_services()


def _healthy(http, base: str, proc) -> bool:
    if proc.poll() is not None:
        raise SystemExit(f"the server ended with status {proc.returncode}")
    try:
        return http.get(base + "/healthz", timeout=5).status_code == 200
    except Exception:
        return False


def _wait(check, timeout_s: float, what: str):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = check()
        if value:
            return value
        time.sleep(0.25)
    raise SystemExit(f"load.py: timed out after {timeout_s} s waiting for {what}")


# -- what a browser sends -------------------------------------------------------------------------

def _walk(node, found: dict) -> None:
    """Every component of a layout (Dash's JSON) with an id: ``{id: props}``."""
    if isinstance(node, list):
        for item in node:
            _walk(item, found)
    elif isinstance(node, dict) and "props" in node and "type" in node:
        props = node["props"]
        if isinstance(props.get("id"), str):
            found[props["id"]] = props
        for value in props.values():
            _walk(value, found)


def _page_layout(http, base: str, path: str) -> dict:
    """The page's components by id, as the pages router callback sends them to the browser."""
    body = {"output": ".._pages_content.children..._pages_store.data..",
            "outputs": [{"id": "_pages_content", "property": "children"},
                        {"id": "_pages_store", "property": "data"}],
            "inputs": [{"id": "_pages_location", "property": "pathname", "value": path},
                       {"id": "_pages_location", "property": "search", "value": ""}],
            "changedPropIds": ["_pages_location.pathname"], "state": []}
    r = http.post(base + "/_dash-update-component", json=body, timeout=30)
    r.raise_for_status()
    found: dict = {}
    _walk(r.json()["response"]["_pages_content"]["children"], found)
    return found


def _outputs(output: str) -> list[dict] | dict:
    parts = [p for p in output.strip(".").split("...")]
    items = [{"id": p.rpartition(".")[0], "property": p.rpartition(".")[2]} for p in parts]
    return items if output.startswith("..") else items[0]


def callback_template(http, base: str, page: str, marker: str) -> dict:
    """The body the browser sends for the callback whose output key contains ``marker``."""
    deps = http.get(base + "/_dash-dependencies", timeout=30).json()
    dep = next(d for d in deps if marker in d["output"])
    layout = _page_layout(http, base, page)

    def values(items):
        return [{"id": i["id"], "property": i["property"],
                 "value": layout.get(i["id"], {}).get(i["property"])} for i in items]

    return {"output": dep["output"], "outputs": _outputs(dep["output"]),
            "inputs": values(dep["inputs"]), "state": values(dep["state"]),
            "changedPropIds": []}


def moved(template: dict, ranges: dict) -> dict:
    """The template with one of ``ranges``' inputs moved to a random value in its range."""
    body = json.loads(json.dumps(template))
    name = random.choice(sorted(ranges))
    lo, hi = ranges[name]
    for item in body["inputs"]:
        if item["id"] == name and item["property"] == "value":
            item["value"] = round(random.uniform(lo, hi), 2)
    body["changedPropIds"] = [f"{name}.value"]
    return body


# -- the users -----------------------------------------------------------------------------------

class Tally:
    """What the users saw: 5xx, 429s, the jobs they got accepted."""

    def __init__(self):
        self.server_errors = 0
        self.other_failures: dict[str, int] = {}
        self.submitted = 0
        self.refused_429 = 0
        #: 429s whose answer names fewer active jobs than its bound (the target: none)
        self.refused_below_bound = 0
        self.jobs: list[str] = []


TALLY = Tally()
TEMPLATES: dict[str, dict] = {}


def _check(r, name: str, ok=(200,)) -> bool:
    if r.status_code >= 500:
        TALLY.server_errors += 1
        r.failure(f"{r.status_code}")
        return False
    if r.status_code not in ok:
        key = f"{name}: {r.status_code}"
        TALLY.other_failures[key] = TALLY.other_failures.get(key, 0) + 1
        r.failure(f"{r.status_code}")
        return False
    r.success()
    return True


class Browser(HttpUser):
    wait_time = between(1, 3)

    def on_start(self):
        if AUTH:
            self.client.auth = AUTH
        self.mine: list[str] = []
        for which, (path, _, _) in CALLBACKS.items():  # arrive: each page and its figures
            self.page(path)
            self._callback(which)

    @task(4)
    def page(self, path: str | None = None):
        with self.client.get(path or random.choice(PAGES), name="page",
                             catch_response=True) as r:
            _check(r, "page")

    @task(4)
    def callback_sizing(self):
        self._callback("sizing")

    @task(4)
    def callback_design_space(self):
        self._callback("design-space")

    def _callback(self, which: str):
        body = moved(TEMPLATES[which], CALLBACKS[which][2])
        with self.client.post("/_dash-update-component", json=body, name=f"callback {which}",
                              catch_response=True) as r:
            _check(r, f"callback {which}")

    @task(3)
    def solve(self):
        with self.client.post("/api/solve", json=SOLVE, name="api solve",
                              catch_response=True) as r:
            if _check(r, "api solve") and r.json().get("count") != 10:
                r.failure("not the 10 points of wingspan 2:20:2")

    @task(1)
    def runs(self):
        with self.client.get("/api/runs?limit=20", name="api runs", catch_response=True) as r:
            _check(r, "api runs")

    @task(1)
    def submit(self):
        params = {**CAMPAIGN, "seed": random.randrange(1, 10**6)}
        with self.client.post("/api/jobs", json={"kind": KINDS["campaign"], "params": params},
                              name="api submit", catch_response=True) as r:
            TALLY.submitted += 1
            if r.status_code == 429:  # the queue bound: an answer, not a failure
                TALLY.refused_429 += 1
                said = QUEUE_FULL.search(r.text)
                if not said or int(said.group(1)) < int(said.group(2)):
                    TALLY.refused_below_bound += 1
                r.success()
            elif _check(r, "api submit", ok=(200, 201, 202)):
                job = r.json()["id"]
                TALLY.jobs.append(job)
                self.mine.append(job)

    @task(3)
    def poll(self):
        if not self.mine:
            return
        job = self.mine[-1]
        with self.client.get(f"/api/jobs/{job}", name="api poll", catch_response=True) as r:
            if _check(r, "api poll") and r.json()["status"] in FINAL:
                self.mine.remove(job)


AUTH = None


# -- after the load ------------------------------------------------------------------------------

def _flights_once(table: list[dict]) -> bool:
    # a study's flight: design, wind, flight; a campaign's: aircraft, wind, its index
    keys = [k for k in ("design_index", "wind_index", "flight", "aircraft", "wind_ms", "index",
                        "flight_index") if table and k in table[0]]
    seen = [tuple(row[k] for k in keys) for row in table]
    return len(seen) == len(set(seen))


def check_jobs(http, base: str, jobs: dict[str, int | None], settle_s: float) -> dict:
    """Wait for every job; ``jobs`` maps each id to its flights (None: not counted)."""
    deadline = time.monotonic() + settle_s
    states: dict[str, str] = {}
    for job in jobs:
        while True:
            status = http.get(f"{base}/api/jobs/{job}", timeout=30).json()
            if status["status"] in FINAL or time.monotonic() > deadline:
                states[job] = status["status"]
                break
            time.sleep(1.0)
    stored_once = True
    for job, n in jobs.items():
        if states[job] != "succeeded":
            continue
        tables = http.get(f"{base}/api/jobs/{job}/result.json", timeout=60).json()["tables"]
        flights = tables.get("flights", [])
        if n is not None and len(flights) != n:
            stored_once = False
        if not _flights_once(flights):
            stored_once = False
    done = sum(s == "succeeded" for s in states.values())
    return {"jobs": len(jobs), "succeeded": done,
            "not_succeeded": {j: s for j, s in states.items() if s != "succeeded"},
            "every_flight_stored_once": stored_once and done == len(jobs)}


def _stats(env) -> dict:
    out = {}
    for (name, _method), entry in sorted(env.stats.entries.items()):
        if not entry.num_requests:
            continue
        out[name] = {"count": entry.num_requests, "failures": entry.num_failures,
                     "p50_ms": entry.get_response_time_percentile(0.5),
                     "p95_ms": entry.get_response_time_percentile(0.95),
                     "p99_ms": entry.get_response_time_percentile(0.99),
                     "max_ms": round(entry.max_response_time or 0)}
    return out


def main(argv=None) -> int:
    global AUTH
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--target", choices=("make-run", "team"), default="make-run")
    parser.add_argument("--users", type=int, default=20)
    parser.add_argument("--duration", type=float, default=180.0, help="seconds of load")
    parser.add_argument("--study", choices=sorted(STUDIES), default="full")
    parser.add_argument("--fake-flights", action="store_true",
                        help="the self-test kinds: fake flights (a smoke run)")
    parser.add_argument("--settle", type=float, default=900.0,
                        help="seconds to wait for the jobs after the load")
    args = parser.parse_args(argv)
    import requests

    load_before = _load1()
    work = Path(tempfile.mkdtemp(prefix="awe-load-"))
    target = (MakeRun if args.target == "make-run" else Team)(work, args.fake_flights)
    study = STUDIES[args.study]
    if args.fake_flights:
        KINDS.update(study="selftest_design_study", campaign="selftest_campaign")
        CAMPAIGN.clear()
        CAMPAIGN.update(FAKE_CAMPAIGN)
        study = FAKE_STUDY
    http = requests.Session()
    http.auth = AUTH = target.auth
    result: dict = {"benchmark": "load", "target": args.target, "users": args.users,
                    "duration_s": args.duration, "study": args.study,
                    "fake_flights": args.fake_flights,
                    "load1_before": load_before}
    try:
        target.start(http)
        for which, (page, marker, _) in CALLBACKS.items():
            TEMPLATES[which] = callback_template(http, target.base, page, marker)
        studies: list[str] = []

        def start_study():
            r = http.post(target.base + "/api/jobs", timeout=30, json={
                "kind": KINDS["study"], "params": study})
            r.raise_for_status()
            studies.append(r.json()["id"])

        def study_running() -> bool:
            status = http.get(f"{target.base}/api/jobs/{studies[-1]}", timeout=30).json()
            return status["status"] not in FINAL

        start_study()
        env = Environment(user_classes=[Browser], host=target.base)
        runner = env.create_local_runner()
        started = time.monotonic()
        runner.start(args.users, spawn_rate=max(1, args.users / 5))
        study_gaps = 0
        while time.monotonic() - started < args.duration:
            gevent.sleep(min(2.0, max(0.0, args.duration - (time.monotonic() - started))))
            if time.monotonic() - started < args.duration - 5 and not study_running():
                study_gaps += 1
                start_study()  # one study runs throughout
        runner.quit()
        elapsed = time.monotonic() - started
        load_during = _load1()
        stats = _stats(env)
        total = env.stats.total
        jobs = {j: CAMPAIGN["flights"] for j in TALLY.jobs} | {s: None for s in studies}
        checked = check_jobs(http, target.base, jobs, args.settle)
        result.update({
            "rps": round(total.num_requests / elapsed, 2), "requests": total.num_requests,
            "requests_by_kind": stats,
            "submitted": TALLY.submitted, "refused_429": TALLY.refused_429,
            "refused_below_bound": TALLY.refused_below_bound,
            "share_429": round(TALLY.refused_429 / TALLY.submitted, 3) if TALLY.submitted
            else 0.0,
            "count_5xx": TALLY.server_errors, "other_failures": TALLY.other_failures,
            "studies": len(studies), "study_restarted": study_gaps, **checked,
            "targets_met": {k: stats[k]["p95_ms"] < ms for k, ms in TARGETS_MS.items()
                            if k in stats},
            "load1_end_of_load": load_during, "load1_after": _load1(),
        })
    finally:
        target.stop()
        shutil.rmtree(work, ignore_errors=True)
    print(json.dumps(result), flush=True)
    return 0 if result.get("count_5xx") == 0 and result.get("every_flight_stored_once") else 1


if __name__ == "__main__":
    sys.exit(main())
