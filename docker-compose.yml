# docker compose up -d --build            the web app on :8050, one Celery worker, Redis, PostgreSQL
#                                          (the migrate one-off upgrades the run store first)
# docker compose up -d --scale worker=4    four workers (each runs WORKER_CONCURRENCY processes)
# Configuration: only environment variables, from .env beside this file (copy .env.example).
# Redis and PostgreSQL are reachable only inside the compose network; runs live in the
# "pgdata" volume, queued chunks in "redisdata". README, "Deploy", has the details.
name: awe-ltol

# what the web app and the workers must agree on (jobs/celery_app.py, jobs/store.py)
x-app-env: &app-env
  JOBS_BACKEND: celery
  REDIS_URL: redis://:${REDIS_PASSWORD:?set REDIS_PASSWORD in .env}@redis:6379/0
  DATABASE_URL: postgresql://${POSTGRES_USER:-awe}:${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD in .env}@postgres:5432/${POSTGRES_DB:-awe}
  JOBS_VISIBILITY_TIMEOUT: ${JOBS_VISIBILITY_TIMEOUT:-120}
  JOBS_STALE_AFTER: ${JOBS_STALE_AFTER:-600}
  LOG_LEVEL: ${LOG_LEVEL:-info}
  LOG_FORMAT: ${LOG_FORMAT:-kv}
  # web and workers refuse a store not at their release's schema; the migrate service upgrades it
  AWE_DB_MIGRATE: check

x-app: &app
  build:
    context: .
    args:
      CODE_VERSION: ${CODE_VERSION:-unknown}
  image: ${AWE_IMAGE:-awe-ltol:local}
  restart: unless-stopped
  init: true
  security_opt:
    - no-new-privileges:true
  cap_drop:
    - ALL
  depends_on:
    redis:
      condition: service_healthy
      restart: true
    postgres:
      condition: service_healthy
      restart: true

# web and workers start once the run store is at their release's schema
x-migrated: &migrated
  redis:
    condition: service_healthy
    restart: true
  postgres:
    condition: service_healthy
    restart: true
  migrate:
    condition: service_completed_successfully

services:
  # a one-off: the run store's migrations (python -m jobs store upgrade), then it exits
  migrate:
    <<: *app
    command: ["python", "-m", "jobs", "store", "upgrade"]
    environment:
      <<: *app-env
    depends_on:
      postgres:
        condition: service_healthy
    # a failed migration stops the deployment here (docker compose logs migrate), it is not
    # retried: the store is left as it was (one transaction)
    restart: "no"
    healthcheck:
      disable: true

  web:
    <<: *app
    depends_on: *migrated
    command: ["gunicorn", "--config", "gunicorn.conf.py", "app:server"]
    environment:
      <<: *app-env
      HOST: 0.0.0.0
      PORT: "8050"
      # gunicorn.conf.py's defaults (and their reason); gunicorn itself reads
      # WEB_CONCURRENCY and stops on an empty one, so compose falls back to the same numbers
      WEB_CONCURRENCY: ${WEB_CONCURRENCY:-2}
      WEB_THREADS: ${WEB_THREADS:-4}
      # published beyond loopback only with a login: gunicorn.conf.py refuses to start
      # otherwise (README, "Deploy": making the users file)
      WEB_BIND: ${WEB_BIND:-127.0.0.1}
      AUTH_USERS_FILE: ${AUTH_USERS_FILE:-}
      API_TOKENS_FILE: ${API_TOKENS_FILE:-}
      # empty: the web app's defaults (jobs/api.py, CELERY_MAX_ACTIVE_JOBS; no per-user limit)
      MAX_ACTIVE_JOBS: "${MAX_ACTIVE_JOBS:-}"
      MAX_ACTIVE_JOBS_PER_USER: "${MAX_ACTIVE_JOBS_PER_USER:-}"
    # the users and tokens files, read-only (AUTH_USERS_FILE=/run/awe-auth/users in .env)
    volumes:
      - ${AUTH_DIR:-./auth}:/run/awe-auth:ro
    # on the host's loopback unless WEB_BIND says otherwise; TLS belongs to a reverse proxy
    ports:
      - "${WEB_BIND:-127.0.0.1}:${WEB_PORT:-8050}:8050"
    healthcheck:
      test: ["CMD", "python", "-m", "jobs.healthcheck"]
      interval: 30s
      timeout: 6s
      retries: 3
      start_period: 30s

  worker:
    <<: *app
    depends_on: *migrated
    command: ["celery", "-A", "jobs.celery_app", "--quiet", "worker", "--pool=prefork"]
    environment:
      <<: *app-env
      WORKER_CONCURRENCY: ${WORKER_CONCURRENCY:-1}
    # a stopped worker finishes the chunk it runs (Celery's warm shutdown on SIGTERM)
    stop_grace_period: 120s
    healthcheck:
      test: ["CMD-SHELL", "celery -A jobs.celery_app inspect ping --destination celery@$$HOSTNAME --timeout 5 >/dev/null"]
      interval: 30s
      timeout: 15s
      retries: 3
      start_period: 30s

  redis:
    image: redis:7.4-alpine
    restart: unless-stopped
    command: ["sh", "-c", "exec redis-server --appendonly yes --requirepass \"$$REDISCLI_AUTH\""]
    environment:
      # redis-cli (the healthcheck) reads the password from REDISCLI_AUTH
      REDISCLI_AUTH: ${REDIS_PASSWORD:?set REDIS_PASSWORD in .env}
    volumes:
      - redisdata:/data
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 10s
      timeout: 3s
      retries: 5
      start_period: 5s

  postgres:
    image: postgres:16-alpine
    restart: unless-stopped
    environment:
      POSTGRES_USER: ${POSTGRES_USER:-awe}
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD in .env}
      POSTGRES_DB: ${POSTGRES_DB:-awe}
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U \"$$POSTGRES_USER\" -d \"$$POSTGRES_DB\""]
      interval: 10s
      timeout: 5s
      retries: 5
      start_period: 10s

volumes:
  pgdata:
  redisdata:
