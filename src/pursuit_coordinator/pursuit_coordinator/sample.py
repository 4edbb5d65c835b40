"""D_Ej as columns: one array per feature over the pooled predators, and their transactions.

At 512 robots a waiting evader's sample set holds hundreds of predators (every robot
at the first ticks, when the teams of every evader seen are formed at once), and one
Python object, transaction and score per predator was most of team formation there.
The columns give the same numbers: every score is the same elementwise IEEE operation
on the same operands as its one-predator form (no reduction but min and max, which
are exact), and each transaction the same bins (``discretise.transactions``).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .attributes import PairFeatures
from .discretise import transactions


@dataclass(frozen=True, eq=False)
class SampleSet(Mapping[int, PairFeatures]):
    """One entry per pooled predator that broadcast for the evader, predators
    ascending; also a mapping predator id -> ``PairFeatures`` (built when read)."""

    evader_id: int
    pids: tuple[int, ...]
    force: np.ndarray
    cre: np.ndarray
    pro: np.ndarray
    rev: np.ndarray
    eli: np.ndarray
    busy: np.ndarray
    path_length: np.ndarray

    @classmethod
    def of(cls, evader_id: int, features: Iterable[PairFeatures]) -> SampleSet:
        """From one-predator features (any order; a predator once)."""
        rows = sorted(features, key=lambda f: f.predator_id)
        return cls.from_columns(evader_id, [f.predator_id for f in rows],
                                *([getattr(f, name) for f in rows] for name in
                                  ("force", "cre", "pro", "rev", "eli", "busy",
                                   "path_length")))

    @classmethod
    def from_columns(cls, evader_id: int, pids, force, cre, pro, rev, eli, busy,
                     path_length) -> SampleSet:
        """From a list per feature, in the order of ``pids`` (ascending)."""
        def floats(values) -> np.ndarray:
            return np.array(values, dtype=np.float64).reshape(-1)
        return cls(evader_id, tuple(int(p) for p in pids), floats(force), floats(cre),
                   floats(pro), floats(rev), floats(eli),
                   np.array(busy, dtype=bool).reshape(-1),
                   np.array(path_length, dtype=np.int64).reshape(-1))

    @cached_property
    def _position(self) -> dict[int, int]:
        return {pid: k for k, pid in enumerate(self.pids)}

    def __getitem__(self, pid: int) -> PairFeatures:
        k = self._position[pid]
        return PairFeatures(pid, self.evader_id, float(self.force[k]), float(self.cre[k]),
                            float(self.pro[k]), float(self.rev[k]), float(self.eli[k]),
                            bool(self.busy[k]), int(self.path_length[k]))

    def __iter__(self) -> Iterator[int]:
        return iter(self.pids)

    def __len__(self) -> int:
        return len(self.pids)

    def __contains__(self, pid) -> bool:
        return pid in self._position

    def busy_of(self, pid: int) -> bool:
        return bool(self.busy[self._position[pid]])

    @cached_property
    def transactions(self) -> dict[int, frozenset[str]]:
        """Predator id -> its transaction (``discretise.transaction`` of its features)."""
        return dict(zip(self.pids, transactions(self.force, self.cre, self.pro, self.rev,
                                                self.eli, self.busy), strict=True))


def as_sample_set(sample: Mapping[int, PairFeatures]) -> SampleSet:
    """``sample`` itself when it is one, else its features as columns (the evader's id
    read off them; -1 for an empty one, which has no features to give back)."""
    if isinstance(sample, SampleSet):
        return sample
    features = list(sample.values())
    return SampleSet.of(features[0].evader_id if features else -1, features)


def min_max(values: np.ndarray) -> np.ndarray:
    """Min-max normalise to [0, 1]; all-equal values map to 0.0 (the spec's reading:
    ``scoring``'s module docstring)."""
    if values.size == 0:
        return values.copy()
    with quiet_floats():
        low, high = values.min(), values.max()
        span = high - low
        if span > 0:
            return (values - low) / span
    return np.zeros_like(values)


def quiet_floats():
    """numpy's float errors ignored, as Python's float arithmetic ignores them: huge
    finite values (which pass the message checks) overflow to inf, and inf - inf is
    NaN, without a RuntimeWarning in the coordinator's log."""
    return np.errstate(over="ignore", invalid="ignore")
