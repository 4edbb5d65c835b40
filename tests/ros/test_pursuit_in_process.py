"""Every node of the graph in one process: the ROS run equals the headless run."""

from __future__ import annotations

import pytest
from graph_helpers import build_graph
from ros_helpers import spin_until

from pursuit_bringup.episode import run_headless
from pursuit_bringup.run_config import RunConfig
from pursuit_sim.summary import comparable

pytestmark = pytest.mark.ros


@pytest.mark.parametrize("seed", [1, 2])
def test_ros_run_equals_headless_run(ros_context, executor, seed):
    config = RunConfig().with_world(width=16, height=12, n_predators=6, n_evaders=3,
                                    max_ticks=200, seed=seed)
    world, coordinator, robots = build_graph(ros_context, config)
    nodes = [world, coordinator, *robots]
    for node in nodes:
        executor.add_node(node)
    try:
        assert spin_until(executor, lambda: world.finished, timeout=120.0)
        ros = world.summary()
    finally:
        for node in nodes:
            node.destroy_node()
    headless = run_headless(config)
    assert ros["missed_actions"] == 0
    assert ros["dropped_messages"] == {}
    assert comparable(ros) == comparable(headless)


def test_paper_setting_captures_every_type_and_equals_headless(ros_context, executor):
    """The paper's map (36 x 25 torus), 10 robot nodes, the coordinator and the world in
    one process: one evader of each type I..IV is captured within the tick limit
    (seed 32 is one of the seeds where the four captures are of four types)."""
    config = RunConfig().with_world(seed=32)
    world, coordinator, robots = build_graph(ros_context, config)
    nodes = [world, coordinator, *robots]
    for node in nodes:
        executor.add_node(node)
    try:
        assert spin_until(executor, lambda: world.finished, timeout=240.0)
        ros = world.summary()
    finally:
        for node in nodes:
            node.destroy_node()
    assert not ros["censored"]
    assert sorted(c["type"] for c in ros["captures"]) == [1, 2, 3, 4]
    assert all(c["assigned"] for c in ros["captures"])
    assert comparable(ros) == comparable(run_headless(config))
