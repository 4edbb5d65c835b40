"""Greedy motion: a step never increases the path length when a free step exists."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pursuit_predator.greedy import split_occupied, step_towards
from pursuit_sim.grid import ACTIONS, EAST, NORTH, STAY, Grid

pytestmark = pytest.mark.unit


@st.composite
def scenes(draw):
    width = draw(st.integers(4, 9))
    height = draw(st.integers(4, 9))
    topology = draw(st.sampled_from(["torus", "bounded"]))
    density = draw(st.floats(0.0, 0.35))
    seed = draw(st.integers(0, 2**16))
    blocked = np.random.default_rng(seed).random((height, width)) < density
    grid = Grid(blocked, topology)
    free = grid.free_cells.tolist()
    if len(free) < 2:
        blocked[:] = False
        grid = Grid(blocked, topology)
        free = grid.free_cells.tolist()
    cell = draw(st.sampled_from(free))
    goal = draw(st.sampled_from(free))
    hard = frozenset(draw(st.lists(st.sampled_from(free), max_size=4))) - {cell}
    soft = frozenset(draw(st.lists(st.sampled_from(free), max_size=4))) - {cell}
    return grid, cell, goal, hard, soft


@settings(max_examples=60, deadline=None)
@given(scenes())
def test_step_never_increases_path_length(data):
    grid, cell, goal, hard, soft = data
    rows = grid.distance_rows
    action = step_towards(grid, cell, goal, hard, soft)
    reached = cell if action == STAY else grid.target(cell, action)
    assert reached >= 0, "the step must lead into a free cell"
    assert reached == cell or reached not in hard
    assert rows[reached][goal] <= rows[cell][goal]
    free_steps = [c for c in (grid.target(cell, a) for a in ACTIONS[1:])
                  if c >= 0 and c not in hard]
    closer = [c for c in free_steps if rows[c][goal] < rows[cell][goal]]
    if closer:  # a free step that shortens the path exists: the best one is taken
        assert rows[reached][goal] == min(rows[c][goal] for c in closer)


def test_soft_cells_lose_ties_but_are_not_avoided(scene):
    grid, _, _ = scene(["....", "....", "....", "...."])
    start, goal = grid.index(0, 0), grid.index(2, 2)
    north, east = grid.target(start, NORTH), grid.target(start, EAST)
    assert step_towards(grid, start, goal) == NORTH  # tie: the lowest action
    assert step_towards(grid, start, goal, soft={north}) == EAST
    assert step_towards(grid, start, goal, soft={north, east}) == NORTH
    assert step_towards(grid, start, goal, hard={north, east}) == STAY


def test_split_occupied_follows_the_id_order_rule():
    hard, soft = split_occupied(3, {1: 10, 3: 11, 5: 12}, evader_cells=[13])
    assert hard == {12, 13} and soft == {10}


@pytest.mark.parametrize("seed", range(6))
def test_capture_index_gives_capturing_step_for_every_robot(seed):
    """The shared index against the scalar reference on random crowded scenes."""
    from pursuit_predator.greedy import CaptureIndex, capturing_step
    from pursuit_sim.config import WorldConfig
    from pursuit_sim.world import World

    grid = World(WorldConfig(seed=seed, width=16, height=12, obstacle_ratio=0.2)).grid
    rng = np.random.default_rng(seed)
    free = grid.free_cells
    for _ in range(20):
        cells = rng.choice(free, size=40, replace=False).tolist()
        evaders = [(int(c), int(rng.integers(1, 5)))
                   for c in rng.choice(free, size=int(rng.integers(0, 12)))]
        index = CaptureIndex(grid, evaders, cells)
        ahead = {c for c, _ in evaders}
        for i, cell in enumerate(cells):
            others = set(cells[:i] + cells[i + 1:])
            for hard in (set(), ahead | others):
                want = capturing_step(grid, cell, evaders, others, hard)
                assert index.step(cell, hard) == want
