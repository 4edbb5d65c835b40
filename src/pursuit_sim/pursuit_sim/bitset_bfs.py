"""Breadth-first searches from many sources at once, one bit per source: the grid's
diameter, and its whole distance table, without one Python-level search per cell.

A pass carries ``64 * chunk_words`` sources. Its frontier is a ``cells x words`` array
of uint64 (bit ``b`` of word ``w`` of cell ``c``: source ``64 w + b`` reached ``c`` at
the current level), advanced one level per loop by gathering each cell's N, E, S, W
neighbours' words. Exact: a level sets a bit only where that source's search reaches a
cell for the first time, which is the BFS level, the path length.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

# Sources a pass carries, in 64-bit words. Four words (256 sources) keep a pass's
# arrays (cells x 32 bytes) in the CPU's cache: at 128 x 128 one pass over all 14,745
# free cells at once took 5.8 s here, 58 passes of 256 took 1.7 s, the same diameter.
CHUNK_WORDS = 4
_ALL_ONES = np.uint64(2**64 - 1)


def bitset_eccentricity(moves: np.ndarray, free: np.ndarray, n_cells: int,
                        chunk_words: int = CHUNK_WORDS) -> int:
    """The largest BFS depth over all sources in ``free`` (``moves``: the N, E, S, W
    targets, -1 when blocked or from an obstacle): the largest depth of any pass."""
    columns = _neighbour_columns(moves, n_cells)
    deepest = 0
    for sources in _passes(free, chunk_words):
        for level, _ in _levels(columns, sources, n_cells):
            deepest = max(deepest, level)
    return deepest


def bitset_distance_table(moves: np.ndarray, free: np.ndarray, n_cells: int,
                          unreachable: int,
                          chunk_words: int = CHUNK_WORDS) -> tuple[np.ndarray, int]:
    """Every path length, ``table[a, b]`` (int32, ``unreachable`` where none; a row of
    an obstacle cell is ``unreachable`` but for its zero diagonal), from the passes of
    ``free`` sources; and the largest of them (the diameter, as ``bitset_eccentricity``).

    A pass keeps a source's depth at every cell as bit planes (plane ``k`` holds bit
    ``k`` of the depth: the new bits of level L are ORed into the planes of L's set
    bits), then turns two planes at a time into bytes with a 65,536-entry table (two
    bytes of plane bits, eight sources, to their eight depth bits), so no bit is
    unpacked one by one. The graph is symmetric, so a pass's (cells x sources) block
    is the sources' rows transposed.
    """
    columns = _neighbour_columns(moves, n_cells)
    # Every entry is written once: the passes write the free cells' rows, the rest are
    # obstacle rows (a fresh GiB pays its page faults on first touch: 1.7 to 3.3 s
    # here for np.full, which would then be written over).
    table = np.empty((n_cells, n_cells), dtype=np.int32)
    obstacles = np.setdiff1d(np.arange(n_cells), free)
    table[obstacles] = unreachable
    table[obstacles, obstacles] = 0
    deepest = 0
    for sources in _passes(free, chunk_words):
        table[sources], depth = _pass_rows(columns, sources, n_cells, unreachable)
        deepest = max(deepest, depth)
    return table, deepest


def _neighbour_columns(moves: np.ndarray, n_cells: int) -> list[np.ndarray]:
    """One index array per move; "no neighbour" points at an extra all-zero row."""
    nbr = np.where(moves >= 0, moves, n_cells)
    return [np.ascontiguousarray(nbr[:, k]) for k in range(nbr.shape[1])]


def _passes(free: np.ndarray, chunk_words: int) -> Iterator[np.ndarray]:
    if chunk_words < 1:
        raise ValueError(f"chunk_words must be >= 1, got {chunk_words}")
    step = 64 * chunk_words
    for start in range(0, free.size, step):
        yield free[start:start + step]


def _levels(columns: list[np.ndarray], sources: np.ndarray,
            n_cells: int) -> Iterator[tuple[int, np.ndarray]]:
    """(L, the bits new at level L) for L = 1, 2, ... until no search reaches a new
    cell; the last one yielded is ``unreached`` (level 0 with the bits never set)."""
    bits = np.arange(sources.size)
    words = (sources.size + 63) // 64
    frontier = np.zeros((n_cells + 1, words), dtype=np.uint64)
    frontier[sources, bits // 64] = np.left_shift(np.uint64(1), (bits % 64).astype(np.uint64))
    unreached = np.full_like(frontier, _ALL_ONES)
    unreached ^= frontier
    unreached[-1] = 0  # the "no neighbour" row is never reached
    new = np.empty_like(frontier)
    gathered = np.empty((n_cells, words), dtype=np.uint64)
    level = 0
    while True:
        inner = new[:-1]
        np.take(frontier, columns[0], axis=0, out=inner)
        for column in columns[1:]:
            np.take(frontier, column, axis=0, out=gathered)
            inner |= gathered
        new &= unreached
        if not new.any():
            yield 0, unreached
            return
        level += 1
        unreached ^= new
        yield level, new
        frontier, new = new, frontier


def _pass_rows(columns: list[np.ndarray], sources: np.ndarray, n_cells: int,
               unreachable: int) -> tuple[np.ndarray, int]:
    """The rows of ``sources`` (len(sources) x n_cells, int32) and their largest depth."""
    planes: list[np.ndarray] = []
    deepest = 0
    for level, bits in _levels(columns, sources, n_cells):
        if level == 0:
            unreached = bits
            break
        deepest = level
        k = 0
        while level >> k:
            if (level >> k) & 1:
                while len(planes) <= k:
                    planes.append(np.zeros_like(bits))
                planes[k] |= bits
            k += 1
    # uint16 depths (a table is only built for maps of at most 65,536 cells), turned
    # to rows (sources x cells) before the int32 widening, which then writes rows whole.
    depth = np.zeros((n_cells, 64 * unreached.shape[1]), dtype=np.uint16)
    for k in range(0, len(planes), 2):
        depth |= _spread(planes[k:k + 2], n_cells).astype(np.uint16) << k
    never = _spread([unreached], n_cells)
    depth = np.ascontiguousarray(depth.T[:sources.size])
    never = np.ascontiguousarray(never.T[:sources.size])
    return np.where(never.astype(bool), np.int32(unreachable), depth.astype(np.int32)), deepest


def _spread(pair: list[np.ndarray], n_cells: int) -> np.ndarray:
    """(cells x sources) uint8: bit 0 from ``pair[0]``'s bit of that source, bit 1 from
    ``pair[1]``'s (if given), via the two-planes-to-bytes table."""
    low = _as_bytes(pair[0][:n_cells])
    index = low.astype(np.uint16)
    if len(pair) > 1:
        index |= _as_bytes(pair[1][:n_cells]).astype(np.uint16) << 8
    return _PAIR_TABLE[index].view(np.uint8).reshape(n_cells, -1)


def _as_bytes(words: np.ndarray) -> np.ndarray:
    """The words' bytes, least significant first (source order on any machine)."""
    return words.astype("<u8", copy=False).view(np.uint8)


def _pair_table() -> np.ndarray:
    """``table[lo | hi << 8]``: eight bytes (little-endian uint64), byte i = bit i of
    ``lo`` | bit i of ``hi`` << 1."""
    index = np.arange(65536, dtype=np.uint64)
    out = np.zeros(65536, dtype=np.uint64)
    for i in range(8):
        lo = (index >> np.uint64(i)) & np.uint64(1)
        hi = (index >> np.uint64(8 + i)) & np.uint64(1)
        out |= (lo | (hi << np.uint64(1))) << np.uint64(8 * i)
    return out.astype("<u8")


_PAIR_TABLE = _pair_table()
