"""Background jobs: the job API, the persistent run store, embedded and Celery backends, HTTP.

See :mod:`jobs.api` (submit / status / cancel / result / list_runs), :mod:`jobs.kinds` (what
each job kind accepts and runs), :mod:`jobs.store` (the run store), :mod:`jobs.backends`,
:mod:`jobs.celery_app` and :mod:`jobs.http` (the Flask blueprint).
"""

from .api import (
    JobNotFound,
    JobService,
    QueueFull,
    ResultNotReady,
    RunResult,
    cancel,
    default_service,
    list_runs,
    result,
    set_default_service,
    status,
    submit,
)
from .kinds import JobFailed, JobParamsError

__all__ = [
    "JobService", "JobNotFound", "JobParamsError", "JobFailed", "QueueFull", "ResultNotReady",
    "RunResult",
    "submit", "status", "cancel", "result", "list_runs", "default_service",
    "set_default_service",
]
