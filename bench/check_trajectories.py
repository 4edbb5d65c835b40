"""Check that seeded headless runs give exactly the committed results.

A speed-up must not change what an episode does. Each case is a headless episode with
the command line's options (``experiment.sh run`` / ``python -m pursuit_bringup.headless``,
so the default motion is joint Q-learning) or, for ``scale:*``, the first ticks of the
bench's 128 x 128 scenario (``bench_headless.py``, RunConfig defaults: greedy motion).
Per case it records the ticks, the world's ``trajectory_sha256`` and a ``protocol``
SHA-256 over everything that crossed the protocol each tick (sightings, attributes with
their floats in exact hex, teams, actions), so a change in the last bit of an attribute
is caught even when the teams happen to come out the same.

    . env.sh && python bench/check_trajectories.py            # compare, exit 1 on a change
    python bench/check_trajectories.py --only paper            # cases whose name starts so
    python bench/check_trajectories.py --update                # rewrite the expected file

The expected values are ``bench/expected_trajectories.json``.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import time
from dataclasses import fields, replace
from pathlib import Path

from pursuit_bringup.episode import HeadlessEpisode
from pursuit_bringup.options import parse_run_args
from pursuit_bringup.run_config import RunConfig

EXPECTED = Path(__file__).with_name("expected_trajectories.json")
SCALE = {"width": 128, "height": 128, "n_predators": 512, "n_evaders": 128}


def cases() -> dict[str, tuple[str, list[str]]]:
    """name -> (kind, arguments): 'cli' takes run options, 'scale' its tick count."""
    out: dict[str, tuple[str, list[str]]] = {}
    for seed in range(12):
        out[f"paper/seed{seed}"] = ("cli", ["--seed", str(seed)])
    for motion in ("greedy", "joint", "factored"):
        for seed in range(4):
            out[f"motion-{motion}/seed{seed}"] = ("cli", ["--motion", motion, "--seed", str(seed)])
    for seed in (0, 1, 2):
        out[f"cbr/seed{seed}"] = ("cli", ["--strategy", "cbr", "--seed", str(seed)])
        out[f"random-evaders/seed{seed}"] = ("cli", ["--evader-policy", "random",
                                                     "--seed", str(seed)])
    for motion in ("joint", "factored"):
        out[f"learn-online-{motion}/seed0"] = ("cli", ["--learn-online", "--motion", motion,
                                                       "--seed", "0"])
    out["mid-64x64/seed0"] = ("cli", ["--width", "64", "--height", "64", "--predators", "128",
                                      "--evaders", "32", "--motion", "greedy",
                                      "--ticks", "60", "--seed", "0"])
    out["scale/seed0"] = ("scale", ["4"])
    return out


class HashingTrace(list):
    """A stand-in for ``HeadlessEpisode.trace`` that hashes each tick instead of keeping it."""

    def __init__(self) -> None:
        super().__init__()
        self.sha = hashlib.sha256()

    def append(self, entry: dict) -> None:
        sightings = {pid: sorted(map(exact, entry["sightings"][pid]))
                     for pid in sorted(entry["sightings"])}
        attributes = sorted(map(exact, entry["attributes"]))
        parts = (entry["tick"], entry["online"], entry["captured"], sightings, attributes,
                 [exact(t) for t in entry["teams"]], sorted(entry["actions"].items()))
        self.sha.update(repr(parts).encode())


def exact(record) -> str:
    """A dataclass record with its floats as exact hex (a numpy float64 and a Python
    float of the same value are the same here: only the value crosses the protocol)."""
    values = [float(v).hex() if isinstance(v, float) else repr(v)
              for v in (getattr(record, f.name) for f in fields(record))]
    return f"{type(record).__name__}({', '.join(values)})"


def build(kind: str, args: list[str]) -> RunConfig:
    if kind == "cli":
        return parse_run_args("check_trajectories", args)[1]
    config = RunConfig().with_world(seed=0, **SCALE)
    return replace(config, world=replace(config.world, max_ticks=int(args[0])))


def run_case(kind: str, args: list[str]) -> dict:
    episode = HeadlessEpisode(build(kind, args))
    trace = HashingTrace()
    episode.trace = trace
    summary = episode.run()
    return {"ticks": summary["ticks"], "trajectory_sha256": summary["trajectory_sha256"],
            "protocol_sha256": trace.sha.hexdigest()}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default="", help="run the cases whose name starts so")
    parser.add_argument("--update", action="store_true", help="rewrite the expected file")
    args = parser.parse_args()
    expected = json.loads(EXPECTED.read_text()) if EXPECTED.exists() else {}
    got, changed = {}, []
    for name, (kind, case_args) in cases().items():
        if not name.startswith(args.only):
            continue
        start = time.perf_counter()
        got[name] = run_case(kind, case_args)
        same = expected.get(name) == got[name]
        changed += [] if same else [name]
        print(f"{name:28s} {got[name]['ticks']:5d} ticks  "
              f"{got[name]['trajectory_sha256'][:16]}  {got[name]['protocol_sha256'][:16]}  "
              f"{'same' if same else 'CHANGED' if name in expected else 'new'}  "
              f"({time.perf_counter() - start:.1f} s)", flush=True)
    if args.update:
        EXPECTED.write_text(json.dumps(expected | got, indent=1, sort_keys=True) + "\n")
        print(f"wrote {EXPECTED}")
        return 0
    print(f"{len(got) - len(changed)} of {len(got)} cases as expected"
          + (f"; changed or new: {', '.join(changed)}" if changed else ""))
    return 1 if changed else 0


if __name__ == "__main__":
    sys.exit(main())
