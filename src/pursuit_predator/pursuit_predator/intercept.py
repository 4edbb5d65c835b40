"""Interception: the deadlock breaker for a tail chase down an endless lane (ours).

The spec's motion (section 4) sends every member to a free 4-neighbour of the forecast
c^ along a shortest path. Against an evader that flees in a straight line this can
never succeed for a member behind it: both move one cell per tick, the evader first, so
the member's path length to its target stays the same forever. On an obstacle-free row
or column of a torus the lane has no end; the evader runs round the torus with its team
in tow, and the configuration repeats exactly every W (or H) ticks (seeds 3, 12, 26, 34
of the default setting were censored this way before this module).

The breaker, a pure function of what every robot shares (sightings, poses, teams), so
every robot computes the same for everyone:

* ``FlightTracker`` follows each evader's observed moves: its heading and for how many
  consecutive ticks it has moved that way (its straight ``run``);
* a member of the evader's team *intercepts* when the evader has run straight for at
  least ``intercept_after`` ticks and is forecast to go on, the member cannot reach a
  free neighbour of c^ this tick, is not in front of the evader, and an interception
  point exists: the first j >= 0 for which some free neighbour of r_j (the cell the
  evader reaches j ticks after c^ if it keeps its heading) is at most j + 1 steps away.
  The member heads for that neighbour, the cell straight ahead of r_j first. On a torus
  lane that is the other way round, so the member meets the evader head-on;
* the decision is kept (the member is *committed* to that heading) while it stays in the
  same team, behind the evader, and an interception point exists along the heading,
  even when the evader stops fleeing because the member has left its alert range
  (otherwise members would turn round and back again). It ends once the member is in
  front, i.e. nearer the cell ahead of the evader than the evader's own cell.

A lane that ends at an obstacle has no interception point for a member behind; it keeps
the spec's motion, and the wall ends the chase. Intercepting members take no part in
their team's target assignment (``targets.assign_all_targets``).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from pursuit_sim.grid import ACTIONS, STAY, Grid

from .last_call import LastCall
from .memory import Sighting


@dataclass(frozen=True)
class Flight:
    """An evader's latest observed cell and tick, its heading and straight run."""

    cell: int
    tick: int
    heading: int  # the action of its latest move; STAY when it did not move
    run: int  # consecutive ticks it has moved along ``heading`` (0 for STAY)


def move_action(grid: Grid, a: int, b: int) -> int | None:
    """The action taking ``a`` to ``b`` in one tick (STAY if equal), else None."""
    if a == b:
        return STAY
    for action in ACTIONS[1:]:
        if grid.target(a, action) == b:
            return action
    return None


class FlightTracker:
    """Per evader id, its ``Flight``; fed once per tick with the merged memory.

    ``flights`` is never changed in place (each update builds a new dict) and updates
    are remembered (``last_call``): the robots of one process, fed the same memory,
    share one dict instead of each keeping an equal copy.
    """

    def __init__(self, grid: Grid):
        self.grid = grid
        self.flights: dict[int, Flight] = {}
        self._observed: tuple = ()  # (tick, known, flights) of the last observe

    def observe(self, tick: int, known: Iterable[Sighting]) -> None:
        """Take the sightings of ``tick`` (older ones change nothing); idempotent."""
        grid, flights, known = self.grid, self.flights, tuple(known)
        if self._observed == (tick, known, flights):
            return  # observed already: a second call would change nothing
        self.flights = _LAST_OBSERVE.get((grid, tick, known, flights),
                                         lambda: _observed(grid, flights, tick, known))
        self._observed = (tick, known, self.flights)

    def forget(self, evader_id: int) -> None:
        """The evader was captured and relocated: its flight is over."""
        flights = self.flights
        if evader_id in flights:
            self.flights = _LAST_FORGET.get(
                (flights, evader_id),
                lambda: {k: v for k, v in flights.items() if k != evader_id})


_LAST_OBSERVE: LastCall[dict[int, Flight]] = LastCall()
_LAST_FORGET: LastCall[dict[int, Flight]] = LastCall()


def _observed(grid: Grid, flights: dict[int, Flight], tick: int,
              known: tuple[Sighting, ...]) -> dict[int, Flight]:
    """``flights`` after the sightings of ``tick`` (the same dict if none is new)."""
    out = None
    for s in known:
        if s.tick != tick:
            continue
        old = flights.get(s.evader_id)
        if old is not None and old.tick == tick:
            continue
        action = None
        if old is not None and old.tick == tick - 1:
            action = move_action(grid, old.cell, s.cell)
        if action is None or action == STAY:
            new = Flight(s.cell, tick, STAY, 0)
        else:
            new = Flight(s.cell, tick, action, old.run + 1 if action == old.heading else 1)
        if out is None:
            out = dict(flights)
        out[s.evader_id] = new
    return flights if out is None else out


def in_front(grid: Grid, member: int, evader: int, heading: int) -> bool:
    """True when ``member`` is nearer the cell ahead of ``evader`` than ``evader``
    itself (or the lane ends right ahead, so the evader has to turn anyway)."""
    ahead = grid.target(evader, heading)
    if ahead < 0:
        return True
    row = grid.near_rows[member]  # members change cells every tick: no whole row
    return row[ahead] < row[evader]


def interception_point(grid: Grid, member: int, forecast: int, heading: int) -> int | None:
    """The cell ``member`` should head for to meet an evader at c^ = ``forecast`` that
    keeps ``heading``; None when the lane ends (obstacle, border) or closes on itself
    before one exists. See the module docstring for the rule."""
    row = grid.near_rows[member]
    cell, seen, j = forecast, {forecast}, 0
    while True:
        ahead = grid.target(cell, heading)
        reachable = [n for n in grid.neighbours(cell) if row[n] <= j + 1]
        if reachable:
            return min(reachable, key=lambda n: (n != ahead, row[n], n))
        if ahead < 0 or ahead in seen:
            return None
        cell, j = ahead, j + 1
        seen.add(cell)


def plan_intercepts(grid: Grid, teams: Mapping[int, Sequence[int]],
                    predator_cells: Mapping[int, int], forecasts: Mapping[int, int],
                    evader_cells: Mapping[int, int], flights: Mapping[int, Flight],
                    committed: Mapping[int, tuple[int, int]], tick: int,
                    after: int) -> tuple[dict[int, int], dict[int, tuple[int, int]]]:
    """(predator id -> interception cell, the new commitments pid -> (evader, heading)).

    Members as in ``assign_all_targets`` (a predator listed twice keeps its lowest
    evader id; members without a pose or teams without a forecast are skipped).
    """
    targets: dict[int, int] = {}
    commits: dict[int, tuple[int, int]] = {}
    rows = grid.near_rows  # from members' cells, new every tick: no whole rows
    taken: set[int] = set()
    for eid in sorted(teams):
        if eid not in forecasts or eid not in evader_cells:
            continue
        ids = sorted(p for p in set(teams[eid]) if p in predator_cells and p not in taken)
        taken.update(ids)
        evader, c_hat = evader_cells[eid], forecasts[eid]
        flight = flights.get(eid)
        fleeing = (flight is not None and flight.tick == tick and flight.run >= after
                   and flight.cell == evader and grid.target(evader, flight.heading) == c_hat)
        near = grid.neighbours(c_hat) or (c_hat,)
        for pid in ids:
            cell = predator_cells[pid]
            old = committed.get(pid)
            if old is not None and old[0] == eid:
                heading = old[1]
            elif fleeing:
                heading = flight.heading
            else:
                continue
            if min(rows[cell][n] for n in near) <= 1 or in_front(grid, cell, evader, heading):
                continue
            point = interception_point(grid, cell, c_hat, heading)
            if point is not None:
                targets[pid] = point
                commits[pid] = (eid, heading)
    return targets, commits
