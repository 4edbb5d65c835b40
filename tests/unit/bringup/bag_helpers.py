"""Test helpers: pursuit bags built without rclpy, and messages as plain values.

``episode_to_bag`` writes what the world and coordinator would publish for an
``EpisodeLog`` (map, one WorldState per row, teams per tick, capture events), with
rosbags message objects, so ``episode_log_from_bag`` can be checked against the log.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np

from pursuit_bringup.bag_io import LATCHED, BagWriter, qos
from pursuit_bringup.episode import EpisodeLog

PROTOCOL = qos("reliable", "volatile", depth=50)
U16 = np.uint16


def plain(value: Any) -> Any:
    """A message as nested dicts/lists (rosbags dataclasses hold numpy arrays)."""
    if dataclasses.is_dataclass(value):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    return value


class Builder:
    """Message constructors of a typestore, with the boilerplate fields filled in."""

    def __init__(self, typestore):
        self.types = typestore.types

    def type(self, name: str):
        return self.types[name]

    def header(self, sec: int = 0):
        time = self.types["builtin_interfaces/msg/Time"](sec=sec, nanosec=0)
        return self.types["std_msgs/msg/Header"](stamp=time, frame_id="map")

    def cell(self, index: int, width: int):
        return self.types["pursuit_msgs/msg/Cell"](x=index % width, y=index // width)

    def occupancy(self, log: EpisodeLog):
        t = self.types
        origin = t["geometry_msgs/msg/Pose"](
            position=t["geometry_msgs/msg/Point"](x=0.0, y=0.0, z=0.0),
            orientation=t["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0))
        info = t["nav_msgs/msg/MapMetaData"](
            map_load_time=self.header().stamp, resolution=1.0, width=log.width,
            height=log.height, origin=origin)
        data = np.array([100 if b else 0 for row in log.blocked for b in row], dtype=np.int8)
        return t["nav_msgs/msg/OccupancyGrid"](header=self.header(), info=info, data=data)

    def world_state(self, log: EpisodeLog, k: int):
        t, w = self.types, log.width
        last = len(log.predator_cells) - 1
        predators = [t["pursuit_msgs/msg/PredatorState"](id=i, cell=self.cell(c, w),
                                                           online=True, missed_ticks=0)
                     for i, c in enumerate(log.predator_cells[k])]
        evaders = [t["pursuit_msgs/msg/EvaderState"](id=j, type=log.evader_types[j],
                                                       cell=self.cell(c, w))
                   for j, c in enumerate(log.evader_cells[k])]
        done = [c for c in log.captures if c["tick"] <= k]
        captured = [c["evader_id"] for c in log.captures if c["tick"] == k]
        return t["pursuit_msgs/msg/WorldState"](
            header=self.header(k), tick=k, width=w, height=log.height, topology="torus",
            predators=predators, evaders=evaders, captures=len(done),
            captured_evaders=np.array(captured, dtype=U16), finished=k == last, censored=False)

    def teams(self, log: EpisodeLog, k: int, dropped: int = 0):
        """The teams of tick k; ``dropped``, the coordinator's own count, where the
        store's TeamAssignmentArray has the field (a store of older definitions may not)."""
        t = self.types
        teams = [t["pursuit_msgs/msg/TeamAssignment"](
            evader_id=e, evader_type=log.evader_types[e], members=np.array(m, dtype=U16),
            strategy="association", rule="a1 => b2", support=0.5, confidence=0.75,
            formed_tick=k) for e, m in log.teams[k].items()]
        kind = t["pursuit_msgs/msg/TeamAssignmentArray"]
        return kind(header=self.header(k), tick=k, teams=teams, sightings=[],
                    missing_inputs=np.array([], dtype=U16), **drop_field(kind, dropped))

    def capture(self, log: EpisodeLog, c: dict[str, Any]):
        w = log.width
        return self.types["pursuit_msgs/msg/CaptureEvent"](
            header=self.header(c["tick"]), tick=c["tick"], evader_id=c["evader_id"],
            evader_type=c["evader_type"], cell=self.cell(c["cell"], w), rule=c["rule"],
            team=np.array(c["team"] if c["assigned"] else [], dtype=U16),
            rewarded=np.array(c["team"], dtype=U16), reward=float(c["reward"]),
            relocated_to=self.cell(c["relocated_to"], w))


def episode_to_bag(log: EpisodeLog, path: Path, prefix: str = "/pursuit",
                   storage: str = "mcap") -> Path:
    """The bag a recorder would have written for this episode (stamps 1 ms apart)."""
    with BagWriter(path, storage) as bag:
        build = Builder(bag.typestore)
        stamp = iter(range(1_000_000, 10**12, 1_000_000))
        bag.write_message(f"{prefix}/map", "nav_msgs/msg/OccupancyGrid", build.occupancy(log),
                          next(stamp), [LATCHED])
        for k in range(len(log.predator_cells)):
            bag.write_message(f"{prefix}/world_state", "pursuit_msgs/msg/WorldState",
                              build.world_state(log, k), next(stamp), [PROTOCOL])
            if k < len(log.teams):
                bag.write_message(f"{prefix}/teams", "pursuit_msgs/msg/TeamAssignmentArray",
                                  build.teams(log, k), next(stamp), [PROTOCOL])
            for c in (c for c in log.captures if c["tick"] == k + 1):
                bag.write_message(f"{prefix}/captures", "pursuit_msgs/msg/CaptureEvent",
                                  build.capture(log, c), next(stamp), [PROTOCOL])
    return Path(path)


def small_log() -> EpisodeLog:
    """A 5 x 4 torus episode of 4 ticks: a wrap, a capture with relocation, two teams."""
    blocked = [[False] * 5 for _ in range(4)]
    blocked[2][2] = blocked[1][2] = True
    capture = {"tick": 3, "evader_id": 1, "evader_type": 2, "cell": 13, "rule": 1,
               "team": [0, 1], "assigned": True, "reward": 8.0, "relocated_to": 0}
    return EpisodeLog(
        width=5, height=4, blocked=blocked, evader_types=[1, 2],
        predator_cells=[[5, 19], [6, 14], [7, 14], [8, 14], [9, 14]],
        evader_cells=[[4, 12], [0, 13], [0, 13], [1, 0], [1, 0]],
        teams=[{}, {1: [0, 1]}, {1: [0, 1], 0: [1]}, {0: [1]}],
        captures=[capture])


def drop_field(kind, dropped: int) -> dict[str, int]:
    """``dropped_messages=dropped`` for a message type that has the field, else nothing
    (rosbags' types take every field, and a bag of older definitions lacks this one)."""
    return {"dropped_messages": dropped} if "dropped_messages" in kind.__dataclass_fields__ else {}
