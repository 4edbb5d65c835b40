"""Who sees whom: the alert-radius disc, optionally cut by line of sight.

Perception is the same for predators and evaders (spec section 1): Euclidean radius in
the grid metric, torus-aware. By default obstacles do not block sight. With
``through_obstacles=False`` we use a simple line-of-sight test of our own (the paper has
none): the segment between the two cell centres is sampled at quarter-cell steps,
endpoints excluded, and any sample whose nearest cell (rounding half up) is an obstacle
blocks the view. The per-cell visible sets are built once, vectorised, so a query in the
tick loop is one set look-up.
"""

from __future__ import annotations

import numpy as np

from .grid import Grid

SAMPLES_PER_CELL = 4


class SightTable:
    """Per cell, the frozenset of cells visible within ``radius``."""

    def __init__(self, grid: Grid, radius: float, through_obstacles: bool = True):
        self.grid = grid
        self.radius = float(radius)
        self.through_obstacles = bool(through_obstacles)
        self.visible: tuple[frozenset[int], ...] = self._build()

    def sees(self, a: int, b: int) -> bool:
        """Whether an agent on ``a`` perceives cell ``b``."""
        return b in self.visible[a]

    def visible_from(self, cell: int) -> frozenset[int]:
        return self.visible[cell]

    def _build(self) -> tuple[frozenset[int], ...]:
        grid = self.grid
        offsets = grid.sight_offsets(self.radius)
        xs = np.arange(grid.n_cells) % grid.width
        ys = np.arange(grid.n_cells) // grid.width
        tx = xs[:, None] + offsets[None, :, 0]
        ty = ys[:, None] + offsets[None, :, 1]
        ok = self._inside(tx, ty)
        if not self.through_obstacles:
            ok &= self._clear(xs, ys, offsets)
        cells = self._wrap(ty) * grid.width + self._wrap(tx, horizontal=True)
        return tuple(frozenset(int(c) for c in row[mask])
                     for row, mask in zip(cells, ok, strict=True))

    def _inside(self, tx: np.ndarray, ty: np.ndarray) -> np.ndarray:
        if self.grid.torus:
            return np.ones(tx.shape, dtype=bool)
        g = self.grid
        return (tx >= 0) & (tx < g.width) & (ty >= 0) & (ty < g.height)

    def _wrap(self, values: np.ndarray, horizontal: bool = False) -> np.ndarray:
        size = self.grid.width if horizontal else self.grid.height
        return values % size if self.grid.torus else np.clip(values, 0, size - 1)

    def _clear(self, xs: np.ndarray, ys: np.ndarray, offsets: np.ndarray) -> np.ndarray:
        """[cell, offset] True when no sample on the segment lies in an obstacle."""
        span = max(1, int(np.abs(offsets).max()))
        n = SAMPLES_PER_CELL * span
        t = np.arange(1, n) / n  # interior samples only
        sx = np.floor(offsets[:, 0, None] * t[None, :] + 0.5).astype(int)  # [offset, s]
        sy = np.floor(offsets[:, 1, None] * t[None, :] + 0.5).astype(int)
        px = xs[:, None, None] + sx[None]
        py = ys[:, None, None] + sy[None]
        inside = self._inside(px, py)
        flat = self._wrap(py) * self.grid.width + self._wrap(px, horizontal=True)
        hit = self.grid.blocked_flat[flat] & inside
        # a sample on either endpoint cell is not an obstruction
        own = (sx == 0) & (sy == 0)
        end = (sx == offsets[:, 0, None]) & (sy == offsets[:, 1, None])
        hit &= ~(own | end)[None]
        return ~hit.any(axis=2)
