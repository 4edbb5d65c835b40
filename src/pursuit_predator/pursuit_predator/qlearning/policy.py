"""A learned policy and its file: gzipped JSON with a format version and a config hash.

The file is written byte for byte the same for the same contents (sorted keys, gzip
with mtime 0), so a seeded training run reproduces it exactly. Loading checks, in this
order, that the file exists, decompresses, parses, is a pursuit policy of a version we
read, that its config hash matches its config, and that the config is the one asked
for; each failure is one ``PolicyError`` line naming the file.

A trained policy's ``training`` record holds the setting it learned in (``world``,
``strategy``); ``setting_differences`` compares it with a run's, so that a runner can
warn when the two differ (a Q-table may be meant to transfer, so it never refuses).
"""

from __future__ import annotations

import gzip
import hashlib
import json
import os
import secrets
import zlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .config import FEATURES_VERSION, QConfig
from .tables import FactoredTable, JointTable

FORMAT = "pursuit-policy"
VERSION = 1
TABLES = {"joint": JointTable, "factored": FactoredTable}
GZIP_MAGIC = b"\x1f\x8b"
# Setting fields a policy's use does not depend on: the episode's seed, and its tick
# limit (training episodes are cut short on purpose: experiment.sh train --ticks 500).
NOT_A_SETTING = ("seed", "max_ticks")


class PolicyError(ValueError):
    """A policy file that cannot be used (one line: the file and the reason)."""


@dataclass
class QPolicy:
    config: QConfig
    table: JointTable | FactoredTable
    training: dict[str, Any] = field(default_factory=dict)
    file_sha256: str = ""  # of the file it was read from ('': made in memory)

    @classmethod
    def empty(cls, config: QConfig) -> QPolicy:
        config.validate()
        return cls(config, TABLES[config.learner]())

    def to_json(self) -> dict[str, Any]:
        return {"format": FORMAT, "version": VERSION, "config": self.config.to_dict(),
                "config_sha256": self.config.sha256(), "training": self.training,
                "table": self.table.to_json()}

    def to_bytes(self) -> bytes:
        text = json.dumps(self.to_json(), sort_keys=True, separators=(",", ":"),
                          allow_nan=False)
        return gzip.compress(text.encode(), compresslevel=9, mtime=0)

    def save(self, path: str | Path) -> str:
        """Write the file atomically (a temporary file beside it, fsynced, renamed over
        it: a reader sees the old file or the new one, and a failure or an interrupt
        leaves no temporary file behind); return its SHA-256."""
        data = self.to_bytes()
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        partial = path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
        try:
            # os.open's mode goes through the umask, as a new file's does (mkstemp: 0600)
            with os.fdopen(os.open(partial, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666),
                           "wb") as handle:
                handle.write(data)
                handle.flush()
                os.fsync(handle.fileno())
            os.replace(partial, path)
        except BaseException:
            partial.unlink(missing_ok=True)
            raise
        return hashlib.sha256(data).hexdigest()

    def setting_differences(self, world: Mapping[str, Any],
                            strategy: str) -> list[tuple[str, Any, Any]]:
        """Where a run's setting (``world``: a RunConfig's world dict, and the team
        formation ``strategy``) differs from the one this policy was trained in, as
        (field, trained, run) in ``world``'s order, strategy last; [] when the file
        records no setting (a policy not made by the trainer)."""
        trained = self.training.get("world")
        if not isinstance(trained, Mapping):
            return []
        out = [(key, trained[key], value) for key, value in world.items()
               if key not in NOT_A_SETTING and key in trained and trained[key] != value]
        if "strategy" in self.training and self.training["strategy"] != strategy:
            out.append(("strategy", self.training["strategy"], strategy))
        return out


def load_policy(path: str | Path, learner: str | None = None) -> QPolicy:
    """Read and check a policy file; ``learner`` (joint or factored) must match when given.

    What a policy's use depends on is the learner and the feature encoding (its
    version); gamma and the reward shape only how it was trained (and online learning,
    which takes them from the file)."""
    path = Path(path)
    if path.is_dir():
        raise PolicyError(f"policy file {path}: is a directory, not a policy file")
    if not path.is_file():
        raise PolicyError(f"policy file {path}: not found")
    try:
        raw = path.read_bytes()
    except OSError as error:
        raise PolicyError(f"policy file {path}: cannot be read "
                          f"({error.strerror or _short(error)})") from None
    if not raw.startswith(GZIP_MAGIC):
        raise PolicyError(f"policy file {path}: not gzipped; a policy file is gzipped JSON "
                          f"(.json.gz), as experiment.sh train writes it")
    try:
        data = json.loads(gzip.decompress(raw))
    except (OSError, EOFError, zlib.error, UnicodeDecodeError, ValueError) as error:
        raise PolicyError(f"policy file {path}: corrupt ({_short(error)})") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise PolicyError(f"policy file {path}: not a {FORMAT} file")
    if data.get("version") != VERSION:
        raise PolicyError(f"policy file {path}: format version {data.get('version')!r}, "
                          f"this code reads version {VERSION}")
    try:
        config = QConfig(**data["config"]).validate()
    except (KeyError, TypeError, ValueError) as error:
        raise PolicyError(f"policy file {path}: bad config ({_short(error)})") from None
    if data.get("config_sha256") != config.sha256():
        raise PolicyError(f"policy file {path}: config hash does not match its config")
    if learner is not None and config.learner != learner:
        raise PolicyError(f"policy file {path}: a {config.learner} policy, "
                          f"motion {learner} needs a {learner} one")
    if config.features_version != FEATURES_VERSION:
        raise PolicyError(f"policy file {path}: features version {config.features_version}, "
                          f"this code encodes version {FEATURES_VERSION}; retrain it")
    try:
        table = TABLES[config.learner].from_json(data["table"])
    except (KeyError, TypeError, ValueError, AttributeError) as error:
        raise PolicyError(f"policy file {path}: bad table ({_short(error)})") from None
    return QPolicy(config, table, dict(data.get("training") or {}),
                   hashlib.sha256(raw).hexdigest())


def file_sha256(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _short(error: BaseException) -> str:
    return str(error).splitlines()[0][:120] if str(error) else type(error).__name__
