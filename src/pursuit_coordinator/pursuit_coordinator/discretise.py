"""The paper's bins for k1..k6, turning one predator's attributes into a transaction.

Bins are the paper's ("Dispersing the value of quantitative attribute"). The paper's
bins leave values outside them unnamed; we clip into the nearest bin:

* k2 Cre: values >= 1 go to b1, values < 0.1 go to b3 (history clips Cre to
  [0.1, 0.99] anyway).
* k3 Pro: c3 is closed at 1 ([0.6, 1]); values > 1 go to c3, values < 0 to c1.
* k4 Rev: values > 1000 go to d3 (the paper's d3 is (200, 1000]).
* k5 Eli: values > 1 go to e1, values < 0 to e2.
* NaN is rejected (ValueError): it has no bin and would hide a bug upstream.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

ITEMS = (
    "a1", "a2", "b1", "b2", "b3", "c1", "c2", "c3",
    "d1", "d2", "d3", "e1", "e2", "f1", "f2",
)
ITEM_RANK = {item: rank for rank, item in enumerate(ITEMS)}
# Attribute of each item: k1 -> a*, k2 -> b*, k3 -> c*, k4 -> d*, k5 -> e*, k6 -> f*.
ATTRIBUTE_OF = {item: "k" + str("abcdef".index(item[0]) + 1) for item in ITEMS}


# The bins' edges, shared by the one-value bins and ``transactions`` (the columns).
FORCE_EDGE = 0.0  # a1 from here up
CRE_EDGES = (0.9, 0.5)  # b1 from the first up, b2 from the second
PRO_EDGES = (0.3, 0.6)  # c1 below the first, c2 below the second
REV_EDGES = (0.0, 200.0)  # d1 up to the first, d2 up to the second
ELI_EDGE = 0.5  # e1 from here up


def _check(name: str, value: float) -> float:
    value = float(value)
    if math.isnan(value):
        raise ValueError(f"{name} is NaN; it has no bin")
    return value


def bin_force(force: float) -> str:
    """k1: a1 when F_ij >= 0 (pulled towards the evader), a2 when < 0."""
    return "a1" if _check("force", force) >= FORCE_EDGE else "a2"


def bin_credibility(cre: float) -> str:
    """k2: b1 [0.9, 1), b2 [0.5, 0.9), b3 [0.1, 0.5); clipped outside."""
    cre = _check("credibility", cre)
    if cre >= CRE_EDGES[0]:
        return "b1"
    if cre >= CRE_EDGES[1]:
        return "b2"
    return "b3"


def bin_probability(pro: float) -> str:
    """k3: c1 [0, 0.3), c2 [0.3, 0.6), c3 [0.6, 1]; clipped outside."""
    pro = _check("probability", pro)
    if pro < PRO_EDGES[0]:
        return "c1"
    if pro < PRO_EDGES[1]:
        return "c2"
    return "c3"


def bin_revenue(rev: float) -> str:
    """k4: d1 <= 0, d2 (0, 200], d3 (200, 1000]; above 1000 also d3."""
    rev = _check("revenue", rev)
    if rev <= REV_EDGES[0]:
        return "d1"
    if rev <= REV_EDGES[1]:
        return "d2"
    return "d3"


def bin_eligibility(eli: float) -> str:
    """k5: e1 [0.5, 1], e2 [0, 0.5); clipped outside."""
    return "e1" if _check("eligibility", eli) >= ELI_EDGE else "e2"


def bin_load(busy: bool) -> str:
    """k6: f1 spare, f2 busy."""
    return "f2" if busy else "f1"


def transaction(
    force: float, cre: float, pro: float, rev: float, eli: float, busy: bool
) -> frozenset[str]:
    """One transaction of D_Ej: exactly one item per attribute k1..k6."""
    return frozenset(
        (
            bin_force(force),
            bin_credibility(cre),
            bin_probability(pro),
            bin_revenue(rev),
            bin_eligibility(eli),
            bin_load(busy),
        )
    )


# Every transaction by its bins' code (``transactions``): a* x b* x c* x d* x e* x f*.
_BINS = (("a1", "a2"), ("b1", "b2", "b3"), ("c1", "c2", "c3"), ("d1", "d2", "d3"),
         ("e1", "e2"), ("f1", "f2"))
_BY_CODE = tuple(frozenset(items) for items in itertools.product(*_BINS))


def transactions(force, cre, pro, rev, eli, busy) -> list[frozenset[str]]:
    """``transaction`` of every element of equal-length arrays: the same bins, by the
    same comparisons, and NaN rejected the same way (the first column holding one is
    named). Hundreds of predators of one D_Ej share a handful of transactions, so
    each is one shared frozenset (``_BY_CODE``), not one built per predator."""
    columns = [np.asarray(v, dtype=np.float64) for v in (force, cre, pro, rev, eli)]
    for name, values in zip(("force", "credibility", "probability", "revenue",
                             "eligibility"), columns, strict=True):
        if np.isnan(values).any():
            raise ValueError(f"{name} is NaN; it has no bin")
    force, cre, pro, rev, eli = columns
    bins = (np.where(force >= FORCE_EDGE, 0, 1),
            np.where(cre >= CRE_EDGES[0], 0, np.where(cre >= CRE_EDGES[1], 1, 2)),
            np.where(pro < PRO_EDGES[0], 0, np.where(pro < PRO_EDGES[1], 1, 2)),
            np.where(rev <= REV_EDGES[0], 0, np.where(rev <= REV_EDGES[1], 1, 2)),
            np.where(eli >= ELI_EDGE, 0, 1),
            np.asarray(busy, dtype=bool).astype(np.int64))
    code = np.zeros(force.shape, dtype=np.int64)
    for index, width in zip(bins, map(len, _BINS), strict=True):
        code = code * width + index  # the order of itertools.product
    return [_BY_CODE[k] for k in code.tolist()]


def reward_share(evader_type: int, kappa: float = 20.0) -> float:
    """Rew_ij = kappa * R^3 / R: a member's share of S_E = R^3, scaled by kappa."""
    return kappa * evader_type**3 / evader_type


def revenue(evader_type: int, cost: float, kappa: float = 20.0) -> float:
    """k4, Rev_ij = Rew_ij - Cos_ij (our reading; the paper's formula was lost)."""
    return reward_share(evader_type, kappa) - cost


def eligibility(cab: float, busy: bool, alpha: float = 0.8, beta: float = 0.2) -> float:
    """k5, Eli_ij = alpha Cab_ij + beta, beta > 0 when spare, < 0 when busy; in [0, 1].

    For predators building their broadcast; alpha = 0.8, beta = 0.2 are our reading.
    """
    value = alpha * float(cab) + (-beta if busy else beta)
    return min(1.0, max(0.0, value))


def item_sort_key(item: str) -> int:
    """Order items a1..f2 as the paper lists them (for stable rule text)."""
    return ITEM_RANK[item]
