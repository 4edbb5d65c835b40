"""Build the whole pursuit graph in one process: world, coordinator, N robots.

Each node gets its parameters as rclpy parameter overrides, the same values that the
shell scripts pass with --ros-args, built from one RunConfig.
"""

from __future__ import annotations

import json
from dataclasses import asdict

from rclpy.parameter import Parameter

from pursuit_bringup.run_config import RunConfig
from pursuit_coordinator.coordinator_node import CoordinatorNode
from pursuit_predator.predator_node import PredatorNode
from pursuit_sim.world_node import WorldNode


def _params(values: dict) -> list[Parameter]:
    out = []
    for name, value in values.items():
        if isinstance(value, tuple):
            value = list(value)
        if isinstance(value, list) and not value:
            continue
        out.append(Parameter(name, value=value))
    return out


def world_parameters(config: RunConfig, **extra) -> list[Parameter]:
    world = asdict(config.world)
    return _params({**world, "run_config": json.dumps(config.published()), **extra})


def coordinator_parameters(config: RunConfig, **extra) -> list[Parameter]:
    return _params({**asdict(config.coordinator), "seed": config.seed,
                    "n_predators": config.world.n_predators, **extra})


def predator_parameters(config: RunConfig, predator_id: int, **extra) -> list[Parameter]:
    w = config.world
    return _params({**asdict(config.predator), "id": predator_id, "motion": config.motion,
                    "policy_file": config.policy_file, "learn_online": config.learn_online,
                    "topology": w.topology, "n_predators": w.n_predators,
                    "l1": w.l1, "l2": w.l2, "l3": w.l3, "l4": w.l4, **extra})


def build_graph(context, config: RunConfig, prefix: str = "/pursuit", timeouts=None):
    """(world, coordinator, robots): every node of one pursuit, not yet spinning."""
    common = {"prefix": prefix}
    timeouts = timeouts or {}
    world = WorldNode(context=context, parameter_overrides=world_parameters(
        config, **common, **timeouts.get("world", {})), namespace=prefix)
    coordinator = CoordinatorNode(context=context, parameter_overrides=coordinator_parameters(
        config, **common, **timeouts.get("coordinator", {})), namespace=prefix)
    robots = [PredatorNode(context=context, namespace=f"{prefix}/predator_{i}",
                           parameter_overrides=predator_parameters(
                               config, i, **common, **timeouts.get("predator", {})))
              for i in range(config.world.n_predators)]
    return world, coordinator, robots


def run_graph(context, executor, config: RunConfig, timeout: float, timeouts=None,
              during=None) -> dict:
    """Build the graph, spin it (bounded) to the episode's end, destroy it; the world's
    summary. ``during(world, robots)`` may act on the graph between spins and return
    nodes it destroyed itself."""
    from ros_helpers import spin_until

    world, coordinator, robots = build_graph(context, config, timeouts=timeouts)
    nodes = [world, coordinator, *robots]
    gone: list = []
    for node in nodes:
        executor.add_node(node)
    try:
        if during is not None:
            gone = during(world, robots) or []
        assert spin_until(executor, lambda: world.finished, timeout=timeout)
        return world.summary()
    finally:
        for node in nodes:
            if node not in gone:
                node.destroy_node()
