"""Write a file so that a reader sees the old one or the new one, never half of one."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

T = TypeVar("T")


def _umask() -> int:
    mask = os.umask(0)  # read once, at import (the only way to read it is to set it)
    os.umask(mask)
    return mask


_MODE = 0o666 & ~_umask()  # what open() would give a new file: mkstemp's is 0600


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    """``text`` into a temporary file beside ``path``, fsynced, with a new file's usual
    permissions, then renamed over it; a failure leaves no temporary file behind."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp_name, _MODE)
        os.replace(tmp_name, path)
    except BaseException:
        try:
            os.unlink(tmp_name)
        except FileNotFoundError:
            pass
        raise
    return path


def replace_atomic(path: str | os.PathLike, write: Callable[[Path], T]) -> T:
    """``write(temporary)`` a file beside ``path`` (with the same suffix: savefig and
    Pillow read the format from it), fsync it and rename it over ``path``; what ``write``
    returned. A failure or an interrupt leaves neither a temporary nor a half-written
    file."""
    path = Path(path)
    partial = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
    try:
        result = write(partial)
        fd = os.open(partial, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(partial, path)
    except BaseException:
        partial.unlink(missing_ok=True)
        raise
    return result


def unwritable(folder: str | os.PathLike) -> str | None:
    """Why nothing can be written into ``folder`` (made if missing), or None: asked
    before long work whose results go there, so that they are not lost at the end."""
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as error:
        return f"cannot write into {folder} ({error.strerror or error})"
    return None
