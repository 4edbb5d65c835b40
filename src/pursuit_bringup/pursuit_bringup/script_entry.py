"""``run_pursuit.sh``'s and ``replay.sh``'s entry point: Ctrl-C or SIGTERM at any moment
is one line.

    python3 -m pursuit_bringup.script_entry run_pursuit|replay ARGS...

Each command handles a signal itself once it runs (the launcher ends the episode at a
tick boundary, the replay writes nothing half-made), but its module's imports come
first: rclpy, numpy, matplotlib, a second or more on a loaded machine, and a signal
there was a KeyboardInterrupt traceback. Here signals are noted from the first statement
on (``ros_signals.catch``; nothing heavy is imported before it) and the command is told
of one that came during its imports.
"""

from __future__ import annotations

import importlib
import sys

from pursuit_sim import ros_signals

COMMANDS = {"run_pursuit": "pursuit_bringup.launch_pursuit", "replay": "pursuit_bringup.replay"}


def main(argv: list[str] | None = None) -> int:
    ros_signals.catch()
    argv = list(sys.argv[1:] if argv is None else argv)
    command = argv[0] if argv else ""
    if command not in COMMANDS:
        print(f"script_entry: unknown command {command!r} (allowed: {', '.join(COMMANDS)})",
              file=sys.stderr)
        return 2
    module = importlib.import_module(COMMANDS[command])
    return module.guarded_main(argv[1:], ros_signals.first)


def run_pursuit() -> int:
    """The ``run_pursuit`` console script's (``ros2 run pursuit_bringup run_pursuit``)."""
    return main(["run_pursuit", *sys.argv[1:]])


if __name__ == "__main__":
    sys.exit(main())
