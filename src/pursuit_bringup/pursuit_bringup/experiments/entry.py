"""``scripts/experiment.sh``'s entry point: Ctrl-C or SIGTERM at any moment is one line.

    python3 -m pursuit_bringup.experiments.entry run|train|fig2|fig3|table3|all|report ...

Each command's ``main`` turns an interrupt into its own line (what it kept, exit status
130) once it runs; but its module's imports (numpy, pandas, scipy: a second or two)
come first, and an interrupt there was a traceback. Here the interrupt is caught from
the first statement on, the command's module imported inside the guard.
"""

from __future__ import annotations

import signal
import sys

from pursuit_sim.ros_signals import raise_interrupt

MODULES = {"run": "pursuit_bringup.headless", "train": "pursuit_bringup.train_cli",
           **{c: "pursuit_bringup.experiments.cli"
              for c in ("fig2", "fig3", "table3", "all", "report")}}


def main(argv: list[str] | None = None) -> int:
    signal.signal(signal.SIGTERM, raise_interrupt)  # a kill stops as Ctrl-C does
    argv = list(sys.argv[1:] if argv is None else argv)
    command = argv[0] if argv else ""
    if command not in MODULES:
        print(f"experiment.sh: unknown command {command!r} (allowed: "
              f"{', '.join(MODULES)})", file=sys.stderr)
        return 2
    try:
        import importlib

        module = importlib.import_module(MODULES[command])
        # the experiments' cli reads the command itself; run and train take their options
        return module.main(argv if MODULES[command].endswith(".cli") else argv[1:])
    except KeyboardInterrupt:
        fresh = "\n" if sys.stderr.isatty() else ""  # after a terminal's "^C"
        print(f"{fresh}experiment.sh {command}: interrupted while starting; nothing "
              "written", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
