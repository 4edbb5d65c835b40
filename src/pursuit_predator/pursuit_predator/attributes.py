"""What a robot broadcasts for each known evader: the items k1, k4 (cost), k5, k6.

The coordinator bins these (spec section 3); the robot computes only what needs its
own pose. The forms are our reconstruction, the spec's reading (the paper's equations
were lost):

* k1, F_ij: the component along P_i -> E_j of F_att + F_rep. F_att = xi * d towards
  E_j (U = xi d^2 / 2), so its component is xi * d, d the torus-aware Euclidean
  distance between cell centres. F_rep is Khatib's eta (1/rho - 1/rho0) / rho^2 away
  from the nearest obstacle when rho <= rho0, else 0; rho is the centre distance to the
  nearest obstacle cell (and, on a bounded grid, to the cells beyond the border). When
  several obstacle cells are equally near, "away" is the normalised sum of the unit
  vectors away from each (opposite walls cancel). A robot on the evader's last seen
  cell (d = 0) gets F = 0.
* k5, Eli = clip(alpha * Cab + beta, 0, 1), Cab = 1 - pathlen / diameter (clipped to
  [0, 1]; the diameter is the longest shortest path between free cells).
* k4's cost part: step_cost * pathlen + comm_cost + accrued failure/exit penalties.
* k6: busy (a member of a team) or spare.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import label

from pursuit_sim.grid import UNREACHABLE, Grid

from .params import PredatorParams


@dataclass(frozen=True, slots=True)
class RobotAttributes:
    """One robot's attributes for one evader (one row of the coordinator's D_Ej).

    Slotted: a 512-robot tick makes some 55,000 of them, and without a ``__dict__``
    each is one object for the garbage collector instead of two."""

    predator_id: int
    evader_id: int
    force: float
    cab: float
    eli: float
    path_length: int
    cost: float
    busy: bool


class PotentialField:
    """The per-cell obstacle distance rho and "away" direction, built once per map."""

    def __init__(self, grid: Grid, params: PredatorParams):
        self.grid = grid
        self.xi = params.xi
        self.eta = params.eta
        self.rho0 = params.rho0
        self.bound = params.rho0_bound
        self.rho, self.away = _nearest_obstacles(grid, params.rho0)
        self.d1 = half_blob_gap(grid) if self.bound == "paper" else math.inf

    def effective_rho0(self, evader_cell: int) -> float:
        """rho0, capped by the paper's bound min(d1, d2) as ``rho0_bound`` says."""
        if self.bound == "none":
            return self.rho0
        d2 = float(self.rho[evader_cell])
        return min(self.rho0, d2, self.d1)

    def force(self, robot_cell: int, evader_cell: int) -> float:
        """F_ij: the component of F_att + F_rep along the robot -> evader direction."""
        dx, dy = self.grid.offset(robot_cell, evader_cell)
        d = math.hypot(dx, dy)
        if d == 0.0:
            return 0.0
        total = self.xi * d
        rho = float(self.rho[robot_cell])
        rho0 = self.effective_rho0(evader_cell)
        if rho <= rho0:
            push = self.eta * (1.0 / rho - 1.0 / rho0) / (rho * rho)
            ax, ay = self.away[robot_cell]
            total += push * (ax * dx + ay * dy) / d
        return total


    def forces(self, robot_cell: int, evader_cells: np.ndarray) -> list[float]:
        """``force(robot_cell, e)`` for every e in ``evader_cells``, the same floats
        bit for bit: the same IEEE operations in the same order, elementwise (no
        reduction, so no summation order to differ; ``math.hypot`` as before)."""
        dx, dy = _offsets(self.grid, robot_cell, evader_cells)
        d = np.array([math.hypot(x, y) for x, y in zip(dx.tolist(), dy.tolist(), strict=True)])
        total = self.xi * d
        rho = float(self.rho[robot_cell])
        rho0 = self._effective_rho0s(evader_cells)
        push_at = np.flatnonzero((rho <= rho0) & (d != 0.0))
        if push_at.size:
            ax, ay = self.away[robot_cell]
            push = self.eta * (1.0 / rho - 1.0 / rho0[push_at]) / (rho * rho)
            total[push_at] += push * (ax * dx[push_at] + ay * dy[push_at]) / d[push_at]
        total[d == 0.0] = 0.0
        return total.tolist()

    def _effective_rho0s(self, evader_cells: np.ndarray) -> np.ndarray:
        if self.bound == "none":
            return np.full(evader_cells.size, self.rho0)
        return np.minimum(np.minimum(self.rho0, self.rho[evader_cells]), self.d1)


def _offsets(grid: Grid, a: int, cells: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``grid.offset(a, c)`` for every c in ``cells`` (int64 arrays: the same floor
    modulo as Python's)."""
    ax, ay = grid.coords(a)
    dx = cells % grid.width - ax
    dy = cells // grid.width - ay
    if grid.torus:
        dx = (dx + grid.width // 2) % grid.width - grid.width // 2
        dy = (dy + grid.height // 2) % grid.height - grid.height // 2
    return dx, dy


class AttributeModel:
    """Computes RobotAttributes for a robot at a cell; holds per-map constants."""

    def __init__(self, grid: Grid, params: PredatorParams):
        self.grid = grid
        self.params = params
        self.field = PotentialField(grid, params)
        self.diameter = grid_diameter(grid)

    def for_evader(self, predator_id: int, robot_cell: int, evader_id: int,
                   evader_cell: int, busy: bool, penalties: float) -> RobotAttributes:
        p = self.params
        # The evader's row (the graph is symmetric): every robot reads the same few
        # rows, instead of one row per robot cell to compute on a large map.
        path = int(self.grid.distance_rows[evader_cell][robot_cell])
        reachable = path != UNREACHABLE
        cab = min(1.0, max(0.0, 1.0 - path / self.diameter)) if reachable else 0.0
        beta = p.beta_busy if busy else p.beta_spare
        eli = min(1.0, max(0.0, p.alpha * cab + beta))
        steps = path if reachable else self.diameter
        cost = p.step_cost * steps + p.comm_cost + penalties
        return RobotAttributes(predator_id, evader_id, self.field.force(robot_cell, evader_cell),
                               cab, eli, path, cost, busy)


    def for_evaders(self, predator_id: int, robot_cell: int, evaders: Sequence[tuple[int, int]],
                    busy: bool, penalties: float) -> list[RobotAttributes]:
        """``for_evader`` for every (evader id, cell) in ``evaders``: the records of
        ``columns_for_evaders``, so both give the same values."""
        return self.columns_for_evaders(predator_id, robot_cell, evaders, busy,
                                        penalties).records()

    def columns_for_evaders(self, predator_id: int, robot_cell: int,
                            evaders: Sequence[tuple[int, int]], busy: bool,
                            penalties: float) -> AttributeColumns:
        """The attributes for every (evader id, cell) in ``evaders`` as columns, numpy
        over the evaders (a robot remembers about 100 at 128 x 128). Each value is
        computed by the same IEEE operations in the same order as ``for_evader``, so the
        floats are identical; the clips are written as Python's ``min``/``max`` decide
        (the first argument unless the second is strictly beyond it). Columns, not
        records: a 512-robot tick has 55,000 of them, and a caller that reads only a
        few (the headless coordinator) need not build and collect the rest."""
        if not evaders:
            return AttributeColumns(predator_id, busy, [], [], [], [], [], [])
        p, rows = self.params, self.grid.distance_rows
        ids = [e for e, _ in evaders]
        cells = np.array([c for _, c in evaders], dtype=np.int64)
        paths = [rows[c][robot_cell] for _, c in evaders]
        path = np.array(paths, dtype=np.int64)
        reachable = path != UNREACHABLE
        raw = 1.0 - path / self.diameter
        cab = np.where(reachable, _clip01(raw), 0.0)
        beta = p.beta_busy if busy else p.beta_spare
        eli = _clip01(p.alpha * cab + beta)
        steps = np.where(reachable, path, self.diameter)
        cost = p.step_cost * steps + p.comm_cost + penalties
        forces = self.field.forces(robot_cell, cells)
        return AttributeColumns(predator_id, busy, ids, forces, cab.tolist(), eli.tolist(),
                                [int(n) for n in paths], cost.tolist())


@dataclass(frozen=True, slots=True)
class AttributeColumns:
    """One robot's attributes for its remembered evaders, one list per field (same
    order as ``evader_ids``); ``records()`` gives the RobotAttributes."""

    predator_id: int
    busy: bool
    evader_ids: list[int]
    force: list[float]
    cab: list[float]
    eli: list[float]
    path_length: list[int]
    cost: list[float]

    def values(self, k: int) -> tuple[float, float, float, int, float]:
        """(force, cab, eli, path length, cost) for ``evader_ids[k]``."""
        return self.force[k], self.cab[k], self.eli[k], self.path_length[k], self.cost[k]

    def value_of(self, evader_id: int) -> tuple[float, float, float, int, float] | None:
        """``values`` of ``evader_id`` (None if not remembered): a scan of about 100 ids
        in C, for the tests and eager callers (the headless runner's columns are lazy)."""
        try:
            return self.values(self.evader_ids.index(evader_id))
        except ValueError:
            return None

    def records(self) -> list[RobotAttributes]:
        pid, busy = self.predator_id, self.busy
        return [RobotAttributes(pid, e, f, c, el, n, co, busy)
                for e, f, c, el, n, co in zip(self.evader_ids, self.force, self.cab, self.eli,
                                              self.path_length, self.cost, strict=True)]


def _clip01(x: np.ndarray) -> np.ndarray:
    """``min(1.0, max(0.0, x))`` elementwise, with Python's choice on ties."""
    low = np.where(x > 0.0, x, 0.0)
    return np.where(low < 1.0, low, 1.0)


def grid_diameter(grid: Grid) -> int:
    """The longest shortest path between two connected free cells (at least 1)."""
    return max(1, grid.diameter)


def _nearest_obstacles(grid: Grid, reach: float) -> tuple[np.ndarray, np.ndarray]:
    """Per cell: rho (inf beyond ``reach``) and the unit vector away from the nearest
    obstacle cells (the normalised sum over ties; zero if they cancel)."""
    offsets = grid.sight_offsets(max(reach, 1.0))
    offsets = offsets[(offsets[:, 0] != 0) | (offsets[:, 1] != 0)]
    dist = np.hypot(offsets[:, 0], offsets[:, 1])
    blocked = _blocked_at(grid, offsets)  # (n_cells, K)
    masked = np.where(blocked, dist[None, :], np.inf)
    rho = masked.min(axis=1)
    nearest = blocked & np.isclose(masked, rho[:, None])
    units = offsets / dist[:, None]
    away = -(nearest.astype(np.float64) @ units)
    norm = np.hypot(away[:, 0], away[:, 1])
    ok = norm > 1e-9
    away[ok] /= norm[ok, None]
    away[~ok] = 0.0
    return rho, away


def _blocked_at(grid: Grid, offsets: np.ndarray) -> np.ndarray:
    """``out[c, k]``: the cell at ``offsets[k]`` from c is an obstacle or off the map."""
    xs = np.arange(grid.n_cells) % grid.width
    ys = np.arange(grid.n_cells) // grid.width
    tx = xs[:, None] + offsets[None, :, 0]
    ty = ys[:, None] + offsets[None, :, 1]
    if grid.torus:
        return grid.blocked[ty % grid.height, tx % grid.width]
    inside = (tx >= 0) & (tx < grid.width) & (ty >= 0) & (ty < grid.height)
    out = np.ones(tx.shape, dtype=bool)
    out[inside] = grid.blocked[ty[inside], tx[inside]]
    return out


def half_blob_gap(grid: Grid) -> float:
    """The paper's d1: half the shortest centre distance between two distinct obstacle
    blobs (4-connected, torus-aware); inf with fewer than two blobs."""
    labels, count = label(grid.blocked)
    if grid.torus:
        labels, count = _merge_wrapped(labels)
    if count < 2:
        return math.inf
    ys, xs = np.nonzero(grid.blocked)
    lab = labels[ys, xs]
    dx = np.abs(xs[:, None] - xs[None, :])
    dy = np.abs(ys[:, None] - ys[None, :])
    if grid.torus:
        dx = np.minimum(dx, grid.width - dx)
        dy = np.minimum(dy, grid.height - dy)
    dist = np.hypot(dx, dy)[lab[:, None] != lab[None, :]]
    best = float(dist.min())
    return best / 2.0


def _merge_wrapped(labels: np.ndarray) -> tuple[np.ndarray, int]:
    """Join labels of blobs that touch across the torus seams."""
    parent = {int(v): int(v) for v in np.unique(labels) if v}

    def root(v: int) -> int:
        while parent[v] != v:
            v = parent[v]
        return v

    pairs = [*zip(labels[:, 0], labels[:, -1], strict=True),
             *zip(labels[0, :], labels[-1, :], strict=True)]
    for a, b in pairs:
        if a and b:
            parent[root(int(a))] = root(int(b))
    out = np.vectorize(lambda v: root(int(v)) if v else 0)(labels)
    return out, len({root(v) for v in parent})
