"""Test-session set-up: a private cache directory for the compiled optimiser.

Every test (and every subprocess a test starts, which inherits the environment) uses one
temporary ``WBMP_CACHE_DIR`` for the session, so the suite never reads or writes the
user's cache; the optimiser is compiled into it once, by the first test that plans.
"""

from __future__ import annotations

import os
import shutil
import tempfile

_SESSION_CACHE = tempfile.mkdtemp(prefix="wbmp-test-cache-")
os.environ["WBMP_CACHE_DIR"] = _SESSION_CACHE


def pytest_unconfigure(config):
    shutil.rmtree(_SESSION_CACHE, ignore_errors=True)
