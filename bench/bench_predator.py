"""Benchmark: one robot's decision time per tick (observe + merge + attributes + decide).

Default world (36 x 25 torus, 10 predators, 4 evaders), every robot driven by its own
PredatorBrain (one shared MapContext, as a headless runner would), a stand-in
coordinator (each sighted evader gets its R nearest spare predators). Goal: median
under 1 ms. Prints a summary and one JSON line.

    PYTHONPATH=src/pursuit_sim:src/pursuit_predator python bench/bench_predator.py
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from pursuit_predator.brain import MapContext, PredatorBrain
from pursuit_predator.params import PredatorParams
from pursuit_sim.config import WorldConfig
from pursuit_sim.world import World

GOAL_MEDIAN_MS = 1.0


def nearest_teams(brain: PredatorBrain, teams: dict) -> dict:
    """Keep teams; give each newly known evader its R nearest spare predators."""
    teams = {e: m for e, m in teams.items() if e in brain.memory}
    busy = {p for m in teams.values() for p in m}
    rows = brain.grid.distance_rows
    for s in brain.memory.known():
        if s.evader_id in teams:
            continue
        spare = sorted((rows[c][s.cell], p) for p, c in brain.predator_cells.items()
                       if p not in busy)
        if len(spare) >= s.evader_type:
            teams[s.evader_id] = tuple(sorted(p for _, p in spare[: s.evader_type]))
            busy.update(teams[s.evader_id])
    return teams


def run(seed: int, ticks: int) -> dict:
    world = World(WorldConfig(seed=seed))
    params = PredatorParams()
    context = MapContext.build(world.grid, params)
    brains = [PredatorBrain(i, world.grid, params, world.config.weights, context)
              for i in range(len(world.predator_cells))]
    teams: dict = {}
    times, team_times, captures = [], [], 0
    clock = time.perf_counter
    for _ in range(ticks):
        tick, cells = world.tick, world.predator_cells
        views = [world.observe(b.predator_id) for b in brains]
        spent = [0.0] * len(brains)
        sent = []
        for b, view in zip(brains, views, strict=True):
            t0 = clock()
            sent.append(b.observe(tick, cells, view))
            spent[b.predator_id] += clock() - t0
        everything = [s for out in sent for s in out]
        for b in brains:
            t0 = clock()
            b.merge_sightings(everything)
            b.attributes(tick)
            spent[b.predator_id] += clock() - t0
        teams = nearest_teams(brains[0], teams)
        actions = {}
        for b in brains:
            t0 = clock()
            action, target = b.decide(tick, teams)
            spent[b.predator_id] += clock() - t0
            actions[b.predator_id] = action
            (team_times if target is not None else times).append(spent[b.predator_id])
        result = world.step(actions, teams)
        for capture in result.captures:
            captures += 1
            teams.pop(capture.evader_id, None)
            for b in brains:
                b.record_capture(capture.evader_id, capture.tick)
    return {"search": times, "team": team_times, "captures": captures}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=400)
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args()
    run(0, 5)  # warm-up: caches, imports
    search, team, captures = [], [], 0
    for seed in range(args.seeds):
        out = run(seed, args.ticks)
        search += out["search"]
        team += out["team"]
        captures += out["captures"]
    every = np.array(search + team) * 1e3
    team_ms = np.array(team) * 1e3 if team else np.zeros(1)
    summary = {
        "bench": "predator_decision",
        "grid": "36x25", "predators": 10, "evaders": 4,
        "ticks": args.ticks, "seeds": args.seeds, "samples": int(every.size),
        "team_samples": len(team), "captures": captures,
        "median_ms": round(float(np.median(every)), 4),
        "p95_ms": round(float(np.percentile(every, 95)), 4),
        "team_median_ms": round(float(np.median(team_ms)), 4),
        "team_p95_ms": round(float(np.percentile(team_ms, 95)), 4),
        "goal_median_ms": GOAL_MEDIAN_MS,
    }
    summary["goal_met"] = summary["median_ms"] < GOAL_MEDIAN_MS
    print(f"robot decision per tick (observe+merge+attributes+decide), "
          f"{summary['samples']} samples: median {summary['median_ms']:.3f} ms, "
          f"p95 {summary['p95_ms']:.3f} ms (goal: median < {GOAL_MEDIAN_MS} ms)")
    print(f"  in a team ({len(team)} samples): median {summary['team_median_ms']:.3f} ms, "
          f"p95 {summary['team_p95_ms']:.3f} ms; captures: {captures}")
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
