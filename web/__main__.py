"""``python -m web``: serves the app at $HOST:$PORT (default 127.0.0.1:8050), as ``python app.py``
does in a checkout."""

from web.app import main

if __name__ == "__main__":
    main()
