"""The robot node's parameters, declared and validated at start-up in one place, so a
bad value stops the node with one line before it joins the graph."""

from __future__ import annotations

from dataclasses import dataclass

from pursuit_sim.capture_probability import CaptureWeights
from pursuit_sim.grid import TOPOLOGIES
from pursuit_sim.ros_interface import Topics, declare_executor
from pursuit_sim.ros_parameters import (
    ParameterError,
    declare_dataclass,
    declare_value,
    given_parameters,
)

from .params import PredatorParams
from .ros_motion_parameters import MotionParameters, declare_motion


@dataclass(frozen=True)
class RobotParameters:
    predator_id: int
    params: PredatorParams
    weights: CaptureWeights
    motion: MotionParameters
    topics: Topics
    executor_kind: str
    topology: str
    expected_predators: int
    input_timeout: float
    expect_coordinator: bool
    exit_on_finish: bool


def declare_robot(node) -> RobotParameters:
    predator_id = declare_value(node, "id", -1, "this robot's id, 0..n-1")
    if predator_id < 0:
        raise ParameterError("parameter id is required: an integer >= 0")
    params = PredatorParams(**declare_dataclass(node, PredatorParams)).validate()
    weights = CaptureWeights(*(declare_value(node, k, v, "capture weight") for k, v in
                               (("l1", 0.4), ("l2", 0.2), ("l3", 0.2), ("l4", 0.2))))
    motion = declare_motion(node)
    topics = Topics(declare_value(node, "prefix", "/pursuit", "topic prefix"))
    executor_kind = declare_executor(node)
    topology = declare_value(node, "topology", "torus", "torus | bounded (the world's)")
    if topology not in TOPOLOGIES:
        raise ParameterError(f"parameter topology must be one of {', '.join(TOPOLOGIES)}, "
                             f"got {topology!r}")
    expected = declare_value(node, "n_predators", 10, "robots in the run")
    if expected < 1:
        raise ParameterError(f"parameter n_predators must be >= 1, got {expected}")
    # The world would never address it: it would wait forever. Left unset, n_predators
    # is the world's (PredatorNode._on_run_config), and the check waits for it.
    if predator_id >= expected and "n_predators" in given_parameters(node):
        raise ParameterError(f"parameter id must be < n_predators ({expected}), got "
                             f"{predator_id}")
    # Longer than the coordinator's (2 s), shorter than the world's (5 s): when a robot
    # is missing, the coordinator gives up first and still relays the rest.
    input_timeout = declare_value(node, "input_timeout", 3.0,
                                  "s to wait for a tick's inputs before acting")
    expect_coordinator = declare_value(
        node, "expect_coordinator", True,
        "wait for teams (false: robots relay sightings themselves)")
    exit_on_finish = declare_value(node, "exit_on_finish", True,
                                   "exit when the world says the episode ended")
    if not input_timeout > 0:
        raise ParameterError(f"parameter input_timeout must be > 0, got {input_timeout}")
    return RobotParameters(predator_id, params, weights, motion, topics, executor_kind,
                           topology, expected, input_timeout, expect_coordinator,
                           exit_on_finish)
