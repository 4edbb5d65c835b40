"""Features of each (predator, evader) pair, the V_ij / U_ij scores, service order.

The paper gives V_ij = w1 Pro + w2 Rev and U_ij = w3 F + w4 Cre + w5 E but no scales.
Rev (d bins reach 1000) and F (any real) would swamp Pro, Cre, Eli (all in [0, 1]),
so, our reading, both are min-max normalised over the evader's sample set D_Ej:
x_norm = (x - min) / (max - min), and 0.0 when all values are equal.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Protocol

from .attributes import EvaderInfo, PairFeatures, PredatorAttributes
from .discretise import revenue, transaction
from .params import CoordinatorParams


class HistoryView(Protocol):
    """What scoring needs from the history (History satisfies it)."""

    def credibility(self, predator_id: int, evader_id: int) -> float: ...

    def capture_probability(self, predator_id: int, evader_id: int, tick: int) -> float: ...


def pair_features(
    attrs: PredatorAttributes,
    evader: EvaderInfo,
    history: HistoryView,
    tick: int,
    params: CoordinatorParams,
) -> PairFeatures:
    """Combine a predator's broadcast with the coordinator's history for one evader."""
    return PairFeatures(
        predator_id=attrs.predator_id,
        evader_id=evader.evader_id,
        force=float(attrs.force),
        cre=history.credibility(attrs.predator_id, evader.evader_id),
        pro=history.capture_probability(attrs.predator_id, evader.evader_id, tick),
        rev=revenue(evader.evader_type, attrs.cost, params.kappa),
        eli=float(attrs.eli),
        busy=bool(attrs.busy),
        path_length=int(attrs.path_length),
    )


def sample_set(
    evader: EvaderInfo,
    attributes: Mapping[tuple[int, int], PredatorAttributes],
    pool: Iterable[int],
    history: HistoryView,
    tick: int,
    params: CoordinatorParams,
) -> dict[int, PairFeatures]:
    """D_Ej as features: one entry per pooled predator that broadcast for E_j."""
    out: dict[int, PairFeatures] = {}
    for pid in sorted(pool):
        attrs = attributes.get((pid, evader.evader_id))
        if attrs is not None:
            out[pid] = pair_features(attrs, evader, history, tick, params)
    return out


def transaction_of(features: PairFeatures) -> frozenset[str]:
    return transaction(
        features.force, features.cre, features.pro, features.rev, features.eli, features.busy
    )


def min_max(values: Mapping[int, float]) -> dict[int, float]:
    """Min-max normalise to [0, 1]; all-equal values map to 0.0."""
    if not values:
        return {}
    low, high = min(values.values()), max(values.values())
    span = high - low
    return {k: ((v - low) / span if span > 0 else 0.0) for k, v in values.items()}


def v_scores(sample: Mapping[int, PairFeatures], params: CoordinatorParams) -> dict[int, float]:
    """V_ij = w1 Pro_ij + w2 Rev_norm (tie-break among rule candidates)."""
    rev = min_max({pid: f.rev for pid, f in sample.items()})
    return {pid: params.w1 * f.pro + params.w2 * rev[pid] for pid, f in sample.items()}


def u_scores(sample: Mapping[int, PairFeatures], params: CoordinatorParams) -> dict[int, float]:
    """U_ij = w3 F_norm + w4 Cre_ij + w5 Eli_ij (filling short teams)."""
    force = min_max({pid: f.force for pid, f in sample.items()})
    return {
        pid: params.w3 * force[pid] + params.w4 * f.cre + params.w5 * f.eli
        for pid, f in sample.items()
    }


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
