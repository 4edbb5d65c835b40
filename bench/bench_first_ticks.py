"""How long the first ticks of a ROS run take against the rest: start-up work that leaks
into them (a table built on first use) counts against every rate measured from tick 0.

Records one pursuit (``run_pursuit.sh``, the paper's setting, greedy motion) and reads
the world-state stamps back from its bag: the world publishes state(t) when tick t
begins, so consecutive stamps are the ticks' durations. Prints the first ones and the
median of the rest, and one JSON line. The recorder takes its share of the CPU, so
the ticks are slower than in ``bench_ros_ticks.py``'s runs without it.

    . env.sh && python bench/bench_first_ticks.py [--seed 0] [--first 6]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "ros"))
from pursuit_runs import run_pursuit  # noqa: E402  (bench/, beside this script)


def tick_durations(bag: Path) -> list[float]:
    """Seconds between consecutive world states of the bag (header stamps)."""
    from pursuit_bringup.bag_io import read_bag

    topic = "/pursuit/world_state"
    states = [m for _, m in read_bag(bag, [topic])[topic]]
    stamps = [m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in states]
    return [b - a for a, b in zip(stamps, stamps[1:], strict=False)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--first", type=int, default=6, help="ticks listed one by one")
    args = parser.parse_args()
    if args.first < 1:
        parser.error("--first must be >= 1")
    with tempfile.TemporaryDirectory(prefix="bench_first_ticks-") as folder:
        summary = run_pursuit("bench_first_ticks", Path(folder) / "run",
                              ["--seed", str(args.seed)])
        durations = tick_durations(Path(folder) / "run" / "bag")
    first = [round(d * 1e3, 1) for d in durations[:args.first]]
    rest = durations[args.first:]
    median = round(statistics.median(rest) * 1e3, 1) if rest else None
    print(f"seed {args.seed}, {summary['ticks']} ticks: the first {len(first)} took "
          f"{', '.join(map(str, first))} ms; the median of the rest {median} ms")
    print(json.dumps({"bench": "first_ticks", "seed": args.seed, "ticks": summary["ticks"],
                      "first_ms": first, "median_rest_ms": median}))


if __name__ == "__main__":
    main()
