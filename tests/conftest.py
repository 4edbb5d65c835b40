"""Suite-wide set-up: every DDS participant of this run lives in its own domain.

The domain id is reserved for the whole session with ros-jazzy-domain-coordinator (it
holds a socket per id, so parallel runs on one machine never share a domain), and
discovery stays on localhost. Set before any rclpy context exists, and inherited by the
processes the multi-process tests start.
"""

from __future__ import annotations

import os

import pytest


@pytest.fixture(scope="session", autouse=True)
def isolated_ros_domain():
    from domain_coordinator import domain_id

    with domain_id() as did:
        os.environ["ROS_DOMAIN_ID"] = str(did)
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        os.environ.pop("ROS_STATIC_PEERS", None)
        yield did
