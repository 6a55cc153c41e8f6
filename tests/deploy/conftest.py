"""Shared by the deployment tests: the repository files they read, the compose file parsed.

The service checks (Redis, PostgreSQL) are the job tests' own: a missing service skips with the
reason printed, except under ``CI=true``, where it fails (:func:`tests.jobs.conftest.require`).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent
COMPOSE_FILE = ROOT / "docker-compose.yml"
ENV_EXAMPLE = ROOT / ".env.example"
DOCKERFILE = ROOT / "Dockerfile"
#: ${VAR}, ${VAR:-default}, ${VAR-default}, ${VAR:?error}, ${VAR?error}; $$ is a literal $
_INTERPOLATION = re.compile(r"(?<!\$)\$\{([A-Za-z_][A-Za-z0-9_]*)(?:(:?[-?])([^}]*))?\}")


def interpolations(text: str) -> list[tuple[str, str | None, str | None]]:
    """``(name, operator, default-or-message)`` of every ``${...}`` in compose-file text."""
    return [(m.group(1), m.group(2), m.group(3)) for m in _INTERPOLATION.finditer(text)]


def interpolate(text: str, env: dict[str, str]) -> str:
    """Compose's substitution of ``${...}`` from ``env`` (``$$`` stays ``$$``)."""

    def one(m: re.Match) -> str:
        name, op, arg = m.group(1), m.group(2), m.group(3)
        value = env.get(name)
        if op in (":?", "?") and (value is None or (op == ":?" and value == "")):
            raise KeyError(f"{name}: {arg}")
        if op == ":-" and not value:
            return arg
        if op == "-" and value is None:
            return arg
        return value or ""

    return _INTERPOLATION.sub(one, text)


def env_example() -> dict[str, str]:
    """The ``NAME=value`` lines of .env.example."""
    out = {}
    for line in ENV_EXAMPLE.read_text().splitlines():
        line = line.strip()
        if line and not line.startswith("#"):
            name, _, value = line.partition("=")
            out[name.strip()] = value.strip()
    return out


def variables_read_by_code() -> set[str]:
    """Every environment variable the project's Python code reads by a literal name."""
    pattern = re.compile(r"""(?:os\.environ\.get|os\.getenv|os\.environ\.setdefault)\(\s*["']"""
                         r"""([A-Z][A-Z0-9_]*)["']|os\.environ\[\s*["']([A-Z][A-Z0-9_]*)["']\s*\]""")
    files = [ROOT / "app.py", ROOT / "gunicorn.conf.py"]
    for package in ("jobs", "simulation", "sizing", "pages", "figures", "web"):
        files += sorted((ROOT / package).rglob("*.py"))
    names: set[str] = set()
    for path in files:
        for m in pattern.finditer(path.read_text()):
            names.add(m.group(1) or m.group(2))
    return names


@pytest.fixture(scope="session")
def compose() -> dict:
    """docker-compose.yml as written (``${...}`` not substituted)."""
    return yaml.safe_load(COMPOSE_FILE.read_text())


@pytest.fixture(scope="session")
def compose_example() -> dict:
    """docker-compose.yml as compose reads it with .env.example copied to .env."""
    return yaml.safe_load(interpolate(COMPOSE_FILE.read_text(), env_example()))
