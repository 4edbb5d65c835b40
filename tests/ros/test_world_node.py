"""The world node alone: scripted stand-in robots, a late map subscriber, bad input."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest
from nav_msgs.msg import OccupancyGrid
from pursuit_msgs.msg import Observation, PredatorAction, TeamAssignmentArray, WorldState
from rclpy.node import Node
from rclpy.parameter import Parameter
from ros_helpers import spin_until

from pursuit_sim.ros_interface import MAP_QOS, PROTOCOL_QOS, WATCHED_QOS, Topics
from pursuit_sim.world_node import WorldNode

pytestmark = pytest.mark.ros

ROOT = Path(__file__).resolve().parents[2]
N = 3


class StandIns(Node):
    """Answers every world state with seeded random actions (and empty teams)."""

    def __init__(self, context, bad: bool = False):
        super().__init__("stand_ins", context=context)
        topics = Topics()
        self.rng = np.random.default_rng(7)
        self.bad = bad
        self.states: list[WorldState] = []
        self.actions = [self.create_publisher(PredatorAction, topics.action(i), WATCHED_QOS)
                        for i in range(N)]
        self.teams = self.create_publisher(TeamAssignmentArray, topics.teams, WATCHED_QOS)
        self.create_subscription(WorldState, topics.world_state, self.on_state, PROTOCOL_QOS)
        # The world starts once its state reaches every robot and the coordinator.
        self.listeners = [self.create_subscription(WorldState, topics.world_state,
                                                   lambda m: None, PROTOCOL_QOS)
                          for _ in range(N)]
        self.observations = [self.create_subscription(Observation, topics.observation(i),
                                                      lambda m: None, PROTOCOL_QOS)
                             for i in range(N)]

    def on_state(self, state: WorldState) -> None:
        self.states.append(state)
        if state.finished:
            return
        # Bad stand-ins also say they dropped messages themselves: the coordinator 2,
        # robot 1 one more each tick (the invalid action's 99 must not count).
        self.teams.publish(TeamAssignmentArray(tick=state.tick,
                                               dropped_messages=2 if self.bad else 0))
        if self.bad and state.tick == 2:
            self.actions[0].publish(PredatorAction(tick=state.tick, predator_id=1, action=1,
                                                   dropped_messages=99))
            self.actions[0].publish(PredatorAction(tick=state.tick + 5, predator_id=0))
            self.actions[1].publish(PredatorAction(tick=state.tick, predator_id=1, action=9))
        for i, publisher in enumerate(self.actions):
            publisher.publish(PredatorAction(
                tick=state.tick, predator_id=i, action=int(self.rng.integers(0, 5)),
                dropped_messages=state.tick if self.bad and i == 1 else 0))
        if self.bad and state.tick == 3:
            self.actions[2].publish(PredatorAction(tick=1, predator_id=2, action=0))


def world(context, **params) -> WorldNode:
    values = {"n_predators": N, "n_evaders": 2, "width": 12, "height": 10, "max_ticks": 12,
              "start_grace": 0.1, **params}
    return WorldNode(context=context, namespace="/pursuit",
                     parameter_overrides=[Parameter(k, value=v) for k, v in values.items()])


def test_world_steps_with_stand_ins_and_a_late_subscriber_gets_the_map(ros_context, executor):
    node, robots = world(ros_context), StandIns(ros_context)
    # Built when the node starts, not in the first ticks (bench/bench_first_ticks.py).
    assert {"distance_rows", "_neighbours"} <= set(vars(node.world.grid))
    executor.add_node(node)
    executor.add_node(robots)
    late = None
    try:
        assert spin_until(executor, lambda: len(robots.states) >= 5, 30.0)
        late = Node("late", context=ros_context)
        maps = []
        late.create_subscription(OccupancyGrid, Topics().map, maps.append, MAP_QOS)
        executor.add_node(late)
        assert spin_until(executor, lambda: maps and node.finished, 30.0)
        assert maps[0].info.width == 12 and maps[0].info.height == 10
        assert len(maps[0].data) == 120
        ticks = [s.tick for s in robots.states if not s.finished]
        assert ticks == list(range(12))
        summary = node.summary()
        assert summary["ticks"] == 12 and summary["missed_actions"] == 0
        assert summary["dropped_by_nodes"] == {}
    finally:
        for n in (node, robots, late):
            if n is not None:
                n.destroy_node()


def test_bad_actions_are_dropped_and_counted_not_fatal(ros_context, executor):
    node, robots = world(ros_context), StandIns(ros_context, bad=True)
    executor.add_node(node)
    executor.add_node(robots)
    try:
        assert spin_until(executor, lambda: node.finished, 30.0)
        dropped = node.summary()["dropped_messages"]
        assert dropped.get("invalid") == 2      # wrong id on a topic; action 9
        assert dropped.get("future") == 1       # five ticks ahead
        assert dropped.get("stale") == 1        # tick 1 during tick 3
        # the nodes' own counts, the highest each valid message carried (ticks 0..11)
        assert node.summary()["dropped_by_nodes"] == {"coordinator": 2, "predator_1": 11}
        assert node.summary()["ticks"] == 12
    finally:
        node.destroy_node()
        robots.destroy_node()


def test_a_missing_robot_is_marked_offline_and_the_run_goes_on(ros_context, executor):
    node = world(ros_context, expect_coordinator=False, action_timeout=0.05, offline_after=2,
                 startup_timeout=0.2, max_ticks=5)
    executor.add_node(node)
    try:
        assert spin_until(executor, lambda: node.finished, 30.0)
        summary = node.summary()
        assert summary["offline_predators"] == [0, 1, 2]
        assert summary["missed_actions"] == 2 * N
    finally:
        node.destroy_node()


@pytest.mark.parametrize("args, words", [
    (["-p", "obstacle_ratio:=0.9"], "obstacle_ratio"),
    (["-p", "topology:=sphere"], "topology"),
    (["-p", "width:=2"], "width"),
    (["-p", "evader_types:=[1, 7]", "-p", "n_evaders:=2"], "evader"),
    (["-p", "width:=wide"], "width"),
])
def test_invalid_parameter_stops_the_node_with_one_line(args, words):
    result = subprocess.run([str(ROOT / "scripts" / "world.sh"), "--ros-args", *args],
                            capture_output=True, text=True, timeout=60, check=False)
    assert result.returncode == 2, result.stderr
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and words in lines[0] and "Traceback" not in result.stderr, lines


@pytest.mark.parametrize("args, words", [
    (["--params-file", "/nonexistent/params.yaml"], "Couldn't parse params file"),
    (["-p"], "Couldn't parse trailing -p flag"),
    (["--bogus"], "unknown ['--bogus']"),
])
def test_bad_ros_arguments_stop_the_node_with_one_line_of_its_own(args, words):
    result = subprocess.run([str(ROOT / "scripts" / "world.sh"), "--ros-args", *args],
                            capture_output=True, text=True, timeout=60, check=False)
    assert result.returncode == 2, result.stderr
    ours = [line for line in result.stderr.splitlines() if line.startswith("world_node:")]
    assert len(ours) == 1 and words in ours[0], result.stderr  # rcl logs one of its own
    assert "Traceback" not in result.stderr


def test_the_group_node_refuses_bad_ros_arguments_in_one_line():
    result = subprocess.run([str(ROOT / "scripts" / "predator_group.sh"), "--ids", "0:2",
                             "--ros-args", "-p"], capture_output=True, text=True, timeout=60,
                            check=False)
    assert result.returncode == 2, result.stderr
    assert "predator_group_node: bad ROS arguments: " in result.stderr
    assert "Traceback" not in result.stderr


def test_per_test_domains_differ(own_ros_domain):
    import os

    assert os.environ["ROS_DOMAIN_ID"] == str(own_ros_domain)
    global _SEEN_DOMAIN
    previous, _SEEN_DOMAIN = _SEEN_DOMAIN, own_ros_domain
    assert previous is None or previous != own_ros_domain


def test_per_test_domains_differ_again(own_ros_domain):
    assert _SEEN_DOMAIN is not None and _SEEN_DOMAIN != own_ros_domain


_SEEN_DOMAIN = None


def test_a_value_error_past_construction_is_a_bug_not_a_parameter():
    from pursuit_sim.ros_parameters import ParameterError, built

    def bad() -> None:
        raise ValueError("width must be an integer >= 3, got 2")

    with pytest.raises(ParameterError, match="invalid parameter: width"):
        built(bad)

    def own() -> None:
        raise ParameterError("parameter width must be an integer, got 'wide'")

    with pytest.raises(ParameterError) as info:  # a node's own error, not worded twice
        built(own)
    assert str(info.value) == "parameter width must be an integer, got 'wide'"
    with pytest.raises(KeyError):  # anything else passes through untouched
        built(lambda: {}["x"])


def test_parameters_are_read_only_after_start(ros_context):
    """Read once at start-up: a later set is refused rather than silently ignored."""
    node = world(ros_context)
    try:
        for name, value in (("seed", 5), ("action_timeout", 1.0)):
            result = node.set_parameters([Parameter(name, value=value)])[0]
            assert not result.successful and "read-only" in result.reason, (name, result)
    finally:
        node.destroy_node()


def test_a_parameter_the_node_does_not_have_is_named_not_ignored(ros_context):
    """rclpy drops an override nobody declares; a misspelt seed would run seed 0."""
    from pursuit_sim.ros_parameters import unknown_parameters

    misspelt, plain = world(ros_context, sead=3), world(ros_context)
    # A process's -p values reach all its nodes: "seed" is not the hub's mistake.
    hub = Node("hub", context=ros_context, parameter_overrides=[Parameter("seed", value=3)])
    try:
        assert unknown_parameters(misspelt) == ["sead"]
        assert unknown_parameters(plain) == []
        assert unknown_parameters(hub) == ["seed"]
        assert unknown_parameters(plain, hub) == []
    finally:
        for node in (misspelt, plain, hub):
            node.destroy_node()


def test_a_robot_id_outside_the_run_is_refused_not_left_waiting(ros_context):
    from pursuit_predator.predator_node import PredatorNode
    from pursuit_sim.ros_parameters import ParameterError

    with pytest.raises(ParameterError, match=r"^parameter id must be < n_predators \(10\), "
                                             r"got 30$"):
        PredatorNode(context=ros_context, parameter_overrides=[
            Parameter("id", value=30), Parameter("n_predators", value=10)])


def test_a_summary_path_that_holds_a_summary_or_cannot_be_written_is_refused_at_start(
        ros_context, tmp_path):
    """Refused before the episode: an old run's params.yaml reused named its summary,
    which the new run replaced at its end; an unwritable folder lost the summary."""
    from pursuit_sim.ros_parameters import ParameterError

    old = tmp_path / "summary.json"
    old.write_text("{}\n")
    with pytest.raises(ParameterError, match=r"summary_path: .*summary\.json exists \(a run "
                                             r"never overwrites one\)"):
        world(ros_context, summary_path=str(old))
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(ParameterError, match=r"^parameter summary_path: cannot write into"):
        world(ros_context, summary_path=str(blocker / "sub" / "summary.json"))
    node = world(ros_context, summary_path=str(tmp_path / "new" / "summary.json"))
    node.destroy_node()
    assert old.read_text() == "{}\n"


def test_what_tick_0_waits_for_is_named(ros_context):
    """The start-up timeout's message names the missing nodes: it used to say "robots
    not all discovered" when the coordinator was the one missing."""
    node = world(ros_context)
    alone = world(ros_context, expect_coordinator=False, wait_for_recorder=True)
    try:
        ids = ", ".join(str(i) for i in range(N))
        missing = node._missing_from_graph()
        assert missing[0] == f"robot(s) {ids}"
        assert missing[1].startswith("the coordinator (no teams publisher")
        assert alone._missing_from_graph() == [f"robot(s) {ids}",
                                               "the recorder (wait_for_recorder)"]
    finally:
        node.destroy_node()
        alone.destroy_node()


def test_a_second_world_on_the_domain_is_refused_and_twin_robot_ids_are_named(
        ros_context, executor):
    """Before tick 0: two worlds on one domain would share the robots' answers (refused,
    as run_pursuit.sh refuses before it starts anything); two writers of one robot's
    action are two robots started with one id (named once)."""
    first, second = world(ros_context), world(ros_context)
    twins = Node("twins", context=ros_context)
    for _ in range(2):
        twins.create_publisher(PredatorAction, Topics().action(1), WATCHED_QOS)
    for node in (first, second, twins):
        executor.add_node(node)
    try:
        def refused(node):
            return getattr(node, "refusal", None) is not None  # set by refuse() only

        assert spin_until(executor, lambda: refused(first) and refused(second)
                          and first.__dict__.get("twins_named") == {1}, timeout=10.0)
        assert "another world publishes /pursuit/world_state on ROS_DOMAIN_ID" in str(
            second.refusal)
    finally:
        for node in (first, second, twins):
            node.destroy_node()


def test_a_world_whose_robots_are_all_gone_says_why_its_ticks_are_slow(ros_context):
    """Every tick then waits out its timeouts (a robot may rejoin): said once, and again
    only after a robot was back, since 46 such ticks looked like a hang."""
    node = world(ros_context)
    said: list[str] = []

    class Logger:
        def warning(self, text: str) -> None:
            said.append(text)

    node.get_logger = Logger  # the one warning, without rclpy's logging
    try:
        node._say_if_nobody_answers(4, [])
        node._say_if_nobody_answers(5, [])
        node._say_if_nobody_answers(6, [1])
        node._say_if_nobody_answers(7, [])
        assert [text.split(":")[0] for text in said] == ["tick 4", "tick 7"]
        assert "no robot is online" in said[0] and "action_timeout=5 s" in said[0]
    finally:
        node.destroy_node()
