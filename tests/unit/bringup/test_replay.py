"""replay.sh's core: a bag (or a headless episode log) as GIF, PNG and summary, no ROS.

The bag here is what the graph would have recorded for a seeded headless episode (map,
run_config, world states, teams, captures, every robot's observation and action), so
its replayed summary must equal the headless summary under ``comparable``.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest
from bag_helpers import PROTOCOL, Builder, drop_field

from pursuit_bringup.bag_io import LATCHED, BagWriter, build_typestore, pursuit_msg_dir
from pursuit_bringup.bag_summary import summary_from_bag
from pursuit_bringup.episode import HeadlessEpisode
from pursuit_bringup.episode_anim import frame_indices, gif_frame_count
from pursuit_bringup.replay import main
from pursuit_bringup.run_config import RunConfig
from pursuit_sim.summary import comparable

pytestmark = pytest.mark.unit

CONFIG = RunConfig().with_world(width=12, height=10, n_predators=4, n_evaders=2,
                                evader_types=(1, 2), obstacle_ratio=0.1, max_ticks=80, seed=3)


@pytest.fixture(scope="module")
def episode() -> HeadlessEpisode:
    run = HeadlessEpisode(CONFIG)
    run.trace = []
    run.run()
    assert run.metrics.captures, "the fixture episode should capture something"
    return run


def record(run: HeadlessEpisode, path: Path, ticks: int | None = None,
           drops=lambda k, node: 0, typestore=None) -> Path:
    """The bag the recorder would have written for ``run`` (its first ``ticks`` states);
    ``drops(k, node)``: the count of dropped messages the node's message of tick k
    carries (node: a robot id, or "coordinator")."""
    log, p = run.log, "/pursuit"
    states = len(log.predator_cells) if ticks is None else ticks
    with BagWriter(path, typestore=typestore) as bag:
        b, t = Builder(bag.typestore), bag.typestore.types
        stamp = iter(range(1_000_000, 10**12, 1_000_000))

        def put(topic, msgtype, message, offered=PROTOCOL):
            bag.write_message(f"{p}/{topic}", msgtype, message, next(stamp), [offered])

        put("map", "nav_msgs/msg/OccupancyGrid", b.occupancy(log), LATCHED)
        put("run_config", "std_msgs/msg/String",
            t["std_msgs/msg/String"](data=json.dumps(CONFIG.published())), LATCHED)
        for k in range(states):
            put("world_state", "pursuit_msgs/msg/WorldState", b.world_state(log, k))
            if k >= len(run.trace):
                continue
            step = run.trace[k]
            for i in range(CONFIG.world.n_predators):
                seen = [t["pursuit_msgs/msg/EvaderState"](
                    id=s.evader_id, type=s.evader_type, cell=b.cell(s.cell, log.width))
                    for s in step["sightings"].get(i, [])]
                put(f"predator_{i}/observation", "pursuit_msgs/msg/Observation",
                    t["pursuit_msgs/msg/Observation"](header=b.header(k), tick=k,
                                                      predator_id=i, evaders=seen))
                kind = t["pursuit_msgs/msg/PredatorAction"]
                put(f"predator_{i}/action", "pursuit_msgs/msg/PredatorAction", kind(
                    header=b.header(k), tick=k, predator_id=i,
                    action=step["actions"].get(i, 0), has_target=False,
                    target=b.cell(0, log.width), team_evader_id=-1, partial_input=False,
                    **drop_field(kind, drops(k, i))))
            put("teams", "pursuit_msgs/msg/TeamAssignmentArray",
                b.teams(log, k, drops(k, "coordinator")))
            for c in (c for c in log.captures if c["tick"] == k + 1):
                put("captures", "pursuit_msgs/msg/CaptureEvent", b.capture(log, c))
    return path


def run_main(argv, capsys) -> tuple[int, str, str]:
    status = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def one_line_error(err: str) -> str:
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def test_summary_from_the_bag_equals_the_runs_summary(episode, tmp_path):
    bag = record(episode, tmp_path / "bag")
    summary = summary_from_bag(bag)
    assert comparable(summary) == comparable(json.loads(json.dumps(episode.summary())))
    assert summary["missed_actions"] == 0 and summary["dropped_messages"] is None
    assert summary["dropped_by_nodes"] == {}  # the nodes' own counts ride in the bag
    # The world's fault counters are not in a bag either: unknown, not "none" ({}, []).
    assert summary["faults"] is None and summary["fault_events"] is None
    assert "interrupted" not in summary


def test_the_nodes_own_drop_counts_come_from_their_recorded_messages(episode, tmp_path):
    """The highest count each node's actions (or teams) carried, as the world keeps them;
    robots that dropped nothing are left out."""
    def drops(k, node):
        return {"coordinator": 1, 2: k}.get(node, 0) if k < 5 else (7 if node == 2 else 0)
    summary = summary_from_bag(record(episode, tmp_path / "bag", drops=drops))
    assert summary["dropped_by_nodes"] == {"coordinator": 1, "predator_2": 7}
    assert comparable(summary) == comparable(json.loads(json.dumps(episode.summary())))


def test_drop_counts_of_messages_the_world_refuses_are_not_taken(episode, tmp_path):
    """An action naming another robot than its topic's carries a count the world never
    takes (it drops the message as invalid): nor does the bag's summary."""
    bag = record(episode, tmp_path / "bag", drops=lambda k, node: 1 if node == 0 else 0)
    with BagWriter(tmp_path / "with_foreign") as out:
        for topic, msgtype, message, stamp, offered in _messages(bag):
            out.write_message(topic, msgtype, message, stamp, offered)
            if topic.endswith("predator_0/action") and message.tick == 3:
                foreign = copy.copy(message)
                foreign.predator_id, foreign.dropped_messages = 1, 99
                out.write_message(topic, msgtype, foreign, stamp + 1, offered)
    summary = summary_from_bag(tmp_path / "with_foreign")
    assert summary["dropped_by_nodes"] == {"predator_0": 1}


def _messages(path: Path):
    """(topic, type, message, stamp, offered QoS) of every message of the bag at
    ``path``, in time order (to copy it with changes)."""
    from rosbags.rosbag2 import Reader

    from pursuit_bringup.bag_io import reader_typestore

    with Reader(path) as reader:
        store = reader_typestore(reader.connections)
        for conn, stamp, raw in reader.messages():
            yield (conn.topic, conn.msgtype, store.deserialize_cdr(raw, conn.msgtype), stamp,
                   list(conn.ext.offered_qos_profiles))


def test_a_bag_of_messages_without_drop_counts_gives_none(episode, tmp_path):
    """A bag recorded before actions and teams carried the counts: unknown (null), not
    none ({}); the rest of the summary as before."""
    old = tmp_path / "msg"
    old.mkdir()
    for path in pursuit_msg_dir().glob("*.msg"):
        lines = path.read_text().splitlines(keepends=True)  # comment lines may stay
        (old / path.name).write_text("".join(
            line for line in lines if not line.startswith("uint32 dropped_messages")))
    assert "dropped_messages" not in (old / "PredatorAction.msg").read_text()
    summary = summary_from_bag(record(episode, tmp_path / "bag",
                                      typestore=build_typestore(old)))
    assert summary["dropped_by_nodes"] is None
    assert comparable(summary) == comparable(json.loads(json.dumps(episode.summary())))


def test_a_bag_the_world_ended_early_gives_an_interrupted_summary(tmp_path):
    """Ctrl-C: the world ends the episode at a tick boundary with a final state before
    the m-th capture or the tick limit; the summary recomputed from such a bag says
    so, as the world's own does, and is otherwise the record of the ticks played."""
    run = HeadlessEpisode(CONFIG)
    run.trace = []
    for _ in range(7):
        run.step()
    assert not run.done
    summary = summary_from_bag(record(run, tmp_path / "bag"))
    assert summary["interrupted"] is True and summary["ticks"] == 7
    assert summary["censored"] is False and summary["capture_time"] is None
    world = {**json.loads(json.dumps(run.summary())), "interrupted": True}
    assert comparable(summary) == comparable(world)


def test_cli_gif_one_frame_per_tick_png_and_summary(episode, tmp_path, capsys):
    bag = record(episode, tmp_path / "bag")
    gif, png = tmp_path / "out" / "a.gif", tmp_path / "out" / "a.png"
    status, out, err = run_main([bag, "--gif", gif, "--png", png, "--summary"], capsys)
    assert status == 0, err
    ticks = episode.metrics.ticks
    assert gif_frame_count(gif) == ticks + 1  # tick 0 .. the final state
    assert png.stat().st_size > 10_000
    assert comparable(json.loads(out)) == comparable(json.loads(json.dumps(episode.summary())))


def test_stride_draws_every_nth_tick_and_the_last(episode, tmp_path, capsys):
    bag = record(episode, tmp_path / "bag")
    status, _, err = run_main([bag, "--gif", tmp_path / "s.gif", "--stride", 5], capsys)
    assert status == 0, err
    n = episode.metrics.ticks + 1
    assert gif_frame_count(tmp_path / "s.gif") == len(range(0, n, 5)) + ((n - 1) % 5 != 0)
    assert frame_indices(11, 5) == [0, 5, 10] and frame_indices(12, 5) == [0, 5, 10, 11]
    with pytest.raises(ValueError):
        frame_indices(3, 0)


def test_a_gif_reports_progress_frame_by_frame(episode, tmp_path):
    from pursuit_bringup.episode_anim import animate_episode

    calls: list[int] = []
    frames = animate_episode(episode.log, tmp_path / "p.gif", stride=3, progress=calls.append)
    assert calls == [1] * frames and frames == gif_frame_count(tmp_path / "p.gif")


def test_headless_episode_log_gets_the_same_renderer(episode, tmp_path, capsys):
    out = tmp_path / "headless"
    out.mkdir()
    (out / "episode.json").write_text(json.dumps(episode.log.to_dict()))
    for run in (out, out / "episode.json"):
        status, _, err = run_main([run, "--gif", tmp_path / "h.gif", "--png",
                                   tmp_path / "h.png"], capsys)
        assert status == 0, err
        assert gif_frame_count(tmp_path / "h.gif") == episode.metrics.ticks + 1
    status, _, err = run_main([out, "--summary"], capsys)
    assert status == 1 and "--summary needs a bag" in one_line_error(err)


def test_unfinished_bag_draws_but_has_no_summary(episode, tmp_path, capsys):
    bag = record(episode, tmp_path / "bag", ticks=6)
    status, _, err = run_main([bag, "--gif", tmp_path / "u.gif"], capsys)
    assert status == 0 and gif_frame_count(tmp_path / "u.gif") == 6, err
    status, _, err = run_main([bag, "--summary"], capsys)
    assert status == 1 and "did not finish" in one_line_error(err)


@pytest.mark.parametrize("keep", [0.2, 0.5, 0.9])
def test_truncated_bag_is_one_line(episode, tmp_path, capsys, keep):
    bag = record(episode, tmp_path / "bag")
    mcap = next(bag.glob("*.mcap"))
    data = mcap.read_bytes()
    mcap.write_bytes(data[:int(len(data) * keep)])
    status, _, err = run_main([bag, "--gif", tmp_path / "t.gif", "--summary"], capsys)
    assert status == 1
    assert "unreadable bag" in one_line_error(err) or "truncated" in err
    assert not (tmp_path / "t.gif").exists()


def test_missing_foreign_and_bad_input_are_one_line(tmp_path, capsys):
    status, _, err = run_main([tmp_path / "nothing", "--summary"], capsys)
    assert status == 1 and "no such bag" in one_line_error(err)
    with BagWriter(tmp_path / "foreign") as bag:
        bag.write_message("/chatter", "std_msgs/msg/String",
                          bag.typestore.types["std_msgs/msg/String"](data="hi"), 5)
    status, _, err = run_main([tmp_path / "foreign", "--gif", tmp_path / "f.gif"], capsys)
    assert status == 1 and "no pursuit topics" in one_line_error(err)
    (tmp_path / "bad.json").write_text(json.dumps({"width": 3}))
    status, _, err = run_main([tmp_path / "bad.json", "--png", tmp_path / "b.png"], capsys)
    assert status == 1 and "not an episode log" in one_line_error(err)
    status, _, err = run_main([tmp_path / "bad.json"], capsys)
    assert status == 2 and "nothing to do" in one_line_error(err)
    with pytest.raises(SystemExit) as exit_info:
        main([str(tmp_path / "bad.json"), "--gif", "x.gif", "--stride", "0"])
    assert exit_info.value.code == 2
    assert "--stride" in one_line_error(capsys.readouterr().err)


def test_outputs_named_for_another_format_or_one_file_are_refused_first(tmp_path, capsys):
    (tmp_path / "ep.json").write_text("{}")  # never read: the outputs are refused before
    for args, words in ((["--png", tmp_path / "x.jpg"], "must end in .png"),
                        (["--gif", tmp_path], "must end in .gif"),
                        (["--gif", tmp_path / "a.gif", "--png", tmp_path / "a.gif"],
                         "must end in .png")):  # one path for both: the PNG's is refused
        status, _, err = run_main([tmp_path / "ep.json", *args], capsys)
        assert status == 2 and words in one_line_error(err)
    (tmp_path / "d.png").mkdir()
    status, _, err = run_main([tmp_path / "ep.json", "--png", tmp_path / "d.png"], capsys)
    assert status == 2 and "is a folder" in one_line_error(err)


def test_a_bag_of_other_messages_is_one_line(episode, tmp_path, capsys, monkeypatch):
    from pursuit_bringup import bag_episode

    def stale(*_args, **_kwargs):  # as reading a bag of an older WorldState does
        raise AttributeError("'WorldState' object has no attribute 'evaders'")

    monkeypatch.setattr(bag_episode, "episode_log_from_bag", stale)
    bag = tmp_path / "bag"
    (bag).mkdir()
    (bag / "metadata.yaml").write_text("rosbag2_bagfile_information: {}\n")
    status, _, err = run_main([bag, "--png", tmp_path / "x.png"], capsys)
    assert status == 1 and "not a pursuit of this stack's messages" in one_line_error(err)


def blocked_move(episode: HeadlessEpisode) -> tuple[int, int, int]:
    """(tick, robot, action): a robot beside an obstacle, and the move into it."""
    w, h = CONFIG.world.width, CONFIG.world.height
    blocked = np.asarray(episode.log.blocked)
    for k, step in enumerate(episode.trace):
        for i in step["online"]:
            x, y = episode.log.predator_cells[k][i] % w, episode.log.predator_cells[k][i] // w
            for action, (dx, dy) in ((1, (0, 1)), (2, (1, 0)), (3, (0, -1)), (4, (-1, 0))):
                if blocked[(y + dy) % h, (x + dx) % w]:
                    return k, i, action
    raise AssertionError("no robot of the fixture ever stands beside an obstacle")


def test_invalid_actions_are_recounted(episode, tmp_path):
    """A recorded move into an obstacle counts as the world counts it (judged against the
    recorded cell of that tick)."""
    k, i, action = blocked_move(episode)
    actions = episode.trace[k]["actions"]
    original = actions.get(i)
    actions[i] = action
    try:
        summary = summary_from_bag(record(episode, tmp_path / "bag"))
    finally:
        actions[i] = original
    assert summary["invalid_actions"] == episode.summary()["invalid_actions"] + 1


def test_a_robot_rejoins_at_the_first_state_that_shows_it_online_again():
    from types import SimpleNamespace as S

    from pursuit_bringup.bag_summary import _rejoin_ticks

    def state(*online):
        return S(predators=[S(id=i, online=up) for i, up in enumerate(online)])
    states = [state(True, True), state(True, False), state(True, False), state(True, True),
              state(False, True), state(True, True)]
    assert _rejoin_ticks(states) == {1: [3], 0: [5]}
