"""``experiment.sh run`` and every command's start-up under Ctrl-C: one line, exit 130,
and a run's ``--out`` holds all three outputs or none; and a policy trained in another
setting runs with one warning line."""

from __future__ import annotations

import os
import pty
import signal
import subprocess
from dataclasses import replace
from pathlib import Path

import pytest
from process_helpers import killed_at_the_end, own_group

from pursuit_bringup import headless
from pursuit_bringup.run_config import RunConfig
from pursuit_bringup.training import train

pytestmark = pytest.mark.unit

ROOT = Path(__file__).resolve().parents[3]
SCRIPT = ROOT / "scripts" / "experiment.sh"
TINY = ["--width", "14", "--height", "10", "--predators", "5", "--evaders", "2",
        "--ticks", "60", "--motion", "greedy"]


def _read_until(fd: int, marker: bytes, seen: bytes = b"") -> bytes:
    while marker not in seen:
        try:
            chunk = os.read(fd, 4096)
        except OSError:  # the pty's end: the process is gone
            chunk = b""
        if not chunk:
            break
        seen += chunk
    return seen


def test_ctrl_c_in_an_episode_is_one_line_and_writes_nothing(tmp_path):
    """On a terminal the run shows its tick: Ctrl-C once it is under way."""
    out = tmp_path / "run"
    master, slave = pty.openpty()  # stderr a terminal: the tick counter is shown
    process = subprocess.Popen(
        [str(SCRIPT), "run", "--width", "60", "--height", "60", "--predators", "12",
         "--evaders", "24", "--ticks", "5000", "--motion", "greedy", "--out", str(out)],
        preexec_fn=own_group, stdout=subprocess.PIPE, stderr=slave, cwd=ROOT)
    os.close(slave)
    try:
        with killed_at_the_end(process):
            seen = _read_until(master, b"tick 25/5000")
            assert b"tick 25/5000" in seen, seen
            os.killpg(process.pid, signal.SIGINT)
            status = process.wait(timeout=60)
            err = _read_until(master, b"\0", seen).decode()
    finally:
        os.close(master)
    assert status == 130, err
    assert "Traceback" not in err
    last = err.strip().splitlines()[-1].split("\r")[-1]
    assert last.startswith("experiment.sh run: interrupted at tick "), err
    assert last.endswith("of 5000; no summary, nothing written")
    assert process.stdout.read() == b""
    assert list(out.iterdir()) == []


class Failed(Exception):
    pass


def test_an_interrupt_or_a_failure_while_writing_leaves_no_output(tmp_path, monkeypatch,
                                                                  capsys):
    from pursuit_bringup import figures

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(figures, "plot_log", interrupted)
    out = tmp_path / "run"
    try:
        status = headless.main([*TINY, "--out", str(out)])
    except KeyboardInterrupt:
        status = "the interrupt escaped"
    assert status == 130
    assert capsys.readouterr().err.strip().startswith(
        "experiment.sh run: interrupted while writing the outputs (the episode had ended "
        "at tick ")
    assert list(out.iterdir()) == []

    def failed(*args, **kwargs):
        raise Failed("disk full")

    monkeypatch.setattr(figures, "plot_log", failed)
    with pytest.raises(Failed):
        headless.main([*TINY, "--out", str(out)])
    assert list(out.iterdir()) == []  # the same command can run again into it
    monkeypatch.undo()
    assert headless.main([*TINY, "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted(headless.OUTPUTS)


@pytest.mark.parametrize("command", [
    ["run", "--out", "{tmp}/run"],
    ["train", "--motion", "joint", "--out", "{tmp}/p.json.gz"],
    ["fig2", "--quick", "--out", "{tmp}/fig2"],
])
def test_ctrl_c_while_a_command_starts_is_one_line(tmp_path, command):
    """Interrupted while it imports numpy, pandas and scipy (PYTHONPROFILEIMPORTTIME
    says when: a line as each import ends), before its own handler is installed."""
    argv = [a.replace("{tmp}", str(tmp_path)) for a in command]
    process = subprocess.Popen([str(SCRIPT), *argv], preexec_fn=own_group,
                               stderr=subprocess.PIPE, text=True, cwd=ROOT,
                               env={**os.environ, "PYTHONPROFILEIMPORTTIME": "1"})
    lines = []
    with killed_at_the_end(process):
        for line in process.stderr:
            lines.append(line)
            if line.startswith("import time:") and line.split("|")[-1].strip() == "numpy":
                os.killpg(process.pid, signal.SIGINT)
                break
        lines += process.stderr.read().splitlines(keepends=True)
        status = process.wait(timeout=60)
    said = [line for line in lines if not line.startswith("import time:")]
    err = "".join(said)
    assert status == 130, err
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err
    assert err.strip().startswith(f"experiment.sh {argv[0]}: interrupted"), err
    assert [p for p in tmp_path.rglob("*") if p.is_file()] == []


def test_a_policy_of_another_setting_runs_with_one_warning(tmp_path, capsys):
    small = RunConfig().with_world(width=12, height=10, n_predators=4, n_evaders=2,
                                   max_ticks=40)
    path = tmp_path / "small.json.gz"
    train(small, "joint", episodes=1, seed=0).policy.save(path)
    run = ["--motion", "joint", "--policy", str(path), "--seed", "3", "--ticks", "40"]
    assert headless.main(run) == 0
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert err.startswith(f"experiment.sh run: warning: the joint policy {path} was trained "
                          "in another setting (--width 12, here 36; --height 10, here 25; "
                          "--predators 4, here 10; --evaders 2, here 4; ")
    assert err.rstrip().endswith("); using it anyway")
    assert headless.main([*run, "--width", "12", "--height", "10", "--predators", "4",
                          "--evaders", "2"]) == 0
    assert capsys.readouterr().err == ""  # the tick limit is no part of the setting
    random_teams = replace(small, coordinator=replace(small.coordinator, strategy="random"))
    train(random_teams, "joint", episodes=1, seed=0).policy.save(path)
    assert headless.main([*run, "--width", "12", "--height", "10", "--predators", "4",
                          "--evaders", "2"]) == 0
    assert capsys.readouterr().err == (
        f"experiment.sh run: warning: the joint policy {path} was trained in another "
        "setting (--strategy random, here association); using it anyway\n")


def test_an_interrupt_after_the_outputs_are_written_says_they_are(tmp_path, monkeypatch,
                                                                  capsys):
    """Ctrl-C in the last line's print, after write_outputs returned: the three files are
    complete, and the line says so (it said "no summary, nothing written")."""
    out = tmp_path / "ep"
    real_print = print

    def print_or_stop(*args, **kwargs):
        if args and "trajectory" in str(args[0]):  # the closing line of a finished run
            raise KeyboardInterrupt
        real_print(*args, **kwargs)

    monkeypatch.setattr(headless, "print", print_or_stop, raising=False)
    assert headless.main([*TINY, "--out", str(out)]) == 130
    err = capsys.readouterr().err
    assert "interrupted after the episode and its outputs" in err and "complete" in err
    assert sorted(p.name for p in out.iterdir()) == sorted(headless.OUTPUTS)
