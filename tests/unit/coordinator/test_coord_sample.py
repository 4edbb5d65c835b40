"""D_Ej as columns (``sample.SampleSet``): the features, transactions and scores of the
one-predator forms, the same floats."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from pursuit_coordinator.attributes import PairFeatures
from pursuit_coordinator.discretise import transaction
from pursuit_coordinator.params import CoordinatorParams
from pursuit_coordinator.sample import SampleSet, as_sample_set
from pursuit_coordinator.scoring import u_scores, v_scores

pytestmark = pytest.mark.unit

value = st.floats(-500, 500, allow_nan=False, width=64)


def _features(rows) -> dict[int, PairFeatures]:
    return {pid: PairFeatures(pid, 3, f, c, p, r, e, b, n)
            for pid, (f, c, p, r, e, b, n) in zip(range(0, 3 * len(rows), 3), rows,
                                                   strict=True)}


def _min_max(values: dict[int, float]) -> dict[int, float]:
    """The one-value-at-a-time reading (the reference)."""
    low, high = min(values.values()), max(values.values())
    span = high - low
    return {k: (v - low) / span if span > 0 else 0.0 for k, v in values.items()}


rows = st.lists(st.tuples(value, value, value, value, value, st.booleans(),
                          st.integers(0, 300)), min_size=1, max_size=30)


@given(rows)
def test_a_sample_set_reads_back_its_features_and_their_transactions(data):
    features = _features(data)
    sample = SampleSet.of(3, reversed(list(features.values())))
    assert list(sample) == sorted(features) and len(sample) == len(features)
    assert dict(sample.items()) == features
    assert sample.transactions == {pid: transaction(f.force, f.cre, f.pro, f.rev, f.eli,
                                                    f.busy) for pid, f in features.items()}
    assert all(sample.busy_of(pid) == f.busy for pid, f in features.items())
    assert as_sample_set(sample) is sample and 1 not in sample


@given(rows, st.floats(0, 2), st.floats(0, 2))
def test_the_scores_are_the_one_predator_formulas_to_the_last_bit(data, w1, w3):
    params = CoordinatorParams(w1=w1, w3=w3)
    features = _features(data)
    sample = SampleSet.of(3, features.values())
    rev, force = (_min_max({k: getattr(f, name) for k, f in features.items()})
                  for name in ("rev", "force"))
    assert v_scores(sample, params) == {
        k: params.w1 * f.pro + params.w2 * rev[k] for k, f in features.items()}
    assert u_scores(sample, params) == {
        k: params.w3 * force[k] + params.w4 * f.cre + params.w5 * f.eli
        for k, f in features.items()}
    assert v_scores(features, params) == v_scores(sample, params)  # a plain mapping too


def test_huge_values_overflow_quietly_as_python_floats_do(recwarn):
    """Finite forces near the float limit pass the message checks; their min-max
    overflows to inf and NaN as Python's arithmetic does, with no numpy warning."""
    params = CoordinatorParams()
    features = _features([(1e308, 0.5, 0.5, 1e308, 0.5, False, 1),
                          (-1e308, 0.5, 0.5, -1e308, 0.5, True, 2)])
    sample = SampleSet.of(3, features.values())
    expected = {k: params.w3 * v + params.w4 * 0.5 + params.w5 * 0.5
                for k, v in _min_max({k: f.force for k, f in features.items()}).items()}
    got = u_scores(sample, params)
    assert [repr(got[k]) for k in sorted(got)] == [repr(expected[k]) for k in sorted(expected)]
    v_scores(sample, params)
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]
