"""Job layer speed: a 1,000,000-design sweep and a 2,000-flight fake campaign through the
embedded backend (SQLite store in a temporary directory), and the cancel latency.

Prints one JSON line. Run: ``.venv/bin/python benchmarks/jobs.py`` (or ``make bench``).
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from jobs import JobService, kinds  # noqa: E402
from jobs.backends import EmbeddedBackend  # noqa: E402
from jobs.store import Store  # noqa: E402


def _wait(service: JobService, job: str) -> dict:
    while (status := service.status(job))["status"] not in ("succeeded", "failed", "cancelled"):
        time.sleep(0.02)
    return status


def main() -> None:
    kinds.register_selftest_kinds()
    with tempfile.TemporaryDirectory() as tmp:
        store = Store(f"sqlite:///{tmp}/runs.sqlite")
        service = JobService(store, EmbeddedBackend(store))
        out = {"benchmark": "jobs", "backend": "embedded", "workers": service.backend.workers}
        warm = service.submit("sweep", {"wingspan": [1, 2]})  # start the worker processes
        _wait(service, warm)

        t = time.perf_counter()
        job = service.submit("sweep", {"wingspan": "1:20:0.02", "wing_loading": "2:25:0.023"})
        status = _wait(service, job)
        out["sweep_designs"] = status["units_total"]
        out["sweep_s"] = round(time.perf_counter() - t, 2)
        out["sweep_store_MB"] = round(os.path.getsize(f"{tmp}/runs.sqlite") / 1e6, 1)
        t = time.perf_counter()
        rows = len(service.result(job).tables["designs"])
        out["sweep_load_s"] = round(time.perf_counter() - t, 2)
        assert rows == out["sweep_designs"]

        t = time.perf_counter()
        job = service.submit("selftest_campaign", {"flights": 2000, "chunk_flights": 10,
                                                   "sleep_ms": 0, "seed": 1})
        _wait(service, job)
        out["campaign_2000_flights_200_chunks_s"] = round(time.perf_counter() - t, 2)

        job = service.submit("selftest_campaign", {"flights": 2000, "chunk_flights": 5,
                                                   "sleep_ms": 50, "seed": 2})
        while service.status(job)["units_done"] < 20:
            time.sleep(0.02)
        t = time.perf_counter()
        service.cancel(job)
        status = _wait(service, job)
        out["cancel_to_cancelled_s"] = round(time.perf_counter() - t, 3)
        out["cancel_kept_flights"] = int(status["units_done"])
        service.close()
    print(json.dumps(out))


if __name__ == "__main__":
    main()
