"""The full cycle's speed in two checkouts, alternated: ``benchmarks/simulation.py``'s
``_cycle_speed`` (best controller, 4 m/s, uniform gusts, seed 0, one core) in fresh processes,
old and new in turn, so that a busy machine slows both alike.

    .venv/bin/python scripts/compare_cycle_speed.py OLD_CHECKOUT NEW_CHECKOUT [ROUNDS]

Prints one JSON line per process, then the median real-time factor per checkout and aircraft.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys

_CODE = (
    "import importlib.util, json, sys; sys.path.insert(0, {tree!r}); "
    "spec = importlib.util.spec_from_file_location("
    "'bench', {tree!r} + '/benchmarks/simulation.py'); "
    "bench = importlib.util.module_from_spec(spec); spec.loader.exec_module(bench); "
    "print(json.dumps({{a: bench._cycle_speed(a) for a in ('light', 'heavy')}}))"
)


def _one(tree: str) -> dict:
    env = dict(os.environ, OMP_NUM_THREADS="1", NUMBA_NUM_THREADS="1")
    out = subprocess.run([sys.executable, "-c", _CODE.format(tree=tree)], cwd=tree, env=env,
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    old, new = (os.path.abspath(p) for p in sys.argv[1:3])
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    runs: dict[str, list[dict]] = {old: [], new: []}
    for _ in range(rounds):
        for tree in (old, new):
            result = _one(tree)
            runs[tree].append(result)
            print(json.dumps({"tree": tree, **result}), flush=True)
    for tree in (old, new):
        medians = {a: statistics.median(r[a]["real_time_factor"] for r in runs[tree])
                   for a in ("light", "heavy")}
        print(json.dumps({"tree": tree, "median_real_time_factor": medians}))


if __name__ == "__main__":
    main()
