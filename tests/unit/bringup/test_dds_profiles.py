"""Which Fast DDS profile a start takes: scripts/lib/fastdds_profile.sh and
pursuit_bringup.dds_profiles hold one rule, checked here against one table."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from pursuit_bringup.dds_profiles import (
    PROFILE_VARIABLES,
    is_stack_profile,
    middleware_record,
    profile_changes,
    users_own_profile,
)

pytestmark = pytest.mark.unit

ROOT = Path(__file__).resolve().parents[3]
CHECKOUT = "/ws/src/pursuit_bringup/config"
INSTALLED = "/ws/install/pursuit_bringup/share/pursuit_bringup/config"

# (range, builtin transports, FASTRTPS_..., FASTDDS_...) -> (FASTRTPS_..., FASTDDS_...)
# afterwards; a single string: both variables
CASES = [
    (("LOCALHOST", "", "", ""), f"{CHECKOUT}/fastdds.xml"),
    (("", "", "", ""), f"{CHECKOUT}/fastdds.xml"),  # the scripts' default
    (("SUBNET", "", "", ""), f"{CHECKOUT}/fastdds_subnet.xml"),
    (("OFF", "", "", ""), f"{CHECKOUT}/fastdds_subnet.xml"),
    (("SYSTEM_DEFAULT", "", "", ""), f"{CHECKOUT}/fastdds_subnet.xml"),
    (("SUBNET", "", f"{CHECKOUT}/fastdds.xml", f"{CHECKOUT}/fastdds.xml"),
     f"{CHECKOUT}/fastdds_subnet.xml"),
    (("LOCALHOST", "", f"{CHECKOUT}/fastdds_subnet.xml", ""), f"{CHECKOUT}/fastdds.xml"),
    # an install's share/ copy stays in its folder; the first variable's folder wins
    (("SUBNET", "", f"{INSTALLED}/fastdds.xml", ""), f"{INSTALLED}/fastdds_subnet.xml"),
    (("SUBNET", "", "", f"{INSTALLED}/fastdds.xml"), f"{INSTALLED}/fastdds_subnet.xml"),
    (("SUBNET", "", f"{INSTALLED}/fastdds.xml", f"{CHECKOUT}/fastdds.xml"),
     f"{INSTALLED}/fastdds_subnet.xml"),
    # the user's transports stand: no participant profile of ours over them
    (("SUBNET", "UDPv4", "", ""), f"{CHECKOUT}/fastdds.xml"),
    # a file of the user's own: kept, and copied into an empty variable
    (("SUBNET", "", "/mine.xml", ""), "/mine.xml"),
    (("LOCALHOST", "", "", "/mine.xml"), "/mine.xml"),
    (("LOCALHOST", "", f"{CHECKOUT}/fastdds.xml", "/mine.xml"),
     (f"{CHECKOUT}/fastdds.xml", "/mine.xml")),
    (("SUBNET", "", "/etc/pursuit/fastdds_udp.xml", "/etc/pursuit/fastdds_udp.xml"),
     "/etc/pursuit/fastdds_udp.xml"),
    # spelled otherwise: not the stack's pattern, so the user's own on both sides
    (("SUBNET", "", f"{CHECKOUT}//fastdds.xml", ""), f"{CHECKOUT}//fastdds.xml"),
    (("SUBNET", "", "pursuit_bringup/config/fastdds.xml", ""),
     "pursuit_bringup/config/fastdds.xml"),
]


def _env(case: tuple[str, str, str, str]) -> dict[str, str]:
    names = ("ROS_AUTOMATIC_DISCOVERY_RANGE", "FASTDDS_BUILTIN_TRANSPORTS", *PROFILE_VARIABLES)
    return {name: value for name, value in zip(names, case, strict=True) if value}


def _expected(after: str | tuple[str, str]) -> tuple[str, str]:
    return (after, after) if isinstance(after, str) else after


@pytest.mark.parametrize("case, after", CASES)
def test_python_rule(case, after):
    env = _env(case)
    env.update(profile_changes("/ws/src/pursuit_bringup/config", env))
    assert tuple(env.get(v, "") for v in PROFILE_VARIABLES) == _expected(after)


@pytest.mark.parametrize("case, after", CASES)
def test_shell_rule(case, after):
    env = _env(case)
    exports = "; ".join(f"export {k}={v}" for k, v in env.items()) or "true"
    script = (f". {ROOT}/scripts/lib/fastdds_profile.sh; {exports}; "
              "pursuit_fastdds_profile /ws; "
              'echo "${FASTRTPS_DEFAULT_PROFILES_FILE:-}|${FASTDDS_DEFAULT_PROFILES_FILE:-}"')
    result = subprocess.run(["env", "-i", "bash", "-uc", script], capture_output=True,
                            text=True, timeout=30)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "|".join(_expected(after))


def test_what_counts_as_the_stacks_profile():
    assert is_stack_profile(f"{INSTALLED}/fastdds_subnet.xml")
    assert not is_stack_profile(f"{CHECKOUT}/fastdds_localhost_many.xml")
    assert not is_stack_profile("/ws/docker/fastdds.xml")
    assert users_own_profile({PROFILE_VARIABLES[1]: "/mine.xml"}) == "/mine.xml"
    assert users_own_profile({PROFILE_VARIABLES[0]: f"{CHECKOUT}/fastdds.xml"}) is None


def test_the_middleware_record_names_every_variable_and_null_for_unset_or_empty():
    record = middleware_record({"ROS_DOMAIN_ID": "7", "ROS_STATIC_PEERS": "", "HOME": "/"})
    assert record["ROS_DOMAIN_ID"] == "7"
    assert record["ROS_STATIC_PEERS"] is None and "HOME" not in record
    assert set(PROFILE_VARIABLES) <= set(record)


@pytest.mark.parametrize("range_, warned", [("", True), ("LOCALHOST", True), ("SUBNET", False)])
def test_static_peers_under_localhost_discovery_are_named_in_one_line(range_, warned):
    """Static peers are other hosts: under LOCALHOST the stack's profile reaches only
    Fast DDS's 4 processes a peer host, so the start says to export SUBNET."""
    exports = "export ROS_STATIC_PEERS='10.0.0.2;10.0.0.3'"
    if range_:
        exports += f"; export ROS_AUTOMATIC_DISCOVERY_RANGE={range_}"
    script = f". {ROOT}/scripts/lib/fastdds_profile.sh; {exports}; pursuit_fastdds_profile /ws"
    result = subprocess.run(["env", "-i", "bash", "-uc", script], capture_output=True,
                            text=True, timeout=30)
    assert result.returncode == 0
    lines = result.stderr.splitlines()
    if warned:
        assert len(lines) == 1 and "ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET" in lines[0]
    else:
        assert lines == []
