"""Atomic JSON files and setting a bad file aside, with one-line reasons.

Generic helpers (no knowledge of what the file holds) so the history store stays
about history. A reader that fails raises JsonFileError whose message is one line.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from pursuit_sim.atomic_file import write_text_atomic


class JsonFileError(ValueError):
    """A JSON file is unreadable or not what was expected; str() is one line."""

    def __init__(self, message: str) -> None:
        super().__init__(one_line(message))


def one_line(text: object) -> str:
    """Collapse whitespace so a message always fits one log line."""
    return " ".join(str(text).split())


def write_json_atomic(path: Path, document: object) -> None:
    """``pursuit_sim.atomic_file.write_text_atomic``: a reader sees the old file or the
    new one, never half of one; a crash leaves at most a stray ".<name>.*.tmp" beside it.
    """
    write_text_atomic(path, json.dumps(document, indent=1, sort_keys=True,
                                       allow_nan=False) + "\n")


def read_json(path: Path) -> object:
    """Parse a JSON file; bad bytes or bad JSON raise JsonFileError (one line).

    Out-of-range numbers such as NaN or Infinity are refused: the writer never
    produces them.
    """
    try:
        text = Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise JsonFileError(f"not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    try:
        return json.loads(text, parse_constant=_refuse_constant)
    except json.JSONDecodeError as exc:
        where = f"line {exc.lineno} column {exc.colno}"
        raise JsonFileError(f"bad JSON ({exc.msg} at {where})") from None
    except RecursionError:
        raise JsonFileError("bad JSON (nested too deeply)") from None


def _refuse_constant(name: str) -> object:
    raise JsonFileError(f"bad JSON (non-finite number {name})")


def set_aside(path: Path) -> Path:
    """Rename `path` to the first free `<name>.corrupt-<n>` (n = 1, 2, ...)."""
    path = Path(path)
    n = 1
    while True:
        target = path.with_name(f"{path.name}.corrupt-{n}")
        if not target.exists():
            os.replace(path, target)
            return target
        n += 1
