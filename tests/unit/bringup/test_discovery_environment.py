"""run_pursuit.sh's discovery settings for graphs past LOCALHOST's reach (32 processes)."""

from __future__ import annotations

from pathlib import Path

import pytest

from pursuit_bringup.launch_pursuit import LOCALHOST_REACH, discovery_environment

pytestmark = pytest.mark.unit

ROOT = Path(__file__).resolve().parents[3]
CONFIG = ROOT / "src" / "pursuit_bringup" / "config"


@pytest.fixture
def localhost(monkeypatch):
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    monkeypatch.setenv("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    for variable in ("FASTDDS_DEFAULT_PROFILES_FILE", "FASTRTPS_DEFAULT_PROFILES_FILE"):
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
    for variable in ("FASTDDS_DEFAULT_PROFILES_FILE", "FASTRTPS_DEFAULT_PROFILES_FILE"):
        localhost.setenv(variable, installed)
    assert discovery_environment(ROOT, 63)[0]["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SYSTEM_DEFAULT"


@pytest.mark.parametrize("variable, value", [("ROS_AUTOMATIC_DISCOVERY_RANGE", "SUBNET"),
                                             ("RMW_IMPLEMENTATION", "rmw_cyclonedds_cpp")])
def test_other_ranges_and_middlewares_are_left_alone(localhost, variable, value):
    localhost.setenv(variable, value)
    assert discovery_environment(ROOT, 63) == ({}, "")
