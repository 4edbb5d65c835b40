"""The headless runner: one episode through the same cores as the ROS graph, in one process.

Each tick follows the lockstep protocol (README, "The ROS graph") step by step, with the same
calls in the same order as the nodes make them, so a seeded headless run gives exactly
the trajectory of the same run over ROS:

0. captures at the end of the previous tick reach the robots and the coordinator;
1. the world hands out state(t) and every robot's observation(t);
2. each online robot senses: its sightings(t) and attributes(t);
3. the coordinator merges every sighting(t) and forms teams(t);
4. each online robot merges every sighting(t) and decides its action(t);
5. the world applies the actions, moves the evaders, resolves captures.
"""

from __future__ import annotations

import gc
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from typing import Any

from pursuit_coordinator.attribute_table import AttributeTable
from pursuit_coordinator.attributes import Team
from pursuit_coordinator.coordinator import Coordinator
from pursuit_coordinator.evaders import EvaderRegistry, EvaderReport, coordinator_rng
from pursuit_predator.attribute_batch import lazy_columns_for_requests
from pursuit_predator.brain import MapContext, PredatorBrain
from pursuit_predator.memory import Sighting
from pursuit_predator.qlearning.loader import build_motion, load_motion_policy
from pursuit_predator.qlearning.motion import TeamMotion
from pursuit_sim.events import TickResult
from pursuit_sim.metrics import EpisodeMetrics
from pursuit_sim.summary import POLICY_DIGEST, episode_summary
from pursuit_sim.world import World

from .run_config import RunConfig


@dataclass
class EpisodeLog:
    """What a figure or a replay needs: per-tick cells, teams and captures."""

    width: int
    height: int
    blocked: list[list[bool]]
    evader_types: list[int]
    predator_cells: list[list[int]] = field(default_factory=list)
    evader_cells: list[list[int]] = field(default_factory=list)
    teams: list[dict[int, list[int]]] = field(default_factory=list)
    captures: list[dict[str, Any]] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)
        out["teams"] = [{str(k): v for k, v in t.items()} for t in self.teams]
        return out


def reports_from(sightings: Sequence[Sighting], width: int) -> list[EvaderReport]:
    """Robot sightings as the coordinator's reports (cells as (x, y))."""
    return [EvaderReport(s.predator_id, s.evader_id, s.evader_type,
                         (s.cell % width, s.cell // width), s.tick) for s in sightings]


def team_map(teams: Sequence[Team]) -> dict[int, tuple[int, ...]]:
    """Teams as the nodes carry them: members ascending (TeamAssignment.msg)."""
    return {t.evader_id: tuple(sorted(t.members)) for t in teams}


class HeadlessEpisode:
    """One seeded episode, stepped tick by tick (``run`` drives it to its end)."""

    def __init__(self, config: RunConfig, motion: TeamMotion | None = None):
        """``motion``: a Q-learning motion to share (the trainer's); by default the
        one ``config.motion`` names, loaded from its policy file."""
        self.config = config.validate()
        self.world = World(config.world)
        self.metrics = EpisodeMetrics.for_config(config.world)
        grid = self.world.grid.build_tables()  # set-up, as the nodes do at start-up
        # The robots' sight table is the world's (same radius and rule): a 128 x 128 map
        # has 16,384 frozensets in one, which every full garbage collection walks.
        context = MapContext.build(grid, config.predator, self.world.sight)
        weights = config.world.weights
        # The summary's policy_sha256: of the file loaded here (a trainer's motion is
        # the trainer's, changing as it learns: none).
        self.policy_sha256: str | None = None
        if motion is None and config.motion != "greedy":
            policy = load_motion_policy(config.motion, config.policy_file)
            self.policy_sha256 = policy.file_sha256
            motion = build_motion(grid, policy, learning=config.learn_online, shared=True)
        if motion is not None:
            motion.attach(grid)
        self.motion = motion
        self.brains = [PredatorBrain(i, grid, config.predator, weights, context, motion)
                       for i in range(config.world.n_predators)]
        self.coordinator = Coordinator(config.coordinator, coordinator_rng(config.seed))
        self.registry = EvaderRegistry()
        self.teams: list[Team] = []
        self.log = EpisodeLog(grid.width, grid.height, grid.blocked.tolist(),
                              list(self.world.evader_types))
        # Per tick, what crossed the protocol (None: not kept). Tests replay it to nodes.
        self.trace: list[dict[str, Any]] | None = None
        self._captured: list[int] = []
        self.wall_seconds: float | None = None
        self._log_cells()

    @property
    def done(self) -> bool:
        return self.metrics.done

    def step(self) -> TickResult:
        """One tick of the protocol (steps 1 to 5 of the module docstring)."""
        world, tick = self.world, self.world.tick
        online = [i for i, up in enumerate(world.online) if up]
        cells = world.predator_cells
        observations = [world.observe(i) for i in range(len(self.brains))]
        own: dict[int, list[Sighting]] = {}
        for i in online:
            own[i] = self.brains[i].observe(tick, cells, observations[i])
        attributes = self.sense_attributes(tick, online)
        everything = [s for i in online for s in own[i]]
        self.registry.merge(reports_from(everything, world.grid.width))
        self.teams = self.coordinator.step(tick, self.registry.infos(), attributes, online)
        self.coordinator.drain_events()  # the node logs them; kept, they would only grow
        teams = team_map(self.teams)
        actions = {}
        for i in online:
            self.brains[i].merge_sightings(everything)
            actions[i], _ = self.brains[i].decide(tick, teams)
        result = world.step(actions, teams)
        if self.trace is not None:
            self.trace.append({"tick": tick, "online": online, "captured": self._captured,
                               "sightings": own, "attributes": list(attributes.values()),
                               "teams": list(self.teams), "actions": actions})
        self._captured = [e.evader_id for e in result.captures]
        self.metrics.record(result)
        self.deliver_captures(result)
        self._log_tick(teams, result)
        return result

    def sense_attributes(self, tick: int, online: Sequence[int]) -> AttributeTable:
        """Every online robot's attributes, handed over as columns computed when read
        (``attribute_batch.lazy_columns_for_requests``): the coordinator reads the few
        it needs (the same values the ROS node copies from each robot's message)."""
        requests = [self.brains[i].attribute_request(tick) for i in online]
        return AttributeTable(lazy_columns_for_requests(requests))

    def deliver_captures(self, result: TickResult) -> None:
        """Step 0 of the next tick: every party learns of the captures.

        ``event.tick`` is the world's count after the step, so the capture happened at
        the end of protocol tick ``event.tick - 1``: sightings of that tick and before
        are of the old position; from ``event.tick`` on they are of the relocated one.
        """
        for event in result.captures:
            ended = event.tick - 1
            self.coordinator.on_capture(ended, event.evader_id)
            self.registry.forget(event.evader_id)
            for brain in self.brains:
                brain.record_capture(event.evader_id, ended)

    def run(self, progress: Callable[[HeadlessEpisode], None] | None = None) -> dict[str, Any]:
        """Step to the end. The first tick makes what is built on first use (the robots'
        shared state, rows, caches); the rest run with every object alive by then
        frozen (``frozen_after_set_up``)."""
        started = time.perf_counter()
        if not self.done:
            self._step_and_report(progress)
        with frozen_after_set_up():
            while not self.done:
                self._step_and_report(progress)
        self.wall_seconds = time.perf_counter() - started
        return self.summary()

    def _step_and_report(self, progress: Callable[[HeadlessEpisode], None] | None) -> None:
        self.step()
        if progress is not None:
            progress(self)

    def summary(self) -> dict[str, Any]:
        offline = [i for i, up in enumerate(self.world.online) if not up]
        config = {**self.config.to_dict(), POLICY_DIGEST: self.policy_sha256}
        return episode_summary(self.metrics, config, runner="headless",
                               width=self.world.grid.width, offline_predators=offline,
                               wall_seconds=self.wall_seconds)

    def _log_cells(self) -> None:
        self.log.predator_cells.append(list(self.world.predator_cells))
        self.log.evader_cells.append(list(self.world.evader_cells))

    def _log_tick(self, teams: Mapping[int, tuple[int, ...]], result: TickResult) -> None:
        self._log_cells()
        self.log.teams.append({e: list(m) for e, m in teams.items()})
        self.log.captures.extend(c.to_dict() for c in result.captures)


@contextmanager
def frozen_after_set_up() -> Iterator[None]:
    """``gc.freeze()`` for the duration, ``gc.unfreeze()`` after.

    A large map's tables (sight sets, neighbour tuples, cached rows) and the robots'
    state are tens of thousands of long-lived containers that every full collection
    walks again: at 128 x 128 with 512 robots the collector took 35 ms a tick stepped
    by hand, 14 to 16 ms through ``run()`` (``bench/bench_headless.py --gc``). Unfrozen
    at the end, so a process that runs many episodes still frees each one. Results do
    not depend on it: nothing in the cores runs on collection.
    """
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()


def run_headless(config: RunConfig) -> dict[str, Any]:
    """Run one episode to its end and return its summary."""
    return HeadlessEpisode(config).run()
