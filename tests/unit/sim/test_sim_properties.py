"""Property tests over random seeds, maps and action sequences."""

from __future__ import annotations

from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pursuit_sim.capture_probability as cp
from pursuit_sim.config import WorldConfig
from pursuit_sim.metrics import EpisodeMetrics
from pursuit_sim.obstacles import free_space_connected
from pursuit_sim.world import World

pytestmark = pytest.mark.unit

SETTINGS = settings(max_examples=40, deadline=None)


@st.composite
def configs(draw):
    width = draw(st.integers(5, 12))
    height = draw(st.integers(5, 12))
    n_pred = draw(st.integers(1, 6))
    n_ev = draw(st.integers(1, 4))
    return WorldConfig(
        width=width, height=height,
        topology=draw(st.sampled_from(["torus", "bounded"])),
        obstacle_ratio=draw(st.floats(0.0, 0.4)),
        n_predators=n_pred, n_evaders=n_ev,
        evader_types=tuple(draw(st.lists(st.integers(1, 4), min_size=n_ev, max_size=n_ev))),
        radius=draw(st.sampled_from([1.0, 2.0, 3.0, 4.5])),
        sight_through_obstacles=draw(st.booleans()),
        evader_policy=draw(st.sampled_from(["intelligent", "random"])),
        seed=draw(st.integers(0, 2**32 - 1)),
    )


def _actions(n_pred: int, max_ticks: int = 25):
    # 0..4 are actions, 5 and 6 are invalid ones
    return st.lists(st.lists(st.integers(0, 6), min_size=n_pred, max_size=n_pred),
                    min_size=1, max_size=max_ticks)


@st.composite
def runs(draw):
    config = draw(configs())
    return config, draw(_actions(config.n_predators))


@SETTINGS
@given(runs())
def test_agents_never_overlap_or_stand_on_obstacles(run):
    config, plan = run
    world = World(config)
    for step, row in enumerate(plan):
        if step % 7 == 3:
            world.set_online(step % config.n_predators, step % 2 == 0)
        before = world.predator_cells
        result = world.step(dict(enumerate(row)))
        cells = result.predator_cells + result.evader_cells
        assert len(set(cells)) == len(cells)
        assert all(world.grid.is_free(c) for c in cells)
        moved = sum(a != b for a, b in zip(before, result.predator_cells, strict=True))
        assert moved == result.predator_moves
        for i in result.invalid:
            assert result.predator_cells[i] == before[i]


@SETTINGS
@given(configs())
def test_free_space_is_one_component(config):
    world = World(config)
    assert free_space_connected(world.grid.blocked, world.grid.torus)
    assert int(world.grid.blocked.sum()) <= config.n_obstacle_target


@SETTINGS
@given(runs())
def test_intelligent_evader_takes_a_minimal_pro_cap_cell(run):
    config, plan = run
    world = World(replace(config, evader_policy="intelligent"))
    weights, grid = world.config.weights, world.grid
    for row in plan:
        preds, evs = world.predator_cells, list(world.evader_cells)
        seen = [world.predators_seen_by_evader(j) for j in range(len(evs))]
        result = world.step(dict(enumerate(row)))
        captured = {c.evader_id: c.cell for c in result.captures}
        for j, mode in enumerate(result.evader_modes):
            new = captured.get(j, result.evader_cells[j])
            occupied = set(preds) | set(evs)
            if mode == "intelligent":
                scores = cp.score_candidates(grid, evs[j], world.evader_types[j], seen[j],
                                             occupied, weights)
                low = min(s.pro_cap for s in scores)
                mine = next(s for s in scores if s.cell == new)
                assert mine.pro_cap <= low + cp.TIE_TOLERANCE
                assert new in cp.best_cells(grid, evs[j], world.evader_types[j], seen[j],
                                            occupied, weights)
            else:
                assert not seen[j]  # random walk only while no predator is in sight
            evs[j] = new


@SETTINGS
@given(runs())
def test_the_same_seed_gives_the_same_trajectory_hash(run):
    config, plan = run
    hashes = []
    for _ in range(2):
        world, metrics = World(config), EpisodeMetrics(10**6, 10**6)
        for row in plan:
            metrics.record(world.step(dict(enumerate(row))))
        hashes.append(metrics.trajectory_hash)
    assert hashes[0] == hashes[1]


def test_different_seeds_give_different_trajectories():
    def digest(seed):
        world, metrics = World(WorldConfig(seed=seed)), EpisodeMetrics(100, 100)
        for _ in range(20):
            metrics.record(world.step({}))
        return metrics.trajectory_hash

    assert digest(1) == digest(1)
    assert digest(1) != digest(2)
