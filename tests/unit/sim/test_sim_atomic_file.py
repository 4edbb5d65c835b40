"""Atomic writes: the whole text or the old file, and a new file's usual permissions
(mkstemp's own are 0600: summary.json was unreadable to anyone but its writer)."""

from __future__ import annotations

import os

import pytest

from pursuit_sim.atomic_file import unwritable, write_text_atomic

pytestmark = pytest.mark.unit


def test_the_text_lands_whole_with_the_usual_permissions(tmp_path):
    mask = os.umask(0o022)
    try:
        path = write_text_atomic(tmp_path / "a" / "summary.json", "{}\n")
    finally:
        os.umask(mask)
    assert path.read_text() == "{}\n"
    assert path.stat().st_mode & 0o777 == 0o666 & ~mask
    assert [p.name for p in path.parent.iterdir()] == ["summary.json"]  # no temp left


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "summary.json"
    path.write_text("old\n")
    with pytest.raises(TypeError):
        write_text_atomic(path, None)  # type: ignore[arg-type]
    assert path.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["summary.json"]


def test_unwritable_makes_the_folder_or_says_why_not(tmp_path):
    assert unwritable(tmp_path / "new" / "deeper") is None
    made = tmp_path / "new" / "deeper"
    assert made.is_dir() and not any(made.iterdir())
    (tmp_path / "file").write_text("")
    assert unwritable(tmp_path / "file" / "sub") == \
        f"cannot write into {tmp_path}/file/sub (Not a directory)"
