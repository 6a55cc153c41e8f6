"""``python -m jobs.healthcheck [URL]``: exit 0 when the web app's ``/healthz`` answers 200.

The image's ``HEALTHCHECK`` (the default URL is ``http://127.0.0.1:$PORT/healthz``, PORT
default 8050). Prints the JSON answer (or the error) on one line; exit 1 when the store or the
broker is down (503), the server does not answer, or it takes over 4 s.
"""

from __future__ import annotations

import os
import sys
import urllib.error
import urllib.request


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    url = args[0] if args else f"http://127.0.0.1:{os.environ.get('PORT', '8050')}/healthz"
    try:
        with urllib.request.urlopen(url, timeout=4) as response:
            print(response.read().decode("utf-8", "replace").strip())
            return 0 if response.status == 200 else 1
    except urllib.error.HTTPError as err:
        print(f"{err.code}: {err.read().decode('utf-8', 'replace').strip()}")
    except (OSError, ValueError) as err:
        print(f"{url}: {type(err).__name__}: {err}")
    return 1


if __name__ == "__main__":
    sys.exit(main())
