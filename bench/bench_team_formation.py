"""Time one association-rule team-formation round for 10, 100 and 500 predators.

Run: PYTHONPATH=src/pursuit_coordinator python bench/bench_team_formation.py [--repeats N]

Each round: m = max(4, n // 10) waiting evaders (types 1, 2, 3, 4 cycled), every
predator broadcasting for every evader, attributes drawn from a seeded generator and
a history with some experience, so all bins occur. One round = one call of the
'association' former's form() (mining per evader, conflicts, filling). Prints a
table of medians (ms) for apriori and fpgrowth side by side, then one JSON line.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import platform
import statistics
import time

import numpy as np

from pursuit_coordinator.attributes import EvaderInfo, PredatorAttributes, Team
from pursuit_coordinator.discretise import eligibility
from pursuit_coordinator.formation import make_team_former
from pursuit_coordinator.history import History
from pursuit_coordinator.mining import forget_team_rules
from pursuit_coordinator.params import CoordinatorParams

SIZES = (10, 100, 500)
ALGORITHMS = ("apriori", "fpgrowth")
DIAMETER = 30


def scenario(n: int, seed: int = 0):
    """Waiting evaders, broadcasts and an experienced history for n predators."""
    rng = np.random.default_rng(seed)
    m = max(4, n // 10)
    evaders = [EvaderInfo(j, 1 + j % 4, (0, 0), 0) for j in range(m)]
    params = CoordinatorParams()
    history = History(params)
    for _ in range(3 * n):  # some past hunts and captures
        pid, e = int(rng.integers(n)), evaders[int(rng.integers(m))]
        team = Team(e.evader_id, 1, (pid,), "association", "", 0.0, 0.0, 0)
        history.on_team_formed(team)
        if rng.random() < 0.5:
            history.on_capture(team, int(rng.integers(0, 200)))
        else:
            history.on_failure(team)
    attributes = {}
    for pid in range(n):
        busy = bool(rng.random() < 0.2)
        for e in evaders:
            length = int(rng.integers(1, DIAMETER))
            cab = 1 - length / DIAMETER
            attributes[(pid, e.evader_id)] = PredatorAttributes(
                pid, e.evader_id, float(rng.normal(0.5, 1.0)), cab, eligibility(cab, busy),
                length, float(length * rng.uniform(1, 30)), busy,
            )
    return evaders, attributes, history


def time_round(n: int, algorithm: str, repeats: int) -> tuple[float, int]:
    """Median seconds of one round, and the number of teams it formed."""
    evaders, attributes, history = scenario(n)
    params = dataclasses.replace(CoordinatorParams(), algorithm=algorithm)
    former = make_team_former("association", params, np.random.default_rng(0))
    times, teams = [], []
    for _ in range(repeats):
        forget_team_rules()  # every repeat mines: the round's memo would answer them
        start = time.perf_counter()
        teams = former.form(200, evaders, attributes, set(range(n)), history)
        times.append(time.perf_counter() - start)
    return statistics.median(times), len(teams)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    results = []
    print(f"{'predators':>9} {'evaders':>7} " + " ".join(f"{a + ' ms':>13}" for a in ALGORITHMS)
          + "  teams")
    for n in SIZES:
        row = {"predators": n, "evaders": max(4, n // 10)}
        for algorithm in ALGORITHMS:
            median, n_teams = time_round(n, algorithm, args.repeats)
            row[f"{algorithm}_ms"] = round(median * 1000, 2)
            row["teams"] = n_teams
        results.append(row)
        print(f"{n:>9} {row['evaders']:>7} "
              + " ".join(f"{row[a + '_ms']:>13.2f}" for a in ALGORITHMS) + f"  {row['teams']:>5}")
    print(json.dumps({
        "bench": "team_formation_round", "strategy": "association", "repeats": args.repeats,
        "statistic": "median", "python": platform.python_version(), "results": results,
    }, sort_keys=True))


if __name__ == "__main__":
    main()
