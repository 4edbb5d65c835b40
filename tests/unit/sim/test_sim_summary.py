"""summary.json's transport fields: the nodes' own drop counts (``dropped_by_nodes``)."""

from __future__ import annotations

import pytest

from pursuit_sim.summary import TRANSPORT_FIELDS, comparable, nodes_that_dropped

pytestmark = pytest.mark.unit


def test_only_the_nodes_that_dropped_are_listed_coordinator_first_then_robots_by_id():
    counts = {"predator_10": 3, "predator_2": 1, "predator_3": 0, "coordinator": 5}
    listed = nodes_that_dropped(counts)
    assert list(listed.items()) == [("coordinator", 5), ("predator_2", 1), ("predator_10", 3)]
    assert nodes_that_dropped({"predator_0": 0}) == {}


def test_drop_counts_are_transport_fields_not_compared():
    assert "dropped_by_nodes" in TRANSPORT_FIELDS
    one = {"ticks": 5, "dropped_by_nodes": {"coordinator": 1}}
    other = {"ticks": 5, "dropped_by_nodes": {}}
    assert comparable(one) == comparable(other)
