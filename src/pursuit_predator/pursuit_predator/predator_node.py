"""The predator node: one robot's ``PredatorBrain`` on the lockstep tick protocol.

Its side of the protocol (README, "The ROS graph"): on state(t) and its observation(t) it
senses and publishes sightings(t) and attributes(t); once it has teams(t) and every
online robot's sightings(t) (relayed by the coordinator inside teams(t), or read from
the shared topic when running without one; or at ``input_timeout``) it decides and
publishes
action(t). It runs in its own namespace (``/pursuit/predator_<id>``); broadcasts go to
the shared topics under the prefix. Messages naming an unknown robot or evader, or a
tick from the past or the future, are dropped and counted, never a crash.
"""

from __future__ import annotations

import pursuit_sim.ros_signals  # noqa: F401 - first: notes a signal during the imports

# isort: split
import sys

from nav_msgs.msg import OccupancyGrid
from pursuit_msgs.msg import (
    AttributeArray,
    EvaderAttributes,
    Observation,
    PredatorAction,
    Sighting,
    SightingArray,
    TeamAssignmentArray,
    WorldState,
)
from rclpy.node import Node
from std_msgs.msg import Header, String

from pursuit_sim.grid import Grid
from pursuit_sim.protocol import Deadline, TickInbox
from pursuit_sim.ros_interface import (
    MAP_QOS,
    PROTOCOL_QOS,
    WATCHED_QOS,
    DropLog,
    finished_and_exiting,
    from_cell,
    run_node,
    steady_timer,
    to_cell,
)
from pursuit_sim.ros_parameters import ParameterError, given_parameters
from pursuit_sim.ros_world_messages import blocked_from_occupancy
from pursuit_sim.validation import (
    Limits,
    check_occupancy,
    state_tick,
)

from .brain import PredatorBrain
from .memory import Sighting as CoreSighting
from .qlearning.loader import build_motion
from .ros_predator_faults import PredatorFaults
from .ros_robot_agreement import RobotAgreement
from .ros_robot_inputs import COORDINATOR, RobotInputs
from .ros_robot_parameters import declare_robot


class PredatorNode(RobotAgreement, RobotInputs, PredatorFaults, Node):
    """One robot: senses, broadcasts, waits for teams, acts."""

    def __init__(self, **kwargs):
        super().__init__("predator", **kwargs)
        p = declare_robot(self)
        self.predator_id, self.params, self.weights, self.topics = (
            p.predator_id, p.params, p.weights, p.topics)
        self.motion, self.policy_file = p.motion.motion, p.motion.policy_file
        self.policy, self.learn_online = p.motion.policy, p.motion.learn_online
        self.executor_kind, self.topology = p.executor_kind, p.topology
        self.expected_predators, self.input_timeout = p.expected_predators, p.input_timeout
        self.expect_coordinator, self.exit_on_finish = p.expect_coordinator, p.exit_on_finish
        self.brain: PredatorBrain | None = None
        self.n_predators = 0
        self.n_evaders = 0
        self.state: WorldState | None = None
        self.observations: dict[int, Observation] = {}
        self.sensed_tick: int | None = None
        self.acted_tick: int | None = None
        self.online: list[int] = []
        self.sightings: TickInbox[list[CoreSighting]] = TickInbox()
        self.teams_inbox: TickInbox[dict[int, tuple[int, ...]]] = TickInbox()
        self.teams: dict[int, tuple[int, ...]] = {}
        self.deadline = Deadline(self.input_timeout)
        self._drop = DropLog(self.get_logger())
        self.dropped = self._drop.counts  # by reason, for summaries and tests
        self.limits: Limits | None = None  # set by the first world state
        self._init_faults()
        self.finished = False
        self.refusal: ParameterError | None = None  # raised by the spin loop (refuse)
        self.agreed = False  # the world's run_config checked (RobotAgreement)
        self.taken_from_world: list[str] = []
        self.trained_elsewhere: list[tuple] = []  # (setting, trained, this run's) of the policy
        self._given = given_parameters(self)
        self._blocked = None  # the map, kept for a rebuild once the world's values are in
        self.early_state: WorldState | None = None  # the latest one before the agreement
        self._make_endpoints()
        steady_timer(self, 0.05, self._on_timer)

    def _make_endpoints(self) -> None:
        t, i = self.topics, self.predator_id
        self.sightings_pub = self.create_publisher(SightingArray, t.sightings, PROTOCOL_QOS)
        self.attributes_pub = self.create_publisher(AttributeArray, t.attributes, PROTOCOL_QOS)
        self.action_pub = None  # created once the brain is ready: the world waits for it
        self.create_subscription(OccupancyGrid, t.map, self._on_map, MAP_QOS)
        self.create_subscription(Observation, t.observation(i), self._on_observation,
                                 PROTOCOL_QOS)
        if not self.expect_coordinator:  # else the coordinator relays them with the teams
            self._direct_sightings(True)
        self._subscribe_common()

    def _subscribe_common(self) -> None:
        """The inputs every robot reads alike: the world state and the teams (with the
        relayed sightings). Robots that share a process share these two subscriptions
        (``predator_group_node``): each message is then taken once, not once a robot."""
        t = self.topics
        self.create_subscription(String, t.run_config, self._on_run_config, MAP_QOS)
        self.create_subscription(WorldState, t.world_state, self._on_state, PROTOCOL_QOS)
        self.create_subscription(TeamAssignmentArray, t.teams, self._on_teams, WATCHED_QOS,
                                 event_callbacks=self._watch_coordinator())

    # -- inputs ------------------------------------------------------------------------
    def _on_map(self, message: OccupancyGrid) -> None:
        """Build the brain (its tables take a while) before announcing the action
        topic: the world starts tick 0 only once every robot's action publisher exists,
        so no robot is still busy building when the first tick arrives."""
        if self.brain is not None:
            return
        invalid = check_occupancy(message)
        if invalid:
            self._drop("invalid", f"map: {invalid}")
            return
        try:
            blocked = blocked_from_occupancy(message)
        except ValueError as error:
            self._drop("invalid", f"map: {error}")
            return
        self._blocked = blocked
        self.brain = self._build_brain(blocked)
        self._announce_if_ready()

    def _build_brain(self, blocked) -> PredatorBrain:
        """This robot's brain for the map (``predator_group_node`` shares the map's
        tables among the robots of one process)."""
        grid = Grid(blocked, self.topology).build_tables()  # not in the first ticks
        motion = build_motion(grid, self.policy, learning=self.learn_online)
        return PredatorBrain(self.predator_id, grid, self.params, self.weights,
                             motion=motion)

    def _announce_if_ready(self) -> None:
        """Create the action publisher once this robot sees every input it waits for.

        Its parameters must agree with the world's first (``_on_run_config``). Its
        inputs: the world's state and its observation, the coordinator's teams
        (which relay every robot's sightings; without a coordinator, the ``n_predators``
        sightings publishers themselves), and its own sightings must reach their
        readers. DDS discovery is each
        participant's own view and takes a while on a loaded machine, and the world
        starts tick 0 only when every robot's action publisher exists; so announcing
        late, not early, is what keeps the first tick from timing out.
        """
        if self.action_pub is not None or self.brain is None or not self.agreed:
            return
        t = self.topics
        direct = not self.expect_coordinator
        readers = self.expected_predators if direct else 1  # every robot, or the relay
        if (self.count_publishers(t.world_state) < 1
                or self.count_publishers(t.observation(self.predator_id)) < 1
                or (direct and self.count_publishers(t.sightings) < self.expected_predators)
                or self.sightings_pub.get_subscription_count() < readers
                or (self.expect_coordinator and (
                    self.count_publishers(t.teams) < 1
                    or self.attributes_pub.get_subscription_count() < 1))):
            return
        self.action_pub = self.create_publisher(PredatorAction, t.action(self.predator_id),
                                                WATCHED_QOS)
        grid = self.brain.grid
        self.get_logger().info(f"predator {self.predator_id} ready on a "
                               f"{grid.width}x{grid.height} {grid.topology} map")

    def _on_state(self, message: WorldState) -> None:
        if self.brain is None:
            self._drop("early", f"world state for tick {message.tick} before the map")
            return
        if not self.agreed:
            # The run's settings first (``_on_run_config`` then hands this on): a robot
            # restarted mid-run gets the recent states replayed, maybe before the latched
            # run_config, and checking or sensing one with its own defaults (10 robots,
            # greedy motion) refused the run it came to join. The final state still ends it.
            self.finished = self.finished or bool(message.finished)
            self.early_state = message
            return
        reason = state_tick(message.tick, None if self.state is None else self.state.tick)
        if reason:
            self._drop(reason, f"world state for tick {message.tick}")
            return
        if not self._matches_world(message):
            return
        if message.finished:
            self.finished = True
            return
        self.state = message
        self._try_sense()

    # -- the tick ----------------------------------------------------------------------
    def _try_sense(self) -> None:
        state = self.state
        if state is None or self.brain is None or self.sensed_tick == state.tick:
            return
        observation = self.observations.get(state.tick)
        if observation is None:
            return
        tick, grid = state.tick, self.brain.grid
        for evader_id in state.captured_evaders:
            self.brain.record_capture(int(evader_id), tick - 1)
        cells = [from_cell(p.cell, grid.width, grid.height) for p in state.predators]
        seen = [(e.id, e.type, from_cell(e.cell, grid.width, grid.height))
                for e in observation.evaders]
        if None in cells or any(c is None for _, _, c in seen):
            self._drop("invalid", f"cells outside the grid in tick {tick}")
            return
        own = self.brain.observe(tick, cells, seen)
        attributes = self.brain.attributes(tick)
        self.sensed_tick = tick
        self.online = [p.id for p in state.predators if p.online]
        self.sightings.open(tick, self.online)
        self.sightings.offer(tick, self.predator_id, own, lambda s: True)  # never read back
        self._direct_sightings(self._reads_sightings_directly())
        self.teams_inbox.open(tick, {COORDINATOR} if self._coordinator_alive() else set())
        header = self._header()
        self.sightings_pub.publish(SightingArray(
            header=header, tick=tick, predator_id=self.predator_id,
            sightings=[Sighting(evader_id=s.evader_id, evader_type=s.evader_type,
                                cell=to_cell(s.cell, grid.width), tick=s.tick) for s in own]))
        self.attributes_pub.publish(AttributeArray(
            header=header, tick=tick, predator_id=self.predator_id,
            attributes=[self._attribute_message(a) for a in attributes]))
        self.deadline.start()
        self._try_act()

    def _header(self) -> Header:
        return Header(stamp=self.get_clock().now().to_msg(), frame_id="map")

    def _attribute_message(self, a) -> EvaderAttributes:
        """Attributes are for remembered evaders, so the memory knows the type."""
        kind = self.brain.memory.get(a.evader_id).evader_type
        return EvaderAttributes(evader_id=a.evader_id, evader_type=kind, force=float(a.force),
                                cab=float(a.cab), eligibility=float(a.eli),
                                path_length=int(a.path_length), cost=float(a.cost),
                                busy=bool(a.busy))

    def _try_act(self, timed_out: bool = False) -> None:
        tick = self.sensed_tick
        if tick is None or self.acted_tick == tick:
            return
        if not timed_out and not (self.sightings.complete and self.teams_inbox.complete):
            return
        self.deadline.stop()
        if timed_out:
            self.get_logger().warning(
                f"tick {tick}: no input from {sorted(self.sightings.missing)} "
                f"{'and the coordinator ' if not self.teams_inbox.complete else ''}"
                f"within {self.input_timeout:g} s; acting on what arrived")
        for _, sightings in self.sightings.in_order():
            self.brain.merge_sightings(sightings)
        if COORDINATOR in self.teams_inbox.items:
            self.teams = dict(self.teams_inbox.items[COORDINATOR])
        action, target = self.brain.decide(tick, self.teams)
        team_of = next((e for e, m in sorted(self.teams.items()) if self.predator_id in m), -1)
        message = PredatorAction(header=self._header(), tick=tick,
                                 predator_id=self.predator_id, action=int(action),
                                 has_target=target is not None, team_evader_id=team_of,
                                 partial_input=timed_out,
                                 dropped_messages=self._drop.total)
        if target is not None:
            message.target = to_cell(target, self.brain.grid.width)
        if self.action_pub is None:  # the world started without waiting for us
            self.action_pub = self.create_publisher(
                PredatorAction, self.topics.action(self.predator_id), WATCHED_QOS)
        self.action_pub.publish(message)
        self.acted_tick = tick

    def _on_timer(self) -> None:
        self._announce_if_ready()
        if self.deadline.expired:
            self._try_act(timed_out=True)


def main(argv: list[str] | None = None) -> int:
    return run_node("predator_node", PredatorNode, finished_and_exiting, argv=argv)


if __name__ == "__main__":
    sys.exit(main())
