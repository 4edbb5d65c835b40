"""recorder_node: every topic under the prefix into one rosbag2 bag.

rosbag2 is not on PyPI, so this is ``ros2 bag record`` for the pursuit graph: raw
(CDR) subscriptions written by the pure-Python rosbags writer (``bag_io``). The
contract's fixed topics are subscribed at start-up, so the recorder can start before
the world and miss nothing; they ask for transient_local (history from a late match)
and fall back to what the publishers offer if that is less. Every other topic under
the prefix (the robots' own) is found by polling the graph every ``discovery_period``
and subscribed with a QoS its publishers can serve. Each topic's connection records
the publishers' offered QoS, so the latched map replays latched. After the final
WorldState (``finished``) it waits ``finish_grace`` for the last captures and markers,
closes the bag and exits 0; on SIGINT or SIGTERM it closes the bag the same way. Bad
parameters: one line, exit 2.

Every ``flush_period`` s (MCAP only) the open chunk is written out and the file flushed
(``flush_chunk``): rosbags keeps up to 1 MiB of messages in memory otherwise, all lost to
a SIGKILL. What a killed recorder leaves is still no rosbag2 bag (no index, no
metadata.yaml), but the mcap library's stream reader reads it to the last flush.
"""

from __future__ import annotations

from pursuit_sim import ros_signals  # first: notes a signal during the imports

# isort: split
import importlib
import re
import signal
import sys
from collections.abc import Sequence
from dataclasses import MISSING, fields
from typing import Any

import rclpy
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from rclpy.signals import SignalHandlerOptions

from pursuit_sim.ros_interface import steady_timer, teardown

from .bag_io import (
    BagError,
    BagWriter,
    RecorderSettings,
    SettingsError,
    build_typestore,
    one_line,
    qos,
    under_prefix,
)

NODE_NAME = "recorder"
# Every subscription keeps all samples until the callback has taken them: with a
# keep-last history a burst (a late match replaying a writer's history, a slow first
# write) overwrote unread samples; measured: a 2000-state burst lost its first 100 at
# depth 100 (tests/ros/test_faults_recorder.py). DEPTH is what the bag reports when no
# publisher's QoS is known.
DEPTH = 100
LATCHED = QoSProfile(depth=DEPTH, history=HistoryPolicy.KEEP_ALL,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(depth=DEPTH, history=HistoryPolicy.KEEP_ALL,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)
# The topic contract (README, "The ROS graph"): subscribed before anyone publishes. Protocol
# topics ask for the most a publisher may offer (LATCHED); ``discover`` steps down to
# RELIABLE if their publishers are volatile.
CONTRACT = {
    "map": ("nav_msgs/msg/OccupancyGrid", LATCHED),
    "world_state": ("pursuit_msgs/msg/WorldState", LATCHED),
    "teams": ("pursuit_msgs/msg/TeamAssignmentArray", LATCHED),
    "captures": ("pursuit_msgs/msg/CaptureEvent", LATCHED),
    "sightings": ("pursuit_msgs/msg/SightingArray", LATCHED),
    "attributes": ("pursuit_msgs/msg/AttributeArray", LATCHED),
    "markers": ("visualization_msgs/msg/MarkerArray", LATCHED),
}
UNKNOWN_HASH = re.compile(r"(RIHS01_)?0*")  # a publisher that did not say
DESCRIPTIONS = {
    "output": "bag directory to create (required; must not exist)",
    "prefix": "record every topic under this namespace",
    "storage": "mcap or sqlite3",
    "discovery_period": "seconds between looks at the graph for new topics",
    "stop_on_finish": "close the bag and exit after the final WorldState",
    "finish_grace": "seconds to keep recording after the final WorldState",
}
FLUSH_PERIOD = 1.0  # s between chunk flushes (parameter flush_period; 0: rosbags' 1 MiB)


def flush_chunk(bag: BagWriter) -> bool:
    """Write the MCAP writer's open chunk to the file and flush it to the OS; False when
    there was nothing to write or the storage is not rosbags' MCAP writer.

    rosbags 0.11.9 closes a chunk only past 1 MiB and has no setting for it, so this
    reaches into its writer (``Writer.storage``, an ``McapWriter``: ``chunk``,
    ``close_chunk()``, ``bio``), with every attribute checked, so another rosbags
    version only turns the flush off. A chunk written early is an ordinary chunk: the
    closed bag holds more, smaller ones, with their indexes, and reads the same."""
    storage = getattr(getattr(bag, "_writer", None), "storage", None)
    chunk = getattr(storage, "chunk", None)
    if (bag.closed or chunk is None or not getattr(chunk, "msgs", None)
            or not callable(getattr(storage, "close_chunk", None))
            or not hasattr(storage, "bio")):
        return False
    storage.close_chunk()
    storage.bio.flush()
    return True


def message_class(msgtype: str) -> type | None:
    """The generated Python class of "pkg/msg/Name" (rclpy needs it even for raw data)."""
    package, _, name = msgtype.rpartition("/")
    try:
        return getattr(importlib.import_module(package.replace("/", ".")), name)
    except (ImportError, AttributeError, ValueError):
        return None


def served_qos(offers: Sequence[Any]) -> QoSProfile:
    """A subscription every publisher can serve: reliable / latched only if all are."""
    reliable = all(o.qos_profile.reliability == ReliabilityPolicy.RELIABLE for o in offers)
    latched = all(o.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for o in offers)
    return QoSProfile(
        depth=DEPTH, history=HistoryPolicy.KEEP_ALL,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def served(request: QoSProfile, offers: Sequence[Any]) -> bool:
    """Whether every publisher can serve ``request`` (DDS request-versus-offer rules)."""
    def serves(offer: QoSProfile) -> bool:
        return ((request.reliability != ReliabilityPolicy.RELIABLE
                 or offer.reliability == ReliabilityPolicy.RELIABLE)
                and (request.durability != DurabilityPolicy.TRANSIENT_LOCAL
                     or offer.durability == DurabilityPolicy.TRANSIENT_LOCAL))
    return all(serves(o.qos_profile) for o in offers)


def bag_qos(profile: QoSProfile):
    """An rclpy QoS profile as the bag's plain QoS record."""
    return qos(profile.reliability.name, profile.durability.name,
               history=profile.history.name, depth=profile.depth,
               deadline_ns=profile.deadline.nanoseconds, lifespan_ns=profile.lifespan.nanoseconds,
               liveliness=profile.liveliness.name,
               liveliness_lease_ns=profile.liveliness_lease_duration.nanoseconds,
               avoid_ros_namespace_conventions=profile.avoid_ros_namespace_conventions)


class Recorder(Node):
    """Subscribes to the pursuit topics and writes what arrives; ``done`` once closed."""

    def __init__(self, **node_options: Any):
        super().__init__(NODE_NAME, **node_options)
        self.settings = self._read_settings()
        self.typestore = build_typestore()
        self.bag: BagWriter | None = None
        self.recorded: dict[str, str] = {}  # topic -> message type subscribed
        self._subscribed: dict[str, tuple[Any, QoSProfile]] = {}  # topic -> (sub, QoS)
        self.finished = False
        self.done = False
        self._warned: set[str] = set()
        self._finish_timer = None
        self._world_state = f"{self.settings.prefix}/world_state"
        self._state_class = message_class(CONTRACT["world_state"][0])
        for name, (msgtype, profile) in CONTRACT.items():
            self._subscribe(f"{self.settings.prefix}/{name}", msgtype, profile)
        self._discovery = steady_timer(self, self.settings.discovery_period, self.discover)
        self.flush_period = self._read_flush_period()
        self._flush_timer = None
        if self.flush_period > 0 and self.settings.storage == "mcap":
            self._flush_timer = steady_timer(self, self.flush_period, self.flush)
        # Last: nothing can fail after the bag exists (no spin has run yet).
        self.bag = BagWriter(self.settings.output, self.settings.storage, self.typestore)
        self.get_logger().info(f"recording {self.settings.prefix or '/'}/** to "
                               f"{self.bag.path} ({self.settings.storage})")

    def _read_settings(self) -> RecorderSettings:
        """Declared with defaults; any type is accepted here and checked in one place."""
        values = {}
        for field in fields(RecorderSettings):
            default = "" if field.default is MISSING else field.default
            descriptor = ParameterDescriptor(description=DESCRIPTIONS[field.name],
                                             dynamic_typing=True, read_only=True)
            values[field.name] = self.declare_parameter(field.name, default, descriptor).value
        return RecorderSettings.from_values(values)

    def _read_flush_period(self) -> float:
        descriptor = ParameterDescriptor(
            description="seconds between writing the open MCAP chunk to disk (0: only "
                        "every 1 MiB, rosbags' own)", dynamic_typing=True, read_only=True)
        value = self.declare_parameter("flush_period", FLUSH_PERIOD, descriptor).value
        if isinstance(value, bool) or not isinstance(value, int | float) or not value >= 0:
            raise SettingsError(f"flush_period: must be a number of seconds >= 0, got "
                                f"{value!r}")
        return float(value)

    def flush(self) -> None:
        """The timer's: what was recorded so far onto the disk (``flush_chunk``)."""
        if self.bag is not None:
            flush_chunk(self.bag)

    # -- subscriptions -----------------------------------------------------------------
    def discover(self) -> None:
        """Subscribe to every new topic under the prefix that has a publisher."""
        for topic, types in self.get_topic_names_and_types():
            if not under_prefix(topic, self.settings.prefix):
                continue
            offers = self.get_publishers_info_by_topic(topic)
            if not offers:
                continue  # only subscribers so far: no QoS to match yet
            if topic in self.recorded:
                self._adapt(topic, offers)
                continue
            if len(types) > 1:
                self._warn_once(topic, f"{topic} has several types {types}; recording {types[0]}")
            self._subscribe(topic, types[0], served_qos(offers))

    def _subscribe(self, topic: str, msgtype: str, profile: QoSProfile) -> None:
        cls = message_class(msgtype)
        if cls is None or msgtype not in self.typestore.fielddefs:
            self._warn_once(topic, f"not recording {topic}: no definition of {msgtype}")
            return
        subscription = self.create_subscription(
            cls, topic, lambda data, t=topic: self.on_message(t, data), profile, raw=True)
        self._subscribed[topic] = (subscription, profile)
        self.recorded[topic] = msgtype

    def _adapt(self, topic: str, offers: Sequence[Any]) -> None:
        """Re-subscribe with less (volatile, best effort) if a publisher offers less."""
        subscription, profile = self._subscribed[topic]
        if served(profile, offers):
            return
        profile = served_qos(offers)
        self.get_logger().info(f"{topic}: publishers offer {profile.reliability.name.lower()}"
                               f" / {profile.durability.name.lower()}; subscribing so")
        self.destroy_subscription(subscription)
        self._subscribe(topic, self.recorded.pop(topic), profile)

    # -- messages ----------------------------------------------------------------------
    def on_message(self, topic: str, data: bytes) -> None:
        if self.bag is None or self.bag.closed:
            return
        stamp = self.get_clock().now().nanoseconds
        if not self.bag.has_topic(topic):
            self.bag.add_topic(topic, self.recorded[topic], self._offered(topic))
            self.get_logger().info(f"recording {topic} [{self.recorded[topic]}]")
        self.bag.write(topic, data, stamp)
        if topic == self._world_state and not self.finished and self._is_final(data):
            self._on_finished()

    def _offered(self, topic: str) -> list:
        """The publishers' offered QoS (what a replay offers), else what we asked for."""
        offers = self.get_publishers_info_by_topic(topic)
        self._check_hash(topic, offers)
        profiles = [bag_qos(o.qos_profile) for o in offers]
        if not profiles:  # the publisher has already left the graph
            profiles = [bag_qos(self._subscribed[topic][1])]
        return list(dict.fromkeys(profiles))

    def _check_hash(self, topic: str, offers: Sequence[Any]) -> None:
        """Warn when the .msg in share/ is not what the publisher was built from."""
        ours = self.typestore.hash_rihs01(self.recorded[topic])
        theirs = {str(o.topic_type_hash) for o in offers} - {ours}
        theirs = {h for h in theirs if not UNKNOWN_HASH.fullmatch(h)}
        if theirs:
            self.get_logger().warning(
                f"{topic}: the installed {self.recorded[topic]} definition differs from the "
                f"publisher's type ({sorted(theirs)[0]}); rebuild pursuit_msgs")

    def _is_final(self, data: bytes) -> bool:
        try:
            return bool(deserialize_message(data, self._state_class).finished)
        except Exception as exc:  # a malformed message must not stop the recording
            self._warn_once(self._world_state, f"cannot read {self._world_state}: {exc}")
            return False

    def _on_finished(self) -> None:
        self.finished = True
        self.get_logger().info("final world state received")
        if self.settings.stop_on_finish:
            self._finish_timer = steady_timer(self, self.settings.finish_grace, self.close)

    def close(self) -> None:
        """Finish the bag (idempotent); afterwards ``done`` is true."""
        for timer in (self._finish_timer, self._discovery, self._flush_timer):
            if timer is not None:
                timer.cancel()
        if self.bag is not None and not self.bag.closed:
            path = self.bag.close()
            counts = self.bag.counts
            self.get_logger().info(f"wrote {sum(counts.values())} messages on {len(counts)} "
                                   f"topics to {path}")
        self.done = True

    def _warn_once(self, key: str, text: str) -> None:
        if key not in self._warned:
            self._warned.add(key)
            self.get_logger().warning(text)


# -- process ---------------------------------------------------------------------------
def _install_signal_handlers(stop: list[str]) -> dict:
    """SIGINT/SIGTERM only set a flag: the spin loop then closes the bag."""
    def handler(signum, _frame):
        stop.append(signal.Signals(signum).name)
    return {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}


def spin(node: Recorder, stop: list[str]) -> None:
    with SingleThreadedExecutor(context=node.context) as executor:
        executor.add_node(node)
        while not node.done and not stop:
            executor.spin_once(timeout_sec=0.1)
    if stop:
        node.get_logger().info(f"{stop[0]}: closing the bag")
    node.close()


def main(args: Sequence[str] | None = None) -> int:
    """Run the recorder (after ros2/demos demo_nodes_py: init, spin, always shut down)."""
    stop: list[str] = []
    previous = _install_signal_handlers(stop)
    if ros_signals.first():  # one during the imports (or just now) stops it as one now would
        stop.insert(0, ros_signals.first())
    context = Context()
    node, status = None, 1  # an unexpected error: its traceback follows the teardown
    try:
        node = _start(context, args)
        status = 2 if node is None else _run(node, stop)
    finally:
        # The bag is closed by now (``_run``); only DDS is left to stop.
        teardown("recorder_node", status, *([node.destroy_node] if node is not None else []),
                 context.try_shutdown)
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return status


def _start(context: Context, args: Sequence[str] | None) -> Recorder | None:
    """rclpy and the node; None after one line on stderr (bad arguments or parameters)."""
    try:
        rclpy.init(args=args, context=context, signal_handler_options=SignalHandlerOptions.NO)
        return Recorder(context=context)
    except (SettingsError, BagError) as exc:
        print(f"recorder_node: {one_line(exc)}", file=sys.stderr)
    except RuntimeError as exc:  # rcl's errors, e.g. UnknownROSArgsError: ['--bogus']
        print(f"recorder_node: {type(exc).__name__}: {one_line(exc)}", file=sys.stderr)
    return None


def _run(node: Recorder, stop: list[str]) -> int:
    """Spin until done or signalled; the bag is closed whatever happened."""
    status = 0
    try:
        spin(node, stop)
    except Exception as exc:  # the last line of defence: one line, never a traceback
        print(f"recorder_node: {type(exc).__name__}: {one_line(exc)}", file=sys.stderr)
        status = 1
    finally:
        status = max(status, _shut(node))
    return status


def _shut(node: Recorder) -> int:
    """Close the bag if still open, even after an error: what arrived is kept, whole.

    (A bag that cannot be finished is removed by BagWriter, never left half-written.)
    """
    status = 0
    try:
        node.close()
    except BagError as exc:
        print(f"recorder_node: {exc}", file=sys.stderr)
        status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
