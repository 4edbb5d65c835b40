"""The alert-radius disc and the optional line-of-sight cut."""

from __future__ import annotations

import numpy as np
import pytest

from pursuit_sim.grid import Grid
from pursuit_sim.perception import SightTable

pytestmark = pytest.mark.unit


def test_radius_three_disc_has_29_cells_on_a_torus():
    grid = Grid(np.zeros((9, 9), dtype=bool), "torus")
    table = SightTable(grid, 3.0)
    assert all(len(v) == 29 for v in table.visible)
    assert table.visible[0] == frozenset(int(c) for c in grid.cells_within(0, 3.0))


def test_bounded_corner_sees_a_quarter_disc():
    grid = Grid(np.zeros((9, 9), dtype=bool), "bounded")
    table = SightTable(grid, 3.0)
    assert len(table.visible[0]) == 11  # (x, y) >= 0 with x^2 + y^2 <= 9
    assert not table.sees(0, grid.index(3, 1))
    assert table.sees(0, grid.index(3, 0))


def test_sight_is_symmetric_with_line_of_sight():
    rng = np.random.default_rng(3)
    blocked = rng.random((12, 15)) < 0.25
    for topology in ("torus", "bounded"):
        grid = Grid(blocked, topology)
        table = SightTable(grid, 3.0, through_obstacles=False)
        full = SightTable(grid, 3.0)
        for a in range(grid.n_cells):
            assert table.visible[a] <= full.visible[a]
            for b in table.visible[a]:
                assert a in table.visible[b]


def test_a_wall_between_blocks_only_without_through_obstacles():
    blocked = np.zeros((5, 7), dtype=bool)
    blocked[:, 3] = True
    grid = Grid(blocked, "bounded")
    a, b = grid.index(1, 2), grid.index(4, 2)
    assert SightTable(grid, 3.0).sees(a, b)
    assert not SightTable(grid, 3.0, through_obstacles=False).sees(a, b)
    assert SightTable(grid, 3.0, through_obstacles=False).sees(a, grid.index(2, 4))
