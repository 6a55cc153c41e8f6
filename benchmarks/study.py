"""Design studies at scale: one JSON line.

``reference``: the issue's reference study (wing loading 4-16 kg/m2 x wingspan 1.5-10 m, 5 x 5,
L = 12 m, winds 0, 2, 4, 6 m/s, the best controller, up to 25 flights per wind, seed 2026) on the
embedded backend with one worker process per core: wall seconds, flights flown and saved by the
sequential rule, the recommended design.

``full``: the same study with every design's full campaign (``sequential: false``), and the
sequential rule replayed on its flights (:func:`studies.design_study.replay_sequential`): the
flights the rule saves, and on how many designs its verdict is the full campaign's. The
sequential study's own verdicts are compared too.

``celery``: a smaller study (3 x 3 designs, winds 0 and 4 m/s, 10 flights per wind) on Celery with
one, then two worker processes (``celery worker --concurrency``) on this machine's Redis: wall
seconds each, the speed-up, and whether the flights and verdicts are identical to the embedded
run's. Skipped (with the reason in the output) when Redis is unreachable.

``BENCH_STUDY_QUICK=1`` shrinks the reference grid to 3 x 3 with 10 flights per wind.
"""

from __future__ import annotations

import json
import os
import secrets
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# this file is named like no package, but keep its folder off the import path all the same
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]
ROOT = Path(_HERE).parent
sys.path.insert(0, str(ROOT))

QUICK = os.environ.get("BENCH_STUDY_QUICK") == "1"
REFERENCE = ({"wing_loading": "4:16:6", "wingspan": "1.5:10:4.25", "flights": 10} if QUICK else
             {"wing_loading": "4:16:3", "wingspan": "1.5:10:2.125", "flights": 25})
REFERENCE.update({"rail_length": 12, "wind": [0, 2, 4, 6], "round_flights": 5,
                  "controller": "scheduled+go-around", "seed": 2026})
CELERY_STUDY = {"wing_loading": "4:16:6", "wingspan": "1.5:10:4.25", "rail_length": 12,
                "wind": [0, 4], "flights": 10, "round_flights": 5, "seed": 7}


def _wait(service, job: str, timeout: float = 3600.0) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        status = service.status(job)
        if status["status"] in ("succeeded", "failed", "cancelled"):
            return status
        time.sleep(0.25)
    raise TimeoutError(f"study {job} did not finish in {timeout} s")


def _embedded(store_url: str, params: dict) -> tuple[float, object]:
    from jobs import JobService
    from jobs.backends import EmbeddedBackend
    from jobs.store import Store

    store = Store(store_url)
    service = JobService(store, EmbeddedBackend(store))
    try:
        t0 = time.perf_counter()
        job = service.submit("design_study", params)
        status = _wait(service, job)
        wall = time.perf_counter() - t0
        assert status["status"] == "succeeded", status
        return wall, service.result(job)
    finally:
        service.close()


def _decisions(res) -> list:
    d = res.tables["designs"].sort_values("design_index")
    return list(zip(d["design_index"], d["flights_flown"], d["landed"], d["verdict"],
                    strict=True))


def _flights(res):
    f = res.tables["flights"]
    return f.sort_values(["design_index", "wind_index", "flight"]).reset_index(drop=True)


def _celery(store_url: str, params: dict, workers: int) -> tuple[float, object]:
    from celery import Celery

    from jobs import JobService
    from jobs.backends import CeleryBackend
    from jobs.store import Store

    queue = f"awe-bench-{secrets.token_hex(4)}"
    env = {**os.environ, "REDIS_URL": "redis://127.0.0.1:6379/14", "JOBS_QUEUE": queue,
           "JOBS_REDIS_PREFIX": f"{queue}:", "DATABASE_URL": store_url,
           "PYTHONPATH": str(ROOT), "JOBS_BACKEND": "celery", "OMP_NUM_THREADS": "1"}
    log = Path(tempfile.mkdtemp()) / "worker.log"
    proc = subprocess.Popen(
        [sys.executable, "-m", "celery", "-A", "jobs.celery_app", "worker", "--pool=prefork",
         f"--concurrency={workers}", "-Q", queue, "-n", f"{queue}@%h", "--without-gossip",
         "--without-mingle", "--without-heartbeat", "-l", "warning"],
        cwd=ROOT, env=env, stdout=log.open("w"), stderr=subprocess.STDOUT)
    saved = {k: os.environ.get(k) for k in ("REDIS_URL", "JOBS_QUEUE", "JOBS_REDIS_PREFIX")}
    os.environ.update({k: env[k] for k in saved})
    try:
        from jobs.celery_app import make_app

        app: Celery = make_app()
        store = Store(store_url)
        service = JobService(store, CeleryBackend(app))
        # the workers are up once a tiny take-off has run (their numba kernels loaded)
        warm = service.submit("takeoff", {"aircraft": "heavy", "duration": 0.1, "seed": 1})
        _wait(service, warm, 120)
        t0 = time.perf_counter()
        job = service.submit("design_study", params)
        status = _wait(service, job)
        wall = time.perf_counter() - t0
        assert status["status"] == "succeeded", (status, log.read_text()[-2000:])
        return wall, service.result(job)
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
        proc.terminate()
        proc.wait(30)


def _redis_up() -> str | None:
    try:
        import redis

        redis.Redis(host="127.0.0.1", port=6379, socket_connect_timeout=1).ping()
        return None
    except Exception as err:  # unreachable for any reason
        return f"Redis unreachable: {err}"


def main() -> None:
    from studies.design_study import replay_sequential

    out: dict = {"cores": os.cpu_count(), "quick": QUICK}
    with tempfile.TemporaryDirectory() as tmp:
        url = f"sqlite:///{tmp}/runs.sqlite"
        wall, seq = _embedded(url, REFERENCE)
        s = seq.summary
        out["reference"] = {
            "designs": s["designs"], "feasible": s["feasible"], "wall_s": round(wall, 1),
            "flights_flown": s["flights_flown"], "flights_saved": s["flights_saved"],
            "flights_full_campaign": s["flights_full_campaign"],
            "meets_threshold": s["meets_threshold"], "recommended": s.get("recommended"),
            "message": s.get("message")}
        wall_full, full = _embedded(url, {**REFERENCE, "sequential": False})
        replay = replay_sequential(_flights(full), REFERENCE["wind"], REFERENCE["flights"],
                                   REFERENCE["round_flights"], 0.98)
        full_designs = full.tables["designs"].set_index("design_index")
        seq_designs = seq.tables["designs"].set_index("design_index")
        flown = seq_designs.loc[replay["design_index"], "verdict"].to_numpy()
        out["full"] = {
            "wall_s": round(wall_full, 1), "flights_flown": full.summary["flights_flown"],
            "replayed_flights": int(replay["flights_sequential"].sum()),
            "replayed_saved": int(replay["flights_full"].sum()
                                  - replay["flights_sequential"].sum()),
            "same_verdict_replayed": int((replay["verdict_sequential"]
                                          == replay["verdict_full"]).sum()),
            "same_verdict_sequential_study": int((flown == replay["verdict_full"]).sum()),
            "designs_flown": int(len(replay)),
            "same_recommended": bool(full.summary.get("recommended", {}) and
                                     seq.summary.get("recommended", {}) and
                                     full.summary["recommended"]["design_index"]
                                     == seq.summary["recommended"]["design_index"]),
            "speed_up_from_the_rule": round(wall_full / wall, 2),
            "full_verdicts": {str(k): int(v) for k, v in
                              full_designs["verdict"].value_counts().items()},
        }
        reason = _redis_up()
        if reason:
            out["celery"] = {"skipped": reason}
        else:
            wall_e, ref = _embedded(url, CELERY_STUDY)
            wall_1, one = _celery(url, CELERY_STUDY, 1)
            wall_2, two = _celery(url, CELERY_STUDY, 2)
            same = all(_decisions(r) == _decisions(ref) and _flights(r).equals(_flights(ref))
                       for r in (one, two))
            out["celery"] = {"flights": one.summary["flights_flown"], "embedded_wall_s":
                             round(wall_e, 1), "one_worker_wall_s": round(wall_1, 1),
                             "two_workers_wall_s": round(wall_2, 1),
                             "speed_up": round(wall_1 / wall_2, 2),
                             "identical_to_embedded": bool(same)}
    print(json.dumps(out))


if __name__ == "__main__":
    main()
