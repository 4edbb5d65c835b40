"""The trainer: seeded and deterministic (same seed, same policy file byte for byte),
a learning curve per episode, and Q-learning runs through the headless runner."""

from __future__ import annotations

import csv
from dataclasses import replace

import pytest

from pursuit_bringup import train_cli
from pursuit_bringup.episode import run_headless
from pursuit_bringup.run_config import RunConfig
from pursuit_bringup.training import CURVE_COLUMNS, TRAIN_SEED_LOW, train, training_seeds
from pursuit_predator.qlearning.policy import load_policy

pytestmark = pytest.mark.unit

SMALL = dict(width=14, height=10, n_predators=5, n_evaders=2, max_ticks=80)


def small_config() -> RunConfig:
    return RunConfig().with_world(**SMALL)


@pytest.mark.parametrize("learner", ["joint", "factored"])
def test_same_seed_same_bytes_other_seed_other_table(learner):
    first = train(small_config(), learner, episodes=3, seed=5)
    again = train(small_config(), learner, episodes=3, seed=5)
    other = train(small_config(), learner, episodes=3, seed=6)
    assert first.policy.to_bytes() == again.policy.to_bytes()
    assert first.policy.table.size() > 0
    assert first.policy.to_bytes() != other.policy.to_bytes()
    assert [r["episode"] for r in first.curve] == [0, 1, 2]
    assert all(set(CURVE_COLUMNS) <= set(r) for r in first.curve)


def test_training_seeds_never_overlap_evaluation_seeds():
    seeds = training_seeds(0, 500)
    assert min(seeds) >= TRAIN_SEED_LOW and len(set(seeds)) == 500


def test_the_cli_writes_policy_curve_and_figure(tmp_path, capsys):
    out = tmp_path / "f.json.gz"
    args = ["--motion", "factored", "--episodes", "2", "--seed", "1", "--out", str(out),
            "--width", "14", "--height", "10", "--predators", "5", "--evaders", "2",
            "--ticks", "60"]
    assert train_cli.main(args) == 0
    policy = load_policy(out, learner="factored")
    assert policy.training["episodes"] == 2
    with (tmp_path / "f.curve.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert [r["episode"] for r in rows] == ["0", "1"]
    assert (tmp_path / "f.curve.png").stat().st_size > 10_000
    assert "factored policy" in capsys.readouterr().out
    first = out.read_bytes()
    assert train_cli.main(args) == 0
    assert out.read_bytes() == first


@pytest.mark.parametrize("argv, message", [
    (["--motion", "greedy", "--out", "x"], "argument --motion: invalid choice: 'greedy'"),
    (["--motion", "joint", "--episodes", "0", "--out", "x"], "--episodes"),
    (["--motion", "joint", "--out", "x", "--epsilon-start", "2"],
     "--epsilon-start: epsilon_start must be a number in [0, 1]"),
    (["--motion", "joint", "--out", "x", "--policy", "p.json.gz"], "unrecognized arguments"),
    (["--motion", "joint", "--out", "x", "--learn-online"], "unrecognized arguments"),
    (["--motion", "joint", "--out", "x", "--seed", str(2**63)], "--seed: seed must be"),
    (["--motion", "joint", "--out", "/proc/none/p.json.gz"],
     "--out: cannot write into /proc/none (No such file or directory)"),
])
def test_bad_arguments_are_one_line(argv, message, capsys):
    try:
        status = train_cli.main(argv)
    except SystemExit as stop:  # argparse's own refusals exit
        status = stop.code
    assert status == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_a_trained_policy_drives_a_seeded_headless_run(tmp_path):
    """The same seed and policy give the same trajectory; online learning runs too."""
    run = train(small_config(), "factored", episodes=2, seed=2)
    path = tmp_path / "p.json.gz"
    run.policy.save(path)
    config = replace(small_config().with_world(seed=4), motion="factored",
                     policy_file=str(path))
    first, second = run_headless(config), run_headless(config)
    assert first["trajectory_sha256"] == second["trajectory_sha256"]
    assert first["config"]["motion"] == "factored"
    online = run_headless(replace(config, learn_online=True))
    assert online["ticks"] >= 1
