"""AttributeTable (columns handed over in one process) against the dict of records the
headless runner built before: same keys, order, records and misses."""

from __future__ import annotations

from dataclasses import fields

import numpy as np
import pytest

from pursuit_coordinator.attribute_table import AttributeTable, broadcasts_of
from pursuit_coordinator.attributes import PredatorAttributes
from pursuit_predator.attributes import AttributeColumns

pytestmark = pytest.mark.unit


def _random_columns(rng: np.random.Generator, pid: int) -> AttributeColumns:
    n = int(rng.integers(0, 12))
    ids = sorted(rng.choice(40, size=n, replace=False).tolist())
    floats = [rng.normal(size=n).tolist() for _ in range(4)]
    paths = rng.integers(0, 2**31 - 1, size=n).tolist()
    return AttributeColumns(pid, bool(rng.integers(2)), ids, floats[0], floats[1], floats[2],
                            paths, floats[3])


def _old_handover(columns: list[AttributeColumns]) -> dict:
    """The scalar reference: every record of every robot copied into a dict."""
    out = {}
    for c in columns:
        for a in c.records():
            out[(a.predator_id, a.evader_id)] = PredatorAttributes(
                a.predator_id, a.evader_id, a.force, a.cab, a.eli, a.path_length, a.cost,
                a.busy)
    return out


def _exact(record):
    return tuple(float(v).hex() if isinstance(v, float) else (type(v), v)
                 for v in (getattr(record, f.name) for f in fields(record)))


@pytest.mark.parametrize("seed", range(6))
def test_table_gives_the_dict_of_records(seed):
    rng = np.random.default_rng(seed)
    pids = rng.permutation(30)[: int(rng.integers(1, 30))].tolist()
    columns = [_random_columns(rng, pid) for pid in pids]
    table, want = AttributeTable(columns), _old_handover(columns)
    assert list(table) == list(want) and len(table) == len(want)
    assert [_exact(v) for v in table.values()] == [_exact(v) for v in want.values()]
    for _ in range(200):
        key = (int(rng.integers(-1, 32)), int(rng.integers(-1, 42)))
        assert (key in table) == (key in want)
        got, ref = table.get(key), want.get(key)
        assert (got is None) == (ref is None)
        if ref is not None:
            assert _exact(got) == _exact(ref) and _exact(table[key]) == _exact(ref)
        else:
            with pytest.raises(KeyError):
                table[key]  # noqa: B018


def test_two_columns_of_one_robot_are_refused():
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="two sets"):
        AttributeTable([_random_columns(rng, 3), _random_columns(rng, 3)])


@pytest.mark.parametrize("seed", range(5))
def test_broadcasts_read_the_records_values_from_a_table_and_a_dict_alike(seed):
    """A sample set's input (``broadcasts_of``): the table's columns and the dict of
    records give the same robots, in the order asked, with the same values."""
    rng = np.random.default_rng(seed)
    columns = [_random_columns(rng, pid) for pid in range(25)]
    table, records = AttributeTable(columns), _old_handover(columns)
    for evader in range(0, 40, 3):
        pids = rng.permutation(30).tolist()  # unknown robots 25..29 too
        got = [broadcasts_of(source, evader, pids) for source in (table, records)]
        expected = [records[(p, evader)] for p in pids if (p, evader) in records]
        for b in got:
            assert b.pids == [a.predator_id for a in expected]
            assert [float(v).hex() for v in b.force + b.eli + b.cost] == [
                float(v).hex() for v in [a.force for a in expected] + [a.eli for a in expected]
                + [a.cost for a in expected]]
            assert b.path_length == [a.path_length for a in expected]
            assert b.busy == [a.busy for a in expected]
