"""The recorder node: what the graph publishes ends up, whole, in a rosbag2 bag.

The recorder runs in its own context and executor (as in its own process) beside the
test's publishers; a few cases start the real executable to check signals and exit
codes.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
from dataclasses import replace

import pytest
import rclpy
from nav_msgs.msg import OccupancyGrid
from pursuit_msgs.msg import (
    CaptureEvent,
    Cell,
    EvaderState,
    PredatorAction,
    PredatorState,
    TeamAssignment,
    TeamAssignmentArray,
    WorldState,
)
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from ros_helpers import spin_until
from rosbags.interfaces import QosDurability
from ruamel.yaml import YAML
from std_msgs.msg import String

from pursuit_bringup.bag_episode import episode_log_from_bag
from pursuit_bringup.bag_io import bag_topics, read_bag
from pursuit_bringup.recorder_node import Recorder

pytestmark = pytest.mark.ros

MAP_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
PROTOCOL_QOS = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
W, H = 6, 4


class Both:
    """Spins two executors in turn (the recorder's and the test's), for spin_until."""

    def __init__(self, *executors):
        self.executors = executors

    def spin_once(self, timeout_sec: float) -> None:
        for executor in self.executors:
            executor.spin_once(timeout_sec=timeout_sec / len(self.executors))


@pytest.fixture
def recorder_executor():
    """A second context and executor: the recorder's own, as in its own process."""
    context = Context()
    rclpy.init(context=context)
    executor = SingleThreadedExecutor(context=context)
    try:
        yield executor
    finally:
        executor.shutdown()
        context.try_shutdown()


def start_recorder(executor, output, **params) -> Recorder:
    values = {"output": str(output), "discovery_period": 0.1, "finish_grace": 0.3, **params}
    recorder = Recorder(context=executor.context,
                        parameter_overrides=[Parameter(k, value=v) for k, v in values.items()])
    executor.add_node(recorder)
    return recorder


def occupancy() -> OccupancyGrid:
    grid = OccupancyGrid()
    grid.header.frame_id = "map"
    grid.info.width, grid.info.height, grid.info.resolution = W, H, 1.0
    grid.data = [100 if (x, y) == (2, 1) else 0 for y in range(H) for x in range(W)]
    return grid


def world_state(tick: int, finished: bool) -> WorldState:
    return WorldState(tick=tick, width=W, height=H, topology="torus", finished=finished,
                      predators=[PredatorState(id=0, cell=Cell(x=tick, y=0), online=True)],
                      evaders=[EvaderState(id=0, type=2, cell=Cell(x=5, y=3))])


class Graph(Node):
    """Stands in for the world, coordinator and one robot."""

    def __init__(self, context):
        super().__init__("fake_graph", context=context)
        self.map = self.create_publisher(OccupancyGrid, "/pursuit/map", MAP_QOS)
        self.map.publish(occupancy())  # before any recorder exists: latching must carry it
        self.state = self.create_publisher(WorldState, "/pursuit/world_state", PROTOCOL_QOS)
        self.teams = self.create_publisher(TeamAssignmentArray, "/pursuit/teams", PROTOCOL_QOS)
        self.captures = self.create_publisher(CaptureEvent, "/pursuit/captures", PROTOCOL_QOS)
        self.action = self.create_publisher(PredatorAction, "/pursuit/predator_0/action",
                                            PROTOCOL_QOS)
        self.outside = self.create_publisher(String, "/elsewhere/chatter", PROTOCOL_QOS)

    def matched(self) -> bool:
        return all(p.get_subscription_count() > 0
                   for p in (self.state, self.teams, self.captures, self.action))

    def play(self, ticks: int) -> None:
        """ticks + 1 world states (the last finished), teams and actions per tick."""
        for tick in range(ticks + 1):
            self.state.publish(world_state(tick, finished=tick == ticks))
            self.outside.publish(String(data="not recorded"))
            if tick < ticks:
                team = TeamAssignment(evader_id=0, evader_type=2, members=[0], formed_tick=0)
                self.teams.publish(TeamAssignmentArray(tick=tick, teams=[team]))
                self.action.publish(PredatorAction(tick=tick, predator_id=0, action=2))
        self.captures.publish(CaptureEvent(tick=ticks, evader_id=0, evader_type=2,
                                           cell=Cell(x=5, y=3), team=[0], rewarded=[0],
                                           reward=8.0))


def test_records_the_graph_and_stops_after_the_final_state(ros_context, executor,
                                                          recorder_executor, tmp_path):
    graph = Graph(ros_context)
    executor.add_node(graph)
    recorder = start_recorder(recorder_executor, tmp_path / "bag")
    both = Both(recorder_executor, executor)
    try:
        assert spin_until(both, graph.matched, 15.0), recorder.recorded
        graph.play(ticks=3)
        assert spin_until(both, lambda: recorder.done, 15.0)
    finally:
        graph.destroy_node()
        recorder.destroy_node()
    bag = tmp_path / "bag"
    meta = YAML(typ="safe").load((bag / "metadata.yaml").read_text())
    assert meta["rosbag2_bagfile_information"]["version"] == 9
    topics = bag_topics(bag)
    assert set(topics) == {"/pursuit/map", "/pursuit/world_state", "/pursuit/teams",
                           "/pursuit/captures", "/pursuit/predator_0/action"}
    assert [q.durability for q in topics["/pursuit/map"].qos] == [QosDurability.TRANSIENT_LOCAL]
    assert topics["/pursuit/world_state"].qos[0].durability == QosDurability.VOLATILE
    assert topics["/pursuit/world_state"].count == 4
    states = [m for _, m in read_bag(bag)["/pursuit/world_state"]]
    assert [s.tick for s in states] == [0, 1, 2, 3] and states[-1].finished
    log = episode_log_from_bag(bag)
    assert log.blocked[1][2] and sum(map(sum, log.blocked)) == 1
    assert [row[0] for row in log.predator_cells] == [0, 1, 2, 3]
    assert log.teams == [{0: [0]}] * 3 and log.captures[0]["cell"] == 3 * W + 5


def test_recorded_pursuit_is_the_headless_episode(ros_context, executor, recorder_executor,
                                                 tmp_path):
    """The whole graph in one process, recorded: the bag's log is the headless log."""
    from graph_helpers import build_graph

    from pursuit_bringup.episode import HeadlessEpisode
    from pursuit_bringup.run_config import RunConfig

    config = RunConfig().with_world(width=12, height=10, n_predators=3, n_evaders=2,
                                    max_ticks=60, seed=4)
    recorder = start_recorder(recorder_executor, tmp_path / "bag")
    nodes = build_graph(ros_context, config)
    world, nodes = nodes[0], [nodes[0], nodes[1], *nodes[2]]
    for node in nodes:
        executor.add_node(node)
    try:
        assert spin_until(Both(recorder_executor, executor), lambda: recorder.done, 120.0)
        assert world.finished
    finally:
        for node in [*nodes, recorder]:
            node.destroy_node()
    headless = HeadlessEpisode(config)
    headless.run()
    expected = headless.log
    keys = ("tick", "evader_id", "evader_type", "cell", "rule", "team", "assigned", "reward",
            "relocated_to")
    expected = replace(expected, captures=[{k: c[k] for k in keys} for c in expected.captures])
    assert episode_log_from_bag(tmp_path / "bag") == expected


def run_recorder(*ros_args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "pursuit_bringup.recorder_node",
                             "--ros-args", *ros_args], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, env=dict(os.environ))


def collect_lines(stream) -> list[str]:
    """The stream's lines as they come (a reader thread), for bounded waits on logs."""
    lines: list[str] = []
    threading.Thread(target=lambda: lines.extend(iter(stream.readline, "")),
                     daemon=True).start()
    return lines


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_signal_closes_the_bag(ros_context, executor, tmp_path, signum):
    node = Node("latcher", context=ros_context)
    latched = node.create_publisher(OccupancyGrid, "/pursuit/map", MAP_QOS)
    latched.publish(occupancy())
    state = node.create_publisher(WorldState, "/pursuit/world_state", PROTOCOL_QOS)
    executor.add_node(node)
    process = run_recorder("-p", f"output:={tmp_path / 'bag'}")
    lines = collect_lines(process.stderr)
    try:
        assert spin_until(executor, lambda: state.get_subscription_count() > 0, 20.0)
        state.publish(world_state(0, finished=False))
        wanted = ("recording /pursuit/map [", "recording /pursuit/world_state [")
        assert spin_until(executor, lambda: all(any(w in x for x in lines) for w in wanted),
                          20.0), lines
        process.send_signal(signum)
        process.wait(timeout=20)
    finally:
        process.kill()
        node.destroy_node()
    err = "".join(lines)
    assert process.returncode == 0, err
    assert "Traceback" not in err and f"{signal.Signals(signum).name}: closing" in err
    topics = bag_topics(tmp_path / "bag")
    assert topics["/pursuit/map"].count == topics["/pursuit/world_state"].count == 1
    assert sorted(os.listdir(tmp_path)) == ["bag"]  # no staging directory left behind


@pytest.mark.parametrize("args, message", [
    (["-p", "storage:=zip"], "storage: must be one of mcap, sqlite3"),
    (["-p", "discovery_period:=-1.0"], "discovery_period: must be > 0"),
    ([], "already exists"),
])
def test_bad_parameters_exit_2_with_one_line(tmp_path, args, message):
    output = tmp_path if not args else tmp_path / "bag"
    process = run_recorder("-p", f"output:={output}", *args)
    _, err = process.communicate(timeout=30)
    assert process.returncode == 2
    assert err.count("\n") == 1 and message in err and err.startswith("recorder_node: ")
    assert not (tmp_path / "bag").exists()
