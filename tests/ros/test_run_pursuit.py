"""The whole graph as separate processes, through scripts/run_pursuit.sh."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
import rclpy

from pursuit_bringup.bag_io import read_bag
from pursuit_bringup.episode import run_headless
from pursuit_bringup.options import parse_run_args
from pursuit_sim.summary import comparable

pytestmark = [pytest.mark.ros, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[2]
SMALL = ["--predators", "4", "--evaders", "2", "--width", "16", "--height", "12",
         "--seed", "5", "--ticks", "300"]


def leftovers(marker: str) -> list[str]:
    """Processes whose command line names this test's folder (none may survive)."""
    result = subprocess.run(["pgrep", "-af", marker], capture_output=True, text=True,
                            check=False)
    return [line for line in result.stdout.splitlines() if "pgrep" not in line]


def _stop(process: subprocess.Popen) -> None:
    """A launcher a failed test left running: SIGTERM (it stops what it started), then
    SIGKILL."""
    if process.poll() is None:
        process.terminate()
        try:
            process.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            process.kill()
            process.communicate()


def test_run_pursuit_records_a_bag_and_matches_headless(tmp_path):
    out = tmp_path / "run"
    result = subprocess.run([str(ROOT / "scripts" / "run_pursuit.sh"), *SMALL, "--out",
                             str(out)], capture_output=True, text=True, timeout=300,
                            check=False)
    assert result.returncode == 0, result.stdout + result.stderr
    assert leftovers(str(tmp_path)) == []
    summary = json.loads((out / "summary.json").read_text())
    _, config = parse_run_args("test", SMALL)
    assert comparable(summary) == comparable(run_headless(config))
    assert (out / "episode.png").stat().st_size > 10_000
    topics = read_bag(out / "bag")
    for name in ("map", "world_state", "teams", "sightings", "attributes", "markers",
                 "predator_0/action", "predator_3/observation"):
        assert f"/pursuit/{name}" in topics, sorted(topics)
    states = [m for _, m in topics["/pursuit/world_state"]]
    assert len([s for s in states if not s.finished]) == summary["ticks"]
    assert states[-1].finished
    assert not (out.parent / "latest").exists()  # --out leaves runs/latest alone
    middleware = json.loads((out / "middleware.json").read_text())
    assert middleware["ROS_DOMAIN_ID"] == os.environ["ROS_DOMAIN_ID"]
    assert middleware["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert middleware["FASTRTPS_DEFAULT_PROFILES_FILE"].endswith(
        "pursuit_bringup/config/fastdds.xml")
    assert middleware["ROS_STATIC_PEERS"] is None


def test_ctrl_c_stops_every_process_and_closes_the_bag(tmp_path):
    out = tmp_path / "run"
    process = subprocess.Popen([str(ROOT / "scripts" / "run_pursuit.sh"), *SMALL[:-2],
                                "--ticks", "100000", "--evader-types", "4,4", "--out",
                                str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    world_log = out / "logs" / "world.log"
    try:
        deadline, started = time.monotonic() + 120, False
        while not started and time.monotonic() < deadline and process.poll() is None:
            started = world_log.exists() and "tick 0" in world_log.read_text(errors="replace")
            time.sleep(0.2)
        assert started, "the world never reached tick 0"
        time.sleep(1.0)  # some ticks into the pursuit
        process.send_signal(signal.SIGINT)
        stdout, stderr = process.communicate(timeout=60)
    finally:
        _stop(process)
    assert process.returncode == 130, stdout + stderr
    assert "interrupted" in stderr
    assert leftovers(str(tmp_path)) == []
    assert "/pursuit/world_state" in read_bag(out / "bag")


def test_a_graph_past_localhost_reach_discovers_every_robot(tmp_path):
    """34 robots: 37 participants with the launcher's own, past the 32 indices that
    LOCALHOST discovery reaches. Without the switch to fastdds_localhost_many.xml the
    robots past index 31 never meet the world (started last): it starts without them
    and the run counts partial inputs and missed actions."""
    out = tmp_path / "run"
    options = ["--predators", "34", "--seed", "2", "--ticks", "15"]
    result = subprocess.run([str(ROOT / "scripts" / "run_pursuit.sh"), *options, "--no-record",
                             "--out", str(out)], capture_output=True, text=True, timeout=400,
                            check=False)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "localhost discovery past 32" in result.stdout
    assert leftovers(str(tmp_path)) == []
    summary = json.loads((out / "summary.json").read_text())
    assert summary["faults"] == {} and summary["missed_actions"] == 0, summary["faults"]
    _, config = parse_run_args("test", options)
    assert comparable(summary) == comparable(run_headless(config))


def test_the_probe_sees_another_world_and_only_then(ros_context):
    """The launcher's look for another pursuit: true once a world_state writer is on the
    domain (it returns as soon as it sees one), false on an empty domain."""
    import io

    from pursuit_msgs.msg import WorldState

    from pursuit_bringup.ros_progress import ProgressLine
    from pursuit_bringup.run_config import RunConfig
    from pursuit_sim.ros_interface import PROTOCOL_QOS

    progress = ProgressLine(RunConfig(), io.StringIO())
    try:
        assert not progress.another_world(seconds=0.5)
        node = rclpy.create_node("other_world", context=ros_context, namespace="/pursuit")
        node.create_publisher(WorldState, "/pursuit/world_state", PROTOCOL_QOS)
        try:
            assert progress.another_world(seconds=30.0)
        finally:
            node.destroy_node()
    finally:
        progress.close()


class _BesideAnotherWorld:
    """A progress line whose probe found another world (no DDS)."""

    def __init__(self, *_args, **_kwargs) -> None:
        self.closed = False

    def another_world(self, seconds: float = 0.0) -> bool:
        return True

    def close(self) -> None:
        self.closed = True


def test_beside_another_world_nothing_starts_and_nothing_is_kept(tmp_path, monkeypatch,
                                                                 capsys):
    from pursuit_bringup import launch_pursuit

    monkeypatch.setattr(launch_pursuit, "ProgressLine", _BesideAnotherWorld)
    started = []
    monkeypatch.setattr(launch_pursuit.ProcessGroup, "start",
                        lambda group, name, command: started.append(name))
    out = tmp_path / "run"
    assert launch_pursuit.run([*SMALL, "--out", str(out)]) == 2
    assert started == []
    assert "another pursuit's world publishes /pursuit/world_state" in capsys.readouterr().err
    assert not (out / "logs").exists() and not (out / "params.yaml").exists()
    assert not (out / "middleware.json").exists()
