"""Start, watch and stop the processes of one pursuit (no ROS here: plain subprocesses).

Every node is started through its script in ``scripts/`` (which runs ``ros2 run`` when
a ``ros2`` command exists, else the installed executable), each in a process group of
its own with its output in ``logs/<name>.log``. ``stop_all`` terminates, then
interrupts, then kills, so a run never leaves a process behind, even when it is itself
interrupted. SIGTERM comes first: under rclpy's own handlers it shuts the node's context
down, while SIGINT raised KeyboardInterrupt inside whatever callback ran (a "[FATAL]
Exception in ... callback" traceback in the node's log; SIGINT to a busy robot, 2
tracebacks in 3 runs; SIGTERM, none in 3), and the recorder and the world treat both
alike.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path


@dataclass
class Managed:
    name: str
    process: subprocess.Popen
    log_path: Path

    @property
    def running(self) -> bool:
        return self.process.poll() is None

    def signal(self, sig: int) -> None:
        if self.running:
            try:
                os.killpg(self.process.pid, sig)
            except ProcessLookupError:
                pass


class ProcessGroup:
    """The processes of one run, stopped together."""

    def __init__(self, log_dir: Path, env: dict[str, str]):
        self.log_dir = log_dir
        self.env = env
        self.members: list[Managed] = []
        log_dir.mkdir(parents=True, exist_ok=True)

    def start(self, name: str, command: list[str]) -> Managed:
        log_path = self.log_dir / f"{name}.log"
        log = open(log_path, "wb")  # noqa: SIM115 - handed to the child, closed below
        try:
            process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT,
                                       stdin=subprocess.DEVNULL, env=self.env,
                                       start_new_session=True)
        finally:
            log.close()
        managed = Managed(name, process, log_path)
        self.members.append(managed)
        return managed

    def failed(self) -> list[Managed]:
        """Members that exited with an error status."""
        return [m for m in self.members if not m.running and m.process.returncode not in (0,)]

    STOP_SIGNALS = (signal.SIGTERM, signal.SIGINT, signal.SIGKILL)

    def stop_all(self, grace: float = 5.0) -> None:
        """SIGTERM, then SIGINT, then SIGKILL, each after ``grace`` seconds at most."""
        for sig in self.STOP_SIGNALS:
            alive = [m for m in self.members if m.running]
            if not alive:
                return
            for member in alive:
                member.signal(sig)
            deadline = time.monotonic() + grace
            while time.monotonic() < deadline and any(m.running for m in alive):
                time.sleep(0.05)
        for member in self.members:
            try:
                member.process.wait(timeout=1.0)
            except subprocess.TimeoutExpired:
                pass

    def last_lines(self, member: Managed, count: int = 5) -> str:
        try:
            lines = member.log_path.read_text(errors="replace").splitlines()
        except OSError:
            return ""
        return "\n".join(lines[-count:])
