"""replay.sh on a bag recorded in this suite by run_pursuit.sh: GIF, PNG, summary, errors.

One small pursuit over ROS (separate processes, the real recorder); then the replay,
run as a plain command, must give one GIF frame per tick (or per stride), a summary
equal to the run's summary.json under ``comparable``, and one line for a cut-off bag.
"""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from pursuit_bringup.episode_anim import gif_frame_count
from pursuit_sim.summary import comparable

pytestmark = [pytest.mark.ros, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[2]
SMALL = ["--predators", "4", "--evaders", "2", "--width", "16", "--height", "12",
         "--seed", "7", "--ticks", "300"]


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("replay") / "run"
    result = subprocess.run([str(ROOT / "scripts" / "run_pursuit.sh"), *SMALL, "--out",
                             str(out)], capture_output=True, text=True, timeout=300,
                            check=False)
    assert result.returncode == 0, result.stdout + result.stderr
    return out


def replay(*args) -> subprocess.CompletedProcess:
    return subprocess.run([str(ROOT / "scripts" / "replay.sh"), *map(str, args)],
                          capture_output=True, text=True, timeout=300, check=False)


def test_gif_has_a_frame_per_tick_and_summary_equals_the_runs(run, tmp_path):
    result = replay(run / "bag", "--gif", tmp_path / "a.gif", "--png", tmp_path / "a.png",
                    "--summary")
    assert result.returncode == 0, result.stderr
    recorded = json.loads((run / "summary.json").read_text())
    assert comparable(json.loads(result.stdout)) == comparable(recorded)
    assert gif_frame_count(tmp_path / "a.gif") == recorded["ticks"] + 1
    assert (tmp_path / "a.png").stat().st_size > 10_000


def test_the_run_folder_stands_for_its_bag(run):
    result = replay(run, "--summary")
    assert result.returncode == 0, result.stderr
    recorded = json.loads((run / "summary.json").read_text())
    assert comparable(json.loads(result.stdout)) == comparable(recorded)


def test_stride(run, tmp_path):
    result = replay(run / "bag", "--gif", tmp_path / "s.gif", "--stride", "4")
    assert result.returncode == 0, result.stderr
    n = json.loads((run / "summary.json").read_text())["ticks"] + 1
    assert gif_frame_count(tmp_path / "s.gif") == len(range(0, n, 4)) + ((n - 1) % 4 != 0)


def test_cut_off_bag_is_one_line(run, tmp_path):
    bag = tmp_path / "bag"
    shutil.copytree(run / "bag", bag)
    mcap = next(bag.glob("*.mcap"))
    data = mcap.read_bytes()
    mcap.write_bytes(data[:len(data) // 2])
    result = replay(bag, "--summary", "--gif", tmp_path / "t.gif")
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert result.returncode == 1 and result.stdout == ""
    assert len(lines) == 1 and lines[0].startswith("replay.sh: "), result.stderr
    assert "Traceback" not in result.stderr and not (tmp_path / "t.gif").exists()
