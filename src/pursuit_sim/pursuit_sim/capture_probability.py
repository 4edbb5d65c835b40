"""The evader model of spec section 5: capture probability and the intelligent move.

Pure functions of a ``Grid`` and cell indices, so the predators' forecaster can import
this module and predict an evader with exactly the simulator's rule. The paper's
equations were lost from our copy; the forms below are **our reconstruction** (spec
section 5), with every weight a parameter:

* ``DC(c) = sum_i 1 / max(1, d(P_i, c))``, d the shortest-path length over free cells
  (``Grid.distance``), the metric the rest of the stack plans with;
* ``DC_max = k``, the number of predators considered: every term is at most 1 (d >= 1),
  so ``k`` is the supremum of DC (all of them adjacent) and ``DC / DC_max`` is in [0, 1];
  with no predator the term is 0;
* ``OC(c) = 1 / NA(c)``, NA(c) the neighbours of c that the evader could enter: not an
  obstacle, not the bounded border, not a predator (OC = 1 when NA = 0);
* ``EC(c) = 1 - theta_max / (2 pi)``, theta_max the largest anticlockwise gap between
  angularly adjacent predators as seen from c (torus-aware offsets); 0 with < 2 of them;
* ``Pro_cap(c) = l1 min(1, n_adj(c) / R) + l2 DC / DC_max + l3 OC + l4 EC``.

"The predators" are the ones the evader perceives (inside its alert radius, measured
from its current cell): the caller passes them.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Iterable, Sequence
from dataclasses import dataclass
from typing import Protocol, TypeVar

from .grid import Grid

TWO_PI = 2.0 * math.pi
TIE_TOLERANCE = 1e-9  # Pro_cap values closer than this are a tie
MEMO_LIMIT = 100_000  # entries of the best_cells cache before it is cleared
T = TypeVar("T")


class UniformSource(Protocol):
    """Anything with ``random() -> float in [0, 1)``, e.g. a ``numpy.random.Generator``."""

    def random(self) -> float: ...


@dataclass(frozen=True)
class CaptureWeights:
    """l1..l4 of Pro_cap (spec defaults 0.4, 0.2, 0.2, 0.2, summing to 1)."""

    l1: float = 0.4
    l2: float = 0.2
    l3: float = 0.2
    l4: float = 0.2


DEFAULT_WEIGHTS = CaptureWeights()


@dataclass(frozen=True)
class CellScore:
    """Pro_cap of one candidate cell with its terms, for tests, logs and forecasting."""

    cell: int
    pro_cap: float
    n_adj: int
    dc: float
    oc: float
    ec: float
    nearest: int  # path distance to the nearest predator (tie-break), large if none


# -- the four terms ---------------------------------------------------------------------
def distance_term(grid: Grid, cell: int, predators: Iterable[int]) -> float:
    """DC(c) = sum of 1 / max(1, path distance) over the predators."""
    row = grid.distance_rows[cell]
    return sum(1.0 / max(1, row[p]) for p in _prepare(predators)[0])


def dc_max(predators: Collection[int]) -> int:
    """DC's supremum: one per predator (each 1/d <= 1). See the module docstring."""
    return len(set(predators))


def obstruction_term(grid: Grid, cell: int, predators: Collection[int]) -> float:
    """OC(c) = 1 / NA(c) (1 when NA = 0); NA excludes obstacles, border and predators."""
    free = sum(1 for nb in grid.neighbours(cell) if nb not in predators)
    return 1.0 / free if free else 1.0


def encirclement_term(grid: Grid, cell: int, predators: Iterable[int]) -> float:
    """EC(c) = 1 - (largest angular gap between adjacent predators) / 2 pi."""
    return _encirclement(grid, cell, _prepare(predators)[0], _bearing_memo(grid))


def _angle(grid: Grid, a: int, b: int) -> float:
    """Bearing of b seen from a in [0, 2 pi), via the shortest torus offset."""
    (ax, ay), (bx, by) = grid.xy[a], grid.xy[b]
    dx, dy = bx - ax, by - ay
    if grid.torus:
        w, h = grid.width, grid.height
        dx = (dx + w // 2) % w - w // 2
        dy = (dy + h // 2) % h - h // 2
    return math.atan2(dy, dx) % TWO_PI


# -- Pro_cap ----------------------------------------------------------------------------
def _score_cells(grid: Grid, cells: Sequence[int], evader_type: int, preds: Sequence[int],
                 pset: Collection[int], weights: CaptureWeights) -> list[tuple]:
    """(cell, pro_cap, nearest, n_adj, dc, oc, ec) per cell; ``preds`` sorted, unique.

    The one implementation every public function goes through, so the simulator and a
    forecaster get bit-identical floats. Plain Python on precomputed tables (path
    distances, memoised bearings) because it runs for every threatened evader every
    tick, with at most 5 cells and a handful of predators: numpy's per-call overhead
    would dominate at that size.
    """
    l1, l2, l3, l4 = weights.l1, weights.l2, weights.l3, weights.l4
    # From the candidate cells (lengths are symmetric): cells next to the evader, new
    # ones as it moves, and the predators it perceives are near, so a near row searches
    # only as far as they are (``near_rows.py``) instead of a whole row per cell.
    table = grid.near_rows
    k = len(preds)
    memo = _bearing_memo(grid)
    n_cells = grid.n_cells
    out = []
    for cell in cells:
        nbs = grid.neighbours(cell)
        n_adj = 0
        for nb in nbs:
            if nb in pset:
                n_adj += 1
        free = len(nbs) - n_adj
        oc = 1.0 / free if free else 1.0
        dc, nearest, ec = 0.0, n_cells, 0.0
        row = table[cell]
        for p in preds:
            d = row[p]
            if d < 1:
                d = 1
            dc += 1.0 / d
            if d < nearest:
                nearest = d
        if k >= 2:
            ec = _encirclement(grid, cell, preds, memo)
        pro = l1 * min(1.0, n_adj / evader_type) + l3 * oc + l4 * ec
        if k:
            pro += l2 * dc / k
        out.append((cell, pro, nearest, n_adj, dc, oc, ec))
    return out


def _encirclement(grid: Grid, cell: int, preds: Sequence[int],
                  memo: dict[int, float]) -> float:
    """1 - widest angular gap / 2 pi; 0 with fewer than two predators."""
    if len(preds) < 2:
        return 0.0
    base = cell * grid.n_cells
    angles = []
    for p in preds:
        angle = memo.get(base + p)
        if angle is None:
            angle = memo[base + p] = _angle(grid, cell, p)
        angles.append(angle)
    angles.sort()
    widest = TWO_PI - angles[-1] + angles[0]
    for a, b in zip(angles, angles[1:], strict=False):
        if b - a > widest:
            widest = b - a
    return 1.0 - widest / TWO_PI


def _bearing_memo(grid: Grid) -> dict[int, float]:
    """Bearings already computed on this grid, keyed ``a * n_cells + b``."""
    return _grid_memo(grid, "_bearing_memo")


def _grid_memo(grid: Grid, name: str) -> dict:
    """A result cache kept on the grid (like its sight cache).

    Everything here is a pure function of the grid and its arguments, so a cached
    value is the value; in a chase the same few scenes recur every tick (about 90 % of
    the intelligent moves of the world benchmark hit the ``best_cells`` cache).
    """
    memo = grid.__dict__.get(name)
    if memo is None:
        memo = grid.__dict__[name] = {}
    return memo


def _prepare(predators: Iterable[int]) -> tuple[tuple[int, ...], frozenset[int]]:
    preds = tuple(sorted(set(predators)))
    return preds, frozenset(preds)


def score_cell(grid: Grid, cell: int, evader_type: int, predators: Iterable[int],
               weights: CaptureWeights = DEFAULT_WEIGHTS) -> CellScore:
    """Pro_cap of ``cell`` and its terms, for an evader of type R = ``evader_type``."""
    preds, pset = _prepare(predators)
    return _to_score(_score_cells(grid, (cell,), evader_type, preds, pset, weights)[0])


def _to_score(values: tuple) -> CellScore:
    cell, pro, nearest, n_adj, dc, oc, ec = values
    return CellScore(cell, pro, n_adj, dc, oc, ec, nearest)


def capture_probability(grid: Grid, cell: int, evader_type: int, predators: Iterable[int],
                        weights: CaptureWeights = DEFAULT_WEIGHTS) -> float:
    """Pro_cap(c), the number the intelligent evader minimises."""
    return score_cell(grid, cell, evader_type, predators, weights).pro_cap


def candidate_cells(grid: Grid, evader_cell: int, occupied: Collection[int],
                    predators: Collection[int] = ()) -> tuple[int, ...]:
    """A(x_E) + {x_E} that the evader may enter: free, not occupied, not a predator.

    Staying comes first, then the N, E, S, W neighbours: the fixed order of ties.
    """
    return (evader_cell,) + tuple(
        nb for nb in grid.neighbours(evader_cell)
        if nb not in occupied and nb not in predators
    )


def score_candidates(grid: Grid, evader_cell: int, evader_type: int,
                     predators: Iterable[int], occupied: Collection[int],
                     weights: CaptureWeights = DEFAULT_WEIGHTS) -> tuple[CellScore, ...]:
    """Every candidate's score, in candidate order (stay, N, E, S, W)."""
    preds, pset = _prepare(predators)
    cells = candidate_cells(grid, evader_cell, occupied, pset)
    return tuple(_to_score(v) for v in _score_cells(grid, cells, evader_type, preds, pset,
                                                      weights))


def best_cells(grid: Grid, evader_cell: int, evader_type: int, predators: Iterable[int],
               occupied: Collection[int],
               weights: CaptureWeights = DEFAULT_WEIGHTS) -> tuple[int, ...]:
    """The deterministic part of the intelligent move: every cell it may pick.

    The minimisers of Pro_cap (within TIE_TOLERANCE), narrowed to those farthest (path)
    from the nearest predator, in candidate order (stay, N, E, S, W). A forecaster that
    gets one cell knows the move exactly; with several, the simulator draws one with
    ``pick`` from its own seeded stream.
    """
    preds, pset = _prepare(predators)
    cells = candidate_cells(grid, evader_cell, occupied, pset)
    memo = _grid_memo(grid, "_best_cells_memo")
    key = (cells, evader_type, preds, weights)
    best = memo.get(key)
    if best is None:
        if len(memo) >= MEMO_LIMIT:
            memo.clear()
        best = memo[key] = _tied(_score_cells(grid, cells, evader_type, preds, pset,
                                              weights))
    return best


def tied_minimisers(scores: Sequence[CellScore]) -> tuple[int, ...]:
    """``best_cells`` applied to already computed scores (same rule, same order)."""
    return _tied([(s.cell, s.pro_cap, s.nearest) for s in scores])


def _tied(scored: Sequence[tuple]) -> tuple[int, ...]:
    """Cells (``[0]``) of minimal Pro_cap (``[1]``), then largest nearest distance."""
    low = min(s[1] for s in scored) + TIE_TOLERANCE
    tied = [s for s in scored if s[1] <= low]
    far = max(s[2] for s in tied)
    return tuple(s[0] for s in tied if s[2] == far)


def pick(rng: UniformSource, options: Sequence[T]) -> T:
    """One of ``options`` uniformly; draws from ``rng`` only when there is a choice.

    ``int(u * k)`` with one ``rng.random()`` call, so the number of draws (and hence the
    stream) is the same for every caller that uses this helper.
    """
    if len(options) == 1:
        return options[0]
    return options[int(rng.random() * len(options))]


def intelligent_move(grid: Grid, evader_cell: int, evader_type: int,
                     predator_cells_in_radius: Iterable[int], occupied: Collection[int],
                     weights: CaptureWeights = DEFAULT_WEIGHTS,
                     rng: UniformSource | None = None) -> int:
    """The cell the intelligent evader moves to: min Pro_cap over A(x_E) + {x_E}.

    Ties: farther from the nearest predator, then ``pick`` with the seeded ``rng``
    (required only when a tie remains; without it the first tied cell is taken).
    """
    options = best_cells(grid, evader_cell, evader_type, predator_cells_in_radius,
                         occupied, weights)
    if rng is None:
        return options[0]
    return pick(rng, options)
