"""Ticks per second of the pursuit over ROS at the paper's setting (10 robots, 36 x 25).

Measures, in the same run: (1) the full graph as separate processes through
scripts/run_pursuit.sh (the README's main job, without the recorder), and (2) the same
graph in one process on one executor, EventsExecutor and SingleThreadedExecutor; and,
as the baseline, (3) the headless runner on the same seeds. Rates are ticks from tick 0
to the end over wall time (start-up excluded), so the figures compare protocols, not
Python start-up. Prints a table and one JSON line.

``--sweep`` measures instead how the rate falls with the robot count: one process per
robot at 4, 10, 30 and 60 robots, then 60 robots in 2 processes and 200 robots (on
64 x 64 with 50 evaders, so the episode lasts more than 3 ticks) in 4 multi-robot processes
(``run_pursuit.sh --robots-per-process``, one DDS participant per process: one process
per robot would pass the per-host limit of about 120 participants); each against
headless on the same seed and config.

    . env.sh && python bench/bench_ros_ticks.py [--seeds 3] [--predators 10]
    . env.sh && python bench/bench_ros_ticks.py --sweep [--counts 4,10,30,60]
        [--groups 60:30,200:50@64x64x50]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "ros"))
from pursuit_runs import run_pursuit  # noqa: E402  (bench/, beside this script)


def multi_process(seed: int, predators: int, extra: tuple[str, ...] = ()) -> dict:
    """One ``run_pursuit.sh`` run; a run with a missed action or a wait that ran out
    keeps its folder (the nodes' logs say which robot waited for what), others are
    removed (the writers gone at the episode's end are no fault of the run)."""
    folder = Path(tempfile.mkdtemp(prefix="bench_ros_ticks-"))
    summary = run_pursuit("bench_ros_ticks", folder / "run",
                          ["--no-record", "--seed", str(seed), "--predators", str(predators),
                           *extra])
    if summary["missed_actions"] or partial_inputs(summary):
        print(f"  a run with missed actions or partial inputs ({predators} robots): its "
              f"logs are kept in "
              f"{folder / 'run' / 'logs'}", flush=True)
    else:
        shutil.rmtree(folder)
    return summary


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


def headless(seed: int, predators: int, max_ticks: int = 1500, **world) -> dict:
    from pursuit_bringup.episode import HeadlessEpisode
    from pursuit_bringup.run_config import RunConfig

    config = RunConfig().with_world(seed=seed, n_predators=predators, max_ticks=max_ticks,
                                    **world)
    return HeadlessEpisode(config).run()


def sweep(counts: list[int], groups: list[tuple[int, int, dict]], seed: int,
          max_ticks: int) -> dict:
    """Ticks/s against the robot count: one process each, then robots grouped."""
    runs = [(n, 1, {}) for n in counts] + groups
    rows = []
    for n, per, world in runs:
        options = {"width": "--width", "height": "--height", "n_evaders": "--evaders"}
        extra = [arg for key, value in world.items() for arg in (options[key], str(value))]
        ros = multi_process(seed, n, ("--ticks", str(max_ticks), "--timeout", "1500",
                                      "--robots-per-process", str(per), *extra))
        base = headless(seed, n, max_ticks, **world)
        config = ros["config"]["world"]
        rows.append({"predators": n, "robots_per_process": per,
                     "processes": -(-n // per) + 2,
                     "map": f"{config['width']}x{config['height']}",
                     "evaders": config["n_evaders"], "ticks": ros["ticks"],
                     "ros_ticks_per_s": round(ros["ticks"] / ros["wall_seconds"], 1),
                     "headless_ticks_per_s": round(base["ticks"] / base["wall_seconds"], 1),
                     "missed_actions": ros["missed_actions"],
                     "partial_inputs": partial_inputs(ros),
                     "same_trajectory": ros["trajectory_sha256"] == base["trajectory_sha256"]})
        r = rows[-1]
        print(f"  {n:4d} robots, {per:3d} per process ({r['processes']:3d} processes), "
              f"{r['map']}, {r['evaders']} evaders: ROS {r['ros_ticks_per_s']:7.1f} ticks/s, "
              f"headless {r['headless_ticks_per_s']:7.1f} ({r['ticks']} ticks, missed "
              f"actions {r['missed_actions']}, partial inputs {r['partial_inputs']}, same "
              f"trajectory: {r['same_trajectory']})",
              flush=True)
    return {"bench": "ros_ticks_sweep", "seed": seed, "max_ticks": max_ticks, "results": rows}


def partial_inputs(summary: dict) -> int:
    """Waits that ran out (the coordinator's, a robot's): a reason a trajectory can
    leave the headless one without a missed action."""
    return sum(summary["faults"].get(k, 0) for k in ("teams_without_inputs", "partial_input"))


def rate(summaries: list[dict]) -> float:
    return sum(s["ticks"] for s in summaries) / sum(s["wall_seconds"] for s in summaries)


def _ints(text: str) -> list[int]:
    return [int(v) for v in text.split(",")]


def _groups(text: str) -> list[tuple[int, int, dict]]:
    """``N:PER[@WxHxE],...``: N robots, PER a process, optionally on a W x H map with E
    evaders (200 robots capture the default 4 evaders within 3 ticks); "" for none."""
    out = []
    for spec in filter(None, text.split(",")):
        head, _, world = spec.partition("@")
        robots, per = (int(v) for v in head.split(":"))
        extra = {}
        if world:
            width, height, evaders = (int(v) for v in world.split("x"))
            extra = {"width": width, "height": height, "n_evaders": evaders}
        out.append((robots, per, extra))
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--predators", type=int, default=10)
    parser.add_argument("--sweep", action="store_true", help="rate against robot count")
    parser.add_argument("--counts", type=_ints, default=[4, 10, 30, 60],
                        help="sweep: robot counts, one process each")
    parser.add_argument("--groups", type=_groups, default=_groups("60:30,200:50@64x64x50"),
                        help="sweep: N:PER[@WxHxE],... runs with multi-robot processes")
    parser.add_argument("--max-ticks", type=int, default=300, help="sweep: tick limit")
    args = parser.parse_args()
    from domain_coordinator import domain_id

    if args.sweep:
        with domain_id() as did:
            os.environ["ROS_DOMAIN_ID"] = str(did)
            os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
            print("ROS ticks/s against robot count, seed 0")
            print(json.dumps(sweep(args.counts, args.groups, 0, args.max_ticks)))
        return 0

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
