"""Mend the include paths that the ROS 2 Jazzy wheels hard-code in their CMake exports.

The wheels were built under /opt/python/cp311-cp311, and the exported CMake targets of
every message package name that interpreter's include directory and its numpy include.
CMake's generate step refuses a target whose include path does not exist ("includes
non-existent path"), so any interface package that depends on another message package
fails to build. We rewrite those paths to this interpreter's include directory and this
venv's numpy include. Idempotent: a second run finds nothing to change.

Usage: python mend_wheel_cmake.py PREFIX   (PREFIX is the venv root holding share/)
"""

from __future__ import annotations

import re
import sys
import sysconfig
from pathlib import Path

import numpy

FOREIGN_PYTHON = re.compile(r"/opt/python/cp\d+-cp\d+[a-z]*/include/python3\.\d+")
FOREIGN_NUMPY = re.compile(
    r"/opt/python/cp\d+-cp\d+[a-z]*/lib/python3\.\d+/site-packages/numpy/(?:_core|core)/include"
)


def mend_text(text: str, python_include: str, numpy_include: str) -> str:
    text = FOREIGN_NUMPY.sub(numpy_include, text)
    return FOREIGN_PYTHON.sub(python_include, text)


def mend_prefix(prefix: Path) -> list[Path]:
    """Rewrite every share/*/cmake/*.cmake under ``prefix``; return the files changed."""
    python_include = sysconfig.get_paths()["include"]
    numpy_include = numpy.get_include()
    changed = []
    for path in sorted(prefix.glob("share/*/cmake/*.cmake")):
        text = path.read_text(encoding="utf-8")
        mended = mend_text(text, python_include, numpy_include)
        if mended != text:
            path.write_text(mended, encoding="utf-8")
            changed.append(path)
    return changed


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print("usage: mend_wheel_cmake.py PREFIX", file=sys.stderr)
        return 2
    changed = mend_prefix(Path(argv[1]))
    if changed:
        print(f"mended hard-coded include paths in {len(changed)} CMake files")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
