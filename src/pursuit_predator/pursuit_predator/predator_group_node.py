"""Several robots in one process: PredatorNode instances on one executor, as ROS
composition puts several components in one container.

Every robot keeps its own node, namespace (``<prefix>/predator_<id>``), parameters and
topics, so the graph is the same as with one process per robot; only the process is
shared, and with it the two inputs every robot reads alike (the world state and the
teams with their relayed sightings): one subscription each for the whole process, on a
``predator_group_<first id>`` node, handing the same message to every robot in id order.
With a subscription a robot, fifty robots took and deserialized each of these fifty
times a tick (with 200 robots the relay alone holds 200 sighting arrays).
One rclpy context is one DDS participant, so 200 robots in 4 processes are 4
participants, well under the per-host limit (about 120) that one process per robot
meets. The parameters come from ``--ros-args`` (a ``--params-file`` entry for
``/**/predator`` reaches every robot); the ids from ``--ids``:

    predator_group_node --ids 0:50 --ros-args --params-file params.yaml
    predator_group_node --ids 3,7,9 --ros-args -p n_predators:=10

The process ends when every robot's episode is over (or on Ctrl-C).
"""

from __future__ import annotations

import pursuit_sim.ros_signals  # noqa: F401 - first: notes a signal during the imports

# isort: split
import argparse
import sys

from pursuit_sim.cli import OneLineParser

NODE_NAME = "predator"
EPILOG = """\
ROS arguments follow --ros-args: every robot's parameters (those of predator_node, e.g.
-p n_predators:=10 -p motion:=joint, or --params-file with a /**/predator entry); the id
of each robot comes from --ids. When group processes are started by hand, start the world
with -p robots_per_process:=N (the robots a group holds): it waits for one world_state
reader a process, and otherwise starts only at its startup_timeout.
Parameters: docs/parameters.md; example file: src/pursuit_bringup/config/pursuit_params.yaml.
"""


def parse_ids(text: str) -> list[int]:
    """``A:B`` (A to B-1) or a comma list; ids are distinct integers >= 0."""
    try:
        if ":" in text:
            start, stop = (int(part) for part in text.split(":"))
            ids = list(range(start, stop))
        else:
            ids = [int(part) for part in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"must be A:B or a comma list of integers, got {text!r}") from None
    if not ids or min(ids) < 0 or len(set(ids)) != len(ids):
        raise argparse.ArgumentTypeError(f"needs distinct ids >= 0, got {text!r}")
    return ids


def parse_args(argv: list[str]) -> argparse.Namespace:
    parser = OneLineParser(prog="predator_group_node", description=__doc__.split(
        "\n\n")[0], epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--ids", type=parse_ids, required=True,
                        help="robot ids: A:B (A to B-1) or a comma list")
    parser.add_argument("--prefix", default="/pursuit", help="topic prefix (default /pursuit)")
    return parser.parse_args(argv)


class SharedMaps:
    """The map tables (grid, distances, sight, potential field) of one process, built
    once per map and parameter set: 50 robots on a 64 x 64 map would otherwise hold 50
    copies of a 16-million-entry distance table. Read-only, like the headless runner's
    shared ``MapContext``."""

    def __init__(self) -> None:
        self._built: dict[tuple, tuple] = {}

    def get(self, blocked, topology: str, params) -> tuple:
        from pursuit_sim.grid import Grid

        from .brain import MapContext

        key = (blocked.shape, blocked.tobytes(), topology, params)
        if key not in self._built:
            grid = Grid(blocked, topology).build_tables()  # not in the first ticks
            self._built[key] = (grid, MapContext.build(grid, params))
        return self._built[key]


class SharedInputs:
    """One world-state and one teams subscription for the robots of a process.

    Each message goes to every robot in id order, as the robots' own subscriptions
    would have delivered it; the handlers only read it. The coordinator's liveliness
    and deadline events reach every robot too, so coordinator loss is handled per
    robot exactly as with one process each.
    """

    def __init__(self, node, prefix: str) -> None:
        from pursuit_msgs.msg import TeamAssignmentArray, WorldState
        from rclpy.event_handler import SubscriptionEventCallbacks
        from std_msgs.msg import String

        from pursuit_sim.ros_interface import MAP_QOS, PROTOCOL_QOS, WATCHED_QOS, Topics

        self.node = node
        self.robots: list = []
        self._watchers: list = []  # each robot's SubscriptionEventCallbacks
        topics = Topics(prefix)
        node.create_subscription(String, topics.run_config, self._on_run_config, MAP_QOS)
        node.create_subscription(WorldState, topics.world_state, self._on_state, PROTOCOL_QOS)
        node.create_subscription(
            TeamAssignmentArray, topics.teams, self._on_teams, WATCHED_QOS,
            event_callbacks=SubscriptionEventCallbacks(liveliness=self._on_liveliness,
                                                       deadline=self._on_deadline))

    def join(self, robot) -> None:
        """Take ``robot``'s inputs; its own coordinator-watch callbacks get the events."""
        self.robots.append(robot)
        self.robots.sort(key=lambda r: r.predator_id)
        self._watchers.append(robot._watch_coordinator())

    def _on_run_config(self, message) -> None:
        for robot in self.robots:
            robot._on_run_config(message)

    def _on_state(self, message) -> None:
        for robot in self.robots:
            robot._on_state(message)

    def _on_teams(self, message) -> None:
        for robot in self.robots:
            robot._on_teams(message)

    def _on_liveliness(self, info) -> None:
        for watcher in self._watchers:
            watcher.liveliness(info)

    def _on_deadline(self, info) -> None:
        for watcher in self._watchers:
            watcher.deadline(info)


def make_nodes(ids: list[int], prefix: str, context=None) -> tuple[list, object]:
    """One robot node per id, in ``<prefix>/predator_<id>``, sharing the map tables and
    the common inputs; and the node that holds those inputs' subscriptions."""
    from rclpy.node import Node
    from rclpy.parameter import Parameter

    from .brain import PredatorBrain
    from .predator_node import PredatorNode
    from .qlearning.loader import build_motion

    maps = SharedMaps()
    hub = Node(f"{NODE_NAME}_group_{ids[0]}", namespace=prefix.rstrip("/") or "/",
               context=context)
    inputs = SharedInputs(hub, prefix)

    class GroupedPredatorNode(PredatorNode):
        def _build_brain(self, blocked) -> PredatorBrain:
            grid, shared = maps.get(blocked, self.topology, self.params)
            motion = build_motion(grid, self.policy, learning=self.learn_online)
            return PredatorBrain(self.predator_id, grid, self.params, self.weights, shared,
                                 motion)

        def _subscribe_common(self) -> None:
            inputs.join(self)

    robots = [GroupedPredatorNode(namespace=f"{prefix.rstrip('/')}/predator_{i}",
                                  context=context,
                                  parameter_overrides=[Parameter("id", value=i),
                                                       Parameter("prefix", value=prefix)])
              for i in ids]
    return robots, hub


def spin_group(robots: list, hub=None, period: float = 0.1) -> None:
    """Spin every node on one executor (the first robot's ``executor`` parameter) until
    every robot's episode is over or the context shuts down; a signal or a robot's
    refusal raises between two turns (``ros_interface.stopping``)."""
    import rclpy

    from pursuit_sim.ros_interface import finished_and_exiting, make_executor, stopping

    context = robots[0].context
    executor = make_executor(robots[0].executor_kind, context)
    nodes = [*robots, *([hub] if hub is not None else [])]
    for node in nodes:
        executor.add_node(node)
    try:
        while rclpy.ok(context=context) and not stopping(*robots) and not all(
                finished_and_exiting(n) for n in robots):
            executor.spin_once(timeout_sec=period)
    finally:
        for node in nodes:
            executor.remove_node(node)
        executor.shutdown()


def main(argv: list[str] | None = None) -> int:
    from rclpy.utilities import remove_ros_args

    from pursuit_sim.ros_interface import bad_ros_arguments, run_main
    from pursuit_sim.ros_parameters import built, warn_unknown_parameters

    argv = sys.argv if argv is None else argv
    try:
        plain = remove_ros_args(argv)[1:]
    except RuntimeError as error:  # rcl refuses the ROS arguments
        return bad_ros_arguments("predator_group_node", error)
    args = parse_args(plain)

    def body(nodes: list) -> None:
        robots, hub = built(lambda: make_nodes(args.ids, args.prefix))
        nodes.extend([*robots, hub])
        warn_unknown_parameters(*nodes)
        spin_group(robots, hub)

    return run_main("predator_group_node", body, argv)


if __name__ == "__main__":
    sys.exit(main())
