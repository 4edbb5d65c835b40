"""One DDS participant for the discovery tests: says its name on /hello every 0.3 s
and, at the given deadline (seconds since the epoch, as time.time() gives: one deadline
for every probe of a test), prints as JSON the names it heard (itself included).

    python tests/ros/peer_probe.py NAME DEADLINE
"""

from __future__ import annotations

import json
import sys
import time

import rclpy
from std_msgs.msg import String


def main() -> None:
    name, deadline = sys.argv[1], float(sys.argv[2])
    rclpy.init()
    node = rclpy.create_node(f"probe_{name}")
    heard: set[str] = set()
    try:
        node.create_subscription(String, "/hello", lambda m: heard.add(m.data), 50)
        publisher = node.create_publisher(String, "/hello", 10)
        node.create_timer(0.3, lambda: publisher.publish(String(data=name)))
        while time.time() < deadline:
            rclpy.spin_once(node, timeout_sec=0.1)
        print(json.dumps({"name": name, "heard": sorted(heard)}), flush=True)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
