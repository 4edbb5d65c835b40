"""What every node of the graph agrees on: topic names, QoS, cells, executors, and the
run loop every node's ``main`` goes through (parameters: ``ros_parameters``).

The world owns the tick clock and the map, so the protocol's shared pieces live in its
package; the predator and coordinator nodes import them from here. Nothing here holds
state: these are the conversions between messages and the cores' plain values.
"""

from __future__ import annotations

import math
import os
import re
import sys
import threading
import time
from collections.abc import Callable
from typing import Any

from pursuit_msgs.msg import Cell
from rclpy.duration import Duration
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSProfile,
    ReliabilityPolicy,
)

from . import ros_signals
from .ros_parameters import (
    ParameterError,
    agree,
    built,
    declare_value,
    run_settings,
    warn_unknown_parameters,
)

DEFAULT_PREFIX = "/pursuit"

# The map is latched: late joiners (RViz, a restarted robot, the recorder) get it.
MAP_QOS = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
# Every message of the tick protocol: nothing may be lost, a burst (a slow reader, the
# recorder) must not overwrite unread samples, and a reader whose discovery of a writer
# completes a moment after the writer's first sample still gets it (transient_local):
# DDS discovery is not symmetric in time, and a lost sample would cost a timeout.
PROTOCOL_QOS = QoSProfile(depth=50, history=HistoryPolicy.KEEP_LAST,
                          reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)
# The streams whose writers' death or stall the graph must notice: every robot's action
# (read by the world) and the coordinator's teams (read by the world and the robots).
# The same profile as PROTOCOL_QOS plus AUTOMATIC liveliness (between processes Fast DDS
# asserts it from its own thread, so a busy Python process stays alive and a killed one
# is noticed within a lease; a destroyed writer is noticed at once) and a deadline (a
# writer silent that long is stalled: counted, the tick's own timeouts decide). Writers
# offer exactly what readers request, so they always match; a reader with the defaults
# (recorder, RViz) matches too. Measured here: between endpoints of ONE process Fast DDS
# asserts automatic liveliness only when the writer writes, so the lease must outlast
# the longest silence of a healthy writer in an in-process graph: a robot waits at most
# its input_timeout (3 s) before it acts, the coordinator its input_timeout (2 s).
LIVELINESS_LEASE = 4.0  # s: a killed process is noticed within about this long
DEADLINE = 2.0  # s between two messages of a watched stream before it counts as stalled
WATCHED_QOS = QoSProfile(depth=50, history=HistoryPolicy.KEEP_LAST,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL,
                         liveliness=LivelinessPolicy.AUTOMATIC,
                         liveliness_lease_duration=Duration(seconds=LIVELINESS_LEASE),
                         deadline=Duration(seconds=DEADLINE))


def fan_in_qos(writers: int) -> QoSProfile:
    """PROTOCOL_QOS for a reader of a topic that every robot writes (sightings,
    attributes). A keyless topic is one instance, so a KEEP_LAST reader's depth bounds
    the samples of *all* writers together; past it the oldest unread ones are replaced.
    Measured: with 200 robots and depth 50 the coordinator lost whole runs of robots'
    sightings and attributes every tick, waited out its input timeout and formed teams
    without them. Four per writer: this tick's and the next one's, twice over."""
    return QoSProfile(depth=max(PROTOCOL_QOS.depth, 4 * writers), history=PROTOCOL_QOS.history,
                      reliability=PROTOCOL_QOS.reliability,
                      durability=PROTOCOL_QOS.durability)


# Watchers that show the run to a person (the launcher's progress line) want the latest
# sample only: depth 1, volatile. A reader with a deep reliable history would make the
# monitor take (and deserialize) every state and every teams relay, which cost the
# launcher process more CPU per tick than a robot (measured: 3.5 ms a tick at 35 ticks/s).
LATEST_QOS = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                        reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.VOLATILE)
# The latest markers are latched too: a viewer (or the recorder) that joins late gets
# the current picture at once, not after the next redraw.
MARKERS_QOS = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)


class Topics:
    """Absolute topic names under a prefix (default /pursuit)."""

    def __init__(self, prefix: str = DEFAULT_PREFIX):
        prefix = "/" + prefix.strip("/") if prefix.strip("/") else ""
        self.prefix = prefix
        self.map = f"{prefix}/map"
        self.world_state = f"{prefix}/world_state"
        self.captures = f"{prefix}/captures"
        self.markers = f"{prefix}/markers"
        self.teams = f"{prefix}/teams"
        self.sightings = f"{prefix}/sightings"
        self.attributes = f"{prefix}/attributes"
        self.run_config = f"{prefix}/run_config"  # the world's, latched (MAP_QOS)

    def robot_namespace(self, predator_id: int) -> str:
        return f"{self.prefix}/predator_{predator_id}"

    def observation(self, predator_id: int) -> str:
        return f"{self.robot_namespace(predator_id)}/observation"

    def action(self, predator_id: int) -> str:
        return f"{self.robot_namespace(predator_id)}/action"


# -- cells ------------------------------------------------------------------------------
def to_cell(index: int, width: int) -> Cell:
    y, x = divmod(int(index), int(width))
    return Cell(x=x, y=y)


def from_cell(cell: Cell, width: int, height: int) -> int | None:
    """The cell index, or None when the cell lies outside the grid."""
    if not (0 <= cell.x < width and 0 <= cell.y < height):
        return None
    return int(cell.y) * int(width) + int(cell.x)


def teams_from_message(message) -> dict[int, tuple[int, ...]]:
    """``{evader_id: members}`` of a TeamAssignmentArray that ``validation.check_teams``
    accepted (ids in range, no member twice, no evader twice)."""
    return {int(team.evader_id): tuple(int(m) for m in team.members) for team in message.teams}


def finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


# -- executors ----------------------------------------------------------------------------
EXECUTORS = ("events", "single")


def declare_executor(node) -> str:
    """The ``executor`` parameter: ``events`` (rclpy's EventsExecutor, default: several
    times the tick rate of the lockstep protocol) or ``single`` (SingleThreadedExecutor)."""
    kind = declare_value(node, "executor", "events", "events | single")
    if kind not in EXECUTORS:
        raise ParameterError(f"parameter executor must be one of {', '.join(EXECUTORS)}, "
                             f"got {kind!r}")
    return kind


def make_executor(kind: str, context=None):
    if kind == "events":
        from rclpy.experimental import EventsExecutor

        return EventsExecutor(context=context)
    from rclpy.executors import SingleThreadedExecutor

    return SingleThreadedExecutor(context=context)


def spin_until(node, done, kind: str = "events", period: float = 0.1) -> None:
    """Spin ``node`` on its own executor until ``done()`` or shutdown; a signal noted
    (``ros_signals``) or a refusal of the node's (``refuse``) raises here, between two
    turns, never inside a callback."""
    import rclpy

    executor = make_executor(kind, node.context)
    executor.add_node(node)
    try:
        while rclpy.ok(context=node.context) and not stopping(node) and not done():
            executor.spin_once(timeout_sec=period)
    finally:
        executor.remove_node(node)
        executor.shutdown()


class Interrupted(Exception):
    """SIGINT or SIGTERM reached a node (``ros_signals``); its name is the message."""


def stopping(*nodes) -> bool:
    """False while the nodes may go on; raises ``Interrupted`` once a signal was noted,
    or a node's refusal (a ParameterError a callback noted with ``refuse``)."""
    why = ros_signals.first()
    if why:
        raise Interrupted(why)
    for node in nodes:
        refusal = getattr(node, "refusal", None)
        if refusal is not None:
            raise refusal
    return False


def refuse(node, error: ParameterError) -> None:
    """Note ``error`` for the spin loop to raise (``stopping``): raised inside a
    callback, rclpy's executor would log it as "[FATAL] Exception in ... callback" with
    a stack before ``run_main`` could say it in one line. The first one counts."""
    if getattr(node, "refusal", None) is None:
        node.refusal = error


def settle_with_world(node, text: str, own: dict[str, Any], frozen: bool,
                      check: Callable[[dict[str, Any], dict], Any] | None = None,
                      sections: tuple[str, ...] = (), top: tuple[str, ...] = (),
                      ) -> tuple[dict, dict[str, Any], list[str], Any] | None:
    """A node's side of the world's ``run_config`` (``text``): ``own`` (name -> value)
    settled by ``agree`` against the run's values (``run_settings``: the world section,
    the node's ``sections``, the ``top``-level keys; every value counts as given once
    ``frozen``: the node has started its ticks and can take nothing more), then
    ``check(values, the run's values)``, which may refuse (ParameterError). Returns (the
    world's section, the values, the names taken from the world, logged, what ``check``
    returned) once agreed;
    None when the node has agreed or refused already, the message is not the world's
    JSON (dropped and counted), or a value disagrees (refused, ``refuse``)."""
    if node.agreed or node.refusal is not None:
        return None
    settings = run_settings(text, sections, top)
    if settings is None:
        node._drop("invalid", "run_config: not the world's JSON")
        return None
    world, shared = settings
    try:
        values, adopted = agree(own, set(own) if frozen else node._given, shared)
        checked = None if check is None else check(values, shared)
    except ParameterError as error:
        refuse(node, error)
        return None
    node.agreed = True
    if adopted:
        node.taken_from_world = adopted
        node.get_logger().info("the world's " + ", ".join(
            f"{name} {values[name]}" for name in adopted) + " (left unset here)")
    return world, values, adopted, checked


def steady_timer(node, period: float, callback):
    """A timer on the steady clock: the protocol's waits are wall-clock (``Deadline``), and
    a timer on the node's ROS clock would never fire under ``use_sim_time`` with nothing
    publishing /clock."""
    from rclpy.clock import Clock, ClockType

    return node.create_timer(period, callback, clock=Clock(clock_type=ClockType.STEADY_TIME))


# -- node life ------------------------------------------------------------------------------
class DropLog:
    """Counts dropped messages by reason and logs the first of each kind only."""

    def __init__(self, logger):
        from collections import Counter

        self.logger = logger
        self.counts: Counter = Counter()

    def __call__(self, reason: str, what: str) -> None:
        if self.counts[reason] == 0:
            self.logger.warning(f"dropped ({reason}): {what}; further ones are counted")
        self.counts[reason] += 1

    @property
    def total(self) -> int:
        """Every drop so far, as the messages' uint32 ``dropped_messages`` carries it
        (a robot's to the world with its action, the coordinator's with its teams)."""
        return min(sum(self.counts.values()), 2**32 - 1)


def finished_and_exiting(node) -> bool:
    """The usual end of a robot or coordinator: the episode is over and the node was
    not asked to stay up (``exit_on_finish``)."""
    return node.finished and node.exit_on_finish


TEARDOWN_SECONDS = 10.0  # a finished process waits this long for DDS teardown at most


def teardown(prog: str, status: int, *steps: Callable[[], object],
             seconds: float = TEARDOWN_SECONDS, exit_now: Callable[[int], object] = os._exit
             ) -> None:
    """A process's last steps (destroying its nodes, shutting rclpy down) under a watchdog.

    Fast DDS 2.14 can deadlock there when many participants leave at once: its event
    thread waits for the discovery lock that a receive thread holds while it waits for
    the event thread (eProsima/Fast-DDS#6502; here 9 of 60 robot processes and the
    launcher hung in ``destroy_node`` after a finished episode). The work is done by
    then, so past ``seconds`` the process says so in one line and exits with ``status``
    instead of hanging."""
    timer = threading.Timer(seconds, _give_up, (prog, status, seconds, exit_now))
    timer.daemon = True
    timer.start()
    try:
        for step in steps:
            step()
    finally:
        timer.cancel()


def bad_ros_arguments(prog: str, error: Exception) -> int:
    """rcl's refusal of a process's ROS arguments as one line; exit status 2."""
    print(f"{prog}: bad ROS arguments: {rcl_reason(error)}", file=sys.stderr)
    return 2


def rcl_reason(error: Exception) -> str:
    """rcl's message without its source locations (", at /path/file.c:123")."""
    text = str(error).removeprefix("failed to initialize rcl: ")
    if text.startswith("["):  # UnknownROSArgsError: the arguments themselves
        return f"unknown {text}"
    return re.split(r", at \S+\.c:\d+", text)[0]


def _give_up(prog: str, status: int, seconds: float, exit_now: Callable[[int], object]) -> None:
    print(f"{prog}: DDS teardown not done after {seconds:g} s (a Fast DDS deadlock, "
          f"eProsima/Fast-DDS#6502); exiting with status {status}", file=sys.stderr, flush=True)
    exit_now(status)


def run_node(prog: str, make_node, done, linger: float = 0.0, argv=None) -> int:
    """``main()`` of every node (after ros2/demos): init, spin until ``done(node)``, then
    optionally keep spinning ``linger`` s (so late readers get the last messages), and
    always clean up (``teardown``). A bad parameter is one line on stderr and exit
    status 2."""
    def body(nodes: list) -> None:
        node = built(make_node)
        nodes.append(node)
        warn_unknown_parameters(node)
        spin_until(node, lambda: done(node), node.executor_kind)
        if linger > 0:
            until = time.monotonic() + linger
            spin_until(node, lambda: time.monotonic() >= until, node.executor_kind, 0.05)

    return run_main(prog, body, argv)


def run_main(prog: str, body: Callable[[list], None], argv=None) -> int:
    """rclpy initialised for ``body(nodes)``, which appends each node it makes (through
    ``built``) and returns when the process's work is done; its errors as exit statuses
    (bad ROS arguments or a bad parameter: one line on stderr, 2; SIGINT, SIGTERM or an
    external shutdown: one line, 0); then the nodes destroyed and rclpy shut down under
    ``teardown``.

    rclpy is initialised without its signal handlers (``ros_signals`` says why): a
    signal is noted from the start, and the spin loops stop at their next turn."""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.signals import SignalHandlerOptions

    ros_signals.catch()
    try:
        rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    except RuntimeError as error:  # rcl refuses a --params-file, -p, -r or unknown flag
        return bad_ros_arguments(prog, error)
    nodes: list = []
    status = 1  # an unexpected error: its traceback follows the teardown
    try:
        stopping()  # a signal during the imports or rclpy.init
        body(nodes)
        stopping()  # one during the last steps of body (a linger) still says so
        status = 0
    except ParameterError as error:
        print(f"{prog}: {error}", file=sys.stderr)
        status = 2
    except Interrupted as signal_name:
        print(f"{prog}: stopped by {signal_name}", file=sys.stderr)
        status = 0
    except (KeyboardInterrupt, ExternalShutdownException):
        status = 0
    finally:
        teardown(prog, status, *(node.destroy_node for node in nodes), rclpy.try_shutdown)
    return status
