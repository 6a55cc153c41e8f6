"""The pages while the run store does not answer (PostgreSQL restarting, a full disk): the job
panel says so and keeps polling; a callback that still meets the store down answers 503 naming
it, with one log line and no traceback (issue 28, "Faults")."""

from __future__ import annotations

import logging

from sqlalchemy.exc import OperationalError

from pages import _jobs_ui as jui

DOWN = OperationalError("select", {}, ConnectionRefusedError("connection refused"))
RUN = "0123456789abcdef0123456789abcdef"


class DownService:
    def status(self, run_id):
        raise DOWN


def test_the_job_panel_says_the_store_is_down_and_keeps_polling(caplog):
    caplog.set_level(logging.ERROR)
    value, label, colour, _, message, poll_off, _, _ = jui.panel_state(DownService(), RUN, None)
    assert message.startswith("The run store does not answer (connection refused)")
    assert poll_off is False and colour == "warning"
    assert "event=store_unavailable" in caplog.text and "Traceback" not in caplog.text


def test_a_callback_meeting_the_store_down_answers_503(tmp_path, monkeypatch, caplog):
    monkeypatch.setenv("AWE_DATA_DIR", str(tmp_path))
    monkeypatch.delenv("DASH_DEBUG", raising=False)
    from web.app import create_app

    app = create_app(None)
    monkeypatch.setattr(jui, "service", DownService)
    monkeypatch.setattr(jui, "panel_state", lambda *a: (_ for _ in ()).throw(DOWN))
    client = app.server.test_client()
    client.get("/")
    # the Simulate page's poll, as the browser sends it (its spec from the app)
    output = next(k for k in app.callback_map if k.startswith("..sim-progress.value..."))
    spec = app.callback_map[output]

    def items(key):
        return [{"id": i["id"], "property": i["property"],
                 "value": RUN if (i["id"], i["property"]) == ("sim-job", "data") else None}
                for i in spec[key]]

    parts = output.strip(".").split("...")
    body = {"output": output, "inputs": items("inputs"), "state": items("state"),
            "outputs": [{"id": o.rpartition(".")[0], "property": o.rpartition(".")[2]}
                        for o in parts],
            "changedPropIds": ["sim-poll.n_intervals"]}
    r = client.post("/_dash-update-component", json=body)
    assert r.status_code == 503, r.get_data(as_text=True)[:500]
    assert "the run store is unavailable" in r.get_json()["error"]
    assert "event=store_unavailable" in caplog.text and "Traceback" not in caplog.text
