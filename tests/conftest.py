"""Suite-wide set-up: every DDS participant of this run lives in its own domain, the
property tests draw the same examples every run, and every test carries a marker.

The domain id is reserved for the whole session with ros-jazzy-domain-coordinator (it
holds a socket per id, so parallel runs on one machine never share a domain), and
discovery stays on localhost, with the stack's Fast DDS profile for it. Set before any
rclpy context exists, and inherited by the processes the multi-process tests start.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import settings

from pursuit_bringup.dds_profiles import profile_changes

CONFIG = Path(__file__).resolve().parents[1] / "src" / "pursuit_bringup" / "config"

# Property tests: the same examples every run (a failure reproduces), no per-example
# deadline (a timed check is a benchmark's job; this machine's load varies).
settings.register_profile("pursuit", derandomize=True, database=None, deadline=None)
settings.load_profile("pursuit")
SUITE_MARKERS = ("unit", "ros", "faults", "slow")


def pytest_collection_modifyitems(config, items):
    """A test without one of SUITE_MARKERS would run in neither `-m unit` nor
    `-m "ros or faults"`: refuse it at collection."""
    unmarked = [item.nodeid for item in items
                if not any(item.get_closest_marker(m) for m in SUITE_MARKERS)]
    if unmarked:
        raise pytest.UsageError(f"tests without a marker ({', '.join(SUITE_MARKERS)}): "
                                f"{', '.join(unmarked[:5])}")


@pytest.fixture(scope="session", autouse=True)
def isolated_ros_domain():
    from domain_coordinator import domain_id

    with domain_id() as did:
        os.environ["ROS_DOMAIN_ID"] = str(did)
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        os.environ.pop("ROS_STATIC_PEERS", None)
        os.environ.pop("FASTDDS_BUILTIN_TRANSPORTS", None)
        # The stack's profile for LOCALHOST, if the shell had picked the SUBNET one.
        os.environ.update(profile_changes(CONFIG, os.environ))
        yield did
