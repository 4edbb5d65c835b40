"""The live progress line of a ROS run: a small monitor node inside the launcher.

It listens to the world state, the teams and the captures, and redraws one line
(``tick 123/1500 | captures 2/4 | teams E0:[1,4] E3:[0,2,5,7]``); on a terminal the
line is rewritten in place, otherwise a line is printed every ``every`` ticks. With
``view`` (``run_pursuit.sh --view``) and a terminal, the grid of the latest tick is
redrawn above the line (``terminal_view``); without a terminal ``view`` changes nothing,
so a piped run's output stays the plain progress lines.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

import rclpy
from nav_msgs.msg import OccupancyGrid
from pursuit_msgs.msg import TeamAssignmentArray, WorldState
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

from pursuit_sim.ros_interface import LATEST_QOS, MAP_QOS, Topics
from pursuit_sim.ros_world_messages import blocked_from_occupancy

from .run_config import RunConfig
from .terminal_view import TerminalFrame, render


class ProgressLine:
    """Owns its own rclpy context, so it never touches the caller's."""

    def __init__(self, config: RunConfig, out: TextIO, prefix: str = "/pursuit",
                 every: int = 50, view: bool = False):
        self.config, self.out, self.every = config, out, every
        self.tty = out.isatty()
        self.view = view and self.tty
        self.blocked: list[list[bool]] | None = None
        self.state: WorldState | None = None
        self.frame = TerminalFrame(out)
        self._drawn = ""
        self.tick = 0
        self.seen_state = False  # a world state has arrived: tick 0 has begun
        self.finished = False  # the final world state has arrived: the episode is over
        self.captures = 0
        self.teams: dict[int, list[int]] = {}
        self._printed_tick = -1
        self.context = Context()
        rclpy.init(context=self.context)
        self.node = Node("run_monitor", context=self.context, namespace=prefix)
        topics = self.topics = Topics(prefix)
        self.node.create_subscription(WorldState, topics.world_state, self._on_state,
                                      LATEST_QOS)
        self.node.create_subscription(TeamAssignmentArray, topics.teams, self._on_teams,
                                      LATEST_QOS)
        if self.view:
            self.node.create_subscription(OccupancyGrid, topics.map, self._on_map, MAP_QOS)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def another_world(self, seconds: float = 2.0) -> bool:
        """True when a world already publishes this prefix's world_state on our domain
        (another pursuit, or one left running), looked for over ``seconds`` of
        discovery: its robots would answer ours, tick by tick."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            if self.node.count_publishers(self.topics.world_state) > 0:
                return True
            self.executor.spin_once(timeout_sec=0.05)
        return False

    @property
    def latest_tick(self) -> int | None:
        """The latest tick seen; None before the first world state."""
        return self.tick if self.seen_state else None

    def _on_state(self, message: WorldState) -> None:
        self.seen_state = True
        self.finished = self.finished or bool(message.finished)
        self.tick = max(self.tick, message.tick)
        self.captures = max(self.captures, message.captures)
        if self.view and (self.state is None or message.tick >= self.state.tick):
            self.state = message

    def _on_map(self, message: OccupancyGrid) -> None:
        self.blocked = blocked_from_occupancy(message).tolist()

    def grid_lines(self) -> list[str]:
        """The latest tick's grid (empty until both the map and a state have arrived)."""
        state = self.state
        if self.blocked is None or state is None:
            return []
        width = int(state.width)
        return render(self.blocked, [p.cell.y * width + p.cell.x for p in state.predators],
                      [e.cell.y * width + e.cell.x for e in state.evaders],
                      [int(e.type) for e in state.evaders], self.teams)

    def _on_teams(self, message: TeamAssignmentArray) -> None:
        if message.tick >= self.tick:
            self.teams = {t.evader_id: list(t.members) for t in message.teams}

    def text(self) -> str:
        w = self.config.world
        teams = " ".join(f"E{e}:[{','.join(map(str, m))}]" for e, m in sorted(self.teams.items()))
        return (f"tick {self.tick}/{w.max_ticks} | captures {self.captures}/{w.n_evaders} | "
                f"teams {teams or '-'}")

    def say(self, text: str) -> None:
        """One line on stderr below the progress line (on a terminal, off its line)."""
        print(("\n" if self.tty or self.view else "") + text, file=sys.stderr, flush=True)

    def poll(self, timeout: float = 0.0) -> None:
        """Wait ``timeout`` s, take the latest state and teams, then redraw.

        Sleeping rather than spinning for the wait: a spin returns at every sample, and
        the line needs no more than ten redraws a second (the readers keep only the
        latest sample, so nothing piles up meanwhile)."""
        if timeout > 0:
            time.sleep(timeout)
        for _ in range(3):  # a state, its teams, and the map once
            self.executor.spin_once(timeout_sec=0)
        if self.view:
            text = self.text()
            if text != self._drawn:  # a new tick, or its teams (they follow the state)
                self._drawn = text
                self.frame.draw([*self.grid_lines(), text])
        elif self.tty:
            self.out.write("\r\033[K" + self.text())
            self.out.flush()
        elif self.tick // self.every > self._printed_tick // self.every:
            self._printed_tick = self.tick
            print(self.text(), file=self.out, flush=True)

    def close(self) -> None:
        if self.view:
            self.frame.draw([*self.grid_lines(), self.text()])  # the final state
        elif self.tty:
            self.out.write("\n")
        try:
            self.executor.shutdown()
            self.node.destroy_node()
        finally:
            self.context.try_shutdown()
