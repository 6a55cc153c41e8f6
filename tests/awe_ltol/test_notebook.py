"""The example notebooks of docs/examples run from the first cell to the last without an error
(nbclient, on a kernel of this interpreter), so they never go stale. The run time is printed in
the suite's closing summary ("example notebooks").

The kernel is this interpreter's, from a kernel spec written into the test's own directory (not
the user's Jupyter directories); Jupyter's and IPython's runtime files go there too, and the
checkout is on the kernel's path."""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import pytest

from .conftest import NOTEBOOK_TIMES

nbformat = pytest.importorskip("nbformat", reason="the test extra's nbformat")
nbclient = pytest.importorskip("nbclient", reason="the test extra's nbclient")
pytest.importorskip("ipykernel", reason="the test extra's ipykernel")

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = sorted((ROOT / "docs" / "examples").glob("*.ipynb"))
KERNEL = "awe-ltol-tests"


@pytest.fixture
def kernel_manager(tmp_path, monkeypatch):
    from jupyter_client.kernelspec import KernelSpecManager
    from jupyter_client.manager import KernelManager

    spec = tmp_path / "kernels" / KERNEL
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "awe-ltol tests", "language": "python"}))
    for name in ("JUPYTER_RUNTIME_DIR", "JUPYTER_DATA_DIR", "JUPYTER_CONFIG_DIR", "IPYTHONDIR"):
        monkeypatch.setenv(name, str(tmp_path / name.lower()))
    monkeypatch.setenv("PYTHONPATH", str(ROOT))
    # the embedded job backend and numba stay as a user's session has them
    return KernelManager(kernel_name=KERNEL,
                         kernel_spec_manager=KernelSpecManager(kernel_dirs=[str(spec.parent)]))


def test_there_is_an_example():
    assert [p.name for p in NOTEBOOKS] == ["first_design.ipynb"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_the_notebook_runs(path, kernel_manager, tmp_path, request):
    notebook = nbformat.read(path, as_version=4)
    assert all(not c.get("outputs") for c in notebook.cells if c.cell_type == "code"), \
        "commit the notebook without outputs"
    client = nbclient.NotebookClient(notebook, km=kernel_manager, timeout=300,
                                     resources={"metadata": {"path": str(tmp_path)}})
    start = time.perf_counter()
    client.execute()
    seconds = time.perf_counter() - start
    request.config.stash[NOTEBOOK_TIMES].append((str(path.relative_to(ROOT)), seconds))
    outputs = [o for c in notebook.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    figures = [o for o in outputs if "application/vnd.plotly.v1+json" in o.get("data", {})]
    assert len(figures) == 4, [o.get("data", {}).keys() for o in outputs]
    for figure in figures:
        layout = figure["data"]["application/vnd.plotly.v1+json"]["layout"]
        titles = [v["title"]["text"] for k, v in layout.items()
                  if k.startswith(("xaxis", "yaxis")) and "title" in v]
        assert titles and all("(" in t and ")" in t for t in titles), titles  # units
