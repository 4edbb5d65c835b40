"""Path lengths from a source to cells near it, without a whole distance row.

A team's targets are the free sides of its evader's forecast, so they move with the
evader and every tick brings new ones; a whole BFS row (16,384 cells at 128 x 128)
for each was most of a 512-robot tick, while the members asking are mostly a few
cells away. ``NearRow`` searches level by level from its source only as far as a
query needs and keeps what it found; a query whose lower bound (the torus-aware
Manhattan distance) or search passes ``NEAR_LEVELS`` is answered from one BFS tree of
the source (scipy's search without the levels, ``Grid.bfs_tree``) by the steps back
from the cell, unless the source's whole row is cached already.

Exact either way: a level-synchronous search labels a cell at level L only when its
path length is L (every cell nearer was labelled at an earlier level), over the same
moves as the distance rows (free cell to free 4-neighbour).
"""

from __future__ import annotations

from .grid import UNREACHABLE, Grid, tree_length

NEAR_LEVELS = 12  # past this many levels one BFS tree is cheaper than the search
NEAR_BUDGET = 4096  # cached near rows kept at most (they are pure functions of the map)


class NearRows(dict):
    """source cell -> its NearRow, made on first look-up (like ``DistanceRows``)."""

    def __init__(self, grid: Grid):
        super().__init__()
        self._grid = grid

    def __missing__(self, source: int) -> NearRow:
        if len(self) >= NEAR_BUDGET:
            self.clear()
        row = NearRow(self._grid, int(source))
        self[source] = row
        return row


class NearRow:
    """``row[cell]``: the path length from the source to ``cell`` (UNREACHABLE if
    none), the same number as ``grid.distance_rows[source][cell]``."""

    __slots__ = ("_grid", "_source", "_dist", "_frontier", "_level", "_full", "_tree")

    def __init__(self, grid: Grid, source: int):
        self._grid = grid
        self._source = source
        # A whole row already computed answers everything (dict.get: no computation).
        self._full = dict.get(grid.distance_rows, source)
        self._tree = None  # the source's BFS tree, for far look-ups
        self._dist = {source: 0}
        # An obstacle has no moves: nothing but itself is reachable from it.
        self._frontier = [] if grid.blocked_flat[source] else [source]
        self._level = 0

    def __getitem__(self, cell: int) -> int:
        if self._full is not None:
            return self._full[cell]
        d = self._dist.get(cell)
        if d is not None:
            return d
        return self._search(cell)

    def _search(self, cell: int) -> int:
        """Extend the search a level at a time until ``cell`` is labelled, the
        component is exhausted (unreachable) or ``NEAR_LEVELS`` is passed."""
        if _lower_bound(self._grid, self._source, cell) > NEAR_LEVELS:
            return self._far(cell)
        neighbours, dist = self._grid._neighbours, self._dist
        frontier, level = self._frontier, self._level
        while cell not in dist and frontier:
            if level >= NEAR_LEVELS:
                self._frontier, self._level = frontier, level
                return self._far(cell)
            level += 1
            nxt = []
            for c in frontier:
                for n in neighbours[c]:
                    if n not in dist:
                        dist[n] = level
                        nxt.append(n)
            frontier = nxt
        self._frontier, self._level = frontier, level
        d = dist.get(cell)
        return UNREACHABLE if d is None else d  # None: not in the source's component

    def _far(self, cell: int) -> int:
        """A look-up past the level search: the whole row if one is cached by now, else
        the steps back along the source's BFS tree (kept for the next far look-up)."""
        if self._tree is None:
            whole = dict.get(self._grid.distance_rows, self._source)
            if whole is not None:
                self._full = whole
                return whole[cell]
            self._tree = self._grid.bfs_tree(self._source)
        d = self._dist[cell] = tree_length(self._tree, self._source, cell)
        return d


def _lower_bound(grid: Grid, a: int, b: int) -> int:
    """The Manhattan distance (the shorter way round on a torus): no path is shorter."""
    (ax, ay), (bx, by) = grid.xy[a], grid.xy[b]
    dx, dy = abs(bx - ax), abs(by - ay)
    if grid.torus:
        dx, dy = min(dx, grid.width - dx), min(dy, grid.height - dy)
    return dx + dy
