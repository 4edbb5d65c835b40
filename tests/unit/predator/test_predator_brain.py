"""The PredatorBrain facade: one tick of the protocol, consistency across robots,
membership bookkeeping (busy flag, failure and exit penalties)."""

from __future__ import annotations

import pytest

from pursuit_predator.brain import MapContext, PredatorBrain
from pursuit_predator.memory import Sighting
from pursuit_predator.params import PredatorParams
from pursuit_sim.config import WorldConfig
from pursuit_sim.grid import ACTIONS
from pursuit_sim.world import World

pytestmark = pytest.mark.unit


def nearest_teams(brain, teams):
    """A stand-in coordinator: keep teams; give each newly known evader its R nearest
    spare predators (by path, then id)."""
    teams = {e: m for e, m in teams.items() if e in brain.memory}
    busy = {p for m in teams.values() for p in m}
    rows = brain.grid.distance_rows
    for s in brain.memory.known():
        if s.evader_id in teams:
            continue
        spare = sorted((rows[c][s.cell], p) for p, c in brain.predator_cells.items()
                       if p not in busy)
        if len(spare) >= s.evader_type:
            teams[s.evader_id] = tuple(sorted(p for _, p in spare[: s.evader_type]))
            busy.update(teams[s.evader_id])
    return teams


def run(ticks, seed=4, check=None):
    world = World(WorldConfig(seed=seed))
    params = PredatorParams()
    context = MapContext.build(world.grid, params)
    brains = [PredatorBrain(i, world.grid, params, world.config.weights, context)
              for i in range(len(world.predator_cells))]
    teams, log = {}, []
    for _ in range(ticks):
        tick, cells = world.tick, world.predator_cells
        sent = [b.observe(tick, cells, world.observe(b.predator_id)) for b in brains]
        for b in brains:
            b.merge_sightings(s for out in sent for s in out)
        for b in brains:
            b.attributes(tick)
        teams = nearest_teams(brains[0], teams)
        if check is not None:
            check(brains, teams)
        decisions = {b.predator_id: b.decide(tick, teams) for b in brains}
        log.append(decisions)
        result = world.step({i: a for i, (a, _) in decisions.items()}, teams)
        for capture in result.captures:
            teams.pop(capture.evader_id, None)
            for b in brains:
                b.record_capture(capture.evader_id, capture.tick)
    return log, brains


def test_every_robot_computes_the_same_targets_for_everyone():
    seen_teams = []

    def check(brains, teams):
        plans = [b.plan(teams) for b in brains]
        assert all(plan == plans[0] for plan in plans)
        if teams:
            seen_teams.append(teams)

    log, _ = run(80, check=check)
    assert seen_teams, "the run must form teams for the check to mean something"
    targeted = [t for decisions in log for _, t in decisions.values() if t is not None]
    assert targeted
    assert all(a in ACTIONS for decisions in log for a, _ in decisions.values())


def test_runs_are_deterministic():
    assert run(40)[0] == run(40)[0]


def test_observe_returns_own_sightings_and_advances_the_map_once(open_grid):
    grid = open_grid(12, 12)
    brain = PredatorBrain(1, grid)
    out = brain.observe(5, {0: 0, 1: grid.index(6, 6)}, [(2, 3, grid.index(7, 6))])
    assert out == [Sighting(2, 3, grid.index(7, 6), 5, 1)]
    before = brain.expectation.v.copy()
    brain.observe(5, {0: 0, 1: grid.index(6, 6)}, [])
    assert (brain.expectation.v == before).all()  # same tick: no second update
    brain.observe(5, {0: 0, 1: grid.index(6, 7)}, [])
    assert (brain.expectation.v == before).all()
    brain.observe(6, {0: 0, 1: grid.index(6, 7)}, [])
    assert brain.expectation.v[grid.index(6, 10)] == 0.0  # newly in sight


def test_searching_robot_returns_no_target_and_team_member_does(open_grid):
    grid = open_grid(12, 12)
    brain = PredatorBrain(0, grid)
    brain.observe(0, {0: grid.index(2, 2)}, [])
    action, target = brain.decide(0, {})
    assert target is None and action in ACTIONS
    brain.observe(1, {0: grid.index(2, 2)}, [(0, 1, grid.index(8, 8))])
    action, target = brain.decide(1, {0: (0,)})
    assert target in grid.neighbours(grid.index(8, 8))
    assert grid.distance(grid.target(grid.index(2, 2), action), target) < grid.distance(
        grid.index(2, 2), target)


def test_busy_flag_and_penalties_follow_membership(open_grid):
    grid = open_grid(12, 12)
    p = PredatorParams(failure_penalty=7.0, exit_penalty=3.0)
    brain = PredatorBrain(0, grid, p)
    cells = {0: grid.index(2, 2), 1: grid.index(3, 3)}
    brain.observe(0, cells, [(0, 1, grid.index(8, 8)), (1, 2, grid.index(9, 2))])
    assert not any(a.busy for a in brain.attributes(0))
    brain.decide(0, {0: (0,)})
    assert all(a.busy for a in brain.attributes(0))
    brain.decide(1, {})  # team gone without a capture: failure
    assert brain.penalties == 7.0
    brain.decide(2, {1: (0, 1)})
    brain.decide(3, {1: (1,)})  # the team goes on without us: exit
    assert brain.penalties == 10.0
    brain.decide(4, {1: (0,)})
    brain.record_capture(1, 4)
    brain.decide(5, {})  # captured: no penalty
    assert brain.penalties == 10.0
    costs = {a.evader_id: a.cost for a in brain.attributes(5)}
    assert costs[0] == pytest.approx(p.step_cost * 12 + p.comm_cost + 10.0)
    assert 1 not in costs  # forgotten after its capture


def test_context_must_match_grid_and_params(open_grid):
    grid = open_grid(6, 6)
    context = MapContext.build(grid, PredatorParams())
    with pytest.raises(ValueError, match="same grid and params"):
        PredatorBrain(0, grid, PredatorParams(xi=2.0), context=context)
