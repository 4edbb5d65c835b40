"""columns_for_requests (every robot's attributes as flat arrays) against the scalar
reference ``AttributeModel.for_evader``, and lazy_columns_for_requests (values computed
per evader when read) against columns_for_requests; floats compared exactly (hex)."""

from __future__ import annotations

from dataclasses import fields

import numpy as np
import pytest

from pursuit_predator.attribute_batch import (
    AttributeRequest,
    columns_for_requests,
    lazy_columns_for_requests,
)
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


def _requests(seed: int, topology: str, bound: str, width: int = 30, height: int = 20,
              models: int = 1) -> list[AttributeRequest]:
    """25 robots, some sharing one memory; robot k uses model k % ``models``."""
    world = World(WorldConfig(seed=seed, width=width, height=height, topology=topology,
                              obstacle_ratio=0.2))
    grid, rng = world.grid, np.random.default_rng(seed)
    model_list = [AttributeModel(grid, PredatorParams(rho0_bound=bound, rho0=3.0 + m,
                                                      beta_busy=0.1 * m))
                  for m in range(models)]
    robot_cells = rng.choice(grid.free_cells, size=25).tolist()
    shared = [_known(rng, grid, robot_cells) for _ in range(3)]  # some memories shared
    requests = []
    for pid, cell in enumerate(robot_cells):
        known = shared[pid % 3] if pid % 2 else _known(rng, grid, robot_cells)
        requests.append(AttributeRequest(model_list[pid % models], pid, int(cell), known,
                                         bool(rng.integers(2)),
                                         float(rng.choice([0.0, 10.0, 30.0]))))
    return requests


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("topology", ["torus", "bounded"])
@pytest.mark.parametrize("bound", ["evader", "paper", "none"])
def test_columns_for_requests_give_for_evader_bit_for_bit(seed, topology, bound):
    requests = _requests(seed, topology, bound)
    for r, columns in zip(requests, columns_for_requests(requests), strict=True):
        want = [r.model.for_evader(r.predator_id, r.cell, s.evader_id, s.cell, r.busy,
                                   r.penalties) for s in r.known]
        assert [_exact(a) for a in columns.records()] == [_exact(a) for a in want]


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("topology", ["torus", "bounded"])
@pytest.mark.parametrize("size", [(30, 20), (80, 70)])  # all rows up front; rows on demand
def test_lazy_columns_give_the_columns_in_any_read_order(seed, topology, size):
    requests = _requests(seed, topology, "evader", *size, models=2)
    eager = columns_for_requests(requests)
    lazy = lazy_columns_for_requests(requests)
    assert [(c.predator_id, c.busy, c.evader_ids) for c in lazy] == \
        [(c.predator_id, c.busy, c.evader_ids) for c in eager]
    pairs = [(i, k) for i, c in enumerate(eager) for k in range(len(c.evader_ids))]
    for j in np.random.default_rng(seed).permutation(len(pairs)):
        i, k = pairs[j]
        assert _exact_values(lazy[i].values(k)) == _exact_values(eager[i].values(k))
        evader = eager[i].evader_ids[k]
        assert _exact_values(lazy[i].value_of(evader)) == _exact_values(eager[i].values(k))
        assert _exact_values(eager[i].value_of(evader)) == _exact_values(eager[i].values(k))
    # An evader a robot does not remember: None from both (ids run 0 .. n_evaders - 1).
    for lazy_columns, eager_columns in zip(lazy, eager, strict=True):
        for evader in set(range(-1, 40)) - set(eager_columns.evader_ids):
            assert lazy_columns.value_of(evader) is None is eager_columns.value_of(evader)


def _exact_values(values: tuple) -> tuple:
    return tuple(v.hex() if isinstance(v, float) else (type(v), v) for v in values)


def test_no_requests_and_no_evaders():
    world = World(WorldConfig(seed=0, width=12, height=9))
    model = AttributeModel(world.grid, PredatorParams())
    assert columns_for_requests([]) == []
    (columns,) = columns_for_requests([AttributeRequest(model, 3, 0, (), False, 0.0)])
    assert columns.predator_id == 3 and columns.records() == []
    assert lazy_columns_for_requests([]) == []
    (lazy,) = lazy_columns_for_requests([AttributeRequest(model, 3, 0, (), False, 0.0)])
    assert lazy.predator_id == 3 and lazy.evader_ids == []


def _exact(attributes):
    return tuple(float(v).hex() if isinstance(v, float) else (type(v), v)
                 for v in (getattr(attributes, f.name) for f in fields(attributes)))
