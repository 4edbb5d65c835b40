"""The world asked to stop (SIGINT, SIGTERM: ``request_stop``) ends the episode at the
next tick boundary, with the usual final state, so every node stops as at a normal end
and the summary is the record of the ticks played, marked interrupted; and once the
episode is over, the graph leaving is no fault (every node in one process)."""

from __future__ import annotations

import pytest
from graph_helpers import build_graph, run_graph
from ros_helpers import spin_until

from pursuit_bringup.episode import HeadlessEpisode
from pursuit_bringup.run_config import RunConfig
from pursuit_sim.ros_world_faults import COORDINATOR_KEY
from pursuit_sim.summary import comparable

pytestmark = pytest.mark.ros

CONFIG = RunConfig().with_world(width=16, height=12, n_predators=4, n_evaders=2,
                                evader_types=(4, 4), max_ticks=400, seed=3)


def headless_prefix(ticks: int) -> dict:
    """The headless summary of the first ``ticks`` ticks of the same episode."""
    episode = HeadlessEpisode(CONFIG)
    for _ in range(ticks):
        episode.step()
    return episode.summary()


def test_a_stop_request_ends_the_episode_at_a_tick_boundary(ros_context, executor):
    seen = {}

    def interrupt(world, robots):
        assert spin_until(executor, lambda: world.world.tick >= 5, timeout=60.0)
        world.request_stop("SIGINT")
        seen["tick"] = world.world.tick
        # The final state reaches every robot: they stop as at a normal end.
        seen["robots stopped"] = spin_until(
            executor, lambda: all(robot.finished for robot in robots), timeout=30.0)
        return []

    summary = run_graph(ros_context, executor, CONFIG, 60.0, during=interrupt)
    assert summary["interrupted"] is True
    assert seen["tick"] <= summary["ticks"] <= seen["tick"] + 1  # the open tick, finished
    assert summary["ticks"] < CONFIG.world.max_ticks
    assert summary["censored"] is False and summary["capture_time"] is None
    # What was played is the headless episode's prefix, step for step.
    assert comparable(summary) == comparable({**headless_prefix(summary["ticks"]),
                                              "interrupted": True})
    assert summary["faults"] == {} and summary["missed_actions"] == 0
    assert seen["robots stopped"]


def test_writers_leaving_after_the_end_are_no_fault(ros_context, executor):
    """Robots and the coordinator exit on the final state while the world lingers: the
    world used to warn "tick N: predator N's writer is gone" and count it a fault."""
    world, coordinator, robots = build_graph(ros_context, CONFIG.with_world(max_ticks=12))
    nodes = [world, coordinator, *robots]
    for node in nodes:
        executor.add_node(node)
    try:
        assert spin_until(executor, lambda: world.finished, timeout=60.0)
        assert dict(world.faults) == {}
        for node in (robots[1], coordinator):  # their writers leave at once, in-process
            executor.remove_node(node)
            node.destroy_node()
            nodes.remove(node)
        assert spin_until(executor, lambda: world.liveness.lost(1)
                          and world.liveness.lost(COORDINATOR_KEY), timeout=10.0)
        assert dict(world.faults) == {} and world.fault_events == []
    finally:
        for node in nodes:
            node.destroy_node()
