#!/usr/bin/env python3
"""Which Fast DDS transports does a node of this environment really use?

Why: a profile that leaves shared memory on looks fine (topics are discovered) and
delivers nothing between containers that do not share /dev/shm. Creating one node and
one publisher, this prints the Fast DDS shared-memory segments the process then maps
(none: UDP only), the UDP sockets it holds, and the profile file in force, and exits 1
if segments are mapped. With --json it prints those counts as one JSON line and exits 0
(tests/ros/test_fastdds_profiles.py compares profiles that way).

    python3 docker/transport_probe.py          (after `. env.sh`, or in the image:
    docker compose -f docker/compose.yaml run --rm world python3 /ws/docker/transport_probe.py)
"""

from __future__ import annotations

import json
import os
import sys
import time


def shared_memory_segments(maps_text: str) -> list[str]:
    """The Fast DDS segments (/dev/shm/fastrtps_*) among a /proc/<pid>/maps listing."""
    paths = {line.split()[-1] for line in maps_text.splitlines() if "/dev/shm/fastrtps" in line}
    return sorted(paths)


def udp_socket_count(fd_targets: list[str], udp_tables: list[str]) -> int:
    """How many of a process's file descriptors (their readlink targets) are UDP sockets,
    given the text of /proc/net/udp and /proc/net/udp6."""
    inodes = {t[len("socket:["):-1] for t in fd_targets if t.startswith("socket:[")}
    rows = [line.split() for table in udp_tables for line in table.splitlines()[1:]]
    return sum(1 for row in rows if len(row) > 9 and row[9] in inodes)


def _own_udp_sockets() -> int:
    targets = []
    for fd in os.listdir("/proc/self/fd"):
        try:
            targets.append(os.readlink(f"/proc/self/fd/{fd}"))
        except OSError:  # closed meanwhile (the listing's own descriptor)
            continue
    tables = []
    for name in ("/proc/net/udp", "/proc/net/udp6"):
        try:
            with open(name, encoding="utf-8") as table:
                tables.append(table.read())
        except OSError:  # no IPv6 in this kernel
            continue
    return udp_socket_count(targets, tables)


def main() -> int:
    import rclpy
    from std_msgs.msg import String

    rclpy.init()
    try:
        node = rclpy.create_node("transport_probe")
        node.create_publisher(String, "transport_probe", 10)
        time.sleep(0.5)  # transports open with the participant; give them a moment
        with open("/proc/self/maps", encoding="utf-8") as maps:
            segments = shared_memory_segments(maps.read())
        sockets = _own_udp_sockets()
        node.destroy_node()
    finally:
        rclpy.shutdown()
    # Fast DDS 2.14 (Jazzy) reads FASTRTPS_..., Fast DDS 3 FASTDDS_...
    profile = (os.environ.get("FASTRTPS_DEFAULT_PROFILES_FILE")
               or os.environ.get("FASTDDS_DEFAULT_PROFILES_FILE") or "(none)")
    discovery = os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE", "(unset)")
    if "--json" in sys.argv[1:]:
        print(json.dumps({"profile": profile, "discovery_range": discovery,
                          "shared_memory_segments": len(segments), "udp_sockets": sockets}))
        return 0
    print(f"profile {profile}, discovery range {discovery}: "
          f"{len(segments)} shared-memory segments mapped"
          + ("" if not segments else " (" + ", ".join(segments) + ")")
          + f", {sockets} UDP sockets")
    return 1 if segments else 0


if __name__ == "__main__":
    sys.exit(main())
