"""One DDS participant for the discovery tests: says its name on /hello every 0.3 s
and, once the file STOP exists (at most 300 s), prints as JSON the names it heard
(itself included). It prints "ready" once its participant exists, so a test can start
the next probe after it (the participant index is the lowest free one at creation).

    python tests/ros/peer_probe.py NAME STOP
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import rclpy
from std_msgs.msg import String

LONGEST = 300.0  # seconds: a test that never writes STOP does not leave it running


def main() -> None:
    name, stop = sys.argv[1], Path(sys.argv[2])
    rclpy.init()
    node = rclpy.create_node(f"probe_{name}")
    print("ready", flush=True)
    heard: set[str] = set()
    try:
        node.create_subscription(String, "/hello", lambda m: heard.add(m.data), 50)
        publisher = node.create_publisher(String, "/hello", 10)
        node.create_timer(0.3, lambda: publisher.publish(String(data=name)))
        end = time.monotonic() + LONGEST
        while not stop.exists() and time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.1)
        print(json.dumps({"name": name, "heard": sorted(heard)}), flush=True)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
