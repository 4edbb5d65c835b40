"""Near rows (a search only as far as the look-ups need) against the whole BFS rows of
``Grid.distance_row``, the scalar reference, on maps large enough for lazy rows."""

from __future__ import annotations

import numpy as np
import pytest

from pursuit_sim import near_rows as near_module
from pursuit_sim.grid import Grid
from pursuit_sim.near_rows import NearRows
from pursuit_sim.obstacles import generate_obstacles

pytestmark = pytest.mark.unit


def _grid(seed: int, width: int, height: int, ratio: float, topology: str) -> Grid:
    rng = np.random.default_rng(seed)
    blocked = generate_obstacles(width, height, ratio, rng, topology == "torus")
    return Grid(blocked, topology)


def _queries(rng: np.random.Generator, grid: Grid, source: int) -> list[int]:
    """Cells near the source (mostly) and anywhere, obstacles included, shuffled."""
    x, y = grid.xy[source]
    near = [grid.index((x + dx) % grid.width, (y + dy) % grid.height)
            for dx, dy in rng.integers(-6, 7, size=(30, 2)).tolist()
            if grid.torus or (0 <= x + dx < grid.width and 0 <= y + dy < grid.height)]
    anywhere = rng.integers(0, grid.n_cells, size=10).tolist()
    cells = near + anywhere + [source]
    rng.shuffle(cells)
    return cells


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("topology", ["torus", "bounded"])
@pytest.mark.parametrize("ratio", [0.0, 0.1, 0.4])
@pytest.mark.parametrize("levels", [0, 3, 12])
def test_near_rows_give_the_whole_rows(seed, topology, ratio, levels, monkeypatch):
    monkeypatch.setattr(near_module, "NEAR_LEVELS", levels)
    grid = _grid(seed, 80, 70, ratio, topology)  # above EAGER_CELLS: rows on demand
    rng = np.random.default_rng(seed)
    near = NearRows(grid)
    sources = rng.integers(0, grid.n_cells, size=12).tolist()  # obstacles too
    for source in sources:
        reference = grid.distance_row(source).tolist()
        for cell in _queries(rng, grid, source):
            assert near[source][cell] == reference[cell], (source, cell)
            assert type(near[source][cell]) is int


def test_a_cached_whole_row_answers_directly():
    grid = _grid(1, 80, 70, 0.1, "torus")
    source = int(grid.free_cells[5])
    whole = grid.distance_rows[source]
    row = grid.near_rows[source]
    assert all(row[c] == whole[c] for c in range(0, grid.n_cells, 97))


def test_small_maps_read_the_eager_table():
    grid = _grid(2, 20, 15, 0.2, "bounded")
    table = grid.distance_table
    for source in range(0, grid.n_cells, 7):
        row = grid.near_rows[source]
        assert [row[c] for c in range(grid.n_cells)] == table[source].tolist()
