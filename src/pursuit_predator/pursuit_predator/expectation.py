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

from pursuit_sim.grid import ACTIONS, STAY, Grid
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
        v = self._state.values[:-1]
        top = float(v.max())
        if top <= 0.0:
            return None
        cands = np.flatnonzero(v >= top - 1e-12)
        row = self.grid.distance_rows[origin]
        return min(cands.tolist(), key=row.__getitem__)  # first minimum: lowest index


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
            return step_towards(expectation.grid, cell, goal, hard=occupied)
    return actions[best]


def _candidates(grid: Grid, cell: int, occupied: Collection[int]) -> tuple[list, list]:
    actions, cells = [STAY], [cell]
    for action in ACTIONS[1:]:
        target = grid.target(cell, action)
        if target >= 0 and target not in occupied:
            actions.append(action)
            cells.append(target)
    return actions, cells
