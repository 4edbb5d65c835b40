"""History counters, Cre and Pro updates, persistence and corrupt-file handling."""

import json
import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pursuit_coordinator.attributes import Team
from pursuit_coordinator.cases import Case
from pursuit_coordinator.history import FORMAT, VERSION, History, HistoryFileError
from pursuit_coordinator.params import CoordinatorParams

pytestmark = pytest.mark.unit


def _team(evader_id=7, members=(1, 2), tick=0):
    return Team(evader_id, len(members), tuple(members), "association", "r", 0.5, 0.7, tick)


def test_fresh_pair_defaults():
    history = History()
    record = history.record(1, 7)
    assert (record.successes, record.failures, record.hunts) == (0, 0, 0)
    assert history.credibility(1, 7) == pytest.approx(0.7)
    assert history.capture_probability(1, 7, 100) == 0.0
    assert history.time_factor(7, 100) == 0.0  # never captured: no actual effect
    assert history.last_capture(7) is None


def test_team_formed_counts_hunts():
    history = History()
    history.on_team_formed(_team(7, (1, 2)))
    history.on_team_formed(_team(8, (1,)))
    assert history.record(1, 7).hunts == 1 and history.record(1, 8).hunts == 1
    assert history.hunts_all(1) == 2 and history.hunts_all(2) == 1


def test_capture_updates_cre_successes_and_t0():
    history = History()
    team = _team(7, (1, 2))
    history.on_team_formed(team)
    history.on_capture(team, 40)
    assert history.credibility(1, 7) == pytest.approx(0.7 + 0.1 * 0.3)
    assert history.record(2, 7).successes == 1
    assert history.last_capture(7) == 40
    assert history.credibility(1, 8) == pytest.approx(0.7)  # other evaders untouched


def test_failure_updates_cre_for_given_members():
    history = History()
    team = _team(7, (1, 2))
    history.on_failure(team, [2])
    assert history.credibility(2, 7) == pytest.approx(0.7 - 0.2 * 0.7)
    assert history.credibility(1, 7) == pytest.approx(0.7)
    history.on_failure(team)
    assert history.record(2, 7).failures == 2 and history.record(1, 7).failures == 1


def test_cre_is_clipped():
    history = History()
    team = _team(7, (1,))
    for _ in range(200):
        history.on_capture(team, 1)
    assert history.credibility(1, 7) == pytest.approx(0.99)
    for _ in range(200):
        history.on_failure(team)
    assert history.credibility(1, 7) == pytest.approx(0.1)


@given(st.lists(st.booleans(), max_size=60))
def test_cre_stays_in_range_for_any_event_sequence(events):
    history = History()
    team = _team(7, (1,))
    for captured in events:
        (history.on_capture(team, 0) if captured else history.on_failure(team))
        assert 0.1 <= history.credibility(1, 7) <= 0.99


def test_capture_probability_formula_and_decay():
    params = CoordinatorParams(effect_ticks=100)
    history = History(params)
    for evader_id in (7, 7, 7, 8):  # C_a(1) = 4, C_s(1, 7) = 2
        history.on_team_formed(_team(evader_id, (1,)))
    history.on_capture(_team(7, (1,)), 10)
    history.on_capture(_team(7, (1,)), 20)
    assert history.capture_probability(1, 7, 20) == pytest.approx(0.5)
    assert history.capture_probability(1, 7, 45) == pytest.approx(0.5 * 0.75)
    assert history.capture_probability(1, 7, 120) == pytest.approx(0.0)
    assert history.capture_probability(1, 7, 500) == 0.0
    assert history.capture_probability(2, 7, 20) == 0.0


def test_clock_continues_across_episodes():
    history = History(CoordinatorParams(effect_ticks=100))
    team = _team(7, (1,))
    history.on_team_formed(team)
    history.on_capture(team, 90)
    history.end_episode(99)  # next episode starts at absolute tick 100
    assert history.time_factor(7, 0) == pytest.approx(1 - 10 / 100)
    assert history.time_factor(7, 95) == 0.0


def _rich_history():
    history = History()
    a, b = _team(7, (1, 2)), _team(8, (2, 3, 4))
    history.on_team_formed(a)
    history.on_team_formed(b)
    history.on_capture(a, 12)
    history.on_failure(b, [3])
    history.add_penalty(4, 10.0)
    history.end_episode(30)
    history.case_base.add(Case(3, (2.0, 3.0, 100.0), (0, 1, 3), True, 44))
    return history


def test_persistence_round_trip(tmp_path):
    path = tmp_path / "history.json"
    history = _rich_history()
    history.save(path)
    document = json.loads(path.read_text())
    assert document["format"] == FORMAT and document["version"] == VERSION
    result = History.load(path)
    assert result.warning is None and result.moved_to is None
    assert result.history.to_dict() == history.to_dict()
    assert result.history.case_base.cases == history.case_base.cases
    assert result.history.capture_probability(1, 7, 0) == history.capture_probability(1, 7, 0)
    assert [p.name for p in tmp_path.iterdir()] == ["history.json"]  # no temp file left


@settings(max_examples=30, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    st.lists(
        st.tuples(
            st.integers(0, 9), st.integers(0, 4), st.sampled_from("fcx"), st.integers(0, 999)
        ),
        max_size=40,
    )
)
def test_round_trip_any_history(tmp_path, events):
    history = History()
    for pid, eid, kind, tick in events:
        team = _team(eid, (pid,), tick)
        if kind == "f":
            history.on_team_formed(team)
        elif kind == "c":
            history.on_capture(team, tick)
        else:
            history.on_failure(team)
    path = tmp_path / "h.json"
    history.save(path)
    assert History.load(path).history.to_dict() == history.to_dict()


def test_missing_file_gives_fresh_history(tmp_path):
    result = History.load(tmp_path / "absent.json")
    assert result.warning is None and result.history.to_dict() == History().to_dict()


def test_save_replaces_atomically(tmp_path, monkeypatch):
    path = tmp_path / "history.json"
    History().save(path)
    before = path.read_text()

    def boom(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(OSError, match="disk full"):
        _rich_history().save(path)
    assert path.read_text() == before
    assert [p.name for p in tmp_path.iterdir()] == ["history.json"]


def _valid_document():
    return _rich_history().to_dict()


def _mutate(key, value):
    document = _valid_document()
    document[key] = value
    return json.dumps(document)


CORRUPT = {
    "bad_json": ("{not json", "bad JSON"),
    "binary": (b"\xff\xfe\x00garbage", "not UTF-8"),
    "foreign": (json.dumps({"format": "rosbag", "version": 1}), "foreign file"),
    "list": ("[1, 2, 3]", "foreign file"),
    "version": (_mutate("version", 99), "unsupported version 99"),
    "pairs_type": (_mutate("pairs", {"x": 1}), "pairs is dict"),
    "negative": (_mutate("clock_offset", -4), "clock_offset -4"),
    "nan": ('{"format": "pursuit_coordinator.history", "version": NaN}', "non-finite"),
}


@pytest.mark.parametrize("case", sorted(CORRUPT))
def test_corrupt_file_is_set_aside_with_one_line(tmp_path, case):
    content, reason = CORRUPT[case]
    path = tmp_path / "history.json"
    (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    result = History.load(path)
    assert result.warning is not None and "\n" not in result.warning
    assert reason in result.warning and "history.json.corrupt-1" in result.warning
    assert result.moved_to == tmp_path / "history.json.corrupt-1"
    assert not path.exists()
    raw = result.moved_to.read_bytes()
    assert raw == (content if isinstance(content, bytes) else content.encode())
    assert result.history.to_dict() == History().to_dict()


def test_wrong_field_types_are_corrupt(tmp_path):
    document = _valid_document()
    document["pairs"][0]["credibility"] = "high"
    path = tmp_path / "h.json"
    path.write_text(json.dumps(document))
    assert "pairs.credibility 'high'" in History.load(path).warning
    document = _valid_document()
    document["cbr_cases"][0]["pattern"] = [0, -1]
    path.write_text(json.dumps(document))
    assert "pattern rank" in History.load(path).warning


def test_second_corrupt_file_gets_next_number_and_strict_raises(tmp_path):
    path = tmp_path / "history.json"
    path.write_text("garbage")
    History.load(path)
    path.write_text("more garbage")
    with pytest.raises(HistoryFileError) as info:
        History.load(path, strict=True)
    assert "corrupt-2" in str(info.value) and "\n" not in str(info.value)
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "history.json.corrupt-1", "history.json.corrupt-2",
    ]


def test_unreadable_path_raises_without_moving(tmp_path):
    path = tmp_path / "history.json"
    path.mkdir()
    with pytest.raises(HistoryFileError, match="unreadable"):
        History.load(path)
    assert path.is_dir()


def test_credibility_outside_new_clip_is_clipped_on_load(tmp_path):
    document = _valid_document()
    document["pairs"][0]["credibility"] = 1.0
    path = tmp_path / "h.json"
    path.write_text(json.dumps(document))
    history = History.load(path).history
    pair = document["pairs"][0]
    assert history.credibility(pair["predator"], pair["evader"]) == pytest.approx(0.99)
