"""columns_for_requests (every robot's attributes as flat arrays) against the scalar
reference ``AttributeModel.for_evader``, floats compared exactly (hex)."""

from __future__ import annotations

from dataclasses import fields

import numpy as np
import pytest

from pursuit_predator.attribute_batch import AttributeRequest, columns_for_requests
from pursuit_predator.attributes import AttributeModel
from pursuit_predator.memory import Sighting
from pursuit_predator.params import PredatorParams
from pursuit_sim.config import WorldConfig
from pursuit_sim.world import World

pytestmark = pytest.mark.unit


def _known(rng: np.random.Generator, grid, robot_cells: list[int]) -> tuple[Sighting, ...]:
    """Remembered evaders: anywhere (obstacles too: unreachable), some on robot cells."""
    n = int(rng.integers(0, 30))
    cells = rng.choice(grid.n_cells, size=n).tolist() + rng.choice(robot_cells, size=2).tolist()
    ids = sorted(rng.choice(100, size=len(cells), replace=False).tolist())
    return tuple(Sighting(e, 1, int(c), 0, 0) for e, c in zip(ids, cells, strict=True))


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("topology", ["torus", "bounded"])
@pytest.mark.parametrize("bound", ["evader", "paper", "none"])
def test_columns_for_requests_give_for_evader_bit_for_bit(seed, topology, bound):
    world = World(WorldConfig(seed=seed, width=30, height=20, topology=topology,
                              obstacle_ratio=0.2))
    grid, rng = world.grid, np.random.default_rng(seed)
    model = AttributeModel(grid, PredatorParams(rho0_bound=bound, rho0=3.0))
    robot_cells = rng.choice(grid.free_cells, size=25).tolist()
    shared = [_known(rng, grid, robot_cells) for _ in range(3)]  # some memories shared
    requests = []
    for pid, cell in enumerate(robot_cells):
        known = shared[pid % 3] if pid % 2 else _known(rng, grid, robot_cells)
        requests.append(AttributeRequest(model, pid, int(cell), known, bool(rng.integers(2)),
                                         float(rng.choice([0.0, 10.0, 30.0]))))
    for r, columns in zip(requests, columns_for_requests(requests), strict=True):
        want = [model.for_evader(r.predator_id, r.cell, s.evader_id, s.cell, r.busy,
                                 r.penalties) for s in r.known]
        assert [_exact(a) for a in columns.records()] == [_exact(a) for a in want]


def test_no_requests_and_no_evaders():
    world = World(WorldConfig(seed=0, width=12, height=9))
    model = AttributeModel(world.grid, PredatorParams())
    assert columns_for_requests([]) == []
    (columns,) = columns_for_requests([AttributeRequest(model, 3, 0, (), False, 0.0)])
    assert columns.predator_id == 3 and columns.records() == []


def _exact(attributes):
    return tuple(float(v).hex() if isinstance(v, float) else (type(v), v)
                 for v in (getattr(attributes, f.name) for f in fields(attributes)))
