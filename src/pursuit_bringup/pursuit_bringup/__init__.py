"""Running pursuits: the runners, the recorder, the replay, the experiments."""

from __future__ import annotations

import os
from pathlib import Path


def checkout_root() -> Path:
    """The checkout the scripts run from (``PURSUIT_ROOT``, which env.sh and every script
    export; else the working directory): where ``runs/`` and ``scripts/`` are."""
    return Path(os.environ.get("PURSUIT_ROOT", Path.cwd())).resolve()
