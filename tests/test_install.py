"""The project as a user gets it: ``pip install`` (a real wheel, not editable) into a fresh
virtual environment, then run from a directory outside the checkout, with the checkout on no
path. Every package of the project must be in the wheel (pyproject.toml's
``[tool.setuptools.packages.find]``) and the web app's assets with it: each package is imported
from the installed copy, every page module imports, the app serves its pages and assets, and
the command lines run.

The dependencies are not downloaded again: the new environment sees this one's site-packages
through a ``.pth`` file (after its own, so the installed project comes first). The wheel is
built with this environment's setuptools when it satisfies ``[build-system] requires`` (the
test extras bring it), else in pip's isolated build environment.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sysconfig
import tomllib
import venv
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import pytest
from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parents[1]
#: what a copy of the sources leaves out: local state, caches, earlier builds, the tests
IGNORE = shutil.ignore_patterns(".git", ".venv", "__pycache__", "*.egg-info", "build", "dist",
                                "data", "artifacts", "auth", ".env", ".pytest_cache",
                                ".hypothesis", ".ruff_cache", "tests", "benchmarks")

#: run by the installed interpreter: where each package comes from, the pages, the app
CHECK = r"""
import importlib, json, pkgutil, sys

packages = sys.argv[1].split(",")
out = {"path": sys.path, "from": {}}
for name in packages:
    try:
        out["from"][name] = importlib.import_module(name).__file__
    except Exception as err:
        out["from"][name] = f"not importable: {type(err).__name__}: {err}"


def serve():
    import dash
    import pages
    from web.app import create_app

    app = create_app(None, auth=None)
    for info in pkgutil.iter_modules(pages.__path__):
        importlib.import_module(f"pages.{info.name}")
    out["modules"] = sorted(n for n in sys.modules if n.startswith("pages."))
    out["pages"] = sorted(p["path"] for p in dash.page_registry.values())
    client = app.server.test_client()
    out["status"] = {path: client.get(path).status_code
                     for path in ("/", "/simulate", "/_dash-layout", "/assets/style.css",
                                  "/assets/00_bootswatch_flatly_5.3.8.min.css")}


if not any(v.startswith("not importable") for v in out["from"].values()):
    serve()
print(json.dumps(out))
"""


def _packages() -> list[str]:
    """The project's top-level packages: every folder of the checkout with an ``__init__.py``
    but the tests."""
    return sorted(p.parent.name for p in ROOT.glob("*/__init__.py") if p.parent.name != "tests")


def _build_backend_here() -> bool:
    """Whether this environment has what ``[build-system] requires`` asks for."""
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text())
    for line in pyproject["build-system"]["requires"]:
        req = Requirement(line)
        try:
            if not req.specifier.contains(version(req.name), prereleases=True):
                return False
        except PackageNotFoundError:
            return False
    return True


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(python, its site-packages, an empty working directory) of a fresh environment with the
    project installed from a copy of the sources."""
    tmp = tmp_path_factory.mktemp("install")
    src, env, work = tmp / "src", tmp / "env", tmp / "work"
    shutil.copytree(ROOT, src, ignore=IGNORE)
    work.mkdir()
    venv.create(env, with_pip=False, symlinks=os.name != "nt")
    python = env / ("Scripts" if os.name == "nt" else "bin") / "python"
    site = Path(subprocess.run([python, "-c", "import sysconfig; "
                                "print(sysconfig.get_paths()['purelib'])"],
                               check=True, capture_output=True, text=True).stdout.strip())
    # this environment's packages (the dependencies, pip) after the new one's own
    ours = dict.fromkeys(sysconfig.get_paths()[k] for k in ("purelib", "platlib"))
    (site / "_outer_site_packages.pth").write_text("".join(f"{p}\n" for p in ours))
    cmd = [python, "-m", "pip", "install", "--quiet", "--no-deps", "--ignore-installed",
           "--disable-pip-version-check", str(src)]
    if _build_backend_here():
        cmd.insert(-1, "--no-build-isolation")
    done = subprocess.run(cmd, cwd=work, env=_clean_env(), capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    return python, site, work


def _clean_env() -> dict[str, str]:
    """The environment without anything that would put the checkout on the path."""
    return {k: v for k, v in os.environ.items()
            if k not in ("PYTHONPATH", "PYTHONHOME", "PYTHONSTARTUP", "PYTHONSAFEPATH")}


def _run(installed, *args, timeout=180) -> subprocess.CompletedProcess:
    python, _, work = installed
    return subprocess.run([python, *args], cwd=work, env=_clean_env(), capture_output=True,
                          text=True, timeout=timeout)


def test_every_package_page_and_asset_comes_from_the_installed_project(installed):
    _, site, _ = installed
    done = _run(installed, "-c", CHECK, ",".join(_packages()))
    assert done.returncode == 0, done.stderr[-3000:]
    out = json.loads(done.stdout.strip().splitlines()[-1])
    assert not any(Path(p) == ROOT for p in out["path"] if p), out["path"]
    elsewhere = {name: where for name, where in out["from"].items()
                 if not where.startswith(str(site))}
    assert not elsewhere, elsewhere
    pages_dir = ROOT / "pages"
    expected = {f"pages.{p.stem}" for p in pages_dir.glob("*.py") if p.stem != "__init__"}
    assert expected <= set(out["modules"]), expected - set(out["modules"])
    assert set(out["pages"]) == {"/", "/sizing", "/design-space", "/simulate", "/campaign",
                                 "/study", "/power", "/sensitivity", "/runs"}
    assert set(out["status"].values()) == {200}, out["status"]


def test_the_command_lines_run_installed(installed):
    table = _run(installed, "-m", "sizing", "table")
    assert table.returncode == 0, table.stderr[-3000:]
    assert "Table 20.1" in table.stdout and "wingspan d (m)" in table.stdout

    takeoff = _run(installed, "-m", "simulation", "takeoff", "--duration", "1", "--format",
                   "json")
    assert takeoff.returncode == 0, takeoff.stderr[-3000:]
    run = json.loads(takeoff.stdout)
    assert run["aircraft"] == "heavy" and run["duration_s"] == 1
    assert 0 < run["liftoff_time_s"] < 1 and run["liftoff_speed_ms"] > 10

    study = _run(installed, "-m", "studies", "study", "--help")
    assert study.returncode == 0, study.stderr[-3000:]
    assert study.stdout.startswith("usage: python -m studies study")

    # the store's migrations are installed with the package (jobs/migrations/versions)
    history = _run(installed, "-m", "jobs", "store", "history")
    assert history.returncode == 0, history.stderr[-3000:]
    assert history.stdout.startswith("0001 ") and history.stdout.rstrip().endswith("(head)")

    token = _run(installed, "-m", "web.auth", "token", "ci")
    assert token.returncode == 0, token.stderr[-3000:]
    assert token.stdout.startswith("ci:sha256:")


def test_the_awe_ltol_command_is_installed(installed):
    """``[project.scripts]``: the ``awe-ltol`` script beside the installed interpreter, its help
    and one subcommand run from outside the checkout."""
    python, _, work = installed
    script = python.parent / ("awe-ltol.exe" if os.name == "nt" else "awe-ltol")
    assert script.exists(), sorted(p.name for p in python.parent.iterdir())

    def run(*args):
        return subprocess.run([str(script), *args], cwd=work, env=_clean_env(),
                              capture_output=True, text=True, timeout=180)

    top = run("--help")
    assert top.returncode == 0, top.stderr[-3000:]
    assert top.stdout.startswith("usage: awe-ltol")
    for command in ("sizing", "simulate", "study", "power", "auth", "serve"):
        assert f"    {command} " in top.stdout, command
    table = run("sizing", "table")
    assert table.returncode == 0, table.stderr[-3000:]
    assert "Table 20.1" in table.stdout and "wingspan d (m)" in table.stdout
    takeoff = run("simulate", "takeoff", "--help")
    assert takeoff.returncode == 0 and takeoff.stdout.startswith("usage: awe-ltol simulate "
                                                                 "takeoff"), takeoff.stderr
    api = _run(installed, "-c", "import awe_ltol.api as a; print(a.__file__)")
    assert api.returncode == 0 and api.stdout.startswith(str(installed[1])), api.stderr


def test_the_checkout_is_not_what_runs(installed):
    """The subprocesses see the installed copy only: a module the checkout has at its top
    level (app.py, its entry point) is not importable there."""
    done = _run(installed, "-c", "import app")
    assert done.returncode != 0 and "No module named 'app'" in done.stderr
