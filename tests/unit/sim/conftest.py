"""Shared helpers for the simulator's unit tests: ASCII scenes and small configs."""

from __future__ import annotations

import numpy as np
import pytest

from pursuit_sim.config import WorldConfig
from pursuit_sim.world import World


def pytest_configure(config):
    config.addinivalue_line("markers", "unit: fast ROS-free unit tests")


def parse_scene(rows: list[str]):
    """Rows drawn north first; '#' obstacle, '0'-'9' predators, 'a'-'j' evaders.

    Returns (blocked[y, x], predator cells by id, evader cells by id).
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
    assert sorted(preds) == list(range(len(preds))), "predator ids must be 0..n-1"
    assert sorted(evs) == list(range(len(evs))), "evader ids must be a.. in order"
    return blocked, [preds[i] for i in range(len(preds))], [evs[i] for i in range(len(evs))]


def build_scene(rows: list[str], types=None, topology: str = "bounded", **overrides) -> World:
    blocked, preds, evs = parse_scene(rows)
    config = WorldConfig(topology=topology, **overrides)
    return World.from_scene(blocked, preds, evs, types, config)


@pytest.fixture
def scene():
    return build_scene


def grid_scene(rows: list[str], topology: str = "bounded"):
    """(Grid, predator cells, evader cells) of an ASCII scene."""
    from pursuit_sim.grid import Grid

    blocked, preds, evs = parse_scene(rows)
    return Grid(blocked, topology), preds, evs


@pytest.fixture
def gscene():
    return grid_scene
