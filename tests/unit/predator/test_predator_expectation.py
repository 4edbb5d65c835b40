"""The searching expectation v(x, t), G(y, t), local-max search and its fallback."""

from __future__ import annotations

import numpy as np
import pytest

from pursuit_predator.expectation import ExpectationMap, SightIndex, search_action
from pursuit_sim.grid import EAST, NORTH, SOUTH, STAY
from pursuit_sim.perception import SightTable

pytestmark = pytest.mark.unit


def make_map(grid, radius=3.0):
    return ExpectationMap(grid, SightIndex(SightTable(grid, radius)))


def test_start_is_one_on_free_cells_and_zero_on_obstacles(scene):
    grid, _, _ = scene(["....", ".##.", "...."])
    v = make_map(grid).v
    assert np.array_equal(v, (~grid.blocked_flat).astype(float))


def test_update_zeroes_sight_and_regrows_elsewhere(open_grid):
    grid = open_grid(20, 7)
    emap = make_map(grid)
    a, b = grid.index(3, 3), grid.index(15, 3)
    near_a = grid.cells_within(a, 3.0)
    near_b = grid.cells_within(b, 3.0)
    assert emap.update([a]) == len(near_a)  # first tick: everything seen is new
    assert np.all(emap.v[near_a] == 0.0)
    assert np.all(np.delete(emap.v, near_a) == 1.0)

    d_new = emap.update([b])  # the predator jumps: all of near_b is newly seen
    assert d_new == len(near_b)
    n_free = grid.n_free
    assert np.all(emap.v[near_b] == 0.0)
    assert np.allclose(emap.v[near_a], d_new / n_free)

    assert emap.update([b]) == 0  # nothing new: regrowth is max(dN, 1) / N_X = 1 / N_X
    assert np.allclose(emap.v[near_a], (d_new + 1) / n_free)
    assert np.all(emap.v[near_b] == 0.0)


def test_obstacles_stay_zero_and_values_cap_at_one(scene):
    grid, preds, _ = scene([
        "..........",
        "..####....",
        "0.........",
    ])
    emap = make_map(grid)
    for _ in range(200):
        emap.update([preds[0]])
    v = emap.v
    assert np.all(v[grid.blocked_flat] == 0.0)
    assert v.max() <= 1.0
    assert np.all(v[grid.cells_within(preds[0], 3.0)] == 0.0)


def test_gain_sums_v_over_the_sight_disc(open_grid):
    grid = open_grid(12, 12)
    emap = make_map(grid)
    cell = grid.index(6, 6)
    emap.update([cell])
    north = grid.index(6, 7)
    fresh = set(grid.cells_within(north, 3.0).tolist()) - set(grid.cells_within(cell, 3.0).tolist())
    assert emap.gain([cell, north]).tolist() == [0.0, float(len(fresh))]


def test_local_max_picks_the_richest_neighbour(scene):
    # Obstacles cut the frontiers north, east and west; south sees 7 fresh free cells.
    grid, preds, _ = scene([
        "...........",
        "...........",
        "#########..",
        "........#..",
        "..#.....#..",
        "..#..0..#..",
        "..#.....#..",
        "...........",
        "...........",
        "...........",
        "...........",
    ])
    emap = make_map(grid)
    emap.update([preds[0]])
    me = preds[0]
    cands = [me] + [grid.target(me, a) for a in (NORTH, EAST, SOUTH, 4)]
    gains = emap.gain(cands)
    assert int(np.argmax(gains)) == SOUTH and gains[SOUTH] > max(gains[[0, 1, 2, 4]])
    assert search_action(emap, me, occupied=set(), fallback=False, threshold=0.0) == SOUTH
    # the south cell taken: the next best of the remaining candidates
    taken = {grid.target(me, SOUTH)}
    rest = [STAY, NORTH, EAST, 4]
    expected = rest[int(np.argmax(gains[rest]))]
    assert search_action(emap, me, occupied=taken, fallback=False, threshold=0.0) == expected


def test_local_max_ties_go_to_the_lowest_action(open_grid):
    grid = open_grid(15, 15)
    emap = make_map(grid)
    me = grid.index(7, 7)
    emap.update([me])
    assert search_action(emap, me, occupied=set(), fallback=False, threshold=0.0) == NORTH


def walk(emap, start, steps, fallback):
    grid, cell = emap.grid, start
    for _ in range(steps):
        action = search_action(emap, cell, occupied=set(), fallback=fallback, threshold=1.0)
        nxt = grid.target(cell, action)
        cell = cell if nxt < 0 else nxt
    return cell


def test_fallback_leaves_a_scouted_region(open_grid):
    grid = open_grid(30, 9)
    emap = make_map(grid)
    xs = np.arange(grid.n_cells) % grid.width
    emap.values[:-1] = np.where(xs >= 22, 1.0, 0.0)  # west of x = 22 is scouted
    start = grid.index(4, 4)
    assert walk(emap, start, 30, fallback=False) == start  # G = 0 everywhere: it stalls
    end = walk(emap, start, 30, fallback=True)
    assert grid.coords(end)[0] >= 22 - 3  # the unscouted region is in sight


def test_richest_cell_ties_go_to_the_nearest_then_lowest_index(open_grid):
    grid = open_grid(10, 10)
    emap = make_map(grid)
    emap.values[:-1] = 0.0
    far, near_hi, near_lo = grid.index(9, 9), grid.index(4, 2), grid.index(2, 4)
    emap.values[[far, near_hi, near_lo]] = 0.5
    origin = grid.index(3, 3)
    assert emap.richest_cell(origin) == min(near_hi, near_lo)
    emap.values[:-1] = 0.0
    assert emap.richest_cell(origin) is None
