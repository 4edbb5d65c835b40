"""Seeded obstacle maps: solid blobs of random shape and size, free space connected.

The paper only says "fixed obstacles whose shape and size are random". Our generator:
blobs are grown one at a time from a random free seed cell by adding a random free
4-neighbour of the blob (so shapes are irregular but 4-connected and solid), with a size
drawn uniformly from [min_blob, max_blob], until the target count
``round(ratio * W * H)`` is reached. A cell whose blocking would split the free space is
skipped, so the free space stays one 4-connected component (torus seams included) and
no blob encloses a hole. The count never exceeds the target; it falls short only when
the attempt budget runs out (very high ratios), hence "about" the ratio.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

ATTEMPTS_PER_CELL = 20  # budget of tries per obstacle cell before giving up


def free_components(blocked: np.ndarray, torus: bool) -> int:
    """Number of 4-connected components of free space (wrapping when ``torus``)."""
    labels, count = ndimage.label(~np.asarray(blocked, dtype=bool))
    if not torus or count <= 1:
        return int(count)
    parent = list(range(count + 1))

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    seams = (np.stack([labels[:, 0], labels[:, -1]], axis=1),
             np.stack([labels[0, :], labels[-1, :]], axis=1))
    for pairs in seams:
        for a, b in pairs[(pairs[:, 0] > 0) & (pairs[:, 1] > 0)]:
            parent[find(int(a))] = find(int(b))
    return len({find(i) for i in range(1, count + 1)})


def free_space_connected(blocked: np.ndarray, torus: bool) -> bool:
    """True when the free cells form exactly one component."""
    return free_components(blocked, torus) == 1


def generate_obstacles(width: int, height: int, ratio: float, rng: np.random.Generator,
                       torus: bool = True, min_blob: int = 3,
                       max_blob: int = 24) -> np.ndarray:
    """A ``[y, x]`` bool mask of obstacles, deterministic given the ``rng`` state."""
    blocked = np.zeros((height, width), dtype=bool)
    target = min(int(round(ratio * width * height)), width * height - 1)
    budget = ATTEMPTS_PER_CELL * max(1, target)
    count = 0
    while count < target and budget > 0:
        size = min(int(rng.integers(min_blob, max_blob + 1)), target - count)
        added, tries = _grow_blob(blocked, size, rng, torus)
        count += added
        budget -= tries
    return blocked


def _grow_blob(blocked: np.ndarray, size: int, rng: np.random.Generator,
               torus: bool) -> tuple[int, int]:
    """Grow one blob of up to ``size`` cells in place; return (cells added, tries)."""
    height, width = blocked.shape
    free = np.flatnonzero(~blocked.ravel())
    seed = int(free[rng.integers(free.size)])
    if not _try_block(blocked, seed, torus):
        return 0, 1
    blob, tries = [seed], 1
    rejected: set[int] = set()
    while len(blob) < size:
        frontier = sorted({nb for c in blob for nb in _neighbours(c, width, height, torus)
                           if not blocked.flat[nb] and nb not in rejected})
        if not frontier:
            break
        cell = frontier[int(rng.integers(len(frontier)))]
        tries += 1
        if _try_block(blocked, cell, torus):
            blob.append(cell)
        else:
            rejected.add(cell)
    return len(blob), tries


def _try_block(blocked: np.ndarray, cell: int, torus: bool) -> bool:
    """Block ``cell`` unless that disconnects the free space (or empties it)."""
    blocked.flat[cell] = True
    if blocked.all() or not free_space_connected(blocked, torus):
        blocked.flat[cell] = False
        return False
    return True


def _neighbours(cell: int, width: int, height: int, torus: bool) -> list[int]:
    y, x = divmod(cell, width)
    out = []
    for dx, dy in ((0, 1), (1, 0), (0, -1), (-1, 0)):
        nx, ny = x + dx, y + dy
        if torus:
            nx, ny = nx % width, ny % height
        elif not (0 <= nx < width and 0 <= ny < height):
            continue
        out.append(ny * width + nx)
    return out
