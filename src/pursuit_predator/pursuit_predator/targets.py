"""Target cells for every team member, and the conflicts between them (spec 4).

A pure function of the shared state (teams, predator poses, forecasts, remembered
evader cells), so every robot computes the same assignment for everyone and then takes
its own entry.

1. Per team: the targets are the free 4-neighbours of the forecast c^; they are
   assigned to the members by minimum total path length (``linear_sum_assignment``,
   members by id, targets by cell index). A member's preference list is its assigned
   target first, then its team's other targets by path length (ties: lower cell).
   Members left over by the assignment (more members than targets) do not compete.
   A target that another evader will hold after its move (its forecast) cannot be
   taken while that evader stays, so (ours) such *held* targets come last: the
   assignment fills the open sides first (their cost carries a penalty larger than
   any path), and held ones go only to members beyond the open sides, who then stand
   ready for the moment the other evader leaves. Without this, a member one step from
   both an open side and a held one took the held side on the cell-index tie and
   waited there, next to an evader it could have captured with one step.
2. Conflicts over a cell (two teams' targets overlap, or a loser falls back onto a
   teammate's cell) are settled by deferred acceptance: members propose down their
   lists in id order (FIFO), a cell keeps the winner of holder against proposer, the
   loser proposes its next-best target. The pairwise rule, ours where the paper is
   silent:
   * same team: the member nearer (path) to the evader keeps it;
   * different teams: the member inside its own evader's alert range keeps it;
   * both inside: the higher contribution P = k1 dDC + k2 dOC + k3 dEC keeps it;
   * neither inside (or equal P): the member nearer its own evader keeps it;
   * still equal: the lower predator id.
   "Nearer" and "inside" use the evader's remembered cell; the rule need not be
   transitive, so the fixed proposal order is what makes the result the same on every
   robot.
3. A member left over, or whose list runs out, heads for its team's nearest target
   anyway (path, then lower cell: it queues behind the holder). A team whose c^ has no
   free neighbour targets c^ itself.
4. A member that intercepts (``intercept.py``: behind an evader fleeing down a lane)
   keeps its interception cell and is left out of steps 1 and 2.

The contribution (our reconstruction): P is the change of the evader model's raw terms
DC, OC, EC at c^ (``pursuit_sim.capture_probability``) when the member moves from its
cell to the contested one, the other predators being those inside the evader's alert
range: dX = X(c^, S - {cell} + {target}) - X(c^, S).
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from pursuit_sim.capture_probability import (
    distance_term,
    encirclement_term,
    obstruction_term,
)
from pursuit_sim.grid import Grid
from pursuit_sim.perception import SightTable

from .last_call import LastCall
from .params import PredatorParams

P_TOLERANCE = 1e-12
HELD_PENALTY = float(2 ** 40)  # above any path length (UNREACHABLE is 2**31 - 1)
_LAST_TARGETS: LastCall[dict[int, int]] = LastCall()  # every robot asks the same (last_call)


@dataclass(frozen=True)
class Member:
    """One team member as the conflict rule sees it."""

    predator_id: int
    evader_id: int
    cell: int
    distance: int  # path length to its evader's remembered cell
    inside: bool  # inside its evader's alert range

    @property
    def near_key(self) -> tuple[int, int]:
        return (self.distance, self.predator_id)


@dataclass(frozen=True)
class Scene:
    """The shared state the rule reads, bundled so helpers stay small."""

    grid: Grid
    sight: SightTable
    params: PredatorParams
    predator_cells: Mapping[int, int]
    forecasts: Mapping[int, int]
    evader_cells: Mapping[int, int]

    def perceived(self, evader_id: int) -> frozenset[int]:
        """Predator cells inside the alert range of the evader's remembered cell."""
        seen = self.sight.visible_from(self.evader_cells[evader_id])
        return frozenset(c for c in self.predator_cells.values() if c in seen)


def team_targets(grid: Grid, forecast: int) -> tuple[int, ...]:
    """The free 4-neighbours of c^, by cell index (c^ itself if it has none)."""
    return tuple(sorted(grid.neighbours(forecast))) or (forecast,)


def preference_lists(grid: Grid, member_cells: Sequence[int], targets: Sequence[int],
                     held: Collection[int] = ()) -> list[list[int]]:
    """Per member: its min-total-path-length target first, then the rest by distance;
    an empty list for a member the assignment leaves over. Targets in ``held`` cost
    ``HELD_PENALTY`` extra (so they come after every open target)."""
    # From the targets (symmetric lengths): they move with the evader, so each tick
    # brings new ones, and a near row searches only as far as the members.
    rows = grid.near_rows
    cost = np.array([[rows[t][m] + (HELD_PENALTY if t in held else 0) for t in targets]
                     for m in member_cells], dtype=np.float64)
    rows_idx, cols_idx = linear_sum_assignment(cost)
    assigned = dict(zip(rows_idx.tolist(), cols_idx.tolist(), strict=True))
    prefs = []
    for i in range(len(member_cells)):
        first = assigned.get(i)
        if first is None:
            prefs.append([])
            continue
        rest = sorted(range(len(targets)), key=lambda k: (cost[i, k], targets[k]))
        prefs.append([targets[k] for k in [first, *(k for k in rest if k != first)]])
    return prefs


def nearest_target(grid: Grid, cell: int, targets: Sequence[int],
                   held: Collection[int] = ()) -> int:
    """The open target nearest ``cell`` by path (ties: lower cell index); a held one
    only when every target is held."""
    rows = grid.near_rows
    return min(targets, key=lambda t: (t in held, rows[t][cell], t))


def contribution(scene: Scene, member: Member, target: int) -> float:
    """P = k1 dDC + k2 dOC + k3 dEC for ``member`` moving onto ``target``."""
    grid, p = scene.grid, scene.params
    c_hat = scene.forecasts[member.evader_id]
    before = scene.perceived(member.evader_id)
    after = (before - {member.cell}) | {target}
    d_dc = distance_term(grid, c_hat, after) - distance_term(grid, c_hat, before)
    d_oc = obstruction_term(grid, c_hat, after) - obstruction_term(grid, c_hat, before)
    d_ec = encirclement_term(grid, c_hat, after) - encirclement_term(grid, c_hat, before)
    return p.k_dc * d_dc + p.k_oc * d_oc + p.k_ec * d_ec


def keeps(scene: Scene, holder: Member, other: Member, cell: int) -> bool:
    """True when ``holder`` keeps ``cell`` against ``other`` (the pairwise rule)."""
    if holder.evader_id != other.evader_id:
        if holder.inside != other.inside:
            return holder.inside
        if holder.inside:
            diff = contribution(scene, holder, cell) - contribution(scene, other, cell)
            if abs(diff) > P_TOLERANCE:
                return diff > 0
    return holder.near_key < other.near_key


def resolve(scene: Scene, members: Sequence[Member], prefs: Mapping[int, Sequence[int]],
            queue_for: Mapping[int, int]) -> dict[int, int]:
    """Deferred acceptance over the members' preference lists; see the module doc.

    ``queue_for`` is the target of a member that ends without a cell of its own.
    """
    by_id = {m.predator_id: m for m in members}
    pointer = dict.fromkeys(by_id, 0)
    holder: dict[int, int] = {}
    queue = sorted(by_id)
    while queue:
        pid = queue.pop(0)
        options = prefs[pid]
        if pointer[pid] >= len(options):
            continue
        cell = options[pointer[pid]]
        pointer[pid] += 1
        current = holder.get(cell)
        if current is None:
            holder[cell] = pid
        elif keeps(scene, by_id[current], by_id[pid], cell):
            queue.append(pid)
        else:
            holder[cell] = pid
            queue.append(current)
    out = {pid: cell for cell, pid in holder.items()}
    for pid in sorted(by_id):
        out.setdefault(pid, queue_for[pid])
    return out


def assign_all_targets(grid: Grid, teams: Mapping[int, Sequence[int]],
                       predator_cells: Mapping[int, int], forecasts: Mapping[int, int],
                       evader_cells: Mapping[int, int], sight: SightTable,
                       params: PredatorParams,
                       intercepts: Mapping[int, int] | None = None) -> dict[int, int]:
    """predator id -> target cell for every member of every team with a forecast.

    Teams whose evader has no forecast (nobody remembers it) are skipped, as are
    members without a known pose; a predator listed twice keeps its lowest evader id.
    Members in ``intercepts`` (``intercept.plan_intercepts``) take that cell and no part
    in their team's assignment or the conflicts.
    """
    intercepts = intercepts or {}
    key = (grid, sight, params, tuple((e, tuple(m)) for e, m in teams.items()),
           tuple(predator_cells.items()), tuple(forecasts.items()),
           tuple(evader_cells.items()), tuple(intercepts.items()))
    return dict(_LAST_TARGETS.get(key, lambda: _assign_all(
        grid, teams, predator_cells, forecasts, evader_cells, sight, params, intercepts)))


def _assign_all(grid: Grid, teams: Mapping[int, Sequence[int]],
                predator_cells: Mapping[int, int], forecasts: Mapping[int, int],
                evader_cells: Mapping[int, int], sight: SightTable, params: PredatorParams,
                intercepts: Mapping[int, int]) -> dict[int, int]:
    """``assign_all_targets`` without the memo."""
    scene = Scene(grid, sight, params, predator_cells, forecasts, evader_cells)
    members: list[Member] = []
    prefs: dict[int, list[int]] = {}
    queue_for: dict[int, int] = {}
    taken: set[int] = set()
    for eid in sorted(teams):
        if eid not in forecasts or eid not in evader_cells:
            continue
        ids = sorted(p for p in set(teams[eid]) if p in predator_cells and p not in taken)
        if not ids:
            continue
        taken.update(ids)
        ids = [p for p in ids if p not in intercepts]
        if not ids:
            continue
        team = [_member(scene, pid, eid) for pid in ids]
        targets = team_targets(grid, forecasts[eid])
        held = {c for other, c in forecasts.items() if other != eid}
        cells = [m.cell for m in team]
        for pid, cell, pref in zip(ids, cells, preference_lists(grid, cells, targets, held),
                                   strict=True):
            prefs[pid] = pref
            queue_for[pid] = nearest_target(grid, cell, targets, held)
        members.extend(team)
    out = resolve(scene, members, prefs, queue_for)
    out.update((pid, cell) for pid, cell in intercepts.items() if pid in taken)
    return out


def _member(scene: Scene, pid: int, eid: int) -> Member:
    cell = scene.predator_cells[pid]
    evader = scene.evader_cells[eid]
    # A near row: members are mostly a few cells from their evader, whose whole row
    # the robots' attributes no longer compute in one process (``attribute_batch``).
    return Member(pid, eid, cell, int(scene.grid.near_rows[evader][cell]),
                  cell in scene.sight.visible_from(evader))
