"""Headless ticks per second of the full method (robots, coordinator, world; no ROS).

Two scenarios, through the headless runner (``pursuit_bringup.episode``) exactly as
``scripts/experiment.sh run`` drives it:

* ``paper``: the paper's setting (36 x 25 torus, 10 robots, 4 evaders, association
  rules), seeds 0..S-1, each episode to its end; ticks over wall time.
* ``scale``: 128 x 128, 512 robots, 128 evaders (goal: >= 20 ticks/s), the first T
  ticks of seed 0; map and brain set-up timed apart; with ``--parts`` the share of
  each protocol step (sense, team formation, decide, world) is timed too, and within
  team formation mlxtend's own calls (apriori and the rules: "mlxtend"), within
  decide the tick's shared plan (every team's forecasts, interceptions and targets,
  computed once for all robots: "plan"); with
  ``--profile`` the ticks after the first ``--warm`` run under cProfile and the top
  functions by own time are printed (no JSON then); ``--rows`` times one distance
  row and one BFS tree at 128 x 128 against scipy's ``shortest_path``; ``--gc``
  plays the scale ticks twice, stepping by hand (the collector as Python sets it) and
  through ``run()`` (what was alive after the first tick frozen), and prints the
  collector's ms a tick of each (a ``gc.callbacks`` timer); ``--per-tick`` plays the
  scale episode to its end (or ``--ticks``) as ``run()`` does and prints every tick's
  ms and team formation's within it, with the whole episode's ticks/s and the steady
  ticks' (after the first five, which form the teams of every evader seen at once).

Prints a line per scenario and one JSON line.

    . env.sh && python bench/bench_headless.py [--scenario paper|scale|both]
"""

from __future__ import annotations

import argparse
import gc
import json
import time
from dataclasses import replace

from pursuit_bringup.episode import HeadlessEpisode, frozen_after_set_up
from pursuit_bringup.run_config import RunConfig
from pursuit_coordinator import mining
from pursuit_predator import brain as brain_module
from pursuit_predator import forecast, targets

SCALE = {"width": 128, "height": 128, "n_predators": 512, "n_evaders": 128}
SCALE_GOAL = 20.0


def paper(seeds: int) -> dict:
    ticks = seconds = 0.0
    per_seed = []
    for seed in range(seeds):
        summary = HeadlessEpisode(RunConfig().with_world(seed=seed)).run()
        ticks += summary["ticks"]
        seconds += summary["wall_seconds"]
        per_seed.append(summary["ticks"])
    return {"scenario": "paper", "grid": "36x25", "predators": 10, "evaders": 4,
            "seeds": seeds, "ticks": int(ticks), "ticks_per_seed": per_seed,
            "seconds": round(seconds, 3), "ticks_per_s": round(ticks / seconds, 1)}


class TimedEpisode(HeadlessEpisode):
    """The headless episode with its protocol steps timed (same calls, same order)."""

    def __init__(self, config: RunConfig):
        super().__init__(config)
        self.parts = {"sense": 0.0, "teams": 0.0, "mlxtend": 0.0, "decide": 0.0,
                      "plan": 0.0, "world": 0.0}
        self._wrap(self.coordinator, "step", "teams")
        self._wrap(self.world, "step", "world")
        self._wrap(self, "sense_attributes", "sense")
        for brain in self.brains:
            for name, part in (("observe", "sense"),
                               ("merge_sightings", "decide"), ("decide", "decide")):
                self._wrap(brain, name, part)
        # Parts of parts, functions of modules: within "teams" mlxtend's own calls (the
        # frequent itemsets and the rules); within "decide" the tick's shared plan, every
        # team's forecasts, interceptions and targets, computed once for all robots. Put
        # back by ``unwrap``, so that a second episode is not timed into this one's parts.
        shared = [(mining._MINERS, name, "mlxtend") for name in mining._MINERS] + [
            (mining, "association_rules", "mlxtend"), (forecast, "_forecast_all", "plan"),
            (brain_module, "plan_intercepts", "plan"), (targets, "_assign_all", "plan")]
        self._originals = [(obj, name, obj[name] if isinstance(obj, dict) else getattr(obj, name))
                           for obj, name, _ in shared]
        for obj, name, part in shared:
            self._wrap(obj, name, part)

    def unwrap(self) -> None:
        """The module functions as they were before this episode."""
        for obj, name, inner in self._originals:
            if isinstance(obj, dict):
                obj[name] = inner
            else:
                setattr(obj, name, inner)

    def _wrap(self, obj, name: str, part: str) -> None:
        """``obj.name`` (or ``obj[name]`` for a dict) timed into ``parts[part]``."""
        keyed = isinstance(obj, dict)
        inner = obj[name] if keyed else getattr(obj, name)
        clock, parts = time.perf_counter, self.parts

        def timed(*args, **kwargs):
            start = clock()
            try:
                return inner(*args, **kwargs)
            finally:
                parts[part] += clock() - start

        if keyed:
            obj[name] = timed
        else:
            setattr(obj, name, timed)


def scale(ticks: int, seed: int, parts: bool, by_hand: bool = False, skip: int = 0) -> dict:
    """The scale ticks through ``HeadlessEpisode.run`` (``by_hand``: ``step()`` in a
    loop, without its collector setting); ``skip``: ticks played first, untimed (the
    first ticks form the teams of every evader seen at once)."""
    config = RunConfig().with_world(seed=seed, **SCALE)
    config = replace(config, world=replace(config.world, max_ticks=ticks))
    start = time.perf_counter()
    episode = (TimedEpisode if parts else HeadlessEpisode)(config)
    episode.brains[0].context.model  # noqa: B018 - the set-up includes every table
    build = time.perf_counter() - start
    for _ in range(skip):
        episode.step()
    if parts:
        episode.parts.update(dict.fromkeys(episode.parts, 0.0))  # in place: the timers hold it
    if by_hand:
        start = time.perf_counter()
        while not episode.done:
            episode.step()
        seconds = time.perf_counter() - start
    else:
        try:
            episode.run()
        finally:
            if parts:
                episode.unwrap()
        seconds = episode.wall_seconds
    played = episode.world.tick - skip
    out = {"scenario": "scale", "grid": "128x128", "predators": SCALE["n_predators"],
           "evaders": SCALE["n_evaders"], "seed": seed, "ticks": played, "skipped": skip,
           "captures": len(episode.metrics.captures), "build_s": round(build, 2),
           "seconds": round(seconds, 3),
           "ticks_per_s": round(played / seconds, 2), "goal_ticks_per_s": SCALE_GOAL,
           "goal_met": played / seconds >= SCALE_GOAL}
    if parts:
        out["ms_per_tick"] = {k: round(v / played * 1e3, 1) for k, v in episode.parts.items()}
    return out


def per_tick(ticks: int | None, seed: int) -> dict:
    """Every scale tick's ms and team formation's (the coordinator's step) within it,
    stepped as ``run()`` steps (the first tick, then the rest frozen), to the episode's
    end or ``ticks``."""
    config = RunConfig().with_world(seed=seed, **SCALE)
    limit = config.world.max_ticks  # the episode's own
    if ticks:
        config = replace(config, world=replace(config.world, max_ticks=min(ticks, limit)))
    episode = HeadlessEpisode(config)
    clock, teams = time.perf_counter, [0.0]
    form = episode.coordinator.step

    def timed_form(*args, **kwargs):
        start = clock()
        try:
            return form(*args, **kwargs)
        finally:
            teams[0] += clock() - start

    episode.coordinator.step = timed_form
    ms: list[tuple[float, float]] = []

    def one_tick() -> None:
        teams[0], start = 0.0, clock()
        episode.step()
        ms.append(((clock() - start) * 1e3, teams[0] * 1e3))

    one_tick()
    with frozen_after_set_up():
        while not episode.done:
            one_tick()
    total = [t for t, _ in ms]
    steady = total[STEADY_AFTER:]
    return {"scenario": "scale", "seed": seed, "ticks": len(ms),
            "whole_episode": episode.metrics.capture_time is not None or len(ms) >= limit,
            "ticks_per_s": round(len(ms) / sum(total) * 1e3, 2),
            "steady_ticks_per_s": round(len(steady) / sum(steady) * 1e3, 2) if steady else None,
            "median_ms": round(float(sorted(total)[len(total) // 2]), 1),
            "ms": [round(t, 1) for t in total], "teams_ms": [round(f, 1) for _, f in ms]}


STEADY_AFTER = 5  # the first ticks form the teams of every evader seen at once


def collector(ticks: int, seed: int) -> dict:
    """The scale ticks stepped by hand and through ``run()``, the collector's time of
    each (every collection, and the full ones apart)."""
    clock, spent, started = time.perf_counter, {}, {}

    def timer(phase: str, info: dict) -> None:
        if phase == "start":
            started["at"] = clock()
            return
        took = clock() - started["at"]
        spent["all"] = spent.get("all", 0.0) + took
        spent["n"] = spent.get("n", 0) + 1
        if info["generation"] == 2:
            spent["full"] = spent.get("full", 0.0) + took

    out = {}
    gc.callbacks.append(timer)
    try:
        for name, by_hand in (("by_hand", True), ("run", False)):
            spent.clear()
            r = scale(ticks, seed, False, by_hand=by_hand)
            out[name] = {"ticks_per_s": r["ticks_per_s"], "ticks": r["ticks"],
                         "gc_ms_per_tick": round(spent.get("all", 0.0) / r["ticks"] * 1e3, 1),
                         "full_gc_ms_per_tick":
                             round(spent.get("full", 0.0) / r["ticks"] * 1e3, 1),
                         "collections_per_tick": round(spent.get("n", 0) / r["ticks"], 1)}
    finally:
        gc.callbacks.remove(timer)
    return out


def rows(count: int, seed: int) -> dict:
    """ms per distance row at 128 x 128: ``Grid.distance_row`` (what the lazy rows use)
    and ``Grid.bfs_tree`` (what far near-row look-ups use) against scipy's
    ``shortest_path`` from one source (what the table used)."""
    from pursuit_sim.world import World

    grid = World(RunConfig().with_world(seed=seed, **SCALE).world).grid
    sources = grid.free_cells[:count].tolist()
    start = time.perf_counter()
    for cell in sources:
        grid.distance_row(cell)
    ours = (time.perf_counter() - start) / count * 1e3
    start = time.perf_counter()
    for cell in sources:
        grid.bfs_tree(cell)
    tree = (time.perf_counter() - start) / count * 1e3
    start = time.perf_counter()
    for cell in sources:
        grid._bfs([cell])
    scipy_ms = (time.perf_counter() - start) / count * 1e3
    return {"cells": grid.n_cells, "rows": count, "distance_row_ms": round(ours, 3),
            "bfs_tree_ms": round(tree, 3), "shortest_path_ms": round(scipy_ms, 3)}


def profile(ticks: int, warm: int, seed: int) -> None:
    """cProfile of scale ticks ``warm + 1 .. warm + ticks``: where a tick's time goes."""
    import cProfile
    import pstats

    config = RunConfig().with_world(seed=seed, **SCALE)
    episode = HeadlessEpisode(config)
    for _ in range(warm):
        episode.step()
    profiler = cProfile.Profile()
    with frozen_after_set_up():  # as run() plays every tick after the first
        profiler.enable()
        for _ in range(ticks):
            episode.step()
        profiler.disable()
    print(f"scale scenario, ticks {warm + 1}..{warm + ticks} under cProfile:")
    pstats.Stats(profiler).sort_stats("tottime").print_stats(20)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", choices=("paper", "scale", "both"), default="both")
    parser.add_argument("--seeds", type=int, default=12, help="paper: seeds 0..S-1")
    parser.add_argument("--ticks", type=int, default=None,
                        help="scale: ticks to play (default 20; --per-tick: to the end)")
    parser.add_argument("--parts", action="store_true", help="scale: time each step")
    parser.add_argument("--profile", action="store_true", help="scale: cProfile the ticks")
    parser.add_argument("--warm", type=int, default=5, help="profile: ticks before it")
    parser.add_argument("--rows", action="store_true", help="time one distance row")
    parser.add_argument("--gc", action="store_true",
                        help="scale: the collector's cost, stepped by hand against run()")
    parser.add_argument("--skip", type=int, default=0,
                        help="scale: ticks played before the timed ones (of --ticks)")
    parser.add_argument("--per-tick", action="store_true",
                        help="scale only (seed 0): every tick's ms to the episode's end "
                             "(or --ticks if given), team formation's within it")
    args = parser.parse_args()
    if args.ticks is not None and args.ticks < 1:
        parser.error(f"--ticks must be >= 1, got {args.ticks}")
    if args.per_tick:
        r = per_tick(args.ticks, 0)
        for k, (t, f) in enumerate(zip(r["ms"], r["teams_ms"], strict=True)):
            print(f"tick {k:3d}: {t:6.1f} ms, team formation {f:6.1f}")
        steady = r["steady_ticks_per_s"]
        print(f"scale, seed 0: {r['ticks']} ticks"
              f"{' (the whole episode)' if r['whole_episode'] else ''} = "
              f"{r['ticks_per_s']:.2f} ticks/s"
              + (f"; after tick {STEADY_AFTER - 1}: {steady} ticks/s" if steady else "")
              + f"; median tick {r['median_ms']} ms (goal {SCALE_GOAL:g} ticks/s)")
        print(json.dumps({"bench": "headless_per_tick"} | r))
        return
    args.ticks = 20 if args.ticks is None else args.ticks
    if args.gc:
        r = collector(args.ticks, 0)
        for name, v in r.items():
            print(f"scale, {name:8s}: {v['ticks_per_s']:.2f} ticks/s; collector "
                  f"{v['gc_ms_per_tick']} ms a tick ({v['collections_per_tick']} collections, "
                  f"full ones {v['full_gc_ms_per_tick']} ms)")
        print(json.dumps({"bench": "headless_gc"} | r))
        return
    if args.rows:
        r = rows(200, 0)
        print(f"one distance row at {r['cells']} cells: {r['distance_row_ms']} ms; one BFS "
              f"tree: {r['bfs_tree_ms']} ms (shortest_path: {r['shortest_path_ms']} ms)")
        print(json.dumps({"bench": "distance_row"} | r))
        return
    if args.profile:
        profile(args.ticks, args.warm, 0)
        return
    results = []
    if args.scenario in ("paper", "both"):
        r = paper(args.seeds)
        results.append(r)
        print(f"paper setting, seeds 0..{args.seeds - 1}: {r['ticks']} ticks in "
              f"{r['seconds']:.2f} s = {r['ticks_per_s']:.1f} ticks/s")
    if args.scenario in ("scale", "both"):
        if not 0 <= args.skip < args.ticks:
            parser.error(f"--skip must be 0 to --ticks - 1, got {args.skip}")
        r = scale(args.ticks, 0, args.parts, skip=args.skip)
        results.append(r)
        print(f"scale 128x128, 512 robots, 128 evaders: set-up {r['build_s']:.1f} s; "
              f"{r['ticks']} ticks{f' after {args.skip}' if args.skip else ''} in "
              f"{r['seconds']:.2f} s = {r['ticks_per_s']:.2f} ticks/s "
              f"(goal {SCALE_GOAL:g}: {'met' if r['goal_met'] else 'not met'})")
        if args.parts:
            print("  ms per tick: " + ", ".join(f"{k} {v}" for k, v in r["ms_per_tick"].items()))
    print(json.dumps({"bench": "headless", "results": results}))


if __name__ == "__main__":
    main()
