"""Helpers for the predator brain's unit tests: ASCII scenes and a shared scene world."""

from __future__ import annotations

import numpy as np
import pytest

from pursuit_sim.grid import Grid


@pytest.fixture
def scene():
    """``scene(rows, topology="bounded") -> (grid, predator cells, evader cells)``."""
    return parse_scene


@pytest.fixture
def open_grid():
    """``open_grid(width, height, topology="bounded") -> Grid`` without obstacles."""
    return make_open_grid


def parse_scene(rows: list[str], topology: str = "bounded"):
    """Rows drawn north first; '#' obstacle, '0'-'9' predators, 'a'-'j' evaders, '.' free.

    Returns (grid, predator cells by id, evader cells by id).
    """
    height, width = len(rows), len(rows[0])
    assert all(len(r) == width for r in rows), "ragged scene"
    blocked = np.zeros((height, width), dtype=bool)
    preds, evs = {}, {}
    for row_index, row in enumerate(rows):
        y = height - 1 - row_index
        for x, ch in enumerate(row):
            cell = y * width + x
            if ch == "#":
                blocked[y, x] = True
            elif ch.isdigit():
                preds[int(ch)] = cell
            elif ch.isalpha():
                evs[ord(ch) - ord("a")] = cell
            else:
                assert ch == ".", f"unknown scene character {ch!r}"
    return Grid(blocked, topology), preds, evs


def make_open_grid(width: int, height: int, topology: str = "bounded") -> Grid:
    return Grid(np.zeros((height, width), dtype=bool), topology)
