"""bag_episode: a bag of an episode reads back as the EpisodeLog it was made from."""

from __future__ import annotations

from dataclasses import replace

import pytest
from bag_helpers import Builder, episode_to_bag, small_log

from pursuit_bringup.bag_episode import episode_log_from_bag
from pursuit_bringup.bag_io import BagError, BagWriter
from pursuit_bringup.episode import HeadlessEpisode
from pursuit_bringup.run_config import RunConfig

pytestmark = pytest.mark.unit

# The capture fields a CaptureEvent message carries (the headless log has a few more).
CAPTURE_KEYS = ("tick", "evader_id", "evader_type", "cell", "rule", "team", "assigned",
                "reward", "relocated_to")


def test_small_episode_round_trips_exactly(tmp_path):
    log = small_log()
    assert episode_log_from_bag(episode_to_bag(log, tmp_path / "bag")) == log


def test_headless_episode_round_trips(tmp_path):
    config = RunConfig().with_world(width=12, height=10, n_predators=4, n_evaders=2,
                                    evader_types=(1, 2), obstacle_ratio=0.1, max_ticks=80,
                                    seed=3)
    episode = HeadlessEpisode(config)
    episode.run()
    log = episode.log
    expected = replace(log, captures=[{k: c[k] for k in CAPTURE_KEYS} for c in log.captures])
    got = episode_log_from_bag(episode_to_bag(log, tmp_path / "bag", storage="sqlite3"))
    assert got == expected
    assert len(got.predator_cells) == len(got.teams) + 1


def test_other_prefix(tmp_path):
    log = small_log()
    bag = episode_to_bag(log, tmp_path / "bag", prefix="/run7")
    assert episode_log_from_bag(bag, "/run7/") == log
    with pytest.raises(BagError, match="no world state"):
        episode_log_from_bag(bag)


def test_bag_without_map_or_with_a_gap_is_an_error(tmp_path):
    log = small_log()
    with BagWriter(tmp_path / "nomap") as bag:
        build = Builder(bag.typestore)
        for k in (0, 1, 3):
            bag.write_message("/pursuit/world_state", "pursuit_msgs/msg/WorldState",
                              build.world_state(log, k), k + 1)
    with pytest.raises(BagError, match="world state missing for 1 tick"):
        episode_log_from_bag(tmp_path / "nomap")
    with BagWriter(tmp_path / "nomap2") as bag:
        bag.write_message("/pursuit/world_state", "pursuit_msgs/msg/WorldState",
                          Builder(bag.typestore).world_state(log, 0), 1)
    with pytest.raises(BagError, match="no map"):
        episode_log_from_bag(tmp_path / "nomap2")
