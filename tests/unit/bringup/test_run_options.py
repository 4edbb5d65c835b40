"""The run options both runners share: a bad value is one line naming the option, exit 2.

Driven through the headless runner's ``main`` (the ROS launcher parses the same options
with the same ``parse_run_args``); nothing here starts an episode.
"""

from __future__ import annotations

import pytest

from pursuit_bringup import headless

pytestmark = pytest.mark.unit


@pytest.mark.parametrize("argv, message", [
    (["--topology", "cube"], "argument --topology: invalid choice: 'cube'"),
    (["--predators", "0"], "argument --predators: must be an integer >= 1, got 0"),
    (["--width", "abc"], "argument --width: must be an integer >= 3, got 'abc'"),
    (["--evader-types", "1,5"], "argument --evader-types: must be a comma list"),
    (["--evader-types", "1,2"], "--evader-types: needs one type per evader (4), got 2"),
    (["--evader-policy", "smart"], "argument --evader-policy: invalid choice: 'smart'"),
    (["--motion", "foo"], "argument --motion: invalid choice: 'foo'"),
    (["--seed", "-1"], "argument --seed: must be an integer >= 0, got -1"),
    (["--seed", str(2**63)], "--seed: seed must be an integer <= 9223372036854775807"),
    (["--motion", "greedy", "--policy", "p.json.gz"],
     "--policy: only a Q-learning motion (joint, factored) uses a policy"),
    (["--evaders", "2000"], "--predators + --evaders: n_predators + n_evaders must be <= 810"),
    (["--radius", "1000"], "--radius: radius must be <= 54 on a 36 x 25 map"),
    (["--width", "1000", "--height", "1000"], "--width x --height: width x height must be <="),
])
def test_a_bad_value_is_one_line_naming_its_option(argv, message, capsys):
    with pytest.raises(SystemExit) as stop:
        headless.main(argv)
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("experiment.sh run: ") and message in err and err.count("\n") == 1


def test_an_out_that_is_a_file_is_refused(tmp_path, capsys):
    path = tmp_path / "a_file"
    path.write_text("")
    assert headless.main(["--out", str(path)]) == 2
    assert "--out: " in capsys.readouterr().err


def test_an_out_holding_an_earlier_run_is_refused_before_the_run(tmp_path, capsys):
    (tmp_path / "summary.json").write_text('{"mine": true}\n')
    (tmp_path / "notes.txt").write_text("kept\n")
    assert headless.main(["--out", str(tmp_path)]) == 2
    assert "already holds summary.json (a run never overwrites one)" in \
        capsys.readouterr().err
    assert (tmp_path / "summary.json").read_text() == '{"mine": true}\n'


def test_an_out_that_cannot_be_written_is_refused_before_the_run(tmp_path, capsys):
    (tmp_path / "a_file").write_text("")
    assert headless.main(["--out", str(tmp_path / "a_file" / "run")]) == 2
    err = capsys.readouterr().err
    assert err == f"experiment.sh run: --out: cannot write into {tmp_path}/a_file/run " \
        "(Not a directory)\n"


def test_a_relative_policy_becomes_the_files_absolute_path(tmp_path, monkeypatch):
    """The run's record and a robot started by hand in another folder name one file (a
    relative path was looked up from each process's own working directory)."""
    import shutil

    from pursuit_bringup.options import parse_run_args
    from pursuit_predator.qlearning.loader import default_policy_path

    (tmp_path / "mine").mkdir()
    shutil.copy(default_policy_path("joint"), tmp_path / "mine" / "joint.json.gz")
    monkeypatch.chdir(tmp_path)
    _, config = parse_run_args("run", ["--motion", "joint", "--policy", "mine/joint.json.gz"])
    assert config.policy_file == str(tmp_path.resolve() / "mine" / "joint.json.gz")
    assert config.published()["policy_file"] == config.policy_file
