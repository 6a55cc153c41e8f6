"""gunicorn settings of the production web server: ``gunicorn -c gunicorn.conf.py app:server``.

Everything comes from the environment (the same variables in the image, compose and the
native test of the topology):

- ``HOST`` / ``PORT`` (default 127.0.0.1 / 8050; the image sets HOST=0.0.0.0): where to listen.
- ``WEB_CONCURRENCY`` (default WEB_PROCESSES, 2): gunicorn worker processes; ``WEB_THREADS``
  (default WEB_THREADS_EACH, 4): threads each (the pages poll job status; a request never runs
  a simulation). docker-compose.yml falls back to the same numbers (a test holds them equal).
- ``WEB_TIMEOUT`` (default 60 s): a worker silent this long is restarted.
- ``LOG_LEVEL`` / ``LOG_FORMAT``: structured lines on stdout (:mod:`jobs.logsetup`), the
  access log included (``event=http_request ...``).

Request limits: request line 4094 bytes, 100 header fields of at most 8190 bytes (gunicorn's
own checks, answered 400 before the app sees the request); bodies are limited by the app
(``web.app.MAX_REQUEST_BYTES``, and 1 MB on the job API).
"""

import os
import sys

from jobs.logsetup import dict_config

LOOPBACK = ("127.0.0.1", "localhost", "::1", "[::1]")


def on_starting(server):
    """Refuse to serve a deployment published beyond loopback without a login, or with a
    users or tokens file that cannot be used: one line on stderr, exit status 2."""
    from web import auth as webauth

    bind_to = (os.environ.get("WEB_BIND") or "127.0.0.1").strip()
    users = os.environ.get("AUTH_USERS_FILE") or None
    if bind_to not in LOOPBACK and not users:
        sys.stderr.write(f"gunicorn.conf.py: WEB_BIND={bind_to} publishes the app beyond this "
                         "machine: set AUTH_USERS_FILE (README, 'Deploy') or WEB_BIND=127.0.0.1"
                         "\n")
        sys.exit(2)
    try:
        webauth.load(users, os.environ.get("API_TOKENS_FILE") or None)
    except webauth.AuthConfigError as err:
        sys.stderr.write(f"gunicorn.conf.py: {err}\n")
        sys.exit(2)

def post_worker_init(worker):
    """The worker has loaded the app: keep its start's objects out of the garbage collector's
    full passes (:func:`web.app.freeze_startup_objects`: 100-140 ms of GIL each, otherwise)."""
    from web.app import freeze_startup_objects

    freeze_startup_objects()

bind = f"{os.environ.get('HOST', '127.0.0.1')}:{os.environ.get('PORT', '8050')}"
#: worker processes by default: one per core of the 2-core machine the team topology was
#: measured on (each process has one GIL: a callback's Python holds it, so a second process
#: answers beside it); with 4 threads each, 20 users beside a design study got every p95 under
#: its target with both cores busy besides (docs/jobs.md, "Measured under load")
WEB_PROCESSES = 2
#: request threads per process: a request mostly waits on the store or the client, never on a
#: simulation (the workers fly)
WEB_THREADS_EACH = 4

workers = int(os.environ.get("WEB_CONCURRENCY") or WEB_PROCESSES)
worker_class = "gthread"
threads = int(os.environ.get("WEB_THREADS") or WEB_THREADS_EACH)
timeout = int(os.environ.get("WEB_TIMEOUT") or 60)
graceful_timeout = 30
keepalive = 5
# the heartbeat file of each worker: on tmpfs, not the container's overlay file system
worker_tmp_dir = "/dev/shm" if os.path.isdir("/dev/shm") else None

limit_request_line = 4094
limit_request_fields = 100
limit_request_field_size = 8190

accesslog = "-"
access_log_format = ('event=http_request method=%(m)s path=%(U)s status=%(s)s bytes=%(B)s '
                     'duration_ms=%(M)s remote=%(h)s')
logconfig_dict = dict_config()
# gunicorn >= 25 opens a control socket under $HOME; the container's user has no home, and
# nothing here uses it (older gunicorn ignores the unknown setting)
control_socket_disable = True
