"""The Fast DDS profile files of the stack, checked statically, and which one a start
takes (env.sh, the scripts): tests/ros/test_fastdds_profiles.py measures the transports
each opens, tests/unit/bringup/test_dds_profiles.py holds the choosing rule to a table.
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

pytestmark = pytest.mark.unit

ROOT = Path(__file__).resolve().parents[1]


# -- the profile files ---------------------------------------------------------------
def _profiles(path: Path) -> ET.Element:
    root = ET.parse(path).getroot()
    for element in root.iter():  # drop the namespace: tags as in the Fast DDS docs
        element.tag = element.tag.split("}")[-1]
    return root


def test_container_profile_is_udp_only_and_keeps_the_heartbeat():
    docker = _profiles(ROOT / "docker" / "fastdds_udp.xml")
    participant = docker.find(".//participant[@is_default_profile='true']")
    assert participant is not None, "no default participant profile"
    assert participant.findtext("rtps/useBuiltinTransports").strip() == "false"
    used = {t.text.strip() for t in participant.findall("rtps/userTransports/transport_id")}
    types = {d.findtext("transport_id").strip(): d.findtext("type").strip()
             for d in docker.findall(".//transport_descriptor")}
    assert used and {types.get(t) for t in used} == {"UDPv4"}, f"transports {used} {types}"
    assert _writers(docker) == _writers(NATIVE), "writer profiles differ"
    named = {w.get("profile_name") for w in NATIVE.findall(".//data_writer")}
    assert {"ros_discovery_info", "/parameter_events", "/rosout"} <= named


NATIVE_PATH = ROOT / "src" / "pursuit_bringup" / "config" / "fastdds.xml"
NATIVE = _profiles(NATIVE_PATH)


def _writers(profiles: ET.Element) -> list[bytes]:
    return [ET.tostring(w) for w in profiles.findall(".//data_writer")]


def test_localhost_profile_sets_writers_only():
    """Under LOCALHOST rmw_fastrtps adds its own transports to a profile's: a participant
    profile in fastdds.xml opened a second set (tests/ros/test_fastdds_profiles.py)."""
    assert NATIVE.find(".//participant") is None
    assert NATIVE.find(".//transport_descriptors") is None
    subnet = _profiles(ROOT / "src" / "pursuit_bringup" / "config" / "fastdds_subnet.xml")
    assert _writers(subnet) == _writers(NATIVE), "writer profiles differ"


@pytest.mark.parametrize("path", ["src/pursuit_bringup/config/fastdds_subnet.xml",
                                  "docker/fastdds_udp.xml"])
def test_static_peers_reach_32_processes_a_host(path):
    """ROS_STATIC_PEERS lists hosts; Fast DDS announces itself to the first
    maxInitialPeersRange participants of each (4 by default): tests/ros/test_multihost.py
    shows a fifth process missed without multicast."""
    profiles = _profiles(ROOT / path)
    participant = profiles.find(".//participant[@is_default_profile='true']")
    assert participant.findtext("rtps/useBuiltinTransports").strip() == "false"
    descriptors = {d.findtext("transport_id").strip(): d
                   for d in profiles.iter("transport_descriptor")}
    used = [descriptors[t.text.strip()]
            for t in participant.findall("rtps/userTransports/transport_id")]
    udp = [d for d in used if d.findtext("type").strip() == "UDPv4"]
    assert len(udp) == 1 and int(udp[0].findtext("maxInitialPeersRange")) == 32
    assert udp[0].find("interfaceWhiteList") is None  # every interface, as the builtin one
    if "docker" not in path:  # the native profile keeps Fast DDS's shared memory too
        assert sorted(d.findtext("type").strip() for d in used) == ["SHM", "UDPv4"]


def test_profile_for_large_graphs_keeps_discovery_on_localhost_with_more_indices():
    many = _profiles(ROOT / "src" / "pursuit_bringup" / "config" / "fastdds_localhost_many.xml")
    participant = many.find(".//participant[@is_default_profile='true']")
    assert participant.findtext("rtps/useBuiltinTransports").strip() == "false"
    descriptors = {d.findtext("transport_id").strip(): d for d in many.iter("transport_descriptor")}
    used = [t.text.strip() for t in participant.findall("rtps/userTransports/transport_id")]
    types = sorted(descriptors[t].findtext("type").strip() for t in used)
    assert types == ["SHM", "UDPv4"]
    udp = next(descriptors[t] for t in used if descriptors[t].findtext("type").strip() == "UDPv4")
    assert int(udp.findtext("maxInitialPeersRange")) > 32  # LOCALHOST's reach in rmw_fastrtps
    assert [a.text.strip() for a in udp.findall("interfaceWhiteList/address")] == ["127.0.0.1"]
    builtin = participant.find("rtps/builtin")
    for locators in ("metatrafficUnicastLocatorList", "initialPeersList"):
        assert [a.text.strip() for a in builtin.findall(f"{locators}/locator/udpv4/address")] \
            == ["127.0.0.1"], locators
    assert builtin.find("metatrafficMulticastLocatorList") is None
    assert _writers(many) == _writers(NATIVE), "writer profiles differ"


def test_transport_probe_counts_only_fast_dds_segments():
    spec = importlib.util.spec_from_file_location("transport_probe",
                                                  ROOT / "docker" / "transport_probe.py")
    probe = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(probe)
    maps = ("7f00-7f01 rw-s 0 00:1a 5 /dev/shm/fastrtps_port7001\n"
            "7f01-7f02 rw-s 0 00:1a 6 /dev/shm/fastrtps_9bb06d5c\n"
            "7f02-7f03 rw-s 0 00:1a 6 /dev/shm/fastrtps_9bb06d5c\n"
            "7f03-7f04 r-xp 0 08:01 7 /usr/lib/libfastrtps.so.2.14\n"
            "7f04-7f05 rw-s 0 00:1a 8 /dev/shm/lttng-ust-wait-6\n")
    assert probe.shared_memory_segments(maps) == ["/dev/shm/fastrtps_9bb06d5c",
                                                  "/dev/shm/fastrtps_port7001"]
    udp = ("  sl  local_address rem_address   st tx_queue rx_queue tr tm->when retrnsmt"
           "   uid  timeout inode ref pointer drops\n"
           "  1: 00000000:1CE9 00000000:0000 07 00000000:00000000 00:00000000 00000000"
           "  0  0 4101 2 0000000000000000 0\n"
           "  2: 0100007F:1CEB 00000000:0000 07 00000000:00000000 00:00000000 00000000"
           "  0  0 4102 2 0000000000000000 0\n")
    targets = ["socket:[4101]", "socket:[4999]", "pipe:[4102]", "/dev/null"]
    assert probe.udp_socket_count(targets, [udp, ""]) == 1  # 4999: a TCP or unix socket


# -- which profile a start takes -------------------------------------------------------
def test_a_real_ros_install_gets_the_stacks_fast_dds_profile(tmp_path):
    """Without env.sh (ROS 2 from apt, the workspace sourced) the scripts still default
    to LOCALHOST discovery (rcl's own default is SUBNET) and point Fast DDS at
    config/fastdds.xml, unless the shell names a profile already."""
    script = (f". {ROOT}/scripts/lib/load_env.sh; "
              "unset FASTDDS_DEFAULT_PROFILES_FILE FASTRTPS_DEFAULT_PROFILES_FILE "
              "ROS_AUTOMATIC_DISCOVERY_RANGE; "
              f"export ROS_DISTRO=jazzy; pursuit_load_env {tmp_path} test; "
              "echo \"$ROS_AUTOMATIC_DISCOVERY_RANGE|$FASTDDS_DEFAULT_PROFILES_FILE|"
              "$FASTRTPS_DEFAULT_PROFILES_FILE\"; "
              "export FASTRTPS_DEFAULT_PROFILES_FILE=/mine.xml; "
              f"pursuit_load_env {tmp_path} test; echo \"$FASTRTPS_DEFAULT_PROFILES_FILE\"")
    result = subprocess.run(["bash", "-c", script], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stderr
    profile = f"{tmp_path}/src/pursuit_bringup/config/fastdds.xml"
    assert result.stdout.splitlines() == [f"LOCALHOST|{profile}|{profile}", "/mine.xml"]


@pytest.mark.parametrize("given, wanted", [("LOCALHOST", "fastdds.xml"),
                                           ("SUBNET", "fastdds_subnet.xml")])
def test_env_sh_picks_the_profile_of_the_discovery_range(given, wanted):
    """env.sh (scripts/setup.sh writes it), sourced by hand, chooses as the scripts do
    (tests/unit/bringup/test_dds_profiles.py holds the rule itself)."""
    if not (ROOT / "env.sh").is_file():
        pytest.skip("no env.sh here (scripts/setup.sh writes it; a real ROS install has none)")
    script = (f"export ROS_AUTOMATIC_DISCOVERY_RANGE={given}; . {ROOT}/env.sh; "
              "echo \"$FASTDDS_DEFAULT_PROFILES_FILE|$FASTRTPS_DEFAULT_PROFILES_FILE\"")
    result = subprocess.run(["env", "-i", f"PATH={os.environ['PATH']}", "bash", "-c", script],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    ours = f"{ROOT}/src/pursuit_bringup/config/{wanted}"
    assert result.stdout.strip().splitlines()[-1] == f"{ours}|{ours}"


def test_setup_writes_an_env_sh_that_takes_the_profile_rule():
    """The heredoc itself (a broken one would pass the test above until setup re-ran)."""
    text = (ROOT / "scripts" / "setup.sh").read_text()
    assert '. "$root/scripts/lib/fastdds_profile.sh"' in text
    assert 'pursuit_fastdds_profile "$root"' in text
