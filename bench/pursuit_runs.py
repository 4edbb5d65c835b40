"""One ``scripts/run_pursuit.sh`` run for a benchmark: in a ROS domain of its own, with
greedy motion (like ``RunConfig()``, the baseline of the headless and in-process runs;
the command line's default is joint Q-learning), its summary back or one line and exit."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run_pursuit(bench: str, out: Path, args: Sequence[str],
                env: Mapping[str, str] | None = None, timeout: float = 1800) -> dict:
    """Run the graph into ``out`` with ``args`` (and ``env`` over this process's)."""
    from domain_coordinator import domain_id

    with domain_id() as did:
        full_env = {**os.environ, **(env or {}), "ROS_DOMAIN_ID": str(did)}
        result = subprocess.run([str(ROOT / "scripts" / "run_pursuit.sh"), "--motion", "greedy",
                                 *args, "--out", str(out)], env=full_env,
                                capture_output=True, text=True, timeout=timeout, check=False)
    if result.returncode != 0:
        sys.exit(f"{bench}: run_pursuit.sh failed ({result.returncode}): "
                 f"{result.stderr.strip().splitlines()[-1:]}")
    return json.loads((out / "summary.json").read_text())
