"""The attributes of every robot of one process at once, numpy over all (robot,
remembered evader) pairs.

``AttributeModel.columns_for_evaders`` is numpy over one robot's ~100 remembered
evaders; at 512 robots its twenty-odd numpy calls a robot were most of "sense". Here
the 55,000 pairs of a tick are one flat array per field, cut back per robot. Every
value is the same elementwise IEEE operation on the same operands as in
``columns_for_evaders`` (no reduction, so no summation order), hence the same floats:
masked entries are computed and then discarded instead of left out, and
``math.hypot`` of the integer offsets is read from a table of ``math.hypot`` itself.

The headless runner hands its coordinator ``lazy_columns_for_requests``: the same
values, computed per evader when first read. The coordinator reads only the waiting
evaders', so at 512 robots the other evaders' whole distance rows (about 80 a tick,
one per evader seen at a new cell) are never computed for the attributes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pursuit_sim.grid import UNREACHABLE, Grid

from .attributes import AttributeColumns, AttributeModel, PotentialField, _clip01
from .memory import Sighting


@dataclass(frozen=True, slots=True)
class AttributeRequest:
    """What one robot's attributes depend on (``PredatorBrain.attribute_request``)."""

    model: AttributeModel
    predator_id: int
    cell: int
    known: tuple[Sighting, ...]  # its remembered evaders, by evader id (shared tuple)
    busy: bool
    penalties: float


def columns_for_requests(requests: Sequence[AttributeRequest]) -> list[AttributeColumns]:
    """``model.columns_for_evaders`` of every request, in order, robots of one model
    computed together: every value now, for a caller that reads them all (the
    reference of ``lazy_columns_for_requests``, which the headless runner uses)."""
    groups: dict[int, list[int]] = {}
    for k, r in enumerate(requests):
        groups.setdefault(id(r.model), []).append(k)
    out: list[AttributeColumns | None] = [None] * len(requests)
    for ks in groups.values():
        for k, columns in zip(ks, _one_model([requests[k] for k in ks]), strict=True):
            out[k] = columns
    return out  # type: ignore[return-value]


def _one_model(group: list[AttributeRequest]) -> list[AttributeColumns]:
    """Every (robot, remembered evader) pair of the group as one flat array per field,
    robot after robot, then cut back into each robot's columns."""
    model = group[0].model
    evaders = _evaders_per_known(group)
    counts = [len(evaders[id(r.known)][0]) for r in group]
    robot_cells = np.repeat(np.array([r.cell for r in group], dtype=np.int64), counts)
    evader_cells = np.array([c for r in group for c in evaders[id(r.known)][1]],
                            dtype=np.int64)
    busy = np.repeat(np.array([r.busy for r in group], dtype=bool), counts)
    penalties = np.repeat(np.array([r.penalties for r in group], dtype=np.float64), counts)
    f, c, el, paths, co = (v.tolist() for v in
                           _pair_values(model, robot_cells, evader_cells, busy, penalties))
    out, at = [], 0
    for r, n in zip(group, counts, strict=True):
        end = at + n
        out.append(AttributeColumns(r.predator_id, r.busy, evaders[id(r.known)][0], f[at:end],
                                    c[at:end], el[at:end], paths[at:end], co[at:end]))
        at = end
    return out


def _pair_values(model: AttributeModel, robot_cells: np.ndarray, evader_cells: np.ndarray,
                 busy: np.ndarray, penalties: np.ndarray) -> tuple[np.ndarray, ...]:
    """(force, cab, eli, path length, cost) of every pair k: the robot at
    ``robot_cells[k]`` (its ``busy`` and ``penalties``) and the evader remembered at
    ``evader_cells[k]``; the operations of ``columns_for_evaders``, pair by pair."""
    p = model.params
    # From the evaders' rows (the graph is symmetric): a few rows serve every robot.
    path = model.grid.pair_lengths(evader_cells, robot_cells)
    reachable = path != UNREACHABLE
    cab = np.where(reachable, _clip01(1.0 - path / model.diameter), 0.0)
    beta = np.where(busy, p.beta_busy, p.beta_spare).astype(np.float64)
    eli = _clip01(p.alpha * cab + beta)
    steps = np.where(reachable, path, model.diameter)
    cost = p.step_cost * steps + p.comm_cost + penalties
    force = forces_flat(model.field, robot_cells, evader_cells)
    return force, cab, eli, path, cost


def lazy_columns_for_requests(requests: Sequence[AttributeRequest]) -> list[LazyColumns]:
    """The columns of ``columns_for_requests`` with each robot's evader ids now and the
    values on first read, an evader's for every robot that remembers it at once.

    A coordinator in the same process reads only the waiting evaders' values (about
    6 of 128 evaders a tick at 512 robots), so the other evaders' rows and arithmetic
    are never done; the values read are the same numbers, by the same operations."""
    blocks: dict[int, EvaderBlocks] = {}
    out = []
    for r in requests:
        batch = blocks.get(id(r.model))
        if batch is None:
            batch = blocks[id(r.model)] = EvaderBlocks(r.model)
        out.append(batch.add(r))
    return out


@dataclass(frozen=True, slots=True)
class LazyColumns:
    """One robot's evader ids; ``values(k)`` computes (once per evader, for every
    robot of the batch) the attributes of evader ``evader_ids[k]``."""

    predator_id: int
    busy: bool
    evader_ids: list[int]
    batch: EvaderBlocks
    index: int  # of the robot in its batch

    def values(self, k: int) -> tuple[float, float, float, int, float]:
        """(force, cab, eli, path length, cost) for ``evader_ids[k]``."""
        return self.batch.values(self.index, self.evader_ids[k])

    def value_of(self, evader_id: int) -> tuple[float, float, float, int, float] | None:
        """``values`` of ``evader_id``, None when this robot does not remember it."""
        return self.batch.value_of(self.index, evader_id)


@dataclass(frozen=True, slots=True)
class EvaderBlock:
    """One evader's values for every robot of a batch that remembers it: each robot's
    position (``rows``, by its index in the batch) and one list per field."""

    rows: dict[int, int]
    force: list[float]
    cab: list[float]
    eli: list[float]
    path_length: list[int]
    cost: list[float]

    def value_of(self, robot: int) -> tuple[float, float, float, int, float] | None:
        k = self.rows.get(robot)
        if k is None:
            return None
        return self.force[k], self.cab[k], self.eli[k], self.path_length[k], self.cost[k]


class EvaderBlocks:
    """The requests of one model; per evader, on first read, every remembering
    robot's values (``_pair_values`` over that evader's pairs)."""

    def __init__(self, model: AttributeModel):
        self.model = model
        self._requests: list[AttributeRequest] = []
        self._ids: dict[int, list[int]] = {}  # id(known) -> its evader ids
        self._cells: dict[int, dict[int, int]] | None = None  # id(known) -> eid -> cell
        self._blocks: dict[int, EvaderBlock] = {}

    def add(self, request: AttributeRequest) -> LazyColumns:
        ids = self._ids.get(id(request.known))
        if ids is None:
            ids = self._ids[id(request.known)] = [s.evader_id for s in request.known]
        self._requests.append(request)
        return LazyColumns(request.predator_id, request.busy, ids, self,
                           len(self._requests) - 1)

    def values(self, robot: int, evader_id: int) -> tuple[float, float, float, int, float]:
        found = self.value_of(robot, evader_id)
        if found is None:
            raise KeyError((robot, evader_id))
        return found

    def value_of(self, robot: int, evader_id: int) -> tuple[float, float, float, int, float] | None:
        """``values``, or None when robot ``robot`` does not remember ``evader_id`` (its
        block holds exactly the robots that do)."""
        return self._block_of(evader_id).value_of(robot)

    def _block_of(self, evader_id: int) -> EvaderBlock:
        block = self._blocks.get(evader_id)
        if block is None:
            block = self._blocks[evader_id] = self._block(evader_id)
        return block

    def _block(self, evader_id: int) -> EvaderBlock:
        if self._cells is None:
            self._cells = {}
            for r in self._requests:
                if id(r.known) not in self._cells:
                    self._cells[id(r.known)] = {s.evader_id: s.cell for s in r.known}
        robots, cells = [], []
        for k, r in enumerate(self._requests):
            cell = self._cells[id(r.known)].get(evader_id)
            if cell is not None:
                robots.append(k)
                cells.append(cell)
        chosen = [self._requests[k] for k in robots]
        values = _pair_values(
            self.model, np.array([r.cell for r in chosen], dtype=np.int64),
            np.array(cells, dtype=np.int64), np.array([r.busy for r in chosen], dtype=bool),
            np.array([r.penalties for r in chosen], dtype=np.float64))
        return EvaderBlock({robot: k for k, robot in enumerate(robots)},
                           *(v.tolist() for v in values))


def _evaders_per_known(group: list[AttributeRequest]) -> dict[int, tuple]:
    """id(known) -> (evader ids, their cells), once per distinct memory (robots with
    the same memory share one ``known`` tuple)."""
    out: dict[int, tuple] = {}
    for r in group:
        if id(r.known) not in out:
            out[id(r.known)] = ([s.evader_id for s in r.known], [s.cell for s in r.known])
    return out


def forces_flat(field: PotentialField, robot_cells: np.ndarray,
                evader_cells: np.ndarray) -> np.ndarray:
    """``field.forces(r, [e])[0]`` for every pair (r, e) of ``robot_cells`` and
    ``evader_cells`` (equal lengths)."""
    grid = field.grid
    dx, dy = _offsets(grid, robot_cells, evader_cells)
    table = field.__dict__.get("_hypot_table")  # kept with the field: one per map
    if table is None:
        table = field.__dict__["_hypot_table"] = _hypot_table(grid)
    d = table[np.abs(dx), np.abs(dy)]
    total = field.xi * d
    rho = field.rho[robot_cells]
    rho0 = field._effective_rho0s(evader_cells)
    push_at = (rho <= rho0) & (d != 0.0)
    if push_at.any():
        ax, ay = field.away[robot_cells, 0], field.away[robot_cells, 1]
        with np.errstate(all="ignore"):  # the entries left out may divide by zero
            push = field.eta * (1.0 / rho - 1.0 / rho0) / (rho * rho)
            pushed = total + push * (ax * dx + ay * dy) / d
        total = np.where(push_at, pushed, total)
    total[d == 0.0] = 0.0
    return total


def _offsets(grid: Grid, a: np.ndarray, cells: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``attributes._offsets`` pair by pair."""
    dx = cells % grid.width - a % grid.width
    dy = cells // grid.width - a // grid.width
    if grid.torus:
        dx = (dx + grid.width // 2) % grid.width - grid.width // 2
        dy = (dy + grid.height // 2) % grid.height - grid.height // 2
    return dx, dy


def _hypot_table(grid: Grid) -> np.ndarray:
    """``math.hypot(i, j)`` for every |dx| = i, |dy| = j a grid can give (it reads
    absolute values, so the sign does not matter)."""
    return np.array([[math.hypot(i, j) for j in range(grid.height + 1)]
                     for i in range(grid.width + 1)])
