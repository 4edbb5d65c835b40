"""The stack's Fast DDS profile files, and which one a discovery range takes.

The rule of ``scripts/lib/fastdds_profile.sh``, for the Python side (the launcher and
the processes it starts, the test suite's forced LOCALHOST): ``config/fastdds.xml``
(writer heartbeats only) under LOCALHOST or when FASTDDS_BUILTIN_TRANSPORTS names the
transports, ``config/fastdds_subnet.xml`` (the same writers, static peers reaching 32
processes a host) under any other range. Either file in any ``pursuit_bringup/config``
folder counts as the stack's; anything else is the user's own and stays (copied into
the other variable if that one is empty).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import PurePath

# Fast DDS 2.14 (ROS 2 Jazzy) reads the first, Fast DDS 3 the second: both are set alike.
PROFILE_VARIABLES = ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE")
LOCALHOST_PROFILE = "fastdds.xml"
SUBNET_PROFILE = "fastdds_subnet.xml"
# The shell's case patterns */pursuit_bringup/config/fastdds.xml and ..._subnet.xml.
_STACK_SUFFIXES = tuple(f"/pursuit_bringup/config/{name}"
                        for name in (LOCALHOST_PROFILE, SUBNET_PROFILE))


def is_stack_profile(path: str) -> bool:
    """True for either of the stack's two files, wherever its config folder is (the
    path as written, as the shell's pattern sees it)."""
    return path.endswith(_STACK_SUFFIXES)


def users_own_profile(env: Mapping[str, str]) -> str | None:
    """The first profile variable's value that is not the stack's, or None."""
    for variable in PROFILE_VARIABLES:
        value = env.get(variable, "")
        if value and not is_stack_profile(value):
            return value
    return None


def discovery_range(env: Mapping[str, str]) -> str:
    """The environment's discovery range as the stack runs it: unset or empty is
    LOCALHOST (the scripts' default; rcl's own would be SUBNET)."""
    return env.get("ROS_AUTOMATIC_DISCOVERY_RANGE") or "LOCALHOST"


def wanted_profile(env: Mapping[str, str]) -> str:
    """The stack's profile file name for the environment's discovery range."""
    localhost = discovery_range(env) == "LOCALHOST"
    return LOCALHOST_PROFILE if localhost or env.get("FASTDDS_BUILTIN_TRANSPORTS") \
        else SUBNET_PROFILE


def profile_changes(config: PurePath | str, env: Mapping[str, str]) -> dict[str, str]:
    """The profile variables to set for ``env``: the stack's file for its range, in the
    folder of the first variable naming one (else ``config``); with a file of the
    user's own, only that file copied into an empty variable (Jazzy's Fast DDS reads
    FASTRTPS_..., so one named in FASTDDS_... alone would be no profile at all)."""
    values = {variable: env.get(variable, "") for variable in PROFILE_VARIABLES}
    own = users_own_profile(env)
    if own is not None:
        return {variable: own for variable, value in values.items() if not value}
    folder = next((v.rsplit("/", 1)[0] for v in values.values() if v), str(config))
    path = f"{folder}/{wanted_profile(env)}"
    return dict.fromkeys(PROFILE_VARIABLES, path)


MIDDLEWARE_VARIABLES = ("RMW_IMPLEMENTATION", "ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE",
                        "ROS_STATIC_PEERS", "ROS_LOCALHOST_ONLY", "ROS_DISCOVERY_SERVER",
                        "ROS_SUPER_CLIENT", *PROFILE_VARIABLES, "FASTDDS_BUILTIN_TRANSPORTS",
                        "FASTDDS_ENVIRONMENT_FILE")


def middleware_record(env: Mapping[str, str]) -> dict[str, str | None]:
    """The variables that decide who a process meets and how (None where unset)."""
    return {variable: env.get(variable) or None for variable in MIDDLEWARE_VARIABLES}
