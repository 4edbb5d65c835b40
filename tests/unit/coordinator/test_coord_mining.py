"""mlxtend mining over D_Ej: thresholds, the paper's rule A, classes, determinism."""

import pytest
from coord_helpers import paper_example_a
from hypothesis import given, settings
from hypothesis import strategies as st

from pursuit_coordinator.mining import (
    Rule,
    classify,
    is_interesting,
    is_uninteresting,
    mine_rules,
    one_hot,
    sort_rules,
    thresholds,
)

pytestmark = pytest.mark.unit


def _transactions(specs):
    return [frozenset(specs[p].split()) for p in sorted(specs)]


def _rule(text, support=0.5, confidence=0.5):
    left, right = text.split(" => ")
    return Rule(frozenset(left.split("^")), frozenset(right.split("^")), support, confidence)


def test_thresholds_follow_type_and_c():
    assert thresholds(4, 12) == (pytest.approx(4 / 12), 0.5)
    assert thresholds(1, 10, c=0.8) == (pytest.approx(0.1), 0.8)
    assert thresholds(2, 10, c=0.2) == (pytest.approx(0.2), 0.5)
    with pytest.raises(ValueError):
        thresholds(5, 4)


@pytest.mark.parametrize("algorithm", ["apriori", "fpgrowth"])
def test_paper_rule_a_support_and_confidence(algorithm):
    rules = mine_rules(_transactions(paper_example_a()), 4 / 12, 0.5, algorithm)
    by_text = {r.text: r for r in rules}
    rule_a = by_text["a1^b2^e1 => c3^d2"]
    assert rule_a.support == pytest.approx(4 / 12)  # the paper: about 35%
    assert rule_a.confidence == pytest.approx(4 / 6)  # the paper: about 72%
    assert is_interesting(rule_a)


def test_support_threshold_is_inclusive_and_binding():
    transactions = _transactions(paper_example_a())
    assert any(r.text == "a1^b2^e1 => c3^d2" for r in mine_rules(transactions, 4 / 12, 0.5))
    assert not any(r.text == "a1^b2^e1 => c3^d2" for r in mine_rules(transactions, 5 / 12, 0.5))


def test_confidence_threshold_is_binding():
    transactions = _transactions(paper_example_a())
    assert all(r.confidence >= 0.7 for r in mine_rules(transactions, 4 / 12, 0.7))
    assert not any(r.text == "a1^b2^e1 => c3^d2" for r in mine_rules(transactions, 4 / 12, 0.7))


def test_rule_text_uses_paper_order():
    rule = Rule(frozenset({"e1", "a1", "b2"}), frozenset({"d2", "c3"}), 0.35, 0.72)
    assert rule.text == "a1^b2^e1 => c3^d2"
    assert rule.matches(frozenset({"a1", "b2", "c1", "d1", "e1", "f2"}))
    assert not rule.matches(frozenset({"a1", "b3", "e1"}))


@pytest.mark.parametrize(
    ("text", "interesting", "uninteresting_former", "uninteresting_any"),
    [
        ("a1^b2^e1 => c3^d2", True, False, False),
        ("a2^b2^e1 => c1^d2", False, True, True),  # the paper's B
        ("a1^b2^e2 => c2^d2", True, False, False),  # the paper's C
        ("a1 => d1", False, True, True),
        ("f1 => c1", False, False, True),  # antecedent off the paper's shape
        ("a1^f1 => c3", False, False, False),
        ("a1 => b2^c3", False, False, False),
        ("a2 => b3^c1", False, False, True),
        ("c3 => d2", False, False, False),
    ],
)
def test_rule_classes(text, interesting, uninteresting_former, uninteresting_any):
    rule = _rule(text)
    assert is_interesting(rule) is interesting
    assert is_uninteresting(rule, "former") is uninteresting_former
    assert is_uninteresting(rule, "any") is uninteresting_any


def test_classify_keeps_order():
    rules = [_rule("a1 => c3", 0.4, 0.9), _rule("a2 => c1", 0.4, 0.8), _rule("b2 => d2", 0.3, 0.7)]
    interesting, uninteresting = classify(rules)
    assert [r.text for r in interesting] == ["a1 => c3", "b2 => d2"]
    assert [r.text for r in uninteresting] == ["a2 => c1"]


def test_sort_order_confidence_support_text():
    rules = [
        _rule("b2 => d2", 0.5, 0.8),
        _rule("a1 => c3", 0.5, 0.8),
        _rule("a1 => d3", 0.6, 0.8),
        _rule("e1 => c2", 0.1, 0.9),
    ]
    assert [r.text for r in sort_rules(rules)] == ["e1 => c2", "a1 => d3", "a1 => c3", "b2 => d2"]


def test_empty_and_degenerate_inputs():
    assert mine_rules([], 0.5, 0.5) == []
    single = [frozenset({"a1", "b2", "c3", "d2", "e1", "f1"})]
    assert mine_rules([frozenset({"a1"}), frozenset({"a2"})], 1.0, 0.5) == []
    assert len(mine_rules(single, 1.0, 0.5)) > 0
    with pytest.raises(ValueError, match="unknown item"):
        one_hot([frozenset({"z9"})])
    with pytest.raises(ValueError, match="apriori or fpgrowth"):
        mine_rules(single, 1.0, 0.5, algorithm="eclat")


ITEM_CHOICES = [("a1", "a2"), ("b1", "b2", "b3"), ("c1", "c2", "c3"), ("d1", "d2", "d3"),
                ("e1", "e2"), ("f1", "f2")]
transaction = st.tuples(*(st.sampled_from(c) for c in ITEM_CHOICES)).map(frozenset)


@settings(max_examples=25, deadline=None)
@given(st.lists(transaction, min_size=1, max_size=14), st.integers(1, 4))
def test_apriori_and_fpgrowth_agree_and_are_deterministic(transactions, r):
    r = min(r, len(transactions))
    support = r / len(transactions)
    a = mine_rules(transactions, support, 0.5, "apriori")
    f = mine_rules(transactions, support, 0.5, "fpgrowth")
    assert [x.text for x in a] == [x.text for x in f]
    assert all(x.support == pytest.approx(y.support) for x, y in zip(a, f, strict=True))
    assert mine_rules(list(reversed(transactions)), support, 0.5) == a
    for rule in a:
        held = sum(rule.antecedent | rule.consequent <= t for t in transactions)
        assert rule.support == pytest.approx(held / len(transactions))
        assert held >= r
        assert rule.confidence >= 0.5 - 1e-9


@settings(max_examples=25, deadline=None)
@given(st.lists(transaction, max_size=30))
def test_one_hot_is_the_row_by_row_frame(transactions):
    import pandas as pd
    from pandas.testing import assert_frame_equal

    from pursuit_coordinator.discretise import ITEMS

    for columns in (ITEMS, ("a1", "c2", "f2")):
        expected = pd.DataFrame([[i in t for i in columns] for t in transactions],
                                columns=list(columns), dtype=bool)
        assert_frame_equal(one_hot(transactions, columns), expected)


def test_importing_the_miner_leaves_the_warning_filters_alone():
    # mlxtend's import sets "always" for DeprecationWarning, which would override a
    # process's own filters; a fresh interpreter shows what the import alone does.
    import subprocess
    import sys

    code = ("import warnings; import pursuit_coordinator.mining; "
            "print(any(f[0] == 'always' and f[2] is DeprecationWarning "
            "for f in warnings.filters))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=120).stdout
    assert out.strip() == "False"
