"""Every node agrees with the world on what must match (seed, run size, topology, sight):
a value it was given that differs is refused in one line before it joins the protocol,
and a value left unset is the world's, so a graph started by hand with the settings on
the world alone runs the headless episode."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from dataclasses import asdict, replace
from pathlib import Path

import pytest
from graph_helpers import _params
from rclpy.node import Node
from rclpy.parameter import Parameter
from ros_helpers import refusal_against, spin_until
from std_msgs.msg import String

from pursuit_bringup.episode import run_headless
from pursuit_bringup.run_config import RunConfig
from pursuit_coordinator.coordinator_node import CoordinatorNode
from pursuit_predator.predator_node import PredatorNode
from pursuit_sim.ros_interface import MAP_QOS, stopping
from pursuit_sim.ros_parameters import ParameterError, agree, world_section
from pursuit_sim.summary import comparable
from pursuit_sim.world_node import WorldNode

pytestmark = pytest.mark.ros

ROOT = Path(__file__).resolve().parents[2]
# README's hand-started example, small: seed 4 given to the world only.
CONFIG = replace(RunConfig().with_world(width=12, height=10, n_predators=2, n_evaders=1,
                                        max_ticks=40, seed=4), motion="joint")
WORLD_ARGS = ["-p", "width:=12", "-p", "height:=10", "-p", "n_predators:=2",
              "-p", "n_evaders:=1", "-p", "max_ticks:=40", "-p", "seed:=4"]


def by_hand_world(context) -> WorldNode:
    """The world as started by hand: its own parameters, no launcher's run_config."""
    return WorldNode(context=context, namespace="/pursuit",
                     parameter_overrides=_params(asdict(CONFIG.world)))


def robot(context, predator_id: int, **given) -> PredatorNode:
    return PredatorNode(context=context, namespace=f"/pursuit/predator_{predator_id}",
                        parameter_overrides=[Parameter("id", value=predator_id),
                                             Parameter("motion", value="joint"),
                                             *(Parameter(k, value=v) for k, v in given.items())])


def test_agree_refuses_a_given_difference_and_takes_an_unset_value():
    world = {"seed": 4, "n_predators": 2, "radius": 3.0, "sight_through_obstacles": True}
    own = {"seed": 0, "n_predators": 10, "radius": 3, "sight_through_obstacles": True}
    assert agree(own, set(), world) == ({**own, "seed": 4, "n_predators": 2},
                                        ["seed", "n_predators"])
    assert agree({"radius": 3.0}, {"radius"}, world) == ({"radius": 3.0}, [])
    with pytest.raises(ParameterError, match=r"^parameter sight_through_obstacles is false "
                                             r"but the world's is true: .*"
                                             r"-p sight_through_obstacles:=true"):
        agree({"sight_through_obstacles": False}, {"sight_through_obstacles"}, world)
    assert agree({"l1": 0.5}, {"l1"}, world) == ({"l1": 0.5}, [])  # the world is silent
    assert world_section("not json") is None and world_section('{"world": 3}') is None


def test_values_left_unset_are_the_worlds_and_the_run_is_the_headless_one(ros_context,
                                                                            executor):
    """README's example: seed 4 given to the world only. The coordinator used to run
    seed 0 (and refuse n_predators 10), while the summary said seed 4."""
    world = by_hand_world(ros_context)
    coordinator = CoordinatorNode(context=ros_context, namespace="/pursuit")
    robots = [robot(ros_context, i) for i in range(2)]
    nodes = [world, coordinator, *robots]
    for node in nodes:
        executor.add_node(node)
    try:
        assert spin_until(executor, lambda: world.finished or stopping(*nodes), 90.0)
        assert (coordinator.seed, coordinator.expected_predators) == (4, 2)
        assert coordinator.taken_from_world == ["seed", "n_predators"]
        assert [r.taken_from_world for r in robots] == [["n_predators"]] * 2
        summary, headless = world.summary(), run_headless(CONFIG)
        assert summary["seed"] == 4 and summary["missed_actions"] == 0
        # A world started by hand knows its own section only: no motion, no policy.
        assert summary["policy_sha256"] is None
        unknown = ("config", "policy_sha256")
        assert {k: v for k, v in comparable(summary).items() if k not in unknown} == \
            {k: v for k, v in comparable(headless).items() if k not in unknown}
    finally:
        for node in nodes:
            node.destroy_node()


@pytest.mark.parametrize("given, words", [
    ({"radius": 6.0}, "parameter radius is 6.0 but the world's is 3.0"),
    ({"sight_through_obstacles": False},
     "parameter sight_through_obstacles is false but the world's is true"),
    ({"n_predators": 3}, "parameter n_predators is 3 but the world's is 2"),
    ({"topology": "bounded"}, "parameter topology is bounded but the world's is torus"),
])
def test_a_robot_that_disagrees_refuses_before_it_announces(ros_context, executor, given,
                                                            words):
    world, bad = by_hand_world(ros_context), robot(ros_context, 0, **given)
    refusal = refusal_against(executor, world, bad)
    assert refusal is not None
    assert str(refusal).startswith(words), refusal
    assert bad.action_pub is None  # never announced: the world does not count it
    with pytest.raises(ParameterError):
        stopping(bad)


def test_a_coordinator_given_another_seed_refuses(ros_context, executor):
    world = by_hand_world(ros_context)
    bad = CoordinatorNode(context=ros_context, namespace="/pursuit",
                          parameter_overrides=[Parameter("seed", value=0)])
    refusal = refusal_against(executor, world, bad)
    assert refusal is not None
    assert str(refusal).startswith("parameter seed is 0 but the world's is 4")
    assert bad.teams_pub is None


def test_a_foreign_run_config_is_dropped_not_trusted(ros_context, executor):
    fake = Node("fake_world", context=ros_context)
    pub = fake.create_publisher(String, "/pursuit/run_config", MAP_QOS)
    pub.publish(String(data="{not json"))
    lone = robot(ros_context, 0)
    for node in (fake, lone):
        executor.add_node(node)
    try:
        assert spin_until(executor, lambda: lone.dropped["invalid"] == 1, 10.0)
        assert not lone.agreed and lone.refusal is None
        pub.publish(String(data=json.dumps({"world": {"n_predators": 1}})))
        assert spin_until(executor, lambda: lone.agreed, 10.0)
        assert lone.expected_predators == 1
    finally:
        fake.destroy_node()
        lone.destroy_node()


# -- as processes: one line, a non-zero status -------------------------------------------
def start(script: str, *args: str, ignore_sigint: bool = False) -> subprocess.Popen:
    """A node in a session of its own (killpg), SIGINT as a terminal would leave it (or
    ignored, as for a background job of a script)."""
    disposition = signal.SIG_IGN if ignore_sigint else signal.SIG_DFL
    return subprocess.Popen([str(ROOT / "scripts" / script), *args], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, disposition))


def finish(process: subprocess.Popen, timeout: float) -> tuple[int | None, str]:
    """(status, output); the process group killed if it is still running."""
    try:
        output, _ = process.communicate(timeout=timeout)
        return process.returncode, output
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        output, _ = process.communicate()
        return None, output


def stop(process: subprocess.Popen) -> None:
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGKILL)
    process.communicate()


@pytest.mark.slow
@pytest.mark.parametrize("script, args, words", [
    ("predator.sh", ["-r", "__ns:=/pursuit/predator_0", "-p", "id:=0", "-p", "radius:=6.0",
                     "-p", "sight_through_obstacles:=false"],
     "predator_node: parameter radius is 6.0 but the world's is 3.0"),
    ("predator.sh", ["-r", "__ns:=/pursuit/predator_1", "-p", "id:=1", "-p", "n_predators:=3"],
     "predator_node: parameter n_predators is 3 but the world's is 2"),
    ("coordinator.sh", ["-r", "__ns:=/pursuit", "-p", "seed:=0"],
     "coordinator_node: parameter seed is 0 but the world's is 4"),
])
def test_a_node_that_disagrees_exits_with_one_line(script, args, words):
    world = start("world.sh", "--ros-args", "-r", "__ns:=/pursuit", *WORLD_ARGS)
    try:
        status, output = finish(start(script, "--ros-args", *args), 60.0)
    finally:
        stop(world)
    lines = [line for line in output.splitlines() if line.strip()]
    assert status == 2, output
    assert len(lines) == 1 and lines[0].startswith(words), output  # no [FATAL], no stack


def wait_for_node(context, name: str, process: subprocess.Popen, timeout: float) -> bool:
    """Whether the node ``name`` (namespace/name) joined the graph while ``process`` runs."""
    probe = Node("probe", context=context)
    try:
        end = time.monotonic() + timeout
        while time.monotonic() < end and process.poll() is None:
            names = {f"{ns.rstrip('/')}/{n}" for n, ns in probe.get_node_names_and_namespaces()}
            if name in names:
                return True
            time.sleep(0.2)
        return False
    finally:
        probe.destroy_node()


@pytest.mark.slow
@pytest.mark.parametrize("script, args, name, sig, ignore_sigint", [
    ("predator.sh", ["--ros-args", "-r", "__ns:=/pursuit/predator_0", "-p", "id:=0"],
     "/pursuit/predator_0/predator", signal.SIGINT, False),
    ("predator.sh", ["--ros-args", "-r", "__ns:=/pursuit/predator_0", "-p", "id:=0"],
     "/pursuit/predator_0/predator", signal.SIGINT, True),
    ("coordinator.sh", ["--ros-args", "-r", "__ns:=/pursuit"], "/pursuit/coordinator",
     signal.SIGTERM, False),
    ("predator_group.sh", ["--ids", "0:2", "--ros-args", "-p", "n_predators:=2"],
     "/pursuit/predator_1/predator", signal.SIGINT, False),
])
def test_a_signal_while_waiting_for_the_graph_stops_the_node_in_one_line(
        ros_context, script, args, name, sig, ignore_sigint):
    """It used to be lost (SIGINT inherited ignored, before rclpy.init), or to stop the
    node silently, or with rclpy's context shut down under it (RCLError)."""
    process = start(script, *args, ignore_sigint=ignore_sigint)
    try:
        assert wait_for_node(ros_context, name, process, 60.0)
        time.sleep(0.5)  # into its spin loop
        os.killpg(process.pid, sig)
        status, output = finish(process, 20.0)
    finally:
        stop(process)
    prog = {"predator.sh": "predator_node", "coordinator.sh": "coordinator_node",
            "predator_group.sh": "predator_group_node"}[script]
    lines = [line for line in output.splitlines() if line.strip()]
    assert status == 0, output
    assert lines == [f"{prog}: stopped by {sig.name}"], output


def test_a_policy_trained_in_another_setting_is_named_once(ros_context, executor):
    """As the headless runner warns: the committed joint policy was trained on the
    paper's 36 x 25 map with 10 robots, this world is 12 x 10 with 2."""
    fake = Node("fake_world", context=ros_context)
    pub = fake.create_publisher(String, "/pursuit/run_config", MAP_QOS)
    pub.publish(String(data=json.dumps({"world": asdict(CONFIG.world)})))
    lone = robot(ros_context, 0)
    for node in (fake, lone):
        executor.add_node(node)
    try:
        assert spin_until(executor, lambda: lone.agreed, 10.0)
        named = {name: (trained, now) for name, trained, now in lone.trained_elsewhere}
        assert named["width"] == (36, 12) and named["n_predators"] == (10, 2)
    finally:
        fake.destroy_node()
        lone.destroy_node()


def test_a_robot_reading_sightings_itself_sizes_its_queue_for_the_worlds_team(ros_context,
                                                                               executor):
    """Without a coordinator a robot reads every robot's sightings; its queue keeps some
    per writer (fan_in_qos), so n_predators taken from the world resizes it."""
    from pursuit_sim.ros_interface import fan_in_qos

    fake = Node("fake_world", context=ros_context)
    pub = fake.create_publisher(String, "/pursuit/run_config", MAP_QOS)
    pub.publish(String(data=json.dumps({"world": {"n_predators": 60}})))
    lone = robot(ros_context, 0, expect_coordinator=False)
    before = lone._direct_sub.qos_profile.depth
    for node in (fake, lone):
        executor.add_node(node)
    try:
        assert spin_until(executor, lambda: lone.agreed, 10.0)
        assert lone.expected_predators == 60
        assert lone._direct_sub.qos_profile.depth == fan_in_qos(60).depth > before
    finally:
        fake.destroy_node()
        lone.destroy_node()
