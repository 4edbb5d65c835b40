"""One pursuit run's configuration, shared by the ROS launcher and the headless runner.

A ``RunConfig`` bundles the world, robot and coordinator parameters with the run-level
choices (motion). Both runners build it from the same command-line options (see
``options.py``), so "the same seed and config" means the same object on both sides;
``to_dict`` is what ``summary.json`` records under ``config``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields, replace
from typing import Any

from pursuit_coordinator.params import CoordinatorParams
from pursuit_predator.params import PredatorParams
from pursuit_predator.qlearning.loader import MOTIONS as PREDATOR_MOTIONS
from pursuit_predator.qlearning.loader import policy_digest
from pursuit_sim.config import WorldConfig
from pursuit_sim.summary import POLICY_DIGEST

MOTIONS = PREDATOR_MOTIONS
DEFAULT_MOTION = "greedy"  # RunConfig(): the baseline the cores and tests start from
# The command line's default: the paper's full method (its Q-learning, the team as one
# agent) with the committed policy. Over seeds 0..99 of the paper's setting it is within
# noise of greedy motion (docs/algorithm.md, "Q-learning motion").
RUN_DEFAULT_MOTION = "joint"


@dataclass(frozen=True)
class RunConfig:
    """Everything that decides a pursuit's trajectory."""

    world: WorldConfig = field(default_factory=WorldConfig)
    predator: PredatorParams = field(default_factory=PredatorParams)
    coordinator: CoordinatorParams = field(default_factory=CoordinatorParams)
    motion: str = DEFAULT_MOTION
    policy_file: str = ""       # '' : the committed policy of a Q-learning motion
    learn_online: bool = False  # Q-learning motions go on learning during the run

    def validate(self) -> RunConfig:
        if self.motion not in MOTIONS:
            raise ValueError(f"motion must be one of {', '.join(MOTIONS)}, got {self.motion!r}")
        if not isinstance(self.policy_file, str):
            raise ValueError(f"policy_file must be a path, got {self.policy_file!r}")
        if not isinstance(self.learn_online, bool):
            raise ValueError(f"learn_online must be true or false, got {self.learn_online!r}")
        self.world.validate()
        self.predator.validate()
        self.coordinator.validate()
        if self.predator.radius != self.world.radius:
            raise ValueError("predator radius must equal the world's alert radius")
        return self

    @property
    def seed(self) -> int:
        return self.world.seed

    def to_dict(self) -> dict[str, Any]:
        world = asdict(self.world)
        world["evader_types"] = list(self.world.resolved_evader_types())
        return {
            "world": world,
            "predator": asdict(self.predator),
            "coordinator": asdict(self.coordinator),
            "motion": self.motion,
            "policy_file": self.policy_file,
            "learn_online": self.learn_online,
        }

    def published(self) -> dict[str, Any]:
        """``to_dict`` and ``policy_sha256``, the SHA-256 of the policy file the robots must
        run (None for greedy motion, or a file that cannot be read: the robots then
        refuse it themselves): the ``run_config`` the world publishes, which the robots
        check their policy against, and the summaries' record of it."""
        try:
            digest = policy_digest(self.motion, self.policy_file)
        except OSError:
            digest = None
        return {**self.to_dict(), POLICY_DIGEST: digest}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> RunConfig:
        """Inverse of ``to_dict``; unknown keys are errors, not silently ignored."""
        unknown = sorted(set(data) - {"world", "predator", "coordinator", "motion",
                                      "policy_file", "learn_online", POLICY_DIGEST})
        if unknown:
            raise ValueError(f"unknown run config section(s): {', '.join(unknown)}")
        world = _build(WorldConfig, data.get("world", {}), "world")
        predator = _build(PredatorParams, data.get("predator", {}), "predator")
        coordinator = _build(CoordinatorParams, data.get("coordinator", {}), "coordinator")
        return cls(world, predator, coordinator, data.get("motion", DEFAULT_MOTION),
                   data.get("policy_file", ""), data.get("learn_online", False)).validate()

    def with_world(self, **changes: Any) -> RunConfig:
        """A copy with world fields changed; radius-coupled robot fields follow."""
        world = replace(self.world, **changes)
        predator = replace(self.predator, radius=world.radius,
                           sight_through_obstacles=world.sight_through_obstacles)
        return replace(self, world=world, predator=predator)


def _build(kind: type, values: dict[str, Any], section: str) -> Any:
    known = {f.name for f in fields(kind)}
    unknown = sorted(set(values) - known)
    if unknown:
        raise ValueError(f"unknown {section} parameter(s): {', '.join(unknown)}")
    if "evader_types" in values:
        values = {**values, "evader_types": tuple(values["evader_types"])}
    return kind(**values)
