"""The grid world: cells, the five actions, topology, sight and path distances.

Plain numpy/scipy, no ROS (after nav2_simple_commander's ``costmap_2d.py``). A cell is
an integer index ``y * width + x``; ``x`` grows east, ``y`` grows north, the same axes as
the ``map`` frame of the OccupancyGrid the world node publishes. Everything that needs a
distance (the evader model, the predators, the coordinator) asks one ``Grid`` so the
all-pairs table is computed once per map.
"""

from __future__ import annotations

from array import array
from collections.abc import Sequence
from functools import cached_property

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import breadth_first_order, shortest_path

from .eccentricity import bitset_eccentricity

STAY, NORTH, EAST, SOUTH, WEST = range(5)
ACTIONS = (STAY, NORTH, EAST, SOUTH, WEST)
ACTION_NAMES = ("stay", "north", "east", "south", "west")
DELTAS = ((0, 0), (0, 1), (1, 0), (0, -1), (-1, 0))
TOPOLOGIES = ("torus", "bounded")
UNREACHABLE = np.iinfo(np.int32).max
EAGER_CELLS = 4096  # maps up to 64 x 64 compute every distance row up front
_INT32 = next(code for code in "ilh" if array(code).itemsize == 4)  # the rows' type code
ROW_BUDGET = 64 * 2**20  # at most this many cached distances (list entries) on larger maps


class Grid:
    """A W x H grid, toroidal or bounded, with a fixed obstacle mask.

    ``blocked`` is indexed ``[y, x]``. Neighbour lists, sight offsets and the distance
    table are derived once and cached, because every agent queries them every tick.
    """

    def __init__(self, blocked: np.ndarray, topology: str = "torus"):
        if topology not in TOPOLOGIES:
            raise ValueError(f"topology must be one of {', '.join(TOPOLOGIES)}, got {topology!r}")
        blocked = np.asarray(blocked, dtype=bool)
        if blocked.ndim != 2:
            raise ValueError("blocked must be a 2-D [y, x] mask")
        self.height, self.width = blocked.shape
        self.topology = topology
        self.blocked = blocked.copy()
        self.blocked.setflags(write=False)
        self.blocked_flat = self.blocked.ravel()
        self.n_cells = self.width * self.height

    def build_tables(self) -> Grid:
        """Build now the per-map tables that every tick reads (moves, neighbours, the
        graph, and on maps up to ``EAGER_CELLS`` every distance row), so that start-up
        pays for them, not the first ticks: over ROS each robot built its rows in ticks
        0 and 1, which took 132 and 186 ms of a recorded 10-robot run whose median tick
        was 25 ms (``bench/bench_first_ticks.py``). Larger maps compute their rows on
        use, as before."""
        for table in ("free_cells", "_move_table", "moves", "_neighbours", "xy", "_graph",
                      "distance_rows", "near_rows"):
            getattr(self, table)
        return self

    # -- coordinates -----------------------------------------------------------------
    def index(self, x: int, y: int) -> int:
        return int(y) * self.width + int(x)

    def coords(self, cell: int) -> tuple[int, int]:
        y, x = divmod(int(cell), self.width)
        return x, y

    def is_free(self, cell: int) -> bool:
        return not self.blocked_flat[cell]

    @cached_property
    def free_cells(self) -> np.ndarray:
        return np.flatnonzero(~self.blocked_flat)

    @property
    def n_free(self) -> int:
        return int(self.free_cells.size)

    @property
    def torus(self) -> bool:
        return self.topology == "torus"

    # -- moves -----------------------------------------------------------------------
    def move(self, cell: int, action: int) -> int | None:
        """The cell reached by ``action`` from ``cell``, ignoring obstacles.

        None when the move leaves a bounded grid.
        """
        dx, dy = DELTAS[action]
        x, y = self.coords(cell)
        x, y = x + dx, y + dy
        if self.torus:
            x %= self.width
            y %= self.height
        elif not (0 <= x < self.width and 0 <= y < self.height):
            return None
        return y * self.width + x

    @cached_property
    def _move_table(self) -> np.ndarray:
        """``table[cell, action]``: the free cell reached, or -1 (obstacle or border)."""
        cells = np.arange(self.n_cells)
        xs, ys = cells % self.width, cells // self.width
        table = np.full((self.n_cells, len(ACTIONS)), -1, dtype=np.int64)
        for action, (dx, dy) in enumerate(DELTAS):
            tx, ty = xs + dx, ys + dy
            if self.torus:
                tx, ty = tx % self.width, ty % self.height
                inside = np.ones(self.n_cells, dtype=bool)
            else:
                inside = (tx >= 0) & (tx < self.width) & (ty >= 0) & (ty < self.height)
            target = np.where(inside, ty * self.width + tx, 0)
            ok = inside & ~self.blocked_flat[target]
            table[ok, action] = target[ok]
        return table

    @cached_property
    def moves(self) -> np.ndarray:
        """``moves[cell, k]``: the free cell N, E, S, W (k = 0..3) leads to, or -1; for
        vectorised searches (read-only)."""
        moves = self._move_table[:, 1:].copy()
        moves.setflags(write=False)
        return moves

    def target(self, cell: int, action: int) -> int:
        """The free cell ``action`` leads to from ``cell``, or -1 if it is blocked."""
        return int(self._move_table[cell, action])

    @cached_property
    def _neighbours(self) -> tuple[tuple[int, ...], ...]:
        moves = self._move_table[:, 1:]
        return tuple(tuple(int(c) for c in row if c >= 0) for row in moves)

    def neighbours(self, cell: int) -> tuple[int, ...]:
        """Free 4-neighbours of ``cell`` in N, E, S, W order (the paper's A(x))."""
        return self._neighbours[cell]

    # -- geometry --------------------------------------------------------------------
    def offset(self, a: int, b: int) -> tuple[int, int]:
        """The (dx, dy) from a to b, the shortest one on a torus."""
        ax, ay = self.coords(a)
        bx, by = self.coords(b)
        dx, dy = bx - ax, by - ay
        if self.torus:
            dx = (dx + self.width // 2) % self.width - self.width // 2
            dy = (dy + self.height // 2) % self.height - self.height // 2
        return dx, dy

    def euclid(self, a: int, b: int) -> float:
        dx, dy = self.offset(a, b)
        return float(np.hypot(dx, dy))

    def sight_offsets(self, radius: float) -> np.ndarray:
        """Integer (dx, dy) pairs with dx^2 + dy^2 <= radius^2, the perceptive disc."""
        return disc_offsets(radius)

    def cells_within(self, cell: int, radius: float) -> np.ndarray:
        """Cells (free or not) within Euclidean ``radius`` of ``cell``; torus-aware."""
        return self.sight_table(radius)[cell]

    def sight_table(self, radius: float) -> tuple[np.ndarray, ...]:
        """Per cell, the array of cells within ``radius`` (cached per radius)."""
        key = round(float(radius), 9)
        cache = self.__dict__.setdefault("_sight_cache", {})
        if key not in cache:
            cache[key] = self._build_sight_table(radius)
        return cache[key]

    def _build_sight_table(self, radius: float) -> tuple[np.ndarray, ...]:
        offsets = self.sight_offsets(radius)
        xs = np.arange(self.n_cells) % self.width
        ys = np.arange(self.n_cells) // self.width
        tx = xs[:, None] + offsets[None, :, 0]
        ty = ys[:, None] + offsets[None, :, 1]
        if self.torus:
            cells = (ty % self.height) * self.width + (tx % self.width)
            return tuple(np.unique(row) for row in cells)
        inside = (tx >= 0) & (tx < self.width) & (ty >= 0) & (ty < self.height)
        cells = ty * self.width + tx
        return tuple(np.sort(row[mask]) for row, mask in zip(cells, inside, strict=True))

    # -- path distances --------------------------------------------------------------
    @cached_property
    def _graph(self) -> csr_matrix:
        """The free cells' 4-neighbour graph (symmetric: every move can be undone)."""
        moves = self._move_table[:, 1:]
        edges = (moves >= 0) & ~self.blocked_flat[:, None]
        rows = np.nonzero(edges)[0]
        cols = moves[edges]
        data = np.ones(rows.size, dtype=np.float64)
        return csr_matrix((data, (rows, cols)), shape=(self.n_cells, self.n_cells))

    def _bfs(self, sources) -> np.ndarray:
        """Path lengths from ``sources`` (int32, UNREACHABLE if none), one row each.

        ``directed=True`` on the symmetric graph gives the same lengths as an undirected
        search, about ten times faster (scipy then skips symmetrising the matrix).
        Obstacle cells have no edges: their rows are UNREACHABLE but for the zero diagonal.
        """
        dist = shortest_path(self._graph, method="D", unweighted=True, directed=True,
                             indices=sources)
        return np.where(np.isfinite(dist), dist, UNREACHABLE).astype(np.int32)

    def distance_row(self, source: int) -> np.ndarray:
        """Path lengths from ``source`` (int32, UNREACHABLE if none) by one BFS.

        scipy's ``breadth_first_order`` gives the visiting order and the BFS tree; the
        depths follow without a Python loop over cells, because in a queue BFS the
        parents' positions in the order never decrease along it: level L + 1 starts
        where the first child of a level-L + 1 parent stands (one ``searchsorted`` per
        level). About 0.4 ms at 16,384 cells, against 3.5 ms for ``shortest_path``.
        """
        order, pred = breadth_first_order(self._graph, int(source), directed=True,
                                          return_predecessors=True)
        row = np.full(self.n_cells, UNREACHABLE, dtype=np.int32)
        position = np.empty(self.n_cells, dtype=np.int64)
        position[order] = np.arange(order.size)
        parent_at = position[pred[order[1:]]]  # non-decreasing (queue order)
        bounds = [0, 1]  # level L holds order[bounds[L]:bounds[L + 1]]
        first_child_of = parent_at.searchsorted  # the method: no wrapper call per level
        while bounds[-1] < order.size:
            bounds.append(1 + int(first_child_of(bounds[-1])))
        sizes = np.diff(bounds)
        row[order] = np.repeat(np.arange(sizes.size, dtype=np.int32), sizes)
        return row

    def bfs_tree(self, source: int) -> Sequence[int]:
        """``tree[cell]``: the cell before ``cell`` on one shortest path from ``source``
        (negative where none: unreachable, or the source itself), by scipy's BFS alone.

        The path length to one cell is then the steps back to the source
        (``tree_length``): for a few far look-ups that is cheaper than a whole row,
        whose levels cost twice the search itself. An int32 ``array.array`` (indexing
        it gives a Python int, 5 times cheaper than a numpy element)."""
        _, pred = breadth_first_order(self._graph, int(source), directed=True,
                                      return_predecessors=True)
        tree = array(_INT32)
        tree.frombytes(pred.astype(np.int32, copy=False).tobytes())
        return tree

    @cached_property
    def distance_table(self) -> np.ndarray:
        """All-pairs shortest-path lengths over free cells (int32, UNREACHABLE if none).

        n_cells^2 entries: fine on the paper's 36 x 25 map, 1 GB at 128 x 128, so the
        robots and the world read ``distance_rows`` (rows on demand) instead.
        """
        table = self._bfs(np.arange(self.n_cells))
        table.setflags(write=False)
        return table

    @cached_property
    def distance_rows(self) -> DistanceRows:
        """Path-length rows as tuples of ints (``rows[a][b]``), for scalar look-ups in
        hot loops: indexing a tuple of ints is several times cheaper than a numpy
        element. Tuples, not lists: the garbage collector stops tracking a tuple of ints,
        but traverses every list on each full collection (at 128 x 128 a few thousand
        cached rows are tens of millions of references: a third of a tick went there).

        Small maps get every row up front (one BFS call); large ones compute each row on
        first use and keep at most ``ROW_BUDGET`` entries, since the full table of a
        128 x 128 map is 268 million numbers. The lengths are the same either way;
        the rows computed on use are int32 ``array.array`` s instead of tuples (a copy of
        the row's bytes, 5 us, where building a 16,384-int tuple took 130 us; indexing
        either gives a Python int).
        """
        rows = DistanceRows(self)
        if self.n_cells <= EAGER_CELLS:
            rows.update(enumerate(map(tuple, self.distance_table.tolist())))
        return rows

    @cached_property
    def near_rows(self):
        """Path lengths from a source to cells near it (``near_rows[a][b]``, the same
        numbers as ``distance_rows``): a search only as far as the look-ups need, for
        sources that change every tick (``near_rows.py``). On a map small enough for
        every row up front the rows themselves answer (a search would only add work:
        ``bench/bench_robot_node.py``, one robot's CPU a tick on the paper's map)."""
        if self.n_cells <= EAGER_CELLS:
            return self.distance_rows
        from .near_rows import NearRows  # it imports this module
        return NearRows(self)

    @cached_property
    def diameter(self) -> int:
        """The longest shortest path between two connected free cells (0 if none).

        Small maps read the table; large ones run bit-parallel BFSs from the free cells,
        256 at a time (``eccentricity.bitset_eccentricity``): about 2 s at 128 x 128 here,
        19 s at 200 x 200 (the work grows with the cells squared).
        """
        free = self.free_cells
        if free.size == 0:
            return 0
        if self.n_cells <= EAGER_CELLS:
            table = self.distance_table[np.ix_(free, free)]
            finite = table[table != UNREACHABLE]
            return int(finite.max()) if finite.size else 0
        moves = np.where(self.blocked_flat[:, None], -1, self._move_table[:, 1:])
        return bitset_eccentricity(moves, free, self.n_cells)

    @cached_property
    def xy(self) -> tuple[tuple[int, int], ...]:
        """``(x, y)`` of every cell, precomputed for per-element geometry in hot loops."""
        return tuple((c % self.width, c // self.width) for c in range(self.n_cells))

    def distance(self, a: int, b: int) -> int:
        return int(self.distance_rows[a][b])

    def pair_lengths(self, sources: np.ndarray, targets: np.ndarray) -> np.ndarray:
        """The path length of every pair ``(sources[k], targets[k])`` (int64), the
        numbers of ``distance_rows``: one numpy read per distinct source instead of one
        Python look-up per pair (an evader's attributes: a few remembered cells, hundreds
        of robots)."""
        sources = np.asarray(sources, dtype=np.int64)
        targets = np.asarray(targets, dtype=np.int64)
        if self.n_cells <= EAGER_CELLS:  # the table exists: its rows are the tuples
            return self.distance_table[sources, targets].astype(np.int64)
        out = np.empty(sources.size, dtype=np.int64)
        order = np.argsort(sources, kind="stable")
        by_source = sources[order]
        cuts = (np.flatnonzero(by_source[1:] != by_source[:-1]) + 1).tolist()
        rows = self.distance_rows
        for start, end in zip([0, *cuts], [*cuts, sources.size], strict=True):
            if start == end:
                continue
            pairs = order[start:end]
            row = np.frombuffer(rows[int(by_source[start])], dtype=np.int32)
            out[pairs] = row[targets[pairs]]
        return out

    def step_towards(self, cell: int, goal: int, avoid: frozenset[int] = frozenset()) -> int:
        """The action whose free target is closest (by path) to ``goal``.

        Staying is an option, so the result never increases the distance. Ties go to
        the lower action number, so every robot computes the same step. Cells in
        ``avoid`` (for example occupied by other agents) are not entered.
        """
        row = self.distance_rows[goal]  # the graph is symmetric: lengths to goal
        best_action, best = STAY, row[cell]
        for action in ACTIONS[1:]:
            target = self._move_table[cell, action]
            if target < 0 or target in avoid:
                continue
            if row[target] < best:
                best_action, best = action, row[target]
        return best_action


def disc_offsets(radius: float) -> np.ndarray:
    """Integer (dx, dy) pairs with dx^2 + dy^2 <= radius^2 (``Grid.sight_offsets``)."""
    r = int(np.floor(radius))
    span = np.arange(-r, r + 1)
    dx, dy = np.meshgrid(span, span, indexing="xy")
    inside = dx * dx + dy * dy <= radius * radius + 1e-9
    return np.stack([dx[inside], dy[inside]], axis=1)


def tree_length(tree: Sequence[int], source: int, cell: int) -> int:
    """The path length from ``source`` to ``cell`` along ``tree`` (``Grid.bfs_tree``
    of ``source``), UNREACHABLE if none: a BFS tree's paths are shortest paths."""
    steps = 0
    while cell != source:
        cell = tree[cell]
        if cell < 0:
            return UNREACHABLE
        steps += 1
    return steps


class DistanceRows(dict):
    """cell -> path lengths from it (int32 array), a BFS row computed on first look-up.

    A dict with ``__missing__`` so a hit costs one C-level look-up, like the list of
    lists it replaces. Past ``ROW_BUDGET`` entries it drops every row and starts again
    (rows are pure functions of the map, so this only costs recomputation).
    """

    def __init__(self, grid: Grid):
        super().__init__()
        self._grid = grid
        self._max_rows = max(1, ROW_BUDGET // max(1, grid.n_cells))

    def __missing__(self, cell: int) -> Sequence[int]:
        if len(self) >= self._max_rows:
            self.clear()
        row = array(_INT32)  # holds no objects: nothing for the collector to walk
        row.frombytes(self._grid.distance_row(int(cell)).tobytes())
        self[cell] = row
        return row
