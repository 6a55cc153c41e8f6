"""Access control (web.auth): 401 without credentials on pages, callbacks and /api; tokens on
/api; the health check open; the submitter recorded; bad files and the helper CLI."""

from __future__ import annotations

import base64
import subprocess
import sys
from pathlib import Path

import bcrypt
import pytest

from jobs import JobService
from jobs.backends import InlineBackend
from jobs.store import Store
from web import app as app_module
from web import auth as webauth

ROOT = Path(__file__).resolve().parents[2]
TOKEN = "ci-token-0123456789abcdefghijklmnopqrstuvwxyz"


def _basic(user: str, password: str) -> dict:
    return {"Authorization": "Basic " + base64.b64encode(f"{user}:{password}".encode()).decode()}


@pytest.fixture
def secured(tmp_path, monkeypatch):
    users = tmp_path / "users"
    users.write_text("# the team\nana:" + bcrypt.hashpw(b"s3cret-pass", bcrypt.gensalt(4))
                     .decode().replace("$2b$", "$2y$") + "\n")  # as htpasswd -B writes it
    tokens = tmp_path / "tokens"
    import hashlib

    tokens.write_text(f"ci:sha256:{hashlib.sha256(TOKEN.encode()).hexdigest()}\n")
    monkeypatch.setenv("AUTH_USERS_FILE", str(users))
    monkeypatch.setenv("API_TOKENS_FILE", str(tokens))
    store = Store(f"sqlite:///{tmp_path}/runs.sqlite")
    service = JobService(store, InlineBackend(store, run=False))
    app = app_module.create_app(service)
    yield app.server.test_client(), service
    service.close()


def test_everything_but_the_health_check_needs_credentials(secured):
    client, _ = secured
    for path in ("/", "/simulate", "/runs", "/api/runs", "/api/openapi.json", "/api/kinds",
                 "/_dash-layout", "/assets/style.css"):
        res = client.get(path)
        assert res.status_code == 401, path
        assert res.headers["WWW-Authenticate"].startswith('Basic realm="awe-ltol"'), path
        assert b"job" not in res.data.lower() or path.startswith("/api"), path
    res = client.post("/_dash-update-component", json={"output": "x"})
    assert res.status_code == 401
    assert client.get("/api/runs").get_json() == {"error": "authentication required",
                                                  "field": None}
    assert client.get("/healthz").status_code in (200, 503)  # open, says only ok or not


def test_a_wrong_password_or_token_is_401_and_the_right_ones_pass(secured):
    client, _ = secured
    assert client.get("/", headers=_basic("ana", "wrong")).status_code == 401
    assert client.get("/", headers=_basic("bob", "s3cret-pass")).status_code == 401
    assert client.get("/", headers=_basic("ana", "s3cret-pass")).status_code == 200
    assert client.get("/api/runs", headers={"Authorization": "Bearer nope"}).status_code == 401
    assert client.get("/api/runs",
                      headers={"Authorization": f"Bearer {TOKEN}"}).status_code == 200
    # a token is for scripts of the API, not a login to the pages
    assert client.get("/", headers={"Authorization": f"Bearer {TOKEN}"}).status_code == 401


def test_a_job_records_who_submitted_it(secured):
    client, service = secured
    body = {"kind": "sweep", "params": {"wingspan": "1:5:1"}}
    by_token = client.post("/api/jobs", json=body, headers={"Authorization": f"Bearer {TOKEN}"})
    by_user = client.post("/api/jobs", json=body, headers=_basic("ana", "s3cret-pass"))
    assert by_token.status_code == by_user.status_code == 202
    assert service.status(by_token.get_json()["id"])["submitter"] == "token:ci"
    listed = client.get("/api/runs", headers=_basic("ana", "s3cret-pass")).get_json()["runs"]
    assert sorted(r["submitter"] for r in listed) == ["ana", "token:ci"]


def test_bad_files_are_refused_with_the_file_and_line(tmp_path):
    bad = tmp_path / "users"
    bad.write_text("ana:plaintext\n")
    with pytest.raises(webauth.AuthConfigError, match="line 1: the hash of 'ana' is not bcrypt"):
        webauth.load(str(bad), None)
    with pytest.raises(webauth.AuthConfigError, match="cannot read"):
        webauth.load(str(tmp_path / "missing"), None)
    with pytest.raises(webauth.AuthConfigError, match="without AUTH_USERS_FILE"):
        webauth.load(None, str(bad))
    assert webauth.load(None, None) is None  # off


def test_the_helper_writes_lines_the_app_accepts(tmp_path):
    out = subprocess.run([sys.executable, "-m", "web.auth", "user", "ana", "--password-stdin"],
                         input="s3cret-pass\n", capture_output=True, text=True, cwd=ROOT,
                         timeout=60)
    assert out.returncode == 0, out.stderr
    (tmp_path / "users").write_text(out.stdout)
    token = subprocess.run([sys.executable, "-m", "web.auth", "token", "ci"],
                           capture_output=True, text=True, cwd=ROOT, timeout=60)
    (tmp_path / "tokens").write_text(token.stdout)
    value = token.stderr.strip().rsplit(" ", 1)[1]
    creds = webauth.load(str(tmp_path / "users"), str(tmp_path / "tokens"))
    assert creds.check_password("ana", "s3cret-pass") and not creds.check_password("ana", "x")
    assert creds.check_token(value) == "ci" and creds.check_token(value + "x") is None
    short = subprocess.run([sys.executable, "-m", "web.auth", "user", "ana", "--password-stdin"],
                           input="short\n", capture_output=True, text=True, cwd=ROOT,
                           timeout=60)
    assert short.returncode == 2 and len(short.stderr.strip().splitlines()) == 1


def test_the_page_says_the_queue_is_full_beside_run(tmp_path, page):
    from jobs import kinds

    kinds.register_selftest_kinds()
    store = Store(f"sqlite:///{tmp_path}/q.sqlite")
    service = JobService(store, InlineBackend(store, run=False), max_active=1)
    campaign = page("campaign")
    values = {"aircraft": ["heavy"], "winds": "0", "flights": "2", "seed": "1",
              "controller": "chapter", "disturbance": "uniform", "kind": "selftest_campaign",
              "sleep_ms": "1", "design": None}
    first = campaign.choose_job(service, 1, values, [], None, False)
    assert first[0] and first[2] == ""
    second = campaign.choose_job(service, 2, {**values, "seed": "2"}, [first[0]], None, False)
    assert "The queue is full (1 jobs waiting or running, at most 1)" \
        in second[2]
    assert store.count_runs() == 1
    store.dispose()
