"""Fuzzing a running graph: every pursuit_msgs type, wrong in content or in tick, sent
from a foreign node on the real topics while a pursuit runs (one process). Every node
stays up, every message the world receives is dropped and counted, and the trajectory
is the unfuzzed one (the headless run's: the in-process test shows they are equal)."""

from __future__ import annotations

import hashlib
import time
from collections import Counter
from dataclasses import replace

import pytest
from fuzz_messages import TOPICS, Run, build, recipes
from graph_helpers import build_graph, coordinator_parameters
from hypothesis import HealthCheck, Phase, given, settings
from nav_msgs.msg import OccupancyGrid
from pursuit_msgs.msg import (
    AttributeArray,
    CaptureEvent,
    Observation,
    PredatorAction,
    SightingArray,
    TeamAssignmentArray,
    WorldState,
)

from pursuit_bringup.episode import run_headless
from pursuit_bringup.run_config import RunConfig
from pursuit_coordinator.coordinator_node import CoordinatorNode
from pursuit_sim import ros_world_messages as wm
from pursuit_sim.ros_interface import MAP_QOS, PROTOCOL_QOS, WATCHED_QOS, Topics
from pursuit_sim.summary import comparable

pytestmark = [pytest.mark.ros, pytest.mark.faults]

CONFIG = RunConfig().with_world(width=16, height=12, n_predators=4, n_evaders=2,
                                evader_types=(2, 3), max_ticks=150, seed=7)
SENDS = 400  # at most, in one run (the recipes are cycled; their ticks follow the graph)
EVERY = 3  # spins between two messages: a flood would overflow the readers' queues


FUZZ = "fuzz"


class CountingCoordinator(CoordinatorNode):
    """The coordinator, counting the fuzz messages it receives and any it keeps."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.fuzz_received = 0
        self.fuzz_kept: list[str] = []

    def _counted(self, handler, message) -> None:
        fuzz = message.header.frame_id == FUZZ
        before = total(self.dropped)
        handler(message)
        if fuzz:
            self.fuzz_received += 1
            if total(self.dropped) == before:
                self.fuzz_kept.append(f"{type(message).__name__} tick {message.tick}")

    def _on_state(self, message) -> None:
        self._counted(super()._on_state, message)

    def _on_sightings(self, message) -> None:
        self._counted(super()._on_sightings, message)

    def _on_attributes(self, message) -> None:
        self._counted(super()._on_attributes, message)


class Fuzzer:
    """A foreign node with a writer on every topic of the graph, with the real QoS."""

    def __init__(self, context, n_predators: int):
        from rclpy.node import Node

        self.node = Node("fuzzer", context=context)
        t = Topics("/pursuit")
        make = self.node.create_publisher
        self.pubs = {
            "teams": make(TeamAssignmentArray, t.teams, WATCHED_QOS),
            "sightings": make(SightingArray, t.sightings, PROTOCOL_QOS),
            "attributes": make(AttributeArray, t.attributes, PROTOCOL_QOS),
            "world_state": make(WorldState, t.world_state, PROTOCOL_QOS),
            "map": make(OccupancyGrid, t.map, MAP_QOS),
            "captures": make(CaptureEvent, t.captures, PROTOCOL_QOS),
        }
        self.robot_pubs = {
            "action": [make(PredatorAction, t.action(i), WATCHED_QOS)
                       for i in range(n_predators)],
            "observation": [make(Observation, t.observation(i), PROTOCOL_QOS)
                            for i in range(n_predators)],
        }
        self.sent: Counter = Counter()
        self.to_robot: Counter = Counter()  # observations per robot

    def send(self, recipe, message) -> None:
        if hasattr(message, "header"):
            message.header.frame_id = FUZZ  # the nodes ignore it; CountingCoordinator reads it
        if recipe.topic in self.robot_pubs:
            self.robot_pubs[recipe.topic][recipe.robot].publish(message)
            if recipe.topic == "observation":
                self.to_robot[recipe.robot] += 1
        else:
            self.pubs[recipe.topic].publish(message)
        self.sent[(recipe.topic, recipe.kind)] += 1


def real_messages(world):
    """Copies of what the world would publish now: the fuzzer's templates."""
    stamp = world.get_clock().now().to_msg()
    state = world._state_message(stamp)
    seen = world.world.observe(0)
    return state, wm.observation(world.world.tick, 0, seen, world.grid.width, stamp)


def expected_drops(by_topic: Counter, to_robot: Counter, n_robots: int) -> dict:
    """Fuzz messages each node must have dropped: all it subscribes to (robots read the
    map only once, before the fuzzer starts; their sightings come inside teams)."""
    wanted = {i: by_topic["world_state"] + by_topic["teams"] + to_robot[i]
              for i in range(n_robots)}
    wanted["coordinator"] = by_topic["world_state"] + by_topic["sightings"] \
        + by_topic["attributes"]
    return wanted


def variant(recipe, cycle: int):
    """Each pass over the recipes turns bad ones far and far ones bad, and moves the
    broken field on, so every recipe is sent both ways and breaks several fields."""
    kind = recipe.kind if cycle % 2 == 0 else ("far" if recipe.kind == "bad" else "bad")
    return replace(recipe, kind=kind, spoil=recipe.spoil + cycle)


def total(counter) -> int:
    return sum(counter.values())


def draw(strategy, n: int) -> list:
    out = []

    @settings(max_examples=n, deadline=None, database=None, derandomize=True,
              phases=(Phase.generate,), suppress_health_check=list(HealthCheck))
    @given(strategy)
    def collect(recipe):
        out.append(recipe)

    collect()
    return out


def draw_recipes(per_topic: int, n_robots: int) -> list:
    """``per_topic`` recipes for every topic, one hypothesis example each (one example's
    buffer is too small for a whole list), interleaved; derandomized, so every run sends
    the same messages."""
    drawn = []
    for topic in TOPICS:
        drawn.append(draw(recipes(n_robots, topic), per_topic))
    return [r for group in zip(*drawn, strict=False) for r in group]


def test_a_fuzzed_graph_stays_up_and_keeps_its_trajectory(ros_context, executor):
    w = CONFIG.world
    items = draw_recipes(15, w.n_predators)
    digest = hashlib.sha256(repr(items).encode()).hexdigest()[:12]
    run = Run(w.n_predators, w.n_evaders, w.width, w.height)
    world, stock, robots = build_graph(ros_context, CONFIG)
    stock.destroy_node()  # replaced by one that counts what it receives
    coordinator = CountingCoordinator(context=ros_context, namespace="/pursuit",
                                      parameter_overrides=coordinator_parameters(
                                          CONFIG, prefix="/pursuit"))
    nodes = [world, coordinator, *robots]
    for node in nodes:
        executor.add_node(node)
    fuzzer = None
    try:
        end = time.monotonic() + 50.0
        while world.phase == "discovery" and time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
        # Once every node has taken its first world state (which sets its clock) and the
        # start-up handshake is over: the fuzzer is no part of the graph's start.
        while world.world.tick < 2 and time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
        fuzzer = Fuzzer(ros_context, w.n_predators)
        executor.add_node(fuzzer.node)
        n, spins = 0, 0
        started = time.monotonic()
        while not world.finished and time.monotonic() < end:
            if n < SENDS and spins % EVERY == 0:
                recipe = variant(items[n % len(items)], n // len(items))
                state, obs = real_messages(world)
                message = build(recipe, run, world.world.tick, state, obs)
                if message is not None:
                    fuzzer.send(recipe, message)
                n += 1
            spins += 1
            executor.spin_once(timeout_sec=0.01)
        fuzz_seconds = time.monotonic() - started
        assert world.finished, "the fuzzed episode did not end"
        to_world = sum(v for (topic, _), v in fuzzer.sent.items() if topic in ("action", "teams"))
        by_topic = Counter()
        for (topic, _), v in fuzzer.sent.items():
            by_topic[topic] += v
        wanted = expected_drops(by_topic, fuzzer.to_robot, len(robots))

        def settled() -> bool:  # the last messages sent may still be on their way
            return (total(world.dropped) >= to_world and coordinator.finished
                    and coordinator.fuzz_received >= wanted["coordinator"]
                    and all(r.finished and total(r.dropped) >= wanted[i]
                            for i, r in enumerate(robots)))

        settle = time.monotonic() + 15.0
        while not settled() and time.monotonic() < settle:
            executor.spin_once(timeout_sec=0.05)
        summary = world.summary()
    finally:
        for node in nodes:
            node.destroy_node()
        if fuzzer is not None:
            fuzzer.node.destroy_node()
    sent = total(fuzzer.sent)
    robot_drops = [total(r.dropped) for r in robots]
    kinds = Counter()
    for (_, kind), v in fuzzer.sent.items():
        kinds[kind] += v
    print(f"\nFIGURE fuzz (recipes {digest}): {sent} messages sent in {fuzz_seconds:.1f} s "
          f"({dict(sorted(by_topic.items()))}; bad {kinds['bad']}, far {kinds['far']}); "
          f"dropped by the world {total(world.dropped)} {dict(world.dropped)}, "
          f"by the coordinator {total(coordinator.dropped)} {dict(coordinator.dropped)} "
          f"(it received {coordinator.fuzz_received} fuzz messages, kept "
          f"{len(coordinator.fuzz_kept)}), "
          f"by the robots {robot_drops}")
    assert total(world.dropped) == to_world  # every action and teams message it got
    for i, robot in enumerate(robots):  # each state, teams and own observation: dropped
        assert robot.finished and total(robot.dropped) >= wanted[i]
    assert coordinator.finished and coordinator.fuzz_kept == []  # every one it got: dropped
    assert coordinator.fuzz_received == wanted["coordinator"], "fuzz messages lost in transit"
    # The robots' own counts reach the summary with their actions: up to each one's last
    # action (drops after it are the node's alone), and the fuzz starts at tick 2.
    by_node = summary["dropped_by_nodes"]
    assert set(by_node) <= {"coordinator", *(f"predator_{i}" for i in range(len(robots)))}
    assert by_node.get("coordinator", 0) >= 1 and len(by_node) >= 2, by_node
    for i, robot in enumerate(robots):
        assert by_node.get(f"predator_{i}", 0) <= total(robot.dropped)
    assert by_node.get("coordinator", 0) <= total(coordinator.dropped)
    assert summary["missed_actions"] == 0 and summary["offline_predators"] == []
    assert comparable(summary) == comparable(run_headless(CONFIG))
