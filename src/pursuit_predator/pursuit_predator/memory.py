"""Sighting memory: the last known cell of every evader, own and broadcast.

With the paper's perfect communication every robot merges every robot's sightings, so
all memories are equal; the merge is deterministic (latest tick wins, then the lowest
predator id) so that the order in which messages arrive does not matter.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass


@dataclass(frozen=True)
class Sighting:
    """Evader ``evader_id`` of type ``evader_type`` seen at ``cell`` at the start of
    ``tick`` by predator ``predator_id``."""

    evader_id: int
    evader_type: int
    cell: int
    tick: int
    predator_id: int

    def supersedes(self, other: Sighting) -> bool:
        """True when this sighting should replace ``other`` in a memory."""
        return (self.tick, -self.predator_id) > (other.tick, -other.predator_id)


class SightingMemory:
    """Per evader id, the best sighting so far; captured evaders are forgotten.

    After a capture the evader slot is relocated, so sightings up to the capture tick
    are stale: ``forget`` drops the entry and refuses those late-arriving messages.
    """

    def __init__(self) -> None:
        self._best: dict[int, Sighting] = {}
        self._forgotten: dict[int, int] = {}

    def add(self, sighting: Sighting) -> bool:
        """Merge one sighting; True if it changed the memory."""
        if sighting.tick <= self._forgotten.get(sighting.evader_id, -1):
            return False
        old = self._best.get(sighting.evader_id)
        if old is None or sighting.supersedes(old):
            self._best[sighting.evader_id] = sighting
            return True
        return False

    def merge(self, sightings: Iterable[Sighting]) -> None:
        for sighting in sightings:
            self.add(sighting)

    def forget(self, evader_id: int, tick: int) -> None:
        """The evader was captured at the end of ``tick``: drop what we knew."""
        self._forgotten[evader_id] = max(tick, self._forgotten.get(evader_id, -1))
        old = self._best.get(evader_id)
        if old is not None and old.tick <= tick:
            del self._best[evader_id]

    def get(self, evader_id: int) -> Sighting | None:
        return self._best.get(evader_id)

    def known(self) -> tuple[Sighting, ...]:
        """Every remembered sighting, by evader id."""
        return tuple(self._best[k] for k in sorted(self._best))

    def __contains__(self, evader_id: int) -> bool:
        return evader_id in self._best

    def __len__(self) -> int:
        return len(self._best)
