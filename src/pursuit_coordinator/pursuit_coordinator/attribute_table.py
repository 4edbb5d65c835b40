"""The tick's attribute records as a read-only mapping over per-robot columns.

The coordinator reads attributes by key, ``(predator id, evader id)``, and only for
the waiting evaders and the available robots. In one process (the headless runner)
the robots' columns can be handed over as they are: a record is built when it is read,
instead of 55,000 records a tick at 512 robots being built, copied and collected (and
the headless runner's columns compute their values only then as well).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

from .attributes import PredatorAttributes


class Columns(Protocol):
    """One robot's attributes by evader id (``AttributeColumns`` of the robot, or
    ``LazyColumns``, which computes them when read)."""

    predator_id: int
    busy: bool
    evader_ids: Sequence[int]

    def value_of(self, evader_id: int) -> tuple[float, float, float, int, float] | None:
        """(force, cab, eli, path length, cost) of ``evader_id``, None when the robot
        does not remember it."""
        ...


@dataclass
class Broadcasts:
    """Robots' broadcasts for one evader, one list per field (a sample set's input)."""

    pids: list[int] = field(default_factory=list)
    force: list[float] = field(default_factory=list)
    eli: list[float] = field(default_factory=list)
    path_length: list[int] = field(default_factory=list)
    cost: list[float] = field(default_factory=list)
    busy: list[bool] = field(default_factory=list)

    def add(self, pid: int, force: float, eli: float, path_length: int, cost: float,
            busy: bool) -> None:
        self.pids.append(pid)
        self.force.append(force)
        self.eli.append(eli)
        self.path_length.append(path_length)
        self.cost.append(cost)
        self.busy.append(busy)


def broadcasts_of(attributes: Mapping[tuple[int, int], PredatorAttributes], evader_id: int,
                  pids: Iterable[int]) -> Broadcasts:
    """``AttributeTable.broadcasts`` of any mapping of records (the ROS node's dict, a
    test's): the same values, read record by record."""
    if isinstance(attributes, AttributeTable):
        return attributes.broadcasts(evader_id, pids)
    out = Broadcasts()
    for pid in pids:
        a = attributes.get((pid, evader_id))
        if a is not None:
            out.add(pid, a.force, a.eli, a.path_length, a.cost, a.busy)
    return out


class AttributeTable(Mapping[tuple[int, int], PredatorAttributes]):
    """``(predator id, evader id) -> PredatorAttributes``, the same records (and, when
    iterated, the same order: robots as given, each robot's evaders in its order) as
    a dict filled from each robot's records in turn."""

    def __init__(self, columns: Sequence[Columns]):
        self._robots: dict[int, Columns] = {}
        for c in columns:
            if c.predator_id in self._robots:
                raise ValueError(f"predator {c.predator_id} has two sets of columns")
            self._robots[c.predator_id] = c

    def get(self, key, default=None):
        # By evader id: the coordinator asks about every available robot for each
        # waiting evader, and a position index per robot (built on first read, about
        # 230 robots a tick at 512) cost more than the look-ups it served.
        pid, eid = key
        c = self._robots.get(pid)
        found = None if c is None else c.value_of(eid)
        if found is None:
            return default
        force, cab, eli, path_length, cost = found
        return PredatorAttributes(pid, eid, force, cab, eli, path_length, cost, c.busy)

    def broadcasts(self, evader_id: int, pids: Iterable[int]) -> Broadcasts:
        """What a sample set reads of ``evader_id`` from each of ``pids`` that remembers
        it, in their order: the values ``get`` gives, without a record per pair (hundreds
        of robots a waiting evader at 512 robots)."""
        out = Broadcasts()
        for pid in pids:
            c = self._robots.get(pid)
            found = None if c is None else c.value_of(evader_id)
            if found is not None:
                out.add(pid, found[0], found[2], found[3], found[4], c.busy)
        return out

    def __getitem__(self, key: tuple[int, int]) -> PredatorAttributes:
        record = self.get(key)
        if record is None:
            raise KeyError(key)
        return record

    def __contains__(self, key) -> bool:
        pid, eid = key
        robot = self._robots.get(pid)
        return robot is not None and eid in robot.evader_ids  # no values computed

    def __iter__(self) -> Iterator[tuple[int, int]]:
        for pid, c in self._robots.items():
            for eid in c.evader_ids:
                yield pid, eid

    def __len__(self) -> int:
        return sum(len(c.evader_ids) for c in self._robots.values())
