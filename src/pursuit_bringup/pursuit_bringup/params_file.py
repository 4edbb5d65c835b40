"""A run's ROS parameters file: one YAML that every node of the graph loads.

``run_pursuit.sh`` writes it into the run folder and starts every node with
``--ros-args --params-file params.yaml`` (robots add ``-p id:=N`` and their namespace),
so a run is reproducible from its folder alone, and the same file works with
``ros2 run`` on a real ROS 2 install. Keys are node names under the prefix; the robots
share one wildcard entry (``/**/predator``).
"""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path
from typing import Any

import yaml

from .run_config import RunConfig


def _clean(values: dict[str, Any]) -> dict[str, Any]:
    """ROS parameter values: tuples as lists; empty lists left out (no ROS type)."""
    out = {}
    for key, value in values.items():
        if isinstance(value, tuple):
            value = list(value)
        if isinstance(value, list) and not value:
            continue
        out[key] = value
    return out


# The nodes' own defaults (s), nested so that the inner wait gives up first: the
# coordinator (2) before the robots (3), the robots before the world (5).
NESTED_TIMEOUTS = {"coordinator": 2.0, "predator": 3.0, "action": 5.0}


def group_timeouts(robots_per_process: int) -> dict[str, float]:
    """The nested timeouts for robots served ``robots_per_process`` to a process.

    A process that serves N robots on one executor answers a tick only after all N have
    sensed (measured: 200 robots in 4 processes of 50 took about 3 s a tick, past the
    coordinator's 2 s, which then formed teams without the last robots, and the
    trajectory left the headless one). So the waits grow with N, one tenth of the
    defaults per robot beyond ten, keeping their order; one robot a process keeps them.
    """
    scale = max(1.0, robots_per_process / 10.0)
    return {} if scale == 1.0 else {k: v * scale for k, v in NESTED_TIMEOUTS.items()}


STARTUP_TIMEOUT = 60.0  # s: the world's own default wait for the graph's discovery
STARTUP_PER_PROCESS = 2.5  # s a process: the wait for graphs of more than 24 processes


def startup_timeout(processes: int) -> float:
    """The world's wait for every robot's discovery, for a graph of ``processes``.

    Processes start one after the other on a small host, each importing rclpy, numpy and
    scipy and then discovering all the others; measured here (2 cores), 62 processes
    took longer than the default 60 s, and the world started without the last robots."""
    return max(STARTUP_TIMEOUT, STARTUP_PER_PROCESS * processes)


def node_parameters(config: RunConfig, prefix: str = "/pursuit",
                    timeouts: dict[str, float] | None = None,
                    summary_path: str = "", history_path: str = "",
                    robots_per_process: int = 1) -> dict[str, dict]:
    """Parameters per node name (without the ros__parameters level). ``timeouts`` (s):
    ``action`` (the world's), ``coordinator`` and ``predator`` (their input timeouts),
    ``input`` (both of those), ``startup`` (the world's wait for the graph); absent keys
    keep the nodes' defaults."""
    timeouts = timeouts or {}
    w = config.world
    world = {**asdict(w), "prefix": prefix, "run_config": json.dumps(config.published()),
             "summary_path": summary_path, "robots_per_process": robots_per_process}
    if "action" in timeouts:
        world["action_timeout"] = float(timeouts["action"])
    if "startup" in timeouts:
        world["startup_timeout"] = float(timeouts["startup"])
    coordinator = {**asdict(config.coordinator), "seed": w.seed, "prefix": prefix,
                   "n_predators": w.n_predators,
                   "history_path": history_path}
    policy = str(Path(config.policy_file).resolve()) if config.policy_file else ""
    predator = {**asdict(config.predator), "motion": config.motion, "prefix": prefix,
                "policy_file": policy, "learn_online": config.learn_online,
                "topology": w.topology, "n_predators": w.n_predators,
                "l1": w.l1, "l2": w.l2, "l3": w.l3, "l4": w.l4}
    if "input" in timeouts:  # one value for both (tests)
        coordinator["input_timeout"] = predator["input_timeout"] = float(timeouts["input"])
    if "coordinator" in timeouts:
        coordinator["input_timeout"] = float(timeouts["coordinator"])
    if "predator" in timeouts:
        predator["input_timeout"] = float(timeouts["predator"])
    base = prefix.rstrip("/")
    return {
        f"{base}/world": _clean(world),
        f"{base}/coordinator": _clean(coordinator),
        "/**/predator": _clean(predator),
        f"{base}/recorder": {"prefix": prefix},
    }


def write_params_file(path: str | Path, parameters: dict[str, dict]) -> Path:
    path = Path(path)
    document = {name: {"ros__parameters": values} for name, values in parameters.items()}
    path.write_text("# ROS 2 parameters of one pursuit run (written by run_pursuit.sh)\n"
                    + yaml.safe_dump(document, sort_keys=False), encoding="utf-8")
    return path
