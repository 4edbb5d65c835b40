"""run_pursuit.sh's discovery settings: graphs past LOCALHOST's reach (32 processes), and
the range and Fast DDS profile its processes are given."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from pursuit_bringup.dds_profiles import PROFILE_VARIABLES
from pursuit_bringup.launch_environment import (
    LOCALHOST_REACH,
    discovery_environment,
    process_environment,
    set_environ,
)

pytestmark = pytest.mark.unit

ROOT = Path(__file__).resolve().parents[3]
CONFIG = ROOT / "src" / "pursuit_bringup" / "config"


@pytest.fixture
def localhost(monkeypatch):
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    monkeypatch.setenv("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    for variable in PROFILE_VARIABLES:
        monkeypatch.setenv(variable, str(CONFIG / "fastdds.xml"))
    return monkeypatch


def test_graphs_within_reach_keep_the_environment(localhost):
    assert discovery_environment(ROOT, LOCALHOST_REACH) == ({}, "")


def test_larger_graphs_get_the_localhost_profile_with_more_indices(localhost):
    changes, note = discovery_environment(ROOT, LOCALHOST_REACH + 1)
    profile = CONFIG / "fastdds_localhost_many.xml"
    assert changes == {"ROS_AUTOMATIC_DISCOVERY_RANGE": "SYSTEM_DEFAULT",
                       "FASTDDS_DEFAULT_PROFILES_FILE": str(profile),
                       "FASTRTPS_DEFAULT_PROFILES_FILE": str(profile)}
    assert profile.is_file() and "33 participants" in note


def test_unset_profile_variables_count_as_ours(localhost):
    localhost.delenv("FASTDDS_DEFAULT_PROFILES_FILE")
    assert discovery_environment(ROOT, 63)[0]["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SYSTEM_DEFAULT"


@pytest.mark.parametrize("variable", ["FASTDDS_DEFAULT_PROFILES_FILE",
                                      "FASTRTPS_DEFAULT_PROFILES_FILE"])
def test_a_profile_of_the_users_own_is_left_alone_with_a_warning(localhost, tmp_path,
                                                                  variable):
    """Either variable: Fast DDS 2.14 (Jazzy) reads FASTRTPS_..., 3.x FASTDDS_..."""
    localhost.setenv(variable, str(tmp_path / "mine.xml"))
    changes, note = discovery_environment(ROOT, 63)
    assert changes == {} and note.startswith("warning:") and "mine.xml" in note


def test_an_installed_copy_of_the_stacks_profile_counts_as_ours(localhost):
    installed = "/opt/ws/install/pursuit_bringup/share/pursuit_bringup/config/fastdds.xml"
    for variable in PROFILE_VARIABLES:
        localhost.setenv(variable, installed)
    assert discovery_environment(ROOT, 63)[0]["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SYSTEM_DEFAULT"


@pytest.mark.parametrize("variable, value", [("ROS_AUTOMATIC_DISCOVERY_RANGE", "SUBNET"),
                                             ("RMW_IMPLEMENTATION", "rmw_cyclonedds_cpp")])
def test_other_ranges_and_middlewares_are_left_alone(localhost, variable, value):
    localhost.setenv(variable, value)
    assert discovery_environment(ROOT, 63) == ({}, "")


def test_builtin_transports_of_the_users_own_are_left_alone_with_a_warning(localhost):
    """fastdds_localhost_many.xml names its transports: it would replace the user's."""
    localhost.setenv("FASTDDS_BUILTIN_TRANSPORTS", "UDPv4")
    changes, note = discovery_environment(ROOT, 63)
    assert changes == {} and note.startswith("warning:") and "UDPv4" in note


@pytest.mark.parametrize("given, range_, profile", [
    ("SUBNET", "SUBNET", "fastdds_subnet.xml"),
    ("", "LOCALHOST", "fastdds.xml"),  # empty: rcl would take SUBNET
    ("LOCALHOST", "LOCALHOST", "fastdds.xml")])
def test_the_processes_environment_takes_the_ranges_profile(localhost, given, range_,
                                                           profile):
    localhost.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", given)
    env = process_environment(ROOT)
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == range_
    assert env["FASTRTPS_DEFAULT_PROFILES_FILE"] == str(CONFIG / profile)
    assert env["FASTDDS_DEFAULT_PROFILES_FILE"] == str(CONFIG / profile)


def test_the_processes_environment_keeps_the_large_graph_switch(localhost):
    changes, _ = discovery_environment(ROOT, 63)
    env = process_environment(ROOT, changes)
    assert {k: env[k] for k in changes} == changes


def test_a_users_profile_in_one_variable_reaches_both(localhost, tmp_path):
    """Jazzy's Fast DDS reads FASTRTPS_...: a file named in FASTDDS_... alone would be
    no profile at all."""
    localhost.delenv("FASTRTPS_DEFAULT_PROFILES_FILE")
    localhost.setenv("FASTDDS_DEFAULT_PROFILES_FILE", str(tmp_path / "mine.xml"))
    env = process_environment(ROOT)
    assert env["FASTRTPS_DEFAULT_PROFILES_FILE"] == str(tmp_path / "mine.xml")


def test_set_environ_puts_the_old_values_back(monkeypatch):
    monkeypatch.setenv("PURSUIT_TEST_KEPT", "before")
    monkeypatch.delenv("PURSUIT_TEST_NEW", raising=False)
    restore = set_environ({"PURSUIT_TEST_KEPT": "during", "PURSUIT_TEST_NEW": "x"})
    assert os.environ["PURSUIT_TEST_KEPT"] == "during" and os.environ["PURSUIT_TEST_NEW"] == "x"
    restore()
    assert os.environ["PURSUIT_TEST_KEPT"] == "before" and "PURSUIT_TEST_NEW" not in os.environ
