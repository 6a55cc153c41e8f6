"""The image's kernel warm-up, run natively: the Dockerfile's own RUN line, in a fresh cache.

The first ``python -m jobs.warm`` compiles every kernel into ``NUMBA_CACHE_DIR``; the second
(``--check``), a new process like the first request of a container, must load all of them from
the cache and compile nothing. Takes about 20-30 s (the compile) on this machine.
"""

from __future__ import annotations

import json
import os
import re
import subprocess

from .conftest import BIN, ROOT
from .test_dockerfile import _all


def test_dockerfile_warm_up_fills_the_cache_and_the_next_process_compiles_nothing(tmp_path):
    env_text = " ".join(_all("ENV"))
    image_env = dict(re.findall(r"([A-Z_][A-Z0-9_]*)=(\S+)", env_text))
    (command,) = [r for r in _all("RUN") if "jobs.warm" in r]
    cache = tmp_path / "numba"
    cache.mkdir()
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}",
           "NUMBA_CACHE_DIR": str(cache), "NUMBA_CPU_NAME": image_env["NUMBA_CPU_NAME"],
           "PYTHONPATH": str(ROOT), "PYTHONDONTWRITEBYTECODE": "1"}
    out = subprocess.run(["sh", "-c", command], cwd=ROOT, env=env, capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-3000:]
    first, second = (json.loads(line) for line in out.stdout.splitlines()
                     if line.startswith("{"))
    assert first["cache_misses"] > 0, first  # a cold cache: it compiled
    assert second["cache_misses"] == 0 and second["cache_hits"] >= second["kernels_used"], second
    assert second["cache_dir"] == str(cache)
    index_files = list(cache.rglob("*.nbi"))
    assert len(index_files) >= second["kernels_used"] > 0
    # the warmed process is quick: loading is seconds, compiling was many
    assert second["seconds"] < first["seconds"], (first, second)
