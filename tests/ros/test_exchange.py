"""Two nodes on one executor exchange a pursuit_msgs message in-process."""

from __future__ import annotations

import pytest
from pursuit_msgs.msg import Cell, PredatorAction
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from ros_helpers import spin_until

pytestmark = pytest.mark.ros


def test_action_crosses_between_two_nodes(ros_context, executor):
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    talker = Node("talker", context=ros_context, namespace="/predator_0")
    listener = Node("listener", context=ros_context)
    received = []
    publisher = talker.create_publisher(PredatorAction, "/pursuit/action", qos)
    listener.create_subscription(PredatorAction, "/pursuit/action", received.append, qos)
    executor.add_node(talker)
    executor.add_node(listener)
    try:
        assert spin_until(executor, lambda: publisher.get_subscription_count() > 0, 10.0)
        sent = PredatorAction(tick=4, predator_id=0, action=PredatorAction.NORTH,
                              has_target=True, target=Cell(x=1, y=2), team_evader_id=1)
        publisher.publish(sent)
        assert spin_until(executor, lambda: len(received) > 0, 10.0)
        assert received[0] == sent
    finally:
        talker.destroy_node()
        listener.destroy_node()
