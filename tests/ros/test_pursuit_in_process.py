"""Every node of the graph in one process: the ROS run equals the headless run."""

from __future__ import annotations

import pytest
from graph_helpers import run_graph
from ros_helpers import spin_until

from pursuit_bringup.episode import run_headless
from pursuit_bringup.run_config import RunConfig
from pursuit_sim.summary import comparable

pytestmark = pytest.mark.ros


@pytest.mark.parametrize("seed", [1, 2])
def test_ros_run_equals_headless_run(ros_context, executor, seed):
    config = RunConfig().with_world(width=16, height=12, n_predators=6, n_evaders=3,
                                    max_ticks=200, seed=seed)
    ros = run_graph(ros_context, executor, config, timeout=120.0)
    headless = run_headless(config)
    assert ros["missed_actions"] == 0
    assert ros["dropped_messages"] == {} and ros["dropped_by_nodes"] == {}
    assert comparable(ros) == comparable(headless)


def test_paper_setting_captures_every_type_and_equals_headless(ros_context, executor):
    """The paper's map (36 x 25 torus), 10 robot nodes, the coordinator and the world in
    one process: one evader of each type I..IV is captured within the tick limit
    (seed 32 is one of the seeds where the four captures are of four types)."""
    config = RunConfig().with_world(seed=32)
    ros = run_graph(ros_context, executor, config, timeout=240.0)
    assert not ros["censored"]
    assert sorted(c["type"] for c in ros["captures"]) == [1, 2, 3, 4]
    assert all(c["assigned"] for c in ros["captures"])
    assert comparable(ros) == comparable(run_headless(config))


def test_a_robot_that_dies_goes_offline_and_the_others_go_on(ros_context, executor):
    """Robot 2 is destroyed mid-run: it alone misses ticks and goes offline; the
    coordinator and the other robots keep answering, so nobody else is marked offline."""
    config = RunConfig().with_world(width=16, height=12, n_predators=4, n_evaders=2,
                                    evader_types=(4, 4), max_ticks=40, seed=3)
    timeouts = {"world": {"action_timeout": 1.0}, "coordinator": {"input_timeout": 0.3},
                "predator": {"input_timeout": 0.6}}

    def kill_robot_2(world, robots):
        assert spin_until(executor, lambda: world.world.tick >= 5, timeout=60.0)
        executor.remove_node(robots[2])
        robots[2].destroy_node()
        return [robots[2]]

    summary = run_graph(ros_context, executor, config, 120.0, timeouts, kill_robot_2)
    assert summary["offline_predators"] == [2]
    assert summary["ticks"] >= 5 + 3  # it went on past the three missed ticks
