"""run_pursuit.sh's final lines and exit status (run_report.finish), without a graph."""

from __future__ import annotations

import json

import pytest

from pursuit_bringup.episode import HeadlessEpisode
from pursuit_bringup.run_config import RunConfig
from pursuit_bringup.run_report import STATUS_ENDED_EARLY, STATUS_INTERRUPTED, Ended, finish

pytestmark = pytest.mark.unit

CONFIG = RunConfig().with_world(width=12, height=10, n_predators=2, n_evaders=1, max_ticks=30)


def _summary_after(ticks: int, interrupted: bool) -> dict:
    episode = HeadlessEpisode(CONFIG)
    for _ in range(ticks):
        episode.step()
    summary = episode.summary()
    if interrupted:
        summary["interrupted"] = True
    return summary


@pytest.mark.parametrize("interrupted, status", [(True, STATUS_INTERRUPTED), (False, 0)])
def test_a_world_stopped_by_a_signal_of_its_own_is_an_interrupted_run(tmp_path, capsys,
                                                                       interrupted, status):
    """SIGTERM to the world process (not to the launcher) ends the episode early and the
    world exits 0; the run is still interrupted (130), as reliability.md says."""
    path = tmp_path / "summary.json"
    path.write_text(json.dumps(_summary_after(5, interrupted)))
    assert finish(tmp_path, 0, path, record=False, config=CONFIG, ended=[],
                  interrupted=None) == status
    out = capsys.readouterr()
    if interrupted:
        assert "interrupted (the world was stopped): 5 of 30 ticks" in out.err
        assert "exit status 130" in out.err
    else:
        assert "exit status" not in out.out + out.err


def test_a_dead_robot_replaced_by_hand_is_said_to_have_rejoined(tmp_path, capsys):
    """The launcher's robot process died, and one started by hand with its id took its
    place: the final lines say both (the world's fault events have the rejoin)."""
    summary = _summary_after(30, interrupted=False)
    summary["fault_events"] = [{"tick": 12, "event": "offline", "who": 1, "wall": 1.0},
                               {"tick": 17, "event": "rejoined", "who": 1, "wall": 2.0}]
    path = tmp_path / "summary.json"
    path.write_text(json.dumps(summary))
    ended = [Ended("predator_1", -9, 10), Ended("coordinator", -9, 20)]
    assert finish(tmp_path, 0, path, record=False, config=CONFIG, ended=ended,
                  interrupted=None) == STATUS_ENDED_EARLY
    out = capsys.readouterr().out  # (exit status 3: the run's outputs are whole)
    assert ("ended before the episode: predator_1 died (signal 9) at about tick 10, and a "
            "robot of its id rejoined at tick 17; coordinator died (signal 9) at about tick "
            "20\n") in out, out


def test_a_rejoin_before_the_death_is_not_said_to_replace_it(tmp_path, capsys):
    """Offline under load, back, then dead for good: no robot took its place."""
    summary = _summary_after(30, interrupted=False)
    summary["fault_events"] = [{"tick": 12, "event": "offline", "who": 1, "wall": 1.0},
                               {"tick": 17, "event": "rejoined", "who": 1, "wall": 2.0},
                               {"tick": 25, "event": "offline", "who": 1, "wall": 3.0}]
    summary["offline_predators"] = [1]
    path = tmp_path / "summary.json"
    path.write_text(json.dumps(summary))
    finish(tmp_path, 0, path, record=False, config=CONFIG,
           ended=[Ended("predator_1", -9, 25)], interrupted=None)
    out = capsys.readouterr().out
    assert "predator_1 died (signal 9) at about tick 25\n" in out, out
    assert "rejoined" not in out


class _LingeringWorld:
    """The world after its final state: still running for a few polls (its linger)."""

    name = "world"

    def __init__(self, polls: int):
        self.polls = polls
        self.process = type("Process", (), {"returncode": 0})()

    @property
    def running(self) -> bool:
        self.polls -= 1
        return self.polls >= 0


class _Progress:
    finished, latest_tick = True, 300

    def poll(self, timeout: float = 0.0) -> None:
        pass

    def say(self, text: str) -> None:
        print(text)


def test_a_signal_after_the_episode_ended_changes_nothing(tmp_path):
    """Ctrl-C while the world lingers after a complete episode: the run ended (0), it
    was not interrupted (it said 130 and "interrupted" over a finished episode)."""
    from pursuit_bringup.launch_pursuit import Signals, _watch

    summary_path = tmp_path / "summary.json"
    summary_path.write_text("{}")
    group = type("Group", (), {"members": [_LingeringWorld(polls=3)]})()
    signals = Signals()
    signals(2, None)  # SIGINT
    assert _watch(group, _Progress(), 30.0, signals, [], summary_path) == 0


def test_the_final_line_names_the_nodes_that_dropped_messages(tmp_path, capsys):
    """The world's drops (by reason, summed) and every other node's own count, in the
    summary's order; nothing is said when none dropped any."""
    path = tmp_path / "summary.json"
    summary = _summary_after(30, False)
    path.write_text(json.dumps(summary))
    assert finish(tmp_path, 0, path, record=False, config=CONFIG, ended=[],
                  interrupted=None) == 0
    assert "dropped" not in capsys.readouterr().out
    summary.update(dropped_messages={"invalid": 2, "stale": 1},
                   dropped_by_nodes={"coordinator": 4, "predator_1": 1})
    path.unlink()
    path.write_text(json.dumps(summary))
    assert finish(tmp_path, 0, path, record=False, config=CONFIG, ended=[],
                  interrupted=None) == 0
    out = capsys.readouterr().out
    assert ("messages dropped by world 3, coordinator 4, predator_1 1 (the nodes' logs in "
            "logs/ name the first of each reason)") in out, out
