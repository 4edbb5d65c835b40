"""The world: obstacles, agents, move resolution, evader policy, capture and reward.

One ``step`` is one tick of spec section 1, with a fixed resolution rule:

1. evaders move first, in id order, against the predator cells at the start of the
   tick: a random move while no predator is in the alert radius (or always, with
   ``evader_policy='random'``), else the intelligent move of ``capture_probability``.
   The random move is uniform over staying and the free 4-neighbours no agent holds at
   that moment (the paper: an agent moves "to its neighbor grid that is not taken up");
2. then online predators, in id order, take their actions (missing: stay);
3. a move into a cell occupied at that moment (after the earlier moves) is refused and
   the agent stays. Because occupancy is checked one agent at a time, a swap needs one
   agent to enter a still-occupied cell first, so swaps are refused by the same rule;
4. captures are judged on the cells after all moves; captured evaders are relocated
   (same id, same type) in id order, after every capture of the tick is judged, to a
   uniformly random free cell that no agent holds (not the capture cell; nothing keeps
   it out of a predator's sight). Its first-sighting tick is reset.

Offline predators (``set_online``) ignore their actions but are still predators: they
block their cell, count towards a capture and share an unassigned reward. Team
dismissal after a capture is the coordinator's business; the world only reports it.

All randomness comes from four independent streams spawned from
``SeedSequence(config.seed)``: obstacles, placement, evader policy, relocation.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace

import numpy as np

from .capture_probability import best_cells, pick
from .config import EVADER_TYPES, WorldConfig
from .events import CaptureEvent, TickResult, WorldState
from .grid import ACTIONS, STAY, Grid
from .obstacles import generate_obstacles
from .perception import SightTable

NO_TEAMS: Mapping[int, tuple[int, ...]] = {}
RELOCATION_TRIES = 64  # random draws before falling back to listing every free cell


class World:
    """A seeded pursuit world; ``step`` advances it one tick."""

    def __init__(self, config: WorldConfig | None = None):
        config = (config or WorldConfig()).validate()
        obstacles, placement, policy, relocation = (
            np.random.default_rng(s) for s in np.random.SeedSequence(config.seed).spawn(4))
        blocked = generate_obstacles(config.width, config.height, config.obstacle_ratio,
                                     obstacles, config.topology == "torus",
                                     config.obstacle_min_blob, config.obstacle_max_blob)
        grid = Grid(blocked, config.topology)
        n_agents = config.n_predators + config.n_evaders
        cells = [int(c) for c in placement.choice(grid.free_cells, n_agents, replace=False)]
        self._setup(config, grid, cells[:config.n_predators], cells[config.n_predators:],
                    config.resolved_evader_types(), policy, relocation)

    @classmethod
    def from_scene(cls, blocked: np.ndarray, predator_cells: Sequence[int],
                   evader_cells: Sequence[int], evader_types: Sequence[int] | None = None,
                   config: WorldConfig | None = None) -> World:
        """A hand-built scene (tests, replays): given mask and agent cells.

        The mask replaces obstacle generation, so ``obstacle_ratio`` is stored as 0 and
        not checked; the other parameters (topology, radius, weights, seed of the
        policy and relocation streams) come from ``config``.
        """
        blocked = np.asarray(blocked, dtype=bool)
        types = tuple(evader_types) if evader_types is not None else ()
        config = replace(config or WorldConfig(), width=blocked.shape[1],
                         height=blocked.shape[0], obstacle_ratio=0.0,
                         n_predators=len(predator_cells), n_evaders=len(evader_cells),
                         evader_types=types).validate()
        grid = Grid(blocked, config.topology)
        cells = [int(c) for c in (*predator_cells, *evader_cells)]
        if len(set(cells)) != len(cells):
            raise ValueError("agent cells must be distinct")
        bad = [c for c in cells if not 0 <= c < grid.n_cells or not grid.is_free(c)]
        if bad:
            raise ValueError(f"agent cells must be free cells in 0..{grid.n_cells - 1}, "
                             f"got {bad[0]}")
        _, _, policy, relocation = (
            np.random.default_rng(s) for s in np.random.SeedSequence(config.seed).spawn(4))
        world = cls.__new__(cls)
        world._setup(config, grid, cells[:len(predator_cells)], cells[len(predator_cells):],
                     config.resolved_evader_types(), policy, relocation)
        return world

    def _setup(self, config: WorldConfig, grid: Grid, predators: list[int],
               evaders: list[int], types: tuple[int, ...], policy: np.random.Generator,
               relocation: np.random.Generator) -> None:
        self.config = config
        self.grid = grid
        self.sight = SightTable(grid, config.radius, config.sight_through_obstacles)
        self.tick = 0
        self.invalid_actions = 0  # cumulative count of invalid predator actions
        self._pred = list(predators)
        self._ev = list(evaders)
        self._types = tuple(types)
        self._online = [True] * len(predators)
        self._occ = set(predators) | set(evaders)
        self._first_seen: list[int | None] = [None] * len(evaders)
        self._policy_rng = policy
        self._reloc_rng = relocation
        self._weights = config.weights
        self._intelligent = config.evader_policy == "intelligent"
        self._reward = {t: float(t) ** config.reward_exponent for t in EVADER_TYPES}
        # hot-path tables as plain Python containers
        self._visible = self.sight.visible
        self._nbrs = tuple(grid.neighbours(c) for c in range(grid.n_cells))
        self._move = grid._move_table.tolist()
        self._free = [int(c) for c in grid.free_cells]

    # -- accessors ---------------------------------------------------------------------
    @property
    def predator_cells(self) -> tuple[int, ...]:
        return tuple(self._pred)

    @property
    def evader_cells(self) -> tuple[int, ...]:
        return tuple(self._ev)

    @property
    def evader_types(self) -> tuple[int, ...]:
        return self._types

    @property
    def online(self) -> tuple[bool, ...]:
        return tuple(self._online)

    @property
    def first_seen(self) -> tuple[int | None, ...]:
        return tuple(self._first_seen)

    def state(self) -> WorldState:
        return WorldState(self.tick, tuple(self._pred), tuple(self._ev), self._types,
                          tuple(self._online))

    def set_online(self, predator_id: int, online: bool) -> None:
        """Offline predators ignore actions and stay, but still occupy their cell."""
        self._check_predator(predator_id)
        self._online[predator_id] = bool(online)

    # -- perception --------------------------------------------------------------------
    def observe(self, predator_id: int) -> list[tuple[int, int, int]]:
        """(evader_id, type, cell) of the evaders predator ``predator_id`` perceives.

        Seeing an evader counts as its sighting at the current tick (for metrics).
        """
        self._check_predator(predator_id)
        visible = self._visible[self._pred[predator_id]]
        seen = [(j, self._types[j], e) for j, e in enumerate(self._ev) if e in visible]
        for j, _, _ in seen:
            if self._first_seen[j] is None:
                self._first_seen[j] = self.tick
        return seen

    def note_sighting(self, evader_id: int, tick: int | None = None) -> None:
        """Record a sighting reported from elsewhere (keeps the earliest tick)."""
        if not 0 <= evader_id < len(self._ev):
            raise ValueError(f"evader_id must be in 0..{len(self._ev) - 1}, got {evader_id}")
        tick = self.tick if tick is None else int(tick)
        first = self._first_seen[evader_id]
        if first is None or tick < first:
            self._first_seen[evader_id] = tick

    def predators_seen_by_evader(self, evader_id: int) -> tuple[int, ...]:
        """Cells of the predators inside evader ``evader_id``'s alert radius."""
        visible = self._visible[self._ev[evader_id]]
        return tuple(p for p in self._pred if p in visible)

    # -- the tick ----------------------------------------------------------------------
    def step(self, predator_actions: Mapping[int, int],
             teams: Mapping[int, tuple[int, ...]] = NO_TEAMS) -> TickResult:
        """Advance one tick: evaders, then predators, then captures and relocation."""
        ids = range(len(self._pred))
        if predator_actions and not set(ids).issuperset(predator_actions):
            self._check_predator(min(set(predator_actions) - set(ids)))
        if teams:
            self._check_teams(teams)
        self.tick += 1
        refused: list[tuple[str, int]] = []
        modes = self._move_evaders(refused)
        invalid, moves = self._move_predators(predator_actions, refused)
        self.invalid_actions += len(invalid)
        captures = self._resolve_captures(teams)
        return TickResult(self.tick, tuple(self._pred), tuple(self._ev), captures,
                          tuple(invalid), tuple(refused), moves, modes)

    def _move_evaders(self, refused: list[tuple[str, int]]) -> tuple[str, ...]:
        occ, pred, visible = self._occ, self._pred, self._visible
        modes = []
        for j, cell in enumerate(self._ev):
            seen = visible[cell]
            near = [p for p in pred if p in seen]
            if near and self._intelligent:
                modes.append("intelligent")
                target = pick(self._policy_rng, best_cells(
                    self.grid, cell, self._types[j], near, occ, self._weights))
            else:
                modes.append("random")
                options = [cell] + [nb for nb in self._nbrs[cell] if nb not in occ]
                target = pick(self._policy_rng, options)
            if target == cell:
                continue
            if target in occ:  # cannot happen with the options above; kept as the rule
                refused.append(("evader", j))
                continue
            occ.discard(cell)
            occ.add(target)
            self._ev[j] = target
        return tuple(modes)

    def _move_predators(self, actions: Mapping[int, int],
                        refused: list[tuple[str, int]]) -> tuple[list[int], int]:
        occ, move, pred, online = self._occ, self._move, self._pred, self._online
        invalid: list[int] = []
        moves = 0
        for i in range(len(pred)):
            action = actions.get(i, STAY)
            if action == STAY or not online[i]:
                continue
            if action not in ACTIONS:
                invalid.append(i)
                continue
            cell = pred[i]
            target = move[cell][int(action)]
            if target < 0:
                invalid.append(i)
            elif target in occ:
                refused.append(("predator", i))
            else:
                occ.discard(cell)
                occ.add(target)
                pred[i] = target
                moves += 1
        return invalid, moves

    # -- capture -----------------------------------------------------------------------
    def capture_rule(self, evader_id: int) -> tuple[int, tuple[int, ...]]:
        """(rule, adjacent predator ids) for evader ``evader_id`` now; rule 0: free."""
        cell = self._ev[evader_id]
        nbs = self._nbrs[cell]
        where = {c: i for i, c in enumerate(self._pred)}
        adjacent = tuple(sorted(where[nb] for nb in nbs if nb in where))
        if not adjacent:
            return 0, ()
        if len(adjacent) >= self._types[evader_id]:
            return 1, adjacent
        if len(adjacent) == len(nbs):  # every free side holds a predator
            return 2, adjacent
        return 0, adjacent

    def _resolve_captures(self, teams: Mapping[int, tuple[int, ...]]) -> tuple:
        pset = set(self._pred)
        judged = []
        for j, cell in enumerate(self._ev):
            if not pset.isdisjoint(self._nbrs[cell]):
                rule, adjacent = self.capture_rule(j)
                if rule:
                    judged.append((j, cell, rule, adjacent))
        return tuple(self._capture(j, cell, rule, adjacent, teams.get(j, ()))
                     for j, cell, rule, adjacent in judged)

    def _capture(self, j: int, cell: int, rule: int, adjacent: tuple[int, ...],
                 team: Sequence[int]) -> CaptureEvent:
        members = tuple(int(p) for p in team)
        assigned = bool(members)
        if not assigned:
            members = adjacent
        kind = self._types[j]
        reward = self._reward[kind]
        first = self._first_seen[j]
        target = self._relocate(j)
        return CaptureEvent(self.tick, j, kind, cell, rule, adjacent, members, assigned,
                            reward, reward / len(members), first, target)

    def _relocate(self, j: int) -> int:
        """Move evader j to a random free cell no agent holds (not its own), same id.

        Rejection sampling first (cheap: the map is mostly empty), then a full list; if
        no cell is left at all the evader stays where it was captured.
        """
        occ, free, rng = self._occ, self._free, self._reloc_rng
        old = self._ev[j]
        target = -1
        for _ in range(RELOCATION_TRIES):
            cell = free[int(rng.random() * len(free))]
            if cell not in occ:
                target = cell
                break
        if target < 0:
            options = [c for c in free if c not in occ]
            target = pick(rng, options) if options else old
        occ.discard(old)
        occ.add(target)
        self._ev[j] = target
        self._first_seen[j] = None
        return target

    def _check_teams(self, teams: Mapping[int, tuple[int, ...]]) -> None:
        """Reject bad teams before the tick changes anything."""
        for j, members in teams.items():
            if not 0 <= j < len(self._ev):
                raise ValueError(f"teams keys must be evader ids in 0..{len(self._ev) - 1}, "
                                 f"got {j}")
            for p in members:
                self._check_predator(p)
            if len(set(members)) != len(members):
                raise ValueError(f"team of evader {j} lists a predator twice: {members}")

    def _check_predator(self, predator_id: int) -> None:
        if not 0 <= predator_id < len(self._pred):
            raise ValueError(f"predator_id must be in 0..{len(self._pred) - 1}, "
                             f"got {predator_id}")
