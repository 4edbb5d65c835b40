"""The largest BFS depth over many sources at once, one bit per source (the grid's
diameter on maps too large for the all-pairs table)."""

from __future__ import annotations

import numpy as np


def bitset_eccentricity(moves: np.ndarray, free: np.ndarray, n_cells: int) -> int:
    """The largest BFS depth over all sources in ``free``: one bit per source, 64 per
    word, every source's frontier advanced together one level per loop (``moves``: the
    N, E, S, W targets, -1 when blocked or from an obstacle). Exact: a level adds a bit
    only where that source's BFS reaches a new cell."""
    words = (free.size + 63) // 64
    zero = n_cells  # an extra all-zero row stands for "no neighbour"
    nbr = np.where(moves >= 0, moves, zero)
    bits = np.arange(free.size)
    reached = np.zeros((n_cells + 1, words), dtype=np.uint64)
    reached[free, bits // 64] = np.left_shift(np.uint64(1), (bits % 64).astype(np.uint64))
    frontier = reached.copy()
    new = np.empty_like(reached)
    level = 0
    while True:
        np.bitwise_or(frontier[nbr[:, 0]], frontier[nbr[:, 1]], out=new[:-1])
        new[:-1] |= frontier[nbr[:, 2]]
        new[:-1] |= frontier[nbr[:, 3]]
        new[-1] = 0
        new &= ~reached
        if not new.any():
            return level
        reached |= new
        frontier, new = new, frontier
        level += 1
