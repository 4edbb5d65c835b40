"""bag_io: rosbags round trips of pursuit_msgs, QoS records, one-line errors, settings."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest
from bag_helpers import PROTOCOL, Builder, plain, small_log
from rosbags.interfaces import QosDurability, QosReliability
from ruamel.yaml import YAML

from pursuit_bringup.bag_io import (
    LATCHED,
    BagError,
    BagWriter,
    RecorderSettings,
    SettingsError,
    bag_topics,
    build_typestore,
    normalise_prefix,
    pursuit_msg_dir,
    qos,
    read_bag,
    under_prefix,
)

pytestmark = pytest.mark.unit

WS = "pursuit_msgs/msg/WorldState"


@pytest.fixture(scope="module")
def store():
    return build_typestore()


def sample_messages(store) -> dict[str, tuple[str, object]]:
    """One message of each kind the graph publishes, keyed by topic."""
    b, t, log = Builder(store), store.types, small_log()
    sighting = t["pursuit_msgs/msg/Sighting"](evader_id=1, evader_type=2,
                                              cell=b.cell(13, 5), tick=2)
    attrs = t["pursuit_msgs/msg/EvaderAttributes"](
        evader_id=1, evader_type=2, force=0.25, cab=0.5, eligibility=0.75, path_length=3,
        cost=2.5, busy=True)
    action = t["pursuit_msgs/msg/PredatorAction"](
        header=b.header(2), tick=2, predator_id=0, action=1, has_target=True,
        target=b.cell(8, 5), team_evader_id=1, partial_input=False, dropped_messages=4)
    observation = t["pursuit_msgs/msg/Observation"](
        header=b.header(2), tick=2, predator_id=0,
        evaders=[t["pursuit_msgs/msg/EvaderState"](id=1, type=2, cell=b.cell(13, 5))])
    return {
        "/pursuit/map": ("nav_msgs/msg/OccupancyGrid", b.occupancy(log)),
        "/pursuit/world_state": (WS, b.world_state(log, 3)),
        "/pursuit/teams": ("pursuit_msgs/msg/TeamAssignmentArray", b.teams(log, 2)),
        "/pursuit/captures": ("pursuit_msgs/msg/CaptureEvent", b.capture(log, log.captures[0])),
        "/pursuit/sightings": ("pursuit_msgs/msg/SightingArray",
                               t["pursuit_msgs/msg/SightingArray"](
                                   header=b.header(2), tick=2, predator_id=0,
                                   sightings=[sighting])),
        "/pursuit/attributes": ("pursuit_msgs/msg/AttributeArray",
                                t["pursuit_msgs/msg/AttributeArray"](
                                    header=b.header(2), tick=2, predator_id=0,
                                    attributes=[attrs])),
        "/pursuit/predator_0/observation": ("pursuit_msgs/msg/Observation", observation),
        "/pursuit/predator_0/action": ("pursuit_msgs/msg/PredatorAction", action),
    }


def write_samples(store, path, storage="mcap"):
    messages = sample_messages(store)
    with BagWriter(path, storage, store) as bag:
        for n, (topic, (msgtype, msg)) in enumerate(messages.items()):
            latched = topic.endswith("/map")
            bag.write_message(topic, msgtype, msg, 1000 + n, [LATCHED if latched else PROTOCOL])
    return messages


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_round_trip_gives_back_every_message(store, tmp_path, storage):
    sent = write_samples(store, tmp_path / "bag", storage)
    got = read_bag(tmp_path / "bag")
    assert set(got) == set(sent)
    for topic, (_, msg) in sent.items():
        assert [plain(m) for _, m in got[topic]] == [plain(msg)], topic


def test_metadata_is_version_9_with_offered_qos(store, tmp_path):
    write_samples(store, tmp_path / "bag")
    meta = YAML(typ="safe").load((tmp_path / "bag" / "metadata.yaml").read_text())
    info = meta["rosbag2_bagfile_information"]
    assert info["version"] == 9 and info["storage_identifier"] == "mcap"
    topics = bag_topics(tmp_path / "bag")
    assert topics["/pursuit/map"].latched
    assert topics["/pursuit/map"].qos[0].reliability == QosReliability.RELIABLE
    assert not topics["/pursuit/world_state"].latched
    assert topics["/pursuit/world_state"].count == 1


def test_definitions_travel_inside_the_bag(store, tmp_path):
    """A reader without share/pursuit_msgs still decodes: the bag carries its types."""
    write_samples(store, tmp_path / "bag")
    from rosbags.rosbag2 import Reader

    with Reader(tmp_path / "bag") as reader:
        (conn,) = [c for c in reader.connections if c.msgtype == WS]
        assert "MSG: pursuit_msgs/PredatorState" in conn.msgdef.data
        assert conn.digest == store.hash_rihs01(WS)


def test_bag_appears_only_when_closed(store, tmp_path):
    bag = BagWriter(tmp_path / "bag", typestore=store)
    bag.write_message("/pursuit/world_state", WS, sample_messages(store)["/pursuit/world_state"][1],
                      1)
    assert not (tmp_path / "bag").exists()
    bag.close()
    assert (tmp_path / "bag" / "metadata.yaml").is_file()
    assert sorted(os.listdir(tmp_path)) == ["bag"]


def test_abort_leaves_nothing(store, tmp_path):
    with pytest.raises(RuntimeError), BagWriter(tmp_path / "bag", typestore=store):
        raise RuntimeError("boom")
    assert os.listdir(tmp_path) == []


def test_writer_refuses_an_existing_path_and_unknown_types(store, tmp_path):
    (tmp_path / "old").mkdir()
    with pytest.raises(BagError, match="already exists"):
        BagWriter(tmp_path / "old", typestore=store)
    with BagWriter(tmp_path / "bag", typestore=store) as bag, \
            pytest.raises(BagError, match="no message definition"):
        bag.add_topic("/pursuit/x", "nope_msgs/msg/Nothing")


def assert_one_line_error(path, match):
    with pytest.raises(BagError, match=match) as info:
        read_bag(path)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("keep", [0.0, 0.3, 0.6, 0.95])
def test_truncated_bag_is_one_line_error(store, tmp_path, keep):
    write_samples(store, tmp_path / "bag")
    mcap = tmp_path / "bag" / "bag.mcap"
    data = mcap.read_bytes()
    mcap.write_bytes(data[:int(len(data) * keep)])
    assert_one_line_error(tmp_path / "bag", "unreadable bag|truncated")


def test_not_a_bag_missing_or_foreign_is_one_line_error(store, tmp_path):
    (tmp_path / "plain").mkdir()
    (tmp_path / "plain" / "notes.txt").write_text("hello")
    assert_one_line_error(tmp_path / "plain", "no metadata.yaml")
    assert_one_line_error(tmp_path / "missing", "no such bag")
    with BagWriter(tmp_path / "foreign", typestore=store) as bag:
        msg = store.types["std_msgs/msg/String"](data="hi")
        bag.write_message("/chatter", "std_msgs/msg/String", msg, 5)
    assert_one_line_error(tmp_path / "foreign", "no pursuit topics")
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "metadata.yaml").write_text("rosbag2_bagfile_information: {}\n")
    assert_one_line_error(tmp_path / "bad", "unreadable bag")


def test_qos_from_plain_values():
    q = qos("RELIABLE", "transient_local", depth=1, deadline_ns=1_500_000_000)
    assert q.durability == QosDurability.TRANSIENT_LOCAL and q.depth == 1
    assert (q.deadline.sec, q.deadline.nsec) == (1, 500_000_000)
    assert qos(2, 2).reliability == QosReliability.BEST_EFFORT  # rmw numbers work too
    assert qos().lifespan == (9223372036, 854775807)  # rmw's infinite, as rosbag2 writes it
    with pytest.raises(ValueError, match="QosReliability"):
        qos("sometimes")


def test_settings_accept_defaults_and_integer_seconds(tmp_path):
    s = RecorderSettings.from_values({"output": str(tmp_path / "bag"), "discovery_period": 1,
                                      "prefix": "pursuit/"})
    assert s.prefix == "/pursuit" and s.discovery_period == 1.0 and s.storage == "mcap"
    assert s.stop_on_finish is True and s.finish_grace == 0.5


@pytest.mark.parametrize("values, match", [
    ({"output": "  "}, "output: required"),
    ({"storage": "zip"}, "storage: must be one of mcap, sqlite3"),
    ({"discovery_period": 0.0}, "discovery_period: must be > 0"),
    ({"discovery_period": "fast"}, "discovery_period: must be a number"),
    ({"finish_grace": -1}, "finish_grace: must be >= 0"),
    ({"stop_on_finish": "yes"}, "stop_on_finish: must be true or false"),
    ({"prefix": "a b"}, "prefix: not a ROS topic namespace"),
    ({"prefix": 7}, "prefix: must be a string"),
])
def test_settings_reject_bad_values_in_one_line(tmp_path, values, match):
    values = {"output": str(tmp_path / "bag"), **values}
    with pytest.raises(SettingsError, match=match) as info:
        RecorderSettings.from_values(values)
    assert "\n" not in str(info.value)


def test_settings_refuse_an_existing_output(tmp_path):
    with pytest.raises(SettingsError, match="already exists"):
        RecorderSettings.from_values({"output": str(tmp_path)})


def test_prefixes():
    assert normalise_prefix("/pursuit/") == "/pursuit" and normalise_prefix("/") == ""
    assert under_prefix("/pursuit/predator_3/action", "/pursuit")
    assert under_prefix("/pursuit", "/pursuit") and under_prefix("/rosout", "")
    assert not under_prefix("/pursuit2/map", "/pursuit")


def test_installed_pursuit_msgs_match_their_msg_files(store):
    """A stale build (a .msg edited, not rebuilt) would record undecodable bags."""
    for path in sorted(pursuit_msg_dir().glob("*.json")):
        built = json.loads(path.read_text())["type_hashes"][0]["hash_string"]
        assert built == store.hash_rihs01(f"pursuit_msgs/msg/{path.stem}"), (
            f"{path.stem}: installed build differs from its .msg: rebuild pursuit_msgs")


def test_read_bag_can_limit_topics(store, tmp_path):
    write_samples(store, tmp_path / "bag")
    got = read_bag(tmp_path / "bag", ["/pursuit/map"])
    assert list(got) == ["/pursuit/map"]
    sent = Builder(store).occupancy(small_log()).data
    assert np.array_equal(got["/pursuit/map"][0][1].data, sent)
