"""``scripts/run_pursuit.sh``: the whole graph as separate processes, one pursuit.

Starts the recorder, the coordinator, N robots in their namespaces and the world (each
through its script in ``scripts/``), prints one live progress line (tick, captures,
teams) from a small monitor node, and when the world ends the episode stops every
process it started (also on Ctrl-C, SIGTERM or an error). The run folder
``runs/<timestamp>/`` gets ``bag/``, ``summary.json``, ``episode.png``, ``params.yaml``
and ``logs/``; ``runs/latest`` points at it.
"""

from __future__ import annotations

import json
import os
import signal
import sys
import threading
import time
from datetime import datetime
from pathlib import Path
from typing import NoReturn

from pursuit_sim.atomic_file import unwritable
from pursuit_sim.ros_interface import TEARDOWN_SECONDS

from . import checkout_root
from .cli_types import int_at_least, positive_number
from .dds_profiles import (
    PROFILE_VARIABLES,
    discovery_range,
    middleware_record,
    profile_changes,
    users_own_profile,
)
from .launch_processes import ProcessGroup
from .options import parse_run_args
from .params_file import group_timeouts, node_parameters, startup_timeout, write_params_file
from .ros_progress import ProgressLine
from .run_config import RunConfig

PREFIX = "/pursuit"


def _extra_options(parser) -> None:
    parser.add_argument("--out", default=None,
                        help="run folder (default runs/<timestamp> under the repo)")
    parser.add_argument("--timeout", type=positive_number, default=None,
                        help="wall-clock limit in s (default: the world's start-up wait, 60 s "
                             "or 2.5 s a process if longer, + 0.2 s per tick)")
    parser.add_argument("--no-record", action="store_true", help="skip the rosbag2 bag")
    parser.add_argument("--robots-per-process", type=int_at_least(1), default=1, metavar="N",
                        help="robots per process, on one executor (default 1: one each)")
    parser.add_argument("--view", action="store_true",
                        help="redraw the grid in the terminal each tick (a TTY only)")


def _refuse(message: str) -> NoReturn:
    """A bad option: one line and exit status 2, as argparse does."""
    print(f"run_pursuit: {message}", file=sys.stderr)
    raise SystemExit(2)


def _run_folder(root: Path, out: str | None) -> Path:
    if out:
        folder = Path(out).resolve()
        if folder.exists() and not folder.is_dir():
            _refuse(f"--out: {folder} exists and is not a directory")
        if folder.exists() and any(folder.iterdir()):
            _refuse(f"--out: {folder} exists and is not empty (a run never overwrites one)")
    else:
        stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
        folder = root / "runs" / stamp
        suffix = 1
        while folder.exists():
            folder = root / "runs" / f"{stamp}-{suffix}"
            suffix += 1
    refused = unwritable(folder)
    if refused:
        _refuse(f"--out: {refused}")
    return folder


def _link_latest(folder: Path) -> None:
    latest = folder.parent / "latest"
    try:
        if latest.is_symlink() or latest.exists():
            latest.unlink()
        latest.symlink_to(folder.name)
    except OSError:
        pass


def _commands(root: Path, config: RunConfig, folder: Path, params: Path,
              record: bool, per_process: int = 1) -> list[tuple[str, list[str]]]:
    scripts = root / "scripts"
    common = ["--ros-args", "--params-file", str(params)]
    out = []
    if record:
        out.append(("recorder", [str(scripts / "recorder.sh"), *common, "-r", f"__ns:={PREFIX}",
                                 "-p", f"output:={folder / 'bag'}"]))
    out.append(("coordinator", [str(scripts / "coordinator.sh"), *common,
                                "-r", f"__ns:={PREFIX}"]))
    n = config.world.n_predators
    for i in range(n) if per_process == 1 else ():
        out.append((f"predator_{i}", [str(scripts / "predator.sh"), *common,
                                      "-r", f"__ns:={PREFIX}/predator_{i}", "-p", f"id:={i}"]))
    for start in range(0, n, per_process) if per_process > 1 else ():
        ids = f"{start}:{min(n, start + per_process)}"
        out.append((f"predators_{ids.replace(':', '-')}",
                    [str(scripts / "predator_group.sh"), "--ids", ids, "--prefix", PREFIX,
                     *common]))
    world = [str(scripts / "world.sh"), *common, "-r", f"__ns:={PREFIX}"]
    if record:  # a short episode must not end before the recorder listens to every topic
        world += ["-p", "wait_for_recorder:=true"]
    out.append(("world", world))
    return out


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


def _environment(root: Path, changes: dict[str, str] | None = None) -> dict[str, str]:
    """The processes' environment: ``changes`` (``discovery_environment``'s) over this
    one, LOCALHOST unless a range is set, and the stack's Fast DDS profile for it
    (``dds_profiles``, as the scripts choose it)."""
    env = {**os.environ, **(changes or {})}
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = discovery_range(env)
    env.update(profile_changes(root / "src" / "pursuit_bringup" / "config", env))
    env["PYTHONUNBUFFERED"] = "1"
    return env


def _set_environ(values: dict[str, str]):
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


def _write_middleware(folder: Path, env: dict[str, str]) -> None:
    """What DDS the run's processes were given (a run across hosts that does not meet
    is read from here first); null where a variable is unset."""
    (folder / MIDDLEWARE_FILE).write_text(json.dumps(middleware_record(env), indent=2) + "\n")


class Interrupted(Exception):
    pass


def _raise_interrupt(signum, frame):
    raise Interrupted(signal.Signals(signum).name)


def run(argv: list[str] | None = None) -> int:
    args, config = parse_run_args("run_pursuit", argv, _extra_options)
    root = checkout_root()
    folder = _run_folder(root, args.out)
    summary_path = folder / "summary.json"
    record = not args.no_record
    per = args.robots_per_process
    commands = _commands(root, config, folder, folder / "params.yaml", record, per)
    processes = len(commands)
    timeouts = {**group_timeouts(per), "startup": startup_timeout(processes)}
    write_params_file(folder / "params.yaml",
                      node_parameters(config, PREFIX, summary_path=str(summary_path),
                                      timeouts=timeouts, robots_per_process=per))
    (folder / "config.json").write_text(json.dumps(config.to_dict(), indent=2) + "\n")
    timeout = args.timeout or timeouts["startup"] + 0.2 * config.world.max_ticks
    participants = processes + 1  # and the progress line's own node
    changes, note = discovery_environment(root, participants)
    env = _environment(root, changes)
    # The progress line's own node, in this process, joins the graph as the others do
    # (until run() returns: a caller in the same process gets its environment back).
    restore = _set_environ({k: env[k] for k in DISCOVERY_KEYS if k in env})
    _write_middleware(folder, env)
    group = ProcessGroup(folder / "logs", env)
    previous = {s: signal.signal(s, _raise_interrupt) for s in (signal.SIGINT, signal.SIGTERM)}
    progress = ProgressLine(config, sys.stdout, view=args.view)
    status, beside = 1, False
    try:
        beside = progress.another_world()
        if not beside:
            _announce(config, folder, note)
            pace = START_PACE if participants > LOCALHOST_REACH else 0.0
            for name, command in commands:
                group.start(name, command)
                time.sleep(pace)
            world = group.members[-1]
            status = _watch(group, world, progress, timeout)
    except Interrupted as why:
        print(f"\nrun_pursuit: interrupted ({why}); stopping every process", file=sys.stderr)
        status = 130
    finally:
        for sig in previous:  # a second Ctrl-C must not cut the shutdown short
            signal.signal(sig, signal.SIG_IGN)
        closed = _stop_everything(group, progress)
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        restore()
    if beside:
        status = _refuse_beside_another(folder, ours=args.out is None)
    else:
        status = _finish(folder, status, summary_path, group, record=record)
        if args.out is None:  # runs/latest follows the default run folders only
            _link_latest(folder)
    if not closed:  # leaving now: a deadlocked DDS participant could also hang the exit
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
    return status


def _announce(config: RunConfig, folder: Path, note: str) -> None:
    w = config.world
    print(f"run_pursuit: {w.n_predators} robots, {w.n_evaders} evaders, {w.width}x{w.height} "
          f"{w.topology}, strategy {config.coordinator.strategy}, seed {config.seed} -> "
          f"{folder}", flush=True)
    if note:
        print(f"run_pursuit: {note}", flush=True)


def _refuse_beside_another(folder: Path, ours: bool) -> int:
    """Another pursuit's world is on this domain and nothing was started: take back what
    this run wrote (its parameters; the default run folder it made); exit status 2."""
    for name in ("params.yaml", "config.json", MIDDLEWARE_FILE):
        (folder / name).unlink(missing_ok=True)
    for empty in (folder / "logs", folder) if ours else (folder / "logs",):
        try:
            empty.rmdir()
        except OSError:
            pass  # not empty, or never made
    domain = os.environ.get("ROS_DOMAIN_ID", "0")
    print(f"run_pursuit: another pursuit's world publishes {PREFIX}/world_state on "
          f"ROS_DOMAIN_ID={domain}; stop it, or give this run another ROS_DOMAIN_ID",
          file=sys.stderr)
    return 2


def _stop_everything(group: ProcessGroup, progress, seconds: float = TEARDOWN_SECONDS) -> bool:
    """Every process first (SIGINT, SIGTERM, SIGKILL), then our own progress node: its
    DDS teardown can hang (``_close_within``), and while it did, nothing was stopped.
    False when the progress node's close did not finish."""
    group.stop_all()
    return _close_within(progress.close, seconds)


def _close_within(close, seconds: float) -> bool:
    """``close()`` (the progress line's rclpy teardown) in a thread of its own, waited for
    ``seconds`` at most: Fast DDS can deadlock in it (``ros_interface.teardown``). False
    when it did not finish; the run's every process is stopped by then."""
    done = threading.Event()

    def run() -> None:
        try:
            close()
        finally:
            done.set()

    threading.Thread(target=run, name="progress-close", daemon=True).start()
    if done.wait(seconds):
        return True
    print(f"run_pursuit: the progress line's DDS teardown not done after {seconds:g} s "
          f"(a Fast DDS deadlock, eProsima/Fast-DDS#6502); going on without it",
          file=sys.stderr, flush=True)
    return False


def _watch(group: ProcessGroup, world, progress, timeout: float) -> int:
    deadline = time.monotonic() + timeout
    while world.running:
        progress.poll(timeout=0.1)
        broken = [m for m in group.failed() if m is not world]
        if broken:
            first = broken[0]
            print(f"\nrun_pursuit: {first.name} exited with status {first.process.returncode}:"
                  f"\n{group.last_lines(first)}", file=sys.stderr)
            return 1
        if time.monotonic() > deadline:
            print(f"\nrun_pursuit: no end after {timeout:g} s; stopping (see logs/)",
                  file=sys.stderr)
            return 1
    progress.poll()
    if world.process.returncode != 0:
        print(f"\nrun_pursuit: the world exited with status {world.process.returncode}:\n"
              f"{group.last_lines(world)}", file=sys.stderr)
        return 1
    _wait_for_recorder(group)
    return 0


def _wait_for_recorder(group: ProcessGroup, grace: float = 10.0) -> None:
    """The recorder closes its bag by itself after the final state; give it time."""
    recorder = next((m for m in group.members if m.name == "recorder"), None)
    deadline = time.monotonic() + grace
    while recorder is not None and recorder.running and time.monotonic() < deadline:
        time.sleep(0.05)


def _finish(folder: Path, status: int, summary_path: Path, group: ProcessGroup,
            record: bool) -> int:
    if status == 0 and not summary_path.exists():
        print("run_pursuit: the world ended without writing summary.json", file=sys.stderr)
        status = 1
    if status == 0:
        from .figures import episode_figure_from_run

        problem = episode_figure_from_run(folder, record)
        if problem:
            print(f"run_pursuit: {problem}", file=sys.stderr)
        summary = json.loads(summary_path.read_text())
        print(f"run_pursuit: {summary['ticks']} ticks, {summary['n_captures']} captures, "
              f"capture_time {summary['capture_time']}, total reward "
              f"{summary['total_reward']:g}; {summary_path}")
    return status


def main() -> None:
    sys.exit(run())


if __name__ == "__main__":
    main()
