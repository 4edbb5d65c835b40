"""The paper's bins at every edge, the documented clipping, and Rev/Eli helpers."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from pursuit_coordinator import discretise as d

pytestmark = pytest.mark.unit


@pytest.mark.parametrize(
    ("value", "item"),
    [(-1e9, "a2"), (-1e-12, "a2"), (0.0, "a1"), (-0.0, "a1"), (1e-12, "a1"), (1e9, "a1")],
)
def test_force_bins(value, item):
    assert d.bin_force(value) == item


@pytest.mark.parametrize(
    ("value", "item"),
    [
        (0.0, "b3"), (0.0999, "b3"), (0.1, "b3"), (0.4999, "b3"),
        (0.5, "b2"), (0.8999, "b2"),
        (0.9, "b1"), (0.99, "b1"), (1.0, "b1"), (1.5, "b1"),
    ],
)
def test_credibility_bins(value, item):
    assert d.bin_credibility(value) == item


@pytest.mark.parametrize(
    ("value", "item"),
    [
        (-0.1, "c1"), (0.0, "c1"), (0.2999, "c1"),
        (0.3, "c2"), (0.5999, "c2"),
        (0.6, "c3"), (1.0, "c3"), (1.2, "c3"),
    ],
)
def test_probability_bins(value, item):
    assert d.bin_probability(value) == item


@pytest.mark.parametrize(
    ("value", "item"),
    [
        (-500.0, "d1"), (0.0, "d1"),
        (1e-9, "d2"), (200.0, "d2"),
        (200.0001, "d3"), (1000.0, "d3"), (5000.0, "d3"),
    ],
)
def test_revenue_bins(value, item):
    assert d.bin_revenue(value) == item


@pytest.mark.parametrize(
    ("value", "item"),
    [(-0.2, "e2"), (0.0, "e2"), (0.4999, "e2"), (0.5, "e1"), (1.0, "e1"), (1.3, "e1")],
)
def test_eligibility_bins(value, item):
    assert d.bin_eligibility(value) == item


def test_load_bins():
    assert d.bin_load(False) == "f1"
    assert d.bin_load(True) == "f2"


def test_paper_table2_example():
    # The paper: Vi1 > 0, Vi2 = 0.63, Vi3 = 0.35, Vi4 = 500, Vi5 = 0.61, spare.
    assert d.transaction(1.0, 0.63, 0.35, 500, 0.61, False) == {"a1", "b2", "c2", "d3", "e1", "f1"}


@pytest.mark.parametrize("name", ["force", "cre", "pro", "rev", "eli"])
def test_nan_has_no_bin(name):
    values = {"force": 1.0, "cre": 0.7, "pro": 0.5, "rev": 10.0, "eli": 0.5, "busy": False}
    values[name] = math.nan
    with pytest.raises(ValueError, match="NaN"):
        d.transaction(**values)


finite = st.floats(allow_nan=False, allow_infinity=True, width=64)


@given(finite, finite, finite, finite, finite, st.booleans())
def test_one_item_per_attribute(force, cre, pro, rev, eli, busy):
    items = d.transaction(force, cre, pro, rev, eli, busy)
    assert len(items) == 6
    assert {d.ATTRIBUTE_OF[i] for i in items} == {"k1", "k2", "k3", "k4", "k5", "k6"}


@given(st.floats(-2000, 2000), st.floats(-2000, 2000))
def test_bins_are_monotone(x, y):
    low, high = sorted((x, y))
    for fn, order in [
        (d.bin_credibility, ["b3", "b2", "b1"]),
        (d.bin_probability, ["c1", "c2", "c3"]),
        (d.bin_revenue, ["d1", "d2", "d3"]),
        (d.bin_eligibility, ["e2", "e1"]),
        (d.bin_force, ["a2", "a1"]),
    ]:
        assert order.index(fn(low)) <= order.index(fn(high))


def test_reward_and_revenue():
    assert d.reward_share(4) == pytest.approx(20 * 16)
    assert d.reward_share(1, kappa=3.0) == pytest.approx(3.0)
    assert d.revenue(2, cost=30.0) == pytest.approx(80 - 30)


@pytest.mark.parametrize(
    ("cab", "busy", "expected"),
    [(1.0, False, 1.0), (1.0, True, 0.6), (0.0, True, 0.0), (0.5, False, 0.6), (0.0, False, 0.2)],
)
def test_eligibility_formula(cab, busy, expected):
    assert d.eligibility(cab, busy) == pytest.approx(expected)


EDGES = [-1e9, -1e-12, -0.0, 0.0, 0.0999, 0.1, 0.2999, 0.3, 0.4999, 0.5, 0.5999, 0.6,
         0.8999, 0.9, 0.99, 1.0, 1.5, 199.999, 200.0, 200.001, 1000.0, 1e9, math.inf, -math.inf]


@given(st.lists(st.tuples(*(st.one_of(finite, st.sampled_from(EDGES)) for _ in range(5)),
                          st.booleans()), max_size=40))
def test_the_columns_bin_as_one_transaction_at_a_time(rows):
    """``transactions`` over columns gives each row's ``transaction`` (edges included)."""
    columns = list(zip(*rows, strict=True)) if rows else [[]] * 6
    assert d.transactions(*columns) == [d.transaction(*row) for row in rows]


@pytest.mark.parametrize("name, column", [("force", 0), ("credibility", 1), ("probability", 2),
                                          ("revenue", 3), ("eligibility", 4)])
def test_the_columns_refuse_nan_naming_the_attribute(name, column):
    columns = [[1.0, 0.7], [0.7, 0.7], [0.5, 0.5], [10.0, 10.0], [0.5, 0.5], [False, True]]
    columns[column][1] = math.nan
    with pytest.raises(ValueError, match=f"{name} is NaN"):
        d.transactions(*columns)
