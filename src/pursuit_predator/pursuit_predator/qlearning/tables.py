"""Learned values: the joint table (the paper's team-as-one-agent) and the factored one.

Both are sparse and hold only what an update wrote: a state-action never updated is
*untried*. How untried entries are valued and chosen is the motion's business
(``motion.py``: greedy until proven otherwise), so the tables store no prior.
"""

from __future__ import annotations

import math

import numpy as np

from .features import joint_features
from .situation import N_ACTIONS


class JointTable:
    """Q(s, a) for the team as one agent; a is a joint action index (``joint_index``)."""

    kind = "joint"

    def __init__(self, entries: dict[str, dict[int, float]] | None = None):
        self.entries: dict[str, dict[int, float]] = entries or {}

    def learned(self, state: str) -> dict[int, float]:
        return self.entries.get(state, {})

    def set(self, state: str, action: int, value: float) -> None:
        self.entries.setdefault(state, {})[int(action)] = float(value)

    def size(self) -> int:
        return sum(len(v) for v in self.entries.values())

    def copy(self) -> JointTable:
        """An independent copy (the trainer keeps one of each finished episode)."""
        return JointTable({s: dict(acts) for s, acts in self.entries.items()})

    def to_json(self) -> dict[str, dict[str, float]]:
        return {s: {str(a): q for a, q in sorted(acts.items())}
                for s, acts in sorted(self.entries.items())}

    @classmethod
    def from_json(cls, data: dict) -> JointTable:
        entries = {}
        for state, acts in data.items():
            size = N_ACTIONS ** len(joint_features(state))  # also checks the key
            row = {int(a): float(q) for a, q in acts.items()}
            if any(not 0 <= a < size for a in row):
                raise ValueError(f"state {state}: joint action out of range")
            if not all(math.isfinite(q) for q in row.values()):
                raise ValueError(f"state {state}: non-finite value")
            entries[str(state)] = row
        return cls(entries)


class FactoredTable:
    """One per-member table Q_i(s_i, a_i), shared by every member of every team; a row
    holds NaN where an action is untried."""

    kind = "factored"

    def __init__(self, entries: dict[int, np.ndarray] | None = None):
        self.entries: dict[int, np.ndarray] = entries or {}

    def learned(self, state: int) -> np.ndarray:
        stored = self.entries.get(state)
        return stored.copy() if stored is not None else np.full(N_ACTIONS, np.nan)

    def set(self, state: int, action: int, value: float) -> None:
        if state not in self.entries:
            self.entries[state] = np.full(N_ACTIONS, np.nan)
        self.entries[state][action] = float(value)

    def size(self) -> int:
        return int(sum(np.count_nonzero(~np.isnan(r)) for r in self.entries.values()))

    def copy(self) -> FactoredTable:
        """An independent copy (the trainer keeps one of each finished episode)."""
        return FactoredTable({s: row.copy() for s, row in self.entries.items()})

    def to_json(self) -> dict[str, list[float | None]]:
        return {str(s): [None if math.isnan(q) else float(q) for q in row]
                for s, row in sorted(self.entries.items())}

    @classmethod
    def from_json(cls, data: dict) -> FactoredTable:
        entries = {}
        for s, row in data.items():
            if not isinstance(row, list) or len(row) != N_ACTIONS:
                raise ValueError(f"state {s}: expected {N_ACTIONS} values")
            if any(q is not None and not math.isfinite(float(q)) for q in row):
                raise ValueError(f"state {s}: non-finite value")
            values = np.array([np.nan if q is None else float(q) for q in row])
            entries[int(s)] = values
        return cls(entries)
