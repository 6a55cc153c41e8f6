"""Writes ``store-0002.sqlite``: a run store as the release before migrations wrote it (schema
revision 0002), kept so each later release's migrations are tested on a real older store.

Run with that release's code, from its checkout (the fixture was made on main at d378481)::

    cd CHECKOUT && python tests/jobs/data/make_store_fixture.py OUT.sqlite

A real sizing sweep (its chunk and result table), a three-chunk test campaign, a failed
run, a cancelled run that kept one chunk, and a queued run of a named submitter.
"""

import sqlite3
import sys
import time

from jobs import JobService, kinds
from jobs.backends import InlineBackend
from jobs.store import Store
from jobs.worker import execute_chunk, try_finish

kinds.register_selftest_kinds()
out = sys.argv[1]
store = Store(f"sqlite:///{out}")
service = JobService(store, InlineBackend(store))
sweep = service.submit("sweep", {"wingspan": [1.6, 10], "wing_loading": "2:25:0.5"})
assert service.status(sweep)["status"] == "succeeded"


def campaign(fail=None):
    return store.create_run("selftest_campaign", {
        "flights": 6, "wind": [0.0], "seed": 5, "chunk_flights": 2, "sleep_ms": 0,
        "fail_flight": fail, "fail_message": "jammed"}, seed=5, n_chunks=3, units_total=6,
        unit_name="flights", backend="inline", submitter="alice")


done, failed, cancelled, queued = campaign(), campaign(fail=3), campaign(), campaign()
for i in range(3):
    time.sleep(0.05)  # chunks that take a measurable time
    execute_chunk(store, done, i)
for i in range(2):
    execute_chunk(store, failed, i)
execute_chunk(store, cancelled, 0)
store.request_cancel(cancelled)
store.skip_unstarted_chunks(cancelled, 3)
try_finish(store, cancelled)
store.dispose()
with sqlite3.connect(out) as conn:  # one self-contained file, no WAL beside it
    conn.execute("PRAGMA journal_mode=DELETE")
    conn.execute("VACUUM")
