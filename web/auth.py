"""Access control of the web app and its API (off unless ``AUTH_USERS_FILE`` is set).

- ``AUTH_USERS_FILE``: ``user:hash`` lines, the hash bcrypt's (``htpasswd -B`` writes them, or
  ``python -m web.auth user NAME``). With it set, every page, every Dash callback and every
  ``/api`` route needs HTTP Basic credentials of a listed user.
- ``API_TOKENS_FILE``: ``name:sha256:<hex>`` lines (``python -m web.auth token NAME`` makes a
  token and its line); ``/api`` and ``/metrics`` (a Prometheus scraper's) also accept
  ``Authorization: Bearer <token>`` for them. A token is 32 random bytes, so a fast hash
  suffices (what is stored cannot be replayed).
- ``/healthz`` stays open: it reveals nothing but "ok".

Wrong or missing credentials answer 401 with ``WWW-Authenticate`` and nothing else: no page,
no job id, no OpenAPI document. The user (``token:<name>`` for a token) is ``flask.g.awe_user``,
recorded with each job it submits. Checking a bcrypt hash takes milliseconds to a quarter of a
second by its cost; a verified (user, password) pair is remembered in this process by its
SHA-256, so the many requests of one page do not pay it again.
"""

from __future__ import annotations

import argparse
import hashlib
import hmac
import os
import secrets
import sys
import threading
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["Credentials", "load", "install", "current_user", "AuthConfigError"]

REALM = "awe-ltol"
#: paths that never need credentials
OPEN_PATHS = ("/healthz",)
#: paths outside /api that take an API token too (and answer 401 as JSON, as /api does)
TOKEN_PATHS = ("/api", "/metrics")


class AuthConfigError(ValueError):
    """A users or tokens file that cannot be used; the message names the file and the line."""


@dataclass
class Credentials:
    """The users (name -> bcrypt hash) and the API tokens (sha256 hex -> name)."""

    users: dict[str, bytes] = field(default_factory=dict)
    tokens: dict[str, str] = field(default_factory=dict)
    _verified: set[str] = field(default_factory=set)
    _lock: threading.Lock = field(default_factory=threading.Lock)

    def check_password(self, user: str, password: str) -> bool:
        stored = self.users.get(user)
        if stored is None:
            return False
        key = hashlib.sha256(f"{user}\0{password}\0".encode() + stored).hexdigest()
        with self._lock:
            if key in self._verified:
                return True
        import bcrypt

        try:
            ok = bcrypt.checkpw(password.encode(), stored)
        except ValueError:  # a malformed hash: never a match
            return False
        if ok:
            with self._lock:
                if len(self._verified) > 10_000:
                    self._verified.clear()
                self._verified.add(key)
        return ok

    def check_token(self, token: str) -> str | None:
        digest = hashlib.sha256(token.encode()).hexdigest()
        for stored, name in self.tokens.items():
            if hmac.compare_digest(stored, digest):
                return name
        return None


def _lines(path: str, what: str) -> list[tuple[int, str, str]]:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as err:
        raise AuthConfigError(f"{what}={path}: cannot read it ({err.strerror})") from None
    out = []
    for n, line in enumerate(text.splitlines(), 1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        name, sep, rest = line.partition(":")
        if not sep or not name or not rest:
            raise AuthConfigError(f"{what}={path}, line {n}: not 'name:hash'")
        out.append((n, name, rest))
    return out


def load(users_file: str | None, tokens_file: str | None) -> Credentials | None:
    """The credentials of the two files, or None when access control is off (no users file)."""
    if not users_file:
        if tokens_file:
            raise AuthConfigError("API_TOKENS_FILE is set without AUTH_USERS_FILE: set both "
                                  "(tokens are for scripts of a login-protected deployment)")
        return None
    creds = Credentials()
    for n, name, rest in _lines(users_file, "AUTH_USERS_FILE"):
        if not rest.startswith(("$2a$", "$2b$", "$2y$")):
            raise AuthConfigError(f"AUTH_USERS_FILE={users_file}, line {n}: the hash of "
                                  f"{name!r} is not bcrypt (htpasswd -B writes bcrypt)")
        creds.users[name] = rest.replace("$2y$", "$2b$", 1).encode()
    if not creds.users:
        raise AuthConfigError(f"AUTH_USERS_FILE={users_file} lists no user")
    if tokens_file:
        for n, name, rest in _lines(tokens_file, "API_TOKENS_FILE"):
            kind, _, digest = rest.partition(":")
            if kind != "sha256" or len(digest) != 64:
                raise AuthConfigError(f"API_TOKENS_FILE={tokens_file}, line {n}: not "
                                      "'name:sha256:<64 hex digits>'")
            creds.tokens[digest.lower()] = name
    return creds


def current_user() -> str:
    """Who made the current request ("" when access control is off or outside a request)."""
    try:
        from flask import g

        return str(g.get("awe_user", "") or "")
    except RuntimeError:
        return ""


def install(server, creds: Credentials | None) -> None:
    """Require credentials on every route of the Flask ``server`` but OPEN_PATHS."""
    if creds is None:
        return
    from flask import Response, g, request

    def denied(api: bool) -> Response:
        challenge = f'Basic realm="{REALM}", charset="UTF-8"'
        if api:
            response = Response('{"error": "authentication required", "field": null}', 401,
                                mimetype="application/json")
            response.headers["WWW-Authenticate"] = f'{challenge}, Bearer realm="{REALM}"'
        else:
            response = Response("authentication required\n", 401, mimetype="text/plain")
            response.headers["WWW-Authenticate"] = challenge
        return response

    @server.before_request
    def _authenticate():
        if request.path in OPEN_PATHS:
            return None
        api = request.path.startswith("/api/") or request.path in TOKEN_PATHS
        header = request.headers.get("Authorization", "")
        if api and header[:7].lower() == "bearer ":
            name = creds.check_token(header[7:].strip())
            if name is None:
                return denied(api)
            g.awe_user = f"token:{name}"
            return None
        auth = request.authorization
        if auth is None or auth.type != "basic" or not auth.username or auth.password is None \
                or not creds.check_password(auth.username, auth.password):
            return denied(api)
        g.awe_user = auth.username
        return None


def install_from_env(server) -> Credentials | None:
    """``install`` with the files the environment names (a bad file raises AuthConfigError)."""
    creds = load(os.environ.get("AUTH_USERS_FILE") or None,
                 os.environ.get("API_TOKENS_FILE") or None)
    install(server, creds)
    return creds


def main(argv: list[str] | None = None) -> int:
    """``python -m web.auth user NAME`` (asks for a password, prints the bcrypt line) or
    ``python -m web.auth token NAME`` (prints a new token and its line for API_TOKENS_FILE)."""
    parser = argparse.ArgumentParser(prog="python -m web.auth", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="what", required=True)
    user = sub.add_parser("user", help="a line for AUTH_USERS_FILE (bcrypt, as htpasswd -B)")
    user.add_argument("name")
    user.add_argument("--password-stdin", action="store_true",
                      help="read the password from stdin instead of asking")
    token = sub.add_parser("token", help="a new API token and its line for API_TOKENS_FILE")
    token.add_argument("name")
    args = parser.parse_args(argv)
    if ":" in args.name or not args.name.strip():
        print(f"python -m web.auth: name={args.name!r} is not allowed: no ':' and not empty",
              file=sys.stderr)
        return 2
    if args.what == "user":
        import getpass

        import bcrypt

        password = sys.stdin.readline().rstrip("\n") if args.password_stdin else \
            getpass.getpass(f"password for {args.name}: ")
        if len(password) < 8:
            print("python -m web.auth: the password is not allowed: at least 8 characters",
                  file=sys.stderr)
            return 2
        print(f"{args.name}:{bcrypt.hashpw(password.encode(), bcrypt.gensalt(12)).decode()}")
        return 0
    value = secrets.token_urlsafe(32)
    # the line for the file on stdout (>> tokens.txt); the token itself, shown once, on stderr
    print(f"the token for {args.name} (give it to the script; only its hash is kept): {value}",
          file=sys.stderr)
    print(f"{args.name}:sha256:{hashlib.sha256(value.encode()).hexdigest()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
