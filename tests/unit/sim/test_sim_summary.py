"""summary.json's transport fields: the nodes' own drop counts (``dropped_by_nodes``)."""

from __future__ import annotations

import pytest

from pursuit_sim.summary import TRANSPORT_FIELDS, DropTally, comparable, nodes_that_dropped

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


def test_the_highest_count_is_kept_unless_the_node_rejoined_and_counts_anew():
    """A lower count from another writer on the topic (a fuzzer, a second robot of the
    id) changes nothing; after a rejoin, a lower count is a new process whose drops are
    added to the old one's; a rejoin that goes on counting (a stall) adds nothing."""
    tally = DropTally()
    for count in (0, 2, 5, 1, 5):
        tally.note("predator_2", count)
    assert tally.counts == {"predator_2": 5}
    tally.renewed("predator_2")  # restarted: from 0 again
    for count in (0, 1, 3):
        tally.note("predator_2", count)
    assert tally.counts == {"predator_2": 8}
    tally.renewed("predator_2")  # stalled and back: its count goes on
    for count in (4, 6):
        tally.note("predator_2", count)
    assert tally.counts == {"predator_2": 11}
    tally.note("coordinator", 0)
    assert tally.counts == {"predator_2": 11}
