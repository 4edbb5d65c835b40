"""The stack's Fast DDS profiles open the transports Fast DDS would open by itself.

Why: under ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST rmw_fastrtps adds its own shared
memory and UDP transports to any a profile names; a participant profile in
config/fastdds.xml once opened a second set in every process (4 shared-memory segments
and 6 UDP sockets for one node, 3 and 5 without). Each range's profile, the one the
scripts pick (scripts/lib/fastdds_profile.sh), must leave the transports as they are without it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from pursuit_bringup.dds_profiles import PROFILE_VARIABLES

pytestmark = pytest.mark.ros

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "src" / "pursuit_bringup" / "config"
PROBE = ROOT / "docker" / "transport_probe.py"


def transports(discovery_range: str, profile: Path | None) -> tuple[int, int]:
    """(shared-memory segments, UDP sockets) of a one-node process."""
    env = {k: v for k, v in os.environ.items()
           if k not in PROFILE_VARIABLES and k != "FASTDDS_BUILTIN_TRANSPORTS"}
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = discovery_range
    if profile is not None:
        env.update({variable: str(profile) for variable in PROFILE_VARIABLES})
    result = subprocess.run([sys.executable, str(PROBE), "--json"], env=env,
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    counts = json.loads(result.stdout.strip().splitlines()[-1])
    return counts["shared_memory_segments"], counts["udp_sockets"]


@pytest.mark.parametrize("discovery_range, profile", [("LOCALHOST", "fastdds.xml"),
                                                      ("SUBNET", "fastdds_subnet.xml"),
                                                      ("OFF", "fastdds_subnet.xml")])
def test_the_ranges_profile_opens_fast_dds_own_transports(discovery_range, profile):
    without = transports(discovery_range, None)
    with_profile = transports(discovery_range, CONFIG / profile)
    print(f"\nFIGURE transports under {discovery_range}: (segments, UDP sockets) "
          f"{without} without a profile, {with_profile} with {profile}")
    assert without[0] > 0, "no shared memory at all? the comparison would prove nothing"
    assert with_profile == without


def test_the_containers_profile_opens_no_shared_memory_under_subnet():
    """docker/fastdds_udp.xml: containers without a common /dev/shm must not try it."""
    segments, sockets = transports("SUBNET", ROOT / "docker" / "fastdds_udp.xml")
    print(f"\nFIGURE docker/fastdds_udp.xml under SUBNET: {segments} segments, {sockets} UDP "
          "sockets")
    assert segments == 0 and sockets > 0
