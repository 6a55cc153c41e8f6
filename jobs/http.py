"""HTTP API for jobs: a Flask Blueprint to mount on the Dash server (``app.server``).

::

    POST /api/jobs                      {"kind": ..., "params": {...}} -> 202 {"id": ...}
    GET  /api/jobs/<id>                 status
    POST /api/jobs/<id>/cancel          status after the cancel request
    GET  /api/jobs/<id>/result.json     summary and tables (?table=NAME, ?limit=ROWS)
    GET  /api/jobs/<id>/result.csv      one table as CSV (?table=NAME, default the kind's main)
    GET  /api/runs                      ?kind=&status=&limit=&offset=, newest first (compact)
    POST /api/solve                     inverse sizing of a small grid (?format=json|csv)
    POST /api/power-curve               one design's power curve (and its year at a site)
    GET  /api/kinds                     the job kinds and their parameters (JSON schema)
    GET  /api/openapi.json              the OpenAPI 3.1 document of all of it

``GET /api/runs`` lists each run's status in compact form: in ``params`` and ``summary`` a list
of more than 8 items is replaced by ``{"start", "stop", "step", "n"}`` when its numbers are evenly
spaced, else by ``{"n", "first", "last"}`` (a sweep's axes hold thousands of grid values); the full
values are on ``GET /api/jobs/<id>``.

Every error is JSON ``{"error": "...", "field": "..." or null}``: 400 for bad input (the field is
named), 404 for an unknown id, 409 for a result that does not exist yet (queued, running, failed),
413 for a body over :data:`MAX_BODY_BYTES`, 503 when the store or the broker is down. Bad input
never gives a 500.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Iterator

from flask import Blueprint, Response, g, jsonify, request, stream_with_context
from sqlalchemy.exc import OperationalError

import jobs.kinds as kinds_module

from .api import (
    BackendUnavailable,
    JobNotFound,
    JobService,
    QueueFull,
    ResultNotReady,
    compact,
    default_service,
)
from .kinds import JobParamsError
from .store import STATES

__all__ = ["create_blueprint", "blueprint", "openapi_document", "MAX_BODY_BYTES"]

#: the largest request body accepted
MAX_BODY_BYTES = 1_000_000
MAX_LIST_LIMIT = 1000
_ID = re.compile(r"^[0-9a-f]{32}$")


def _error(status: int, message: str, field: str | None = None) -> tuple[Response, int]:
    return jsonify({"error": message, "field": field}), status


def _json_body() -> tuple[object, tuple[Response, int] | None]:
    """The request's JSON body, or the 413 / 400 that refuses it."""
    if request.content_length is not None and request.content_length > MAX_BODY_BYTES:
        return None, _error(413, f"the request body is over {MAX_BODY_BYTES:,} bytes", "body")
    try:
        return json.loads(request.stream.read(MAX_BODY_BYTES + 1),
                          parse_constant=_reject_constant), None
    except (ValueError, UnicodeDecodeError, RecursionError) as err:
        return None, _error(400, f"the body is not valid JSON: {err}", "body")


def _int_arg(name: str, default: int, lo: int, hi: int) -> int:
    text = request.args.get(name)
    if text is None:
        return default
    if not re.fullmatch(r"\d{1,9}", text) or not lo <= int(text) <= hi:
        raise JobParamsError(name, f"{name}={text!r} is not allowed: must be an integer from "
                             f"{lo} to {hi}")
    return int(text)


def create_blueprint(service: JobService | None = None, url_prefix: str = "/api") -> Blueprint:
    """The blueprint; ``service`` defaults to :func:`jobs.api.default_service` (at request)."""
    bp = Blueprint("jobs_api", __name__, url_prefix=url_prefix)

    def svc() -> JobService:
        return service or default_service()

    _add_error_handlers(bp)
    _add_job_routes(bp, svc)
    _add_result_routes(bp, svc)
    _add_run_routes(bp, svc)
    _add_answer_routes(bp)
    _add_description_routes(bp)
    return bp


def _known_id(job_id: str) -> str:
    if not _ID.fullmatch(job_id):
        raise JobNotFound(job_id)
    return job_id


def _add_error_handlers(bp: Blueprint) -> None:
    """Every error as JSON ``{"error", "field"}`` with its status (module docstring)."""

    @bp.errorhandler(JobParamsError)
    def _bad_params(err: JobParamsError):
        return _error(400, str(err), err.field)

    @bp.errorhandler(JobNotFound)
    def _not_found(err: JobNotFound):
        return _error(404, str(err), "id")

    @bp.errorhandler(ResultNotReady)
    def _not_ready(err: ResultNotReady):
        return _error(409, str(err), None)

    @bp.errorhandler(QueueFull)
    def _queue_full(err: QueueFull):
        response, status = _error(429, str(err), None)
        response.headers["Retry-After"] = str(err.retry_after_s)
        return response, status

    @bp.errorhandler(BackendUnavailable)
    def _no_backend(err: BackendUnavailable):
        return _error(503, str(err), None)

    @bp.errorhandler(OperationalError)
    def _no_store(err: OperationalError):
        return _error(503, "the run store is unavailable: " + str(err.orig or err)[:300], None)


def _job_request() -> tuple[dict | None, tuple[Response, int] | None]:
    """The body of ``POST /jobs``, ``{"kind": ..., "params": {...}}``, or the error refusing it."""
    if request.content_length is not None and request.content_length > MAX_BODY_BYTES:
        return None, _error(413, f"the request body is over {MAX_BODY_BYTES:,} bytes", "body")
    data = request.stream.read(MAX_BODY_BYTES + 1)
    if len(data) > MAX_BODY_BYTES:
        return None, _error(413, f"the request body is over {MAX_BODY_BYTES:,} bytes", "body")
    try:
        body = json.loads(data, parse_constant=_reject_constant)
    except (ValueError, UnicodeDecodeError, RecursionError) as err:
        return None, _error(400, f"the body is not valid JSON: {err}", "body")
    if not isinstance(body, dict):
        return None, _error(400, "the body must be a JSON object {\"kind\": ..., \"params\": "
                            "{...}}", "body")
    for key in body:
        if key not in ("kind", "params"):
            return None, _error(400, f"unknown key {key!r}: allowed are kind, params", key)
    if "kind" not in body:
        return None, _error(400, "kind is required: one of " + ", ".join(kinds_module.names()),
                            "kind")
    params = body.get("params", {})
    if params is not None and not isinstance(params, dict):
        return None, _error(400, "params must be a JSON object", "params")
    return body, None


def _add_job_routes(bp: Blueprint, svc: Callable[[], JobService]) -> None:
    """``POST /jobs``, ``GET /jobs/<id>``, ``POST /jobs/<id>/cancel``."""

    @bp.post("/jobs")
    def submit_job():
        body, refused = _job_request()
        if refused is not None:
            svc().refused("bad_request")
            return refused
        # the user the app's access control (webauth) let in, "" when it is off
        job_id = svc().submit(body["kind"], body.get("params", {}),
                              submitter=str(g.get("awe_user", "") or ""))
        response = jsonify({"id": job_id, "status": "queued",
                            "status_url": f"{bp.url_prefix}/jobs/{job_id}"})
        response.headers["Location"] = f"{bp.url_prefix}/jobs/{job_id}"
        return response, 202

    @bp.get("/jobs/<job_id>")
    def job_status(job_id: str):
        return jsonify(svc().status(_known_id(job_id)))

    @bp.post("/jobs/<job_id>/cancel")
    def job_cancel(job_id: str):
        return jsonify(svc().cancel(_known_id(job_id))), 202


def _result_tables(service: JobService, job_id: str,
                   default_primary: bool) -> tuple[dict, list[str]]:
    """A finished run's status and the tables asked for (``?table=``; without it all, or with
    ``default_primary`` the kind's main one); 409 before the run has a result."""
    status = service.status(_known_id(job_id))
    if status["status"] not in ("succeeded", "cancelled"):
        raise ResultNotReady(service.store.get_run(job_id))
    names = service.store.table_names(job_id)
    wanted = request.args.get("table")
    if wanted is None:
        if not default_primary:
            return status, names
        primary = kinds_module.KINDS.get(status["kind"])
        wanted = primary.primary_table if primary and primary.primary_table in names \
            else (names[0] if names else "")
        if not wanted:
            return status, []
    if wanted not in names:
        raise JobParamsError("table", f"table={wanted!r} is not allowed: this run has "
                             + (", ".join(names) or "no tables"))
    return status, [wanted]


def _json_result(store, job_id: str, head: dict, names: list[str],
                 limit: int) -> Iterator[str]:
    """``result.json``, streamed: the head, then each table's rows (at most ``limit``)."""
    yield json.dumps(head)[:-1] + ', "tables": {'
    for n, name in enumerate(names):
        yield ("" if n == 0 else ", ") + json.dumps(name) + ": ["
        left, first = limit or None, True
        for frame in store.iter_table(job_id, name):
            if left is not None:
                frame = frame.iloc[:left]
                left -= len(frame)
            if len(frame):
                text = frame.to_json(orient="records", double_precision=15)
                yield ("" if first else ", ") + text[1:-1]
                first = False
            if left is not None and left <= 0:
                break
        yield "]"
    yield "}}"


def _csv_result(store, job_id: str, name: str | None) -> Iterator[str]:
    """``result.csv``, streamed: one table, its header once."""
    if name is None:
        return
    header = True
    for frame in store.iter_table(job_id, name):
        if len(frame.columns):
            yield frame.to_csv(index=False, header=header)
            header = False


def _add_result_routes(bp: Blueprint, svc: Callable[[], JobService]) -> None:
    """``GET /jobs/<id>/result.json`` and ``GET /jobs/<id>/result.csv``."""

    @bp.get("/jobs/<job_id>/result.json")
    def job_result_json(job_id: str):
        limit = _int_arg("limit", 0, 0, 10**9)
        status, names = _result_tables(svc(), job_id, default_primary=False)
        head = {k: status[k] for k in ("id", "kind", "status", "partial", "summary", "params",
                                       "seed", "code_version", "message", "finished_at")}
        return Response(stream_with_context(_json_result(svc().store, job_id, head, names,
                                                         limit)),
                        mimetype="application/json")

    @bp.get("/jobs/<job_id>/result.csv")
    def job_result_csv(job_id: str):
        status, names = _result_tables(svc(), job_id, default_primary=True)
        name = names[0] if names else None
        filename = f"{status['kind']}-{job_id}-{name or 'empty'}.csv"
        return Response(stream_with_context(_csv_result(svc().store, job_id, name)),
                        mimetype="text/csv",
                        headers={"Content-Disposition": f'attachment; filename="{filename}"'})


def _add_run_routes(bp: Blueprint, svc: Callable[[], JobService]) -> None:
    """``GET /runs``: the runs, newest first, compact."""

    @bp.get("/runs")
    def runs():
        kind = request.args.get("kind")
        status = request.args.get("status")
        if kind is not None and kind not in kinds_module.KINDS:
            raise JobParamsError("kind", f"kind={kind!r} is not allowed: must be one of "
                                 + ", ".join(kinds_module.names()))
        if status is not None and status not in STATES:
            raise JobParamsError("status", f"status={status!r} is not allowed: must be one of "
                                 + ", ".join(STATES))
        limit = _int_arg("limit", 50, 1, MAX_LIST_LIMIT)
        offset = _int_arg("offset", 0, 0, 10**9)
        service_ = svc()
        # compact: a list of 100 sweeps would otherwise carry every grid value of every axis
        return jsonify({"runs": [compact(r) for r in service_.list_runs(kind, status, limit,
                                                                         offset)],
                        "total": service_.store.count_runs(kind, status),
                        "limit": limit, "offset": offset})


def _add_answer_routes(bp: Blueprint) -> None:
    """The requests answered at once, no job: ``POST /solve`` and ``POST /power-curve``."""

    @bp.post("/solve")
    def solve_inverse():
        """The inverse sizing (``sizing.solve``) of a small grid, answered at once."""
        body, refused = _json_body()
        if refused is not None:
            return refused
        frame = solve_request(body)
        if request.args.get("format", "json") == "csv":
            return Response(frame.to_csv(index=False), mimetype="text/csv")
        if request.args.get("format", "json") != "json":
            return _error(400, "format is not allowed: json or csv", "format")
        return Response(json.dumps({"count": len(frame), "rows": json.loads(frame.to_json(
            orient="records", double_precision=15))}), mimetype="application/json")

    @bp.post("/power-curve")
    def power_curve():
        """One design's pumping-cycle power curve (``jobs.kinds.power``), answered at once."""
        from .kinds.power import power_curve_request

        body, refused = _json_body()
        if refused is not None:
            return refused
        return jsonify(power_curve_request(body))


def _add_description_routes(bp: Blueprint) -> None:
    """``GET /kinds`` and ``GET /openapi.json``: what the API takes."""

    @bp.get("/kinds")
    def list_kinds():
        return jsonify({"kinds": [{"name": k.name, "description": k.description,
                                   "unit": k.unit_name, "primary_table": k.primary_table,
                                   "params": k.params_schema}
                                  for k in (kinds_module.KINDS[n] for n in kinds_module.names())]})

    @bp.get("/openapi.json")
    def openapi():
        return jsonify(openapi_document(bp.url_prefix))


#: the most grid points ``POST /solve`` answers at once (larger grids: ``python -m sizing solve``)
MAX_SOLVE_POINTS = 40_000
_SOLVE_KEYS = ("for", "direction", "within", "ground_power_form")


def solve_request(body: object):
    """``sizing.solve`` for a JSON body: ``for`` (wing-loading | wingspan | rail-length),
    ``direction`` (max | min), the budgets (``max_ground_power`` ...), ``within`` ([lo, hi],
    optional), ``ground_power_form``, and the grid's inputs by the sweep job's names (a number,
    "START:STOP:STEP" or a list each). A bad value raises JobParamsError naming it."""
    import math

    from sizing.inputs import SizingInputError
    from sizing.solve import BUDGETS, FREE_INPUTS, SolveError, solve

    from .kinds.sweep import sizing_options, sweep_axis

    if not isinstance(body, dict):
        raise JobParamsError("body", 'the body must be a JSON object {"for": ..., "direction": '
                             "..., budgets and grid inputs}")
    options = sizing_options()
    for key in body:
        if key not in (*_SOLVE_KEYS, *BUDGETS, *options):
            raise JobParamsError(str(key), f"unknown key {key!r}: allowed are "
                                 + ", ".join((*_SOLVE_KEYS, *BUDGETS, *options)))
    free = body.get("for")
    if not isinstance(free, str) or free not in FREE_INPUTS:
        raise JobParamsError("for", f"for={free!r} is not allowed: one of "
                             + ", ".join(FREE_INPUTS))
    direction = body.get("direction", "max")
    if not isinstance(direction, str) or direction not in ("max", "min"):
        raise JobParamsError("direction", f"direction={direction!r} is not allowed: max or min")
    form = body.get("ground_power_form", "expanded")
    if not isinstance(form, str) or form not in ("expanded", "factored"):
        raise JobParamsError("ground_power_form", f"ground_power_form={form!r} is not "
                             "allowed: expanded or factored")
    budgets = {}
    for name in BUDGETS:
        value = body.get(name)
        if value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, int | float) or not (
                math.isfinite(value) and value > 0):
            raise JobParamsError(name, f"{name}={value!r} is not allowed: a finite number > 0")
        budgets[name] = float(value)
    within = body.get("within")
    if within is not None:
        if not (isinstance(within, list) and len(within) == 2 and all(
                isinstance(v, int | float) and not isinstance(v, bool) for v in within)):
            raise JobParamsError("within", "within is not allowed: [lo, hi], two numbers")
        within = (float(within[0]), float(within[1]))
    axes, n = {}, 1
    for param, field_name in options.items():
        if body.get(param) is not None:
            _normal, values = sweep_axis(param, field_name, body[param])
            n *= values.size
            if n > MAX_SOLVE_POINTS:
                raise JobParamsError(param, f"the grid is too large with {param}: at most "
                                     f"{MAX_SOLVE_POINTS:,} points here (python -m sizing "
                                     "solve takes millions)")
            axes[field_name] = values
    try:
        return solve(None, free, direction, budgets, within, form, **axes)
    except SolveError as err:
        field = {"grid": "for"}.get(err.name, err.name)
        param = {v: k for k, v in options.items()}.get(field, field)
        raise JobParamsError(param, str(err)) from None
    except SizingInputError as err:
        raise JobParamsError(str(err.name), str(err)) from None
    except ArithmeticError:
        raise JobParamsError("body", "the inputs overflow the sizing (a value far outside "
                             "any aircraft's range)") from None


def _reject_constant(name: str):
    raise ValueError(f"{name} is not a JSON number")


def _solve_schema() -> dict:
    from sizing.solve import BUDGETS, FREE_INPUTS

    from .kinds.sweep import sizing_options

    axis = {"oneOf": [{"type": "number"}, {"type": "string"},
                      {"type": "array", "items": {"type": "number"}, "minItems": 1}]}
    props = {"for": {"type": "string", "enum": list(FREE_INPUTS)},
             "direction": {"type": "string", "enum": ["max", "min"]},
             "within": {"type": "array", "items": {"type": "number"}, "minItems": 2,
                        "maxItems": 2},
             "ground_power_form": {"type": "string", "enum": ["expanded", "factored"]},
             **{name: {"type": "number", "exclusiveMinimum": 0,
                       "description": f"[{unit}] {symbol} at most this"}
                for name, (_c, symbol, unit) in BUDGETS.items()},
             **{param: axis for param in sizing_options()}}
    return {"type": "object", "required": ["for"], "additionalProperties": False,
            "properties": props}


def openapi_document(prefix: str = "/api") -> dict:
    """The OpenAPI 3.1 document of the job API, with the params schema of every kind."""
    return {
        "openapi": "3.1.0",
        "info": {"title": "awe-ltol jobs", "version": "1",
                 "description": "Background sizing sweeps, simulations and campaigns."},
        "paths": {**_job_paths(prefix), **_result_paths(prefix), **_runs_paths(prefix),
                  **_answer_paths(prefix), **_description_paths(prefix)},
        "components": {"schemas": _component_schemas()},
    }


def _err(description: str) -> dict:
    """An error response of the OpenAPI document (the Error schema)."""
    return {"description": description, "content": {"application/json": {
        "schema": {"$ref": "#/components/schemas/Error"}}}}


#: the path parameter of one job
_JOB_ID = {"name": "job_id", "in": "path", "required": True,
           "schema": {"type": "string"}, "description": "the id POST /jobs returned"}
#: the query parameter naming a run's table
_TABLE = {"name": "table", "in": "query", "required": False, "schema": {"type": "string"},
          "description": "one table of the run (default: all for JSON, the kind's main "
                         "table for CSV)"}
_OK_STATUS = {"description": "the job's status", "content": {"application/json": {
    "schema": {"$ref": "#/components/schemas/JobStatus"}}}}


def _component_schemas() -> dict:
    """``Error``, ``JobStatus`` and ``JobRequest`` (one per kind, with its params schema)."""
    nullable_str = {"type": ["string", "null"]}
    error = {"type": "object", "required": ["error", "field"], "properties": {
        "error": {"type": "string"}, "field": nullable_str}}
    status_schema = {"type": "object", "required": [
        "id", "kind", "status", "progress", "message", "params", "created_at", "partial"],
        "properties": {
            "id": {"type": "string", "pattern": "^[0-9a-f]{32}$"},
            "kind": {"type": "string"}, "status": {"type": "string", "enum": list(STATES)},
            "progress": {"type": "number", "minimum": 0, "maximum": 1},
            "message": {"type": "string"}, "units_done": {"type": "number"},
            "units_total": {"type": "integer"}, "unit": {"type": "string"},
            "params": {"type": "object"}, "seed": {"type": ["integer", "null"]},
            "code_version": {"type": "string"},
            "created_at": {"type": "string"}, "started_at": nullable_str,
            "finished_at": nullable_str, "updated_at": nullable_str, "error": nullable_str,
            "partial": {"type": "boolean"}, "cancel_requested": {"type": "boolean"},
            "summary": {"type": ["object", "null"]}, "backend": {"type": "string"}}}
    requests_ = []
    for name in kinds_module.names():
        kind = kinds_module.KINDS[name]
        requests_.append({"type": "object", "required": ["kind"], "additionalProperties": False,
                          "title": name, "description": kind.description, "properties": {
                              "kind": {"type": "string", "const": name},
                              "params": kind.params_schema or {"type": "object"}}})
    return {"Error": error, "JobStatus": status_schema, "JobRequest": {"oneOf": requests_}}


def _job_paths(prefix: str) -> dict:
    """``POST /jobs``, ``GET /jobs/{job_id}``, ``POST /jobs/{job_id}/cancel``."""
    return {
        f"{prefix}/jobs": {"post": {
            "operationId": "submitJob", "summary": "submit a job",
            "requestBody": {"required": True, "content": {"application/json": {
                "schema": {"$ref": "#/components/schemas/JobRequest"}}}},
            "responses": {
                "202": {"description": "queued", "headers": {"Location": {
                    "schema": {"type": "string"}}}, "content": {"application/json": {
                        "schema": {"type": "object", "required": ["id", "status"],
                                   "properties": {
                                       "id": {"type": "string"},
                                       "status": {"type": "string", "enum": ["queued"]},
                                       "status_url": {"type": "string"}}}}}},
                "400": _err("bad request: the field is named"),
                "413": _err("request body too large")}}},
        f"{prefix}/jobs/{{job_id}}": {"get": {
            "operationId": "getJob", "summary": "a job's status", "parameters": [_JOB_ID],
            "responses": {"200": _OK_STATUS, "404": _err("unknown id")}}},
        f"{prefix}/jobs/{{job_id}}/cancel": {"post": {
            "operationId": "cancelJob", "summary": "cancel a job (idempotent)",
            "parameters": [_JOB_ID],
            "responses": {"202": _OK_STATUS, "404": _err("unknown id")}}},
    }


def _result_paths(prefix: str) -> dict:
    """``GET /jobs/{job_id}/result.json`` and ``GET /jobs/{job_id}/result.csv``."""
    return {
        f"{prefix}/jobs/{{job_id}}/result.json": {"get": {
            "operationId": "getResultJson", "summary": "summary and tables as JSON",
            "parameters": [_JOB_ID, _TABLE, {
                "name": "limit", "in": "query", "required": False,
                "schema": {"type": "integer", "minimum": 0, "maximum": 10**9},
                "description": "at most this many rows per table (0: all)"}],
            "responses": {
                "200": {"description": "the result", "content": {"application/json": {
                    "schema": {"type": "object", "required": ["id", "summary", "tables"],
                               "properties": {"tables": {"type": "object"},
                                              "summary": {"type": ["object", "null"]}}}}}},
                "400": _err("unknown table or bad limit"), "404": _err("unknown id"),
                "409": _err("no result: queued, running or failed")}}},
        f"{prefix}/jobs/{{job_id}}/result.csv": {"get": {
            "operationId": "getResultCsv", "summary": "one table as CSV",
            "parameters": [_JOB_ID, _TABLE],
            "responses": {
                "200": {"description": "CSV", "content": {"text/csv": {
                    "schema": {"type": "string"}}}},
                "400": _err("unknown table"), "404": _err("unknown id"),
                "409": _err("no result: queued, running or failed")}}},
    }


def _runs_paths(prefix: str) -> dict:
    """``GET /runs``."""
    return {
        f"{prefix}/runs": {"get": {
            "operationId": "listRuns", "summary": "runs, newest first; in params and "
            "summary a list of over 8 items is {start, stop, step, n} (evenly spaced "
            "numbers) or {n, first, last}: the full values are on GET /jobs/{job_id}",
            "parameters": [
                {"name": "kind", "in": "query", "required": False,
                 "schema": {"type": "string", "enum": kinds_module.names()}},
                {"name": "status", "in": "query", "required": False,
                 "schema": {"type": "string", "enum": list(STATES)}},
                {"name": "limit", "in": "query", "required": False,
                 "schema": {"type": "integer", "minimum": 1, "maximum": MAX_LIST_LIMIT}},
                {"name": "offset", "in": "query", "required": False,
                 "schema": {"type": "integer", "minimum": 0, "maximum": 10**9}}],
            "responses": {
                "200": {"description": "runs", "content": {"application/json": {"schema": {
                    "type": "object", "required": ["runs", "total"], "properties": {
                        "runs": {"type": "array", "items": {
                            "$ref": "#/components/schemas/JobStatus"}},
                        "total": {"type": "integer"}, "limit": {"type": "integer"},
                        "offset": {"type": "integer"}}}}}},
                "400": _err("bad filter")}}},
    }


def _answer_paths(prefix: str) -> dict:
    """``POST /solve`` and ``POST /power-curve``, answered at once."""
    from .kinds.power import power_curve_schema

    return {
        f"{prefix}/solve": {"post": {
            "operationId": "solveInverse", "summary": "inverse sizing of a small grid: the "
            "largest or smallest wing loading, wingspan or rail length within budgets",
            "parameters": [{"name": "format", "in": "query", "required": False,
                            "schema": {"type": "string", "enum": ["json", "csv"]}}],
            "requestBody": {"required": True, "content": {"application/json": {
                "schema": _solve_schema()}}},
            "responses": {"200": {"description": "one row a grid point", "content": {
                "application/json": {"schema": {"type": "object",
                                                "required": ["count", "rows"]}},
                "text/csv": {"schema": {"type": "string"}}}},
                "400": _err("bad input"), "413": _err("body too large")}}},
        f"{prefix}/power-curve": {"post": {
            "operationId": "powerCurve", "summary": "one design's pumping-cycle power "
            "curve (quasi-steady model), its cut-in, rated and cut-out, and its year at a "
            "site",
            "requestBody": {"required": True, "content": {"application/json": {
                "schema": power_curve_schema()}}},
            "responses": {"200": {"description": "the curve", "content": {
                "application/json": {"schema": {"type": "object",
                                                "required": ["curve", "rated_power_W"]}}}},
                "400": _err("bad input"), "413": _err("body too large")}}},
    }


def _description_paths(prefix: str) -> dict:
    """``GET /kinds`` and ``GET /openapi.json``."""
    return {
        f"{prefix}/kinds": {"get": {
            "operationId": "listKinds", "summary": "job kinds and their parameters",
            "responses": {"200": {"description": "kinds", "content": {"application/json": {
                "schema": {"type": "object", "required": ["kinds"]}}}}}}},
        f"{prefix}/openapi.json": {"get": {
            "operationId": "openapi", "summary": "this document",
            "responses": {"200": {"description": "OpenAPI 3.1", "content": {
                "application/json": {"schema": {"type": "object"}}}}}}},
    }


#: the blueprint over the default service (mount it: ``app.server.register_blueprint(...)``)
blueprint = create_blueprint()
