"""Interrupting the recorder (its real executable) while a stream of world states flows.

SIGINT and SIGTERM at a seeded random moment: the bag is complete and reads to its last
message, which is a prefix of what was sent (no gap). SIGKILL: nothing can run, so the
bag is never finished; what the killed recorder left on disk is read back with the mcap
library's stream reader and the loss is printed (docs/reliability.md quotes it): since
the recorder writes its open chunk out every ``flush_period`` (1 s), an idle recorder
killed loses nothing it had received.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from mcap.exceptions import EndOfFile
from mcap.records import Message
from mcap.stream_reader import StreamReader
from pursuit_msgs.msg import Cell, EvaderState, PredatorState, WorldState
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from ros_helpers import spin_until

from pursuit_bringup.bag_io import BagWriter, build_typestore, read_bag
from pursuit_bringup.recorder_node import FLUSH_PERIOD, flush_chunk
from pursuit_bringup.run_report import readable_messages

pytestmark = [pytest.mark.ros, pytest.mark.faults]
TOPIC = "/pursuit/world_state"
# Keep-all: a writer never overwrites a sample its reader has not acknowledged, so what
# the recorder misses is the recorder's doing, not the burst's (the graph's own depth-50
# writers send one state a tick).
STREAM_QOS = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.TRANSIENT_LOCAL)


def state(tick: int) -> WorldState:
    """A world state of the paper's size (10 robots, 4 evaders)."""
    return WorldState(tick=tick, width=36, height=25, topology="torus",
                      predators=[PredatorState(id=i, cell=Cell(x=i, y=1), online=True)
                                 for i in range(10)],
                      evaders=[EvaderState(id=j, type=j + 1, cell=Cell(x=j, y=5))
                               for j in range(4)])


def start(output) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "pursuit_bringup.recorder_node",
                             "--ros-args", "-p", f"output:={output}"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ))


class Stream:
    """World states 0, 1, 2, ... published in paced batches."""

    def __init__(self, context, executor):
        self.node = Node("stream", context=context)
        self.pub = self.node.create_publisher(WorldState, TOPIC, STREAM_QOS)
        self.executor = executor
        executor.add_node(self.node)
        self.sent = 0

    def wait_for_reader(self) -> None:
        assert spin_until(self.executor, lambda: self.pub.get_subscription_count() > 0, 30.0)

    def send(self, n: int, batch: int = 50, pause: float = 0.02) -> None:
        for _ in range(n):
            self.pub.publish(state(self.sent))
            self.sent += 1
            if self.sent % batch == 0:
                time.sleep(pause)

    def close(self) -> None:
        self.node.destroy_node()


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_at_a_random_moment_leaves_a_bag_that_reads_to_its_last_message(
        ros_context, executor, tmp_path, signum):
    rng = np.random.default_rng(int(signum))
    stream = Stream(ros_context, executor)
    process = start(tmp_path / "bag")
    try:
        stream.wait_for_reader()
        stream.send(int(rng.integers(1, 2000)))  # the signal comes while this flows
        process.send_signal(signum)
        stream.send(200)
        _, err = process.communicate(timeout=30)
    finally:
        process.kill()
        stream.close()
    assert process.returncode == 0 and "Traceback" not in err, err
    ticks = [m.tick for _, m in read_bag(tmp_path / "bag")[TOPIC]]  # counts checked too
    assert ticks == list(range(len(ticks))) and ticks  # a prefix of the stream, no gap
    print(f"\nFIGURE recorder {signal.Signals(signum).name}: {len(ticks)} of "
          f"{stream.sent} sent recorded, bag complete, last tick {ticks[-1]}")


def cpu_ticks(pid: int) -> int:
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return int(fields[11]) + int(fields[12])  # utime + stime


def wait_until_idle(pid: int, window: float = 1.0, timeout: float = 30.0) -> None:
    """Until the process used at most 3 CPU ticks (30 ms: its idle spin and graph polls)
    in a ``window``: its queue is empty."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        before = cpu_ticks(pid)
        time.sleep(window)
        if cpu_ticks(pid) - before <= 3:
            return
    raise AssertionError(f"process {pid} never went idle")


def recovered(staging_dir) -> tuple[int, int]:
    """(messages, bytes of the file) a killed recorder left in its staging directory,
    read with the mcap stream reader up to the cut."""
    files = [os.path.join(d, f) for d, _, fs in os.walk(staging_dir) for f in fs
             if f.endswith(".mcap")]
    assert len(files) == 1, files
    messages = 0
    with open(files[0], "rb") as data:
        try:
            for record in StreamReader(data).records:
                messages += isinstance(record, Message)
        except (EndOfFile, ValueError, EOFError):
            pass  # the cut: the rest was never written
        size = os.path.getsize(files[0])
    # run_pursuit.sh's own count (no mcap library on a real ROS install) agrees.
    assert readable_messages(Path(files[0])) == messages
    return messages, size


@pytest.mark.parametrize("n", [2000, 8000])
def test_sigkill_loses_the_index_but_no_flushed_chunk(ros_context, executor, tmp_path, n):
    stream = Stream(ros_context, executor)
    process = start(tmp_path / "bag")
    try:
        stream.wait_for_reader()
        stream.send(n)
        assert stream.pub.wait_for_all_acked(Duration(seconds=30)) is True
        wait_until_idle(process.pid)  # it has taken and written every message it got
        time.sleep(FLUSH_PERIOD + 0.2)  # and its flush timer has fired since
        process.send_signal(signal.SIGKILL)
        process.wait(timeout=10)
    finally:
        process.kill()
        stream.close()
    assert not (tmp_path / "bag").exists()  # never finished: no rosbag2 bag at all
    staging = [p for p in tmp_path.iterdir() if p.name.endswith(".recording")]
    assert len(staging) == 1
    messages, size = recovered(staging[0])
    one = len(serialize_message(state(0)))
    lost = n - messages
    print(f"\nFIGURE recorder SIGKILL after {n} messages of {one} B: {messages} readable "
          f"from the {size} B left on disk, {lost} lost ({lost * one} B of payload); no "
          f"metadata.yaml, so no rosbag2 reader opens it")
    # Before the flush (rosbags' 1 MiB chunks only) 2000 states left 0 bytes, and 8000
    # left 6111 readable.
    assert messages == n, f"{lost} lost"


def test_a_flushed_chunk_is_readable_before_the_close_and_the_bag_the_same_after(tmp_path):
    """``flush_chunk``: what was written is on disk for the stream reader at once, and
    the closed bag (more, smaller chunks) reads back whole, in order."""
    typestore = build_typestore()
    msgtype = "pursuit_msgs/msg/WorldState"
    bag = BagWriter(tmp_path / "bag", typestore=typestore)
    for tick in range(30):
        bag.write_message(TOPIC, msgtype, typestore.deserialize_cdr(
            serialize_message(state(tick)), msgtype), 1000 + tick)
        if tick % 10 == 9:
            assert flush_chunk(bag)
    assert not flush_chunk(bag)  # nothing new since the last flush
    staging = [p for p in tmp_path.iterdir() if p.name.endswith(".recording")]
    assert recovered(staging[0])[0] == 30
    # A file cut inside a chunk (a kill while the OS wrote it): both counts stop before.
    cut = tmp_path / "cut" / "bag.mcap"
    cut.parent.mkdir()
    whole = next(staging[0].rglob("*.mcap")).read_bytes()
    cut.write_bytes(whole[:len(whole) - 500])
    assert recovered(cut.parent)[0] == 20
    bag.close()
    assert [m.tick for _, m in read_bag(tmp_path / "bag")[TOPIC]] == list(range(30))
