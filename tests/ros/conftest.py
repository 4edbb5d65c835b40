"""rclpy fixtures after rclpy's own tests: a domain, a context and an executor per test."""

from __future__ import annotations

import pytest
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor


@pytest.fixture(autouse=True)
def own_ros_domain(monkeypatch):
    """A domain of its own for every ROS test (the session's is only the default): a
    process a failed test left behind cannot reach the next test's nodes."""
    from domain_coordinator import domain_id

    with domain_id() as did:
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
