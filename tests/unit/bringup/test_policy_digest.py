"""A run names the policy its robots ran: ``policy_sha256`` in the published run_config and
in summary.json, from the file's bytes (the committed policy of ``policy_file`` '' may
change from one checkout to the next)."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest

from pursuit_bringup.episode import HeadlessEpisode
from pursuit_bringup.params_file import node_parameters
from pursuit_bringup.run_config import RunConfig
from pursuit_predator.qlearning.loader import default_policy_path
from pursuit_predator.qlearning.policy import file_sha256, load_policy

pytestmark = pytest.mark.unit

SMALL = RunConfig().with_world(width=12, height=10, n_predators=2, n_evaders=1, max_ticks=5)


@pytest.mark.parametrize("motion", ["joint", "factored"])
def test_the_published_run_config_and_the_summary_name_the_policy_file(motion):
    config = replace(SMALL, motion=motion)
    digest = file_sha256(default_policy_path(motion))
    assert config.published() == {**config.to_dict(), "policy_sha256": digest}
    assert RunConfig.from_dict(config.published()).to_dict() == config.to_dict()  # reads back
    world = node_parameters(config)["/pursuit/world"]
    assert json.loads(world["run_config"])["policy_sha256"] == digest
    summary = HeadlessEpisode(config).run()
    assert summary["policy_sha256"] == digest
    assert "policy_sha256" not in summary["config"]  # one place, not two


def test_a_policy_file_given_is_named_by_its_own_bytes(tmp_path):
    policy = load_policy(default_policy_path("joint"), learner="joint")
    policy.training = {**policy.training, "note": "another table's file"}
    path = tmp_path / "mine.json.gz"
    saved = policy.save(path)
    config = replace(SMALL, motion="joint", policy_file=str(path))
    assert saved == file_sha256(path) != file_sha256(default_policy_path("joint"))
    assert config.published()["policy_sha256"] == saved
    assert load_policy(path).file_sha256 == saved
    assert HeadlessEpisode(config).run()["policy_sha256"] == saved


def test_greedy_motion_names_no_policy():
    config = replace(SMALL, motion="greedy")
    assert config.published()["policy_sha256"] is None
    assert HeadlessEpisode(config).run()["policy_sha256"] is None
