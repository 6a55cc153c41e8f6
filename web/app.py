"""The web app: a multi-page Dash dashboard for the linear take-off and landing of AWE aircraft.

    python app.py                      # in a checkout: serves at $HOST:$PORT (127.0.0.1:8050)
                                       # (waitress, with the embedded job backend)
    python -m web                      # the same, installed (pip install .)
    gunicorn -c gunicorn.conf.py app:server   # production: the Flask server, built on first access
                                              # (web.app:server where the project is installed)

``GET /healthz`` answers 200 when the run store (and the broker, with the Celery backend)
answers, else 503, with ``{"ok", "store", "broker", "backend"}`` as JSON. ``GET /metrics`` is
the job layer's Prometheus metrics (:mod:`jobs.metrics`).

The Bootstrap theme (Bootswatch Flatly 5.3.8, MIT) is served from ``web/assets/`` rather than
a CDN, so the app works offline. Building the app does no physics: the pages' layouts are cheap
and every figure is computed in a callback. ``create_app(job_backend=...)`` is where the job
backend and its HTTP API get mounted.
"""

from __future__ import annotations

import gc
import importlib.util
import os
import signal
import sys
from pathlib import Path

import dash
import dash_bootstrap_components as dbc
import flask
from dash import Dash, dcc, html

__all__ = ["create_app", "mount_job_backend", "main", "JOB_STORE_ID", "MAX_REQUEST_BYTES"]

#: app-level store of the ids of the background jobs this browser tab started (the job state
#: itself lives in the job store; the page keeps only ids, so reloads find their jobs again)
JOB_STORE_ID = "job-ids"
BRAND = "AWE linear take-off & landing"
#: the largest request body the server reads (Dash callbacks included; the job API's own
#: limit, jobs.http.MAX_BODY_BYTES, is lower)
MAX_REQUEST_BYTES = 8 * 1024 * 1024
#: the page modules (the ``pages`` package, wherever it is imported from: the checkout, or
#: site-packages when installed) and the app's static files (served under /assets/)
PAGES_DIR = Path(importlib.util.find_spec("pages").origin).resolve().parent
ASSETS_DIR = Path(__file__).resolve().parent / "assets"


def _navbar():
    pages = sorted(dash.page_registry.values(), key=lambda p: p.get("order", 99))
    return dbc.Navbar(dbc.Container([
        dbc.NavbarBrand(BRAND, href="/"),
        dbc.Nav([dbc.NavItem(dbc.NavLink(p["name"], href=p["relative_path"], active="exact",
                                         id=f"nav-{p['module'].split('.')[-1]}"))
                 for p in pages], navbar=True),
    ], fluid=True), color="primary", dark=True, class_name="mb-0")


def mount_job_backend(app: Dash, job_service) -> None:
    """Attach the job layer to ``app``: the service for the pages and its HTTP API under /api.

    The pages find the service at ``app.server.extensions["job_backend"]``; scripts reach the
    same jobs over ``/api/jobs`` (``jobs.http``, OpenAPI document at ``/api/openapi.json``).
    """
    from jobs.http import create_blueprint

    app.server.extensions["job_backend"] = job_service
    app.server.register_blueprint(create_blueprint(job_service))
    app.server.add_url_rule("/healthz", "healthz", lambda: _healthz(job_service))
    app.server.add_url_rule("/metrics", "metrics", lambda: _metrics(job_service))


def _metrics(job_service):
    """Prometheus's text format of the job layer's figures, read from the run store
    (:mod:`jobs.metrics`); behind the login like /api (a scraper sends an API token)."""
    from jobs.metrics import render

    body, content_type = render(job_service)
    return flask.Response(body, headers={"Content-Type": content_type})


def _healthz(job_service):
    """200 and ``{"ok": true, "store": "ok", "broker": "ok" | "not configured", ...}`` when
    the run store (and the broker, if the backend has one) answers; 503 naming the error."""
    from flask import jsonify

    health = dict(job_service.health())
    if health.get("broker") is None:
        health["broker"] = "not configured"
    return jsonify(health), 200 if health.get("ok") else 503


def create_app(job_backend=None, auth="env") -> Dash:
    """Build the Dash app (pages from ``pages/``); mount ``job_backend`` when one is given.

    Each call builds a fresh app. Dash collects ``dash.callback`` registrations in a global list
    that the first app served takes over; the page modules are executed again for each new app,
    so the list is emptied first and every app gets exactly one copy of each page callback.
    """
    from dash import _callback  # the global registry of dash.callback, see the docstring

    _callback.GLOBAL_CALLBACK_LIST.clear()
    _callback.GLOBAL_CALLBACK_MAP.clear()
    # The Flask server keeps the name it has always had (``app``, its logger's name in the log
    # lines) and the root beside the pages package.
    server = flask.Flask("app", root_path=str(PAGES_DIR.parent))
    app = Dash(
        server=server, use_pages=True, pages_folder="", assets_folder=str(ASSETS_DIR),
        title="AWE linear take-off & landing",
        update_title=None,
    )
    _load_pages()
    app.server.config["MAX_CONTENT_LENGTH"] = MAX_REQUEST_BYTES
    app.layout = html.Div([
        _navbar(),
        dcc.Store(id=JOB_STORE_ID, storage_type="session", data=[]),
        html.Main(dash.page_container, id="page"),
        html.Footer(
            "Equations and reference values: Fagiano, Nguyen Van, Schnez, 'Linear Take-Off and "
            "Landing of a Rigid Aircraft for Airborne Wind Energy Extraction', Airborne Wind "
            "Energy (Springer, 2018), ch. 20.", className="footer small text-muted"),
    ])
    # access control first: it must run before every other request hook and route
    from web import auth as webauth

    if auth == "env":
        webauth.install_from_env(app.server)
    else:
        webauth.install(app.server, auth)
    _reject_junk_callbacks(app)
    _slim_validation_layout(app)
    _unique_inline_scripts(app)
    if job_backend is not None:
        mount_job_backend(app, job_backend)
    return app


def _load_pages() -> None:
    """Run every page module of ``pages/`` afresh as ``pages.<name>`` and hand its layout to
    the page registry: what Dash does with its ``pages_folder``, which it looks for beside
    the module that names the app (``app.py`` in the checkout), so it would miss the pages of
    an installed project. Helpers (``_*.py``) are imported by the pages themselves."""
    for path in sorted(PAGES_DIR.glob("*.py")):
        if path.name.startswith(("_", ".")) or "register_page" not in path.read_text("utf-8"):
            continue
        name = f"pages.{path.stem}"
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        sys.modules[name] = module
        page = dash.page_registry.get(name)
        if page is not None and not page["supplied_layout"]:
            page["layout"] = module.layout


def _unique_inline_scripts(app: Dash) -> None:
    """Each clientside callback's script once in the page.

    Dash keeps the scripts of clientside callbacks in a process-wide list until an app's first
    page is served, and every app built runs the page modules again: in a process that builds
    several apps (the tests do) an app served later sent every earlier app's copies too, 146
    scripts and 110 kB more per page view. Before each request the list is taken into this
    app's own (Dash's ``_inline_scripts``, which its first request's set-up extends the same
    way) and its repeats dropped, whenever it has grown."""
    from dash import _callback

    size = [0]

    @app.server.before_request
    def _take_scripts():
        scripts = app._inline_scripts
        scripts.extend(_callback.GLOBAL_INLINE_SCRIPTS)
        _callback.GLOBAL_INLINE_SCRIPTS.clear()
        if len(scripts) != size[0]:
            scripts[:] = list(dict.fromkeys(scripts))
            size[0] = len(scripts)
        return None


def _slim_validation_layout(app: Dash) -> None:
    """Send the browser a validation layout of ids only.

    With pages, Dash puts every page's whole layout (figures, tables, texts) into each page's
    HTML as the "validation layout", so that the browser can check that every callback's ids
    exist: 450 kB of HTML per page view, serialised afresh for each request. The check needs
    the components' ids and types only; once Dash has built it (at the first request), it is
    replaced by a flat list of those components with every other property dropped (a page
    view then weighs about 70 kB, and callbacks are validated as before)."""
    import copy

    slim_done = [False]

    @app.server.before_request
    def _slim_once():
        if slim_done[0] or app.validation_layout is None:
            return None
        app.validation_layout = html.Div([_id_only(c) for c in app.validation_layout._traverse()
                                          if getattr(c, "id", None) is not None])
        slim_done[0] = True
        return None

    def _id_only(component):
        slim = copy.copy(component)
        for prop in component._prop_names:
            if prop != "id" and prop in slim.__dict__:
                delattr(slim, prop)
        return slim


def _reject_junk_callbacks(app: Dash) -> None:
    """A request to Dash's callback route that is not a callback of this app (malformed JSON,
    an unknown output, inputs that are not a list of id/property objects) answers 400 with a
    JSON error instead of the 500 and the traceback Dash would give."""
    from flask import jsonify, request

    def bad(message: str):
        app.logger.warning("callback request refused: %s", message)
        return jsonify({"error": message, "field": "body"}), 400

    @app.server.before_request
    def _check_callback_request():
        if request.path != "/_dash-update-component":
            return None
        if request.method != "POST":
            return bad("the callback route takes POST")
        body = request.get_json(silent=True)
        if not isinstance(body, dict):
            return bad("the body is not a JSON object")
        output = body.get("output")
        if not isinstance(output, str) or output not in app.callback_map:
            return bad("output is not a callback of this app")
        spec = app.callback_map[output]
        for key in ("inputs", "state"):
            items = body.get(key, [])
            declared = spec.get(key) or []
            if not isinstance(items, list) or len(items) != len(declared):
                return bad(f"{key} must be a list of the callback's {len(declared)} {key}")
            for item, want in zip(items, declared, strict=True):
                group = item if isinstance(item, list) else [item]
                if not all(isinstance(i, dict) and "id" in i and isinstance(
                        i.get("property"), str) for i in group):
                    return bad(f"{key} must hold objects with id and property")
                # a pattern-matching id is kept as its JSON text in the map: compare plain
                # ids only
                plain = isinstance(want, dict) and isinstance(want.get("id"), str) and \
                    not want["id"].startswith("{")
                if plain and (isinstance(item, list) or item["id"] != want["id"]
                              or item["property"] != want["property"]):
                    return bad(f"{key} do not match the callback's {key}")
        changed = body.get("changedPropIds", [])
        if not isinstance(changed, list) or not all(isinstance(c, str) for c in changed):
            return bad("changedPropIds must be a list of strings")
        return None

    @app.server.errorhandler(Exception)
    def _callback_failed(err):
        """A callback that raised on values it was sent: 400 and one log line naming the
        callback, not a 500 and a traceback (DASH_DEBUG=1 keeps Flask's own handling)."""
        from werkzeug.exceptions import HTTPException

        if isinstance(err, HTTPException):
            return err
        if request.path != "/_dash-update-component" or os.environ.get("DASH_DEBUG") == "1":
            raise err
        from sqlalchemy.exc import OperationalError

        body = request.get_json(silent=True) or {}
        output = str(body.get("output", "?"))[:120] if isinstance(body, dict) else "?"
        if isinstance(err, OperationalError):  # the store restarts, or its disk is full
            reason = str(err.orig or err).strip().splitlines()[0][:200]
            app.logger.error("event=store_unavailable callback=%s error=%r", output, reason)
            return jsonify({"error": f"the run store is unavailable: {reason}",
                            "field": None}), 503
        app.logger.warning("callback %s could not handle its request: %s: %s", output,
                           type(err).__name__, str(err)[:200])
        return jsonify({"error": "the callback could not handle these values",
                        "field": "body"}), 400


_APP: Dash | None = None


def __getattr__(name: str):
    """``web.app.app`` and ``web.app.server`` (gunicorn's ``app:server`` through ``app.py``,
    or ``web.app:server``), built on first access."""
    global _APP
    if name in ("app", "server"):
        if _APP is None:
            _APP = create_app(_default_job_service())
        return _APP if name == "app" else _APP.server
    raise AttributeError(f"module 'web.app' has no attribute {name!r}")


def _default_job_service():
    """The job service configured by the environment (embedded backend unless JOBS_BACKEND)."""
    import jobs

    return jobs.default_service()


#: the signals that stop ``python app.py``: the terminal's Ctrl-C and ``kill`` (make passes
#: SIGTERM on to the app; Ctrl-C reaches every process of the terminal's process group)
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def main() -> None:
    """Serve at HOST:PORT from the environment (127.0.0.1:8050); debug only if DASH_DEBUG=1.

    ``python app.py`` and ``python -m web`` call it; the module that runs it must keep the call
    under ``if __name__ == "__main__":`` (the embedded backend's workers re-import it).
    Ctrl-C (SIGINT) and SIGTERM stop the server and end the job backend's worker processes
    within seconds; the jobs they were running stay unfinished in the run store and the next
    app on this machine resumes them (:meth:`jobs.JobService.stop`)."""
    host = os.environ.get("HOST", "127.0.0.1")
    port = int(os.environ.get("PORT", "8050"))
    debug = os.environ.get("DASH_DEBUG") == "1"
    previous = {sig: signal.signal(sig, _interrupt) for sig in STOP_SIGNALS}
    service = None
    try:
        service = _default_job_service()
        app = create_app(service)
        if debug:
            app.run(host=host, port=port, debug=True)
        else:
            freeze_startup_objects()
            _serve(app, host, port)
    except KeyboardInterrupt:
        pass
    finally:
        for sig in STOP_SIGNALS:  # a second Ctrl-C must not cut the clean-up (a few s) short
            signal.signal(sig, signal.SIG_IGN)
        try:
            _stop_jobs(service)
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)


def freeze_startup_objects() -> None:
    """Leave the objects made until now out of the garbage collector's full passes
    (``gc.freeze``, after one last collection): the built app, its pages and the libraries are
    about 300,000 objects that live as long as the process, and a full pass over them held the
    GIL for 100-140 ms, every request of the process waiting. Reference counting still frees
    them. Called once the app is built and before it serves: by :func:`main` and, in each
    gunicorn worker, by gunicorn.conf.py's ``post_worker_init``."""
    gc.collect()
    gc.freeze()


def _interrupt(signum, frame):
    """SIGINT and SIGTERM end the server the way Ctrl-C does, also where SIGINT was ignored
    when the app started (``make run &`` from a script: the shell ignores it for background
    commands, and Python keeps an ignored SIGINT ignored)."""
    raise KeyboardInterrupt(signal.Signals(signum).name)


def browser_url(host: str, port: int) -> str:
    """The address to open for a server listening on ``host``: a wildcard address is served
    on this machine's loopback too."""
    if host in ("", "0.0.0.0"):
        host = "127.0.0.1"
    elif host == "::":
        host = "::1"
    return f"http://[{host}]:{port}/" if ":" in host else f"http://{host}:{port}/"


#: the threads of ``make run``'s server (``WEB_THREADS``, as in gunicorn.conf.py): requests
#: waiting on the store or the workers do not hold up the others
SERVE_THREADS = 8


def _serve(app: Dash, host: str, port: int) -> None:
    """Bind, say where to point the browser, serve until Ctrl-C or SIGTERM.

    The server is waitress (a production WSGI server, pure Python, in this process, so the
    embedded job backend and its workers stay this process's own): ``WEB_THREADS`` request
    threads (default 8). Ctrl-C and SIGTERM raise KeyboardInterrupt in its loop, which then
    finishes the requests in flight (at most a few seconds) and returns."""
    from waitress import create_server

    threads = int(os.environ.get("WEB_THREADS") or SERVE_THREADS)
    server = create_server(app.server, host=host, port=port, threads=threads,
                           asyncore_use_poll=True, ident="awe-ltol", channel_timeout=60)
    print(f"The app is serving: open {browser_url(host, port)} in a browser (start on the "
          "Overview page, then Sizing). Ctrl-C stops it.", flush=True)
    try:
        server.run()  # returns on KeyboardInterrupt, its request threads ended
    finally:
        server.close()


def _stop_jobs(service) -> None:
    """End the job backend's worker processes; say which jobs the next start resumes."""
    if service is None:
        return
    left = service.stop()
    print("The app has stopped." + (
        f" {len(left)} unfinished job{'s' if len(left) != 1 else ''} "
        f"({', '.join(left)}) will be resumed when the app next starts on this machine."
        if left else ""), flush=True)
