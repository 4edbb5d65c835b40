"""PoseOrder's membership tests against the scalar references: the sets of
``split_occupied`` and of every other robot's cell."""

from __future__ import annotations

import numpy as np
import pytest

from pursuit_predator.greedy import PoseOrder, split_occupied

pytestmark = pytest.mark.unit


@pytest.mark.parametrize("seed", range(20))
def test_held_cells_answer_as_the_sets(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 60))
    ids = rng.permutation(200)[:n].tolist()
    cells = rng.integers(0, 40, size=n).tolist()  # shared cells too
    poses = dict(zip(ids, cells, strict=True))
    order = PoseOrder(poses)
    for pid in [*ids, -1, 500, *rng.integers(0, 200, size=5).tolist()]:
        evaders = frozenset(rng.integers(0, 40, size=int(rng.integers(0, 6))).tolist())
        hard, soft = split_occupied(pid, poses, evaders)
        others = {c for p, c in poses.items() if p != pid}
        held_hard, held_soft = order.held(pid, evaders)
        either, plus = held_hard | held_soft, order.others_and(pid, evaders)
        for cell in range(-1, 42):
            assert (cell in held_hard, cell in held_soft) == (cell in hard, cell in soft)
            assert (cell in either) == (cell in hard | soft)
            assert (cell in plus) == (cell in others | evaders)
