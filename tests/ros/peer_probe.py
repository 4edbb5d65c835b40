"""One DDS participant for the discovery tests: says its name on /hello every 0.3 s
and, after the given seconds, prints as JSON the names it heard (itself included).

    python tests/ros/peer_probe.py NAME SECONDS
"""

from __future__ import annotations

import json
import sys
import time

import rclpy
from std_msgs.msg import String


def main() -> None:
    name, seconds = sys.argv[1], float(sys.argv[2])
    rclpy.init()
    node = rclpy.create_node(f"probe_{name}")
    heard: set[str] = set()
    try:
        node.create_subscription(String, "/hello", lambda m: heard.add(m.data), 50)
        publisher = node.create_publisher(String, "/hello", 10)
        node.create_timer(0.3, lambda: publisher.publish(String(data=name)))
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.1)
        print(json.dumps({"name": name, "heard": sorted(heard)}), flush=True)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
