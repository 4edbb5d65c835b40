"""A recorded run as the headless runner's ``EpisodeLog``, so one figure fits both.

The bag holds what the world published: the latched map, one WorldState per tick
(tick 0 is the state before the first step, the last one has ``finished``), the
coordinator's teams per tick and the capture events. Cells become indices
``y * width + x``, as in the ROS-free cores.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

from .bag_io import DEFAULT_PREFIX, BagError, normalise_prefix, read_bag
from .episode import EpisodeLog

FREE = 0  # OccupancyGrid value of a free cell; anything else (obstacle, unknown) blocks


def episode_log_from_bag(path: str | os.PathLike, prefix: str = DEFAULT_PREFIX) -> EpisodeLog:
    """The episode of the bag at ``path`` whose topics live under ``prefix``."""
    prefix = normalise_prefix(prefix)
    names = {k: f"{prefix}/{k}" for k in ("map", "world_state", "teams", "captures")}
    bag = read_bag(path, names.values())
    states = _states_by_tick(path, bag.get(names["world_state"], []))
    grid = _only_map(path, bag.get(names["map"], []))
    width, height, blocked = _blocked(grid)
    first = states[0]
    if (first.width, first.height) != (width, height):
        raise BagError(f"{path}: map is {width} x {height} cells but the world state says "
                       f"{first.width} x {first.height}")
    log = EpisodeLog(width, height, blocked, [int(e.type) for e in first.evaders])
    log.predator_cells = [[_index(p.cell, width) for p in s.predators] for s in states]
    log.evader_cells = [[_index(e.cell, width) for e in s.evaders] for s in states]
    log.teams = _teams_per_tick(bag.get(names["teams"], []), len(states) - 1)
    log.captures = _captures(bag.get(names["captures"], []), width)
    return log


def _index(cell: Any, width: int) -> int:
    return int(cell.y) * width + int(cell.x)


def _only_map(path: Any, messages: Sequence[tuple[int, Any]]) -> Any:
    if not messages:
        raise BagError(f"{path}: no map in the bag (was the recorder started with the "
                       f"world's prefix?)")
    return messages[-1][1]


def _blocked(grid: Any) -> tuple[int, int, list[list[bool]]]:
    """(width, height, blocked[y][x]) of an OccupancyGrid (row-major from bottom-left)."""
    width, height = int(grid.info.width), int(grid.info.height)
    data = [int(v) for v in grid.data]
    if width < 1 or height < 1 or len(data) != width * height:
        raise BagError(f"map has {len(data)} cells, not {width} x {height}")
    return width, height, [[data[y * width + x] != FREE for x in range(width)]
                           for y in range(height)]


def _states_by_tick(path: Any, messages: Sequence[tuple[int, Any]]) -> list[Any]:
    """One WorldState per tick 0..T, in tick order (a repeated tick keeps the first)."""
    by_tick: dict[int, Any] = {}
    for _, state in messages:
        by_tick.setdefault(int(state.tick), state)
    if not by_tick:
        raise BagError(f"{path}: no world state in the bag")
    ticks = sorted(by_tick)
    missing = sorted(set(range(ticks[-1] + 1)) - set(ticks))
    if missing:
        shown = ", ".join(map(str, missing[:5])) + (" ..." if len(missing) > 5 else "")
        raise BagError(f"{path}: world state missing for {len(missing)} tick(s): {shown}")
    return [by_tick[t] for t in ticks]


def _teams_per_tick(messages: Sequence[tuple[int, Any]], ticks: int) -> list[dict[int, list[int]]]:
    """{evader: members} for each stepped tick 0..ticks-1 ({} where none was recorded)."""
    teams: list[dict[int, list[int]]] = [{} for _ in range(ticks)]
    seen: set[int] = set()
    for _, array in messages:
        tick = int(array.tick)
        if 0 <= tick < ticks and tick not in seen:
            seen.add(tick)
            teams[tick] = {int(t.evader_id): [int(m) for m in t.members] for t in array.teams}
    return teams


def _captures(messages: Sequence[tuple[int, Any]], width: int) -> list[dict[str, Any]]:
    """Capture dicts with the headless keys: ``team`` are the predators rewarded."""
    out = [capture_dict(event, width) for _, event in messages]
    return sorted(out, key=lambda c: (c["tick"], c["evader_id"]))


def capture_dict(event: Any, width: int) -> dict[str, Any]:
    """A CaptureEvent message as the headless runner's capture dict (a subset)."""
    return {
        "tick": int(event.tick),
        "evader_id": int(event.evader_id),
        "evader_type": int(event.evader_type),
        "cell": _index(event.cell, width),
        "rule": int(event.rule),
        "team": [int(p) for p in event.rewarded],
        "assigned": len(event.team) > 0,
        "reward": float(event.reward),
        "relocated_to": _index(event.relocated_to, width),
    }
