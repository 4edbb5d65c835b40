"""Association-rule mining over D_Ej with mlxtend, and the paper's rule classes.

minsupport = R_Ej / |D_Ej| (the smallest team that can capture E_j must be a big
itemset) and minconfidence = max(0.5, C). The paper writes max(0.5, max C_ij); the
spec makes C a parameter (default 0.5), which we follow.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pandas as pd

from .discretise import ITEMS, item_sort_key

# mlxtend's fpcommon runs warnings.simplefilter("always", DeprecationWarning) on import,
# which overrides the process's own filters (env.sh's PYTHONWARNINGS): the coordinator's
# log then filled with other libraries' deprecation notes. The import is fenced so that
# the filters are what they were before it.
with warnings.catch_warnings():
    from mlxtend.frequent_patterns import apriori, association_rules, fpgrowth

# Thresholds are compared with a hair of slack so that support = count / n equals
# R / n even where an implementation sums floats in another order.
_SLACK = 1e-9

FORMER_ITEMS = frozenset(i for i in ITEMS if i[0] in "abe")  # k1, k2, k5
BACK_ITEMS = frozenset(i for i in ITEMS if i[0] in "cd")  # k3, k4
GOOD_CONSEQUENT = frozenset({"c2", "c3", "d2", "d3"})
BAD_CONSEQUENT = frozenset({"c1", "d1"})
_MINERS = {"apriori": apriori, "fpgrowth": fpgrowth}


@dataclass(frozen=True)
class Rule:
    """antecedent => consequent with its support and confidence (fractions)."""

    antecedent: frozenset[str]
    consequent: frozenset[str]
    support: float
    confidence: float

    @cached_property
    def text(self) -> str:
        """The paper's notation, e.g. "a1^b2^e1 => c3^d2" (items in a1..f2 order)."""
        return f"{_join(self.antecedent)} => {_join(self.consequent)}"

    def matches(self, transaction: frozenset[str]) -> bool:
        """True when the transaction holds the whole antecedent."""
        return self.antecedent <= transaction


def _join(items: Iterable[str]) -> str:
    return "^".join(sorted(items, key=item_sort_key))


def thresholds(
    evader_type: int, n_transactions: int, c: float = 0.5, floor: float = 0.5
) -> tuple[float, float]:
    """(minsupport, minconfidence) = (R / |D|, max(floor, C)); needs |D| >= R >= 1."""
    if evader_type < 1 or n_transactions < evader_type:
        raise ValueError(
            f"need 1 <= R <= |D|, got R={evader_type}, |D|={n_transactions}"
        )
    return evader_type / n_transactions, max(floor, c)


def one_hot(transactions: Sequence[frozenset[str]],
            columns: Sequence[str] = ITEMS) -> pd.DataFrame:
    """Boolean DataFrame, one row per transaction, one column per item (a1..f2, or the
    given subset: an itemset's support does not depend on the columns left out)."""
    distinct: dict[frozenset[str], int] = {}
    rows = [distinct.setdefault(t, len(distinct)) for t in transactions]
    unknown = set().union(*distinct) - set(ITEMS)
    if unknown:
        raise ValueError(f"unknown item(s) {sorted(unknown)}; items are {', '.join(ITEMS)}")
    # Hundreds of transactions (at 512 robots) but few distinct ones, one item per attribute:
    # each distinct row is built once and repeated by numpy.
    table = np.array([[item in t for item in columns] for t in distinct], dtype=bool)
    data = table[rows] if rows else np.zeros((0, len(columns)), dtype=bool)
    return pd.DataFrame(data, columns=list(columns))


def mine_rules(
    transactions: Sequence[frozenset[str]],
    min_support: float,
    min_confidence: float,
    algorithm: str = "apriori",
    relevant: Callable[[frozenset, frozenset], bool] | None = None,
    columns: Sequence[str] = ITEMS,
) -> list[Rule]:
    """All rules with support >= min_support and confidence >= min_confidence.

    ``relevant(antecedent, consequent)``, when given, keeps only the rules it accepts
    (team building reads only interesting and uninteresting rules; mlxtend returns
    thousands of others, and building and sorting them was most of a round's time).
    Sorted by confidence desc, support desc, then text, so that equal inputs give
    equal outputs whatever order mlxtend returns.
    """
    itemsets = frequent_itemsets(transactions, min_support, algorithm, columns)
    if itemsets is None:
        return []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", (DeprecationWarning, RuntimeWarning))
        found = association_rules(
            itemsets,
            num_itemsets=len(transactions),
            metric="confidence",
            min_threshold=max(0.0, min_confidence - _SLACK),
            return_metrics=["support", "confidence"],
        )
    rules = [
        Rule(a, c, float(s), float(conf))
        for a, c, s, conf in zip(
            found["antecedents"], found["consequents"], found["support"], found["confidence"],
            strict=True,
        )
        if relevant is None or relevant(a, c)
    ]
    return sort_rules(rules)


def frequent_itemsets(transactions: Sequence[frozenset[str]], min_support: float,
                      algorithm: str = "apriori",
                      columns: Sequence[str] = ITEMS) -> pd.DataFrame | None:
    """mlxtend's frequent itemsets (support >= min_support), or None when no itemset
    of two items or more is frequent (then no rule can exist)."""
    if algorithm not in _MINERS:
        raise ValueError(f"unknown mining algorithm {algorithm!r}; use apriori or fpgrowth")
    if not transactions:
        return None
    frame = one_hot(transactions, columns)
    min_support = min(1.0, max(min_support - _SLACK, _SLACK))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", (DeprecationWarning, RuntimeWarning))
        itemsets = _MINERS[algorithm](frame, min_support=min_support, use_colnames=True)
    if itemsets.empty or int(itemsets["itemsets"].map(len).max()) < 2:
        return None
    return itemsets


def former_to_back_rules(itemsets: pd.DataFrame, n_transactions: int, min_confidence: float,
                         relevant: Callable[[frozenset, frozenset], bool]) -> list[Rule]:
    """The rules of the paper's shape, antecedent k1/k2/k5 items => consequent k3/k4 items,
    from mlxtend's frequent itemsets over ``columns_for_teams("former")``.

    Every rule team building reads under scope "former" has that shape, and an itemset
    of those columns splits into it one way only (its former items => its back items).
    mlxtend's association_rules tries every split of every itemset (2^k - 2 of them):
    over the 201 minings of a 512-robot episode's first 25 ticks it returned 54,392 rules
    above minconfidence, of which team building kept 6,057. This takes the one split.
    Confidence is computed as association_rules computes it, sAC * n / (sA * n), so the
    figures are the same to the last bit (tests hold the two equal)."""
    support = dict(zip(itemsets["itemsets"], itemsets["support"], strict=True))
    beyond = set().union(*support) - FORMER_ITEMS - BACK_ITEMS
    if beyond:  # the one split would drop these items and misstate the rule
        raise ValueError(f"itemsets hold items outside k1..k5: {sorted(beyond)}; "
                         "mine over columns_for_teams('former')")
    n = float(n_transactions)
    threshold = max(0.0, min_confidence - _SLACK)
    rules = []
    for itemset, s_ac in support.items():
        antecedent, consequent = itemset & FORMER_ITEMS, itemset & BACK_ITEMS
        if not antecedent or not consequent or not relevant(antecedent, consequent):
            continue
        confidence = (s_ac * n) / (support[antecedent] * n)
        if confidence >= threshold:
            rules.append(Rule(antecedent, consequent, float(s_ac), float(confidence)))
    return sort_rules(rules)


_TEAM_RULES: dict[tuple, tuple[Rule, ...]] = {}
TEAM_RULES_KEPT = 512  # remembered minings (dropped all at once past this)


def mine_team_rules(transactions: Sequence[frozenset[str]], min_support: float,
                    min_confidence: float, algorithm: str, scope: str) -> list[Rule]:
    """``mine_rules`` with the relevance and columns of team building (``scope``),
    remembered by its exact inputs: an evader waiting for a team often has the same
    transactions as a tick before (a quarter of the minings at 512 robots), and the
    rules are a pure function of them, so a repeat is a look-up instead of mlxtend."""
    key = (tuple(transactions), min_support, min_confidence, algorithm, scope)
    rules = _TEAM_RULES.get(key)
    if rules is None:
        if len(_TEAM_RULES) >= TEAM_RULES_KEPT:
            _TEAM_RULES.clear()
        rules = _TEAM_RULES[key] = tuple(_mine_for_teams(
            transactions, min_support, min_confidence, algorithm, scope))
    return list(rules)


def _mine_for_teams(transactions: Sequence[frozenset[str]], min_support: float,
                    min_confidence: float, algorithm: str, scope: str) -> list[Rule]:
    """Scope "former" derives only the rules of the paper's shape from the itemsets;
    scope "any" reads rules of every shape, so it takes association_rules' all."""
    relevant = relevant_to_teams(scope)
    if scope == "any":
        return mine_rules(transactions, min_support, min_confidence, algorithm, relevant,
                          columns_for_teams(scope))
    itemsets = frequent_itemsets(transactions, min_support, algorithm, columns_for_teams(scope))
    if itemsets is None:
        return []
    return former_to_back_rules(itemsets, len(transactions), min_confidence, relevant)


def forget_team_rules() -> None:
    """Drop the remembered minings (a benchmark that times the mining itself, round
    after round on the same transactions, would otherwise time look-ups)."""
    _TEAM_RULES.clear()


def _order(rule: Rule) -> tuple:
    """Confidence desc, support desc, then the text's order: items are two characters,
    so comparing sorted item tuples orders exactly as comparing "a1^b2 => c3" strings,
    without building them."""
    return (-round(rule.confidence, 12), -round(rule.support, 12),
            tuple(sorted(rule.antecedent, key=item_sort_key)),
            tuple(sorted(rule.consequent, key=item_sort_key)))


def sort_rules(rules: Iterable[Rule]) -> list[Rule]:
    """Deterministic order: confidence desc, support desc, text asc."""
    return sorted(rules, key=_order)


def columns_for_teams(scope: str = "former") -> tuple[str, ...]:
    """The items a relevant rule can hold: with scope "former" the k6 load items f1, f2
    never appear in one (the paper's "reference attribute"), so mining leaves them out,
    which halves the itemsets without changing any relevant rule."""
    if scope == "any":
        return tuple(ITEMS)
    return tuple(i for i in ITEMS if i in FORMER_ITEMS or i in BACK_ITEMS)


def relevant_to_teams(scope: str = "former") -> Callable[[frozenset, frozenset], bool]:
    """The rules team building reads: interesting or uninteresting ones (``scope``)."""
    def relevant(antecedent: frozenset, consequent: frozenset) -> bool:
        if antecedent <= FORMER_ITEMS and consequent <= GOOD_CONSEQUENT:
            return True
        if not consequent & BAD_CONSEQUENT:
            return False
        return scope == "any" or (antecedent <= FORMER_ITEMS and consequent <= BACK_ITEMS)
    return relevant


def is_interesting(rule: Rule) -> bool:
    """Antecedent only k1, k2, k5 items (a*, b*, e*), consequent only c2, c3, d2, d3."""
    return rule.antecedent <= FORMER_ITEMS and rule.consequent <= GOOD_CONSEQUENT


def is_uninteresting(rule: Rule, scope: str = "former") -> bool:
    """Consequent holds c1 or d1.

    scope "former" (default) also asks for the paper's rule shape: antecedent only
    k1, k2, k5 items, consequent only k3, k4 items. scope "any": the consequent
    alone decides (the spec's sentence read literally).
    """
    if not rule.consequent & BAD_CONSEQUENT:
        return False
    if scope == "any":
        return True
    return rule.antecedent <= FORMER_ITEMS and rule.consequent <= BACK_ITEMS


def classify(rules: Iterable[Rule], scope: str = "former") -> tuple[list[Rule], list[Rule]]:
    """Split into (interesting, uninteresting), each keeping the input order."""
    rules = list(rules)
    return (
        [r for r in rules if is_interesting(r)],
        [r for r in rules if is_uninteresting(r, scope)],
    )
