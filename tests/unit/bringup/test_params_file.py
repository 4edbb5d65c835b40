"""The parameters run_pursuit.sh writes: nested timeouts that grow with the robots a
process serves, and the world told how the robots are grouped."""

from __future__ import annotations

import pytest

from pursuit_bringup.params_file import NESTED_TIMEOUTS, group_timeouts, node_parameters
from pursuit_bringup.run_config import RunConfig

pytestmark = pytest.mark.unit


def test_one_robot_a_process_keeps_the_nodes_defaults():
    assert group_timeouts(1) == {} and group_timeouts(10) == {}
    params = node_parameters(RunConfig(), timeouts=group_timeouts(1))
    assert "input_timeout" not in params["/pursuit/coordinator"]
    assert "action_timeout" not in params["/pursuit/world"]


@pytest.mark.parametrize("per_process", [20, 50, 200])
def test_grouped_robots_get_longer_waits_in_the_same_order(per_process):
    params = node_parameters(RunConfig(), timeouts=group_timeouts(per_process),
                             robots_per_process=per_process)
    coordinator = params["/pursuit/coordinator"]["input_timeout"]
    robot = params["/**/predator"]["input_timeout"]
    world = params["/pursuit/world"]["action_timeout"]
    assert coordinator < robot < world
    assert coordinator == NESTED_TIMEOUTS["coordinator"] * per_process / 10
    assert params["/pursuit/world"]["robots_per_process"] == per_process
