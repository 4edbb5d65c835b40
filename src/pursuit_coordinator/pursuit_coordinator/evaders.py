"""The coordinator's memory of sighted evaders, built from the robots' broadcasts.

With the paper's "perfect communication" every sighting reaches the coordinator; it
keeps, per evader, the latest reported cell (latest tick wins, then the lower predator
id, so the result does not depend on message arrival order). A captured evader is
relocated by the world to an unknown cell, so it is forgotten until sighted again.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from .attributes import EvaderInfo

COORDINATOR_STREAM = 0xC0  # spawn key of the coordinator's random stream


def coordinator_rng(seed: int) -> np.random.Generator:
    """The coordinator's seeded generator: one stream of its own per run seed, the
    same in the node and in the headless runner (the world uses other streams)."""
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(COORDINATOR_STREAM,)))


@dataclass(frozen=True)
class EvaderReport:
    """One sighting as broadcast: who saw which evader where, and when."""

    predator_id: int
    evader_id: int
    evader_type: int
    cell: tuple[int, int]
    tick: int


class EvaderRegistry:
    """Last known cell and first sighting tick of every evader currently known."""

    def __init__(self) -> None:
        self._latest: dict[int, EvaderReport] = {}
        self._first_seen: dict[int, int] = {}

    def merge(self, reports: Iterable[EvaderReport]) -> None:
        for report in reports:
            held = self._latest.get(report.evader_id)
            if held is None or (report.tick, -report.predator_id) > (held.tick, -held.predator_id):
                self._latest[report.evader_id] = report
            self._first_seen.setdefault(report.evader_id, report.tick)

    def forget(self, evader_id: int) -> None:
        """Captured (and relocated): unknown until someone sees it again."""
        self._latest.pop(evader_id, None)
        self._first_seen.pop(evader_id, None)

    def infos(self) -> list[EvaderInfo]:
        """Every known evader, by id."""
        return [EvaderInfo(r.evader_id, r.evader_type, r.cell, self._first_seen[r.evader_id])
                for _, r in sorted(self._latest.items())]

    def __contains__(self, evader_id: int) -> bool:
        return evader_id in self._latest
