"""Path distances on large maps: rows on demand and the bit-parallel diameter give
exactly what the all-pairs table gives (the table is the reference, built here on maps
small enough for it)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import shortest_path

from pursuit_sim import grid as grid_module
from pursuit_sim.eccentricity import bitset_eccentricity
from pursuit_sim.grid import UNREACHABLE, DistanceRows, Grid, tree_length
from pursuit_sim.obstacles import generate_obstacles

pytestmark = pytest.mark.unit


def _grid(seed: int, width: int, height: int, ratio: float, topology: str) -> Grid:
    rng = np.random.default_rng(seed)
    blocked = generate_obstacles(width, height, ratio, rng, topology == "torus")
    return Grid(blocked, topology)


def _undirected_table(grid: Grid) -> np.ndarray:
    """The reference: scipy's undirected BFS over every pair."""
    dist = shortest_path(grid._graph, method="D", unweighted=True, directed=False)
    return np.where(np.isfinite(dist), dist, UNREACHABLE).astype(np.int32)


def _reference_diameter(grid: Grid, table: np.ndarray) -> int:
    free = grid.free_cells
    sub = table[np.ix_(free, free)]
    finite = sub[sub != UNREACHABLE]
    return int(finite.max()) if finite.size else 0


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), width=st.integers(2, 24), height=st.integers(2, 24),
       ratio=st.sampled_from([0.0, 0.1, 0.3, 0.5]), topology=st.sampled_from(["torus", "bounded"]))
def test_rows_table_and_diameter_match_the_undirected_reference(seed, width, height, ratio,
                                                                topology):
    grid = _grid(seed, width, height, ratio, topology)
    table = _undirected_table(grid)
    assert (grid.distance_table == table).all()
    lazy = DistanceRows(grid)
    for cell in range(grid.n_cells):
        assert list(lazy[cell]) == table[cell].tolist()
    moves = np.where(grid.blocked_flat[:, None], -1, grid._move_table[:, 1:])
    expected = _reference_diameter(grid, table)
    assert grid.diameter == expected
    assert bitset_eccentricity(moves, grid.free_cells, grid.n_cells) == expected
    # Passes of 64 sources: most of these maps take several, whose largest depth wins.
    assert bitset_eccentricity(moves, grid.free_cells, grid.n_cells, chunk_words=1) == expected


def test_a_large_map_uses_rows_on_demand_within_the_budget(monkeypatch):
    grid = _grid(7, 80, 70, 0.1, "torus")  # 5600 cells: above the eager size
    assert grid.n_cells > grid_module.EAGER_CELLS
    monkeypatch.setattr(grid_module, "ROW_BUDGET", 3 * grid.n_cells)
    rows = grid.distance_rows
    assert len(rows) == 0, "no row is computed before it is asked for"
    cells = [int(c) for c in grid.free_cells[:10]]
    reference = {c: _undirected_table_row(grid, c) for c in cells}
    for c in cells:
        assert list(rows[c]) == reference[c]
        assert len(rows) <= 3
    assert grid.distance(cells[0], cells[1]) == reference[cells[0]][cells[1]]


def _undirected_table_row(grid: Grid, cell: int) -> list[int]:
    dist = shortest_path(grid._graph, method="D", unweighted=True, directed=False,
                         indices=[cell])[0]
    return np.where(np.isfinite(dist), dist, UNREACHABLE).astype(np.int32).tolist()


def test_a_map_without_free_cells_has_diameter_zero():
    assert Grid(np.ones((3, 4), dtype=bool)).diameter == 0


@pytest.mark.parametrize("width, height", [(12, 9), (80, 70)])  # all rows up front; on demand
def test_pair_lengths_read_the_rows(width, height):
    grid = _grid(3, width, height, 0.2, "torus")
    rng = np.random.default_rng(5)
    sources = rng.choice(grid.n_cells, 300)  # obstacle cells too: UNREACHABLE but to itself
    sources[:100] = sources[0]  # repeated sources share one row
    targets = rng.choice(grid.n_cells, 300)
    got = grid.pair_lengths(sources, targets)
    assert got.dtype == np.int64
    pairs = zip(sources, targets, strict=True)
    assert got.tolist() == [grid.distance_rows[s][t] for s, t in pairs]
    none = np.array([], dtype=np.int64)
    assert grid.pair_lengths(none, none).size == 0


@pytest.mark.parametrize("topology", ["torus", "bounded"])
def test_steps_back_along_the_bfs_tree_give_the_row(topology):
    grid = _grid(4, 30, 20, 0.3, topology)
    blocked = int(np.flatnonzero(grid.blocked_flat)[0])
    for source in [*grid.free_cells[::37].tolist(), blocked]:
        tree = grid.bfs_tree(source)
        row = grid.distance_row(source).tolist()
        assert [tree_length(tree, source, cell) for cell in range(grid.n_cells)] == row


@pytest.mark.parametrize(("width", "height"), [(36, 25), (80, 70)])
def test_build_tables_builds_the_small_maps_rows_and_never_a_large_maps_table(width, height):
    grid = _grid(0, width, height, 0.1, "torus")
    assert grid.build_tables() is grid
    built = vars(grid)  # cached_property keeps its value in the instance dict
    assert {"_move_table", "moves", "_neighbours", "_graph", "distance_rows",
            "near_rows"} <= set(built)
    if grid.n_cells <= grid_module.EAGER_CELLS:  # every row up front, as the table's
        assert len(built["distance_rows"]) == grid.n_cells
        assert list(built["distance_rows"][7]) == grid.distance_table[7].tolist()
    else:  # 268 million numbers at 128 x 128: rows stay on demand
        assert "distance_table" not in built and len(built["distance_rows"]) == 0
