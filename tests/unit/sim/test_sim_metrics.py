"""Episode metrics: end conditions, rewards, pursuit benefit and the trajectory hash."""

from __future__ import annotations

import hashlib
import json
import struct

import pytest

from pursuit_sim.config import WorldConfig
from pursuit_sim.events import CaptureEvent, TickResult
from pursuit_sim.grid import EAST, WEST
from pursuit_sim.metrics import EpisodeMetrics, positions_bytes

pytestmark = pytest.mark.unit


def _event(tick, evader=0, kind=2, team=(0, 1), first_seen=None):
    reward = float(kind ** 3)
    return CaptureEvent(tick, evader, kind, 5, 1, team, team, False, reward,
                        reward / len(team), first_seen, 9)


def _result(tick, captures=(), moves=0, preds=(1, 2), evs=(3,), invalid=()):
    return TickResult(tick, preds, evs, tuple(captures), invalid, (), moves, ("random",))


def test_positions_bytes_are_int32_little_endian():
    assert positions_bytes((1, 2), (258,)) == struct.pack("<3i", 1, 2, 258)
    assert positions_bytes((1,), (2,))[:4] == b"\x01\x00\x00\x00"


def test_episode_ends_after_m_captures():
    m = EpisodeMetrics(captures_to_end=2, max_ticks=100)
    assert not m.record(_result(1, [_event(1)], moves=2))
    assert not m.record(_result(2, moves=1))
    assert m.record(_result(3, [_event(3, evader=0, kind=4)], moves=1))
    assert (m.done, m.censored, m.capture_time) == (True, False, 3)
    assert m.total_reward == 8.0 + 64.0
    assert m.predator_moves == 4
    assert m.pursuit_benefit == pytest.approx(72.0 / 4)
    assert m.rewards == {0: 36.0, 1: 36.0}
    with pytest.raises(RuntimeError):
        m.record(_result(4))


def test_several_captures_in_the_last_tick_count():
    m = EpisodeMetrics(2, 100)
    m.record(_result(1, [_event(1, 0), _event(1, 1), _event(1, 2)]))
    assert m.capture_time == 1 and len(m.captures) == 3


def test_tick_limit_censors_the_episode():
    m = EpisodeMetrics(captures_to_end=4, max_ticks=3)
    for t in (1, 2):
        assert not m.record(_result(t, [_event(t)] if t == 2 else []))
    assert m.record(_result(3))
    assert (m.done, m.censored, m.capture_time) == (True, True, None)
    assert m.summary()["censored"] is True


def test_last_capture_on_the_limit_is_not_censored():
    m = EpisodeMetrics(captures_to_end=1, max_ticks=3)
    for t in (1, 2):
        m.record(_result(t))
    m.record(_result(3, [_event(3)]))
    assert (m.censored, m.capture_time) == (False, 3)


def test_pursuit_benefit_without_moves_divides_by_one():
    m = EpisodeMetrics(1, 10)
    m.record(_result(1, [_event(1, kind=3, team=(0,))]))
    assert m.pursuit_benefit == 27.0


def test_trajectory_hash_is_sha256_of_the_positions():
    m = EpisodeMetrics(5, 10)
    m.record(_result(1, preds=(4, 5), evs=(6, 7)))
    m.record(_result(2, preds=(4, 8), evs=(6, 7)))
    expected = hashlib.sha256(struct.pack("<4i", 4, 5, 6, 7) + struct.pack("<4i", 4, 8, 6, 7))
    assert m.trajectory_hash == expected.hexdigest()
    other = EpisodeMetrics(5, 10)
    other.record(_result(1, preds=(4, 5), evs=(6, 7)))
    other.record(_result(2, preds=(4, 9), evs=(6, 7)))
    assert other.trajectory_hash != m.trajectory_hash


def test_summary_is_json_and_carries_sighting_spans():
    m = EpisodeMetrics(2, 10)
    m.record(_result(4, [_event(4, first_seen=1)], moves=3, invalid=(1,)))
    m.record(_result(6, [_event(6, evader=1, first_seen=None)]))
    summary = json.loads(json.dumps(m.summary()))
    assert summary["capture_time"] == 6 and summary["n_captures"] == 2
    assert summary["invalid_actions"] == 1
    assert summary["mean_sighting_to_capture"] == 3
    assert [c["ticks_since_sighting"] for c in summary["captures"]] == [3, None]
    assert summary["captures"][0]["team"] == [0, 1]
    assert summary["trajectory_hash"] == m.trajectory_hash


def test_metrics_follow_a_world(scene):
    world = scene(["#######",
                   ".0.a.1.",
                   "#######"], types=[2], max_ticks=50)
    metrics = EpisodeMetrics.for_config(world.config)
    assert metrics.captures_to_end == 1 and metrics.max_ticks == 50
    world.observe(0)
    assert metrics.record(world.step({0: EAST, 1: WEST}))
    assert metrics.capture_time == 1 and metrics.predator_moves == 2
    assert metrics.captures[0].ticks_since_sighting == 1
    assert metrics.total_reward == 8.0


def test_for_config_uses_n_evaders_and_max_ticks():
    m = EpisodeMetrics.for_config(WorldConfig(n_evaders=6, max_ticks=77))
    assert (m.captures_to_end, m.max_ticks) == (6, 77)
    with pytest.raises(ValueError):
        EpisodeMetrics(0, 10)
