"""The floor of the tick protocol over ROS here: the same graph, messages, QoS and
executor as a pursuit, with no pursuit in it.

One process per role, as ``run_pursuit.sh`` starts them: a world, a coordinator and N
robots. Each tick goes the pursuit's way (world_state + one observation per robot ->
sightings + attributes from every robot -> teams relaying every robot's sightings ->
an action from every robot -> next tick), but the nodes only answer: no validation, no
brains, no world step. ``--payload paper`` fills the messages as at the paper's setting
(10 robots' poses, 4 evaders, 4 teams, one sighting a robot); ``--payload empty`` sends
the same types with empty sequences. The figure bounds what any node logic can reach
with this protocol on this machine: a pursuit over ROS cannot tick faster than this.

    . env.sh && python bench/bench_protocol_floor.py [--robots 10] [--ticks 500]
        [--payload paper|empty|both] [--variant full,merged,one-hop]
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
STALL_SECONDS = 10.0  # a tick not closed this long after the last: the run stops, "stalled"
sys.path.insert(0, str(ROOT / "tests" / "ros"))


def _messages(n: int, paper: bool):
    from pursuit_msgs.msg import (
        AttributeArray,
        Cell,
        EvaderAttributes,
        EvaderState,
        Observation,
        PredatorAction,
        PredatorState,
        Sighting,
        SightingArray,
        TeamAssignment,
        WorldState,
    )
    m = 4 if paper else 0
    state = WorldState(width=36, height=25, topology="torus", predators=[
        PredatorState(id=i, cell=Cell(x=i, y=i), online=True) for i in range(n)],
        evaders=[EvaderState(id=j, type=j + 1, cell=Cell(x=j, y=1)) for j in range(m)])
    seen = [EvaderState(id=0, type=1, cell=Cell(x=1, y=1))] if paper else []
    sighting = [Sighting(evader_id=0, evader_type=1, cell=Cell(x=1, y=1))] if paper else []
    attributes = [EvaderAttributes(evader_id=j, evader_type=j + 1, force=0.5, cab=0.5,
                                   eligibility=0.5, path_length=4, cost=3.0)
                  for j in range(m)]
    teams = [TeamAssignment(evader_id=j, evader_type=j + 1, members=list(range(j + 1)),
                            strategy="association", rule="a1^b2 => c3", support=0.5,
                            confidence=0.7) for j in range(m)]
    return {"state": state, "observation": lambda i, t: Observation(
        tick=t, predator_id=i, evaders=seen), "sightings": lambda i, t: SightingArray(
        tick=t, predator_id=i, sightings=sighting), "attributes": lambda i, t: AttributeArray(
        tick=t, predator_id=i, attributes=attributes), "teams": teams,
        "action": lambda i, t: PredatorAction(tick=t, predator_id=i)}


def _spin(node, done) -> None:
    import rclpy
    from rclpy.experimental import EventsExecutor

    executor = EventsExecutor(context=node.context)
    executor.add_node(node)
    while rclpy.ok(context=node.context) and not done():
        executor.spin_once(timeout_sec=0.1)


def robot(i: int, n: int, paper: bool, variant: str) -> None:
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
    node, t, make = Node(f"robot_{i}"), Topics(), _messages(n, paper)
    sight = node.create_publisher(SightingArray, t.sightings, PROTOCOL_QOS)
    attr = node.create_publisher(AttributeArray, t.attributes, PROTOCOL_QOS)
    act = node.create_publisher(PredatorAction, t.action(i), WATCHED_QOS)
    seen: dict[str, int] = {"state": -1, "obs": -1, "sensed": -1}
    finished = []

    def sense() -> None:
        tick = seen["state"]
        if variant == "one-hop" and tick > seen["sensed"]:
            seen["sensed"] = tick
            act.publish(make["action"](i, tick))
        elif tick == seen["obs"] and tick > seen["sensed"]:
            seen["sensed"] = tick
            sight.publish(make["sightings"](i, tick))
            if variant == "full":
                attr.publish(make["attributes"](i, tick))

    def on_state(msg) -> None:
        if msg.finished:
            finished.append(True)
            return
        seen["state"] = msg.tick
        sense()

    def on_obs(msg) -> None:
        seen["obs"] = msg.tick
        sense()

    node.create_subscription(WorldState, t.world_state, on_state, PROTOCOL_QOS)
    node.create_subscription(Observation, t.observation(i), on_obs, PROTOCOL_QOS)
    node.create_subscription(TeamAssignmentArray, t.teams,
                             lambda msg: act.publish(make["action"](i, msg.tick)), WATCHED_QOS)
    _spin(node, lambda: bool(finished))
    rclpy.try_shutdown()


def coordinator(n: int, paper: bool, variant: str) -> None:
    import rclpy
    from pursuit_msgs.msg import AttributeArray, SightingArray, TeamAssignmentArray, WorldState
    from rclpy.node import Node

    from pursuit_sim.ros_interface import PROTOCOL_QOS, WATCHED_QOS, Topics, fan_in_qos

    rclpy.init()
    node, t, make = Node("coordinator"), Topics(), _messages(n, paper)
    teams = node.create_publisher(TeamAssignmentArray, t.teams, WATCHED_QOS)
    box = {"tick": -1, "sightings": {}, "attributes": 0, "finished": False}

    def maybe_form() -> None:
        attributes = n if variant == "full" else 0
        if box["tick"] >= 0 and len(box["sightings"]) == n and box["attributes"] == attributes:
            relay = [box["sightings"][k] for k in sorted(box["sightings"])]
            teams.publish(TeamAssignmentArray(tick=box["tick"], teams=make["teams"],
                                              sightings=relay))
            box.update(tick=-1, sightings={}, attributes=0)

    def on_state(msg) -> None:
        box["finished"] = msg.finished
        box["tick"] = msg.tick
        maybe_form()

    def on_sightings(msg) -> None:
        box["sightings"][msg.predator_id] = msg
        maybe_form()

    def on_attributes(msg) -> None:
        box["attributes"] += 1
        maybe_form()

    node.create_subscription(WorldState, t.world_state, on_state, PROTOCOL_QOS)
    node.create_subscription(SightingArray, t.sightings, on_sightings, fan_in_qos(n))
    node.create_subscription(AttributeArray, t.attributes, on_attributes, fan_in_qos(n))
    _spin(node, lambda: box["finished"])
    rclpy.try_shutdown()


def world(n: int, ticks: int, paper: bool, variant: str) -> dict:
    import rclpy
    from pursuit_msgs.msg import Observation, PredatorAction, TeamAssignmentArray, WorldState
    from rclpy.node import Node

    from pursuit_sim.ros_interface import PROTOCOL_QOS, WATCHED_QOS, Topics

    rclpy.init()
    node, t, make = Node("world"), Topics(), _messages(n, paper)
    state_pub = node.create_publisher(WorldState, t.world_state, PROTOCOL_QOS)
    obs_pubs = [node.create_publisher(Observation, t.observation(i), PROTOCOL_QOS)
                for i in range(n)]
    box = {"tick": 0, "actions": 0, "teams": False, "start": 0.0, "end": 0.0}
    state = make["state"]

    def begin() -> None:
        state.tick = box["tick"]
        state.finished = box["tick"] >= ticks
        state_pub.publish(state)
        if state.finished:
            box["end"] = time.monotonic()
            return
        for i in range(n) if variant != "one-hop" else ():
            obs_pubs[i].publish(make["observation"](i, box["tick"]))

    def maybe_step() -> None:
        if box["actions"] == n and (box["teams"] or variant == "one-hop"):
            box.update(tick=box["tick"] + 1, actions=0, teams=False, moved=time.monotonic())
            begin()

    def on_action(msg) -> None:
        box["actions"] += msg.tick == box["tick"]
        maybe_step()

    def on_teams(msg) -> None:
        box["teams"] = msg.tick == box["tick"]
        maybe_step()

    for i in range(n):
        node.create_subscription(PredatorAction, t.action(i), on_action, WATCHED_QOS)
    node.create_subscription(TeamAssignmentArray, t.teams, on_teams, WATCHED_QOS)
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
        box["end"] = time.monotonic()
        state.finished = True
        state_pub.publish(state)
    time.sleep(0.5)  # the final state reaches everyone
    rclpy.try_shutdown()
    done = box["tick"]
    return {"ticks": done, "seconds": round(box["end"] - box["start"], 3),
            "ticks_per_s": round(done / (box["end"] - box["start"]), 1), "stalled": stalled}


def measure(robots: int, ticks: int, payload: str, variant: str) -> dict:
    """One run: robots and coordinator as child processes, the world in this one."""
    base = [sys.executable, __file__, "--robots", str(robots), "--payload", payload,
            "--variant", variant]
    children = [] if variant == "one-hop" else [
        subprocess.Popen([*base, "--role", "coordinator"])]
    children += [subprocess.Popen([*base, "--role", f"robot:{i}"]) for i in range(robots)]
    try:
        return world(robots, ticks, payload == "paper", variant)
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
    parser.add_argument("--payload", choices=("paper", "empty", "both"), default="paper")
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
    if args.role:
        paper, variant = args.payload == "paper", variants[0]
        if args.role == "coordinator":
            coordinator(args.robots, paper, variant)
        else:
            robot(int(args.role.split(":")[1]), args.robots, paper, variant)
        return 0
    from domain_coordinator import domain_id

    from pursuit_bringup.launch_pursuit import discovery_environment

    rows = []
    payloads = ("paper", "empty") if args.payload == "both" else (args.payload,)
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
