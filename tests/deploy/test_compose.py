"""docker-compose.yml: valid by the Compose specification, and consistent with the code.

There is no Docker engine on the project's machines: these tests check the file itself (the
Compose specification's JSON schema, as vendored by the ``check-jsonschema`` package), that
every command's target exists in the code, and that every variable is read and documented.
``test_topology.py`` runs the same commands natively.
"""

from __future__ import annotations

import importlib
import json
import os
import subprocess
import sys
from importlib import resources
from urllib.parse import urlsplit

import jsonschema
import pytest

from .conftest import (
    BIN,
    COMPOSE_FILE,
    ENV_EXAMPLE,
    ROOT,
    env_example,
    interpolate,
    interpolations,
    variables_read_by_code,
)

APP_SERVICES = ("web", "worker")
#: run to completion before the app services start (the run store's migrations)
ONE_OFF_SERVICES = ("migrate",)
#: read by the official images, not by our code (redis: redis-cli; postgres: its entrypoint)
IMAGE_VARIABLES = {"redis": {"REDISCLI_AUTH"},
                   "postgres": {"POSTGRES_USER", "POSTGRES_PASSWORD", "POSTGRES_DB"}}


def compose_schema() -> dict:
    path = resources.files("check_jsonschema") / "builtin_schemas/vendor/compose-spec.json"
    return json.loads(path.read_text())


def test_compose_file_validates_against_the_compose_spec_schema(compose, compose_example):
    """As written, and as compose reads it once .env.example's values are substituted."""
    schema = compose_schema()
    assert "services" in schema["properties"], "not the Compose specification's schema"
    validator_class = jsonschema.validators.validator_for(schema)
    validator_class.check_schema(schema)
    for document in (compose, compose_example):
        errors = sorted(validator_class(schema).iter_errors(document),
                        key=lambda e: list(e.path))
        assert not errors, "\n".join(f"{list(e.path)}: {e.message}" for e in errors)


def test_the_schema_rejects_a_broken_file(compose):
    """The validation above is not vacuous: a misspelt key or a bad condition fails."""
    schema = compose_schema()
    validator = jsonschema.validators.validator_for(schema)(schema)
    broken = json.loads(json.dumps(compose))
    broken["services"]["web"]["helthcheck"] = broken["services"]["web"].pop("healthcheck")
    assert list(validator.iter_errors(broken))
    broken = json.loads(json.dumps(compose))
    broken["services"]["worker"]["depends_on"]["redis"]["condition"] = "service_ready"
    assert list(validator.iter_errors(broken))


def test_services_and_named_volumes(compose):
    assert set(compose["services"]) == {"web", "worker", "migrate", "redis", "postgres"}
    assert set(compose["volumes"]) >= {"pgdata", "redisdata"}
    pg_volumes = compose["services"]["postgres"]["volumes"]
    assert "pgdata:/var/lib/postgresql/data" in pg_volumes
    assert "redisdata:/data" in compose["services"]["redis"]["volumes"]
    assert "--appendonly yes" in " ".join(compose["services"]["redis"]["command"])


def test_only_web_publishes_a_port_and_it_is_8050(compose):
    services = compose["services"]
    for name in ("worker", "migrate", "redis", "postgres"):
        assert "ports" not in services[name], f"{name} must not be published"
        assert "network_mode" not in services[name]
    (port,) = services["web"]["ports"]
    host_part, _, container_port = port.rpartition(":")
    assert container_port == "8050" == services["web"]["environment"]["PORT"]
    assert "${WEB_PORT:-8050}" in host_part
    # the worker scales (--scale worker=4): no fixed name, no host port
    assert "container_name" not in services["worker"]


def test_every_service_has_a_healthcheck_and_a_restart_policy(compose):
    for name, service in compose["services"].items():
        if name in ONE_OFF_SERVICES:  # it runs and exits: no health, never restarted
            assert service["healthcheck"] == {"disable": True}, name
            assert service["restart"] == "no", name
            continue
        check = service.get("healthcheck")
        assert check and check.get("test") and not check.get("disable"), name
        assert check["test"][0] in ("CMD", "CMD-SHELL"), name
        assert service.get("restart") in ("unless-stopped", "always", "on-failure"), name


def test_app_services_wait_for_healthy_redis_and_postgres_and_the_migrations(compose):
    for name in APP_SERVICES:
        depends = compose["services"][name]["depends_on"]
        assert set(depends) == {"redis", "postgres", "migrate"}, name
        assert depends["redis"]["condition"] == depends["postgres"]["condition"] \
            == "service_healthy", name
        assert depends["migrate"]["condition"] == "service_completed_successfully", name
    assert compose["services"]["migrate"]["depends_on"] == {
        "postgres": {"condition": "service_healthy"}}


def test_migrate_upgrades_the_store_the_app_services_check(compose):
    """The one-off runs ``python -m jobs store upgrade`` of the same image on the same store;
    web and workers then refuse a store not at their schema (AWE_DB_MIGRATE=check) rather
    than migrate it themselves, several at once, from a rolling restart's older image."""
    services = compose["services"]
    migrate = services["migrate"]
    command = migrate["command"]
    assert command[:3] == ["python", "-m", "jobs"]
    from jobs.cli import ACTIONS, _parser

    args = _parser().parse_args(command[3:])
    assert (args.command, args.action) == ("store", "upgrade") and args.action in ACTIONS
    assert args.revision == "head" and args.url is None and args.schema is None
    for name in APP_SERVICES:
        assert services[name]["image"] == migrate["image"]
        env = services[name]["environment"]
        assert env["DATABASE_URL"] == migrate["environment"]["DATABASE_URL"], name
        assert env["AWE_DB_MIGRATE"] == "check", name


def test_the_compose_sequence_natively_refuse_migrate_serve(compose, tmp_path):
    """What compose does, on a SQLite store: the web app with AWE_DB_MIGRATE=check refuses an
    empty store naming the command, the migrate service's command upgrades it, then the web
    app starts."""
    env = {**os.environ, "JOBS_BACKEND": "inline", "AWE_DATA_DIR": str(tmp_path),
           "PYTHONPATH": str(ROOT), "AWE_DB_MIGRATE": "check"}
    env.pop("DATABASE_URL", None)
    serve = [sys.executable, "-c", "from gunicorn.util import import_app; "
             "import_app('app:server'); print('served')"]
    refused = subprocess.run(serve, cwd=ROOT, env=env, capture_output=True, text=True,
                             timeout=300)
    assert refused.returncode != 0 and "python -m jobs store upgrade" in refused.stderr
    command = compose["services"]["migrate"]["command"]
    migrate = subprocess.run([sys.executable, *command[1:]], cwd=ROOT, env=env,
                             capture_output=True, text=True, timeout=300)
    assert migrate.returncode == 0 and "upgraded from an empty store" in migrate.stdout, \
        migrate.stderr[-2000:]
    served = subprocess.run(serve, cwd=ROOT, env=env, capture_output=True, text=True,
                            timeout=300)
    assert served.returncode == 0 and served.stdout.strip() == "served", served.stderr[-2000:]


def test_web_and_worker_run_one_image_as_built_here(compose):
    web, worker = (compose["services"][n] for n in APP_SERVICES)
    assert web["image"] == worker["image"]
    assert web["build"]["context"] == worker["build"]["context"] == "."
    assert (ROOT / "Dockerfile").is_file()


def test_web_command_is_gunicorn_serving_app_server(compose, tmp_path):
    command = compose["services"]["web"]["command"]
    assert command[0] == "gunicorn" and command[-1] == "app:server"
    config = command[command.index("--config") + 1]
    assert (ROOT / config).is_file()
    # gunicorn's own loader resolves the target (in a fresh process: it builds the app)
    code = ("import sys; from gunicorn.util import import_app; app = import_app(sys.argv[1]); "
            "import flask; assert isinstance(app, flask.Flask), type(app); print('ok')")
    env = {**os.environ, "JOBS_BACKEND": "inline", "AWE_DATA_DIR": str(tmp_path),
           "PYTHONPATH": str(ROOT)}
    env.pop("DATABASE_URL", None)
    out = subprocess.run([sys.executable, "-c", code, command[-1]], cwd=ROOT, env=env,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-3000:]
    # and gunicorn accepts the config file and every option of the command
    check = subprocess.run([str(BIN / "gunicorn"), *command[1:], "--check-config"], cwd=ROOT,
                           env=env, capture_output=True, text=True, timeout=120)
    assert check.returncode == 0, check.stdout[-2000:] + check.stderr[-2000:]


def test_worker_command_is_the_celery_app_of_the_code(compose):
    command = compose["services"]["worker"]["command"]
    assert command[0] == "celery" and "worker" in command
    app_path = command[command.index("-A") + 1]
    module = importlib.import_module(app_path)
    from celery import Celery

    assert isinstance(module.app, Celery)
    assert "jobs.run_chunk" in module.app.tasks
    # celery accepts every option of the command as written
    out = subprocess.run([str(BIN / "celery"), *command[1:], "--help"], cwd=ROOT,
                         capture_output=True, text=True, timeout=120,
                         env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert out.returncode == 0, out.stderr[-2000:]
    health = " ".join(compose["services"]["worker"]["healthcheck"]["test"][1:])
    assert f"-A {app_path} inspect ping" in health and "celery@$$HOSTNAME" in health


def test_web_healthcheck_module_exists(compose):
    test = compose["services"]["web"]["healthcheck"]["test"]
    assert test[:3] == ["CMD", "python", "-m"]
    importlib.import_module(test[3])


def test_app_environment_is_read_by_the_code(compose):
    """Every variable compose gives the web app and the workers is read by our code."""
    read = variables_read_by_code()
    for name in APP_SERVICES + ONE_OFF_SERVICES:
        missing = set(compose["services"][name]["environment"]) - read
        assert not missing, f"{name}: {sorted(missing)} are set by compose but never read"
    for name, allowed in IMAGE_VARIABLES.items():
        assert set(compose["services"][name].get("environment", {})) <= allowed, name


def test_app_urls_point_at_the_compose_services(compose_example):
    example = env_example()
    for name in APP_SERVICES + ONE_OFF_SERVICES:
        env = compose_example["services"][name]["environment"]
        assert env["JOBS_BACKEND"] == "celery"
        redis_url = urlsplit(env["REDIS_URL"])
        assert (redis_url.scheme, redis_url.hostname, redis_url.port) == ("redis", "redis", 6379)
        assert redis_url.password == example["REDIS_PASSWORD"]
        db_url = urlsplit(env["DATABASE_URL"])
        assert (db_url.scheme, db_url.hostname, db_url.port) == ("postgresql", "postgres", 5432)
        pg = compose_example["services"]["postgres"]["environment"]
        assert (db_url.username, db_url.password, db_url.path) == (
            pg["POSTGRES_USER"], pg["POSTGRES_PASSWORD"], "/" + pg["POSTGRES_DB"])
    web, worker = (compose_example["services"][n]["environment"] for n in APP_SERVICES)
    shared = ("REDIS_URL", "DATABASE_URL", "JOBS_BACKEND", "JOBS_VISIBILITY_TIMEOUT")
    assert {k: web[k] for k in shared} == {k: worker[k] for k in shared}


def test_every_interpolated_variable_is_documented_in_env_example():
    text = COMPOSE_FILE.read_text()
    documented = env_example()
    used = interpolations(text)
    assert used
    with pytest.raises(KeyError, match="POSTGRES_PASSWORD"):  # required: compose refuses
        interpolate(text, {k: v for k, v in documented.items() if k != "POSTGRES_PASSWORD"})
    for name, operator, default in used:
        assert name in documented, f"${{{name}}} is used in compose but not in .env.example"
        if operator == ":-":  # the example shows the default compose uses
            assert documented[name] == default, (name, documented[name], default)
    assert set(documented) == {name for name, _, _ in used}, \
        ".env.example documents variables compose does not use"
    comments = ENV_EXAMPLE.read_text()
    for name in documented:  # each one has a comment line right above it (or its block)
        assert f"\n{name}=" in comments


def test_secrets_are_required_never_defaulted_or_committed(compose):
    text = COMPOSE_FILE.read_text()
    for name in ("POSTGRES_PASSWORD", "REDIS_PASSWORD"):
        forms = {op for n, op, _ in interpolations(text) if n == name}
        assert forms == {":?"}, f"{name} must be required (${{{name}:?...}}), found {forms}"
        assert env_example()[name] == "change-me"
    ignored = subprocess.run(["git", "check-ignore", "-q", ".env"], cwd=ROOT)
    assert ignored.returncode == 0, ".env must be in .gitignore"
    tracked = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True)
    assert ".env" not in tracked.stdout.split()
    assert ".env" in (ROOT / ".dockerignore").read_text().split()


@pytest.mark.parametrize("name", ["Dockerfile", "docker-compose.yml", ".env.example",
                                  "gunicorn.conf.py"])
def test_no_literal_credentials(name):
    """No password, token or key in a committed deployment file (the placeholders aside)."""
    import re

    text = (ROOT / name).read_text()
    keys = re.compile(r"(?im)^\s*(?:ENV\s+|ARG\s+)?(\w*(?:PASSWORD|SECRET|TOKEN|API_KEY)\w*)"
                      r"\s*[=:]\s*(\S*)")
    for m in keys.finditer(text):
        if m.group(1).endswith("_FILE"):  # a path to a file of hashes, not a secret itself
            continue
        value = m.group(2).strip("\"'")
        assert value.startswith("${") or value == "change-me", f"{name}: {m.group(0)!r}"
    for m in re.finditer(r"://([^/@\s:]*):([^/@\s]*)@", text):  # user:password@ in a URL
        assert m.group(2).startswith("${"), f"{name}: {m.group(0)!r}"


def test_the_web_sizes_and_the_queue_bound_are_the_codes_numbers(compose_example, monkeypatch):
    """Each number has one definition with its reason: gunicorn's processes and threads in
    gunicorn.conf.py (compose falls back to the same numbers: gunicorn stops on an empty
    WEB_CONCURRENCY), the queue bound in jobs/api.py (compose passes it empty)."""
    import runpy

    from jobs.api import CELERY_MAX_ACTIVE_JOBS, _limits

    for name in ("WEB_CONCURRENCY", "WEB_THREADS"):
        monkeypatch.delenv(name, raising=False)
    conf = runpy.run_path(str(ROOT / "gunicorn.conf.py"))
    web = compose_example["services"]["web"]["environment"]
    assert (int(web["WEB_CONCURRENCY"]), int(web["WEB_THREADS"])) == \
        (conf["WEB_PROCESSES"], conf["WEB_THREADS_EACH"]) == (conf["workers"], conf["threads"])
    assert web["MAX_ACTIVE_JOBS"] == web["MAX_ACTIVE_JOBS_PER_USER"] == ""
    monkeypatch.setenv("MAX_ACTIVE_JOBS", web["MAX_ACTIVE_JOBS"])
    monkeypatch.setenv("MAX_ACTIVE_JOBS_PER_USER", web["MAX_ACTIVE_JOBS_PER_USER"])
    assert _limits(type("Celery", (), {"name": "celery"})()) == (CELERY_MAX_ACTIVE_JOBS, 0)
