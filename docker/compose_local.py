#!/usr/bin/env python3
"""Run the services of docker/compose.yaml as local processes, without Docker.

Why: no Docker engine runs on the machines this stack is developed on, yet the compose
file's commands and parameters must make a complete run. This reads the file the way
compose does (the x-node merge, ``${VAR:-default}`` interpolation, shell-like splitting
of a string command), runs every service's command with ``scripts/lib/ros_run.sh`` in
place of ``ros2 run`` (it calls ``ros2 run`` when there is one), maps the ``/runs``
volume to a host folder and the image's Fast DDS profile to docker/fastdds_udp.xml (to
config/fastdds.xml under LOCALHOST: ``local_profile``), and waits for every process.
Discovery stays on this host (LOCALHOST) unless ROS_AUTOMATIC_DISCOVERY_RANGE is set.

    python3 docker/compose_local.py --runs /tmp/runs --timeout 300
    (after `. env.sh`; RUN_NAME, SEED, ROS_DOMAIN_ID as for compose)

tests/test_static_install.py uses ``services`` to check the compose file statically.
"""

from __future__ import annotations

import argparse
import os
import re
import shlex
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
COMPOSE = ROOT / "docker" / "compose.yaml"
IMAGE_PROFILE = "/etc/pursuit/fastdds_udp.xml"
_VARIABLE = re.compile(r"\$\{([A-Za-z_][A-Za-z0-9_]*)(?::-([^}]*))?\}|\$\$|\$")


class ComposeError(Exception):
    """A compose file this tool cannot read: one line for the user."""


@dataclass(frozen=True)
class Service:
    name: str
    command: list[str]
    environment: dict[str, str]
    volumes: dict[str, str]  # container path -> host path (relative to docker/)


def interpolate(text: str, env: dict[str, str]) -> str:
    """Compose's ``${VAR}``, ``${VAR:-default}`` and ``$$``; any other ``$`` form is an
    error rather than a silent difference from compose."""
    def replace(match: re.Match) -> str:
        if match.group(0) == "$$":
            return "$"
        if match.group(1) is None:
            raise ComposeError(f"unsupported '$' in {text!r}: use ${{VAR}} or ${{VAR:-default}}")
        value = env.get(match.group(1), "")
        if value == "" and match.group(2) is not None:
            return match.group(2)
        return value
    return _VARIABLE.sub(replace, text)


def _as_mapping(value, where: str) -> dict[str, str]:
    if value is None:
        return {}
    if isinstance(value, dict):
        return {str(k): "" if v is None else str(v) for k, v in value.items()}
    if isinstance(value, list):
        pairs = (str(item).split("=", 1) for item in value)
        return {p[0]: p[1] if len(p) > 1 else "" for p in pairs}
    raise ComposeError(f"{where}: environment must be a mapping or a list")


def _volumes(value, env: dict[str, str], where: str) -> dict[str, str]:
    out = {}
    for item in value or []:
        if not isinstance(item, str) or ":" not in item:
            raise ComposeError(f"{where}: only short 'host:container' volumes are supported")
        host, container = interpolate(item, env).split(":")[:2]
        out[container] = host
    return out


def services(path: Path = COMPOSE, env: dict[str, str] | None = None) -> list[Service]:
    """Every service of the compose file, interpolated with ``env`` (default: none set,
    so the file's defaults apply)."""
    env = {} if env is None else env
    try:
        document = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as error:
        raise ComposeError(f"{path}: {error}".splitlines()[0]) from None
    if not isinstance(document, dict) or not isinstance(document.get("services"), dict):
        raise ComposeError(f"{path}: no services mapping")
    out = []
    for name, spec in document["services"].items():
        where = f"{path.name}: service {name}"
        command = spec.get("command") if isinstance(spec, dict) else None
        if isinstance(command, str):
            argv = shlex.split(interpolate(command, env))
        elif isinstance(command, list):
            argv = [interpolate(str(a), env) for a in command]
        else:
            raise ComposeError(f"{where}: no command")
        environment = {k: interpolate(v, env)
                       for k, v in _as_mapping(spec.get("environment"), where).items()}
        out.append(Service(name, argv, environment, _volumes(spec.get("volumes"), env, where)))
    return out


def ros_run_target(argv: list[str]) -> tuple[str, str, list[str]]:
    """(package, executable, arguments) of a ``ros2 run PKG EXE ...`` command."""
    if len(argv) < 4 or argv[:2] != ["ros2", "run"]:
        raise ComposeError(f"not a 'ros2 run PKG EXE' command: {shlex.join(argv)}")
    return argv[2], argv[3], argv[4:]


def local_command(service: Service, mounts: dict[str, str]) -> list[str]:
    """The service's command for this machine: ros_run.sh, container paths mapped."""
    package, executable, args = ros_run_target(service.command)
    mapped = []
    for arg in args:
        for container, host in mounts.items():
            arg = re.sub(rf"(?<![\w/]){re.escape(container)}(?=/|$)", host, arg)
        mapped.append(arg)
    return [str(ROOT / "scripts" / "lib" / "ros_run.sh"), package, executable, *mapped]


def local_profile(discovery_range: str) -> Path:
    """The image's UDP-only profile, but under LOCALHOST the stack's writer-only one:
    there rmw_fastrtps opens its own shared memory and UDP whatever a profile says, and
    the image's UDPv4 would be a second UDP transport (one node: 6 UDP sockets, 5 without;
    docker/transport_probe.py)."""
    if discovery_range == "LOCALHOST":
        return ROOT / "src" / "pursuit_bringup" / "config" / "fastdds.xml"
    return ROOT / "docker" / "fastdds_udp.xml"


def _environment(service: Service) -> dict[str, str]:
    env = dict(os.environ)
    env.update({k: v for k, v in service.environment.items() if v != ""})
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE",
                                                          "LOCALHOST") or "LOCALHOST"
    for variable in ("FASTDDS_DEFAULT_PROFILES_FILE", "FASTRTPS_DEFAULT_PROFILES_FILE"):
        env[variable] = str(local_profile(env["ROS_AUTOMATIC_DISCOVERY_RANGE"]))
    env["PYTHONUNBUFFERED"] = "1"
    return env


def run(runs: Path, timeout: float, logs: Path) -> int:
    """Start every service, wait for all; on timeout or Ctrl-C stop them (SIGINT)."""
    mounts = {"/runs": str(runs.resolve())}
    logs.mkdir(parents=True, exist_ok=True)
    procs: dict[str, subprocess.Popen] = {}
    try:
        for service in services(env=dict(os.environ)):
            with open(logs / f"{service.name}.log", "wb") as log:
                procs[service.name] = subprocess.Popen(
                    local_command(service, mounts), env=_environment(service),
                    stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + timeout
        while any(p.poll() is None for p in procs.values()) and time.monotonic() < deadline:
            time.sleep(0.2)
    except KeyboardInterrupt:
        pass
    finally:
        _stop(procs)
    for name, proc in procs.items():
        print(f"{name}: exit {proc.returncode} (log {logs / (name + '.log')})")
    return 0 if procs and all(p.returncode == 0 for p in procs.values()) else 1


def _stop(procs: dict[str, subprocess.Popen], grace: float = 10.0) -> None:
    for proc in procs.values():
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGINT)
    end = time.monotonic() + grace
    for proc in procs.values():
        try:
            proc.wait(timeout=max(0.1, end - time.monotonic()))
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="compose_local", description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=Path, default=ROOT / "runs",
                        help="host folder for the /runs volume (default: runs/)")
    parser.add_argument("--timeout", type=float, default=600.0,
                        help="seconds before every service is stopped (default 600)")
    args = parser.parse_args(argv)
    if args.timeout <= 0:
        parser.error("--timeout must be positive")
    try:
        return run(args.runs, args.timeout, args.runs / "compose-local-logs")
    except ComposeError as error:
        print(f"compose_local: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
