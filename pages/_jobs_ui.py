"""The background-job UX shared by the Simulate and Landing campaign pages, as plain Python.

A page keeps only a job id: in its own ``dcc.Store`` (``<prefix>-job``), in the address bar
(``?run=<id>``) and in the app-level store ``job-ids`` (the ids this browser tab started, newest
last). Everything else (status, progress, results) lives in the job store and is read back by
id, so reloading or navigating away and back finds the job again. Polling sends the id only.

The functions here take a job service (``jobs.JobService``) so tests call them without Dash or
a browser; :func:`service` finds the app's one (``app.server.extensions["job_backend"]``).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import dash_bootstrap_components as dbc
from dash import dcc, html

__all__ = [
    "service", "JobView", "job_view", "percent_done", "kind_problem", "remember", "latest_job",
    "check_run_id", "stored_run", "choose_job", "job_panel", "panel_state", "register_url_sync",
    "register_job_callbacks", "stale_feedback", "JobInputs", "finished_table_download",
    "register_download_callback", "run_and_download", "view_link",
    "JOB_STORE", "FINAL", "UNDER_WAY",
    "RUN_ID_RE", "POLL_MS", "MAX_REMEMBERED",
]

#: the app-level store of this tab's job ids (app.JOB_STORE_ID; not imported: pages stay
#: importable without the app)
JOB_STORE = "job-ids"
FINAL = ("succeeded", "failed", "cancelled")
#: a run id as the job store makes them (hex), checked before any look-up
RUN_ID_RE = re.compile(r"^[0-9a-f]{8,64}$")
#: the progress poll's period [ms]
POLL_MS = 400
#: ids kept in the app-level store (oldest dropped first)
MAX_REMEMBERED = 50
#: the words of the note beside Run when it was pressed again for the job under way
UNDER_WAY = "is already under way"

_COLOURS = {"queued": "secondary", "running": "info", "succeeded": "success",
            "failed": "danger", "cancelled": "warning"}


@dataclass
class JobInputs:
    """A job page's inputs checked: ``kind`` and ``params`` for ``jobs.submit``, or messages
    (``errors``, one per input, None where it is fine)."""

    texts: dict[str, Any]
    errors: dict[str, str | None] = field(default_factory=dict)
    kind: str = ""
    params: dict[str, Any] = field(default_factory=dict)

    @property
    def valid(self) -> bool:
        return not any(self.errors.values())


def service():
    """The job service the app mounted, else the process default (``jobs.default_service``)."""
    import flask

    import jobs

    try:
        found = flask.current_app.extensions.get("job_backend")
    except RuntimeError:  # outside a request (scripts, tests)
        found = None
    return found if found is not None else jobs.default_service()


def kind_problem(kind: str,
                 params: Mapping[str, Any] | None = None) -> tuple[str | None, str | None]:
    """``(field, message)`` when ``kind`` cannot run these params, ``(None, None)`` when it can.

    Uses the job layer's own registry and validation: an unregistered kind, or one whose
    simulation function is not in this build (``JobParamsError`` on ``kind``), or a bad
    parameter (``JobParamsError`` naming it)."""
    from jobs import kinds

    if kind not in kinds.KINDS:
        return "kind", (f"The '{kind}' job kind is not available in this build "
                        f"(known kinds: {', '.join(kinds.names())}).")
    try:
        kinds.get(kind).validate(dict(params or {}))
    except kinds.JobParamsError as err:
        return err.field, str(err)
    return None, None


@dataclass
class JobView:
    """What the job panel shows for one status."""

    status: str | None            # None: no job
    progress_pct: float = 0.0
    label: str = ""
    message: Any = ""
    colour: str = "secondary"
    finished: bool = False
    has_result: bool = False      # succeeded, or cancelled with finished work
    animated: bool = False
    counts_units: bool = False    # the kind reports progress as units done (designs, flights)


def _count(x: object) -> str:
    """``1,000,000`` for whole counts, ``2.5`` otherwise."""
    if isinstance(x, int | float) and float(x).is_integer():
        return f"{int(x):,}"
    return f"{x:g}" if isinstance(x, int | float) else str(x)


def percent_done(fraction: float) -> float:
    """The whole percent of ``fraction`` done, rounded down: 99 % until every unit is done
    (799,999 of 800,000 is not "100 %")."""
    if not fraction > 0.0:
        return 0.0
    if fraction >= 1.0:
        return 100.0
    return float(min(99, math.floor(100.0 * fraction)))


def check_run_id(run_id: object) -> str | None:
    """The id if it looks like one of the store's, else None (never looked up)."""
    return run_id if isinstance(run_id, str) and RUN_ID_RE.match(run_id) else None


def store_problem(err: Exception) -> str:
    """What the page says when the run store did not answer (a database restarting, a full
    disk), logged once as a line, not a traceback: nothing stored is lost, the page reads it
    again once the store answers."""
    import logging

    reason = str(getattr(err, "orig", None) or err).strip().splitlines()[0][:200]
    logging.getLogger("app").error("event=store_unavailable error=%r", reason)
    if "full" in reason.lower():
        return (f"The run store's disk is full ({reason}): nothing new can be stored until "
                "space is freed; the runs already stored are kept.")
    return (f"The run store does not answer ({reason}): the runs are kept there, and this "
            "shows them again when it answers.")


def stored_run(run_id: object) -> dict[str, Any] | None:
    """The status of the stored run ``run_id`` (``jobs.status``), or None for an id that is
    malformed or not in the store (the job panel reports those)."""
    from jobs.api import JobNotFound

    rid = check_run_id(run_id)
    if rid is None:
        return None
    try:
        return service().status(rid)
    except JobNotFound:
        return None


def job_view(status: Mapping[str, Any] | None, unknown_id: str | None = None) -> JobView:
    """The panel for a status dict (``jobs.status``); ``unknown_id`` when the id was not found."""
    if unknown_id is not None:
        return JobView(None, message=dbc.Alert(
            f"No run with id {unknown_id!r} in the run store (it may belong to another "
            "installation, or the store was reset).", color="warning", class_name="py-2 small"))
    if status is None:
        return JobView(None, label="", message="No run yet: set the inputs and press Run.")
    state = status["status"]
    done, total = status.get("units_done"), status.get("units_total")
    unit = status.get("unit") or ""
    counted = isinstance(total, int | float) and total > 0 and isinstance(done, int | float)
    # whole units done of a whole total, as the worker writes them (2 / 5 s, not 2.35 / 5 s)
    shown = math.floor(done) if counted and float(total).is_integer() else done
    count = f"{_count(shown)} / {_count(total)} {unit}" if counted else ""
    pct = 100.0 if state == "succeeded" else percent_done(
        done / total if counted else float(status.get("progress") or 0.0))
    # the words use the same counts as the bar (the worker's message may lag a chunk behind)
    words = {
        "queued": "Queued: waiting for a worker.",
        "running": "Running" + (f": {count}" if count else f": {status['message']}"
                                if status.get("message") else "") + ".",
        "succeeded": "Finished.",
        "cancelled": "Cancelled" + (f" after {count}" if count else "") + (
            ": the results shown are the part finished before the cancel."
            if status.get("partial") else ", before any result was finished."),
        "failed": "Failed.",
    }[state]
    if state == "running" and pct > 0:
        words += f" {pct:.0f} % done."
    message: Any = f"Run {status['id']} ({status['kind']}): {words}"
    if state == "failed":
        message = dbc.Alert([html.Strong(f"Run {status['id']} failed: "),
                             status.get("error") or "no message"], color="danger",
                            class_name="py-2 small mb-0", id="job-error")
    return JobView(
        status=state, progress_pct=pct if state != "succeeded" else 100.0,
        label=f"{pct:.0f} %" + (f" ({count})" if count else ""), message=message,
        colour=_COLOURS[state], finished=state in FINAL,
        has_result=state == "succeeded" or (state == "cancelled" and bool(status.get("partial"))),
        animated=state in ("queued", "running"),
        counts_units=isinstance(total, int | float) and total > 1)


def remember(ids: Sequence[str] | None, run_id: str) -> list[str]:
    """The app-level list of job ids with ``run_id`` last (once), at most MAX_REMEMBERED."""
    out = [i for i in (ids or []) if isinstance(i, str) and i != run_id] + [run_id]
    return out[-MAX_REMEMBERED:]


def latest_job(svc, ids: Iterable[str] | None, kinds: Sequence[str]) -> dict | None:
    """The status of the newest remembered job of one of ``kinds`` (None when there is none)."""
    from jobs.api import JobNotFound

    for run_id in reversed(list(ids or [])):
        if not check_run_id(run_id):
            continue
        try:
            status = svc.status(run_id)
        except JobNotFound:
            continue
        if status["kind"] in kinds:
            return status
    return None


# ----------------------------------------------------------------------------- components


def unfinished_twin(svc, current: object, kind: str, params: Mapping[str, Any]) -> str | None:
    """The page's current run if it is queued or running with the same kind and (normalised)
    parameters as a job about to be submitted, else None: pressing Run twice must not queue
    the same job twice."""
    import json

    from jobs.api import JobNotFound
    from jobs.store import _clean_json

    rid = check_run_id(current)
    if rid is None:
        return None
    try:
        status = svc.status(rid)
    except JobNotFound:
        return None
    if (status["status"] not in ("queued", "running") or status["kind"] != kind
            or status.get("cancel_requested")):  # a cancelled job may be run again at once
        return None
    _, normal = svc.validate(kind, params)
    # the store keeps the params as cleaned JSON (NaN as null); compare like with like
    same = json.dumps(_clean_json(normal), sort_keys=True) == json.dumps(
        status.get("params") or {}, sort_keys=True)
    return rid if same else None


def choose_job(svc, n_clicks, values: Mapping[str, Any], ids, current, fill, *, parse_inputs,
               texts_of_params, kinds: Sequence[str], inputs: Sequence[str],
               noun: str) -> list:
    """Submit on Run; on page load, the run of the link or the newest of this tab's runs.

    ``parse_inputs(values)`` checks the page's inputs (``.valid``, ``.kind``, ``.params``);
    ``texts_of_params(kind, params)`` turns a run's parameters back into the inputs' texts;
    ``kinds`` are the job kinds the page shows, ``noun`` what it calls them. Returns the job id,
    the app-level id list, the message beside Run, and the inputs' values (filled from the
    run's parameters when it is reopened without them)."""
    from dash import no_update
    from sqlalchemy.exc import OperationalError

    from jobs.api import BackendUnavailable, JobNotFound, JobParamsError, QueueFull

    keep = [no_update] * len(inputs)
    if n_clicks:  # Run
        checked = parse_inputs(values)
        if not checked.valid:
            return [no_update, no_update, "Fix the marked inputs first.", *keep]
        try:
            twin = unfinished_twin(svc, current, checked.kind, checked.params)
            if twin is not None:  # Run pressed again while the same job is under way
                return [no_update, no_update, f"This {noun} {UNDER_WAY} (run "
                        f"{twin}): its progress is below.", *keep]
            from web.auth import current_user

            run_id = svc.submit(checked.kind, checked.params, submitter=current_user())
        except JobParamsError as err:
            return [no_update, no_update, str(err), *keep]
        except QueueFull as err:
            return [no_update, no_update, f"The queue is full ({err.active} jobs waiting or "
                    f"running, at most {err.limit}): try again when one has finished.", *keep]
        except BackendUnavailable as err:
            return [no_update, no_update, f"The job could not be started: {err}", *keep]
        except OperationalError as err:
            return [no_update, no_update, f"The job could not be started. {store_problem(err)}",
                    *keep]
        return [run_id, remember(ids, run_id), "", *keep]
    if current:
        rid = check_run_id(current)
        if rid is None:
            return [no_update, no_update, "", *keep]  # the poll reports the bad id
        try:
            status = svc.status(rid)
        except JobNotFound:
            return [no_update, no_update, "", *keep]
        if status["kind"] not in kinds:
            return [None, no_update, f"Run {rid} is a {status['kind']!r} run, not a "
                    f"{noun}; open it from the Runs page.", *keep]
        out_id = no_update
    else:
        status = latest_job(svc, ids, kinds)
        if status is None:
            return [no_update, no_update, "", *keep]
        out_id, fill = status["id"], True
    if fill:
        texts = texts_of_params(status["kind"], status.get("params") or {})
        keep = [texts[k] for k in inputs]
    return [out_id, no_update, "", *keep]


def job_panel(prefix: str, run_id: str | None, what: str = "Run"):
    """Run and Cancel buttons, progress bar, status line, poll interval, the job-id store."""
    return html.Div([
        html.Div([
            dbc.Button(what, id=f"{prefix}-run", color="primary", size="sm", class_name="me-2"),
            dbc.Button("Cancel", id=f"{prefix}-cancel", color="outline-danger", size="sm",
                       disabled=True),
        ], className="d-flex align-items-center mb-1"),
        html.Div(id=f"{prefix}-run-feedback", className="small text-danger mb-1"),
        dbc.Progress(id=f"{prefix}-progress", value=0, label="", striped=True,
                     class_name="mb-1 job-progress"),
        html.Div(id=f"{prefix}-job-status", className="small text-muted mb-1"),
        dcc.Interval(id=f"{prefix}-poll", interval=POLL_MS, disabled=run_id is None),
        dcc.Store(id=f"{prefix}-job", data=run_id),
        dcc.Store(id=f"{prefix}-done"),
    ], id=f"{prefix}-job-panel")


def panel_state(svc, run_id: object, done: object) -> list:
    """The poll callback's outputs for ``run_id``: progress value, label, colour, animated,
    status line, poll disabled, Cancel disabled, the ``done`` store (``{"id", "status",
    "has_result"}`` once finished, so the results are built once)."""
    from dash import no_update
    from sqlalchemy.exc import OperationalError

    from jobs.api import JobNotFound

    rid = check_run_id(run_id)
    if run_id and rid is None:
        view = job_view(None, unknown_id=str(run_id))
    elif rid is None:
        view = job_view(None)
    else:
        try:
            view = job_view(svc.status(rid))
        except JobNotFound:
            view = job_view(None, unknown_id=rid)
        except OperationalError as err:  # the store restarts: say so, keep polling
            return [no_update, no_update, "warning", no_update, store_problem(err), False,
                    no_update, no_update]
    # the label runs on past the bar's end over the empty track (web/assets/jobs.css), so a
    # narrow bar keeps its whole label
    value, label = view.progress_pct, view.label
    if view.status == "running" and value == 0.0 and not view.counts_units:
        value, label = 100.0, "running (this kind reports no progress until it ends)"
    if view.status == "queued":
        value, label = 100.0, "queued"
    new_done = ({"id": rid, "status": view.status, "has_result": view.has_result}
                if view.finished else None)
    idle = view.status not in ("queued", "running")
    return [value, label, view.colour, view.animated, view.message, idle, idle,
            no_update if new_done == done else new_done]


def stale_feedback(feedback: object, idle: bool):
    """The note beside Run once the job is no longer queued or running: the 'already under
    way' note is cleared (it spoke of that job), any other note stays (``no_update``)."""
    from dash import no_update

    if idle and isinstance(feedback, str) and UNDER_WAY in feedback:
        return ""
    return no_update


def register_job_callbacks(prefix: str, inputs: Sequence[str], choose, hidden: Sequence[str] = (),
                           inputs_shared: bool = False, component_id=None):
    """The job panel's three callbacks of a page: submit on Run or restore the page's job
    (``choose(svc, n_clicks, values, ids, current, fill)``, writing the inputs back), the
    progress poll (:func:`panel_state`; it clears the 'already under way' note once the job
    has ended) and Cancel (which clears that note at once). ``hidden``: values read from
    ``<prefix>-<name>`` stores (``data``), not written back; ``inputs_shared``: another
    callback also writes the inputs; ``component_id(name)``: the id of an input's component
    (default ``<prefix>-<name>``). Returns the three callback functions."""
    from dash import Input, Output, State, callback

    P = prefix
    names = [*inputs, *hidden]
    cid = component_id or (lambda name: f"{P}-{name}")

    @callback(
        Output(f"{P}-job", "data"),
        Output(JOB_STORE, "data", allow_duplicate=True),  # every job page adds to the list
        Output(f"{P}-run-feedback", "children"),
        [Output(cid(k), "value", allow_duplicate=inputs_shared) for k in inputs],
        Input(f"{P}-run", "n_clicks"),
        [State(cid(k), "value") for k in inputs],
        [State(cid(k), "data") for k in hidden],
        State(JOB_STORE, "data"),
        State(f"{P}-job", "data"),
        State(f"{P}-fill", "data"),
        prevent_initial_call="initial_duplicate",  # the initial call restores the page's job
    )
    def choose_callback(n_clicks, *args):
        values = dict(zip(names, args[:len(names)], strict=True))
        ids, current, fill = args[len(names):]
        return choose(service(), n_clicks, values, ids, current, fill)

    @callback(
        Output(f"{P}-progress", "value"),
        Output(f"{P}-progress", "label"),
        Output(f"{P}-progress", "color"),
        Output(f"{P}-progress", "animated"),
        Output(f"{P}-job-status", "children"),
        Output(f"{P}-poll", "disabled"),
        Output(f"{P}-cancel", "disabled"),
        Output(f"{P}-done", "data"),
        Output(f"{P}-run-feedback", "children", allow_duplicate=True),
        Input(f"{P}-job", "data"),
        Input(f"{P}-poll", "n_intervals"),
        State(f"{P}-done", "data"),
        State(f"{P}-run-feedback", "children"),
        prevent_initial_call="initial_duplicate",  # the initial call shows the page's job
    )
    def poll(run_id, _n, done, feedback):
        state = panel_state(service(), run_id, done)
        return [*state, stale_feedback(feedback, idle=state[5])]

    @callback(
        Output(f"{P}-cancel", "children"),
        Output(f"{P}-run-feedback", "children", allow_duplicate=True),
        Input(f"{P}-cancel", "n_clicks"),
        State(f"{P}-job", "data"),
        prevent_initial_call=True,
    )
    def cancel(_n, run_id):
        rid = check_run_id(run_id)
        if rid:
            service().cancel(rid)
        return "Cancel", ""  # the 'already under way' note is about the job just cancelled

    return choose_callback, poll, cancel


def run_and_download(prefix: str, run_id: object, download_label: str) -> list:
    """The job page's controls below its inputs: availability note, the job panel (Run,
    Cancel, progress, status) and the CSV download of the finished job."""
    return [
        html.Hr(className="my-2"),
        html.Div(id=f"{prefix}-availability", className="small mb-1"),
        job_panel(prefix, check_run_id(run_id) or run_id),
        html.Hr(className="my-2"),
        dbc.Button(download_label, id=f"{prefix}-download-button", color="secondary",
                   size="sm", disabled=True),
        html.Div(id=f"{prefix}-download-status", className="small text-muted"),
        dcc.Download(id=f"{prefix}-download"),
    ]


def view_link(prefix: str):
    """'Link to this view:' and the page's link (filled by its check callback)."""
    return html.Div([
        html.Span("Link to this view: ", className="small"),
        html.Code(id=f"{prefix}-link", className="small text-break"),
    ])


def finished_table_download(svc, done: dict | None, table: str, name_of, what: str,
                            unit: str):
    """``(dcc.send_data_frame result or None, status)``: the table ``table`` of the page's
    finished job as CSV, named ``name_of(result)``; ``what`` names the job in the message when
    there is none, ``unit`` what a row is."""
    if not done or not done.get("has_result"):
        return None, f"No finished {what} to download."
    res = svc.result(done["id"], tables=[table])
    frame = res.tables[table]
    name = name_of(res)
    return (dcc.send_data_frame(frame.to_csv, name, index=False),
            f"{name}: {len(frame):,} {unit}, {len(frame.columns)} columns.")


def register_download_callback(prefix: str, payload) -> None:
    """The page's "Download CSV" button -> ``payload(svc, done)`` into ``<prefix>-download``."""
    from dash import Input, Output, State, callback, no_update

    @callback(
        Output(f"{prefix}-download", "data"),
        Output(f"{prefix}-download-status", "children"),
        Input(f"{prefix}-download-button", "n_clicks"),
        State(f"{prefix}-done", "data"),
        prevent_initial_call=True,
    )
    def download(_n, done):
        data, status = payload(service(), done)
        return (data if data is not None else no_update), status


def register_url_sync(prefix: str) -> None:
    """The page's query store -> the address bar (``history.replaceState``), as design_space."""
    from dash import Input, Output, clientside_callback

    clientside_callback(
        """
        function(query) {
            if (query === undefined || query === null) {
                return window.dash_clientside.no_update;
            }
            const url = window.location.pathname + query;
            window.aweUrlSync = {path: window.location.pathname, query: query};
            if (window.location.pathname + window.location.search !== url) {
                window.history.replaceState(window.history.state, "", url);
            }
            return window.dash_clientside.no_update;
        }
        """,
        Output(f"{prefix}-query-sink", "data"),
        Input(f"{prefix}-query", "data"),
    )


def rails_of_run(params: Mapping[str, Any], summary: Mapping[str, Any]) -> tuple[float, float]:
    """The rails' length and width [m] a run flew on: a sized design's (its stored sized
    plant), the presets' calibrated ground station's, else Table 20.2's 5 m x 0.4 m."""
    from figures.flight import RAILS_LENGTH_M, RAILS_WIDTH_M

    station = ((summary or {}).get("sized_plant") or {}).get("ground_station") or {}
    if "rails_length_m" in station and "rails_width_m" in station:
        return float(station["rails_length_m"]), float(station["rails_width_m"])
    if (params or {}).get("ground_station"):
        from simulation.plant.presets import GROUND_STATIONS

        gs = GROUND_STATIONS.get(params["ground_station"])
        if gs is not None:
            return gs.rails_length_m, gs.rails_width_m
    return RAILS_LENGTH_M, RAILS_WIDTH_M
