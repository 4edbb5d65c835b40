"""RViz markers of one tick: obstacles, robots coloured by team, evaders by type.

A DELETEALL comes first in every array, so markers of a previous tick (a dismissed
team, a relocated evader) never linger. Cells are drawn at their centres in the map
frame (resolution metres per cell).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from builtin_interfaces.msg import Duration, Time
from geometry_msgs.msg import Point, Vector3
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

from .grid import Grid

TEAM_COLOURS = (
    (0.12, 0.47, 0.71), (1.0, 0.50, 0.05), (0.17, 0.63, 0.17), (0.84, 0.15, 0.16),
    (0.58, 0.40, 0.74), (0.55, 0.34, 0.29), (0.89, 0.47, 0.76), (0.74, 0.74, 0.13),
)
SEARCHING = (0.6, 0.6, 0.6)
EVADER_COLOURS = {1: (0.2, 0.8, 0.2), 2: (0.95, 0.8, 0.1), 3: (1.0, 0.45, 0.0), 4: (0.85, 0.1, 0.1)}
ROMAN = {1: "I", 2: "II", 3: "III", 4: "IV"}


def _rgba(rgb: tuple[float, float, float], alpha: float = 1.0) -> ColorRGBA:
    return ColorRGBA(r=rgb[0], g=rgb[1], b=rgb[2], a=alpha)


def _centre(grid: Grid, cell: int, resolution: float, z: float = 0.0) -> Point:
    x, y = grid.coords(cell)
    return Point(x=(x + 0.5) * resolution, y=(y + 0.5) * resolution, z=z)


def _marker(header: Header, ns: str, mid: int, kind: int, scale: float,
            colour: ColorRGBA) -> Marker:
    marker = Marker(header=header, ns=ns, id=mid, type=kind, action=Marker.ADD,
                    lifetime=Duration(sec=0), color=colour)
    marker.pose.orientation.w = 1.0
    marker.scale = Vector3(x=scale, y=scale, z=scale)
    return marker


def tick_markers(grid: Grid, stamp: Time, predator_cells: Sequence[int],
                 online: Sequence[bool], evader_cells: Sequence[int],
                 evader_types: Sequence[int], teams: Mapping[int, Sequence[int]],
                 frame_id: str = "map", resolution: float = 1.0) -> MarkerArray:
    header = Header(stamp=stamp, frame_id=frame_id)
    markers = [Marker(header=header, action=Marker.DELETEALL)]
    obstacles = _marker(header, "obstacles", 0, Marker.CUBE_LIST, resolution,
                        _rgba((0.2, 0.2, 0.2)))
    obstacles.points = [_centre(grid, int(c), resolution) for c in
                        (i for i in range(grid.n_cells) if grid.blocked_flat[i])]
    markers.append(obstacles)
    team_of = {p: e for e, members in teams.items() for p in members}
    for i, cell in enumerate(predator_cells):
        evader = team_of.get(i)
        rgb = SEARCHING if evader is None else TEAM_COLOURS[evader % len(TEAM_COLOURS)]
        robot = _marker(header, "predators", i, Marker.SPHERE, 0.8 * resolution,
                        _rgba(rgb, 1.0 if online[i] else 0.3))
        robot.pose.position = _centre(grid, cell, resolution, 0.4 * resolution)
        markers.append(robot)
    for j, (cell, kind) in enumerate(zip(evader_cells, evader_types, strict=True)):
        evader = _marker(header, "evaders", j, Marker.CYLINDER, 0.8 * resolution,
                         _rgba(EVADER_COLOURS.get(kind, (1.0, 1.0, 1.0))))
        evader.pose.position = _centre(grid, cell, resolution, 0.4 * resolution)
        label = _marker(header, "evader_labels", j, Marker.TEXT_VIEW_FACING,
                        0.7 * resolution, _rgba((1.0, 1.0, 1.0)))
        label.pose.position = _centre(grid, cell, resolution, 1.3 * resolution)
        label.text = f"E{j} ({ROMAN.get(kind, kind)})"
        markers.extend((evader, label))
    return MarkerArray(markers=markers)
