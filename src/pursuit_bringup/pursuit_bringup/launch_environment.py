"""The environment ``run_pursuit.sh`` gives its processes: the discovery range and the
stack's Fast DDS profile for it (``dds_profiles``, as the scripts choose it), the
profile for graphs past what LOCALHOST discovery reaches, and ``middleware.json``, the
record of what DDS the run's processes were given.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from .dds_profiles import (
    PROFILE_VARIABLES,
    discovery_range,
    middleware_record,
    profile_changes,
    users_own_profile,
)

LOCALHOST_REACH = 32  # participants rmw_fastrtps's LOCALHOST discovery range reaches
# Seconds between two process starts in graphs past LOCALHOST_REACH: 60 Python processes
# started at once on 2 cores starved Fast DDS's own threads (writers' liveliness lost and
# back, a robot still not discovered after 155 s); one import at a time keeps them fed.
START_PACE = 0.5


def discovery_environment(root: Path, participants: int) -> tuple[dict[str, str], str]:
    """Environment changes for a graph of ``participants`` on this host, and a note.

    With ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, rmw_fastrtps announces a participant
    only to the first 32 participant indices of the host, so past 32 processes some never
    discover each other (``config/fastdds_localhost_many.xml`` says what that did). Such
    a graph gets that profile instead: the same localhost-only discovery, 120 indices.
    A profile file of the user's own (``dds_profiles``: anything but the stack's two), or
    transports of their choosing (FASTDDS_BUILTIN_TRANSPORTS), is left alone, with a
    warning."""
    config = root / "src" / "pursuit_bringup" / "config"
    if participants <= LOCALHOST_REACH or discovery_range(os.environ) != "LOCALHOST" \
            or os.environ.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp") != "rmw_fastrtps_cpp":
        return {}, ""
    own = users_own_profile(os.environ)
    if own is None and os.environ.get("FASTDDS_BUILTIN_TRANSPORTS"):
        own = f"FASTDDS_BUILTIN_TRANSPORTS={os.environ['FASTDDS_BUILTIN_TRANSPORTS']}"
    if own is not None:  # the profile would replace the user's transports
        return {}, (f"warning: {participants} participants on LOCALHOST discovery, which "
                    f"reaches {LOCALHOST_REACH}, and a Fast DDS setting of your own "
                    f"({own}): some processes may never discover each other")
    profile = str(config / "fastdds_localhost_many.xml")
    return ({"ROS_AUTOMATIC_DISCOVERY_RANGE": "SYSTEM_DEFAULT",
             **{variable: profile for variable in PROFILE_VARIABLES}},
            f"{participants} participants: localhost discovery past {LOCALHOST_REACH} "
            f"through {profile}")


DISCOVERY_KEYS = ("ROS_AUTOMATIC_DISCOVERY_RANGE", *PROFILE_VARIABLES)


def process_environment(root: Path, changes: dict[str, str] | None = None) -> dict[str, str]:
    """The processes' environment: ``changes`` (``discovery_environment``'s) over this
    one, LOCALHOST unless a range is set, and the stack's Fast DDS profile for it
    (``dds_profiles``, as the scripts choose it)."""
    env = {**os.environ, **(changes or {})}
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = discovery_range(env)
    env.update(profile_changes(root / "src" / "pursuit_bringup" / "config", env))
    env["PYTHONUNBUFFERED"] = "1"
    return env


def set_environ(values: dict[str, str]):
    """Set ``values`` in os.environ; returns what puts the old values back."""
    old = {k: os.environ.get(k) for k in values}
    os.environ.update(values)

    def restore() -> None:
        for key, value in old.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value
    return restore


MIDDLEWARE_FILE = "middleware.json"


def write_middleware(folder: Path, env: dict[str, str]) -> None:
    """What DDS the run's processes were given (a run across hosts that does not meet
    is read from here first); null where a variable is unset."""
    (folder / MIDDLEWARE_FILE).write_text(json.dumps(middleware_record(env), indent=2) + "\n")
