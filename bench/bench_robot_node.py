"""One robot node's own CPU a tick, with no DDS in the loop: its logic alone.

Records a pursuit (``run_pursuit.sh``, greedy motion, seed 4: 127 ticks at the paper's
setting) or reads a given bag, then builds one ``PredatorNode`` and hands its callbacks
the recorded map, world states, its observations and the teams (with the relayed
sightings), in the order they were recorded. What it publishes goes to no reader. The
figure is the thread CPU time a tick over ticks 20 to 120: the node's validation,
conversions, brain and message building, what a robot process spends besides the
executor and DDS (``bench_cpu_per_tick.py`` measures those in a running graph).

    . env.sh && python bench/bench_robot_node.py [--bag runs/<stamp>/bag] [--robot 3]
        [--repeats 3] [--profile]
"""

from __future__ import annotations

import argparse
import cProfile
import json
import pstats
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "ros"))
from pursuit_runs import run_pursuit  # noqa: E402  (bench/, beside this script)

FIRST, LAST = 20, 120  # timed ticks: after the first ones build caches


def record(folder: Path) -> Path:
    run_pursuit("bench_robot_node", folder, ["--seed", "4"], timeout=600)
    return folder / "bag"


def recorded(bag: Path, robot: int) -> list[tuple[str, object]]:
    """(topic, rclpy message) of the topics a robot reads, in recording order."""
    from nav_msgs.msg import OccupancyGrid
    from pursuit_msgs.msg import Observation, TeamAssignmentArray, WorldState
    from rclpy.serialization import deserialize_message
    from rosbags.highlevel import AnyReader

    kinds = {"map": OccupancyGrid, "world_state": WorldState,
             f"predator_{robot}/observation": Observation, "teams": TeamAssignmentArray}
    out = []
    with AnyReader([bag]) as reader:
        wanted = {c.topic: c for c in reader.connections
                  if c.topic.split("/", 2)[-1] in kinds}
        for conn, stamp, raw in reader.messages(connections=list(wanted.values())):
            kind = conn.topic.split("/", 2)[-1]
            out.append((stamp, kind, deserialize_message(raw, kinds[kind])))
    return [(kind, message) for _, kind, message in sorted(out, key=lambda m: m[0])]


def one_pass(messages, robot: int, profile: cProfile.Profile | None) -> float:
    """Thread CPU ms a tick of a fresh node fed ``messages`` (ticks FIRST..LAST)."""
    import rclpy
    from pursuit_msgs.msg import PredatorAction
    from rclpy.context import Context
    from rclpy.parameter import Parameter

    from pursuit_predator.predator_node import PredatorNode

    context = Context()
    rclpy.init(context=context)
    try:
        node = PredatorNode(context=context, namespace=f"/pursuit/predator_{robot}",
                            parameter_overrides=[Parameter("id", value=robot),
                                                 Parameter("motion", value="greedy")])
        node.action_pub = node.create_publisher(PredatorAction, "bench_action", 10)
        handlers = {"map": node._on_map, "world_state": node._on_state,
                    "teams": node._on_teams, f"predator_{robot}/observation":
                    node._on_observation}
        def feed(part) -> None:
            for kind, message in part:
                handlers[kind](message)
        timed = [(k, m) for k, m in messages if k != "map" and FIRST <= m.tick < LAST]
        feed([(k, m) for k, m in messages if k == "map" or m.tick < FIRST])
        start = time.thread_time()
        if profile:
            profile.enable()
        feed(timed)
        if profile:
            profile.disable()
        spent = time.thread_time() - start
        if node.acted_tick != LAST - 1:
            sys.exit(f"bench_robot_node: the robot acted up to tick {node.acted_tick}, "
                     f"not {LAST - 1}: the bag is too short or not a greedy run")
        node.destroy_node()
        return spent * 1000 / (LAST - FIRST)
    finally:
        context.try_shutdown()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bag", type=Path, default=None, help="a recorded run's bag folder")
    parser.add_argument("--robot", type=int, default=3)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--profile", action="store_true", help="print the top functions")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        bag = args.bag or record(Path(tmp) / "run")
        messages = recorded(bag, args.robot)
    runs = [one_pass(messages, args.robot, None) for _ in range(args.repeats)]
    print(f"robot {args.robot}, ticks {FIRST}..{LAST - 1}: {statistics.median(runs):.3f} ms "
          f"CPU a tick (median of {args.repeats}: {', '.join(f'{r:.3f}' for r in runs)})")
    if args.profile:
        profile = cProfile.Profile()
        one_pass(messages, args.robot, profile)
        pstats.Stats(profile).sort_stats("tottime").print_stats(25)
    print(json.dumps({"bench": "robot_node", "robot": args.robot, "ticks": LAST - FIRST,
                      "cpu_ms_per_tick": round(statistics.median(runs), 3), "runs": runs}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
