"""The floor of the tick protocol over ROS here: the same graph, messages, QoS and
executor as a pursuit, with no pursuit in it.

One process per role, as ``run_pursuit.sh`` starts them: a world, a coordinator and N
robots. Each tick goes the pursuit's way (world_state + one observation per robot ->
sightings + attributes from every robot -> teams relaying every robot's sightings ->
an action from every robot -> next tick), but the nodes only answer: no validation, no
brains, no world step. ``--payload paper`` fills the messages as at the paper's setting
(10 robots' poses, 4 evaders, 4 teams, one sighting a robot); ``--payload empty`` sends
the same messages with no evaders, sightings, attributes or teams (the poses and the
relay's ten arrays stay). Two more split the paper's cost between the wire
and the conversion of messages to and from Python objects:

* ``--payload raw``: the paper's bytes on the wire, but no message converted except the
  world state (the rest serialized once, published as bytes, taken as bytes and only
  counted): what the protocol costs when a message costs nothing in Python;
* ``--payload rosbags``: every message taken as bytes and decoded by rosbags' CDR codec,
  built as rosbags dataclasses and encoded by it, instead of rclpy's conversion.

The figure bounds what any node logic can reach with this protocol on this machine: a
pursuit over ROS cannot tick faster than this.

    . env.sh && python bench/bench_protocol_floor.py [--robots 10] [--ticks 500]
        [--payload paper] [--variant full,merged,one-hop]   (--payload: a comma list of
        paper, rosbags, raw, empty, or both = paper,empty)
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
VARIANTS = ("full", "merged", "one-hop")
PAYLOADS = ("paper", "rosbags", "raw", "empty")
STALL_SECONDS = 10.0  # a tick not closed this long after the last: the run stops, "stalled"
sys.path.insert(0, str(ROOT / "tests" / "ros"))
from floor_messages import messages  # noqa: E402  (bench/, beside this script)


def _subscribe(node, codec, kind, topic, callback, qos, raw=False):
    """A subscription; with a codec, a raw one whose bytes the codec decodes."""
    if codec is None:
        return node.create_subscription(kind, topic, callback, qos, raw=raw)
    return node.create_subscription(kind, topic, lambda b: callback(codec.decode(b, kind)),
                                    qos, raw=True)


def _send(publisher, codec, message) -> None:
    publisher.publish(message if codec is None else codec.encode(message))


def _spin(node, done) -> None:
    import rclpy
    from rclpy.experimental import EventsExecutor

    executor = EventsExecutor(context=node.context)
    executor.add_node(node)
    while rclpy.ok(context=node.context) and not done():
        executor.spin_once(timeout_sec=0.1)


def _tick_of(msg, count: list[int]) -> int:
    """A message's tick; a raw one (bytes) is the count-th of its topic (lockstep: one
    a tick, none lost, so the n-th message answers tick n - 1)."""
    count[0] += 1
    return count[0] - 1 if isinstance(msg, bytes) else msg.tick


def robot(i: int, n: int, payload: str, variant: str) -> None:
    import rclpy
    from pursuit_msgs.msg import (
        AttributeArray,
        Observation,
        PredatorAction,
        SightingArray,
        TeamAssignmentArray,
        WorldState,
    )
    from rclpy.node import Node

    from pursuit_sim.ros_interface import PROTOCOL_QOS, WATCHED_QOS, Topics

    rclpy.init()
    raw = payload == "raw"
    node, t, (_, make, codec) = Node(f"robot_{i}"), Topics(), messages(n, payload)
    sight = node.create_publisher(SightingArray, t.sightings, PROTOCOL_QOS)
    attr = node.create_publisher(AttributeArray, t.attributes, PROTOCOL_QOS)
    act = node.create_publisher(PredatorAction, t.action(i), WATCHED_QOS)
    seen: dict[str, int] = {"state": -1, "obs": -1, "sensed": -1}
    counts = {"obs": [0], "teams": [0]}
    finished = []

    def sense() -> None:
        tick = seen["state"]
        if variant == "one-hop" and tick > seen["sensed"]:
            seen["sensed"] = tick
            _send(act, codec, make["action"](i, tick))
        elif tick == seen["obs"] and tick > seen["sensed"]:
            seen["sensed"] = tick
            _send(sight, codec, make["sightings"](i, tick))
            if variant == "full":
                _send(attr, codec, make["attributes"](i, tick))

    def on_state(msg) -> None:
        if msg.finished:
            finished.append(True)
            return
        seen["state"] = msg.tick
        sense()

    def on_obs(msg) -> None:
        seen["obs"] = _tick_of(msg, counts["obs"])
        sense()

    def on_teams(msg) -> None:
        _send(act, codec, make["action"](i, _tick_of(msg, counts["teams"])))

    _subscribe(node, codec, WorldState, t.world_state, on_state, PROTOCOL_QOS)
    _subscribe(node, codec, Observation, t.observation(i), on_obs, PROTOCOL_QOS, raw=raw)
    _subscribe(node, codec, TeamAssignmentArray, t.teams, on_teams, WATCHED_QOS, raw=raw)
    _spin(node, lambda: bool(finished))
    rclpy.try_shutdown()


def coordinator(n: int, payload: str, variant: str) -> None:
    import rclpy
    from pursuit_msgs.msg import AttributeArray, SightingArray, TeamAssignmentArray, WorldState
    from rclpy.node import Node

    from pursuit_sim.ros_interface import PROTOCOL_QOS, WATCHED_QOS, Topics, fan_in_qos

    rclpy.init()
    raw = payload == "raw"
    node, t, (_, make, codec) = Node("coordinator"), Topics(), messages(n, payload)
    teams = node.create_publisher(TeamAssignmentArray, t.teams, WATCHED_QOS)
    box = {"tick": -1, "sightings": {}, "attributes": 0, "finished": False}

    def maybe_form() -> None:
        attributes = n if variant == "full" else 0
        if box["tick"] >= 0 and len(box["sightings"]) == n and box["attributes"] == attributes:
            relay = [box["sightings"][k] for k in sorted(box["sightings"])]
            _send(teams, codec, make["teams"](relay, box["tick"]))
            box.update(tick=-1, sightings={}, attributes=0)

    def on_state(msg) -> None:
        box["finished"] = msg.finished
        box["tick"] = msg.tick
        maybe_form()

    def on_sightings(msg) -> None:
        box["sightings"][len(box["sightings"]) if raw else msg.predator_id] = msg
        maybe_form()

    def on_attributes(msg) -> None:
        box["attributes"] += 1
        maybe_form()

    _subscribe(node, codec, WorldState, t.world_state, on_state, PROTOCOL_QOS)
    _subscribe(node, codec, SightingArray, t.sightings, on_sightings, fan_in_qos(n), raw=raw)
    _subscribe(node, codec, AttributeArray, t.attributes, on_attributes, fan_in_qos(n),
                             raw=raw)
    _spin(node, lambda: box["finished"])
    rclpy.try_shutdown()


def world(n: int, ticks: int, payload: str, variant: str) -> dict:
    import rclpy
    from pursuit_msgs.msg import Observation, PredatorAction, TeamAssignmentArray, WorldState
    from rclpy.node import Node

    from pursuit_sim.ros_interface import PROTOCOL_QOS, WATCHED_QOS, Topics

    rclpy.init()
    raw = payload == "raw"
    node, t, (state, make, codec) = Node("world"), Topics(), messages(n, payload)
    state_pub = node.create_publisher(WorldState, t.world_state, PROTOCOL_QOS)
    obs_pubs = [node.create_publisher(Observation, t.observation(i), PROTOCOL_QOS)
                for i in range(n)]
    box = {"tick": 0, "actions": 0, "teams": False, "start": 0.0, "end": 0.0}

    def begin() -> None:
        state.tick = box["tick"]
        state.finished = box["tick"] >= ticks
        _send(state_pub, codec, state)
        if state.finished:
            box["end"] = time.monotonic()
            return
        for i in range(n) if variant != "one-hop" else ():
            _send(obs_pubs[i], codec, make["observation"](i, box["tick"]))

    def maybe_step() -> None:
        if box["actions"] == n and (box["teams"] or variant == "one-hop"):
            box.update(tick=box["tick"] + 1, actions=0, teams=False, moved=time.monotonic())
            begin()

    def on_action(msg) -> None:  # raw: lockstep, no robot acts ahead of its tick
        box["actions"] += raw or msg.tick == box["tick"]
        maybe_step()

    def on_teams(msg) -> None:
        box["teams"] = raw or msg.tick == box["tick"]
        maybe_step()

    for i in range(n):
        _subscribe(node, codec, PredatorAction, t.action(i), on_action, WATCHED_QOS, raw=raw)
    _subscribe(node, codec, TeamAssignmentArray, t.teams, on_teams, WATCHED_QOS, raw=raw)
    deadline = time.monotonic() + 120
    readers = n if variant == "one-hop" else n + 1
    while (state_pub.get_subscription_count() < readers
           or any(node.count_publishers(t.action(i)) < 1 for i in range(n))
           or (variant != "one-hop" and node.count_publishers(t.teams) < 1)) \
            and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(1.0)  # every reader's discovery of every writer settles
    box["start"] = box["moved"] = time.monotonic()
    begin()
    _spin(node, lambda: box["end"] > 0 or time.monotonic() - box["moved"] > STALL_SECONDS)
    stalled = box["end"] == 0
    if stalled:  # nothing has timeouts here: a lost or unmatched sample stops the ring
        box["end"] = box["moved"]  # the rate up to the last tick closed, not the wait
        state.finished = True
        _send(state_pub, codec, state)
    time.sleep(0.5)  # the final state reaches everyone
    rclpy.try_shutdown()
    done, seconds = box["tick"], box["end"] - box["start"]
    return {"ticks": done, "seconds": round(seconds, 3),
            "ticks_per_s": round(done / seconds, 1) if seconds > 0 else 0.0,  # stalled at 0
            "stalled": stalled}


def measure(robots: int, ticks: int, payload: str, variant: str) -> dict:
    """One run: robots and coordinator as child processes, the world in this one."""
    base = [sys.executable, __file__, "--robots", str(robots), "--payload", payload,
            "--variant", variant]
    children = [] if variant == "one-hop" else [
        subprocess.Popen([*base, "--role", "coordinator"])]
    children += [subprocess.Popen([*base, "--role", f"robot:{i}"]) for i in range(robots)]
    try:
        return world(robots, ticks, payload, variant)
    finally:
        deadline = time.monotonic() + 20  # for all of them, then the rest are killed
        for child in children:
            try:
                child.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                child.kill()
                child.wait()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, default=10)
    parser.add_argument("--ticks", type=int, default=500)
    parser.add_argument("--payload", default="paper",
                        help="comma list of: paper (the paper's messages), rosbags (the "
                             "same, converted by rosbags' codec instead of rclpy), raw (the "
                             "paper's bytes, no conversion but the world state's), empty "
                             "(empty sequences); both = paper,empty; default paper")
    parser.add_argument("--variant", default=",".join(VARIANTS),
                        help="comma list of: full (the pursuit's protocol), merged (one "
                             "robot message, sightings, instead of two), one-hop "
                             "(world_state -> action, no coordinator: the lockstep the "
                             "issue quotes); default all three")
    parser.add_argument("--role", default=None, help=argparse.SUPPRESS)
    args = parser.parse_args()
    variants = args.variant.split(",")
    if not set(variants) <= set(VARIANTS):
        parser.error(f"--variant: each of {', '.join(VARIANTS)}, got {args.variant!r}")
    payloads = ("paper", "empty") if args.payload == "both" else tuple(args.payload.split(","))
    if not set(payloads) <= set(PAYLOADS):
        parser.error(f"--payload: each of {', '.join(PAYLOADS)}, or both, got {args.payload!r}")
    if args.role:
        if args.role == "coordinator":
            coordinator(args.robots, payloads[0], variants[0])
        else:
            robot(int(args.role.split(":")[1]), args.robots, payloads[0], variants[0])
        return 0
    from domain_coordinator import domain_id

    from pursuit_bringup.launch_environment import discovery_environment

    rows = []
    with domain_id() as did:
        os.environ["ROS_DOMAIN_ID"] = str(did)
        os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        changes, note = discovery_environment(ROOT, args.robots + 2)  # as run_pursuit.sh
        os.environ.update(changes)
        if note:
            print(f"  {note}", flush=True)
        for variant in variants:
            for payload in payloads:
                row = {"variant": variant, "payload": payload,
                       **measure(args.robots, args.ticks, payload, variant)}
                rows.append(row)
                print(f"  {args.robots} robot processes + world"
                      f"{'' if variant == 'one-hop' else ' + coordinator'}, {variant} "
                      f"protocol, {payload} messages: {row['ticks_per_s']} ticks/s "
                      f"({row['ticks']} ticks in {row['seconds']} s"
                      f"{', STALLED' if row['stalled'] else ''})", flush=True)
    print(json.dumps({"bench": "protocol_floor", "robots": args.robots, "ticks": args.ticks,
                      "results": rows}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
