# syntax=docker/dockerfile:1
# One image for the web app (gunicorn) and the Celery workers; docker-compose.yml runs both.
#   docker build --build-arg CODE_VERSION="$(git describe --always --dirty)" -t awe-ltol .
# No secret is baked in: the store and broker URLs (with their passwords) come from the
# environment at run time (README, "Deploy").
# the Python the test suite runs on (3.11), so the image runs what was tested
FROM python:3.11-slim-bookworm

# recorded with every run (jobs.store.code_version): the image has no git checkout
ARG CODE_VERSION=unknown

# NUMBA_CACHE_DIR: the compiled kernels, warmed below and read at run time (owned by the app
# user); NUMBA_CPU_NAME=generic: the cache does not depend on the build machine's CPU, so an
# image built on one machine runs on another without compiling again.
ENV PYTHONUNBUFFERED=1 \
    PYTHONDONTWRITEBYTECODE=1 \
    PYTHONPATH=/app \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    PIP_ROOT_USER_ACTION=ignore \
    NUMBA_CACHE_DIR=/var/cache/awe/numba \
    NUMBA_CPU_NAME=generic \
    AWE_DATA_DIR=/var/lib/awe \
    AWE_CODE_VERSION=${CODE_VERSION} \
    HOST=0.0.0.0 \
    PORT=8050 \
    JOBS_BACKEND=celery

WORKDIR /app

RUN groupadd --system --gid 10001 awe \
    && useradd --system --uid 10001 --gid awe --home-dir /nonexistent --no-create-home \
       --shell /usr/sbin/nologin awe \
    && mkdir -p /var/cache/awe/numba /var/lib/awe \
    && chown awe:awe /var/cache/awe/numba /var/lib/awe

# the dependencies, read from the project's own metadata (pyproject.toml [project]
# dependencies, no test extras); this layer is rebuilt only when pyproject.toml changes
COPY pyproject.toml ./
RUN python -c "import subprocess, sys, tomllib; \
deps = tomllib.load(open('pyproject.toml', 'rb'))['project']['dependencies']; \
subprocess.check_call([sys.executable, '-m', 'pip', 'install', '--no-cache-dir', *deps])"

# the sources stay owned by root: the app user can read them, not change them; their bytecode
# is compiled here, since the app user cannot write it at run time
COPY . .
RUN python -m compileall -q app.py gunicorn.conf.py \
    awe_ltol figures jobs pages power simulation sizing studies vocabulary web

USER 10001:10001
# compile every kernel now, then check that a fresh process loads them all from the cache
RUN python -m jobs.warm && python -m jobs.warm --check

EXPOSE 8050
# the web app's health (store and broker); the worker service replaces it (docker-compose.yml)
HEALTHCHECK --interval=30s --timeout=6s --start-period=30s --retries=3 \
    CMD ["python", "-m", "jobs.healthcheck"]
CMD ["gunicorn", "--config", "gunicorn.conf.py", "app:server"]
