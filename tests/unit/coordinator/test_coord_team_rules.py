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


@pytest.mark.parametrize("algorithm", ["apriori", "fpgrowth"])
def test_paper_shaped_rules_equal_association_rules_to_the_last_bit(algorithm, monkeypatch):
    """Scope "former" takes each itemset's one former => back split instead of mlxtend's
    association_rules; the rules and their floats must be the same."""
    monkeypatch.setattr(mining, "_TEAM_RULES", {})
    rng = np.random.default_rng(7)
    compared = 0
    for _ in range(60):
        transactions = _transactions(rng)
        sup = float(rng.choice([1 / len(transactions), 0.05, 0.2, 0.5]))
        conf = float(rng.choice([0.3, 0.5, 2 / 3, 0.9]))
        got = mine_team_rules(transactions, sup, conf, algorithm, "former")
        want = mine_rules(transactions, sup, conf, algorithm, relevant_to_teams("former"),
                          columns_for_teams("former"))
        assert [(r, r.support.hex(), r.confidence.hex()) for r in got] == \
            [(r, r.support.hex(), r.confidence.hex()) for r in want]
        compared += len(want)
    assert compared > 100  # the inputs do make rules


@pytest.mark.parametrize("algorithm", ["apriori", "fpgrowth"])
def test_a_rule_exactly_at_min_confidence_is_kept_by_both_miners(algorithm, monkeypatch):
    """15 of 20 is 0.75, but mlxtend's arithmetic, (15/22 * 22) / (20/22 * 22), gives
    0.7499999999999999: at minconfidence 0.75 both routes keep the rule (the slack),
    and both drop it a hair above."""
    monkeypatch.setattr(mining, "_TEAM_RULES", {})
    hit = frozenset({"a1", "b1", "c2", "d2", "e1", "f1"})
    miss = frozenset({"a1", "b1", "c1", "d1", "e1", "f1"})
    other = frozenset({"a2", "b2", "c1", "d1", "e2", "f2"})
    transactions = [hit] * 15 + [miss] * 5 + [other] * 2
    rule = (frozenset({"a1", "b1", "e1"}), frozenset({"c2", "d2"}))
    for conf, kept in ((0.75, True), (0.75 + 1e-6, False)):
        got = mine_team_rules(transactions, 0.5, conf, algorithm, "former")
        want = mine_rules(transactions, 0.5, conf, algorithm, relevant_to_teams("former"),
                          columns_for_teams("former"))
        assert got == want
        found = {(r.antecedent, r.consequent): r.confidence for r in got}
        assert (rule in found) is kept
        if kept:
            assert found[rule] < 0.75  # the case the slack is for


def test_former_to_back_rules_refuses_itemsets_beyond_the_paper_columns():
    """Its one split ignores any other item, which would misstate the support."""
    itemsets = mining.frequent_itemsets([frozenset({"a1", "c2", "f1"})] * 2, 0.5, "apriori")
    with pytest.raises(ValueError, match="f1"):
        mining.former_to_back_rules(itemsets, 2, 0.5, relevant_to_teams("former"))
