"""Processes started as a terminal's foreground job, for the Ctrl-C tests: in a group
of their own with SIGINT at its default (a background job of a non-interactive shell
inherits it ignored), so ``os.killpg(pid, SIGINT)`` is what a terminal's Ctrl-C sends."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
from collections.abc import Iterator


def own_group() -> None:
    """``preexec_fn``: a new process group, SIGINT at its default."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    os.setsid()


@contextlib.contextmanager
def killed_at_the_end(process: subprocess.Popen) -> Iterator[subprocess.Popen]:
    """Whatever the test does, nothing of the group outlives it (SIGKILL to the group)."""
    try:
        yield process
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGKILL)
