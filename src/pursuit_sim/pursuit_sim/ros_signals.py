"""SIGINT and SIGTERM for the nodes: noted, never raised (no rclpy here, so a node module
can import this first, before the seconds its other imports take).

rclpy's own handlers (installed by ``rclpy.init``) shut the context down from a thread
of their own and raise KeyboardInterrupt wherever the main thread is: inside a callback
(a "[FATAL] Exception in 'timers' callback" traceback), inside a node's construction
(``RCLError: failed to create timer: the given context is not valid``), or, for a
process whose SIGINT was inherited ignored (a background job of a script), not at all
before ``rclpy.init``. The nodes therefore initialise rclpy without them
(``SignalHandlerOptions.NO``), install ``catch`` as early as they can, and their spin
loops stop at the next turn once ``first()`` names a signal (``ros_interface``), with
one line saying so.

Imported (by ``ros_interface``, early in every node module's imports) in a process that
runs one of the nodes' executables, this module catches the signals at once: a signal
during the rest of the imports (seconds on a loaded machine) is noted too. A test that
imports a node module keeps its own Ctrl-C.
"""

from __future__ import annotations

import os
import signal
import sys

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
_received: list[str] = []


def _note(signum, _frame) -> None:
    _received.append(signal.Signals(signum).name)


def catch() -> None:
    """Note SIGINT and SIGTERM from now on (idempotent). SIGINT is caught even when it
    was inherited ignored, as rclpy's handler would after ``rclpy.init``: every Ctrl-C or
    ``kill -INT`` stops the node, not only those after its start-up."""
    for sig in STOP_SIGNALS:
        signal.signal(sig, _note)


def raise_interrupt(_signum, _frame) -> None:
    """A SIGTERM handler for the commands that stop on KeyboardInterrupt (the headless
    runner, the experiments, the replay): a kill stops them as Ctrl-C does."""
    raise KeyboardInterrupt


def first() -> str | None:
    """The name of the first signal noted since start (or ``clear``), else None."""
    return _received[0] if _received else None


def clear() -> None:
    """Forget the signals noted (tests)."""
    _received.clear()


NODE_EXECUTABLES = ("world_node", "coordinator_node", "predator_node", "predator_group_node",
                    "recorder_node")
if os.path.basename(sys.argv[0] if sys.argv else "") in NODE_EXECUTABLES:
    catch()
