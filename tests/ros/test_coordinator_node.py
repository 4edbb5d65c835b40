"""The coordinator node, fed recorded protocol messages, publishes the core's teams."""

from __future__ import annotations

import pytest
from pursuit_msgs.msg import (
    AttributeArray,
    EvaderAttributes,
    EvaderState,
    PredatorState,
    Sighting,
    SightingArray,
    TeamAssignmentArray,
    WorldState,
)
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from ros_helpers import spin_until

from pursuit_bringup.episode import HeadlessEpisode
from pursuit_bringup.run_config import RunConfig
from pursuit_coordinator.coordinator_node import CoordinatorNode
from pursuit_sim.ros_interface import PROTOCOL_QOS, Topics, to_cell

pytestmark = pytest.mark.ros


def recorded_ticks(config: RunConfig, ticks: int):
    episode = HeadlessEpisode(config)
    episode.trace = []
    while not episode.done and len(episode.trace) < ticks:
        episode.step()
    return episode, episode.trace


def messages_of(record, config: RunConfig, width: int):
    n, m = config.world.n_predators, config.world.n_evaders
    tick = record["tick"]
    state = WorldState(tick=tick, width=width, height=config.world.height, predators=[
        PredatorState(id=i, online=i in record["online"]) for i in range(n)],
        evaders=[EvaderState(id=j, type=1) for j in range(m)],
        captured_evaders=record["captured"])
    sightings = [SightingArray(tick=tick, predator_id=i, sightings=[
        Sighting(evader_id=s.evader_id, evader_type=s.evader_type, cell=to_cell(s.cell, width),
                 tick=s.tick) for s in record["sightings"][i]]) for i in record["online"]]
    attributes = [AttributeArray(tick=tick, predator_id=i, attributes=[
        EvaderAttributes(evader_id=a.evader_id, evader_type=1, force=a.force, cab=a.cab,
                         eligibility=a.eli, path_length=a.path_length, cost=a.cost, busy=a.busy)
        for a in record["attributes"] if a.predator_id == i]) for i in record["online"]]
    return state, sightings, attributes


def coordinator_and_feeder(ros_context, executor, parameters, robot_qos):
    """A coordinator node and a feeder node that plays the world and the robots (its
    robot-side writers with ``robot_qos``) and collects the published teams."""
    topics = Topics()
    node = CoordinatorNode(context=ros_context, namespace="/pursuit",
                           parameter_overrides=parameters)
    feeder = Node("feeder", context=ros_context)
    state_pub = feeder.create_publisher(WorldState, topics.world_state, PROTOCOL_QOS)
    sight_pub = feeder.create_publisher(SightingArray, topics.sightings, robot_qos)
    attr_pub = feeder.create_publisher(AttributeArray, topics.attributes, robot_qos)
    published: list[TeamAssignmentArray] = []
    feeder.create_subscription(TeamAssignmentArray, topics.teams, published.append, PROTOCOL_QOS)
    for n in (node, feeder):
        executor.add_node(n)
    return node, feeder, state_pub, sight_pub, attr_pub, published


@pytest.mark.parametrize("strategy", ["association", "cbr"])
def test_node_publishes_the_teams_the_core_forms(ros_context, executor, strategy):
    config = RunConfig().with_world(seed=2, max_ticks=400)
    config = config.__class__(config.world, config.predator,
                              config.coordinator.__class__(strategy=strategy), config.motion)
    episode, trace = recorded_ticks(config, 60)
    assert any(record["teams"] for record in trace), "the recording must contain teams"
    topics = Topics()
    node, feeder, state_pub, sight_pub, attr_pub, published = coordinator_and_feeder(
        ros_context, executor, [Parameter("seed", value=config.seed),
                                Parameter("strategy", value=strategy)], PROTOCOL_QOS)
    try:
        assert spin_until(executor, lambda: node.count_publishers(topics.attributes) > 0
                          and state_pub.get_subscription_count() > 0, 10.0)
        for record in trace:
            state, sightings, attributes = messages_of(record, config, episode.world.grid.width)
            state_pub.publish(state)
            for message in (*sightings, *attributes):
                (sight_pub if isinstance(message, SightingArray) else attr_pub).publish(message)
            tick = state.tick
            assert spin_until(executor, lambda t=tick: published and published[-1].tick == t,
                              10.0), f"no teams for tick {tick}"
            got = [(t.evader_id, tuple(t.members), t.strategy, t.rule, t.support, t.confidence)
                   for t in published[-1].teams]
            want = [(t.evader_id, tuple(sorted(t.members)), t.strategy, t.rule, t.support,
                     t.confidence) for t in record["teams"]]
            assert got == want, f"tick {state.tick}"
        assert node.dropped == {}
    finally:
        node.destroy_node()
        feeder.destroy_node()


def _burst(ros_context, executor, n_predators: int, answering, input_timeout: float):
    """Tick 0 of ``n_predators`` robots, the ``answering`` ones sending their (empty)
    sightings and attributes in one burst before the coordinator spins; its teams."""
    deep = QoSProfile(depth=4 * n_predators, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)  # one writer for all
    node, feeder, state_pub, sight_pub, attr_pub, published = coordinator_and_feeder(
        ros_context, executor, [Parameter("n_predators", value=n_predators),
                                Parameter("input_timeout", value=input_timeout)], deep)
    try:
        assert spin_until(executor, lambda: sight_pub.get_subscription_count() > 0
                          and state_pub.get_subscription_count() > 0, 10.0)
        state_pub.publish(WorldState(tick=0, width=8, height=8, topology="torus", predators=[
            PredatorState(id=i, online=True) for i in range(n_predators)],
            evaders=[EvaderState(id=0, type=1)]))
        for i in answering:
            sight_pub.publish(SightingArray(tick=0, predator_id=i))
            attr_pub.publish(AttributeArray(tick=0, predator_id=i))
        assert spin_until(executor, lambda: bool(published), 10.0), "no teams for tick 0"
        return published[0], dict(node.dropped)
    finally:
        node.destroy_node()
        feeder.destroy_node()


def test_a_burst_from_every_robot_of_a_large_team_loses_nothing(ros_context, executor):
    """All 150 robots' sightings and attributes queued at once (more than the protocol's
    depth of 50): every one is read, no timeout, no input missing."""
    teams, dropped = _burst(ros_context, executor, 150, range(150), input_timeout=30.0)
    assert list(teams.missing_inputs) == [] and dropped == {}


def test_teams_formed_at_the_timeout_name_the_robots_they_lack(ros_context, executor):
    teams, _ = _burst(ros_context, executor, 3, [0, 2], input_timeout=0.3)
    assert list(teams.missing_inputs) == [1]
