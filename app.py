"""The web app's entry point in a checkout; the app itself is :mod:`web.app`.

    python app.py                             # serves at $HOST:$PORT (default 127.0.0.1:8050)
    gunicorn -c gunicorn.conf.py app:server   # production: the Flask server, built on first access

Where the project is installed (``pip install .``), the same are ``python -m web`` and
``gunicorn -c gunicorn.conf.py web.app:server``.
"""

from __future__ import annotations

import web.app


def __getattr__(name: str):
    """``app.app`` and ``app.server`` (gunicorn's ``app:server``): :mod:`web.app`'s, built on
    first access."""
    if name in ("app", "server"):
        return getattr(web.app, name)
    raise AttributeError(f"module 'app' has no attribute {name!r}")


# the embedded backend's workers re-import this module (spawn): serve only when run
if __name__ == "__main__":
    web.app.main()
