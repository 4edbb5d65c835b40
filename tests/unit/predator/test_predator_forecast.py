"""The forecast c^ equals the evader's actual move in pursuit_sim for the same state."""

from __future__ import annotations

import pytest

from pursuit_predator.forecast import forecast_all, forecast_cell
from pursuit_predator.memory import Sighting
from pursuit_sim.capture_probability import best_cells
from pursuit_sim.config import WorldConfig
from pursuit_sim.world import World

pytestmark = pytest.mark.unit


def perfect_sightings(world):
    cells = zip(world.evader_types, world.evader_cells, strict=True)
    return [Sighting(j, t, c, world.tick, 0) for j, (t, c) in enumerate(cells)]


def forecast_now(world, model="intelligent"):
    return forecast_all(world.grid, world.sight, perfect_sightings(world),
                        world.predator_cells, model, world.config.weights)


def world_options(world, predators, before, after, j):
    """The cells the world's evader j could pick: its tied minimisers, against the
    occupancy it met (lower-id evaders already at ``after``, the rest at ``before``)."""
    occ = set(predators) | set(after[:j]) | set(before[j:])
    seen = world.sight.visible_from(before[j])
    near = [p for p in predators if p in seen]
    return best_cells(world.grid, before[j], world.evader_types[j], near, occ,
                      world.config.weights)


def step_and_track(world, actions):
    """Step; return each evader's cell after its move (before any relocation)."""
    result = world.step(actions)
    caught = {c.evader_id: c.cell for c in result.captures}
    return [caught.get(j, c) for j, c in enumerate(world.evader_cells)]


def chase_nearest(world):
    """Every predator steps towards its nearest evader, so chases happen often."""
    grid, evaders = world.grid, world.evader_cells
    rows = grid.distance_rows
    return {i: grid.step_towards(p, min(evaders, key=lambda e, p=p: (rows[p][e], e)))
            for i, p in enumerate(world.predator_cells)}


def test_forecast_matches_the_world_on_a_hand_built_scene(scene):
    grid, preds, evs = scene([
        "..........",
        "...#.#....",
        "...#a#....",
        "....0.....",
        "..........",
    ])
    world = World.from_scene(grid.blocked, [preds[0]], [evs[0]], (2,))
    before, predators = list(world.evader_cells), world.predator_cells
    options = world_options(world, predators, before, before, 0)
    assert len(options) == 1 and options[0] != evs[0]  # it flees north, uniquely
    forecast = forecast_now(world)
    after = step_and_track(world, {0: 0})
    assert forecast[0] == after[0] == options[0]


def test_lower_id_evaders_move_first_in_the_forecast(scene):
    # Both evaders want X (between them); a (id 0) moves first and takes it, so b stays.
    grid, preds, evs = scene([
        ".........",
        "...#.#...",
        "..#a.b#..",
        "...0#1...",
        ".........",
    ])
    world = World.from_scene(grid.blocked, [preds[0], preds[1]], [evs[0], evs[1]], (2, 2))
    x = grid.index(4, 2)
    forecast = forecast_now(world)
    after = step_and_track(world, {0: 0, 1: 0})
    assert after == [x, evs[1]]
    assert [forecast[0], forecast[1]] == after


def test_forecast_matches_the_world_over_random_runs():
    """Unique minimiser: c^ is the world's move. Tie: c^ is the first tied cell and the
    world's move one of them. Checked while every lower-id forecast was right, since the
    world's evaders move in id order and avoid each other's new cells."""
    unique = ties = 0
    for seed in range(6):
        world = World(WorldConfig(seed=seed))
        for _ in range(60):
            before, predators = list(world.evader_cells), world.predator_cells
            chased = [j for j, e in enumerate(before)
                      if any(p in world.sight.visible_from(e) for p in predators)]
            forecast = forecast_now(world)
            after = step_and_track(world, chase_nearest(world))
            for j in chased:
                if any(forecast[k] != after[k] for k in range(j)):
                    continue
                options = world_options(world, predators, before, after, j)
                assert forecast[j] == options[0]
                assert after[j] in options
                if len(options) == 1:
                    unique += 1
                    assert forecast[j] == after[j]
                else:
                    ties += 1
    assert unique > 100 and ties > 0


def test_forecast_is_the_first_tied_cell_and_the_world_picks_among_ties(open_grid):
    grid = open_grid(9, 9)
    world = World.from_scene(grid.blocked, [grid.index(4, 2)], [grid.index(4, 4)], (1,))
    before = list(world.evader_cells)
    options = world_options(world, world.predator_cells, before, before, 0)
    assert len(options) > 1  # west, north and east tie
    assert forecast_now(world)[0] == options[0]
    assert step_and_track(world, {0: 0})[0] in options


def test_no_predator_in_radius_forecasts_staying(open_grid):
    grid = open_grid(20, 5)
    world = World.from_scene(grid.blocked, [grid.index(0, 0)], [grid.index(15, 2)], (1,))
    cell = world.evader_cells[0]
    assert forecast_cell(grid, world.sight, cell, 1, world.predator_cells) == cell


def test_random_model_forecasts_the_current_cell(scene):
    grid, preds, evs = scene(["......", "..a0..", "......"])
    world = World.from_scene(grid.blocked, [preds[0]], [evs[0]], (1,))
    assert forecast_now(world, "random")[0] == evs[0]
    assert forecast_now(world)[0] != evs[0]
