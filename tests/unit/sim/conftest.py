"""Shared helpers for the simulator's unit tests: ASCII scenes and small configs."""

from __future__ import annotations

import pytest

from pursuit_sim import scenes
from pursuit_sim.config import WorldConfig
from pursuit_sim.world import World


def pytest_configure(config):
    config.addinivalue_line("markers", "unit: fast ROS-free unit tests")


def parse_scene(rows: list[str]):
    """(blocked[y, x], predator cells, evader cells) of an ASCII scene, ids 0..n-1."""
    blocked, preds, evs = scenes.parse_scene(rows)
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
