"""Helpers for the ROS tests: bounded spin loops (a test never waits forever)."""

from __future__ import annotations

import time
from collections.abc import Callable


def spin_until(executor, done: Callable[[], bool], timeout: float = 10.0) -> bool:
    """Spin ``executor`` until ``done()`` or ``timeout`` seconds; return ``done()``."""
    deadline = time.monotonic() + timeout
    while not done() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    return done()
