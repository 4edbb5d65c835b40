"""Attributes a robot broadcasts: F_ij (k1), Cab/Eli (k5), cost (k4), busy (k6)."""

from __future__ import annotations

import math
from dataclasses import fields

import numpy as np
import pytest

from pursuit_predator.attributes import AttributeModel, PotentialField, grid_diameter
from pursuit_predator.params import PredatorParams
from pursuit_sim.config import WorldConfig
from pursuit_sim.world import World

pytestmark = pytest.mark.unit

OPEN = [
    "............",
    "............",
    "..0...a.....",
    "............",
    "............",
]
BLOCKED_BETWEEN = [
    "............",
    "............",
    "..0#..a.....",
    "............",
    "............",
]
BLOCKED_BEHIND = [
    "............",
    "............",
    ".#0...a.....",
    "............",
    "............",
]


def force(scene, rows, **params):
    grid, preds, evs = scene(rows)
    return PotentialField(grid, PredatorParams(**params)).force(preds[0], evs[0])


def test_obstacle_between_robot_and_evader_gives_negative_force(scene):
    p = PredatorParams()
    # d = 4, rho = 1 < rho0 = 2: F = xi d - eta (1/1 - 1/2) / 1
    expected = p.xi * 4 - p.eta * (1.0 - 1.0 / p.rho0)
    assert force(scene, BLOCKED_BETWEEN) == pytest.approx(expected)
    assert force(scene, BLOCKED_BETWEEN) < 0


def test_no_obstacle_gives_non_negative_force(scene):
    assert force(scene, OPEN) == pytest.approx(PredatorParams().xi * 4)
    assert force(scene, OPEN) >= 0
    assert force(scene, BLOCKED_BEHIND) > force(scene, OPEN)  # pushed towards the evader


def test_repulsion_vanishes_beyond_rho0_and_on_the_evaders_cell(scene):
    assert force(scene, BLOCKED_BETWEEN, rho0=1.0) == pytest.approx(4.0)
    assert force(scene, BLOCKED_BETWEEN, eta=0.0) == pytest.approx(4.0)
    grid, preds, _ = scene(BLOCKED_BETWEEN)
    field = PotentialField(grid, PredatorParams())
    assert field.force(preds[0], preds[0]) == 0.0


def test_rho0_bound_keeps_the_evaders_cell_out_of_the_repulsion(scene):
    rows = [
        "............",
        "............",
        "..0#..a#....",
        "............",
        "............",
    ]
    # the evader is next to an obstacle: d2 = 1, so rho0 = min(2, 1) and F_rep = 0
    assert force(scene, rows) == pytest.approx(4.0)
    assert force(scene, rows, rho0_bound="none") < 0


def test_paper_bound_uses_half_the_gap_between_blobs(scene):
    rows = [
        "............",
        "..........##",
        "..0#..a.....",
        "............",
        "............",
    ]
    grid, preds, evs = scene(rows)
    field = PotentialField(grid, PredatorParams(rho0_bound="paper"))
    assert field.d1 == pytest.approx(math.hypot(7, 1) / 2)  # (3, 2) to (10, 3)
    assert field.force(preds[0], evs[0]) < 0  # min(2, d1, d2) = 2 still repels


def test_ties_between_equally_near_obstacles_cancel(scene):
    rows = [
        "............",
        "..#.........",
        "..0...a.....",
        "..#.........",
        "............",
    ]
    assert force(scene, rows) == pytest.approx(4.0)  # north and south pushes cancel


def test_cab_eli_cost_and_busy(scene):
    grid, preds, evs = scene(OPEN)
    p = PredatorParams()
    model = AttributeModel(grid, p)
    diameter = grid_diameter(grid)
    assert diameter == 11 + 4
    spare = model.for_evader(0, preds[0], 5, evs[0], busy=False, penalties=0.0)
    assert (spare.predator_id, spare.evader_id, spare.path_length) == (0, 5, 4)
    assert spare.cab == pytest.approx(1 - 4 / 15)
    assert spare.eli == pytest.approx(min(1.0, 0.8 * (1 - 4 / 15) + 0.2))
    assert spare.cost == pytest.approx(p.step_cost * 4 + p.comm_cost)
    busy = model.for_evader(0, preds[0], 5, evs[0], busy=True, penalties=10.0)
    assert busy.busy and busy.eli == pytest.approx(0.8 * (1 - 4 / 15) - 0.2)
    assert busy.cost == pytest.approx(spare.cost + 10.0)


def test_eli_is_clipped_to_the_unit_interval(scene):
    grid, preds, evs = scene(OPEN)
    model = AttributeModel(grid, PredatorParams(alpha=1.0, beta_spare=1.0))
    assert model.for_evader(0, preds[0], 0, evs[0], False, 0.0).eli == 1.0
    model = AttributeModel(grid, PredatorParams(alpha=0.0, beta_busy=-1.0))
    assert model.for_evader(0, preds[0], 0, evs[0], True, 0.0).eli == 0.0


def test_both_force_bins_occur_on_a_default_map():
    world = World(WorldConfig(seed=3))
    grid = world.grid
    field = PotentialField(grid, PredatorParams())
    free = grid.free_cells
    evaders = np.random.default_rng(0).choice(free, 20, replace=False)
    forces = np.array([field.force(int(p), int(e)) for e in evaders for p in free if p != e])
    negative = float(np.mean(forces < 0))
    assert 0.005 < negative < 0.5


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("topology", ["torus", "bounded"])
@pytest.mark.parametrize("bound", ["evader", "paper", "none"])
def test_for_evaders_gives_for_evader_bit_for_bit(seed, topology, bound):
    """The numpy path against the scalar reference, floats compared exactly (hex)."""
    world = World(WorldConfig(seed=seed, width=30, height=20, topology=topology,
                              obstacle_ratio=0.2))
    grid, rng = world.grid, np.random.default_rng(seed)
    model = AttributeModel(grid, PredatorParams(rho0_bound=bound, rho0=3.0))
    free = grid.free_cells
    for _ in range(30):
        robot = int(rng.choice(free))
        cells = rng.choice(grid.n_cells, size=int(rng.integers(0, 40))).tolist()
        cells += [robot]  # d = 0
        evaders = [(i, c) for i, c in enumerate(cells)]
        busy, penalties = bool(rng.integers(2)), float(rng.choice([0.0, 10.0, 30.0]))
        got = model.for_evaders(7, robot, evaders, busy, penalties)
        want = [model.for_evader(7, robot, e, c, busy, penalties) for e, c in evaders]
        assert [_exact(a) for a in got] == [_exact(a) for a in want]


def _exact(attributes):
    return tuple(float(v).hex() if isinstance(v, float) else (type(v), v)
                 for v in (getattr(attributes, f.name) for f in fields(attributes)))
