"""Helpers for the predator brain's unit tests: ASCII scenes and a shared scene world."""

from __future__ import annotations

import numpy as np
import pytest

from pursuit_sim import scenes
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
    """(grid, predator cells by id, evader cells by id) of an ASCII scene."""
    blocked, preds, evs = scenes.parse_scene(rows)
    return Grid(blocked, topology), preds, evs


def make_open_grid(width: int, height: int, topology: str = "bounded") -> Grid:
    return Grid(np.zeros((height, width), dtype=bool), topology)
