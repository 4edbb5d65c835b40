"""The headless runner freezes what is alive after the first tick and unfreezes it at
the end (``episode.frozen_after_set_up``); the trajectory does not depend on it."""

from __future__ import annotations

import gc

import pytest

from pursuit_bringup.episode import HeadlessEpisode
from pursuit_bringup.run_config import RunConfig

pytestmark = pytest.mark.unit

CONFIG = RunConfig().with_world(width=12, height=10, n_predators=4, n_evaders=2,
                                evader_types=(1, 2), max_ticks=30, seed=3)


def test_run_freezes_after_the_first_tick_and_unfreezes_at_the_end():
    before = gc.get_freeze_count()
    frozen_at: list[int] = []
    summary = HeadlessEpisode(CONFIG).run(lambda e: frozen_at.append(gc.get_freeze_count()))
    assert summary["ticks"] == len(frozen_at) > 1
    assert frozen_at[0] == before  # the first tick builds the tables, unfrozen
    assert all(count > before for count in frozen_at[1:])
    assert gc.get_freeze_count() == before


def test_unfreezes_when_a_tick_fails():
    before = gc.get_freeze_count()

    def fail_on_second(episode: HeadlessEpisode) -> None:
        if episode.metrics.ticks == 2:
            raise RuntimeError("stop")

    with pytest.raises(RuntimeError):
        HeadlessEpisode(CONFIG).run(fail_on_second)
    assert gc.get_freeze_count() == before


def test_the_trajectory_is_the_one_of_stepping_by_hand():
    by_hand = HeadlessEpisode(CONFIG)
    while not by_hand.done:
        by_hand.step()
    assert HeadlessEpisode(CONFIG).run()["trajectory_sha256"] == \
        by_hand.summary()["trajectory_sha256"]
