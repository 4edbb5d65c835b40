"""rclpy fixtures after rclpy's own tests: a domain, a context and an executor per test."""

from __future__ import annotations

import pytest
import rclpy
from domain_coordinator import domain_id
from domain_coordinator.impl import default_selector
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

# One selector for the session: domain_id() alone starts from the lowest free id each
# time, so every test would get the id the test before it just released.
_NEXT_DOMAINS = default_selector()


@pytest.fixture(autouse=True)
def own_ros_domain(monkeypatch):
    """A domain of its own for every ROS test (the session's is only the default): a
    process a failed test left behind cannot reach the next test's nodes."""
    with domain_id(_NEXT_DOMAINS) as did:
        monkeypatch.setenv("ROS_DOMAIN_ID", str(did))
        yield did


@pytest.fixture
def ros_context():
    context = Context()
    rclpy.init(context=context)
    try:
        yield context
    finally:
        context.try_shutdown()


@pytest.fixture
def executor(ros_context):
    executor = SingleThreadedExecutor(context=ros_context)
    try:
        yield executor
    finally:
        executor.shutdown()
