"""Policy files: a round trip keeps every value and the bytes; a missing, corrupt or
mismatched file is refused with one line naming it."""

from __future__ import annotations

import gzip
import json

import numpy as np
import pytest

from pursuit_predator.qlearning.config import QConfig
from pursuit_predator.qlearning.loader import default_policy_path, load_motion_policy
from pursuit_predator.qlearning.policy import PolicyError, QPolicy, load_policy

pytestmark = pytest.mark.unit


def sample(learner: str) -> QPolicy:
    policy = QPolicy.empty(QConfig(learner=learner))
    rng = np.random.default_rng(1)
    if learner == "factored":
        for state in rng.integers(0, 8000, size=20):
            policy.table.set(int(state), int(rng.integers(5)), float(rng.normal()))
    else:
        policy.table.set("4|2.17,1.40", 7, -3.25)
        policy.table.set("3|0.0", 2, 1.5)
    policy.training = {"episodes": 3, "seed": 9}
    return policy


@pytest.mark.parametrize("learner", ["joint", "factored"])
def test_round_trip(tmp_path, learner):
    policy = sample(learner)
    path = tmp_path / "p.json.gz"
    digest = policy.save(path)
    loaded = load_policy(path, learner=learner)
    assert loaded.config == policy.config
    assert loaded.training == policy.training
    assert loaded.table.to_json() == policy.table.to_json()
    assert loaded.to_bytes() == path.read_bytes()
    assert len(digest) == 64
    if learner == "factored":
        state = next(iter(policy.table.entries))
        assert np.array_equal(loaded.table.learned(state), policy.table.learned(state),
                              equal_nan=True)
        unseen = 7999 if 7999 not in policy.table.entries else 7998
        assert np.isnan(loaded.table.learned(unseen)).all()


def write(path, data, compress=True):
    raw = json.dumps(data).encode()
    path.write_bytes(gzip.compress(raw, mtime=0) if compress else raw)
    return path


def refused(path, match, **kwargs):
    with pytest.raises(PolicyError, match=match) as caught:
        load_policy(path, **kwargs)
    message = str(caught.value)
    assert "\n" not in message and str(path) in message
    return message


def test_missing_truncated_and_foreign_files_are_refused(tmp_path):
    refused(tmp_path / "nope.json.gz", "not found")
    good = tmp_path / "good.json.gz"
    sample("factored").save(good)
    cut = tmp_path / "cut.json.gz"
    cut.write_bytes(good.read_bytes()[:40])
    refused(cut, "corrupt")
    plain = write(tmp_path / "plain.json.gz", {"format": "pursuit-policy"}, compress=False)
    assert refused(plain, "not gzipped") == (
        f"policy file {plain}: not gzipped; a policy file is gzipped JSON (.json.gz), as "
        "experiment.sh train writes it")
    (tmp_path / "folder.json.gz").mkdir()
    assert refused(tmp_path / "folder.json.gz", "directory").endswith(
        ": is a directory, not a policy file")
    refused(write(tmp_path / "other.json.gz", {"format": "something-else"}), "not a")
    refused(write(tmp_path / "list.json.gz", [1, 2]), "not a")


def test_version_hash_learner_and_values_are_checked(tmp_path):
    good = sample("factored").to_json()
    refused(write(tmp_path / "v.json.gz", {**good, "version": 99}), "version 99")
    tampered = {**good, "config": {**good["config"], "gamma": 0.5}}
    refused(write(tmp_path / "h.json.gz", tampered), "hash does not match")
    path = write(tmp_path / "ok.json.gz", good)
    refused(path, "a factored policy, motion joint needs a joint one", learner="joint")
    state = next(iter(good["table"]))
    bad = {**good, "table": {**good["table"], state: [0.0, "x", 0.0, 0.0, 0.0]}}
    refused(write(tmp_path / "t.json.gz", bad), "bad table")
    short = {**good, "table": {state: [0.0, 1.0]}}
    refused(write(tmp_path / "s.json.gz", short), "bad table")
    joint = sample("joint").to_json()
    broken = {**joint, "table": {"garbage": {"1": 0.0}}}
    refused(write(tmp_path / "j.json.gz", broken), "bad table")
    far = {**joint, "table": {"3|0.0": {"9": 0.0}}}  # one member: 5 joint actions
    refused(write(tmp_path / "far.json.gz", far), "out of range")


def test_nan_is_refused(tmp_path):
    good = sample("factored").to_json()
    state = next(iter(good["table"]))
    text = json.dumps({**good, "table": {state: [0.0, float("nan"), 0.0, 0.0, 0.0]}})
    path = tmp_path / "nan.json.gz"
    path.write_bytes(gzip.compress(text.encode(), mtime=0))
    refused(path, "bad table")


def test_greedy_needs_no_policy_and_learners_default_to_the_committed_one():
    assert load_motion_policy("greedy") is None
    for learner in ("joint", "factored"):
        path = default_policy_path(learner)
        assert path.name == f"{learner}.json.gz"
        assert load_motion_policy(learner).config.learner == learner


def test_save_is_atomic_and_leaves_no_temporary_file(tmp_path, monkeypatch):
    """A failure while writing keeps the old file and leaves nothing beside it; a new
    file has the permissions open() gives (the umask's), not a temporary file's 0600."""
    path = tmp_path / "p.json.gz"
    old = sample("joint")
    old.save(path)
    before = path.read_bytes()
    assert path.stat().st_mode & 0o777 == 0o666 & ~_umask()

    def broken_rename(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr("os.replace", broken_rename)
    with pytest.raises(OSError, match="No space"):
        sample("factored").save(path)
    monkeypatch.undo()
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["p.json.gz"]


def _umask() -> int:
    import os

    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_setting_differences_name_what_the_training_world_does_not_share():
    from pursuit_bringup.run_config import RunConfig

    world = RunConfig().to_dict()["world"]
    policy = sample("joint")
    assert policy.setting_differences(world, "association") == []  # no setting recorded
    policy.training = {"world": world | {"seed": None, "max_ticks": 500},
                       "strategy": "association"}
    assert policy.setting_differences(world, "association") == []  # seed, ticks: no part
    other = world | {"width": 12, "n_predators": 4}
    assert policy.setting_differences(other, "cbr") == [
        ("width", 36, 12), ("n_predators", 10, 4), ("strategy", "association", "cbr")]
    for learner in ("joint", "factored"):  # the committed ones: the paper's setting
        committed = load_motion_policy(learner)
        assert committed.setting_differences(world, "association") == []
