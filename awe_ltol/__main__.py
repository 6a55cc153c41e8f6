"""``python -m awe_ltol``: the ``awe-ltol`` command (:mod:`awe_ltol.cli`)."""

import sys

from awe_ltol.cli import main

# the embedded job backend's workers re-import the main module (spawn): run only when run
if __name__ == "__main__":
    sys.exit(main())
