"""Features of each (predator, evader) pair, the V_ij / U_ij scores, service order.

The paper gives V_ij = w1 Pro + w2 Rev and U_ij = w3 F + w4 Cre + w5 E but no scales.
Rev (d bins reach 1000) and F (any real) would swamp Pro, Cre, Eli (all in [0, 1]),
so, our reading, both are min-max normalised over the evader's sample set D_Ej:
x_norm = (x - min) / (max - min), and 0.0 when all values are equal.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Protocol

import numpy as np

from .attribute_table import broadcasts_of
from .attributes import EvaderInfo, PairFeatures, PredatorAttributes
from .discretise import reward_share
from .params import CoordinatorParams
from .sample import SampleSet, as_sample_set, min_max, quiet_floats


class HistoryView(Protocol):
    """What scoring needs from the history (History satisfies it)."""

    def credibility(self, predator_id: int, evader_id: int) -> float: ...

    def capture_probability(self, predator_id: int, evader_id: int, tick: int) -> float: ...


def sample_set(
    evader: EvaderInfo,
    attributes: Mapping[tuple[int, int], PredatorAttributes],
    pool: Iterable[int],
    history: HistoryView,
    tick: int,
    params: CoordinatorParams,
) -> SampleSet:
    """D_Ej as features: one entry per pooled predator that broadcast for E_j; its
    broadcast (force, eli, busy, path length) with the coordinator's history (cre,
    pro) and rev = Rew - Cos (``discretise.revenue``, one subtraction per predator)."""
    eid = evader.evader_id
    b = broadcasts_of(attributes, eid, sorted(pool))
    cre = [history.credibility(pid, eid) for pid in b.pids]
    pro = [history.capture_probability(pid, eid, tick) for pid in b.pids]
    with quiet_floats():
        rev = reward_share(evader.evader_type, params.kappa) - np.array(b.cost,
                                                                       dtype=np.float64)
    return SampleSet.from_columns(eid, b.pids, b.force, cre, pro, rev, b.eli, b.busy,
                                  b.path_length)


def v_scores(sample: Mapping[int, PairFeatures], params: CoordinatorParams) -> dict[int, float]:
    """V_ij = w1 Pro_ij + w2 Rev_norm (tie-break among rule candidates)."""
    s = as_sample_set(sample)
    with quiet_floats():
        v = params.w1 * s.pro + params.w2 * min_max(s.rev)
    return dict(zip(s.pids, v.tolist(), strict=True))


def u_scores(sample: Mapping[int, PairFeatures], params: CoordinatorParams) -> dict[int, float]:
    """U_ij = w3 F_norm + w4 Cre_ij + w5 Eli_ij (filling short teams)."""
    s = as_sample_set(sample)
    with quiet_floats():
        u = params.w3 * min_max(s.force) + params.w4 * s.cre + params.w5 * s.eli
    return dict(zip(s.pids, u.tolist(), strict=True))


def service_key(evader: EvaderInfo, order: str) -> tuple:
    """Sort key of the evader service order (a documented parameter).

    reward_per_member: larger R^3 / R = R^2 first; first_seen: earlier sighting
    first; evader_id: by id. Ties always by evader id.
    """
    if order == "reward_per_member":
        return (-(evader.evader_type**2), evader.evader_id)
    if order == "first_seen":
        return (evader.first_seen_tick, evader.evader_id)
    if order == "evader_id":
        return (evader.evader_id,)
    raise ValueError(f"unknown service order {order!r}")


def in_service_order(evaders: Iterable[EvaderInfo], order: str) -> list[EvaderInfo]:
    return sorted(evaders, key=lambda e: service_key(e, order))


def admit(
    evaders: Sequence[EvaderInfo], n_available: int, skip_unfillable: bool = True
) -> list[EvaderInfo]:
    """Evaders (in the given order) that can be staffed from n_available predators.

    An evader is admitted only if a full team of R can be reserved for it: a team
    is never published short. With skip_unfillable, a later, smaller evader may be
    served when an earlier one does not fit; otherwise serving stops there.
    """
    admitted = []
    budget = n_available
    for evader in evaders:
        if evader.evader_type <= budget:
            admitted.append(evader)
            budget -= evader.evader_type
        elif not skip_unfillable:
            break
    return admitted
