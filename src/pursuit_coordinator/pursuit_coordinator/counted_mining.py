"""Apriori's rules from counts of the distinct transactions, the same floats as mlxtend.

A mining at 512 robots has some 230 transactions but only about 3 distinct ones (at
most 108 exist), and mlxtend builds a one-hot DataFrame and numpy candidates for each.
Here every itemset contained in a distinct transaction is counted once, weighted by
how often that transaction occurs, and the rules follow by the same arithmetic as
mlxtend 0.25 (read from its source):

* apriori's support of an itemset is ``count / n`` (``np.sum`` of booleans, an exact
  integer, divided by the row count: one correctly rounded division, as Python's
  ``count / n``), kept when ``support >= min_support``; its join and prune steps are
  complete, so its frequent itemsets are every itemset with that support, and all of
  them lie inside some transaction (an itemset in none has count 0);
* association_rules, for a frequent itemset I and each non-empty proper subset A,
  scores ``sAC * (n - disAC) / (sA * (n - disA) - dis_int)`` with the dis* counts 0
  (no null values): ``(sAC * n) / (sA * n)`` in doubles, kept when ``>= min_threshold``,
  and reports ``sAC`` as the support. A is frequent whenever I is (its count is no
  smaller), so its support is known.

The rules are then sorted by ``mining.sort_rules`` (a total order on distinct rules),
so the enumeration order does not matter. ``tests/unit/coordinator`` checks the
result against ``mining.mine_rules`` (mlxtend) with the floats in hex.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Sequence
from itertools import combinations

from .discretise import ITEMS


def frequent_itemsets(transactions: Sequence[frozenset[str]], min_support: float,
                      columns: Sequence[str] = ITEMS) -> dict[frozenset[str], float]:
    """itemset -> support for every itemset (of the ``columns`` items) with support at
    least ``min_support``, as mlxtend's apriori gives them."""
    unknown = set().union(*transactions) - set(ITEMS) if transactions else set()
    if unknown:
        raise ValueError(f"unknown item(s) {sorted(unknown)}; items are {', '.join(ITEMS)}")
    kept = frozenset(columns)
    n = len(transactions)
    counts: Counter[frozenset[str]] = Counter()
    for transaction, weight in Counter(t & kept for t in transactions).items():
        items = sorted(transaction)
        for size in range(1, len(items) + 1):
            for subset in combinations(items, size):
                counts[frozenset(subset)] += weight
    supports = {itemset: count / n for itemset, count in counts.items()}
    return {itemset: s for itemset, s in supports.items() if s >= min_support}


def rules_of(supports: dict[frozenset[str], float], n: int, min_threshold: float,
             relevant: Callable[[frozenset, frozenset], bool] | None = None
             ) -> list[tuple[frozenset[str], frozenset[str], float, float]]:
    """(antecedent, consequent, support, confidence) of association_rules' confidence
    metric over ``supports`` (``n`` transactions), unsorted."""
    out = []
    for itemset, s_ac in supports.items():
        items = sorted(itemset)
        for size in range(len(items) - 1, 0, -1):
            for subset in combinations(items, size):
                antecedent = frozenset(subset)
                confidence = (s_ac * n) / (supports[antecedent] * n)
                if confidence < min_threshold:
                    continue
                consequent = itemset - antecedent
                if relevant is None or relevant(antecedent, consequent):
                    out.append((antecedent, consequent, s_ac, confidence))
    return out
