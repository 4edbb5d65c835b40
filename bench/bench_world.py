"""World throughput: ticks per second of the headless simulator.

Default config (36 x 25 torus, 10 % obstacles, 10 predators, 4 intelligent evaders);
predators take seeded random actions drawn up front, so the figure is the world's own
cost. Random predators rarely threaten an evader, so a second run ("chase") has every
predator step towards its nearest evader: most evader moves are then intelligent ones,
the expensive path; only ``World.step`` is timed there. Prints a human line and one JSON
line. Goal: >= 10,000 steps/s.

    PYTHONPATH=src/pursuit_sim python bench/bench_world.py [--steps N] [--profile]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from pursuit_sim.config import WorldConfig
from pursuit_sim.metrics import EpisodeMetrics
from pursuit_sim.world import World

GOAL = 10_000


def run(steps: int, seed: int, with_metrics: bool) -> dict:
    config = WorldConfig(seed=seed)
    t0 = time.perf_counter()
    world = World(config)
    build = time.perf_counter() - t0
    actions = np.random.default_rng(seed + 1).integers(0, 5, (steps, config.n_predators))
    plans = [dict(enumerate(row)) for row in actions.tolist()]
    metrics = EpisodeMetrics(10**9, 10**9)
    captures = intelligent = 0
    t0 = time.perf_counter()
    for plan in plans:
        result = world.step(plan)
        if with_metrics:
            metrics.record(result)
        captures += len(result.captures)
        intelligent += result.evader_modes.count("intelligent")
    elapsed = time.perf_counter() - t0
    return {"bench": "world_step", "with_metrics": with_metrics, "steps": steps,
            "seconds": round(elapsed, 4), "steps_per_s": round(steps / elapsed),
            "build_s": round(build, 4), "captures": captures,
            "intelligent_share": round(intelligent / (steps * config.n_evaders), 3),
            "goal": GOAL, "ok": steps / elapsed >= GOAL}


def run_chase(steps: int, seed: int) -> dict:
    world = World(WorldConfig(seed=seed))
    grid = world.grid
    elapsed = 0.0
    intelligent = 0
    for _ in range(steps):
        preds, evs = world.predator_cells, world.evader_cells
        occupied = frozenset(preds) | frozenset(evs)
        plan = {i: grid.step_towards(p, min(evs, key=lambda e, p=p: grid.distance(p, e)),
                                     occupied)
                for i, p in enumerate(preds)}
        t0 = time.perf_counter()
        result = world.step(plan)
        elapsed += time.perf_counter() - t0
        intelligent += result.evader_modes.count("intelligent")
    return {"steps_per_s_chase": round(steps / elapsed),
            "intelligent_share_chase": round(intelligent / (steps * len(evs)), 3)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=50_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--profile", action="store_true")
    args = parser.parse_args()
    if args.profile:
        import cProfile
        import pstats

        cProfile.runctx("run(args.steps, args.seed, True)", globals(), locals(), "/tmp/bw.prof")
        pstats.Stats("/tmp/bw.prof").sort_stats("tottime").print_stats(15)
        return
    bare = run(args.steps, args.seed, with_metrics=False)
    full = run(args.steps, args.seed, with_metrics=True)
    chase = run_chase(min(args.steps, 5_000), args.seed)
    print(f"world.step: {bare['steps_per_s']:,} steps/s; with metrics/hash: "
          f"{full['steps_per_s']:,} steps/s (goal {GOAL:,}; {full['captures']} captures, "
          f"{full['intelligent_share']:.0%} intelligent evader moves); chase: "
          f"{chase['steps_per_s_chase']:,} steps/s "
          f"({chase['intelligent_share_chase']:.0%} intelligent)")
    print(json.dumps(full | {"steps_per_s_bare": bare["steps_per_s"]} | chase))


if __name__ == "__main__":
    main()
