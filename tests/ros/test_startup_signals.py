"""Ctrl-C in a command's first second: one line, never a traceback, nothing half-made.

Every node, ``run_pursuit.sh`` and ``replay.sh`` spends its first second importing rclpy,
numpy, pandas or matplotlib before its own signal handling runs; a Ctrl-C there was a
KeyboardInterrupt traceback (the coordinator's package imported mlxtend before anything
else). PYTHONPROFILEIMPORTTIME says when: a line on stderr as each import ends, so the
signal goes in exactly while numpy is being imported, whatever the machine's speed.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
from pathlib import Path

import pytest

from pursuit_bringup.episode import HeadlessEpisode
from pursuit_bringup.run_config import RunConfig

pytestmark = [pytest.mark.ros, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[2]
SMALL = ["--width", "12", "--height", "10", "--predators", "2", "--evaders", "1",
         "--ticks", "20"]


def interrupted_at_import(argv: list[str], module: str = "numpy",
                          sig: signal.Signals = signal.SIGINT) -> tuple[int, list[str]]:
    """``argv`` run in a group of its own (a terminal's Ctrl-C reaches the group), ``sig``
    sent once the import of ``module`` has ended; (status, its lines but the imports')."""
    process = subprocess.Popen(argv, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL,
                               text=True, cwd=ROOT, start_new_session=True,
                               env={**os.environ, "PYTHONPROFILEIMPORTTIME": "1"},
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    lines: list[str] = []
    try:
        for line in process.stderr:
            lines.append(line)
            if line.startswith("import time:") and line.split("|")[-1].strip() == module:
                os.killpg(process.pid, sig)
                break
        lines += process.stderr.read().splitlines(keepends=True)
        status = process.wait(timeout=60)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
    return status, [line.rstrip("\n") for line in lines
                    if line.strip() and not line.startswith("import time:")]


@pytest.mark.parametrize("script, args, line", [
    ("world.sh", ["-r", "__ns:=/pursuit"], "world_node: stopped by SIGINT"),
    ("coordinator.sh", ["-r", "__ns:=/pursuit"], "coordinator_node: stopped by SIGINT"),
    ("predator.sh", ["-r", "__ns:=/pursuit/predator_0", "-p", "id:=0"],
     "predator_node: stopped by SIGINT"),
])
def test_a_node_interrupted_while_it_imports_stops_in_one_line(script, args, line):
    status, said = interrupted_at_import([str(ROOT / "scripts" / script), "--ros-args", *args])
    assert status == 0, said
    assert said == [line]


def test_the_recorder_interrupted_while_it_imports_closes_an_empty_bag(tmp_path):
    bag = tmp_path / "bag"
    status, said = interrupted_at_import([str(ROOT / "scripts" / "recorder.sh"), "--ros-args",
                                          "-p", f"output:={bag}"], module="rclpy")
    assert status == 0, said
    assert not any("Traceback" in line for line in said), said
    assert any("SIGINT: closing the bag" in line for line in said), said
    assert (bag / "metadata.yaml").is_file()


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_run_pursuit_interrupted_while_it_imports_writes_nothing(tmp_path, sig):
    out = tmp_path / "run"
    status, said = interrupted_at_import(
        [str(ROOT / "scripts" / "run_pursuit.sh"), *SMALL, "--out", str(out)], sig=sig)
    assert status == 130, said
    assert said == [f"run_pursuit: interrupted ({sig.name}) while starting; nothing written"]
    assert not out.exists()


@pytest.fixture(scope="module")
def episode_log(tmp_path_factory) -> Path:
    """A headless episode log, long enough that its GIF takes a while to draw."""
    run = HeadlessEpisode(RunConfig().with_world(width=30, height=20, n_predators=4,
                                                 n_evaders=2, max_ticks=150, seed=3))
    assert run.run()["ticks"] > 50
    path = tmp_path_factory.mktemp("episode") / "episode.json"
    path.write_text(json.dumps(run.log.to_dict()))
    return path


def test_replay_interrupted_while_it_imports_writes_nothing(tmp_path, episode_log):
    gif = tmp_path / "out.gif"
    status, said = interrupted_at_import(
        [str(ROOT / "scripts" / "replay.sh"), str(episode_log), "--gif", str(gif)])
    assert status == 130, said
    assert said == ["replay.sh: interrupted (SIGINT) while starting; nothing written"]
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_replay_interrupted_while_it_draws_leaves_no_half_gif(tmp_path, episode_log, sig):
    """Pillow's writer used to save the frames drawn so far when interrupted (its
    ``finish`` runs in a ``finally``): a short GIF that looked whole, and a traceback."""
    gif, png = tmp_path / "out.gif", tmp_path / "out.png"
    process = subprocess.Popen(
        [str(ROOT / "scripts" / "replay.sh"), str(episode_log), "--png", str(png), "--gif",
         str(gif), "--stride", "1"], stderr=subprocess.PIPE, stdout=subprocess.DEVNULL,
        text=True, cwd=ROOT, start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        seen = ""
        while "replay: gif" not in seen:  # the progress bar: drawing has begun
            chunk = process.stderr.read(1)
            if not chunk:
                break
            seen += chunk
        assert "replay: gif" in seen, seen
        os.killpg(process.pid, sig)
        seen += process.stderr.read()
        status = process.wait(timeout=60)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
    assert status == 130, seen
    assert "Traceback" not in seen
    assert seen.strip().splitlines()[-1] == "replay.sh: interrupted; nothing half-written", seen
    assert list(tmp_path.iterdir()) == []
