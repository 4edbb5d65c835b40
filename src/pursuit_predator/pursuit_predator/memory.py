"""Sighting memory: the last known cell of every evader, own and broadcast.

With the paper's perfect communication every robot merges every robot's sightings, so
all memories are equal; the merge is deterministic (latest tick wins, then the lowest
predator id) so that the order in which messages arrive does not matter.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from .last_call import LastCall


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

    Shared state (for speed, same results): in one process every robot merges the
    tick's full batch of sightings into an equal memory, R merges of some 200 sightings
    a tick. So the state (``_best``, ``_forgotten``) is never changed in place: a merge
    or a forget builds new dicts, and the ones every robot builds alike are remembered
    (``last_call``): the tick's batch onto the last shared state, a capture. The robots
    then hold one state object. ``_best`` is ``_base`` with the sightings ``_since``
    merged on top (a robot's own sightings before everybody's batch): as the merge is
    a maximum, merging a batch that holds all of ``_since`` onto ``_base`` gives the
    same memory as merging it onto ``_best``.
    """

    def __init__(self) -> None:
        self._best: dict[int, Sighting] = {}
        self._forgotten: dict[int, int] = {}
        self._base = self._best
        self._since: tuple[Sighting, ...] = ()
        self._known: tuple[Sighting, ...] = ()
        self._known_of: dict[int, Sighting] | None = self._best

    def add(self, sighting: Sighting) -> bool:
        """Merge one sighting; True if it changed the memory."""
        before = self._best.get(sighting.evader_id)
        self.merge((sighting,))
        return before is not sighting and self._best.get(sighting.evader_id) is sighting

    def merge(self, sightings: Iterable[Sighting]) -> None:
        batch = tuple(sightings)
        if not batch:
            return
        if self._since and not self._since_within(batch):
            self._base, self._since = self._best, ()
        base, forgotten = self._base, self._forgotten
        self._best = _LAST_MERGE.get((base, forgotten, batch),
                                     lambda: _merged(base, forgotten, batch))
        self._since = batch

    def forget(self, evader_id: int, tick: int) -> None:
        """The evader was captured at the end of ``tick``: drop what we knew."""
        best, forgotten = self._best, self._forgotten
        self._best, self._forgotten = _LAST_FORGET.get(
            (best, forgotten, evader_id, tick), lambda: _forgot(best, forgotten, evader_id, tick))
        self._base, self._since = self._best, ()

    def get(self, evader_id: int) -> Sighting | None:
        return self._best.get(evader_id)

    def known(self) -> tuple[Sighting, ...]:
        """Every remembered sighting, by evader id (one tuple per state, shared)."""
        if self._known_of is not self._best:
            best = self._best
            self._known = _LAST_KNOWN.get(_Same(best),
                                          lambda: tuple(best[k] for k in sorted(best)))
            self._known_of = best
        return self._known

    def _since_within(self, batch: tuple[Sighting, ...]) -> bool:
        held = _LAST_SET.get(batch, lambda: frozenset(batch))
        return all(s in held for s in self._since)

    def __contains__(self, evader_id: int) -> bool:
        return evader_id in self._best

    def __len__(self) -> int:
        return len(self._best)


class _Same:
    """A memo key that matches only the very same object (a state is never changed
    in place, so identity means equal contents, and comparing is free)."""

    __slots__ = ("obj",)

    def __init__(self, obj: object):
        self.obj = obj

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Same) and other.obj is self.obj

    def __hash__(self) -> int:
        return id(self.obj)


_LAST_MERGE: LastCall[dict[int, Sighting]] = LastCall()
_LAST_FORGET: LastCall[tuple[dict[int, Sighting], dict[int, int]]] = LastCall()
_LAST_KNOWN: LastCall[tuple[Sighting, ...]] = LastCall()
_LAST_SET: LastCall[frozenset[Sighting]] = LastCall()


def _merged(base: dict[int, Sighting], forgotten: dict[int, int],
            batch: tuple[Sighting, ...]) -> dict[int, Sighting]:
    """``base`` with ``batch`` merged in (latest tick, then lowest predator id), new dict."""
    best = dict(base)
    for sighting in batch:
        if sighting.tick <= forgotten.get(sighting.evader_id, -1):
            continue
        old = best.get(sighting.evader_id)
        if old is None or sighting.supersedes(old):
            best[sighting.evader_id] = sighting
    return best


def _forgot(best: dict[int, Sighting], forgotten: dict[int, int], evader_id: int,
            tick: int) -> tuple[dict[int, Sighting], dict[int, int]]:
    """(best, forgotten) after ``forget(evader_id, tick)``, new dicts."""
    forgotten = {**forgotten, evader_id: max(tick, forgotten.get(evader_id, -1))}
    old = best.get(evader_id)
    if old is not None and old.tick <= tick:
        best = {k: v for k, v in best.items() if k != evader_id}
    return best, forgotten
