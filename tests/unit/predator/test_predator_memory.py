"""Sighting memory: deterministic merge (latest tick, then lowest predator id)."""

from __future__ import annotations

import itertools

import pytest

from pursuit_predator.memory import Sighting, SightingMemory

pytestmark = pytest.mark.unit


def test_latest_tick_wins_then_lowest_predator_id():
    old = Sighting(0, 2, cell=10, tick=4, predator_id=1)
    new_hi = Sighting(0, 2, cell=11, tick=5, predator_id=7)
    new_lo = Sighting(0, 2, cell=12, tick=5, predator_id=3)
    for order in itertools.permutations([old, new_hi, new_lo]):
        memory = SightingMemory()
        memory.merge(order)
        assert memory.get(0) == new_lo


def test_known_is_sorted_by_evader_id():
    memory = SightingMemory()
    memory.merge([Sighting(3, 1, 5, 0, 0), Sighting(1, 4, 6, 0, 2)])
    assert [s.evader_id for s in memory.known()] == [1, 3]
    assert 3 in memory and 2 not in memory and len(memory) == 2


def test_forget_drops_the_evader_and_refuses_stale_sightings():
    memory = SightingMemory()
    memory.add(Sighting(0, 1, 5, tick=8, predator_id=0))
    memory.forget(0, tick=9)
    assert memory.get(0) is None
    assert not memory.add(Sighting(0, 1, 5, tick=9, predator_id=2))  # before the capture
    assert memory.add(Sighting(0, 1, 40, tick=10, predator_id=2))  # the relocated evader
    assert memory.get(0).cell == 40
