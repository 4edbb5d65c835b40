"""``summary.json``: the one record of an episode, the same schema from both runners.

The world node writes it at the end of a ROS run and the headless runner prints it, so
a run over ROS and a headless run of the same seed and config can be compared field by
field (``trajectory_sha256`` included). The schema is documented in the README.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from .atomic_file import write_text_atomic
from .metrics import EpisodeMetrics

SCHEMA = "pursuit-summary/1"
POLICY_DIGEST = "policy_sha256"  # run_config's key beside the RunConfig sections


def episode_summary(metrics: EpisodeMetrics, config: Mapping[str, Any], *,
                    runner: str, width: int,
                    dropped_messages: Mapping[str, int] | None = None,
                    dropped_by_nodes: Mapping[str, int] | None = None,
                    missed_actions: int = 0,
                    offline_predators: Iterable[int] = (),
                    faults: Mapping[str, int] | None = None,
                    fault_events: Iterable[Mapping[str, Any]] = (),
                    wall_seconds: float | None = None) -> dict[str, Any]:
    """The summary dict; ``config`` is the run's configuration as the world publishes it
    (``RunConfig.published``: ``to_dict`` and the policy's digest, which becomes a field
    of its own), or its world section alone for a world started by hand."""
    base = metrics.summary()
    config = dict(config)
    policy_sha256 = config.pop(POLICY_DIGEST, None)
    world = config.get("world", {})
    captures = [
        {
            "tick": c["tick"],
            "evader": c["evader_id"],
            "type": c["evader_type"],
            "cell": list(divmod(c["cell"], width))[::-1],
            "rule": c["rule"],
            "team": c["team"],
            "assigned": c["assigned"],
            "reward": c["reward"],
            "ticks_since_sighting": c["ticks_since_sighting"],
        }
        for c in base["captures"]
    ]
    return {
        "schema": SCHEMA,
        "runner": runner,
        "seed": world.get("seed"),
        "config": config,
        "policy_sha256": policy_sha256,
        "ticks": base["ticks"],
        "captures": captures,
        "n_captures": base["n_captures"],
        "capture_time": base["capture_time"],
        "censored": base["censored"],
        "total_reward": base["total_reward"],
        "predator_moves": base["predator_moves"],
        "pursuit_benefit": base["pursuit_benefit"],
        "mean_sighting_to_capture": base["mean_sighting_to_capture"],
        "rewards": base["rewards"],
        "invalid_actions": base["invalid_actions"],
        "trajectory_sha256": base["trajectory_hash"],
        "dropped_messages": dict(sorted((dropped_messages or {}).items())),
        "dropped_by_nodes": nodes_that_dropped(dropped_by_nodes or {}),
        "missed_actions": int(missed_actions),
        "offline_predators": sorted(int(p) for p in offline_predators),
        "faults": dict(sorted((faults or {}).items())),
        "fault_events": [dict(e) for e in fault_events],
        "wall_seconds": None if wall_seconds is None else round(float(wall_seconds), 3),
    }


# Fields that describe how a run went over the wire, not what happened in the world.
TRANSPORT_FIELDS = ("runner", "dropped_messages", "dropped_by_nodes", "missed_actions",
                    "faults", "fault_events", "wall_seconds")


class DropTally:
    """Each node's own count of dropped messages from the counts its messages carry
    (``dropped_messages`` of every action or teams message: its count so far).

    The highest count heard is kept: another writer on a robot's topic (two robots
    started with one id, a fuzzer) must not lower it. A robot restarted with the same
    id counts from 0 again: once the world has seen it rejoin (``renewed``), a count
    below the highest starts a new count, and the old one is kept and added. (A robot
    restarted before it was marked offline, or a restarted coordinator, shows only
    the highest of its counts.)"""

    def __init__(self) -> None:
        self._highest: dict[str, int] = {}
        self._before: dict[str, int] = {}  # the counts of earlier incarnations
        self._renewed: set[str] = set()

    def renewed(self, name: str) -> None:
        """The node rejoined: its next count may be a new process's."""
        self._renewed.add(name)

    def note(self, name: str, count: int) -> None:
        highest = self._highest.get(name, 0)
        if name in self._renewed:
            self._renewed.discard(name)
            if count < highest:  # a new process: the old one's count is final
                self._before[name] = self._before.get(name, 0) + highest
                self._highest[name] = int(count)
                return
        if count > highest:
            self._highest[name] = int(count)

    @property
    def counts(self) -> dict[str, int]:
        """Node name -> its drops, as ``nodes_that_dropped`` lists them."""
        return nodes_that_dropped({name: self._before.get(name, 0) + highest
                                   for name, highest in self._highest.items()})


def nodes_that_dropped(counts: Mapping[str, int]) -> dict[str, int]:
    """The nodes that dropped messages (none: ``{}``), "coordinator" first, then the
    robots by id (``predator_2`` before ``predator_10``)."""
    def order(name: str) -> tuple[int, int, str]:
        _, _, number = name.rpartition("_")
        return (name != "coordinator", int(number) if number.isdigit() else -1, name)
    return {name: int(counts[name]) for name in sorted(counts, key=order) if counts[name]}


def comparable(summary: Mapping[str, Any]) -> dict[str, Any]:
    """The summary without transport fields: equal for equal trajectories."""
    return {k: v for k, v in summary.items() if k not in TRANSPORT_FIELDS}


def write_summary(summary: Mapping[str, Any], path: str | os.PathLike) -> Path:
    """Write atomically (``write_text_atomic``), so a reader never sees half a file."""
    return write_text_atomic(path, json.dumps(summary, indent=2, sort_keys=False) + "\n")
