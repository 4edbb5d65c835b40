"""What a graph of many processes costs while it does nothing: DDS's own upkeep.

Starts the floor bench's robots (``bench_protocol_floor.py --role robot:i``) and its
coordinator, no world, so no tick ever runs; waits ``--settle`` s for start-up and
discovery, then sums the CPU time of every thread of those processes over ``--window``
s (Linux ``/proc``), grouped by thread name (``dds.ev``: Fast DDS's event thread of
timers and heartbeats; ``dds.shm``/``dds.udp``: its receive threads; ``python``: the
executors). One run per ``--variant``, each with the discovery ``run_pursuit.sh`` would
use for that many participants, and Fast DDS writer profiles that differ:

* ``stack``: the stack's profiles (100 ms heartbeat, but 3 s on ROS's bookkeeping
  topics ``ros_discovery_info``, ``/parameter_events``, ``/rosout``);
* ``all-100ms``: the 100 ms heartbeat on every writer (the stack before it kept the
  bookkeeping topics out);
* ``defaults``: Fast DDS's own writer timing everywhere (3 s).

    . env.sh && python bench/bench_idle_graph.py [--robots 60] [--settle 120]
        [--window 20] [--variant stack,all-100ms,defaults]
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "src" / "pursuit_bringup" / "config"
FLOOR = ROOT / "bench" / "bench_protocol_floor.py"
VARIANTS = ("stack", "all-100ms", "defaults")
sys.path.insert(0, str(ROOT / "tests" / "ros"))
TICKS_PER_SECOND = os.sysconf("SC_CLK_TCK")


def _profile(variant: str, base: Path, folder: Path) -> Path:
    """The stack's profile file ``base`` with its writer profiles changed per variant."""
    if variant == "stack":
        return base
    text = base.read_text()
    named = re.compile(r'\s*<data_writer profile_name="(?!pursuit_default_writer)[^"]*">'
                       r".*?</data_writer>", re.S)
    text = named.sub("", text)  # every writer then takes the default writer profile
    if variant == "defaults":
        text = re.sub(r"\s*<data_writer .*?</data_writer>", "", text, flags=re.S)
    path = folder / f"{variant}.xml"
    path.write_text(text)
    return path


def _thread_ticks(pids: list[int]) -> dict[tuple[int, str], tuple[str, int]]:
    """(pid, thread id) -> (thread name without its number, user + system clock ticks)."""
    out = {}
    for pid in pids:
        try:
            threads = os.listdir(f"/proc/{pid}/task")
        except OSError:
            continue
        for tid in threads:
            try:
                name = Path(f"/proc/{pid}/task/{tid}/comm").read_text().strip()
                fields = Path(f"/proc/{pid}/task/{tid}/stat").read_text().rsplit(")", 1)[1]
            except OSError:
                continue
            values = fields.split()
            out[(pid, tid)] = (name.rstrip("0123456789."), int(values[11]) + int(values[12]))
    return out


def _machine_idle() -> tuple[int, int]:
    values = [int(v) for v in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:]]
    return values[3] + values[4], sum(values)


def measure(robots: int, variant: str, settle: float, window: float, folder: Path) -> dict:
    from pursuit_bringup.launch_environment import PROFILE_VARIABLES, discovery_environment

    changes, _ = discovery_environment(ROOT, robots + 1)  # the robots and the coordinator
    base = Path(changes.get(PROFILE_VARIABLES[0], CONFIG / "fastdds.xml"))
    profile = _profile(variant, base, folder)
    env = {**os.environ, **changes, **{v: str(profile) for v in PROFILE_VARIABLES}}
    common = [sys.executable, str(FLOOR), "--robots", str(robots), "--variant", "full"]
    roles = ["coordinator"] + [f"robot:{i}" for i in range(robots)]
    children = [subprocess.Popen([*common, "--role", role], env=env,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                for role in roles]
    try:
        time.sleep(settle)
        pids = [c.pid for c in children]
        before, (idle0, total0) = _thread_ticks(pids), _machine_idle()
        time.sleep(window)
        after, (idle1, total1) = _thread_ticks(pids), _machine_idle()
        alive = sum(c.poll() is None for c in children)
    finally:
        for child in children:
            child.terminate()
        for child in children:
            try:
                child.wait(timeout=20)
            except subprocess.TimeoutExpired:
                child.kill()
                child.wait()
    by_thread: collections.Counter = collections.Counter()
    for key, (name, ticks) in after.items():
        if key in before:  # threads that lived through the whole window
            by_thread[name] += ticks - before[key][1]
    cores = {name: round(ticks / TICKS_PER_SECOND / window, 3)
             for name, ticks in sorted(by_thread.items())}
    return {"variant": variant, "robots": robots, "processes": len(children),
            "alive": alive, "profile": profile.name, "cores": round(sum(cores.values()), 3),
            "cores_by_thread": cores,
            "machine_idle": round((idle1 - idle0) / max(1, total1 - total0), 3)}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, default=60)
    parser.add_argument("--settle", type=float, default=120.0,
                        help="s from the start to the window (start-up and discovery)")
    parser.add_argument("--window", type=float, default=20.0, help="s measured")
    parser.add_argument("--variant", default=",".join(VARIANTS),
                        help=f"comma list of: {', '.join(VARIANTS)}")
    args = parser.parse_args()
    variants = args.variant.split(",")
    if not set(variants) <= set(VARIANTS):
        parser.error(f"--variant: each of {', '.join(VARIANTS)}, got {args.variant!r}")
    if args.robots < 1 or args.settle < 0 or args.window <= 0:
        parser.error("--robots >= 1, --settle >= 0 and --window > 0")
    from domain_coordinator import domain_id

    rows = []
    with tempfile.TemporaryDirectory() as tmp, domain_id() as did:
        os.environ["ROS_DOMAIN_ID"] = str(did)
        os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        print(f"{args.robots} idle robot processes + a coordinator, no ticks; CPU over "
              f"{args.window:g} s after {args.settle:g} s (cores of the machine's "
              f"{os.cpu_count()}):", flush=True)
        for variant in variants:
            row = measure(args.robots, variant, args.settle, args.window, Path(tmp))
            rows.append(row)
            threads = ", ".join(f"{k} {v:.2f}" for k, v in row["cores_by_thread"].items())
            print(f"  {variant:10s} {row['cores']:5.2f} cores ({threads}); machine idle "
                  f"{100 * row['machine_idle']:.0f} %, {row['alive']}/{row['processes']} "
                  f"processes alive", flush=True)
    print(json.dumps({"bench": "idle_graph", "robots": args.robots, "settle_s": args.settle,
                      "window_s": args.window, "results": rows}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
