"""Episode measures of spec section 6, and the trajectory hash.

An episode ends after ``m`` captures (counting repeat captures of a relocated slot;
m = n_evaders by default) or at ``max_ticks`` (censored: ``capture_time`` is None).
The trajectory hash is a running SHA-256 over, per tick, the predator cells then the
evader cells at the end of the tick (after moves, captures and relocations) as
little-endian int32: a ROS run and a headless run with the same seed must give the
same hex digest.
"""

from __future__ import annotations

import hashlib
import struct
from collections.abc import Sequence
from typing import Any

from .config import WorldConfig
from .events import CaptureEvent, TickResult


def positions_bytes(predator_cells: Sequence[int], evader_cells: Sequence[int]) -> bytes:
    """One tick's contribution to the trajectory hash."""
    cells = (*predator_cells, *evader_cells)
    return struct.pack(f"<{len(cells)}i", *cells)


class EpisodeMetrics:
    """Accumulates ``TickResult``s of one episode until it ends."""

    def __init__(self, captures_to_end: int, max_ticks: int):
        if captures_to_end < 1 or max_ticks < 1:
            raise ValueError("captures_to_end and max_ticks must be >= 1")
        self.captures_to_end = int(captures_to_end)
        self.max_ticks = int(max_ticks)
        self.ticks = 0
        self.captures: list[CaptureEvent] = []
        self.total_reward = 0.0
        self.predator_moves = 0
        self.invalid_actions = 0
        self.rewards: dict[int, float] = {}
        self._hash = hashlib.sha256()
        self._capture_tick: int | None = None

    @classmethod
    def for_config(cls, config: WorldConfig) -> EpisodeMetrics:
        return cls(config.n_evaders, config.max_ticks)

    # -- recording ---------------------------------------------------------------------
    def record(self, result: TickResult) -> bool:
        """Add one tick; return True when the episode has ended with it."""
        if self.done:
            raise RuntimeError("the episode has ended; start a new EpisodeMetrics")
        self.ticks = result.tick
        self._hash.update(positions_bytes(result.predator_cells, result.evader_cells))
        self.predator_moves += result.predator_moves
        self.invalid_actions += len(result.invalid)
        for event in result.captures:
            self._add_capture(event)
        return self.done

    def _add_capture(self, event: CaptureEvent) -> None:
        self.captures.append(event)
        self.total_reward += event.reward
        for p in event.team:
            self.rewards[p] = self.rewards.get(p, 0.0) + event.share
        if self._capture_tick is None and len(self.captures) >= self.captures_to_end:
            self._capture_tick = event.tick

    # -- measures ----------------------------------------------------------------------
    @property
    def done(self) -> bool:
        return self._capture_tick is not None or self.ticks >= self.max_ticks

    @property
    def censored(self) -> bool:
        """Ended at the tick limit without ``captures_to_end`` captures."""
        return self._capture_tick is None and self.ticks >= self.max_ticks

    @property
    def capture_time(self) -> int | None:
        """Ticks until the m-th capture; None while running or when censored."""
        return self._capture_tick

    @property
    def pursuit_benefit(self) -> float:
        """Total reward per predator move (the paper's Table 3 index)."""
        return self.total_reward / max(1, self.predator_moves)

    @property
    def trajectory_hash(self) -> str:
        return self._hash.hexdigest()

    def sighting_to_capture(self) -> list[int]:
        """Ticks from first sighting to capture, for the captures that were sighted."""
        return [e.ticks_since_sighting for e in self.captures
                if e.ticks_since_sighting is not None]

    def summary(self) -> dict[str, Any]:
        """JSON-serialisable record of the episode."""
        spans = self.sighting_to_capture()
        return {
            "ticks": self.ticks,
            "done": self.done,
            "censored": self.censored,
            "capture_time": self.capture_time,
            "n_captures": len(self.captures),
            "captures_to_end": self.captures_to_end,
            "max_ticks": self.max_ticks,
            "total_reward": self.total_reward,
            "predator_moves": self.predator_moves,
            "pursuit_benefit": self.pursuit_benefit,
            "invalid_actions": self.invalid_actions,
            "mean_sighting_to_capture": sum(spans) / len(spans) if spans else None,
            "rewards": {str(p): r for p, r in sorted(self.rewards.items())},
            "captures": [e.to_dict() for e in self.captures],
            "trajectory_hash": self.trajectory_hash,
        }
