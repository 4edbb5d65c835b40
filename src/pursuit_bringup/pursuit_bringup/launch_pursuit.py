"""``scripts/run_pursuit.sh``: the whole graph as separate processes, one pursuit.

Starts the recorder, the coordinator, N robots in their namespaces and the world (each
through its script in ``scripts/``), prints one live progress line (tick, captures,
teams) from a small monitor node, and when the world ends the episode stops every
process it started (also on Ctrl-C, SIGTERM or an error). The run folder
``runs/<timestamp>/`` gets ``bag/``, ``summary.json``, ``episode.png``, ``params.yaml``
and ``logs/``; ``runs/latest`` points at it.

The world owns the episode: its death ends the run. A robot, the coordinator or the
recorder that dies mid-run is reported in one line and the run goes on (the world marks
a dead robot offline, keeps a dead coordinator's last teams); the final lines name what
died and what it cost, and the exit status says so (``EXIT_STATUSES``). Ctrl-C or
SIGTERM asks the world to end the episode at the next tick boundary, so every node
stops as at a normal end, the bag is complete and ``summary.json`` is the played part,
marked ``"interrupted": true``; a second signal, or a world that does not end in time,
stops every process at once.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import threading
import time
from collections.abc import Callable
from datetime import datetime
from pathlib import Path
from typing import NoReturn

from pursuit_sim.atomic_file import unwritable
from pursuit_sim.ros_interface import TEARDOWN_SECONDS

from . import checkout_root
from .cli_types import int_at_least, positive_number
from .launch_environment import (
    DISCOVERY_KEYS,
    LOCALHOST_REACH,
    MIDDLEWARE_FILE,
    START_PACE,
    discovery_environment,
    process_environment,
    set_environ,
    write_middleware,
)
from .launch_processes import ProcessGroup
from .options import parse_run_args
from .params_file import (
    NESTED_TIMEOUTS,
    group_timeouts,
    node_parameters,
    startup_timeout,
    write_params_file,
)
from .ros_progress import ProgressLine
from .run_config import RunConfig
from .run_report import EXIT_STATUSES, STATUS_INTERRUPTED, Ended, finish

PREFIX = "/pursuit"




def _extra_options(parser) -> None:
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = EXIT_STATUSES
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


STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Signals:
    """The launcher's SIGINT and SIGTERM handler: it notes the signal, nothing more, and
    the main loop looks. (An exception raised from a handler surfaces wherever the main
    thread is, inside rclpy's C++ too, where it became a RuntimeError traceback.)"""

    def __init__(self) -> None:
        self.received: list[str] = []

    def __call__(self, signum, _frame) -> None:
        self.received.append(signal.Signals(signum).name)

    def __bool__(self) -> bool:
        return bool(self.received)

    @property
    def first(self) -> str:
        return self.received[0]


def run(argv: list[str] | None = None, noted: Callable[[], str | None] | None = None) -> int:
    """One pursuit over ROS (``run_pursuit.sh``); the exit status. SIGINT and SIGTERM are
    noted from the first statement on, never raised, until it returns: a second Ctrl-C
    cannot cut the shutdown or the writing of the outputs short (it stops a graceful end
    at once, below). ``noted()``: a signal that came before, during the imports
    (``script_entry``)."""
    signals = Signals()
    previous = {s: signal.signal(s, signals) for s in STOP_SIGNALS}
    early = noted() if noted is not None else None
    try:
        if early:
            print(f"run_pursuit: interrupted ({early}) while starting; nothing written",
                  file=sys.stderr)
            return STATUS_INTERRUPTED
        return _run(argv, signals)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def guarded_main(argv: list[str], noted: Callable[[], str | None]) -> int:
    """``script_entry``'s way in."""
    return run(argv, noted)


def _run(argv: list[str] | None, signals: Signals) -> int:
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
    env = process_environment(root, changes)
    # The progress line's own node, in this process, joins the graph as the others do
    # (until run() returns: a caller in the same process gets its environment back).
    restore = set_environ({k: env[k] for k in DISCOVERY_KEYS if k in env})
    write_middleware(folder, env)
    group = ProcessGroup(folder / "logs", env)
    progress = ProgressLine(config, sys.stdout, view=args.view)
    status, beside, ended = None, False, []  # status: None until the world is watched
    try:
        beside = progress.another_world()
        if not beside and not signals:
            _announce(config, folder, note)
            pace = START_PACE if participants > LOCALHOST_REACH else 0.0
            for name, command in commands:
                if signals:
                    break
                group.start(name, command)
                time.sleep(pace)
            if not signals:
                status = _watch(group, progress, timeout, signals, ended, summary_path)
        # A signal after the world ended the episode changes nothing: the outputs follow.
        interrupted = signals.first if signals and status in (None, STATUS_INTERRUPTED) \
            else None
        if status is None:
            status = 1  # not watched: another world, or an interrupt (below)
        if interrupted:
            status = STATUS_INTERRUPTED
            progress.say(f"run_pursuit: interrupted ({interrupted}); ending the episode "
                         f"at this tick, then stopping every process")
            world_wait = timeouts.get("action", NESTED_TIMEOUTS["action"]) + WORLD_END_GRACE
            _end_episode(group, signals, summary_path, world_wait)
    finally:
        closed = _stop_everything(group, progress)
        restore()
    if beside:
        status = _refuse_beside_another(folder, ours=args.out is None)
    elif interrupted and not group.members:
        print(f"run_pursuit: interrupted ({interrupted}) before any process started; "
              f"nothing but the parameters in {folder}", file=sys.stderr)
    else:
        status = finish(folder, status, summary_path, record=record, config=config,
                         ended=ended, interrupted=interrupted)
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
    """Every process first (SIGTERM, SIGINT, SIGKILL), then our own progress node: its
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


def _watch(group: ProcessGroup, progress, timeout: float, signals: Signals,
           ended: list[Ended], summary_path: Path) -> int:
    """Until the world exits, a signal or the timeout: 0 when the world ended the episode.

    A process other than the world that ends before the episode does is reported in one
    line and added to ``ended``; the run goes on (``docs/reliability.md``: a dead robot
    goes offline, a dead coordinator leaves the last teams), except before tick 0, when
    it is a start-up failure (a bad parameter, a missing build) and ends the run. (After
    the final state the robots, the coordinator and the recorder exit by themselves
    while the world lingers: no news.)"""
    world = group.members[-1]
    deadline = time.monotonic() + timeout
    noted: set[str] = set()
    while world.running:
        if signals and not (progress.finished or summary_path.exists()):
            return STATUS_INTERRUPTED  # (after the episode's end a signal changes nothing)
        progress.poll(timeout=0.1)
        for member in group.members:
            if member is world or member.running or member.name in noted:
                continue
            progress.poll()  # the final state may be on its way: an exit then is no news
            if progress.finished or summary_path.exists():
                break
            noted.add(member.name)
            gone = Ended(member.name, member.process.returncode, progress.latest_tick)
            if gone.tick is None:
                progress.say(f"run_pursuit: {gone.name} {gone.how()} before tick 0:\n"
                             f"{group.last_lines(member)}")
                return 1
            ended.append(gone)
            progress.say(f"run_pursuit: {gone.name} {gone.how()} {gone.when()}; "
                         f"{gone.cost()}")
        if time.monotonic() > deadline:
            progress.say(f"run_pursuit: no end after {timeout:g} s; stopping (see logs/)")
            return 1
    progress.poll()
    if world.process.returncode != 0:
        progress.say(f"run_pursuit: the world exited with status "
                     f"{world.process.returncode}:\n{group.last_lines(world)}")
        return 1
    _wait_for(group, "recorder")
    return 0


WORLD_END_GRACE = 5.0  # s past its action timeout for the world to end the episode
REST_END_GRACE = 10.0  # s for the others to stop by themselves after the final state


def _end_episode(group: ProcessGroup, signals: Signals, summary_path: Path,
                 world_wait: float) -> None:
    """Ctrl-C or SIGTERM: ask the world to end the episode (SIGTERM: it finishes the open
    tick, publishes the final state and writes summary.json; SIGTERM rather than SIGINT,
    which is a KeyboardInterrupt traceback in a world still importing its modules), then
    give the others the time they take at a normal end (robots and coordinator exit on
    the final state, the recorder closes the bag). Cut short by another signal;
    ``stop_all`` does the rest."""
    world = next((m for m in group.members if m.name == "world"), None)
    if world is None or not world.running:
        return
    seen = len(signals.received)
    world.signal(signal.SIGTERM)

    def until(done, seconds: float) -> bool:
        deadline = time.monotonic() + seconds
        while not done() and time.monotonic() < deadline and len(signals.received) == seen:
            time.sleep(0.05)
        return done()

    if until(lambda: not world.running, world_wait) and summary_path.exists():
        until(lambda: not any(m.running for m in group.members), REST_END_GRACE)


def _wait_for(group: ProcessGroup, name: str, grace: float = REST_END_GRACE) -> None:
    """The recorder closes its bag by itself after the final state; give it time."""
    member = next((m for m in group.members if m.name == name), None)
    deadline = time.monotonic() + grace
    while member is not None and member.running and time.monotonic() < deadline:
        time.sleep(0.05)


# -- the final report ------------------------------------------------------------------
def main() -> None:
    sys.exit(run())


if __name__ == "__main__":
    main()
