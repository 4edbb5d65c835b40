"""The largest BFS depth over many sources at once, one bit per source (the grid's
diameter on maps too large for the all-pairs table)."""

from __future__ import annotations

import numpy as np

# Sources a pass carries, in 64-bit words. Four words (256 sources) keep a pass's
# arrays (cells x 32 bytes) in the CPU's cache: at 128 x 128 one pass over all 14,745
# free cells at once took 5.8 s here, 58 passes of 256 took 1.7 s, the same diameter.
CHUNK_WORDS = 4


def bitset_eccentricity(moves: np.ndarray, free: np.ndarray, n_cells: int,
                        chunk_words: int = CHUNK_WORDS) -> int:
    """The largest BFS depth over all sources in ``free``: one bit per source, 64 per
    word, the frontiers of ``64 * chunk_words`` sources advanced together one level per
    loop (``moves``: the N, E, S, W targets, -1 when blocked or from an obstacle).
    Exact: a level adds a bit only where that source's BFS reaches a new cell, and the
    answer is the largest depth of any pass."""
    if chunk_words < 1:
        raise ValueError(f"chunk_words must be >= 1, got {chunk_words}")
    nbr = np.where(moves >= 0, moves, n_cells)  # an extra all-zero row: "no neighbour"
    columns = [np.ascontiguousarray(nbr[:, k]) for k in range(nbr.shape[1])]
    step = 64 * chunk_words
    return max((_deepest(columns, free[start:start + step], n_cells)
                for start in range(0, free.size, step)), default=0)


def _deepest(columns: list[np.ndarray], sources: np.ndarray, n_cells: int) -> int:
    """The largest BFS depth of one pass of ``sources``."""
    bits = np.arange(sources.size)
    words = (sources.size + 63) // 64
    reached = np.zeros((n_cells + 1, words), dtype=np.uint64)
    reached[sources, bits // 64] = np.left_shift(np.uint64(1), (bits % 64).astype(np.uint64))
    frontier = reached.copy()
    new = np.empty_like(reached)
    gathered = np.empty((n_cells, words), dtype=np.uint64)
    level = 0
    while True:
        np.take(frontier, columns[0], axis=0, out=new[:-1])
        for column in columns[1:]:
            np.take(frontier, column, axis=0, out=gathered)
            new[:-1] |= gathered
        new[-1] = 0
        new &= ~reached
        if not new.any():
            return level
        reached |= new
        frontier, new = new, frontier
        level += 1
