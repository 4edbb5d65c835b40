"""Baseline team formers 'random' and 'hungarian' (cbr has its own module).

Both serve evaders in the same service order and admission as 'association', so a
comparison varies only how members are picked. "Spare" here means what the
coordinator knows: online and in no team (the `available` set); the predators'
own busy flag is not consulted.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from scipy.optimize import linear_sum_assignment

from .attributes import EvaderInfo, PredatorAttributes, Team
from .base import TeamFormer
from .scoring import admit, in_service_order

# Cost of a (predator, evader) pair with no broadcast: never chosen over a real one.
_NO_PATH = 1e12


def _admitted(evaders, available, params) -> list[EvaderInfo]:
    ordered = in_service_order(evaders, params.service_order)
    return admit(ordered, len(available), params.skip_unfillable)


class RandomTeamFormer(TeamFormer):
    """Strategy 'random': R predators drawn uniformly from the spare ones."""

    name = "random"

    def form(self, tick, evaders, attributes, available, history) -> list[Team]:
        free = sorted(available)
        teams = []
        for evader in _admitted(evaders, free, self.params):
            picks = self.rng.choice(len(free), size=evader.evader_type, replace=False)
            members = tuple(sorted(free[int(i)] for i in picks))
            free = [p for p in free if p not in members]
            teams.append(
                Team(evader.evader_id, evader.evader_type, members, self.name, "random",
                     0.0, 0.0, tick)
            )
        return sorted(teams, key=lambda t: t.evader_id)


def path_cost_matrix(
    predators: Sequence[int],
    slots: Sequence[EvaderInfo],
    attributes: Mapping[tuple[int, int], PredatorAttributes],
) -> np.ndarray:
    """Rows predators, columns team slots (R per evader); path length in cells."""
    cost = np.full((len(predators), len(slots)), _NO_PATH)
    for row, pid in enumerate(predators):
        for col, evader in enumerate(slots):
            attrs = attributes.get((pid, evader.evader_id))
            if attrs is not None:
                cost[row, col] = float(attrs.path_length)
    return cost


class HungarianTeamFormer(TeamFormer):
    """Strategy 'hungarian' (ours, a modern reference).

    One assignment over all admitted evaders' slots minimising the total path
    length (scipy's linear_sum_assignment). An evader with a slot that only a
    predator without a broadcast could fill waits.
    """

    name = "hungarian"

    def form(self, tick, evaders, attributes, available, history) -> list[Team]:
        predators = sorted(available)
        admitted = _admitted(evaders, predators, self.params)
        slots = [e for e in admitted for _ in range(e.evader_type)]
        if not slots:
            return []
        cost = path_cost_matrix(predators, slots, attributes)
        rows, cols = linear_sum_assignment(cost)
        chosen: dict[int, list[int]] = {e.evader_id: [] for e in admitted}
        feasible = {e.evader_id: True for e in admitted}
        for row, col in zip(rows, cols, strict=True):
            evader_id = slots[col].evader_id
            chosen[evader_id].append(predators[row])
            if cost[row, col] >= _NO_PATH:
                feasible[evader_id] = False
        teams = [
            Team(e.evader_id, e.evader_type, tuple(sorted(chosen[e.evader_id])), self.name,
                 "min total path length", 0.0, 0.0, tick)
            for e in admitted
            if feasible[e.evader_id]
        ]
        return sorted(teams, key=lambda t: t.evader_id)
