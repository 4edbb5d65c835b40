"""The whole graph as separate processes, through scripts/run_pursuit.sh."""

from __future__ import annotations

import json
import os
import re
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


def quiet_logs(out: Path) -> list[str]:
    """Lines of the run's logs that a normal end must not leave: tracebacks, and the
    world's warnings about writers that left once the episode was over."""
    bad = ("[FATAL]", "Traceback", "writer is gone")
    return [f"{log.name}: {line}" for log in sorted((out / "logs").glob("*.log"))
            for line in log.read_text(errors="replace").splitlines()
            if any(b in line for b in bad)]


def start_run(out: Path, options: list[str]) -> subprocess.Popen:
    return subprocess.Popen([str(ROOT / "scripts" / "run_pursuit.sh"), *options, "--out",
                             str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


def wait_for_tick_0(process: subprocess.Popen, out: Path, timeout: float = 120.0) -> None:
    world_log = out / "logs" / "world.log"
    deadline, started = time.monotonic() + timeout, False
    while not started and time.monotonic() < deadline and process.poll() is None:
        started = world_log.exists() and "tick 0" in world_log.read_text(errors="replace")
        time.sleep(0.1)
    assert started, "the world never reached tick 0"


def pid_of(out: Path, node: str) -> int:
    """The process of one node of the run in ``out`` (``predator_2``, ``recorder``): the
    scripts exec the node's executable, so it is the one the launcher started."""
    executable = "recorder_node" if node == "recorder" else "predator_node"
    pattern = re.compile(rf"{executable} .*{re.escape(str(out))}.*"
                         rf"{'' if node == 'recorder' else f'__ns:=/pursuit/{node}( |$)'}")
    for line in leftovers(str(out)):
        pid, _, command = line.partition(" ")
        if pattern.search(command):
            return int(pid)
    raise AssertionError(f"no process of {node}: {leftovers(str(out))}")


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
    assert "interrupted" not in summary
    assert (out / "episode.png").stat().st_size > 10_000
    assert quiet_logs(out) == []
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


# Four robots after two type-IV evaders on the paper's map: one capture in 3000 ticks
# (headless), so the episode is still on when a test stops it or kills a process.
LONG = ["--predators", "4", "--evaders", "2", "--evader-types", "4,4", "--seed", "1"]


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupt_ends_the_episode_and_stops_every_process(tmp_path, signum):
    """Ctrl-C or SIGTERM: one line, exit status 130, no traceback (a handler that raised
    surfaced inside rclpy 1 time in 4); the world ends the episode at a tick boundary,
    so the bag is complete up to its final state, summary.json is the ticks played
    (marked interrupted), and the nodes' logs are quiet."""
    out = tmp_path / "run"
    process = start_run(out, [*LONG, "--ticks", "100000"])
    try:
        wait_for_tick_0(process, out)
        time.sleep(1.0)  # some ticks into the pursuit
        process.send_signal(signum)
        stdout, stderr = process.communicate(timeout=60)
    finally:
        _stop(process)
    name = signal.Signals(signum).name
    assert process.returncode == 130, stdout + stderr
    assert f"interrupted ({name})" in stderr and "Traceback" not in stderr, stderr
    assert leftovers(str(tmp_path)) == []
    summary = json.loads((out / "summary.json").read_text())
    assert summary["interrupted"] is True and 0 < summary["ticks"] < 100000
    states = [m for _, m in read_bag(out / "bag")["/pursuit/world_state"]]
    assert states[-1].finished and states[-1].tick == summary["ticks"]
    assert "summary.json (interrupted: true), bag/ (complete, readable), episode.png" in stderr
    assert quiet_logs(out) == []


def _kill_mid_run(out: Path, name: str, after: float) -> tuple[int, str, str]:
    """A 150-tick run whose process ``name`` is SIGKILLed ``after`` s past tick 0:
    (exit status, stdout, stderr)."""
    process = start_run(out, [*LONG, "--ticks", "150"])
    try:
        wait_for_tick_0(process, out)
        time.sleep(after)
        os.kill(pid_of(out, name), signal.SIGKILL)
        stdout, stderr = process.communicate(timeout=120)
    finally:
        _stop(process)
    return process.returncode, stdout, stderr


@pytest.mark.faults
def test_a_robot_killed_mid_run_goes_offline_and_the_run_goes_on(tmp_path):
    """SIGKILL to one robot's process: reported in one line, the run goes on to its end
    without it (docs/reliability.md), summary.json lists it offline, and the exit status
    is 3 (the episode ended, a process did not make it)."""
    out = tmp_path / "run"
    status, stdout, stderr = _kill_mid_run(out, "predator_2", after=0.3)
    assert status == 3, stdout + stderr
    assert re.search(r"predator_2 died \(signal 9\) at about tick \d+; the run goes on "
                     r"without it", stderr), stderr
    assert leftovers(str(tmp_path)) == []
    summary = json.loads((out / "summary.json").read_text())
    assert summary["offline_predators"] == [2] and "interrupted" not in summary
    assert summary["ticks"] == 150 or summary["capture_time"] is not None  # its end
    assert "offline predators [2]" in stdout and "exit status 3" in stdout, stdout
    died = re.search(r"predator_2 died \(signal 9\) at about tick (\d+)", stderr)[1]
    offline = next(e for e in summary["fault_events"] if e["event"] == "offline")
    print(f"\nFIGURE run_pursuit.sh, robot 2 SIGKILLed at about tick {died}: offline at "
          f"tick {offline['tick']}, the run went on to tick {summary['ticks']}, exit status 3")
    assert (out / "episode.png").exists() and (out / "bag" / "metadata.yaml").exists()


@pytest.mark.faults
def test_a_killed_recorder_costs_the_bag_only(tmp_path):
    """SIGKILL to the recorder: the run goes on and writes summary.json and episode.png
    (from a headless re-run, its trajectory hash checked), and the final lines say the
    bag is lost and where the part it wrote is (readable up to its last flush)."""
    out = tmp_path / "run"
    status, stdout, stderr = _kill_mid_run(out, "recorder", after=0.5)
    assert status == 3, stdout + stderr
    assert "recorder died (signal 9)" in stderr, stderr
    assert leftovers(str(tmp_path)) == []
    assert json.loads((out / "summary.json").read_text())["offline_predators"] == []
    assert (out / "episode.png").stat().st_size > 10_000
    assert not (out / "bag").exists()
    found = re.search(r"no complete bag: the recorder died \(signal 9\) at about tick \d+; "
                      r"what it wrote up to its last flush is in (\S+) \((\d+) bytes, "
                      r"(\d+) messages readable\)", stdout)
    assert found, stdout
    partial, size, readable = Path(found[1]), int(found[2]), int(found[3])
    assert partial.stat().st_size == size > 0 and readable > 0
    assert partial.is_relative_to(out) and partial.suffix == ".mcap"
    died = re.search(r"recorder died \(signal 9\) at about tick (\d+)", stderr)[1]
    print(f"\nFIGURE run_pursuit.sh, recorder SIGKILLed at about tick {died}: {readable} "
          f"messages readable from the {size} B it left; summary.json and episode.png "
          f"written")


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
