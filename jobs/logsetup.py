"""Structured log lines on stdout for the web app (gunicorn) and the Celery workers.

One line a record, ``key=value`` pairs (``LOG_FORMAT=kv``, the default) or one JSON object
(``LOG_FORMAT=json``), so that ``grep event=chunk_finished`` or ``jq`` finds what happened::

    ts=2026-12-12T18:40:01.123Z level=info logger=jobs.worker event=chunk_finished \
        run=3f2a... chunk=4 stored=true state=done units=5 seconds=1.84

(one line; broken here for the page.)
The fields of an event are given with :func:`event` (``event(log, "job_submitted", run=...,
kind=...)``); any other record (Celery's, gunicorn's, a library's) is written with its message
as ``msg="..."``. ``LOG_LEVEL`` (default ``info``) sets the level.
"""

from __future__ import annotations

import json
import logging
import os
import re
import sys
from datetime import UTC, datetime
from typing import Any

__all__ = ["configure", "event", "KeyValueFormatter", "JsonFormatter", "dict_config",
           "formatter_from_env"]

#: attributes every LogRecord has; anything else on a record is an extra field
_STANDARD = set(vars(logging.LogRecord("", 0, "", 0, "", None, None))) | {"message", "asctime"}
_BARE = re.compile(r"^[^\s\"=]+$")
#: a message that is already key=value pairs (gunicorn's access log line) is written as it is
_KV_MESSAGE = re.compile(r"^[A-Za-z_][\w.]*=\S*( [A-Za-z_][\w.]*=\S*)*$")


def _ts(record: logging.LogRecord) -> str:
    t = datetime.fromtimestamp(record.created, UTC)
    return t.strftime("%Y-%m-%dT%H:%M:%S.") + f"{t.microsecond // 1000:03d}Z"


def _fields(record: logging.LogRecord) -> dict[str, Any]:
    return {k: v for k, v in vars(record).items() if k not in _STANDARD and not k.startswith("_")}


def _kv_value(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}"
    text = str(value)
    return text if _BARE.match(text) else json.dumps(text)


class KeyValueFormatter(logging.Formatter):
    """``ts=... level=... logger=... [event=...] [fields...] [msg="..."]`` on one line."""

    def format(self, record: logging.LogRecord) -> str:
        parts = [f"ts={_ts(record)}", f"level={record.levelname.lower()}",
                 f"logger={record.name}"]
        fields = _fields(record)
        name = fields.pop("event", None)
        if name is not None:
            parts.append(f"event={_kv_value(name)}")
        parts += [f"{k}={_kv_value(v)}" for k, v in fields.items()]
        message = record.getMessage()
        if name is None or message != name:
            parts.append(message if _KV_MESSAGE.match(message) else f"msg={_kv_value(message)}")
        if record.exc_info:
            parts.append(f"exc={_kv_value(self.formatException(record.exc_info))}")
        return " ".join(parts)


class JsonFormatter(logging.Formatter):
    """One JSON object a line: ``ts``, ``level``, ``logger``, ``event``, the fields, ``msg``."""

    def format(self, record: logging.LogRecord) -> str:
        out: dict[str, Any] = {"ts": _ts(record), "level": record.levelname.lower(),
                               "logger": record.name}
        fields = _fields(record)
        if "event" in fields:
            out["event"] = fields.pop("event")
        out.update(fields)
        out["msg"] = record.getMessage()
        if record.exc_info:
            out["exc"] = self.formatException(record.exc_info)
        return json.dumps(out, default=str)


def formatter_from_env() -> logging.Formatter:
    """The formatter ``LOG_FORMAT`` names: ``kv`` (default) or ``json``."""
    name = (os.environ.get("LOG_FORMAT") or "kv").strip().lower()
    if name == "json":
        return JsonFormatter()
    if name == "kv":
        return KeyValueFormatter()
    raise ValueError(f"LOG_FORMAT={name!r} is not allowed: must be kv or json")


def _level(level: str | int | None) -> int:
    if isinstance(level, int):
        return level
    name = (level or os.environ.get("LOG_LEVEL") or "info").strip().upper()
    value = logging.getLevelName(name)
    if not isinstance(value, int):
        raise ValueError(f"LOG_LEVEL={name.lower()!r} is not allowed: must be debug, info, "
                         "warning or error")
    return value


def configure(level: str | int | None = None, stream=None) -> logging.Handler:
    """Send every log record to ``stream`` (stdout) as structured lines; idempotent."""
    root = logging.getLogger()
    for handler in list(root.handlers):
        if getattr(handler, "_awe_structured", False):
            root.removeHandler(handler)
    handler = logging.StreamHandler(stream or sys.stdout)
    handler.setFormatter(formatter_from_env())
    handler._awe_structured = True  # type: ignore[attr-defined]
    root.addHandler(handler)
    root.setLevel(_level(level))
    return handler


def dict_config(level: str | None = None) -> dict:
    """A :func:`logging.config.dictConfig` dict doing what :func:`configure` does, with
    gunicorn's loggers sent to the root handler (gunicorn's ``logconfig_dict``)."""
    name = (os.environ.get("LOG_FORMAT") or "kv").strip().lower()
    formatter_from_env()  # validates LOG_FORMAT
    cls = "jobs.logsetup.JsonFormatter" if name == "json" else "jobs.logsetup.KeyValueFormatter"
    lvl = logging.getLevelName(_level(level))
    return {
        "version": 1, "disable_existing_loggers": False,
        "formatters": {"structured": {"()": cls}},
        "handlers": {"stdout": {"class": "logging.StreamHandler", "formatter": "structured",
                                "stream": "ext://sys.stdout"}},
        "root": {"level": lvl, "handlers": ["stdout"]},
        "loggers": {"gunicorn.error": {"level": lvl, "handlers": [], "propagate": True},
                    "gunicorn.access": {"level": "INFO", "handlers": [], "propagate": True}},
    }


def event(logger: logging.Logger, name: str, level: int = logging.INFO, **fields: Any) -> None:
    """Log the event ``name`` with its fields (``event=name key=value ...``)."""
    if logger.isEnabledFor(level):
        logger.log(level, name, extra={"event": name, **fields})
