"""Training a Q-learning motion headless (spec section 4): episodes of the paper's setting.

Deterministic: the episode seeds come from the trainer's seed (drawn from [10**6, 2**31),
so they never overlap the evaluation seeds 0, 1, 2, ...), and exploration from a second
generator of the same seed; the same seed and arguments give the same policy file, byte
for byte. One ``TeamMotion`` is shared by every robot of an episode and carries the
table from episode to episode; epsilon and alpha follow ``Schedule`` per episode.

An interrupt (Ctrl-C, or a SIGTERM the caller turns into one) keeps what the finished
episodes learned: ``train`` raises ``TrainingInterrupted`` with their policy and curve,
the table as it was at the end of the last finished episode (a copy is kept after each:
the episode in flight has already updated the live one). The first k episodes of a run
are those of a run of k episodes (same seeds, same schedule), so its table is the one
``train`` of k episodes gives; its ``training`` record says k of how many were asked.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np

from pursuit_predator.qlearning.config import QConfig, Schedule
from pursuit_predator.qlearning.motion import TeamMotion
from pursuit_predator.qlearning.policy import QPolicy

from .episode import HeadlessEpisode
from .run_config import RunConfig

TRAIN_SEED_LOW = 10**6
CURVE_COLUMNS = ("episode", "seed", "ticks", "censored", "capture_time", "total_reward",
                 "pursuit_benefit", "epsilon", "alpha", "updates", "table_size")


@dataclass
class TrainingRun:
    policy: QPolicy
    curve: list[dict[str, Any]] = field(default_factory=list)


class TrainingInterrupted(KeyboardInterrupt):
    """``train`` interrupted: ``run`` holds the policy and curve of the ``len(run.curve)``
    episodes that finished (none: an empty table), ``asked`` the episodes asked for."""

    def __init__(self, run: TrainingRun, asked: int):
        super().__init__(f"interrupted after {len(run.curve)} of {asked} episodes")
        self.run, self.asked = run, asked

    @property
    def done(self) -> int:
        return len(self.run.curve)


def training_seeds(seed: int, episodes: int) -> list[int]:
    rng = np.random.default_rng([seed, 0])
    return [int(s) for s in rng.integers(TRAIN_SEED_LOW, 2**31 - 1, size=episodes)]


def train(base: RunConfig, learner: str, episodes: int, seed: int,
          schedule: Schedule | None = None, qconfig: QConfig | None = None,
          progress: Callable[[dict[str, Any]], None] | None = None) -> TrainingRun:
    """Train ``learner`` for ``episodes`` episodes of ``base`` (its seed is replaced)."""
    qconfig = (qconfig or QConfig(learner=learner)).validate()
    if qconfig.learner != learner:
        raise ValueError(f"qconfig is for {qconfig.learner}, asked to train {learner}")
    schedule = (schedule or Schedule()).validate()
    base = replace(base, motion=learner, policy_file="", learn_online=False).validate()
    policy = QPolicy.empty(qconfig)
    explore = np.random.default_rng([seed, 1])
    run = TrainingRun(policy)
    motion = TeamMotion(None, policy, learning=True, rng=explore, shared=True)
    # (table, updates, episodes) at the end of the last finished episode, set in one
    # assignment, so an interrupt never finds the three out of step
    finished = (policy.table.copy(), 0, 0)
    try:
        for episode, episode_seed in enumerate(training_seeds(seed, episodes)):
            config = base.with_world(seed=episode_seed)
            epsilon, alpha = schedule.epsilon(episode), schedule.alpha(episode)
            episode_run = HeadlessEpisode(config, motion)
            motion.epsilon, motion.alpha = epsilon, alpha
            summary = episode_run.run()
            row = {"episode": episode, "seed": episode_seed, "ticks": summary["ticks"],
                   "censored": summary["censored"], "capture_time": summary["capture_time"],
                   "total_reward": summary["total_reward"],
                   "pursuit_benefit": summary["pursuit_benefit"], "epsilon": epsilon,
                   "alpha": alpha, "updates": motion.updates,
                   "table_size": policy.table.size()}
            run.curve.append(row)
            finished = (policy.table.copy(), motion.updates, len(run.curve))
            if progress is not None:
                progress(row)
    except KeyboardInterrupt:
        table, updates, done = finished
        kept = TrainingRun(QPolicy(policy.config, table), run.curve[:done])
        kept.policy.training = _record(base, done, seed, schedule, updates) | {
            "episodes_asked": episodes}
        raise TrainingInterrupted(kept, episodes) from None
    policy.training = _record(base, episodes, seed, schedule, motion.updates)
    return run


def _record(base: RunConfig, episodes: int, seed: int, schedule: Schedule,
            updates: int) -> dict[str, Any]:
    """The policy file's ``training``: how it was made, and the setting it learned in."""
    return {"episodes": episodes, "seed": seed, "schedule": asdict(schedule),
            "world": base.to_dict()["world"] | {"seed": None},
            "strategy": base.coordinator.strategy, "updates": updates}
