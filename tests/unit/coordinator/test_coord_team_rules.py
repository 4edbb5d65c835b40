"""mine_team_rules (mining remembered by its exact inputs) against mine_rules with
team building's relevance and columns, on random transactions, repeats included."""

from __future__ import annotations

import numpy as np
import pytest

from pursuit_coordinator import mining
from pursuit_coordinator.mining import (
    ITEMS,
    columns_for_teams,
    mine_rules,
    mine_team_rules,
    relevant_to_teams,
)

pytestmark = pytest.mark.unit


def _transactions(rng: np.random.Generator) -> list[frozenset[str]]:
    """One item of each attribute (a..f: two-character items a1, a2, ...) per row."""
    by_letter: dict[str, list[str]] = {}
    for item in ITEMS:
        by_letter.setdefault(item[0], []).append(item)
    kinds = [frozenset(rng.choice(v) for v in by_letter.values()) for _ in range(4)]
    return [kinds[int(k)] for k in rng.integers(0, len(kinds), size=int(rng.integers(1, 40)))]


@pytest.mark.parametrize("scope", ["former", "any"])
def test_remembered_minings_equal_fresh_ones(scope, monkeypatch):
    monkeypatch.setattr(mining, "_TEAM_RULES", {})
    monkeypatch.setattr(mining, "TEAM_RULES_KEPT", 5)  # also exercise the drop
    rng = np.random.default_rng(len(scope))
    inputs = [(_transactions(rng), float(rng.choice([0.05, 0.2])), 0.6) for _ in range(8)]
    for transactions, sup, conf in inputs * 2 + inputs[::-1]:
        got = mine_team_rules(transactions, sup, conf, "apriori", scope)
        want = mine_rules(transactions, sup, conf, "apriori", relevant_to_teams(scope),
                          columns_for_teams(scope))
        assert got == want
        assert [r.support.hex() for r in got] == [r.support.hex() for r in want]
        assert [r.confidence.hex() for r in got] == [r.confidence.hex() for r in want]
        got.clear()  # a caller's list is its own
        assert mine_team_rules(transactions, sup, conf, "apriori", scope) == want


@pytest.mark.parametrize("seed", range(40))
def test_counted_mining_gives_mlxtend_bit_for_bit(seed):
    """The counted apriori against mlxtend's (mine_rules), floats in hex: random
    transactions with few distinct kinds (as at scale) or many, any thresholds."""
    rng = np.random.default_rng(seed)
    kinds = int(rng.integers(1, 12))
    by_letter: dict[str, list[str]] = {}
    for item in ITEMS:
        by_letter.setdefault(item[0], []).append(item)
    pool = [frozenset(rng.choice(v) for v in by_letter.values() if rng.random() < 0.9)
            for _ in range(kinds)]
    transactions = [pool[int(k)] for k in rng.integers(0, kinds, size=int(rng.integers(1, 300)))]
    sup = float(rng.choice([1e-9, 0.01, 0.1, 1 / 3, 0.5, 1.0]))
    conf = float(rng.choice([0.0, 0.3, 0.6, 2 / 3, 1.0]))
    scope = "former" if seed % 2 else "any"
    for relevant, columns in ((None, ITEMS), (relevant_to_teams(scope), columns_for_teams(scope))):
        got = mining.mine_rules_counted(transactions, sup, conf, "apriori", relevant, columns)
        want = mine_rules(transactions, sup, conf, "apriori", relevant, columns)
        assert [_exact(r) for r in got] == [_exact(r) for r in want]


def _exact(rule):
    return (sorted(rule.antecedent), sorted(rule.consequent), rule.support.hex(),
            rule.confidence.hex())


def test_counted_mining_refuses_unknown_items_and_fpgrowth():
    with pytest.raises(ValueError, match="unknown item"):
        mining.mine_rules_counted([frozenset({"z9"})], 0.1, 0.5)
    with pytest.raises(ValueError, match="apriori"):
        mining.mine_rules_counted([frozenset({"a1"})], 0.1, 0.5, "fpgrowth")
