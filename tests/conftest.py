"""Suite-wide settings: the job tests submit more jobs at once than a deployment's queue
limit allows (tests/jobs/test_limits.py tests the limit itself, with its own services)."""

import os

os.environ.setdefault("MAX_ACTIVE_JOBS", "0")
