"""The world's messages: core values in, pursuit_msgs / nav_msgs out (no rclpy)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Pose
from nav_msgs.msg import MapMetaData, OccupancyGrid
from pursuit_msgs.msg import CaptureEvent as CaptureEventMsg
from pursuit_msgs.msg import EvaderState, Observation, PredatorState, WorldState
from std_msgs.msg import Header

from .events import CaptureEvent
from .grid import Grid
from .ros_interface import to_cell

OCCUPIED, FREE = 100, 0


def occupancy_grid(grid: Grid, stamp: Time, frame_id: str = "map",
                   resolution: float = 1.0) -> OccupancyGrid:
    """The obstacle mask as an OccupancyGrid: row-major from the bottom-left cell,
    which is exactly the core's cell index order (y grows north)."""
    data = np.where(grid.blocked_flat, OCCUPIED, FREE).astype(np.int8)
    info = MapMetaData(map_load_time=stamp, resolution=float(resolution),
                       width=grid.width, height=grid.height, origin=Pose())
    return OccupancyGrid(header=Header(stamp=stamp, frame_id=frame_id), info=info,
                         data=data.tolist())


def blocked_from_occupancy(message: OccupancyGrid) -> np.ndarray:
    """The [y, x] obstacle mask of an OccupancyGrid (unknown cells count as blocked)."""
    width, height = message.info.width, message.info.height
    data = np.asarray(message.data, dtype=np.int16)
    if width < 1 or height < 1 or data.size != width * height:
        raise ValueError(f"map data has {data.size} cells, not width x height = "
                         f"{width} x {height}")
    return (data != FREE).reshape(height, width)


def world_state(tick: int, grid: Grid, predator_cells: Sequence[int], online: Sequence[bool],
                missed: Sequence[int], evader_cells: Sequence[int], evader_types: Sequence[int],
                captures: int, captured: Sequence[int], stamp: Time, frame_id: str = "map",
                finished: bool = False, censored: bool = False) -> WorldState:
    width = grid.width
    return WorldState(
        header=Header(stamp=stamp, frame_id=frame_id), tick=int(tick), width=width,
        height=grid.height, topology=grid.topology,
        predators=[PredatorState(id=i, cell=to_cell(c, width), online=bool(up),
                                 missed_ticks=int(m))
                   for i, (c, up, m) in enumerate(
                       zip(predator_cells, online, missed, strict=True))],
        evaders=[EvaderState(id=j, type=int(t), cell=to_cell(c, width))
                 for j, (c, t) in enumerate(zip(evader_cells, evader_types, strict=True))],
        captures=int(captures), captured_evaders=[int(e) for e in captured],
        finished=finished, censored=censored)


def observation(tick: int, predator_id: int, seen: Sequence[tuple[int, int, int]], width: int,
                stamp: Time, frame_id: str = "map") -> Observation:
    return Observation(
        header=Header(stamp=stamp, frame_id=frame_id), tick=int(tick),
        predator_id=int(predator_id),
        evaders=[EvaderState(id=int(j), type=int(t), cell=to_cell(c, width)) for j, t, c in seen])


def capture_event(event: CaptureEvent, width: int, stamp: Time,
                  frame_id: str = "map") -> CaptureEventMsg:
    return CaptureEventMsg(
        header=Header(stamp=stamp, frame_id=frame_id), tick=int(event.tick),
        evader_id=int(event.evader_id), evader_type=int(event.evader_type),
        cell=to_cell(event.cell, width), rule=int(event.rule),
        team=[int(p) for p in event.team] if event.assigned else [],
        rewarded=[int(p) for p in event.team], reward=float(event.reward),
        relocated_to=to_cell(event.relocated_to, width))
