"""A seeded headless run is the same in any process: string hashing (PYTHONHASHSEED)
changes set iteration order, and nothing may depend on it."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.unit

ROOT = Path(__file__).resolve().parents[3]


def run(hash_seed: str) -> dict:
    env = {**os.environ, "PYTHONHASHSEED": hash_seed}
    result = subprocess.run(
        [sys.executable, "-m", "pursuit_bringup.headless", "--seed", "7", "--json",
         "--strategy", "association"], capture_output=True, text=True, env=env, timeout=120,
        check=True, cwd=ROOT)
    return json.loads(result.stdout)


def test_same_trajectory_whatever_the_string_hash_seed():
    first, second = run("1"), run("12345")
    assert first["trajectory_sha256"] == second["trajectory_sha256"]
    assert first["captures"] == second["captures"]
