"""Ticks per second of the pursuit over ROS at the paper's setting (10 robots, 36 x 25).

Measures, in the same run: (1) the full graph as separate processes through
scripts/run_pursuit.sh (the README's main job, without the recorder), and (2) the same
graph in one process on one executor, EventsExecutor and SingleThreadedExecutor; and,
as the baseline, (3) the headless runner on the same seeds. Rates are ticks from tick 0
to the end over wall time (start-up excluded), so the figures compare protocols, not
Python start-up. Prints a table and one JSON line.

    . env.sh && python bench/bench_ros_ticks.py [--seeds 3] [--predators 10]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "ros"))


def multi_process(seed: int, predators: int) -> dict:
    from domain_coordinator import domain_id

    with tempfile.TemporaryDirectory() as tmp, domain_id() as did:
        os.environ["ROS_DOMAIN_ID"] = str(did)
        out = Path(tmp) / "run"
        subprocess.run([str(ROOT / "scripts" / "run_pursuit.sh"), "--no-record", "--seed",
                        str(seed), "--predators", str(predators), "--out", str(out)],
                       check=True, capture_output=True, text=True, timeout=900)
        return json.loads((out / "summary.json").read_text())


def in_process(seed: int, predators: int, executor_kind: str) -> dict:
    import rclpy
    from domain_coordinator import domain_id
    from graph_helpers import run_graph
    from rclpy.context import Context

    from pursuit_bringup.run_config import RunConfig
    from pursuit_sim.ros_interface import make_executor

    with domain_id() as did:  # a domain of its own: nothing of an earlier run is seen
        os.environ["ROS_DOMAIN_ID"] = str(did)
        context = Context()
        rclpy.init(context=context)
        try:
            config = RunConfig().with_world(seed=seed, n_predators=predators)
            executor = make_executor(executor_kind, context)
            return run_graph(context, executor, config, timeout=600.0)
        finally:
            context.try_shutdown()


def headless(seed: int, predators: int) -> dict:
    from pursuit_bringup.episode import HeadlessEpisode
    from pursuit_bringup.run_config import RunConfig

    return HeadlessEpisode(RunConfig().with_world(seed=seed, n_predators=predators)).run()


def rate(summaries: list[dict]) -> float:
    return sum(s["ticks"] for s in summaries) / sum(s["wall_seconds"] for s in summaries)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--predators", type=int, default=10)
    args = parser.parse_args()
    from domain_coordinator import domain_id

    with domain_id() as did:
        os.environ["ROS_DOMAIN_ID"] = str(did)
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        seeds = range(args.seeds)
        runs = {
            "headless": [headless(s, args.predators) for s in seeds],
            "ros_processes_events": [multi_process(s, args.predators) for s in seeds],
            "ros_one_process_events": [in_process(s, args.predators, "events") for s in seeds],
            "ros_one_process_single": [in_process(s, args.predators, "single") for s in seeds],
        }
    rates = {name: round(rate(s), 1) for name, s in runs.items()}
    same = all(r["trajectory_sha256"] == h["trajectory_sha256"]
               for name, summaries in runs.items()
               for r, h in zip(summaries, runs["headless"], strict=True))
    ticks = sum(s["ticks"] for s in runs["headless"])
    print(f"{args.predators} robots, seeds 0..{args.seeds - 1}, {ticks} ticks per runner")
    for name, value in rates.items():
        print(f"  {name:26s} {value:8.1f} ticks/s")
    print(f"  every ROS run gave the headless trajectory: {same}")
    goal = 100.0
    print(f"  goal >= {goal:g} ticks/s for separate processes: "
          f"{'met' if rates['ros_processes_events'] >= goal else 'not met'}")
    print(json.dumps({"bench": "ros_ticks", "predators": args.predators, "seeds": args.seeds,
                      "ticks_per_second": rates, "same_trajectories": same}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
