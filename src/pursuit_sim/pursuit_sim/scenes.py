"""Hand-drawn scenes: an ASCII map with agents, for tests and small scenarios.

Rows are drawn north first (the top row is the largest y), so a scene reads like the
map in the ``map`` frame: '#' obstacle, '.' free, '0'-'9' predators, 'a'-'j' evaders.
"""

from __future__ import annotations

import numpy as np


def parse_scene(rows: list[str]) -> tuple[np.ndarray, dict[int, int], dict[int, int]]:
    """(blocked[y, x], predator cell by id, evader cell by id) of an ASCII scene."""
    height, width = len(rows), len(rows[0])
    if any(len(r) != width for r in rows):
        raise ValueError("ragged scene: every row must have the same length")
    blocked = np.zeros((height, width), dtype=bool)
    predators, evaders = {}, {}
    for row_index, row in enumerate(rows):
        y = height - 1 - row_index
        for x, ch in enumerate(row):
            cell = y * width + x
            if ch == "#":
                blocked[y, x] = True
            elif ch.isdigit():
                predators[int(ch)] = cell
            elif ch.isalpha():
                evaders[ord(ch) - ord("a")] = cell
            elif ch != ".":
                raise ValueError(f"unknown scene character {ch!r}")
    return blocked, predators, evaders
