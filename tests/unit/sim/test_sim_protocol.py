"""The tick protocol's bookkeeping: one message per sender and tick, early ones held."""

from __future__ import annotations

import pytest

from pursuit_sim.protocol import Deadline, MissedTicks, TickInbox

pytestmark = pytest.mark.unit


def known(sender: int) -> bool:
    return 0 <= sender < 4


def test_collects_one_message_per_expected_sender():
    inbox: TickInbox[str] = TickInbox()
    inbox.open(3, {0, 1, 2})
    assert not inbox.complete and inbox.missing == {0, 1, 2}
    for sender in (2, 0, 1):
        assert inbox.offer(3, sender, f"m{sender}", known) is None
    assert inbox.complete
    assert inbox.in_order() == [(0, "m0"), (1, "m1"), (2, "m2")]


def test_a_message_for_the_first_tick_that_arrives_before_it_opens_is_kept():
    inbox: TickInbox[str] = TickInbox()
    assert inbox.offer(0, 1, "early", known) is None
    inbox.open(0, {0, 1})
    assert inbox.items == {1: "early"}


def test_a_message_for_the_next_tick_is_held_until_it_opens():
    inbox: TickInbox[str] = TickInbox()
    inbox.open(5, {0, 1})
    assert inbox.offer(6, 1, "next", known) is None
    assert inbox.items == {}
    inbox.open(6, {0, 1})
    assert inbox.items == {1: "next"}


def test_stale_future_unknown_and_duplicate_messages_are_dropped_and_counted():
    inbox: TickInbox[str] = TickInbox()
    inbox.open(5, {0, 1})
    assert inbox.offer(4, 0, "old", known) == "stale"
    assert inbox.offer(7, 0, "far", known) == "future"
    assert inbox.offer(5, 9, "who", known) == "unknown_sender"
    assert inbox.offer(5, 0, "first", known) is None
    assert inbox.offer(5, 0, "again", known) == "duplicate"
    assert inbox.items == {0: "first"}
    assert inbox.dropped == {"stale": 1, "future": 1, "unknown_sender": 1, "duplicate": 1}


def test_an_offline_sender_is_ignored_without_an_error():
    inbox: TickInbox[str] = TickInbox()
    inbox.open(2, {0})
    assert inbox.offer(2, 3, "offline", known) is None
    assert inbox.items == {} and not inbox.dropped
    assert inbox.complete is False
    inbox.offer(2, 0, "online", known)
    assert inbox.complete


def test_held_messages_of_senders_not_expected_any_more_are_discarded():
    inbox: TickInbox[str] = TickInbox()
    inbox.open(1, {0, 1})
    inbox.offer(2, 1, "from a robot that then went offline", known)
    inbox.open(2, {0})
    assert inbox.items == {}


def test_deadline_and_missed_ticks():
    now = [0.0]
    deadline = Deadline(2.0, clock=lambda: now[0])
    assert not deadline.expired
    deadline.start()
    now[0] = 1.9
    assert not deadline.expired
    now[0] = 2.0
    assert deadline.expired
    deadline.stop()
    assert not deadline.expired and not deadline.running
    missed = MissedTicks(limit=3)
    assert [missed.missed_one(7) for _ in range(4)] == [False, False, True, False]
    missed.answered(7)
    assert missed.count(7) == 0
