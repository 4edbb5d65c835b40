"""The coordinator node: team formation on the lockstep tick protocol.

Its side of the protocol (README, "The ROS graph"): on state(t) it learns the online robots and
the captures of the previous tick; once it has every online robot's sightings(t) and
attributes(t) (or at ``input_timeout``) it merges the sightings, forms the teams with
the chosen strategy and publishes teams(t) with the strategy, the rule, its support and
its confidence. The history persists in ``history_path`` across runs when set.
"""

from __future__ import annotations

import pursuit_sim.ros_signals  # noqa: F401 - first: notes a signal during the imports

# isort: split
import sys
from dataclasses import asdict

from pursuit_msgs.msg import (
    AttributeArray,
    SightingArray,
    TeamAssignment,
    TeamAssignmentArray,
    WorldState,
)
from rclpy.node import Node
from std_msgs.msg import Header, String

from pursuit_sim.protocol import Deadline, TickInbox
from pursuit_sim.ros_interface import (
    MAP_QOS,
    PROTOCOL_QOS,
    WATCHED_QOS,
    DropLog,
    Topics,
    declare_executor,
    fan_in_qos,
    finished_and_exiting,
    refuse,
    run_node,
    settle_with_world,
    steady_timer,
)
from pursuit_sim.ros_parameters import (
    ParameterError,
    declare_dataclass,
    declare_value,
    given_parameters,
    with_values,
)
from pursuit_sim.validation import (
    MAX_CELLS,
    Limits,
    check_attributes,
    check_sightings,
    check_world_state,
    state_tick,
)

from .attributes import PredatorAttributes, Team
from .coordinator import Coordinator
from .evaders import EvaderRegistry, EvaderReport, coordinator_rng
from .history import History
from .params import CoordinatorParams


class CoordinatorNode(Node):
    """Forms and publishes the teams of every tick."""

    def __init__(self, **kwargs):
        super().__init__("coordinator", **kwargs)
        self.params = CoordinatorParams(**declare_dataclass(self, CoordinatorParams)).validate()
        self.seed = declare_value(self, "seed", 0, "run seed (the coordinator's own stream)")
        self.topics = Topics(declare_value(self, "prefix", "/pursuit", "topic prefix"))
        self.executor_kind = declare_executor(self)
        self.expected_predators = declare_value(self, "n_predators", 10, "robots in the run")
        if self.expected_predators < 1:
            raise ParameterError(f"parameter n_predators must be >= 1, got "
                                 f"{self.expected_predators}")
        self.input_timeout = declare_value(self, "input_timeout", 2.0,
                                           "s to wait for the robots' inputs before forming")
        self.history_path = declare_value(self, "history_path", "", "history file")
        self.exit_on_finish = declare_value(self, "exit_on_finish", True,
                                            "exit when the world says the episode ended")
        if not self.input_timeout > 0:
            raise ParameterError(f"parameter input_timeout must be > 0, got {self.input_timeout}")
        self.coordinator = Coordinator(self.params, coordinator_rng(self.seed), self._history())
        self.registry = EvaderRegistry()
        self.limits: Limits | None = None  # set by the first world state, with...
        self.topology: str | None = None  # ...the world's topology: later ones must match
        self.n_predators = 0
        self.n_evaders = 0
        self.tick: int | None = None
        self.published_tick: int | None = None
        self.online: list[int] = []
        self.sightings: TickInbox[tuple[list[EvaderReport], SightingArray]] = TickInbox()
        self.attributes: TickInbox[list[PredatorAttributes]] = TickInbox()
        self.deadline = Deadline(self.input_timeout)
        self._drop = DropLog(self.get_logger())
        self.dropped = self._drop.counts  # by reason, for summaries and tests
        self.finished = False
        self.refusal: ParameterError | None = None  # raised by the spin loop (refuse)
        self.agreed = False  # the world's run_config checked (_on_run_config)
        self.taken_from_world: list[str] = []
        self._given = given_parameters(self)
        t = self.topics
        self.teams_pub = None  # created once every input is discovered: robots wait for it
        self.create_subscription(String, t.run_config, self._on_run_config, MAP_QOS)
        self.create_subscription(WorldState, t.world_state, self._on_state, PROTOCOL_QOS)
        self._input_subs: list = []
        self._subscribe_inputs()
        steady_timer(self, 0.05, self._on_timer)

    def _subscribe_inputs(self) -> None:
        """The robots' sightings and attributes, a history deep enough for all of them
        (``fan_in_qos``); again when n_predators is taken from the world (the robots'
        writers are transient_local: the new readers still get what was sent)."""
        for sub in self._input_subs:
            self.destroy_subscription(sub)
        t, every_robot = self.topics, fan_in_qos(self.expected_predators)
        self._input_subs = [
            self.create_subscription(SightingArray, t.sightings, self._on_sightings,
                                     every_robot),
            self.create_subscription(AttributeArray, t.attributes, self._on_attributes,
                                     every_robot)]

    def _on_run_config(self, message: String) -> None:
        """The world's configuration (latched): the run's seed (the coordinator draws its
        own stream from it) and size, if this node was given them, must equal the
        world's, else it refuses in one line before it announces its teams topic; a value
        left unset is taken from the world. The strategy's parameters
        (``CoordinatorParams``) agree the same way when the run's configuration has them
        (the launcher's whole one)."""
        own = {**asdict(self.params), "seed": self.seed, "n_predators": self.expected_predators}
        # Once a tick was formed (a late run_config) nothing can be taken any more.
        settled = settle_with_world(self, message.data, own, frozen=self.tick is not None,
                                    check=lambda values, _run: with_values(self.params, values),
                                    sections=("coordinator",))
        if settled is None:
            return
        _, values, adopted, params = settled
        if set(adopted) - {"n_predators"}:
            self.seed, self.params = values["seed"], params
            self.coordinator = Coordinator(self.params, coordinator_rng(self.seed),
                                           self._history())
        if "n_predators" in adopted:
            self.expected_predators = values["n_predators"]
            self._subscribe_inputs()
        self._announce_if_ready()

    def _history(self) -> History:
        if not self.history_path:
            return History(self.params)
        result = History.load(self.history_path, self.params)
        if result.warning:
            self.get_logger().warning(result.warning)
        return result.history

    # -- inputs ------------------------------------------------------------------------
    def _on_state(self, message: WorldState) -> None:
        reason = state_tick(message.tick, self.tick)
        if reason:
            self._drop(reason, f"world state for tick {message.tick}")
            return
        if self.limits is None:  # the first state: the run's sizes, or a parameter error
            if len(message.predators) != self.expected_predators:
                refuse(self, ParameterError(
                    f"parameter n_predators is {self.expected_predators} but the world's is "
                    f"{len(message.predators)}; set -p n_predators:={len(message.predators)}"))
                return
            self.topology = message.topology
            self.limits = Limits(self.expected_predators, len(message.evaders),
                                 int(message.width), int(message.height))
        invalid = check_world_state(message, self.limits, self.topology)
        if invalid:
            self._drop("invalid", invalid)
            return
        self.n_predators, self.n_evaders = len(message.predators), len(message.evaders)
        if message.finished:
            self._finish(message.tick)
            return
        for evader_id in message.captured_evaders:
            self.coordinator.on_capture(message.tick - 1, int(evader_id))
            self.registry.forget(int(evader_id))
        self.tick = message.tick
        self.online = [p.id for p in message.predators if p.online]
        self.sightings.open(self.tick, self.online)
        self.attributes.open(self.tick, self.online)
        self.deadline.start()
        self._try_form()

    def _on_sightings(self, message: SightingArray) -> None:
        invalid = check_sightings(message, self._limits())
        if invalid:
            self._drop("invalid", invalid)
            return
        reports = []
        for s in message.sightings:
            reports.append(EvaderReport(message.predator_id, s.evader_id, s.evader_type,
                                        (s.cell.x, s.cell.y), s.tick))
        self._offer(self.sightings, message.tick, message.predator_id, (reports, message),
                    "sightings")

    def _on_attributes(self, message: AttributeArray) -> None:
        invalid = check_attributes(message, self._limits())
        if invalid:
            self._drop("invalid", invalid)
            return
        rows = []
        for a in message.attributes:
            rows.append(PredatorAttributes(message.predator_id, a.evader_id, a.force, a.cab,
                                           a.eligibility, a.path_length, a.cost, a.busy))
        self._offer(self.attributes, message.tick, message.predator_id, rows, "attributes")

    def _limits(self) -> Limits:
        """Before the first world state the evader count and the grid are unknown: any
        evader id and cell within the bounds pass (a robot's tick-0 report can arrive
        first; the state then settles them)."""
        if self.limits is not None:
            return self.limits
        side = MAX_CELLS
        return Limits(self.expected_predators, 0, side, side)

    def _offer(self, inbox: TickInbox, tick: int, sender: int, item, what: str) -> None:
        reason = inbox.offer(tick, sender, item, lambda s: 0 <= s < self.expected_predators)
        if reason:
            self._drop(reason, f"{what} for tick {tick} from predator {sender}")
        self._try_form()

    # -- the tick ----------------------------------------------------------------------
    def _try_form(self, timed_out: bool = False) -> None:
        tick = self.tick
        if tick is None or self.published_tick == tick:
            return
        if not timed_out and not (self.sightings.complete and self.attributes.complete):
            return
        self.deadline.stop()
        missing = sorted(self.sightings.missing | self.attributes.missing) if timed_out else []
        if missing:
            self.get_logger().warning(f"tick {tick}: no input from predators {missing} within "
                                      f"{self.input_timeout:g} s; forming teams without them")
        received = [item for _, item in self.sightings.in_order()]
        for reports, _ in received:
            self.registry.merge(reports)
        attributes = {(a.predator_id, a.evader_id): a
                      for _, rows in self.attributes.in_order() for a in rows}
        teams = self.coordinator.step(tick, self.registry.infos(), attributes, self.online)
        for event in self.coordinator.drain_events():  # --log-level debug shows them
            self.get_logger().debug(f"tick {tick}: the team of evader {event.team.evader_id} "
                                    f"{list(event.team.members)} closed at tick {event.tick}: "
                                    f"{event.reason}")
        if self.teams_pub is None:  # the world started without waiting for us
            self.teams_pub = self.create_publisher(TeamAssignmentArray, self.topics.teams,
                                                   WATCHED_QOS)
        self.teams_pub.publish(TeamAssignmentArray(
            header=Header(stamp=self.get_clock().now().to_msg(), frame_id="map"),
            tick=tick, teams=[team_message(t) for t in teams],
            sightings=[message for _, message in received], missing_inputs=missing,
            dropped_messages=self._drop.total))
        self.published_tick = tick

    def _announce_if_ready(self) -> None:
        """Create the teams publisher once this node agrees with the world
        (``_on_run_config``) and the world's state and every robot's sightings
        and attributes publishers are discovered (the robots, and through them the world,
        wait for it before tick 0; see the predator node)."""
        t = self.topics
        if self.teams_pub is not None or not self.agreed or (
                self.count_publishers(t.world_state) < 1
                or self.count_publishers(t.sightings) < self.expected_predators
                or self.count_publishers(t.attributes) < self.expected_predators):
            return
        self.teams_pub = self.create_publisher(TeamAssignmentArray, t.teams, WATCHED_QOS)
        self.get_logger().info(f"coordinator ready: strategy {self.params.strategy}")

    def _on_timer(self) -> None:
        self._announce_if_ready()
        if self.deadline.expired:
            self._try_form(timed_out=True)

    def _finish(self, tick: int) -> None:
        if self.finished:
            return
        self.coordinator.end_episode(tick)
        if self.history_path:
            self.coordinator.history.save(self.history_path)
            self.get_logger().info(f"history saved to {self.history_path}")
        self.finished = True



def team_message(team: Team) -> TeamAssignment:
    return TeamAssignment(evader_id=team.evader_id, evader_type=team.evader_type,
                          members=sorted(int(m) for m in team.members), strategy=team.strategy,
                          rule=team.rule, support=float(team.support),
                          confidence=float(team.confidence), formed_tick=int(team.formed_tick))


def main(argv: list[str] | None = None) -> int:
    return run_node("coordinator_node", CoordinatorNode, finished_and_exiting, argv=argv)


if __name__ == "__main__":
    sys.exit(main())
