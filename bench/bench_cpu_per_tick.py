"""CPU per tick of each process of a ROS pursuit, by callback: where a tick's time goes.

Runs ``scripts/run_pursuit.sh`` (greedy motion, no bag, seed 4: 127 ticks at the
paper's setting) with ``bench/cpu_accounting`` first on PYTHONPATH, which makes every
node process note its thread and process CPU time between ticks 50 and 100, per
subscription and timer callback. Prints, per kind of process, the mean CPU ms a tick:
the main thread in callbacks (the node's own logic, what it publishes included) and
outside them (the executor taking and deserializing messages), and the whole process
(DDS threads too); then one JSON line. The sum over processes against the two cores is
why the tick rate is what it is (docs/performance.md).

    . env.sh && python bench/bench_cpu_per_tick.py [--seed 4] [--predators 10]
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "ros"))
from pursuit_runs import run_pursuit  # noqa: E402  (bench/, beside this script)


def role(name: str) -> str:
    return name.split()[0]


def summarise(rows: list[dict]) -> dict[str, dict]:
    """Mean figures per kind of process (every robot process alike)."""
    out = {}
    for kind in sorted({role(r["name"]) for r in rows}):
        group = [r for r in rows if role(r["name"]) == kind]
        callbacks = collections.Counter()
        for r in group:
            callbacks.update({k: v / len(group) for k, v in r["callbacks_ms"].items()})
        main = sum(r["main_thread_ms"] for r in group) / len(group)
        out[kind] = {"processes": len(group), "main_thread_ms": round(main, 3),
                     "in_callbacks_ms": round(sum(callbacks.values()), 3),
                     "outside_callbacks_ms": round(main - sum(callbacks.values()), 3),
                     "process_ms": round(sum(r["process_ms"] for r in group) / len(group), 3),
                     "callbacks_ms": {k: round(v, 3) for k, v in callbacks.most_common()}}
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=4)
    parser.add_argument("--predators", type=int, default=10)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        account = Path(tmp) / "cpu"
        account.mkdir()
        accounting = os.pathsep.join([str(ROOT / "bench" / "cpu_accounting"),
                                      os.environ.get("PYTHONPATH", "")])
        summary = run_pursuit("bench_cpu_per_tick", Path(tmp) / "run",
                              ["--no-record", "--seed", str(args.seed),
                               "--predators", str(args.predators)],
                              env={"PURSUIT_CPU_ACCOUNT": str(account),
                                   "PYTHONPATH": accounting}, timeout=900)
        rows = [json.loads(p.read_text()) for p in account.glob("*.json")]
    if summary["ticks"] < 100:
        sys.exit(f"bench_cpu_per_tick: the episode lasted {summary['ticks']} ticks; "
                 f"pick a seed with more than 100")
    kinds = summarise(rows)
    total = sum(k["process_ms"] * k["processes"] for k in kinds.values())
    rate = summary["ticks"] / summary["wall_seconds"]
    print(f"seed {args.seed}, {args.predators} robots: {summary['ticks']} ticks at "
          f"{rate:.1f} ticks/s; CPU ms a tick (ticks 50..100), mean per process:")
    for kind, k in kinds.items():
        print(f"  {kind:22s} x{k['processes']:<3d} main thread {k['main_thread_ms']:6.2f} "
              f"(callbacks {k['in_callbacks_ms']:5.2f}, executor {k['outside_callbacks_ms']:5.2f})"
              f", process {k['process_ms']:6.2f}")
        for label, ms in list(k["callbacks_ms"].items())[:4]:
            print(f"      {label:26s} {ms:6.3f}")
    print(f"  all processes: {total:.1f} CPU ms a tick")
    print(json.dumps({"bench": "cpu_per_tick", "seed": args.seed, "predators": args.predators,
                      "ticks_per_s": round(rate, 1), "total_cpu_ms_per_tick": round(total, 1),
                      "processes": kinds}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
