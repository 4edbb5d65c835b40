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


def refusal_against(executor, world, node, timeout: float = 30.0):
    """``node``'s refusal (a ParameterError) once it has read ``world``'s run_config, or
    None if it agreed; both nodes are destroyed after."""
    for n in (world, node):
        executor.add_node(n)
    try:
        spin_until(executor, lambda: node.refusal is not None or node.agreed, timeout)
        return node.refusal
    finally:
        world.destroy_node()
        node.destroy_node()
