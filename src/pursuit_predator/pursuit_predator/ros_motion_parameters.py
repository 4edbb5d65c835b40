"""The robot node's motion parameters: ``motion``, ``policy_file``, ``learn_online``.

Declared, validated and the policy loaded at start-up, so a bad motion or an unusable
policy file stops the node with one line before it joins the graph.
"""

from __future__ import annotations

from dataclasses import dataclass

from pursuit_sim.ros_parameters import ParameterError, declare_value

from .qlearning.loader import MOTIONS, load_motion_policy
from .qlearning.policy import PolicyError, QPolicy


@dataclass(frozen=True)
class MotionParameters:
    motion: str
    policy_file: str
    learn_online: bool
    policy: QPolicy | None  # None for greedy motion


def declare_motion(node) -> MotionParameters:
    motion = declare_value(node, "motion", "greedy", "greedy | joint | factored (Q-learning)")
    policy_file = declare_value(node, "policy_file", "",
                                "Q-learning policy ('': the committed one)")
    learn_online = declare_value(node, "learn_online", False,
                                 "Q-learning goes on learning during the run")
    return MotionParameters(motion, policy_file, learn_online,
                            motion_policy(motion, policy_file))


def motion_policy(motion: str, policy_file: str) -> QPolicy | None:
    """The policy ``motion`` runs (None for greedy motion); ParameterError if unusable."""
    if motion not in MOTIONS:
        raise ParameterError(f"parameter motion must be one of {', '.join(MOTIONS)}, "
                             f"got {motion!r}")
    try:
        return load_motion_policy(motion, policy_file)
    except PolicyError as error:
        raise ParameterError(f"parameter policy_file: {error}") from None
