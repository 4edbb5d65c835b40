"""The headless episode drains the coordinator's closed-team events every tick (the
node logs them): kept, they grew with every team closed over a run."""

from __future__ import annotations

from dataclasses import replace

import pytest

from pursuit_bringup.episode import HeadlessEpisode
from pursuit_bringup.run_config import RunConfig
from pursuit_coordinator import formation

pytestmark = pytest.mark.unit


def test_closed_teams_do_not_pile_up(monkeypatch):
    closed = []
    original = formation.TeamBook._closed

    def counting(book, team, tick, reason):
        closed.append(reason)
        return original(book, team, tick, reason)

    monkeypatch.setattr(formation.TeamBook, "_closed", counting)
    config = RunConfig().with_world(seed=0, max_ticks=60)
    config = replace(config, coordinator=replace(config.coordinator, team_timeout=3))
    episode = HeadlessEpisode(config)
    held = []
    while not episode.done:
        episode.step()
        held.append(len(episode.coordinator.book.events))
    assert len(closed) > 20  # teams time out every 3 ticks: many closures
    assert max(held) <= config.world.n_evaders  # at most this tick's, never the run's
