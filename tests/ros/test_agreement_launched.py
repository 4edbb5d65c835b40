"""Beside a world given the launcher's whole run_config (run_pursuit.sh's), the robots'
motion, policy and algorithm parameters and the coordinator's strategy parameters agree
with it as the world's own values do; a policy's bytes must be the run's."""

from __future__ import annotations

from dataclasses import replace

import pytest
from graph_helpers import world_parameters
from nav_msgs.msg import OccupancyGrid
from pursuit_msgs.msg import Observation, WorldState
from rclpy.node import Node
from rclpy.parameter import Parameter
from ros_helpers import refusal_against, spin_until
from std_msgs.msg import String

from pursuit_bringup.episode import run_headless
from pursuit_bringup.run_config import RunConfig
from pursuit_coordinator.coordinator_node import CoordinatorNode
from pursuit_predator.predator_node import PredatorNode
from pursuit_predator.qlearning.loader import default_policy_path
from pursuit_predator.qlearning.policy import file_sha256, load_policy
from pursuit_sim.ros_interface import MAP_QOS, PROTOCOL_QOS, stopping
from pursuit_sim.summary import comparable
from pursuit_sim.world_node import WorldNode

pytestmark = pytest.mark.ros

CONFIG = replace(RunConfig().with_world(width=12, height=10, n_predators=2, n_evaders=1,
                                        max_ticks=40, seed=4), motion="joint")
# A non-default setting in every section, so that a node's defaults disagree with it.
LAUNCHED = replace(CONFIG, predator=replace(CONFIG.predator, fallback=False),
                   coordinator=replace(CONFIG.coordinator, team_timeout=40))


def launched_world(context) -> WorldNode:
    """The world as run_pursuit.sh starts it: with the whole run_config."""
    return WorldNode(context=context, namespace="/pursuit",
                     parameter_overrides=world_parameters(LAUNCHED))


def bare_robot(context, predator_id: int, **given) -> PredatorNode:
    """A robot started by hand with its id only (say, to replace one that died)."""
    return PredatorNode(context=context, namespace=f"/pursuit/predator_{predator_id}",
                        parameter_overrides=[Parameter("id", value=predator_id),
                                             *(Parameter(k, value=v) for k, v in given.items())])


def test_nodes_started_with_their_id_only_run_the_launchers_episode(ros_context, executor):
    """A robot's own motion default is greedy and its fallback on, the coordinator's team
    timeout 300: started by hand into a launcher's run they used to run those, while the
    summary's config said joint, no fallback, 40."""
    world = launched_world(ros_context)
    coordinator = CoordinatorNode(context=ros_context, namespace="/pursuit")
    robots = [bare_robot(ros_context, i) for i in range(2)]
    nodes = [world, coordinator, *robots]
    for node in nodes:
        executor.add_node(node)
    try:
        assert spin_until(executor, lambda: world.finished or stopping(*nodes), 90.0)
        assert coordinator.params == LAUNCHED.coordinator
        assert sorted(coordinator.taken_from_world) == ["n_predators", "seed", "team_timeout"]
        for r in robots:
            assert (r.motion, r.params, r.policy is not None) == ("joint", LAUNCHED.predator,
                                                                  True)
            assert sorted(r.taken_from_world) == ["fallback", "motion", "n_predators"]
        summary = world.summary()
        assert summary["policy_sha256"] == file_sha256(default_policy_path("joint"))
        assert comparable(summary) == comparable(run_headless(LAUNCHED))
    finally:
        for node in nodes:
            node.destroy_node()


def test_a_robot_restarted_mid_run_waits_for_the_run_config_before_it_senses(ros_context,
                                                                           executor):
    """A restarted robot gets the recent states replayed (transient_local), maybe before
    the latched run_config: sensing at once froze its own defaults (greedy motion), and
    the run_config that followed was refused."""
    world = launched_world(ros_context)
    robots = [bare_robot(ros_context, i) for i in range(2)]
    coordinator = CoordinatorNode(context=ros_context, namespace="/pursuit")
    probe = Node("probe", context=ros_context)
    seen: dict = {}
    for topic, kind, qos in (("/pursuit/map", OccupancyGrid, MAP_QOS),
                             ("/pursuit/world_state", WorldState, PROTOCOL_QOS),
                             ("/pursuit/predator_1/observation", Observation, PROTOCOL_QOS),
                             ("/pursuit/run_config", String, MAP_QOS)):
        probe.create_subscription(kind, topic, lambda m, t=topic: seen.__setitem__(t, m), qos)
    nodes = [world, coordinator, *robots, probe]
    for node in nodes:
        executor.add_node(node)
    late = None
    try:
        def at_tick_3() -> bool:
            state, obs = seen.get("/pursuit/world_state"), seen.get(
                "/pursuit/predator_1/observation")
            return bool(state and obs and state.tick >= 3 and obs.tick == state.tick)
        assert spin_until(executor, at_tick_3, 60.0)
        late = bare_robot(ros_context, 1, exit_on_finish=False)  # not spinning: fed by hand
        late._on_map(seen["/pursuit/map"])
        late._on_state(seen["/pursuit/world_state"])
        late._on_observation(seen["/pursuit/predator_1/observation"])
        assert late.sensed_tick is None  # not before the run's settings
        late._on_run_config(seen["/pursuit/run_config"])
        assert late.refusal is None, late.refusal
        assert (late.motion, late.sensed_tick) == ("joint", seen["/pursuit/world_state"].tick)
    finally:
        for node in [*nodes, *([late] if late is not None else [])]:
            node.destroy_node()


@pytest.mark.parametrize("given, words", [
    ({"motion": "greedy"}, "parameter motion is greedy but the world's is joint"),
    ({"fallback": True}, "parameter fallback is true but the world's is false"),
    ({"policy_file": "/nowhere/p.json.gz"},
     "parameter policy_file: policy file /nowhere/p.json.gz: not found"),
])
def test_a_robot_given_another_motion_or_algorithm_refuses(ros_context, executor, given,
                                                           words):
    world, bad = launched_world(ros_context), bare_robot(ros_context, 0, **given)
    refusal = refusal_against(executor, world, bad)
    assert refusal is not None
    assert str(refusal).startswith(words), refusal
    assert bad.action_pub is None


def test_a_coordinator_given_another_strategy_setting_refuses(ros_context, executor):
    world = launched_world(ros_context)
    bad = CoordinatorNode(context=ros_context, namespace="/pursuit",
                          parameter_overrides=[Parameter("team_timeout", value=300)])
    refusal = refusal_against(executor, world, bad)
    assert refusal is not None
    assert str(refusal).startswith("parameter team_timeout is 300 but the world's "
                                       "is 40"), refusal
    assert bad.teams_pub is None


def test_a_robot_whose_policy_is_not_the_runs_refuses(ros_context, executor, tmp_path):
    """Another version of the file on the robot's host (its committed policy, or its own
    path to "the same" file): a run whose robots ran different tables is refused, not
    recorded as the run's policy."""
    other = load_policy(default_policy_path("joint"), learner="joint")
    other.training = {**other.training, "note": "retrained elsewhere"}
    path = tmp_path / "joint.json.gz"
    other.save(path)
    world = launched_world(ros_context)
    bad = bare_robot(ros_context, 0, policy_file=str(path))
    refusal = refusal_against(executor, world, bad)
    assert refusal is not None
    assert str(refusal).startswith(f"parameter policy_file: policy file {path} "
                                       f"here (sha256 {file_sha256(path)[:16]}) is not "
                                       "the run's policy"), refusal
    assert bad.action_pub is None


def test_a_robot_given_its_own_path_to_the_runs_policy_joins(ros_context, executor,
                                                              tmp_path):
    """Paths differ between hosts; the bytes decide."""
    copy = tmp_path / "copy.json.gz"
    copy.write_bytes(default_policy_path("joint").read_bytes())
    world = launched_world(ros_context)
    good = bare_robot(ros_context, 0, policy_file=str(copy))
    for node in (world, good):
        executor.add_node(node)
    try:
        assert spin_until(executor, lambda: good.agreed or good.refusal is not None, 30.0)
        assert good.refusal is None and (good.motion, good.policy_file) == ("joint", str(copy))
    finally:
        world.destroy_node()
        good.destroy_node()


def test_a_run_config_policy_this_robot_cannot_load_refuses(ros_context, executor, tmp_path):
    """The world's policy_file is a path on the launcher's host."""
    missing = replace(LAUNCHED, policy_file=str(tmp_path / "elsewhere.json.gz"))
    world = WorldNode(context=ros_context, namespace="/pursuit",
                      parameter_overrides=world_parameters(missing))
    bad = bare_robot(ros_context, 0)
    refusal = refusal_against(executor, world, bad)
    assert refusal is not None
    assert str(refusal).startswith("parameter policy_file: "), refusal
    assert "elsewhere.json.gz" in str(refusal)
    assert bad.action_pub is None


def test_a_robot_that_has_not_agreed_still_ends_on_the_final_state(ros_context):
    """A state held for the agreement (a run_config that never comes: a world of another
    build, a test double) must not keep the robot running past the episode."""
    import numpy as np

    from pursuit_sim.grid import Grid
    from pursuit_sim.ros_world_messages import occupancy_grid

    lone = bare_robot(ros_context, 0)
    try:
        lone._on_map(occupancy_grid(Grid(np.zeros((10, 12), bool), "torus"),
                                    lone.get_clock().now().to_msg()))
        assert lone.brain is not None and not lone.agreed
        lone._on_state(WorldState(tick=5, width=12, height=10, topology="torus",
                                  finished=True))
        assert lone.finished and lone.sensed_tick is None
    finally:
        lone.destroy_node()
