"""What besides its config decides an episode: the Python sources it runs through (the
four packages but the experiments' own code) and, for a Q-learning motion, the bytes of
its policy file. The journal keeps each episode with
it, so a resumed run never mixes in episodes of other code or another policy."""

from __future__ import annotations

import hashlib
import importlib.util
import json
from functools import cache
from pathlib import Path

from pursuit_predator.qlearning.loader import policy_digest

from ..run_config import RunConfig

# The packages an episode runs through; the experiments' own code (tables, figures,
# report) decides no episode and is left out, so a change there keeps the journal.
EPISODE_PACKAGES = ("pursuit_sim", "pursuit_predator", "pursuit_coordinator",
                    "pursuit_bringup")
LEFT_OUT = ("experiments",)


@cache
def code_digest() -> str:
    """``sources_digest`` of ``EPISODE_PACKAGES``, once a process."""
    return sources_digest(EPISODE_PACKAGES)


def sources_digest(packages: tuple[str, ...]) -> str:
    """SHA-256 over the Python sources (path and bytes) of importable ``packages``,
    but for their sub-packages named in ``LEFT_OUT``."""
    digest = hashlib.sha256()
    for package in packages:
        spec = importlib.util.find_spec(package)
        for folder in spec.submodule_search_locations:
            root = Path(folder).resolve()
            for path in sorted(root.rglob("*.py")):
                relative = path.relative_to(root)
                if relative.parts[0] in LEFT_OUT:
                    continue
                digest.update(f"{package}/{relative.as_posix()}\0".encode())
                digest.update(path.read_bytes())
    return digest.hexdigest()


_policy_digest = cache(policy_digest)  # read once per file, for every episode


def provenance(config: RunConfig) -> str:
    """The episode's code and policy, as one string (equal for equal provenance)."""
    policy = None if config.motion == "greedy" else _policy_digest(config.motion,
                                                                   config.policy_file)
    return json.dumps({"code": code_digest(), "policy": policy}, sort_keys=True)
