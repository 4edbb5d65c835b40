"""From a motion name and a policy file to the brain's motion object.

``motion`` 'greedy' needs no policy; 'joint' and 'factored' load one: the file given, or
the default policy committed with this package (``policies/<learner>.json.gz``, installed
to ``share/pursuit_predator/policies``). Every failure is one ``PolicyError`` line.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pursuit_sim.grid import Grid

from .config import LEARNERS
from .motion import TeamMotion
from .policy import PolicyError, QPolicy, file_sha256, load_policy

MOTIONS = ("greedy", *LEARNERS)
PACKAGE = "pursuit_predator"


def default_policy_path(learner: str) -> Path:
    """The committed policy of ``learner``: in the installed share folder when the
    package is installed, else next to the sources."""
    name = f"{learner}.json.gz"
    try:
        from ament_index_python.packages import (
            PackageNotFoundError,
            get_package_share_directory,
        )
        try:
            installed = Path(get_package_share_directory(PACKAGE)) / "policies" / name
            if installed.is_file():
                return installed
        except PackageNotFoundError:
            pass
    except ImportError:
        pass
    return Path(__file__).resolve().parents[2] / "policies" / name


def resolve_policy(motion: str, policy_file: str = "") -> Path | None:
    if motion not in MOTIONS:
        raise PolicyError(f"motion must be one of {', '.join(MOTIONS)}, got {motion!r}")
    if motion == "greedy":
        return None
    return Path(policy_file) if policy_file else default_policy_path(motion)


def policy_digest(motion: str, policy_file: str = "") -> str | None:
    """The SHA-256 of the policy file a motion runs (None for greedy); OSError if the
    file cannot be read."""
    path = resolve_policy(motion, policy_file)
    return None if path is None else file_sha256(path)


def load_motion_policy(motion: str, policy_file: str = "") -> QPolicy | None:
    """The policy a motion needs (None for greedy), checked against the learner."""
    path = resolve_policy(motion, policy_file)
    if path is None:
        return None
    return load_policy(path, learner=motion)


def build_motion(grid: Grid, policy: QPolicy | None, learning: bool = False,
                 shared: bool = False, rng: np.random.Generator | None = None,
                 epsilon: float = 0.0, alpha: float = 0.1) -> TeamMotion | None:
    if policy is None:
        return None
    return TeamMotion(grid, policy, learning=learning, rng=rng, epsilon=epsilon,
                      alpha=alpha, shared=shared)
