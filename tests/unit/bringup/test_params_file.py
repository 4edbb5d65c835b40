"""The parameters run_pursuit.sh writes: nested timeouts that grow with the robots a
process serves, and the world told how the robots are grouped."""

from __future__ import annotations

import pytest

from pursuit_bringup.params_file import (
    NESTED_TIMEOUTS,
    STARTUP_TIMEOUT,
    group_timeouts,
    node_parameters,
    startup_timeout,
)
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


def test_the_world_waits_longer_for_the_discovery_of_large_graphs():
    assert startup_timeout(4) == startup_timeout(24) == STARTUP_TIMEOUT
    assert startup_timeout(62) == 62 * 2.5 > STARTUP_TIMEOUT
    world = node_parameters(RunConfig(), timeouts={"startup": 155.0})["/pursuit/world"]
    assert world["startup_timeout"] == 155.0
    assert "startup_timeout" not in node_parameters(RunConfig())["/pursuit/world"]
