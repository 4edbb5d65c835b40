"""``experiment.sh train``'s outputs: Ctrl-C keeps the episodes learned (policy and curve,
the policy saying k of N), the three output paths are checked before the first episode,
and the progress bar into a log file is not redrawn every episode."""

from __future__ import annotations

import csv
import io
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
from process_helpers import killed_at_the_end, own_group

from pursuit_bringup import train_cli, training
from pursuit_bringup.run_config import RunConfig
from pursuit_bringup.training import train
from pursuit_predator.qlearning.policy import load_policy

pytestmark = pytest.mark.unit

ROOT = Path(__file__).resolve().parents[3]
SCRIPT = ROOT / "scripts" / "experiment.sh"
TINY = ["--width", "12", "--height", "10", "--predators", "4", "--evaders", "2",
        "--ticks", "60"]
TINY_WORLD = dict(width=12, height=10, n_predators=4, n_evaders=2, max_ticks=60)


def test_an_interrupt_keeps_the_table_of_the_finished_episodes(monkeypatch):
    """The episode in flight has updated the live table: what is kept is the table at
    the end of the last finished one, the very table a run of that many episodes gives."""
    real, calls, in_flight = training.HeadlessEpisode.run, [], []

    def run(self, progress=None):
        calls.append(self.motion.updates)
        if len(calls) < 4:
            return real(self, progress)

        def stop(episode):  # 20 ticks into the fourth episode, after some updates
            if episode.metrics.ticks == 20:
                in_flight.append(episode.motion.updates - calls[-1])
                raise KeyboardInterrupt
        return real(self, stop)

    monkeypatch.setattr(training.HeadlessEpisode, "run", run)
    base = RunConfig().with_world(**TINY_WORLD | {"max_ticks": 200})
    with pytest.raises(training.TrainingInterrupted) as caught:
        train(base, "joint", episodes=10, seed=4)
    monkeypatch.undo()
    kept = caught.value
    assert in_flight and in_flight[0] > 0  # the live table had moved on
    assert (kept.done, kept.asked) == (3, 10)
    assert [r["episode"] for r in kept.run.curve] == [0, 1, 2]
    three = train(base, "joint", episodes=3, seed=4)
    assert kept.run.policy.table.to_json() == three.policy.table.to_json()
    assert kept.run.policy.training == three.policy.training | {"episodes_asked": 10}


def test_ctrl_c_writes_the_policy_learned_so_far(tmp_path):
    """Ctrl-C to the process group, as a terminal sends it: one line saying k of N,
    exit 130, and the policy and curve of those k episodes at --out."""
    out = tmp_path / "p.json.gz"
    process = subprocess.Popen(
        [str(SCRIPT), "train", "--motion", "factored", "--episodes", "100000", "--seed", "2",
         *TINY, "--out", str(out)], preexec_fn=own_group, stderr=subprocess.PIPE,
        cwd=ROOT)
    with killed_at_the_end(process):
        seen = b""  # the bar at 0 (no newline after it): the training has begun
        while b"0/100000" not in seen and process.poll() is None:
            seen += process.stderr.read(1)
        time.sleep(2.0)  # tiny episodes: tens of them
        os.killpg(process.pid, signal.SIGINT)
        status = process.wait(timeout=60)
        err = (seen + process.stderr.read()).decode()
    assert status == 130, err
    assert "Traceback" not in err
    last = err.strip().splitlines()[-1]
    assert last.startswith("experiment.sh train: interrupted after "), err
    k = int(last.split("interrupted after ")[1].split(" ")[0])
    assert 1 <= k < 100000 and f"{k} of 100000 episodes" in last
    policy = load_policy(out, learner="factored")
    assert policy.training["episodes"] == k
    assert policy.training["episodes_asked"] == 100000
    with (tmp_path / "p.curve.csv").open() as handle:
        assert [int(r["episode"]) for r in csv.DictReader(handle)] == list(range(k))
    assert (tmp_path / "p.curve.png").stat().st_size > 10_000
    assert not [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temp
    base = RunConfig().with_world(**TINY_WORLD)
    assert policy.table.to_json() == train(base, "factored", k, 2).policy.table.to_json()


def test_an_interrupt_in_the_first_episode_writes_nothing(tmp_path, monkeypatch, capsys):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(training.HeadlessEpisode, "run", interrupted)
    out = tmp_path / "p.json.gz"
    try:
        status = train_cli.main(["--motion", "joint", "--episodes", "5", *TINY,
                                 "--out", str(out)])
    except KeyboardInterrupt:  # would end the test session
        status = "the interrupt escaped"
    assert status == 130
    assert capsys.readouterr().err.strip().splitlines()[-1] == (
        "experiment.sh train: interrupted in the first episode; nothing written")
    assert list(tmp_path.iterdir()) == []


def test_every_output_path_is_checked_before_the_first_episode(tmp_path, capsys,
                                                               monkeypatch):
    (tmp_path / "x.curve.csv").mkdir()
    (tmp_path / "x.curve.png").mkdir()
    started = []
    monkeypatch.setattr(train_cli, "train", lambda *a, **k: started.append(1))
    out = tmp_path / "x.json.gz"
    assert train_cli.main(["--motion", "joint", "--episodes", "1", *TINY,
                           "--out", str(out)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines == [
        f"experiment.sh train: --out: {tmp_path / name}, where the learning curve goes, "
        "is a directory; move it or give another --out" for name in ("x.curve.csv",
                                                                     "x.curve.png")]
    assert not started and not out.exists()


def test_progress_into_a_log_file_is_not_redrawn_every_episode(tmp_path, monkeypatch):
    log = io.StringIO()  # not a terminal: a line every 30 s, so here the first and last
    monkeypatch.setattr("sys.stderr", log)
    assert train_cli.main(["--motion", "factored", "--episodes", "40", *TINY,
                           "--out", str(tmp_path / "p.json.gz")]) == 0
    assert log.getvalue().count("\r") <= 3, log.getvalue()


@pytest.mark.parametrize("when", ["after the last episode", "while saving"])
def test_a_signal_after_the_last_episode_still_writes_the_whole_training(monkeypatch, tmp_path,
                                                                        capsys, when):
    """A Ctrl-C once the last episode has ended (train returning, the bar closing, the
    files being written) is noted, not raised: the full policy and its curve are written,
    and the run still says it was interrupted (130). It lost every episode before."""
    real_train = train_cli.train

    def train_then_sigint(*args, **kwargs):
        run = real_train(*args, **kwargs)
        if when == "after the last episode":
            os.kill(os.getpid(), signal.SIGINT)
        return run

    monkeypatch.setattr(train_cli, "train", train_then_sigint)
    if when == "while saving":
        real_save = train_cli.replace_atomic

        def replaced_then_sigint(path, write):
            os.kill(os.getpid(), signal.SIGINT)
            return real_save(path, write)
        monkeypatch.setattr(train_cli, "replace_atomic", replaced_then_sigint)
    out = tmp_path / "p.json.gz"
    status = train_cli.main(["--motion", "factored", "--episodes", "2", *TINY, "--out",
                             str(out)])
    assert status == 130
    assert "interrupted (SIGINT) after the last episode" in capsys.readouterr().err
    assert load_policy(out).training["episodes"] == 2
    assert out.with_name("p.curve.csv").exists() and out.with_name("p.curve.png").exists()
