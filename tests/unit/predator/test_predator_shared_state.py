"""Shared state (memory, flights, expectation) gives what per-robot copies gave.

Each robot of a process used to keep its own copy of the sighting memory, the flight
tracker and the searching expectation; now equal histories share one state object.
These tests drive several robots' states with random inputs and compare every step
with the old per-robot code, kept here as the scalar reference.
"""

from __future__ import annotations

import numpy as np
import pytest

from pursuit_predator.expectation import ExpectationMap, SightIndex
from pursuit_predator.intercept import Flight, FlightTracker, move_action
from pursuit_predator.memory import Sighting, SightingMemory
from pursuit_sim.config import WorldConfig
from pursuit_sim.grid import STAY
from pursuit_sim.perception import SightTable
from pursuit_sim.world import World

pytestmark = pytest.mark.unit


class ReferenceMemory:
    """The memory as it was: one private dict, changed in place."""

    def __init__(self):
        self.best, self.forgotten = {}, {}

    def merge(self, sightings):
        for s in sightings:
            if s.tick <= self.forgotten.get(s.evader_id, -1):
                continue
            old = self.best.get(s.evader_id)
            if old is None or s.supersedes(old):
                self.best[s.evader_id] = s

    def forget(self, evader_id, tick):
        self.forgotten[evader_id] = max(tick, self.forgotten.get(evader_id, -1))
        old = self.best.get(evader_id)
        if old is not None and old.tick <= tick:
            del self.best[evader_id]

    def known(self):
        return tuple(self.best[k] for k in sorted(self.best))


def _tick_sightings(rng, tick, n_robots, n_evaders):
    own = {r: [] for r in range(n_robots)}
    for r in range(n_robots):
        for e in rng.choice(n_evaders, size=int(rng.integers(0, 3)), replace=False):
            own[r].append(Sighting(int(e), 1 + int(e) % 4, int(rng.integers(0, 50)), tick, r))
    return own


@pytest.mark.parametrize("seed", range(6))
def test_memories_match_private_copies(seed):
    rng = np.random.default_rng(seed)
    n_robots, n_evaders = 5, 8
    shared = [SightingMemory() for _ in range(n_robots)]
    private = [ReferenceMemory() for _ in range(n_robots)]
    for tick in range(40):
        own = _tick_sightings(rng, tick, n_robots, n_evaders)
        everything = [s for r in range(n_robots) for s in own[r]]
        late = rng.random() < 0.2  # a robot that missed a tick's batch merges it late
        for r in range(n_robots):
            shared[r].merge(own[r])
            private[r].merge(own[r])
            assert shared[r].known() == private[r].known()
        for r in range(n_robots):
            batch = everything if not (late and r == 0) else everything[: len(everything) // 2]
            shared[r].merge(batch)
            private[r].merge(batch)
            assert shared[r].known() == private[r].known()
        if rng.random() < 0.3:
            evader = int(rng.integers(0, n_evaders))
            for r in range(n_robots):
                shared[r].forget(evader, tick)
                private[r].forget(evader, tick)
        for r in range(n_robots):
            assert shared[r].known() == private[r].known()
            assert len(shared[r]) == len(private[r].best)
            assert all((e in shared[r]) == (e in private[r].best) for e in range(n_evaders))


def test_add_reports_a_change_like_before():
    memory = SightingMemory()
    first = Sighting(0, 1, 5, tick=3, predator_id=2)
    assert memory.add(first)
    assert not memory.add(first)  # already held
    assert not memory.add(Sighting(0, 1, 6, tick=3, predator_id=4))  # higher id loses
    assert memory.add(Sighting(0, 1, 7, tick=3, predator_id=1))
    assert memory.get(0).cell == 7


def reference_observe(grid, flights, tick, known):
    """FlightTracker.observe as it was (in place)."""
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
            flights[s.evader_id] = Flight(s.cell, tick, STAY, 0)
        else:
            run = old.run + 1 if action == old.heading else 1
            flights[s.evader_id] = Flight(s.cell, tick, action, run)


@pytest.mark.parametrize("seed", range(4))
def test_flights_match_private_copies(seed):
    world = World(WorldConfig(seed=seed))
    grid, rng = world.grid, np.random.default_rng(seed)
    free = grid.free_cells.tolist()
    cells = {e: free[int(rng.integers(0, len(free)))] for e in range(6)}
    trackers = [FlightTracker(grid) for _ in range(3)]
    reference: dict[int, Flight] = {}
    for tick in range(60):
        for e in cells:  # mostly straight runs, sometimes a turn or a stop
            moves = [c for c in grid.neighbours(cells[e])] + [cells[e]]
            cells[e] = moves[0] if rng.random() < 0.7 else moves[int(rng.integers(len(moves)))]
        known = tuple(Sighting(e, 1, c, tick if rng.random() < 0.8 else tick - 1, 0)
                      for e, c in sorted(cells.items()))
        reference_observe(grid, reference, tick, known)
        for tracker in trackers:
            tracker.observe(tick, known)
            tracker.observe(tick, known)  # idempotent
            assert tracker.flights == reference
        if rng.random() < 0.2:
            gone = int(rng.integers(0, 6))
            reference.pop(gone, None)
            for tracker in trackers:
                tracker.forget(gone)
                assert tracker.flights == reference
    assert trackers[1].flights is trackers[2].flights  # one shared dict


def reference_update(values, seen_before, sight, free, n_free, cells):
    """ExpectationMap.update as it was (in place); returns (seen, dN)."""
    seen = sight.seen_mask(cells) & free
    d_new = int(np.count_nonzero(seen & ~seen_before))
    grow = max(d_new, 1) / n_free
    np.minimum(values + grow, 1.0, out=values)
    values[seen] = 0.0
    values[~free] = 0.0
    return seen, d_new


@pytest.mark.parametrize("seed", range(3))
def test_expectation_matches_private_copies_bit_for_bit(seed):
    world = World(WorldConfig(seed=seed))
    grid, rng = world.grid, np.random.default_rng(seed)
    index = SightIndex(SightTable(grid, 3.0, True))
    maps = [ExpectationMap(grid, index) for _ in range(3)]
    free = maps[0].free
    values, seen = free.astype(np.float64), np.zeros(grid.n_cells + 1, dtype=bool)
    cells_free = grid.free_cells
    for _ in range(50):
        cells = rng.choice(cells_free, size=10, replace=False).tolist()
        seen, d_new = reference_update(values, seen, index, free, maps[0].n_free, cells)
        for emap in maps:
            assert emap.update(cells) == d_new
            assert emap.v.tobytes() == values[:-1].tobytes()
    assert maps[1].v.base is maps[2].v.base  # one shared array


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("topology", ["torus", "bounded"])
def test_nearest_labels_match_the_distance_rows(seed, topology):
    from pursuit_predator.expectation import nearest_sources
    from pursuit_sim.grid import UNREACHABLE

    world = World(WorldConfig(seed=seed, width=20, height=15, topology=topology,
                              obstacle_ratio=0.3))
    grid, rng = world.grid, np.random.default_rng(seed)
    free = grid.free_cells
    for size in (1, 3, 40):
        sources = np.sort(rng.choice(free, size=size, replace=False))
        labels, _ = nearest_sources(grid, sources)
        for cell in free.tolist():
            row = grid.distance_rows[cell]
            best = min(sources.tolist(), key=row.__getitem__)  # the old richest_cell rule
            assert labels[cell] == (best if row[best] != UNREACHABLE else -1)


def test_richest_cell_as_before_on_random_maps():
    world = World(WorldConfig(seed=5, obstacle_ratio=0.3))
    grid, rng = world.grid, np.random.default_rng(5)
    emap = ExpectationMap(grid, SightIndex(SightTable(grid, 3.0, True)))
    for _ in range(20):
        emap.update(rng.choice(grid.free_cells, size=8, replace=False).tolist())
        v = emap.v
        cands = np.flatnonzero(v >= float(v.max()) - 1e-12).tolist()
        for origin in rng.choice(grid.free_cells, size=10).tolist():
            row = grid.distance_rows[origin]
            assert emap.richest_cell(origin) == min(cands, key=row.__getitem__)


@pytest.mark.parametrize("topology", ["torus", "bounded"])
def test_lengths_to_a_richest_cell_are_its_distance_row(topology):
    world = World(WorldConfig(seed=2, width=20, height=15, topology=topology,
                              obstacle_ratio=0.3))
    grid, rng = world.grid, np.random.default_rng(2)
    emap = ExpectationMap(grid, SightIndex(SightTable(grid, 3.0, True)))
    for _ in range(6):
        emap.update(rng.choice(grid.free_cells, size=8, replace=False).tolist())
        goals = {emap.richest_cell(o) for o in rng.choice(grid.free_cells, size=10).tolist()}
        for goal in goals:
            row, want = emap.lengths_to(goal), grid.distance_rows[goal]
            assert [row[c] for c in range(grid.n_cells)] == list(want)


def test_lengths_to_need_a_richest_cell():
    grid = World(WorldConfig(seed=0, width=12, height=9)).grid
    emap = ExpectationMap(grid, SightIndex(SightTable(grid, 30.0, True)))
    emap.update(grid.free_cells[:1].tolist())  # one robot sees the whole map: all 0
    assert emap.richest_cell(0) is None
    with pytest.raises(ValueError, match="no richest cell"):
        emap.lengths_to(0)


def test_first_teams_gives_each_member_its_lowest_evader():
    from pursuit_predator.brain import first_teams

    snapshot = ((7, (1, 2)), (3, (2, 5)), (9, ()), (4, (5, 1, 8)))
    assert first_teams(snapshot) == {2: 3, 5: 3, 1: 4, 8: 4}
    assert first_teams(()) == {}
