"""The searching expectation v(x, t) and the local-max search of spec section 2.

Every robot keeps its own copy of v, updated from the public predator poses only, so the
copies are identical without sending maps. The update rule is our reconstruction, the
spec's reading of the paper (its equation was lost):

* v = 1 on free cells and 0 on obstacles at start;
* each tick, v = 0 inside every predator's perceptive area; elsewhere
  ``v = min(1, v + max(dN, 1) / N_X)``, dN the free cells seen this tick that were not
  seen the tick before (over the union of all predators' areas, as the spec reads
  the paper's per-predator dN_Ri), N_X the number of free cells.

The perceptive area is the world's own ``pursuit_sim.perception.SightTable`` (radius and
line-of-sight rule as the world's), so a robot zeroes exactly the cells predators see.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable
from dataclasses import dataclass

import numpy as np

from pursuit_sim.grid import ACTIONS, STAY, UNREACHABLE, Grid
from pursuit_sim.perception import SightTable

from .greedy import step_towards
from .last_call import LastCall


@dataclass(frozen=True, eq=False)
class _Expectation:
    """One tick's v (pad slot last), the mask seen that tick and its dN; read-only
    arrays, so robots can share it. Compared by identity (``eq=False``)."""

    values: np.ndarray
    seen: np.ndarray
    d_new: int


_LAST_UPDATE: LastCall[_Expectation] = LastCall()  # the robots of a process share states
_LAST_INITIAL: LastCall[_Expectation] = LastCall()


def _initial(sight: SightIndex, free: np.ndarray) -> _Expectation:
    """v = 1 on free cells at start; the same object for the maps of one sight index."""
    def build() -> _Expectation:
        values = free.astype(np.float64)
        seen = np.zeros(free.size, dtype=bool)
        values.setflags(write=False)
        seen.setflags(write=False)
        return _Expectation(values, seen, 0)
    return _LAST_INITIAL.get(sight, build)


def _advance(state: _Expectation, sight: SightIndex, free: np.ndarray, n_free: int,
             predator_cells: tuple[int, ...]) -> _Expectation:
    """The update rule of the module docstring, into new arrays."""
    seen = sight.seen_mask(predator_cells) & free
    d_new = int(np.count_nonzero(seen & ~state.seen))
    grow = max(d_new, 1) / n_free
    values = np.minimum(state.values + grow, 1.0)
    values[seen] = 0.0
    values[~free] = 0.0
    values.setflags(write=False)
    seen.setflags(write=False)
    return _Expectation(values, seen, d_new)


class SightIndex:
    """Per cell, the cells it sees, as one padded (n_cells, K) index array.

    Built once per map from the world's sight table, so G for any set of cells is one
    fancy-index and one sum; padding points at an extra always-zero slot ``n_cells``.
    """

    def __init__(self, table: SightTable):
        grid = table.grid
        rows = [sorted(table.visible_from(c)) for c in range(grid.n_cells)]
        width = max(1, max(len(row) for row in rows))
        index = np.full((grid.n_cells, width), grid.n_cells, dtype=np.intp)
        for cell, row in enumerate(rows):
            index[cell, : len(row)] = row
        index.setflags(write=False)
        self.index = index
        self.pad = grid.n_cells

    def seen_mask(self, cells: Iterable[int]) -> np.ndarray:
        """Boolean mask (n_cells + 1, pad slot last) of cells seen from any of ``cells``."""
        mask = np.zeros(self.pad + 1, dtype=bool)
        cells = np.fromiter(cells, dtype=np.intp)
        if cells.size:
            mask[self.index[cells].ravel()] = True
        mask[self.pad] = False
        return mask


class ExpectationMap:
    """v(x, t) over all cells, and G(y, t) = sum of v over the area seen from y.

    Every robot advances its own map from the same public poses, so in one process
    (the headless runner, a group node) R maps would compute R equal arrays a tick.
    The state is therefore immutable (``_Expectation``) and each update is remembered
    (``last_call``, keyed by the previous state object and the poses): the first robot
    computes the new state, the others with the same history take the same object.
    """

    def __init__(self, grid: Grid, sight: SightIndex):
        self.grid = grid
        self.sight = sight
        self.free = np.append(~grid.blocked_flat, False)
        self.n_free = max(1, int(self.free.sum()))
        # values[-1] is the pad slot: always 0, so padded sight rows sum correctly.
        self._state = _initial(sight, self.free)

    @property
    def values(self) -> np.ndarray:
        """v with the pad slot last, writable (to set a scene by hand): the map first
        takes a private copy of a state it may share with others."""
        state = self._state
        if not state.values.flags.writeable:
            self._state = _Expectation(state.values.copy(), state.seen, state.d_new)
        return self._state.values

    @property
    def v(self) -> np.ndarray:
        """v(x, t) for the grid's cells (a read-only view)."""
        view = self._state.values[:-1]
        view.flags.writeable = False
        return view

    def update(self, predator_cells: Iterable[int]) -> int:
        """Apply one tick with the predators at ``predator_cells``; return dN."""
        cells = tuple(predator_cells)
        state = self._state
        self._state = _LAST_UPDATE.get(
            (self.sight, state, cells),
            lambda: _advance(state, self.sight, self.free, self.n_free, cells))
        return self._state.d_new

    def gain(self, cells: np.ndarray | Iterable[int]) -> np.ndarray:
        """G(y, t) for every y in ``cells``."""
        cells = np.asarray(cells, dtype=np.intp)
        return self._state.values[self.sight.index[cells]].sum(axis=1)

    def richest_cell(self, origin: int) -> int | None:
        """The cell of largest v; ties: nearest by path from ``origin``, then lowest index.

        None when every cell is 0 (nothing left to search).
        """
        richest = self._richest()
        if richest is None:
            return None
        label = richest.labels[origin]
        return label if label >= 0 else richest.first  # none reachable: the lowest index

    def lengths_to(self, goal: int) -> RichestRow:
        """Path lengths from ``goal``, a richest cell (``richest_cell``), for
        ``step_towards``: read off this tick's search from all richest cells where
        ``goal`` is the cell's label, else asked of the grid's near rows."""
        richest = self._richest()
        if richest is None:
            raise ValueError("no richest cell: every cell is 0")
        return RichestRow(self.grid, goal, richest)

    def _richest(self) -> Richest | None:
        state, grid = self._state, self.grid
        if state.values.flags.writeable:  # a scene set by hand: it may change in place
            return _richest(grid, state.values[:-1])
        return _LAST_RICHEST.get((grid, state), lambda: _richest(grid, state.values[:-1]))


@dataclass(frozen=True)
class Richest:
    """One tick's search from every richest cell at once: per cell its label (the
    nearest richest cell, ties to the lowest index; -1 if none reachable) and the path
    length to it; ``first`` is the lowest richest cell. Lists: read element by element."""

    labels: list[int]
    levels: list[int]
    first: int


class RichestRow:
    """``row[cell]``: the path length from ``goal`` to ``cell``, the number of
    ``grid.distance_rows[goal][cell]``. Where ``goal`` labels the cell, it is a nearest
    richest cell, so the search's level is that length; elsewhere (the borders between
    two richest cells' regions) the near row answers. A searching robot heading for its
    richest cell stands inside that cell's region, so it seldom needs the near row."""

    __slots__ = ("_grid", "_goal", "_richest", "_near")

    def __init__(self, grid: Grid, goal: int, richest: Richest):
        self._grid, self._goal, self._richest = grid, goal, richest
        self._near = None

    def __getitem__(self, cell: int) -> int:
        if self._richest.labels[cell] == self._goal:
            return self._richest.levels[cell]
        if self._near is None:
            self._near = self._grid.near_rows[self._goal]
        return self._near[cell]


_LAST_RICHEST: LastCall[Richest | None] = LastCall()


def _richest(grid: Grid, v: np.ndarray) -> Richest | None:
    """The search from all richest cells, None when v is all 0.

    Every searching robot asks for the richest cell nearest to it; one search from all
    the richest cells at once (``nearest_sources``) answers them all for the tick,
    instead of one distance row per robot cell."""
    top = float(v.max())
    if top <= 0.0:
        return None
    cands = np.flatnonzero(v >= top - 1e-12)
    labels, levels = nearest_sources(grid, cands)
    return Richest(labels.tolist(), levels.tolist(), int(cands[0]))


def nearest_sources(grid: Grid, sources: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(labels, levels): per cell, the source nearest to it by path, ties to the lowest
    source index, and the path length to it; -1 and UNREACHABLE where no source is
    reachable.

    A breadth-first search from every source at once, one level per loop: a cell
    reached at level L takes the lowest label among the cells of level L - 1 next to
    it, which is the lowest of its nearest sources (a nearest source of a cell is one
    of a nearest source of its predecessor on a shortest path, and vice versa).
    """
    moves = grid.moves
    label = np.full(grid.n_cells, -1, dtype=np.int64)
    frontier = np.unique(np.asarray(sources, dtype=np.int64))
    label[frontier] = frontier
    level = np.full(grid.n_cells, UNREACHABLE, dtype=np.int64)
    level[frontier] = 0
    depth = 0
    while frontier.size:
        depth += 1
        nxt = moves[frontier]
        lab = np.repeat(label[frontier], nxt.shape[1])
        nxt = nxt.ravel()
        keep = nxt >= 0
        nxt, lab = nxt[keep], lab[keep]
        keep = label[nxt] < 0
        nxt, lab = nxt[keep], lab[keep]
        order = np.lexsort((lab, nxt))
        nxt, lab = nxt[order], lab[order]
        first = np.ones(nxt.size, dtype=bool)
        first[1:] = nxt[1:] != nxt[:-1]
        frontier = nxt[first]
        label[frontier] = lab[first]
        level[frontier] = depth
    return label, level


def search_action(expectation: ExpectationMap, cell: int, occupied: Collection[int],
                  fallback: bool, threshold: float) -> int:
    """The local-max step: the move (or stay) into the cell of largest G.

    Candidates are staying and the free neighbours not in ``occupied``; ties go to the
    lowest action number. With ``fallback`` (our extension) and a best G below
    ``threshold``, step instead along a shortest path to the richest cell, so the
    robot leaves a region that is already scouted.
    """
    actions, cells = _candidates(expectation.grid, cell, occupied)
    gains = expectation.gain(cells)
    best = int(np.argmax(gains))  # first maximum: the lowest action number
    if fallback and gains[best] < threshold:
        goal = expectation.richest_cell(cell)
        if goal is not None and goal != cell:
            return step_towards(expectation.grid, cell, goal, hard=occupied,
                                row=expectation.lengths_to(goal))
    return actions[best]


def _candidates(grid: Grid, cell: int, occupied: Collection[int]) -> tuple[list, list]:
    actions, cells = [STAY], [cell]
    for action in ACTIONS[1:]:
        target = grid.target(cell, action)
        if target >= 0 and target not in occupied:
            actions.append(action)
            cells.append(target)
    return actions, cells
