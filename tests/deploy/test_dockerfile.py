"""The Dockerfile: hadolint passes (no rule ignored), and what the issue asks of the image.

No Docker engine here: the image is not built. What the build runs is run natively elsewhere
(``test_warm.py`` for the kernel warm-up, ``test_topology.py`` for the commands).
"""

from __future__ import annotations

import fnmatch
import importlib
import re
import shlex
import subprocess

import pytest
import yaml

from .conftest import BIN, COMPOSE_FILE, DOCKERFILE, ROOT


def instructions() -> list[tuple[str, str]]:
    """``(INSTRUCTION, arguments)`` of the Dockerfile, continuation lines joined."""
    out, pending = [], ""
    for raw in DOCKERFILE.read_text().splitlines():
        line = raw.strip()
        if not pending and (not line or line.startswith("#")):
            continue
        if line.startswith("#"):  # a comment inside a continued instruction
            continue
        if line.endswith("\\"):
            pending += line[:-1] + " "
            continue
        line, pending = pending + line, ""
        word, _, rest = line.partition(" ")
        out.append((word.upper(), rest.strip()))
    return out


def _all(name: str) -> list[str]:
    return [args for word, args in instructions() if word == name]


def test_hadolint_passes_with_no_rule_ignored():
    hadolint = BIN / "hadolint"
    assert hadolint.exists(), "hadolint is missing: `make install` installs the test extras"
    for config in (".hadolint.yaml", ".hadolint.yml"):
        assert not (ROOT / config).exists(), "rules are not to be ignored in a config file"
    assert "hadolint ignore" not in DOCKERFILE.read_text()
    out = subprocess.run([str(hadolint), "--no-color", "Dockerfile"], cwd=ROOT,
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stdout + out.stderr


def test_hadolint_is_not_vacuous(tmp_path):
    bad = tmp_path / "Dockerfile"
    bad.write_text("FROM python:latest\nRUN pip install flask\n")
    out = subprocess.run([str(BIN / "hadolint"), "--no-color", str(bad)], capture_output=True,
                         text=True, timeout=60)
    assert out.returncode != 0 and "DL3007" in out.stdout


def test_slim_official_python_base():
    (base,) = _all("FROM")
    assert re.fullmatch(r"python:3\.1[1-9]-slim(-\w+)?", base), base


def test_dependencies_come_from_the_project_metadata():
    runs = " ".join(_all("RUN"))
    assert "pyproject.toml" in " ".join(_all("COPY"))
    assert "tomllib" in runs and "['project']['dependencies']" in runs
    assert "optional-dependencies" not in runs  # no test extras in the image


def test_runs_as_a_non_root_user_from_before_the_warm_up():
    seq = instructions()
    users = [i for i, (w, _) in enumerate(seq) if w == "USER"]
    assert users, "no USER"
    user = seq[users[-1]][1]
    assert user.split(":")[0] not in ("0", "root"), user
    warm = [i for i, (w, a) in enumerate(seq) if w == "RUN" and "jobs.warm" in a]
    assert warm and warm[0] > users[-1], "the warm-up must run as the app user (cache owner)"
    uid = user.split(":")[0]
    assert any(f"--uid {uid}" in a for w, a in seq if w == "RUN")


def test_numba_cache_is_warmed_at_build_and_read_at_run_time():
    env = " ".join(_all("ENV"))
    cache = re.search(r"NUMBA_CACHE_DIR=(\S+)", env).group(1)
    assert "NUMBA_CPU_NAME=generic" in env
    runs = _all("RUN")
    assert any(cache in r and "chown" in r for r in runs), "the cache dir is owned by the user"
    (warm,) = [r for r in runs if "jobs.warm" in r]
    assert "python -m jobs.warm" in warm and "--check" in warm
    importlib.import_module("jobs.warm")


def test_bytecode_is_compiled_for_every_package_and_module_the_image_runs():
    """The app user cannot write bytecode at run time: compileall covers every package of the
    project (each folder with an ``__init__.py`` but the tests) and the top-level modules."""
    (line,) = [r for r in _all("RUN") if "compileall" in r]
    words = shlex.split(line)
    targets = set(words[words.index("-q") + 1:])
    packages = {p.parent.name for p in ROOT.glob("*/__init__.py")} - {"tests"}
    modules = {p.name for p in ROOT.glob("*.py")}
    assert packages | modules == targets, (packages | modules) ^ targets


def test_gunicorn_serves_the_dash_server_as_in_compose():
    (cmd,) = _all("CMD")
    command = yaml.safe_load(cmd)
    assert command == ["gunicorn", "--config", "gunicorn.conf.py", "app:server"]
    compose = yaml.safe_load(COMPOSE_FILE.read_text())
    assert compose["services"]["web"]["command"] == command
    assert "8050" in _all("EXPOSE")[0]


def test_healthcheck_hits_healthz():
    (check,) = _all("HEALTHCHECK")
    assert re.search(r"--interval=\d+s", check) and re.search(r"--timeout=\d+s", check)
    command = yaml.safe_load(check.split("CMD", 1)[1].strip())
    assert command == ["python", "-m", "jobs.healthcheck"]
    module = importlib.import_module("jobs.healthcheck")
    assert "/healthz" in module.__doc__


def test_no_secret_in_build_args_or_env():
    for word in ("ARG", "ENV"):
        for args in _all(word):
            for name in re.findall(r"([A-Z_][A-Z0-9_]*)=", args) or [args.split("=")[0]]:
                assert not re.search(r"PASSWORD|SECRET|TOKEN|KEY", name), name
    assert not re.search(r"(?i)redis://[^$\s]*:[^$\s]*@|postgresql://\S+:\S+@",
                         DOCKERFILE.read_text())


def _ignored(path: str, patterns: list[str]) -> bool:
    """Docker's .dockerignore matching, enough for our patterns (last match wins, ! negates)."""
    result = False
    for pattern in patterns:
        negate = pattern.startswith("!")
        pat = pattern[1:] if negate else pattern
        pat = pat.removeprefix("**/")
        parts = path.split("/")
        hit = any(fnmatch.fnmatch("/".join(parts[:i + 1]), pat) for i in range(len(parts))) \
            or any(fnmatch.fnmatch(p, pat) for p in parts if "/" not in pat)
        if hit:
            result = not negate
    return result


@pytest.mark.parametrize("path", [
    "app.py", "gunicorn.conf.py", "figures/sizing.py", "figures/flight.py", "pyproject.toml",
    "web/assets/style.css", "pages/__init__.py", "jobs/celery_app.py", "jobs/warm.py",
    "simulation/run.py", "sizing/model.py"])
def test_dockerignore_keeps_what_the_image_needs(path):
    patterns = [p for p in (ROOT / ".dockerignore").read_text().split() if not p.startswith("#")]
    assert not _ignored(path, patterns), path


@pytest.mark.parametrize("path", [".env", ".env.production", ".git/config", ".venv/bin/python",
                                  "data/runs.sqlite", "jobs/__pycache__/api.cpython-311.pyc",
                                  "tests/deploy/test_compose.py"])
def test_dockerignore_leaves_out_secrets_and_local_state(path):
    lines = [ln.strip() for ln in (ROOT / ".dockerignore").read_text().splitlines()]
    patterns = [p for p in lines if p and not p.startswith("#")]
    assert _ignored(path, patterns), path


def test_copy_sources_are_in_the_context():
    for args in _all("COPY"):
        for src in shlex.split(args)[:-1]:
            if not src.startswith("--"):
                assert (ROOT / src).exists(), src
