"""The brain of one predator: what the predator node and a headless runner both drive.

Per tick, in the order of the lockstep protocol (README, "The ROS graph"):

1. ``observe(tick, predator_cells, visible_evaders)``: the public poses update the
   searching expectation; the robot's own sightings are stored and returned to send;
2. ``merge_sightings(...)``: every other robot's sightings of this tick;
3. ``attributes(tick)``: the RobotAttributes to send for every remembered evader;
4. ``decide(tick, teams)``: the action (and the target cell, when in a team).

Between ticks, ``record_capture`` reports the world's capture events. The brain holds
no randomness: every choice is a deterministic function of its inputs, so robots fed the
same messages compute consistent targets for each other. The interception state
(``intercept.py``: the evaders' straight runs and which members are committed to a
head-on interception) is such an input history: every robot updates it in ``decide``
every tick, in a team or not, for every team, from the shared sightings and poses.
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TypeVar

from pursuit_sim.capture_probability import DEFAULT_WEIGHTS, CaptureWeights
from pursuit_sim.grid import Grid
from pursuit_sim.perception import SightTable

from .attribute_batch import AttributeRequest
from .attributes import AttributeColumns, AttributeModel, RobotAttributes
from .expectation import ExpectationMap, SightIndex, search_action
from .forecast import forecast_all
from .greedy import CaptureIndex, PoseOrder, capturing_step, split_occupied, step_towards
from .intercept import FlightTracker, plan_intercepts
from .last_call import LastCall
from .memory import Sighting, SightingMemory
from .params import PredatorParams
from .qlearning.motion import TeamMotion
from .qlearning.situation import TeamSituation, free_sides, member_view
from .targets import assign_all_targets

Teams = Mapping[int, Sequence[int]]
T = TypeVar("T")
_LAST_POSES: LastCall[dict[int, int]] = LastCall()


class TeamPlan:
    """One tick's forecasts, interception cells, commitments and (computed on first
    use) targets of every team; shared by the robots of a process, so read-only."""

    def __init__(self, forecasts: dict[int, int], intercepts: dict[int, int],
                 commits: dict[int, tuple[int, int]], targets: Callable[[], dict[int, int]]):
        self.forecasts = forecasts
        self.intercepts = intercepts
        self.commits = commits
        self._targets = targets
        self._computed: dict[int, int] | None = None

        self._once: dict[str, object] = {}

    def targets(self) -> dict[int, int]:
        if self._computed is None:
            self._computed, self._targets = self._targets(), None
        return self._computed

    def once(self, name: str, compute: Callable[[], T]) -> T:
        """A further value of the same inputs, computed by the first robot asking."""
        if name not in self._once:
            self._once[name] = compute()
        return self._once[name]  # type: ignore[return-value]


_LAST_PLAN: LastCall[TeamPlan] = LastCall()
_LAST_FIRST_TEAM: LastCall[dict[int, int]] = LastCall()


def first_teams(snapshot: Iterable[tuple[int, Sequence[int]]]) -> dict[int, int]:
    """predator id -> the lowest evader id whose team lists it (once per tick for the
    robots of a process, instead of each robot scanning every team)."""
    out: dict[int, int] = {}
    for eid, members in sorted(snapshot):
        for pid in members:
            out.setdefault(pid, eid)
    return out


def poses(predator_cells: Mapping[int, int] | Sequence[int]) -> dict[int, int]:
    """predator id -> cell as ints. The robots of one process get one dict for equal
    poses (``last_call``): brains only read it, and later equal-input look-ups that
    hold it compare by identity."""
    if isinstance(predator_cells, Mapping):
        key = ("by id", tuple(predator_cells.items()))
        return _LAST_POSES.get(key, lambda: {int(k): int(v) for k, v in key[1]})
    key = ("in order", tuple(predator_cells))
    return _LAST_POSES.get(key, lambda: {i: int(v) for i, v in enumerate(key[1])})



@dataclass(frozen=True)
class MapContext:
    """Per-map tables (sight, padded sight index, potential field, diameter).

    Read-only, so the brains of one headless run can share one instead of each
    building its own.
    """

    grid: Grid
    params: PredatorParams
    sight: SightTable
    index: SightIndex
    model: AttributeModel

    @classmethod
    def build(cls, grid: Grid, params: PredatorParams,
              sight: SightTable | None = None) -> MapContext:
        """``sight``: a table to share (the world's), used when it is the same one."""
        same = (sight is not None and sight.grid is grid and sight.radius == params.radius
                and sight.through_obstacles == params.sight_through_obstacles)
        if not same:
            sight = SightTable(grid, params.radius, params.sight_through_obstacles)
        return cls(grid, params, sight, SightIndex(sight), AttributeModel(grid, params))


class PredatorBrain:
    """One robot: searching expectation, sightings, attributes and motion."""

    def __init__(self, predator_id: int, grid: Grid, params: PredatorParams | None = None,
                 weights: CaptureWeights = DEFAULT_WEIGHTS,
                 context: MapContext | None = None, motion: TeamMotion | None = None):
        self.predator_id = int(predator_id)
        self.grid = grid
        self.params = (params or PredatorParams()).validate()
        if context is not None and (context.grid is not grid or context.params != self.params):
            raise ValueError("context must be built for the same grid and params")
        self.context = context or MapContext.build(grid, self.params)
        self.weights = weights
        self.motion = motion  # None: greedy motion; else Q-learning (qlearning/motion.py)
        self.expectation = ExpectationMap(grid, self.context.index)
        self.memory = SightingMemory()
        self.predator_cells: dict[int, int] = {}
        self.penalties = 0.0
        self.team: int | None = None  # evader id of the team this robot is in
        self._updated_tick: int | None = None
        self._joined = 0  # tick at which this robot joined its current team
        self._captured: dict[int, int] = {}  # evader id -> latest capture tick
        self.flights = FlightTracker(grid)
        self._committed: dict[int, tuple[int, int]] = {}  # pid -> (evader, heading)
        self._plan: TeamPlan | None = None  # the last decide's (shared) team plan

    # -- inputs --------------------------------------------------------------------------
    @property
    def cell(self) -> int:
        return self.predator_cells[self.predator_id]

    @property
    def busy(self) -> bool:
        return self.team is not None

    def observe(self, tick: int, predator_cells: Mapping[int, int] | Sequence[int],
                visible_evaders: Iterable[tuple[int, int, int]]) -> list[Sighting]:
        """Take the tick's poses and own view ``(evader_id, type, cell)``; return the
        sightings to broadcast. The expectation advances once per tick."""
        self.predator_cells = poses(predator_cells)
        if self.predator_id not in self.predator_cells:
            raise ValueError(f"predator_cells must include predator {self.predator_id}")
        if self._updated_tick != tick:
            self.expectation.update(self.predator_cells.values())
            self._updated_tick = tick
        own = [Sighting(int(e), int(t), int(c), int(tick), self.predator_id)
               for e, t, c in visible_evaders]
        self.memory.merge(own)
        return own

    def merge_sightings(self, sightings: Iterable[Sighting]) -> None:
        self.memory.merge(sightings)

    def record_capture(self, evader_id: int, tick: int) -> None:
        """Evader ``evader_id`` was captured at the end of ``tick`` (and relocated)."""
        self.memory.forget(evader_id, tick)
        self._captured[evader_id] = int(tick)
        self.flights.forget(evader_id)
        if self.motion is not None:
            self.motion.on_capture(evader_id, tick)

    # -- outputs -------------------------------------------------------------------------
    def attributes(self, tick: int) -> list[RobotAttributes]:
        """Attributes for every remembered evader, by evader id (``tick`` is the
        protocol's; busy is the membership of the last ``decide``)."""
        return self.attribute_columns(tick).records()

    def attribute_columns(self, tick: int) -> AttributeColumns:
        """The same attributes as columns (``attributes`` is their records), for a
        caller in this process that reads only some of them."""
        del tick
        evaders = [(s.evader_id, s.cell) for s in self.memory.known()]
        return self.context.model.columns_for_evaders(self.predator_id, self.cell, evaders,
                                                      self.busy, self.penalties)

    def attribute_request(self, tick: int) -> AttributeRequest:
        """What ``attribute_columns`` reads, for ``attribute_batch``: the robots of one
        process computed together, all at once or per evader when read, the same
        values."""
        del tick
        return AttributeRequest(self.context.model, self.predator_id, self.cell,
                                self.memory.known(), self.busy, self.penalties)

    def decide(self, tick: int, teams: Teams) -> tuple[int, int | None]:
        """(action, target cell) for this tick; target None while searching."""
        snapshot = tuple(zip(teams, map(tuple, teams.values()), strict=True))
        self._update_team(tick, teams, snapshot)
        known = self.memory.known()
        plan = self._plan = self._team_plan(tick, snapshot, known)
        forecasts, self._committed = plan.forecasts, plan.commits
        in_team = self.team is not None and self.team in self.memory
        every_team = self.motion is not None and self.motion.learning and not self.motion.shared
        if not (in_team or (every_team and teams)):
            return self._search(tick, known), None
        targets = plan.targets()
        moves = self._team_moves(tick, teams, known, forecasts, targets, every_team)
        target = targets.get(self.predator_id) if in_team else None
        if target is None:
            return self._search(tick, known), None
        if self.predator_id in moves:
            return moves[self.predator_id], target
        hard, soft = self._split_occupied(tick, known, forecasts, self.predator_id)
        forced = self._capturing_step(tick, known, forecasts, hard | soft, self.predator_id)
        if forced is not None:
            return forced, self.grid.target(self.cell, forced)
        return step_towards(self.grid, self.cell, target, hard, soft), target

    def plan(self, teams: Teams) -> dict[int, int]:
        """Every team member's target as this robot computes it (the same on every
        robot with the same memory and poses); for checks and visualisation."""
        known = self.memory.known()
        forecasts = self._forecasts(known)
        tick = self._updated_tick if self._updated_tick is not None else 0
        self.flights.observe(tick, known)
        intercepts, _ = self._intercepts(tick, teams, known, forecasts)
        return self._targets(teams, known, forecasts, intercepts)

    # -- helpers -------------------------------------------------------------------------
    def _team_plan(self, tick: int, snapshot: tuple[tuple[int, tuple[int, ...]], ...],
                   known: Sequence[Sighting]) -> TeamPlan:
        """Every team's forecasts, interceptions and targets: a pure function of the
        shared inputs (``snapshot``: the teams as (evader id, members) pairs), so the
        robots of one process compute it once a tick (``last_call``; the flights
        advance per robot first, as before)."""
        self.flights.observe(tick, known)
        key = (self.context, self.weights, tick, snapshot, self.predator_cells, known,
               self.flights.flights, self._committed)
        return _LAST_PLAN.get(key, lambda: self._new_plan(tick, dict(snapshot), known))

    def _new_plan(self, tick: int, teams: Teams, known: Sequence[Sighting]) -> TeamPlan:
        forecasts = self._forecasts(known) if teams else {}
        intercepts, commits = self._intercepts(tick, teams, known, forecasts)
        grid, cells, sight, params = self.grid, self.predator_cells, self.context.sight, self.params
        evader_cells = {s.evader_id: s.cell for s in known}
        return TeamPlan(forecasts, intercepts, commits, lambda: assign_all_targets(
            grid, teams, cells, forecasts, evader_cells, sight, params, intercepts))

    def _forecasts(self, known: Sequence[Sighting]) -> dict[int, int]:
        return forecast_all(self.grid, self.context.sight, known, self.predator_cells.values(),
                            self.params.forecast_model, self.weights)

    def _targets(self, teams: Teams, known: Sequence[Sighting], forecasts: Mapping[int, int],
                 intercepts: Mapping[int, int]) -> dict[int, int]:
        evader_cells = {s.evader_id: s.cell for s in known}
        return assign_all_targets(self.grid, teams, self.predator_cells, forecasts,
                                  evader_cells, self.context.sight, self.params, intercepts)

    def _intercepts(self, tick: int, teams: Teams, known: Sequence[Sighting],
                    forecasts: Mapping[int, int]
                    ) -> tuple[dict[int, int], dict[int, tuple[int, int]]]:
        """(interception cells, new commitments) from the flights as observed."""
        p = self.params
        if not p.intercept or not teams:
            return {}, {}
        evader_cells = {s.evader_id: s.cell for s in known}
        return plan_intercepts(self.grid, teams, self.predator_cells, forecasts, evader_cells,
                               self.flights.flights, self._committed, tick,
                               p.intercept_after)

    def _split_occupied(self, tick: int, known: Sequence[Sighting],
                        forecasts: Mapping[int, int], pid: int
                        ) -> tuple[Collection[int], Collection[int]]:
        """``split_occupied`` for robot ``pid`` against the evaders seen this tick at
        their forecasts; with this tick's plan, the cells in id order and the forecasts
        are found once for all robots and the two sets are membership tests
        (``PoseOrder.held``)."""
        if self._plan is None or self._plan.forecasts is not forecasts:
            ahead = [forecasts[s.evader_id] for s in known if s.tick == tick]
            return split_occupied(pid, self.predator_cells, ahead)
        ahead = self._plan.once("ahead", lambda: frozenset(
            forecasts[s.evader_id] for s in known if s.tick == tick))
        return self._pose_order().held(pid, ahead)

    def _pose_order(self) -> PoseOrder:
        """This tick's plan's poses in id order (one for every robot of the process)."""
        return self._plan.once("pose_order", lambda: PoseOrder(self.predator_cells))

    def _capturing_step(self, tick: int, known: Sequence[Sighting],
                        forecasts: Mapping[int, int], avoid: frozenset[int],
                        pid: int) -> int | None:
        """The capture-completing step of robot ``pid`` (``capture_step``), if any."""
        if not self.params.capture_step:
            return None
        cells = self.predator_cells

        def seen() -> list[tuple[int, int]]:
            return [(forecasts[s.evader_id], s.evader_type) for s in known if s.tick == tick]
        if self._plan is not None and self._plan.forecasts is forecasts:  # this tick's plan
            index = self._plan.once("capture_index",
                                    lambda: CaptureIndex(self.grid, seen(), cells.values()))
            return index.step(cells[pid], avoid)
        others = {c for p, c in cells.items() if p != pid}
        return capturing_step(self.grid, cells[pid], seen(), others, avoid)

    def _team_moves(self, tick: int, teams: Teams, known: Sequence[Sighting],
                    forecasts: Mapping[int, int], targets: Mapping[int, int],
                    every_team: bool) -> dict[int, int]:
        """Q-learning moves of this robot's team (of every team when each robot learns
        on its own copy, so all copies see the same transitions); {} under greedy."""
        if self.motion is None:
            return {}
        owner: dict[int, int] = {}
        for eid in sorted(teams):
            for pid in teams[eid]:
                owner.setdefault(pid, eid)
        moves: dict[int, int] = {}
        for eid in sorted(teams) if every_team else [self.team]:
            situation = self._situation(tick, eid, teams, known, forecasts, targets, owner)
            if situation is not None:
                moves.update(self.motion.actions(situation))
        return moves

    def _situation(self, tick: int, eid: int, teams: Teams, known: Sequence[Sighting],
                   forecasts: Mapping[int, int], targets: Mapping[int, int],
                   owner: Mapping[int, int]) -> TeamSituation | None:
        sighting = self.memory.get(eid) if eid in self.memory else None
        ids = [p for p in sorted(set(teams.get(eid, ()))) if p in targets
               and owner.get(p) == eid]
        if sighting is None or eid not in forecasts or not ids:
            return None
        views = []
        for pid in ids:
            hard, soft = self._split_occupied(tick, known, forecasts, pid)
            forced = self._capturing_step(tick, known, forecasts, hard | soft, pid)
            views.append(member_view(self.grid, pid, self.predator_cells[pid], targets[pid],
                                     hard, forced))
        outsiders = {c for p, c in self.predator_cells.items() if p not in ids}
        return TeamSituation(tick, eid, sighting.evader_type, sighting.cell, forecasts[eid],
                             free_sides(self.grid, forecasts[eid], outsiders), tuple(views))

    def _search(self, tick: int, known: Sequence[Sighting]) -> int:
        """Local-max search; never into a cell held now by another predator or by an
        evader seen this tick (stricter than the hard/soft split: a stall costs little)."""
        occupied: Collection[int]
        if self._plan is not None:  # this tick's (shared) plan: the same poses and memory
            seen = self._plan.once("seen", lambda: frozenset(
                s.cell for s in known if s.tick == tick))
            occupied = self._pose_order().others_and(self.predator_id, seen)
        else:
            occupied = {c for pid, c in self.predator_cells.items() if pid != self.predator_id}
            occupied.update(s.cell for s in known if s.tick == tick)
        p = self.params
        return search_action(self.expectation, self.cell, occupied, p.fallback,
                             p.fallback_threshold)

    def _update_team(self, tick: int, teams: Teams,
                     snapshot: tuple[tuple[int, tuple[int, ...]], ...]) -> None:
        """Track membership; a team left without a capture of its evader since we joined
        accrues a penalty: the exit penalty if the old team goes on without us, the
        failure penalty if it is gone. Several teams listing us: the lowest evader id."""
        new = _LAST_FIRST_TEAM.get(snapshot, lambda: first_teams(snapshot)).get(
            self.predator_id)
        old = self.team
        if old == new:
            return
        if old is not None and self._captured.get(old, -1) < self._joined:
            if old in teams:
                self.penalties += self.params.exit_penalty
            else:
                self.penalties += self.params.failure_penalty
        self.team = new
        self._joined = int(tick)
