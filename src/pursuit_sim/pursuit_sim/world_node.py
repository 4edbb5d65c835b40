"""The world node: runs the ROS-free ``World`` in lockstep with the robots.

Its side of the tick protocol (README, "The ROS graph"): publish state(t) and each robot's
observation(t); wait for every online robot's action(t) and the coordinator's teams(t),
each wait bounded by ``action_timeout``; a missing action means stay, and a robot that
misses ``offline_after`` ticks in a row is marked offline. Then step the world, publish
the captures, and open tick t+1. At the end it publishes a final state with
``finished``, writes ``summary.json`` (``summary_path``) and exits.

SIGINT or SIGTERM ends the episode early, at the next tick boundary (the open tick is
finished as usual, so what was played is a prefix of the full episode): the same final
state, so every robot, the coordinator and the recorder stop as at a normal end, and a
summary marked ``"interrupted": true``. Before tick 0 there is no episode: the node
exits without a summary. A second signal stops it at once (the open tick can wait up to
``action_timeout`` for robots that are gone).
"""

from __future__ import annotations

from . import ros_signals  # noqa: F401 - first: notes a signal during the imports

# isort: split
import json
import sys
import time
from dataclasses import asdict

from nav_msgs.msg import OccupancyGrid
from pursuit_msgs.msg import CaptureEvent, Observation, PredatorAction, TeamAssignmentArray
from pursuit_msgs.msg import WorldState as WorldStateMsg
from rclpy.node import Node
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from . import ros_world_messages as wm
from .config import WorldConfig
from .metrics import EpisodeMetrics
from .protocol import Deadline, MissedTicks, TickInbox
from .ros_interface import (
    MAP_QOS,
    MARKERS_QOS,
    PROTOCOL_QOS,
    WATCHED_QOS,
    DropLog,
    Topics,
    declare_executor,
    run_main,
    spin_until,
    steady_timer,
    teams_from_message,
)
from .ros_markers import MarkerBoard
from .ros_parameters import (
    ParameterError,
    built,
    declare_dataclass,
    declare_value,
    warn_unknown_parameters,
)
from .ros_world_ending import WorldEnding, stop_on_signals
from .ros_world_faults import COORDINATOR_KEY, WorldFaults
from .ros_world_startup import WorldStartup
from .summary import DropTally
from .validation import Limits, check_action, check_teams
from .world import World

COORDINATOR = 0  # the one sender of the teams inbox


class WorldNode(WorldStartup, WorldEnding, WorldFaults, Node):
    """The world of one episode, stepped by the robots' actions."""

    def __init__(self, **kwargs):
        super().__init__("world", **kwargs)
        self.config = WorldConfig(**declare_dataclass(self, WorldConfig)).validate()
        self.topics = Topics(declare_value(self, "prefix", "/pursuit", "topic prefix"))
        self.executor_kind = declare_executor(self)
        self.action_timeout = self._positive("action_timeout", 5.0)
        self.startup_timeout = self._positive("startup_timeout", 60.0)
        self.start_grace = declare_value(self, "start_grace", 0.5, "s after discovery")
        self.offline_after = declare_value(self, "offline_after", 3, "missed ticks")
        self.expect_coordinator = declare_value(self, "expect_coordinator", True,
                                                "wait for the coordinator's teams each tick")
        self.wait_for_recorder = declare_value(self, "wait_for_recorder", False,
                                               "start only once the recorder listens")
        self.summary_path = self._new_summary_path(
            declare_value(self, "summary_path", "", "summary.json path"))
        self.run_config = self._run_config(declare_value(self, "run_config", "", "JSON"))
        self.tick_period = declare_value(self, "tick_period", 0.0, "min s per tick")
        self.frame_id = declare_value(self, "frame_id", "map", "frame of the map, states, markers")
        self.markers_hz = declare_value(self, "markers_hz", 10.0, "RViz markers per second")
        self._markers_time = -1e9
        # Robots grouped into processes (predator_group_node) read the world state through
        # one subscription a process: the start waits for that many readers, not one a robot.
        self.robots_per_process = declare_value(self, "robots_per_process", 1,
                                                "robots a process (predator_group_node)")
        if self.offline_after < 1:
            raise ParameterError(f"parameter offline_after must be >= 1, got {self.offline_after}")
        if self.robots_per_process < 1:
            raise ParameterError(f"parameter robots_per_process must be >= 1, got "
                                 f"{self.robots_per_process}")
        self.world = World(self.config)
        self.world.grid.build_tables()  # at start-up, not in the first ticks
        self.metrics = EpisodeMetrics.for_config(self.config)
        self.grid = self.world.grid
        self.marker_board = MarkerBoard(self.grid, self.frame_id)
        self.missed = MissedTicks(self.offline_after)
        self.missed_actions = 0
        self.limits = Limits(self.config.n_predators, self.config.n_evaders,
                             self.grid.width, self.grid.height)
        self._init_faults()
        self._drop = DropLog(self.get_logger())
        self.dropped = self._drop.counts  # by reason, for summaries and tests
        self.node_drops = DropTally()  # the robots' and the coordinator's own counts
        self.actions: TickInbox[int] = TickInbox()
        self.teams_inbox: TickInbox[dict[int, tuple[int, ...]]] = TickInbox(frozenset({0}))
        self.teams: dict[int, tuple[int, ...]] = {}
        self.captured: list[int] = []
        self.deadline = Deadline(self.action_timeout)
        self.phase = "discovery"
        self.finished = False
        self.stop_requested: str | None = None  # the signal that asked to end early
        self.interrupted = False  # the episode ended at stop_requested, before its end
        self.stopped_before_start = False  # stop_requested before tick 0: no episode
        self.stop_now = False  # a second signal: no waiting for the tick boundary
        self._nobody_said = False  # the "no robot is online" warning is out
        self._ready_since: float | None = None
        self._started = self._now()
        self._last_tick_time = 0.0
        self._first_tick_time: float | None = None
        self._end_time: float | None = None
        self._make_endpoints()
        steady_timer(self, 0.01, self._on_timer)
        self.get_logger().info(
            f"world {self.config.width}x{self.config.height} {self.config.topology}, "
            f"{self.config.n_predators} predators, {self.config.n_evaders} evaders, "
            f"seed {self.config.seed}; waiting for the robots")

    # -- set-up ------------------------------------------------------------------------
    def _positive(self, name: str, default: float) -> float:
        value = declare_value(self, name, default, "seconds")
        if not value > 0:
            raise ParameterError(f"parameter {name} must be > 0, got {value}")
        return value

    def _run_config(self, text: str) -> dict:
        own = {**asdict(self.config), "evader_types": list(self.config.resolved_evader_types())}
        if not text:
            return {"world": own}
        try:
            data = json.loads(text)
        except json.JSONDecodeError as error:
            raise ParameterError(f"parameter run_config is not JSON: {error}") from None
        world = dict(data.get("world", {}))
        world["evader_types"] = tuple(world.get("evader_types", ()))
        if WorldConfig(**world).validate() != WorldConfig(
                **{**own, "evader_types": tuple(own["evader_types"])}):
            raise ParameterError("parameter run_config: its world section differs from "
                                 "this node's world parameters")
        return data

    def _make_endpoints(self) -> None:
        t, n = self.topics, self.config.n_predators
        self.map_pub = self.create_publisher(OccupancyGrid, t.map, MAP_QOS)
        self.state_pub = self.create_publisher(WorldStateMsg, t.world_state, PROTOCOL_QOS)
        self.capture_pub = self.create_publisher(CaptureEvent, t.captures, PROTOCOL_QOS)
        self.marker_pub = self.create_publisher(MarkerArray, t.markers, MARKERS_QOS)
        self.obs_pubs = [self.create_publisher(Observation, t.observation(i), PROTOCOL_QOS)
                         for i in range(n)]
        for i in range(n):
            self.create_subscription(PredatorAction, t.action(i),
                                     lambda m, i=i: self._on_action(i, m), WATCHED_QOS,
                                     event_callbacks=self._watch(i))
        self.create_subscription(TeamAssignmentArray, t.teams, self._on_teams, WATCHED_QOS,
                                 event_callbacks=self._watch(COORDINATOR_KEY))
        self.map_pub.publish(wm.occupancy_grid(self.grid, self._stamp(), self.frame_id))
        # The run's configuration, latched, so a bag holds all a replay's summary needs.
        self.config_pub = self.create_publisher(String, self._run_config_topic, MAP_QOS)
        self.config_pub.publish(String(data=json.dumps(self.run_config)))

    @property
    def _run_config_topic(self) -> str:
        return f"{self.topics.prefix}/run_config"

    # -- the tick ----------------------------------------------------------------------
    def _begin_tick(self) -> None:
        world = self.world
        tick = world.tick
        self._rejoin()
        expected = self._expected_robots()
        self._say_if_nobody_answers(tick, expected)
        self.actions.open(tick, expected)
        self.teams_inbox.open(tick, {COORDINATOR} if self._coordinator_expected() else set())
        stamp = self._stamp()
        self.state_pub.publish(self._state_message(stamp))
        width = self.grid.width
        for i in range(self.config.n_predators):
            seen = world.observe(i)
            self.obs_pubs[i].publish(wm.observation(tick, i, seen, width, stamp, self.frame_id))
        self._publish_markers(stamp)
        self.phase = "acting"
        if self._first_tick_time is None:
            self._first_tick_time = self._now()
        self.deadline.start()
        self._last_tick_time = self._now()

    def _say_if_nobody_answers(self, tick: int, expected: list[int]) -> None:
        """Once each time every robot is offline or gone: the ticks go on at one
        ``action_timeout`` each (a robot may rejoin, and the evaders still move), which
        looked like a hang (46 ticks took 226 s after a walk-through killed them all)."""
        nobody = not expected and self.config.n_predators > 0
        if nobody and not self._nobody_said:
            self.get_logger().warning(
                f"tick {tick}: no robot is online; each tick now waits out its timeouts "
                f"(up to action_timeout={self.action_timeout:g} s) for one to rejoin")
        self._nobody_said = nobody

    def _publish_markers(self, stamp, force: bool = False) -> None:
        """RViz markers, at most ``markers_hz`` times a second (building them costs more
        than the rest of the world's tick, and a viewer needs no more), and only while
        someone reads them (RViz, the recorder): a viewer that joins later gets the
        next redraw, a tenth of a second on; the final picture is always published."""
        now = self._now()
        if not force and (self.markers_hz <= 0 or now - self._markers_time < 1.0 / self.markers_hz
                          or self.marker_pub.get_subscription_count() == 0):
            return
        self._markers_time = now
        world = self.world
        captured_at = {e.evader_id: e.tick for e in self.metrics.captures}
        self.marker_pub.publish(self.marker_board.markers(
            stamp, world.predator_cells, world.online, world.evader_cells,
            world.evader_types, self.teams, captured_at))

    def _state_message(self, stamp, finished: bool = False) -> WorldStateMsg:
        w = self.world
        missed = [self.missed.count(i) for i in range(self.config.n_predators)]
        return wm.world_state(w.tick, self.grid, w.predator_cells, w.online, missed,
                              w.evader_cells, w.evader_types, len(self.metrics.captures),
                              self.captured, stamp, self.frame_id, finished,
                              finished and self.metrics.censored)

    def _on_action(self, topic_id: int, message: PredatorAction) -> None:
        invalid = check_action(message, topic_id, self.limits)
        if invalid:
            self._drop("invalid", invalid)
            return
        self._note_offline_answer(topic_id, message.tick)
        self.node_drops.note(f"predator_{topic_id}", message.dropped_messages)
        reason = self.actions.offer(message.tick, topic_id, int(message.action),
                                    lambda s: 0 <= s < self.config.n_predators)
        if reason:
            self._drop(reason, f"action for tick {message.tick} from predator {topic_id}")
        else:
            self.marker_board.note_action(topic_id, message)
            if message.partial_input:  # the robot's input timeout: a trajectory may differ
                self._event("partial_input", topic_id)
        self._maybe_step()

    def _on_teams(self, message: TeamAssignmentArray) -> None:
        invalid = check_teams(message, self.limits)
        if invalid:
            self._drop("invalid", invalid)
            return
        self.node_drops.note("coordinator", message.dropped_messages)
        teams = teams_from_message(message)
        reason = self.teams_inbox.offer(message.tick, COORDINATOR, teams, lambda s: True)
        if reason:
            self._drop(reason, f"teams for tick {message.tick}")
        else:
            self.marker_board.note_teams(message)
            if message.missing_inputs:  # the coordinator's input timeout
                self._event("teams_without_inputs", [int(m) for m in message.missing_inputs])
        self._maybe_step()

    def _maybe_step(self) -> None:
        if self.phase == "acting" and self.actions.complete and self.teams_inbox.complete:
            self._finish_tick()

    def _on_timer(self) -> None:
        if self.stop_requested and self.phase == "discovery":
            self.get_logger().info(f"{self.stop_requested} before tick 0: no episode, no "
                                   f"summary")
            self.phase = "stopped"
            self.stopped_before_start = True
        elif self.stop_requested and self.phase == "waiting":
            self._finish_episode()
        elif self.phase == "discovery":
            self._wait_for_graph()
        elif self.phase == "acting" and self.deadline.expired:
            self._finish_tick()
        elif self.phase == "waiting" and self._now() - self._last_tick_time >= self.tick_period:
            self._begin_tick()

    def _finish_tick(self) -> None:
        self.deadline.stop()
        for i in sorted(self.actions.missing):
            self.missed_actions += 1
            if self.missed.missed_one(i):
                self.world.set_online(i, False)
                self._event("offline", i)
                self.get_logger().warning(
                    f"predator {i} missed {self.offline_after} ticks in a row: offline")
        for i in self.actions.items:
            self.missed.answered(i)
        self._mark_lost_offline()
        if COORDINATOR in self.teams_inbox.items:
            self.teams = dict(self.teams_inbox.items[COORDINATOR])
        elif COORDINATOR in self.teams_inbox.senders:
            self.get_logger().warning(f"no teams for tick {self.world.tick}; keeping the last")
        result = self.world.step(dict(self.actions.items), self.teams)
        if result.invalid and not self.metrics.invalid_actions:
            self.get_logger().warning(
                f"tick {result.tick - 1}: predators {list(result.invalid)} moved into an "
                f"obstacle or off the grid (they stay); further ones are counted")
        self.metrics.record(result)
        stamp = self._stamp()
        self.captured = [e.evader_id for e in result.captures]
        for event in result.captures:
            self.capture_pub.publish(wm.capture_event(event, self.grid.width, stamp,
                                                      self.frame_id))
        if self.metrics.done or self.stop_requested:
            self._finish_episode()
        elif self.tick_period > 0:
            self.phase = "waiting"
        else:
            self._begin_tick()

    def _on_liveliness(self, key, alive_count: int) -> None:
        """``WorldFaults``', but once the episode is over the graph leaving (robots and
        the coordinator exit on the final state while the world lingers) is no fault:
        noted, not warned about or counted (the summary is written by then)."""
        if self.phase in ("finished", "stopped"):
            self.liveness.update(key, alive_count)
            return
        super()._on_liveliness(key, alive_count)

    # -- helpers -----------------------------------------------------------------------

    def _stamp(self):
        return self.get_clock().now().to_msg()

    @staticmethod
    def _now() -> float:
        return time.monotonic()


LINGER = 1.0  # s of spinning after the final state, so late readers get it
def main(argv: list[str] | None = None) -> int:
    """``run_node``'s, with ``stop_on_signals``: spin until the episode is over (or was
    stopped before tick 0), then linger ``LINGER`` s."""
    def body(nodes: list) -> None:
        node = built(WorldNode)
        nodes.append(node)
        warn_unknown_parameters(node)
        stop_on_signals(node)
        spin_until(node, lambda: node.finished or node.stopped_before_start or node.stop_now,
                   node.executor_kind)
        if node.finished:
            until = time.monotonic() + LINGER
            spin_until(node, lambda: time.monotonic() >= until, node.executor_kind, 0.05)

    return run_main("world_node", body, argv)


if __name__ == "__main__":
    sys.exit(main())
