"""web/app.py (and app.py, its entry point in a checkout): the pages, the navbar, the job hook,
serving settings; no physics at build time."""

from __future__ import annotations

import importlib
import runpy
import sys
from pathlib import Path

import dash
import pytest

from web import app as app_module


def test_pages_registered_in_order_with_the_navbar():
    app = app_module.create_app()
    pages = sorted(dash.page_registry.values(), key=lambda p: p["order"])
    assert [(p["name"], p["path"]) for p in pages] == [
        ("Overview", "/"), ("Sizing", "/sizing"), ("Design space", "/design-space"),
        ("Simulate", "/simulate"), ("Landing campaign", "/campaign"), ("Design study", "/study"),
        ("Power & yield", "/power"), ("Sensitivity", "/sensitivity"), ("Runs", "/runs")]
    text = str(app.layout)
    for p in pages:
        assert f"'{p['relative_path']}'" in text
    assert app_module.JOB_STORE_ID in text


def test_every_page_renders_without_arguments_and_with_a_bad_link():
    app_module.create_app()
    for name in ("overview", "sizing", "design_space"):
        module = sys.modules[f"pages.{name}"]
        assert module.layout() is not None
    bad = str(sys.modules["pages.sizing"].layout(wingspan_m="abc", form="x", zoom="2"))
    assert "'abc'" in bad and "form='x'" in bad and "zoom" in bad
    bad = str(sys.modules["pages.design_space"].layout(nx="abc", preset="nope"))
    assert "'abc'" in bad and "nope" in bad


def test_server_answers_and_each_callback_is_registered_once():
    app = app_module.create_app()
    app_module.create_app()  # a second app must not leak callbacks into the first
    client = app.server.test_client()
    for path in ("/", "/sizing", "/design-space", "/_dash-layout"):
        assert client.get(path).status_code == 200
    deps = client.get("/_dash-dependencies").get_json()
    outputs = [d["output"] for d in deps]
    assert len(outputs) == len(set(outputs))
    assert any("ds-map.figure" in o for o in outputs)


def test_job_backend_hook():
    backend = object()
    app = app_module.create_app(job_backend=backend)
    assert app.server.extensions["job_backend"] is backend
    assert "job_backend" not in app_module.create_app().server.extensions


def test_module_server_is_built_lazily(monkeypatch):
    module = importlib.reload(app_module)
    assert module._APP is None
    server = module.server
    assert server is module.app.server
    with pytest.raises(AttributeError):
        module.nothing  # noqa: B018
    import app as entry  # the checkout's app.py: gunicorn's app:server

    assert entry.server is server and entry.app is module.app
    with pytest.raises(AttributeError):
        entry.nothing  # noqa: B018


def test_the_server_keeps_its_name_and_serves_the_assets():
    """The Flask server is still named ``app`` (the logger of its log lines); the vendored
    theme is served from web/assets/ under /assets/."""
    app = app_module.create_app(auth=None)
    assert app.server.name == "app" and app.server.logger.name == "app"
    assert Path(app.config.assets_folder) == Path(app_module.__file__).parent / "assets"
    client = app.server.test_client()
    assert client.get("/assets/00_bootswatch_flatly_5.3.8.min.css").status_code == 200
    assert "00_bootswatch_flatly_5.3.8.min.css" in client.get("/").get_data(as_text=True)


def test_python_app_py_serves_the_app(monkeypatch):
    """``python app.py`` (``make run``) runs web.app.main."""
    seen = {}
    monkeypatch.delenv("PORT", raising=False)
    monkeypatch.delenv("DASH_DEBUG", raising=False)
    monkeypatch.setattr(app_module, "_serve", lambda app, host, port: seen.update(port=port))
    monkeypatch.setattr(app_module, "_default_job_service", lambda: None)
    # the start's objects frozen before it serves (not in the test's own process)
    monkeypatch.setattr(app_module, "freeze_startup_objects",
                        lambda: seen.update(frozen_before="port" not in seen))
    runpy.run_path(str(Path(__file__).resolve().parents[2] / "app.py"), run_name="__main__")
    assert seen == {"frozen_before": True, "port": 8050}


def test_the_start_s_objects_are_left_out_of_full_collections(monkeypatch):
    """A full collection over a built app's 300,000 objects held the GIL 100-140 ms, every
    request waiting: ``make run`` and each gunicorn worker freeze them once built."""
    import gc

    app_module.create_app(None)
    try:
        app_module.freeze_startup_objects()
        assert gc.get_freeze_count() > 100_000
        assert sum(gc.get_count()) < 100  # nothing left in the young generations
    finally:
        gc.unfreeze()
    conf = runpy.run_path(str(Path(__file__).resolve().parents[2] / "gunicorn.conf.py"))
    called = []
    monkeypatch.setattr(app_module, "freeze_startup_objects", lambda: called.append(True))
    conf["post_worker_init"](None)  # gunicorn's hook once the worker has loaded the app
    assert called == [True]


@pytest.mark.parametrize(("env", "expected"), [
    ({}, ("127.0.0.1", 8050, False)),
    ({"HOST": "0.0.0.0", "PORT": "9000", "DASH_DEBUG": "1"}, ("0.0.0.0", 9000, True)),
])
def test_main_reads_host_port_and_debug(monkeypatch, env, expected):
    for key in ("HOST", "PORT", "DASH_DEBUG"):
        monkeypatch.delenv(key, raising=False)
    for key, value in env.items():
        monkeypatch.setenv(key, value)
    seen = {}
    # without DASH_DEBUG main serves the app itself (to print the address once it listens);
    # with it, Dash's run (its dev tools and reloader)
    monkeypatch.setattr(dash.Dash, "run", lambda self, host, port, debug: seen.update(
        host=host, port=port, debug=debug))
    monkeypatch.setattr(app_module, "_serve", lambda app, host, port: seen.update(
        host=host, port=port, debug=False))
    monkeypatch.setattr(app_module, "_default_job_service", lambda: None)
    monkeypatch.setattr(app_module, "freeze_startup_objects", lambda: None)
    app_module.main()
    assert (seen["host"], seen["port"], seen["debug"]) == expected


def test_layouts_do_no_sizing(monkeypatch):
    """Building a page (import, or a layout for a link) sizes nothing: callbacks do that."""
    app_module.create_app()
    import pages._design_space_core as ds_core
    import pages._sizing_core as sz_core

    def forbidden(*args, **kwargs):
        raise AssertionError("sizing at layout time")

    monkeypatch.setattr(sz_core, "size", forbidden)
    monkeypatch.setattr(ds_core, "sweep", forbidden)
    for name, query in (("sizing", {"wingspan_m": "3"}), ("design_space", {"nx": "200"}),
                        ("overview", {})):
        assert sys.modules[f"pages.{name}"].layout(**query) is not None


@pytest.mark.parametrize(("host", "url"), [
    ("127.0.0.1", "http://127.0.0.1:8060/"), ("0.0.0.0", "http://127.0.0.1:8060/"),
    ("::", "http://[::1]:8060/"), ("::1", "http://[::1]:8060/"),
    ("awe.example.org", "http://awe.example.org:8060/"),
])
def test_the_address_to_open_is_one_a_browser_reaches(host, url):
    """The line ``make run`` prints once it serves names an address to open: a wildcard
    host (the image's HOST=0.0.0.0) is reached on loopback; IPv6 needs brackets."""
    assert app_module.browser_url(host, 8060) == url
