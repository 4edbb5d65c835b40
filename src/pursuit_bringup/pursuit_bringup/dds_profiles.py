"""The stack's Fast DDS profile files, and which one a discovery range takes.

The rule of ``scripts/lib/fastdds_profile.sh``, for the Python side (the launcher's
switch past 32 processes, the test suite's forced LOCALHOST): ``config/fastdds.xml``
(writer heartbeats only) under LOCALHOST or when FASTDDS_BUILTIN_TRANSPORTS names the
transports, ``config/fastdds_subnet.xml`` (the same writers, static peers reaching 32
processes a host) under any other range. Either file in any ``pursuit_bringup/config``
folder counts as the stack's; anything else is the user's own and is left alone.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import PurePosixPath

# Fast DDS 2.14 (ROS 2 Jazzy) reads the first, Fast DDS 3 the second: both are set alike.
PROFILE_VARIABLES = ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE")
LOCALHOST_PROFILE = "fastdds.xml"
SUBNET_PROFILE = "fastdds_subnet.xml"


def is_stack_profile(path: str) -> bool:
    """True for either of the stack's two files, wherever its config folder is."""
    parts = PurePosixPath(path).parts
    return parts[-3:-1] == ("pursuit_bringup", "config") and parts[-1] in (
        LOCALHOST_PROFILE, SUBNET_PROFILE)


def users_own_profile(env: Mapping[str, str]) -> str | None:
    """The first profile variable's value that is not the stack's, or None."""
    for variable in PROFILE_VARIABLES:
        value = env.get(variable, "")
        if value and not is_stack_profile(value):
            return value
    return None


def wanted_profile(env: Mapping[str, str]) -> str:
    """The stack's profile file name for the environment's discovery range."""
    localhost = (env.get("ROS_AUTOMATIC_DISCOVERY_RANGE") or "LOCALHOST") == "LOCALHOST"
    return LOCALHOST_PROFILE if localhost or env.get("FASTDDS_BUILTIN_TRANSPORTS") \
        else SUBNET_PROFILE


def profile_changes(config: PurePosixPath | str, env: Mapping[str, str]) -> dict[str, str]:
    """The profile variables to set for ``env`` (none when the user named a file of
    their own); ``config`` is the folder used when no stack profile is named yet."""
    if users_own_profile(env) is not None:
        return {}
    folder = str(config)
    for variable in PROFILE_VARIABLES:
        if env.get(variable):
            folder = str(PurePosixPath(env[variable]).parent)
            break
    path = f"{folder}/{wanted_profile(env)}"
    return {variable: path for variable in PROFILE_VARIABLES}


MIDDLEWARE_VARIABLES = ("RMW_IMPLEMENTATION", "ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE",
                        "ROS_STATIC_PEERS", *PROFILE_VARIABLES, "FASTDDS_BUILTIN_TRANSPORTS")


def middleware_record(env: Mapping[str, str]) -> dict[str, str | None]:
    """The variables that decide who a process meets and how (None where unset)."""
    return {variable: env.get(variable) or None for variable in MIDDLEWARE_VARIABLES}
